//! The 6-DOF REMUS 100 with its actuators and the open-loop controller:
//! conversion only (the mathematics is `auv_core::model::{six_dof, remus100}`).

use crate::{
    config_err, partial, plant_derivative, plant_step, reduce, run_config, run_dict, ConfigError,
    Rebuild,
};
use auv_core::control::{OpenLoop, Schedule};
use auv_core::model::{Actuators, Remus100, Remus100Params, State6};
use auv_core::sim::run;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::IntoPyObjectExt;

fn actuators(c: [f64; 3]) -> Actuators {
    Actuators {
        rpm: c[0],
        delta_r: c[1],
        delta_s: c[2],
    }
}

/// The REMUS 100 of MSS `remus100.m` (6-DOF, propeller, rudder, stern
/// planes) in a constant NED current (m/s). State
/// `[x, y, z, phi, theta, psi, u, v, w, p, q, r]`, command `[rpm, delta_r, delta_s]`.
#[pyclass(name = "Remus100", module = "auvpath._core", frozen)]
#[derive(Clone)]
pub struct PyRemus100 {
    pub inner: Remus100,
}

#[pymethods]
impl PyRemus100 {
    #[new]
    #[pyo3(signature = (current = [0.0, 0.0, 0.0]))]
    fn new(current: [f64; 3]) -> PyResult<Self> {
        let inner = Remus100::new(Remus100Params::mss(), Vector3::from(current))
            .map_err(|e| ConfigError::new_err((e.to_string(), "vehicle.current")))?;
        Ok(PyRemus100 { inner })
    }

    /// Pickles as the constructor call.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, pyo3::types::PyTuple>)> {
        let c = self.inner.current;
        let current = [c[0], c[1], c[2]];
        let r = crate::rebuild!(py, Self, (), { current });
        reduce(py, &r)
    }

    /// Equal: the same vehicle in the same current.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Self>()
            .map(|o| o.get().inner == self.inner)
            .unwrap_or(false)
    }

    /// The mass matrix M = M_RB + M_A (6×6, row-major).
    fn mass_matrix(&self) -> [[f64; 6]; 6] {
        let m = self.inner.body().mass_matrix();
        core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
    }

    /// The limits (rpm_max, delta_max in rad).
    fn limits(&self) -> (f64, f64) {
        (self.inner.propeller().rpm_max, self.inner.fins().delta_max)
    }

    /// The applied (saturated) command.
    fn applied(&self, command: [f64; 3]) -> (f64, f64, f64) {
        let a = self.inner.applied(&actuators(command));
        (a.rpm, a.delta_r, a.delta_s)
    }

    /// ẋ at `state` under `command`.
    #[pyo3(signature = (state, command, t = 0.0))]
    fn derivative(&self, state: [f64; 12], command: [f64; 3], t: f64) -> PyResult<[f64; 12]> {
        plant_derivative(&self.inner, t, state, &actuators(command))
    }

    /// One control period: `substeps` RK4 steps over `dt`, command held.
    #[pyo3(signature = (state, command, dt, t = 0.0, substeps = 1))]
    fn step(
        &self,
        state: [f64; 12],
        command: [f64; 3],
        dt: f64,
        t: f64,
        substeps: u32,
    ) -> PyResult<[f64; 12]> {
        plant_step(&self.inner, t, state, &actuators(command), dt, substeps)
    }
}

/// Open-loop actuator commands: constant, or a time series interpolated
/// linearly (`t` in s, `values` rows `[rpm, delta_r, delta_s]`, rad).
#[pyclass(name = "OpenLoop", module = "auvpath._core", frozen)]
#[derive(Clone)]
pub struct PyOpenLoop {
    pub inner: OpenLoop,
    /// The static constructor call that made it (for pickling).
    rebuild: Rebuild,
}

#[pymethods]
impl PyOpenLoop {
    /// A constant command.
    #[staticmethod]
    fn constant(py: Python<'_>, rpm: f64, delta_r: f64, delta_s: f64) -> PyResult<Self> {
        let s = Schedule::constant(actuators([rpm, delta_r, delta_s])).map_err(config_err)?;
        let args = vec![
            rpm.into_bound_py_any(py)?,
            delta_r.into_bound_py_any(py)?,
            delta_s.into_bound_py_any(py)?,
        ];
        let ctor = py.get_type::<Self>().getattr("constant")?;
        let rebuild = partial(&ctor, args, &PyDict::new(py))?;
        Ok(PyOpenLoop {
            inner: OpenLoop::new(s),
            rebuild,
        })
    }

    /// A time series.
    #[staticmethod]
    fn series(py: Python<'_>, t: Vec<f64>, values: Vec<[f64; 3]>) -> PyResult<Self> {
        let s = Schedule::series(&t, &values).map_err(config_err)?;
        let args = vec![t.into_bound_py_any(py)?, values.into_bound_py_any(py)?];
        let ctor = py.get_type::<Self>().getattr("series")?;
        let rebuild = partial(&ctor, args, &PyDict::new(py))?;
        Ok(PyOpenLoop {
            inner: OpenLoop::new(s),
            rebuild,
        })
    }

    /// Pickles as the static constructor call.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, pyo3::types::PyTuple>)> {
        reduce(py, &self.rebuild)
    }

    /// Equal: the same schedule.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Self>()
            .map(|o| o.get().inner == self.inner)
            .unwrap_or(false)
    }

    /// The command at time `t`.
    fn command(&self, t: f64) -> (f64, f64, f64) {
        let a = self.inner.schedule().eval(t);
        (a.rpm, a.delta_r, a.delta_s)
    }
}

/// The columns of a 6-DOF open-loop run, in order.
pub const COLUMNS_6DOF: [&str; 20] = [
    "t",
    "x",
    "y",
    "z",
    "phi",
    "theta",
    "psi",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "rpm",
    "delta_r",
    "delta_s",
    "rpm_applied",
    "delta_r_applied",
    "delta_s_applied",
    "speed",
];

/// Run a 6-DOF open-loop scenario in Rust (GIL released): a dict of float64
/// arrays (`COLUMNS_6DOF`) plus `status`, `message`, `fail_step`. A step
/// beyond the pitch limit ends the run with status `pitch_beyond_limit`.
#[pyfunction]
#[pyo3(signature = (plant, controller, initial, dt, duration, substeps = 1))]
pub fn simulate_6dof<'py>(
    py: Python<'py>,
    plant: PyRef<'py, PyRemus100>,
    controller: PyRef<'py, PyOpenLoop>,
    initial: [f64; 12],
    dt: f64,
    duration: f64,
    substeps: u32,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = run_config(&initial, dt, duration, substeps)?;
    let p = plant.inner;
    if let Err(e) = p.body().check_attitude(&State6::from(initial)) {
        return Err(ConfigError::new_err((
            format!("initial.theta: {e}; allowed |theta| < max_pitch (85 deg)"),
            "initial.theta",
        )));
    }
    let mut ctrl = controller.inner.clone();
    let n = cfg.samples();
    let x0 = State6::from(initial);
    let (cols, mut outcome, last) = py.detach(move || {
        let mut cols: [Vec<f64>; 20] = std::array::from_fn(|_| Vec::with_capacity(n));
        let mut last = x0;
        let out = run(&p, &mut ctrl, &x0, &cfg, |s| {
            let x = s.state;
            let a = p.applied(s.command);
            let c = s.command;
            let speed = (x[6] * x[6] + x[7] * x[7] + x[8] * x[8]).sqrt();
            let row = [
                s.t, x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9], x[10], x[11],
                c.rpm, c.delta_r, c.delta_s, a.rpm, a.delta_r, a.delta_s, speed,
            ];
            for (col, v) in cols.iter_mut().zip(row) {
                col.push(v);
            }
            last = *x;
        });
        (cols, out, last)
    });
    // The plant's derivative is NaN beyond the pitch limit: name the cause.
    if let Some(f) = outcome.failure.as_mut() {
        if f.error == auv_core::RunError::NonFiniteState {
            // (the last finite sample within 0.2 rad of the limit)
            if last[4].abs() > p.body().params().max_pitch - 0.2 {
                f.error = auv_core::RunError::PitchLimit { theta: last[4] };
            }
        }
    }
    run_dict(py, &COLUMNS_6DOF, cols, &outcome)
}

/// Register the 6-DOF classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRemus100>()?;
    m.add_class::<PyOpenLoop>()?;
    m.add_function(wrap_pyfunction!(simulate_6dof, m)?)?;
    m.add("COLUMNS_6DOF", COLUMNS_6DOF.to_vec())?;
    Ok(())
}
