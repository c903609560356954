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
use nalgebra::SVector;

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

/// Re-initialise the virtual target from the vehicle position `q`, in the
/// plane (D = 2) or in space (D = 3): the parameter near the seed `mu` where
/// the along-track error vanishes, s1(μ) = 0 (the foot of the normal from q
/// to the path, a stationary point of ½|q − P(μ)|², whose μ-derivative is
/// (P − q)·P′ = −|P′| s1), by Newton's method on
///
/// ```text
/// s1(μ) = t·(q − P(μ)),   t = P′/|P′|
/// ds1/dμ = −|P′| (1 − κ·(q − P)),   κ = (P″ − (P″·t) t)/|P′|²
/// ```
/// (κ is the curvature vector: dt/dμ = |P′| κ; in the plane κ·(q − P) = c_c y1,
/// so ds1/dμ = −|P′|(1 − c_c y1)). Where 1 − κ·(q − P) < ½ (the vehicle near
/// or beyond the centre of curvature, where Newton would head for a maximum
/// of the distance) the step is μ += s1/|P′|, a descent step of |q − P(μ)|².
/// A fixed number of iterations, no allocation; the result is finite or an
/// error.
pub fn project_target<T: Real, const D: usize, P: Path<D, T> + ?Sized>(
    path: &P,
    q: [T; D],
    mu: T,
) -> Result<T, RunError> {
    let not_regular = |mu: T| RunError::PathNotRegular { mu: mu.to_f64() };
    let mut mu = finite("mu", mu).map_err(|_| not_regular(mu))?;
    let (one, half) = (T::c(1.0), T::c(0.5));
    let q = SVector::<T, D>::from(q);
    // Converged when s1 is at the rounding level of the coordinates.
    let tol = T::c(4.0) * T::EPSILON * (one + q.iter().fold(T::c(0.0), |a, v| a + v.abs()));
    for _ in 0..PROJECT_ITERATIONS {
        let pt = path.point(mu);
        let speed = pt.d1.norm();
        // The regularity test of the path frames (Frame2, Frame3).
        if !(speed > T::c(1e-12)) {
            return Err(not_regular(mu));
        }
        let t = pt.d1 / speed;
        let d = q - pt.p;
        let s1 = t.dot(&d);
        let kappa_d = (pt.d2.dot(&d) - pt.d2.dot(&t) * s1) / (speed * speed);
        let curv = one - kappa_d;
        let slope = speed * if curv > half { curv } else { one };
        let next = mu + s1 / slope;
        if !next.is_finite() {
            return Err(not_regular(mu));
        }
        mu = next;
        if s1.abs() <= tol {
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

    /// Check that `mu` is the foot of the normal from `q` on `path` in
    /// precision `T`: the orthogonality (P(μ) − q)·P′(μ) = 0 to `k` rounding
    /// units of the coordinates (|s1| ≤ k ε (1 + |q|₁)), and a local minimum
    /// of the distance (1 − κ·(q − P) > 0, and |q − P| larger 5 cm of arc to
    /// either side). Returns |s1| in units of that tolerance (infinity where
    /// μ is not a local minimum).
    fn is_foot<T: Real, const D: usize, P: Path<D, T>>(path: &P, q: [T; D], mu: T, k: f64) -> f64 {
        let qv = SVector::<T, D>::from(q).map(|v| v.to_f64());
        let at = |m: f64| {
            let pt = path.point(T::c(m));
            (
                pt.p.map(|v| v.to_f64()),
                pt.d1.map(|v| v.to_f64()),
                pt.d2.map(|v| v.to_f64()),
            )
        };
        let m = mu.to_f64();
        let (p, d1, d2) = at(m);
        let speed = d1.norm();
        let s1 = (p - qv).dot(&d1) / speed;
        let tol = k * T::EPSILON.to_f64() * (1.0 + qv.abs().sum());
        let t = d1 / speed;
        let d = qv - p;
        let curv = 1.0 - (d2.dot(&d) - d2.dot(&t) * t.dot(&d)) / (speed * speed);
        let h = 0.05 / speed;
        let dist2 = |m: f64| (qv - at(m).0).norm_squared();
        let minimum = curv > 0.0 && dist2(m - h) > dist2(m) && dist2(m + h) > dist2(m);
        if minimum {
            s1.abs() / tol
        } else {
            f64::INFINITY
        }
    }

    /// The 3-D projection on a helix, a line and (with `alloc`) a waypoint
    /// spline, from points off the path and seeds off the foot.
    fn foot_of_the_normal_3d<T: Real>() {
        use crate::path::{Helix, Line3};
        let c = T::c;
        let k = 4.0;
        // Z21 Case 2's helix (R = 80 m, |P′| = 20.95 m per unit ϖ).
        let helix = Helix::<T>::new([c(0.0), c(0.0)], c(80.0), c(0.2618), c(50.0), c(0.5)).unwrap();
        for (base, off, seed) in [
            (3.0, [2.0, -3.0, 1.5], 2.5),
            (3.0, [-6.0, 4.0, -5.0], 3.4),
            (-1.2, [0.5, 0.5, 8.0], -1.0),
            (10.0, [20.0, 10.0, -3.0], 9.2),
        ] {
            let p = helix.point(c(base)).p;
            let q = [p[0] + c(off[0]), p[1] + c(off[1]), p[2] + c(off[2])];
            let mu = project_target(&helix, q, c(seed)).unwrap();
            assert!(is_foot(&helix, q, mu, k) <= 1.0, "helix {base}: mu = {mu}");
            // Negative controls: neither the seed nor a point 0.02 (0.4 m
            // of arc) from the result passes.
            assert!(is_foot(&helix, q, c(seed), k) > 1e3, "seed {seed}");
            assert!(is_foot(&helix, q, mu + c(0.02), k) > 1e3);
        }
        // An oblique line: the foot is known, ϖ = (q − start)·e.
        let line = Line3::<T>::new([c(1.0), c(-2.0), c(30.0)], [c(3.0), c(4.0), c(-1.2)]).unwrap();
        let q = [c(25.0), c(10.0), c(31.0)];
        let mu = project_target(&line, q, c(0.0)).unwrap();
        let e = [3.0, 4.0, -1.2];
        let n: f64 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        let exact = (24.0 * e[0] + 12.0 * e[1] + 1.0 * e[2]) / n.sqrt();
        assert!(
            (mu.to_f64() - exact).abs() < k * T::EPSILON.to_f64() * 100.0,
            "{mu} {exact}"
        );
        assert!(is_foot(&line, q, mu, k) <= 1.0);
        assert!(is_foot(&line, q, c(exact - 1.0), k) > 1e3);
        #[cfg(feature = "alloc")]
        {
            let pts = [
                [0.0, 0.0, 10.0],
                [20.0, 5.0, 12.0],
                [40.0, -5.0, 15.0],
                [60.0, 10.0, 12.0],
                [80.0, 0.0, 10.0],
            ]
            .map(|p| p.map(c));
            let spline = crate::path::Spline3::<T>::new(&pts).unwrap();
            for (base, off, seed) in [
                (15.0, [1.0, 2.5, -1.0], 11.0),
                (47.0, [-2.0, 3.0, 2.0], 52.0),
                (70.0, [0.5, -4.0, 0.5], 66.0),
            ] {
                let p = spline.point(c(base)).p;
                let q = [p[0] + c(off[0]), p[1] + c(off[1]), p[2] + c(off[2])];
                let mu = project_target(&spline, q, c(seed)).unwrap();
                assert!(
                    is_foot(&spline, q, mu, k) <= 1.0,
                    "spline {base}: mu = {mu}"
                );
                assert!(is_foot(&spline, q, c(seed), k) > 1e3, "seed {seed}");
            }
        }
    }

    #[test]
    fn project_target_finds_the_foot_of_the_normal_in_3d() {
        foot_of_the_normal_3d::<f64>();
        foot_of_the_normal_3d::<f32>();
    }

    #[test]
    fn project_target_rejects_a_non_finite_seed() {
        use crate::path::Line3;
        let line = Line3::<f64>::new([0.0; 3], [1.0, 0.0, 0.0]).unwrap();
        let err = project_target(&line, [1.0, 2.0, 3.0], f64::NAN).unwrap_err();
        assert!(matches!(err, RunError::PathNotRegular { .. }));
    }
}
