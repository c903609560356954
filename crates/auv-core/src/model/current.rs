//! Ocean currents (SPEC §13): constant or sampled, in the inertial frame.
//!
//! # 2-D plants
//!
//! The plants' u, v stay the velocities **relative to the water**; the §1
//! kinetics are unchanged and the kinematics gain the current:
//!
//! ```text
//! ẋ = u cos ψ_B − v sin ψ_B + V_cx(t),   ẏ = u sin ψ_B + v cos ψ_B + V_cy(t)
//! ```
//!
//! Keeping the kinetics in relative velocity is exact for an irrotational,
//! constant current when the rigid-body Coriolis terms do not depend on the
//! linear velocity (Fossen 2011, Property 10.1), as in §1: with ν = ν_r + ν_c,
//! ν_c = R(ψ_B)ᵀ V_c, one has ν̇_c = −ω × ν_c, so m(ν̇ + ω × ν) = m(ν̇_r + ω × ν_r).
//! A slowly varying current (a [`VelocitySeries`]) is treated the same way:
//! its acceleration would add a Froude–Krylov force that the model ignores.
//! [`InCurrent`] wraps any 2-D plant this way; without a current a run uses
//! the bare plant (so every scenario without one is bit-identical).
//!
//! # Sampled currents
//!
//! [`VelocitySeries`] (feature `alloc`): velocities at sample times,
//! interpolated linearly, the first/last value held outside the range; its
//! slope is the current's acceleration (used by the 3-D plant, whose states
//! are ground-referenced: SPEC §13 and `disturbance`).

use super::Plant;
use crate::error::{finite, Error};
use crate::Real;
use nalgebra::SVector;

#[cfg(feature = "alloc")]
use alloc::vec::Vec;

/// Samples of K values at strictly increasing times, interpolated linearly
/// and held outside the range. Evaluation is a binary search and does not
/// allocate.
#[cfg(feature = "alloc")]
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Table<const K: usize, T: Real = f64> {
    t: Vec<T>,
    values: Vec<[T; K]>,
}

#[cfg(feature = "alloc")]
impl<const K: usize, T: Real> Table<K, T> {
    /// Validate and copy: `t` non-empty, finite, strictly increasing
    /// (`"disturbance.t"`); `values` one finite row per time (`field`,
    /// `rows` says what a row is).
    pub(crate) fn new(
        t: &[T],
        values: &[[T; K]],
        field: &'static str,
        rows: &'static str,
    ) -> Result<Self, Error> {
        if t.is_empty() {
            return Err(Error::BadLength {
                field: "disturbance.t",
                len: 0,
                allowed: "at least 1 sample",
            });
        }
        if values.len() != t.len() {
            return Err(Error::BadLength {
                field,
                len: values.len(),
                allowed: rows,
            });
        }
        for &ti in t {
            finite("disturbance.t", ti)?;
        }
        for w in t.windows(2) {
            if !(w[1] > w[0]) {
                return Err(Error::OutOfRange {
                    field: "disturbance.t",
                    value: w[1].to_f64(),
                    allowed: "strictly increasing sample times",
                });
            }
        }
        for &v in values.iter().flatten() {
            finite(field, v)?;
        }
        Ok(Table {
            t: t.to_vec(),
            values: values.to_vec(),
        })
    }

    pub(crate) fn times(&self) -> &[T] {
        &self.t
    }

    pub(crate) fn values(&self) -> &[[T; K]] {
        &self.values
    }

    /// The segment holding `t`: `None` outside the range (a NaN `t` is
    /// before it), else (i, s) with t = t_i + s (t_{i+1} − t_i), 0 < s < 1.
    #[inline]
    fn segment(&self, t: T) -> Option<(usize, T)> {
        let n = self.t.len();
        if !(t > self.t[0]) || t >= self.t[n - 1] {
            return None;
        }
        // t_0 < t < t_{n−1}: the segment [t_i, t_{i+1}] holding t.
        let i = self.t.partition_point(|&ti| ti <= t) - 1;
        let (t0, t1) = (self.t[i], self.t[i + 1]);
        Some((i, (t - t0) / (t1 - t0)))
    }

    /// The interpolated row at `t`.
    #[inline]
    pub(crate) fn eval(&self, t: T) -> [T; K] {
        match self.segment(t) {
            None if t >= self.t[self.t.len() - 1] => self.values[self.t.len() - 1],
            None => self.values[0],
            Some((i, s)) => {
                let (a, b) = (&self.values[i], &self.values[i + 1]);
                core::array::from_fn(|k| a[k] + s * (b[k] - a[k]))
            }
        }
    }

    /// The slope of the interpolant at `t` (0 outside the range; at a sample
    /// time, the slope of the segment that starts there).
    #[inline]
    pub(crate) fn slope(&self, t: T) -> [T; K] {
        let n = self.t.len();
        // The segment starting at or before t (a sample time opens its segment).
        if !(t >= self.t[0]) || t >= self.t[n - 1] {
            return [T::c(0.0); K];
        }
        let i = self.t.partition_point(|&ti| ti <= t) - 1;
        let h = self.t[i + 1] - self.t[i];
        let (a, b) = (&self.values[i], &self.values[i + 1]);
        core::array::from_fn(|k| (b[k] - a[k]) / h)
    }
}

/// An ocean current velocity given at sample times (inertial frame, m/s;
/// D = 2 in the plane, 3 in NED), linearly interpolated, held outside.
#[cfg(feature = "alloc")]
#[derive(Clone, Debug, PartialEq)]
pub struct VelocitySeries<const D: usize, T: Real = f64>(Table<D, T>);

#[cfg(feature = "alloc")]
impl<const D: usize, T: Real> VelocitySeries<D, T> {
    /// The series with sample times `t` (s; finite, strictly increasing, at
    /// least one: `"disturbance.t"`) and one finite velocity per time
    /// (`"disturbance.velocity"`).
    pub fn new(t: &[T], velocity: &[[T; D]]) -> Result<Self, Error> {
        Table::new(
            t,
            velocity,
            "disturbance.velocity",
            "one velocity per sample time",
        )
        .map(VelocitySeries)
    }

    /// Sample times, s.
    pub fn times(&self) -> &[T] {
        self.0.times()
    }

    /// Samples, one velocity per time.
    pub fn values(&self) -> &[[T; D]] {
        self.0.values()
    }

    /// V_c(t).
    #[inline]
    pub fn velocity(&self, t: T) -> [T; D] {
        self.0.eval(t)
    }

    /// dV_c/dt at `t` (the slope of the segment holding `t`; 0 outside).
    #[inline]
    pub fn acceleration(&self, t: T) -> [T; D] {
        self.0.slope(t)
    }
}

/// A current in the plane (inertial frame, m/s).
#[derive(Clone, Debug, PartialEq)]
pub enum Current2<T: Real = f64> {
    /// A constant current V_c = (V_cx, V_cy).
    Constant([T; 2]),
    /// A sampled current.
    #[cfg(feature = "alloc")]
    Series(VelocitySeries<2, T>),
}

impl<T: Real> Current2<T> {
    /// A constant current; finite components (`"disturbance.velocity"`).
    pub fn constant(velocity: [T; 2]) -> Result<Self, Error> {
        for v in velocity {
            finite("disturbance.velocity", v)?;
        }
        Ok(Current2::Constant(velocity))
    }

    /// V_c(t).
    #[inline]
    pub fn velocity(&self, t: T) -> [T; 2] {
        // Without `alloc` there is no series: a constant does not read t.
        #[cfg(not(feature = "alloc"))]
        let _ = t;
        match self {
            Current2::Constant(v) => *v,
            #[cfg(feature = "alloc")]
            Current2::Series(s) => s.velocity(t),
        }
    }
}

/// A 2-D plant in a current: the plant's kinetics on the water-relative
/// (u, v, r), its kinematics plus V_c(t) (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct InCurrent<P, T: Real = f64> {
    /// The plant in still water.
    pub plant: P,
    /// The current.
    pub current: Current2<T>,
}

impl<T: Real, P: Plant<6, T>> Plant<6, T> for InCurrent<P, T> {
    type Input = P::Input;

    #[inline]
    fn derivative(&self, t: T, x: &SVector<T, 6>, input: &P::Input) -> SVector<T, 6> {
        let mut d = self.plant.derivative(t, x, input);
        let v = self.current.velocity(t);
        d[0] += v[0];
        d[1] += v[1];
        d
    }

    #[inline]
    fn hold(&self, x: &mut SVector<T, 6>, input: &P::Input) {
        self.plant.hold(x, input);
    }
}

/// The ground velocity of a 2-D vehicle in the body axes: the
/// water-relative (u, v) plus R(ψ_B)ᵀ V_c, what a DVL in bottom-lock (or
/// GNSS at the surface) measures.
#[inline]
pub fn ground_velocity_body<T: Real>(psi_b: T, u: T, v: T, current: [T; 2]) -> (T, T) {
    let (s, c) = crate::math::sin_cos(psi_b);
    (
        u + c * current[0] + s * current[1],
        v - s * current[0] + c * current[1],
    )
}
