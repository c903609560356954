//! `auvpath._core`: the Python bindings of `auv-core`.
//!
//! Conversion only, no mathematics: arguments are copied into `auv-core`
//! values, core errors are mapped to the exception classes of
//! `auvpath.errors`, and `simulate_2d` runs the whole fixed-rate loop in Rust
//! with the GIL released, writing into buffers allocated once.

use auv_core::control::{Backstepping, Controller, Diagnostics2, Gains2, Kinematic};
use auv_core::model::{Forces2, Infante, InfanteParams, KinematicCommand, KinematicInfante, Plant};
use auv_core::path::{Circle, Frame2, Line, Path, Path2, Polynomial, Spline2};
use auv_core::sim::{run, Outcome, SimConfig};
use auv_core::{Error, RunError};
use nalgebra::Vector6;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};

pyo3::import_exception!(auvpath.errors, ConfigError);
pyo3::import_exception!(auvpath.errors, SimulationError);

/// A construction error as `ConfigError(message, key)`.
fn config_err(e: Error) -> PyErr {
    ConfigError::new_err((e.to_string(), e.field()))
}

/// The status name of a run-time error (the `status` of a failed run).
fn status_name(e: &RunError) -> &'static str {
    match e {
        RunError::NonFiniteState => "non_finite_state",
        RunError::NonFiniteCommand => "non_finite_command",
        RunError::SpeedTooLow { .. } => "speed_too_low",
        RunError::SingularDenominator { .. } => "singular_denominator",
        RunError::PathNotRegular { .. } => "path_not_regular",
        RunError::PitchLimit { .. } => "pitch_limit",
        _ => "failed",
    }
}

fn run_err(e: RunError) -> PyErr {
    SimulationError::new_err((e.to_string(), status_name(&e)))
}

/// Extract a float, rejecting `bool` (which Python would silently accept as 0/1).
fn float_arg(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<f64> {
    if obj.is_instance_of::<PyBool>() {
        return Err(ConfigError::new_err((
            format!("{key}: expected a number, got bool"),
            key.to_string(),
        )));
    }
    obj.extract::<f64>().map_err(|_| {
        ConfigError::new_err((
            format!("{key}: expected a number, got {}", type_name(obj)),
            key.to_string(),
        ))
    })
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

fn check_dt(dt: f64) -> PyResult<()> {
    if dt > 0.0 && dt.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::new_err((
            format!("dt = {dt}: out of range, allowed (0, inf)"),
            "dt",
        )))
    }
}

fn finite_state(x: &[f64; 6]) -> PyResult<()> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(run_err(RunError::NonFiniteState))
    }
}

// ---------------------------------------------------------------- plant

/// The 2-D Infante AUV model (SPEC §1). Keyword arguments override the
/// preset parameters (kg, kg m², kg/m …): m, Iz, X_udot, Y_vdot, N_rdot,
/// X_uu, X_vv, Y_v, Y_vv, Y_r, N_v, N_vv, N_r.
#[pyclass(name = "Infante", module = "auvpath._core", frozen)]
#[derive(Clone)]
struct PyInfante {
    inner: Infante,
}

#[pymethods]
impl PyInfante {
    #[new]
    #[pyo3(signature = (**overrides))]
    fn new(overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut values = InfanteParams::INFANTE.to_array();
        if let Some(d) = overrides {
            for (k, v) in d.iter() {
                let key: String = k.extract()?;
                let Some(i) = InfanteParams::NAMES.iter().position(|n| *n == key) else {
                    return Err(ConfigError::new_err((
                        format!(
                            "{key}: unknown vehicle parameter, allowed: {}",
                            InfanteParams::NAMES.join(", ")
                        ),
                        key,
                    )));
                };
                values[i] = float_arg(&v, &key)?;
            }
        }
        let inner = Infante::new(InfanteParams::from_array(values)).map_err(config_err)?;
        Ok(PyInfante { inner })
    }

    /// Parameter names, in order.
    #[classattr]
    #[allow(non_snake_case)]
    fn PARAMETER_NAMES() -> Vec<&'static str> {
        InfanteParams::NAMES.to_vec()
    }

    /// The preset parameters (PARAMETERS.md, Infante).
    #[staticmethod]
    fn defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        params_dict(py, &InfanteParams::INFANTE)
    }

    /// All 13 parameters of this model.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        params_dict(py, self.inner.params())
    }

    /// q1 = Y_v/m_v.
    #[getter]
    fn q1(&self) -> f64 {
        self.inner.q1()
    }
    /// q2 = Y_v|v|/m_v.
    #[getter]
    fn q2(&self) -> f64 {
        self.inner.q2()
    }
    /// q3 = m_ur/m_v.
    #[getter]
    fn q3(&self) -> f64 {
        self.inner.q3()
    }
    /// Derived masses (m_u, m_v, m_r, m_ur).
    #[getter]
    fn masses(&self) -> (f64, f64, f64, f64) {
        (
            self.inner.m_u,
            self.inner.m_v,
            self.inner.m_r,
            self.inner.m_ur,
        )
    }

    /// ẋ for state (x, y, psi, u, v, r) and command (F, Gamma).
    fn derivative(&self, state: [f64; 6], command: [f64; 2]) -> PyResult<[f64; 6]> {
        finite_state(&state)?;
        let d = self.inner.derivative(
            0.0,
            &Vector6::from(state),
            &Forces2 {
                f: command[0],
                gamma: command[1],
            },
        );
        Ok(d.into())
    }

    /// One control period: `substeps` RK4 steps over `dt` with the command held.
    #[pyo3(signature = (state, command, dt, substeps = 1))]
    fn step(
        &self,
        state: [f64; 6],
        command: [f64; 2],
        dt: f64,
        substeps: u32,
    ) -> PyResult<[f64; 6]> {
        check_dt(dt)?;
        finite_state(&state)?;
        if substeps == 0 {
            return Err(ConfigError::new_err((
                "substeps = 0: out of range, allowed integer >= 1",
                "substeps",
            )));
        }
        let cmd = Forces2 {
            f: command[0],
            gamma: command[1],
        };
        let x = self
            .inner
            .step(0.0, &Vector6::from(state), &cmd, dt, substeps);
        let out: [f64; 6] = x.into();
        finite_state(&out)?;
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!("Infante(q3={:.4})", self.inner.q3())
    }
}

fn params_dict<'py>(py: Python<'py>, p: &InfanteParams) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in InfanteParams::NAMES.iter().zip(p.to_array()) {
        d.set_item(k, v)?;
    }
    Ok(d)
}

// ---------------------------------------------------------------- paths

/// Base class of the planar paths. `mu` is the path's own parameter.
#[pyclass(name = "Path", module = "auvpath._core", subclass, frozen)]
struct PyPath {
    inner: Path2,
}

#[pymethods]
impl PyPath {
    /// (P, P′, P″, P‴) at `mu`, each an (x, y) tuple.
    #[allow(clippy::type_complexity)]
    fn point(&self, mu: f64) -> ([f64; 2], [f64; 2], [f64; 2], [f64; 2]) {
        let p = self.inner.point(mu);
        (p.p.into(), p.d1.into(), p.d2.into(), p.d3.into())
    }

    /// Serret–Frenet frame at `mu`: dict(x, y, psi_f, cc, gc, speed).
    fn frame<'py>(&self, py: Python<'py>, mu: f64) -> PyResult<Bound<'py, PyDict>> {
        let f = Frame2::from_point(&self.inner.point(mu))
            .ok_or_else(|| run_err(RunError::PathNotRegular { mu }))?;
        let d = PyDict::new(py);
        d.set_item("x", f.p[0])?;
        d.set_item("y", f.p[1])?;
        d.set_item("psi_f", f.psi_f)?;
        d.set_item("cc", f.cc)?;
        d.set_item("gc", f.gc)?;
        d.set_item("speed", f.speed)?;
        Ok(d)
    }

    /// Positions P(μ) at every μ of a 1-D array: an (N, 2) float64 array.
    fn sample<'py>(
        &self,
        py: Python<'py>,
        mu: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mu = mu.as_slice()?;
        let mut out = Vec::with_capacity(mu.len());
        for &m in mu {
            let p = self.inner.point(m).p;
            out.push(vec![p[0], p[1]]);
        }
        Ok(PyArray2::from_vec2(py, &out)?)
    }
}

/// Straight line through `start` with `heading` (rad); μ = arc length from `start`.
#[pyclass(name = "Line", module = "auvpath._core", extends = PyPath, frozen)]
struct PyLine;

#[pymethods]
impl PyLine {
    #[new]
    fn new(start: [f64; 2], heading: f64) -> PyResult<(Self, PyPath)> {
        let p = Line::new(start, heading).map_err(config_err)?;
        Ok((PyLine, PyPath { inner: p.into() }))
    }
}

/// Circle about `center` with `radius` (m); μ = arc length from center + R·(1, 0),
/// counter-clockwise unless `clockwise`.
#[pyclass(name = "Circle", module = "auvpath._core", extends = PyPath, frozen)]
struct PyCircle;

#[pymethods]
impl PyCircle {
    #[new]
    #[pyo3(signature = (center, radius, clockwise = false))]
    fn new(center: [f64; 2], radius: f64, clockwise: bool) -> PyResult<(Self, PyPath)> {
        let p = Circle::new(center, radius, clockwise).map_err(config_err)?;
        Ok((PyCircle, PyPath { inner: p.into() }))
    }
}

/// Polynomial path x(μ) = Σ x[i] μⁱ, y(μ) = Σ y[i] μⁱ.
#[pyclass(name = "Polynomial", module = "auvpath._core", extends = PyPath, frozen)]
struct PyPolynomial;

#[pymethods]
impl PyPolynomial {
    #[new]
    fn new(x: Vec<f64>, y: Vec<f64>) -> PyResult<(Self, PyPath)> {
        let p = Polynomial::new(&x, &y).map_err(config_err)?;
        Ok((PyPolynomial, PyPath { inner: p.into() }))
    }
}

/// Quintic C⁴ spline through waypoints; μ = cumulative chord length
/// (μ at waypoint i = Σ of the distances between the preceding waypoints).
#[pyclass(name = "Waypoints", module = "auvpath._core", extends = PyPath, frozen)]
struct PyWaypoints {
    knots: Vec<f64>,
}

#[pymethods]
impl PyWaypoints {
    #[new]
    fn new(points: Vec<[f64; 2]>) -> PyResult<(Self, PyPath)> {
        let s = Spline2::new(&points).map_err(config_err)?;
        let knots = s.knots().to_vec();
        Ok((PyWaypoints { knots }, PyPath { inner: s.into() }))
    }

    /// μ at each waypoint.
    #[getter]
    fn knots(&self) -> Vec<f64> {
        self.knots.clone()
    }
}

// ---------------------------------------------------------------- controllers

#[allow(clippy::too_many_arguments)]
fn gains(
    u_d: f64,
    k1: f64,
    k2: f64,
    k3: f64,
    k4: f64,
    k5: f64,
    k_delta: f64,
    psi_a: f64,
) -> Gains2 {
    Gains2 {
        u_d,
        k1,
        k2,
        k3,
        k4,
        k5,
        k_delta,
        psi_a,
    }
}

fn diagnostics_dict<'py>(py: Python<'py>, d: &Diagnostics2) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("mu", d.mu)?;
    out.set_item("s1", d.s1)?;
    out.set_item("y1", d.y1)?;
    out.set_item("psi_e", d.psi_e)?;
    out.set_item("delta", d.delta)?;
    out.set_item("eps", d.eps)?;
    out.set_item("V", d.lyapunov)?;
    out.set_item("sdot", d.sdot)?;
    out.set_item("vt", d.vt)?;
    out.set_item("denominator", d.denominator)?;
    out.set_item("psi_wraps", d.psi_wraps)?;
    Ok(out)
}

/// Kinematic controller (LS07 Prop. 1): `step(state, dt) -> (u_cmd, r_cmd)`.
#[pyclass(name = "KinematicController", module = "auvpath._core")]
#[derive(Clone)]
struct PyKinematic {
    inner: Kinematic<Path2>,
    last: Diagnostics2,
}

#[pymethods]
impl PyKinematic {
    #[new]
    #[pyo3(signature = (model, path, *, u_d = 1.0, k1 = 1.0, k2 = 1.0, k_delta = 1.0, psi_a = std::f64::consts::FRAC_PI_4, mu0 = 0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: PyRef<'_, PyInfante>,
        path: PyRef<'_, PyPath>,
        u_d: f64,
        k1: f64,
        k2: f64,
        k_delta: f64,
        psi_a: f64,
        mu0: f64,
    ) -> PyResult<Self> {
        let g = gains(u_d, k1, k2, 1.0, 1.0, 1.0, k_delta, psi_a);
        let inner = Kinematic::new(model.inner, path.inner.clone(), g, mu0).map_err(config_err)?;
        Ok(PyKinematic {
            inner,
            last: Diagnostics2::default(),
        })
    }

    /// One tick: the command (u, r) at `state`; advances μ by `dt`.
    fn step(&mut self, state: [f64; 6], dt: f64) -> PyResult<(f64, f64)> {
        check_dt(dt)?;
        let (c, d) = self
            .inner
            .step(&Vector6::from(state), dt)
            .map_err(run_err)?;
        self.last = d;
        Ok((c.u, c.r))
    }

    /// Diagnostics of the last tick.
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        diagnostics_dict(py, &self.last)
    }

    /// The current virtual-target parameter μ.
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.mu()
    }

    /// Restore μ0.
    fn reset(&mut self) {
        self.inner.reset();
        self.last = Diagnostics2::default();
    }
}

/// Dynamic backstepping controller (LS07 Prop. 2): `step(state, dt) -> (F, Gamma)`.
#[pyclass(name = "DynamicController", module = "auvpath._core")]
#[derive(Clone)]
struct PyDynamic {
    inner: Backstepping<Path2>,
    last: Diagnostics2,
}

#[pymethods]
impl PyDynamic {
    #[new]
    #[pyo3(signature = (model, path, *, u_d = 1.0, k1 = 1.0, k2 = 1.0, k3 = 1.0, k4 = 1.0, k5 = 1.0, k_delta = 1.0, psi_a = std::f64::consts::FRAC_PI_4, mu0 = 0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: PyRef<'_, PyInfante>,
        path: PyRef<'_, PyPath>,
        u_d: f64,
        k1: f64,
        k2: f64,
        k3: f64,
        k4: f64,
        k5: f64,
        k_delta: f64,
        psi_a: f64,
        mu0: f64,
    ) -> PyResult<Self> {
        let g = gains(u_d, k1, k2, k3, k4, k5, k_delta, psi_a);
        let inner =
            Backstepping::new(model.inner, path.inner.clone(), g, mu0).map_err(config_err)?;
        Ok(PyDynamic {
            inner,
            last: Diagnostics2::default(),
        })
    }

    /// One tick: the command (F, Gamma) at `state`; advances μ by `dt`.
    fn step(&mut self, state: [f64; 6], dt: f64) -> PyResult<(f64, f64)> {
        check_dt(dt)?;
        let (c, d) = self
            .inner
            .step(&Vector6::from(state), dt)
            .map_err(run_err)?;
        self.last = d;
        Ok((c.f, c.gamma))
    }

    /// Diagnostics of the last tick.
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        diagnostics_dict(py, &self.last)
    }

    /// The current virtual-target parameter μ.
    #[getter]
    fn mu(&self) -> f64 {
        self.inner.mu()
    }

    /// Restore μ0.
    fn reset(&mut self) {
        self.inner.reset();
        self.last = Diagnostics2::default();
    }
}

// ---------------------------------------------------------------- whole run

/// The recorded channels of a 2-D run, each allocated once.
struct Record2 {
    cols: [Vec<f64>; 18],
}

const COLUMNS_2D: [&str; 18] = [
    "t",
    "x",
    "y",
    "psi",
    "u",
    "v",
    "r",
    "mu",
    "s1",
    "y1",
    "psi_e",
    "delta",
    "F",
    "Gamma",
    "eps",
    "V",
    "vt",
    "denominator",
];

impl Record2 {
    fn new(n: usize) -> Self {
        Record2 {
            cols: std::array::from_fn(|_| Vec::with_capacity(n)),
        }
    }
    #[inline]
    fn push(&mut self, t: f64, x: &Vector6<f64>, f: f64, gamma: f64, d: &Diagnostics2) {
        let row = [
            t,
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
            f,
            gamma,
            d.eps,
            d.lyapunov,
            d.vt,
            d.denominator,
        ];
        for (c, v) in self.cols.iter_mut().zip(row) {
            c.push(v);
        }
    }
}

/// Run a whole scenario in Rust (GIL released) and return a dict of float64
/// arrays plus `status`, `message`, `fail_step` (see the stub file for keys).
/// The plant and controller passed in are not modified.
#[pyfunction]
#[pyo3(signature = (plant, controller, initial, dt, duration, substeps = 1))]
fn simulate_2d<'py>(
    py: Python<'py>,
    plant: PyRef<'py, PyInfante>,
    controller: &Bound<'py, PyAny>,
    initial: [f64; 6],
    dt: f64,
    duration: f64,
    substeps: u32,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = SimConfig::new(dt, duration, substeps).map_err(config_err)?;
    if !initial.iter().all(|v| v.is_finite()) {
        return Err(ConfigError::new_err((
            "initial: state must be finite",
            "initial",
        )));
    }
    let x0 = Vector6::from(initial);
    let n = cfg.samples();
    let plant = plant.inner;
    let (rec, outcome): (Record2, Outcome) = if let Ok(c) = controller.cast::<PyDynamic>() {
        let mut ctrl = c.borrow().inner.clone();
        py.detach(move || {
            let mut rec = Record2::new(n);
            let out = run(&plant, &mut ctrl, &x0, &cfg, |s| {
                rec.push(s.t, s.state, s.command.f, s.command.gamma, s.diagnostics)
            });
            (rec, out)
        })
    } else if let Ok(c) = controller.cast::<PyKinematic>() {
        let mut ctrl = c.borrow().inner.clone();
        let kplant = KinematicInfante(plant);
        py.detach(move || {
            let mut rec = Record2::new(n);
            let out = run(
                &kplant,
                &mut ctrl,
                &x0,
                &cfg,
                |s: &auv_core::sim::Sample<'_, 6, Kinematic<Path2>>| {
                    let _: &KinematicCommand = s.command;
                    rec.push(s.t, s.state, 0.0, 0.0, s.diagnostics)
                },
            );
            (rec, out)
        })
    } else {
        return Err(PyTypeError::new_err(format!(
            "controller: expected KinematicController or DynamicController, got {}",
            type_name(controller)
        )));
    };
    let d = PyDict::new(py);
    for (name, col) in COLUMNS_2D.iter().zip(rec.cols) {
        d.set_item(name, PyArray1::from_vec(py, col))?;
    }
    match outcome.failure {
        None => {
            d.set_item("status", "ok")?;
            d.set_item("message", "")?;
            d.set_item("fail_step", py.None())?;
        }
        Some(f) => {
            d.set_item("status", status_name(&f.error))?;
            d.set_item(
                "message",
                format!("step {} (t = {} s): {}", f.step, f.t, f.error),
            )?;
            d.set_item("fail_step", f.step)?;
        }
    }
    Ok(d)
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyInfante>()?;
    m.add_class::<PyPath>()?;
    m.add_class::<PyLine>()?;
    m.add_class::<PyCircle>()?;
    m.add_class::<PyPolynomial>()?;
    m.add_class::<PyWaypoints>()?;
    m.add_class::<PyKinematic>()?;
    m.add_class::<PyDynamic>()?;
    m.add_function(wrap_pyfunction!(simulate_2d, m)?)?;
    m.add("COLUMNS_2D", COLUMNS_2D.to_vec())?;
    Ok(())
}
