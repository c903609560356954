//! Control allocation of a single-screw vehicle with a rudder and stern
//! planes (the REMUS 100, [`Remus100`]), and the depth/pitch autopilot on the
//! stern planes that holds a constant depth while a 2-D controller steers.
//!
//! # Allocation (F, Γ) → (n, δ_r)
//!
//! The 2-D controllers command a surge force F and a yaw moment Γ (SPEC §1).
//! At the measured water-relative velocity ν_r, with the actuator models of
//! [`Remus100`] (`model::remus100`):
//!
//! ```text
//! rudder:     N = x_r Y = −x_r q_r δ_r,  q_r = ½ρ (u_r² + v_r²) A_r CL_δr
//!             ⇒ δ_r = −Γ / (x_r q_r),  clamped to ±δ_max
//! fin drag:   X_fin = −q_r δ_r² − q_s δ_s²   (δ_s from the depth autopilot)
//! propeller:  (1 − t) X_p(n, V_a) = F − X_fin,  V_a = (1 − w) U_r
//!             n > 0:  X_p = a n² + b n,  a = ρ D⁴ K_T0,  b = ρ D⁴ (K_Tmax − K_T0)/J_max · V_a/D (≤ 0)
//!             n ≤ 0:  X_p = −a n²
//!             ⇒ n = (−b + √(b² + 4 a X_p)) / (2a)  for X_p ≥ X_min = −b²/(4a) (the forward branch, monotone)
//!               n = −√(−X_p / a)                   below (reverse thrust; a jump in n at X_min)
//!             rpm = 60 n, clamped to ±rpm_max
//! ```
//!
//! # Allocation (τ_u, τ_q, τ_r) → (n, δ_s, δ_r) (the 5-DOF laws)
//!
//! The 3-D controllers (SPEC §9–§12) command the surge force τ_u and the
//! pitch and yaw moments τ_q, τ_r of the Do & Pan form (SPEC §7). The same
//! actuator model, each moment from its own fin:
//!
//! ```text
//! stern planes: M = −x_s Z_s = x_s q_s δ_s,  q_s = ½ρ (u_r² + w_r²) A_s CL_δs
//!               ⇒ δ_s = τ_q / (x_s q_s),  clamped to ±δ_max   (x_s < 0: δ_s > 0 pitches nose down)
//! rudder:       N = −x_r q_r δ_r            ⇒ δ_r = τ_r / (−x_r q_r), clamped
//! propeller:    (1 − t) X_p(n, V_a) = τ_u − X_fin(δ_r, δ_s)   (as above)
//! ```
//!
//! [`Allocation::allocate3`]; the achieved (τ_u, τ_q, τ_r) are the rows
//! (X, M, N) of the forward model at the clamped commands. The fins' side
//! forces (Y_r = −q_r δ_r, Z_s = −q_s δ_s) and the propeller's roll torque
//! are not demanded by the 5-DOF laws; they act on the plant as they
//! physically do ([`Allocated3::tau`]). [`Allocation::limits3`]: the (τ_u,
//! τ_q, τ_r) the actuators can give at a speed, the limits of the design
//! model.
//!
//! The rudder is allocated first because its drag loads the propeller. Each
//! actuator reports whether it saturated ([`Saturation`]), and
//! [`Allocated::achieved`] is the (F, Γ) the clamped actuators give (the
//! forward model; equal to the demand when nothing saturates, a test). With
//! no flow over the rudder (q_r = 0) δ_r = 0 and the rudder reports
//! saturation for any Γ ≠ 0.
//!
//! # Depth/pitch autopilot (stern planes)
//!
//! A cascade, as MSS's REMUS 100 examples (SIMremus100: depth → pitch
//! reference → δ_s), with the integral in the outer loop:
//!
//! ```text
//! e_z = z − z_d  (NED: z down)
//! θ_d = clamp(k_z e_z + k_zi ∫e_z, ±θ_max)           (too shallow ⇒ θ_d < 0: nose down)
//! δ_s = k_θ (θ − θ_d) + k_q q                        (δ_s > 0 pitches the nose down)
//! ```
//!
//! the integral frozen while θ_d is clamped and e_z would drive it further
//! (anti-windup). Why these gains ([`DepthGains::REMUS100`]): the pitch row
//! linearised at U₀ = 1.5 m/s, M₅₅ q̇ = −D₅₅ q − W z_G θ − 3.857 U₀² δ_s
//! (PARAMETERS.md), closed by the inner PD, has
//! M₅₅ θ̈ + (D₅₅ + 8.68 k_q) θ̇ + (W z_G + 8.68 k_θ) θ = …; k_θ = 1.3,
//! k_q = 1.4 place both poles near 1.5 rad/s (ω² = (6.27 + 11.3)/7.83,
//! 2ζω = (11.2 + 12.2)/7.83: ζ ≈ 1). The outer loop ż ≈ −U θ_d has the time
//! constant 1/(U₀ k_z) = 6.7 s with k_z = 0.1 rad/m, well below the inner
//! loop's bandwidth; k_zi = 0.005 rad/(m s) removes the steady offset the
//! turns' heave forces (hull lift, cross-flow) leave; θ_max = 0.3 rad.

use crate::error::{finite, non_negative, Error};
use crate::model::remus100::{Actuators, Remus100};
use crate::model::{Forces2, Forces3};
use crate::Real;
use nalgebra::Vector6;

/// Which actuators the allocation clamped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Saturation {
    /// The propeller hit ±rpm_max (or cannot produce thrust: K_T0 = 0).
    pub rpm: bool,
    /// The rudder hit ±δ_max (or has no flow while Γ ≠ 0).
    pub delta_r: bool,
    /// The stern planes hit ±δ_max.
    pub delta_s: bool,
}

/// The result of one allocation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Allocated<T: Real = f64> {
    /// The actuator commands (within their limits).
    pub actuators: Actuators<T>,
    /// Which of them were clamped.
    pub saturated: Saturation,
    /// The (F, Γ) the commands give at ν_r (the forward actuator model).
    pub achieved: Forces2<T>,
}

/// The result of one 3-D allocation ([`Allocation::allocate3`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Allocated3<T: Real = f64> {
    /// The actuator commands (within their limits).
    pub actuators: Actuators<T>,
    /// Which of them were clamped.
    pub saturated: Saturation,
    /// The (τ_u, τ_q, τ_r) the commands give at ν_r (rows X, M, N of the
    /// forward actuator model).
    pub achieved: Forces3<T>,
    /// The whole generalized force of the commands at ν_r (X, Y, Z, K, M, N):
    /// with the side forces and the roll torque the 5-DOF laws do not demand.
    pub tau: Vector6<T>,
}

/// (F, Γ) → (rpm, δ_r) for a [`Remus100`]-type vehicle (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allocation<T: Real = f64> {
    vehicle: Remus100<T>,
}

fn clamp<T: Real>(x: T, m: T) -> (T, bool) {
    if x > m {
        (m, true)
    } else if x < -m {
        (-m, true)
    } else {
        (x, false)
    }
}

impl<T: Real> Allocation<T> {
    /// The allocation of `vehicle`'s propeller and fins.
    pub fn new(vehicle: Remus100<T>) -> Self {
        Allocation { vehicle }
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &Remus100<T> {
        &self.vehicle
    }

    /// Propeller speed n (rev/s) giving the open-water thrust `xp` at the
    /// advance speed `va`; `None` when the propeller has no thrust (K_T0 = 0).
    #[inline]
    pub fn propeller_speed(&self, xp: T, va: T) -> Option<T> {
        let pr = self.vehicle.propeller();
        let rho = self.vehicle.body().params().rho;
        let d = pr.diameter;
        let d4 = d * d * d * d;
        let a = rho * d4 * pr.kt0;
        if !(a > T::zero()) {
            return None;
        }
        let b = rho * d4 * (pr.kt_max - pr.kt0) / pr.j_max * va / d;
        let b = if b < T::zero() { b } else { T::zero() };
        let x_min = -b * b / (T::c(4.0) * a);
        if xp >= x_min {
            let disc = b * b + T::c(4.0) * a * xp;
            let disc = if disc > T::zero() { disc } else { T::zero() };
            Some((-b + disc.sqrt()) / (T::c(2.0) * a))
        } else {
            Some(-(-xp / a).sqrt())
        }
    }

    /// The fins' dynamic-pressure gains (q_r, q_s) at ν_r (module docs).
    #[inline]
    fn fin_pressures(&self, nu_r: &Vector6<T>) -> (T, T) {
        let fins = self.vehicle.fins();
        let rho = self.vehicle.body().params().rho;
        let (u, vv, w) = (nu_r[0], nu_r[1], nu_r[2]);
        let half = T::c(0.5) * rho;
        let qr = half * (u * u + vv * vv) * fins.rudder_area * fins.rudder_cl;
        let qs = half * (u * u + w * w) * fins.stern_area * fins.stern_cl;
        (qr, qs)
    }

    /// The fin angle giving `moment` with the moment per radian `gain`,
    /// clamped; no flow (gain 0): 0, saturated unless the moment is 0.
    #[inline]
    fn fin_angle(&self, moment: T, gain: T) -> (T, bool) {
        if gain != T::zero() {
            clamp(moment / gain, self.vehicle.fins().delta_max)
        } else {
            (T::zero(), moment != T::zero())
        }
    }

    /// The rpm giving the surge force `f` with the fins' drag `x_fin`
    /// (clamped), and whether it saturated.
    #[inline]
    fn rpm_for(&self, nu_r: &Vector6<T>, f: T, x_fin: T) -> (T, bool) {
        let pr = self.vehicle.propeller();
        let (u, vv, w) = (nu_r[0], nu_r[1], nu_r[2]);
        let xp = (f - x_fin) / (T::one() - pr.thrust_deduction);
        let speed = (u * u + vv * vv + w * w).sqrt();
        let va = pr.advance_factor * speed;
        match self.propeller_speed(xp, va) {
            Some(n) => clamp(T::c(60.0) * n, pr.rpm_max),
            None => (T::zero(), f != x_fin),
        }
    }

    /// Allocate the demand (F, Γ) at the water-relative velocity `nu_r`, with
    /// the stern-plane command `delta_s` (clamped, its drag included).
    #[inline]
    pub fn allocate(&self, nu_r: &Vector6<T>, demand: &Forces2<T>, delta_s: T) -> Allocated<T> {
        let v = &self.vehicle;
        let fins = v.fins();
        let (qr, qs) = self.fin_pressures(nu_r);
        let mut sat = Saturation::default();
        // Rudder: N = −x_r q_r δ_r.
        let (delta_r, s) = self.fin_angle(demand.gamma, -fins.rudder_x * qr);
        sat.delta_r = s;
        let (delta_s, s) = clamp(delta_s, fins.delta_max);
        sat.delta_s = s;
        // Propeller: (1 − t) X_p = F − X_fin.
        let x_fin = -qr * delta_r * delta_r - qs * delta_s * delta_s;
        let (rpm, s) = self.rpm_for(nu_r, demand.f, x_fin);
        sat.rpm = s;
        let actuators = Actuators {
            rpm,
            delta_r,
            delta_s,
        };
        let tau = v.actuator_forces(nu_r, &actuators);
        Allocated {
            actuators,
            saturated: sat,
            achieved: Forces2 {
                f: tau[0],
                gamma: tau[5],
            },
        }
    }

    /// Allocate the 5-DOF demand (τ_u, τ_q, τ_r) at the water-relative
    /// velocity `nu_r` (module docs): δ_s from the pitch moment, δ_r from the
    /// yaw moment, then the rpm with both fins' drag.
    #[inline]
    pub fn allocate3(&self, nu_r: &Vector6<T>, demand: &Forces3<T>) -> Allocated3<T> {
        let v = &self.vehicle;
        let fins = v.fins();
        let (qr, qs) = self.fin_pressures(nu_r);
        // Stern planes: M = x_s q_s δ_s; rudder: N = −x_r q_r δ_r.
        let (delta_s, sat_s) = self.fin_angle(demand.tau_q, fins.stern_x * qs);
        let (delta_r, sat_r) = self.fin_angle(demand.tau_r, -fins.rudder_x * qr);
        let x_fin = -qr * delta_r * delta_r - qs * delta_s * delta_s;
        let (rpm, sat_n) = self.rpm_for(nu_r, demand.tau_u, x_fin);
        let actuators = Actuators {
            rpm,
            delta_r,
            delta_s,
        };
        let tau = v.actuator_forces(nu_r, &actuators);
        Allocated3 {
            actuators,
            saturated: Saturation {
                rpm: sat_n,
                delta_r: sat_r,
                delta_s: sat_s,
            },
            achieved: Forces3 {
                tau_u: tau[0],
                tau_q: tau[4],
                tau_r: tau[5],
            },
            tau,
        }
    }

    /// The largest (τ_u, τ_q, τ_r) the actuators give in straight flight at
    /// the surge speed `u0` through the water: τ_u at rpm_max with the fins
    /// level, |τ_q| and |τ_r| at full deflection (the forward model). The
    /// limits of the design model of a 3-D controller on this vehicle.
    pub fn limits3(&self, u0: T) -> [T; 3] {
        let v = &self.vehicle;
        let z = T::zero();
        let nu = Vector6::new(u0, z, z, z, z, z);
        let full_thrust = Actuators {
            rpm: v.propeller().rpm_max,
            delta_r: z,
            delta_s: z,
        };
        let dm = v.fins().delta_max;
        let full_fins = Actuators {
            rpm: z,
            delta_r: dm,
            delta_s: dm,
        };
        let thrust = v.actuator_forces(&nu, &full_thrust);
        let fins = v.actuator_forces(&nu, &full_fins);
        [thrust[0], fins[4].abs(), fins[5].abs()]
    }
}

/// Gains of the [`DepthAutopilot`] (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthGains<T: Real = f64> {
    /// Depth-error gain k_z, rad/m (≥ 0).
    pub k_z: T,
    /// Depth integral gain k_zi, rad/(m s) (≥ 0).
    pub k_zi: T,
    /// Pitch-reference limit θ_max, rad, in (0, π/2).
    pub theta_max: T,
    /// Pitch-error gain k_θ (≥ 0).
    pub k_theta: T,
    /// Pitch-rate gain k_q, s (≥ 0).
    pub k_q: T,
}

impl DepthGains<f64> {
    /// The REMUS 100 gains (module docs: poles of the pitch loop near
    /// 1.5 rad/s at 1.5 m/s, depth time constant 6.7 s).
    pub const REMUS100: DepthGains<f64> = DepthGains {
        k_z: 0.1,
        k_zi: 0.005,
        theta_max: 0.3,
        k_theta: 1.3,
        k_q: 1.4,
    };
}

/// The depth/pitch autopilot on the stern planes (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthAutopilot<T: Real = f64> {
    gains: DepthGains<T>,
    /// Commanded depth z_d, m (NED, down positive).
    pub z_d: T,
    integral: T,
}

impl<T: Real> DepthAutopilot<T> {
    /// Validate the gains (`k_*` ≥ 0, θ_max in (0, π/2), z_d finite).
    pub fn new(gains: DepthGains<T>, z_d: T) -> Result<Self, Error> {
        non_negative("k_z", gains.k_z)?;
        non_negative("k_zi", gains.k_zi)?;
        non_negative("k_theta", gains.k_theta)?;
        non_negative("k_q", gains.k_q)?;
        finite("theta_max", gains.theta_max)?;
        let tm = gains.theta_max.to_f64();
        if !(tm > 0.0 && tm < core::f64::consts::FRAC_PI_2) {
            return Err(Error::OutOfRange {
                field: "theta_max",
                value: tm,
                allowed: "(0, pi/2)",
            });
        }
        finite("z_d", z_d)?;
        Ok(DepthAutopilot {
            gains,
            z_d,
            integral: T::zero(),
        })
    }

    /// The gains.
    pub fn gains(&self) -> &DepthGains<T> {
        &self.gains
    }

    /// ∫(z − z_d) dt so far.
    pub fn integral(&self) -> T {
        self.integral
    }

    /// Restore the initial state (integral 0).
    pub fn reset(&mut self) {
        self.integral = T::zero();
    }

    /// One tick from the measured depth `z`, pitch `theta` and pitch rate `q`:
    /// the stern-plane command δ_s (rad; the plant clamps it) and θ_d.
    #[inline]
    pub fn step(&mut self, z: T, theta: T, q: T, dt: T) -> (T, T) {
        let g = &self.gains;
        let e = z - self.z_d;
        let raw = g.k_z * e + g.k_zi * self.integral;
        let (theta_d, clamped) = clamp(raw, g.theta_max);
        // Anti-windup: integrate unless clamped and the error pushes further.
        if !(clamped && raw * e > T::zero()) {
            self.integral += e * dt;
        }
        (g.k_theta * (theta - theta_d) + g.k_q * q, theta_d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nu(u: f64, v: f64) -> Vector6<f64> {
        Vector6::new(u, v, 0.0, 0.0, 0.0, 0.0)
    }

    /// Unsaturated demands are met exactly by the forward actuator model;
    /// a sign error in either inversion fails this.
    #[test]
    fn allocation_round_trips() {
        let a = Allocation::new(Remus100::<f64>::mss());
        for (u, v, f, g, ds) in [
            (1.5, 0.1, 10.0, 1.0, 0.05),
            (1.5, -0.1, 2.0, -1.5, -0.1),
            (2.0, 0.0, 25.0, 0.0, 0.0),
            (1.0, 0.05, -0.5, 0.8, 0.0),
            (1.2, 0.0, -4.0, 0.0, 0.0),
        ] {
            let out = a.allocate(&nu(u, v), &Forces2 { f, gamma: g }, ds);
            assert_eq!(out.saturated, Saturation::default(), "{u} {f} {g}");
            assert!(
                (out.achieved.f - f).abs() < 1e-9,
                "F {} vs {f}",
                out.achieved.f
            );
            assert!(
                (out.achieved.gamma - g).abs() < 1e-12,
                "Γ {} vs {g}",
                out.achieved.gamma
            );
            assert!(g == 0.0 || out.actuators.delta_r.signum() == g.signum());
        }
        // Reverse thrust below X_min: the reverse branch, still exact.
        let out = a.allocate(
            &nu(1.0, 0.0),
            &Forces2 {
                f: -20.0,
                gamma: 0.0,
            },
            0.0,
        );
        assert!(out.actuators.rpm < 0.0 && (out.achieved.f + 20.0).abs() < 1e-9);
    }

    #[test]
    fn saturation_is_reported_per_actuator() {
        let v = Remus100::<f64>::mss();
        let a = Allocation::new(v);
        let out = a.allocate(
            &nu(1.5, 0.0),
            &Forces2 {
                f: 5.0,
                gamma: 50.0,
            },
            0.0,
        );
        assert!(out.saturated.delta_r && !out.saturated.rpm && !out.saturated.delta_s);
        assert_eq!(out.actuators.delta_r, v.fins().delta_max);
        assert!(out.achieved.gamma < 50.0);
        let out = a.allocate(
            &nu(1.5, 0.0),
            &Forces2 {
                f: 500.0,
                gamma: 0.0,
            },
            1.0,
        );
        assert!(out.saturated.rpm && out.saturated.delta_s && !out.saturated.delta_r);
        assert_eq!(out.actuators.rpm, 1525.0);
        let out = a.allocate(&nu(0.0, 0.0), &Forces2 { f: 0.0, gamma: 1.0 }, 0.0);
        assert!(out.saturated.delta_r && out.actuators.delta_r == 0.0);
    }

    #[test]
    fn autopilot_signs_windup_and_errors() {
        let mut ap = DepthAutopilot::new(DepthGains::REMUS100, 10.0).unwrap();
        // Too shallow and level: nose down (θ_d < 0), stern planes δ_s > 0.
        let (ds, td) = ap.step(9.0, 0.0, 0.0, 0.1);
        assert!(td < 0.0 && ds > 0.0);
        // Far too shallow: θ_d clamped, the integral frozen.
        let mut ap = DepthAutopilot::new(DepthGains::REMUS100, 100.0).unwrap();
        for _ in 0..100 {
            let (_, td) = ap.step(0.0, 0.0, 0.0, 0.1);
            assert_eq!(td, -0.3);
        }
        assert_eq!(ap.integral(), 0.0);
        let mut g = DepthGains::REMUS100;
        g.theta_max = 2.0;
        assert_eq!(
            DepthAutopilot::new(g, 0.0).unwrap_err().field(),
            "theta_max"
        );
        let mut g = DepthGains::REMUS100;
        g.k_q = -1.0;
        assert_eq!(DepthAutopilot::new(g, 0.0).unwrap_err().field(), "k_q");
    }
}
