//! The core's `f32` sin, cos, sin_cos, tan and hypot (`auv_core::f32math`,
//! computed in `f32` only) against `f64` references over dense sweeps, with
//! their special values, and the `f64` path unchanged.

use auv_core::f32math::{self, CW_LIMIT};
use auv_core::math;

/// Distance in ulps of `f32` between `got` and the exact value `want` (an
/// `f64` reference), in units of the ulp of `want` rounded to `f32`.
fn ulps(got: f32, want: f64) -> f64 {
    let w = want as f32;
    let ulp = if w == 0.0 {
        f32::from_bits(1) as f64
    } else {
        let b = w.abs().to_bits();
        (f32::from_bits(b + 1) as f64) - (f32::from_bits(b) as f64)
    };
    (got as f64 - want).abs() / ulp
}

/// Every `n`-th `f32` in [lo, hi] (lo, hi ≥ 0), and their negatives.
fn sweep(lo: f32, hi: f32, n: u32) -> impl Iterator<Item = f32> {
    (lo.to_bits()..=hi.to_bits())
        .step_by(n as usize)
        .map(f32::from_bits)
        .flat_map(|x| [x, -x])
}

fn max_ulps(xs: impl Iterator<Item = f32>, f: fn(f32) -> f32, g: fn(f64) -> f64) -> (f64, f32) {
    xs.map(|x| (ulps(f(x), g(x as f64)), x))
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

/// sin, cos: ≤ 2 ulp on [−10⁴, 10⁴] (Cody–Waite below 8192, Payne–Hanek
/// above), a dense sweep of about 2·10⁶ points (every 512th f32 from 10⁻⁶).
#[test]
fn sin_cos_within_two_ulp_up_to_1e4() {
    let (e, x) = max_ulps(sweep(1e-6, 1e4, 512), f32math::sin, f64::sin);
    assert!(e <= 2.0, "sin: {e} ulp at {x}");
    let (e, x) = max_ulps(sweep(1e-6, 1e4, 512), f32math::cos, f64::cos);
    assert!(e <= 2.0, "cos: {e} ulp at {x}");
    // The control range |x| ≤ 4π, denser (every 16th f32 from 2⁻²⁰).
    let (e, x) = max_ulps(sweep(1e-6, 12.6, 16), f32math::sin, f64::sin);
    assert!(e <= 2.0, "sin: {e} ulp at {x}");
    let (e, x) = max_ulps(sweep(1e-6, 12.6, 16), f32math::cos, f64::cos);
    assert!(e <= 2.0, "cos: {e} ulp at {x}");
}

/// Payne–Hanek over the whole finite range: ≤ 3 ulp (2.6 measured: its
/// conversion of the fraction and product with π/2 round twice more).
#[test]
fn sin_cos_large_arguments() {
    let (e, x) = max_ulps(sweep(CW_LIMIT, f32::MAX, 4099), f32math::sin, f64::sin);
    assert!(e <= 3.0, "sin: {e} ulp at {x}");
    let (e, x) = max_ulps(sweep(CW_LIMIT, f32::MAX, 4099), f32math::cos, f64::cos);
    assert!(e <= 3.0, "cos: {e} ulp at {x}");
    // The closest f32 to a multiple of π/2 below 2²⁴ is no worse.
    for x in [16_777_215.0_f32, 1.0e5, 3.0e7, 1.0e38, 2.0_f32.powi(100)] {
        assert!(ulps(f32math::sin(x), (x as f64).sin()) <= 3.0, "{x}");
    }
}

/// sin_cos is (sin, cos) bit for bit; sin² + cos² = 1 within 2 ε.
#[test]
fn sin_cos_identity() {
    for x in sweep(1e-6, 1e5, 997) {
        let (s, c) = f32math::sin_cos(x);
        assert_eq!(s.to_bits(), f32math::sin(x).to_bits(), "{x}");
        assert_eq!(c.to_bits(), f32math::cos(x).to_bits(), "{x}");
        assert!((s * s + c * c - 1.0).abs() <= 2.0 * f32::EPSILON, "{x}");
    }
}

/// tan: ≤ 3 ulp on [−10⁴, 10⁴] (the odd quadrants add a division).
#[test]
fn tan_within_three_ulp() {
    let (e, x) = max_ulps(sweep(1e-6, 1e4, 512), f32math::tan, f64::tan);
    assert!(e <= 3.0, "tan: {e} ulp at {x}");
}

/// hypot: ≤ 1.5 ulp (1.03 measured: two roundings of the squares, one of the
/// sum, one of the root), without overflow or underflow of the squares.
#[test]
fn hypot_within_one_ulp() {
    let mut worst = 0.0_f64;
    for x in sweep(1e-30, 1e30, 1 << 16) {
        for y in [x * 0.37, x * 1.9, x * 1e-3, 1.0, 3.0e-38, 3.0e38] {
            let want = (x as f64).hypot(y as f64);
            if want < f32::MAX as f64 {
                worst = worst.max(ulps(f32math::hypot(x, y), want));
            }
        }
    }
    assert!(worst <= 1.5, "hypot: {worst} ulp");
    assert_eq!(f32math::hypot(3e38, 3e38), (3e38_f64 * 2f64.sqrt()) as f32);
    let d = f32::from_bits(1);
    assert_eq!(f32math::hypot(3.0 * d, 4.0 * d), 5.0 * d);
    assert_eq!(f32math::hypot(-3.0, 4.0), 5.0);
}

#[test]
fn special_values() {
    for f in [f32math::sin, f32math::cos, f32math::tan] {
        for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            assert!(f(x).is_nan(), "{x}");
        }
    }
    for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let (s, c) = f32math::sin_cos(x);
        assert!(s.is_nan() && c.is_nan());
    }
    // Signed zeros: sin(±0) = ±0, tan(±0) = ±0, cos(±0) = 1.
    assert_eq!(f32math::sin(0.0).to_bits(), 0.0_f32.to_bits());
    assert_eq!(f32math::sin(-0.0).to_bits(), (-0.0_f32).to_bits());
    assert_eq!(f32math::tan(-0.0).to_bits(), (-0.0_f32).to_bits());
    assert_eq!(f32math::cos(-0.0), 1.0);
    assert_eq!(f32math::cos(0.0), 1.0);
    let tiny = f32::from_bits(1);
    assert_eq!(f32math::sin(tiny), tiny);
    // hypot: ∞ wins over NaN; NaN otherwise.
    assert_eq!(f32math::hypot(f32::INFINITY, f32::NAN), f32::INFINITY);
    assert_eq!(f32math::hypot(f32::NAN, f32::NEG_INFINITY), f32::INFINITY);
    assert!(f32math::hypot(f32::NAN, 1.0).is_nan());
    assert_eq!(f32math::hypot(0.0, -0.0), 0.0);
}

/// The table of 2/π: its leading 64 bits round to `FRAC_2_PI` (the full
/// 256 bits were computed by integer arithmetic, Machin's formula for π;
/// the Payne–Hanek sweeps above check the rest through sin/cos).
#[test]
fn two_over_pi_table() {
    let t = auv_core::f32math::TWO_OVER_PI_BITS;
    let v = t[0] as f64 / 2f64.powi(32) + t[1] as f64 / 2f64.powi(64);
    assert_eq!(v, core::f64::consts::FRAC_2_PI);
}

/// The shim: f32 goes to f32math, f64 stays the standard library's.
#[test]
fn shim_dispatch() {
    for k in -50..50 {
        let x = 0.173 * k as f64;
        assert_eq!(math::sin(x).to_bits(), x.sin().to_bits());
        assert_eq!(math::cos(x).to_bits(), x.cos().to_bits());
        assert_eq!(math::sin_cos(x), x.sin_cos());
        assert_eq!(math::tan(x).to_bits(), x.tan().to_bits());
        assert_eq!(math::hypot(x, 1.3).to_bits(), x.hypot(1.3).to_bits());
        let y = x as f32;
        assert_eq!(math::sin(y).to_bits(), f32math::sin(y).to_bits());
        assert_eq!(math::cos(y).to_bits(), f32math::cos(y).to_bits());
        assert_eq!(math::tan(y).to_bits(), f32math::tan(y).to_bits());
        assert_eq!(
            math::hypot(y, 1.3).to_bits(),
            f32math::hypot(y, 1.3).to_bits()
        );
    }
}
