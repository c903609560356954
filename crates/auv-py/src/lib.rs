//! `auvpath._core`: the Python bindings of `auv-core`.
//!
//! Conversion only, no mathematics: arguments are copied into `auv-core`
//! values, core errors are mapped to the exception classes of
//! `auvpath.errors`, and `simulate_2d` runs the whole fixed-rate loop in Rust
//! with the GIL released, writing into buffers allocated once.

use auv_core::control::robust::{DEFAULT_LAMBDA_D, DEFAULT_LAMBDA_P, LJ08_Q_BOUNDS};
use auv_core::control::{
    Backstepping, Controller, Diagnostics2, Gains2, Kinematic, Los, LosConfig, LosDiagnostics,
    LosGuidance, Projection, Q3Rule, Robust, RobustConfig, Variant, VelocityRef,
};
use auv_core::metrics::{Online2, Tick2};
use auv_core::model::{
    Current2, Forces2, InCurrent, Infante, InfanteParams, InfanteRich, KinematicCommand,
    KinematicInfante, Plant, RichTerms, VelocitySeries,
};
use auv_core::path::{Circle, Frame2, Line, Path, Path2, Polynomial, Spline2};
use auv_core::sim::{run, Outcome, SimConfig};
use auv_core::{Error, RunError};
use nalgebra::{SVector, Vector6};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};
use pyo3::IntoPyObjectExt;
use std::sync::Arc;

mod actuated;
mod batch;
mod metrics;
mod presets;
mod realistic;
mod six;
mod steer;
mod steer3;
mod three;

pyo3::import_exception!(auvpath.errors, ConfigError);
pyo3::import_exception!(auvpath.errors, SimulationError);

/// One tick of a step-level controller: checks `dt`, maps a run-time error
/// to `SimulationError`, keeps the diagnostics for the `diagnostics` getter.
pub(crate) fn tick<const N: usize, C: Controller<N>>(
    c: &mut C,
    last: &mut C::Diagnostics,
    x: &nalgebra::SVector<f64, N>,
    dt: f64,
) -> PyResult<C::Command> {
    check_dt(dt)?;
    let (cmd, d) = c.step(x, dt).map_err(run_err)?;
    *last = d;
    Ok(cmd)
}

/// How an object was built: `functools.partial(cls, *args, **kwargs)` of
/// its constructor's arguments, which `__reduce__` returns so that the
/// object pickles (and crosses to a process pool, Dask or Ray).
pub(crate) type Rebuild = Arc<Py<PyAny>>;

/// `functools.partial(callable, *args, **kwargs)`.
pub(crate) fn partial(
    callable: &Bound<'_, PyAny>,
    args: Vec<Bound<'_, PyAny>>,
    kwargs: &Bound<'_, PyDict>,
) -> PyResult<Rebuild> {
    let py = callable.py();
    let mut all = vec![callable.clone()];
    all.extend(args);
    let tuple = pyo3::types::PyTuple::new(py, all)?;
    let p = py
        .import("functools")?
        .getattr("partial")?
        .call(tuple, Some(kwargs))?;
    Ok(Arc::new(p.unbind()))
}

/// `rebuild!(py, Class, (positional, ...), {keyword, ...})`: the
/// [`Rebuild`] of a constructor call, from the `#[new]` arguments by name
/// (evaluated before the body consumes them).
macro_rules! rebuild {
    ($py:expr, $cls:ty, ($($a:expr),*), {$($k:ident),*}) => {{
        let kw = pyo3::types::PyDict::new($py);
        $( kw.set_item(stringify!($k), &$k)?; )*
        let args: Vec<Bound<'_, PyAny>> = vec![$( pyo3::IntoPyObjectExt::into_bound_py_any(&$a, $py)? ),*];
        $crate::partial($py.get_type::<$cls>().as_any(), args, &kw)?
    }};
}
pub(crate) use rebuild;

/// What `__reduce__` returns: (callable, arguments).
pub(crate) type Reduced<'py> = PyResult<(Bound<'py, PyAny>, Bound<'py, pyo3::types::PyTuple>)>;

/// `__reduce__` of a rebuildable object: `(partial, ())`.
pub(crate) fn reduce<'py>(py: Python<'py>, r: &Rebuild) -> Reduced<'py> {
    Ok((r.bind(py).clone(), pyo3::types::PyTuple::empty(py)))
}

/// `__eq__` of a frozen class compared by a field: true when `other` is
/// of the same class and its `field` equals `this`'s.
pub(crate) fn same_inner<T, I>(this: &T, other: &Bound<'_, PyAny>, field: impl Fn(&T) -> &I) -> bool
where
    T: pyo3::PyClass<Frozen = pyo3::pyclass::boolean_struct::True> + Sync,
    I: PartialEq,
{
    other
        .cast::<T>()
        .map(|o| field(o.get()) == field(this))
        .unwrap_or(false)
}

/// A construction error as `ConfigError(message, key)`.
pub(crate) fn config_err(e: Error) -> PyErr {
    ConfigError::new_err((e.to_string(), e.field()))
}

/// The status name of a run-time error (the `status` of a failed run).
pub(crate) fn status_name(e: &RunError) -> &'static str {
    match e {
        RunError::NonFiniteState => "non_finite_state",
        RunError::InvalidTimeStep { .. } => "invalid_time_step",
        RunError::NonFiniteCommand => "non_finite_command",
        RunError::NonFiniteEstimate => "non_finite_estimate",
        RunError::SpeedTooLow { .. } => "speed_too_low",
        RunError::SingularDenominator { .. } => "singular_denominator",
        RunError::PathNotRegular { .. } => "path_not_regular",
        RunError::PitchLimit { .. } => "pitch_beyond_limit",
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

pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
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

fn forces2(command: [f64; 2]) -> Forces2 {
    Forces2 {
        f: command[0],
        gamma: command[1],
    }
}

fn check_substeps(substeps: u32) -> PyResult<()> {
    if substeps == 0 {
        return Err(ConfigError::new_err((
            "substeps = 0: out of range, allowed integer >= 1",
            "substeps",
        )));
    }
    Ok(())
}

/// `plant.derivative` of every plant class: a finite state in, ẋ out.
pub(crate) fn plant_derivative<const N: usize, P: Plant<N>>(
    plant: &P,
    t: f64,
    state: [f64; N],
    input: &P::Input,
) -> PyResult<[f64; N]> {
    if !state.iter().all(|v| v.is_finite()) {
        return Err(run_err(RunError::NonFiniteState));
    }
    Ok(plant.derivative(t, &SVector::from(state), input).into())
}

/// `plant.step` of every plant class: one control period from `t`,
/// `substeps` RK4 steps over `dt` with the input held; a non-finite result
/// is a `SimulationError`.
pub(crate) fn plant_step<const N: usize, P: Plant<N>>(
    plant: &P,
    t: f64,
    state: [f64; N],
    input: &P::Input,
    dt: f64,
    substeps: u32,
) -> PyResult<[f64; N]> {
    check_dt(dt)?;
    check_substeps(substeps)?;
    if !state.iter().all(|v| v.is_finite()) {
        return Err(run_err(RunError::NonFiniteState));
    }
    let out: [f64; N] = plant
        .step(t, &SVector::from(state), input, dt, substeps)
        .into();
    if !out.iter().all(|v| v.is_finite()) {
        return Err(run_err(RunError::NonFiniteState));
    }
    Ok(out)
}

/// Declares a step-level controller class of `auvpath._core`: the struct
/// wrapping the core controller and the last tick's diagnostics, a `wrap`
/// constructor, and the methods every controller has (`step`, `reset`);
/// the body adds `#[new]` and the class's own getters. The optional
/// `target = mu;` adds the getter `mu`, the core's `mu()` (the
/// virtual-target parameter of a 2-D controller); `diagnostics = f;` adds
/// the getter `diagnostics` as `f(py, &last)` (a class whose diagnostics
/// add keys writes its own in the body).
macro_rules! controller_class {
    (
        $(#[$doc:meta])*
        $rust:ident($name:literal, $inner:ty, $diag:ty, state = $n:literal)
        step -> $cmd_ty:ty = |$c:ident| $cmd:expr;
        $(target = $mu:ident;)?
        $(diagnostics = $diag_fn:path;)?
        { $($body:tt)* }
    ) => {
        $(#[$doc])*
        #[pyclass(name = $name, module = "auvpath._core")]
        #[derive(Clone)]
        pub struct $rust {
            pub inner: $inner,
            last: $diag,
            rebuild: $crate::Rebuild,
        }

        impl $rust {
            fn wrap(inner: $inner, rebuild: $crate::Rebuild) -> Self {
                $rust { inner, last: <$diag>::default(), rebuild }
            }
        }

        #[pymethods]
        impl $rust {
            /// One tick: the command at `state`; advances the controller's
            /// own states (virtual target, estimates, filters) by `dt`.
            fn step(&mut self, state: [f64; $n], dt: f64) -> PyResult<$cmd_ty> {
                let $c = $crate::tick(&mut self.inner, &mut self.last, &SVector::from(state), dt)?;
                Ok($cmd)
            }

            /// Back to the initial state.
            fn reset(&mut self) {
                self.inner.reset();
                self.last = <$diag>::default();
            }

            /// Pickle support: the constructor call. A controller pickles in
            /// its initial state only (after construction or `reset()`):
            /// the states `step` advances are not carried, so a stepped
            /// controller refuses rather than come back silently reset.
            fn __reduce__<'py>(&self, py: Python<'py>) -> $crate::Reduced<'py> {
                let mut fresh = self.inner.clone();
                fresh.reset();
                if fresh != self.inner || self.last != <$diag>::default() {
                    return Err(pyo3::exceptions::PyTypeError::new_err(concat!(
                        "a ", $name, " pickles in its initial state only: call reset() first ",
                        "(the states step() advanced are not carried)"
                    )));
                }
                $crate::reduce(py, &self.rebuild)
            }

            /// Equal: the same class, configuration and current state.
            fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
                other
                    .cast::<Self>()
                    .map(|o| {
                        let o = o.borrow();
                        o.inner == self.inner && o.last == self.last
                    })
                    .unwrap_or(false)
            }

            $(
                /// Diagnostics of the last tick.
                #[getter]
                fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                    $diag_fn(py, &self.last)
                }
            )?

            $(
                /// The current virtual-target parameter μ.
                #[getter]
                fn $mu(&self) -> f64 {
                    self.inner.$mu()
                }
            )?

            $($body)*
        }
    };
}
pub(crate) use controller_class;

/// Append one sample's `row` to the recorded columns, one value each.
#[inline]
pub(crate) fn push_row<const N: usize>(cols: &mut [Vec<f64>; N], row: [f64; N]) {
    for (c, v) in cols.iter_mut().zip(row) {
        c.push(v);
    }
}

/// Fill a run's dict: the columns, then `status`, `message`, `fail_step`.
pub(crate) fn run_dict<'py, const K: usize>(
    py: Python<'py>,
    names: &[&str; K],
    cols: [Vec<f64>; K],
    outcome: &Outcome,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, col) in names.iter().zip(cols) {
        d.set_item(name, PyArray1::from_vec(py, col))?;
    }
    match &outcome.failure {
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

/// A row-major history of `k` values per sample as an (rows, k) array.
pub(crate) fn matrix<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    rows: usize,
    k: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_vec(py, values).reshape([rows, k])
}

/// Check a run's initial state (finite) and build its `SimConfig`.
pub(crate) fn run_config<const N: usize>(
    initial: &[f64; N],
    dt: f64,
    duration: f64,
    substeps: u32,
) -> PyResult<SimConfig> {
    let cfg = SimConfig::new(dt, duration, substeps).map_err(config_err)?;
    if !initial.iter().all(|v| v.is_finite()) {
        return Err(ConfigError::new_err((
            "initial: state must be finite",
            "initial",
        )));
    }
    Ok(cfg)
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
        let values = with_overrides(
            &InfanteParams::NAMES,
            InfanteParams::INFANTE.to_array(),
            overrides,
        )?;
        let inner = Infante::new(InfanteParams::from_array(values)).map_err(config_err)?;
        Ok(PyInfante { inner })
    }

    /// Pickle support: `Infante(**params)`.
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        let r = partial(
            py.get_type::<Self>().as_any(),
            vec![],
            &params_dict(py, self.inner.params())?,
        )?;
        reduce(py, &r)
    }

    /// Equal: the same parameters.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        crate::same_inner(self, other, |o: &Self| &o.inner)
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
        plant_derivative(&self.inner, 0.0, state, &forces2(command))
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
        plant_step(&self.inner, 0.0, state, &forces2(command), dt, substeps)
    }

    fn __repr__(&self) -> String {
        format!("Infante(q3={:.4})", self.inner.q3())
    }
}

fn params_dict<'py>(py: Python<'py>, p: &InfanteParams) -> PyResult<Bound<'py, PyDict>> {
    named_dict(py, &InfanteParams::NAMES, &p.to_array())
}

/// `defaults` with the keyword `overrides` applied; an unknown name or a
/// non-number is a ConfigError naming the key.
pub(crate) fn with_overrides<const N: usize>(
    names: &[&str; N],
    mut values: [f64; N],
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<[f64; N]> {
    if let Some(d) = overrides {
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let Some(i) = names.iter().position(|n| *n == key) else {
                return Err(ConfigError::new_err((
                    format!(
                        "{key}: unknown vehicle parameter, allowed: {}",
                        names.join(", ")
                    ),
                    key,
                )));
            };
            values[i] = float_arg(&v, &key)?;
        }
    }
    Ok(values)
}

/// A dict of named values.
pub(crate) fn named_dict<'py>(
    py: Python<'py>,
    names: &[&str],
    values: &[f64],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in names.iter().zip(values) {
        d.set_item(k, v)?;
    }
    Ok(d)
}

// ---------------------------------------------------------------- paths

/// Base class of the planar paths. `mu` is the path's own parameter.
#[pyclass(name = "Path", module = "auvpath._core", subclass, frozen)]
struct PyPath {
    inner: Path2,
    rebuild: Rebuild,
}

#[pymethods]
impl PyPath {
    /// Pickle support: the constructor call.
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        reduce(py, &self.rebuild)
    }

    /// Equal: the same class and geometry.
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> bool {
        other.get_type().is(slf.get_type())
            && other
                .cast::<PyPath>()
                .map(|o| o.get().inner == slf.get().inner)
                .unwrap_or(false)
    }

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
    fn new(py: Python<'_>, start: [f64; 2], heading: f64) -> PyResult<(Self, PyPath)> {
        let rebuild = rebuild!(py, PyLine, (start, heading), {});
        let p = Line::new(start, heading).map_err(config_err)?;
        Ok((
            PyLine,
            PyPath {
                inner: p.into(),
                rebuild,
            },
        ))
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
    fn new(
        py: Python<'_>,
        center: [f64; 2],
        radius: f64,
        clockwise: bool,
    ) -> PyResult<(Self, PyPath)> {
        let rebuild = rebuild!(py, PyCircle, (center, radius), { clockwise });
        let p = Circle::new(center, radius, clockwise).map_err(config_err)?;
        Ok((
            PyCircle,
            PyPath {
                inner: p.into(),
                rebuild,
            },
        ))
    }
}

/// Polynomial path x(μ) = Σ x[i] μⁱ, y(μ) = Σ y[i] μⁱ.
#[pyclass(name = "Polynomial", module = "auvpath._core", extends = PyPath, frozen)]
struct PyPolynomial;

#[pymethods]
impl PyPolynomial {
    #[new]
    fn new(py: Python<'_>, x: Vec<f64>, y: Vec<f64>) -> PyResult<(Self, PyPath)> {
        let rebuild = rebuild!(py, PyPolynomial, (x, y), {});
        let p = Polynomial::new(&x, &y).map_err(config_err)?;
        Ok((
            PyPolynomial,
            PyPath {
                inner: p.into(),
                rebuild,
            },
        ))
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
    fn new(py: Python<'_>, points: Vec<[f64; 2]>) -> PyResult<(Self, PyPath)> {
        let rebuild = rebuild!(py, PyWaypoints, (points), {});
        let s = Spline2::new(&points).map_err(config_err)?;
        let knots = s.knots().to_vec();
        Ok((
            PyWaypoints { knots },
            PyPath {
                inner: s.into(),
                rebuild,
            },
        ))
    }

    /// μ at each waypoint.
    #[getter]
    fn knots(&self) -> Vec<f64> {
        self.knots.clone()
    }
}

// ---------------------------------------------------------------- controllers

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

/// The kinematic layer's velocity: "water" or "ground".
pub(crate) fn parse_velocity(s: &str) -> PyResult<VelocityRef> {
    match s {
        "water" => Ok(VelocityRef::Water),
        "ground" => Ok(VelocityRef::Ground),
        _ => Err(ConfigError::new_err((
            format!("velocity = {s:?}: allowed \"water\" or \"ground\""),
            "velocity",
        ))),
    }
}

controller_class! {
    /// Kinematic controller (LS07 Prop. 1): `step(state, dt) -> (u_cmd, r_cmd)`.
    PyKinematic("KinematicController", Kinematic<Path2>, Diagnostics2, state = 6)
    step -> (f64, f64) = |c| (c.u, c.r);
    target = mu;
    diagnostics = diagnostics_dict;
    {
        #[new]
        #[pyo3(signature = (model, path, *, u_d = Gains2::LS07.u_d, k1 = Gains2::LS07.k1, k2 = Gains2::LS07.k2, k_delta = Gains2::LS07.k_delta, psi_a = Gains2::LS07.psi_a, mu0 = 0.0, velocity = "water"))]
        #[allow(clippy::too_many_arguments)]
        fn new(
            py: Python<'_>,
            model: PyRef<'_, PyInfante>,
            path: PyRef<'_, PyPath>,
            u_d: f64,
            k1: f64,
            k2: f64,
            k_delta: f64,
            psi_a: f64,
            mu0: f64,
            velocity: &str,
        ) -> PyResult<Self> {
            let r = rebuild!(py, Self, (model, path), { u_d, k1, k2, k_delta, psi_a, mu0, velocity });
            let velocity = parse_velocity(velocity)?;
            let g = Gains2 { u_d, k1, k2, k_delta, psi_a, ..Gains2::LS07 };
            Kinematic::new(model.inner, path.inner.clone(), g, mu0)
                .map(|c| Self::wrap(c.with_velocity(velocity), r))
                .map_err(config_err)
        }

    }
}

controller_class! {
    /// Dynamic backstepping controller (LS07 Prop. 2): `step(state, dt) -> (F, Gamma)`.
    PyDynamic("DynamicController", Backstepping<Path2>, Diagnostics2, state = 6)
    step -> (f64, f64) = |c| (c.f, c.gamma);
    target = mu;
    diagnostics = diagnostics_dict;
    {
        #[new]
        #[pyo3(signature = (model, path, *, u_d = Gains2::LS07.u_d, k1 = Gains2::LS07.k1, k2 = Gains2::LS07.k2, k3 = Gains2::LS07.k3, k4 = Gains2::LS07.k4, k5 = Gains2::LS07.k5, k_delta = Gains2::LS07.k_delta, psi_a = Gains2::LS07.psi_a, mu0 = 0.0, velocity = "water"))]
        #[allow(clippy::too_many_arguments)]
        fn new(
            py: Python<'_>,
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
            velocity: &str,
        ) -> PyResult<Self> {
            let r = rebuild!(py, Self, (model, path), { u_d, k1, k2, k3, k4, k5, k_delta, psi_a, mu0, velocity });
            let velocity = parse_velocity(velocity)?;
            let g = Gains2 { u_d, k1, k2, k3, k4, k5, k_delta, psi_a };
            Backstepping::new(model.inner, path.inner.clone(), g, mu0)
                .map(|c| Self::wrap(c.with_velocity(velocity), r))
                .map_err(config_err)
        }

    }
}

/// The LOS law from the scenario's `guidance` and (PLOS) `form`.
fn parse_los_guidance(guidance: &str, form: &str) -> PyResult<LosGuidance> {
    let g = match (guidance, form) {
        ("plos", "heading") => LosGuidance::PlosHeading,
        ("plos", "course") => LosGuidance::PlosCourse,
        ("ilos", _) => LosGuidance::Ilos,
        ("alos", _) => LosGuidance::Alos,
        ("plos", _) => {
            return Err(ConfigError::new_err((
                format!("form = {form:?}: allowed \"heading\" or \"course\""),
                "form",
            )))
        }
        _ => {
            return Err(ConfigError::new_err((
                format!("guidance = {guidance:?}: allowed \"plos\", \"ilos\" or \"alos\""),
                "guidance",
            )))
        }
    };
    Ok(g)
}

/// The name of the estimate column of a LOS run: `y_int` (ILOS), `beta_hat` (ALOS), none for PLOS.
pub(crate) fn los_estimate_name(g: LosGuidance) -> Option<&'static str> {
    match g {
        LosGuidance::Ilos => Some("y_int"),
        LosGuidance::Alos => Some("beta_hat"),
        _ => None,
    }
}

/// `LosConfig::DEFAULT`, for the signature defaults.
const LOS: LosConfig = LosConfig::DEFAULT;

controller_class! {
    /// Line-of-sight guidance (PLOS, ILOS, ALOS; SPEC §12) with a yaw autopilot
    /// and the surge law of LS07: `step(state, dt) -> (F, Gamma)`.
    PyLos("LosController", Los<Path2>, LosDiagnostics, state = 6)
    step -> (f64, f64) = |c| (c.f, c.gamma);
    target = mu;
    {
        #[new]
        #[pyo3(signature = (
            model, path, *, guidance = "alos", form = "heading", lookahead = LOS.lookahead,
            kappa = LOS.kappa, gamma = LOS.gamma, beta_max = LOS.beta_max, k_psi = LOS.k_psi,
            k_r = LOS.k_r, k_i = LOS.k_i, rate_filter = LOS.rate_filter, u_d = LOS.u_d,
            k4 = LOS.k4, k2 = LOS.k2, mu0 = 0.0
        ))]
        #[allow(clippy::too_many_arguments)]
        fn new(
            py: Python<'_>,
            model: PyRef<'_, PyInfante>,
            path: PyRef<'_, PyPath>,
            guidance: &str,
            form: &str,
            lookahead: f64,
            kappa: f64,
            gamma: f64,
            beta_max: f64,
            k_psi: f64,
            k_r: f64,
            k_i: f64,
            rate_filter: f64,
            u_d: f64,
            k4: f64,
            k2: f64,
            mu0: f64,
        ) -> PyResult<Self> {
            let r = rebuild!(py, Self, (model, path), {
                guidance, form, lookahead, kappa, gamma, beta_max, k_psi, k_r, k_i,
                rate_filter, u_d, k4, k2, mu0
            });
            let cfg = LosConfig {
                guidance: parse_los_guidance(guidance, form)?,
                lookahead, kappa, gamma, beta_max, k_psi, k_r, k_i, rate_filter, u_d, k4, k2,
            };
            Los::new(model.inner, path.inner.clone(), cfg, mu0)
                .map(|c| Self::wrap(c, r))
                .map_err(config_err)
        }

        /// Diagnostics of the last tick: those of every 2-D controller (`delta`
        /// = ssa(psi_d - psi_F), `eps` = r - r_d) plus psi_d, r_d, rdot_d,
        /// psi_tilde, estimate.
        #[getter]
        fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
            let d = diagnostics_dict(py, &self.last.common)?;
            d.set_item("psi_d", self.last.psi_d)?;
            d.set_item("r_d", self.last.r_d)?;
            d.set_item("rdot_d", self.last.rdot_d)?;
            d.set_item("psi_tilde", self.last.psi_tilde)?;
            d.set_item("estimate", self.last.estimate)?;
            Ok(d)
        }

        /// y_int (ILOS, m), beta_hat (ALOS, rad), 0 for PLOS.
        #[getter]
        fn estimate(&self) -> f64 {
            self.inner.estimate()
        }
    }
}

fn parse_variant(s: &str) -> PyResult<Variant> {
    match s {
        "paper" => Ok(Variant::Paper),
        "lyapunov" => Ok(Variant::Lyapunov),
        _ => Err(ConfigError::new_err((
            format!("variant = {s:?}: allowed \"paper\" or \"lyapunov\""),
            "variant",
        ))),
    }
}

fn parse_q3_rule(s: &str) -> PyResult<Q3Rule> {
    match s {
        "derived" => Ok(Q3Rule::Derived),
        "lj08_printed" => Ok(Q3Rule::Lj08Printed),
        _ => Err(ConfigError::new_err((
            format!("q3_rule = {s:?}: allowed \"derived\" or \"lj08_printed\""),
            "q3_rule",
        ))),
    }
}

/// A scalar applied to all three switching functions, or three values.
fn three(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<[f64; 3]> {
    if let Ok(v) = obj.extract::<[f64; 3]>() {
        return Ok(v);
    }
    let v = float_arg(obj, key)?;
    Ok([v; 3])
}

controller_class! {
    /// Robust hybrid adaptive/switching controller (LJ08; SPEC §6):
    /// `step(state, dt) -> (F, Gamma)`. The initial p̂, d̂ come from `model`.
    PyRobust("RobustController", Robust<Path2>, Diagnostics2, state = 6)
    step -> (f64, f64) = |c| (c.f, c.gamma);
    target = mu;
    {

    #[new]
    #[pyo3(signature = (
        model, path, *, u_d = Gains2::LS07.u_d, k1 = Gains2::LS07.k1, k2 = Gains2::LS07.k2,
        k3 = Gains2::LS07.k3, k4 = Gains2::LS07.k4, k5 = Gains2::LS07.k5, k_delta = Gains2::LS07.k_delta,
        psi_a = Gains2::LS07.psi_a, mu0 = 0.0,
        q1 = LJ08_Q_BOUNDS[0], q2 = LJ08_Q_BOUNDS[1], q3 = LJ08_Q_BOUNDS[2],
        lambda_p = DEFAULT_LAMBDA_P, lambda_d = DEFAULT_LAMBDA_D,
        variant = "paper", q3_rule = "derived", switching = true, dwell_time = 0.0,
        hysteresis = None, p_bounds = None, d_bounds = None, anti_windup = true, velocity = "water"
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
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
        q1: [f64; 2],
        q2: [f64; 2],
        q3: [f64; 2],
        lambda_p: [f64; 7],
        lambda_d: [f64; 3],
        variant: &str,
        q3_rule: &str,
        switching: bool,
        dwell_time: f64,
        hysteresis: Option<&Bound<'_, PyAny>>,
        p_bounds: Option<[[f64; 2]; 7]>,
        d_bounds: Option<[[f64; 2]; 3]>,
        anti_windup: bool,
        velocity: &str,
    ) -> PyResult<Self> {
        let r = rebuild!(py, Self, (model, path), {
            u_d, k1, k2, k3, k4, k5, k_delta, psi_a, mu0, q1, q2, q3, lambda_p, lambda_d,
            variant, q3_rule, switching, dwell_time, hysteresis, p_bounds, d_bounds, anti_windup,
            velocity
        });
        let velocity = parse_velocity(velocity)?;
        let g = Gains2 { u_d, k1, k2, k3, k4, k5, k_delta, psi_a };
        let mut cfg = RobustConfig::new(g, [q1, q2, q3], lambda_p, lambda_d);
        cfg.variant = parse_variant(variant)?;
        cfg.q3_rule = parse_q3_rule(q3_rule)?;
        cfg.switching = switching;
        cfg.dwell_time = dwell_time;
        cfg.anti_windup = anti_windup;
        if let Some(h) = hysteresis {
            cfg.hysteresis = three(h, "hysteresis")?;
        }
        cfg.projection = match (p_bounds, d_bounds) {
            (None, None) => None,
            (Some(p), Some(d)) => Some(Projection { p, d }),
            _ => {
                return Err(ConfigError::new_err((
                    "projection needs both p_bounds (7 intervals) and d_bounds (3 intervals)",
                    if p_bounds.is_none() {
                        "p_bounds"
                    } else {
                        "d_bounds"
                    },
                )))
            }
        };
        Robust::new(model.inner, path.inner.clone(), cfg, mu0)
            .map(|c| Self::wrap(c.with_velocity(velocity), r))
            .map_err(config_err)
    }

    /// Diagnostics of the last tick (with q_hat, p_hat, d_hat, switches).
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = diagnostics_dict(py, &self.last)?;
        d.set_item("q_hat", self.inner.q_hat().to_vec())?;
        d.set_item("p_hat", self.inner.p_hat().to_vec())?;
        d.set_item("d_hat", self.inner.d_hat().to_vec())?;
        d.set_item("switches", self.inner.switches().to_vec())?;
        Ok(d)
    }

    /// Current (q̂1, q̂2, q̂3).
    #[getter]
    fn q_hat(&self) -> Vec<f64> {
        self.inner.q_hat().to_vec()
    }
    /// Current p̂ = estimates of [m_r, m_r q3, m_r q1, m_r q2, N_v, N_v|v|, N_r].
    #[getter]
    fn p_hat(&self) -> Vec<f64> {
        self.inner.p_hat().to_vec()
    }
    /// Current d̂ = estimates of [m_u, X_uu, X_vv].
    #[getter]
    fn d_hat(&self) -> Vec<f64> {
        self.inner.d_hat().to_vec()
    }
    /// Switches of each q̂ᵢ so far.
    #[getter]
    fn switches(&self) -> Vec<u64> {
        self.inner.switches().to_vec()
    }
    /// p of a model, [m_r, m_r q3, m_r q1, m_r q2, N_v, N_v|v|, N_r] (to compare estimates with).
    #[staticmethod]
    fn p_of(model: PyRef<'_, PyInfante>) -> Vec<f64> {
        Robust::<Path2>::p_of(&model.inner).to_vec()
    }
    /// d of a model, [m_u, X_uu, X_vv].
    #[staticmethod]
    fn d_of(model: PyRef<'_, PyInfante>) -> Vec<f64> {
        Robust::<Path2>::d_of(&model.inner).to_vec()
    }
    }
}

// ---------------------------------------------------------------- richer plant

/// The Infante model plus unmodelled terms (LJ08 §III-D): a Munk yaw moment
/// `munk`·u·v (kg), quadratic yaw damping `N_rr`·r|r| (kg m²), the surge
/// Coriolis term m_v v r, and sign-correct surge drag. Placeholder defaults.
#[pyclass(name = "InfanteRich", module = "auvpath._core", frozen)]
#[derive(Clone)]
struct PyInfanteRich {
    inner: InfanteRich,
}

#[pymethods]
impl PyInfanteRich {
    #[new]
    #[pyo3(signature = (base, *, munk = RichTerms::DEFAULT.munk, N_rr = RichTerms::DEFAULT.n_rr, surge_coriolis = true))]
    #[allow(non_snake_case)]
    fn new(
        base: PyRef<'_, PyInfante>,
        munk: f64,
        N_rr: f64,
        surge_coriolis: bool,
    ) -> PyResult<Self> {
        let inner = InfanteRich::new(
            base.inner,
            RichTerms {
                munk,
                n_rr: N_rr,
                surge_coriolis,
            },
        )
        .map_err(config_err)?;
        Ok(PyInfanteRich { inner })
    }

    /// Pickle support: `InfanteRich(base, munk=…, N_rr=…, surge_coriolis=…)`.
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        let base = PyInfante {
            inner: *self.inner.base(),
        };
        let kw = PyDict::new(py);
        kw.set_item("munk", self.inner.terms().munk)?;
        kw.set_item("N_rr", self.inner.terms().n_rr)?;
        kw.set_item("surge_coriolis", self.inner.terms().surge_coriolis)?;
        let r = partial(
            py.get_type::<Self>().as_any(),
            vec![base.into_bound_py_any(py)?],
            &kw,
        )?;
        reduce(py, &r)
    }

    /// Equal: the same base model and terms.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        crate::same_inner(self, other, |o: &Self| &o.inner)
    }

    /// The base model's parameters.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = params_dict(py, self.inner.base().params())?;
        d.set_item("munk", self.inner.terms().munk)?;
        d.set_item("N_rr", self.inner.terms().n_rr)?;
        d.set_item("surge_coriolis", self.inner.terms().surge_coriolis)?;
        Ok(d)
    }

    /// ẋ for state (x, y, psi, u, v, r) and command (F, Gamma).
    fn derivative(&self, state: [f64; 6], command: [f64; 2]) -> PyResult<[f64; 6]> {
        plant_derivative(&self.inner, 0.0, state, &forces2(command))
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
        plant_step(&self.inner, 0.0, state, &forces2(command), dt, substeps)
    }
}

// ---------------------------------------------------------------- whole run

pub(crate) const COLUMNS_2D: [&str; 18] = [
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

/// The recorded channels of a 2-D run, each allocated once; `extra` holds
/// the adaptive estimates of the robust controller (q̂, p̂, d̂ row-major).
pub(crate) struct Record2 {
    pub(crate) cols: [Vec<f64>; 18],
    pub(crate) q_hat: Vec<f64>,
    pub(crate) p_hat: Vec<f64>,
    pub(crate) d_hat: Vec<f64>,
    pub(crate) switches: [u64; 3],
    pub(crate) psi_wraps: u32,
    /// ψ_d, r_d and the estimate of a LOS run (empty otherwise).
    pub(crate) los: [Vec<f64>; 3],
}

impl Record2 {
    fn new(n: usize, adaptive: bool) -> Self {
        let cap = |k: usize| {
            if adaptive {
                Vec::with_capacity(n * k)
            } else {
                Vec::new()
            }
        };
        Record2 {
            cols: std::array::from_fn(|_| Vec::with_capacity(n)),
            q_hat: cap(3),
            p_hat: cap(7),
            d_hat: cap(3),
            switches: [0; 3],
            psi_wraps: 0,
            los: std::array::from_fn(|_| Vec::new()),
        }
    }
    /// Reserve the LOS columns.
    fn with_los(mut self, n: usize) -> Self {
        self.los = std::array::from_fn(|_| Vec::with_capacity(n));
        self
    }
    #[inline]
    fn push_los(&mut self, d: &LosDiagnostics) {
        push_row(&mut self.los, [d.psi_d, d.r_d, d.estimate]);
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
        push_row(&mut self.cols, row);
        self.psi_wraps = d.psi_wraps;
    }
    #[inline]
    fn push_robust<P: Path<2>>(&mut self, c: &Robust<P>) {
        self.q_hat.extend_from_slice(&c.q_hat());
        self.p_hat.extend_from_slice(&c.p_hat());
        self.d_hat.extend_from_slice(&c.d_hat());
        self.switches = c.switches();
    }
}

/// The plant of a run.
#[derive(Clone, Copy)]
pub(crate) enum Plant2 {
    Base(Infante),
    Rich(InfanteRich),
}

fn plant_arg(obj: &Bound<'_, PyAny>) -> PyResult<Plant2> {
    if let Ok(p) = obj.cast::<PyInfante>() {
        Ok(Plant2::Base(p.get().inner))
    } else if let Ok(p) = obj.cast::<PyInfanteRich>() {
        Ok(Plant2::Rich(p.get().inner))
    } else {
        Err(PyTypeError::new_err(format!(
            "plant: expected Infante or InfanteRich, got {}",
            type_name(obj)
        )))
    }
}

/// An ocean current for the 2-D plants (SPEC §13): inertial velocity, m/s.
/// Build with `Current.constant(velocity)` or `Current.series(t, velocity)`.
#[pyclass(name = "Current", module = "auvpath._core", frozen)]
#[derive(Clone)]
pub(crate) struct PyCurrent {
    pub(crate) inner: Current2,
    rebuild: Rebuild,
}

/// The static-constructor call that rebuilds a `Current` (pickling).
fn current_rebuild(py: Python<'_>, kind: &str, args: Vec<Bound<'_, PyAny>>) -> PyResult<Rebuild> {
    let f = py.get_type::<PyCurrent>().getattr(kind)?;
    partial(&f, args, &PyDict::new(py))
}

#[pymethods]
impl PyCurrent {
    /// A constant current (V_cx, V_cy), m/s.
    #[staticmethod]
    fn constant(py: Python<'_>, velocity: [f64; 2]) -> PyResult<Self> {
        Ok(PyCurrent {
            inner: Current2::constant(velocity).map_err(config_err)?,
            rebuild: current_rebuild(py, "constant", vec![velocity.into_bound_py_any(py)?])?,
        })
    }
    /// A current sampled at times `t` (increasing), linearly interpolated, held outside.
    #[staticmethod]
    fn series(py: Python<'_>, t: Vec<f64>, velocity: Vec<[f64; 2]>) -> PyResult<Self> {
        let s = VelocitySeries::new(&t, &velocity).map_err(config_err)?;
        let args = vec![
            (&t).into_bound_py_any(py)?,
            (&velocity).into_bound_py_any(py)?,
        ];
        Ok(PyCurrent {
            inner: Current2::Series(s),
            rebuild: current_rebuild(py, "series", args)?,
        })
    }
    /// V_c(t), m/s.
    fn velocity(&self, t: f64) -> [f64; 2] {
        self.inner.velocity(t)
    }
    /// Pickle support: the static constructor call.
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        reduce(py, &self.rebuild)
    }
    /// Equal: the same current (constant value or samples).
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        crate::same_inner(self, other, |o: &Self| &o.inner)
    }
}

/// Run a controller on a plant, in the current if there is one (without
/// one, the bare plant: bit-identical to a run before currents existed).
fn run_in<P, C, S>(
    plant: P,
    current: Option<&Current2>,
    ctrl: &mut C,
    x0: &Vector6<f64>,
    cfg: &SimConfig,
    sink: S,
) -> Outcome
where
    P: Plant<6, Input = C::Command>,
    C: Controller<6>,
    S: FnMut(&auv_core::sim::Sample<'_, 6, C>),
{
    match current {
        None => run(&plant, ctrl, x0, cfg, sink),
        Some(c) => {
            let p = InCurrent {
                plant,
                current: c.clone(),
            };
            run(&p, ctrl, x0, cfg, sink)
        }
    }
}

/// Run a force-driven controller on either plant.
fn run_forces<C, S>(
    plant: Plant2,
    current: Option<&Current2>,
    ctrl: &mut C,
    x0: &Vector6<f64>,
    cfg: &SimConfig,
    sink: S,
) -> Outcome
where
    C: Controller<6, Command = Forces2>,
    S: FnMut(&auv_core::sim::Sample<'_, 6, C>),
{
    match plant {
        Plant2::Base(p) => run_in(p, current, ctrl, x0, cfg, sink),
        Plant2::Rich(p) => run_in(p, current, ctrl, x0, cfg, sink),
    }
}

/// A 2-D controller converted to Rust: a clone of the Python object's.
#[derive(Clone)]
// One value per run, moved once: boxing would add an allocation for nothing.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Ctrl2 {
    Kinematic(Kinematic<Path2>),
    Dynamic(Backstepping<Path2>),
    Robust(Robust<Path2>),
    Los(Los<Path2>),
}

impl Ctrl2 {
    /// Whether the run records the adaptive estimates (robust controller).
    pub(crate) fn adaptive(&self) -> bool {
        matches!(self, Ctrl2::Robust(_))
    }
    /// The LOS law of a LOS run (which records ψ_d, r_d and the estimate).
    pub(crate) fn los(&self) -> Option<LosGuidance> {
        match self {
            Ctrl2::Los(c) => Some(c.config().guidance),
            _ => None,
        }
    }
}

/// The plant and controller of a 2-D run, checked to fit each other.
pub(crate) fn run_args_2d(
    plant: &Bound<'_, PyAny>,
    controller: &Bound<'_, PyAny>,
) -> PyResult<(Plant2, Ctrl2)> {
    let plant = plant_arg(plant)?;
    let ctrl = if let Ok(c) = controller.cast::<PyDynamic>() {
        Ctrl2::Dynamic(c.borrow().inner.clone())
    } else if let Ok(c) = controller.cast::<PyRobust>() {
        Ctrl2::Robust(c.borrow().inner.clone())
    } else if let Ok(c) = controller.cast::<PyLos>() {
        Ctrl2::Los(c.borrow().inner.clone())
    } else if let Ok(c) = controller.cast::<PyKinematic>() {
        if !matches!(plant, Plant2::Base(_)) {
            return Err(PyTypeError::new_err(
                "the kinematic controller drives the Infante model only (plant: Infante)",
            ));
        }
        Ctrl2::Kinematic(c.borrow().inner.clone())
    } else {
        return Err(PyTypeError::new_err(format!(
            "controller: expected KinematicController, DynamicController, RobustController or LosController, got {}",
            type_name(controller)
        )));
    };
    Ok((plant, ctrl))
}

/// The current of a run: `None` or a `Current`.
pub(crate) fn current_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Current2>> {
    match obj {
        None => Ok(None),
        Some(o) if o.is_none() => Ok(None),
        Some(o) => o
            .cast::<PyCurrent>()
            .map(|c| Some(c.get().inner.clone()))
            .map_err(|_| {
                PyTypeError::new_err(format!(
                    "current: expected Current or None, got {}",
                    type_name(o)
                ))
            }),
    }
}

/// One whole 2-D run, in the current if there is one (no Python object
/// touched: callable without the GIL).
pub(crate) fn run_2d(
    plant: Plant2,
    ctrl: Ctrl2,
    current: Option<&Current2>,
    x0: &Vector6<f64>,
    cfg: &SimConfig,
) -> (Record2, Outcome) {
    let n = cfg.samples();
    match ctrl {
        Ctrl2::Dynamic(mut ctrl) => {
            let mut rec = Record2::new(n, false);
            let out = run_forces(plant, current, &mut ctrl, x0, cfg, |s| {
                rec.push(s.t, s.state, s.command.f, s.command.gamma, s.diagnostics)
            });
            (rec, out)
        }
        Ctrl2::Robust(mut ctrl) => {
            let mut rec = Record2::new(n, true);
            let out = run_forces(plant, current, &mut ctrl, x0, cfg, |s| {
                rec.push(s.t, s.state, s.command.f, s.command.gamma, s.diagnostics);
                rec.push_robust(s.controller);
            });
            (rec, out)
        }
        Ctrl2::Los(mut ctrl) => {
            let mut rec = Record2::new(n, false).with_los(n);
            let out = run_forces(plant, current, &mut ctrl, x0, cfg, |s| {
                rec.push(
                    s.t,
                    s.state,
                    s.command.f,
                    s.command.gamma,
                    &s.diagnostics.common,
                );
                rec.push_los(s.diagnostics);
            });
            (rec, out)
        }
        Ctrl2::Kinematic(mut ctrl) => {
            // `run_args_2d` admits the kinematic controller on the base model only.
            let base = match plant {
                Plant2::Base(b) => b,
                Plant2::Rich(r) => *r.base(),
            };
            let kplant = KinematicInfante(base);
            let mut rec = Record2::new(n, false);
            let out = run_in(
                kplant,
                current,
                &mut ctrl,
                x0,
                cfg,
                |s: &auv_core::sim::Sample<'_, 6, Kinematic<Path2>>| {
                    let _: &KinematicCommand = s.command;
                    rec.push(s.t, s.state, 0.0, 0.0, s.diagnostics)
                },
            );
            (rec, out)
        }
    }
}

/// What a metrics-only run keeps of its loop besides the metrics: the
/// robust controller's switch counts and the ψ wraps (as a `Record2`).
pub(crate) struct Counts2 {
    pub(crate) switches: [u64; 3],
    pub(crate) psi_wraps: u32,
}

/// The run of [`run_2d`] with nothing recorded: each sample goes to the
/// metrics accumulator `acc` instead (the same values `Record2::push` and
/// `push_los` store, the same order), so a metrics-only run allocates no
/// per-sample buffer.
pub(crate) fn run_2d_online(
    plant: Plant2,
    ctrl: Ctrl2,
    current: Option<&Current2>,
    x0: &Vector6<f64>,
    cfg: &SimConfig,
    acc: &mut Online2,
) -> (Outcome, Counts2) {
    let mut counts = Counts2 {
        switches: [0; 3],
        psi_wraps: 0,
    };
    // The channels of `Record2::push` the metrics read (u is the state's 4th).
    let tick =
        |t: f64, x: &Vector6<f64>, f: f64, gamma: f64, d: &Diagnostics2, estimate: f64| Tick2 {
            t,
            s1: d.s1,
            y1: d.y1,
            u: x[3],
            psi_e: d.psi_e,
            f,
            gamma,
            vt: d.vt,
            denominator: d.denominator,
            estimate,
        };
    let out = match ctrl {
        Ctrl2::Dynamic(mut ctrl) => run_forces(plant, current, &mut ctrl, x0, cfg, |s| {
            acc.push(&tick(
                s.t,
                s.state,
                s.command.f,
                s.command.gamma,
                s.diagnostics,
                0.0,
            ));
            counts.psi_wraps = s.diagnostics.psi_wraps;
        }),
        Ctrl2::Robust(mut ctrl) => run_forces(plant, current, &mut ctrl, x0, cfg, |s| {
            acc.push(&tick(
                s.t,
                s.state,
                s.command.f,
                s.command.gamma,
                s.diagnostics,
                0.0,
            ));
            counts.psi_wraps = s.diagnostics.psi_wraps;
            counts.switches = s.controller.switches();
        }),
        Ctrl2::Los(mut ctrl) => run_forces(plant, current, &mut ctrl, x0, cfg, |s| {
            let d = s.diagnostics;
            acc.push(&tick(
                s.t,
                s.state,
                s.command.f,
                s.command.gamma,
                &d.common,
                d.estimate,
            ));
            counts.psi_wraps = d.common.psi_wraps;
        }),
        Ctrl2::Kinematic(mut ctrl) => {
            // `run_args_2d` admits the kinematic controller on the base model only.
            let base = match plant {
                Plant2::Base(b) => b,
                Plant2::Rich(r) => *r.base(),
            };
            run_in(
                KinematicInfante(base),
                current,
                &mut ctrl,
                x0,
                cfg,
                |s: &auv_core::sim::Sample<'_, 6, Kinematic<Path2>>| {
                    acc.push(&tick(s.t, s.state, 0.0, 0.0, s.diagnostics, 0.0));
                    counts.psi_wraps = s.diagnostics.psi_wraps;
                },
            )
        }
    };
    (out, counts)
}

/// Run a whole scenario in Rust (GIL released) and return a dict of float64
/// arrays plus `status`, `message`, `fail_step` (see `_core.pyi`).
/// The plant and controller passed in are not modified.
///
/// Realistic conditions (SPEC §13; any of them switches the run to the
/// realistic loop, `docs/realistic.md`): `limits` = (F_max, Gamma_max,
/// F_rate_max, Gamma_rate_max) with `inf` for none; `sensors` = (noise σ of
/// the six states, latency in ticks, dropout probability); `outages` =
/// scheduled outage windows [[start, end], ...] s; `faults` =
/// (timeout, gap_limit, safe_command); `seed` the random stream's. The
/// realistic run also returns `F_applied`, `Gamma_applied`, `fault_status`
/// (0 ok, 1 hold, 2 stale, 3 recovered), `y1_measured` (NaN where the law did
/// not run), `faults` = dict(ok, hold, stale, recovered, dropouts) (robust:
/// `frozen`, ticks of adaptation undone for F, Γ); its `s1`,
/// `y1`, `psi_e` are those of the true state.
#[pyfunction]
#[pyo3(signature = (plant, controller, initial, dt, duration, substeps = 1, current = None, *, limits = None, sensors = None, faults = None, seed = 0, outages = None))]
#[allow(clippy::too_many_arguments)]
fn simulate_2d<'py>(
    py: Python<'py>,
    plant: &Bound<'py, PyAny>,
    controller: &Bound<'py, PyAny>,
    initial: [f64; 6],
    dt: f64,
    duration: f64,
    substeps: u32,
    current: Option<Bound<'py, PyAny>>,
    limits: Option<[f64; 4]>,
    sensors: Option<([f64; 6], usize, f64)>,
    faults: Option<(f64, f64, [f64; 2])>,
    seed: u64,
    outages: Option<Vec<[f64; 2]>>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = run_config(&initial, dt, duration, substeps)?;
    let x0 = Vector6::from(initial);
    let current = current_arg(current.as_ref())?;
    if limits.is_some() || sensors.is_some() || faults.is_some() || outages.is_some() {
        let plant = plant_arg(plant)?;
        let opts = realistic::Options::new(limits, sensors, faults, seed, outages.as_deref())?;
        let (rec, extra, outcome, adaptive, los) =
            realistic::simulate(py, plant, controller, current, &opts, x0, cfg)?;
        let rows = rec.cols[0].len();
        let [psi_d, r_d, estimate] = rec.los;
        let d = run_dict(py, &COLUMNS_2D, rec.cols, &outcome)?;
        if let Some(g) = los {
            d.set_item("psi_d", PyArray1::from_vec(py, psi_d))?;
            d.set_item("r_d", PyArray1::from_vec(py, r_d))?;
            if let Some(name) = los_estimate_name(g) {
                d.set_item(name, PyArray1::from_vec(py, estimate))?;
            }
            d.set_item("frozen", vec![0, extra.los_frozen])?;
        }
        d.set_item("psi_wraps", rec.psi_wraps)?;
        if adaptive {
            d.set_item("q_hat", matrix(py, rec.q_hat, rows, 3)?)?;
            d.set_item("p_hat", matrix(py, rec.p_hat, rows, 7)?)?;
            d.set_item("d_hat", matrix(py, rec.d_hat, rows, 3)?)?;
            d.set_item("switches", rec.switches.to_vec())?;
            d.set_item("frozen", extra.frozen.to_vec())?;
        }
        d.set_item("F_applied", PyArray1::from_vec(py, extra.f_applied))?;
        d.set_item("Gamma_applied", PyArray1::from_vec(py, extra.gamma_applied))?;
        d.set_item("fault_status", PyArray1::from_vec(py, extra.status))?;
        d.set_item("y1_measured", PyArray1::from_vec(py, extra.y1_measured))?;
        let counts = realistic::counts_dict(py, &extra.counts)?;
        counts.set_item("dropouts", extra.dropouts)?;
        d.set_item("faults", counts)?;
        return Ok(d);
    }
    let (plant, ctrl) = run_args_2d(plant, controller)?;
    let adaptive = ctrl.adaptive();
    let los = ctrl.los();
    let (rec, outcome) = py.detach(move || run_2d(plant, ctrl, current.as_ref(), &x0, &cfg));
    let rows = rec.cols[0].len();
    let [psi_d, r_d, estimate] = rec.los;
    let d = run_dict(py, &COLUMNS_2D, rec.cols, &outcome)?;
    if let Some(g) = los {
        d.set_item("psi_d", PyArray1::from_vec(py, psi_d))?;
        d.set_item("r_d", PyArray1::from_vec(py, r_d))?;
        if let Some(name) = los_estimate_name(g) {
            d.set_item(name, PyArray1::from_vec(py, estimate))?;
        }
    }
    d.set_item("psi_wraps", rec.psi_wraps)?;
    if adaptive {
        d.set_item("q_hat", matrix(py, rec.q_hat, rows, 3)?)?;
        d.set_item("p_hat", matrix(py, rec.p_hat, rows, 7)?)?;
        d.set_item("d_hat", matrix(py, rec.d_hat, rows, 3)?)?;
        d.set_item("switches", rec.switches.to_vec())?;
    }
    Ok(d)
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyInfante>()?;
    m.add_class::<PyCurrent>()?;
    m.add_class::<PyLos>()?;
    m.add_class::<PyPath>()?;
    m.add_class::<PyLine>()?;
    m.add_class::<PyCircle>()?;
    m.add_class::<PyPolynomial>()?;
    m.add_class::<PyWaypoints>()?;
    m.add_class::<PyKinematic>()?;
    m.add_class::<PyDynamic>()?;
    m.add_class::<PyRobust>()?;
    m.add_class::<PyInfanteRich>()?;
    m.add_class::<realistic::PySupervised>()?;
    m.add_function(wrap_pyfunction!(simulate_2d, m)?)?;
    m.add_function(wrap_pyfunction!(presets::presets, m)?)?;
    m.add("COLUMNS_2D", COLUMNS_2D.to_vec())?;
    three::register(m)?;
    batch::register(m)?;
    metrics::register(m)?;
    six::register(m)?;
    actuated::register(m)?;
    steer::register(m)?;
    steer3::register(m)?;
    Ok(())
}
