//! Compile-time proof that `auv-core` builds and links without `std`: one
//! control tick of each controller and a short fixed-rate run, on a firmware
//! target's terms (no heap, no std).
#![no_std]
#![forbid(unsafe_code)]

use auv_core::control::{Backstepping, Controller, Gains2, Kinematic};
use auv_core::model::{Forces2, Infante, KinematicInfante};
use auv_core::path::{Path2, Polynomial};
use auv_core::sim::{run, SimConfig};
use nalgebra::Vector6;

/// One tick of the dynamic controller: the command for `state`, or `None`.
pub fn dynamic_tick(state: [f64; 6], dt: f64) -> Option<Forces2> {
    let path: Path2 = Polynomial::table_i().into();
    let mut c = Backstepping::new(Infante::infante(), path, Gains2::LS07, 0.0).ok()?;
    c.step(&Vector6::from(state), dt).ok().map(|(f, _)| f)
}

/// A short kinematic run; returns the last cross-track error.
pub fn kinematic_run(seconds: f64) -> Option<f64> {
    let model = Infante::infante();
    let path: Path2 = Polynomial::table_i().into();
    let mut c = Kinematic::new(model, path, Gains2::LS07, 0.0).ok()?;
    let cfg = SimConfig::new(0.01, seconds, 1).ok()?;
    let mut y1 = 0.0;
    let out = run(&KinematicInfante(model), &mut c, &Vector6::new(-20.0, 30.0, 0.0, 1.0, 0.0, 0.0), &cfg, |s| {
        y1 = s.diagnostics.y1
    });
    out.failure.is_none().then_some(y1)
}

/// One tick of the dynamic controller in `f32` (the firmware precision): the
/// same law, every constant and parameter rounded to single precision.
pub fn dynamic_tick_f32(state: [f32; 6], dt: f32) -> Option<Forces2<f32>> {
    let path: Path2<f32> = Polynomial::table_i().into();
    let mut c = Backstepping::new(Infante::infante(), path, Gains2::ls07(), 0.0).ok()?;
    c.step(&Vector6::from(state), dt).ok().map(|(f, _)| f)
}
