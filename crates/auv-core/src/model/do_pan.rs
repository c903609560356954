//! Five-degree-of-freedom AUV of Do & Pan (SPEC §7; Z21 eq. 5–7, with the
//! signs of the v, u and r rows corrected).
//!
//! NED inertial frame (z down), body frame {B} (u forward, v starboard,
//! w down), pitch θ positive nose-up, no roll. State
//! `[x, y, z, θ, ψ, u, v, w, q, r]` ([`State3`]; m, m, m, rad, rad, m/s,
//! m/s, m/s, rad/s, rad/s); inputs surge force τ_u (N), pitch and yaw
//! torques τ_q, τ_r (N m) ([`Forces3`]).
//!
//! ```text
//! ẋ = u cosθ cosψ − v sinψ + w sinθ cosψ
//! ẏ = u cosθ sinψ + v cosψ + w sinθ sinψ
//! ż = −u sinθ + w cosθ,   θ̇ = q,   ψ̇ = r / cosθ
//!
//! m11 u̇ = m22 v r − m33 w q − d11 u − d_u2 |u|u + sat(τ_u) + τ_du
//! m22 v̇ = −m11 u r − d22 v − d_v2 |v|v − d_v3 v³ + τ_dv
//! m33 ẇ = m11 u q − d33 w − d_w2 |w|w − d_w3 w³ + τ_dw
//! m55 q̇ = (m33 − m11) u w − d55 q − W·GM_L sinθ + sat(τ_q) + τ_dq
//! m66 ṙ = (m11 − m22) u v − d66 r + sat(τ_r) + τ_dr
//! sat(τ) = clamp(τ, −τ_max, τ_max)                                   (Z21 eq. 41)
//! ```
//!
//! The Coriolis and Munk terms are those of Kirchhoff's equations for a body
//! with diagonal (rigid-body + added) mass, ω = (0, q, r) and the roll
//! equation dropped: F = −ω × (M_t ν_t), M = −ν_t × (M_t ν_t) (the ω × (I ω)
//! term only has a roll component). They do no work,
//!
//! ```text
//! u (m22 v r − m33 w q) + v (−m11 u r) + w (m11 u q) + q (m33 − m11) u w + r (m11 − m22) u v = 0
//! ```
//!
//! so without damping, restoring and inputs the kinetic energy
//! ½(m11 u² + m22 v² + m33 w² + m55 q² + m66 r²) is conserved. Z21's text
//! (+m33 w q, +m11 u r, (m11 + m22) u v) violates this; see the energy test in
//! `tests/model3d.rs`.
//!
//! The kinematics are singular at θ = ±π/2 (ψ̇ = r/cosθ); the derivative is
//! then non-finite and the simulator reports a non-finite state.
//!
//! Saturation and disturbances are plant-side: [`DoPanPlant`] takes the
//! **commanded** forces, saturates them ([`DoPanPlant::applied`]) and adds the
//! [`Disturbance`]; a controller never sees either.

use super::disturbance::{current_body, current_body_rate, Disturbance};
use super::Plant;
use crate::error::{finite, non_negative, positive, Error};
use crate::math;
use crate::Real;
use nalgebra::{Matrix3, SVector, Vector3};

/// State of the 5-DOF model: `[x, y, z, θ, ψ, u, v, w, q, r]`.
pub type State3<T = f64> = SVector<T, 10>;

/// Parameters of the 5-DOF model (PARAMETERS.md, "Z21 AUV"). Names are the
/// scenario keys. Tags: \[C\] confirmed by a public source, \[D\] derived from
/// the papers' equations, \[G\] documented placeholder.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct DoPanParams<T: Real = f64> {
    /// Surge mass m11 (rigid body + added), kg. Default 1116 \[C\].
    pub m11: T,
    /// Sway mass m22, kg. Default 2133 \[C\].
    pub m22: T,
    /// Heave mass m33, kg. Default 2133 \[C\].
    pub m33: T,
    /// Pitch inertia m55, kg m². Default 4061 \[C\].
    pub m55: T,
    /// Yaw inertia m66, kg m². Default 4061 \[C\].
    pub m66: T,
    /// Linear surge damping d11, kg/s. Default 25.5 \[C\].
    pub d11: T,
    /// Linear sway damping d22, kg/s. Default 138 \[C\].
    pub d22: T,
    /// Linear heave damping d33, kg/s. Default 138 \[C\].
    pub d33: T,
    /// Linear pitch damping d55, kg m²/s. Default 490 \[C\].
    pub d55: T,
    /// Linear yaw damping d66, kg m²/s. Default 490 \[C\].
    pub d66: T,
    /// Quadratic surge damping d_u2 (coefficient of |u|u), kg/m. Default 0
    /// \[C\] ("other nonlinear damping 0").
    pub d_u2: T,
    /// Quadratic sway damping d_v2 (coefficient of |v|v), kg/m. Default
    /// 920.1 \[C\] (value; unit as consistent).
    pub d_v2: T,
    /// Cubic sway damping d_v3 (coefficient of v³), kg s/m². Default 750 \[C\]
    /// (value; unit as consistent).
    pub d_v3: T,
    /// Quadratic heave damping d_w2 (coefficient of |w|w), kg/m. Default
    /// 920.1 \[C\].
    pub d_w2: T,
    /// Cubic heave damping d_w3 (coefficient of w³), kg s/m². Default 750
    /// \[C\].
    pub d_w3: T,
    /// Weight W = m g, equal to the buoyancy ρ g ∇ (neutrally buoyant), N.
    /// Default 10 691 \[D\] (m = 1089.8 kg, g = 9.81 m/s²).
    pub W: T,
    /// Longitudinal metacentric height GM_L, the arm of the pitch restoring
    /// moment W·GM_L·sinθ, m. Default 0.1 — a **placeholder** \[G\]: no value
    /// was recovered from the papers. Any finite value is accepted (0: no
    /// restoring moment; negative: statically unstable in pitch).
    pub GM_L: T,
    /// Surge force limit |τ_u| ≤ tau_u_max, N. Default 2·10⁴ \[C\] (Z21 eq. 41).
    pub tau_u_max: T,
    /// Pitch torque limit |τ_q| ≤ tau_q_max, N m. Default 1.5·10⁴ \[C\].
    pub tau_q_max: T,
    /// Yaw torque limit |τ_r| ≤ tau_r_max, N m. Default 1.5·10⁴ \[C\].
    pub tau_r_max: T,
}

impl DoPanParams<f64> {
    /// The vehicle of Z21 Table 3 (Do & Pan 2009 / McEwen & Streitlien
    /// 2001), with the saturation of Z21 eq. 41 and the placeholder
    /// GM_L = 0.1 m \[G\].
    pub const DO_PAN: DoPanParams<f64> = DoPanParams {
        m11: 1116.0,
        m22: 2133.0,
        m33: 2133.0,
        m55: 4061.0,
        m66: 4061.0,
        d11: 25.5,
        d22: 138.0,
        d33: 138.0,
        d55: 490.0,
        d66: 490.0,
        d_u2: 0.0,
        d_v2: 920.1,
        d_v3: 750.0,
        d_w2: 920.1,
        d_w3: 750.0,
        W: 10691.0,
        GM_L: 0.1,
        tau_u_max: 2.0e4,
        tau_q_max: 1.5e4,
        tau_r_max: 1.5e4,
    };

    /// Parameter names in a fixed order (the scenario keys).
    pub const NAMES: [&'static str; 20] = [
        "m11",
        "m22",
        "m33",
        "m55",
        "m66",
        "d11",
        "d22",
        "d33",
        "d55",
        "d66",
        "d_u2",
        "d_v2",
        "d_v3",
        "d_w2",
        "d_w3",
        "W",
        "GM_L",
        "tau_u_max",
        "tau_q_max",
        "tau_r_max",
    ];
}

impl<T: Real> DoPanParams<T> {
    /// The parameters as an array in the order of [`Self::NAMES`].
    pub fn to_array(&self) -> [T; 20] {
        [
            self.m11,
            self.m22,
            self.m33,
            self.m55,
            self.m66,
            self.d11,
            self.d22,
            self.d33,
            self.d55,
            self.d66,
            self.d_u2,
            self.d_v2,
            self.d_v3,
            self.d_w2,
            self.d_w3,
            self.W,
            self.GM_L,
            self.tau_u_max,
            self.tau_q_max,
            self.tau_r_max,
        ]
    }

    /// Parameters from an array in the order of [`Self::NAMES`].
    pub fn from_array(a: [T; 20]) -> Self {
        DoPanParams {
            m11: a[0],
            m22: a[1],
            m33: a[2],
            m55: a[3],
            m66: a[4],
            d11: a[5],
            d22: a[6],
            d33: a[7],
            d55: a[8],
            d66: a[9],
            d_u2: a[10],
            d_v2: a[11],
            d_v3: a[12],
            d_w2: a[13],
            d_w3: a[14],
            W: a[15],
            GM_L: a[16],
            tau_u_max: a[17],
            tau_q_max: a[18],
            tau_r_max: a[19],
        }
    }
}

impl_cast!(DoPanParams {
    m11: s,
    m22: s,
    m33: s,
    m55: s,
    m66: s,
    d11: s,
    d22: s,
    d33: s,
    d55: s,
    d66: s,
    d_u2: s,
    d_v2: s,
    d_v3: s,
    d_w2: s,
    d_w3: s,
    W: s,
    GM_L: s,
    tau_u_max: s,
    tau_q_max: s,
    tau_r_max: s
});

impl<T: Real> Default for DoPanParams<T> {
    /// [`DoPanParams::DO_PAN`] (Z21 Table 3; GM_L a placeholder).
    fn default() -> Self {
        DoPanParams::DO_PAN.cast()
    }
}

/// Surge force τ_u, pitch torque τ_q and yaw torque τ_r.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces3<T: Real = f64> {
    /// Surge force τ_u, N.
    pub tau_u: T,
    /// Pitch torque τ_q, N m.
    pub tau_q: T,
    /// Yaw torque τ_r, N m.
    pub tau_r: T,
}

/// The validated 5-DOF model (SPEC §7) with precomputed inverse masses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoPan<T: Real = f64> {
    params: DoPanParams<T>,
    /// 1/m11, 1/m22, 1/m33, 1/m55, 1/m66.
    inv_m: [T; 5],
    /// W·GM_L, N m.
    restoring: T,
}

impl<T: Real> DoPan<T> {
    /// Validate `params` and precompute the inverse masses.
    ///
    /// Rejected (with the parameter's name as `field`): non-finite values,
    /// masses m11 … m66 ≤ 0, damping coefficients < 0, W ≤ 0, saturation
    /// limits ≤ 0. GM_L may be any finite number.
    pub fn new(params: DoPanParams<T>) -> Result<Self, Error> {
        let a = params.to_array();
        let names = DoPanParams::NAMES;
        for (name, value) in names.iter().zip(a) {
            finite(name, value)?;
        }
        for i in 0..5 {
            positive(names[i], a[i])?;
        }
        for i in 5..15 {
            non_negative(names[i], a[i])?;
        }
        positive("W", params.W)?;
        for i in 17..20 {
            positive(names[i], a[i])?;
        }
        Ok(DoPan {
            params,
            inv_m: [
                T::c(1.0) / params.m11,
                T::c(1.0) / params.m22,
                T::c(1.0) / params.m33,
                T::c(1.0) / params.m55,
                T::c(1.0) / params.m66,
            ],
            restoring: params.W * params.GM_L,
        })
    }

    /// The [`DoPanParams::DO_PAN`] preset.
    #[allow(clippy::self_named_constructors)]
    pub fn do_pan() -> Self {
        Self::new(DoPanParams::DO_PAN.cast()).expect("the Do & Pan preset is valid")
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &DoPanParams<T> {
        &self.params
    }

    /// The true input gains of Z21 eq. 8: (g_u, g_q, g_r) = (1/m11, 1/m55,
    /// 1/m66) \[D\].
    pub fn input_gains(&self) -> [T; 3] {
        [self.inv_m[0], self.inv_m[3], self.inv_m[4]]
    }

    /// `forces` with each component clamped to ±its limit (Z21 eq. 41).
    /// A NaN component stays NaN.
    #[inline]
    pub fn saturate(&self, forces: &Forces3<T>) -> Forces3<T> {
        let p = &self.params;
        Forces3 {
            tau_u: math::clamp(forces.tau_u, -p.tau_u_max, p.tau_u_max),
            tau_q: math::clamp(forces.tau_q, -p.tau_q_max, p.tau_q_max),
            tau_r: math::clamp(forces.tau_r, -p.tau_r_max, p.tau_r_max),
        }
    }

    /// Inertial velocity (ẋ, ẏ, ż) = R_IB (u, v, w) of the kinematics.
    #[inline]
    pub fn inertial_velocity(&self, x: &State3<T>) -> Vector3<T> {
        body_to_inertial(x[3], x[4], &Vector3::new(x[5], x[6], x[7]))
    }

    /// (u̇, v̇, ẇ, q̇, ṙ) at state `x` for already-saturated forces `applied`
    /// and generalized disturbance forces `dist` = (τ_du, τ_dv, τ_dw, τ_dq,
    /// τ_dr) (N, N, N, N m, N m). The velocities are taken relative to the
    /// water (no current here; see [`DoPanPlant`] for one).
    #[inline]
    pub fn kinetics(&self, x: &State3<T>, applied: &Forces3<T>, dist: &[T; 5]) -> [T; 5] {
        self.kinetics_at(x[3], [x[5], x[6], x[7], x[8], x[9]], applied, dist)
    }

    /// The kinetic equations at pitch `theta` for velocities
    /// `nu` = (u, v, w, q, r).
    #[inline]
    fn kinetics_at(&self, theta: T, nu: [T; 5], tau: &Forces3<T>, d: &[T; 5]) -> [T; 5] {
        let p = &self.params;
        let [u, v, w, q, r] = nu;
        let im = &self.inv_m;
        [
            (p.m22 * v * r - p.m33 * w * q - p.d11 * u - p.d_u2 * u.abs() * u + tau.tau_u + d[0])
                * im[0],
            (-p.m11 * u * r - p.d22 * v - p.d_v2 * v.abs() * v - p.d_v3 * v * v * v + d[1]) * im[1],
            (p.m11 * u * q - p.d33 * w - p.d_w2 * w.abs() * w - p.d_w3 * w * w * w + d[2]) * im[2],
            ((p.m33 - p.m11) * u * w - p.d55 * q - self.restoring * math::sin(theta)
                + tau.tau_q
                + d[3])
                * im[3],
            ((p.m11 - p.m22) * u * v - p.d66 * r + tau.tau_r + d[4]) * im[4],
        ]
    }
}

/// R_IB = R_z(ψ) R_y(θ) (no roll): body to inertial NED.
#[inline]
pub fn rotation<T: Real>(theta: T, psi: T) -> Matrix3<T> {
    let (st, ct) = math::sin_cos(theta);
    let (sp, cp) = math::sin_cos(psi);
    Matrix3::new(
        ct * cp,
        -sp,
        st * cp,
        ct * sp,
        cp,
        st * sp,
        -st,
        T::c(0.0),
        ct,
    )
}

/// R_IB(θ, ψ) · `b`, written out as in the kinematics of SPEC §7.
#[inline]
fn body_to_inertial<T: Real>(theta: T, psi: T, b: &Vector3<T>) -> Vector3<T> {
    let (st, ct) = math::sin_cos(theta);
    let (sp, cp) = math::sin_cos(psi);
    let (u, v, w) = (b[0], b[1], b[2]);
    Vector3::new(
        u * ct * cp - v * sp + w * st * cp,
        u * ct * sp + v * cp + w * st * sp,
        -u * st + w * ct,
    )
}

/// The 5-DOF vehicle with its disturbance: the plant a simulation
/// integrates. Its input is the **commanded** [`Forces3`]; the plant
/// saturates it and adds the disturbance.
#[derive(Clone, Debug, PartialEq)]
pub struct DoPanPlant<T: Real = f64> {
    pub vehicle: DoPan<T>,
    pub disturbance: Disturbance<T>,
}

impl<T: Real> DoPanPlant<T> {
    /// The plant of `vehicle` under `disturbance` (checked with
    /// [`Disturbance::validate`]).
    pub fn new(vehicle: DoPan<T>, disturbance: Disturbance<T>) -> Result<Self, Error> {
        disturbance.validate()?;
        Ok(DoPanPlant {
            vehicle,
            disturbance,
        })
    }

    /// The forces that act for the command `cmd`: [`DoPan::saturate`].
    #[inline]
    pub fn applied(&self, cmd: &Forces3<T>) -> Forces3<T> {
        self.vehicle.saturate(cmd)
    }

    /// The current in body axes ν_c = R_IBᵀ(θ, ψ) V_c(t) at attitude
    /// (`theta`, `psi`) (`None`: no current).
    #[inline]
    pub fn current_in_body(&self, t: T, theta: T, psi: T) -> Option<Vector3<T>> {
        #[cfg(not(feature = "alloc"))]
        let _ = t;
        match &self.disturbance {
            Disturbance::Current { velocity } => Some(current_body(velocity, theta, psi)),
            #[cfg(feature = "alloc")]
            Disturbance::CurrentSeries(series) => {
                Some(current_body(&series.velocity(t), theta, psi))
            }
            _ => None,
        }
    }

    /// The velocity through the water (u_r, v_r, w_r) of the state `x` at
    /// time `t`: ν_r = ν − R_IBᵀV_c in a current ([`Plant::water_velocity`]),
    /// the state's own ν otherwise — what a DVL in water-track reads.
    #[inline]
    pub fn velocity_through_water(&self, t: T, x: &State3<T>) -> [T; 3] {
        self.water_velocity(t, x).unwrap_or([x[5], x[6], x[7]])
    }
}

/// ν_r = ν − ν_c: the translational velocity of `x` relative to the water
/// whose velocity in body axes is `nu_c`.
#[inline]
fn relative<T: Real>(x: &State3<T>, nu_c: &Vector3<T>) -> [T; 3] {
    [x[5] - nu_c[0], x[6] - nu_c[1], x[7] - nu_c[2]]
}

impl<T: Real> Plant<10, T> for DoPanPlant<T> {
    type Input = Forces3<T>;

    #[inline]
    fn derivative(&self, t: T, x: &State3<T>, cmd: &Forces3<T>) -> State3<T> {
        let veh = &self.vehicle;
        let applied = veh.saturate(cmd);
        let (theta, psi) = (x[3], x[4]);
        let (q, r) = (x[8], x[9]);
        let acc = match &self.disturbance {
            Disturbance::Current { velocity } => {
                // Hydrodynamics on ν_r = ν − ν_c; ν̇ = ν̇_r + ν̇_c.
                let nu_c = current_body(velocity, theta, psi);
                let [ur, vr, wr] = relative(x, &nu_c);
                let nu_r = [ur, vr, wr, q, r];
                let a = veh.kinetics_at(theta, nu_r, &applied, &[T::c(0.0); 5]);
                let c = current_body_rate(&nu_c, theta, q, r);
                [a[0] + c[0], a[1] + c[1], a[2] + c[2], a[3], a[4]]
            }
            #[cfg(feature = "alloc")]
            Disturbance::CurrentSeries(series) => {
                // As above with V_c(t); ν̇_c = −ω_e × ν_c + R_IBᵀ V̇_c.
                let nu_c = current_body(&series.velocity(t), theta, psi);
                let [ur, vr, wr] = relative(x, &nu_c);
                let nu_r = [ur, vr, wr, q, r];
                let a = veh.kinetics_at(theta, nu_r, &applied, &[T::c(0.0); 5]);
                let c = current_body_rate(&nu_c, theta, q, r)
                    + current_body(&series.acceleration(t), theta, psi);
                [a[0] + c[0], a[1] + c[1], a[2] + c[2], a[3], a[4]]
            }
            d => veh.kinetics_at(theta, [x[5], x[6], x[7], q, r], &applied, &d.forces(t, veh)),
        };
        let vel = veh.inertial_velocity(x);
        State3::from([
            vel[0],
            vel[1],
            vel[2],
            q,
            r / math::cos(theta),
            acc[0],
            acc[1],
            acc[2],
            acc[3],
            acc[4],
        ])
    }

    /// In a current, ν_r = ν − R_IBᵀ(θ, ψ) V_c(t) of the state `x` (its
    /// attitude and ground velocity; the equation the kinetics use), what a
    /// DVL in water-track reports; `None` without a current (ν_r = ν).
    #[inline]
    fn water_velocity(&self, t: T, x: &State3<T>) -> Option<[T; 3]> {
        self.current_in_body(t, x[3], x[4])
            .map(|nu_c| relative(x, &nu_c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_arrays_round_trip() {
        let p = DoPanParams::DO_PAN;
        assert_eq!(DoPanParams::from_array(p.to_array()), p);
        assert_eq!(DoPanParams::default(), p);
        // Each name addresses its own slot.
        for (i, name) in DoPanParams::NAMES.iter().enumerate() {
            let mut a = p.to_array();
            a[i] = f64::NAN;
            assert_eq!(
                DoPan::new(DoPanParams::from_array(a)).unwrap_err().field(),
                *name
            );
        }
    }

    #[test]
    fn rotation_matches_the_kinematics() {
        let b = Vector3::new(1.3, -0.4, 0.25);
        let (th, ps): (f64, f64) = (0.3, -2.1);
        let r = rotation(th, ps);
        assert!((r * b - body_to_inertial(th, ps, &b)).norm() < 1e-15);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-15);
        assert!((r.determinant() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn input_gains_are_inverse_masses() {
        let m = DoPan::<f64>::do_pan();
        assert_eq!(m.input_gains(), [1.0 / 1116.0, 1.0 / 4061.0, 1.0 / 4061.0]);
    }
}
