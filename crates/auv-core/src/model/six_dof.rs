//! A six-degree-of-freedom underwater vehicle in Fossen's matrix form
//! (Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
//! 2nd ed. 2021, eq. 8.1 and §3.3, §4.1, §6.5, §8.4; SPEC §13 for the
//! current).
//!
//! NED inertial frame (z down), body frame {B} at the body origin CO
//! (u forward, v starboard, w down). State
//! `[x, y, z, φ, θ, ψ, u, v, w, p, q, r]` ([`State6`]: η then ν; m, rad,
//! m/s, rad/s); ν is the body-frame velocity **over ground**, as in MSS and
//! the 5-DOF model, so that η̇ = J(η) ν holds with the absolute ν.
//!
//! ```text
//! η̇ = J(Θ) ν,  J = diag(R(Θ), T(Θ))                          (Fossen eq. 2.53)
//!     R = R_z(ψ) R_y(θ) R_x(φ)
//!     T = [[1, sφ tθ, cφ tθ], [0, cφ, −sφ], [0, sφ/cθ, cφ/cθ]]  (singular at θ = ±π/2)
//!
//! ν_c = Rᵀ V_c (a constant irrotational current V_c in NED), ν_r = ν − ν_c
//! M ν̇_r + C_RB(ω) ν_r + C_A(ν_r) ν_r + D(ν_r) ν_r + g(η) = τ + τ_lift + τ_cf
//! ν̇ = ν̇_r + ν̇_c,  ν̇_c = −ω × ν_c                                (Fossen eq. 10.x, SPEC §13)
//!
//! M = M_RB + M_A,  M_RB = Hᵀ diag(m, m, m, I_x, I_y, I_z) H,  H = [[1, S(r_G)ᵀ], [0, 1]]
//! C_RB(ω) = Hᵀ [[m S(ω), 0], [0, −S(I_G ω)]] H     (linear-velocity-independent, Fossen §3.3.1)
//! C_A(ν_r) = mask ∘ [[0, −S(a₁)], [−S(a₁), −S(a₂)]],  (a₁; a₂) = M_A ν_r   (Fossen Thm 3.2)
//! D(ν_r) = diag(d_lin)·(1 with D₁₁ e^(−k U_r)) + diag(d_quad |ν_r|)
//! g(η): W at r_G, B at r_B (Fossen eq. 4.6)
//! τ_lift: hull lift and drag in the vertical plane, α = atan2(w_r, u_r)   (Beard & McLain)
//!     CL = CL_α α,  CD = CD_0 + CL²/(π e AR),  X = −cos α F_D + sin α F_L,  Z = −sin α F_D − cos α F_L
//! τ_cf: cross-flow drag by strips along the hull (Fossen §6.5):
//!     Y = −Σ ½ρ d C_d |v_r + x r|(v_r + x r) Δx,   N = Σ x Y_k,
//!     Z = −Σ ½ρ d C_d |w_r − x q|(w_r − x q) Δx,   M = −Σ x Z_k
//! ```
//!
//! Writing C_RB on ν_r is exact for a constant irrotational current because
//! C_RB depends on ω only (Fossen Property 10.1); C_RB and C_A are skew-
//! symmetric (the mask is symmetric), so with D, lift, cross-flow and g off
//! and τ = 0 the kinetic energy ½ νᵀ M ν is conserved (`tests/six_dof.rs`).
//!
//! The cross-flow heave velocity of a strip at x is w − x q (a point ahead of
//! the CO rises when the nose pitches up); MSS's `crossFlowDrag.m` writes
//! w + x q with M = −Σ x Z_k: on stations symmetric about the CO the two give
//! the same Z and M.
//!
//! Everything is generic over the scalar [`Real`] (f32 or f64), the [`Plant`]
//! implementations (RK4 through [`crate::integrate`]) included.
//! Construction validates every parameter (M symmetric positive definite,
//! the masks 0/1 and symmetric, damping ≥ 0, …) and precomputes M⁻¹. The step
//! allocates nothing (stack matrices only).

use super::Plant;
use crate::error::{Error, RunError};
use crate::real::Real;
use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};

/// State of a 6-DOF model: `[x, y, z, φ, θ, ψ, u, v, w, p, q, r]`.
pub type State6<T = f64> = SVector<T, 12>;

/// The skew-symmetric matrix S(a) with S(a) b = a × b.
#[inline]
pub fn skew<T: Real>(a: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -a[2], a[1], a[2], z, -a[0], -a[1], a[0], z)
}

/// R(Θ) = R_z(ψ) R_y(θ) R_x(φ): body to NED (Fossen eq. 2.18).
pub fn rotation<T: Real>(phi: T, theta: T, psi: T) -> Matrix3<T> {
    let (sf, cf) = crate::math::sin_cos(phi);
    let (st, ct) = crate::math::sin_cos(theta);
    let (sp, cp) = crate::math::sin_cos(psi);
    Matrix3::new(
        cp * ct,
        -sp * cf + cp * st * sf,
        sp * sf + cp * cf * st,
        sp * ct,
        cp * cf + sf * st * sp,
        -cp * sf + st * sp * cf,
        -st,
        ct * sf,
        ct * cf,
    )
}

/// Hull lift and drag in the vertical plane (Beard & McLain 2012, as MSS
/// `forceLiftDrag.m`/`coeffLiftDrag.m` with linear lift, σ = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiftDrag<T = f64> {
    /// Reference (planform) area S, m² (≥ 0; 0 switches lift and drag off).
    pub area: T,
    /// Parasitic drag coefficient CD_0 at α = 0 (≥ 0).
    pub cd0: T,
    /// Lift-curve slope CL_α, 1/rad (≥ 0).
    pub cl_alpha: T,
    /// Aspect ratio AR = b²/S (> 0).
    pub aspect_ratio: T,
    /// Oswald efficiency e of the induced drag CL²/(π e AR) (> 0).
    pub oswald: T,
}

impl<T: Real> LiftDrag<T> {
    /// No hull lift and drag (area 0; the other fields any valid value).
    pub fn off() -> Self {
        LiftDrag {
            area: T::zero(),
            cd0: T::zero(),
            cl_alpha: T::zero(),
            aspect_ratio: T::one(),
            oswald: T::one(),
        }
    }

    /// (X, Z) for the relative velocity (u_r, w_r) and speed U_r.
    #[inline]
    pub fn forces(&self, rho: T, u_r: T, w_r: T, speed: T) -> (T, T) {
        if self.area == T::zero() {
            return (T::zero(), T::zero());
        }
        let alpha = w_r.atan2(u_r);
        let cl = self.cl_alpha * alpha;
        let cd = self.cd0 + cl * cl / (T::pi() * self.oswald * self.aspect_ratio);
        let q = T::c(0.5) * rho * speed * speed * self.area;
        let (f_d, f_l) = (q * cd, q * cl);
        let (sa, ca) = crate::math::sin_cos(alpha);
        (-ca * f_d + sa * f_l, -sa * f_d - ca * f_l)
    }
}

/// The 2-D drag coefficient of a cross-flow strip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CrossFlowCd<T = f64> {
    /// A constant C_d (e.g. Hoerner's 1.198 for a circle, as PVS; 0 switches
    /// cross-flow drag off).
    Constant(T),
    /// A smooth circular cylinder: C_d(Re) of DNV-RP-C205 (the table of MSS
    /// `cylinderDrag.m`, M. Seidl 2025) times the aspect-ratio factor κ(L/d)
    /// of the sub-critical (Re < 2·10⁵) or super-critical regime, with
    /// Re = U_cf · `re_length` / `viscosity`, U_cf = √(v_r² + w_r²).
    /// MSS uses `re_length` = the hull length L and ν = 10⁻⁶ m²/s (the
    /// diameter would be the usual choice; kept for the reference numbers).
    Cylinder {
        /// Length in the Reynolds number, m (> 0).
        re_length: T,
        /// Kinematic viscosity of the water, m²/s (> 0).
        viscosity: T,
    },
}

/// C_d(Re) of a circular cylinder (DNV-RP-C205 as digitised in MSS
/// `cylinderDrag.m`): `(Re, C_d)`, interpolated linearly, held outside.
const CYLINDER_CD: [(f64, f64); 28] = [
    (10211.0405297256, 1.20769),
    (15543.5423211490, 1.20369),
    (24434.8681540938, 1.20823),
    (35719.8807222993, 1.21060),
    (60880.7508493947, 1.21093),
    (86174.7436190610, 1.20901),
    (118086.431856986, 1.21134),
    (149262.255516420, 1.21148),
    (214708.876786124, 1.21171),
    (230940.445891927, 1.20109),
    (271581.385758833, 1.16918),
    (297098.185911873, 1.11163),
    (325252.018159382, 1.00926),
    (361942.848517458, 0.89411),
    (409798.156149477, 0.70855),
    (475302.392082697, 0.53155),
    (524734.960427919, 0.40785),
    (578921.928291835, 0.32683),
    (638292.879987135, 0.28422),
    (744046.366191920, 0.29711),
    (853237.628592033, 0.32280),
    (1068685.70450627, 0.38909),
    (1393381.37138896, 0.47033),
    (1831850.38455424, 0.53878),
    (2258395.50114555, 0.58372),
    (2899011.91287642, 0.62868),
    (3663279.03082383, 0.64803),
    (4937305.49552761, 0.67808),
];
/// Aspect-ratio factor κ(L/d), sub-critical regime (DNV-RP-C205).
const KAPPA_SUB: [(f64, f64); 7] = [
    (2.0, 0.58),
    (5.0, 0.62),
    (10.0, 0.68),
    (20.0, 0.74),
    (40.0, 0.82),
    (50.0, 0.87),
    (100.0, 0.98),
];
/// Aspect-ratio factor κ(L/d), super-critical regime (DNV-RP-C205).
const KAPPA_SUPER: [(f64, f64); 7] = [
    (2.0, 0.80),
    (5.0, 0.80),
    (10.0, 0.82),
    (20.0, 0.90),
    (40.0, 0.98),
    (50.0, 0.99),
    (100.0, 1.00),
];

/// Piecewise-linear interpolation in a table sorted by x, held at the ends.
fn interp<T: Real>(table: &[(f64, f64)], x: T) -> T {
    let (x0, y0) = table[0];
    if x <= T::c(x0) {
        return T::c(y0);
    }
    for w in table.windows(2) {
        let (xa, ya) = (T::c(w[0].0), T::c(w[0].1));
        let (xb, yb) = (T::c(w[1].0), T::c(w[1].1));
        if x <= xb {
            return ya + (yb - ya) * (x - xa) / (xb - xa);
        }
    }
    T::c(table[table.len() - 1].1)
}

/// Quadrature of the cross-flow strips.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StripRule {
    /// `strips` strips of width Δx = L/strips evaluated at their midpoints.
    Midpoint,
    /// MSS's `crossFlowDrag.m`: the `strips + 1` stations x = −L/2 + kΔx,
    /// k = 0 … strips, each weighted Δx = L/strips (the ends counted whole,
    /// so the hull is effectively (strips + 1)/strips as long).
    Stations,
}

/// Cross-flow drag by strip theory along a hull of length L and diameter d,
/// centred on the body origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrossFlow<T = f64> {
    /// Hull length L, m (> 0).
    pub length: T,
    /// Hull diameter (the strips' projected height) d, m (> 0).
    pub diameter: T,
    /// Number of strips, 1 … 1000.
    pub strips: u32,
    /// Quadrature rule.
    pub rule: StripRule,
    /// The strips' drag coefficient.
    pub cd: CrossFlowCd<T>,
}

impl<T: Real> CrossFlow<T> {
    /// No cross-flow drag (C_d = 0 on one strip of a unit hull).
    pub fn off() -> Self {
        CrossFlow {
            length: T::one(),
            diameter: T::one(),
            strips: 1,
            rule: StripRule::Midpoint,
            cd: CrossFlowCd::Constant(T::zero()),
        }
    }

    /// The strip coefficient C_d for the relative velocity `nu_r`.
    pub fn coefficient(&self, nu_r: &Vector6<T>) -> T {
        match self.cd {
            CrossFlowCd::Constant(cd) => cd,
            CrossFlowCd::Cylinder {
                re_length,
                viscosity,
            } => {
                let u_cf = (nu_r[1] * nu_r[1] + nu_r[2] * nu_r[2]).sqrt();
                let re = u_cf * re_length / viscosity;
                let ar = self.length / self.diameter;
                let kappa = if re < T::c(2e5) {
                    interp(&KAPPA_SUB, ar)
                } else {
                    interp(&KAPPA_SUPER, ar)
                };
                interp(&CYLINDER_CD, re) * kappa
            }
        }
    }

    /// τ_cf = (0, Y, Z, 0, M, N) for the relative velocity `nu_r`.
    pub fn forces(&self, rho: T, nu_r: &Vector6<T>) -> Vector6<T> {
        let cd = self.coefficient(nu_r);
        let mut out = Vector6::zeros();
        if cd == T::zero() {
            return out;
        }
        let n = self.strips;
        let dx = self.length / T::c(n as f64);
        let half = T::c(0.5) * self.length;
        let c = T::c(0.5) * rho * self.diameter * cd * dx;
        let (v, w, q, r) = (nu_r[1], nu_r[2], nu_r[4], nu_r[5]);
        let (start, count) = match self.rule {
            StripRule::Midpoint => (-half + T::c(0.5) * dx, n),
            StripRule::Stations => (-half, n + 1),
        };
        let (mut y, mut z, mut m, mut nn) = (T::zero(), T::zero(), T::zero(), T::zero());
        for k in 0..count {
            let x = start + T::c(k as f64) * dx;
            let vh = v + x * r;
            let vv = w - x * q;
            let yk = -c * vh.abs() * vh;
            let zk = -c * vv.abs() * vv;
            y += yk;
            z += zk;
            nn += x * yk;
            m -= x * zk;
        }
        out[1] = y;
        out[2] = z;
        out[4] = m;
        out[5] = nn;
        out
    }
}

/// Parameters of a 6-DOF vehicle. All in SI units about the body origin CO.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SixDofParams<T = f64> {
    /// Water density ρ, kg/m³ (> 0).
    pub rho: T,
    /// Rigid-body mass m, kg (> 0).
    pub mass: T,
    /// Principal moments of inertia about the CG (I_x, I_y, I_z), kg m² (> 0).
    pub inertia: Vector3<T>,
    /// Centre of gravity r_G from the CO, m.
    pub r_g: Vector3<T>,
    /// Centre of buoyancy r_B from the CO, m.
    pub r_b: Vector3<T>,
    /// Weight W = m g, N (≥ 0; W = B = 0 switches g(η) off).
    pub weight: T,
    /// Buoyancy B, N (≥ 0).
    pub buoyancy: T,
    /// Added mass M_A (symmetric; M = M_RB + M_A must be positive definite).
    pub added_mass: Matrix6<T>,
    /// Entries of C_A kept (1) or dropped (0), symmetric (MSS drops the
    /// Munk-moment entries of the REMUS 100).
    pub ca_mask: Matrix6<T>,
    /// Linear damping diag(D), ≥ 0 (kg/s, kg m²/s).
    pub linear_damping: Vector6<T>,
    /// k in D₁₁ e^(−k U_r): linear surge damping fading with speed (MSS: 3 s/m), ≥ 0.
    pub surge_damping_decay: T,
    /// Quadratic damping: τ_i = −d_i |ν_r,i| ν_r,i, ≥ 0.
    pub quadratic_damping: Vector6<T>,
    /// Hull lift and drag.
    pub lift_drag: LiftDrag<T>,
    /// Cross-flow drag.
    pub cross_flow: CrossFlow<T>,
    /// |θ| at which the Euler-angle kinematics are refused
    /// ([`RunError::PitchLimit`]), rad, in (0, π/2). Default 85°.
    pub max_pitch: T,
}

/// A validated 6-DOF vehicle with M⁻¹ precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SixDof<T = f64> {
    params: SixDofParams<T>,
    m_rb: Matrix6<T>,
    m: Matrix6<T>,
    m_inv: Matrix6<T>,
}

fn check_finite<T: Real>(field: &'static str, v: T) -> Result<T, Error> {
    if v.to_f64().is_finite() {
        Ok(v)
    } else {
        Err(Error::NotFinite { field })
    }
}

fn check_min<T: Real>(
    field: &'static str,
    v: T,
    min: f64,
    strict: bool,
    allowed: &'static str,
) -> Result<T, Error> {
    check_finite(field, v)?;
    let x = v.to_f64();
    if (strict && x > min) || (!strict && x >= min) {
        Ok(v)
    } else {
        Err(Error::OutOfRange {
            field,
            value: x,
            allowed,
        })
    }
}

fn check_symmetric<T: Real>(field: &'static str, a: &Matrix6<T>) -> Result<(), Error> {
    let mut scale = 0.0_f64;
    for v in a.iter() {
        check_finite(field, *v)?;
        scale = scale.max(v.to_f64().abs());
    }
    for i in 0..6 {
        for j in 0..i {
            let d = (a[(i, j)] - a[(j, i)]).to_f64().abs();
            if d > 1e-9 * scale {
                return Err(Error::OutOfRange {
                    field,
                    value: d,
                    allowed: "a symmetric matrix (|A_ij - A_ji| <= 1e-9 max|A|)",
                });
            }
        }
    }
    Ok(())
}

/// M_RB = Hᵀ diag(m, m, m, I) H about the CO (Fossen eq. 3.44).
pub fn rigid_body_mass<T: Real>(mass: T, inertia: &Vector3<T>, r_g: &Vector3<T>) -> Matrix6<T> {
    let s = skew(r_g);
    let mut m = Matrix6::zeros();
    let i3 = Matrix3::from_diagonal(inertia);
    let top_left = Matrix3::identity() * mass;
    let top_right = -s * mass;
    let bottom_right = i3 - s * s * mass;
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&top_left);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&top_right);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-top_right));
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&bottom_right);
    m
}

impl<T: Real> SixDof<T> {
    /// Validate `params` and precompute M = M_RB + M_A and M⁻¹.
    pub fn new(params: SixDofParams<T>) -> Result<Self, Error> {
        let p = &params;
        check_min("rho", p.rho, 0.0, true, "(0, inf)")?;
        check_min("mass", p.mass, 0.0, true, "(0, inf)")?;
        for (name, v) in ["inertia.x", "inertia.y", "inertia.z"]
            .iter()
            .zip(p.inertia.iter())
        {
            check_min(name, *v, 0.0, true, "(0, inf)")?;
        }
        for v in p.r_g.iter() {
            check_finite("r_g", *v)?;
        }
        for v in p.r_b.iter() {
            check_finite("r_b", *v)?;
        }
        check_min("weight", p.weight, 0.0, false, "[0, inf)")?;
        check_min("buoyancy", p.buoyancy, 0.0, false, "[0, inf)")?;
        check_symmetric("added_mass", &p.added_mass)?;
        check_symmetric("ca_mask", &p.ca_mask)?;
        for v in p.ca_mask.iter() {
            if *v != T::zero() && *v != T::one() {
                return Err(Error::OutOfRange {
                    field: "ca_mask",
                    value: v.to_f64(),
                    allowed: "entries 0 or 1",
                });
            }
        }
        for v in p.linear_damping.iter() {
            check_min("linear_damping", *v, 0.0, false, "[0, inf)")?;
        }
        check_min(
            "surge_damping_decay",
            p.surge_damping_decay,
            0.0,
            false,
            "[0, inf)",
        )?;
        for v in p.quadratic_damping.iter() {
            check_min("quadratic_damping", *v, 0.0, false, "[0, inf)")?;
        }
        let ld = &p.lift_drag;
        check_min("lift_drag.area", ld.area, 0.0, false, "[0, inf)")?;
        check_min("lift_drag.cd0", ld.cd0, 0.0, false, "[0, inf)")?;
        check_min("lift_drag.cl_alpha", ld.cl_alpha, 0.0, false, "[0, inf)")?;
        check_min(
            "lift_drag.aspect_ratio",
            ld.aspect_ratio,
            0.0,
            true,
            "(0, inf)",
        )?;
        check_min("lift_drag.oswald", ld.oswald, 0.0, true, "(0, inf)")?;
        let cf = &p.cross_flow;
        check_min("cross_flow.length", cf.length, 0.0, true, "(0, inf)")?;
        check_min("cross_flow.diameter", cf.diameter, 0.0, true, "(0, inf)")?;
        if cf.strips == 0 || cf.strips > 1000 {
            return Err(Error::OutOfRange {
                field: "cross_flow.strips",
                value: cf.strips as f64,
                allowed: "integer in [1, 1000]",
            });
        }
        match cf.cd {
            CrossFlowCd::Constant(cd) => {
                check_min("cross_flow.cd", cd, 0.0, false, "[0, inf)")?;
            }
            CrossFlowCd::Cylinder {
                re_length,
                viscosity,
            } => {
                check_min("cross_flow.re_length", re_length, 0.0, true, "(0, inf)")?;
                check_min("cross_flow.viscosity", viscosity, 0.0, true, "(0, inf)")?;
            }
        }
        check_finite("max_pitch", p.max_pitch)?;
        let mp = p.max_pitch.to_f64();
        if !(mp > 0.0 && mp < core::f64::consts::FRAC_PI_2) {
            return Err(Error::OutOfRange {
                field: "max_pitch",
                value: mp,
                allowed: "(0, pi/2)",
            });
        }
        let m_rb = rigid_body_mass(p.mass, &p.inertia, &p.r_g);
        let m = m_rb + p.added_mass;
        check_symmetric("added_mass", &m)?;
        let chol = nalgebra::Cholesky::new(m).ok_or(Error::OutOfRange {
            field: "added_mass",
            value: m.symmetric_eigenvalues().min().to_f64(),
            allowed: "M = M_RB + M_A symmetric positive definite (value: its least eigenvalue)",
        })?;
        let m_inv = chol.inverse();
        Ok(SixDof {
            params,
            m_rb,
            m,
            m_inv,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &SixDofParams<T> {
        &self.params
    }

    /// M_RB about the CO.
    pub fn rigid_body_mass(&self) -> &Matrix6<T> {
        &self.m_rb
    }

    /// M = M_RB + M_A.
    pub fn mass_matrix(&self) -> &Matrix6<T> {
        &self.m
    }

    /// M⁻¹ (precomputed by Cholesky).
    pub fn mass_inverse(&self) -> &Matrix6<T> {
        &self.m_inv
    }

    /// Kinetic energy ½ νᵀ M ν of a (relative) velocity ν, J.
    pub fn kinetic_energy(&self, nu: &Vector6<T>) -> T {
        T::c(0.5) * nu.dot(&(self.m * nu))
    }

    /// C_RB(ω) ν_r, linear-velocity-independent form (Fossen §3.3.1):
    /// with v_G = v + ω × r_G, (f; m) = (m ω × v_G; ω × I_G ω), C_RB ν = (f; r_G × f + m).
    pub fn coriolis_rigid_body(&self, nu_r: &Vector6<T>) -> Vector6<T> {
        let p = &self.params;
        let v = nu_r.fixed_rows::<3>(0).into_owned();
        let w = nu_r.fixed_rows::<3>(3).into_owned();
        let v_g = v + w.cross(&p.r_g);
        let f = w.cross(&v_g) * p.mass;
        let iw = p.inertia.component_mul(&w);
        let mo = w.cross(&iw);
        let top = p.r_g.cross(&f) + mo;
        Vector6::new(f[0], f[1], f[2], top[0], top[1], top[2])
    }

    /// C_A(ν_r) with the mask applied (Fossen Theorem 3.2, MSS `m2c.m`).
    pub fn coriolis_added_mass_matrix(&self, nu_r: &Vector6<T>) -> Matrix6<T> {
        let a = self.params.added_mass * nu_r;
        let a1 = Vector3::new(a[0], a[1], a[2]);
        let a2 = Vector3::new(a[3], a[4], a[5]);
        let s1 = -skew(&a1);
        let s2 = -skew(&a2);
        let mut c = Matrix6::zeros();
        c.fixed_view_mut::<3, 3>(0, 3).copy_from(&s1);
        c.fixed_view_mut::<3, 3>(3, 0).copy_from(&s1);
        c.fixed_view_mut::<3, 3>(3, 3).copy_from(&s2);
        c.component_mul(&self.params.ca_mask)
    }

    /// D(ν_r) ν_r: linear (D₁₁ fading as e^(−k U_r)) and quadratic damping.
    pub fn damping(&self, nu_r: &Vector6<T>) -> Vector6<T> {
        let p = &self.params;
        let speed = (nu_r[0] * nu_r[0] + nu_r[1] * nu_r[1] + nu_r[2] * nu_r[2]).sqrt();
        let mut d = Vector6::zeros();
        for i in 0..6 {
            let mut lin = p.linear_damping[i];
            if i == 0 && p.surge_damping_decay != T::zero() {
                lin *= (-p.surge_damping_decay * speed).exp();
            }
            d[i] = (lin + p.quadratic_damping[i] * nu_r[i].abs()) * nu_r[i];
        }
        d
    }

    /// g(η): restoring forces of W at r_G and B at r_B (Fossen eq. 4.6).
    pub fn restoring(&self, phi: T, theta: T) -> Vector6<T> {
        let p = &self.params;
        let (sf, cf) = crate::math::sin_cos(phi);
        let (st, ct) = crate::math::sin_cos(theta);
        let (w, b) = (p.weight, p.buoyancy);
        let (g, bb) = (&p.r_g, &p.r_b);
        let mx = g[0] * w - bb[0] * b;
        let my = g[1] * w - bb[1] * b;
        let mz = g[2] * w - bb[2] * b;
        Vector6::new(
            (w - b) * st,
            -(w - b) * ct * sf,
            -(w - b) * ct * cf,
            -my * ct * cf + mz * ct * sf,
            mz * st + mx * ct * cf,
            -mx * ct * sf - my * st,
        )
    }

    /// The current in body axes ν_c = Rᵀ V_c and ν_r = ν − ν_c.
    #[inline]
    pub fn relative_velocity(&self, x: &State6<T>, current: &Vector3<T>) -> Vector6<T> {
        let r = rotation(x[3], x[4], x[5]);
        let nu_c = r.transpose() * current;
        Vector6::new(
            x[6] - nu_c[0],
            x[7] - nu_c[1],
            x[8] - nu_c[2],
            x[9],
            x[10],
            x[11],
        )
    }

    /// The hydrodynamic and restoring generalized force on ν_r at (φ, θ):
    /// −C_RB ν_r − C_A ν_r − D ν_r − g + τ_lift + τ_cf (everything but τ).
    pub fn hydrodynamics(&self, phi: T, theta: T, nu_r: &Vector6<T>) -> Vector6<T> {
        let p = &self.params;
        let speed = (nu_r[0] * nu_r[0] + nu_r[1] * nu_r[1] + nu_r[2] * nu_r[2]).sqrt();
        let (xl, zl) = p.lift_drag.forces(p.rho, nu_r[0], nu_r[2], speed);
        let mut f = p.cross_flow.forces(p.rho, nu_r);
        f[0] += xl;
        f[2] += zl;
        f - self.coriolis_rigid_body(nu_r)
            - self.coriolis_added_mass_matrix(nu_r) * nu_r
            - self.damping(nu_r)
            - self.restoring(phi, theta)
    }

    /// `Err(PitchLimit)` when |θ| ≥ `max_pitch` (or θ is not finite).
    #[inline]
    pub fn check_attitude(&self, x: &State6<T>) -> Result<(), RunError> {
        let th = x[4];
        if th.abs() < self.params.max_pitch {
            Ok(())
        } else {
            Err(RunError::PitchLimit { theta: th.to_f64() })
        }
    }

    /// ẋ for the state `x` under a constant NED current `current` and the
    /// generalized force `tau(ν_r)` of the actuators (evaluated on ν_r).
    /// `Err(PitchLimit)` when |θ| ≥ `max_pitch`.
    #[inline]
    pub fn try_derivative<F>(
        &self,
        x: &State6<T>,
        current: &Vector3<T>,
        tau: F,
    ) -> Result<State6<T>, RunError>
    where
        F: FnOnce(&Vector6<T>) -> Vector6<T>,
    {
        self.check_attitude(x)?;
        Ok(self.derivative_unchecked(x, current, tau))
    }

    /// [`Self::try_derivative`] without the pitch check (non-finite at θ = ±π/2).
    #[inline]
    pub fn derivative_unchecked<F>(&self, x: &State6<T>, current: &Vector3<T>, tau: F) -> State6<T>
    where
        F: FnOnce(&Vector6<T>) -> Vector6<T>,
    {
        let (phi, theta, psi) = (x[3], x[4], x[5]);
        let r = rotation(phi, theta, psi);
        let nu_c = r.transpose() * current;
        let nu_r = Vector6::new(
            x[6] - nu_c[0],
            x[7] - nu_c[1],
            x[8] - nu_c[2],
            x[9],
            x[10],
            x[11],
        );
        let force = self.hydrodynamics(phi, theta, &nu_r) + tau(&nu_r);
        let acc = self.m_inv * force;
        // ν̇_c = −ω × ν_c for a constant NED current.
        let w = Vector3::new(x[9], x[10], x[11]);
        let nu_c_dot = -w.cross(&nu_c);
        let v = Vector3::new(x[6], x[7], x[8]);
        let pos = r * v;
        let (sf, cf) = crate::math::sin_cos(phi);
        let (st, ct) = crate::math::sin_cos(theta);
        let (p, q, rr) = (x[9], x[10], x[11]);
        let tt = st / ct;
        let mut d = State6::zeros();
        d[0] = pos[0];
        d[1] = pos[1];
        d[2] = pos[2];
        d[3] = p + (sf * q + cf * rr) * tt;
        d[4] = cf * q - sf * rr;
        d[5] = (sf * q + cf * rr) / ct;
        d[6] = acc[0] + nu_c_dot[0];
        d[7] = acc[1] + nu_c_dot[1];
        d[8] = acc[2] + nu_c_dot[2];
        d[9] = acc[3];
        d[10] = acc[4];
        d[11] = acc[5];
        d
    }
}

/// A generalized force τ = (X, Y, Z, K, M, N) in body axes (N, N m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces6<T = f64>(pub [T; 6]);

/// A 6-DOF vehicle driven by an ideal generalized force, in a constant current.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SixDofPlant<T = f64> {
    /// The vehicle.
    pub body: SixDof<T>,
    /// Constant NED current V_c, m/s.
    pub current: Vector3<T>,
}

impl<T: Real> Plant<12, T> for SixDofPlant<T> {
    type Input = Forces6<T>;

    /// Non-finite beyond the pitch limit (see [`SixDof::check_attitude`]).
    #[inline]
    fn derivative(&self, _t: T, x: &State6<T>, input: &Forces6<T>) -> State6<T> {
        match self
            .body
            .try_derivative(x, &self.current, |_| Vector6::from(input.0))
        {
            Ok(d) => d,
            Err(_) => State6::from_element(T::c(f64::NAN)),
        }
    }
}
