//! Straight line P(μ) = start + μ (cos h, sin h); μ is arc length from `start`.

use super::{Path, PathPoint};
use crate::error::{finite, Error};
use crate::math;
use crate::Real;
use nalgebra::Vector2;

/// Planar straight line through `start` with heading `heading` (rad, from
/// the x axis). The parameter μ is the arc length from `start`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line<T: Real = f64> {
    start: Vector2<T>,
    dir: Vector2<T>,
}

impl<T: Real> Line<T> {
    /// Line through `start` with heading `heading` (rad).
    pub fn new(start: [T; 2], heading: T) -> Result<Self, Error> {
        finite("start", start[0])?;
        finite("start", start[1])?;
        finite("heading", heading)?;
        let (s, c) = math::sin_cos(heading);
        Ok(Line {
            start: Vector2::new(start[0], start[1]),
            dir: Vector2::new(c, s),
        })
    }
}

impl<T: Real> Path<2, T> for Line<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<2, T> {
        PathPoint {
            p: self.start + self.dir * mu,
            d1: self.dir,
            d2: Vector2::zeros(),
            d3: Vector2::zeros(),
        }
    }
    #[inline]
    fn speed(&self, _mu: T) -> T {
        T::c(1.0)
    }
}
