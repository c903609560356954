//! A 2-D controller steering the REMUS 100 at constant depth: conversion
//! only (the mathematics is `auv_core::control::{steering, allocation}` and
//! `auv_core::model::reduction`).

use crate::actuated::PyActuatorDynamics;
use crate::six::{check_initial_attitude, columns_6dof, name_pitch_limit, speed, PyRemus100};
use crate::{
    config_err, params_dict, push_row, run_config, run_dict, ConfigError, PyDynamic, PyLos,
    PyRobust,
};
use auv_core::control::{
    run_steered, Controller, DepthAutopilot, DepthGains, Diagnostics2, SteerSample, SteeredPlant,
};
use auv_core::model::{remus100_infante, Actuated, ActuatedInfante, Actuators, Forces2, State6};
use auv_core::path::Path2;
use auv_core::sim::{Outcome, SimConfig};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The columns of a steered run, in order: the 6-DOF state, the path
/// errors, the controller's demand (F, Γ), the allocated actuator commands
/// (as commanded and as the plant applies them), the saturation flags (1.0
/// clamped, 0.0 not), the achieved (F, Γ), the autopilot's θ_d and the speed.
pub const COLUMNS_STEERED: [&str; 32] = columns_6dof![
    "mu",
    "s1",
    "y1",
    "psi_e",
    "F",
    "Gamma",
    "rpm",
    "delta_r",
    "delta_s",
    "rpm_applied",
    "delta_r_applied",
    "delta_s_applied",
    "sat_rpm",
    "sat_delta_r",
    "sat_delta_s",
    "F_achieved",
    "Gamma_achieved",
    "theta_d",
    "speed",
];

type Cols = [Vec<f64>; 32];

fn record<C>(
    plant: &SteeredPlant,
    mut ctrl: C,
    autopilot: Option<DepthAutopilot>,
    x0: &State6,
    cfg: &SimConfig,
    common: impl Fn(&C::Diagnostics) -> &Diagnostics2,
) -> (Cols, Outcome, f64)
where
    C: Controller<6, f64, Command = Forces2>,
{
    let n = cfg.samples();
    let mut cols: Cols = std::array::from_fn(|_| Vec::with_capacity(n));
    let mut ap = autopilot;
    let mut last_theta = x0[4];
    let out = run_steered(
        plant,
        &mut ctrl,
        ap.as_mut(),
        x0,
        cfg,
        |s: &SteerSample<'_, C>| {
            let x = s.state;
            let d = common(s.diagnostics);
            let a = &s.allocated.actuators;
            let applied = s.positions;
            let sat = &s.allocated.saturated;
            let flag = |b: bool| if b { 1.0 } else { 0.0 };
            let row = [
                s.t,
                x[0],
                x[1],
                x[2],
                x[3],
                x[4],
                x[5],
                x[6],
                x[7],
                x[8],
                x[9],
                x[10],
                x[11],
                d.mu,
                d.s1,
                d.y1,
                d.psi_e,
                s.demand.f,
                s.demand.gamma,
                a.rpm,
                a.delta_r,
                a.delta_s,
                applied.rpm,
                applied.delta_r,
                applied.delta_s,
                flag(sat.rpm),
                flag(sat.delta_r),
                flag(sat.delta_s),
                s.allocated.achieved.f,
                s.allocated.achieved.gamma,
                s.theta_d,
                speed(x),
            ];
            push_row(&mut cols, row);
            last_theta = x[4];
        },
    );
    (cols, out, last_theta)
}

/// Run a 2-D controller (`DynamicController`, `RobustController` or
/// `LosController`, designed on the REMUS 100's reduction, see
/// `remus100_design_params`) steering the REMUS 100 at constant depth, in
/// Rust (GIL released): a dict of float64 arrays (`COLUMNS_STEERED`) plus
/// `status`, `message`, `fail_step`; a failing run keeps the samples up to
/// the failure. `plant = "six_dof"` integrates the full 6-DOF vehicle
/// (behind `dynamics` if given, from the actuator positions `actuators`;
/// `*_applied` are then the actuator states), `"reduced"` its
/// horizontal-plane reduction (Infante form) with the same actuators. `autopilot = (z_d, k_z, k_zi, theta_max, k_theta, k_q)`: the
/// depth/pitch autopilot on the stern planes; `None`: δ_s = 0.
#[pyfunction]
#[pyo3(signature = (vehicle, controller, initial, dt, duration, substeps = 1, *, plant = "six_dof", autopilot = None, dynamics = None, actuators = [0.0, 0.0, 0.0]))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_steered<'py>(
    py: Python<'py>,
    vehicle: PyRef<'py, PyRemus100>,
    controller: &Bound<'py, PyAny>,
    initial: [f64; 12],
    dt: f64,
    duration: f64,
    substeps: u32,
    plant: &str,
    autopilot: Option<[f64; 6]>,
    dynamics: Option<PyRef<'py, PyActuatorDynamics>>,
    actuators: [f64; 3],
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = run_config(&initial, dt, duration, substeps)?;
    let v = vehicle.inner;
    let x0 = State6::from(initial);
    let plant = match (plant, dynamics) {
        ("six_dof", None) => {
            check_initial_attitude(&v, &x0)?;
            SteeredPlant::SixDof(v)
        }
        ("six_dof", Some(d)) => {
            check_initial_attitude(&v, &x0)?;
            let (a, a0) = actuated_plant(v, &d, dt, substeps, actuators)?;
            SteeredPlant::Actuated(a, a0)
        }
        ("reduced", None) => SteeredPlant::Reduced(ActuatedInfante {
            model: remus100_infante(&v, None).map_err(config_err)?,
            vehicle: v,
        }),
        ("reduced", Some(_)) => return Err(reduced_with_dynamics()),
        (other, _) => {
            return Err(ConfigError::new_err((
                format!("vehicle.plant = {other:?}: unknown, allowed 'six_dof', 'reduced'"),
                "vehicle.plant",
            )))
        }
    };
    let ap = match autopilot {
        None => None,
        Some([z_d, k_z, k_zi, theta_max, k_theta, k_q]) => {
            let gains = DepthGains {
                k_z,
                k_zi,
                theta_max,
                k_theta,
                k_q,
            };
            Some(DepthAutopilot::new(gains, z_d).map_err(|e| {
                let key = format!("autopilot.{}", e.field());
                ConfigError::new_err((format!("autopilot.{e}"), key))
            })?)
        }
    };
    // One value per run, moved once: boxing would add an allocation for nothing.
    #[allow(clippy::large_enum_variant)]
    enum C {
        Dynamic(auv_core::control::Backstepping<Path2>),
        Robust(auv_core::control::Robust<Path2>),
        Los(auv_core::control::Los<Path2>),
    }
    let ctrl = if let Ok(c) = controller.cast::<PyDynamic>() {
        C::Dynamic(c.borrow().inner.clone())
    } else if let Ok(c) = controller.cast::<PyRobust>() {
        C::Robust(c.borrow().inner.clone())
    } else if let Ok(c) = controller.cast::<PyLos>() {
        C::Los(c.borrow().inner.clone())
    } else {
        return Err(PyTypeError::new_err(format!(
            "controller: expected DynamicController, RobustController or LosController, got {}",
            crate::type_name(controller)
        )));
    };
    let (cols, mut outcome, last_theta) = py.detach(move || match ctrl {
        C::Dynamic(c) => record(&plant, c, ap, &x0, &cfg, |d| d),
        C::Robust(c) => record(&plant, c, ap, &x0, &cfg, |d| d),
        C::Los(c) => record(&plant, c, ap, &x0, &cfg, |d| &d.common),
    });
    name_pitch_limit(&v, &mut outcome, last_theta);
    run_dict(py, &COLUMNS_STEERED, cols, &outcome)
}

/// The 6-DOF plant behind `dynamics` (checked against the RK4 step
/// dt/substeps) and the initial actuator positions `actuators` (finite):
/// errors under `actuators.*`.
pub(crate) fn actuated_plant(
    v: auv_core::model::Remus100,
    dynamics: &PyActuatorDynamics,
    dt: f64,
    substeps: u32,
    actuators: [f64; 3],
) -> PyResult<(Actuated, Actuators)> {
    let a = Actuated::new(v, dynamics.inner).map_err(config_err)?;
    if let Err(e) = a.check_step(dt / f64::from(substeps.max(1))) {
        return Err(ConfigError::new_err((
            format!("actuators.{e}"),
            format!("actuators.{}", e.field()),
        )));
    }
    if !actuators.iter().all(|x| x.is_finite()) {
        return Err(ConfigError::new_err((
            "actuators.initial: must be finite",
            "actuators.initial",
        )));
    }
    let a0 = Actuators {
        rpm: actuators[0],
        delta_r: actuators[1],
        delta_s: actuators[2],
    };
    Ok((a, a0))
}

/// ConfigError `actuators`: the reduced plants have static actuators.
pub(crate) fn reduced_with_dynamics() -> PyErr {
    ConfigError::new_err((
        "actuators: the reduced plant has static actuators; remove [actuators] or set vehicle.plant = 'six_dof'",
        "actuators",
    ))
}

/// The Infante-form design model of the REMUS 100 (its horizontal-plane
/// reduction with the extension folded at the design speed `design_speed`,
/// m/s): the Infante parameters a 2-D controller designs on.
#[pyfunction]
pub fn remus100_design_params<'py>(
    py: Python<'py>,
    vehicle: PyRef<'py, PyRemus100>,
    design_speed: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let m = remus100_infante(&vehicle.inner, None)
        .and_then(|r| r.design_model(design_speed))
        .map_err(config_err)?;
    params_dict(py, m.params())
}

/// Register the steered run.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate_steered, m)?)?;
    m.add_function(wrap_pyfunction!(remus100_design_params, m)?)?;
    m.add("COLUMNS_STEERED", COLUMNS_STEERED.to_vec())?;
    Ok(())
}
