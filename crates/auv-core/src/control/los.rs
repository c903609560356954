//! Line-of-sight guidance in the plane with a yaw autopilot (SPEC §12;
//! Fossen 2021 ch. 12; MSS `LOSchi.m`, `ILOSpsi.m`, `ALOSpsi.m`).
//!
//! The errors s1, y1 (y1 > 0 left of the path) are those of SPEC §3 at the
//! virtual target μ, which moves with ṡ = v_t cos ψ + k2 s1 (§3) so that
//! curved paths need no projection. Guidance (Δ the lookahead distance):
//!
//! ```text
//! PLOS, heading form:  ψ_d = ψ_F − atan(y1/Δ)
//! PLOS, course form:   ψ_d = ψ_F − β − atan(y1/Δ),  β = atan2(v, u) measured
//! ILOS:  ψ_d = ψ_F − atan((y1 + κ y_int)/Δ),  ẏ_int = Δ y1 / ((y1 + κ y_int)² + Δ²)
//! ALOS:  ψ_d = ψ_F − β̂ − atan(y1/Δ),  β̂̇ = γ v_t Δ y1 / √(Δ² + y1²),  |β̂| ≤ β_max
//! ```
//!
//! The yaw-rate reference is the exact time derivative (SPEC §12):
//!
//! ```text
//! r_d = ψ̇_d = c_c ṡ − Δ ė/(Δ² + e²) − [β̇ | β̂̇ | 0]
//! e = y1 (PLOS, ALOS) or y1 + κ y_int (ILOS),  ė = ẏ1 (+ κ ẏ_int),
//! ẏ1 = −c_c ṡ s1 + v_t sin ψ (§3),  β̇ = (u v̇ − v u̇)/v_t² (model v̇, commanded u̇)
//! ```
//!
//! Autopilots on the §1 model of the controller (feedback linearising):
//!
//! ```text
//! ψ̃ = ssa(ψ_B − ψ_d),  Γ = m_r (ṙ_d − k_r (r − r_d) − k_ψ ψ̃ − k_i ∫ψ̃) + d_r
//! F = m_u (−k4 (u − u_d)) + d_u
//! ```
//!
//! ṙ_d is a filtered backward difference of r_d, s/(T_f s + 1) discretised
//! by backward Euler (T_f = 0 gives the plain difference); the first tick
//! uses ṙ_d = 0. With an exact model the yaw error obeys
//! ψ̃‴ + k_r ψ̃″ + k_ψ ψ̃′ + k_i ψ̃ = (error of ṙ_d); the default gains place
//! its three poles at −1 rad/s. The estimates (y_int, β̂) and ∫ψ̃ advance by
//! forward Euler over the period; β̂ is then clipped to [−β_max, β_max] (its
//! rate is 0 while it sits on a bound and the law pushes outwards).
//!
//! Under the realistic loop (`crate::realistic`, `control::Supervisor`):
//! anti-windup by conditional integration — a tick whose applied Γ differs
//! from the commanded one (a magnitude or rate limit) has its updates of ∫ψ̃
//! and of the guidance state (y_int, β̂) undone ([`Controller::observe_applied`];
//! counted by [`Los::frozen`]); after a gap (`recover`) the virtual target is
//! re-initialised from the position, the ṙ_d filter restarts and the yaw
//! autopilot's ∫ψ̃ is reset (the integrator reset after a gap of firmware
//! guidance), while y_int and β̂ are kept (they estimate the current's crab
//! angle, which did not change during the gap).

use super::kinematic::{layer1, Layer1};
use super::{check_input, check_mu0, Controller, Diagnostics2, Gains2, WrapCounter};
use crate::error::{finite, non_negative, positive, Error, RunError};
use crate::guidance::{advance_target, project_target, ApproachAngle};
use crate::math;
use crate::model::{Forces2, Infante};
use crate::path::Path;
use crate::Real;
use nalgebra::Vector6;

/// The LOS guidance law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LosGuidance {
    /// Proportional LOS, heading form (ignores the sideslip).
    PlosHeading,
    /// Proportional LOS, course form (subtracts the measured sideslip β).
    PlosCourse,
    /// Integral LOS (Børhaug, Pavlov & Pettersen 2008).
    Ilos,
    /// Adaptive LOS (Fossen, Pettersen & Galeazzi 2015).
    Alos,
}

/// Gains of the 2-D LOS controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LosConfig<T: Real = f64> {
    /// The guidance law.
    pub guidance: LosGuidance,
    /// Lookahead distance Δ, m.
    pub lookahead: T,
    /// ILOS integral gain κ (dimensionless).
    pub kappa: T,
    /// ALOS adaptation gain γ, 1/m² (MSS's γ is γ·U).
    pub gamma: T,
    /// ALOS bound β_max on |β̂|, rad, in (0, π/2).
    pub beta_max: T,
    /// Yaw autopilot: heading gain k_ψ, 1/s².
    pub k_psi: T,
    /// Yaw autopilot: yaw-rate gain k_r, 1/s.
    pub k_r: T,
    /// Yaw autopilot: integral gain k_i, 1/s³ (≥ 0).
    pub k_i: T,
    /// Time constant T_f of the ṙ_d filter, s (≥ 0; 0 = backward difference).
    pub rate_filter: T,
    /// Desired surge speed u_d, m/s.
    pub u_d: T,
    /// Surge-speed gain k4, 1/s (SPEC §5).
    pub k4: T,
    /// Virtual-target gain k2, 1/s (SPEC §3).
    pub k2: T,
}

impl LosConfig<f64> {
    /// Defaults: Δ = 10 m (≈ 2 Infante lengths, SPEC §12), κ = 0.3 and
    /// γ = 0.002 1/m² (both give the linearised cross-track loop of a straight
    /// line at u = 1.5 m/s real poles at −0.04 and −0.11 1/s), β_max = 20°
    /// (MSS), autopilot poles at −1 rad/s (k_r = 3, k_ψ = 3, k_i = 1),
    /// T_f = 0.1 s (the filter of the 3-D laws), u_d = 1 m/s and
    /// k2 = k4 = 1 (LS07 Table III).
    pub const DEFAULT: LosConfig = LosConfig {
        guidance: LosGuidance::Alos,
        lookahead: 10.0,
        kappa: 0.3,
        gamma: 0.002,
        beta_max: 20.0 * core::f64::consts::PI / 180.0,
        k_psi: 3.0,
        k_r: 3.0,
        k_i: 1.0,
        rate_filter: 0.1,
        u_d: 1.0,
        k4: 1.0,
        k2: 1.0,
    };
}

impl<T: Real> LosConfig<T> {
    /// Check every gain (the ones a law does not use too: they must be
    /// valid numbers so a scenario can switch laws).
    pub fn validate(&self) -> Result<(), Error> {
        positive("lookahead", self.lookahead)?;
        positive("kappa", self.kappa)?;
        positive("gamma", self.gamma)?;
        finite("beta_max", self.beta_max)?;
        if !(self.beta_max > T::zero() && self.beta_max < T::frac_pi_2()) {
            return Err(Error::OutOfRange {
                field: "beta_max",
                value: self.beta_max.to_f64(),
                allowed: "(0, pi/2)",
            });
        }
        positive("k_psi", self.k_psi)?;
        positive("k_r", self.k_r)?;
        non_negative("k_i", self.k_i)?;
        non_negative("rate_filter", self.rate_filter)?;
        positive("u_d", self.u_d)?;
        positive("k4", self.k4)?;
        positive("k2", self.k2)?;
        Ok(())
    }
}

impl<T: Real> Default for LosConfig<T> {
    /// [`LosConfig::DEFAULT`] in precision `T`.
    fn default() -> Self {
        LosConfig::DEFAULT.cast()
    }
}

impl_cast!(LosConfig {
    guidance: k,
    lookahead: s,
    kappa: s,
    gamma: s,
    beta_max: s,
    k_psi: s,
    k_r: s,
    k_i: s,
    rate_filter: s,
    u_d: s,
    k4: s,
    k2: s
});

/// The guidance at one instant (pure: nothing advanced).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LosSignals<T: Real = f64> {
    /// The shared kinematic layer of SPEC §3 (errors, ṡ, ẏ1, β̇, …).
    pub l1: Layer1<T>,
    /// Desired heading ψ_d, rad (not wrapped: ψ_F ∈ (−π, π] minus the LOS terms).
    pub psi_d: T,
    /// r_d = ψ̇_d, rad/s.
    pub r_d: T,
    /// The rate of the estimate: ẏ_int (ILOS), β̂̇ (ALOS, after projection), else 0.
    pub estimate_rate: T,
}

/// What the LOS controller reports about one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LosDiagnostics<T: Real = f64> {
    /// The fields every 2-D controller reports; `delta` holds ssa(ψ_d − ψ_F)
    /// (the LOS heading offset), `eps` = r − r_d, `lyapunov` = ½ψ̃² + ½(r − r_d)².
    pub common: Diagnostics2<T>,
    /// ψ_d, rad.
    pub psi_d: T,
    /// r_d, rad/s.
    pub r_d: T,
    /// The filtered ṙ_d, rad/s².
    pub rdot_d: T,
    /// ψ̃ = ssa(ψ_B − ψ_d), rad.
    pub psi_tilde: T,
    /// y_int (ILOS, m) or β̂ (ALOS, rad) used in this tick; 0 for PLOS.
    pub estimate: T,
}

/// The 2-D LOS controller: guidance + yaw and surge autopilots.
#[derive(Clone, Debug, PartialEq)]
pub struct Los<P, T: Real = f64> {
    model: Infante<T>,
    path: P,
    cfg: LosConfig<T>,
    gains: Gains2<T>,
    approach: ApproachAngle<T>,
    mu0: T,
    mu: T,
    estimate: T,
    yaw_integral: T,
    rdot_d: T,
    last_r_d: Option<T>,
    wraps: WrapCounter<T>,
    /// (∫ψ̃, estimate) before the last tick's update (anti-windup).
    prev: (T, T),
    /// Ticks whose integrator updates the anti-windup undid.
    frozen: u64,
}

impl<P: Path<2, T>, T: Real> Los<P, T> {
    /// The controller on `model` (its own model of the vehicle), following
    /// `path` from the target parameter `mu0`; y_int = β̂ = 0 initially.
    pub fn new(model: Infante<T>, path: P, cfg: LosConfig<T>, mu0: T) -> Result<Self, Error> {
        cfg.validate()?;
        let mu0 = check_mu0(mu0)?;
        // The shared layer also evaluates an approach angle, unused here.
        let ls07 = Gains2::<T>::ls07();
        let approach = ApproachAngle::new(ls07.psi_a, ls07.k_delta)?;
        let gains = Gains2 {
            u_d: cfg.u_d,
            k2: cfg.k2,
            k4: cfg.k4,
            ..ls07
        };
        Ok(Los {
            model,
            path,
            cfg,
            gains,
            approach,
            mu0,
            mu: mu0,
            estimate: T::zero(),
            yaw_integral: T::zero(),
            rdot_d: T::zero(),
            last_r_d: None,
            wraps: WrapCounter::default(),
            prev: (T::zero(), T::zero()),
            frozen: 0,
        })
    }

    /// Ticks whose updates of ∫ψ̃ and y_int/β̂ the anti-windup undid (a
    /// saturated Γ).
    pub fn frozen(&self) -> u64 {
        self.frozen
    }

    /// The virtual-target parameter μ.
    pub fn mu(&self) -> T {
        self.mu
    }
    /// y_int (ILOS, m), β̂ (ALOS, rad), 0 for PLOS.
    pub fn estimate(&self) -> T {
        self.estimate
    }
    /// ∫ψ̃ dt, rad s.
    pub fn yaw_integral(&self) -> T {
        self.yaw_integral
    }
    /// The gains.
    pub fn config(&self) -> &LosConfig<T> {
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

    /// The commanded surge acceleration u̇ = −k4 (u − u_d).
    #[inline]
    fn udot(&self, u: T) -> T {
        -self.cfg.k4 * (u - self.cfg.u_d)
    }

    /// The rate of the estimate at cross-track error `y1` and speed `vt`
    /// (ILOS: ẏ_int; ALOS: β̂̇ with the projection; PLOS: 0).
    #[inline]
    pub fn estimate_rate(&self, y1: T, vt: T, estimate: T) -> T {
        let d = self.cfg.lookahead;
        match self.cfg.guidance {
            LosGuidance::Ilos => {
                let e = y1 + self.cfg.kappa * estimate;
                d * y1 / (e * e + d * d)
            }
            LosGuidance::Alos => {
                let rate = self.cfg.gamma * vt * d * y1 / math::hypot(d, y1);
                let m = self.cfg.beta_max;
                if (estimate >= m && rate > T::zero()) || (estimate <= -m && rate < T::zero()) {
                    T::zero()
                } else {
                    rate
                }
            }
            LosGuidance::PlosHeading | LosGuidance::PlosCourse => T::zero(),
        }
    }

    /// The guidance at state `x`, target `mu` and estimate `estimate`
    /// (nothing advanced).
    pub fn guidance(&self, x: &Vector6<T>, mu: T, estimate: T) -> Result<LosSignals<T>, RunError> {
        let (u, v, r) = (x[3], x[4], x[5]);
        let vdot = self.model.v_dot(u, v, r);
        let l1 = layer1(
            &self.path,
            &self.gains,
            &self.approach,
            x,
            mu,
            self.model.q3(),
            self.udot(u),
            vdot,
        )?;
        let d = self.cfg.lookahead;
        let rate = self.estimate_rate(l1.y1, l1.vt, estimate);
        // e and ė of the LOS angle atan(e/Δ).
        let (e, edot) = match self.cfg.guidance {
            LosGuidance::Ilos => (
                l1.y1 + self.cfg.kappa * estimate,
                l1.y1dot + self.cfg.kappa * rate,
            ),
            _ => (l1.y1, l1.y1dot),
        };
        // The extra heading offset and its rate: β (course form), β̂ (ALOS).
        let (offset, offset_rate) = match self.cfg.guidance {
            LosGuidance::PlosCourse => (l1.beta, l1.betadot),
            LosGuidance::Alos => (estimate, rate),
            LosGuidance::PlosHeading | LosGuidance::Ilos => (T::zero(), T::zero()),
        };
        let psi_d = l1.psi_f - offset - math::atan(e / d);
        let r_d = l1.cc * l1.sdot - d * edot / (d * d + e * e) - offset_rate;
        Ok(LosSignals {
            l1,
            psi_d,
            r_d,
            estimate_rate: rate,
        })
    }
}

impl<P: Path<2, T>, T: Real> Controller<6, T> for Los<P, T> {
    type Command = Forces2<T>;
    type Diagnostics = LosDiagnostics<T>;

    fn step(&mut self, x: &Vector6<T>, dt: T) -> Result<(Forces2<T>, LosDiagnostics<T>), RunError> {
        check_input(x, dt)?;
        let g = self.guidance(x, self.mu, self.estimate)?;
        let (u, v, r) = (x[3], x[4], x[5]);
        // Filtered backward difference of r_d: D_k = (T_f D_{k−1} + r_d,k − r_d,k−1)/(T_f + dt).
        let rdot_d = match self.last_r_d {
            None => T::zero(),
            Some(prev) => {
                (self.cfg.rate_filter * self.rdot_d + (g.r_d - prev)) / (self.cfg.rate_filter + dt)
            }
        };
        let psi_tilde = math::wrap_angle(x[2] - g.psi_d);
        let c = &self.cfg;
        let rdot_cmd =
            rdot_d - c.k_r * (r - g.r_d) - c.k_psi * psi_tilde - c.k_i * self.yaw_integral;
        let cmd = Forces2 {
            f: self.model.m_u * self.udot(u) + self.model.d_u(u, v),
            gamma: self.model.m_r * rdot_cmd + self.model.d_r(u, v, r),
        };
        if !(cmd.f.is_finite() && cmd.gamma.is_finite()) {
            return Err(RunError::NonFiniteCommand);
        }
        let estimate = self.estimate;
        let next_estimate = match c.guidance {
            LosGuidance::Alos => {
                math::clamp(estimate + dt * g.estimate_rate, -c.beta_max, c.beta_max)
            }
            _ => estimate + dt * g.estimate_rate,
        };
        if !next_estimate.is_finite() {
            return Err(RunError::NonFiniteEstimate);
        }
        let next_mu = advance_target(&self.path, self.mu, g.l1.sdot, dt)?;
        let l1 = &g.l1;
        let diag = LosDiagnostics {
            common: Diagnostics2 {
                mu: self.mu,
                s1: l1.s1,
                y1: l1.y1,
                psi_e: l1.psi,
                delta: math::wrap_angle(g.psi_d - l1.psi_f),
                eps: r - g.r_d,
                lyapunov: T::c(0.5) * psi_tilde * psi_tilde + T::c(0.5) * (r - g.r_d) * (r - g.r_d),
                sdot: l1.sdot,
                vt: l1.vt,
                denominator: l1.denominator,
                psi_wraps: self.wraps.update(l1.psi),
            },
            psi_d: g.psi_d,
            r_d: g.r_d,
            rdot_d,
            psi_tilde,
            estimate,
        };
        self.rdot_d = rdot_d;
        self.last_r_d = Some(g.r_d);
        self.prev = (self.yaw_integral, estimate);
        self.yaw_integral += dt * psi_tilde;
        self.estimate = next_estimate;
        self.mu = next_mu;
        Ok((cmd, diag))
    }

    fn reset(&mut self) {
        self.mu = self.mu0;
        self.estimate = T::zero();
        self.yaw_integral = T::zero();
        self.rdot_d = T::zero();
        self.last_r_d = None;
        self.wraps = WrapCounter::default();
        self.prev = (T::zero(), T::zero());
        self.frozen = 0;
    }

    /// Conditional integration: a saturated Γ undoes the tick's updates of
    /// ∫ψ̃ and y_int/β̂.
    fn observe_applied(&mut self, commanded: &Forces2<T>, applied: &Forces2<T>) {
        if applied.gamma != commanded.gamma {
            (self.yaw_integral, self.estimate) = self.prev;
            self.frozen += 1;
        }
    }

    /// After a measurement gap: the virtual target re-initialised at the
    /// foot of the normal from the vehicle (s1 = 0), the yaw autopilot's
    /// integral ∫ψ̃ reset, and the ṙ_d filter restarted (its backward
    /// difference would otherwise span the gap; the next tick uses ṙ_d = 0,
    /// as the first). The guidance estimate y_int (ILOS) or β̂ (ALOS) is kept:
    /// it estimates the crab angle of the current, which the gap did not
    /// change (as the robust law keeps p̂, d̂). The bumpless start does the
    /// same (default): the first command is the law's at the current state.
    fn recover(&mut self, x: &Vector6<T>) -> Result<(), RunError> {
        self.mu = project_target(&self.path, [x[0], x[1]], self.mu)?;
        self.yaw_integral = T::zero();
        self.rdot_d = T::zero();
        self.last_r_d = None;
        Ok(())
    }
}
