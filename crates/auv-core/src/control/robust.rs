//! Robust hybrid adaptive/switching path-following controller (LJ08 §III-D;
//! SPEC §6).
//!
//! Parameter groups of the kinematic reference, from
//! v̇ = −q3 u r + q1 u v + q2 v|v|:
//!
//! ```text
//! q1 = Y_v/m_v,  q2 = Y_v|v|/m_v,  q3 = m_ur/m_v
//! g1 = u² v/v_t²,  g2 = u v|v|/v_t²,  g3 = u²/v_t² = cos²β
//! β̇ = q1 g1 + q2 g2 − q3 g3 r − v u̇/v_t²
//! ```
//!
//! Kinematic reference with estimates q̂ (fixed-point form, LJ08 eq. 19–20):
//!
//! ```text
//! r̃_d = [f_r − q̂1 g1 − q̂2 g2 + v u̇/v_t²] / (1 − q̂3 g3),   f_r = δ̇ − k1(ψ−δ) + c_c ṡ
//! ```
//!
//! Switching (LJ08 eq. 28, with the q3 rule derived from the cross term
//! (ψ−δ)(Δq1 g1 + Δq2 g2 − Δq3 g3 r), Δq = q − q̂, made ≤ 0):
//!
//! ```text
//! q̂1 = q1_hi if (ψ−δ) g1 > 0 else q1_lo;   q̂2 likewise with g2
//! q̂3 = q3_lo if (ψ−δ) r > 0 else q3_hi      (LJ08 as printed: the opposite)
//! ```
//!
//! Surge (LJ08 eq. 24–25): F = d̂ᵀl, d = [m_u, X_uu, X_vv],
//! l = [u̇_d − k4(u−u_d), −u², −v²], d̂̇ = −λ_d ⊙ (u − u_d) l.
//!
//! Yaw (LJ08 eq. 21–23): with q̂ held between switches, ṙ̃_d is affine in the
//! unknown v̇, ṙ̃_d = R0 + R_v̇ v̇ (R0, R_v̇ from the measured state and the
//! commanded u̇, ü). With ε̃ = r − r̃_d:
//!
//! ```text
//! Γ = p̂ᵀ f,  p = [m_r, m_r q3, m_r q1, m_r q2, N_v, N_v|v|, N_r]
//! f = [R0 − k3 ε̃ − k5(ψ−δ), −R_v̇ u r, R_v̇ u v, R_v̇ v|v|, −u v, −v|v|, −u r]
//! p̂̇ = −λ_p ⊙ ε̃ f
//! ```
//! The "lyapunov" variant uses f1 = R0 − k3 ε̃ − k5 (1 − q̂3 g3)(ψ−δ), which
//! cancels the cross term −k5 q̂3 g3 (ψ−δ) ε̃ that the paper's form leaves in
//! the composite V̇ (SPEC §6).
//!
//! R0 and R_v̇ are obtained without a separate hand derivation of each
//! coefficient: every rate in the chain (v̇_t, β̇, ψ̇, s̈, ÿ1, δ̈, ġᵢ) is affine
//! in v̇, with no product of two v̇-dependent factors, so ṙ̃_d evaluated at
//! v̇ = 0 gives R0 and the difference at v̇ = 1 gives R_v̇ exactly. The chain
//! itself is the one of SPEC §5, checked against finite differences.
//!
//! Estimates are advanced by forward Euler over the control period after the
//! command is computed, then (optionally) projected onto user intervals.
//!
//! ## Ground velocity (issue 9 item 4, SPEC §13; [`Robust::with_velocity`])
//!
//! The kinematic layer may use the ground velocity ν_g = (u_g, v_g) =
//! (u + a, v + b), (a, b) = R(ψ_B)ᵀ V_c the current in body axes; the kinetic
//! rows (sway model, Γ, F) stay water-relative. With u̇_g = u̇ + r b and
//! v̇_g = v̇ − r a (constant current: ȧ = r b, ḃ = −r a) and the sway model
//! v̇ = q1 u v + q2 v|v| − q3 u r,
//!
//! ```text
//! β̇_g = (u_g v̇_g − v_g u̇_g)/v_t² = q1 g1 + q2 g2 − q3 g3 r − c r − w
//! g1 = u_g u v/v_t²,  g2 = u_g v|v|/v_t²,  g3 = u_g u/v_t²,  w = v_g u̇/v_t²
//! c = (a u_g + b v_g)/v_t²,  h := 1 − c = (u u_g + v v_g)/v_t²
//! ψ̇ = r + β̇_g − c_c ṡ = (h − q3 g3) r + q1 g1 + q2 g2 − w − c_c ṡ
//! r̃_d = [f_r − q̂1 g1 − q̂2 g2 + w] / (h − q̂3 g3)
//! ```
//!
//! (v_t, ψ, ṡ, f_r of the ground velocity). The regressors keep their place
//! in the law, the denominator gains the known factor h (1 without current).
//! With r = r̃_d + ε̃, ψ̇ − δ̇ = −k1(ψ−δ) + Δq1 g1 + Δq2 g2 − Δq3 g3 r +
//! (h − q̂3 g3) ε̃: the switching cross term is the same (σ3 = (ψ−δ) r sgn g3;
//! g3 > 0 while u u_g > 0) and the "lyapunov" variant's coupling is the new
//! denominator, so V̇ keeps its form; the "paper" variant's residual cross
//! term becomes −k5 (c + q̂3 g3)(ψ−δ) ε̃. The rate ṙ̃_d is again affine in the
//! water-relative v̇ (v̇_g = v̇ − r a enters linearly; ü = −k4 u̇ has no ṙ):
//!
//! ```text
//! ġ1 = (u̇_g u v + u_g u̇ v + u_g u v̇)/v_t² − k g1,   ġ2 = (u̇_g v|v| + 2 u_g |v| v̇)/v_t² − k g2
//! ġ3 = (u̇_g u + u_g u̇)/v_t² − k g3,   ẇ = (v̇_g u̇ + v_g ü)/v_t² − k w
//! ḣ = (u̇ u_g + u u̇_g + v̇ v_g + v v̇_g)/v_t² − k h,   k = 2 v̇_t/v_t,  v̇_t = (u_g u̇_g + v_g v̇_g)/v_t
//! ```
//!
//! so R0 and R_v̇ come out as in still water, and the yaw regressor f keeps its
//! entries (they multiply the water-relative kinetic terms).

use super::kinematic::{layer1, layer1_in_current, Layer1};
use super::{
    check_input, check_mu0, Controller, Diagnostics2, Gains2, GroundFix, VelocityRef, WrapCounter,
    MIN_DENOMINATOR,
};
use crate::error::{finite, Error, RunError};
use crate::guidance::{advance_target_at, project_target, ApproachAngle};
use crate::math;
use crate::model::{Forces2, Infante};
use crate::path::Path;
use crate::Real;
use nalgebra::{SVector, Vector6};

/// Form of the first regressor entry f1.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Variant {
    /// LJ08 as published: f1 = R0 − k3 ε̃ − k5(ψ−δ).
    #[default]
    Paper,
    /// f1 = R0 − k3 ε̃ − k5(1 − q̂3 g3)(ψ−δ): cancels the cross term exactly.
    Lyapunov,
}

/// Switching rule of q̂3.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Q3Rule {
    /// q̂3 = q3_lo if (ψ−δ) r > 0 else q3_hi (derived; makes the cross term ≤ 0).
    #[default]
    Derived,
    /// LJ08 eq. 28 as printed: q̂3 = q3_hi if (ψ−δ) r > 0 else q3_lo.
    Lj08Printed,
}

/// Intervals onto which the adapted estimates are projected.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection<T: Real = f64> {
    /// [lo, hi] for each of the seven p̂.
    pub p: [[T; 2]; 7],
    /// [lo, hi] for each of the three d̂.
    pub d: [[T; 2]; 3],
}

/// Configuration of the robust controller. The defaults are the paper's law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustConfig<T: Real = f64> {
    /// u_d, k1..k5, k_δ, ψ_a as for the dynamic controller.
    pub gains: Gains2<T>,
    /// Switching bounds [lo, hi] of q1, q2, q3.
    pub q_bounds: [[T; 2]; 3],
    /// Adaptation gains of p̂ (≥ 0; 0 switches a parameter's adaptation off).
    pub lambda_p: [T; 7],
    /// Adaptation gains of d̂ (≥ 0).
    pub lambda_d: [T; 3],
    /// f1 form.
    pub variant: Variant,
    /// q̂3 rule.
    pub q3_rule: Q3Rule,
    /// `false`: q̂ fixed at the controller model's q (no switching).
    pub switching: bool,
    /// Shortest time between two switches of one q̂ᵢ, s (0: none).
    pub dwell_time: T,
    /// Hysteresis band on each switching function σ1 = (ψ−δ)g1, σ2 = (ψ−δ)g2,
    /// σ3 = (ψ−δ)r (0: none). Within the band the estimate keeps its value.
    pub hysteresis: [T; 3],
    /// Optional projection of p̂, d̂.
    pub projection: Option<Projection<T>>,
    /// Anti-windup (default on): when the actuators report an applied
    /// command that differs from this tick's ([`Controller::observe_applied`]:
    /// a magnitude or rate limit), the tick's adaptation of the estimates of
    /// that input is undone — d̂ for F, p̂ for Γ (conditional integration:
    /// the estimates are frozen while the input is saturated). `false`: the
    /// unprotected law, whose estimates drift under saturation.
    pub anti_windup: bool,
}

/// Default adaptation gains of p̂ (LJ08 Table V is not recovered): chosen on
/// the bundled LJ08 Fig. 7–14 scenario, where the RMS of y1 over the last
/// half is 2.6e-7 m at λ_p = 20, 1.9e-7 m at 30 and 6.2e-7 m at 50
/// (docs/controllers/robust.md, asserted by tests/test_robust.py;
/// `examples/robust_sensitivity.rs`).
pub const DEFAULT_LAMBDA_P: [f64; 7] = [30.0; 7];
/// Default adaptation gains of d̂: fast enough to identify X_uu within the run.
pub const DEFAULT_LAMBDA_D: [f64; 3] = [100.0; 3];
/// Default switching bounds [lo, hi] of q1 = Y_v/m_v, q2 = Y_v|v|/m_v,
/// q3 = m_ur/m_v: LJ08 §IV (PARAMETERS.md).
pub const LJ08_Q_BOUNDS: [[f64; 2]; 3] = [[-0.1051, -0.0526], [-0.2534, -0.0676], [0.5, 0.7]];

/// Field names used in errors.
const Q_FIELDS: [&str; 3] = ["q1", "q2", "q3"];

impl<T: Real> RobustConfig<T> {
    /// The paper's law with the given switching bounds and adaptation gains.
    pub fn new(
        gains: Gains2<T>,
        q_bounds: [[T; 2]; 3],
        lambda_p: [T; 7],
        lambda_d: [T; 3],
    ) -> Self {
        RobustConfig {
            gains,
            q_bounds,
            lambda_p,
            lambda_d,
            variant: Variant::Paper,
            q3_rule: Q3Rule::Derived,
            switching: true,
            dwell_time: T::c(0.0),
            hysteresis: [T::c(0.0); 3],
            projection: None,
            anti_windup: true,
        }
    }

    fn validate(&self) -> Result<ApproachAngle<T>, Error> {
        let approach = self.gains.validate(true)?;
        for (i, b) in self.q_bounds.iter().enumerate() {
            finite(Q_FIELDS[i], b[0])?;
            finite(Q_FIELDS[i], b[1])?;
            if !(b[0] < b[1]) {
                return Err(Error::OutOfRange {
                    field: Q_FIELDS[i],
                    value: b[0].to_f64(),
                    allowed: "[lo, hi] with lo < hi",
                });
            }
        }
        if !(self.q_bounds[2][1] < T::c(1.0)) {
            return Err(Error::OutOfRange {
                field: "q3",
                value: self.q_bounds[2][1].to_f64(),
                allowed: "upper bound < 1 (the denominator 1 - q3 g3 must stay positive)",
            });
        }
        for &l in &self.lambda_p {
            nonneg("lambda_p", l)?;
        }
        for &l in &self.lambda_d {
            nonneg("lambda_d", l)?;
        }
        nonneg("dwell_time", self.dwell_time)?;
        for &h in &self.hysteresis {
            nonneg("hysteresis", h)?;
        }
        Ok(approach)
    }
}

fn nonneg<T: Real>(field: &'static str, v: T) -> Result<T, Error> {
    crate::error::non_negative(field, v)
}

/// The kinematic reference and its rate, ṙ̃_d = R0 + R_v̇ v̇.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reference<T: Real = f64> {
    /// r̃_d, rad/s.
    pub r_tilde_d: T,
    /// R0 (ṙ̃_d at v̇ = 0), rad/s².
    pub r0: T,
    /// R_v̇ = ∂ṙ̃_d/∂v̇, rad/m.
    pub r_vdot: T,
    /// 1 − q̂3 g3.
    pub denominator: T,
    /// g1, g2, g3.
    pub g: [T; 3],
    /// ψ − δ.
    pub e: T,
    /// Commanded surge acceleration u̇.
    pub udot: T,
    /// Geometric errors s1, y1 (m), ψ, δ (rad), total speed v_t, target rate ṡ.
    pub s1: T,
    pub y1: T,
    pub psi: T,
    pub delta: T,
    pub vt: T,
    pub sdot: T,
}

/// g1 = u² v/v_t², g2 = u v|v|/v_t², g3 = u²/v_t².
#[inline]
fn regressors<T: Real>(u: T, v: T, vt2: T) -> [T; 3] {
    [u * u * v / vt2, u * v * v.abs() / vt2, u * u / vt2]
}

/// The ground-velocity regressors g1 = u_g u v/v_t², g2 = u_g v|v|/v_t²,
/// g3 = u_g u/v_t² (v_t = |ν_g|).
#[inline]
fn regressors_ground<T: Real>(u: T, v: T, ug: T, vt2: T) -> [T; 3] {
    [ug * u * v / vt2, ug * v * v.abs() / vt2, ug * u / vt2]
}

/// The robust controller of LJ08. Output: (F, Γ).
#[derive(Clone, Debug, PartialEq)]
pub struct Robust<P, T: Real = f64> {
    model: Infante<T>,
    path: P,
    cfg: RobustConfig<T>,
    approach: ApproachAngle<T>,
    mu0: T,
    mu: T,
    wraps: WrapCounter<T>,
    p0: [T; 7],
    d0: [T; 3],
    p_hat: SVector<T, 7>,
    d_hat: SVector<T, 3>,
    q_hat: [T; 3],
    /// Which bound each q̂ᵢ sits on (`None` before the first tick).
    q_hi: [Option<bool>; 3],
    last_switch: [T; 3],
    switches: [u64; 3],
    t: T,
    /// p̂, d̂ before the last tick's adaptation (for the anti-windup freeze).
    p_prev: SVector<T, 7>,
    d_prev: SVector<T, 3>,
    /// Ticks whose adaptation was undone for a saturated F, Γ.
    frozen: [u64; 2],
    ground: GroundFix<T>,
}

impl<P: Path<2, T>, T: Real> Robust<P, T> {
    /// Controller with its own `model` (the initial p̂, d̂ come from it), the
    /// path, the configuration and the initial target parameter `mu0`.
    pub fn new(model: Infante<T>, path: P, cfg: RobustConfig<T>, mu0: T) -> Result<Self, Error> {
        let approach = cfg.validate()?;
        let mu0 = check_mu0(mu0)?;
        let p0 = Self::p_of(&model);
        let d0 = Self::d_of(&model);
        if let Some(proj) = &cfg.projection {
            for (i, b) in proj.p.iter().enumerate() {
                check_interval("p_bounds", *b, p0[i])?;
            }
            for (i, b) in proj.d.iter().enumerate() {
                check_interval("d_bounds", *b, d0[i])?;
            }
        }
        let q_fixed = [model.q1(), model.q2(), model.q3()];
        Ok(Robust {
            model,
            path,
            cfg,
            approach,
            mu0,
            mu: mu0,
            wraps: WrapCounter::default(),
            p0,
            d0,
            p_hat: SVector::from(p0),
            d_hat: SVector::from(d0),
            q_hat: q_fixed,
            q_hi: [None; 3],
            last_switch: [-T::INFINITY; 3],
            switches: [0; 3],
            t: T::c(0.0),
            p_prev: SVector::from(p0),
            d_prev: SVector::from(d0),
            frozen: [0; 2],
            ground: GroundFix::default(),
        })
    }

    /// The velocity the kinematic layer uses (default [`VelocityRef::Water`]).
    /// With [`VelocityRef::Ground`] the reference is that of the module
    /// documentation's ground-velocity section: regressors and errors of
    /// ν_g, denominator h − q̂3 g3.
    pub fn with_velocity(mut self, velocity: VelocityRef) -> Self {
        self.ground.mode = velocity;
        self
    }

    /// The velocity the kinematic layer uses.
    pub fn velocity(&self) -> VelocityRef {
        self.ground.mode
    }

    /// p = [m_r, m_r q3, m_r q1, m_r q2, N_v, N_v|v|, N_r] of a model.
    pub fn p_of(m: &Infante<T>) -> [T; 7] {
        let p = m.params();
        [
            m.m_r,
            m.m_r * m.q3(),
            m.m_r * m.q1(),
            m.m_r * m.q2(),
            p.N_v,
            p.N_vv,
            p.N_r,
        ]
    }

    /// d = [m_u, X_uu, X_vv] of a model.
    pub fn d_of(m: &Infante<T>) -> [T; 3] {
        [m.m_u, m.params().X_uu, m.params().X_vv]
    }

    /// Current estimates q̂ = (q̂1, q̂2, q̂3).
    pub fn q_hat(&self) -> [T; 3] {
        self.q_hat
    }
    /// Current p̂.
    pub fn p_hat(&self) -> [T; 7] {
        self.p_hat.into()
    }
    /// Current d̂.
    pub fn d_hat(&self) -> [T; 3] {
        self.d_hat.into()
    }
    /// Number of switches of each q̂ᵢ so far.
    pub fn switches(&self) -> [u64; 3] {
        self.switches
    }
    /// Ticks whose adaptation the anti-windup undid, for F (d̂) and Γ (p̂).
    pub fn frozen(&self) -> [u64; 2] {
        self.frozen
    }
    /// The current virtual-target parameter μ.
    pub fn mu(&self) -> T {
        self.mu
    }
    /// The configuration.
    pub fn config(&self) -> &RobustConfig<T> {
        &self.cfg
    }
    /// The controller's model.
    pub fn model(&self) -> &Infante<T> {
        &self.model
    }
    /// The path followed.
    pub fn path(&self) -> &P {
        &self.path
    }

    /// The first layer at state `x`, target `mu` (the denominator there is
    /// left at 1: the robust law forms its own, 1 − q̂3 g3).
    ///
    /// With the current `nc` = (a, b) (ground velocity) the layer is that of
    /// [`layer1_in_current`] with q3 = 0 and v̇ = 0: its `denominator` is then
    /// h = (u u_g + v v_g)/v_t², its `udot` u̇_g = u̇ + r b, its `vdot` −r a.
    fn geometry(&self, x: &Vector6<T>, mu: T, nc: Option<[T; 2]>) -> Result<Layer1<T>, RunError> {
        let g = &self.cfg.gains;
        let udot = -g.k4 * (x[3] - g.u_d);
        match nc {
            None => layer1(
                &self.path,
                g,
                &self.approach,
                x,
                mu,
                T::c(0.0),
                udot,
                T::c(0.0),
            ),
            Some(nc) => layer1_in_current(
                &self.path,
                g,
                &self.approach,
                x,
                mu,
                T::c(0.0),
                udot,
                T::c(0.0),
                nc,
            ),
        }
    }

    /// The switching functions' regressors and yaw rate: (g, r), water or
    /// ground (σ3 = (ψ−δ) r sgn g3).
    fn switching_inputs(x: &Vector6<T>, l: &Layer1<T>, nc: Option<[T; 2]>) -> ([T; 3], T) {
        let vt2 = l.vt * l.vt;
        match nc {
            None => (regressors(x[3], x[4], vt2), x[5]),
            Some([a, _]) => {
                let g = regressors_ground(x[3], x[4], x[3] + a, vt2);
                (g, if g[2] < T::c(0.0) { -x[5] } else { x[5] })
            }
        }
    }

    /// The kinematic reference r̃_d and its rate coefficients R0, R_v̇ at
    /// state `x`, target `mu`, with the estimates `q_hat` held.
    pub fn reference(
        &self,
        x: &Vector6<T>,
        mu: T,
        q_hat: [T; 3],
    ) -> Result<Reference<T>, RunError> {
        let l = self.geometry(x, mu, None)?;
        self.reference_from(l, x, q_hat)
    }

    /// The ground-velocity reference (module documentation) with the current
    /// `nc` = (a, b) in body axes: r̃_d and ṙ̃_d = R0 + R_v̇ v̇ (v̇ the
    /// water-relative sway acceleration), denominator h − q̂3 g3.
    pub fn reference_in_current(
        &self,
        x: &Vector6<T>,
        mu: T,
        q_hat: [T; 3],
        nc: [T; 2],
    ) -> Result<Reference<T>, RunError> {
        let l = self.geometry(x, mu, Some(nc))?;
        self.reference_ground(l, x, q_hat, nc)
    }

    fn reference_any(
        &self,
        l: Layer1<T>,
        x: &Vector6<T>,
        q_hat: [T; 3],
        nc: Option<[T; 2]>,
    ) -> Result<Reference<T>, RunError> {
        match nc {
            None => self.reference_from(l, x, q_hat),
            Some(nc) => self.reference_ground(l, x, q_hat, nc),
        }
    }

    fn reference_ground(
        &self,
        mut l: Layer1<T>,
        x: &Vector6<T>,
        q_hat: [T; 3],
        nc: [T; 2],
    ) -> Result<Reference<T>, RunError> {
        let g = &self.cfg.gains;
        let [a, b] = nc;
        let (u, v, r) = (x[3], x[4], x[5]);
        let (ug, vg) = (u + a, v + b);
        let mut xg = *x;
        xg[3] = ug;
        xg[4] = vg;
        let udot = -g.k4 * (u - g.u_d);
        let uddot = -g.k4 * udot;
        let ugdot = l.udot; // u̇ + r b
        let vt = l.vt;
        let vt2 = vt * vt;
        let [g1, g2, g3] = regressors_ground(u, v, ug, vt2);
        let h = l.denominator; // (u u_g + v v_g)/v_t²
        let den = h - q_hat[2] * g3;
        if !(den > T::c(MIN_DENOMINATOR)) {
            return Err(RunError::SingularDenominator {
                value: den.to_f64(),
            });
        }
        let e = l.psi - l.delta;
        let f_r = l.deltadot - g.k1 * e + l.cc * l.sdot;
        let w = vg * udot / vt2; // v_g u̇ / v_t²
        let num = f_r - q_hat[0] * g1 - q_hat[1] * g2 + w;
        let r_tilde_d = num / den;

        // ṙ̃_d at an assumed water-relative v̇ (affine in v̇).
        let mut rate = |vdot: T| {
            let vgdot = vdot - r * a;
            l.set_vdot(&xg, vgdot);
            let (sddot, _y1ddot, deltaddot) = l.second_order(g.k2);
            let fr_dot =
                deltaddot - g.k1 * (l.psidot - l.deltadot) + l.gc * l.sdot * l.sdot + l.cc * sddot;
            let k = T::c(2.0) * l.vtdot / vt;
            let g1dot = (ugdot * u * v + ug * udot * v + ug * u * vdot) / vt2 - k * g1;
            let g2dot = (ugdot * v * v.abs() + T::c(2.0) * ug * v.abs() * vdot) / vt2 - k * g2;
            let g3dot = (ugdot * u + ug * udot) / vt2 - k * g3;
            let wdot = (vgdot * udot + vg * uddot) / vt2 - k * w;
            let hdot = (udot * ug + u * ugdot + vdot * vg + v * vgdot) / vt2 - k * h;
            let num_dot = fr_dot - q_hat[0] * g1dot - q_hat[1] * g2dot + wdot;
            let den_dot = hdot - q_hat[2] * g3dot;
            (num_dot - r_tilde_d * den_dot) / den
        };
        let r0 = rate(T::c(0.0));
        let r_vdot = rate(T::c(1.0)) - r0;
        l.set_vdot(&xg, -r * a);
        Ok(Reference {
            r_tilde_d,
            r0,
            r_vdot,
            denominator: den,
            g: [g1, g2, g3],
            e,
            udot,
            s1: l.s1,
            y1: l.y1,
            psi: l.psi,
            delta: l.delta,
            vt,
            sdot: l.sdot,
        })
    }

    fn reference_from(
        &self,
        mut l: Layer1<T>,
        x: &Vector6<T>,
        q_hat: [T; 3],
    ) -> Result<Reference<T>, RunError> {
        let g = &self.cfg.gains;
        let (u, v) = (x[3], x[4]);
        let udot = l.udot;
        let uddot = -g.k4 * udot;
        let vt = l.vt;
        let vt2 = vt * vt;
        let [g1, g2, g3] = regressors(u, v, vt2);
        let den = T::c(1.0) - q_hat[2] * g3;
        if !(den > T::c(MIN_DENOMINATOR)) {
            return Err(RunError::SingularDenominator {
                value: den.to_f64(),
            });
        }
        let e = l.psi - l.delta;
        let f_r = l.deltadot - g.k1 * e + l.cc * l.sdot;
        let w = v * udot / vt2; // v u̇ / v_t²
        let num = f_r - q_hat[0] * g1 - q_hat[1] * g2 + w;
        let r_tilde_d = num / den;

        // ṙ̃_d at an assumed v̇ (affine in v̇).
        let mut rate = |vdot: T| {
            l.set_vdot(x, vdot);
            let (sddot, _y1ddot, deltaddot) = l.second_order(g.k2);
            let fr_dot =
                deltaddot - g.k1 * (l.psidot - l.deltadot) + l.gc * l.sdot * l.sdot + l.cc * sddot;
            // d/dt (· / v_t²) contributes −2 (v̇_t / v_t) (·).
            let k = T::c(2.0) * l.vtdot / vt;
            let g1dot = (T::c(2.0) * u * udot * v + u * u * vdot) / vt2 - k * g1;
            let g2dot = (udot * v * v.abs() + T::c(2.0) * u * v.abs() * vdot) / vt2 - k * g2;
            let g3dot = T::c(2.0) * u * udot / vt2 - k * g3;
            let wdot = (vdot * udot + v * uddot) / vt2 - k * w;
            let num_dot = fr_dot - q_hat[0] * g1dot - q_hat[1] * g2dot + wdot;
            let den_dot = -q_hat[2] * g3dot;
            (num_dot - r_tilde_d * den_dot) / den
        };
        let r0 = rate(T::c(0.0));
        let r_vdot = rate(T::c(1.0)) - r0;
        l.set_vdot(x, T::c(0.0));
        Ok(Reference {
            r_tilde_d,
            r0,
            r_vdot,
            denominator: den,
            g: [g1, g2, g3],
            e,
            udot,
            s1: l.s1,
            y1: l.y1,
            psi: l.psi,
            delta: l.delta,
            vt,
            sdot: l.sdot,
        })
    }

    /// The command at state `x` and target `mu` with the current estimates
    /// q̂, p̂, d̂ held (no switching, no adaptation, nothing advanced); also
    /// returns the reference and ε̃ = r − r̃_d. For analysis and tests of the
    /// continuous-time law.
    pub fn evaluate(
        &self,
        x: &Vector6<T>,
        mu: T,
    ) -> Result<(Forces2<T>, Reference<T>, T), RunError> {
        let rf = self.reference(x, mu, self.q_hat)?;
        let (cmd, _, _, eps) = self.law(x, &rf)?;
        Ok((cmd, rf, eps))
    }

    /// [`Self::evaluate`] with the ground-velocity reference in the current
    /// `nc` = (a, b) (body axes).
    pub fn evaluate_in_current(
        &self,
        x: &Vector6<T>,
        mu: T,
        nc: [T; 2],
    ) -> Result<(Forces2<T>, Reference<T>, T), RunError> {
        let rf = self.reference_in_current(x, mu, self.q_hat, nc)?;
        let (cmd, _, _, eps) = self.law(x, &rf)?;
        Ok((cmd, rf, eps))
    }

    /// Update the switched estimates from the switching functions.
    fn switch(&mut self, e: T, g: [T; 3], r: T) {
        if !self.cfg.switching {
            return;
        }
        let sigma = [e * g[0], e * g[1], e * r];
        for (i, &sigma_i) in sigma.iter().enumerate() {
            // c > 0 calls for the upper bound.
            let c = if i == 2 && self.cfg.q3_rule == Q3Rule::Derived {
                -sigma_i
            } else {
                sigma_i
            };
            let h = self.cfg.hysteresis[i];
            let want = match self.q_hi[i] {
                None => Some(c > T::c(0.0)),
                Some(true) if c < -h => Some(false),
                Some(false) if c > h => Some(true),
                _ => None,
            };
            if let Some(hi) = want {
                let first = self.q_hi[i].is_none();
                if first || self.t - self.last_switch[i] >= self.cfg.dwell_time {
                    if !first {
                        self.switches[i] += 1;
                        self.last_switch[i] = self.t;
                    }
                    self.q_hi[i] = Some(hi);
                    self.q_hat[i] = self.cfg.q_bounds[i][hi as usize];
                }
            }
        }
    }

    /// ε̃ = r − r̃_d and the regressors f (yaw, 7) and l (surge, 3) at `x`.
    #[inline]
    fn regressor_vectors(
        &self,
        x: &Vector6<T>,
        rf: &Reference<T>,
    ) -> (T, SVector<T, 7>, SVector<T, 3>) {
        let gn = &self.cfg.gains;
        let (u, v, r) = (x[3], x[4], x[5]);
        let eps = r - rf.r_tilde_d;
        let coupling = match self.cfg.variant {
            Variant::Paper => T::c(1.0),
            Variant::Lyapunov => rf.denominator,
        };
        let f = SVector::<T, 7>::from([
            rf.r0 - gn.k3 * eps - gn.k5 * coupling * rf.e,
            -rf.r_vdot * u * r,
            rf.r_vdot * u * v,
            rf.r_vdot * v * v.abs(),
            -u * v,
            -v * v.abs(),
            -u * r,
        ]);
        let l = SVector::<T, 3>::new(rf.udot, -u * u, -v * v);
        (eps, f, l)
    }

    /// The command and the estimates' rates at state `x`, with the current q̂.
    #[allow(clippy::type_complexity)]
    fn law(
        &self,
        x: &Vector6<T>,
        rf: &Reference<T>,
    ) -> Result<(Forces2<T>, SVector<T, 7>, SVector<T, 3>, T), RunError> {
        let (eps, f, l) = self.regressor_vectors(x, rf);
        let ue = x[3] - self.cfg.gains.u_d;
        let cmd = Forces2 {
            f: self.d_hat.dot(&l),
            gamma: self.p_hat.dot(&f),
        };
        if !(cmd.f.is_finite() && cmd.gamma.is_finite()) {
            return Err(RunError::NonFiniteCommand);
        }
        let lp = SVector::<T, 7>::from(self.cfg.lambda_p);
        let ld = SVector::<T, 3>::from(self.cfg.lambda_d);
        let p_rate = -lp.component_mul(&f) * eps;
        let d_rate = -ld.component_mul(&l) * ue;
        Ok((cmd, p_rate, d_rate, eps))
    }
}

fn check_interval<T: Real>(field: &'static str, b: [T; 2], x0: T) -> Result<(), Error> {
    finite(field, b[0])?;
    finite(field, b[1])?;
    if !(b[0] <= b[1]) {
        return Err(Error::OutOfRange {
            field,
            value: b[0].to_f64(),
            allowed: "[lo, hi] with lo <= hi",
        });
    }
    if !(b[0] <= x0 && x0 <= b[1]) {
        return Err(Error::OutOfRange {
            field,
            value: x0.to_f64(),
            allowed: "an interval containing the initial estimate",
        });
    }
    Ok(())
}

impl<P: Path<2, T>, T: Real> Controller<6, T> for Robust<P, T> {
    type Command = Forces2<T>;
    type Diagnostics = Diagnostics2<T>;

    fn uses_rates(&self) -> bool {
        self.ground.mode == VelocityRef::Ground
    }

    fn observe_rates(&mut self, xdot: &Vector6<T>) {
        self.ground.inertial = Some([xdot[0], xdot[1]]);
    }

    fn step(&mut self, x: &Vector6<T>, dt: T) -> Result<(Forces2<T>, Diagnostics2<T>), RunError> {
        check_input(x, dt)?;
        // The switching functions need only ψ − δ, g and r, which do not
        // depend on q̂: switch first, then form the reference with the new q̂.
        let nc = self.ground.current_body(x);
        let l = self.geometry(x, self.mu, nc)?;
        let (gs, rs) = Self::switching_inputs(x, &l, nc);
        self.switch(l.psi - l.delta, gs, rs);
        let rf = self.reference_any(l, x, self.q_hat, nc)?;
        let (cmd, p_rate, d_rate, eps) = self.law(x, &rf)?;
        // Adaptation (forward Euler over the period), then projection.
        let mut p = self.p_hat + p_rate * dt;
        let mut d = self.d_hat + d_rate * dt;
        if let Some(proj) = &self.cfg.projection {
            for i in 0..7 {
                p[i] = math::clamp(p[i], proj.p[i][0], proj.p[i][1]);
            }
            for i in 0..3 {
                d[i] = math::clamp(d[i], proj.d[i][0], proj.d[i][1]);
            }
        }
        if !(p.iter().chain(d.iter()).all(|v| v.is_finite())) {
            return Err(RunError::NonFiniteEstimate);
        }
        let mu = self.mu;
        self.mu = advance_target_at(&self.path, mu, l.speed, rf.sdot, dt)?;
        self.p_prev = self.p_hat;
        self.d_prev = self.d_hat;
        self.p_hat = p;
        self.d_hat = d;
        self.t += dt;
        let ue = x[3] - self.cfg.gains.u_d;
        let k5 = self.cfg.gains.k5;
        Ok((
            cmd,
            Diagnostics2 {
                mu,
                s1: rf.s1,
                y1: rf.y1,
                psi_e: rf.psi,
                delta: rf.delta,
                eps,
                lyapunov: T::c(0.5) * k5 * rf.e * rf.e
                    + T::c(0.5) * eps * eps
                    + T::c(0.5) * ue * ue,
                sdot: rf.sdot,
                vt: rf.vt,
                denominator: rf.denominator,
                psi_wraps: self.wraps.update(rf.psi),
            },
        ))
    }

    fn reset(&mut self) {
        self.mu = self.mu0;
        self.wraps = WrapCounter::default();
        self.p_hat = SVector::from(self.p0);
        self.d_hat = SVector::from(self.d0);
        self.q_hat = [self.model.q1(), self.model.q2(), self.model.q3()];
        self.q_hi = [None; 3];
        self.last_switch = [-T::INFINITY; 3];
        self.switches = [0; 3];
        self.t = T::c(0.0);
        self.p_prev = self.p_hat;
        self.d_prev = self.d_hat;
        self.frozen = [0; 2];
        self.ground.inertial = None;
    }

    /// After a gap: the virtual target is re-initialised to the foot of the
    /// normal from the vehicle (s1 = 0) and the switching memory is cleared
    /// (each q̂ᵢ is chosen afresh at the next tick, dwell timers restart). The
    /// adaptive estimates p̂, d̂ are parameter estimates, not integrals of a
    /// tracking error: they are kept (the vehicle did not change during the
    /// gap).
    fn recover(&mut self, x: &Vector6<T>) -> Result<(), RunError> {
        self.mu = project_target(&self.path, [x[0], x[1]], self.mu)?;
        self.q_hi = [None; 3];
        self.last_switch = [-T::INFINITY; 3];
        Ok(())
    }

    /// Bumpless start: [`Controller::recover`] at `x`, the switched q̂ chosen
    /// at `x`, then the smallest changes of p̂ and d̂ (along the regressors f
    /// and l) that make the law's command at `x` equal to `applied`:
    /// p̂ += f (Γ_a − p̂ᵀf)/|f|², d̂ += l (F_a − d̂ᵀl)/|l|² (clamped to the
    /// projection intervals when configured). The next tick at `x` then
    /// returns `applied`, and adaptation goes on from there.
    fn bumpless_start(&mut self, x: &Vector6<T>, applied: &Forces2<T>) -> Result<(), RunError> {
        self.recover(x)?;
        let nc = self.ground.current_body(x);
        let l = self.geometry(x, self.mu, nc)?;
        let (gs, rs) = Self::switching_inputs(x, &l, nc);
        self.switch(l.psi - l.delta, gs, rs);
        let rf = self.reference_any(l, x, self.q_hat, nc)?;
        let (_, f, lv) = self.regressor_vectors(x, &rf);
        let mut p = self.p_hat;
        let mut d = self.d_hat;
        let zero = T::c(0.0);
        let ff = f.dot(&f);
        if ff > zero {
            p += f * ((applied.gamma - p.dot(&f)) / ff);
        }
        let ll = lv.dot(&lv);
        if ll > zero {
            d += lv * ((applied.f - d.dot(&lv)) / ll);
        }
        if let Some(proj) = &self.cfg.projection {
            for i in 0..7 {
                p[i] = p[i].clamp(proj.p[i][0], proj.p[i][1]);
            }
            for i in 0..3 {
                d[i] = d[i].clamp(proj.d[i][0], proj.d[i][1]);
            }
        }
        if !(p.iter().chain(d.iter()).all(|v| v.is_finite())) {
            return Err(RunError::NonFiniteEstimate);
        }
        self.p_hat = p;
        self.d_hat = d;
        self.p_prev = p;
        self.d_prev = d;
        Ok(())
    }

    /// Anti-windup ([`RobustConfig::anti_windup`]): a saturated Γ undoes this
    /// tick's adaptation of p̂, a saturated F that of d̂.
    fn observe_applied(&mut self, commanded: &Forces2<T>, applied: &Forces2<T>) {
        if !self.cfg.anti_windup {
            return;
        }
        if applied.gamma != commanded.gamma {
            self.p_hat = self.p_prev;
            self.frozen[1] += 1;
        }
        if applied.f != commanded.f {
            self.d_hat = self.d_prev;
            self.frozen[0] += 1;
        }
    }
}

impl_cast!(RobustConfig {
    gains: c,
    q_bounds: aa,
    lambda_p: a,
    lambda_d: a,
    variant: k,
    q3_rule: k,
    switching: k,
    dwell_time: s,
    hysteresis: a,
    projection: oc,
    anti_windup: k
});
impl_cast!(Projection { p: aa, d: aa });
