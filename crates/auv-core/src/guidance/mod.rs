//! Serret–Frenet path-following errors, approach angle and virtual-target
//! law in the plane (SPEC §3; LS07 §II-B).
//!
//! ```text
//! [s1, y1]ᵀ = R(ψ_F) (q − P(μ)),  R(ψ) = [[cos ψ, sin ψ], [−sin ψ, cos ψ]]
//! ψ = wrap(ψ_B + β − ψ_F),  β = atan2(v, u),  v_t = √(u² + v²)
//! ṡ1 = −ṡ (1 − c_c y1) + v_t cos ψ
//! ẏ1 = −c_c ṡ s1 + v_t sin ψ
//! δ(y1) = −ψ_a tanh(k_δ y1)                 approach angle (LS07 eq. 8)
//! ṡ = v_t cos ψ + k2 s1                       virtual-target law
//! μ̇ = ṡ / |P′(μ)|
//! ```
//!
//! The errors are always computed from geometry, never integrated. The
//! target parameter μ is advanced over a control period by integrating
//! dμ/dτ = ṡ/|P′(μ)| with ṡ held ([`advance_target`]): the target then moves
//! by ṡ·dt of arc length, and no O(dt) bias appears in s1 (a forward-Euler
//! update of μ leaves one of ≈1e−5 m at dt = 0.01 s).

use crate::error::{finite, Error, RunError};
use crate::integrate::rk4_scalar_from;
use crate::math;
use crate::path::{Frame2, Path};
use crate::Real;

pub mod three;

/// Geometric path-following errors of a planar vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors2<T: Real = f64> {
    /// Along-track error s1, m.
    pub s1: T,
    /// Cross-track error y1, m (positive to the left of the path).
    pub y1: T,
    /// Angle of the velocity to the path tangent ψ = ψ_B + β − ψ_F, rad, wrapped to (−π, π].
    pub psi: T,
    /// Sideslip β = atan2(v, u), rad.
    pub beta: T,
    /// Total speed v_t, m/s.
    pub vt: T,
}

/// Errors of the vehicle at `(x, y, ψ_B, u, v)` with respect to `frame`.
#[inline]
pub fn errors2<T: Real>(x: T, y: T, psi_b: T, u: T, v: T, frame: &Frame2<T>) -> Errors2<T> {
    // (cos ψ_F, sin ψ_F) = P′/|P′|: the identity saves a sin/cos of ψ_F.
    let (cf, sf) = (frame.tangent[0], frame.tangent[1]);
    let dx = x - frame.p[0];
    let dy = y - frame.p[1];
    let beta = math::atan2(v, u);
    Errors2 {
        s1: cf * dx + sf * dy,
        y1: -sf * dx + cf * dy,
        psi: math::wrap_angle(psi_b + beta - frame.psi_f),
        beta,
        // √(u² + v²) directly: no overflow is possible at vehicle speeds
        // (hypot's scaling costs about as much as the rest of this function).
        vt: math::sqrt(u * u + v * v),
    }
}

/// Approach angle δ(y1) = −ψ_a tanh(k_δ y1) and its derivatives (LS07 eq. 8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproachAngle<T: Real = f64> {
    psi_a: T,
    k_delta: T,
}

impl<T: Real> ApproachAngle<T> {
    /// `psi_a` ∈ (0, π/2) rad, `k_delta` > 0 (1/m).
    pub fn new(psi_a: T, k_delta: T) -> Result<Self, Error> {
        finite("psi_a", psi_a)?;
        if !(psi_a > T::c(0.0) && psi_a < T::frac_pi_2()) {
            return Err(Error::OutOfRange {
                field: "psi_a",
                value: psi_a.to_f64(),
                allowed: "(0, pi/2)",
            });
        }
        crate::error::positive("k_delta", k_delta)?;
        Ok(ApproachAngle { psi_a, k_delta })
    }

    /// (δ, dδ/dy1, d²δ/dy1²).
    #[inline]
    pub fn eval(&self, y1: T) -> (T, T, T) {
        let k = self.k_delta;
        let t = math::tanh(k * y1);
        let sech2 = T::c(1.0) - t * t;
        (
            -self.psi_a * t,
            -self.psi_a * k * sech2,
            T::c(2.0) * self.psi_a * k * k * sech2 * t,
        )
    }
}

/// Advance the virtual-target parameter over one control period: one RK4
/// step of dμ/dτ = ṡ/|P′(μ)| with ṡ held, so the target moves by ṡ·dt of arc
/// length (exactly on paths with constant |P′|).
#[inline]
pub fn advance_target<T: Real, const D: usize, P: Path<D, T> + ?Sized>(
    path: &P,
    mu: T,
    sdot: T,
    dt: T,
) -> Result<T, RunError> {
    advance_target_at(path, mu, path.speed(mu), sdot, dt)
}

/// [`advance_target`] given |P′(μ)| at the current target (the frame's
/// `speed`, already computed by the tick), which is the RK4's first stage:
/// three path evaluations instead of four.
#[inline]
pub fn advance_target_at<T: Real, const D: usize, P: Path<D, T> + ?Sized>(
    path: &P,
    mu: T,
    speed: T,
    sdot: T,
    dt: T,
) -> Result<T, RunError> {
    let next = rk4_scalar_from(|m| sdot / path.speed(m), mu, sdot / speed, dt);
    if next.is_finite() {
        Ok(next)
    } else {
        Err(RunError::PathNotRegular { mu: mu.to_f64() })
    }
}

/// Iterations of [`project_target`] (Newton converges in 3–5 near the path).
const PROJECT_ITERATIONS: usize = 12;

/// Re-initialise the virtual target from the vehicle position `q`: the
/// parameter near `mu` where the along-track error vanishes, s1(μ) = 0 (the
/// foot of the normal from q to the path), by Newton's method on
///
/// ```text
/// s1(μ) = T(μ)·(q − P(μ)),   ds1/dμ = −|P′| (1 − c_c y1)
/// ```
/// (from dT/dμ = |P′| c_c N, dP/dμ = |P′| T). Where 1 − c_c y1 < ½ (the
/// vehicle near or beyond the centre of curvature, where Newton would head
/// for a maximum of the distance) the step is μ += s1/|P′|, a descent step of
/// |q − P(μ)|² (its μ-derivative is −2|P′| s1). A fixed number of iterations,
/// no allocation; the result is finite or an error.
pub fn project_target<T: Real, P: Path<2, T> + ?Sized>(
    path: &P,
    q: [T; 2],
    mu: T,
) -> Result<T, RunError> {
    let not_regular = |mu: T| RunError::PathNotRegular { mu: mu.to_f64() };
    let mut mu = finite("mu", mu).map_err(|_| not_regular(mu))?;
    let (one, half) = (T::c(1.0), T::c(0.5));
    // Converged when s1 is at the rounding level of the coordinates.
    let tol = T::c(4.0) * T::EPSILON * (one + q[0].abs() + q[1].abs());
    for _ in 0..PROJECT_ITERATIONS {
        let frame = Frame2::from_point(&path.point(mu)).ok_or_else(|| not_regular(mu))?;
        let e = errors2(q[0], q[1], frame.psi_f, one, T::c(0.0), &frame);
        let curv = one - frame.cc * e.y1;
        let slope = frame.speed * if curv > half { curv } else { one };
        let next = mu + e.s1 / slope;
        if !next.is_finite() {
            return Err(not_regular(mu));
        }
        mu = next;
        if e.s1.abs() <= tol {
            break;
        }
    }
    Ok(mu)
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_2;

    #[test]
    fn approach_angle_derivatives_match_finite_differences() {
        let a = ApproachAngle::<f64>::new(0.7, 0.8).unwrap();
        for &y in &[-3.0, -0.4, 0.0, 0.3, 2.5] {
            let h = 1e-5;
            let (_, d1, d2) = a.eval(y);
            let fd1 = (a.eval(y + h).0 - a.eval(y - h).0) / (2.0 * h);
            let fd2 = (a.eval(y + h).1 - a.eval(y - h).1) / (2.0 * h);
            assert!((d1 - fd1).abs() < 1e-8, "{d1} {fd1}");
            assert!((d2 - fd2).abs() < 1e-8, "{d2} {fd2}");
        }
    }

    #[test]
    fn approach_angle_rejects_out_of_range() {
        assert_eq!(
            ApproachAngle::new(FRAC_PI_2, 1.0).unwrap_err().field(),
            "psi_a"
        );
        assert_eq!(ApproachAngle::new(0.0, 1.0).unwrap_err().field(), "psi_a");
        assert_eq!(ApproachAngle::new(0.5, 0.0).unwrap_err().field(), "k_delta");
    }

    /// The foot of the normal, in precision `T` (tolerance `tol` m on s1).
    fn foot_of_the_normal<T: Real>(tol: f64) {
        use crate::path::{Circle, Polynomial};
        let c = T::c;
        // Circle of radius 20 about the origin: the foot of the normal from
        // (30, 30) is at angle π/4, arc length 20·π/4.
        let circle = Circle::<T>::new([c(0.0), c(0.0)], c(20.0), false).unwrap();
        let mu = project_target(&circle, [c(30.0), c(30.0)], c(0.3)).unwrap();
        let exact = 20.0 * core::f64::consts::FRAC_PI_4;
        assert!((mu.to_f64() - exact).abs() < 100.0 * tol, "{mu}");
        // Table I polynomial: s1 = 0 at the result (from a guess 3 off).
        let p = Polynomial::<T>::table_i();
        let q = [c(20.0), c(14.0)];
        let mu = project_target(&p, q, c(22.0)).unwrap();
        let f = Frame2::from_point(&p.point(mu)).unwrap();
        let e = errors2(q[0], q[1], c(0.0), c(1.0), c(0.0), &f);
        assert!(e.s1.abs().to_f64() < tol, "s1 = {}", e.s1);
        // Negative control: the guess itself is not a foot of the normal.
        let f0 = Frame2::from_point(&p.point(c(22.0))).unwrap();
        let e0 = errors2(q[0], q[1], c(0.0), c(1.0), c(0.0), &f0);
        assert!(e0.s1.abs().to_f64() > 0.5);
    }

    #[test]
    fn project_target_finds_the_foot_of_the_normal() {
        foot_of_the_normal::<f64>(1e-9);
        foot_of_the_normal::<f32>(1e-3);
    }
}
