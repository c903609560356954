//! Straight line in space, P(ϖ) = start + ϖ e, e = direction/|direction|;
//! ϖ is arc length from `start` (|P′| = 1).

use super::{Path, PathPoint};
use crate::error::{finite, Error};
use crate::math;
use crate::Real;
use nalgebra::Vector3;

/// Straight line through `start` along a unit direction (NED: a negative z
/// component climbs). The parameter ϖ is the arc length from `start`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line3<T: Real = f64> {
    start: Vector3<T>,
    dir: Vector3<T>,
}

impl<T: Real> Line3<T> {
    /// Line through `start` (m) along `direction` (any non-zero length; it
    /// is normalised).
    ///
    /// Errors: [`Error::NotFinite`] (`"start"`, `"direction"`) for NaN or
    /// infinite components, [`Error::DegeneratePath`] (`"direction"`) for a
    /// zero direction.
    pub fn new(start: [T; 3], direction: [T; 3]) -> Result<Self, Error> {
        for v in start {
            finite("start", v)?;
        }
        for v in direction {
            finite("direction", v)?;
        }
        // Scale by the largest component first so that huge (finite)
        // directions do not overflow the norm.
        let d = Vector3::from(direction);
        let big = d.amax();
        if !(big > T::c(0.0)) {
            return Err(Error::DegeneratePath {
                field: "direction",
                reason: "direction must be non-zero",
                index: None,
            });
        }
        let d = d / big;
        let n = math::sqrt(d.norm_squared());
        Ok(Line3 {
            start: Vector3::from(start),
            dir: d / n,
        })
    }

    /// The unit direction e.
    pub fn direction(&self) -> Vector3<T> {
        self.dir
    }
}

impl<T: Real> Path<3, T> for Line3<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<3, T> {
        PathPoint {
            p: self.start + self.dir * mu,
            d1: self.dir,
            d2: Vector3::zeros(),
            d3: Vector3::zeros(),
        }
    }
    #[inline]
    fn speed(&self, _mu: T) -> T {
        T::c(1.0)
    }
}
