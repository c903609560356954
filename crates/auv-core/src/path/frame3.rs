//! The path frame {F} of a 3-D path at the virtual target (SPEC §8) and the
//! [`Path3`] enum of the library's spatial paths.
//!
//! ```text
//! h   = √(x′² + y′²),   |P′| = √(h² + z′²)
//! ψ_p = atan2(y′, x′)                       tangent heading
//! θ_p = atan(−z′ / h)                       tangent elevation (NED: climbing, z′ < 0, has θ_p > 0)
//! R_IF = R_z(ψ_p) R_y(θ_p),  R_y(θ) = [[cθ, 0, sθ], [0, 1, 0], [−sθ, 0, cθ]]
//!                                            so R_IF e1 = P′/|P′|
//! c1 = dψ_p/ds = (x′y″ − y′x″) / h² / |P′|
//! c2 = dθ_p/ds = (z′ h′ − z″ h) / (h² + z′²) / |P′|,   h′ = (x′x″ + y′y″) / h
//! ```
//!
//! c1 and c2 are the rates, per unit arc length, of the tangent's heading and
//! elevation (the quantities Z21's guidance differentiates). They are not the
//! Frenet curvature and torsion. With T = R_IF e1 = (cθ_p cψ_p, cθ_p sψ_p,
//! −sθ_p), dT/ds = c1 cosθ_p R_IF e2 − c2 R_IF e3, so the curvature is
//! κ = √((c1 cosθ_p)² + c2²). On a helix c2 = 0 while the torsion is not, and
//! c1 = c/|P′| = κ / cosθ_p.
//!
//! The frame is undefined where |P′| = 0 and where the tangent is vertical
//! (h = 0: ψ_p undefined, c1 unbounded); [`Frame3::from_point`] returns
//! `None` there.

use super::{Helix, Line3, Path, PathPoint};
#[cfg(feature = "alloc")]
use super::{Polyline3, Spline3};
use crate::math;
use crate::Real;
use nalgebra::{Matrix3, SVector, Vector3};

/// The path frame {F} at a point of a 3-D path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame3<T: Real = f64> {
    /// Target position P(ϖ), m (NED).
    pub p: Vector3<T>,
    /// Tangent heading ψ_p = atan2(y′, x′), rad.
    pub psi_p: T,
    /// Tangent elevation θ_p = atan(−z′/√(x′² + y′²)), rad (positive climbing).
    pub theta_p: T,
    /// c1 = dψ_p/ds, 1/m.
    pub c1: T,
    /// c2 = dθ_p/ds, 1/m (the elevation's rate, not the Frenet torsion).
    pub c2: T,
    /// |P′(ϖ)| = ds/dϖ.
    pub speed: T,
    /// R_IF = R_z(ψ_p) R_y(θ_p): path frame to inertial; its first column is
    /// the unit tangent.
    pub r_if: Matrix3<T>,
}

impl<T: Real> Frame3<T> {
    /// The frame from P and its derivatives. `None` where |P′| ≤ 10⁻¹² or
    /// the tangent is vertical (√(x′² + y′²) ≤ 10⁻¹² |P′|).
    pub fn from_point(pt: &PathPoint<3, T>) -> Option<Frame3<T>> {
        let (x1, y1, z1) = (pt.d1[0], pt.d1[1], pt.d1[2]);
        let (x2, y2, z2) = (pt.d2[0], pt.d2[1], pt.d2[2]);
        let h2 = x1 * x1 + y1 * y1;
        let h = math::sqrt(h2);
        let sp2 = h2 + z1 * z1;
        let speed = math::sqrt(sp2);
        if !(speed > T::c(1e-12)) || !(h > T::c(1e-12) * speed) {
            return None;
        }
        let h_dot = (x1 * x2 + y1 * y2) / h;
        let c1 = (x1 * y2 - y1 * x2) / h2 / speed;
        let c2 = (z1 * h_dot - z2 * h) / sp2 / speed;
        // Trigonometric values from the tangent itself (no atan round trip).
        let (cp, sp) = (x1 / h, y1 / h);
        let (ct, st) = (h / speed, -z1 / speed);
        let r_if = Matrix3::new(
            cp * ct,
            -sp,
            cp * st,
            sp * ct,
            cp,
            sp * st,
            -st,
            T::c(0.0),
            ct,
        );
        Some(Frame3 {
            p: pt.p,
            psi_p: math::atan2(y1, x1),
            theta_p: math::atan(-z1 / h),
            c1,
            c2,
            speed,
            r_if,
        })
    }
}

/// Any spatial path of the library, dispatched by `match` (no trait objects,
/// no allocation in evaluation).
#[derive(Clone, Debug, PartialEq)]
pub enum Path3<T: Real = f64> {
    Line(Line3<T>),
    Helix(Helix<T>),
    #[cfg(feature = "alloc")]
    Spline(Spline3<T>),
    /// Straight legs between waypoints (MSS's missions).
    #[cfg(feature = "alloc")]
    Polyline(Polyline3<T>),
}

impl<T: Real> Path<3, T> for Path3<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<3, T> {
        match self {
            Path3::Line(p) => p.point(mu),
            Path3::Helix(p) => p.point(mu),
            #[cfg(feature = "alloc")]
            Path3::Spline(p) => p.point(mu),
            #[cfg(feature = "alloc")]
            Path3::Polyline(p) => p.point(mu),
        }
    }
    #[inline]
    fn speed(&self, mu: T) -> T {
        match self {
            Path3::Line(p) => p.speed(mu),
            Path3::Helix(p) => p.speed(mu),
            #[cfg(feature = "alloc")]
            Path3::Spline(p) => p.speed(mu),
            #[cfg(feature = "alloc")]
            Path3::Polyline(p) => p.speed(mu),
        }
    }
    #[inline]
    fn switch_leg(&self, mu: T, p: &SVector<T, 3>) -> Option<T> {
        match self {
            #[cfg(feature = "alloc")]
            Path3::Polyline(l) => l.switch_leg(mu, p),
            _ => {
                let _ = (mu, p);
                None
            }
        }
    }
}

impl<T: Real> From<Line3<T>> for Path3<T> {
    fn from(p: Line3<T>) -> Self {
        Path3::Line(p)
    }
}
impl<T: Real> From<Helix<T>> for Path3<T> {
    fn from(p: Helix<T>) -> Self {
        Path3::Helix(p)
    }
}
#[cfg(feature = "alloc")]
impl<T: Real> From<Spline3<T>> for Path3<T> {
    fn from(p: Spline3<T>) -> Self {
        Path3::Spline(p)
    }
}
#[cfg(feature = "alloc")]
impl<T: Real> From<Polyline3<T>> for Path3<T> {
    fn from(p: Polyline3<T>) -> Self {
        Path3::Polyline(p)
    }
}
