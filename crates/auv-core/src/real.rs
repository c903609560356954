//! The scalar of the core: `f64` (the host and Python default) or `f32`
//! (firmware on single-precision FPUs such as the Cortex-M4F, where every
//! `f64` operation is a soft-float call).
//!
//! One sealed trait, implemented for exactly these two types, so that no cargo
//! feature switches the precision: both are built and tested in one run.
//! Elementary functions (sin, cos, atan2, sqrt, tanh, …) come from nalgebra's
//! [`RealField`] (simba: `std` when enabled, `libm`
//! otherwise), so every formula is written once for both precisions and for
//! `no_std` targets.

use nalgebra::RealField;

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A floating-point scalar of the core: `f32` or `f64`.
pub trait Real:
    RealField
    + Copy
    + Default
    + PartialOrd
    + core::fmt::Debug
    + core::fmt::Display
    + sealed::Sealed
    + 'static
{
    /// Machine epsilon of the type.
    const EPSILON: Self;
    /// Largest finite value of the type.
    const MAX: Self;
    /// Not a number.
    const NAN: Self;
    /// Positive infinity.
    const INFINITY: Self;

    /// A constant written as an `f64` literal, rounded to the nearest `Self`.
    fn c(x: f64) -> Self;

    /// The value as `f64` (exact for both types).
    fn to_f64(self) -> f64;

    /// An integer count (a tick or sub-step index, a polynomial power) as a
    /// scalar, rounded to the nearest `Self` (exact below 2²⁴ in `f32`).
    fn from_count(n: usize) -> Self;

    /// Whether the value is NaN.
    fn is_nan(self) -> bool;
}

impl Real for f32 {
    const EPSILON: Self = f32::EPSILON;
    const MAX: Self = f32::MAX;
    const NAN: Self = f32::NAN;
    const INFINITY: Self = f32::INFINITY;
    #[inline(always)]
    fn c(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn from_count(n: usize) -> Self {
        n as f32
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f32::is_nan(self)
    }
}

impl Real for f64 {
    const EPSILON: Self = f64::EPSILON;
    const MAX: Self = f64::MAX;
    const NAN: Self = f64::NAN;
    const INFINITY: Self = f64::INFINITY;
    #[inline(always)]
    fn c(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn from_count(n: usize) -> Self {
        n as f64
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }
}

/// A scalar converted to the other precision (through `f64`: exact when
/// widening, correctly rounded when narrowing; the identity for `f64 → f64`).
#[inline(always)]
pub fn cast<T: Real, U: Real>(x: T) -> U {
    U::c(x.to_f64())
}

/// Element-wise [`cast`] of an array.
#[inline]
pub fn cast_array<T: Real, U: Real, const N: usize>(a: [T; N]) -> [U; N] {
    a.map(cast)
}

#[cfg(test)]
mod tests {
    use super::Real;

    fn unit_circle<T: Real>(a: f64) -> T {
        let (s, c) = T::c(a).sin_cos();
        s * s + c * c
    }

    #[test]
    fn both_precisions_share_one_formula() {
        for k in -8..=8 {
            let a = 0.41 * k as f64;
            assert!((unit_circle::<f64>(a) - 1.0).abs() <= 4.0 * f64::EPSILON);
            assert!((unit_circle::<f32>(a) - 1.0).abs() <= 4.0 * f32::EPSILON);
        }
        assert_eq!(<f32 as Real>::c(0.1), 0.1_f32);
        assert_eq!(Real::to_f64(0.5_f32), 0.5);
    }
}
