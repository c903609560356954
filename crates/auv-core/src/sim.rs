//! The fixed-rate simulation loop: measure → control → hold → integrate.
//!
//! ```text
//! for k = 0, 1, …, N:      t_k = k·dt
//!     (IMU: controller.observe_rates(ẋ_k); a state over ground in a current:
//!      controller.observe_water_velocity(ν_r,k), Plant::water_velocity)
//!     (command_k, diag_k) = controller.step(x_k, dt)      (advances μ and estimates)
//!     record (t_k, x_k, command_k, diag_k)
//!     if k < N: x_{k+1} = RK4 over dt in `substeps` steps, command_k held
//! ```
//! Nothing allocates: every sample goes to the caller's `sink`. A failing
//! tick (non-finite state, v_t → 0, vanishing denominator, …) ends the run;
//! the samples recorded before it stand, and [`Outcome::failure`] says when
//! and why.

use crate::control::Controller;
use crate::error::{positive, Error, RunError};
use crate::model::Plant;
use crate::Real;
use nalgebra::SVector;

/// Fixed-rate run settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig<T: Real = f64> {
    /// Control period dt, s.
    pub dt: T,
    /// Number of control periods N (N + 1 samples are recorded).
    pub steps: usize,
    /// RK4 sub-steps per control period (≥ 1).
    pub substeps: u32,
}

impl<T: Real> SimConfig<T> {
    /// `dt` > 0 s, `duration` ≥ dt s (rounded to a whole number of periods),
    /// `substeps` ≥ 1.
    pub fn new(dt: T, duration: T, substeps: u32) -> Result<Self, Error> {
        positive("dt", dt)?;
        positive("duration", duration)?;
        if duration < dt {
            return Err(Error::OutOfRange {
                field: "duration",
                value: duration.to_f64(),
                allowed: "[dt, inf)",
            });
        }
        if substeps == 0 {
            return Err(Error::OutOfRange {
                field: "substeps",
                value: (T::c(0.0)).to_f64(),
                allowed: "integer >= 1",
            });
        }
        let steps = duration / dt;
        if steps > T::c(1e9) {
            return Err(Error::OutOfRange {
                field: "duration",
                value: duration.to_f64(),
                allowed: "at most 1e9 control periods",
            });
        }
        // Round to the nearest whole number of periods (duration/dt = 9999.9999… → 10000).
        let steps = (steps + T::c(0.5)).to_f64() as usize;
        Ok(SimConfig {
            dt,
            steps,
            substeps,
        })
    }

    /// Number of samples a complete run records (N + 1).
    pub fn samples(&self) -> usize {
        self.steps + 1
    }
}

/// One recorded tick.
#[derive(Clone, Copy, Debug)]
pub struct Sample<'a, const N: usize, C: Controller<N, T>, T: Real = f64> {
    /// Tick index k.
    pub k: usize,
    /// Time t_k = k·dt, s.
    pub t: T,
    /// The measured state x_k.
    pub state: &'a SVector<T, N>,
    /// The command computed at x_k (held over the next period).
    pub command: &'a C::Command,
    /// The controller's diagnostics of this tick.
    pub diagnostics: &'a C::Diagnostics,
    /// The controller after the tick (for adaptive estimates and the like).
    pub controller: &'a C,
}

/// Where and why a run stopped early.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Failure<T: Real = f64> {
    /// Tick index at which the failure was detected.
    pub step: usize,
    /// Its time, s.
    pub t: T,
    /// The cause.
    pub error: RunError,
}

/// The end of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome<T: Real = f64> {
    /// Samples recorded (N + 1 for a complete run).
    pub samples: usize,
    /// `None` for a complete run.
    pub failure: Option<Failure<T>>,
}

/// Run `controller` on `plant` from `x0` (the controller's own initial state,
/// such as μ0, is whatever it holds). Each tick is passed to `sink`.
pub fn run<T: Real, const N: usize, P, C, S>(
    plant: &P,
    controller: &mut C,
    x0: &SVector<T, N>,
    cfg: &SimConfig<T>,
    mut sink: S,
) -> Outcome<T>
where
    P: Plant<N, T>,
    C: Controller<N, T, Command = P::Input>,
    S: FnMut(&Sample<'_, N, C, T>),
{
    let mut x = *x0;
    let mut failure = None;
    let mut samples = 0;
    // The input held before the first tick (for an IMU reading at t = 0): none.
    let mut held = P::Input::default();
    let imu = controller.uses_rates();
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
            controller.observe_rates(&plant.derivative(t, &x, &held));
        }
        // A state over ground in a current: the water-relative velocity beside it.
        if let Some(nu_r) = plant.water_velocity(t, &x) {
            controller.observe_water_velocity(&nu_r);
        }
        let (command, diagnostics) = match controller.step(&x, cfg.dt) {
            Ok(out) => out,
            Err(error) => {
                failure = Some(Failure { step: k, t, error });
                break;
            }
        };
        sink(&Sample {
            k,
            t,
            state: &x,
            command: &command,
            diagnostics: &diagnostics,
            controller,
        });
        samples += 1;
        if k < cfg.steps {
            x = plant.step(t, &x, &command, cfg.dt, cfg.substeps);
            held = command;
        }
    }
    Outcome { samples, failure }
}
