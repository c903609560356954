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
        a[..x.len()].copy_from_slice(x);
        b[..y.len()].copy_from_slice(y);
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

/// Value and first three derivatives of Σ cᵢ μⁱ by Horner's scheme.
#[inline]
fn horner<T: Real>(c: &[T], mu: T) -> [T; 4] {
    let (mut p0, mut p1, mut p2, mut p3) = (T::c(0.0), T::c(0.0), T::c(0.0), T::c(0.0));
    for &ci in c.iter().rev() {
        // Derivatives of (p · μ + cᵢ): p3 ← p3 μ + 3 p2, p2 ← p2 μ + 2 p1, p1 ← p1 μ + p0.
        p3 = p3 * mu + T::c(3.0) * p2;
        p2 = p2 * mu + T::c(2.0) * p1;
        p1 = p1 * mu + p0;
        p0 = p0 * mu + ci;
    }
    [p0, p1, p2, p3]
}

impl<T: Real> Path<2, T> for Polynomial<T> {
    #[inline]
    fn point(&self, mu: T) -> PathPoint<2, T> {
        let x = horner(&self.a[..self.n], mu);
        let y = horner(&self.b[..self.n], mu);
        PathPoint {
            p: Vector2::new(x[0], y[0]),
            d1: Vector2::new(x[1], y[1]),
            d2: Vector2::new(x[2], y[2]),
            d3: Vector2::new(x[3], y[3]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
