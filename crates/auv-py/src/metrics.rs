//! `_core.metrics_2d`: the 2-D run metrics of `auv_core::metrics` for
//! `auvpath.Result.metrics()` (conversion only; the batch kernel calls the
//! same function on its runs, so the two cannot drift).

use auv_core::metrics::{metrics_2d as compute, CrabEstimate, Metrics2, Series2};
use numpy::{PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The metrics as a dict: the real-valued ones (`None` where undefined) and
/// the two flags.
pub(crate) fn metrics_dict<'py>(py: Python<'py>, m: &Metrics2) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (name, v) in Metrics2::NAMES.iter().zip(m.values()) {
        d.set_item(name, v)?;
    }
    for (name, v) in Metrics2::FLAG_NAMES.iter().zip(m.flags()) {
        d.set_item(name, v)?;
    }
    Ok(d)
}

/// The metrics of a 2-D run from its arrays (see `_core.pyi`).
#[pyfunction]
#[pyo3(signature = (arrays, samples, completed, threshold = 0.1, u_d = None, ilos = None))]
fn metrics_2d<'py>(
    py: Python<'py>,
    arrays: &Bound<'py, PyDict>,
    samples: usize,
    completed: bool,
    threshold: f64,
    u_d: Option<f64>,
    ilos: Option<(f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let get = |name: &str| -> PyResult<Option<PyReadonlyArray1<'py, f64>>> {
        match arrays.get_item(name)? {
            None => Ok(None),
            Some(v) => {
                let a: PyReadonlyArray1<'py, f64> = v.extract()?;
                if a.len() != samples {
                    return Err(pyo3::exceptions::PyValueError::new_err(format!(
                        "{name}: {} samples, expected {samples}",
                        a.len()
                    )));
                }
                Ok(Some(a))
            }
        }
    };
    let names = [
        "t",
        "s1",
        "y1",
        "u",
        "psi_e",
        "F",
        "Gamma",
        "vt",
        "denominator",
        "beta_hat",
        "y_int",
    ];
    let held = names.map(get);
    let mut views = Vec::with_capacity(held.len());
    for h in held {
        views.push(h?);
    }
    let slices: Vec<Option<&[f64]>> = views
        .iter()
        .map(|v| v.as_ref().map(|a| a.as_slice()).transpose())
        .collect::<Result<_, _>>()?;
    let series = Series2 {
        t: slices[0],
        s1: slices[1],
        y1: slices[2],
        u: slices[3],
        psi_e: slices[4],
        f: slices[5],
        gamma: slices[6],
        vt: slices[7],
        denominator: slices[8],
    };
    let crab = match (slices[9], slices[10], ilos) {
        (Some(beta_hat), _, _) => CrabEstimate::Alos(beta_hat),
        (None, Some(y_int), Some((kappa, lookahead))) => CrabEstimate::Ilos {
            y_int,
            kappa,
            lookahead,
        },
        _ => CrabEstimate::None,
    };
    let m = compute(&series, samples, completed, threshold, u_d, crab);
    metrics_dict(py, &m)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(metrics_2d, m)?)?;
    m.add("METRICS_2D", Metrics2::NAMES.to_vec())?;
    m.add("METRIC_FLAGS_2D", Metrics2::FLAG_NAMES.to_vec())?;
    Ok(())
}
