//! Line-of-sight guidance in 3-D with pitch, yaw and surge autopilots on the
//! 5-DOF plant (SPEC §12; Fossen & Aguiar 2024, Automatica 163:111556; MSS
//! `ALOS3D.m`).
//!
//! Errors d_e = (x_e, y_e, z_e) = R_IFᵀ(p − P(ϖ)) at the virtual target ϖ of
//! SPEC §8 (z_e > 0 below the path), which moves with
//! ṡ = v_t cosψ_e cosθ_e + k_s x_e, ϖ̇ = ṡ/|P′(ϖ)|. Guidance:
//!
//! ```text
//! ALOS: ψ_d = ψ_p − β̂_c − atan(y_e/Δ_h),   θ_d = θ_p + α̂_c + atan(z_e/Δ_v)
//!       β̂̇_c = γ_h Δ_h/√(Δ_h² + y_e²) · Proj(β̂_c, y_e),  α̂̇_c = γ_v Δ_v/√(Δ_v² + z_e²) · Proj(α̂_c, z_e)
//!       Proj(θ̂, τ) = (1 − c) τ if |θ̂| > M and θ̂ τ > 0, c = min(1, (θ̂² − M²)/(M̂² − M²)), M̂ = M + ε;  τ otherwise
//! ILOS: ψ_d = ψ_p − atan((y_e + κ_h y_int)/Δ_h),  ẏ_int = Δ_h y_e / ((y_e + κ_h y_int)² + Δ_h²)
//!       θ_d = θ_p + atan((z_e + κ_v z_int)/Δ_v),  ż_int = Δ_v z_e / ((z_e + κ_v z_int)² + Δ_v²)
//! ```
//!
//! (MSS uses M̂² in the numerator of c, so c ≡ 1 and the estimate freezes at
//! the bound; the intended form is the one above, SPEC §12.) The references'
//! rates are analytic, with the exact ḋ_e of SPEC §8:
//!
//! ```text
//! ψ̇_d = c1 ṡ − [β̂̇_c] − Δ_h ė_h/(Δ_h² + e_h²),   θ̇_d = c2 ṡ + [α̂̇_c] + Δ_v ė_v/(Δ_v² + e_v²)
//! r_d = cosθ ψ̇_d (ψ̇ = r/cosθ),   q_d = θ̇_d (θ̇ = q)
//! ```
//!
//! Autopilots, feedback linearising on the controller's nominal model
//! (f_∇ the model's acceleration with zero input):
//!
//! ```text
//! τ_r = m66 (ṙ_d − k_r (r − r_d) − k_ψ ψ̃ − k_iψ ∫ψ̃ − f_r),   ψ̃ = ssa(ψ − ψ_d)
//! τ_q = m55 (q̇_d − k_q (q − q_d) − k_θ θ̃ − k_iθ ∫θ̃ − f_q),   θ̃ = ssa(θ − θ_d)
//! τ_u = m11 (−k_u (u_r − u_d) − f_u)     (u_r = u without a current; see Velocity)
//! ```
//!
//! ṙ_d, q̇_d are filtered backward differences (T_f, as in 2-D). Anti-windup:
//! an integral ∫ψ̃ (∫θ̃) does not advance in a tick whose commanded τ_r (τ_q)
//! exceeds the model's limit (conditional integration). The estimates and
//! integrals advance by forward Euler.
//!
//! Fault policy ([`super::supervisor`]). After a measurement gap ϖ is
//! re-initialised at the 3-D foot of the normal from the position
//! ([`crate::guidance::project_target`]), the error integrals ∫ψ̃, ∫θ̃ reset
//! and the ṙ_d, q̇_d filters restarted; the guidance estimates (β̂_c, α̂_c or
//! y_int, z_int: the current's crab and flight-path offset) are kept, as in
//! 2-D. The bumpless start back-calculates ∫ψ̃, ∫θ̃ so that the first τ_r,
//! τ_q are the applied ones.
//!
//! Velocity (SPEC §13). The 5-DOF plant's ν is over ground; in a current
//! its kinetics act on ν_r = ν − R_IBᵀV_c. The autopilots are kinetic: the
//! surge law regulates the speed through the water, u_r → u_d, and the
//! nominal model's drift f_∇ is evaluated at ν_r, where the physics acts —
//! both on the ν_r handed beside the state
//! ([`Controller::observe_water_velocity`], or
//! [`Los3::step_with_water_velocity`]), as the Z21 laws' kinetic layer. The
//! guidance is geometric: d_e from the position, its exact rate ḋ_e (and
//! v_t, ṡ) from the state's ground velocity. Without a current ν_r = ν and
//! nothing changes.
//!
//! On a path of straight legs ([`Polyline3`](crate::path::Polyline3), MSS's
//! waypoint missions) the target switches to the next leg when it passes
//! the leg's end or, first, when the vehicle is within the switching radius
//! of the next waypoint ([`Path::switch_leg`], at the start of a tick); the
//! estimates and integrals are kept across a switch, as MSS keeps β̂_c, α̂_c.

use super::{check_input, with_water_velocity, Controller};
use crate::error::{finite, non_negative, positive, Error, RunError};
use crate::guidance::three::{errors3, errors3_rate};
use crate::guidance::{advance_target, project_target};
use crate::math;
use crate::model::{DoPan, Forces3, State3};
use crate::path::{Frame3, Path};
use crate::Real;
use nalgebra::Vector3;

/// The 3-D LOS guidance law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Los3Guidance {
    /// Adaptive LOS (Fossen & Aguiar 2024).
    Alos,
    /// Integral LOS in both planes.
    Ilos,
}

/// Gains of the 3-D LOS controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Los3Config<T: Real = f64> {
    /// The guidance law.
    pub guidance: Los3Guidance,
    /// Horizontal and vertical lookahead distances Δ_h, Δ_v, m.
    pub lookahead_h: T,
    pub lookahead_v: T,
    /// ALOS adaptation gains γ_h, γ_v, 1/s (rad per m of error per s… per unit of Proj).
    pub gamma_h: T,
    pub gamma_v: T,
    /// ILOS integral gains κ_h, κ_v.
    pub kappa_h: T,
    pub kappa_v: T,
    /// Projection bound M, rad, in (0, π/2); the projection's margin ε, rad (> 0).
    pub projection_bound: T,
    pub projection_margin: T,
    /// Yaw autopilot gains k_ψ (1/s²), k_r (1/s), k_iψ (1/s³, ≥ 0).
    pub k_psi: T,
    pub k_r: T,
    pub k_i_psi: T,
    /// Pitch autopilot gains k_θ, k_q, k_iθ.
    pub k_theta: T,
    pub k_q: T,
    pub k_i_theta: T,
    /// Surge: u_d (m/s) and k_u (1/s).
    pub u_d: T,
    pub k_u: T,
    /// Virtual-target gain k_s, 1/s (Z21's k1).
    pub k_s: T,
    /// Time constant of the ṙ_d, q̇_d filters, s (≥ 0).
    pub rate_filter: T,
}

impl Los3Config<f64> {
    /// Defaults: Δ_h = Δ_v = 15 m (≈ 3 Do & Pan lengths, 5.5 m; SPEC §12),
    /// γ_h = γ_v = 0.002, κ_h = κ_v = 0.3, M = 20° (MSS), ε = 1°, autopilot
    /// poles at −1 rad/s (k = 3, 3, 1 in yaw and pitch), k_u = 1 1/s,
    /// u_d = 4 m/s and k_s = 0.5 1/s (Z21 Case 1), T_f = 0.1 s.
    pub const DEFAULT: Los3Config = Los3Config {
        guidance: Los3Guidance::Alos,
        lookahead_h: 15.0,
        lookahead_v: 15.0,
        gamma_h: 0.002,
        gamma_v: 0.002,
        kappa_h: 0.3,
        kappa_v: 0.3,
        projection_bound: 20.0 * core::f64::consts::PI / 180.0,
        projection_margin: core::f64::consts::PI / 180.0,
        k_psi: 3.0,
        k_r: 3.0,
        k_i_psi: 1.0,
        k_theta: 3.0,
        k_q: 3.0,
        k_i_theta: 1.0,
        u_d: 4.0,
        k_u: 1.0,
        k_s: 0.5,
        rate_filter: 0.1,
    };
}

impl<T: Real> Los3Config<T> {
    /// Check every gain.
    pub fn validate(&self) -> Result<(), Error> {
        positive("lookahead_h", self.lookahead_h)?;
        positive("lookahead_v", self.lookahead_v)?;
        positive("gamma_h", self.gamma_h)?;
        positive("gamma_v", self.gamma_v)?;
        positive("kappa_h", self.kappa_h)?;
        positive("kappa_v", self.kappa_v)?;
        finite("projection_bound", self.projection_bound)?;
        if !(self.projection_bound > T::zero() && self.projection_bound < T::frac_pi_2()) {
            return Err(Error::OutOfRange {
                field: "projection_bound",
                value: self.projection_bound.to_f64(),
                allowed: "(0, pi/2)",
            });
        }
        positive("projection_margin", self.projection_margin)?;
        positive("k_psi", self.k_psi)?;
        positive("k_r", self.k_r)?;
        non_negative("k_i_psi", self.k_i_psi)?;
        positive("k_theta", self.k_theta)?;
        positive("k_q", self.k_q)?;
        non_negative("k_i_theta", self.k_i_theta)?;
        positive("u_d", self.u_d)?;
        positive("k_u", self.k_u)?;
        positive("k_s", self.k_s)?;
        non_negative("rate_filter", self.rate_filter)?;
        Ok(())
    }

    /// Proj(θ̂, τ) of SPEC §12 with M = `projection_bound`, M̂ = M + ε.
    #[inline]
    pub fn projection(&self, estimate: T, tau: T) -> T {
        let m = self.projection_bound;
        let mh = m + self.projection_margin;
        if estimate.abs() > m && estimate * tau > T::zero() {
            let c = ((estimate * estimate - m * m) / (mh * mh - m * m)).min(T::one());
            (T::one() - c) * tau
        } else {
            tau
        }
    }
}

impl<T: Real> Default for Los3Config<T> {
    /// [`Los3Config::DEFAULT`] in precision `T`.
    fn default() -> Self {
        Los3Config::DEFAULT.cast()
    }
}

impl_cast!(Los3Config {
    guidance: k,
    lookahead_h: s,
    lookahead_v: s,
    gamma_h: s,
    gamma_v: s,
    kappa_h: s,
    kappa_v: s,
    projection_bound: s,
    projection_margin: s,
    k_psi: s,
    k_r: s,
    k_i_psi: s,
    k_theta: s,
    k_q: s,
    k_i_theta: s,
    u_d: s,
    k_u: s,
    k_s: s,
    rate_filter: s
});

/// The 3-D guidance at one instant (nothing advanced).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Los3Signals<T: Real = f64> {
    /// d_e, m.
    pub d_e: [T; 3],
    /// ψ_e, θ_e, α, β of SPEC §8, rad.
    pub psi_e: T,
    pub theta_e: T,
    pub alpha: T,
    pub beta: T,
    /// Total speed, m/s; ṡ, m/s.
    pub vt: T,
    pub sdot: T,
    /// ψ_d, θ_d (rad) and their rates ψ̇_d, θ̇_d (rad/s).
    pub psi_d: T,
    pub theta_d: T,
    pub psi_d_dot: T,
    pub theta_d_dot: T,
    /// Rates of the estimates (β̂_c, α̂_c or y_int, z_int).
    pub rates: [T; 2],
}

/// What the 3-D LOS controller reports about a tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Los3Diagnostics<T: Real = f64> {
    /// Path parameter ϖ used in this tick.
    pub varpi: T,
    /// The guidance.
    pub signals: Los3Signals<T>,
    /// r_d, q_d (rad/s) and the filtered ṙ_d, q̇_d (rad/s²).
    pub r_d: T,
    pub q_d: T,
    pub r_d_dot: T,
    pub q_d_dot: T,
    /// The estimates used in this tick: (β̂_c, α̂_c) rad or (y_int, z_int) m.
    pub estimates: [T; 2],
}

/// The 3-D LOS controller.
#[derive(Clone, Debug, PartialEq)]
pub struct Los3<P, T: Real = f64> {
    model: DoPan<T>,
    path: P,
    cfg: Los3Config<T>,
    varpi0: T,
    varpi: T,
    estimates: [T; 2],
    integrals: [T; 2],
    filters: [T; 2],
    last: Option<[T; 2]>,
    /// ν_r of the last [`Controller::observe_water_velocity`], for the next tick.
    water: Option<[T; 3]>,
}

impl<P: Path<3, T>, T: Real> Los3<P, T> {
    /// The controller with its nominal `model`, following `path` from ϖ0.
    pub fn new(model: DoPan<T>, path: P, cfg: Los3Config<T>, varpi0: T) -> Result<Self, Error> {
        cfg.validate()?;
        finite("varpi0", varpi0)?;
        Ok(Los3 {
            model,
            path,
            cfg,
            varpi0,
            varpi: varpi0,
            estimates: [T::zero(); 2],
            integrals: [T::zero(); 2],
            filters: [T::zero(); 2],
            last: None,
            water: None,
        })
    }

    /// ϖ.
    pub fn varpi(&self) -> T {
        self.varpi
    }
    /// (β̂_c, α̂_c) (ALOS, rad) or (y_int, z_int) (ILOS, m).
    pub fn estimates(&self) -> [T; 2] {
        self.estimates
    }
    /// (∫ψ̃ dt, ∫θ̃ dt), rad s.
    pub fn integrals(&self) -> [T; 2] {
        self.integrals
    }
    /// The gains.
    pub fn config(&self) -> &Los3Config<T> {
        &self.cfg
    }
    /// The path.
    pub fn path(&self) -> &P {
        &self.path
    }

    /// The guidance at state `x`, parameter `varpi`, estimates `est`.
    pub fn guidance(
        &self,
        x: &State3<T>,
        varpi: T,
        est: [T; 2],
    ) -> Result<Los3Signals<T>, RunError> {
        let frame = Frame3::from_point(&self.path.point(varpi))
            .ok_or(RunError::PathNotRegular { mu: varpi.to_f64() })?;
        let p = Vector3::new(x[0], x[1], x[2]);
        let v_i = self.model.inertial_velocity(x);
        let e = errors3(&p, x[3], x[4], &v_i, &frame);
        if !(e.vt >= T::c(super::MIN_SPEED)) {
            return Err(RunError::SpeedTooLow { vt: e.vt.to_f64() });
        }
        let c = &self.cfg;
        let sdot = e.vt * math::cos(e.psi_e) * math::cos(e.theta_e) + c.k_s * e.d_e[0];
        let de_dot = errors3_rate(&e, &frame, sdot);
        let (ye, ze) = (e.d_e[1], e.d_e[2]);
        let (dh, dv) = (c.lookahead_h, c.lookahead_v);
        let (psi_d, theta_d, psi_d_dot, theta_d_dot, rates) = match c.guidance {
            Los3Guidance::Alos => {
                let rb = c.gamma_h * dh / math::hypot(dh, ye) * c.projection(est[0], ye);
                let ra = c.gamma_v * dv / math::hypot(dv, ze) * c.projection(est[1], ze);
                (
                    frame.psi_p - est[0] - math::atan(ye / dh),
                    frame.theta_p + est[1] + math::atan(ze / dv),
                    frame.c1 * sdot - rb - dh * de_dot[1] / (dh * dh + ye * ye),
                    frame.c2 * sdot + ra + dv * de_dot[2] / (dv * dv + ze * ze),
                    [rb, ra],
                )
            }
            Los3Guidance::Ilos => {
                let eh = ye + c.kappa_h * est[0];
                let ev = ze + c.kappa_v * est[1];
                let ry = dh * ye / (eh * eh + dh * dh);
                let rz = dv * ze / (ev * ev + dv * dv);
                let ehd = de_dot[1] + c.kappa_h * ry;
                let evd = de_dot[2] + c.kappa_v * rz;
                (
                    frame.psi_p - math::atan(eh / dh),
                    frame.theta_p + math::atan(ev / dv),
                    frame.c1 * sdot - dh * ehd / (dh * dh + eh * eh),
                    frame.c2 * sdot + dv * evd / (dv * dv + ev * ev),
                    [ry, rz],
                )
            }
        };
        Ok(Los3Signals {
            d_e: [e.d_e[0], ye, ze],
            psi_e: e.psi_e,
            theta_e: e.theta_e,
            alpha: e.alpha,
            beta: e.beta,
            vt: e.vt,
            sdot,
            psi_d,
            theta_d,
            psi_d_dot,
            theta_d_dot,
            rates,
        })
    }

    /// One tick from the state `x` (ν over ground) and the water-relative
    /// velocity `nu_r` = (u_r, v_r, w_r) (body axes, m/s): the guidance on
    /// the state, the autopilots on ν_r (the module's Velocity section).
    pub fn step_with_water_velocity(
        &mut self,
        x: &State3<T>,
        nu_r: &[T; 3],
        dt: T,
    ) -> Result<(Forces3<T>, Los3Diagnostics<T>), RunError> {
        check_input(x, dt)?;
        if !nu_r.iter().all(|v| v.is_finite()) {
            return Err(RunError::NonFiniteState);
        }
        // A path of straight legs (Polyline3) moves the target on to the next
        // leg inside MSS's switching radius; every smooth path leaves ϖ.
        // The estimates β̂_c, α̂_c and the integrals carry over (as in MSS).
        if let Some(next) = self
            .path
            .switch_leg(self.varpi, &Vector3::new(x[0], x[1], x[2]))
        {
            self.varpi = next;
        }
        let g = self.guidance(x, self.varpi, self.estimates)?;
        let c = self.cfg;
        let (theta, psi, u, q, r) = (x[3], x[4], nu_r[0], x[8], x[9]);
        let r_d = math::cos(theta) * g.psi_d_dot;
        let q_d = g.theta_d_dot;
        // Filtered backward differences of (r_d, q_d).
        let now = [r_d, q_d];
        let rates = match self.last {
            None => [T::zero(); 2],
            Some(prev) => core::array::from_fn(|i| {
                (c.rate_filter * self.filters[i] + (now[i] - prev[i])) / (c.rate_filter + dt)
            }),
        };
        let psi_t = math::wrap_angle(psi - g.psi_d);
        let theta_t = math::wrap_angle(theta - g.theta_d);
        // The model's drift accelerations (zero input, no disturbance).
        let f0 = self.model.kinetics(
            &with_water_velocity(x, nu_r),
            &Forces3::default(),
            &[T::zero(); 5],
        );
        let p = self.model.params();
        let cmd = Forces3 {
            tau_u: p.m11 * (-c.k_u * (u - c.u_d) - f0[0]),
            tau_q: p.m55
                * (rates[1]
                    - c.k_q * (q - q_d)
                    - c.k_theta * theta_t
                    - c.k_i_theta * self.integrals[1]
                    - f0[3]),
            tau_r: p.m66
                * (rates[0]
                    - c.k_r * (r - r_d)
                    - c.k_psi * psi_t
                    - c.k_i_psi * self.integrals[0]
                    - f0[4]),
        };
        if !(cmd.tau_u.is_finite() && cmd.tau_q.is_finite() && cmd.tau_r.is_finite()) {
            return Err(RunError::NonFiniteCommand);
        }
        let next_est = [
            self.estimates[0] + dt * g.rates[0],
            self.estimates[1] + dt * g.rates[1],
        ];
        if !next_est.iter().all(|v| v.is_finite()) {
            return Err(RunError::NonFiniteEstimate);
        }
        let next_varpi = advance_target(&self.path, self.varpi, g.sdot, dt)?;
        let diag = Los3Diagnostics {
            varpi: self.varpi,
            signals: g,
            r_d,
            q_d,
            r_d_dot: rates[0],
            q_d_dot: rates[1],
            estimates: self.estimates,
        };
        // Conditional integration: no integral update while its input saturates.
        if cmd.tau_r.abs() <= p.tau_r_max {
            self.integrals[0] += dt * psi_t;
        }
        if cmd.tau_q.abs() <= p.tau_q_max {
            self.integrals[1] += dt * theta_t;
        }
        self.filters = rates;
        self.last = Some(now);
        self.estimates = next_est;
        self.varpi = next_varpi;
        Ok((cmd, diag))
    }
}

impl<P: Path<3, T>, T: Real> Controller<10, T> for Los3<P, T> {
    type Command = Forces3<T>;
    type Diagnostics = Los3Diagnostics<T>;

    /// [`Los3::step_with_water_velocity`] with the ν_r of the last
    /// [`Controller::observe_water_velocity`], or the state's ν (no current).
    fn step(&mut self, x: &State3<T>, dt: T) -> Result<(Forces3<T>, Los3Diagnostics<T>), RunError> {
        let nu_r = self.water.take().unwrap_or([x[5], x[6], x[7]]);
        self.step_with_water_velocity(x, &nu_r, dt)
    }

    fn observe_water_velocity(&mut self, nu_r: &[T; 3]) {
        self.water = Some(*nu_r);
    }

    fn reset(&mut self) {
        self.varpi = self.varpi0;
        self.estimates = [T::zero(); 2];
        self.integrals = [T::zero(); 2];
        self.filters = [T::zero(); 2];
        self.last = None;
        self.water = None;
    }

    /// After a measurement gap: ϖ re-initialised at the foot of the normal
    /// from the position ([`project_target`], Newton seeded at the current
    /// ϖ), the autopilots' integrals ∫ψ̃, ∫θ̃ reset (error integrals, reset
    /// after a gap as firmware guidance does) and the ṙ_d, q̇_d filters
    /// restarted (their backward difference would span the gap; the next
    /// tick reads ṙ_d = q̇_d = 0, as the first). The guidance estimates
    /// (β̂_c, α̂_c) or (y_int, z_int) are kept: they estimate the crab and
    /// the flight-path offset of the current, which the gap did not change
    /// (as the 2-D LOS law keeps β̂, y_int).
    fn recover(&mut self, x: &State3<T>) -> Result<(), RunError> {
        self.varpi = project_target(&self.path, [x[0], x[1], x[2]], self.varpi)?;
        self.integrals = [T::zero(); 2];
        self.filters = [T::zero(); 2];
        self.last = None;
        Ok(())
    }

    /// Bumpless start: [`Controller::recover`] at `x`, then the integrals
    /// chosen so that the first command's τ_r, τ_q are the applied ones (the
    /// back-calculation of a PID's bumpless transfer; with ṙ_d = q̇_d = 0 on
    /// that tick):
    ///
    /// ```text
    /// ∫ψ̃ = (−k_r (r − r_d) − k_ψ ψ̃ − f_r − τ_r,a/m66) / k_iψ,   likewise ∫θ̃ with q, θ, m55
    /// ```
    /// An autopilot without integral action (k_i = 0) keeps ∫ = 0: its first
    /// command is the law's. The surge law has no state: τ_u is the law's.
    fn bumpless_start(&mut self, x: &State3<T>, applied: &Forces3<T>) -> Result<(), RunError> {
        self.recover(x)?;
        check_input(x, T::one())?;
        let g = self.guidance(x, self.varpi, self.estimates)?;
        let c = self.cfg;
        let (theta, psi, q, r) = (x[3], x[4], x[8], x[9]);
        let r_d = math::cos(theta) * g.psi_d_dot;
        let q_d = g.theta_d_dot;
        let psi_t = math::wrap_angle(psi - g.psi_d);
        let theta_t = math::wrap_angle(theta - g.theta_d);
        // The coming tick's ν_r (observed before it), as its step will use.
        let nu_r = self.water.unwrap_or([x[5], x[6], x[7]]);
        let f0 = self.model.kinetics(
            &with_water_velocity(x, &nu_r),
            &Forces3::default(),
            &[T::zero(); 5],
        );
        let p = self.model.params();
        let solve = |k_i: T, rest: T| {
            if k_i > T::zero() {
                rest / k_i
            } else {
                T::zero()
            }
        };
        let integrals = [
            solve(
                c.k_i_psi,
                -c.k_r * (r - r_d) - c.k_psi * psi_t - f0[4] - applied.tau_r / p.m66,
            ),
            solve(
                c.k_i_theta,
                -c.k_q * (q - q_d) - c.k_theta * theta_t - f0[3] - applied.tau_q / p.m55,
            ),
        ];
        if !integrals.iter().all(|v| v.is_finite()) {
            return Err(RunError::NonFiniteEstimate);
        }
        self.integrals = integrals;
        Ok(())
    }
}
