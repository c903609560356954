//! Bindings of the 3-D part: the 5-DOF Do & Pan plant with saturation and
//! disturbances, 3-D paths, the Z21 controllers and `simulate_3d`.
//! Conversion only.

use crate::presets::{Config3, CONFIGS_3D};
use crate::{
    config_err, controller_class, matrix, named_dict, parse_velocity, partial, plant_derivative,
    plant_step, push_row, rebuild, reduce, run_config, run_dict, run_err, type_name,
    with_overrides, ConfigError, Rebuild,
};
use auv_core::control::{
    AdaptiveFuzzy, Controller, Diagnostics3, FlowRates, FsmcConfig, FuzzyConfig, FuzzyLaw,
    FuzzySmc, Kinematic3Config, Los3, Los3Config, Los3Diagnostics, Los3Guidance,
};
use auv_core::model::{
    Disturbance, DoPan, DoPanParams, DoPanPlant, Forces3, Plant, Series, VelocitySeries,
};
use auv_core::path::{Frame3, Helix, Line3, Path, Path3, Polyline3, Spline3};
use auv_core::sim::{run, Outcome, SimConfig};
use auv_core::RunError;
use nalgebra::SVector;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::IntoPyObjectExt;

type State = SVector<f64, 10>;

mod realistic;

fn forces(c: [f64; 3]) -> Forces3 {
    Forces3 {
        tau_u: c[0],
        tau_q: c[1],
        tau_r: c[2],
    }
}

// ---------------------------------------------------------------- vehicle

/// The 5-DOF Do & Pan AUV (SPEC §7; PARAMETERS.md). Keyword arguments
/// override the preset: m11, m22, m33, m55, m66, d11, d22, d33, d55, d66,
/// d_u2, d_v2, d_v3, d_w2, d_w3, W, GM_L, tau_u_max, tau_q_max, tau_r_max.
/// GM_L = 0.1 m is a documented placeholder.
#[pyclass(name = "DoPan", module = "auvpath._core", frozen)]
#[derive(Clone)]
pub struct PyDoPan {
    pub inner: DoPan,
}

#[pymethods]
impl PyDoPan {
    #[new]
    #[pyo3(signature = (**overrides))]
    fn new(overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let values = with_overrides(
            &DoPanParams::NAMES,
            DoPanParams::DO_PAN.to_array(),
            overrides,
        )?;
        let inner = DoPan::new(DoPanParams::from_array(values)).map_err(config_err)?;
        Ok(PyDoPan { inner })
    }

    /// Pickle support: `DoPan(**params)`.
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
        DoPanParams::NAMES.to_vec()
    }

    /// The preset parameters.
    #[staticmethod]
    fn defaults<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        params_dict(py, &DoPanParams::DO_PAN)
    }

    /// All parameters of this vehicle.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        params_dict(py, self.inner.params())
    }

    /// Saturation limits (tau_u_max, tau_q_max, tau_r_max).
    #[getter]
    fn limits(&self) -> (f64, f64, f64) {
        let p = self.inner.params();
        (p.tau_u_max, p.tau_q_max, p.tau_r_max)
    }

    /// The saturated (applied) forces for a command.
    fn saturate(&self, command: [f64; 3]) -> (f64, f64, f64) {
        let f = self.inner.saturate(&forces(command));
        (f.tau_u, f.tau_q, f.tau_r)
    }
}

pub(crate) fn params_dict<'py>(py: Python<'py>, p: &DoPanParams) -> PyResult<Bound<'py, PyDict>> {
    named_dict(py, &DoPanParams::NAMES, &p.to_array())
}

/// A disturbance model of the 5-DOF plant. Build with the static methods
/// `none()`, `z21(sudden)`, `current(velocity)`, `series(t, values)`,
/// `current_series(t, velocity)`.
#[pyclass(name = "Disturbance", module = "auvpath._core", frozen)]
#[derive(Clone)]
pub struct PyDisturbance {
    pub inner: Disturbance,
    kind: &'static str,
    rebuild: Rebuild,
}

/// The [`Rebuild`] of a `Disturbance` static constructor `kind(*args)`.
fn disturbance_rebuild(
    py: Python<'_>,
    kind: &str,
    args: Vec<Bound<'_, PyAny>>,
) -> PyResult<Rebuild> {
    let f = py.get_type::<PyDisturbance>().getattr(kind)?;
    partial(&f, args, &PyDict::new(py))
}

#[pymethods]
impl PyDisturbance {
    /// No disturbance.
    #[staticmethod]
    fn none(py: Python<'_>) -> PyResult<Self> {
        Ok(PyDisturbance {
            inner: Disturbance::None,
            kind: "none",
            rebuild: disturbance_rebuild(py, "none", vec![])?,
        })
    }
    /// Z21 eq. 42, with the 100–105 s sudden extra if `sudden`.
    #[staticmethod]
    #[pyo3(signature = (sudden = false))]
    fn z21(py: Python<'_>, sudden: bool) -> PyResult<Self> {
        Ok(PyDisturbance {
            inner: Disturbance::Z21 { sudden },
            kind: "z21",
            rebuild: disturbance_rebuild(py, "z21", vec![sudden.into_bound_py_any(py)?])?,
        })
    }
    /// A constant ocean current (inertial NED velocity, m/s).
    #[staticmethod]
    fn current(py: Python<'_>, velocity: [f64; 3]) -> PyResult<Self> {
        let inner = Disturbance::Current { velocity };
        inner.validate().map_err(config_err)?;
        Ok(PyDisturbance {
            inner,
            kind: "current",
            rebuild: disturbance_rebuild(py, "current", vec![velocity.into_bound_py_any(py)?])?,
        })
    }
    /// User time series of the five generalized forces (τ_du, τ_dv, τ_dw, τ_dq, τ_dr), linearly interpolated.
    #[staticmethod]
    fn series(py: Python<'_>, t: Vec<f64>, values: Vec<[f64; 5]>) -> PyResult<Self> {
        let s = Series::new(&t, &values).map_err(config_err)?;
        let args = vec![
            (&t).into_bound_py_any(py)?,
            (&values).into_bound_py_any(py)?,
        ];
        Ok(PyDisturbance {
            inner: Disturbance::Series(s),
            kind: "series",
            rebuild: disturbance_rebuild(py, "series", args)?,
        })
    }
    /// An ocean current sampled at times `t` (inertial NED velocity rows, m/s), linearly interpolated.
    #[staticmethod]
    fn current_series(py: Python<'_>, t: Vec<f64>, velocity: Vec<[f64; 3]>) -> PyResult<Self> {
        let s = VelocitySeries::new(&t, &velocity).map_err(config_err)?;
        let args = vec![
            (&t).into_bound_py_any(py)?,
            (&velocity).into_bound_py_any(py)?,
        ];
        Ok(PyDisturbance {
            inner: Disturbance::CurrentSeries(s),
            kind: "current_series",
            rebuild: disturbance_rebuild(py, "current_series", args)?,
        })
    }

    /// Pickle support: the static constructor call.
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        reduce(py, &self.rebuild)
    }

    /// Equal: the same kind and data.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        crate::same_inner(self, other, |o: &Self| &o.inner)
    }
    /// The kind name.
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind
    }
    /// Generalized disturbance forces at time `t` on `vehicle`.
    fn forces(&self, t: f64, vehicle: PyRef<'_, PyDoPan>) -> [f64; 5] {
        self.inner.forces(t, &vehicle.inner)
    }
}

/// The plant a 3-D simulation integrates: vehicle + disturbance, saturating
/// the commanded forces.
#[pyclass(name = "DoPanPlant", module = "auvpath._core", frozen)]
#[derive(Clone)]
pub struct PyDoPanPlant {
    pub inner: DoPanPlant,
    rebuild: Rebuild,
}

#[pymethods]
impl PyDoPanPlant {
    #[new]
    #[pyo3(signature = (vehicle, disturbance = None))]
    fn new(
        py: Python<'_>,
        vehicle: PyRef<'_, PyDoPan>,
        disturbance: Option<PyRef<'_, PyDisturbance>>,
    ) -> PyResult<Self> {
        let rebuild = rebuild!(py, Self, (vehicle), { disturbance });
        let d = disturbance
            .map(|d| d.inner.clone())
            .unwrap_or(Disturbance::None);
        Ok(PyDoPanPlant {
            inner: DoPanPlant::new(vehicle.inner, d).map_err(config_err)?,
            rebuild,
        })
    }

    /// Pickle support: the constructor call.
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        reduce(py, &self.rebuild)
    }

    /// Equal: the same vehicle and disturbance.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        crate::same_inner(self, other, |o: &Self| &o.inner)
    }

    /// ẋ for state (x, y, z, theta, psi, u, v, w, q, r), commanded (tau_u, tau_q, tau_r), time t.
    #[pyo3(signature = (state, command, t = 0.0))]
    fn derivative(&self, state: [f64; 10], command: [f64; 3], t: f64) -> PyResult<[f64; 10]> {
        plant_derivative(&self.inner, t, state, &forces(command))
    }

    /// One control period from time `t`: `substeps` RK4 steps over `dt`, command held.
    #[pyo3(signature = (state, command, dt, t = 0.0, substeps = 1))]
    fn step(
        &self,
        state: [f64; 10],
        command: [f64; 3],
        dt: f64,
        t: f64,
        substeps: u32,
    ) -> PyResult<[f64; 10]> {
        plant_step(&self.inner, t, state, &forces(command), dt, substeps)
    }

    /// The forces that act for a command (saturated).
    fn applied(&self, command: [f64; 3]) -> (f64, f64, f64) {
        let f = self.inner.applied(&forces(command));
        (f.tau_u, f.tau_q, f.tau_r)
    }

    /// In a current, the velocity relative to the water (u_r, v_r, w_r) of
    /// `state` at time `t` (a DVL in water-track); `None` without one.
    #[pyo3(signature = (state, t = 0.0))]
    fn water_velocity(&self, state: [f64; 10], t: f64) -> Option<(f64, f64, f64)> {
        self.inner
            .water_velocity(t, &State::from(state))
            .map(|[u, v, w]| (u, v, w))
    }
}

// ---------------------------------------------------------------- 3-D paths

/// Base class of the 3-D paths. `varpi` is the path's own parameter.
#[pyclass(name = "Path3", module = "auvpath._core", subclass, frozen)]
pub struct PyPath3 {
    pub inner: Path3,
    rebuild: Rebuild,
}

#[pymethods]
impl PyPath3 {
    /// Pickle support: the constructor call.
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        reduce(py, &self.rebuild)
    }

    /// Equal: the same class and geometry.
    fn __eq__(slf: &Bound<'_, Self>, other: &Bound<'_, PyAny>) -> bool {
        other.get_type().is(slf.get_type())
            && other
                .cast::<PyPath3>()
                .map(|o| o.get().inner == slf.get().inner)
                .unwrap_or(false)
    }

    /// (P, P′, P″, P‴) at `varpi`, each an (x, y, z) tuple.
    #[allow(clippy::type_complexity)]
    fn point(&self, varpi: f64) -> ([f64; 3], [f64; 3], [f64; 3], [f64; 3]) {
        let p = self.inner.point(varpi);
        (p.p.into(), p.d1.into(), p.d2.into(), p.d3.into())
    }

    /// Path frame at `varpi`: dict(x, y, z, psi_p, theta_p, c1, c2, speed).
    fn frame<'py>(&self, py: Python<'py>, varpi: f64) -> PyResult<Bound<'py, PyDict>> {
        let f = Frame3::from_point(&self.inner.point(varpi))
            .ok_or_else(|| run_err(RunError::PathNotRegular { mu: varpi }))?;
        let d = PyDict::new(py);
        d.set_item("x", f.p[0])?;
        d.set_item("y", f.p[1])?;
        d.set_item("z", f.p[2])?;
        d.set_item("psi_p", f.psi_p)?;
        d.set_item("theta_p", f.theta_p)?;
        d.set_item("c1", f.c1)?;
        d.set_item("c2", f.c2)?;
        d.set_item("speed", f.speed)?;
        Ok(d)
    }

    /// Positions P(ϖ) at every ϖ of a 1-D array: an (N, 3) float64 array.
    fn sample<'py>(
        &self,
        py: Python<'py>,
        varpi: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let v = varpi.as_slice()?;
        let mut out = Vec::with_capacity(v.len() * 3);
        for &m in v {
            out.extend_from_slice(self.inner.point(m).p.as_slice());
        }
        PyArray1::from_vec(py, out).reshape([v.len(), 3])
    }
}

/// 3-D straight line from `start` along `direction`; ϖ = arc length.
#[pyclass(name = "Line3", module = "auvpath._core", extends = PyPath3, frozen)]
pub struct PyLine3;

#[pymethods]
impl PyLine3 {
    #[new]
    fn new(py: Python<'_>, start: [f64; 3], direction: [f64; 3]) -> PyResult<(Self, PyPath3)> {
        let rebuild = rebuild!(py, PyLine3, (start, direction), {});
        let p = Line3::new(start, direction).map_err(config_err)?;
        Ok((
            PyLine3,
            PyPath3 {
                inner: p.into(),
                rebuild,
            },
        ))
    }
}

/// Helix x = cx + R cos(cϖ), y = cy + R sin(cϖ), z = z0 + dz·ϖ.
#[pyclass(name = "Helix", module = "auvpath._core", extends = PyPath3, frozen)]
pub struct PyHelix;

#[pymethods]
impl PyHelix {
    #[new]
    #[pyo3(signature = (radius, c, z0, dz, center = [0.0, 0.0]))]
    fn new(
        py: Python<'_>,
        radius: f64,
        c: f64,
        z0: f64,
        dz: f64,
        center: [f64; 2],
    ) -> PyResult<(Self, PyPath3)> {
        let rebuild = rebuild!(py, PyHelix, (radius, c, z0, dz), { center });
        let p = Helix::new(center, radius, c, z0, dz).map_err(config_err)?;
        Ok((
            PyHelix,
            PyPath3 {
                inner: p.into(),
                rebuild,
            },
        ))
    }
}

/// Quintic C⁴ spline through 3-D waypoints; ϖ = cumulative chord length.
#[pyclass(name = "Waypoints3", module = "auvpath._core", extends = PyPath3, frozen)]
pub struct PyWaypoints3 {
    knots: Vec<f64>,
}

#[pymethods]
impl PyWaypoints3 {
    #[new]
    fn new(py: Python<'_>, points: Vec<[f64; 3]>) -> PyResult<(Self, PyPath3)> {
        let rebuild = rebuild!(py, PyWaypoints3, (points), {});
        let s = Spline3::new(&points).map_err(config_err)?;
        let knots = s.knots().to_vec();
        Ok((
            PyWaypoints3 { knots },
            PyPath3 {
                inner: s.into(),
                rebuild,
            },
        ))
    }
    /// ϖ at each waypoint.
    #[getter]
    fn knots(&self) -> Vec<f64> {
        self.knots.clone()
    }
}

/// Straight legs between 3-D waypoints; ϖ = arc length. The 3-D LOS
/// controller moves its target to the next leg when the vehicle is within
/// `switch_radius` of the next waypoint (MSS's R_switch) or passes the leg's
/// end.
#[pyclass(name = "Polyline3", module = "auvpath._core", extends = PyPath3, frozen)]
pub struct PyPolyline3 {
    knots: Vec<f64>,
}

#[pymethods]
impl PyPolyline3 {
    #[new]
    #[pyo3(signature = (points, switch_radius = 0.0))]
    fn new(py: Python<'_>, points: Vec<[f64; 3]>, switch_radius: f64) -> PyResult<(Self, PyPath3)> {
        let rebuild = rebuild!(py, PyPolyline3, (points), { switch_radius });
        let s = Polyline3::new(&points, switch_radius).map_err(config_err)?;
        let knots = s.knots().to_vec();
        Ok((
            PyPolyline3 { knots },
            PyPath3 {
                inner: s.into(),
                rebuild,
            },
        ))
    }
    /// ϖ at each waypoint (the cumulative leg lengths).
    #[getter]
    fn knots(&self) -> Vec<f64> {
        self.knots.clone()
    }
}

// ---------------------------------------------------------------- controllers

/// Kinematic-layer keyword overrides shared by both 3-D controllers.
#[derive(Default, Clone, Copy)]
struct KinArgs {
    u_d: Option<f64>,
    k1: Option<f64>,
    k2: Option<f64>,
    k3: Option<f64>,
    psi_a: Option<f64>,
    theta_a: Option<f64>,
    k_psi: Option<f64>,
    k_theta: Option<f64>,
    gamma: Option<f64>,
    rate_limit: Option<f64>,
    cos_theta_e: Option<bool>,
    t_f: Option<f64>,
    pitch_limit: Option<f64>,
}

fn set<T: Copy>(dst: &mut T, v: Option<T>) {
    if let Some(v) = v {
        *dst = v;
    }
}

fn kinematic(
    base: Kinematic3Config,
    a: &KinArgs,
    flow_rates: Option<&str>,
) -> PyResult<Kinematic3Config> {
    let mut k = base;
    set(&mut k.u_d, a.u_d);
    set(&mut k.k1, a.k1);
    set(&mut k.k2, a.k2);
    set(&mut k.k3, a.k3);
    set(&mut k.psi_a, a.psi_a);
    set(&mut k.theta_a, a.theta_a);
    set(&mut k.k_psi, a.k_psi);
    set(&mut k.k_theta, a.k_theta);
    set(&mut k.gamma, a.gamma);
    set(&mut k.cos_theta_e, a.cos_theta_e);
    set(&mut k.pitch_limit, a.pitch_limit);
    if let Some(l) = a.rate_limit {
        // 0 or inf: no limit.
        k.rate_limit = if l == 0.0 || l.is_infinite() {
            None
        } else {
            Some(l)
        };
    }
    let t_f = match k.flow_rates {
        FlowRates::Filtered { t_f } => t_f,
        FlowRates::Imu => 0.1,
    };
    k.flow_rates = match flow_rates {
        None => k.flow_rates,
        Some("filtered") => FlowRates::Filtered { t_f },
        Some("imu") => FlowRates::Imu,
        Some(other) => {
            return Err(ConfigError::new_err((
                format!("flow_rates = {other:?}: allowed \"filtered\" or \"imu\""),
                "flow_rates",
            )))
        }
    };
    if let (Some(t), FlowRates::Filtered { .. }) = (a.t_f, k.flow_rates) {
        k.flow_rates = FlowRates::Filtered { t_f: t };
    }
    Ok(k)
}

fn diagnostics3<'py>(py: Python<'py>, d: &Diagnostics3) -> PyResult<Bound<'py, PyDict>> {
    let k = &d.kin;
    let out = PyDict::new(py);
    for (name, v) in [
        ("varpi", k.varpi),
        ("xe", k.xe),
        ("ye", k.ye),
        ("ze", k.ze),
        ("psi_e", k.psi_e),
        ("theta_e", k.theta_e),
        ("psi_app", k.psi_app),
        ("theta_app", k.theta_app),
        ("alpha", k.alpha),
        ("beta", k.beta),
        ("alphadot", k.alphadot),
        ("betadot", k.betadot),
        ("vt", k.vt),
        ("sdot", k.sdot),
        ("u_d", k.u_d),
        ("q_d", k.q_d),
        ("r_d", k.r_d),
        ("V", k.lyapunov),
        ("u_e", d.errors[0]),
        ("q_e", d.errors[1]),
        ("r_e", d.errors[2]),
    ] {
        out.set_item(name, v)?;
    }
    Ok(out)
}

/// The `config` names of `presets::CONFIGS_3D` for which `has` holds, quoted.
fn config_names(has: impl Fn(&Config3) -> bool) -> String {
    let names: Vec<String> = CONFIGS_3D
        .iter()
        .filter(|c| has(c))
        .map(|c| format!("{:?}", c.name))
        .collect();
    names.join(", ")
}

/// The fuzzy controller's preset of a `config` name (`presets::CONFIGS_3D`).
fn fuzzy_preset(s: &str) -> PyResult<FuzzyConfig> {
    CONFIGS_3D
        .iter()
        .find(|c| c.name == s)
        .map(|c| c.fuzzy)
        .ok_or_else(|| {
            ConfigError::new_err((
                format!("config = {s:?}: allowed {}", config_names(|_| true)),
                "config",
            ))
        })
}

/// The FSMC's kinematic layer of a `config` name (`presets::CONFIGS_3D`;
/// the FSMC's `config` selects only its kinematic layer).
fn fsmc_kinematic(s: &str) -> PyResult<Kinematic3Config> {
    match CONFIGS_3D.iter().find(|c| c.name == s) {
        Some(Config3 { fsmc: Some(k), .. }) => Ok(*k),
        found => {
            let why = if found.is_some() {
                "a configuration of the fuzzy controller only; the FSMC's config selects its kinematic layer"
            } else {
                "unknown"
            };
            Err(ConfigError::new_err((
                format!(
                    "config = {s:?}: {why}: allowed {}",
                    config_names(|c| c.fsmc.is_some())
                ),
                "config",
            )))
        }
    }
}

controller_class! {
    /// Z21 indirect adaptive fuzzy controller with input saturation:
    /// `step(state, dt) -> (tau_u, tau_q, tau_r)` (commanded, before saturation).
    /// `config = "practical"` (the working design, acceleration units),
    /// `"practical_si"` (issue 4's design, SI) or `"paper"` (Z21 as printed);
    /// every other keyword overrides that preset.
    PyFuzzy("FuzzyController", AdaptiveFuzzy<Path3>, Diagnostics3, state = 10)
    step -> (f64, f64, f64) = |c| (c.tau_u, c.tau_q, c.tau_r);
    {

    #[new]
    #[pyo3(signature = (
        path, *, config = "practical", varpi0 = 0.0, flow_rates = None,
        u_d = None, k1 = None, k2 = None, k3 = None, psi_a = None, theta_a = None, k_psi = None, k_theta = None,
        gamma = None, rate_limit = None, cos_theta_e = None, t_f = None, pitch_limit = None,
        k4 = None, k5 = None, k6 = None,
        zeta_xiu = None, zeta_Du = None, zeta_gu = None, zeta_xiq = None, zeta_Dq = None, zeta_gq = None,
        zeta_xir = None, zeta_Dr = None, zeta_gr = None,
        boundary = None, g_max = None, dead_zone = None, g0 = None, D0 = None, span = None, units = None,
        model = None, velocity = "water"
    ))]
    #[allow(clippy::too_many_arguments, non_snake_case)]
    fn new(
        py: Python<'_>,
        path: PyRef<'_, PyPath3>,
        config: &str,
        varpi0: f64,
        flow_rates: Option<&str>,
        u_d: Option<f64>,
        k1: Option<f64>,
        k2: Option<f64>,
        k3: Option<f64>,
        psi_a: Option<f64>,
        theta_a: Option<f64>,
        k_psi: Option<f64>,
        k_theta: Option<f64>,
        gamma: Option<f64>,
        rate_limit: Option<f64>,
        cos_theta_e: Option<bool>,
        t_f: Option<f64>,
        pitch_limit: Option<f64>,
        k4: Option<f64>,
        k5: Option<f64>,
        k6: Option<f64>,
        zeta_xiu: Option<f64>,
        zeta_Du: Option<f64>,
        zeta_gu: Option<f64>,
        zeta_xiq: Option<f64>,
        zeta_Dq: Option<f64>,
        zeta_gq: Option<f64>,
        zeta_xir: Option<f64>,
        zeta_Dr: Option<f64>,
        zeta_gr: Option<f64>,
        boundary: Option<[f64; 3]>,
        g_max: Option<f64>,
        dead_zone: Option<[f64; 3]>,
        g0: Option<[f64; 3]>,
        D0: Option<[f64; 3]>,
        span: Option<[f64; 3]>,
        units: Option<&str>,
        model: Option<PyRef<'_, PyDoPan>>,
        velocity: &str,
    ) -> PyResult<Self> {
        let r = rebuild!(py, Self, (path), {
            config, varpi0, flow_rates, u_d, k1, k2, k3, psi_a, theta_a, k_psi, k_theta,
            gamma, rate_limit, cos_theta_e, t_f, pitch_limit, k4, k5, k6,
            zeta_xiu, zeta_Du, zeta_gu, zeta_xiq, zeta_Dq, zeta_gq, zeta_xir, zeta_Dr, zeta_gr,
            boundary, g_max, dead_zone, g0, D0, span, units, model, velocity
        });
        let velocity = parse_velocity(velocity)?;
        let mut c = fuzzy_preset(config)?;
        let ka = KinArgs {
            u_d,
            k1,
            k2,
            k3,
            psi_a,
            theta_a,
            k_psi,
            k_theta,
            gamma,
            rate_limit,
            cos_theta_e,
            t_f,
            pitch_limit,
        };
        c.kinematic = kinematic(c.kinematic, &ka, flow_rates)?;
        set(&mut c.k[0], k4);
        set(&mut c.k[1], k5);
        set(&mut c.k[2], k6);
        set(&mut c.zeta_xi[0], zeta_xiu);
        set(&mut c.zeta_xi[1], zeta_xiq);
        set(&mut c.zeta_xi[2], zeta_xir);
        set(&mut c.zeta_d[0], zeta_Du);
        set(&mut c.zeta_d[1], zeta_Dq);
        set(&mut c.zeta_d[2], zeta_Dr);
        set(&mut c.zeta_g[0], zeta_gu);
        set(&mut c.zeta_g[1], zeta_gq);
        set(&mut c.zeta_g[2], zeta_gr);
        set(&mut c.g0, g0);
        set(&mut c.d0, D0);
        set(&mut c.span, span);
        match &mut c.law {
            FuzzyLaw::Practical {
                boundary: b,
                g_max: g,
            }
            | FuzzyLaw::CertaintyEquivalent {
                boundary: b,
                g_max: g,
                ..
            } => {
                set(b, boundary);
                set(g, g_max);
            }
            FuzzyLaw::Paper => {
                if boundary.is_some() || g_max.is_some() {
                    return Err(ConfigError::new_err((
                        "boundary and g_max belong to the practical laws (config = \"practical\" or \"practical_si\"); the paper law uses sign() and an unbounded g",
                        if boundary.is_some() { "boundary" } else { "g_max" },
                    )));
                }
            }
        }
        match (&mut c.law, dead_zone) {
            (FuzzyLaw::CertaintyEquivalent { dead_zone: d, .. }, nd) => set(d, nd),
            (_, None) => {}
            (_, Some(_)) => {
                return Err(ConfigError::new_err((
                    "dead_zone belongs to the certainty-equivalent law (config = \"practical\")",
                    "dead_zone",
                )))
            }
        }
        let vehicle = model.map(|m| m.inner).unwrap_or_else(DoPan::do_pan);
        // Unset: the preset's units (acceleration for "practical", with the
        // controller model's inertias; SI for the others).
        let units = units.unwrap_or(if c.scale == [1.0; 3] {
            "si"
        } else {
            "acceleration"
        });
        c.scale = match units {
            "si" => [1.0; 3],
            "acceleration" => {
                let p = vehicle.params();
                [p.m11, p.m55, p.m66]
            }
            _ => {
                return Err(ConfigError::new_err((
                    format!("units = {units:?}: allowed \"si\" or \"acceleration\""),
                    "units",
                )))
            }
        };
        AdaptiveFuzzy::new(path.inner.clone(), c, varpi0)
            .map(|c| Self::wrap(c.with_velocity(velocity), r))
            .map_err(config_err)
    }

    /// Diagnostics of the last tick, with the adaptive states.
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = diagnostics3(py, &self.last)?;
        let ch = self.inner.channels();
        d.set_item("D_hat", ch.iter().map(|c| c.d).collect::<Vec<_>>())?;
        d.set_item("g_hat", ch.iter().map(|c| c.g).collect::<Vec<_>>())?;
        d.set_item("fuzzy", ch.iter().map(|c| c.approx).collect::<Vec<_>>())?;
        d.set_item(
            "xi_hat",
            ch.iter()
                .map(|c| c.xi.iter().copied().collect::<Vec<_>>())
                .collect::<Vec<_>>(),
        )?;
        Ok(d)
    }

    /// Current ϖ.
    #[getter]
    fn varpi(&self) -> f64 {
        self.inner.kinematic().varpi()
    }

    /// Whether this controller reads the IMU (`flow_rates = "imu"`): then
    /// call `observe_rates(plant.derivative(state, last_command, t))` before each step.
    #[getter]
    fn uses_rates(&self) -> bool {
        self.inner.uses_rates()
    }

    /// Feed the plant's state derivative (IMU reading) for the next step.
    fn observe_rates(&mut self, xdot: [f64; 10]) {
        self.inner.observe_rates(&State::from(xdot));
    }

    /// Feed the water-relative velocity (u_r, v_r, w_r) that goes with the
    /// next step's state (`plant.water_velocity(state, t)` in a current).
    fn observe_water_velocity(&mut self, nu_r: [f64; 3]) {
        self.inner.observe_water_velocity(&nu_r);
    }
    }
}

controller_class! {
    /// Fuzzy sliding-mode baseline (Z21 eq. 43–44) with nominal `model`:
    /// `step(state, dt) -> (tau_u, tau_q, tau_r)`. `config` picks the kinematic
    /// layer ("practical" or "paper"); other keywords override.
    PyFsmc("FsmcController", FuzzySmc<Path3>, Diagnostics3, state = 10)
    step -> (f64, f64, f64) = |c| (c.tau_u, c.tau_q, c.tau_r);
    {

    #[new]
    #[pyo3(signature = (
        model, path, *, config = "practical", varpi0 = 0.0, flow_rates = None,
        u_d = None, k1 = None, k2 = None, k3 = None, psi_a = None, theta_a = None, k_psi = None, k_theta = None,
        gamma = None, rate_limit = None, cos_theta_e = None, t_f = None, pitch_limit = None,
        k1f = None, k2f = None, k3f = None, k4f = None, k5f = None, k6f = None,
        zeta_uf = None, zeta_qf = None, zeta_rf = None, span = None, t_fd = None, velocity = "water"
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        model: PyRef<'_, PyDoPan>,
        path: PyRef<'_, PyPath3>,
        config: &str,
        varpi0: f64,
        flow_rates: Option<&str>,
        u_d: Option<f64>,
        k1: Option<f64>,
        k2: Option<f64>,
        k3: Option<f64>,
        psi_a: Option<f64>,
        theta_a: Option<f64>,
        k_psi: Option<f64>,
        k_theta: Option<f64>,
        gamma: Option<f64>,
        rate_limit: Option<f64>,
        cos_theta_e: Option<bool>,
        t_f: Option<f64>,
        pitch_limit: Option<f64>,
        k1f: Option<f64>,
        k2f: Option<f64>,
        k3f: Option<f64>,
        k4f: Option<f64>,
        k5f: Option<f64>,
        k6f: Option<f64>,
        zeta_uf: Option<f64>,
        zeta_qf: Option<f64>,
        zeta_rf: Option<f64>,
        span: Option<[f64; 3]>,
        t_fd: Option<f64>,
        velocity: &str,
    ) -> PyResult<Self> {
        let r = rebuild!(py, Self, (model, path), {
            config, varpi0, flow_rates, u_d, k1, k2, k3, psi_a, theta_a, k_psi, k_theta,
            gamma, rate_limit, cos_theta_e, t_f, pitch_limit, k1f, k2f, k3f, k4f, k5f, k6f,
            zeta_uf, zeta_qf, zeta_rf, span, t_fd, velocity
        });
        let velocity = parse_velocity(velocity)?;
        let base = fsmc_kinematic(config)?;
        let mut c = FsmcConfig::Z21;
        let ka = KinArgs {
            u_d,
            k1,
            k2,
            k3,
            psi_a,
            theta_a,
            k_psi,
            k_theta,
            gamma,
            rate_limit,
            cos_theta_e,
            t_f,
            pitch_limit,
        };
        c.kinematic = kinematic(base, &ka, flow_rates)?;
        for (i, v) in [k1f, k2f, k3f, k4f, k5f, k6f].into_iter().enumerate() {
            set(&mut c.kf[i], v);
        }
        set(&mut c.zeta[0], zeta_uf);
        set(&mut c.zeta[1], zeta_qf);
        set(&mut c.zeta[2], zeta_rf);
        set(&mut c.span, span);
        set(&mut c.t_f, t_fd);
        FuzzySmc::new(model.inner, path.inner.clone(), c, varpi0)
            .map(|c| Self::wrap(c.with_velocity(velocity), r))
            .map_err(config_err)
    }

    /// Diagnostics of the last tick (with rho = ξ̂ᵀS per channel).
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = diagnostics3(py, &self.last)?;
        d.set_item("rho", self.inner.rho().to_vec())?;
        Ok(d)
    }

    /// Current ϖ.
    #[getter]
    fn varpi(&self) -> f64 {
        self.inner.kinematic().varpi()
    }

    /// Whether this controller reads the IMU (see FuzzyController.uses_rates).
    #[getter]
    fn uses_rates(&self) -> bool {
        self.inner.uses_rates()
    }

    /// Feed the plant's state derivative (IMU reading) for the next step.
    fn observe_rates(&mut self, xdot: [f64; 10]) {
        self.inner.observe_rates(&State::from(xdot));
    }

    /// Feed the water-relative velocity (u_r, v_r, w_r) that goes with the
    /// next step's state (`plant.water_velocity(state, t)` in a current).
    fn observe_water_velocity(&mut self, nu_r: [f64; 3]) {
        self.inner.observe_water_velocity(&nu_r);
    }
    }
}

/// The 3-D LOS law of a scenario's `guidance`.
fn parse_los3_guidance(guidance: &str) -> PyResult<Los3Guidance> {
    match guidance {
        "alos" => Ok(Los3Guidance::Alos),
        "ilos" => Ok(Los3Guidance::Ilos),
        _ => Err(ConfigError::new_err((
            format!(
                "guidance = {guidance:?}: allowed \"alos\" or \"ilos\" (3-D; PLOS is 2-D only)"
            ),
            "guidance",
        ))),
    }
}

/// The names of the estimate columns of a 3-D LOS run.
pub(crate) fn los3_estimate_names(g: Los3Guidance) -> [&'static str; 2] {
    match g {
        Los3Guidance::Alos => ["beta_hat", "alpha_hat"],
        Los3Guidance::Ilos => ["y_int", "z_int"],
    }
}

/// `Los3Config::DEFAULT`, for the signature defaults.
const LOS3: Los3Config = Los3Config::DEFAULT;

controller_class! {
    /// 3-D line-of-sight guidance (ALOS, ILOS; SPEC §12, Fossen & Aguiar 2024)
    /// with pitch, yaw and surge autopilots on the nominal `model`:
    /// `step(state, dt) -> (tau_u, tau_q, tau_r)` (commanded, before saturation).
    PyLos3("Los3Controller", Los3<Path3>, Los3Diagnostics, state = 10)
    step -> (f64, f64, f64) = |c| (c.tau_u, c.tau_q, c.tau_r);
    {

    #[new]
    #[pyo3(signature = (
        model, path, *, guidance = "alos", lookahead_h = LOS3.lookahead_h,
        lookahead_v = LOS3.lookahead_v, gamma_h = LOS3.gamma_h, gamma_v = LOS3.gamma_v,
        kappa_h = LOS3.kappa_h, kappa_v = LOS3.kappa_v, projection_bound = LOS3.projection_bound,
        projection_margin = LOS3.projection_margin, k_psi = LOS3.k_psi, k_r = LOS3.k_r,
        k_i_psi = LOS3.k_i_psi, k_theta = LOS3.k_theta, k_q = LOS3.k_q,
        k_i_theta = LOS3.k_i_theta, u_d = LOS3.u_d, k_u = LOS3.k_u, k_s = LOS3.k_s,
        rate_filter = LOS3.rate_filter, varpi0 = 0.0
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        model: PyRef<'_, PyDoPan>,
        path: PyRef<'_, PyPath3>,
        guidance: &str,
        lookahead_h: f64,
        lookahead_v: f64,
        gamma_h: f64,
        gamma_v: f64,
        kappa_h: f64,
        kappa_v: f64,
        projection_bound: f64,
        projection_margin: f64,
        k_psi: f64,
        k_r: f64,
        k_i_psi: f64,
        k_theta: f64,
        k_q: f64,
        k_i_theta: f64,
        u_d: f64,
        k_u: f64,
        k_s: f64,
        rate_filter: f64,
        varpi0: f64,
    ) -> PyResult<Self> {
        let r = rebuild!(py, Self, (model, path), {
            guidance, lookahead_h, lookahead_v, gamma_h, gamma_v, kappa_h, kappa_v,
            projection_bound, projection_margin, k_psi, k_r, k_i_psi, k_theta, k_q, k_i_theta,
            u_d, k_u, k_s, rate_filter, varpi0
        });
        let cfg = Los3Config {
            guidance: parse_los3_guidance(guidance)?,
            lookahead_h, lookahead_v, gamma_h, gamma_v, kappa_h, kappa_v, projection_bound,
            projection_margin, k_psi, k_r, k_i_psi, k_theta, k_q, k_i_theta, u_d, k_u, k_s,
            rate_filter,
        };
        Los3::new(model.inner, path.inner.clone(), cfg, varpi0)
            .map(|c| Self::wrap(c, r))
            .map_err(config_err)
    }

    /// Diagnostics of the last tick: varpi, xe, ye, ze, psi_e, theta_e,
    /// alpha, beta (SPEC §8), vt, sdot, psi_d, theta_d, psi_d_dot,
    /// theta_d_dot, q_d, r_d, q_d_dot, r_d_dot and the estimates used
    /// (beta_hat, alpha_hat for ALOS; y_int, z_int for ILOS).
    #[getter]
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = &self.last;
        let g = &d.signals;
        let out = PyDict::new(py);
        for (name, v) in [
            ("varpi", d.varpi),
            ("xe", g.d_e[0]),
            ("ye", g.d_e[1]),
            ("ze", g.d_e[2]),
            ("psi_e", g.psi_e),
            ("theta_e", g.theta_e),
            ("alpha", g.alpha),
            ("beta", g.beta),
            ("vt", g.vt),
            ("sdot", g.sdot),
            ("psi_d", g.psi_d),
            ("theta_d", g.theta_d),
            ("psi_d_dot", g.psi_d_dot),
            ("theta_d_dot", g.theta_d_dot),
            ("q_d", d.q_d),
            ("r_d", d.r_d),
            ("q_d_dot", d.q_d_dot),
            ("r_d_dot", d.r_d_dot),
        ] {
            out.set_item(name, v)?;
        }
        let names = los3_estimate_names(self.inner.config().guidance);
        out.set_item(names[0], d.estimates[0])?;
        out.set_item(names[1], d.estimates[1])?;
        Ok(out)
    }

    /// Current ϖ.
    #[getter]
    fn varpi(&self) -> f64 {
        self.inner.varpi()
    }

    /// The current estimates: (beta_hat, alpha_hat) rad (ALOS) or (y_int, z_int) m (ILOS).
    #[getter]
    fn estimates(&self) -> (f64, f64) {
        let e = self.inner.estimates();
        (e[0], e[1])
    }

    /// The guidance law: "alos" or "ilos".
    #[getter]
    fn guidance(&self) -> &'static str {
        match self.inner.config().guidance {
            Los3Guidance::Alos => "alos",
            Los3Guidance::Ilos => "ilos",
        }
    }

    /// Feed the water-relative velocity (u_r, v_r, w_r) that goes with the
    /// next step's state (`plant.water_velocity(state, t)` in a current): the
    /// autopilots act on it.
    fn observe_water_velocity(&mut self, nu_r: [f64; 3]) {
        self.inner.observe_water_velocity(&nu_r);
    }
    }
}

// ---------------------------------------------------------------- whole run

pub const COLUMNS_3D: [&str; 38] = [
    "t",
    "x",
    "y",
    "z",
    "theta",
    "psi",
    "u",
    "v",
    "w",
    "q",
    "r",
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
    "tau_u",
    "tau_q",
    "tau_r",
    "tau_u_applied",
    "tau_q_applied",
    "tau_r_applied",
    "vt",
    "u_r",
    "v_r",
    "w_r",
];

/// The three actuated channels (commanded columns; `<name>_applied` after saturation).
pub const CHANNELS_3D: [&str; 3] = ["tau_u", "tau_q", "tau_r"];

struct Record3 {
    cols: [Vec<f64>; 38],
    /// Per-channel histories (N×3): D̂, ĝ, ξ̂ᵀS (fuzzy) or ρ̂ (FSMC).
    d_hat: Vec<f64>,
    g_hat: Vec<f64>,
    fuzzy: Vec<f64>,
    /// ψ_d, θ_d and the two estimates of a LOS run (empty otherwise).
    los: [Vec<f64>; 4],
}

impl Record3 {
    fn new(n: usize) -> Self {
        Record3 {
            cols: std::array::from_fn(|_| Vec::with_capacity(n)),
            d_hat: Vec::with_capacity(3 * n),
            g_hat: Vec::with_capacity(3 * n),
            fuzzy: Vec::with_capacity(3 * n),
            los: std::array::from_fn(|_| Vec::new()),
        }
    }
    /// The record of a LOS run: its columns, and ψ_d, θ_d, the estimates.
    fn los(n: usize) -> Self {
        Record3 {
            cols: std::array::from_fn(|_| Vec::with_capacity(n)),
            d_hat: Vec::new(),
            g_hat: Vec::new(),
            fuzzy: Vec::new(),
            los: std::array::from_fn(|_| Vec::with_capacity(n)),
        }
    }
    /// One sample of a LOS run on `plant` (the true state `x`; its velocity
    /// through the water and the applied forces from the plant): the columns
    /// the LOS controller has; those of the Lapierre kinematic layer it has
    /// not (psi_app, theta_app, alphadot, betadot, V) are NaN.
    #[inline]
    pub(crate) fn push_los(
        &mut self,
        plant: &DoPanPlant,
        t: f64,
        x: &State,
        cmd: &Forces3,
        u_d: f64,
        d: &Los3Diagnostics,
    ) {
        let (nu_r, applied) = (plant.velocity_through_water(t, x), plant.applied(cmd));
        let g = &d.signals;
        let nan = f64::NAN;
        let row = [
            t,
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
            d.varpi,
            g.d_e[0],
            g.d_e[1],
            g.d_e[2],
            g.psi_e,
            g.theta_e,
            nan,
            nan,
            g.alpha,
            g.beta,
            nan,
            nan,
            g.sdot,
            u_d,
            d.q_d,
            d.r_d,
            nan,
            cmd.tau_u,
            cmd.tau_q,
            cmd.tau_r,
            applied.tau_u,
            applied.tau_q,
            applied.tau_r,
            g.vt,
            nu_r[0],
            nu_r[1],
            nu_r[2],
        ];
        push_row(&mut self.cols, row);
        let extra = [g.psi_d, g.theta_d, d.estimates[0], d.estimates[1]];
        push_row(&mut self.los, extra);
    }
    /// One sample on `plant` (the true state `x`; its velocity through the
    /// water and the applied forces from the plant).
    #[inline]
    pub(crate) fn push(
        &mut self,
        plant: &DoPanPlant,
        t: f64,
        x: &State,
        cmd: &Forces3,
        d: &Diagnostics3,
    ) {
        let (nu_r, applied) = (plant.velocity_through_water(t, x), plant.applied(cmd));
        let k = &d.kin;
        let row = [
            t,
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
            cmd.tau_u,
            cmd.tau_q,
            cmd.tau_r,
            applied.tau_u,
            applied.tau_q,
            applied.tau_r,
            k.vt,
            nu_r[0],
            nu_r[1],
            nu_r[2],
        ];
        push_row(&mut self.cols, row);
    }
}

fn run3<C, S>(
    plant: &DoPanPlant,
    ctrl: &mut C,
    x0: &State,
    cfg: &SimConfig,
    n: usize,
    mut extra: S,
) -> (Record3, Outcome)
where
    C: Controller<10, Command = Forces3, Diagnostics = Diagnostics3>,
    S: FnMut(&mut Record3, &C),
{
    let mut rec = Record3::new(n);
    let out = run(plant, ctrl, x0, cfg, |s| {
        rec.push(plant, s.t, s.state, s.command, s.diagnostics);
        extra(&mut rec, s.controller);
    });
    (rec, out)
}

/// Run a whole 3-D scenario in Rust (GIL released). Returns a dict of
/// float64 arrays (see `_core.pyi`), plus `status`, `message`, `fail_step`.
/// The plant and controller passed in are not modified.
#[pyfunction]
#[pyo3(signature = (plant, controller, initial, dt, duration, substeps = 1))]
pub fn simulate_3d<'py>(
    py: Python<'py>,
    plant: PyRef<'py, PyDoPanPlant>,
    controller: &Bound<'py, PyAny>,
    initial: [f64; 10],
    dt: f64,
    duration: f64,
    substeps: u32,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = run_config(&initial, dt, duration, substeps)?;
    if initial[3].abs() >= std::f64::consts::FRAC_PI_2 - 1e-9 {
        return Err(ConfigError::new_err((
            format!("initial.theta = {}: out of range, allowed (-pi/2, pi/2) (the Euler kinematics are singular at ±pi/2)", initial[3]),
            "initial.theta",
        )));
    }
    let x0 = State::from(initial);
    let n = cfg.samples();
    let p = plant.inner.clone();
    let (rec, outcome, kind) = if let Ok(c) = controller.cast::<PyFuzzy>() {
        let mut ctrl = c.borrow().inner.clone();
        let (r, o) = py.detach(move || {
            run3(
                &p,
                &mut ctrl,
                &x0,
                &cfg,
                n,
                |rec, c: &AdaptiveFuzzy<Path3>| {
                    for ch in c.channels() {
                        rec.d_hat.push(ch.d);
                        rec.g_hat.push(ch.g);
                        rec.fuzzy.push(ch.approx);
                    }
                },
            )
        });
        (r, o, "fuzzy")
    } else if let Ok(c) = controller.cast::<PyFsmc>() {
        let mut ctrl = c.borrow().inner.clone();
        let (r, o) = py.detach(move || {
            run3(&p, &mut ctrl, &x0, &cfg, n, |rec, c: &FuzzySmc<Path3>| {
                rec.fuzzy.extend_from_slice(&c.rho())
            })
        });
        (r, o, "fsmc")
    } else if let Ok(c) = controller.cast::<PyLos3>() {
        let mut ctrl = c.borrow().inner.clone();
        let u_d = ctrl.config().u_d;
        let names = los3_estimate_names(ctrl.config().guidance);
        let (rec, outcome) = py.detach(move || {
            let mut rec = Record3::los(n);
            let out = run(&p, &mut ctrl, &x0, &cfg, |s| {
                rec.push_los(&p, s.t, s.state, s.command, u_d, s.diagnostics);
            });
            (rec, out)
        });
        let [psi_d, theta_d, e0, e1] = rec.los;
        let d = run_dict(py, &COLUMNS_3D, rec.cols, &outcome)?;
        d.set_item("psi_d", PyArray1::from_vec(py, psi_d))?;
        d.set_item("theta_d", PyArray1::from_vec(py, theta_d))?;
        d.set_item(names[0], PyArray1::from_vec(py, e0))?;
        d.set_item(names[1], PyArray1::from_vec(py, e1))?;
        return Ok(d);
    } else {
        return Err(PyTypeError::new_err(format!(
            "controller: expected FuzzyController, FsmcController or Los3Controller, got {}",
            type_name(controller)
        )));
    };
    let rows = rec.cols[0].len();
    let d = run_dict(py, &COLUMNS_3D, rec.cols, &outcome)?;
    if kind == "fuzzy" {
        d.set_item("D_hat", matrix(py, rec.d_hat, rows, 3)?)?;
        d.set_item("g_hat", matrix(py, rec.g_hat, rows, 3)?)?;
        d.set_item("fuzzy", matrix(py, rec.fuzzy, rows, 3)?)?;
    } else {
        d.set_item("rho", matrix(py, rec.fuzzy, rows, 3)?)?;
    }
    Ok(d)
}

/// Register the 3-D classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyDoPan>()?;
    m.add_class::<PyDisturbance>()?;
    m.add_class::<PyDoPanPlant>()?;
    m.add_class::<PyPath3>()?;
    m.add_class::<PyLine3>()?;
    m.add_class::<PyHelix>()?;
    m.add_class::<PyWaypoints3>()?;
    m.add_class::<PyPolyline3>()?;
    m.add_class::<PyFuzzy>()?;
    m.add_class::<PyFsmc>()?;
    m.add_class::<PyLos3>()?;
    m.add_function(wrap_pyfunction!(simulate_3d, m)?)?;
    m.add_function(wrap_pyfunction!(realistic::simulate_3d_realistic, m)?)?;
    m.add("COLUMNS_3D", COLUMNS_3D.to_vec())?;
    m.add("CHANNELS_3D", CHANNELS_3D.to_vec())?;
    Ok(())
}
