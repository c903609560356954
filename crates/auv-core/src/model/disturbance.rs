//! Environmental disturbances of the 5-DOF plant (SPEC §7; Z21 eq. 42).
//! They are plant-side: a controller never reads them.
//!
//! # Z21 generalized forces
//!
//! ```text
//! τ_du = −0.2 m11 d(t)   τ_dv = 0.1 m22 d(t)   τ_dw = −0.1 m33 d(t)
//! τ_dq =  0.1 m55 d(t)   τ_dr = −0.2 m66 d(t)
//! d(t) = 1 + 0.1 sin(0.2 t)                                         (Z21 eq. 42)
//! sudden: d(t) += 5 + 0.5 sin(0.2 t)   for 100 s ≤ t ≤ 105 s       (Z21 Case 2)
//! ```
//!
//! The gains are [`Z21_GAINS`], the two forms [`Z21_BASE`] and
//! [`Z21_SUDDEN`], the window [`Z21_SUDDEN_WINDOW`] (closed at both ends).
//!
//! # Constant ocean current
//!
//! A constant, irrotational current V_c in the inertial NED frame (Fossen,
//! *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2011,
//! §10.3). Hydrodynamic forces act on the velocity relative to the water:
//!
//! ```text
//! ν_c = R_IBᵀ(θ, ψ) V_c                 current in body axes (no roll)
//! ν_r = ν − ν_c                         translational parts (u, v, w)
//! ν̇  = f(ν_r, q, r, θ, τ) + ν̇_c        f = the kinetics of SPEC §7 evaluated on ν_r
//! ν̇_c = d/dt (R_IBᵀ V_c) = −ω_e × ν_c,  ω_e = (−r tanθ, q, r)
//!     = (r v_c − q w_c,  −r u_c − r tanθ w_c,  q u_c + r tanθ v_c)
//! η̇  = kinematics of SPEC §7 with the absolute ν
//! ```
//!
//! Writing the lumped (rigid-body + added) Coriolis terms on ν_r is exact for
//! a constant irrotational current when the rigid-body Coriolis matrix is
//! parametrized independently of the linear velocity (Fossen's Property
//! 10.1): m(ν̇ + ω × ν) = m(ν̇_r + ω × ν_r) because ν̇_c = −ω × ν_c.
//!
//! **ω_e, not (0, q, r).** The 5-DOF model drops roll: the kinetics use
//! ω = (0, q, r), but the attitude kinematics θ̇ = q, ψ̇ = r/cosθ are those of
//! a frame R_z(ψ)R_y(θ) rotating at ω_e = (−r tanθ, q, r) in its own axes (the
//! roll rate p = −r tanθ is what keeps φ ≡ 0). ν̇_c is the time derivative of
//! R_IBᵀ V_c along these kinematics, i.e. with ω_e; with (0, q, r) instead, the
//! relative velocity would pick up a spurious forcing r tanθ (0, −w_c, v_c),
//! and a vehicle at rest in the water would not drift with it (see
//! `tests/model3d.rs`). The two agree for θ = 0 or r = 0.
//!
//! # Time series
//!
//! [`Series`] (feature `alloc`): the five generalized forces given at sample
//! times, interpolated linearly and held constant outside the range.
//! [`Disturbance::CurrentSeries`]: a current V_c(t) given the same way; the
//! body-frame current then also changes with V_c itself:
//!
//! ```text
//! ν̇_c = −ω_e × ν_c + R_IBᵀ V̇_c      (V̇_c the slope of the sampled segment)
//! ```

use super::do_pan::DoPan;
use crate::error::{finite, Error};
use crate::math;
use nalgebra::Vector3;

#[cfg(feature = "alloc")]
use super::current::{Table, VelocitySeries};
use crate::Real;

/// c₀ + c₁ sin(ω t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic<T: Real = f64> {
    /// c₀ (dimensionless).
    pub offset: T,
    /// c₁ (dimensionless).
    pub amplitude: T,
    /// ω, rad/s.
    pub omega: T,
}

impl<T: Real> Harmonic<T> {
    /// c₀ + c₁ sin(ω t).
    #[inline]
    pub fn eval(&self, t: T) -> T {
        self.offset + self.amplitude * math::sin(self.omega * t)
    }
}

/// d(t) = 1 + 0.1 sin(0.2 t) (Z21 eq. 42).
pub const Z21_BASE: Harmonic<f64> = Harmonic {
    offset: 1.0,
    amplitude: 0.1,
    omega: 0.2,
};

/// d_sudden(t) = 5 + 0.5 sin(0.2 t), added to d(t) in the window (Z21 Case 2).
pub const Z21_SUDDEN: Harmonic<f64> = Harmonic {
    offset: 5.0,
    amplitude: 0.5,
    omega: 0.2,
};

/// The sudden disturbance acts for 100 s ≤ t ≤ 105 s.
pub const Z21_SUDDEN_WINDOW: (f64, f64) = (100.0, 105.0);

/// τ_d = d(t) · (gains ∘ (m11, m22, m33, m55, m66)) (Z21 eq. 42).
pub const Z21_GAINS: [f64; 5] = [-0.2, 0.1, -0.1, 0.1, -0.2];

impl_cast!(Harmonic {
    offset: s,
    amplitude: s,
    omega: s
});

/// A disturbance acting on [`DoPanPlant`](super::DoPanPlant).
#[derive(Clone, Debug, PartialEq)]
pub enum Disturbance<T: Real = f64> {
    /// No disturbance.
    None,
    /// The generalized forces of Z21 eq. 42, with the sudden part on
    /// 100–105 s if `sudden`.
    Z21 { sudden: bool },
    /// A constant ocean current `velocity` = V_c in the inertial NED frame,
    /// m/s (see the module documentation).
    Current { velocity: [T; 3] },
    /// User-given generalized forces over time.
    #[cfg(feature = "alloc")]
    Series(Series<T>),
    /// An ocean current sampled over time (inertial NED, m/s), linearly
    /// interpolated: as [`Disturbance::Current`] with V_c(t), and ν̇_c gains
    /// R_IBᵀ V̇_c (see the module documentation).
    #[cfg(feature = "alloc")]
    CurrentSeries(VelocitySeries<3, T>),
}

impl<T: Real> Disturbance<T> {
    /// Check the parameters (a [`Series`] is checked when built): the
    /// current must be finite (`field = "disturbance.velocity"`).
    pub fn validate(&self) -> Result<(), Error> {
        if let Disturbance::Current { velocity } = self {
            for &v in velocity {
                finite("disturbance.velocity", v)?;
            }
        }
        Ok(())
    }

    /// Generalized disturbance forces (τ_du, τ_dv, τ_dw, τ_dq, τ_dr) at time
    /// `t` (N, N, N, N m, N m). Zero for [`Disturbance::None`] and
    /// [`Disturbance::Current`] (a current acts through the relative
    /// velocity, not as a force).
    #[inline]
    pub fn forces(&self, t: T, vehicle: &DoPan<T>) -> [T; 5] {
        match self {
            Disturbance::None | Disturbance::Current { .. } => [T::c(0.0); 5],
            #[cfg(feature = "alloc")]
            Disturbance::CurrentSeries(_) => [T::c(0.0); 5],
            Disturbance::Z21 { sudden } => {
                let mut d = Z21_BASE.cast::<T>().eval(t);
                if *sudden && t >= T::c(Z21_SUDDEN_WINDOW.0) && t <= T::c(Z21_SUDDEN_WINDOW.1) {
                    d += Z21_SUDDEN.cast::<T>().eval(t);
                }
                let p = vehicle.params();
                let m = [p.m11, p.m22, p.m33, p.m55, p.m66];
                core::array::from_fn(|i| T::c(Z21_GAINS[i]) * m[i] * d)
            }
            #[cfg(feature = "alloc")]
            Disturbance::Series(s) => s.eval(t),
        }
    }
}

/// ν_c = R_IBᵀ(θ, ψ) V_c: a current `v_c` (inertial NED) in body axes.
#[inline]
pub fn current_body<T: Real>(v_c: &[T; 3], theta: T, psi: T) -> Vector3<T> {
    let (st, ct) = math::sin_cos(theta);
    let (sp, cp) = math::sin_cos(psi);
    // a = R_z(ψ)ᵀ V_c, then R_y(θ)ᵀ a.
    let a1 = v_c[0] * cp + v_c[1] * sp;
    let a2 = -v_c[0] * sp + v_c[1] * cp;
    let a3 = v_c[2];
    Vector3::new(ct * a1 - st * a3, a2, st * a1 + ct * a3)
}

/// ν̇_c = −ω_e × ν_c with ω_e = (−r tanθ, q, r): the time derivative of
/// R_IBᵀ V_c along θ̇ = q, ψ̇ = r/cosθ for a constant V_c.
#[inline]
pub fn current_body_rate<T: Real>(nu_c: &Vector3<T>, theta: T, q: T, r: T) -> Vector3<T> {
    let omega = Vector3::new(-r * math::tan(theta), q, r);
    -omega.cross(nu_c)
}

/// Generalized disturbance forces given at sample times: linear
/// interpolation between samples, the first/last value held before/after
/// the range. Evaluation is a binary search and does not allocate.
#[cfg(feature = "alloc")]
#[derive(Clone, Debug, PartialEq)]
pub struct Series<T: Real = f64>(Table<5, T>);

#[cfg(feature = "alloc")]
impl<T: Real> Series<T> {
    /// The series with sample times `t` (s; finite, strictly increasing, at
    /// least one) and forces `values` (one (τ_du, τ_dv, τ_dw, τ_dq, τ_dr) per
    /// time, finite).
    ///
    /// Errors: [`Error::BadLength`] for an empty `t` (`field =
    /// "disturbance.t"`) or a `values` of another length
    /// (`"disturbance.values"`); [`Error::NotFinite`] for a non-finite time or
    /// value; [`Error::OutOfRange`] (`"disturbance.t"`, the offending time)
    /// for times not strictly increasing.
    pub fn new(t: &[T], values: &[[T; 5]]) -> Result<Self, Error> {
        Table::new(
            t,
            values,
            "disturbance.values",
            "one row of 5 forces per sample time",
        )
        .map(Series)
    }

    /// Sample times, s.
    pub fn times(&self) -> &[T] {
        self.0.times()
    }

    /// Samples, one row per time.
    pub fn values(&self) -> &[[T; 5]] {
        self.0.values()
    }

    /// The forces at time `t` (a NaN `t` gives the first sample).
    #[inline]
    pub fn eval(&self, t: T) -> [T; 5] {
        self.0.eval(t)
    }
}
