//! Polynomial path x(μ) = Σ aᵢ μⁱ, y(μ) = Σ bᵢ μⁱ (LS07/LJ08 Table I).
//! μ is the polynomial's own parameter.

use super::{Path, PathPoint};
use crate::error::{finite, Error};
use crate::Real;
use nalgebra::Vector2;

/// Largest number of coefficients per coordinate (degree ≤ 15). A fixed
/// capacity keeps the type `Copy`, heap-free and usable without `alloc`.
pub const MAX_COEFFS: usize = 16;

/// Planar polynomial path of degree < [`MAX_COEFFS`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polynomial<T: Real = f64> {
    a: [T; MAX_COEFFS],
    b: [T; MAX_COEFFS],
    /// Number of stored coefficients (the longer of the two lists).
    n: usize,
}

impl<T: Real> Polynomial<T> {
    /// The path with coefficients `x = [a0, a1, …]`, `y = [b0, b1, …]`
    /// (lowest power first; the lists may differ in length).
    ///
    /// Rejected: empty or too long lists, non-finite coefficients, and a
    /// constant polynomial (P′ ≡ 0). A polynomial whose P′ vanishes at some
    /// isolated μ is accepted; controllers check |P′| at the virtual target
    /// (at construction and in every tick) and report
    /// [`RunError::PathNotRegular`](crate::RunError::PathNotRegular).
    pub fn new(x: &[T], y: &[T]) -> Result<Self, Error> {
        for (field, c) in [("x", x), ("y", y)] {
            if c.is_empty() || c.len() > MAX_COEFFS {
                return Err(Error::BadLength {
                    field,
                    len: c.len(),
                    allowed: "1 to 16 coefficients",
                });
            }
            for &v in c {
                finite(field, v)?;
            }
        }
        let mut a = [T::c(0.0); MAX_COEFFS];
        let mut b = [T::c(0.0); MAX_COEFFS];
        // Element-wise copies: no slice bound the compiler cannot see checked
        // (no panic path in the firmware image).
        a.iter_mut().zip(x).for_each(|(d, s)| *d = *s);
        b.iter_mut().zip(y).for_each(|(d, s)| *d = *s);
        let n = x.len().max(y.len());
        if a[1..].iter().chain(b[1..].iter()).all(|&c| c == T::c(0.0)) {
            return Err(Error::DegeneratePath {
                field: "x",
                reason: "constant polynomial (P' = 0 everywhere)",
                index: None,
            });
        }
        Ok(Polynomial { a, b, n })
    }

    /// The LS07/LJ08 Table I path (SPEC §2).
    pub fn table_i() -> Self {
        Polynomial::new(
            &[
                T::c(0.0),
                T::c(0.866),
                -T::c(0.02),
                T::c(1e-5),
                T::c(1.5e-6),
            ],
            &[T::c(0.0), T::c(0.5), -T::c(5e-4), T::c(1e-5), T::c(1e-7)],
        )
        .expect("Table I coefficients are valid")
    }
}

/// One step of Horner's scheme for the value and first three derivatives:
/// the derivatives of (p · μ + cᵢ) are p3 ← p3 μ + 3 p2, p2 ← p2 μ + 2 p1,
/// p1 ← p1 μ + p0.
#[inline(always)]
fn horner_step<T: Real>(p: &mut [T; 4], mu: T, ci: T) {
    p[3] = p[3] * mu + T::c(3.0) * p[2];
    p[2] = p[2] * mu + T::c(2.0) * p[1];
    p[1] = p[1] * mu + p[0];
    p[0] = p[0] * mu + ci;
}

/// Value and first three derivatives of Σ cᵢ μⁱ by Horner's scheme.
#[cfg(test)]
fn horner<T: Real>(c: &[T], mu: T) -> [T; 4] {
    let mut p = [T::c(0.0); 4];
    for &ci in c.iter().rev() {
        horner_step(&mut p, mu, ci);
    }
    p
}

/// [`horner`] of both coordinates in one loop: (x, x′, x″, x‴), (y, …).
#[inline]
fn horner2<T: Real>(a: &[T], b: &[T], mu: T) -> ([T; 4], [T; 4]) {
    let (mut x, mut y) = ([T::c(0.0); 4], [T::c(0.0); 4]);
    for (&ai, &bi) in a.iter().rev().zip(b.iter().rev()) {
        horner_step(&mut x, mu, ai);
        horner_step(&mut y, mu, bi);
    }
    (x, y)
}

/// (x′(μ), y′(μ)) alone, by the same recursion as [`horner_step`] without its
/// p2, p3 lines (bit for bit `horner(·, mu)[1]`), both coordinates in one
/// loop.
#[inline]
fn horner_d1<T: Real>(a: &[T], b: &[T], mu: T) -> (T, T) {
    let zero = T::c(0.0);
    let (mut x0, mut x1, mut y0, mut y1) = (zero, zero, zero, zero);
    for (&ai, &bi) in a.iter().rev().zip(b.iter().rev()) {
        x1 = x1 * mu + x0;
        x0 = x0 * mu + ai;
        y1 = y1 * mu + y0;
        y0 = y0 * mu + bi;
    }
    (x1, y1)
}

impl<T: Real> Path<2, T> for Polynomial<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<2, T> {
        // n ≤ MAX_COEFFS by construction; `get` keeps a panic path out of
        // the tick (a firmware image links none).
        let (a, b) = (
            self.a.get(..self.n).unwrap_or(&self.a),
            self.b.get(..self.n).unwrap_or(&self.b),
        );
        let (x, y) = horner2(a, b, mu);
        PathPoint {
            p: Vector2::new(x[0], y[0]),
            d1: Vector2::new(x[1], y[1]),
            d2: Vector2::new(x[2], y[2]),
            d3: Vector2::new(x[3], y[3]),
        }
    }

    /// |P′(μ)| from P′ alone (the virtual-target update evaluates it in each
    /// of its four RK4 stages and needs neither P nor P″, P‴).
    #[inline]
    fn speed(&self, mu: T) -> T {
        let (a, b) = (
            self.a.get(..self.n).unwrap_or(&self.a),
            self.b.get(..self.n).unwrap_or(&self.b),
        );
        let (x1, y1) = horner_d1(a, b, mu);
        Vector2::new(x1, y1).norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `point` (both coordinates in one loop) is, bit for bit, the
    /// one-coordinate scheme applied to each list, also when the lists differ
    /// in length (the shorter is zero-padded).
    #[test]
    fn point_is_horner_of_each_coordinate() {
        let x = [1.0, -2.0, 0.5, 3.0, -0.25];
        let y = [0.3, 0.7];
        let p = Polynomial::<f64>::new(&x, &y).unwrap();
        for k in -8..=8 {
            let mu = 0.9 * k as f64;
            let pt = p.point(mu);
            let (hx, hy) = (horner(&x, mu), horner(&y, mu));
            for (i, d) in [pt.p, pt.d1, pt.d2, pt.d3].iter().enumerate() {
                assert_eq!(d[0].to_bits(), hx[i].to_bits(), "x, derivative {i}");
                assert_eq!(d[1].to_bits(), hy[i].to_bits(), "y, derivative {i}");
            }
        }
    }

    /// The frame's unit tangent is (cos ψ_F, sin ψ_F) to rounding (a few ε).
    #[test]
    fn frame_tangent_is_cos_sin_of_psi_f() {
        let p = Polynomial::<f64>::table_i();
        for k in -10..=30 {
            let f = super::super::Frame2::from_point(&p.point(3.7 * k as f64)).unwrap();
            let (s, c) = f.psi_f.sin_cos();
            assert!((f.tangent[0] - c).abs() < 4.0 * f64::EPSILON, "{k}");
            assert!((f.tangent[1] - s).abs() < 4.0 * f64::EPSILON, "{k}");
        }
    }

    /// `speed` is |P′| of the full evaluation (bit for bit: the same
    /// recursion) and the rate of arc length: a central difference of the
    /// chord length over ±h matches it to O(h²).
    #[test]
    fn speed_matches_full_evaluation_and_finite_differences() {
        let p = Polynomial::<f64>::table_i();
        for k in -10..=30 {
            let mu = 2.5 * k as f64;
            let full = p.point(mu).d1.norm();
            assert_eq!(p.speed(mu).to_bits(), full.to_bits(), "mu = {mu}");
            let h = 1e-4;
            let chord = (p.point(mu + h).p - p.point(mu - h).p).norm() / (2.0 * h);
            assert!((p.speed(mu) - chord).abs() < 1e-7 * full, "mu = {mu}");
        }
        // f32: the same recursion, so again bit for bit.
        let p32 = Polynomial::<f32>::table_i();
        for k in -10..=30 {
            let mu = 2.5 * k as f32;
            assert_eq!(p32.speed(mu).to_bits(), p32.point(mu).d1.norm().to_bits());
        }
        // A negative control: the speed of a different curve differs.
        let q = Polynomial::<f64>::new(&[0.0, 1.0], &[0.0, 0.0, 0.1]).unwrap();
        assert!((q.speed(3.0) - (1.0f64 + 0.36).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn horner_matches_direct_derivatives() {
        let c = [1.0, -2.0, 0.5, 3.0, -0.25];
        let mu: f64 = 1.7;
        let d = horner(&c, mu);
        let p: f64 = c
            .iter()
            .enumerate()
            .map(|(i, ci)| ci * mu.powi(i as i32))
            .sum();
        let p1: f64 = (1..5)
            .map(|i| c[i] * i as f64 * mu.powi(i as i32 - 1))
            .sum();
        let p2: f64 = (2..5)
            .map(|i| c[i] * (i * (i - 1)) as f64 * mu.powi(i as i32 - 2))
            .sum();
        let p3: f64 = (3..5)
            .map(|i| c[i] * (i * (i - 1) * (i - 2)) as f64 * mu.powi(i as i32 - 3))
            .sum();
        for (a, b) in d.iter().zip([p, p1, p2, p3]) {
            assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()), "{a} vs {b}");
        }
    }
}
