//! Single-precision elementary functions computed in `f32` only.
//!
//! `libm`'s `sinf`, `cosf`, `sincosf`, `tanf` and `hypotf` evaluate in `f64`
//! internally; on a single-precision FPU (Cortex-M4F) every such `f64`
//! operation is a soft-float call (`__aeabi_d*`), which doubled the cost of
//! an `f32` control tick there. These versions stay in `f32` (and integer
//! arithmetic for very large arguments), so an `f32` build links no
//! soft-double helper. The core uses them for `f32` on every target, host
//! included, so that host and target `f32` runs stay bit for bit identical.
//!
//! **Argument reduction** x = k·π/2 + r, |r| ≤ π/4 (plus rounding):
//! * |x| ≤ π/4: r = x, no reduction;
//! * |x| ≤ [`CW_LIMIT`] (= 8192): Cody–Waite with π/2 split into three `f32`
//!   parts, the first two with trailing zero bits so that k·P₁ and k·P₂ are
//!   exact for |k| < 2¹³ (k ≤ 8192·2/π ≈ 5215): the split of Cephes
//!   (S. L. Moshier, Cephes Math Library, `sinf.c`: DP1, DP2, DP3, there for
//!   π/4, here doubled for π/2), whose reduction is lossless below 8192;
//! * beyond (and for the infinities' NaN): Payne–Hanek in integer arithmetic,
//!   x·2/π mod 4 from 96 bits of 2/π aligned with the exponent of x (the
//!   bits of 2/π are exact: `0xA2F9836E 4E441529 …`, checked by a test
//!   against an integer Machin-formula computation); slower, exact to far
//!   below an `f32` ulp for every finite `f32` (the final conversion and
//!   product with π/2 add ≤ 1 ulp: sin/cos ≤ 3 ulp there, 2.6 measured).
//!
//! **Polynomials** on [−π/4, π/4]: the minimax polynomials of Cephes
//! `sinf.c` (sin: x + x³(s₁ + s₂x² + s₃x⁴), cos: 1 − x²/2 + x⁴(c₁ + c₂x² +
//! c₃x⁴)) and `tanf.c` (x + x³·P(x²), P of degree 5), whose coefficients are
//! quoted below. The accuracy measured by the tests against `f64`: see
//! `tests/f32_elementary.rs`.
//!
//! **hypot**: √(a² + b²) with exact power-of-two scaling of large and small
//! arguments (no overflow or underflow of the squares), ≤ 1.5 ulp
//! (measured 1.03).
//!
//! Every function evaluates in a fixed order without fused multiply–add, so
//! the result is the same on every IEEE `f32` implementation.

// The coefficients are quoted with the digits their source prints (each
// literal rounds to the f32 the source meant).
#![allow(clippy::excessive_precision)]

use nalgebra::ComplexField;

/// √x: correctly rounded in every implementation (IEEE 754), so `std`'s
/// `sqrtf` and `libm`'s give the same bits.
#[inline(always)]
fn sqrt(x: f32) -> f32 {
    ComplexField::sqrt(x)
}

/// Largest |x| reduced by Cody–Waite (beyond: Payne–Hanek).
pub const CW_LIMIT: f32 = 8192.0;

// π/2 = P1 + P2 + P3 (Cephes DP1, DP2, DP3 for π/4, doubled). P1 has 8
// significant bits, P2 11, so k·P1 and k·P2 are exact for |k| < 2¹³.
const P1: f32 = 1.570_312_5;
const P2: f32 = 4.837_512_969_970_703_125e-4;
const P3: f32 = 7.549_789_954_891_882e-8;
const TWO_OVER_PI: f32 = 0.636_619_772_367_581_3;
const FRAC_PI_4: f32 = core::f32::consts::FRAC_PI_4;

// Cephes sinf.c: sin x ≈ x + x·z·((S1·z + S2)·z + S3), z = x², |x| ≤ π/4.
const S1: f32 = -1.951_529_589_1e-4;
const S2: f32 = 8.332_160_873_6e-3;
const S3: f32 = -1.666_665_461_1e-1;
// Cephes sinf.c: cos x ≈ 1 − z/2 + z²·((C1·z + C2)·z + C3).
const C1: f32 = 2.443_315_711_809_948e-5;
const C2: f32 = -1.388_731_625_493_765e-3;
const C3: f32 = 4.166_664_568_298_827e-2;
// Cephes tanf.c: tan x ≈ x + x·z·P(z), |x| ≤ π/4.
const T: [f32; 6] = [
    9.385_401_855_43e-3,
    3.119_922_326_97e-3,
    2.443_013_545_25e-2,
    5.341_128_070_05e-2,
    1.333_879_940_85e-1,
    3.333_315_685_48e-1,
];

/// 2/π in binary, 32 bits a word, most significant first (256 bits).
pub const TWO_OVER_PI_BITS: [u32; 8] = [
    0xA2F9_836E,
    0x4E44_1529,
    0xFC27_57D1,
    0xF534_DDC0,
    0xDB62_9599,
    0x3C43_9041,
    0xFE51_63AB,
    0xDEBB_C561,
];

/// 2⁻¹²: below it the polynomials' corrections are under half an ulp.
const TINY: f32 = f32::from_bits((127 - 12) << 23);

#[inline(always)]
fn sin_poly(x: f32) -> f32 {
    if x.abs() < TINY {
        return x;
    }
    let z = x * x;
    x + x * z * ((S1 * z + S2) * z + S3)
}

#[inline(always)]
fn cos_poly(x: f32) -> f32 {
    let z = x * x;
    1.0 - 0.5 * z + z * z * ((C1 * z + C2) * z + C3)
}

#[inline(always)]
fn tan_poly(x: f32) -> f32 {
    if x.abs() < TINY {
        return x;
    }
    let z = x * x;
    let p = ((((T[0] * z + T[1]) * z + T[2]) * z + T[3]) * z + T[4]) * z + T[5];
    x + x * z * p
}

/// x = k·π/2 + r: (k mod 4, r), |r| ≤ π/4 (a little more after rounding).
/// `x` must be finite.
#[inline]
fn reduce(x: f32) -> (u32, f32) {
    let a = x.abs();
    if a < TINY {
        // sin x = tan x = x, cos x = 1 to f32 precision (x²/3 < 2⁻²⁴·…):
        // keeps the sign of a zero, which x + x·z·p would lose.
        return (0, x);
    }
    if a <= FRAC_PI_4 {
        return (0, x);
    }
    if a <= CW_LIMIT {
        let kf = x * TWO_OVER_PI;
        // Round to nearest (ties away); `as` truncates toward zero.
        let k = if kf >= 0.0 {
            (kf + 0.5) as i32
        } else {
            (kf - 0.5) as i32
        };
        let kf = k as f32;
        let r = ((x - kf * P1) - kf * P2) - kf * P3;
        return ((k & 3) as u32, r);
    }
    payne_hanek(x)
}

/// The 96 bits b_s … b_{s+95} of 2/π = Σ bᵢ 2⁻ⁱ (bᵢ = 0 for i ≤ 0).
fn two_over_pi_window(s: i32) -> u128 {
    // Virtual words: four zero words (bits of index ≤ 0), then the table.
    let word = |j: i32| -> u128 {
        let j = j - 4;
        if j < 0 || j as usize >= TWO_OVER_PI_BITS.len() {
            0
        } else {
            TWO_OVER_PI_BITS[j as usize] as u128
        }
    };
    let p0 = s - 1 + 128; // 0-based bit position of b_s in the virtual words
    let (w, off) = (p0 / 32, (p0 % 32) as u32);
    let acc = (word(w) << 96) | (word(w + 1) << 64) | (word(w + 2) << 32) | word(w + 3);
    (acc << off) >> 32
}

/// Payne–Hanek reduction of a finite `x` with |x| > π/4, in integer
/// arithmetic: x = m·2ᵉ (m the 24-bit significand), x·2/π mod 4 =
/// m·W·2⁻⁹⁴ mod 4 with W the 96 bits b_{e−1} … b_{e+94} of 2/π (the earlier
/// bits contribute multiples of 4, the later ones less than 2⁻⁷⁰).
fn payne_hanek(x: f32) -> (u32, f32) {
    let bits = x.to_bits();
    let e = ((bits >> 23) & 0xff) as i32 - 127 - 23;
    let m = ((bits & 0x7f_ffff) | 0x80_0000) as u128;
    let w = two_over_pi_window(e - 1);
    let p = (m * w) & ((1u128 << 96) - 1);
    let mut q = (p >> 94) as u32 & 3;
    let mut f = p & ((1u128 << 94) - 1); // fraction · 2⁹⁴
    let neg = f >= 1u128 << 93;
    if neg {
        q = (q + 1) & 3;
        f = (1u128 << 94) - f;
    }
    if f == 0 {
        return (q, 0.0);
    }
    let lz = f.leading_zeros();
    let top = ((f << lz) >> 96) as u32; // leading 32 bits, top bit set
                                        // f·2⁻⁹⁴ = top·2^(2 − lz); 2 − lz ≥ −125, a normal power of two.
    let scale = f32::from_bits(((2 - lz as i32 + 127) as u32) << 23);
    let frac = top as f32 * scale;
    // r = frac·π/2 with π/2 in two parts.
    let r = frac * P1 + frac * (P2 + P3);
    let r = if x < 0.0 { -r } else { r };
    let r = if neg { -r } else { r };
    let q = if x < 0.0 { (4 - q) & 3 } else { q };
    (q, r)
}

/// sin x in `f32` (NaN for non-finite x).
#[inline]
pub fn sin(x: f32) -> f32 {
    if !x.is_finite() {
        return f32::NAN;
    }
    let (q, r) = reduce(x);
    match q {
        0 => sin_poly(r),
        1 => cos_poly(r),
        2 => -sin_poly(r),
        _ => -cos_poly(r),
    }
}

/// cos x in `f32` (NaN for non-finite x).
#[inline]
pub fn cos(x: f32) -> f32 {
    if !x.is_finite() {
        return f32::NAN;
    }
    let (q, r) = reduce(x);
    match q {
        0 => cos_poly(r),
        1 => -sin_poly(r),
        2 => -cos_poly(r),
        _ => sin_poly(r),
    }
}

/// (sin x, cos x) in `f32` from one reduction; each bit for bit equal to
/// [`sin`] and [`cos`].
#[inline]
pub fn sin_cos(x: f32) -> (f32, f32) {
    if !x.is_finite() {
        return (f32::NAN, f32::NAN);
    }
    let (q, r) = reduce(x);
    let (s, c) = (sin_poly(r), cos_poly(r));
    match q {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// tan x in `f32` (NaN for non-finite x): tan r, or −1/tan r in odd quadrants.
#[inline]
pub fn tan(x: f32) -> f32 {
    if !x.is_finite() {
        return f32::NAN;
    }
    let (q, r) = reduce(x);
    let t = tan_poly(r);
    if q & 1 == 0 {
        t
    } else {
        -1.0 / t
    }
}

/// √(x² + y²) in `f32` without overflow or underflow of the squares:
/// ∞ if either is infinite (even with a NaN), NaN if either is NaN.
#[inline]
pub fn hypot(x: f32, y: f32) -> f32 {
    let (a, b) = (x.abs(), y.abs());
    if a == f32::INFINITY || b == f32::INFINITY {
        return f32::INFINITY;
    }
    if a.is_nan() || b.is_nan() {
        return a + b;
    }
    let (a, b) = if a >= b { (a, b) } else { (b, a) };
    // Powers of two: the scaling is exact.
    const BIG: f32 = f32::from_bits((127 + 60) << 23); // 2⁶⁰
    const SMALL: f32 = f32::from_bits((127 - 60) << 23); // 2⁻⁶⁰
    const UP: f32 = f32::from_bits((127 + 70) << 23); // 2⁷⁰
    const DOWN: f32 = f32::from_bits((127 - 70) << 23); // 2⁻⁷⁰
    if a > BIG {
        let (a, b) = (a * DOWN, b * DOWN);
        sqrt(a * a + b * b) * UP
    } else if a < SMALL {
        // Subnormal a·2⁹⁰ ≥ 2⁻⁵⁹: its square is normal.
        const UP_SUB: f32 = f32::from_bits((127 + 90) << 23); // 2⁹⁰
        const DOWN_SUB: f32 = f32::from_bits((127 - 90) << 23); // 2⁻⁹⁰
        let (a, b) = (a * UP_SUB, b * UP_SUB);
        sqrt(a * a + b * b) * DOWN_SUB
    } else {
        sqrt(a * a + b * b)
    }
}
