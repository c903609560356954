//! The scalar of the core: `f64` (the host and Python default) or `f32`
//! (firmware on single-precision FPUs such as the Cortex-M4F, where every
//! `f64` operation is a soft-float call).
//!
//! One sealed trait, implemented for exactly these two types, so that no cargo
//! feature switches the precision: both are built and tested in one run.
//! Elementary functions (sin, cos, atan2, sqrt, tanh, …) come from nalgebra's
//! [`RealField`] (simba: `std` when enabled, `libm`
//! otherwise), so every formula is written once for both precisions and for
//! `no_std` targets — except sin, cos, sin_cos, tan and hypot in `f32`, which
//! are [`crate::f32math`]'s on every target (`libm`'s evaluate in `f64`,
//! soft-float calls on a single-precision FPU). Call them through
//! [`crate::math`].

use nalgebra::{ComplexField, RealField};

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

    /// sin x: `f64` nalgebra's (std or `libm`), `f32` [`crate::f32math`]
    /// (computed in `f32` only). Use [`crate::math::sin`].
    fn sin_r(self) -> Self;
    /// cos x (as [`Real::sin_r`]). Use [`crate::math::cos`].
    fn cos_r(self) -> Self;
    /// (sin x, cos x) (as [`Real::sin_r`]). Use [`crate::math::sin_cos`].
    fn sin_cos_r(self) -> (Self, Self);
    /// tan x (as [`Real::sin_r`]). Use [`crate::math::tan`].
    fn tan_r(self) -> Self;
    /// √(x² + y²) (as [`Real::sin_r`]). Use [`crate::math::hypot`].
    fn hypot_r(self, y: Self) -> Self;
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
        widen(self)
    }
    #[inline(always)]
    fn from_count(n: usize) -> Self {
        n as f32
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f32::is_nan(self)
    }
    #[inline(always)]
    fn sin_r(self) -> Self {
        crate::f32math::sin(self)
    }
    #[inline(always)]
    fn cos_r(self) -> Self {
        crate::f32math::cos(self)
    }
    #[inline(always)]
    fn sin_cos_r(self) -> (Self, Self) {
        crate::f32math::sin_cos(self)
    }
    #[inline(always)]
    fn tan_r(self) -> Self {
        crate::f32math::tan(self)
    }
    #[inline(always)]
    fn hypot_r(self, y: Self) -> Self {
        crate::f32math::hypot(self, y)
    }
}

/// `x as f64` by integer operations on the bits (exact; a NaN quieted, its
/// payload kept, as x86-64's and ARM's conversions do):
/// on a single-precision FPU the cast is a call to the soft-float helper
/// `__aeabi_f2d`, which an `f32` firmware image must not link (the error
/// payloads of the run-time failures are `f64`).
#[inline]
fn widen(x: f32) -> f64 {
    let b = x.to_bits();
    let sign = ((b >> 31) as u64) << 63;
    let exp = (b >> 23) & 0xff;
    let man = (b & 0x7f_ffff) as u64;
    let bits = if exp == 0xff {
        // ±∞ and NaN: all-ones exponent, the payload shifted to the top,
        // a NaN made quiet (as the hardware conversion does).
        let quiet = if man != 0 { 1 << 51 } else { 0 };
        sign | (0x7ff << 52) | (man << 29) | quiet
    } else if exp != 0 {
        sign | (((exp + 1023 - 127) as u64) << 52) | (man << 29)
    } else if man == 0 {
        sign
    } else {
        // Subnormal: x = man·2⁻¹⁴⁹, normal in f64.
        let shift = man.leading_zeros() - 40; // puts the leading 1 at bit 23
        let m = (man << shift) & 0x7f_ffff;
        let e = 1023 - 126 - shift as u64;
        sign | (e << 52) | (m << 29)
    };
    f64::from_bits(bits)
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
    #[inline(always)]
    fn sin_r(self) -> Self {
        ComplexField::sin(self)
    }
    #[inline(always)]
    fn cos_r(self) -> Self {
        ComplexField::cos(self)
    }
    #[inline(always)]
    fn sin_cos_r(self) -> (Self, Self) {
        ComplexField::sin_cos(self)
    }
    #[inline(always)]
    fn tan_r(self) -> Self {
        ComplexField::tan(self)
    }
    #[inline(always)]
    fn hypot_r(self, y: Self) -> Self {
        ComplexField::hypot(self, y)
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
        let (s, c) = crate::math::sin_cos(T::c(a));
        s * s + c * c
    }

    #[test]
    fn widening_is_the_cast() {
        let special = [
            0.0_f32,
            -0.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            f32::MIN_POSITIVE,
        ];
        let subnormals = (0..23).map(|k| f32::from_bits((1 << k) | 1));
        let sweep = (0..u32::MAX).step_by(65_537).map(f32::from_bits);
        for x in special.into_iter().chain(subnormals).chain(sweep) {
            for y in [x, -x] {
                assert_eq!(super::widen(y).to_bits(), (y as f64).to_bits(), "{y:e}");
            }
        }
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
