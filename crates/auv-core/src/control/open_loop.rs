//! Open-loop actuator commands for identification and manoeuvring tests
//! (turning circles, speed trials, zig-zags): the command at tick k is a
//! fixed schedule evaluated at t_k = k·dt, whatever the measurement.
//!
//! ```text
//! constant:     (n, δ_r, δ_s)(t) = (n₀, δ_r0, δ_s0)
//! time series:  linear interpolation between samples (t_i, n_i, δ_r,i, δ_s,i),
//!               the first/last sample held before/after the range
//! ```
//!
//! The plant saturates the commands (rpm and deflection limits); the
//! controller passes them on as given.

use super::Controller;
use crate::error::{Error, RunError};
use crate::model::remus100::Actuators;
use nalgebra::SVector;

#[cfg(feature = "alloc")]
use alloc::vec::Vec;

/// The command schedule of an [`OpenLoop`] controller.
#[derive(Clone, Debug, PartialEq)]
pub enum Schedule {
    /// The same command at every tick.
    Constant(Actuators<f64>),
    /// Samples `(t, [rpm, δ_r, δ_s])`, interpolated linearly (feature `alloc`).
    #[cfg(feature = "alloc")]
    Series { t: Vec<f64>, values: Vec<[f64; 3]> },
}

impl Schedule {
    /// A constant command (rpm, rad, rad; finite).
    pub fn constant(cmd: Actuators<f64>) -> Result<Self, Error> {
        for (f, v) in [
            ("controller.rpm", cmd.rpm),
            ("controller.delta_r", cmd.delta_r),
            ("controller.delta_s", cmd.delta_s),
        ] {
            crate::error::finite(f, v)?;
        }
        Ok(Schedule::Constant(cmd))
    }

    /// A time series: times `t` (s; finite, strictly increasing, at least
    /// one) and one `[rpm, δ_r, δ_s]` per time (finite).
    #[cfg(feature = "alloc")]
    pub fn series(t: &[f64], values: &[[f64; 3]]) -> Result<Self, Error> {
        if t.is_empty() {
            return Err(Error::BadLength {
                field: "controller.t",
                len: 0,
                allowed: "at least 1 sample",
            });
        }
        if values.len() != t.len() {
            return Err(Error::BadLength {
                field: "controller.values",
                len: values.len(),
                allowed: "one [rpm, delta_r, delta_s] per sample time",
            });
        }
        for &ti in t {
            crate::error::finite("controller.t", ti)?;
        }
        for w in t.windows(2) {
            if !(w[1] > w[0]) {
                return Err(Error::OutOfRange {
                    field: "controller.t",
                    value: w[1],
                    allowed: "strictly increasing sample times",
                });
            }
        }
        for &v in values.iter().flatten() {
            crate::error::finite("controller.values", v)?;
        }
        Ok(Schedule::Series {
            t: t.to_vec(),
            values: values.to_vec(),
        })
    }

    /// The command at time `t` (a NaN `t` gives the first sample).
    #[inline]
    pub fn eval(&self, t: f64) -> Actuators<f64> {
        #[cfg(not(feature = "alloc"))]
        let _ = t;
        match self {
            Schedule::Constant(c) => *c,
            #[cfg(feature = "alloc")]
            Schedule::Series { t: ts, values } => {
                let n = ts.len();
                let v = if !(t > ts[0]) {
                    values[0]
                } else if t >= ts[n - 1] {
                    values[n - 1]
                } else {
                    let i = ts.partition_point(|&ti| ti <= t) - 1;
                    let s = (t - ts[i]) / (ts[i + 1] - ts[i]);
                    let (a, b) = (&values[i], &values[i + 1]);
                    core::array::from_fn(|k| a[k] + s * (b[k] - a[k]))
                };
                Actuators {
                    rpm: v[0],
                    delta_r: v[1],
                    delta_s: v[2],
                }
            }
        }
    }
}

/// What an open-loop tick reports: its time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OpenLoopDiagnostics {
    /// t_k = k·dt, s.
    pub t: f64,
}

/// Replays a [`Schedule`] on a 6-DOF plant with actuators.
#[derive(Clone, Debug, PartialEq)]
pub struct OpenLoop {
    schedule: Schedule,
    tick: u64,
}

impl OpenLoop {
    /// The controller at t = 0.
    pub fn new(schedule: Schedule) -> Self {
        OpenLoop { schedule, tick: 0 }
    }

    /// The schedule.
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// Back to t = 0 (the same as [`Controller::reset`], for any state size).
    pub fn reset(&mut self) {
        self.tick = 0;
    }
}

/// Any plant state (the 12 of [`crate::model::Remus100`], the 15 of
/// [`crate::model::Actuated`]): the command depends on time only.
impl<const N: usize> Controller<N> for OpenLoop {
    type Command = Actuators<f64>;
    type Diagnostics = OpenLoopDiagnostics;

    fn step(
        &mut self,
        x: &SVector<f64, N>,
        dt: f64,
    ) -> Result<(Actuators<f64>, OpenLoopDiagnostics), RunError> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(RunError::InvalidTimeStep { dt });
        }
        if !x.iter().all(|v| v.is_finite()) {
            return Err(RunError::NonFiniteState);
        }
        let t = self.tick as f64 * dt;
        self.tick += 1;
        Ok((self.schedule.eval(t), OpenLoopDiagnostics { t }))
    }

    fn reset(&mut self) {
        OpenLoop::reset(self);
    }
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::*;

    #[test]
    fn series_interpolates_and_holds() {
        let s = Schedule::series(&[0.0, 10.0], &[[0.0, 0.0, 0.0], [1000.0, 0.2, -0.1]]).unwrap();
        let mut c = OpenLoop::new(s);
        let x = SVector::<f64, 12>::zeros();
        let mut last = Actuators::default();
        for _ in 0..=3000 {
            last = c.step(&x, 0.005).unwrap().0;
        }
        assert_eq!(last.rpm, 1000.0);
        c.reset();
        for _ in 0..1000 {
            c.step(&x, 0.0025).unwrap();
        }
        let (mid, d) = c.step(&x, 0.0025).unwrap();
        assert_eq!(d.t, 2.5);
        assert!((mid.rpm - 250.0).abs() < 1e-9 && (mid.delta_s + 0.025).abs() < 1e-12);
        assert_eq!(
            Schedule::series(&[0.0, 0.0], &[[0.0; 3]; 2])
                .unwrap_err()
                .field(),
            "controller.t"
        );
        assert_eq!(
            Schedule::series(&[0.0], &[]).unwrap_err().field(),
            "controller.values"
        );
        assert!(c.step(&x, 0.0).is_err());
    }
}
