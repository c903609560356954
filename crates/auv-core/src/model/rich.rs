//! A richer Infante plant for robustness tests (LJ08 §III-D writes these
//! terms): the controllers are designed on the model of SPEC §1 and meet
//! here dynamics they do not model.
//!
//! ```text
//! m_u u̇ = F + c_cor m_v v r + X_uu u|u| + X_vv v²               surge Coriolis, sign-correct drag
//! m_v v̇ = −m_ur u r − d_v                                        (as SPEC §1)
//! m_r ṙ = Γ − d_r + m_uv u v + N_r|r| r|r|                        Munk moment, quadratic yaw damping
//! ```
//!
//! The coefficients m_uv, N_r|r| have no published Infante values: the
//! defaults of [`RichTerms::DEFAULT`] are documented placeholders
//! (PARAMETERS.md \[G\]) sized to perturb the yaw dynamics by ~20 %.

use super::{Forces2, Infante, Plant};
use crate::error::{finite, Error};
use crate::math;
use crate::Real;
use nalgebra::Vector6;

/// The extra terms of the richer plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RichTerms<T: Real = f64> {
    /// Munk-type yaw moment coefficient m_uv, kg (moment m_uv u v).
    pub munk: T,
    /// Quadratic yaw damping N_r|r|, kg m² (moment N_r|r| r|r|; negative damps).
    pub n_rr: T,
    /// Surge Coriolis term m_v v r on (`true`) or off.
    pub surge_coriolis: bool,
}

impl RichTerms<f64> {
    /// Placeholder values \[G\]: m_uv = 150 kg (≈ 22 % of |N_v|, destabilising),
    /// N_r|r| = −500 kg m², surge Coriolis on.
    pub const DEFAULT: RichTerms<f64> = RichTerms {
        munk: 150.0,
        n_rr: -500.0,
        surge_coriolis: true,
    };
}

impl_cast!(RichTerms {
    munk: s,
    n_rr: s,
    surge_coriolis: k
});

impl<T: Real> Default for RichTerms<T> {
    /// [`RichTerms::DEFAULT`].
    fn default() -> Self {
        RichTerms::DEFAULT.cast()
    }
}

/// The Infante model plus [`RichTerms`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InfanteRich<T: Real = f64> {
    base: Infante<T>,
    terms: RichTerms<T>,
    coriolis: T,
}

impl<T: Real> InfanteRich<T> {
    /// The richer plant on `base` with `terms` (finite values).
    pub fn new(base: Infante<T>, terms: RichTerms<T>) -> Result<Self, Error> {
        finite("munk", terms.munk)?;
        finite("N_rr", terms.n_rr)?;
        Ok(InfanteRich {
            base,
            terms,
            coriolis: if terms.surge_coriolis {
                T::c(1.0)
            } else {
                T::c(0.0)
            },
        })
    }

    /// The base model.
    pub fn base(&self) -> &Infante<T> {
        &self.base
    }

    /// The extra terms.
    pub fn terms(&self) -> &RichTerms<T> {
        &self.terms
    }
}

impl<T: Real> Plant<6, T> for InfanteRich<T> {
    type Input = Forces2<T>;

    #[inline]
    fn derivative(&self, _t: T, x: &Vector6<T>, input: &Forces2<T>) -> Vector6<T> {
        let b = &self.base;
        let p = b.params();
        let (u, v, r) = (x[3], x[4], x[5]);
        let (s, c) = math::sin_cos(x[2]);
        let surge = input.f + self.coriolis * b.m_v * v * r + p.X_uu * u * u.abs() + p.X_vv * v * v;
        let yaw =
            input.gamma - b.d_r(u, v, r) + self.terms.munk * u * v + self.terms.n_rr * r * r.abs();
        Vector6::new(
            u * c - v * s,
            u * s + v * c,
            r,
            surge / b.m_u,
            b.v_dot(u, v, r),
            yaw / b.m_r,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduces_to_the_base_model_without_extra_terms_for_forward_speed() {
        let base = Infante::infante();
        let rich = InfanteRich::new(
            base,
            RichTerms {
                munk: 0.0,
                n_rr: 0.0,
                surge_coriolis: false,
            },
        )
        .unwrap();
        let x = Vector6::new(1.0, -2.0, 0.3, 1.2, -0.2, 0.05);
        let f = Forces2 {
            f: 50.0,
            gamma: -20.0,
        };
        let a = rich.derivative(0.0, &x, &f);
        let b = base.derivative(0.0, &x, &f);
        assert!((a - b).norm() < 1e-12 * b.norm(), "{a} vs {b}");
    }
}
