//! The batch kernel of `auvpath.sweep`: a chunk of whole 2-D runs on a
//! rayon pool with the GIL released. Conversion only, no mathematics: every
//! run is `run_2d`, the loop `simulate_2d` runs, so a run of a batch gives
//! the arrays of the same run alone.
//!
//! Inputs are converted to Rust values first (with the GIL), then the runs
//! go to the pool (without it); the outputs are columnar: each channel of
//! all runs concatenated into one array, run i at `offsets[i]..offsets[i+1]`.
//! A run that fails (at construction of its loop or during it) is a row with
//! its status and message, never an exception for the batch.
//!
//! With `u_d` given, each run's metrics (`auv_core::metrics::metrics_2d`,
//! the function `Result.metrics()` calls) are computed on the pool too and
//! returned as one float64 array per metric; with `arrays = False` the
//! per-sample channels are not recorded at all (a metrics-only sweep): each
//! run feeds its samples to the metrics accumulator (`Online2`, the one
//! `metrics_2d` runs on a record), so it allocates no per-sample buffer —
//! except a run that stops early, run again with its record (the bounds of
//! its last half are those of its truncated record, not known in advance).

use crate::{
    current_arg, los_estimate_name, run_2d, run_2d_online, run_args_2d, run_config, status_name,
    ConfigError, Ctrl2, Plant2, Record2, COLUMNS_2D,
};
use auv_core::control::LosGuidance;
use auv_core::metrics::{metrics_2d, Crab, CrabEstimate, Metrics2, Online2, Present2, Series2};
use auv_core::model::Current2;
use auv_core::sim::{Outcome, SimConfig};
use nalgebra::Vector6;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

/// The environment variable that caps the pool's threads (as `threads`).
const NUM_THREADS_ENV: &str = "AUVPATH_NUM_THREADS";

/// The pool of this process: rebuilt when the thread count changes, and
/// when the process id changes — a forked child inherits the parent's pool
/// object but none of its threads, and would wait on it for ever.
struct Pool {
    pid: u32,
    threads: usize,
    pool: Arc<rayon::ThreadPool>,
}

static POOL: Mutex<Option<Pool>> = Mutex::new(None);

/// The thread count: `threads`, else `AUVPATH_NUM_THREADS`, else the cores.
fn thread_count(threads: Option<usize>) -> PyResult<usize> {
    let bad = |v: String, key: &str| {
        ConfigError::new_err((
            format!("{key} = {v}: out of range, allowed integer >= 1"),
            key.to_string(),
        ))
    };
    match threads {
        Some(0) => Err(bad("0".into(), "threads")),
        Some(n) => Ok(n),
        None => match std::env::var(NUM_THREADS_ENV) {
            Ok(v) => match v.trim().parse::<usize>() {
                Ok(n) if n >= 1 => Ok(n),
                _ => Err(bad(format!("{v:?}"), NUM_THREADS_ENV)),
            },
            Err(_) => Ok(std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)),
        },
    }
}

fn pool(threads: usize) -> PyResult<Arc<rayon::ThreadPool>> {
    let pid = std::process::id();
    let mut guard = POOL.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(p) = guard.as_ref() {
        if p.pid == pid && p.threads == threads {
            return Ok(p.pool.clone());
        }
    }
    if let Some(old) = guard.take() {
        if old.pid != pid {
            // Inherited across fork: its threads are not in this process, so
            // it must not be dropped (that would signal threads that do not
            // exist); leak the handle.
            std::mem::forget(old);
        }
    }
    let built = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .thread_name(|i| format!("auvpath-{i}"))
        .build()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("thread pool: {e}")))?;
    let built = Arc::new(built);
    *guard = Some(Pool {
        pid,
        threads,
        pool: built.clone(),
    });
    Ok(built)
}

/// One run of a batch, converted.
// One value per run, moved once: boxing would add an allocation for nothing.
#[allow(clippy::large_enum_variant)]
enum Job {
    Ready {
        plant: Plant2,
        ctrl: Ctrl2,
        current: Option<Current2>,
        x0: Vector6<f64>,
        cfg: SimConfig,
        /// The metrics' settings, if wanted.
        metrics: Option<MetricArgs>,
        /// Return the arrays (else, with `metrics`, nothing is recorded: the
        /// metrics are accumulated as the run goes).
        keep: bool,
    },
    /// Its loop could not be set up: (status, message).
    Invalid(&'static str, String),
}

/// What the metrics of a run need besides its record.
#[derive(Clone, Copy)]
struct MetricArgs {
    threshold: f64,
    u_d: f64,
    /// (κ, Δ) of an ILOS run.
    ilos: Option<(f64, f64)>,
}

/// The metrics of a finished run (the samples it recorded).
fn run_metrics(
    rec: &Record2,
    out: &Outcome,
    los: Option<LosGuidance>,
    args: &MetricArgs,
) -> Metrics2 {
    let col = |name: &str| {
        let k = COLUMNS_2D.iter().position(|c| *c == name);
        k.map(|k| rec.cols[k].as_slice())
    };
    let n = rec.cols[0].len();
    let series = Series2 {
        t: col("t"),
        s1: col("s1"),
        y1: col("y1"),
        u: col("u"),
        psi_e: col("psi_e"),
        f: col("F"),
        gamma: col("Gamma"),
        vt: col("vt"),
        denominator: col("denominator"),
    };
    let estimate = rec.los[2].as_slice();
    let crab = match (los, args.ilos) {
        (Some(LosGuidance::Alos), _) => CrabEstimate::Alos(estimate),
        (Some(LosGuidance::Ilos), Some((kappa, lookahead))) => CrabEstimate::Ilos {
            y_int: estimate,
            kappa,
            lookahead,
        },
        _ => CrabEstimate::None,
    };
    metrics_2d(
        &series,
        n,
        out.failure.is_none(),
        args.threshold,
        Some(args.u_d),
        crab,
    )
}

/// One run's output.
// One value per run, moved once: boxing would add an allocation for nothing.
#[allow(clippy::large_enum_variant)]
enum Done {
    /// The record (empty unless kept), the samples, the outcome, adaptive
    /// (robust), the LOS law (LOS runs), the metrics (if wanted).
    Ran(
        Record2,
        usize,
        Outcome,
        bool,
        Option<LosGuidance>,
        Option<Metrics2>,
    ),
    Invalid(&'static str, String),
}

/// The LOS estimate the metrics read, for the LOS law of a run.
fn crab(los: Option<LosGuidance>, ilos: Option<(f64, f64)>) -> Crab {
    match (los, ilos) {
        (Some(LosGuidance::Alos), _) => Crab::Alos,
        (Some(LosGuidance::Ilos), Some((kappa, lookahead))) => Crab::Ilos { kappa, lookahead },
        _ => Crab::None,
    }
}

/// A record with no samples: what a metrics-only run returns.
fn no_samples(switches: [u64; 3], psi_wraps: u32) -> Record2 {
    Record2 {
        cols: std::array::from_fn(|_| Vec::new()),
        q_hat: Vec::new(),
        p_hat: Vec::new(),
        d_hat: Vec::new(),
        switches,
        psi_wraps,
        los: std::array::from_fn(|_| Vec::new()),
    }
}

fn execute(job: Job) -> Done {
    match job {
        Job::Ready {
            plant,
            ctrl,
            current,
            x0,
            cfg,
            metrics,
            keep,
        } => {
            let adaptive = ctrl.adaptive();
            let los = ctrl.los();
            if let (false, Some(a)) = (keep, metrics.as_ref()) {
                // Metrics only: accumulated as the run goes, nothing recorded.
                // The windows' bounds are those of the complete run's record
                // (t_k = k dt, k = 0..N: sim::run); a run that stops early
                // has other bounds, and is run again below with its record
                // (the same run: the loop is deterministic).
                let t_last = cfg.steps as f64 * cfg.dt;
                let mut acc = Online2::new(
                    0.0,
                    t_last,
                    Present2::ALL,
                    a.threshold,
                    Some(a.u_d),
                    crab(los, a.ilos),
                );
                let (out, counts) =
                    run_2d_online(plant, ctrl.clone(), current.as_ref(), &x0, &cfg, &mut acc);
                if out.failure.is_none() && acc.samples() == cfg.samples() {
                    let m = acc.finish(true);
                    let rec = no_samples(counts.switches, counts.psi_wraps);
                    return Done::Ran(rec, out.samples, out, adaptive, los, Some(m));
                }
            }
            let (rec, out) = run_2d(plant, ctrl, current.as_ref(), &x0, &cfg);
            let m = metrics.map(|a| run_metrics(&rec, &out, los, &a));
            let samples = rec.cols[0].len();
            let rec = if keep {
                rec
            } else {
                no_samples(rec.switches, rec.psi_wraps)
            };
            Done::Ran(rec, samples, out, adaptive, los, m)
        }
        Job::Invalid(s, m) => Done::Invalid(s, m),
    }
}

/// Run a chunk of 2-D runs on the pool (GIL released); see `_core.pyi`.
#[pyfunction]
#[pyo3(signature = (plants, controllers, initials, dt, duration, substeps, threads = None, currents = None, *, u_d = None, ilos = None, threshold = 0.1, arrays = true))]
#[allow(clippy::too_many_arguments)]
fn simulate_batch_2d<'py>(
    py: Python<'py>,
    plants: Vec<Bound<'py, PyAny>>,
    controllers: Vec<Bound<'py, PyAny>>,
    initials: Vec<[f64; 6]>,
    dt: Vec<f64>,
    duration: Vec<f64>,
    substeps: Vec<u32>,
    threads: Option<usize>,
    currents: Option<Vec<Bound<'py, PyAny>>>,
    u_d: Option<Vec<f64>>,
    ilos: Option<Vec<Option<(f64, f64)>>>,
    threshold: f64,
    arrays: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let n = plants.len();
    let currents_len = currents.as_ref().map_or(n, Vec::len);
    if threshold.is_nan() || threshold <= 0.0 {
        return Err(ConfigError::new_err((
            format!("threshold = {threshold}: out of range, allowed (0, inf) m"),
            "threshold",
        )));
    }
    for (key, len) in [
        ("controllers", controllers.len()),
        ("initials", initials.len()),
        ("dt", dt.len()),
        ("duration", duration.len()),
        ("substeps", substeps.len()),
        ("currents", currents_len),
        ("u_d", u_d.as_ref().map_or(n, Vec::len)),
        ("ilos", ilos.as_ref().map_or(n, Vec::len)),
    ] {
        if len != n {
            return Err(ConfigError::new_err((
                format!("{key}: {len} entries for {n} plants; every argument has one per run"),
                key,
            )));
        }
    }
    let threads = thread_count(threads)?;
    // One thread: the calling thread runs the chunk (no hand-over to a worker).
    let pool = if threads > 1 {
        Some(pool(threads)?)
    } else {
        None
    };
    // Convert everything first, with the GIL; a wrong object type is a
    // programming error (TypeError for the batch), a bad loop setting a row.
    let mut jobs = Vec::with_capacity(n);
    for i in 0..n {
        let (plant, ctrl) = run_args_2d(&plants[i], &controllers[i])?;
        let current = current_arg(currents.as_ref().map(|c| &c[i]))?;
        let metrics = u_d.as_ref().map(|u| MetricArgs {
            threshold,
            u_d: u[i],
            ilos: ilos.as_ref().and_then(|l| l[i]),
        });
        jobs.push(
            match run_config(&initials[i], dt[i], duration[i], substeps[i]) {
                Ok(cfg) => Job::Ready {
                    plant,
                    ctrl,
                    current,
                    x0: Vector6::from(initials[i]),
                    cfg,
                    metrics,
                    keep: arrays,
                },
                Err(e) => Job::Invalid("config_error", e.value(py).to_string()),
            },
        );
    }
    let done: Vec<Done> = py.detach(move || match pool {
        Some(pool) => pool.install(|| jobs.into_par_iter().map(execute).collect()),
        None => jobs.into_iter().map(execute).collect(),
    });
    let wanted = u_d.is_some();
    columns(py, done, wanted, arrays)
}

/// The columnar output of a batch.
/// `metrics`: the metric columns (NaN where undefined or for an invalid
/// run; the flags 1.0 / 0.0 / NaN); `arrays`: the per-sample channels.
fn columns<'py>(
    py: Python<'py>,
    done: Vec<Done>,
    metrics: bool,
    arrays: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let total: usize = if arrays {
        done.iter()
            .map(|d| match d {
                Done::Ran(r, ..) => r.cols[0].len(),
                Done::Invalid(..) => 0,
            })
            .sum()
    } else {
        0
    };
    let any_adaptive = arrays
        && done
            .iter()
            .any(|d| matches!(d, Done::Ran(_, _, _, true, ..)));
    let any_los = arrays
        && done
            .iter()
            .any(|d| matches!(d, Done::Ran(_, _, _, _, Some(_), _)));
    let width = if metrics { done.len() } else { 0 };
    let mut metric_cols: Vec<Vec<f64>> = (0..Metrics2::NAMES.len() + Metrics2::FLAG_NAMES.len())
        .map(|_| Vec::with_capacity(width))
        .collect();
    let mut samples = Vec::with_capacity(done.len());
    let mut cols: [Vec<f64>; 18] = std::array::from_fn(|_| Vec::with_capacity(total));
    let est = |k: usize| {
        if any_adaptive {
            Vec::with_capacity(total * k)
        } else {
            Vec::new()
        }
    };
    let (mut q_hat, mut p_hat, mut d_hat) = (est(3), est(7), est(3));
    // ψ_d, r_d and the estimate of the LOS runs (NaN rows for the others).
    let mut los_cols: [Vec<f64>; 3] = std::array::from_fn(|_| {
        if any_los {
            Vec::with_capacity(total)
        } else {
            Vec::new()
        }
    });
    let mut los_names: Vec<Option<&'static str>> = Vec::new();
    let mut is_los: Vec<bool> = Vec::new();
    let mut offsets = Vec::with_capacity(done.len() + 1);
    offsets.push(0_i64);
    let (mut status, mut message) = (Vec::new(), Vec::new());
    let mut fail_step: Vec<Option<usize>> = Vec::new();
    let mut psi_wraps = Vec::new();
    let mut switches: Vec<Option<[u64; 3]>> = Vec::new();
    for d in done {
        match d {
            Done::Ran(rec, rows, out, adaptive, los, m) => {
                samples.push(rows as i64);
                if let Some(m) = m.filter(|_| metrics) {
                    let flags = m.flags().map(|b| Some(if b { 1.0 } else { 0.0 }));
                    for (c, v) in metric_cols
                        .iter_mut()
                        .zip(m.values().into_iter().chain(flags))
                    {
                        c.push(v.unwrap_or(f64::NAN));
                    }
                }
                if any_los {
                    for (c, r) in los_cols.iter_mut().zip(&rec.los) {
                        if los.is_some() {
                            c.extend_from_slice(r);
                        } else {
                            c.extend(std::iter::repeat_n(f64::NAN, rows));
                        }
                    }
                }
                is_los.push(los.is_some());
                los_names.push(los.and_then(los_estimate_name));
                if arrays {
                    for (c, r) in cols.iter_mut().zip(rec.cols) {
                        c.extend_from_slice(&r);
                    }
                }
                if any_adaptive {
                    if adaptive {
                        q_hat.extend_from_slice(&rec.q_hat);
                        p_hat.extend_from_slice(&rec.p_hat);
                        d_hat.extend_from_slice(&rec.d_hat);
                    } else {
                        q_hat.extend(std::iter::repeat_n(f64::NAN, rows * 3));
                        p_hat.extend(std::iter::repeat_n(f64::NAN, rows * 7));
                        d_hat.extend(std::iter::repeat_n(f64::NAN, rows * 3));
                    }
                }
                match &out.failure {
                    None => {
                        status.push("ok");
                        message.push(String::new());
                        fail_step.push(None);
                    }
                    Some(f) => {
                        status.push(status_name(&f.error));
                        message.push(format!("step {} (t = {} s): {}", f.step, f.t, f.error));
                        fail_step.push(Some(f.step));
                    }
                }
                psi_wraps.push(rec.psi_wraps);
                switches.push(adaptive.then_some(rec.switches));
                let kept = if arrays { rows as i64 } else { 0 };
                offsets.push(offsets[offsets.len() - 1] + kept);
            }
            Done::Invalid(s, m) => {
                samples.push(0);
                if metrics {
                    for c in metric_cols.iter_mut() {
                        c.push(f64::NAN);
                    }
                }
                status.push(s);
                message.push(m);
                fail_step.push(Some(0));
                psi_wraps.push(0);
                switches.push(None);
                is_los.push(false);
                los_names.push(None);
                offsets.push(offsets[offsets.len() - 1]);
            }
        }
    }
    let out = PyDict::new(py);
    if arrays {
        for (name, col) in COLUMNS_2D.iter().zip(cols) {
            out.set_item(name, PyArray1::from_vec(py, col))?;
        }
    }
    if metrics {
        let table = PyDict::new(py);
        let names = Metrics2::NAMES.iter().chain(Metrics2::FLAG_NAMES.iter());
        for (name, col) in names.zip(metric_cols) {
            table.set_item(name, PyArray1::from_vec(py, col))?;
        }
        out.set_item("metrics", table)?;
    }
    out.set_item("samples", PyArray1::from_vec(py, samples))?;
    if any_adaptive {
        out.set_item("q_hat", PyArray1::from_vec(py, q_hat).reshape([total, 3])?)?;
        out.set_item("p_hat", PyArray1::from_vec(py, p_hat).reshape([total, 7])?)?;
        out.set_item("d_hat", PyArray1::from_vec(py, d_hat).reshape([total, 3])?)?;
    }
    if any_los {
        let [psi_d, r_d, estimate] = los_cols;
        out.set_item("psi_d", PyArray1::from_vec(py, psi_d))?;
        out.set_item("r_d", PyArray1::from_vec(py, r_d))?;
        out.set_item("los_estimate", PyArray1::from_vec(py, estimate))?;
    }
    out.set_item("los", is_los)?;
    out.set_item("los_estimate_name", los_names)?;
    out.set_item("offsets", PyArray1::from_vec(py, offsets))?;
    out.set_item("status", status)?;
    out.set_item("message", message)?;
    out.set_item("fail_step", fail_step)?;
    out.set_item("psi_wraps", psi_wraps)?;
    out.set_item("switches", switches)?;
    Ok(out)
}

/// The threads a batch would use now (`threads`, `AUVPATH_NUM_THREADS`, cores).
#[pyfunction]
#[pyo3(signature = (threads = None))]
fn batch_threads(threads: Option<usize>) -> PyResult<usize> {
    thread_count(threads)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate_batch_2d, m)?)?;
    m.add_function(wrap_pyfunction!(batch_threads, m)?)?;
    Ok(())
}
