//! The 6-DOF REMUS 100 with its actuators and the open-loop controller:
//! conversion only (the mathematics is `auv_core::model::{six_dof, remus100}`).

use crate::{
    config_err, partial, plant_derivative, plant_step, push_row, reduce, run_config, run_dict,
    ConfigError, Rebuild,
};
use auv_core::control::{OpenLoop, Schedule};
use auv_core::model::{
    Actuators, CrossFlow, CrossFlowCd, Fins, LiftDrag, Propeller, Remus100, Remus100Params,
    SixDofParams, State6, StripRule,
};
use auv_core::sim::{run, Outcome};
use nalgebra::{Matrix6, SVector, Vector3, Vector6};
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
    #[pyo3(signature = (current = [0.0, 0.0, 0.0], params = None))]
    fn new(current: [f64; 3], params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let p = match params {
            None => Remus100Params::mss(),
            Some(d) => remus_params(d)?,
        };
        let current_ok = current.iter().all(|v| v.is_finite());
        let inner = Remus100::new(p, Vector3::from(current)).map_err(|e| {
            if current_ok {
                config_err(e)
            } else {
                ConfigError::new_err((e.to_string(), "vehicle.current"))
            }
        })?;
        Ok(PyRemus100 { inner })
    }

    /// Pickles as the constructor call.
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        let c = self.inner.current;
        let current = [c[0], c[1], c[2]];
        let params = params_dict(py, &self.params_of())?;
        let r = crate::rebuild!(py, Self, (), { current, params });
        reduce(py, &r)
    }

    /// Every coefficient as a nested dict (the keys of `[vehicle] model =
    /// "custom"`; `params=` of the constructor takes the same dict).
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        params_dict(py, &self.params_of())
    }

    /// Equal: the same vehicle in the same current.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        crate::same_inner(self, other, |o: &Self| &o.inner)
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

impl PyRemus100 {
    fn params_of(&self) -> Remus100Params {
        Remus100Params {
            body: *self.inner.body().params(),
            propeller: *self.inner.propeller(),
            fins: *self.inner.fins(),
        }
    }
}

/// A nested dict of coefficients, read key by key: a missing key or a
/// value of the wrong type is a ConfigError naming the dotted key.
struct Table<'a, 'py> {
    d: &'a Bound<'py, PyDict>,
    prefix: &'static str,
}

impl<'py> Table<'_, 'py> {
    fn key(&self, k: &str) -> String {
        format!("{}{k}", self.prefix)
    }

    fn get(&self, k: &str) -> PyResult<Bound<'py, PyAny>> {
        self.d
            .get_item(k)?
            .ok_or_else(|| ConfigError::new_err((format!("{}: missing", self.key(k)), self.key(k))))
    }

    fn extract<T: for<'a> pyo3::FromPyObject<'a, 'py>>(&self, k: &str, what: &str) -> PyResult<T> {
        self.get(k)?.extract::<T>().map_err(|_| {
            ConfigError::new_err((format!("{}: expected {what}", self.key(k)), self.key(k)))
        })
    }

    fn num(&self, k: &str) -> PyResult<f64> {
        self.extract(k, "a number")
    }

    fn vec3(&self, k: &str) -> PyResult<Vector3<f64>> {
        Ok(Vector3::from(
            self.extract::<[f64; 3]>(k, "a list of 3 numbers")?,
        ))
    }

    fn vec6(&self, k: &str) -> PyResult<Vector6<f64>> {
        Ok(Vector6::from(
            self.extract::<[f64; 6]>(k, "a list of 6 numbers")?,
        ))
    }

    fn mat6(&self, k: &str) -> PyResult<Matrix6<f64>> {
        let rows: [[f64; 6]; 6] = self.extract(k, "6 rows of 6 numbers")?;
        Ok(Matrix6::from_fn(|i, j| rows[i][j]))
    }
}

fn sub<'py>(d: &Bound<'py, PyDict>, k: &str, prefix: &str) -> PyResult<Option<Bound<'py, PyDict>>> {
    match d.get_item(k)? {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => v.cast_into::<PyDict>().map(Some).map_err(|_| {
            ConfigError::new_err((
                format!("{prefix}{k}: expected a table"),
                format!("{prefix}{k}"),
            ))
        }),
    }
}

/// `Remus100Params` from the nested dict of [`params_dict`] (conversion
/// only; the ranges are checked by `Remus100::new`). `lift_drag` and
/// `cross_flow` absent or None: off.
fn remus_params(d: &Bound<'_, PyDict>) -> PyResult<Remus100Params> {
    let t = Table { d, prefix: "" };
    let lift_drag = match sub(d, "lift_drag", "")? {
        None => LiftDrag::off(),
        Some(ld) => {
            let l = Table {
                d: &ld,
                prefix: "lift_drag.",
            };
            LiftDrag {
                area: l.num("area")?,
                cd0: l.num("cd0")?,
                cl_alpha: l.num("cl_alpha")?,
                aspect_ratio: l.num("aspect_ratio")?,
                oswald: l.num("oswald")?,
            }
        }
    };
    let cross_flow = match sub(d, "cross_flow", "")? {
        None => CrossFlow::off(),
        Some(cf) => {
            let c = Table {
                d: &cf,
                prefix: "cross_flow.",
            };
            let rule = match c
                .extract::<String>("rule", "'midpoint' or 'stations'")?
                .as_str()
            {
                "midpoint" => StripRule::Midpoint,
                "stations" => StripRule::Stations,
                other => {
                    return Err(ConfigError::new_err((
                        format!("cross_flow.rule = {other:?}: allowed 'midpoint', 'stations'"),
                        "cross_flow.rule",
                    )))
                }
            };
            let cd_value = c.get("cd")?;
            let cd = if let Ok(s) = cd_value.extract::<String>() {
                if s != "cylinder" {
                    return Err(ConfigError::new_err((
                        format!("cross_flow.cd = {s:?}: allowed a number or 'cylinder'"),
                        "cross_flow.cd",
                    )));
                }
                CrossFlowCd::Cylinder {
                    re_length: c.num("re_length")?,
                    viscosity: c.num("viscosity")?,
                }
            } else {
                CrossFlowCd::Constant(c.num("cd")?)
            };
            CrossFlow {
                length: c.num("length")?,
                diameter: c.num("diameter")?,
                strips: c.extract::<u32>("strips", "an integer in [1, 1000]")?,
                rule,
                cd,
            }
        }
    };
    let body = SixDofParams {
        rho: t.num("rho")?,
        mass: t.num("mass")?,
        inertia: t.vec3("inertia")?,
        r_g: t.vec3("r_g")?,
        r_b: t.vec3("r_b")?,
        weight: t.num("weight")?,
        buoyancy: t.num("buoyancy")?,
        added_mass: t.mat6("added_mass")?,
        ca_mask: t.mat6("ca_mask")?,
        linear_damping: t.vec6("linear_damping")?,
        surge_damping_decay: t.num("surge_damping_decay")?,
        quadratic_damping: t.vec6("quadratic_damping")?,
        lift_drag,
        cross_flow,
        max_pitch: t.num("max_pitch")?,
    };
    let pd = sub(d, "propeller", "")?
        .ok_or_else(|| ConfigError::new_err(("propeller: missing", "propeller")))?;
    let p = Table {
        d: &pd,
        prefix: "propeller.",
    };
    let propeller = Propeller {
        diameter: p.num("diameter")?,
        kt0: p.num("kt0")?,
        kt_max: p.num("kt_max")?,
        kq0: p.num("kq0")?,
        kq_max: p.num("kq_max")?,
        j_max: p.num("j_max")?,
        advance_factor: p.num("advance_factor")?,
        thrust_deduction: p.num("thrust_deduction")?,
        roll_fraction: p.num("roll_fraction")?,
        rpm_max: p.num("rpm_max")?,
    };
    let fd = sub(d, "fins", "")?.ok_or_else(|| ConfigError::new_err(("fins: missing", "fins")))?;
    let f = Table {
        d: &fd,
        prefix: "fins.",
    };
    let fins = Fins {
        rudder_area: f.num("rudder_area")?,
        rudder_cl: f.num("rudder_cl")?,
        rudder_x: f.num("rudder_x")?,
        stern_area: f.num("stern_area")?,
        stern_cl: f.num("stern_cl")?,
        stern_x: f.num("stern_x")?,
        delta_max: f.num("delta_max")?,
    };
    Ok(Remus100Params {
        body,
        propeller,
        fins,
    })
}

/// The nested dict of `p` (the inverse of [`remus_params`]).
fn params_dict<'py>(py: Python<'py>, p: &Remus100Params) -> PyResult<Bound<'py, PyDict>> {
    let b = &p.body;
    let d = PyDict::new(py);
    let v3 = |v: &Vector3<f64>| [v[0], v[1], v[2]];
    let v6 = |v: &Vector6<f64>| [v[0], v[1], v[2], v[3], v[4], v[5]];
    let m6 = |m: &Matrix6<f64>| -> [[f64; 6]; 6] {
        core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
    };
    d.set_item("rho", b.rho)?;
    d.set_item("mass", b.mass)?;
    d.set_item("inertia", v3(&b.inertia))?;
    d.set_item("r_g", v3(&b.r_g))?;
    d.set_item("r_b", v3(&b.r_b))?;
    d.set_item("weight", b.weight)?;
    d.set_item("buoyancy", b.buoyancy)?;
    d.set_item("added_mass", m6(&b.added_mass))?;
    d.set_item("ca_mask", m6(&b.ca_mask))?;
    d.set_item("linear_damping", v6(&b.linear_damping))?;
    d.set_item("surge_damping_decay", b.surge_damping_decay)?;
    d.set_item("quadratic_damping", v6(&b.quadratic_damping))?;
    d.set_item("max_pitch", b.max_pitch)?;
    let ld = &b.lift_drag;
    let l = PyDict::new(py);
    l.set_item("area", ld.area)?;
    l.set_item("cd0", ld.cd0)?;
    l.set_item("cl_alpha", ld.cl_alpha)?;
    l.set_item("aspect_ratio", ld.aspect_ratio)?;
    l.set_item("oswald", ld.oswald)?;
    d.set_item("lift_drag", l)?;
    let cf = &b.cross_flow;
    let c = PyDict::new(py);
    c.set_item("length", cf.length)?;
    c.set_item("diameter", cf.diameter)?;
    c.set_item("strips", cf.strips)?;
    c.set_item(
        "rule",
        match cf.rule {
            StripRule::Midpoint => "midpoint",
            StripRule::Stations => "stations",
        },
    )?;
    match cf.cd {
        CrossFlowCd::Constant(cd) => c.set_item("cd", cd)?,
        CrossFlowCd::Cylinder {
            re_length,
            viscosity,
        } => {
            c.set_item("cd", "cylinder")?;
            c.set_item("re_length", re_length)?;
            c.set_item("viscosity", viscosity)?;
        }
    }
    d.set_item("cross_flow", c)?;
    let pr = &p.propeller;
    let q = PyDict::new(py);
    q.set_item("diameter", pr.diameter)?;
    q.set_item("kt0", pr.kt0)?;
    q.set_item("kt_max", pr.kt_max)?;
    q.set_item("kq0", pr.kq0)?;
    q.set_item("kq_max", pr.kq_max)?;
    q.set_item("j_max", pr.j_max)?;
    q.set_item("advance_factor", pr.advance_factor)?;
    q.set_item("thrust_deduction", pr.thrust_deduction)?;
    q.set_item("roll_fraction", pr.roll_fraction)?;
    q.set_item("rpm_max", pr.rpm_max)?;
    d.set_item("propeller", q)?;
    let fi = &p.fins;
    let f = PyDict::new(py);
    f.set_item("rudder_area", fi.rudder_area)?;
    f.set_item("rudder_cl", fi.rudder_cl)?;
    f.set_item("rudder_x", fi.rudder_x)?;
    f.set_item("stern_area", fi.stern_area)?;
    f.set_item("stern_cl", fi.stern_cl)?;
    f.set_item("stern_x", fi.stern_x)?;
    f.set_item("delta_max", fi.delta_max)?;
    d.set_item("fins", f)?;
    Ok(d)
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
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        reduce(py, &self.rebuild)
    }

    /// Equal: the same schedule.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        crate::same_inner(self, other, |o: &Self| &o.inner)
    }

    /// The command at time `t`.
    fn command(&self, t: f64) -> (f64, f64, f64) {
        let a = self.inner.schedule().eval(t);
        (a.rpm, a.delta_r, a.delta_s)
    }
}

/// `columns_6dof!["a", ...]`: the column names of a run on the 6-DOF
/// vehicle, `t` and the state (x, y, z, phi, theta, psi, u, v, w, p, q, r)
/// followed by the run's own columns.
macro_rules! columns_6dof {
    ($($extra:literal),* $(,)?) => {
        [
            "t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
            $($extra),*
        ]
    };
}
pub(crate) use columns_6dof;

/// ConfigError `initial.theta` when the initial state is at or beyond the
/// vehicle's pitch limit (the 6-DOF kinematics are singular at |θ| = 90°).
pub(crate) fn check_initial_attitude(v: &Remus100, x: &State6) -> PyResult<()> {
    v.body().check_attitude(x).map_err(|e| {
        ConfigError::new_err((
            format!("initial.theta: {e}; allowed |theta| < max_pitch (85 deg)"),
            "initial.theta",
        ))
    })
}

/// The plant's derivative is NaN beyond the pitch limit: name the cause of
/// a non-finite state when the last finite sample's pitch `last_theta` is
/// within 0.2 rad of the limit.
pub(crate) fn name_pitch_limit(v: &Remus100, outcome: &mut Outcome, last_theta: f64) {
    if let Some(f) = outcome.failure.as_mut() {
        if f.error == auv_core::RunError::NonFiniteState
            && last_theta.abs() > v.body().params().max_pitch - 0.2
        {
            f.error = auv_core::RunError::PitchLimit { theta: last_theta };
        }
    }
}

/// The speed through the water |(u, v, w)| of a state whose elements 6..9
/// are the body velocities (the 6-DOF state, or one extending it).
#[inline]
pub(crate) fn speed<const N: usize>(x: &SVector<f64, N>) -> f64 {
    (x[6] * x[6] + x[7] * x[7] + x[8] * x[8]).sqrt()
}

/// The columns of a 6-DOF open-loop run, in order.
pub const COLUMNS_6DOF: [&str; 20] = columns_6dof![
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
    check_initial_attitude(&p, &State6::from(initial))?;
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
            let speed = speed(x);
            let row = [
                s.t, x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9], x[10], x[11],
                c.rpm, c.delta_r, c.delta_s, a.rpm, a.delta_r, a.delta_s, speed,
            ];
            push_row(&mut cols, row);
            last = *x;
        });
        (cols, out, last)
    });
    name_pitch_limit(&p, &mut outcome, last[4]);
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
