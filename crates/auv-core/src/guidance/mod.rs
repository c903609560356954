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
use crate::integrate::rk4_scalar;
use crate::math;
use crate::path::{Frame2, Path};
use core::f64::consts::FRAC_PI_2;

pub mod three;

/// Geometric path-following errors of a planar vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors2 {
    /// Along-track error s1, m.
    pub s1: f64,
    /// Cross-track error y1, m (positive to the left of the path).
    pub y1: f64,
    /// Angle of the velocity to the path tangent ψ = ψ_B + β − ψ_F, rad, wrapped to (−π, π].
    pub psi: f64,
    /// Sideslip β = atan2(v, u), rad.
    pub beta: f64,
    /// Total speed v_t, m/s.
    pub vt: f64,
}

/// Errors of the vehicle at `(x, y, ψ_B, u, v)` with respect to `frame`.
#[inline]
pub fn errors2(x: f64, y: f64, psi_b: f64, u: f64, v: f64, frame: &Frame2) -> Errors2 {
    let (sf, cf) = math::sin_cos(frame.psi_f);
    let dx = x - frame.p[0];
    let dy = y - frame.p[1];
    let beta = math::atan2(v, u);
    Errors2 {
        s1: cf * dx + sf * dy,
        y1: -sf * dx + cf * dy,
        psi: math::wrap_angle(psi_b + beta - frame.psi_f),
        beta,
        vt: math::hypot(u, v),
    }
}

/// Approach angle δ(y1) = −ψ_a tanh(k_δ y1) and its derivatives (LS07 eq. 8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproachAngle {
    psi_a: f64,
    k_delta: f64,
}

impl ApproachAngle {
    /// `psi_a` ∈ (0, π/2) rad, `k_delta` > 0 (1/m).
    pub fn new(psi_a: f64, k_delta: f64) -> Result<Self, Error> {
        finite("psi_a", psi_a)?;
        if !(psi_a > 0.0 && psi_a < FRAC_PI_2) {
            return Err(Error::OutOfRange {
                field: "psi_a",
                value: psi_a,
                allowed: "(0, pi/2)",
            });
        }
        crate::error::positive("k_delta", k_delta)?;
        Ok(ApproachAngle { psi_a, k_delta })
    }

    /// (δ, dδ/dy1, d²δ/dy1²).
    #[inline]
    pub fn eval(&self, y1: f64) -> (f64, f64, f64) {
        let k = self.k_delta;
        let t = math::tanh(k * y1);
        let sech2 = 1.0 - t * t;
        (
            -self.psi_a * t,
            -self.psi_a * k * sech2,
            2.0 * self.psi_a * k * k * sech2 * t,
        )
    }
}

/// Advance the virtual-target parameter over one control period: one RK4
/// step of dμ/dτ = ṡ/|P′(μ)| with ṡ held, so the target moves by ṡ·dt of arc
/// length (exactly on paths with constant |P′|).
#[inline]
pub fn advance_target<const D: usize, P: Path<D> + ?Sized>(
    path: &P,
    mu: f64,
    sdot: f64,
    dt: f64,
) -> Result<f64, RunError> {
    let next = rk4_scalar(|m| sdot / path.speed(m), mu, dt);
    if next.is_finite() {
        Ok(next)
    } else {
        Err(RunError::PathNotRegular { mu })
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
pub fn project_target<P: Path<2> + ?Sized>(
    path: &P,
    q: [f64; 2],
    mu: f64,
) -> Result<f64, RunError> {
    let mut mu = finite("mu", mu).map_err(|_| RunError::PathNotRegular { mu })?;
    for _ in 0..PROJECT_ITERATIONS {
        let frame = Frame2::from_point(&path.point(mu)).ok_or(RunError::PathNotRegular { mu })?;
        let e = errors2(q[0], q[1], frame.psi_f, 1.0, 0.0, &frame);
        let curv = 1.0 - frame.cc * e.y1;
        let slope = frame.speed * if curv > 0.5 { curv } else { 1.0 };
        let step = e.s1 / slope;
        let next = mu + step;
        if !next.is_finite() {
            return Err(RunError::PathNotRegular { mu });
        }
        mu = next;
        if e.s1.abs() <= 1e-12 * (1.0 + q[0].abs() + q[1].abs()) {
            break;
        }
    }
    Ok(mu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn approach_angle_derivatives_match_finite_differences() {
        let a = ApproachAngle::new(0.7, 0.8).unwrap();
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

    #[test]
    fn project_target_finds_the_foot_of_the_normal() {
        use crate::path::{Circle, Polynomial};
        // Circle of radius 20 about the origin: the foot of the normal from
        // (30, 30) is at angle π/4, arc length 20·π/4.
        let c = Circle::new([0.0, 0.0], 20.0, false).unwrap();
        let mu = project_target(&c, [30.0, 30.0], 0.3).unwrap();
        assert!(
            (mu - 20.0 * core::f64::consts::FRAC_PI_4).abs() < 1e-9,
            "{mu}"
        );
        // Table I polynomial: s1 = 0 at the result (from a guess 3 off).
        let p = Polynomial::table_i();
        let q = [20.0, 14.0];
        let mu = project_target(&p, q, 22.0).unwrap();
        let f = Frame2::from_point(&p.point(mu)).unwrap();
        let e = errors2(q[0], q[1], 0.0, 1.0, 0.0, &f);
        assert!(e.s1.abs() < 1e-9, "s1 = {}", e.s1);
        // Negative control: the guess itself is not a foot of the normal.
        let f0 = Frame2::from_point(&p.point(22.0)).unwrap();
        assert!(errors2(q[0], q[1], 0.0, 1.0, 0.0, &f0).s1.abs() > 0.5);
    }
}
