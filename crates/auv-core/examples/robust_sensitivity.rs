//! Sensitivity of the robust LJ08 controller to its adaptation gains and to
//! the switching hysteresis, on the bundled `lj08_fig7_14_robust` scenario
//! (Table I path, u_d = 2 m/s, start (−20, 30, 0), u = 0.5 m/s, dt = 0.01 s,
//! 150 s, every parameter misestimated by 30–50 %).
//!
//! Run: `cargo run --release -p auv-core --example robust_sensitivity`
//!
//! Columns: settling time to |y1|, |s1| < 0.1 m; RMS of y1 over the last
//! half; final |u − u_d|; total q̂ switches; final X_uu estimate (true −35.4).

use auv_core::control::{Backstepping, Controller, Diagnostics2, Gains2, Robust, RobustConfig};
use auv_core::model::{Forces2, Infante, InfanteParams};
use auv_core::path::{Path2, Polynomial};
use auv_core::sim::{run, SimConfig};
use nalgebra::Vector6;

/// The misestimation of the bundled scenarios ([controller.model_error]).
const ERRORS: [f64; 13] = [
    0.3, -0.4, 0.5, -0.3, 0.4, -0.5, 0.35, 0.45, -0.35, 0.5, -0.4, 0.3, -0.45,
];
const Q_BOUNDS: [[f64; 2]; 3] = [[-0.13, -0.05], [-0.2534, -0.0676], [0.5, 0.7]];

fn misestimated() -> Infante {
    let a = InfanteParams::INFANTE.to_array();
    Infante::new(InfanteParams::from_array(core::array::from_fn(|i| {
        a[i] * (1.0 + ERRORS[i])
    })))
    .unwrap()
}

struct Summary {
    settle: f64,
    rms: f64,
    ue: f64,
}

fn simulate<C: Controller<6, Command = Forces2, Diagnostics = Diagnostics2>>(c: &mut C) -> Summary {
    let plant = Infante::infante();
    let cfg = SimConfig::new(0.01, 150.0, 1).unwrap();
    let mut rows = Vec::with_capacity(cfg.samples());
    let out = run(
        &plant,
        c,
        &Vector6::new(-20.0, 30.0, 0.0, 0.5, 0.0, 0.0),
        &cfg,
        |s| rows.push((s.t, s.diagnostics.y1, s.diagnostics.s1, s.state[3])),
    );
    assert!(out.failure.is_none(), "{:?}", out.failure);
    let half = &rows[rows.len() / 2..];
    let settle = rows
        .iter()
        .rposition(|r| r.1.abs() >= 0.1 || r.2.abs() >= 0.1)
        .map_or(0.0, |i| rows[i + 1].0);
    Summary {
        settle,
        rms: (half.iter().map(|r| r.1 * r.1).sum::<f64>() / half.len() as f64).sqrt(),
        ue: (rows.last().unwrap().3 - 2.0).abs(),
    }
}

fn main() {
    let gains = Gains2 {
        u_d: 2.0,
        ..Gains2::LS07
    };
    let path: Path2 = Polynomial::table_i().into();
    let mis = simulate(&mut Backstepping::new(misestimated(), path.clone(), gains, 0.0).unwrap());
    println!(
        "dynamic, misestimated model: settle {:.2} s, RMS y1 {:.2e} m, |u-u_d| {:.1e} m/s\n",
        mis.settle, mis.rms, mis.ue
    );
    println!(
        "lambda_p lambda_d hysteresis | settle [s]  RMS y1 [m]  |u-u_d| [m/s]  switches  X_uu est."
    );
    for (lp, ld, h) in [
        (10.0, 100.0, 0.0),
        (20.0, 100.0, 0.0),
        (30.0, 100.0, 0.0),
        (50.0, 100.0, 0.0),
        (100.0, 100.0, 0.0),
        (1000.0, 100.0, 0.0),
        (30.0, 10.0, 0.0),
        (30.0, 50.0, 0.0),
        (30.0, 300.0, 0.0),
        (30.0, 100.0, 1e-7),
        (30.0, 100.0, 5e-7),
        (30.0, 100.0, 1e-6),
    ] {
        let mut cfg = RobustConfig::new(gains, Q_BOUNDS, [lp; 7], [ld; 3]);
        cfg.hysteresis = [h; 3];
        let mut c = Robust::new(misestimated(), path.clone(), cfg, 0.0).unwrap();
        let s = simulate(&mut c);
        println!(
            "{lp:8} {ld:8} {h:10.0e} | {:10.2}  {:10.2e}  {:13.1e}  {:8}  {:9.4}",
            s.settle,
            s.rms,
            s.ue,
            c.switches().iter().sum::<u64>(),
            c.d_hat()[1]
        );
    }
}
