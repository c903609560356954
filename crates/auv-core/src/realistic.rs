//! Realistic conditions in the simulation loop (SPEC §13): the controller
//! sees a measurement, not the state (Gaussian noise per channel, a latency
//! of k ticks, random dropouts and scheduled outages), and the plant receives what the actuators can give
//! (magnitude and rate limits), under the fault policy of
//! [`crate::control::Supervisor`].
//!
//! ```text
//! for k = 0, 1, …, N:      t_k = k·dt
//!     y_k = sensors(t_k, x_k)                     (x_{k−L} + σ⊙n_k; none with probability p,
//!                                                  and none when t_k is in an outage window)
//!     (a state over ground in a current: controller.observe_water_velocity(ν_r(y_k)))
//!     (command_k, status_k) = supervisor.step(y_k, dt)
//!     applied_k = actuators(command_k)           (rate limit, then magnitude limit)
//!     controller.observe_applied(command_k, applied_k)   (anti-windup; ticks that ran the law)
//!     record (t_k, x_k, y_k, command_k, applied_k, status_k, diag_k)
//!     if k < N: x_{k+1} = RK4 over dt, applied_k held
//! ```
//! The random stream is xoshiro256++ seeded from one `u64` (the scenario's
//! `simulation.seed`): a run is reproducible. Per tick the sensors draw one
//! uniform for the dropout (when p > 0), then one standard normal per channel
//! (when any σ > 0, Box–Muller), whether or not the tick drops out, so the
//! noise of a tick does not depend on the dropouts before it; a scheduled
//! outage draws nothing of its own, so adding one changes no other tick's
//! measurement. Nothing
//! allocates: the latency buffer is a fixed array of [`MAX_LATENCY`] + 1
//! states.

use crate::control::{Controller, FiniteCommand, Status, Supervisor};
use crate::error::{non_negative, Error, RunError};
use crate::model::{Forces2, Plant};
use crate::sim::{Failure, Outcome, SimConfig};
use crate::Real;
use nalgebra::{ComplexField, SVector};
use rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Largest sensor latency, ticks.
pub const MAX_LATENCY: usize = 64;

/// Most scheduled outage windows of one run.
pub const MAX_OUTAGES: usize = 8;

/// What the simulated sensors do to the state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorConfig<const N: usize, T: Real = f64> {
    /// Standard deviation of the additive Gaussian noise of each state
    /// channel, in state order (SI units; ≥ 0).
    pub noise: [T; N],
    /// Latency, ticks (the measurement of tick k is the state of tick k − L;
    /// the initial state before L ticks have passed), ≤ [`MAX_LATENCY`].
    pub latency: usize,
    /// Probability that a tick has no measurement, in [0, 1].
    pub dropout: f64,
    /// Scheduled outages (s): a tick whose time t is in [start, end) of one
    /// of the first `outage_count` windows has no measurement — a
    /// deterministic loss (a DVL losing bottom lock, an acoustic link down)
    /// beside the random dropouts. Set by [`Self::with_outages`].
    pub outages: [[T; 2]; MAX_OUTAGES],
    /// How many of `outages` are in use.
    pub outage_count: usize,
}

impl<const N: usize, T: Real> SensorConfig<N, T> {
    /// Validated settings.
    pub fn new(noise: [T; N], latency: usize, dropout: f64) -> Result<Self, Error> {
        for &s in &noise {
            non_negative("noise", s)?;
        }
        if latency > MAX_LATENCY {
            return Err(Error::OutOfRange {
                field: "latency",
                value: latency as f64,
                allowed: "integer in [0, 64]",
            });
        }
        non_negative("dropout", dropout)?;
        if !(dropout <= 1.0) {
            return Err(Error::OutOfRange {
                field: "dropout",
                value: dropout,
                allowed: "[0, 1]",
            });
        }
        Ok(SensorConfig {
            noise,
            latency,
            dropout,
            outages: [[T::c(0.0); 2]; MAX_OUTAGES],
            outage_count: 0,
        })
    }

    /// These settings with the scheduled outage `windows` [start, end) (s):
    /// at most [`MAX_OUTAGES`], each with 0 ≤ start < end (start finite; end
    /// may be infinite: the measurements never come back). Windows may
    /// overlap; a tick is out when it is in any.
    pub fn with_outages(mut self, windows: &[[T; 2]]) -> Result<Self, Error> {
        if windows.len() > MAX_OUTAGES {
            return Err(Error::OutOfRange {
                field: "outages",
                value: windows.len() as f64,
                allowed: "at most 8 windows",
            });
        }
        for w in windows {
            let (start, end) = (w[0], w[1]);
            if !(start.is_finite() && start >= T::c(0.0)) {
                return Err(Error::OutOfRange {
                    field: "outages",
                    value: start.to_f64(),
                    allowed: "windows [start, end) s with 0 <= start < end",
                });
            }
            if !(end > start) {
                return Err(Error::OutOfRange {
                    field: "outages",
                    value: end.to_f64(),
                    allowed: "windows [start, end) s with 0 <= start < end",
                });
            }
        }
        self.outages = [[T::c(0.0); 2]; MAX_OUTAGES];
        self.outages[..windows.len()].copy_from_slice(windows);
        self.outage_count = windows.len();
        Ok(self)
    }

    /// Whether time `t` is in a scheduled outage.
    #[inline]
    pub fn in_outage(&self, t: T) -> bool {
        self.outages[..self.outage_count]
            .iter()
            .any(|w| t >= w[0] && t < w[1])
    }

    /// Perfect sensors: the state itself, every tick.
    pub fn ideal() -> Self {
        SensorConfig {
            noise: [T::c(0.0); N],
            latency: 0,
            dropout: 0.0,
            outages: [[T::c(0.0); 2]; MAX_OUTAGES],
            outage_count: 0,
        }
    }
}

/// The simulated sensors: configuration, random stream, latency buffer.
#[derive(Clone, Debug)]
pub struct Sensors<const N: usize, T: Real = f64> {
    cfg: SensorConfig<N, T>,
    rng: Xoshiro256PlusPlus,
    noisy: bool,
    history: [SVector<T, N>; MAX_LATENCY + 1],
    /// Index of the newest state in `history`, and how many are stored.
    head: usize,
    len: usize,
    spare: Option<f64>,
    dropouts: u64,
}

impl<const N: usize, T: Real> Sensors<N, T> {
    /// Sensors with settings `cfg` and the random stream of `seed`.
    pub fn new(cfg: SensorConfig<N, T>, seed: u64) -> Self {
        Sensors {
            noisy: cfg.noise.iter().any(|&s| s > T::c(0.0)),
            cfg,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            history: [SVector::zeros(); MAX_LATENCY + 1],
            head: 0,
            len: 0,
            spare: None,
            dropouts: 0,
        }
    }

    /// The settings.
    pub fn config(&self) -> &SensorConfig<N, T> {
        &self.cfg
    }

    /// Ticks without a measurement so far (random dropouts and scheduled outages).
    pub fn dropouts(&self) -> u64 {
        self.dropouts
    }

    /// A uniform number in [0, 1) (53 random bits).
    #[inline]
    fn uniform(&mut self) -> f64 {
        (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal number (Box–Muller: with u1 ∈ (0, 1], u2 ∈ [0, 1),
    /// ρ = √(−2 ln u1), the pair ρ cos 2πu2, ρ sin 2πu2 is independent N(0, 1);
    /// the second is kept for the next call).
    #[inline]
    fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        let rho = ComplexField::sqrt(-2.0 * ComplexField::ln(u1));
        let (s, c) = ComplexField::sin_cos(core::f64::consts::TAU * u2);
        self.spare = Some(rho * s);
        rho * c
    }

    /// The measurement of the tick at time `t` whose true state is `x`
    /// (`None`: dropped, or in a scheduled outage).
    pub fn measure(&mut self, t: T, x: &SVector<T, N>) -> Option<SVector<T, N>> {
        let cap = MAX_LATENCY + 1;
        self.head = if self.len == 0 {
            0
        } else {
            (self.head + 1) % cap
        };
        self.history[self.head] = *x;
        self.len = (self.len + 1).min(cap);
        let back = self.cfg.latency.min(self.len - 1);
        let mut y = self.history[(self.head + cap - back) % cap];
        let dropped = self.cfg.dropout > 0.0 && self.uniform() < self.cfg.dropout;
        let dropped = self.cfg.in_outage(t) | dropped;
        if self.noisy {
            for i in 0..N {
                let n = self.normal();
                y[i] += self.cfg.noise[i] * T::c(n);
            }
        }
        if dropped {
            self.dropouts += 1;
            None
        } else {
            Some(y)
        }
    }
}

/// What the actuators make of a command.
pub trait Actuators<Cmd: Copy, T: Real = f64> {
    /// The applied command for `command` over a period `dt`.
    fn apply(&mut self, command: &Cmd, dt: T) -> Cmd;
}

/// Actuators that apply every command as it is.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Ideal;

impl<Cmd: Copy, T: Real> Actuators<Cmd, T> for Ideal {
    #[inline]
    fn apply(&mut self, command: &Cmd, _dt: T) -> Cmd {
        *command
    }
}

/// 2-D actuator limits (SPEC §13): |F| ≤ F_max, |Γ| ≤ Γ_max, and optional
/// rate limits |Ḟ| ≤ F_rate_max, |Γ̇| ≤ Γ_rate_max (`inf`: none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorLimits2<T: Real = f64> {
    /// N.
    pub f_max: T,
    /// N m.
    pub gamma_max: T,
    /// N/s.
    pub f_rate_max: T,
    /// N m/s.
    pub gamma_rate_max: T,
}

impl<T: Real> ActuatorLimits2<T> {
    /// No limit on anything.
    pub fn none() -> Self {
        ActuatorLimits2 {
            f_max: T::INFINITY,
            gamma_max: T::INFINITY,
            f_rate_max: T::INFINITY,
            gamma_rate_max: T::INFINITY,
        }
    }

    /// Validated limits: each > 0 (`inf`: none).
    pub fn new(f_max: T, gamma_max: T, f_rate_max: T, gamma_rate_max: T) -> Result<Self, Error> {
        for (field, v) in [
            ("F_max", f_max),
            ("Gamma_max", gamma_max),
            ("F_rate_max", f_rate_max),
            ("Gamma_rate_max", gamma_rate_max),
        ] {
            if v.is_nan() {
                return Err(Error::NotFinite { field });
            }
            if !(v > T::c(0.0)) {
                return Err(Error::OutOfRange {
                    field,
                    value: v.to_f64(),
                    allowed: "(0, inf]",
                });
            }
        }
        Ok(ActuatorLimits2 {
            f_max,
            gamma_max,
            f_rate_max,
            gamma_rate_max,
        })
    }
}

/// The limited 2-D actuators: the limits and the last applied command (zero
/// before the first tick: the actuators start at rest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limited2<T: Real = f64> {
    limits: ActuatorLimits2<T>,
    prev: Forces2<T>,
}

impl<T: Real> Limited2<T> {
    /// Actuators at rest with `limits`.
    pub fn new(limits: ActuatorLimits2<T>) -> Self {
        Limited2 {
            limits,
            prev: Forces2::default(),
        }
    }
    /// The limits.
    pub fn limits(&self) -> &ActuatorLimits2<T> {
        &self.limits
    }
}

/// a moved towards `c` by at most `rate·dt`, then clamped to ±`max`.
#[inline]
fn limit<T: Real>(c: T, prev: T, max: T, rate: T, dt: T) -> T {
    let a = if rate.is_finite() {
        let step = rate * dt;
        prev + (c - prev).clamp(-step, step)
    } else {
        c
    };
    a.clamp(-max, max)
}

impl<T: Real> Actuators<Forces2<T>, T> for Limited2<T> {
    #[inline]
    fn apply(&mut self, command: &Forces2<T>, dt: T) -> Forces2<T> {
        let l = &self.limits;
        let a = Forces2 {
            f: limit(command.f, self.prev.f, l.f_max, l.f_rate_max, dt),
            gamma: limit(
                command.gamma,
                self.prev.gamma,
                l.gamma_max,
                l.gamma_rate_max,
                dt,
            ),
        };
        self.prev = a;
        a
    }
}

/// One recorded tick of a realistic run.
#[derive(Clone, Copy, Debug)]
pub struct RealSample<'a, const N: usize, C: Controller<N, T>, T: Real = f64> {
    /// Tick index k.
    pub k: usize,
    /// Time t_k = k·dt, s.
    pub t: T,
    /// The true state x_k (metrics are computed on it).
    pub state: &'a SVector<T, N>,
    /// What the controller saw (`None`: a dropout).
    pub measurement: Option<&'a SVector<T, N>>,
    /// The command of this tick (the law's, the held one or the safe one).
    pub command: &'a C::Command,
    /// The command the actuators applied.
    pub applied: &'a C::Command,
    /// What the supervisor did.
    pub status: Status,
    /// The diagnostics of the last tick that ran the law.
    pub diagnostics: &'a C::Diagnostics,
    /// The controller after the tick.
    pub controller: &'a C,
}

/// Run `supervisor` on `plant` from `x0` through `sensors` and `actuators`
/// (module documentation). A failure (non-finite state, an invalid `dt`, an
/// error of the law on a valid measurement) ends the run as in
/// [`crate::sim::run`].
pub fn run_realistic<T: Real, const N: usize, P, C, A, S>(
    plant: &P,
    supervisor: &mut Supervisor<C, N, T>,
    actuators: &mut A,
    sensors: &mut Sensors<N, T>,
    x0: &SVector<T, N>,
    cfg: &SimConfig<T>,
    mut sink: S,
) -> Outcome<T>
where
    P: Plant<N, T>,
    C: Controller<N, T, Command = P::Input>,
    C::Command: FiniteCommand,
    C::Diagnostics: Default,
    A: Actuators<C::Command, T>,
    S: FnMut(&RealSample<'_, N, C, T>),
{
    let mut x = *x0;
    let mut failure = None;
    let mut samples = 0;
    let mut held = P::Input::default();
    let imu = supervisor.inner().uses_rates();
    for k in 0..=cfg.steps {
        let t = T::from_count(k) * cfg.dt;
        if !x.iter().all(|v| v.is_finite()) {
            failure = Some(Failure {
                step: k,
                t,
                error: RunError::NonFiniteState,
            });
            break;
        }
        if imu {
            supervisor
                .inner_mut()
                .observe_rates(&plant.derivative(t, &x, &held));
        }
        let y = sensors.measure(t, &x);
        // A state over ground in a current (the 5-DOF plant): the DVL's
        // water-track reading goes with the measurement, formed from it
        // (its attitude and velocity, with their noise and latency) and the
        // current at t_k.
        if let Some(nu_r) = y.as_ref().and_then(|y| plant.water_velocity(t, y)) {
            supervisor.inner_mut().observe_water_velocity(&nu_r);
        }
        let tick = match supervisor.step(y.as_ref(), cfg.dt) {
            Ok(tick) => tick,
            Err(error) => {
                failure = Some(Failure { step: k, t, error });
                break;
            }
        };
        let applied = actuators.apply(&tick.command, cfg.dt);
        if matches!(tick.status, Status::Ok | Status::Recovered) {
            supervisor.observe_applied(&tick.command, &applied);
        }
        sink(&RealSample {
            k,
            t,
            state: &x,
            measurement: y.as_ref(),
            command: &tick.command,
            applied: &applied,
            status: tick.status,
            diagnostics: &tick.diagnostics,
            controller: supervisor.inner(),
        });
        samples += 1;
        if k < cfg.steps {
            x = plant.step(t, &x, &applied, cfg.dt, cfg.substeps);
            held = applied;
        }
    }
    Outcome { samples, failure }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_has_the_configured_moments_and_is_reproducible() {
        let cfg = SensorConfig::new([0.5, 2.0], 0, 0.0).unwrap();
        let mut a = Sensors::new(cfg, 7);
        let mut b = Sensors::new(cfg, 7);
        let mut c = Sensors::new(cfg, 8);
        let x = SVector::<f64, 2>::new(1.0, -3.0);
        let n = 40_000;
        let (mut m, mut m2) = ([0.0; 2], [0.0; 2]);
        let mut differs = false;
        for _ in 0..n {
            let ya = a.measure(0.0, &x).unwrap();
            assert_eq!(Some(ya), b.measure(0.0, &x));
            differs |= Some(ya) != c.measure(0.0, &x);
            for i in 0..2 {
                let e = ya[i] - x[i];
                m[i] += e / n as f64;
                m2[i] += e * e / n as f64;
            }
        }
        assert!(differs, "another seed gives another stream");
        for (i, s) in [0.5, 2.0].iter().enumerate() {
            // Standard error of the mean σ/√n, of the variance σ²√(2/n).
            assert!(m[i].abs() < 4.0 * s / (n as f64).sqrt(), "{m:?}");
            let var = m2[i] - m[i] * m[i];
            assert!(
                (var - s * s).abs() < 4.0 * s * s * (2.0 / n as f64).sqrt(),
                "{var}"
            );
        }
    }

    #[test]
    fn latency_delays_by_whole_ticks_and_dropouts_have_their_rate() {
        let mut s = Sensors::new(SensorConfig::<1>::new([0.0], 3, 0.0).unwrap(), 0);
        let out: [f64; 6] =
            core::array::from_fn(|k| s.measure(0.0, &SVector::from([k as f64])).unwrap()[0]);
        assert_eq!(out, [0.0, 0.0, 0.0, 0.0, 1.0, 2.0]);
        let mut s = Sensors::new(SensorConfig::<1>::new([0.0], 0, 0.1).unwrap(), 3);
        let n = 20_000;
        let dropped = (0..n)
            .filter(|_| s.measure(0.0, &SVector::from([0.0])).is_none())
            .count();
        assert_eq!(dropped as u64, s.dropouts());
        let p = dropped as f64 / n as f64;
        assert!(
            (p - 0.1).abs() < 4.0 * (0.1f64 * 0.9 / n as f64).sqrt(),
            "{p}"
        );
        assert_eq!(
            SensorConfig::<1>::new([0.0], 65, 0.0).unwrap_err().field(),
            "latency"
        );
        assert_eq!(
            SensorConfig::<1>::new([-1.0], 0, 0.0).unwrap_err().field(),
            "noise"
        );
        assert_eq!(
            SensorConfig::<1>::new([0.0], 0, 1.5).unwrap_err().field(),
            "dropout"
        );
    }

    /// A scheduled outage drops exactly the ticks with t in [start, end) of
    /// its windows and draws nothing of its own: with noise and random
    /// dropouts, every other tick's measurement is the one without outages.
    #[test]
    fn outages_drop_their_windows_and_leave_the_stream_alone() {
        let base = SensorConfig::<2>::new([0.3, 0.1], 1, 0.2).unwrap();
        let windows = [[0.5, 0.8], [2.0, 2.05], [0.7, 1.0]];
        let cfg = base.with_outages(&windows).unwrap();
        let (mut plain, mut out) = (Sensors::new(base, 11), Sensors::new(cfg, 11));
        let dt = 0.05;
        let mut scheduled = 0u64;
        for k in 0..100 {
            let t = k as f64 * dt;
            let x = SVector::<f64, 2>::new(t, -t);
            let (a, b) = (plain.measure(t, &x), out.measure(t, &x));
            let inside = windows.iter().any(|w| t >= w[0] && t < w[1]);
            assert_eq!(cfg.in_outage(t), inside, "t = {t}");
            if inside {
                assert_eq!(b, None, "t = {t}");
                scheduled += u64::from(a.is_some());
            } else {
                assert_eq!(a, b, "t = {t}");
            }
        }
        // [0.5, 1.0) at 0.05 s: ticks 10..=19; [2.0, 2.05): tick 40.
        assert_eq!(
            (0..100).filter(|k| cfg.in_outage(*k as f64 * dt)).count(),
            11
        );
        assert_eq!(out.dropouts(), plain.dropouts() + scheduled);
        // Windows: 0 <= start < end (end may be infinite), at most MAX_OUTAGES.
        let never = base.with_outages(&[[3.0, f64::INFINITY]]).unwrap();
        assert!(never.in_outage(1e9) && !never.in_outage(2.999));
        for bad in [
            [-1.0, 2.0],
            [2.0, 2.0],
            [f64::NAN, 1.0],
            [0.0, f64::NAN],
            [f64::INFINITY, f64::INFINITY],
        ] {
            assert_eq!(
                base.with_outages(&[bad]).unwrap_err().field(),
                "outages",
                "{bad:?}"
            );
        }
        let many = [[0.0, 1.0]; MAX_OUTAGES + 1];
        assert_eq!(base.with_outages(&many).unwrap_err().field(), "outages");
        assert_eq!(
            base.with_outages(&many[..MAX_OUTAGES])
                .unwrap()
                .outage_count,
            MAX_OUTAGES
        );
    }

    #[test]
    fn limits_clamp_magnitude_and_rate() {
        let lim = ActuatorLimits2::new(100.0, 10.0, 1000.0, f64::INFINITY).unwrap();
        let mut a = Limited2::new(lim);
        let c = Forces2 {
            f: 500.0,
            gamma: -50.0,
        };
        // Rate 1000 N/s over 0.01 s: 10 N per tick from rest; Γ clamped at once.
        let first = a.apply(&c, 0.01);
        assert_eq!(
            first,
            Forces2 {
                f: 10.0,
                gamma: -10.0
            }
        );
        let mut last = first;
        for _ in 0..20 {
            last = a.apply(&c, 0.01);
        }
        assert_eq!(last.f, 100.0);
        let inside = Forces2 {
            f: 95.0,
            gamma: 3.0,
        };
        assert_eq!(a.apply(&inside, 0.01), inside);
        assert_eq!(
            ActuatorLimits2::new(0.0, 1.0, 1.0, 1.0)
                .unwrap_err()
                .field(),
            "F_max"
        );
        assert_eq!(
            ActuatorLimits2::new(1.0, f64::NAN, 1.0, 1.0)
                .unwrap_err()
                .field(),
            "Gamma_max"
        );
    }
}
