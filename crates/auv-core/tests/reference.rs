//! Regression against the reference trajectories of an independent
//! implementation of SPEC §1–5 (tests/data/REFERENCE.md): the dynamic
//! controller, dt = 0.01 s, one RK4 step per period, μ moved by ṡ·dt of arc
//! length per period. Every column of the reference files is compared at
//! every sample (every 0.5 s): t, the state x, y, ψ_B, u, v, r, the target
//! parameter μ, the errors s1, y1, ψ, δ and the command F, Γ.
//!
//! Tolerances. The files print 10 significant digits, so a value v carries a
//! printing error of up to 5e-10·|v|; the gap allowed for a value is
//! `5e-10·|v| + ABS_TOL[column]`, `ABS_TOL` set per column from the gap
//! measured against this implementation, with the reason next to it
//! (`cargo test --test reference -- --nocapture` prints, per file and
//! column, the worst |ours − reference| and, in parentheses, its excess
//! over the printing error). Measured: every column agrees to the printing
//! precision at every sample except s1, y1, ψ, δ, by ≤ 4.5e-13 beyond it —
//! the position gap of 6.6e-8 m is the printing of coordinates of ~100 m.
//! A difference in a formula gives gaps of millimetres and more.

use auv_core::control::{Backstepping, Gains2};
use auv_core::model::Infante;
use auv_core::path::{Circle, Path2, Polynomial};
use auv_core::sim::{run, SimConfig};
use nalgebra::Vector6;

const COLUMNS: [&str; 14] = [
    "t", "x", "y", "psi_B", "u", "v", "r", "mu", "s1", "y1", "psi_e", "delta", "F", "Gamma",
];

/// Allowed gap beyond the printing error, per column (units of the
/// column): 100× the worst excess measured over the three files, and no
/// less than 100 ulps of the column's largest value (|t| ≤ 300 s,
/// |x| ≤ 459 m, |ψ_B| ≤ 12.7 rad, |μ| ≤ 218, |F| ≤ 2.4e3 N, |Γ| ≤ 2.0e4 N m —
/// an excess below the floating-point resolution is not measurable). Where
/// no excess was measured (the state, μ, F, Γ agree to the file's 10
/// digits at every sample) the floor applies.
const ABS_TOL: [f64; 14] = [
    1e-11, // t: no excess; 100 ulp of 300 s = 6.7e-12
    1e-11, // x: no excess; 100 ulp of 459 m = 1.0e-11
    1e-11, // y: no excess; as x
    3e-13, // ψ_B: no excess; 100 ulp of 12.7 rad = 2.8e-13
    5e-14, // u: no excess; 100 ulp of 2 m/s = 4.4e-14
    3e-14, // v: no excess; 100 ulp of 1.19 m/s = 2.6e-14
    5e-14, // r: no excess; 100 ulp of 2.16 rad/s = 4.8e-14
    5e-12, // μ: no excess; 100 ulp of 218 = 4.8e-12
    5e-11, // s1: measured excess 4.5e-13 m (LJ08 start)
    5e-12, // y1: measured excess 4.2e-14 m
    3e-12, // ψ: measured excess 2.7e-14 rad
    4e-12, // δ: measured excess 3.3e-14 rad
    6e-11, // F: no excess; 100 ulp of 2.4e3 N = 5.4e-11
    5e-10, // Γ: no excess; 100 ulp of 2.0e4 N m = 4.5e-10
];

fn load(name: &str) -> Vec<[f64; 14]> {
    let p = format!("{}/../../tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{p}: {e}"));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, COLUMNS, "{name}: columns");
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|v| v.parse::<f64>().unwrap()).collect();
            v.try_into().unwrap()
        })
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
            let x = s.state;
            let d = s.diagnostics;
            rows.push([
                s.t,
                x[0],
                x[1],
                x[2],
                x[3],
                x[4],
                x[5],
                d.mu,
                d.s1,
                d.y1,
                d.psi_e,
                d.delta,
                s.command.f,
                s.command.gamma,
            ]);
        }
    });
    assert!(out.failure.is_none(), "{:?}", out.failure);
    assert_eq!(rows.len(), reference.len());
    let mut worst = [0.0f64; 14];
    let mut worst_raw = [0.0f64; 14];
    for (row, r) in rows.iter().zip(&reference) {
        for c in 0..14 {
            let printing = 5e-10 * r[c].abs();
            let gap = (row[c] - r[c]).abs();
            worst[c] = worst[c].max((gap - printing).max(0.0));
            worst_raw[c] = worst_raw[c].max(gap);
            assert!(
                gap <= ABS_TOL[c] + printing,
                "{name}: t = {}: {} = {} vs reference {} (gap {gap:e})",
                r[0],
                COLUMNS[c],
                row[c],
                r[c]
            );
        }
    }
    let report: Vec<String> = (0..14)
        .map(|c| format!("{} {:.1e} ({:.1e})", COLUMNS[c], worst_raw[c], worst[c]))
        .collect();
    eprintln!(
        "{name}: worst gap (beyond the printing error): {}",
        report.join(", ")
    );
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
