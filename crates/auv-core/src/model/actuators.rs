//! Actuator dynamics on the plant side (issue 12, item 4): a propeller with
//! first-order rpm dynamics and a rudder and stern planes with a first-order
//! lag and a rate limit, in front of a [`Remus100`]-type vehicle.
//!
//! ```text
//! a = (n, δ_r, δ_s) the actual actuator positions (rpm, rad), a_c the command
//! ā_c = clamp(a_c, ±(n_max, δ_max, δ_max))                 (deflection / rpm limit)
//! ȧ_i = clamp((ā_c,i − a_i)/T_i, −R_i, R_i)                 (lag T_i, rate limit R_i)
//! T_i = 0: no dynamics, a_i = ā_c,i held over the control period (the static actuator)
//! τ = τ_prop(n, U_r) + τ_fins(δ_r, δ_s, ν_r) of the actual positions   (remus100.rs)
//! ```
//!
//! The actuator positions are **part of the integrated state**: the plant's
//! state is `[x(12), n, δ_r, δ_s]` ([`State15`]) and one RK4 step advances
//! vehicle and actuators together, so the forces within a step follow the
//! actuator as it moves (fourth order for the smooth parts); stepping the
//! actuators separately at the control rate would hold them over the period
//! and lag the forces by O(dt). RK4's increment is a convex combination
//! (weights 1/6, 2/6, 2/6, 1/6) of four slopes each clamped to [−R, R], so
//! |a_{k+1} − a_k| ≤ R h holds in every step (to rounding): the rate limit is
//! exact. For a channel in its linear range RK4 of ȧ = (ā − a)/T gives
//! a_{k+1} − ā = P(−h/T)(a_k − ā) with P(z) = 1 + z + z²/2 + z³/6 + z⁴/24, which
//! is in (0, 1) for −2.78 < z < 0: the lag approaches its target without
//! overshoot (no deflection beyond the clamped command) as long as
//! h ≤ T ([`Actuated::check_step`]). A channel with T = 0 has ȧ = 0 and is set
//! to ā_c by [`Plant::hold`] at the start of each period: with every T = 0
//! the first twelve states are bit for bit those of the static [`Remus100`].

use super::remus100::{Actuators, Remus100};
use super::six_dof::State6;
use super::Plant;
use crate::error::{Error, RunError};
use crate::real::Real;
use nalgebra::{SVector, Vector6};

/// State of a vehicle with actuator dynamics:
/// `[x, y, z, φ, θ, ψ, u, v, w, p, q, r, n (rpm), δ_r, δ_s (rad)]`.
pub type State15<T = f64> = SVector<T, 15>;

/// First-order lags and rate limits of the propeller and the fins.
/// Every field off (0 or ∞) is the static actuator of [`Remus100`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorDynamics<T = f64> {
    /// Time constant T_n of the propeller speed, s (≥ 0; 0: none). PVS: 1 s.
    pub rpm_time_constant: T,
    /// Rate limit of the propeller speed, rpm/s (> 0, ∞: none).
    pub rpm_rate_limit: T,
    /// Time constant T_δ of the rudder and stern planes, s (≥ 0; 0: none). PVS: 0.1 s.
    pub fin_time_constant: T,
    /// Rate limit of the rudder and stern planes, rad/s (> 0, ∞: none).
    pub fin_rate_limit: T,
}

impl<T: Real> ActuatorDynamics<T> {
    /// No dynamics (the static actuator).
    pub fn off() -> Self {
        ActuatorDynamics {
            rpm_time_constant: T::zero(),
            rpm_rate_limit: T::c(f64::INFINITY),
            fin_time_constant: T::zero(),
            fin_rate_limit: T::c(f64::INFINITY),
        }
    }

    /// Validate the fields: time constants finite and ≥ 0, rate limits > 0
    /// (∞ allowed), and a rate limit only on a channel with a time constant
    /// (a rate limit alone would make ȧ = ±R a discontinuous bang-bang law;
    /// a small T is the pure rate limiter).
    pub fn new(d: ActuatorDynamics<T>) -> Result<Self, Error> {
        for (field, v) in [
            ("rpm_time_constant", d.rpm_time_constant),
            ("fin_time_constant", d.fin_time_constant),
        ] {
            let x = v.to_f64();
            if !x.is_finite() {
                return Err(Error::NotFinite { field });
            }
            if x < 0.0 {
                return Err(Error::OutOfRange {
                    field,
                    value: x,
                    allowed: "[0, inf) s (0: no lag)",
                });
            }
        }
        for (field, v, tc) in [
            ("rpm_rate_limit", d.rpm_rate_limit, d.rpm_time_constant),
            ("fin_rate_limit", d.fin_rate_limit, d.fin_time_constant),
        ] {
            let x = v.to_f64();
            if x.is_nan() || x <= 0.0 {
                return Err(Error::OutOfRange {
                    field,
                    value: x,
                    allowed: "(0, inf] (inf: no rate limit)",
                });
            }
            if x.is_finite() && tc == T::zero() {
                return Err(Error::OutOfRange {
                    field,
                    value: x,
                    allowed: "inf unless the channel's time constant is > 0 \
                              (the rate limit acts on the lag's rate; a small time constant is a pure rate limiter)",
                });
            }
        }
        Ok(d)
    }

    /// `Err` when the RK4 step `h` (= dt / substeps) exceeds a nonzero time
    /// constant (beyond it RK4 of the lag loses its monotone approach, and
    /// diverges past h = 2.78 T).
    pub fn check_step(&self, h: T) -> Result<(), Error> {
        for (field, tc) in [
            ("rpm_time_constant", self.rpm_time_constant),
            ("fin_time_constant", self.fin_time_constant),
        ] {
            if tc != T::zero() && h > tc {
                return Err(Error::OutOfRange {
                    field,
                    value: tc.to_f64(),
                    allowed: ">= the RK4 step simulation.dt/simulation.substeps (raise substeps)",
                });
            }
        }
        Ok(())
    }

    /// True when every channel is static.
    pub fn is_off(&self) -> bool {
        self.rpm_time_constant == T::zero() && self.fin_time_constant == T::zero()
    }
}

/// ȧ = clamp((target − a)/T, −R, R), 0 for T = 0.
#[inline]
fn lag<T: Real>(target: T, a: T, tc: T, rate: T) -> T {
    if tc == T::zero() {
        return T::zero();
    }
    let r = (target - a) / tc;
    if r > rate {
        rate
    } else if r < -rate {
        -rate
    } else {
        r
    }
}

/// A [`Remus100`]-type vehicle behind actuators with dynamics: the plant of
/// open-loop runs with `[actuators]`. Input: the **commanded** [`Actuators`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuated<T = f64> {
    vehicle: Remus100<T>,
    dynamics: ActuatorDynamics<T>,
}

impl<T: Real> Actuated<T> {
    /// The vehicle behind `dynamics` (validated by [`ActuatorDynamics::new`]).
    pub fn new(vehicle: Remus100<T>, dynamics: ActuatorDynamics<T>) -> Result<Self, Error> {
        Ok(Actuated {
            vehicle,
            dynamics: ActuatorDynamics::new(dynamics)?,
        })
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &Remus100<T> {
        &self.vehicle
    }

    /// The dynamics.
    pub fn dynamics(&self) -> &ActuatorDynamics<T> {
        &self.dynamics
    }

    /// [`ActuatorDynamics::check_step`].
    pub fn check_step(&self, h: T) -> Result<(), Error> {
        self.dynamics.check_step(h)
    }

    /// The actual positions held in the state `x` (indices 12, 13, 14).
    #[inline]
    pub fn positions(x: &State15<T>) -> Actuators<T> {
        Actuators {
            rpm: x[12],
            delta_r: x[13],
            delta_s: x[14],
        }
    }

    /// The initial state: the vehicle state `x` and the actuator positions
    /// `a` (clamped to the limits).
    pub fn initial(&self, x: &State6<T>, a: &Actuators<T>) -> State15<T> {
        let a = self.vehicle.applied(a);
        let mut s = State15::zeros();
        s.fixed_rows_mut::<12>(0).copy_from(x);
        s[12] = a.rpm;
        s[13] = a.delta_r;
        s[14] = a.delta_s;
        s
    }

    /// The generalized force τ of propeller and fins at the state `x`
    /// (actual positions, relative velocity in the vehicle's current).
    pub fn forces(&self, x: &State15<T>) -> Vector6<T> {
        let x12: State6<T> = x.fixed_rows::<12>(0).into_owned();
        let nu_r = self
            .vehicle
            .body()
            .relative_velocity(&x12, &self.vehicle.current);
        let a = self.vehicle.applied(&Self::positions(x));
        self.vehicle.actuator_forces(&nu_r, &a)
    }

    /// ẋ under the commanded actuators; `Err(PitchLimit)` beyond the limit.
    #[inline]
    pub fn try_derivative(
        &self,
        x: &State15<T>,
        cmd: &Actuators<T>,
    ) -> Result<State15<T>, RunError> {
        let x12: State6<T> = x.fixed_rows::<12>(0).into_owned();
        // The positions act through the same saturation as the static plant
        // (idempotent: a state within the limits is unchanged).
        let actual = self.vehicle.applied(&Self::positions(x));
        let d12 = self
            .vehicle
            .body()
            .try_derivative(&x12, &self.vehicle.current, |nu_r| {
                self.vehicle.actuator_forces(nu_r, &actual)
            })?;
        let target = self.vehicle.applied(cmd);
        let d = &self.dynamics;
        let mut out = State15::zeros();
        out.fixed_rows_mut::<12>(0).copy_from(&d12);
        out[12] = lag(target.rpm, x[12], d.rpm_time_constant, d.rpm_rate_limit);
        out[13] = lag(target.delta_r, x[13], d.fin_time_constant, d.fin_rate_limit);
        out[14] = lag(target.delta_s, x[14], d.fin_time_constant, d.fin_rate_limit);
        Ok(out)
    }
}

impl<T: Real> Plant<15, T> for Actuated<T> {
    type Input = Actuators<T>;

    /// Non-finite beyond the pitch limit.
    #[inline]
    fn derivative(&self, _t: T, x: &State15<T>, cmd: &Actuators<T>) -> State15<T> {
        self.try_derivative(x, cmd)
            .unwrap_or_else(|_| State15::from_element(T::c(f64::NAN)))
    }

    /// Channels without a time constant take the (clamped) command at once.
    #[inline]
    fn hold(&self, x: &mut State15<T>, cmd: &Actuators<T>) {
        let a = self.vehicle.applied(cmd);
        let d = &self.dynamics;
        if d.rpm_time_constant == T::zero() {
            x[12] = a.rpm;
        }
        if d.fin_time_constant == T::zero() {
            x[13] = a.delta_r;
            x[14] = a.delta_s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_field() {
        let mut d = ActuatorDynamics::<f64>::off();
        d.fin_rate_limit = 0.5;
        assert_eq!(
            ActuatorDynamics::new(d).unwrap_err().field(),
            "fin_rate_limit"
        );
        d.fin_time_constant = -1.0;
        assert_eq!(
            ActuatorDynamics::new(d).unwrap_err().field(),
            "fin_time_constant"
        );
        let mut d = ActuatorDynamics::<f64>::off();
        d.rpm_rate_limit = 0.0;
        assert_eq!(
            ActuatorDynamics::new(d).unwrap_err().field(),
            "rpm_rate_limit"
        );
        d.rpm_rate_limit = f64::INFINITY;
        d.rpm_time_constant = f64::NAN;
        assert_eq!(
            ActuatorDynamics::new(d).unwrap_err().field(),
            "rpm_time_constant"
        );
        let mut d = ActuatorDynamics::<f64>::off();
        d.fin_time_constant = 0.1;
        d.fin_rate_limit = 0.5;
        let a = Actuated::new(Remus100::mss(), d).unwrap();
        assert!(a.check_step(0.05).is_ok());
        assert_eq!(a.check_step(0.2).unwrap_err().field(), "fin_time_constant");
    }
}
