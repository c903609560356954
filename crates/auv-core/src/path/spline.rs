//! STUB — replaced by the real waypoint spline.
use super::{Path, PathPoint};
use crate::error::Error;
use nalgebra::SVector;
#[derive(Clone, Debug, PartialEq)]
pub struct Spline<const D: usize> {
    p0: SVector<f64, D>,
}
pub type Spline2 = Spline<2>;
pub type Spline3 = Spline<3>;
impl<const D: usize> Spline<D> {
    pub fn new(points: &[[f64; D]]) -> Result<Self, Error> {
        Ok(Spline {
            p0: SVector::from(points[0]),
        })
    }
    pub fn knots(&self) -> &[f64] {
        &[]
    }
}
impl<const D: usize> Path<D> for Spline<D> {
    fn point(&self, _mu: f64) -> PathPoint<D> {
        PathPoint {
            p: self.p0,
            d1: SVector::zeros(),
            d2: SVector::zeros(),
            d3: SVector::zeros(),
        }
    }
}
