//! Instruction-count workload for `tools/icount` (run under callgrind).
//!
//! `icount <case> <n>` sets a controller up on a real trajectory (as the
//! criterion benches do), then runs `n` iterations of the case's work:
//!
//! - `dynamic`: one backstepping tick on the Table I path + one Infante RK4
//!   step (dt = 0.01 s), f64 — the gated case (`tick+rk4/dynamic` of the
//!   criterion benches);
//! - `dynamic_f32`: the same in f32;
//! - `robust`: one robust (LJ08) tick on the Table I path, f64;
//! - `fuzzy`: one adaptive-fuzzy 3-D tick on the Z21 helix, f64;
//! - `los_alos`: one 2-D ALOS tick (guidance + yaw/surge autopilots) on the
//!   Table I path, f64 (`tick/los_alos` of the criterion benches);
//! - `los3_alos`: one 3-D ALOS tick (guidance + pitch/yaw/surge autopilots)
//!   on the Z21 helix, f64 (`tick3d/los3_alos`).
//!
//! Each iteration starts from the same state (the target parameter and the
//! adaptive states are restored), so every iteration does the same work and
//! the difference of the instruction counts of two runs (`n` and `2n`)
//! divided by `n` is the cost of one iteration, set-up and exit cancelled.

use auv_core::control::{
    AdaptiveFuzzy, Backstepping, Controller, FuzzyConfig, Gains2, Los, Los3, Los3Config, LosConfig,
    Robust, RobustConfig,
};
use auv_core::model::{Disturbance, DoPan, DoPanPlant, Infante, Plant};
use auv_core::path::{Helix, Path2, Path3, Polynomial};
use auv_core::sim::{run, SimConfig};
use auv_core::Real;
use nalgebra::{SVector, Vector6};
use std::hint::black_box;

/// The dynamic controller and the LS07 state after 5 s of its closed loop.
fn ls07_after_5s<T: Real>() -> (Infante<T>, Backstepping<Path2<T>, T>, Vector6<T>) {
    let plant = Infante::<T>::infante();
    let ctrl = Backstepping::new(
        plant,
        Path2::from(Polynomial::<T>::table_i()),
        Gains2::ls07(),
        T::c(0.0),
    )
    .unwrap();
    let mut c = ctrl.clone();
    let cfg = SimConfig::new(T::c(0.01), T::c(5.0), 1).unwrap();
    let mut x = Vector6::from(auv_core::cast_array::<f64, T, 6>([
        -20.0, 30.0, 0.0, 0.5, 0.0, 0.0,
    ]));
    run(&plant, &mut c, &x.clone(), &cfg, |s| x = *s.state);
    let mu = c.mu();
    let mut ctrl = ctrl;
    ctrl.set_mu(mu);
    (plant, ctrl, x)
}

fn dynamic<T: Real>(n: usize) -> T {
    let (plant, mut ctrl, x) = ls07_after_5s::<T>();
    let mu = ctrl.mu();
    let dt = T::c(0.01);
    let mut acc = T::c(0.0);
    for _ in 0..n {
        ctrl.set_mu(mu);
        let (f, _) = ctrl.step(black_box(&x), black_box(dt)).unwrap();
        let next = plant.step(T::c(0.0), black_box(&x), &f, dt, 1);
        acc += black_box(next)[0];
    }
    acc
}

fn robust(n: usize) -> f64 {
    let (plant, ctrl, x) = ls07_after_5s::<f64>();
    let cfg = RobustConfig::new(
        Gains2 {
            u_d: 1.0,
            ..Gains2::LS07
        },
        [[-0.1051, -0.0526], [-0.2534, -0.0676], [0.5, 0.7]],
        auv_core::control::robust::DEFAULT_LAMBDA_P,
        auv_core::control::robust::DEFAULT_LAMBDA_D,
    );
    let start = Robust::new(plant, Path2::from(Polynomial::table_i()), cfg, ctrl.mu()).unwrap();
    let mut c = start.clone();
    let mut acc = 0.0;
    for _ in 0..n {
        c.clone_from(&start);
        let (f, _) = c.step(black_box(&x), black_box(0.01)).unwrap();
        acc += black_box(f).f;
    }
    acc
}

fn fuzzy(n: usize) -> f64 {
    let veh = DoPan::do_pan();
    let plant = DoPanPlant::new(veh, Disturbance::Z21 { sudden: true }).unwrap();
    let helix: Path3 = Helix::z21_case2().into();
    let mut start = AdaptiveFuzzy::new(helix, FuzzyConfig::PRACTICAL, 0.0).unwrap();
    let mut x =
        SVector::<f64, 10>::from([90.0, -5.0, 45.0, -0.785, 2.356, 3.0, 0.0, 0.0, 0.0, 0.0]);
    let cfg = SimConfig::new(0.05, 20.0, 1).unwrap();
    run(&plant, &mut start, &x.clone(), &cfg, |s| x = *s.state);
    let mut c = start.clone();
    let mut acc = 0.0;
    for _ in 0..n {
        c.clone_from(&start);
        let (f, _) = c.step(black_box(&x), black_box(0.05)).unwrap();
        acc += black_box(f).tau_u;
    }
    acc
}

fn los_alos(n: usize) -> f64 {
    let (plant, ctrl, x) = ls07_after_5s::<f64>();
    let start = Los::new(
        plant,
        Path2::from(Polynomial::table_i()),
        LosConfig::DEFAULT,
        ctrl.mu(),
    )
    .unwrap();
    let mut c = start.clone();
    let mut acc = 0.0;
    for _ in 0..n {
        c.clone_from(&start);
        let (f, _) = c.step(black_box(&x), black_box(0.01)).unwrap();
        acc += black_box(f).gamma;
    }
    acc
}

fn los3_alos(n: usize) -> f64 {
    let veh = DoPan::do_pan();
    let plant = DoPanPlant::new(veh, Disturbance::Z21 { sudden: true }).unwrap();
    let helix: Path3 = Helix::z21_case2().into();
    let mut start = Los3::new(veh, helix, Los3Config::DEFAULT, 0.0).unwrap();
    let mut x =
        SVector::<f64, 10>::from([90.0, -5.0, 45.0, -0.785, 2.356, 3.0, 0.0, 0.0, 0.0, 0.0]);
    let cfg = SimConfig::new(0.05, 20.0, 1).unwrap();
    run(&plant, &mut start, &x.clone(), &cfg, |s| x = *s.state);
    let mut c = start.clone();
    let mut acc = 0.0;
    for _ in 0..n {
        c.clone_from(&start);
        let (f, _) = c.step(black_box(&x), black_box(0.05)).unwrap();
        acc += black_box(f).tau_r;
    }
    acc
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: icount dynamic|dynamic_f32|robust|fuzzy|los_alos|los3_alos N";
    let (case, n) = match args.as_slice() {
        [_, case, n] => (case.as_str(), n.parse::<usize>().expect(usage)),
        _ => {
            eprintln!("{usage}");
            std::process::exit(2);
        }
    };
    let acc = match case {
        "dynamic" => dynamic::<f64>(n),
        "dynamic_f32" => dynamic::<f32>(n) as f64,
        "robust" => robust(n),
        "fuzzy" => fuzzy(n),
        "los_alos" => los_alos(n),
        "los3_alos" => los3_alos(n),
        _ => {
            eprintln!("{usage}");
            std::process::exit(2);
        }
    };
    println!("{case} {n} {acc}");
}
