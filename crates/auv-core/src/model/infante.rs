//! Simplified horizontal-plane model of the Infante AUV (SPEC §1; LS07 eq. 3,
//! LJ08 eq. 4).
//!
//! ```text
//! ẋ = u cos ψ_B − v sin ψ_B,   ẏ = u sin ψ_B + v cos ψ_B,   ψ̇_B = r
//! m_u u̇ = F − d_u          d_u = −X_uu u² − X_vv v²
//! m_v v̇ = −m_ur u r − d_v   d_v = −Y_v u v − Y_v|v| v|v|
//! m_r ṙ = Γ − d_r          d_r = −N_v u v − N_v|v| v|v| − N_r u r
//! m_u = m − X_u̇,  m_v = m − Y_v̇,  m_r = I_z − N_ṙ,  m_ur = m − Y_r
//! ```
//!
//! State vector `[x, y, ψ_B, u, v, r]` (m, m, rad, m/s, m/s, rad/s); inputs
//! surge force F (N) and yaw torque Γ (N m). Well-posedness of the
//! controllers requires q3 = m_ur/m_v < 1 (LS07 eq. 11), checked at
//! construction.

use super::Plant;
use crate::error::{finite, positive, Error};
use crate::math;
use crate::Real;
use nalgebra::Vector6;

/// Parameters of the 2-D model. Names follow the scenario keys
/// (`Y_vv` = Y_v|v|, `N_vv` = N_v|v|). Units: kg, kg m², kg/m, kg, kg m.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct InfanteParams<T: Real = f64> {
    /// Mass m, kg.
    pub m: T,
    /// Yaw moment of inertia I_z, kg m².
    pub Iz: T,
    /// Added mass X_u̇, kg.
    pub X_udot: T,
    /// Added mass Y_v̇, kg.
    pub Y_vdot: T,
    /// Added inertia N_ṙ, kg m².
    pub N_rdot: T,
    /// Quadratic surge drag X_uu, kg/m.
    pub X_uu: T,
    /// Surge drag due to sway X_vv, kg/m (a placeholder value, PARAMETERS.md \[G\]).
    pub X_vv: T,
    /// Linear sway damping Y_v, kg/m.
    pub Y_v: T,
    /// Quadratic sway damping Y_v|v|, kg/m.
    pub Y_vv: T,
    /// Sway force due to yaw rate Y_r, kg.
    pub Y_r: T,
    /// Munk-type yaw moment N_v, kg.
    pub N_v: T,
    /// Quadratic yaw moment N_v|v|, kg.
    pub N_vv: T,
    /// Yaw damping N_r, kg m.
    pub N_r: T,
}

impl InfanteParams<f64> {
    /// The Infante AUV (LS07 Table II / LJ08 Table II, recovered as documented
    /// in PARAMETERS.md; X_vv is a placeholder).
    pub const INFANTE: InfanteParams<f64> = InfanteParams {
        m: 2234.5,
        Iz: 2000.0,
        X_udot: -142.0,
        Y_vdot: -1715.0,
        N_rdot: -1350.0,
        X_uu: -35.4,
        X_vv: -128.4,
        Y_v: -346.0,
        Y_vv: -667.0,
        Y_r: 103.4,
        N_v: -686.0,
        N_vv: 433.8,
        N_r: -1427.0,
    };

    /// Parameter names in a fixed order (the scenario keys).
    pub const NAMES: [&'static str; 13] = [
        "m", "Iz", "X_udot", "Y_vdot", "N_rdot", "X_uu", "X_vv", "Y_v", "Y_vv", "Y_r", "N_v",
        "N_vv", "N_r",
    ];
}

impl<T: Real> InfanteParams<T> {
    /// The parameters as an array in the order of [`Self::NAMES`].
    pub fn to_array(&self) -> [T; 13] {
        [
            self.m,
            self.Iz,
            self.X_udot,
            self.Y_vdot,
            self.N_rdot,
            self.X_uu,
            self.X_vv,
            self.Y_v,
            self.Y_vv,
            self.Y_r,
            self.N_v,
            self.N_vv,
            self.N_r,
        ]
    }

    /// Parameters from an array in the order of [`Self::NAMES`].
    pub fn from_array(a: [T; 13]) -> Self {
        InfanteParams {
            m: a[0],
            Iz: a[1],
            X_udot: a[2],
            Y_vdot: a[3],
            N_rdot: a[4],
            X_uu: a[5],
            X_vv: a[6],
            Y_v: a[7],
            Y_vv: a[8],
            Y_r: a[9],
            N_v: a[10],
            N_vv: a[11],
            N_r: a[12],
        }
    }
}

impl_cast!(InfanteParams {
    m: s,
    Iz: s,
    X_udot: s,
    Y_vdot: s,
    N_rdot: s,
    X_uu: s,
    X_vv: s,
    Y_v: s,
    Y_vv: s,
    Y_r: s,
    N_v: s,
    N_vv: s,
    N_r: s
});

impl<T: Real> Default for InfanteParams<T> {
    /// [`InfanteParams::INFANTE`].
    fn default() -> Self {
        InfanteParams::INFANTE.cast()
    }
}

/// Surge force F and yaw torque Γ.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces2<T: Real = f64> {
    /// Surge force F, N.
    pub f: T,
    /// Yaw torque Γ, N m.
    pub gamma: T,
}

/// The validated 2-D model with derived masses (SPEC §1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Infante<T: Real = f64> {
    params: InfanteParams<T>,
    /// m_u = m − X_u̇.
    pub m_u: T,
    /// m_v = m − Y_v̇.
    pub m_v: T,
    /// m_r = I_z − N_ṙ.
    pub m_r: T,
    /// m_ur = m − Y_r.
    pub m_ur: T,
    inv_m_u: T,
    inv_m_v: T,
    inv_m_r: T,
}

impl<T: Real> Infante<T> {
    /// Validate `params` and precompute the derived masses.
    ///
    /// Rejected: non-finite values, m ≤ 0, I_z ≤ 0, m_u, m_v, m_r ≤ 0, and
    /// q3 = m_ur/m_v ≥ 1 (the controllers' denominator 1 − q3 cos²β must stay
    /// positive, LS07 eq. 11).
    pub fn new(params: InfanteParams<T>) -> Result<Self, Error> {
        for (name, value) in InfanteParams::NAMES.iter().zip(params.to_array()) {
            finite(name, value)?;
        }
        positive("m", params.m)?;
        positive("Iz", params.Iz)?;
        let m_u = params.m - params.X_udot;
        let m_v = params.m - params.Y_vdot;
        let m_r = params.Iz - params.N_rdot;
        let m_ur = params.m - params.Y_r;
        for (field, value) in [("X_udot", m_u), ("Y_vdot", m_v), ("N_rdot", m_r)] {
            if !(value > T::c(0.0)) {
                return Err(Error::OutOfRange {
                    field,
                    value: value.to_f64(),
                    allowed: "values giving a positive total mass (m - X_udot, m - Y_vdot, Iz - N_rdot > 0)",
                });
            }
        }
        let q3 = m_ur / m_v;
        if !(q3 < T::c(1.0)) {
            return Err(Error::OutOfRange {
                field: "q3",
                value: q3.to_f64(),
                allowed: "q3 = (m - Y_r)/(m - Y_vdot) < 1",
            });
        }
        Ok(Infante {
            params,
            m_u,
            m_v,
            m_r,
            m_ur,
            inv_m_u: T::c(1.0) / m_u,
            inv_m_v: T::c(1.0) / m_v,
            inv_m_r: T::c(1.0) / m_r,
        })
    }

    /// The Infante preset.
    #[allow(clippy::self_named_constructors)]
    pub fn infante() -> Self {
        Self::new(InfanteParams::INFANTE.cast()).expect("the Infante<T> preset is valid")
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &InfanteParams<T> {
        &self.params
    }

    /// q1 = Y_v/m_v.
    pub fn q1(&self) -> T {
        self.params.Y_v * self.inv_m_v
    }
    /// q2 = Y_v|v|/m_v.
    pub fn q2(&self) -> T {
        self.params.Y_vv * self.inv_m_v
    }
    /// q3 = m_ur/m_v (< 1).
    pub fn q3(&self) -> T {
        self.m_ur * self.inv_m_v
    }
    /// 1/m_v.
    pub fn inv_m_v(&self) -> T {
        self.inv_m_v
    }

    /// Surge damping d_u = −X_uu u² − X_vv v².
    #[inline]
    pub fn d_u(&self, u: T, v: T) -> T {
        -self.params.X_uu * u * u - self.params.X_vv * v * v
    }
    /// Sway damping d_v = −Y_v u v − Y_v|v| v|v|.
    #[inline]
    pub fn d_v(&self, u: T, v: T) -> T {
        -self.params.Y_v * u * v - self.params.Y_vv * v * v.abs()
    }
    /// ḋ_v = −Y_v (u̇ v + u v̇) − 2 Y_v|v| |v| v̇.
    #[inline]
    pub fn d_v_dot(&self, u: T, v: T, udot: T, vdot: T) -> T {
        -self.params.Y_v * (udot * v + u * vdot) - T::c(2.0) * self.params.Y_vv * v.abs() * vdot
    }
    /// Yaw damping d_r = −N_v u v − N_v|v| v|v| − N_r u r.
    #[inline]
    pub fn d_r(&self, u: T, v: T, r: T) -> T {
        -self.params.N_v * u * v - self.params.N_vv * v * v.abs() - self.params.N_r * u * r
    }
    /// Sway acceleration v̇ = −(m_ur u r + d_v)/m_v.
    #[inline]
    pub fn v_dot(&self, u: T, v: T, r: T) -> T {
        -(self.m_ur * u * r + self.d_v(u, v)) * self.inv_m_v
    }

    /// Planar kinematics ẋ, ẏ, ψ̇_B.
    #[inline]
    fn kinematics(x: &Vector6<T>) -> (T, T, T) {
        let (s, c) = math::sin_cos(x[2]);
        (x[3] * c - x[4] * s, x[3] * s + x[4] * c, x[5])
    }
}

impl<T: Real> Plant<6, T> for Infante<T> {
    type Input = Forces2<T>;

    #[inline]
    fn derivative(&self, _t: T, x: &Vector6<T>, input: &Forces2<T>) -> Vector6<T> {
        let (u, v, r) = (x[3], x[4], x[5]);
        let (xd, yd, psid) = Self::kinematics(x);
        Vector6::new(
            xd,
            yd,
            psid,
            (input.f - self.d_u(u, v)) * self.inv_m_u,
            self.v_dot(u, v, r),
            (input.gamma - self.d_r(u, v, r)) * self.inv_m_r,
        )
    }
}

/// Commands of the kinematic controller: surge speed u and yaw rate r.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KinematicCommand<T: Real = f64> {
    /// Surge speed, m/s.
    pub u: T,
    /// Yaw rate, rad/s.
    pub r: T,
}

/// The Infante model driven kinematically (LS07 Prop. 1): u and r are set to
/// the commands at the start of every control period (a perfectly tracking
/// inner loop) and held; the sway velocity v follows the sway dynamics of
/// §1, so the sideslip the kinematic law compensates is the model's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KinematicInfante<T: Real = f64>(pub Infante<T>);

impl<T: Real> Plant<6, T> for KinematicInfante<T> {
    type Input = KinematicCommand<T>;

    #[inline]
    fn derivative(&self, _t: T, x: &Vector6<T>, _input: &KinematicCommand<T>) -> Vector6<T> {
        let (xd, yd, psid) = Infante::kinematics(x);
        Vector6::new(
            xd,
            yd,
            psid,
            T::c(0.0),
            self.0.v_dot(x[3], x[4], x[5]),
            T::c(0.0),
        )
    }

    #[inline]
    fn hold(&self, x: &mut Vector6<T>, input: &KinematicCommand<T>) {
        x[3] = input.u;
        x[5] = input.r;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_quantities_match_parameters_md() {
        let m = Infante::<f64>::infante();
        assert!((m.m_u - 2376.5).abs() < 1e-9);
        assert!((m.m_v - 3949.5).abs() < 1e-9);
        assert!((m.m_r - 3350.0).abs() < 1e-9);
        assert!((m.m_ur - 2131.1).abs() < 1e-9);
        assert!((m.q1() + 0.08761).abs() < 1e-5);
        assert!((m.q2() + 0.16888).abs() < 1e-5);
        assert!((m.q3() - 0.5396).abs() < 1e-4);
    }

    #[test]
    fn rejects_bad_models() {
        let mut p = InfanteParams::INFANTE;
        p.Y_r = -3000.0; // m_ur > m_v
        assert_eq!(Infante::new(p).unwrap_err().field(), "q3");
        let mut p = InfanteParams::INFANTE;
        p.m = -1.0;
        assert_eq!(Infante::new(p).unwrap_err().field(), "m");
        let mut p = InfanteParams::INFANTE;
        p.N_r = f64::NAN;
        assert_eq!(Infante::new(p).unwrap_err().field(), "N_r");
        let mut p = InfanteParams::INFANTE;
        p.Y_vdot = 5000.0;
        assert_eq!(Infante::new(p).unwrap_err().field(), "Y_vdot");
    }
}
