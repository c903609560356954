//! Kinematic path-following controller (LS07 Prop. 1, eq. 10; SPEC §4).
//!
//! Inputs: yaw rate r, with the surge speed held at u = u_d. The sideslip
//! rate β̇ depends on r through the sway dynamics, so the law
//! ψ̇ − δ̇ = −k1(ψ − δ) is solved for r:
//!
//! ```text
//! v̇ = −(m_ur u r + d_v)/m_v  ⇒  β̇ = (u v̇ − v u̇)/v_t² = −q3 cos²β r − u d_v/(m_v v_t²) − v u̇/v_t²
//! r = [δ̇ + u d_v/(m_v v_t²) + v u̇/v_t² − k1(ψ − δ) + c_c ṡ] / (1 − q3 cos²β)
//! δ̇ = δ′(y1) ẏ1,   ṡ = v_t cos ψ + k2 s1
//! ```
//! Here u̇ = 0 (the surge speed is held at the constant u_d). Property:
//! V1 = ½(ψ − δ)² has V̇1 = −k1(ψ − δ)².

use super::{
    check_input, check_mu0, Controller, Diagnostics2, Gains2, GroundFix, VelocityRef, WrapCounter,
    MIN_DENOMINATOR, MIN_SPEED,
};
use crate::error::{Error, RunError};
use crate::guidance::{advance_target_at, errors2, project_target, ApproachAngle};
use crate::model::{Infante, KinematicCommand};
use crate::path::{Frame2, Path};
use crate::Real;
use nalgebra::Vector6;

/// The first layer every 2-D law shares: geometry, errors, virtual-target
/// rate, approach angle and their first derivatives at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Layer1<T: Real = f64> {
    /// Path frame at the target: ψ_F, c_c, g_c, |P′| (`speed`).
    pub psi_f: T,
    pub cc: T,
    pub gc: T,
    pub speed: T,
    pub s1: T,
    pub y1: T,
    /// ψ (wrapped), and its sine and cosine.
    pub psi: T,
    pub sin_psi: T,
    pub cos_psi: T,
    pub beta: T,
    pub vt: T,
    /// cos²β = u²/v_t².
    pub cos2b: T,
    /// 1 − q3 cos²β.
    pub denominator: T,
    /// Surge acceleration u̇ used by the law.
    pub udot: T,
    /// v̇ from the model.
    pub vdot: T,
    pub vtdot: T,
    pub betadot: T,
    pub sdot: T,
    pub s1dot: T,
    pub y1dot: T,
    /// ψ̇ = r + β̇ − c_c ṡ.
    pub psidot: T,
    pub delta: T,
    /// dδ/dy1, d²δ/dy1².
    pub ddelta: T,
    pub dddelta: T,
    pub deltadot: T,
}

/// Evaluate [`Layer1`] for state `x = [x, y, ψ_B, u, v, r]`, target `mu`,
/// the denominator's q3, surge acceleration `udot` and sway acceleration
/// `vdot` (the model's, for the laws of LS07; an assumed value for the
/// robust law, which is affine in the unknown v̇).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn layer1<T: Real, P: Path<2, T> + ?Sized>(
    path: &P,
    gains: &Gains2<T>,
    approach: &ApproachAngle<T>,
    x: &Vector6<T>,
    mu: T,
    q3: T,
    udot: T,
    vdot: T,
) -> Result<Layer1<T>, RunError> {
    let frame =
        Frame2::from_point(&path.point(mu)).ok_or(RunError::PathNotRegular { mu: mu.to_f64() })?;
    let (u, v) = (x[3], x[4]);
    let e = errors2(x[0], x[1], x[2], u, v, &frame);
    let vt = e.vt;
    if !vt.is_finite() {
        return Err(RunError::NonFiniteState);
    }
    if !(vt >= T::c(MIN_SPEED)) {
        return Err(RunError::SpeedTooLow { vt: vt.to_f64() });
    }
    let cos2b = u * u / (vt * vt);
    let denominator = T::c(1.0) - q3 * cos2b;
    if !(denominator > T::c(MIN_DENOMINATOR)) {
        return Err(RunError::SingularDenominator {
            value: denominator.to_f64(),
        });
    }
    let (sp, cp) = crate::math::sin_cos(e.psi);
    let cc = frame.cc;
    let sdot = vt * cp + gains.k2 * e.s1;
    let s1dot = -sdot * (T::c(1.0) - cc * e.y1) + vt * cp;
    let y1dot = -cc * sdot * e.s1 + vt * sp;
    let (delta, ddelta, dddelta) = approach.eval(e.y1);
    let mut l = Layer1 {
        psi_f: frame.psi_f,
        cc,
        gc: frame.gc,
        speed: frame.speed,
        s1: e.s1,
        y1: e.y1,
        psi: e.psi,
        sin_psi: sp,
        cos_psi: cp,
        beta: e.beta,
        vt,
        cos2b,
        denominator,
        udot,
        sdot,
        s1dot,
        y1dot,
        delta,
        ddelta,
        dddelta,
        deltadot: ddelta * y1dot,
        ..Layer1::default()
    };
    l.set_vdot(x, vdot);
    Ok(l)
}

/// [`Layer1`] with the **ground** velocity (SPEC §13, issue 9 item 4): the
/// errors, ψ, β, v_t, ṡ, ẏ1 of §3 from ν_g = (u, v) + ν_c, where ν_c = (a, b)
/// = R(ψ_B)ᵀ V_c is the current in body axes; the model's `vdot` and the
/// commanded `udot` stay water-relative. For a constant current ν̇_c =
/// (r b, −r a), so
///
/// ```text
/// u̇_g = u̇ + r b,   v̇_g = v̇ − r a,   β̇ = (u_g v̇_g − v_g u̇_g)/v_t²,   ψ̇ = r + β̇ − c_c ṡ
/// ```
///
/// and the coefficient of r in ψ̇ (through v̇ = −(m_ur u r + d_v)/m_v) is
/// D = (u u_g (1 − q3) + v v_g)/v_t², which replaces 1 − q3 cos²β in the
/// `denominator` (equal to it when ν_c = 0). D > 0 whenever the vehicle moves
/// forward through the water and over the ground (u u_g > 0, small v).
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn layer1_in_current<T: Real, P: Path<2, T> + ?Sized>(
    path: &P,
    gains: &Gains2<T>,
    approach: &ApproachAngle<T>,
    x: &Vector6<T>,
    mu: T,
    q3: T,
    udot: T,
    vdot: T,
    current_body: [T; 2],
) -> Result<Layer1<T>, RunError> {
    let [a, b] = current_body;
    let (u, v, r) = (x[3], x[4], x[5]);
    let mut xg = *x;
    xg[3] = u + a;
    xg[4] = v + b;
    let mut l = layer1(
        path,
        gains,
        approach,
        &xg,
        mu,
        q3,
        udot + r * b,
        vdot - r * a,
    )?;
    let denominator = (u * xg[3] * (T::c(1.0) - q3) + v * xg[4]) / (l.vt * l.vt);
    if !(denominator > T::c(MIN_DENOMINATOR)) {
        return Err(RunError::SingularDenominator {
            value: denominator.to_f64(),
        });
    }
    l.denominator = denominator;
    Ok(l)
}

impl<T: Real> Layer1<T> {
    /// Fill the rates that depend on the sway acceleration v̇ (v̇_t, β̇, ψ̇).
    #[inline]
    pub(crate) fn set_vdot(&mut self, x: &Vector6<T>, vdot: T) {
        let (u, v, r) = (x[3], x[4], x[5]);
        let vt2 = self.vt * self.vt;
        self.vdot = vdot;
        self.vtdot = (u * self.udot + v * vdot) / self.vt;
        self.betadot = (u * vdot - v * self.udot) / vt2;
        self.psidot = r + self.betadot - self.cc * self.sdot;
    }

    /// Second-order rates (s̈, ÿ1, δ̈) of SPEC §5, given the first layer:
    ///
    /// ```text
    /// s̈ = v̇_t cos ψ − v_t sin ψ ψ̇ + k2 ṡ1
    /// ÿ1 = −g_c ṡ² s1 − c_c s̈ s1 − c_c ṡ ṡ1 + v̇_t sin ψ + v_t cos ψ ψ̇
    /// δ̈ = δ″ ẏ1² + δ′ ÿ1
    /// ```
    #[inline]
    pub(crate) fn second_order(&self, k2: T) -> (T, T, T) {
        let (sp, cp) = (self.sin_psi, self.cos_psi);
        let sddot = self.vtdot * cp - self.vt * sp * self.psidot + k2 * self.s1dot;
        let y1ddot = -self.gc * self.sdot * self.sdot * self.s1
            - self.cc * sddot * self.s1
            - self.cc * self.sdot * self.s1dot
            + self.vtdot * sp
            + self.vt * cp * self.psidot;
        let deltaddot = self.dddelta * self.y1dot * self.y1dot + self.ddelta * y1ddot;
        (sddot, y1ddot, deltaddot)
    }
}

/// The kinematic controller of LS07 Prop. 1. Output: (u_d, r).
#[derive(Clone, Debug, PartialEq)]
pub struct Kinematic<P, T: Real = f64> {
    model: Infante<T>,
    path: P,
    gains: Gains2<T>,
    approach: ApproachAngle<T>,
    mu0: T,
    mu: T,
    wraps: WrapCounter<T>,
    ground: GroundFix<T>,
}

impl<P: Path<2, T>, T: Real> Kinematic<P, T> {
    /// Controller on `model` (its own model of the vehicle), following `path`
    /// from the target parameter `mu0`. Uses u_d, k1, k2, k_δ, ψ_a of `gains`.
    pub fn new(model: Infante<T>, path: P, gains: Gains2<T>, mu0: T) -> Result<Self, Error> {
        let approach = gains.validate(false)?;
        let mu0 = check_mu0(mu0)?;
        Ok(Kinematic {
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
    /// With [`VelocityRef::Ground`] the law is that of [`layer1_in_current`]:
    /// r = [δ̇ − k1(ψ − δ) + c_c ṡ − β̇|_{r=0}] / D, β̇|_{r=0} = −u_g d_v/(m_v v_t²)
    /// (u̇ = 0), so that ψ̇ − δ̇ = −k1(ψ − δ) holds for the ground course.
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
    pub fn law(&self, x: &Vector6<T>, mu: T) -> Result<(KinematicCommand<T>, Layer1<T>), RunError> {
        if let Some(nc) = self.ground.current_body(x) {
            return self.law_in_current(x, mu, nc);
        }
        let (u, v, r) = (x[3], x[4], x[5]);
        let m = &self.model;
        let l = layer1(
            &self.path,
            &self.gains,
            &self.approach,
            x,
            mu,
            m.q3(),
            T::c(0.0),
            m.v_dot(u, v, r),
        )?;
        let vt2 = l.vt * l.vt;
        let e = l.psi - l.delta;
        let num =
            l.deltadot + u * self.model.d_v(u, v) * self.model.inv_m_v() / vt2 + v * l.udot / vt2
                - self.gains.k1 * e
                + l.cc * l.sdot;
        let r = num / l.denominator;
        if !r.is_finite() {
            return Err(RunError::NonFiniteCommand);
        }
        Ok((
            KinematicCommand {
                u: self.gains.u_d,
                r,
            },
            l,
        ))
    }
}

impl<P: Path<2, T>, T: Real> Kinematic<P, T> {
    /// The ground-velocity law with the current `nc` = (a, b) in body axes.
    pub fn law_in_current(
        &self,
        x: &Vector6<T>,
        mu: T,
        nc: [T; 2],
    ) -> Result<(KinematicCommand<T>, Layer1<T>), RunError> {
        let (u, v, r) = (x[3], x[4], x[5]);
        let m = &self.model;
        let l = layer1_in_current(
            &self.path,
            &self.gains,
            &self.approach,
            x,
            mu,
            m.q3(),
            T::c(0.0),
            m.v_dot(u, v, r),
            nc,
        )?;
        // β̇ at r = 0: u̇_g = u̇ = 0, v̇_g = −d_v/m_v.
        let betadot0 = -(u + nc[0]) * m.d_v(u, v) * m.inv_m_v() / (l.vt * l.vt);
        let e = l.psi - l.delta;
        let r_cmd = (l.deltadot - betadot0 - self.gains.k1 * e + l.cc * l.sdot) / l.denominator;
        if !r_cmd.is_finite() {
            return Err(RunError::NonFiniteCommand);
        }
        Ok((
            KinematicCommand {
                u: self.gains.u_d,
                r: r_cmd,
            },
            l,
        ))
    }
}

impl<P: Path<2, T>, T: Real> Controller<6, T> for Kinematic<P, T> {
    type Command = KinematicCommand<T>;
    type Diagnostics = Diagnostics2<T>;

    fn uses_rates(&self) -> bool {
        self.ground.mode == VelocityRef::Ground
    }

    fn observe_rates(&mut self, xdot: &Vector6<T>) {
        self.ground.inertial = Some([xdot[0], xdot[1]]);
    }

    fn step(
        &mut self,
        x: &Vector6<T>,
        dt: T,
    ) -> Result<(KinematicCommand<T>, Diagnostics2<T>), RunError> {
        check_input(x, dt)?;
        let (cmd, l) = self.law(x, self.mu)?;
        let mu = self.mu;
        self.mu = advance_target_at(&self.path, mu, l.speed, l.sdot, dt)?;
        let e = l.psi - l.delta;
        Ok((
            cmd,
            Diagnostics2 {
                mu,
                s1: l.s1,
                y1: l.y1,
                psi_e: l.psi,
                delta: l.delta,
                eps: T::c(0.0),
                lyapunov: T::c(0.5) * e * e,
                sdot: l.sdot,
                vt: l.vt,
                denominator: l.denominator,
                psi_wraps: self.wraps.update(l.psi),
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
