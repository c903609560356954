//! Straight legs between 3-D waypoints (MSS's waypoint missions, `ALOS3D.m`),
//! parametrised by arc length.
//!
//! With waypoints w_0 … w_{n−1}, leg lengths L_k = |w_{k+1} − w_k| and the
//! cumulative arc length S_0 = 0, S_{k+1} = S_k + L_k, the path is
//!
//! ```text
//! P(ϖ) = w_k + (ϖ − S_k) t_k,   t_k = (w_{k+1} − w_k)/L_k,   S_k ≤ ϖ < S_{k+1}
//! P′ = t_k (|P′| = 1),  P″ = P‴ = 0   (c1 = c2 = 0 on every leg)
//! ```
//!
//! continuous in P, with the tangent switching at each waypoint (a waypoint
//! belongs to the leg it starts). Before w_0 the first leg is extended
//! backwards and after w_{n−1} the last one forwards (MSS: "continue with the
//! last bearing and depth").
//!
//! Leg switching. A virtual target ϖ advanced along the path (SPEC §8, §12)
//! moves on to leg k + 1 when it passes S_{k+1}, i.e. when the along-track
//! distance passes the leg's end. MSS switches earlier, when the vehicle is
//! inside the circle (sphere) of radius R_switch around the next waypoint:
//! [`Path::switch_leg`] gives that jump ϖ → S_{k+1} for a vehicle at p with
//! |p − w_{k+1}| < R_switch (strict, as MSS; R_switch = 0 never jumps). The
//! last waypoint does not switch: beyond it the path is the same line.
//!
//! The tangent is discontinuous at the waypoints, so a polyline is for
//! guidance laws that only need the tangent on a leg (LOS); the
//! Serret–Frenet guidance of Z21 needs continuous c1, c2 and follows the
//! [`Spline3`](super::Spline3) through the same waypoints instead.

use super::{Path, PathPoint};
use crate::error::Error;
use crate::math;
use crate::Real;
use alloc::vec::Vec;
use nalgebra::{SVector, Vector3};

const FIELD: &str = "points";

/// Straight legs through 3-D waypoints with MSS's switching radius.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline3<T: Real = f64> {
    points: Vec<Vector3<T>>,
    /// S_k, the arc length at each waypoint (S_0 = 0).
    knots: Vec<T>,
    /// t_k, the unit tangent of each leg.
    tangents: Vec<Vector3<T>>,
    switch_radius: T,
}

impl<T: Real> Polyline3<T> {
    /// The legs through `points` (at least two, finite, no two consecutive
    /// ones equal, no vertical leg) with switching radius `switch_radius`, m.
    ///
    /// Errors: [`Error::BadLength`] (`"points"`) for fewer than two
    /// waypoints, [`Error::NotFinite`] (`"points"`, `"switch_radius"`),
    /// [`Error::DegeneratePath`] (`"points"`, `index` = the second waypoint
    /// of the leg) for a zero-length leg or a vertical one (the path frame's
    /// heading ψ_p is undefined there), [`Error::OutOfRange`]
    /// (`"switch_radius"`) unless 0 ≤ R_switch < the shortest leg (MSS's
    /// feasibility condition), or when coordinate differences overflow.
    pub fn new(points: &[[T; 3]], switch_radius: T) -> Result<Self, Error> {
        let n = points.len();
        if n < 2 {
            return Err(Error::BadLength {
                field: FIELD,
                len: n,
                allowed: "at least 2 waypoints",
            });
        }
        if points.iter().flatten().any(|v| !v.is_finite()) {
            return Err(Error::NotFinite { field: FIELD });
        }
        if !switch_radius.is_finite() {
            return Err(Error::NotFinite {
                field: "switch_radius",
            });
        }
        let pts: Vec<Vector3<T>> = points.iter().map(|p| Vector3::from(*p)).collect();
        let mut knots = Vec::with_capacity(n);
        let mut tangents = Vec::with_capacity(n - 1);
        knots.push(T::zero());
        let mut shortest = T::INFINITY;
        for i in 1..n {
            let d = pts[i] - pts[i - 1];
            let len = math::sqrt(d.norm_squared());
            if !len.is_finite() {
                return Err(Error::OutOfRange {
                    field: FIELD,
                    value: f64::INFINITY,
                    allowed: "waypoints whose differences are finite",
                });
            }
            if !(len > T::zero()) {
                return Err(Error::DegeneratePath {
                    field: FIELD,
                    reason: "two consecutive waypoints coincide",
                    index: Some(i),
                });
            }
            let t = d / len;
            // The frame of SPEC §8 needs a horizontal component (Frame3::from_point).
            if !(math::hypot(t[0], t[1]) > T::c(1e-9)) {
                return Err(Error::DegeneratePath {
                    field: FIELD,
                    reason: "a vertical leg (the path heading is undefined)",
                    index: Some(i),
                });
            }
            shortest = shortest.min(len);
            knots.push(knots[i - 1] + len);
            tangents.push(t);
        }
        if !(switch_radius >= T::zero() && switch_radius < shortest) {
            return Err(Error::OutOfRange {
                field: "switch_radius",
                value: switch_radius.to_f64(),
                allowed: "[0, the shortest leg's length)",
            });
        }
        Ok(Polyline3 {
            points: pts,
            knots,
            tangents,
            switch_radius,
        })
    }

    /// The waypoints.
    pub fn points(&self) -> &[Vector3<T>] {
        &self.points
    }
    /// S_k, the arc length ϖ at each waypoint.
    pub fn knots(&self) -> &[T] {
        &self.knots
    }
    /// R_switch, m.
    pub fn switch_radius(&self) -> T {
        self.switch_radius
    }

    /// The leg k of ϖ: S_k ≤ ϖ < S_{k+1}, the first leg before w_0, the
    /// last from S_{n−2} on (NaN: the first leg).
    #[inline]
    pub fn leg(&self, varpi: T) -> usize {
        let legs = self.tangents.len();
        // Number of knots ≤ ϖ, minus one: the last waypoint at or before ϖ.
        let at_or_before = self.knots.partition_point(|&s| s <= varpi);
        at_or_before.saturating_sub(1).min(legs - 1)
    }
}

impl<T: Real> Path<3, T> for Polyline3<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<3, T> {
        let k = self.leg(mu);
        let t = self.tangents[k];
        PathPoint {
            p: self.points[k] + t * (mu - self.knots[k]),
            d1: t,
            d2: Vector3::zeros(),
            d3: Vector3::zeros(),
        }
    }
    #[inline]
    fn speed(&self, _mu: T) -> T {
        T::one()
    }
    /// ϖ → S_{k+1} when the vehicle at `p` is within R_switch of w_{k+1},
    /// the end of ϖ's leg k, unless w_{k+1} is the last waypoint.
    #[inline]
    fn switch_leg(&self, mu: T, p: &SVector<T, 3>) -> Option<T> {
        let next = self.leg(mu) + 1;
        if next + 1 < self.points.len()
            && math::sqrt((p - self.points[next]).norm_squared()) < self.switch_radius
        {
            Some(self.knots[next])
        } else {
            None
        }
    }
}
