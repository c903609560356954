//! 3-D path-following errors, approach angles and their rates (SPEC §8;
//! Z21 §3.1, with the corrections SPEC §8 records).
//!
//! ```text
//! d_e = (x_e, y_e, z_e) = R_IFᵀ (p − P(ϖ))                       errors in the path frame {F}
//! v_F = R_IFᵀ v_I = v_t (cosψ_e cosθ_e, sinψ_e cosθ_e, −sinθ_e)   (Z21 eq. 18, exact)
//! ψ_e = atan2(v_F,y, v_F,x),   θ_e = atan2(−v_F,z, √(v_F,x² + v_F,y²))
//! α := θ_e + θ_p − θ,   β := wrap(ψ_e + ψ_p − ψ)                  flow angles, exact by construction
//! ḋ_e = v_F − (ṡ, 0, 0) − ω_F × d_e,   ω_F = ṡ (−sinθ_p c1, c2, cosθ_p c1)
//! ψ_app = −ψ_a tanh(k_ψ y_e / 2),   θ_app = θ_a tanh(k_θ z_e / 2)   (Z21 eq. 21)
//! ```
//! (Z21 writes ω_F = (0, c2 ṡ, c1 ṡ), dropping the first component; the
//! exact form is used for the approach-angle rates.)

use crate::error::{finite, positive, Error};
use crate::math;
use crate::path::Frame3;
use crate::Real;
use nalgebra::Vector3;

/// Geometric errors of a 3-D vehicle with respect to the path frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Errors3<T: Real = f64> {
    /// d_e = (x_e, y_e, z_e), m.
    pub d_e: Vector3<T>,
    /// Velocity in the path frame v_F, m/s.
    pub v_f: Vector3<T>,
    /// Total speed v_t = |v_I|, m/s.
    pub vt: T,
    /// Velocity azimuth relative to the path ψ_e, rad.
    pub psi_e: T,
    /// Velocity elevation relative to the path θ_e, rad (positive up).
    pub theta_e: T,
    /// Flow angle α = θ_e + θ_p − θ, rad.
    pub alpha: T,
    /// Flow angle β = wrap(ψ_e + ψ_p − ψ), rad.
    pub beta: T,
}

/// Errors of a vehicle at position `p`, attitude (θ, ψ), inertial velocity
/// `v_i`, with respect to `frame`.
#[inline]
pub fn errors3<T: Real>(
    p: &Vector3<T>,
    theta: T,
    psi: T,
    v_i: &Vector3<T>,
    frame: &Frame3<T>,
) -> Errors3<T> {
    let rt = frame.r_if.transpose();
    let d_e = rt * (p - frame.p);
    let v_f = rt * v_i;
    let psi_e = math::atan2(v_f[1], v_f[0]);
    let theta_e = math::atan2(-v_f[2], math::hypot(v_f[0], v_f[1]));
    Errors3 {
        d_e,
        v_f,
        vt: v_i.norm(),
        psi_e,
        theta_e,
        alpha: theta_e + frame.theta_p - theta,
        beta: math::wrap_angle(psi_e + frame.psi_p - psi),
    }
}

/// Exact rate of the errors: ḋ_e = v_F − (ṡ, 0, 0) − ω_F × d_e.
#[inline]
pub fn errors3_rate<T: Real>(e: &Errors3<T>, frame: &Frame3<T>, sdot: T) -> Vector3<T> {
    let (st, ct) = math::sin_cos(frame.theta_p);
    let w = Vector3::new(-st * frame.c1, frame.c2, ct * frame.c1) * sdot;
    e.v_f - Vector3::new(sdot, T::c(0.0), T::c(0.0)) - w.cross(&e.d_e)
}

/// Approach angles in the horizontal and vertical planes (Z21 eq. 21).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproachAngles3<T: Real = f64> {
    psi_a: T,
    theta_a: T,
    k_psi: T,
    k_theta: T,
}

impl<T: Real> ApproachAngles3<T> {
    /// ψ_a, θ_a ∈ (0, π/2] rad; k_ψ, k_θ > 0 (1/m).
    pub fn new(psi_a: T, theta_a: T, k_psi: T, k_theta: T) -> Result<Self, Error> {
        for (field, v) in [("psi_a", psi_a), ("theta_a", theta_a)] {
            finite(field, v)?;
            if !(v > T::c(0.0) && v <= T::frac_pi_2()) {
                return Err(Error::OutOfRange {
                    field,
                    value: v.to_f64(),
                    allowed: "(0, pi/2]",
                });
            }
        }
        positive("k_psi", k_psi)?;
        positive("k_theta", k_theta)?;
        Ok(ApproachAngles3 {
            psi_a,
            theta_a,
            k_psi,
            k_theta,
        })
    }

    /// (ψ_app, dψ_app/dy_e).
    #[inline]
    pub fn psi_app(&self, ye: T) -> (T, T) {
        let a = T::c(0.5) * self.k_psi;
        let t = math::tanh(a * ye);
        (-self.psi_a * t, -self.psi_a * a * (T::c(1.0) - t * t))
    }

    /// (θ_app, dθ_app/dz_e).
    #[inline]
    pub fn theta_app(&self, ze: T) -> (T, T) {
        let a = T::c(0.5) * self.k_theta;
        let t = math::tanh(a * ze);
        (self.theta_a * t, self.theta_a * a * (T::c(1.0) - t * t))
    }
}

/// f(a, b) = (sin a − sin b)/(a − b), evaluated without 0/0:
/// f = cos((a+b)/2) · sinc((a−b)/2), sinc x = sin x / x (a series near 0).
/// f(a, a) = cos a.
#[inline]
pub fn sin_difference_quotient<T: Real>(a: T, b: T) -> T {
    let h = T::c(0.5) * (a - b);
    let sinc = if h.abs() < T::c(1e-4) {
        let h2 = h * h;
        T::c(1.0) - h2 / T::c(6.0) * (T::c(1.0) - h2 / T::c(20.0))
    } else {
        math::sin(h) / h
    };
    math::cos(T::c(0.5) * (a + b)) * sinc
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::FRAC_PI_2;

    #[test]
    fn sin_difference_quotient_has_no_singularity() {
        for &(a, b) in &[
            (0.3, 0.3 - 1e-12),
            (1.2, 1.2),
            (-0.7, 0.4),
            (2.0, 2.0 + 3e-5),
            (0.1, 0.1 + 2e-4),
        ] {
            let f: f64 = sin_difference_quotient(a, b);
            assert!(f.is_finite());
            let reference = if (a - b).abs() > 1e-3 {
                (math::sin(a) - math::sin(b)) / (a - b)
            } else {
                // cos of the midpoint with the second-order correction of the sinc.
                let h: f64 = 0.5 * (a - b);
                math::cos(0.5 * (a + b)) * (1.0 - h * h / 6.0)
            };
            assert!(
                (f - reference).abs() < 1e-12,
                "f({a}, {b}) = {f} vs {reference}"
            );
        }
        assert_eq!(sin_difference_quotient(0.8, 0.8), math::cos(0.8));
        // a − b = 1e−12: the direct formula loses ~4 digits; the product form does not.
        let (a, b): (f64, f64) = (0.5, 0.5 - 1e-12);
        assert!((sin_difference_quotient(a, b) - math::cos(0.5 * (a + b))).abs() < 1e-15);
    }

    #[test]
    fn approach_angle_rates_match_finite_differences() {
        let a = ApproachAngles3::new(FRAC_PI_2, core::f64::consts::FRAC_PI_3, 0.8, 0.5).unwrap();
        for &y in &[-4.0, -0.5, 0.0, 1.3, 6.0] {
            let h = 1e-6;
            let fd = (a.psi_app(y + h).0 - a.psi_app(y - h).0) / (2.0 * h);
            assert!((fd - a.psi_app(y).1).abs() < 1e-8);
            let fd = (a.theta_app(y + h).0 - a.theta_app(y - h).0) / (2.0 * h);
            assert!((fd - a.theta_app(y).1).abs() < 1e-8);
        }
        assert!(a.psi_app(2.0).0 < 0.0 && a.theta_app(2.0).0 > 0.0);
        assert_eq!(
            ApproachAngles3::new(0.0, 1.0, 1.0, 1.0)
                .unwrap_err()
                .field(),
            "psi_a"
        );
        assert_eq!(
            ApproachAngles3::new(1.0, 1.7, 1.0, 1.0)
                .unwrap_err()
                .field(),
            "theta_a"
        );
    }
}
