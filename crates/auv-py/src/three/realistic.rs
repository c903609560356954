//! The realistic 3-D loop (SPEC §13): the 5-DOF Do & Pan plant under a 3-D
//! controller (fuzzy, FSMC, LOS) through simulated sensors (noise in the ten
//! states, latency, dropouts) and the fault policy. Conversion only: the loop
//! is `auv_core::realistic::run_realistic`, the policy
//! `auv_core::control::Supervisor`. A child of `three` so that it records
//! into the same `Record3` as `simulate_3d`.

use super::{forces, los3_estimate_names, PyFsmc, PyFuzzy, PyLos3, Record3, State, COLUMNS_3D};
use crate::realistic::counts_dict;
use crate::{config_err, matrix, run_config, run_dict, type_name, ConfigError};
use auv_core::control::supervisor::{DEFAULT_GAP_LIMIT, DEFAULT_TIMEOUT};
use auv_core::control::{
    guidance_velocity, AdaptiveFuzzy, Controller, Diagnostics3, FaultCounts, FaultPolicy, FuzzySmc,
    Los3, Los3Diagnostics, Status, Supervisor, VelocityRef,
};
use auv_core::model::{DoPanPlant, Forces3, Plant};
use auv_core::path::Path3;
use auv_core::realistic::{run_realistic, Ideal, RealSample, SensorConfig, Sensors};
use auv_core::sim::{Outcome, SimConfig};
use numpy::PyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// What a realistic 3-D run records beside the columns of a plain one.
struct Extra3 {
    status: Vec<f64>,
    /// The controller's own path errors (from its measurement), NaN where
    /// the law did not run.
    measured: [Vec<f64>; 3],
    counts: FaultCounts,
    dropouts: u64,
}

impl Extra3 {
    fn new(n: usize) -> Self {
        Extra3 {
            status: Vec::with_capacity(n),
            measured: std::array::from_fn(|_| Vec::with_capacity(n)),
            counts: FaultCounts::default(),
            dropouts: 0,
        }
    }
    fn push(&mut self, status: Status, ran: bool, d_e: [f64; 3]) {
        self.status.push(status as u8 as f64);
        for (c, v) in self.measured.iter_mut().zip(d_e) {
            c.push(if ran { v } else { f64::NAN });
        }
    }
}

fn ran(s: Status) -> bool {
    matches!(s, Status::Ok | Status::Recovered)
}

/// The Lapierre-layer controllers (fuzzy, FSMC): their kinematic layer.
trait Layered: Controller<10, Command = Forces3, Diagnostics = Diagnostics3> {
    fn layer(&self) -> &auv_core::control::Kinematic3<Path3>;
    fn mode(&self) -> VelocityRef;
}
impl Layered for AdaptiveFuzzy<Path3> {
    fn layer(&self) -> &auv_core::control::Kinematic3<Path3> {
        self.kinematic()
    }
    fn mode(&self) -> VelocityRef {
        self.velocity()
    }
}
impl Layered for FuzzySmc<Path3> {
    fn layer(&self) -> &auv_core::control::Kinematic3<Path3> {
        self.kinematic()
    }
    fn mode(&self) -> VelocityRef {
        self.velocity()
    }
}

/// The diagnostics of a fuzzy or FSMC tick with the path errors of the true
/// state (metrics use these) at the tick's target ϖ (the law's ϖ when it ran,
/// else the held target); the law's own errors are returned for
/// `*_measured`. The velocity angles and v_t are those of the velocity the
/// layer guides on (`guidance_velocity`), the true state's ν or ν_r.
fn true_diagnostics<C: Layered>(
    s: &RealSample<'_, 10, C>,
    plant: &DoPanPlant,
) -> (Diagnostics3, [f64; 3]) {
    let mut d = *s.diagnostics;
    let measured = [d.kin.xe, d.kin.ye, d.kin.ze];
    let k = s.controller.layer();
    let varpi = if ran(s.status) {
        d.kin.varpi
    } else {
        k.varpi()
    };
    let x = s.state;
    let nu_r = plant.water_velocity(s.t, x).unwrap_or([x[5], x[6], x[7]]);
    let nu = guidance_velocity(s.controller.mode(), x, &nu_r);
    match k.errors_with(x, &nu, varpi) {
        Ok((_, e, _)) => {
            d.kin.varpi = varpi;
            (d.kin.xe, d.kin.ye, d.kin.ze) = (e.d_e[0], e.d_e[1], e.d_e[2]);
            (d.kin.psi_e, d.kin.theta_e) = (e.psi_e, e.theta_e);
            (d.kin.alpha, d.kin.beta, d.kin.vt) = (e.alpha, e.beta, e.vt);
        }
        Err(_) => {
            (d.kin.xe, d.kin.ye, d.kin.ze) = (f64::NAN, f64::NAN, f64::NAN);
        }
    }
    (d, measured)
}

/// The same for a LOS tick (the geometric signals of the true state).
fn true_los(s: &RealSample<'_, 10, Los3<Path3>>) -> (Los3Diagnostics, [f64; 3]) {
    let mut d = *s.diagnostics;
    let measured = d.signals.d_e;
    let c = s.controller;
    let varpi = if ran(s.status) { d.varpi } else { c.varpi() };
    match c.guidance(s.state, varpi, c.estimates()) {
        Ok(g) => {
            d.varpi = varpi;
            let t = &mut d.signals;
            (t.d_e, t.psi_e, t.theta_e) = (g.d_e, g.psi_e, g.theta_e);
            (t.alpha, t.beta, t.vt) = (g.alpha, g.beta, g.vt);
        }
        Err(_) => d.signals.d_e = [f64::NAN; 3],
    }
    (d, measured)
}

/// Run `ctrl` on `plant` through the sensors and the fault policy; `each`
/// records one tick. The plant saturates its inputs itself (as in the plain
/// loop), so the actuators of the loop are ideal.
#[allow(clippy::too_many_arguments)]
fn go<C, S>(
    plant: &DoPanPlant,
    ctrl: C,
    policy: FaultPolicy<Forces3>,
    sensors: SensorConfig<10>,
    seed: u64,
    x0: &State,
    cfg: &SimConfig,
    each: S,
) -> (Outcome, FaultCounts, u64)
where
    C: Controller<10, Command = Forces3>,
    C::Diagnostics: Default,
    S: FnMut(&RealSample<'_, 10, C>),
{
    let mut sup = Supervisor::new(ctrl, policy);
    let mut sensors = Sensors::new(sensors, seed);
    let out = run_realistic(plant, &mut sup, &mut Ideal, &mut sensors, x0, cfg, each);
    (out, sup.counts(), sensors.dropouts())
}

/// A 3-D scenario in the realistic loop (GIL released): `sensors` = (noise
/// in state order `[x, y, z, theta, psi, u, v, w, q, r]`, latency in ticks,
/// dropout probability) or None (the state), `faults` = (timeout, gap_limit,
/// safe_command `[tau_u, tau_q, tau_r]`) or None (the defaults), `seed` the
/// sensors' random stream. Returns the arrays of `simulate_3d` (path errors
/// of the true state) plus `fault_status` (0 ok, 1 hold, 2 stale,
/// 3 recovered), `xe_measured`, `ye_measured`, `ze_measured` (the
/// controller's own errors, NaN where the law did not run) and `faults` =
/// dict(ok, hold, stale, recovered, dropouts). `outages`: scheduled outage
/// windows [[start, end], ...] s (at most 8; no measurement while
/// start <= t < end).
#[pyfunction]
#[pyo3(signature = (plant, controller, initial, dt, duration, substeps = 1, *, sensors = None, faults = None, seed = 0, outages = None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_3d_realistic<'py>(
    py: Python<'py>,
    plant: PyRef<'py, super::PyDoPanPlant>,
    controller: &Bound<'py, PyAny>,
    initial: [f64; 10],
    dt: f64,
    duration: f64,
    substeps: u32,
    sensors: Option<([f64; 10], usize, f64)>,
    faults: Option<(f64, f64, [f64; 3])>,
    seed: u64,
    outages: Option<Vec<[f64; 2]>>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = run_config(&initial, dt, duration, substeps)?;
    if initial[3].abs() >= std::f64::consts::FRAC_PI_2 - 1e-9 {
        return Err(ConfigError::new_err((
            format!("initial.theta = {}: out of range, allowed (-pi/2, pi/2) (the Euler kinematics are singular at ±pi/2)", initial[3]),
            "initial.theta",
        )));
    }
    let sensors = match sensors {
        None => SensorConfig::ideal(),
        Some((noise, latency, dropout)) => {
            SensorConfig::new(noise, latency, dropout).map_err(config_err)?
        }
    }
    .with_outages(outages.as_deref().unwrap_or(&[]))
    .map_err(config_err)?;
    let (timeout, gap_limit, safe) =
        faults.unwrap_or((DEFAULT_TIMEOUT, DEFAULT_GAP_LIMIT, [0.0; 3]));
    let policy = FaultPolicy::new(timeout, gap_limit, forces(safe)).map_err(config_err)?;
    let x0 = State::from(initial);
    let n = cfg.samples();
    let p = plant.inner.clone();
    let mut extra = Extra3::new(n);
    let (rec, outcome, kind) = if let Ok(c) = controller.cast::<PyFuzzy>() {
        let ctrl = c.borrow().inner.clone();
        let (r, o, e) = py.detach(move || {
            let mut rec = Record3::new(n);
            let (o, counts, dropouts) = go(&p, ctrl, policy, sensors, seed, &x0, &cfg, |s| {
                let (d, m) = true_diagnostics(s, &p);
                rec.push(&p, s.t, s.state, s.command, &d);
                extra.push(s.status, ran(s.status), m);
                for ch in s.controller.channels() {
                    rec.d_hat.push(ch.d);
                    rec.g_hat.push(ch.g);
                    rec.fuzzy.push(ch.approx);
                }
            });
            (extra.counts, extra.dropouts) = (counts, dropouts);
            (rec, o, extra)
        });
        extra = e;
        (r, o, "fuzzy")
    } else if let Ok(c) = controller.cast::<PyFsmc>() {
        let ctrl = c.borrow().inner.clone();
        let (r, o, e) = py.detach(move || {
            let mut rec = Record3::new(n);
            let (o, counts, dropouts) = go(&p, ctrl, policy, sensors, seed, &x0, &cfg, |s| {
                let (d, m) = true_diagnostics(s, &p);
                rec.push(&p, s.t, s.state, s.command, &d);
                extra.push(s.status, ran(s.status), m);
                rec.fuzzy.extend_from_slice(&s.controller.rho());
            });
            (extra.counts, extra.dropouts) = (counts, dropouts);
            (rec, o, extra)
        });
        extra = e;
        (r, o, "fsmc")
    } else if let Ok(c) = controller.cast::<PyLos3>() {
        let ctrl = c.borrow().inner.clone();
        let u_d = ctrl.config().u_d;
        let names = los3_estimate_names(ctrl.config().guidance);
        let (r, o, e) = py.detach(move || {
            let mut rec = Record3::los(n);
            let (o, counts, dropouts) = go(&p, ctrl, policy, sensors, seed, &x0, &cfg, |s| {
                let (d, m) = true_los(s);
                rec.push_los(&p, s.t, s.state, s.command, u_d, &d);
                extra.push(s.status, ran(s.status), m);
            });
            (extra.counts, extra.dropouts) = (counts, dropouts);
            (rec, o, extra)
        });
        let [psi_d, theta_d, e0, e1] = r.los;
        let d = run_dict(py, &COLUMNS_3D, r.cols, &o)?;
        d.set_item("psi_d", PyArray1::from_vec(py, psi_d))?;
        d.set_item("theta_d", PyArray1::from_vec(py, theta_d))?;
        d.set_item(names[0], PyArray1::from_vec(py, e0))?;
        d.set_item(names[1], PyArray1::from_vec(py, e1))?;
        add_extra(py, &d, e)?;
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
    add_extra(py, &d, extra)?;
    Ok(d)
}

fn add_extra(py: Python<'_>, d: &Bound<'_, PyDict>, e: Extra3) -> PyResult<()> {
    let [xe, ye, ze] = e.measured;
    d.set_item("fault_status", PyArray1::from_vec(py, e.status))?;
    d.set_item("xe_measured", PyArray1::from_vec(py, xe))?;
    d.set_item("ye_measured", PyArray1::from_vec(py, ye))?;
    d.set_item("ze_measured", PyArray1::from_vec(py, ze))?;
    let counts = counts_dict(py, &e.counts)?;
    counts.set_item("dropouts", e.dropouts)?;
    d.set_item("faults", counts)?;
    Ok(())
}
