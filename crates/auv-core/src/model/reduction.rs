//! Reductions of a 6-DOF vehicle ([`SixDof`], Fossen's matrix form) to the
//! forms the controllers are designed on: the horizontal-plane 3-DOF model in
//! the Infante form (SPEC §1, extended) and the 5-DOF model in the Do & Pan
//! form (SPEC §7).
//!
//! # Horizontal plane, Infante form (extended)
//!
//! With w = p = q = 0 and φ = θ = 0 held (constant depth, wings level),
//! ν = (u, v, 0, 0, 0, r), the surge, sway and yaw rows of the 6-DOF model
//! (M ν̇ + C(ν)ν + D(ν)ν + g = τ + τ_lift + τ_cf) are written as
//!
//! ```text
//! m_u u̇ = F − d_u                 d_u = −X_uu u² − X_vv v² − X_u e^(−k U) u − X_vr v r
//! m_v v̇ = −m_ur u r − d_v + Y_Γ Γ  d_v = −Y_v u v − Y_v|v| v|v| − Y_vl v − Y_cf(v, r)
//! m_r ṙ = Γ − d_r                 d_r = −N_v u v − N_v|v| v|v| − N_r u r − N_rl r − N_r|r| r|r| − N_cf(v, r)
//! U = √(u² + v²)
//! Y_cf = −Σ_k ½ρ d C_d |v + x_k r|(v + x_k r) Δx,   N_cf = Σ_k x_k Y_k   (the 6-DOF strips, w = q = 0)
//! ```
//!
//! The first line of each d is SPEC §1's Infante model; the extension
//! ([`InfanteExtension`]: X_u, k, X_vr, Y_vl, N_rl, N_r|r|, Y_Γ and the
//! cross-flow strips Y_cf, N_cf) adds what a
//! 6-DOF vehicle such as the REMUS 100 has and the Infante form lacks
//! (PARAMETERS.md, "Reduction to the Infante form"): linear damping, the
//! rigid-body surge Coriolis term, the cross-flow in sway and yaw and the fin
//! side force Y_Γ Γ (a rudder at x_r gives N = x_r Y, so Y = Γ/x_r: Y_Γ = 1/x_r).
//! With the extension zero, [`InfanteExtended`] is the Infante model bit for
//! bit (the extension terms are not evaluated).
//!
//! The coefficients come from the 6-DOF model's own terms ([`infante_form`]):
//!
//! | 6-DOF term | Infante-form coefficient |
//! |---|---|
//! | M (rows/columns 1, 2, 6; must be diagonal) | m = M_RB,11, X_u̇ = −M_A,11, Y_v̇ = −M_A,22, I_z = M_RB,66, N_ṙ = −M_A,66 |
//! | −(C_RB(ν) + C_A(ν))ν, a quadratic form in (u, v, r), read off by evaluating it at unit velocities | X: u² → X_uu, v² → X_vv, v r → X_vr; Y: u r → m_ur = −coefficient (Y_r = m − m_ur), u v → Y_v; N: u v → N_v, u r → N_r; every other coefficient must vanish |
//! | linear damping diag(D) (surge fading as e^(−k U)) | X_u = −D₁₁, k, Y_vl = −D₂₂, N_rl = −D₆₆ |
//! | quadratic damping d_i \|ν_i\| ν_i | X_uu −= d₁ (u ≥ 0), Y_v\|v\| −= d₂, N_r\|r\| −= d₆ |
//! | hull lift and drag at α = 0: X = −½ρ S C_D0 (u² + v²) | X_uu, X_vv −= ½ρ S C_D0 |
//! | cross-flow strips | kept as strips (Y_cf, N_cf above), C_d as the 6-DOF model's or frozen at the sway speed `freeze_cross_flow_cd` |
//! | a rudder at x_r | Y_Γ = 1/x_r |
//! | g(η) at φ = θ = 0 | nothing in these rows |
//!
//! The cross-flow stays a strip sum: |v + x r|(v + x r) is not separable,
//! and the separable approximation Y_v|v| v|v| + N_r|r| r|r| (C_d at any
//! sway speed) turns the REMUS 100 34–46 % too tight (`tests/reduction.rs`,
//! negative control). What the form drops is everything out of the plane
//! (the roll and pitch the turn induces, heave, the m z_G coupling of M): the
//! turning diameters are within 2 % of the full model's (`tests/reduction.rs`).
//! Exact in the plane otherwise: the surge, sway and yaw forces equal the
//! 6-DOF model's at w = p = q = 0, φ = θ = 0 (same test file).
//!
//! # Five DOF, Do & Pan form
//!
//! [`do_pan_form`]: m11 … m66 the diagonal of M (rows 1, 2, 3, 5, 6);
//! d11 = D₁₁ e^(−k U₀) at the design speed U₀, d22, d33, d55, d66 the linear
//! damping; d_u2 = ½ρ S C_D0 + d₁, d_v2 = d₂ + c, d_w2 = d₃ + c with
//! c = −Y(v = 1, r = 0) of the strips (their separable part in sway and heave,
//! C_d at the frozen sway speed or Re → 0; the form has no strip sum),
//! d_v3 = d_w3 = 0; W the weight and GM_L = (z_G W − z_B B)/W
//! (W = B required: the form has no net vertical force). The Do & Pan form's
//! Coriolis terms are Kirchhoff's for the diagonal masses (m22 v r, −m11 u r,
//! (m11 − m22) u v, …), so a vehicle whose C_A drops the Munk entries (the
//! REMUS 100, as MSS) gets the full Kirchhoff terms in this form; dropped:
//! hull lift in heave and pitch, the off-diagonal m z_G coupling of M, the
//! cross-flow pitch and yaw damping, roll.

use super::infante::{Forces2, Infante, InfanteParams};
use super::remus100::{Actuators, Remus100};
use super::six_dof::{CrossFlow, CrossFlowCd, SixDof};
use super::{DoPan, DoPanParams, Plant};
use crate::error::{finite, non_negative, positive, Error};
use crate::math;
use crate::Real;
use nalgebra::Vector6;

/// The extension of the Infante form (force coefficients: negative values
/// damp). Zero: the Infante model of SPEC §1.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(non_snake_case)]
pub struct InfanteExtension<T: Real = f64> {
    /// Linear surge damping X_u (force X_u e^(−k U) u), kg/s.
    pub X_u: T,
    /// k of the fading e^(−k U) of X_u, s/m (≥ 0; MSS: 3).
    pub u_decay: T,
    /// Surge Coriolis coefficient X_vr (force X_vr v r), kg.
    pub X_vr: T,
    /// Linear sway damping Y_vl (force Y_vl v), kg/s.
    pub Y_vl: T,
    /// Linear yaw damping N_rl (force N_rl r), kg m²/s.
    pub N_rl: T,
    /// Quadratic yaw damping N_r|r| (force N_r|r| r|r|), kg m².
    pub N_rr: T,
    /// Sway force per unit yaw moment of the steering actuator Y_Γ (force
    /// Y_Γ Γ), 1/m (a rudder at x_r: 1/x_r).
    pub Y_gamma: T,
    /// Cross-flow drag by strips in sway and yaw (`None`: none).
    pub cross_flow: Option<CrossFlow<T>>,
    /// Water density of the cross-flow strips, kg/m³ (> 0 with `cross_flow`).
    pub rho: T,
}

impl<T: Real> InfanteExtension<T> {
    /// The coefficients in the order of [`Self::NAMES`].
    pub fn to_array(&self) -> [T; 7] {
        [
            self.X_u,
            self.u_decay,
            self.X_vr,
            self.Y_vl,
            self.N_rl,
            self.N_rr,
            self.Y_gamma,
        ]
    }

    /// The scenario names of the coefficients.
    pub const NAMES: [&'static str; 7] =
        ["X_u", "u_decay", "X_vr", "Y_vl", "N_rl", "N_rr", "Y_gamma"];

    fn is_zero(&self) -> bool {
        self.to_array().iter().all(|v| *v == T::zero()) && self.cross_flow.is_none()
    }

    /// (Y_cf, N_cf) of the strips at (v, r).
    #[inline]
    pub fn cross_flow_forces(&self, v: T, r: T) -> (T, T) {
        match &self.cross_flow {
            None => (T::zero(), T::zero()),
            Some(cf) => {
                let z = T::zero();
                let f = cf.forces(self.rho, &Vector6::new(z, v, z, z, z, r));
                (f[1], f[5])
            }
        }
    }
}

/// The Infante model with the [`InfanteExtension`] (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InfanteExtended<T: Real = f64> {
    model: Infante<T>,
    ext: InfanteExtension<T>,
    extended: bool,
}

impl<T: Real> InfanteExtended<T> {
    /// Validate (the Infante parameters as [`Infante::new`]; the extension
    /// finite, `u_decay` ≥ 0).
    pub fn new(params: InfanteParams<T>, ext: InfanteExtension<T>) -> Result<Self, Error> {
        let model = Infante::new(params)?;
        for (name, v) in InfanteExtension::<T>::NAMES.iter().zip(ext.to_array()) {
            finite(name, v)?;
        }
        non_negative("u_decay", ext.u_decay)?;
        if let Some(cf) = &ext.cross_flow {
            positive("rho", ext.rho)?;
            positive("cross_flow.length", cf.length)?;
            positive("cross_flow.diameter", cf.diameter)?;
            if cf.strips == 0 || cf.strips > 1000 {
                return Err(Error::OutOfRange {
                    field: "cross_flow.strips",
                    value: cf.strips as f64,
                    allowed: "integer in [1, 1000]",
                });
            }
            match cf.cd {
                CrossFlowCd::Constant(cd) => {
                    non_negative("cross_flow.cd", cd)?;
                }
                CrossFlowCd::Cylinder {
                    re_length,
                    viscosity,
                } => {
                    positive("cross_flow.re_length", re_length)?;
                    positive("cross_flow.viscosity", viscosity)?;
                }
            }
        }
        Ok(InfanteExtended {
            model,
            ext,
            extended: !ext.is_zero(),
        })
    }

    /// The Infante part (masses, SPEC §1 damping, q1 … q3).
    pub fn model(&self) -> &Infante<T> {
        &self.model
    }

    /// The extension.
    pub fn extension(&self) -> &InfanteExtension<T> {
        &self.ext
    }

    /// The controllers' design model at the design speed `u0` (> 0): the
    /// Infante part with the extension folded into the SPEC §1 terms where
    /// they are linear in the velocity at u = u0 —
    /// X_uu += X_u e^(−k u0)/u0, Y_v += Y_vl/u0, N_r += N_rl/u0 — and the
    /// strips' separable sway part (C_d at Re → 0) in Y_v|v|. Left out (the
    /// controller's unmodelled dynamics): X_vr, N_r|r|, the strips' mixed
    /// and yaw terms, the fin side force Y_Γ Γ.
    pub fn design_model(&self, u0: T) -> Result<Infante<T>, Error> {
        positive("design_speed", u0)?;
        let e = &self.ext;
        let mut p = *self.model.params();
        p.X_uu += e.X_u * (-e.u_decay * u0).exp() / u0;
        p.Y_v += e.Y_vl / u0;
        p.N_r += e.N_rl / u0;
        if let Some(cf) = &e.cross_flow {
            p.Y_vv -= cross_flow_sway(e.rho, cf, T::zero());
        }
        Infante::new(p)
    }

    /// Surge damping d_u (with the extension).
    #[inline]
    pub fn d_u(&self, u: T, v: T, r: T) -> T {
        let base = self.model.d_u(u, v);
        if !self.extended {
            return base;
        }
        let e = &self.ext;
        let speed = (u * u + v * v).sqrt();
        base - e.X_u * (-e.u_decay * speed).exp() * u - e.X_vr * v * r
    }

    /// Sway damping d_v (with the extension; the strips make it depend on r).
    #[inline]
    pub fn d_v(&self, u: T, v: T, r: T) -> T {
        let base = self.model.d_v(u, v);
        if !self.extended {
            return base;
        }
        base - self.ext.Y_vl * v - self.ext.cross_flow_forces(v, r).0
    }

    /// Yaw damping d_r (with the extension).
    #[inline]
    pub fn d_r(&self, u: T, v: T, r: T) -> T {
        let base = self.model.d_r(u, v, r);
        if !self.extended {
            return base;
        }
        base - self.ext.N_rl * r - self.ext.N_rr * r * r.abs() - self.ext.cross_flow_forces(v, r).1
    }
}

impl<T: Real> Plant<6, T> for InfanteExtended<T> {
    type Input = Forces2<T>;

    #[inline]
    fn derivative(&self, t: T, x: &Vector6<T>, input: &Forces2<T>) -> Vector6<T> {
        if !self.extended {
            return self.model.derivative(t, x, input);
        }
        let m = &self.model;
        let (u, v, r) = (x[3], x[4], x[5]);
        let (s, c) = math::sin_cos(x[2]);
        Vector6::new(
            u * c - v * s,
            u * s + v * c,
            r,
            (input.f - self.d_u(u, v, r)) / m.m_u,
            (-m.m_ur * u * r - self.d_v(u, v, r) + self.ext.Y_gamma * input.gamma) * m.inv_m_v(),
            (input.gamma - self.d_r(u, v, r)) / m.m_r,
        )
    }
}

/// Options of the reductions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReductionOptions<T: Real = f64> {
    /// `Some(v)`: the cross-flow C_d frozen at its value at the sway speed v
    /// (m/s, ≥ 0); `None`: the 6-DOF model's C_d (Reynolds-dependent for a
    /// cylinder).
    pub freeze_cross_flow_cd: Option<T>,
    /// Position x_r of the steering actuator (rudder) from the CO, m, giving
    /// Y_Γ = 1/x_r; `None`: Y_Γ = 0 (a pure yaw moment).
    pub rudder_x: Option<T>,
    /// Design speed U₀ at which the Do & Pan form freezes the fading linear
    /// surge damping D₁₁ e^(−k U₀), m/s (≥ 0).
    pub design_speed: T,
}

impl<T: Real> Default for ReductionOptions<T> {
    fn default() -> Self {
        ReductionOptions {
            freeze_cross_flow_cd: None,
            rudder_x: None,
            design_speed: T::zero(),
        }
    }
}

/// −(C_RB(ν) + C_A(ν)) ν in the rows (X, Y, N) at ν = (u, v, 0, 0, 0, r).
fn coriolis_plane<T: Real>(body: &SixDof<T>, u: f64, v: f64, r: f64) -> [T; 3] {
    let z = T::zero();
    let nu = Vector6::new(T::c(u), T::c(v), z, z, z, T::c(r));
    let c = body.coriolis_rigid_body(&nu) + body.coriolis_added_mass_matrix(&nu) * nu;
    [-c[0], -c[1], -c[5]]
}

/// The six coefficients (uu, vv, rr, uv, ur, vr) of the quadratic form
/// −(C_RB + C_A)ν per row (X, Y, N), read off at unit velocities.
#[allow(clippy::type_complexity)]
pub fn coriolis_coefficients<T: Real>(body: &SixDof<T>) -> [[T; 6]; 3] {
    let cuu = coriolis_plane(body, 1.0, 0.0, 0.0);
    let cvv = coriolis_plane(body, 0.0, 1.0, 0.0);
    let crr = coriolis_plane(body, 0.0, 0.0, 1.0);
    let cuv = coriolis_plane(body, 1.0, 1.0, 0.0);
    let cur = coriolis_plane(body, 1.0, 0.0, 1.0);
    let cvr = coriolis_plane(body, 0.0, 1.0, 1.0);
    let mut out = [[T::zero(); 6]; 3];
    for i in 0..3 {
        out[i] = [
            cuu[i],
            cvv[i],
            crr[i],
            cuv[i] - cuu[i] - cvv[i],
            cur[i] - cuu[i] - crr[i],
            cvr[i] - cvv[i] - crr[i],
        ];
    }
    out
}

/// The strips of `cf`, with C_d frozen at the sway speed `freeze` if given.
fn strips<T: Real>(cf: &CrossFlow<T>, freeze: Option<T>) -> CrossFlow<T> {
    match freeze {
        None => *cf,
        Some(v) => {
            let z = T::zero();
            CrossFlow {
                cd: CrossFlowCd::Constant(cf.coefficient(&Vector6::new(z, v, z, z, z, z))),
                ..*cf
            }
        }
    }
}

/// c with Y(v, 0) = −c v|v| of the strips `cf` (C_d frozen at the sway speed `v_ref`).
fn cross_flow_sway<T: Real>(rho: T, cf: &CrossFlow<T>, v_ref: T) -> T {
    let z = T::zero();
    let frozen = strips(cf, Some(v_ref));
    -frozen.forces(rho, &Vector6::new(z, T::one(), z, z, z, z))[1]
}

fn options_valid<T: Real>(opts: &ReductionOptions<T>) -> Result<(), Error> {
    if let Some(v) = opts.freeze_cross_flow_cd {
        non_negative("freeze_cross_flow_cd", v)?;
    }
    non_negative("design_speed", opts.design_speed)?;
    if let Some(x) = opts.rudder_x {
        finite("rudder_x", x)?;
        if x == T::zero() {
            return Err(Error::OutOfRange {
                field: "rudder_x",
                value: 0.0,
                allowed: "a nonzero position (Y_gamma = 1/rudder_x)",
            });
        }
    }
    Ok(())
}

fn vanishes<T: Real>(field: &'static str, c: T, scale: f64) -> Result<(), Error> {
    if c.to_f64().abs() <= 1e-9 * scale {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            field,
            value: c.to_f64(),
            allowed: "0 (a term the Infante form cannot hold)",
        })
    }
}

/// The horizontal-plane reduction of `body` in the extended Infante form
/// (module docs: every coefficient and what is dropped).
///
/// Errors: `mass_matrix` when M has off-diagonal entries among the surge,
/// sway and yaw rows (the Infante form's masses are diagonal), `coriolis`
/// when C(ν)ν has a term the form cannot hold (value: the coefficient),
/// the options' ranges, and whatever [`InfanteExtended::new`] rejects (e.g.
/// `q3` ≥ 1).
pub fn infante_form<T: Real>(
    body: &SixDof<T>,
    opts: &ReductionOptions<T>,
) -> Result<InfanteExtended<T>, Error> {
    options_valid(opts)?;
    let p = body.params();
    let m = body.mass_matrix();
    let scale = m.iter().fold(0.0_f64, |a, v| a.max(v.to_f64().abs()));
    for (i, j) in [(0, 1), (0, 5), (1, 5)] {
        let off = m[(i, j)];
        if off.to_f64().abs() > 1e-9 * scale {
            return Err(Error::OutOfRange {
                field: "mass_matrix",
                value: off.to_f64(),
                allowed: "M_12 = M_16 = M_26 = 0 (diagonal surge/sway/yaw masses)",
            });
        }
    }
    let m_rb = body.rigid_body_mass();
    let ma = &p.added_mass;
    let c = coriolis_coefficients(body);
    // (uu, vv, rr, uv, ur, vr) = indices 0 … 5; the ones the form holds:
    // X: u², v², v r; Y: u v, u r; N: u v, u r.
    let held: [&[usize]; 3] = [&[0, 1, 5], &[3, 4], &[3, 4]];
    for (coeffs, keep) in c.iter().zip(held) {
        for (k, ck) in coeffs.iter().enumerate() {
            if !keep.contains(&k) {
                vanishes("coriolis", *ck, scale)?;
            }
        }
    }
    let drag = T::c(0.5) * p.rho * p.lift_drag.area * p.lift_drag.cd0;
    let (dl, dq) = (&p.linear_damping, &p.quadratic_damping);
    let mass = p.mass;
    let m_ur = -c[1][4];
    let params = InfanteParams {
        m: mass,
        Iz: m_rb[(5, 5)],
        X_udot: -ma[(0, 0)],
        Y_vdot: -ma[(1, 1)],
        N_rdot: -ma[(5, 5)],
        X_uu: c[0][0] - drag - dq[0],
        X_vv: c[0][1] - drag,
        Y_v: c[1][3],
        Y_vv: -dq[1],
        Y_r: mass - m_ur,
        N_v: c[2][3],
        N_vv: T::zero(),
        N_r: c[2][4],
    };
    let ext = InfanteExtension {
        X_u: -dl[0],
        u_decay: p.surge_damping_decay,
        X_vr: c[0][5],
        Y_vl: -dl[1],
        N_rl: -dl[5],
        N_rr: -dq[5],
        Y_gamma: opts.rudder_x.map_or(T::zero(), |x| T::one() / x),
        cross_flow: if p.cross_flow.coefficient(&Vector6::zeros()) == T::zero()
            && matches!(p.cross_flow.cd, CrossFlowCd::Constant(_))
        {
            None
        } else {
            Some(strips(&p.cross_flow, opts.freeze_cross_flow_cd))
        },
        rho: p.rho,
    };
    InfanteExtended::new(params, ext)
}

/// The horizontal-plane reduction of a REMUS-100-type vehicle: [`infante_form`]
/// of its hull with the rudder at `fins.rudder_x` (the fin side force kept).
pub fn remus100_infante<T: Real>(
    vehicle: &Remus100<T>,
    freeze_cross_flow_cd: Option<T>,
) -> Result<InfanteExtended<T>, Error> {
    infante_form(
        vehicle.body(),
        &ReductionOptions {
            freeze_cross_flow_cd,
            rudder_x: Some(vehicle.fins().rudder_x),
            design_speed: T::zero(),
        },
    )
}

/// The 5-DOF reduction of `body` in the Do & Pan form (module docs), with
/// the input limits `tau_max` = (τ_u, τ_q, τ_r) maxima.
///
/// Errors: `buoyancy` when W ≠ B (the form has no net vertical force), the
/// options' ranges, and whatever [`DoPan::new`] rejects.
pub fn do_pan_form<T: Real>(
    body: &SixDof<T>,
    opts: &ReductionOptions<T>,
    tau_max: [T; 3],
) -> Result<DoPan<T>, Error> {
    options_valid(opts)?;
    let p = body.params();
    let w = p.weight;
    if (w - p.buoyancy).to_f64().abs() > 1e-9 * w.to_f64().abs() {
        return Err(Error::OutOfRange {
            field: "buoyancy",
            value: p.buoyancy.to_f64(),
            allowed: "B = W (the Do & Pan form is neutrally buoyant)",
        });
    }
    let m = body.mass_matrix();
    let (dl, dq) = (&p.linear_damping, &p.quadratic_damping);
    let drag = T::c(0.5) * p.rho * p.lift_drag.area * p.lift_drag.cd0;
    let cy = cross_flow_sway(
        p.rho,
        &p.cross_flow,
        opts.freeze_cross_flow_cd.unwrap_or(T::zero()),
    );
    let gm = if w == T::zero() {
        T::zero()
    } else {
        (p.r_g[2] * w - p.r_b[2] * p.buoyancy) / w
    };
    DoPan::new(DoPanParams {
        m11: m[(0, 0)],
        m22: m[(1, 1)],
        m33: m[(2, 2)],
        m55: m[(4, 4)],
        m66: m[(5, 5)],
        d11: dl[0] * (-p.surge_damping_decay * opts.design_speed).exp(),
        d22: dl[1],
        d33: dl[2],
        d55: dl[4],
        d66: dl[5],
        d_u2: drag + dq[0],
        d_v2: dq[1] + cy,
        d_v3: T::zero(),
        d_w2: dq[2] + cy,
        d_w3: T::zero(),
        W: w,
        GM_L: gm,
        tau_u_max: tau_max[0],
        tau_q_max: tau_max[1],
        tau_r_max: tau_max[2],
    })
}

/// The Infante-form reduction driven by a REMUS-100-type vehicle's propeller
/// and fins: the actuator forces of [`Remus100::actuator_forces`] at
/// ν_r = (u, v, 0, 0, 0, r) give F = X (thrust and fin drag) and Γ = N; the
/// fin side force enters through Y_Γ Γ. The plant `plant = "reduced"` of a
/// REMUS 100 scenario; no current.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatedInfante<T: Real = f64> {
    /// The reduced model.
    pub model: InfanteExtended<T>,
    /// The vehicle whose actuators drive it.
    pub vehicle: Remus100<T>,
}

impl<T: Real> ActuatedInfante<T> {
    /// (F, Γ) of the commanded actuators (saturated) at the state `x`.
    #[inline]
    pub fn forces(&self, x: &Vector6<T>, cmd: &Actuators<T>) -> Forces2<T> {
        let z = T::zero();
        let nu_r = Vector6::new(x[3], x[4], z, z, z, x[5]);
        let tau = self
            .vehicle
            .actuator_forces(&nu_r, &self.vehicle.applied(cmd));
        Forces2 {
            f: tau[0],
            gamma: tau[5],
        }
    }
}

impl<T: Real> Plant<6, T> for ActuatedInfante<T> {
    type Input = Actuators<T>;

    #[inline]
    fn derivative(&self, t: T, x: &Vector6<T>, cmd: &Actuators<T>) -> Vector6<T> {
        self.model.derivative(t, x, &self.forces(x, cmd))
    }
}

/// The 5-DOF design model of a REMUS-100-type vehicle at the design speed
/// `u0` (m/s, > 0): [`do_pan_form`] of its hull (C_d of the cross-flow at
/// Re → 0, D₁₁ faded at U₀ = u0) with the input limits the actuators give
/// at u0 ([`crate::control::Allocation::limits3`]: τ_u at rpm_max, τ_q and
/// τ_r at full fin deflection). The default `[controller.model]` of a 3-D
/// controller steering the vehicle.
pub fn remus100_do_pan<T: Real>(vehicle: &Remus100<T>, u0: T) -> Result<DoPan<T>, Error> {
    positive("design_speed", u0)?;
    let limits = crate::control::Allocation::new(*vehicle).limits3(u0);
    do_pan_form(
        vehicle.body(),
        &ReductionOptions {
            freeze_cross_flow_cd: None,
            rudder_x: None,
            design_speed: u0,
        },
        limits,
    )
}

/// The Do & Pan-form reduction driven by a REMUS-100-type vehicle's
/// propeller and fins, in the vehicle's constant current: the plant
/// `plant = "reduced"` of a 3-D steered scenario. State
/// `[x, y, z, θ, ψ, u, v, w, q, r]` (velocities over ground, as
/// [`DoPanPlant`](super::DoPanPlant) in a current).
///
/// ```text
/// ν_c = R_IBᵀ(θ, ψ) V_c,  ν_r = (u, v, w) − ν_c                    (the current, SPEC §13)
/// τ = τ_prop + τ_fins at (u_r, v_r, w_r, 0, q, r) of the applied actuators   (Remus100::actuator_forces)
/// (u̇_r, v̇_r, ẇ_r, q̇, ṙ) = the Do & Pan kinetics at ν_r with (τ_u, τ_q, τ_r) = (X, M, N)
///                         and the fins' side forces Y, Z in the sway and heave rows
/// ν̇ = ν̇_r + ν̇_c,  ν̇_c = −ω_e × ν_c;  the kinematics over ground
/// ```
///
/// Dropped with the form: roll (the propeller torque K), the off-diagonal
/// m z_G coupling, hull lift in heave and pitch, the cross-flow pitch and
/// yaw damping (module docs). Its own input limits are not used: the
/// actuators' (rpm, δ) limits are the plant's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatedDoPan<T: Real = f64> {
    /// The reduced model (its τ limits unused).
    pub model: DoPan<T>,
    /// The vehicle whose actuators drive it (and whose current it is in).
    pub vehicle: Remus100<T>,
}

impl<T: Real> ActuatedDoPan<T> {
    /// ν_c in body axes and the water-relative 6-vector (u_r, v_r, w_r, 0, q, r) at `x`.
    #[inline]
    pub fn relative_velocity(&self, x: &super::State3<T>) -> (nalgebra::Vector3<T>, Vector6<T>) {
        let c = self.vehicle.current;
        let nu_c = super::disturbance::current_body(&[c[0], c[1], c[2]], x[3], x[4]);
        let z = T::zero();
        let nu_r = Vector6::new(
            x[5] - nu_c[0],
            x[6] - nu_c[1],
            x[7] - nu_c[2],
            z,
            x[8],
            x[9],
        );
        (nu_c, nu_r)
    }

    /// The generalized force of the commanded actuators (saturated) at `x`.
    #[inline]
    pub fn forces(&self, x: &super::State3<T>, cmd: &Actuators<T>) -> Vector6<T> {
        let (_, nu_r) = self.relative_velocity(x);
        self.vehicle
            .actuator_forces(&nu_r, &self.vehicle.applied(cmd))
    }
}

impl<T: Real> Plant<10, T> for ActuatedDoPan<T> {
    type Input = Actuators<T>;

    #[inline]
    fn derivative(&self, _t: T, x: &super::State3<T>, cmd: &Actuators<T>) -> super::State3<T> {
        let (nu_c, nu_r) = self.relative_velocity(x);
        let tau = self
            .vehicle
            .actuator_forces(&nu_r, &self.vehicle.applied(cmd));
        let mut xr = *x;
        xr[5] = nu_r[0];
        xr[6] = nu_r[1];
        xr[7] = nu_r[2];
        let applied = super::Forces3 {
            tau_u: tau[0],
            tau_q: tau[4],
            tau_r: tau[5],
        };
        let z = T::zero();
        let a = self
            .model
            .kinetics(&xr, &applied, &[z, tau[1], tau[2], z, z]);
        let (theta, q, r) = (x[3], x[8], x[9]);
        let c = super::disturbance::current_body_rate(&nu_c, theta, q, r);
        let vel = self.model.inertial_velocity(x);
        super::State3::from([
            vel[0],
            vel[1],
            vel[2],
            q,
            r / math::cos(theta),
            a[0] + c[0],
            a[1] + c[1],
            a[2] + c[2],
            a[3],
            a[4],
        ])
    }
}
