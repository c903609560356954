//! Classical fourth-order Runge–Kutta on fixed-size states (SPEC §0).
//!
//! ```text
//! k1 = f(t, x)
//! k2 = f(t + h/2, x + h/2 k1)
//! k3 = f(t + h/2, x + h/2 k2)
//! k4 = f(t + h,   x + h k3)
//! x(t + h) ≈ x + h/6 (k1 + 2 k2 + 2 k3 + k4)          local error O(h⁵), global O(h⁴)
//! ```
//!
//! States are `nalgebra::SVector`s: stack-allocated, no heap.

use crate::Real;
use nalgebra::SVector;

/// One RK4 step of ẋ = f(t, x) from `(t, x)` over `h`.
#[inline]
pub fn rk4<T: Real, const N: usize, F>(mut f: F, t: T, x: &SVector<T, N>, h: T) -> SVector<T, N>
where
    F: FnMut(T, &SVector<T, N>) -> SVector<T, N>,
{
    let h2 = T::c(0.5) * h;
    let k1 = f(t, x);
    let k2 = f(t + h2, &(x + k1 * h2));
    let k3 = f(t + h2, &(x + k2 * h2));
    let k4 = f(t + h, &(x + k3 * h));
    x + (k1 + (k2 + k3) * T::c(2.0) + k4) * (h / T::c(6.0))
}

/// `n` RK4 steps of size `h / n` (sub-stepping within one control period).
#[inline]
pub fn rk4_substeps<T: Real, const N: usize, F>(
    mut f: F,
    t: T,
    x: &SVector<T, N>,
    h: T,
    n: u32,
) -> SVector<T, N>
where
    F: FnMut(T, &SVector<T, N>) -> SVector<T, N>,
{
    let n = n.max(1);
    let hs = h / T::from_count(n as usize);
    let mut xi = *x;
    for i in 0..n {
        xi = rk4(&mut f, t + T::from_count(i as usize) * hs, &xi, hs);
    }
    xi
}

/// A scalar ODE step, used to move the virtual target (dμ/dτ = ṡ/|P′(μ)|).
#[inline]
pub fn rk4_scalar<T: Real, F>(mut f: F, x: T, h: T) -> T
where
    F: FnMut(T) -> T,
{
    let k1 = f(x);
    rk4_scalar_from(f, x, k1, h)
}

/// [`rk4_scalar`] given its first stage k1 = f(x), when the caller already
/// holds it (the virtual target's |P′(μ)| is known from the path frame).
#[inline]
pub fn rk4_scalar_from<T: Real, F>(mut f: F, x: T, k1: T, h: T) -> T
where
    F: FnMut(T) -> T,
{
    let k2 = f(x + T::c(0.5) * h * k1);
    let k3 = f(x + T::c(0.5) * h * k2);
    let k4 = f(x + h * k3);
    x + h / T::c(6.0) * (k1 + T::c(2.0) * (k2 + k3) + k4)
}
