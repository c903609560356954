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

use nalgebra::SVector;

/// One RK4 step of ẋ = f(t, x) from `(t, x)` over `h`.
#[inline]
pub fn rk4<const N: usize, F>(mut f: F, t: f64, x: &SVector<f64, N>, h: f64) -> SVector<f64, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let h2 = 0.5 * h;
    let k1 = f(t, x);
    let k2 = f(t + h2, &(x + k1 * h2));
    let k3 = f(t + h2, &(x + k2 * h2));
    let k4 = f(t + h, &(x + k3 * h));
    x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// `n` RK4 steps of size `h / n` (sub-stepping within one control period).
#[inline]
pub fn rk4_substeps<const N: usize, F>(
    mut f: F,
    t: f64,
    x: &SVector<f64, N>,
    h: f64,
    n: u32,
) -> SVector<f64, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let n = n.max(1);
    let hs = h / n as f64;
    let mut xi = *x;
    for i in 0..n {
        xi = rk4(&mut f, t + i as f64 * hs, &xi, hs);
    }
    xi
}

/// A scalar ODE step, used to move the virtual target (dμ/dτ = ṡ/|P′(μ)|).
#[inline]
pub fn rk4_scalar<F>(mut f: F, x: f64, h: f64) -> f64
where
    F: FnMut(f64) -> f64,
{
    let k1 = f(x);
    let k2 = f(x + 0.5 * h * k1);
    let k3 = f(x + 0.5 * h * k2);
    let k4 = f(x + h * k3);
    x + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
}
