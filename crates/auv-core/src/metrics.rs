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
//! Everything is `f64` and allocation-free. The metrics are accumulated
//! sample by sample ([`Online2`]): [`metrics_2d`] feeds it a record, the
//! batch kernel of a metrics-only sweep feeds it the run as it goes (no
//! record at all); the two give the same values bit for bit.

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

/// The LOS controller's crab-angle estimate of an online run: which law's
/// (the value itself is the [`Tick2::estimate`] of each tick).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Crab {
    /// No estimate (PLOS, the Lapierre controllers).
    #[default]
    None,
    /// ALOS: the estimate is β̂ itself.
    Alos,
    /// ILOS: the estimate is atan(κ y_int / Δ) of the integral state y_int.
    Ilos {
        /// κ, the integral gain.
        kappa: f64,
        /// Δ, the lookahead distance, m.
        lookahead: f64,
    },
}

/// One sample of a 2-D run, as the metrics read it (a series the run does
/// not have: any value, it is masked by [`Present2`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tick2 {
    /// Sample time, s.
    pub t: f64,
    /// Along-track error, m.
    pub s1: f64,
    /// Cross-track error, m.
    pub y1: f64,
    /// Surge speed, m/s.
    pub u: f64,
    /// Velocity-to-tangent angle ψ, rad.
    pub psi_e: f64,
    /// Surge force, N.
    pub f: f64,
    /// Yaw torque, N m.
    pub gamma: f64,
    /// Total speed, m/s.
    pub vt: f64,
    /// Yaw-law denominator.
    pub denominator: f64,
    /// The LOS estimate (y_int or β̂; see [`Crab`]).
    pub estimate: f64,
}

/// Which series a run has (the `Some`s of a [`Series2`]); a run of the
/// batch kernel has them all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Present2 {
    /// Sample times.
    pub t: bool,
    /// s1.
    pub s1: bool,
    /// y1.
    pub y1: bool,
    /// u.
    pub u: bool,
    /// ψ.
    pub psi_e: bool,
    /// F.
    pub f: bool,
    /// Γ.
    pub gamma: bool,
    /// v_t.
    pub vt: bool,
    /// The denominator.
    pub denominator: bool,
}

impl Present2 {
    /// Every series.
    pub const ALL: Present2 = Present2 {
        t: true,
        s1: true,
        y1: true,
        u: true,
        psi_e: true,
        f: true,
        gamma: true,
        vt: true,
        denominator: true,
    };
}

/// max |x| so far, NaN once a NaN was seen (NaN propagates: see the module).
#[derive(Clone, Copy, Debug)]
struct PeakAbs(f64);

impl PeakAbs {
    #[inline]
    fn push(&mut self, x: f64) {
        if x.is_nan() {
            self.0 = f64::NAN;
        } else if abs(x) > self.0 {
            // NaN > x is false: once NaN, it stays NaN.
            self.0 = abs(x);
        }
    }
}

/// min x so far, NaN once a NaN was seen.
#[derive(Clone, Copy, Debug)]
struct Minimum(f64);

impl Minimum {
    #[inline]
    fn push(&mut self, x: f64) {
        if x.is_nan() || self.0.is_nan() {
            self.0 = f64::NAN;
        } else if x < self.0 {
            self.0 = x;
        }
    }
}

/// Σ |x_{k+1} − x_k| over the samples pushed, in order.
#[derive(Clone, Copy, Debug, Default)]
struct Variation {
    sum: f64,
    prev: Option<f64>,
}

impl Variation {
    #[inline]
    fn push(&mut self, x: f64) {
        if let Some(p) = self.prev {
            self.sum += abs(x - p);
        }
        self.prev = Some(x);
    }
}

/// The metrics of a 2-D run accumulated sample by sample (no record): what
/// each needs as the run goes — the band's entry time, sums over the last
/// half and the tail (whose bounds follow from the first and last sample
/// times, given in advance), peaks, minima, variations, the last values.
///
/// Fed the samples of a record in order it gives bit for bit the values of
/// [`metrics_2d`] on that record ([`metrics_2d`] is this accumulator on the
/// record's slices): the same sums in the same order.
#[derive(Clone, Copy, Debug)]
pub struct Online2 {
    present: Present2,
    threshold: f64,
    u_d: Option<f64>,
    crab: Crab,
    /// First time of the last half, first time of the tail, s.
    half: f64,
    tail: f64,
    n: usize,
    /// The start of the current stretch inside the band (None: outside).
    settled: Option<f64>,
    last: Tick2,
    half_count: usize,
    sum_y1_sq: f64,
    sum_u_error_sq: f64,
    tail_count: usize,
    sum_y1_tail: f64,
    sum_psi_tail: f64,
    peak_f: PeakAbs,
    peak_gamma: PeakAbs,
    tv_f: Variation,
    tv_gamma: Variation,
    tv_f_half: Variation,
    tv_gamma_half: Variation,
    min_vt: Minimum,
    min_denominator: Minimum,
}

impl Online2 {
    /// An accumulator for a run whose samples run from `t_first` to
    /// `t_last` (the record's first and last sample times: the bounds of
    /// the last half and the tail); `threshold`, `u_d` as in [`metrics_2d`].
    pub fn new(
        t_first: f64,
        t_last: f64,
        present: Present2,
        threshold: f64,
        u_d: Option<f64>,
        crab: Crab,
    ) -> Self {
        Online2 {
            present,
            threshold,
            u_d,
            crab,
            half: 0.5 * (t_first + t_last),
            tail: t_first + 0.8 * (t_last - t_first),
            n: 0,
            settled: None,
            last: Tick2::default(),
            half_count: 0,
            sum_y1_sq: 0.0,
            sum_u_error_sq: 0.0,
            tail_count: 0,
            sum_y1_tail: 0.0,
            sum_psi_tail: 0.0,
            peak_f: PeakAbs(0.0),
            peak_gamma: PeakAbs(0.0),
            tv_f: Variation::default(),
            tv_gamma: Variation::default(),
            tv_f_half: Variation::default(),
            tv_gamma_half: Variation::default(),
            min_vt: Minimum(f64::INFINITY),
            min_denominator: Minimum(f64::INFINITY),
        }
    }

    /// Samples pushed so far.
    pub fn samples(&self) -> usize {
        self.n
    }

    /// The next sample.
    #[inline]
    pub fn push(&mut self, s: &Tick2) {
        self.n += 1;
        self.last = *s;
        // Settling: the start of the stretch inside the band that reaches
        // the current sample (a sample outside ends it).
        let inside = abs(s.y1) < self.threshold && abs(s.s1) < self.threshold;
        if !inside {
            self.settled = None;
        } else if self.settled.is_none() {
            self.settled = Some(s.t);
        }
        let u_d = self.u_d.unwrap_or(0.0);
        if s.t >= self.half {
            self.half_count += 1;
            self.sum_y1_sq += s.y1 * s.y1;
            self.sum_u_error_sq += (s.u - u_d) * (s.u - u_d);
            self.tv_f_half.push(s.f);
            self.tv_gamma_half.push(s.gamma);
        }
        if s.t >= self.tail {
            self.tail_count += 1;
            self.sum_y1_tail += s.y1;
            self.sum_psi_tail += s.psi_e;
        }
        self.peak_f.push(s.f);
        self.peak_gamma.push(s.gamma);
        self.tv_f.push(s.f);
        self.tv_gamma.push(s.gamma);
        self.min_vt.push(s.vt);
        self.min_denominator.push(s.denominator);
    }

    /// The metrics of the samples pushed; `completed`: the run reached its
    /// end (a failed run has no settling time).
    pub fn finish(&self, completed: bool) -> Metrics2 {
        if self.n == 0 {
            return Metrics2::default();
        }
        let p = self.present;
        let last = &self.last;
        let when = |ok: bool, v: f64| ok.then_some(v);
        let rms = |sum: f64, count: usize| sqrt(sum / count as f64);
        let mean = |sum: f64, count: usize| sum / count as f64;
        let speed = p.u && self.u_d.is_some();
        let crab_estimate = match self.crab {
            Crab::None => None,
            Crab::Alos => Some(last.estimate),
            // SPEC §12: the ILOS integral state holds the crab angle as
            // atan(κ y_int / Δ) once the vehicle keeps its line.
            Crab::Ilos { kappa, lookahead } => Some(atan(kappa * last.estimate / lookahead)),
        };
        let min_vt = when(p.vt, self.min_vt.0);
        let min_denominator = when(p.denominator, self.min_denominator.0);
        Metrics2 {
            settling_time: if completed && p.t && p.s1 && p.y1 {
                self.settled
            } else {
                None
            },
            final_s1: when(p.s1, last.s1),
            final_y1: when(p.y1, last.y1),
            final_u_error: when(speed, abs(last.u - self.u_d.unwrap_or(0.0))),
            rms_y1_last_half: when(p.t && p.y1, rms(self.sum_y1_sq, self.half_count)),
            rms_u_error_last_half: when(p.t && speed, rms(self.sum_u_error_sq, self.half_count)),
            peak_f: when(p.f, self.peak_f.0),
            peak_gamma: when(p.gamma, self.peak_gamma.0),
            tv_f: when(p.f, self.tv_f.sum),
            tv_gamma: when(p.gamma, self.tv_gamma.sum),
            tv_f_last_half: when(p.t && p.f, self.tv_f_half.sum),
            tv_gamma_last_half: when(p.t && p.gamma, self.tv_gamma_half.sum),
            steady_y1: when(p.t && p.y1, mean(self.sum_y1_tail, self.tail_count)),
            crab_angle: when(p.t && p.psi_e, -mean(self.sum_psi_tail, self.tail_count)),
            crab_estimate,
            min_vt,
            min_denominator,
            vt_positive: min_vt.is_some_and(|m| m > 0.0),
            denominators_positive: min_denominator.is_some_and(|m| m > 0.0),
        }
    }
}

/// The metrics of a run of `n` samples (see the module's definitions): the
/// record's samples fed to [`Online2`], in order.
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
    let present = Present2 {
        t: s.t.is_some(),
        s1: s.s1.is_some(),
        y1: s.y1.is_some(),
        u: s.u.is_some(),
        psi_e: s.psi_e.is_some(),
        f: s.f.is_some(),
        gamma: s.gamma.is_some(),
        vt: s.vt.is_some(),
        denominator: s.denominator.is_some(),
    };
    // Bounds of the last half and of the tail (no times: no windowed metric).
    let (first, last) = s.t.map_or((0.0, 0.0), |t| (t[0], t[n - 1]));
    let (kind, estimate) = match crab {
        CrabEstimate::None => (Crab::None, None),
        CrabEstimate::Alos(b) => (Crab::Alos, Some(b)),
        CrabEstimate::Ilos {
            y_int,
            kappa,
            lookahead,
        } => (Crab::Ilos { kappa, lookahead }, Some(y_int)),
    };
    let mut acc = Online2::new(first, last, present, threshold, u_d, kind);
    // A series the run does not have reads another one's samples (masked by
    // `present`): the loop has no branch per series. No series at all: no
    // sample is pushed, and every metric is undefined.
    let all = [
        s.t,
        s.s1,
        s.y1,
        s.u,
        s.psi_e,
        s.f,
        s.gamma,
        s.vt,
        s.denominator,
        estimate,
    ];
    let Some(filler) = all.into_iter().flatten().next() else {
        return acc.finish(completed);
    };
    let [t, s1, y1, u, psi_e, f, gamma, vt, denominator, estimate] =
        all.map(|x| &x.unwrap_or(filler)[..n]);
    for k in 0..n {
        acc.push(&Tick2 {
            t: t[k],
            s1: s1[k],
            y1: y1[k],
            u: u[k],
            psi_e: psi_e[k],
            f: f[k],
            gamma: gamma[k],
            vt: vt[k],
            denominator: denominator[k],
            estimate: estimate[k],
        });
    }
    acc.finish(completed)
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
