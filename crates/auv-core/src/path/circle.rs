//! Circle of radius R about `center`; μ is arc length from center + R·(1, 0),
//! counter-clockwise unless `clockwise`:
//!
//! ```text
//! P(μ) = c + R (cos(σμ/R), sin(σμ/R)),   σ = +1 (CCW) or −1 (CW)
//! ```

use super::{Path, PathPoint};
use crate::error::{finite, Error};
use crate::math;
use nalgebra::Vector2;

/// Circle path; see the module documentation for its parametrization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    center: Vector2<f64>,
    radius: f64,
    /// σ/R: the angular rate dφ/dμ.
    w: f64,
}

impl Circle {
    /// Circle about `center` with `radius` > 0 (m).
    pub fn new(center: [f64; 2], radius: f64, clockwise: bool) -> Result<Self, Error> {
        finite("center", center[0])?;
        finite("center", center[1])?;
        finite("radius", radius)?;
        if !(radius > 0.0) {
            return Err(Error::DegeneratePath {
                field: "radius",
                reason: "radius must be > 0",
                index: None,
            });
        }
        let sigma = if clockwise { -1.0 } else { 1.0 };
        Ok(Circle {
            center: Vector2::new(center[0], center[1]),
            radius,
            w: sigma / radius,
        })
    }

    /// Radius, m.
    pub fn radius(&self) -> f64 {
        self.radius
    }
}

impl Path<2> for Circle {
    #[inline]
    fn point(&self, mu: f64) -> PathPoint<2> {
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
    fn speed(&self, _mu: f64) -> f64 {
        1.0
    }
}
