//! Circle of radius R about `center`; μ is arc length from center + R·(1, 0),
//! counter-clockwise unless `clockwise`:
//!
//! ```text
//! P(μ) = c + R (cos(σμ/R), sin(σμ/R)),   σ = +1 (CCW) or −1 (CW)
//! ```

use super::{Path, PathPoint};
use crate::error::{finite, Error};
use crate::math;
use crate::Real;
use nalgebra::Vector2;

/// Circle path; see the module documentation for its parametrization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle<T: Real = f64> {
    center: Vector2<T>,
    radius: T,
    /// σ/R: the angular rate dφ/dμ.
    w: T,
}

impl<T: Real> Circle<T> {
    /// Circle about `center` with `radius` > 0 (m).
    pub fn new(center: [T; 2], radius: T, clockwise: bool) -> Result<Self, Error> {
        finite("center", center[0])?;
        finite("center", center[1])?;
        finite("radius", radius)?;
        if !(radius > T::c(0.0)) {
            return Err(Error::DegeneratePath {
                field: "radius",
                reason: "radius must be > 0",
                index: None,
            });
        }
        let sigma = if clockwise { -T::c(1.0) } else { T::c(1.0) };
        Ok(Circle {
            center: Vector2::new(center[0], center[1]),
            radius,
            w: sigma / radius,
        })
    }

    /// Radius, m.
    pub fn radius(&self) -> T {
        self.radius
    }
}

impl<T: Real> Path<2, T> for Circle<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<2, T> {
        let (s, c) = math::sin_cos(self.w * mu);
        let r = self.radius;
        let w = self.w;
        let e = Vector2::new(c, s);
        let n = Vector2::new(-s, c);
        PathPoint {
            p: self.center + e * r,
            d1: n * (r * w),
            d2: -e * (r * w * w),
            d3: -n * (r * w * w * w),
        }
    }
    #[inline]
    fn speed(&self, _mu: T) -> T {
        T::c(1.0)
    }
}
