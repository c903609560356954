//! Regression against the reference trajectories of an independent
//! implementation of SPEC §1–5 (tests/data/REFERENCE.md): the dynamic
//! controller, dt = 0.01 s, one RK4 step per period, μ moved by ṡ·dt of arc
//! length per period. Positions must agree within 1 mm at every sample.

use auv_core::control::{Backstepping, Gains2};
use auv_core::model::Infante;
use auv_core::path::{Circle, Path2, Polynomial};
use auv_core::sim::{run, SimConfig};
use nalgebra::Vector6;

fn load(name: &str) -> Vec<Vec<f64>> {
    let p = format!("{}/../../tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"));
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect()
}

fn check(name: &str, path: Path2, u_d: f64, x0: [f64; 6]) {
    let reference = load(name);
    let duration = reference.last().unwrap()[0];
    let plant = Infante::infante();
    let gains = Gains2 {
        u_d,
        ..Gains2::LS07
    };
    let mut ctrl = Backstepping::new(plant, path, gains, 0.0).unwrap();
    let cfg = SimConfig::new(0.01, duration, 1).unwrap();
    let mut rows = Vec::new();
    let out = run(&plant, &mut ctrl, &Vector6::from(x0), &cfg, |s| {
        if s.k % 50 == 0 {
            rows.push((
                s.t,
                s.state[0],
                s.state[1],
                s.diagnostics.mu,
                s.diagnostics.s1,
                s.diagnostics.y1,
                s.command.f,
                s.command.gamma,
            ));
        }
    });
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert_eq!(rows.len(), reference.len());
    let mut worst: f64 = 0.0;
    for (row, r) in rows.iter().zip(&reference) {
        assert!((row.0 - r[0]).abs() < 1e-9);
        let d = ((row.1 - r[1]).powi(2) + (row.2 - r[2]).powi(2)).sqrt();
        worst = worst.max(d);
        assert!(
            d < 1e-3,
            "{name}: t = {}: position differs by {d} m ({:?} vs {:?})",
            r[0],
            row,
            &r[..3]
        );
    }
    eprintln!("{name}: worst position gap {worst:e} m");
}

#[test]
fn ls07_polynomial_ud1() {
    check(
        "ls07_dynamic_poly_ud1_start_m20_30.csv",
        Polynomial::table_i().into(),
        1.0,
        [-20.0, 30.0, 0.0, 0.5, 0.0, 0.0],
    );
}

#[test]
fn lj08_polynomial_ud2() {
    check(
        "lj08_dynamic_poly_ud2_start_60_m40.csv",
        Polynomial::table_i().into(),
        2.0,
        [60.0, -40.0, core::f64::consts::PI, 1.0, 0.0, 0.0],
    );
}

#[test]
fn circle_from_centre() {
    check(
        "dynamic_circle_r20_start_centre.csv",
        Circle::new([0.0, 0.0], 20.0, false).unwrap().into(),
        1.0,
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
    );
}
