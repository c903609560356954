//! Dynamic (backstepping) path-following controller (LS07 Prop. 2, eq. 13;
//! SPEC §5).
//!
//! All signals come from the measured state, the path geometry and the
//! controller's model; the commanded surge acceleration is
//! u̇ = u̇_d − k4(u − u_d), ü = ü_d − k4(u̇ − u̇_d) (u_d constant here).
//!
//! ```text
//! v̇ = −(m_ur u r + d_v)/m_v,  v̇_t = (u u̇ + v v̇)/v_t,  β̇ = (u v̇ − v u̇)/v_t²
//! ṡ = v_t cos ψ + k2 s1,  ψ̇ = r + β̇ − c_c ṡ,  s̈ = v̇_t cos ψ − v_t sin ψ ψ̇ + k2 ṡ1
//! δ̇ = δ′ ẏ1,  ÿ1 = −g_c ṡ² s1 − c_c s̈ s1 − c_c ṡ ṡ1 + v̇_t sin ψ + v_t cos ψ ψ̇
//! δ̈ = δ″ ẏ1² + δ′ ÿ1
//! ζ = δ̇ − β̇ − k1(ψ − δ) + c_c ṡ,   ε = r − ζ
//! ζ̇ = δ̈ − β̈ − k1(ψ̇ − δ̇) + g_c ṡ² + c_c s̈
//! β̈ = (u v̈ − v ü)/v_t² − 2 (v̇_t/v_t) β̇
//! v̈ = −(m_ur(u̇ r + u ṙ) + ḋ_v)/m_v,  ḋ_v = −Y_v(u̇ v + u v̇) − 2 Y_v|v| |v| v̇
//! ```
//!
//! ζ̇ is affine in ṙ, ζ̇ = ζ̇₀ + q3 cos²β ṙ (ζ̇₀: ζ̇ with ṙ = 0), so the law
//! ṙ = ζ̇ − k3 ε − k5(ψ − δ) is solved explicitly:
//!
//! ```text
//! ṙ* = [ζ̇₀ − k3 ε − k5(ψ − δ)] / (1 − q3 cos²β)
//! Γ = m_r ṙ* + d_r,   F = m_u (u̇_d − k4(u − u_d)) + d_u
//! ```
//! (LS07 eq. 13 prints `− d_r`, `− d_u`; with the plant of §1 the signs are `+`.)
//!
//! With exact parameters, V2 = ½k5(ψ−δ)² + ½ε² + ½(u−u_d)² satisfies
//! V̇2 = −k1k5(ψ−δ)² − k3ε² − k4(u−u_d)² ≤ 0 when the law is evaluated
//! continuously; under a zero-order hold V2 may rise briefly (by O(dt²)).

use super::kinematic::{layer1, layer1_in_current, Layer1};
use super::{
    check_input, check_mu0, Controller, Diagnostics2, Gains2, GroundFix, VelocityRef, WrapCounter,
};
use crate::error::{Error, RunError};
use crate::guidance::{advance_target_at, project_target, ApproachAngle};
use crate::model::{Forces2, Infante};
use crate::path::Path;
use crate::Real;
use nalgebra::Vector6;

/// Every intermediate signal of the backstepping law at one instant
/// (exposed so the hand-derived chain can be checked against finite
/// differences along a trajectory).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Signals<T: Real = f64> {
    /// The kinematic layer (errors, ṡ, δ̇, β̇, …).
    pub l1: Layer1<T>,
    /// ü = −k4 u̇.
    pub uddot: T,
    pub sddot: T,
    pub y1ddot: T,
    pub deltaddot: T,
    /// β̈ with ṙ = 0, and its coefficient of ṙ: β̈ = betaddot0 − q3 cos²β ṙ.
    pub betaddot0: T,
    pub zeta: T,
    pub eps: T,
    /// ζ̇ with ṙ = 0 (ζ̇ = zetadot0 + q3 cos²β ṙ).
    pub zetadot0: T,
    /// The commanded yaw acceleration ṙ*.
    pub rdot: T,
    /// V2.
    pub lyapunov: T,
    /// −k1k5(ψ−δ)² − k3ε² − k4(u−u_d)²: V̇2 promised by the theory.
    pub lyapunov_rate: T,
}

/// The dynamic (backstepping) controller of LS07 Prop. 2. Output: (F, Γ).
#[derive(Clone, Debug, PartialEq)]
pub struct Backstepping<P, T: Real = f64> {
    model: Infante<T>,
    path: P,
    gains: Gains2<T>,
    approach: ApproachAngle<T>,
    mu0: T,
    mu: T,
    wraps: WrapCounter<T>,
    ground: GroundFix<T>,
}

impl<P: Path<2, T>, T: Real> Backstepping<P, T> {
    /// Controller on `model` (its own model of the vehicle), following `path`
    /// from the target parameter `mu0`.
    pub fn new(model: Infante<T>, path: P, gains: Gains2<T>, mu0: T) -> Result<Self, Error> {
        let approach = gains.validate(true)?;
        let mu0 = check_mu0(mu0)?;
        Ok(Backstepping {
            model,
            path,
            gains,
            approach,
            mu0,
            mu: mu0,
            wraps: WrapCounter::default(),
            ground: GroundFix::default(),
        })
    }

    /// The velocity the kinematic layer uses (default [`VelocityRef::Water`]).
    ///
    /// With [`VelocityRef::Ground`] the signals are those of
    /// [`layer1_in_current`] (errors, ṡ, β, ψ, v̇_t, β̇, ψ̇ of the ground
    /// velocity ν_g = (u, v) + (a, b)); the kinetic rows stay water-relative.
    /// For a constant current ü_g = ü + ṙ b − r² a, v̈_g = v̈ − ṙ a − r² b, so
    /// β̈ = β̈₀ − (1 − D) ṙ and the law is ṙ* = [ζ̇₀ − k3 ε − k5(ψ − δ)] / D,
    /// D the denominator of [`layer1_in_current`] (1 − q3 cos²β without current).
    pub fn with_velocity(mut self, velocity: VelocityRef) -> Self {
        self.ground.mode = velocity;
        self
    }

    /// The velocity the kinematic layer uses.
    pub fn velocity(&self) -> VelocityRef {
        self.ground.mode
    }

    /// The current virtual-target parameter μ.
    pub fn mu(&self) -> T {
        self.mu
    }
    /// Set the virtual-target parameter (e.g. to re-initialise a run).
    pub fn set_mu(&mut self, mu: T) {
        self.mu = mu;
    }
    /// The path followed.
    pub fn path(&self) -> &P {
        &self.path
    }
    /// The gains.
    pub fn gains(&self) -> &Gains2<T> {
        &self.gains
    }
    /// The controller's model.
    pub fn model(&self) -> &Infante<T> {
        &self.model
    }

    /// The law at state `x` and target `mu`, without advancing anything
    /// (ground mode: with the last ground-velocity reading, if any).
    pub fn law(&self, x: &Vector6<T>, mu: T) -> Result<(Forces2<T>, Signals<T>), RunError> {
        // Two inlined copies of `law_with`, each with its `nc` known: the
        // water-relative one is the law without the ground-velocity terms,
        // instruction for instruction (tools/icount).
        match self.ground.current_body(x) {
            None => self.law_with(x, mu, None),
            nc => self.law_with(x, mu, nc),
        }
    }

    /// The law with the current `nc` = (a, b) in body axes seen through the
    /// ground velocity ([`Self::with_velocity`]), or the water-relative law
    /// (`None`).
    #[inline(always)]
    pub fn law_with(
        &self,
        x: &Vector6<T>,
        mu: T,
        nc: Option<[T; 2]>,
    ) -> Result<(Forces2<T>, Signals<T>), RunError> {
        let g = &self.gains;
        let m = &self.model;
        let (u, v, r) = (x[3], x[4], x[5]);
        let ue = u - g.u_d;
        let udot = -g.k4 * ue;
        let uddot = -g.k4 * udot;
        let vdot = m.v_dot(u, v, r);
        let l = match nc {
            None => layer1(&self.path, g, &self.approach, x, mu, m.q3(), udot, vdot)?,
            Some(nc) => {
                layer1_in_current(&self.path, g, &self.approach, x, mu, m.q3(), udot, vdot, nc)?
            }
        };
        let vt2 = l.vt * l.vt;
        let (sddot, y1ddot, deltaddot) = l.second_order(g.k2);

        let e = l.psi - l.delta;
        let zeta = l.deltadot - l.betadot - g.k1 * e + l.cc * l.sdot;
        let eps = r - zeta;

        // v̈ and β̈ with ṙ = 0; the ṙ terms are collected in q3 cos²β ṙ.
        // ((1 − D) ṙ with the ground velocity).
        let ddv = m.d_v_dot(u, v, udot, vdot);
        let vddot0 = -(m.m_ur * udot * r + ddv) * m.inv_m_v();
        let betaddot0 = match nc {
            None => (u * vddot0 - v * uddot) / vt2 - T::c(2.0) * (l.vtdot / l.vt) * l.betadot,
            Some([a, b]) => {
                let (ug, vg) = (u + a, v + b);
                let (ugddot0, vgddot0) = (uddot - r * r * a, vddot0 - r * r * b);
                (ug * vgddot0 - vg * ugddot0) / vt2 - T::c(2.0) * (l.vtdot / l.vt) * l.betadot
            }
        };
        let zetadot0 = deltaddot - betaddot0 - g.k1 * (l.psidot - l.deltadot)
            + l.gc * l.sdot * l.sdot
            + l.cc * sddot;

        let rdot = (zetadot0 - g.k3 * eps - g.k5 * e) / l.denominator;
        let gamma = m.m_r * rdot + m.d_r(u, v, r);
        let f = m.m_u * udot + m.d_u(u, v);
        if !(gamma.is_finite() && f.is_finite()) {
            return Err(RunError::NonFiniteCommand);
        }
        let lyapunov = T::c(0.5) * g.k5 * e * e + T::c(0.5) * eps * eps + T::c(0.5) * ue * ue;
        let lyapunov_rate = -g.k1 * g.k5 * e * e - g.k3 * eps * eps - g.k4 * ue * ue;
        Ok((
            Forces2 { f, gamma },
            Signals {
                l1: l,
                uddot,
                sddot,
                y1ddot,
                deltaddot,
                betaddot0,
                zeta,
                eps,
                zetadot0,
                rdot,
                lyapunov,
                lyapunov_rate,
            },
        ))
    }
}

impl<P: Path<2, T>, T: Real> Controller<6, T> for Backstepping<P, T> {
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
        let (cmd, s) = self.law(x, self.mu)?;
        let mu = self.mu;
        self.mu = advance_target_at(&self.path, mu, s.l1.speed, s.l1.sdot, dt)?;
        Ok((
            cmd,
            Diagnostics2 {
                mu,
                s1: s.l1.s1,
                y1: s.l1.y1,
                psi_e: s.l1.psi,
                delta: s.l1.delta,
                eps: s.eps,
                lyapunov: s.lyapunov,
                sdot: s.l1.sdot,
                vt: s.l1.vt,
                denominator: s.l1.denominator,
                psi_wraps: self.wraps.update(s.l1.psi),
            },
        ))
    }

    fn reset(&mut self) {
        self.mu = self.mu0;
        self.wraps = WrapCounter::default();
        self.ground.inertial = None;
    }

    /// The law has no integrator: after a gap only the virtual target is
    /// re-initialised, to the foot of the normal from the vehicle (s1 = 0).
    /// The bumpless start does the same; the first command is then the law's
    /// at the current state (a static law has no state to absorb the
    /// difference from the applied command).
    fn recover(&mut self, x: &Vector6<T>) -> Result<(), RunError> {
        self.mu = project_target(&self.path, [x[0], x[1]], self.mu)?;
        Ok(())
    }
}
