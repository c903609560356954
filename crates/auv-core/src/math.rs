//! Scalar mathematics, generic over the core's [`Real`] scalar (`f32` or
//! `f64`), so every formula in the crate is written once for both precisions.
//!
//! The elementary functions are nalgebra's
//! [`ComplexField`](nalgebra::ComplexField) / [`RealField`](nalgebra::RealField)
//! methods (simba): with `std` they are the inherent `f32`/`f64` methods of
//! the standard library (so the `f64` results are bit for bit those of
//! `x.sin()` etc.), without `std` they come from `libm` (nalgebra's `libm`
//! feature, always enabled by this crate).

use crate::Real;

/// sin x.
#[inline(always)]
pub fn sin<T: Real>(x: T) -> T {
    x.sin()
}
/// cos x.
#[inline(always)]
pub fn cos<T: Real>(x: T) -> T {
    x.cos()
}
/// (sin x, cos x).
#[inline(always)]
pub fn sin_cos<T: Real>(x: T) -> (T, T) {
    x.sin_cos()
}
/// tan x.
#[inline(always)]
pub fn tan<T: Real>(x: T) -> T {
    x.tan()
}
/// atan x.
#[inline(always)]
pub fn atan<T: Real>(x: T) -> T {
    x.atan()
}
/// atan2(y, x).
#[inline(always)]
pub fn atan2<T: Real>(y: T, x: T) -> T {
    y.atan2(x)
}
/// √x.
#[inline(always)]
pub fn sqrt<T: Real>(x: T) -> T {
    x.sqrt()
}
/// √(x² + y²) without overflow.
#[inline(always)]
pub fn hypot<T: Real>(x: T, y: T) -> T {
    x.hypot(y)
}
/// tanh x.
#[inline(always)]
pub fn tanh<T: Real>(x: T) -> T {
    x.tanh()
}
/// eˣ.
#[inline(always)]
pub fn exp<T: Real>(x: T) -> T {
    x.exp()
}
/// xⁿ.
#[inline(always)]
pub fn powi<T: Real>(x: T, n: i32) -> T {
    x.powi(n)
}
/// ⌊x⌋.
#[inline(always)]
pub fn floor<T: Real>(x: T) -> T {
    x.floor()
}

/// sign(x) with sign(0) = 0 (the sign() of the sliding-mode and Z21 laws).
#[inline]
pub fn signum0<T: Real>(x: T) -> T {
    if x > T::zero() {
        T::one()
    } else if x < T::zero() {
        -T::one()
    } else {
        T::zero()
    }
}

/// Wrap an angle to (−π, π] (SPEC §0).
#[inline]
pub fn wrap_angle<T: Real>(a: T) -> T {
    let pi = T::pi();
    if a > -pi && a <= pi {
        return a;
    }
    let two_pi = T::two_pi();
    let w = a - two_pi * floor((a + pi) / two_pi);
    // `w` is in [−π, π); map −π to π so the interval is (−π, π].
    if w <= -pi {
        w + two_pi
    } else {
        w
    }
}

/// `x` limited to [lo, hi], NaN staying NaN: `f64::clamp` (the same result
/// for lo ≤ hi, which the constructors check) without its panic on bad
/// bounds, so that no panic path reaches a control tick (a firmware image
/// links none: tools/firmware counts them).
#[inline]
pub fn clamp<T: Real>(x: T, lo: T, hi: T) -> T {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// sech²(x) = 1 − tanh²(x), computed from tanh for accuracy at large |x|.
#[inline]
pub fn sech2<T: Real>(x: T) -> T {
    let t = tanh(x);
    T::one() - t * t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wrap_case<T: Real>(tol: f64) {
        let pi = T::pi();
        for k in -20..=20 {
            let a = T::c(0.37 * k as f64);
            let w = wrap_angle(a);
            assert!(w > -pi && w <= pi, "{a} -> {w}");
            assert!((sin(w) - sin(a)).abs() < T::c(tol) && (cos(w) - cos(a)).abs() < T::c(tol));
        }
        assert_eq!(wrap_angle(pi), pi);
        assert_eq!(wrap_angle(-pi), pi);
        assert!((wrap_angle(T::c(3.0) * pi) - pi).abs() < T::c(tol));
    }

    /// |a| ≤ 7.4: one wrap subtracts 2π (error ≈ 2π·ε), sin/cos then differ by
    /// a few ε·|a|; 1e-12 in f64 (ε = 2.2e-16, ≈ 600 ε) scales to 600 ε = 7e-5
    /// in f32 (ε = 1.2e-7).
    #[test]
    fn wrap_is_in_half_open_interval() {
        wrap_case::<f64>(1e-12);
        wrap_case::<f32>(600.0 * f32::EPSILON as f64);
    }

    /// 2π in simba is the correctly rounded constant: the wrap uses it in both precisions.
    #[test]
    fn two_pi_is_twice_pi() {
        assert_eq!(
            <f64 as nalgebra::RealField>::two_pi(),
            2.0 * core::f64::consts::PI
        );
        assert_eq!(
            <f32 as nalgebra::RealField>::two_pi(),
            2.0 * core::f32::consts::PI
        );
    }

    #[test]
    fn clamp_is_f64_clamp_for_ordered_bounds() {
        for x in [
            -3.0,
            -1.0,
            -0.5,
            0.0,
            0.5,
            1.0,
            3.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(clamp(x, -1.0, 1.0), x.clamp(-1.0, 1.0));
            assert_eq!(clamp(x, 0.5, 0.5), x.clamp(0.5, 0.5));
        }
        assert!(clamp(f64::NAN, -1.0, 1.0).is_nan());
        assert_eq!(clamp(2.5_f32, -1.0, 1.0), 1.0);
        assert!(clamp(f32::NAN, -1.0, 1.0).is_nan());
    }
}
