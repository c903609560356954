//! Summary metrics of a recorded 2-D run: statistics of the arrays, no model.
//!
//! The one implementation of `auvpath.Result.metrics()` (2-D) and of the
//! metric columns of the sweep's batch kernel: both call [`metrics_2d`], so
//! a sweep's table and a single run's metrics cannot drift apart.
//!
//! Definitions (`t_0`, `t_end` the first and last sample times, `N` samples):
//!
//! * settling time: the first `t_k` with `|y1| < θ` and `|s1| < θ` at `t_k`
//!   and every later sample (undefined if the last sample is outside, or
//!   the run did not complete: a truncated run has no "every later sample");
//! * "last half": the samples with `t ≥ (t_0 + t_end)/2`;
//!   RMS `√(Σ x_k² / n)` over them; total variation `Σ |x_{k+1} − x_k|`
//!   over consecutive selected samples;
//! * "tail": the samples with `t ≥ t_0 + 0.8 (t_end − t_0)` (steady y1, the
//!   crab angle −mean ψ of SPEC §3's velocity-to-tangent angle);
//! * peaks and minima propagate NaN (as a NaN sample means the run's
//!   diagnostics are not trustworthy there): a NaN anywhere gives NaN.
//!
//! Everything is `f64` and allocation-free.

use crate::math::{atan, sqrt};

/// The series a 2-D run's metrics read; `None` for a series not recorded.
/// Every given slice has the run's `N` samples.
#[derive(Clone, Copy, Debug, Default)]
pub struct Series2<'a> {
    /// Sample time, s.
    pub t: Option<&'a [f64]>,
    /// Along-track error, m.
    pub s1: Option<&'a [f64]>,
    /// Cross-track error, m.
    pub y1: Option<&'a [f64]>,
    /// Surge speed, m/s.
    pub u: Option<&'a [f64]>,
    /// Velocity-to-tangent angle ψ, rad.
    pub psi_e: Option<&'a [f64]>,
    /// Surge force, N.
    pub f: Option<&'a [f64]>,
    /// Yaw torque, N m.
    pub gamma: Option<&'a [f64]>,
    /// Total speed, m/s.
    pub vt: Option<&'a [f64]>,
    /// Yaw-law denominator.
    pub denominator: Option<&'a [f64]>,
}

/// The LOS controller's crab-angle estimate, if the run has one (SPEC §12).
#[derive(Clone, Copy, Debug, Default)]
pub enum CrabEstimate<'a> {
    /// No estimate (PLOS, the Lapierre controllers).
    #[default]
    None,
    /// ALOS: β̂, the estimate itself.
    Alos(&'a [f64]),
    /// ILOS: the integral state y_int; the estimate is atan(κ y_int / Δ).
    Ilos {
        /// The integral state, m.
        y_int: &'a [f64],
        /// κ, the integral gain.
        kappa: f64,
        /// Δ, the lookahead distance, m.
        lookahead: f64,
    },
}

/// The metrics of a 2-D run (`None`: undefined for this run).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Metrics2 {
    /// Settling time of (s1, y1) into the band, s.
    pub settling_time: Option<f64>,
    /// s1 at the last sample, m.
    pub final_s1: Option<f64>,
    /// y1 at the last sample, m.
    pub final_y1: Option<f64>,
    /// |u − u_d| at the last sample, m/s.
    pub final_u_error: Option<f64>,
    /// RMS of y1 over the last half, m.
    pub rms_y1_last_half: Option<f64>,
    /// RMS of u − u_d over the last half, m/s.
    pub rms_u_error_last_half: Option<f64>,
    /// max |F|, N.
    pub peak_f: Option<f64>,
    /// max |Γ|, N m.
    pub peak_gamma: Option<f64>,
    /// Total variation of F, N.
    pub tv_f: Option<f64>,
    /// Total variation of Γ, N m.
    pub tv_gamma: Option<f64>,
    /// Total variation of F over the last half, N.
    pub tv_f_last_half: Option<f64>,
    /// Total variation of Γ over the last half, N m.
    pub tv_gamma_last_half: Option<f64>,
    /// Mean of y1 over the tail, m.
    pub steady_y1: Option<f64>,
    /// −mean ψ over the tail, rad.
    pub crab_angle: Option<f64>,
    /// The LOS controller's final crab-angle estimate, rad.
    pub crab_estimate: Option<f64>,
    /// min v_t, m/s.
    pub min_vt: Option<f64>,
    /// Smallest yaw-law denominator.
    pub min_denominator: Option<f64>,
    /// min v_t > 0 (false if undefined or NaN).
    pub vt_positive: bool,
    /// Smallest denominator > 0 (false if undefined or NaN).
    pub denominators_positive: bool,
}

impl Metrics2 {
    /// Names of the real-valued metrics, in the order of [`Metrics2::values`]
    /// (the keys of `auvpath.Result.metrics()`).
    pub const NAMES: [&'static str; 17] = [
        "settling_time",
        "final_s1",
        "final_y1",
        "final_u_error",
        "rms_y1_last_half",
        "rms_u_error_last_half",
        "peak_F",
        "peak_Gamma",
        "tv_F",
        "tv_Gamma",
        "tv_F_last_half",
        "tv_Gamma_last_half",
        "steady_y1",
        "crab_angle",
        "crab_estimate",
        "min_vt",
        "min_denominator",
    ];
    /// Names of the boolean metrics, in the order of [`Metrics2::flags`].
    pub const FLAG_NAMES: [&'static str; 2] = ["vt_positive", "denominators_positive"];

    /// The real-valued metrics in the order of [`Metrics2::NAMES`].
    pub fn values(&self) -> [Option<f64>; 17] {
        [
            self.settling_time,
            self.final_s1,
            self.final_y1,
            self.final_u_error,
            self.rms_y1_last_half,
            self.rms_u_error_last_half,
            self.peak_f,
            self.peak_gamma,
            self.tv_f,
            self.tv_gamma,
            self.tv_f_last_half,
            self.tv_gamma_last_half,
            self.steady_y1,
            self.crab_angle,
            self.crab_estimate,
            self.min_vt,
            self.min_denominator,
        ]
    }

    /// The boolean metrics in the order of [`Metrics2::FLAG_NAMES`].
    pub fn flags(&self) -> [bool; 2] {
        [self.vt_positive, self.denominators_positive]
    }
}

fn abs(x: f64) -> f64 {
    if x < 0.0 {
        -x
    } else {
        x
    }
}

/// max |x_k| (NaN if any is NaN); `values` is not empty.
fn peak_abs(values: &[f64]) -> f64 {
    let mut m = 0.0;
    for &x in values {
        if x.is_nan() {
            return f64::NAN;
        }
        if abs(x) > m {
            m = abs(x);
        }
    }
    m
}

/// min x_k (NaN if any is NaN); `values` is not empty.
fn minimum(values: &[f64]) -> f64 {
    let mut m = f64::INFINITY;
    for &x in values {
        if x.is_nan() {
            return f64::NAN;
        }
        if x < m {
            m = x;
        }
    }
    m
}

/// The selected samples of `values`: those whose time is ≥ `from`.
fn selected<'a>(t: &'a [f64], values: &'a [f64], from: f64) -> impl Iterator<Item = f64> + 'a {
    t.iter()
        .zip(values)
        .filter(move |(tk, _)| **tk >= from)
        .map(|(_, v)| *v)
}

/// √(mean x²) of `x − offset` over the samples with t ≥ `from`.
fn rms_from(t: &[f64], values: &[f64], offset: f64, from: f64) -> f64 {
    let (mut sum, mut count) = (0.0, 0usize);
    for x in selected(t, values, from) {
        sum += (x - offset) * (x - offset);
        count += 1;
    }
    sqrt(sum / count as f64)
}

/// mean x over the samples with t ≥ `from`.
fn mean_from(t: &[f64], values: &[f64], from: f64) -> f64 {
    let (mut sum, mut count) = (0.0, 0usize);
    for x in selected(t, values, from) {
        sum += x;
        count += 1;
    }
    sum / count as f64
}

/// Σ |x_{k+1} − x_k| over consecutive samples of `values`.
fn total_variation(values: impl Iterator<Item = f64>) -> f64 {
    let mut sum = 0.0;
    let mut prev: Option<f64> = None;
    for x in values {
        if let Some(p) = prev {
            sum += abs(x - p);
        }
        prev = Some(x);
    }
    sum
}

/// The first time from which `inside` holds at every later sample (`None`
/// if it does not hold at the last).
fn settled_from(
    t: &[f64],
    inside: impl DoubleEndedIterator<Item = bool> + ExactSizeIterator,
) -> Option<f64> {
    let n = t.len();
    let mut first = n;
    for (k, ok) in inside.enumerate().rev() {
        if !ok {
            break;
        }
        first = k;
    }
    // `first == n`: the last sample is outside the band.
    (first < n).then(|| t[first])
}

/// The metrics of a run of `n` samples (see the module's definitions).
///
/// `completed`: the run reached its end (a failed run has no settling
/// time); `threshold` the band θ of the settling time, m; `u_d` the desired
/// surge speed (`None`: no speed-error metrics).
pub fn metrics_2d(
    s: &Series2<'_>,
    n: usize,
    completed: bool,
    threshold: f64,
    u_d: Option<f64>,
    crab: CrabEstimate<'_>,
) -> Metrics2 {
    if n == 0 {
        return Metrics2::default();
    }
    let last = |x: Option<&[f64]>| x.map(|v| v[n - 1]);
    let t = s.t;
    // Bounds of the last half and of the tail (t is sampled at t_k = k dt).
    let half = t.map(|t| 0.5 * (t[0] + t[n - 1]));
    let tail = t.map(|t| t[0] + 0.8 * (t[n - 1] - t[0]));
    let settling_time = match (completed, t, s.s1, s.y1) {
        (true, Some(t), Some(s1), Some(y1)) => settled_from(
            t,
            s1.iter()
                .zip(y1)
                .map(|(a, b)| abs(*b) < threshold && abs(*a) < threshold),
        ),
        _ => None,
    };
    let rms_half = |values: Option<&[f64]>, offset: f64| match (t, half, values) {
        (Some(t), Some(h), Some(v)) => Some(rms_from(t, v, offset, h)),
        _ => None,
    };
    let tv = |values: Option<&[f64]>| values.map(|v| total_variation(v.iter().copied()));
    let tv_half = |values: Option<&[f64]>| match (t, half, values) {
        (Some(t), Some(h), Some(v)) => Some(total_variation(selected(t, v, h))),
        _ => None,
    };
    let mean_tail = |values: Option<&[f64]>| match (t, tail, values) {
        (Some(t), Some(from), Some(v)) => Some(mean_from(t, v, from)),
        _ => None,
    };
    let (final_u_error, rms_u_error_last_half) = match (u_d, s.u) {
        (Some(u_d), Some(u)) => (Some(abs(u[n - 1] - u_d)), rms_half(Some(u), u_d)),
        _ => (None, None),
    };
    let crab_estimate = match crab {
        CrabEstimate::None => None,
        CrabEstimate::Alos(beta_hat) => Some(beta_hat[n - 1]),
        // SPEC §12: the ILOS integral state holds the crab angle as
        // atan(κ y_int / Δ) once the vehicle keeps its line.
        CrabEstimate::Ilos {
            y_int,
            kappa,
            lookahead,
        } => Some(atan(kappa * y_int[n - 1] / lookahead)),
    };
    let min_vt = s.vt.map(minimum);
    let min_denominator = s.denominator.map(minimum);
    Metrics2 {
        settling_time,
        final_s1: last(s.s1),
        final_y1: last(s.y1),
        final_u_error,
        rms_y1_last_half: rms_half(s.y1, 0.0),
        rms_u_error_last_half,
        peak_f: s.f.map(peak_abs),
        peak_gamma: s.gamma.map(peak_abs),
        tv_f: tv(s.f),
        tv_gamma: tv(s.gamma),
        tv_f_last_half: tv_half(s.f),
        tv_gamma_last_half: tv_half(s.gamma),
        steady_y1: mean_tail(s.y1),
        crab_angle: mean_tail(s.psi_e).map(|m| -m),
        crab_estimate,
        min_vt,
        min_denominator,
        vt_positive: min_vt.is_some_and(|m| m > 0.0),
        denominators_positive: min_denominator.is_some_and(|m| m > 0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_of_a_hand_computed_run() {
        // t = 0..4 s; y1 settles into |y1| < 0.5 from t = 2 (with s1).
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y1 = [2.0, -1.0, 0.4, 0.1, -0.2];
        let s1 = [0.0; 5];
        let u = [1.0, 1.5, 2.0, 2.5, 1.0];
        let f = [1.0, -3.0, 2.0, 2.0, 0.0];
        let vt = [1.0, 0.5, f64::NAN, 1.0, 1.0];
        let s = Series2 {
            t: Some(&t),
            s1: Some(&s1),
            y1: Some(&y1),
            u: Some(&u),
            f: Some(&f),
            vt: Some(&vt),
            ..Series2::default()
        };
        let m = metrics_2d(&s, 5, true, 0.5, Some(2.0), CrabEstimate::None);
        assert_eq!(m.settling_time, Some(2.0));
        assert_eq!(m.final_y1, Some(-0.2));
        assert_eq!(m.final_u_error, Some(1.0));
        // last half: t >= 2: y1 = 0.4, 0.1, -0.2 -> sqrt(0.21 / 3)
        assert!(abs(m.rms_y1_last_half.unwrap() - sqrt(0.21_f64 / 3.0)) < 1e-15);
        // u - u_d over t >= 2: 0, 0.5, -1 -> sqrt(1.25 / 3)
        assert!(abs(m.rms_u_error_last_half.unwrap() - sqrt(1.25_f64 / 3.0)) < 1e-15);
        assert_eq!(m.peak_f, Some(3.0));
        assert_eq!(m.tv_f, Some(4.0 + 5.0 + 0.0 + 2.0));
        assert_eq!(m.tv_f_last_half, Some(2.0));
        // tail: t >= 3.2 -> the last sample only
        assert_eq!(m.steady_y1, Some(-0.2));
        assert!(m.min_vt.unwrap().is_nan() && !m.vt_positive);
        assert_eq!(m.peak_gamma, None);
        assert_eq!(m.min_denominator, None);
        assert!(!m.denominators_positive);
        // not completed: no settling time; the last sample outside: none either
        assert_eq!(
            metrics_2d(&s, 5, false, 0.5, None, CrabEstimate::None).settling_time,
            None
        );
        assert_eq!(
            metrics_2d(&s, 5, true, 0.15, None, CrabEstimate::None).settling_time,
            None
        );
        let ilos = CrabEstimate::Ilos {
            y_int: &y1,
            kappa: 2.0,
            lookahead: 4.0,
        };
        let m = metrics_2d(&s, 5, true, 0.5, None, ilos);
        assert_eq!(m.crab_estimate, Some(atan(-0.1_f64)));
        assert_eq!(m.final_u_error, None);
        assert_eq!(
            metrics_2d(&s, 0, true, 0.5, None, ilos),
            Metrics2::default()
        );
    }
}
