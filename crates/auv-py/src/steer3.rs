//! A 3-D controller steering the REMUS 100: conversion only (the
//! mathematics is `auv_core::control::{steering, allocation}` and
//! `auv_core::model::reduction`).

use crate::actuated::PyActuatorDynamics;
use crate::six::{check_initial_attitude, columns_6dof, name_pitch_limit, speed, PyRemus100};
use crate::three::{los3_estimate_names, PyFsmc, PyFuzzy, PyLos3};
use crate::{config_err, push_row, run_config, run_dict, type_name, ConfigError};
use auv_core::control::{
    run_steered3, Controller, Diagnostics3, Los3Diagnostics, SteerSample3, SteeredPlant3,
};
use auv_core::model::{remus100_do_pan, Actuated, ActuatedDoPan, Actuators, Forces3, State6};
use auv_core::path::Path3;
use auv_core::sim::{Outcome, SimConfig};
use numpy::PyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The columns of a 3-D steered run, in order: the 6-DOF state, the
/// controller's path errors and guidance signals (NaN where a law has none:
/// the LOS law has no approach angles, flow-angle rates or V), its demand
/// (τ_u, τ_q, τ_r), the (τ_u, τ_q, τ_r) the allocated commands give, the
/// actuator commands and the positions acting (`*_applied`: with
/// `[actuators]` the actuator states), the saturation flags (1.0 clamped),
/// the fins' side forces and the propeller's roll torque the 5-DOF laws do
/// not demand (N, N, N m), and the speed.
pub const COLUMNS_STEERED3: [&str; 50] = columns_6dof![
    "varpi",
    "xe",
    "ye",
    "ze",
    "psi_e",
    "theta_e",
    "psi_app",
    "theta_app",
    "alpha",
    "beta",
    "alphadot",
    "betadot",
    "sdot",
    "u_d",
    "q_d",
    "r_d",
    "V",
    "vt",
    "tau_u",
    "tau_q",
    "tau_r",
    "tau_u_achieved",
    "tau_q_achieved",
    "tau_r_achieved",
    "rpm",
    "delta_r",
    "delta_s",
    "rpm_applied",
    "delta_r_applied",
    "delta_s_applied",
    "sat_rpm",
    "sat_delta_r",
    "sat_delta_s",
    "tau_Y",
    "tau_Z",
    "tau_K",
    "speed",
];

type Cols = [Vec<f64>; 50];

/// The 18 guidance columns of a controller's diagnostics.
trait Guidance3 {
    fn guidance(&self, u_d: f64) -> [f64; 18];
}

impl Guidance3 for Diagnostics3 {
    fn guidance(&self, _u_d: f64) -> [f64; 18] {
        let k = &self.kin;
        [
            k.varpi,
            k.xe,
            k.ye,
            k.ze,
            k.psi_e,
            k.theta_e,
            k.psi_app,
            k.theta_app,
            k.alpha,
            k.beta,
            k.alphadot,
            k.betadot,
            k.sdot,
            k.u_d,
            k.q_d,
            k.r_d,
            k.lyapunov,
            k.vt,
        ]
    }
}

impl Guidance3 for Los3Diagnostics {
    fn guidance(&self, u_d: f64) -> [f64; 18] {
        let g = &self.signals;
        let nan = f64::NAN;
        [
            self.varpi, g.d_e[0], g.d_e[1], g.d_e[2], g.psi_e, g.theta_e, nan, nan, g.alpha,
            g.beta, nan, nan, g.sdot, u_d, self.q_d, self.r_d, nan, g.vt,
        ]
    }
}

struct Rec {
    cols: Cols,
    /// ψ_d, θ_d and the two estimates of a LOS run.
    los: [Vec<f64>; 4],
}

fn record<C>(
    plant: &SteeredPlant3,
    mut ctrl: C,
    x0: &State6,
    a0: &Actuators,
    cfg: &SimConfig,
    u_d: f64,
    los: impl Fn(&C::Diagnostics) -> Option<[f64; 4]>,
) -> (Rec, Outcome, f64)
where
    C: Controller<10, f64, Command = Forces3>,
    C::Diagnostics: Guidance3,
{
    let n = cfg.samples();
    let mut rec = Rec {
        cols: std::array::from_fn(|_| Vec::with_capacity(n)),
        los: std::array::from_fn(|_| Vec::new()),
    };
    let mut last_theta = x0[4];
    let out = run_steered3(plant, &mut ctrl, x0, a0, cfg, |s: &SteerSample3<'_, C>| {
        let x = s.state;
        let g = s.diagnostics.guidance(u_d);
        let al = s.allocated;
        let a = &al.actuators;
        let p = s.positions;
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        let mut row = [0.0; 50];
        row[0] = s.t;
        row[1..13].copy_from_slice(x.as_slice());
        row[13..31].copy_from_slice(&g);
        let rest = [
            s.demand.tau_u,
            s.demand.tau_q,
            s.demand.tau_r,
            al.achieved.tau_u,
            al.achieved.tau_q,
            al.achieved.tau_r,
            a.rpm,
            a.delta_r,
            a.delta_s,
            p.rpm,
            p.delta_r,
            p.delta_s,
            flag(al.saturated.rpm),
            flag(al.saturated.delta_r),
            flag(al.saturated.delta_s),
            al.tau[1],
            al.tau[2],
            al.tau[3],
            speed(x),
        ];
        row[31..].copy_from_slice(&rest);
        push_row(&mut rec.cols, row);
        if let Some(extra) = los(s.diagnostics) {
            push_row(&mut rec.los, extra);
        }
        last_theta = x[4];
    });
    (rec, out, last_theta)
}

/// Run a 3-D controller (`FuzzyController`, `FsmcController` or
/// `Los3Controller`, designed on the REMUS 100's 5-DOF reduction, see
/// `remus100_do_pan_params`) steering the REMUS 100 through the allocation
/// (tau_u, tau_q, tau_r) -> (rpm, delta_s, delta_r), in Rust (GIL
/// released): a dict of float64 arrays (`COLUMNS_STEERED3`; a LOS run adds
/// `psi_d`, `theta_d` and its two estimates) plus `status`, `message`,
/// `fail_step`. `plant = "six_dof"` integrates the full 6-DOF vehicle (behind
/// `dynamics` if given, from the actuator positions `actuators`),
/// `"reduced"` its Do & Pan-form reduction with the same actuators.
#[pyfunction]
#[pyo3(signature = (vehicle, controller, initial, dt, duration, substeps = 1, *, plant = "six_dof", dynamics = None, actuators = [0.0, 0.0, 0.0]))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_steered3<'py>(
    py: Python<'py>,
    vehicle: PyRef<'py, PyRemus100>,
    controller: &Bound<'py, PyAny>,
    initial: [f64; 12],
    dt: f64,
    duration: f64,
    substeps: u32,
    plant: &str,
    dynamics: Option<PyRef<'py, PyActuatorDynamics>>,
    actuators: [f64; 3],
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = run_config(&initial, dt, duration, substeps)?;
    let v = vehicle.inner;
    let x0 = State6::from(initial);
    if !actuators.iter().all(|a| a.is_finite()) {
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
    // One value per run, moved once: boxing would add an allocation for nothing.
    #[allow(clippy::large_enum_variant)]
    enum C {
        Fuzzy(auv_core::control::AdaptiveFuzzy<Path3>),
        Fsmc(auv_core::control::FuzzySmc<Path3>),
        Los(auv_core::control::Los3<Path3>),
    }
    let (ctrl, u_d) = if let Ok(c) = controller.cast::<PyFuzzy>() {
        let inner = c.borrow().inner.clone();
        let u_d = inner.config().kinematic.u_d;
        (C::Fuzzy(inner), u_d)
    } else if let Ok(c) = controller.cast::<PyFsmc>() {
        let inner = c.borrow().inner.clone();
        let u_d = inner.kinematic().config().u_d;
        (C::Fsmc(inner), u_d)
    } else if let Ok(c) = controller.cast::<PyLos3>() {
        let inner = c.borrow().inner.clone();
        let u_d = inner.config().u_d;
        (C::Los(inner), u_d)
    } else {
        return Err(PyTypeError::new_err(format!(
            "controller: expected FuzzyController, FsmcController or Los3Controller, got {}",
            type_name(controller)
        )));
    };
    let plant = match (plant, dynamics) {
        ("six_dof", None) => {
            check_initial_attitude(&v, &x0)?;
            SteeredPlant3::SixDof(v)
        }
        ("six_dof", Some(d)) => {
            check_initial_attitude(&v, &x0)?;
            let a = Actuated::new(v, d.inner).map_err(config_err)?;
            if let Err(e) = a.check_step(dt / f64::from(substeps.max(1))) {
                return Err(ConfigError::new_err((
                    format!("actuators.{e}"),
                    format!("actuators.{}", e.field()),
                )));
            }
            SteeredPlant3::Actuated(a)
        }
        ("reduced", None) => {
            SteeredPlant3::Reduced(ActuatedDoPan {
                model: remus100_do_pan(&v, u_d).map_err(config_err)?,
                vehicle: v,
            })
        }
        ("reduced", Some(_)) => {
            return Err(ConfigError::new_err((
                "actuators: the reduced plant has static actuators; remove [actuators] or set vehicle.plant = 'six_dof'",
                "actuators",
            )))
        }
        (other, _) => {
            return Err(ConfigError::new_err((
                format!("vehicle.plant = {other:?}: unknown, allowed 'six_dof', 'reduced'"),
                "vehicle.plant",
            )))
        }
    };
    let guidance = if let C::Los(c) = &ctrl {
        Some(los3_estimate_names(c.config().guidance))
    } else {
        None
    };
    let (rec, mut outcome, last_theta) = py.detach(move || match ctrl {
        C::Fuzzy(c) => record(&plant, c, &x0, &a0, &cfg, u_d, |_| None),
        C::Fsmc(c) => record(&plant, c, &x0, &a0, &cfg, u_d, |_| None),
        C::Los(c) => record(&plant, c, &x0, &a0, &cfg, u_d, |d: &Los3Diagnostics| {
            let g = &d.signals;
            Some([g.psi_d, g.theta_d, d.estimates[0], d.estimates[1]])
        }),
    });
    name_pitch_limit(&v, &mut outcome, last_theta);
    let d = run_dict(py, &COLUMNS_STEERED3, rec.cols, &outcome)?;
    if let Some(names) = guidance {
        let [psi_d, theta_d, e0, e1] = rec.los;
        d.set_item("psi_d", PyArray1::from_vec(py, psi_d))?;
        d.set_item("theta_d", PyArray1::from_vec(py, theta_d))?;
        d.set_item(names[0], PyArray1::from_vec(py, e0))?;
        d.set_item(names[1], PyArray1::from_vec(py, e1))?;
    }
    Ok(d)
}

/// The Do & Pan-form design model of the REMUS 100 at the design speed
/// `design_speed` (m/s): its 5-DOF reduction with the actuators' limits at
/// that speed, the parameters a 3-D controller designs on.
#[pyfunction]
pub fn remus100_do_pan_params<'py>(
    py: Python<'py>,
    vehicle: PyRef<'py, PyRemus100>,
    design_speed: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let m = remus100_do_pan(&vehicle.inner, design_speed).map_err(config_err)?;
    crate::three::params_dict(py, m.params())
}

/// Register the 3-D steered run.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate_steered3, m)?)?;
    m.add_function(wrap_pyfunction!(remus100_do_pan_params, m)?)?;
    m.add("COLUMNS_STEERED3", COLUMNS_STEERED3.to_vec())?;
    Ok(())
}
