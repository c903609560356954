//! Actuator dynamics in front of the 6-DOF vehicle: conversion only (the
//! mathematics is `auv_core::model::actuators`).

use crate::six::{
    check_initial_attitude, columns_6dof, name_pitch_limit, speed, PyOpenLoop, PyRemus100,
    COLUMNS_6DOF,
};
use crate::{config_err, push_row, reduce, run_config, run_dict, ConfigError};
use auv_core::model::{Actuated, ActuatorDynamics, Actuators, State15, State6};
use auv_core::sim::run;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// First-order lags (s, 0: none) and rate limits (rpm/s, rad/s; inf: none)
/// of the propeller and the fins.
#[pyclass(name = "ActuatorDynamics", module = "auvpath._core", frozen)]
#[derive(Clone)]
pub struct PyActuatorDynamics {
    pub inner: ActuatorDynamics,
}

#[pymethods]
impl PyActuatorDynamics {
    #[new]
    #[pyo3(signature = (rpm_time_constant = 0.0, rpm_rate_limit = f64::INFINITY, fin_time_constant = 0.0, fin_rate_limit = f64::INFINITY))]
    fn new(
        rpm_time_constant: f64,
        rpm_rate_limit: f64,
        fin_time_constant: f64,
        fin_rate_limit: f64,
    ) -> PyResult<Self> {
        let inner = ActuatorDynamics::new(ActuatorDynamics {
            rpm_time_constant,
            rpm_rate_limit,
            fin_time_constant,
            fin_rate_limit,
        })
        .map_err(config_err)?;
        Ok(PyActuatorDynamics { inner })
    }

    /// Pickles as the constructor call.
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        let d = self.inner;
        let (rpm_time_constant, rpm_rate_limit) = (d.rpm_time_constant, d.rpm_rate_limit);
        let (fin_time_constant, fin_rate_limit) = (d.fin_time_constant, d.fin_rate_limit);
        let r = crate::rebuild!(
            py,
            Self,
            (),
            {
                rpm_time_constant,
                rpm_rate_limit,
                fin_time_constant,
                fin_rate_limit
            }
        );
        reduce(py, &r)
    }

    /// Equal: the same dynamics.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        crate::same_inner(self, other, |o: &Self| &o.inner)
    }

    /// ConfigError when the RK4 step `h` = dt/substeps exceeds a nonzero time constant.
    fn check_step(&self, h: f64) -> PyResult<()> {
        self.inner.check_step(h).map_err(config_err)
    }

    /// True when every channel is static.
    #[getter]
    fn is_off(&self) -> bool {
        self.inner.is_off()
    }
}

/// The columns of a 6-DOF run with actuator dynamics: [`COLUMNS_6DOF`]
/// (`*_applied` are the actuator states) plus the applied propeller and fin
/// forces in body axes (N, N m).
pub const COLUMNS_6DOF_ACTUATED: [&str; 26] = columns_6dof![
    "rpm",
    "delta_r",
    "delta_s",
    "rpm_applied",
    "delta_r_applied",
    "delta_s_applied",
    "speed",
    "tau_X",
    "tau_Y",
    "tau_Z",
    "tau_K",
    "tau_M",
    "tau_N",
];

/// Run a 6-DOF open-loop scenario with actuator dynamics in Rust (GIL
/// released): a dict of float64 arrays (`COLUMNS_6DOF_ACTUATED`) plus
/// `status`, `message`, `fail_step`. `actuators` is the initial actuator
/// position (rpm, delta_r, delta_s), clamped to the limits.
#[pyfunction]
#[pyo3(signature = (plant, dynamics, controller, initial, actuators, dt, duration, substeps = 1))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_6dof_actuated<'py>(
    py: Python<'py>,
    plant: PyRef<'py, PyRemus100>,
    dynamics: PyRef<'py, PyActuatorDynamics>,
    controller: PyRef<'py, PyOpenLoop>,
    initial: [f64; 12],
    actuators: [f64; 3],
    dt: f64,
    duration: f64,
    substeps: u32,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = run_config(&initial, dt, duration, substeps)?;
    let p = Actuated::new(plant.inner, dynamics.inner).map_err(config_err)?;
    if let Err(e) = p.check_step(dt / f64::from(substeps.max(1))) {
        return Err(ConfigError::new_err((
            format!("actuators.{e}"),
            format!("actuators.{}", e.field()),
        )));
    }
    if !actuators.iter().all(|v| v.is_finite()) {
        return Err(ConfigError::new_err((
            "actuators.initial: must be finite",
            "actuators.initial",
        )));
    }
    let x12 = State6::from(initial);
    check_initial_attitude(p.vehicle(), &x12)?;
    let a0 = Actuators {
        rpm: actuators[0],
        delta_r: actuators[1],
        delta_s: actuators[2],
    };
    let x0: State15 = p.initial(&x12, &a0);
    let mut ctrl = controller.inner.clone();
    let n = cfg.samples();
    let (cols, mut outcome, last) = py.detach(move || {
        let mut cols: [Vec<f64>; 26] = std::array::from_fn(|_| Vec::with_capacity(n));
        let mut last = x0;
        let out = run(&p, &mut ctrl, &x0, &cfg, |s| {
            let x = s.state;
            // The recorded sample is the state the command acts on: the
            // static channels take the command at once (Plant::hold).
            let mut xh = *x;
            auv_core::model::Plant::hold(&p, &mut xh, s.command);
            let a = Actuated::positions(&xh);
            let c = s.command;
            let tau = p.forces(&xh);
            let speed = speed(x);
            let row = [
                s.t, x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9], x[10], x[11],
                c.rpm, c.delta_r, c.delta_s, a.rpm, a.delta_r, a.delta_s, speed, tau[0], tau[1],
                tau[2], tau[3], tau[4], tau[5],
            ];
            push_row(&mut cols, row);
            last = *x;
        });
        (cols, out, last)
    });
    name_pitch_limit(p.vehicle(), &mut outcome, last[4]);
    run_dict(py, &COLUMNS_6DOF_ACTUATED, cols, &outcome)
}

/// Register the actuator classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    debug_assert_eq!(COLUMNS_6DOF_ACTUATED[..20], COLUMNS_6DOF[..]);
    m.add_class::<PyActuatorDynamics>()?;
    m.add_function(wrap_pyfunction!(simulate_6dof_actuated, m)?)?;
    m.add("COLUMNS_6DOF_ACTUATED", COLUMNS_6DOF_ACTUATED.to_vec())?;
    Ok(())
}
