//! Regular parametric paths P(μ) with analytic derivatives (SPEC §2).
//!
//! A path is evaluated at its own parameter μ (not necessarily arc length);
//! [`PathPoint`] carries P and its first three derivatives with respect to μ.
//! The Serret–Frenet quantities the 2-D guidance needs are computed from them
//! once, in [`Frame2::from_point`]:
//!
//! ```text
//! ψ_F = atan2(y′, x′),   (cos ψ_F, sin ψ_F) = P′/|P′|
//! c_c = (x′y″ − y′x″) / |P′|³                       signed curvature
//! g_c = dc_c/ds = (dc_c/dμ) / |P′|
//! dc_c/dμ = (x′y‴ − y′x‴)/|P′|³ − 3 (x′y″ − y′x″)(x′x″ + y′y″)/|P′|⁵
//! ```
//!
//! The virtual target moves along the path at the arc-length rate ṡ the
//! controller prescribes: μ̇ = ṡ / |P′(μ)| (LJ08 §IV-A).

mod circle;
mod frame3;
mod helix;
mod line;
mod line3;
#[cfg(feature = "alloc")]
mod polyline;
mod polynomial;
#[cfg(feature = "alloc")]
mod spline;

pub use circle::Circle;
pub use frame3::{Frame3, Path3};
pub use helix::Helix;
pub use line::Line;
pub use line3::Line3;
#[cfg(feature = "alloc")]
pub use polyline::Polyline3;
pub use polynomial::{Polynomial, MAX_COEFFS};
#[cfg(feature = "alloc")]
pub use spline::{Spline, Spline2, Spline3};

use crate::math;
use crate::Real;
use nalgebra::{SVector, Vector2};

/// P(μ) and its first three derivatives with respect to μ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint<const D: usize, T: Real = f64> {
    pub p: SVector<T, D>,
    pub d1: SVector<T, D>,
    pub d2: SVector<T, D>,
    pub d3: SVector<T, D>,
}

/// A regular parametric curve in the plane (D = 2) or in space (D = 3).
///
/// Implementations are pure and allocation-free; they are defined for every
/// finite μ (paths with ends are extended smoothly beyond them, see each
/// type's documentation).
pub trait Path<const D: usize, T: Real = f64> {
    /// P(μ), P′(μ), P″(μ), P‴(μ).
    fn point(&self, mu: T) -> PathPoint<D, T>;

    /// |P′(μ)|: the arc-length rate ds/dμ.
    #[inline]
    fn speed(&self, mu: T) -> T {
        self.point(mu).d1.norm()
    }

    /// A path of straight legs may move the virtual target on to its next
    /// leg when the vehicle at `p` is near the leg's end (MSS's switching
    /// radius, [`Polyline3`]): the new parameter, or `None` (every smooth
    /// path, the default).
    #[inline]
    fn switch_leg(&self, mu: T, p: &SVector<T, D>) -> Option<T> {
        let _ = (mu, p);
        None
    }
}

/// Serret–Frenet frame of a planar path at the virtual target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame2<T: Real = f64> {
    /// Target position P(μ), m.
    pub p: Vector2<T>,
    /// Tangent angle ψ_F, rad.
    pub psi_f: T,
    /// Signed curvature c_c, 1/m (positive when the path turns left).
    pub cc: T,
    /// Curvature derivative with respect to arc length g_c = dc_c/ds, 1/m².
    pub gc: T,
    /// |P′(μ)| = ds/dμ.
    pub speed: T,
    /// The unit tangent P′/|P′| = (cos ψ_F, sin ψ_F): the rotation R(ψ_F) of
    /// the errors without a sin/cos of ψ_F.
    pub tangent: Vector2<T>,
}

impl<T: Real> Frame2<T> {
    /// Frame from P and its derivatives. Returns `None` where |P′| = 0.
    pub fn from_point(pt: &PathPoint<2, T>) -> Option<Frame2<T>> {
        let (x1, y1) = (pt.d1[0], pt.d1[1]);
        let (x2, y2) = (pt.d2[0], pt.d2[1]);
        let (x3, y3) = (pt.d3[0], pt.d3[1]);
        let sp2 = x1 * x1 + y1 * y1;
        let speed = math::sqrt(sp2);
        if !(speed > T::c(1e-12)) {
            return None;
        }
        let sp3 = sp2 * speed;
        let cross = x1 * y2 - y1 * x2;
        let cc = cross / sp3;
        let dcc_dmu =
            (x1 * y3 - y1 * x3) / sp3 - T::c(3.0) * cross * (x1 * x2 + y1 * y2) / (sp3 * sp2);
        Some(Frame2 {
            p: pt.p,
            psi_f: math::atan2(y1, x1),
            cc,
            gc: dcc_dmu / speed,
            speed,
            tangent: Vector2::new(x1 / speed, y1 / speed),
        })
    }
}

/// Any planar path of the library, dispatched by `match` (no trait objects,
/// no allocation in evaluation).
#[derive(Clone, Debug, PartialEq)]
pub enum Path2<T: Real = f64> {
    Line(Line<T>),
    Circle(Circle<T>),
    Polynomial(Polynomial<T>),
    #[cfg(feature = "alloc")]
    Spline(Spline2<T>),
}

impl<T: Real> Path<2, T> for Path2<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<2, T> {
        match self {
            Path2::Line(p) => p.point(mu),
            Path2::Circle(p) => p.point(mu),
            Path2::Polynomial(p) => p.point(mu),
            #[cfg(feature = "alloc")]
            Path2::Spline(p) => p.point(mu),
        }
    }
    #[inline]
    fn speed(&self, mu: T) -> T {
        match self {
            Path2::Line(p) => p.speed(mu),
            Path2::Circle(p) => p.speed(mu),
            Path2::Polynomial(p) => p.speed(mu),
            #[cfg(feature = "alloc")]
            Path2::Spline(p) => p.speed(mu),
        }
    }
}

impl<T: Real> From<Line<T>> for Path2<T> {
    fn from(p: Line<T>) -> Self {
        Path2::Line(p)
    }
}
impl<T: Real> From<Circle<T>> for Path2<T> {
    fn from(p: Circle<T>) -> Self {
        Path2::Circle(p)
    }
}
impl<T: Real> From<Polynomial<T>> for Path2<T> {
    fn from(p: Polynomial<T>) -> Self {
        Path2::Polynomial(p)
    }
}
#[cfg(feature = "alloc")]
impl<T: Real> From<Spline2<T>> for Path2<T> {
    fn from(p: Spline2<T>) -> Self {
        Path2::Spline(p)
    }
}

impl<const D: usize, T: Real, Q: Path<D, T> + ?Sized> Path<D, T> for &Q {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<D, T> {
        (**self).point(mu)
    }
    #[inline]
    fn speed(&self, mu: T) -> T {
        (**self).speed(mu)
    }
    #[inline]
    fn switch_leg(&self, mu: T, p: &SVector<T, D>) -> Option<T> {
        (**self).switch_leg(mu, p)
    }
}
