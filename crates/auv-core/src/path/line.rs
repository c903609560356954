//! Straight line P(μ) = start + μ (cos h, sin h); μ is arc length from `start`.

use super::{Path, PathPoint};
use crate::error::{finite, Error};
use crate::math;
use nalgebra::Vector2;

/// Planar straight line through `start` with heading `heading` (rad, from
/// the x axis). The parameter μ is the arc length from `start`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    start: Vector2<f64>,
    dir: Vector2<f64>,
}

impl Line {
    /// Line through `start` with heading `heading` (rad).
    pub fn new(start: [f64; 2], heading: f64) -> Result<Self, Error> {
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

impl Path<2> for Line {
    #[inline]
    fn point(&self, mu: f64) -> PathPoint<2> {
        PathPoint {
            p: self.start + self.dir * mu,
            d1: self.dir,
            d2: Vector2::zeros(),
            d3: Vector2::zeros(),
        }
    }
    #[inline]
    fn speed(&self, _mu: f64) -> f64 {
        1.0
    }
}
