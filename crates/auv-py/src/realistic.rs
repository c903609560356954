//! Bindings of the fault policy and the realistic 2-D loop: the step-level
//! `SupervisedController` and the realistic branch of `simulate_2d`
//! (sensors, actuator limits, fault policy). Conversion only: the policy,
//! the sensors and the limits are `auv_core::control::Supervisor` and
//! `auv_core::realistic`.

use crate::{
    check_dt, config_err, forces2, reduce, run_err, type_name, ConfigError, Plant2, PyDynamic,
    PyKinematic, PyLos, PyRobust, Rebuild, Record2,
};
use auv_core::control::{
    Backstepping, Controller, Diagnostics2, FaultCounts, FaultPolicy, Kinematic, Los,
    LosDiagnostics, Robust, Status, Supervisor,
};
use auv_core::guidance::errors2;
use auv_core::model::{
    ground_velocity_body, Current2, Forces2, InCurrent, KinematicCommand, KinematicInfante, Plant,
};
use auv_core::path::{Frame2, Path, Path2};
use auv_core::realistic::{
    run_realistic, ActuatorLimits2, Ideal, Limited2, RealSample, SensorConfig, Sensors,
};
use auv_core::sim::{Outcome, SimConfig};
use nalgebra::Vector6;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The realistic options of a 2-D run, as `simulate_2d` receives them.
#[derive(Clone, Copy)]
pub(crate) struct Options {
    pub limits: Option<ActuatorLimits2>,
    pub sensors: SensorConfig<6>,
    pub faults: (f64, f64, [f64; 2]),
    pub seed: u64,
}

impl Options {
    pub(crate) fn new(
        limits: Option<[f64; 4]>,
        sensors: Option<([f64; 6], usize, f64)>,
        faults: Option<(f64, f64, [f64; 2])>,
        seed: u64,
        outages: Option<&[[f64; 2]]>,
    ) -> PyResult<Self> {
        let limits = limits
            .map(|l| ActuatorLimits2::new(l[0], l[1], l[2], l[3]))
            .transpose()
            .map_err(config_err)?;
        let sensors = match sensors {
            None => SensorConfig::ideal(),
            Some((noise, latency, dropout)) => {
                SensorConfig::new(noise, latency, dropout).map_err(config_err)?
            }
        }
        .with_outages(outages.unwrap_or(&[]))
        .map_err(config_err)?;
        let faults = faults.unwrap_or((
            auv_core::control::supervisor::DEFAULT_TIMEOUT,
            auv_core::control::supervisor::DEFAULT_GAP_LIMIT,
            [0.0; 2],
        ));
        // Validated here once, for the message; each run builds its own.
        FaultPolicy::new(faults.0, faults.1, forces2(faults.2)).map_err(config_err)?;
        Ok(Options {
            limits,
            sensors,
            faults,
            seed,
        })
    }

    fn policy<C: Copy + Default + auv_core::control::FiniteCommand>(
        &self,
        safe: C,
    ) -> PyResult<FaultPolicy<C>> {
        FaultPolicy::new(self.faults.0, self.faults.1, safe).map_err(config_err)
    }
}

/// The virtual-target parameter of a 2-D controller (for the true-state
/// errors of a tick the law did not run).
pub(crate) trait Target {
    fn target(&self) -> f64;
    fn follow(&self) -> &Path2;
}
impl Target for Backstepping<Path2> {
    fn target(&self) -> f64 {
        self.mu()
    }
    fn follow(&self) -> &Path2 {
        self.path()
    }
}
impl Target for Robust<Path2> {
    fn target(&self) -> f64 {
        self.mu()
    }
    fn follow(&self) -> &Path2 {
        self.path()
    }
}
impl Target for Kinematic<Path2> {
    fn target(&self) -> f64 {
        self.mu()
    }
    fn follow(&self) -> &Path2 {
        self.path()
    }
}
impl Target for Los<Path2> {
    fn target(&self) -> f64 {
        self.mu()
    }
    fn follow(&self) -> &Path2 {
        self.path()
    }
}

/// The diagnostics every 2-D controller reports (the LOS controller's
/// carry them in `common`).
pub(crate) trait Common2 {
    fn common(&self) -> &Diagnostics2;
}
impl Common2 for Diagnostics2 {
    fn common(&self) -> &Diagnostics2 {
        self
    }
}
impl Common2 for LosDiagnostics {
    fn common(&self) -> &Diagnostics2 {
        &self.common
    }
}

/// What a realistic run records beside the columns of a plain one.
pub(crate) struct Extra {
    pub f_applied: Vec<f64>,
    pub gamma_applied: Vec<f64>,
    pub status: Vec<f64>,
    pub y1_measured: Vec<f64>,
    pub counts: FaultCounts,
    pub dropouts: u64,
    pub frozen: [u64; 2],
    /// LOS: ticks whose integrator updates the anti-windup undid.
    pub los_frozen: u64,
}

impl Extra {
    fn new(n: usize) -> Self {
        Extra {
            f_applied: Vec::with_capacity(n),
            gamma_applied: Vec::with_capacity(n),
            status: Vec::with_capacity(n),
            y1_measured: Vec::with_capacity(n),
            counts: FaultCounts::default(),
            dropouts: 0,
            frozen: [0; 2],
            los_frozen: 0,
        }
    }
}

/// Record one realistic tick: the true state, and the path errors of the
/// true state with respect to the target of the tick (metrics use these;
/// ψ of the true ground velocity for a controller in ground mode, as the plain
/// loop records it); the controller's own y1 (from its measurement) goes to
/// `y1_measured`.
fn push<C: Controller<6> + Target>(
    rec: &mut Record2,
    extra: &mut Extra,
    current: Option<&Current2>,
    s: &RealSample<'_, 6, C>,
    (f, gamma): (f64, f64),
    (fa, ga): (f64, f64),
) where
    C::Diagnostics: Common2,
{
    let ran = matches!(s.status, Status::Ok | Status::Recovered);
    let diag = s.diagnostics.common();
    let mu = if ran { diag.mu } else { s.controller.target() };
    let mut d = *diag;
    let x = s.state;
    if let Some(frame) = Frame2::from_point(&s.controller.follow().point(mu)) {
        let (u, v) = match current {
            Some(c) if s.controller.uses_rates() => {
                ground_velocity_body(x[2], x[3], x[4], c.velocity(s.t))
            }
            _ => (x[3], x[4]),
        };
        let e = errors2(x[0], x[1], x[2], u, v, &frame);
        d.mu = mu;
        d.s1 = e.s1;
        d.y1 = e.y1;
        d.psi_e = e.psi;
    }
    extra.y1_measured.push(if ran { diag.y1 } else { f64::NAN });
    rec.push(s.t, x, f, gamma, &d);
    extra.f_applied.push(fa);
    extra.gamma_applied.push(ga);
    extra.status.push(s.status as u8 as f64);
}

/// A force-driven controller through the realistic loop, in the current if
/// there is one (the plant moves with it, SPEC §13; without one the bare
/// plant, as before).
#[allow(clippy::too_many_arguments)]
fn run_forces_real<C>(
    plant: Plant2,
    current: Option<&Current2>,
    ctrl: C,
    opts: &Options,
    x0: &Vector6<f64>,
    cfg: &SimConfig,
    mut each: impl FnMut(&mut Record2, &RealSample<'_, 6, C>),
    rec: Record2,
) -> PyResult<(Record2, Extra, Outcome)>
where
    C: Controller<6, Command = Forces2> + Target + Send,
    C::Diagnostics: Common2 + Default,
{
    let n = cfg.samples();
    let mut sup = Supervisor::new(ctrl, opts.policy(forces2(opts.faults.2))?);
    let mut sensors = Sensors::new(opts.sensors, opts.seed);
    let mut rec = rec;
    let mut extra = Extra::new(n);
    let mut limited = opts.limits.map(Limited2::new);
    let mut sink = |s: &RealSample<'_, 6, C>| {
        push(
            &mut rec,
            &mut extra,
            current,
            s,
            (s.command.f, s.command.gamma),
            (s.applied.f, s.applied.gamma),
        );
        each(&mut rec, s);
    };
    #[allow(clippy::too_many_arguments)]
    fn go<P, C, S>(
        p: P,
        current: Option<&Current2>,
        sup: &mut Supervisor<C, 6>,
        limited: Option<&mut Limited2>,
        sensors: &mut Sensors<6>,
        x0: &Vector6<f64>,
        cfg: &SimConfig,
        sink: S,
    ) -> Outcome
    where
        P: Plant<6, Input = Forces2>,
        C: Controller<6, Command = Forces2>,
        C::Diagnostics: Default,
        S: FnMut(&RealSample<'_, 6, C>),
    {
        fn with<P, C, S>(
            p: &P,
            sup: &mut Supervisor<C, 6>,
            limited: Option<&mut Limited2>,
            sensors: &mut Sensors<6>,
            x0: &Vector6<f64>,
            cfg: &SimConfig,
            sink: S,
        ) -> Outcome
        where
            P: Plant<6, Input = Forces2>,
            C: Controller<6, Command = Forces2>,
            C::Diagnostics: Default,
            S: FnMut(&RealSample<'_, 6, C>),
        {
            match limited {
                Some(a) => run_realistic(p, sup, a, sensors, x0, cfg, sink),
                None => run_realistic(p, sup, &mut Ideal, sensors, x0, cfg, sink),
            }
        }
        match current {
            None => with(&p, sup, limited, sensors, x0, cfg, sink),
            Some(c) => {
                let p = InCurrent {
                    plant: p,
                    current: c.clone(),
                };
                with(&p, sup, limited, sensors, x0, cfg, sink)
            }
        }
    }
    let (sens, lim) = (&mut sensors, limited.as_mut());
    let out = match plant {
        Plant2::Base(p) => go(p, current, &mut sup, lim, sens, x0, cfg, &mut sink),
        Plant2::Rich(p) => go(p, current, &mut sup, lim, sens, x0, cfg, &mut sink),
    };
    extra.counts = sup.counts();
    extra.dropouts = sensors.dropouts();
    Ok((rec, extra, out))
}

/// What the realistic branch of `simulate_2d` returns: the records, the
/// outcome, whether the run is adaptive (robust) and the LOS law (LOS).
pub(crate) type RealRun = (
    Record2,
    Extra,
    Outcome,
    bool,
    Option<auv_core::control::LosGuidance>,
);

/// The realistic branch of `simulate_2d`, in the current if there is one.
pub(crate) fn simulate(
    py: Python<'_>,
    plant: Plant2,
    controller: &Bound<'_, PyAny>,
    current: Option<Current2>,
    opts: &Options,
    x0: Vector6<f64>,
    cfg: SimConfig,
) -> PyResult<RealRun> {
    let n = cfg.samples();
    let opts = *opts;
    if let Ok(c) = controller.cast::<PyDynamic>() {
        let ctrl = c.borrow().inner.clone();
        let (r, e, o) = py.detach(move || {
            let rec = Record2::new(n, false);
            run_forces_real(
                plant,
                current.as_ref(),
                ctrl,
                &opts,
                &x0,
                &cfg,
                |_, _| {},
                rec,
            )
        })?;
        Ok((r, e, o, false, None))
    } else if let Ok(c) = controller.cast::<PyRobust>() {
        let ctrl = c.borrow().inner.clone();
        let (r, e, o) = py.detach(move || {
            let mut frozen = [0; 2];
            let out = run_forces_real(
                plant,
                current.as_ref(),
                ctrl,
                &opts,
                &x0,
                &cfg,
                |rec, s: &RealSample<'_, 6, Robust<Path2>>| {
                    rec.push_robust(s.controller);
                    frozen = s.controller.frozen();
                },
                Record2::new(n, true),
            );
            out.map(|(r, mut e, o)| {
                e.frozen = frozen;
                (r, e, o)
            })
        })?;
        Ok((r, e, o, true, None))
    } else if let Ok(c) = controller.cast::<PyLos>() {
        let ctrl = c.borrow().inner.clone();
        let guidance = ctrl.config().guidance;
        let (r, e, o) = py.detach(move || {
            let mut frozen = 0;
            let out = run_forces_real(
                plant,
                current.as_ref(),
                ctrl,
                &opts,
                &x0,
                &cfg,
                |rec, s: &RealSample<'_, 6, Los<Path2>>| {
                    rec.push_los(s.diagnostics);
                    frozen = s.controller.frozen();
                },
                Record2::new(n, false).with_los(n),
            );
            out.map(|(r, mut e, o)| {
                e.los_frozen = frozen;
                (r, e, o)
            })
        })?;
        Ok((r, e, o, false, Some(guidance)))
    } else if let Ok(c) = controller.cast::<PyKinematic>() {
        let Plant2::Base(base) = plant else {
            return Err(PyTypeError::new_err(
                "the kinematic controller drives the Infante model only (plant: Infante)",
            ));
        };
        if opts.limits.is_some() {
            return Err(ConfigError::new_err((
                "limits: the kinematic controller commands u and r directly; actuator limits (F_max, Gamma_max) apply to force-driven controllers (dynamic, robust, los)",
                "limits",
            )));
        }
        let ctrl = c.borrow().inner.clone();
        let safe = KinematicCommand {
            u: opts.faults.2[0],
            r: opts.faults.2[1],
        };
        let mut sup = Supervisor::new(ctrl, opts.policy(safe)?);
        let (r, e, o) = py.detach(move || {
            let kplant = KinematicInfante(base);
            let mut sensors = Sensors::new(opts.sensors, opts.seed);
            let mut rec = Record2::new(n, false);
            let mut extra = Extra::new(n);
            let sink = |s: &RealSample<'_, 6, Kinematic<Path2>>| {
                push(
                    &mut rec,
                    &mut extra,
                    current.as_ref(),
                    s,
                    (0.0, 0.0),
                    (0.0, 0.0),
                )
            };
            let out = match &current {
                None => run_realistic(&kplant, &mut sup, &mut Ideal, &mut sensors, &x0, &cfg, sink),
                Some(c) => {
                    let p = InCurrent {
                        plant: kplant,
                        current: c.clone(),
                    };
                    run_realistic(&p, &mut sup, &mut Ideal, &mut sensors, &x0, &cfg, sink)
                }
            };
            extra.counts = sup.counts();
            extra.dropouts = sensors.dropouts();
            (rec, extra, out)
        });
        Ok((r, e, o, false, None))
    } else {
        Err(PyTypeError::new_err(format!(
            "controller: expected KinematicController, DynamicController, RobustController or LosController, got {}",
            type_name(controller)
        )))
    }
}

// ---------------------------------------------------------------- step level

// One per Python object, not in a hot path: the size difference is harmless.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, PartialEq)]
enum Supervised {
    Kinematic(Supervisor<Kinematic<Path2>, 6>),
    Dynamic(Supervisor<Backstepping<Path2>, 6>),
    Robust(Supervisor<Robust<Path2>, 6>),
    Los(Supervisor<Los<Path2>, 6>),
}

/// Apply `$body` to the supervisor whatever the controller.
macro_rules! each {
    ($self:expr, $s:ident => $body:expr) => {
        match $self {
            Supervised::Kinematic($s) => $body,
            Supervised::Dynamic($s) => $body,
            Supervised::Robust($s) => $body,
            Supervised::Los($s) => $body,
        }
    };
}

fn kin(c: [f64; 2]) -> KinematicCommand {
    KinematicCommand { u: c[0], r: c[1] }
}

/// A 2-D controller under the fault policy (SPEC §13; `docs/realistic.md`):
/// `step(state or None, dt) -> ((c0, c1), status)` with status `"ok"`,
/// `"hold"` (missing or non-finite measurement: the last command, states
/// untouched), `"stale"` (missing for longer than `timeout` s: `safe_command`)
/// or `"recovered"` (a valid measurement after a gap longer than `gap_limit`
/// s: the target re-initialised from the position). A dt ≤ 0 or non-finite is
/// a `ConfigError` (key `dt`). The controller passed in is copied.
#[pyclass(name = "SupervisedController", module = "auvpath._core")]
#[derive(Clone)]
pub struct PySupervised {
    inner: Supervised,
    /// The constructor call with a copy of the controller as it was passed
    /// (`None` if it was not in its initial state, so cannot be rebuilt).
    rebuild: Option<Rebuild>,
}

#[pymethods]
impl PySupervised {
    #[new]
    #[pyo3(signature = (controller, *, timeout = auv_core::control::supervisor::DEFAULT_TIMEOUT, gap_limit = auv_core::control::supervisor::DEFAULT_GAP_LIMIT, safe_command = [0.0, 0.0]))]
    fn new(
        controller: &Bound<'_, PyAny>,
        timeout: f64,
        gap_limit: f64,
        safe_command: [f64; 2],
    ) -> PyResult<Self> {
        let inner = if let Ok(c) = controller.cast::<PyDynamic>() {
            let p =
                FaultPolicy::new(timeout, gap_limit, forces2(safe_command)).map_err(config_err)?;
            Supervised::Dynamic(Supervisor::new(c.borrow().inner.clone(), p))
        } else if let Ok(c) = controller.cast::<PyRobust>() {
            let p =
                FaultPolicy::new(timeout, gap_limit, forces2(safe_command)).map_err(config_err)?;
            Supervised::Robust(Supervisor::new(c.borrow().inner.clone(), p))
        } else if let Ok(c) = controller.cast::<PyLos>() {
            let p =
                FaultPolicy::new(timeout, gap_limit, forces2(safe_command)).map_err(config_err)?;
            Supervised::Los(Supervisor::new(c.borrow().inner.clone(), p))
        } else if let Ok(c) = controller.cast::<PyKinematic>() {
            let p = FaultPolicy::new(timeout, gap_limit, kin(safe_command)).map_err(config_err)?;
            Supervised::Kinematic(Supervisor::new(c.borrow().inner.clone(), p))
        } else {
            return Err(PyTypeError::new_err(format!(
                "controller: expected KinematicController, DynamicController, RobustController or LosController, got {}",
                type_name(controller)
            )));
        };
        let py = controller.py();
        let rebuild = match py.import("copy")?.call_method1("copy", (controller,)) {
            Ok(copy) => {
                Some(crate::rebuild!(py, Self, (copy), { timeout, gap_limit, safe_command }))
            }
            Err(_) => None,
        };
        Ok(PySupervised { inner, rebuild })
    }

    /// Pickles as the constructor call (its initial state only: the running
    /// state of the policy and of the controller is not carried).
    fn __reduce__<'py>(&self, py: Python<'py>) -> crate::Reduced<'py> {
        let mut fresh = self.inner.clone();
        each!(&mut fresh, s => s.reset());
        match &self.rebuild {
            Some(r) if fresh == self.inner => reduce(py, r),
            _ => Err(PyTypeError::new_err(
                "a SupervisedController pickles in its initial state only, built from a controller \
                 in its initial state: call reset() first",
            )),
        }
    }

    /// Equal: the same policy, the same controller, the same running state.
    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Self>()
            .map(|o| o.borrow().inner == self.inner)
            .unwrap_or(false)
    }

    /// One tick: `state` (x, y, psi, u, v, r) or `None` (no measurement)
    /// after `dt` s. Returns (command, status).
    #[pyo3(signature = (state, dt))]
    fn step(&mut self, state: Option<[f64; 6]>, dt: f64) -> PyResult<((f64, f64), &'static str)> {
        check_dt(dt)?;
        let x = state.map(Vector6::from);
        match &mut self.inner {
            Supervised::Kinematic(s) => {
                let t = s.step(x.as_ref(), dt).map_err(run_err)?;
                Ok(((t.command.u, t.command.r), t.status.name()))
            }
            Supervised::Dynamic(s) => {
                let t = s.step(x.as_ref(), dt).map_err(run_err)?;
                Ok(((t.command.f, t.command.gamma), t.status.name()))
            }
            Supervised::Robust(s) => {
                let t = s.step(x.as_ref(), dt).map_err(run_err)?;
                Ok(((t.command.f, t.command.gamma), t.status.name()))
            }
            Supervised::Los(s) => {
                let t = s.step(x.as_ref(), dt).map_err(run_err)?;
                Ok(((t.command.f, t.command.gamma), t.status.name()))
            }
        }
    }

    /// Anti-windup: the command the actuators applied for the last command
    /// (the robust controller freezes its estimates of a saturated input).
    fn observe_applied(&mut self, commanded: [f64; 2], applied: [f64; 2]) {
        match &mut self.inner {
            Supervised::Kinematic(s) => s.observe_applied(&kin(commanded), &kin(applied)),
            Supervised::Dynamic(s) => s.observe_applied(&forces2(commanded), &forces2(applied)),
            Supervised::Robust(s) => s.observe_applied(&forces2(commanded), &forces2(applied)),
            Supervised::Los(s) => s.observe_applied(&forces2(commanded), &forces2(applied)),
        }
    }

    /// Bumpless start from `state` with the actuators holding `applied`
    /// (switching controllers in flight).
    fn start_from(&mut self, state: [f64; 6], applied: [f64; 2]) -> PyResult<()> {
        let x = Vector6::from(state);
        match &mut self.inner {
            Supervised::Kinematic(s) => s.start_from(&x, kin(applied)),
            Supervised::Dynamic(s) => s.start_from(&x, forces2(applied)),
            Supervised::Robust(s) => s.start_from(&x, forces2(applied)),
            Supervised::Los(s) => s.start_from(&x, forces2(applied)),
        }
        .map_err(run_err)
    }

    /// Back to the initial state.
    fn reset(&mut self) {
        each!(&mut self.inner, s => s.reset())
    }

    /// Ticks of each status so far: dict(ok, hold, stale, recovered).
    #[getter]
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = each!(&self.inner, s => s.counts());
        counts_dict(py, &c)
    }

    /// The virtual-target parameter μ of the wrapped controller.
    #[getter]
    fn mu(&self) -> f64 {
        each!(&self.inner, s => s.inner().target())
    }

    /// The robust controller's p̂ (None for the others).
    #[getter]
    fn p_hat(&self) -> Option<Vec<f64>> {
        match &self.inner {
            Supervised::Robust(s) => Some(s.inner().p_hat().to_vec()),
            _ => None,
        }
    }

    /// The LOS controller's (∫ψ̃ dt, y_int or β̂) (None for the others).
    #[getter]
    fn los_state(&self) -> Option<(f64, f64)> {
        match &self.inner {
            Supervised::Los(s) => Some((s.inner().yaw_integral(), s.inner().estimate())),
            _ => None,
        }
    }

    /// The robust controller's d̂ (None for the others).
    #[getter]
    fn d_hat(&self) -> Option<Vec<f64>> {
        match &self.inner {
            Supervised::Robust(s) => Some(s.inner().d_hat().to_vec()),
            _ => None,
        }
    }
}

pub(crate) fn counts_dict<'py>(py: Python<'py>, c: &FaultCounts) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("ok", c.ok)?;
    d.set_item("hold", c.hold)?;
    d.set_item("stale", c.stale)?;
    d.set_item("recovered", c.recovered)?;
    Ok(d)
}
