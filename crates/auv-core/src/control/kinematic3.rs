//! The 3-D kinematic (guidance) layer shared by the Z21 controllers
//! (SPEC §8; Z21 eq. 21–22 with the corrections SPEC §8 records).
//!
//! ```text
//! ṡ   = v_t cosψ_e cosθ_e + k1 x_e,   ϖ̇ = ṡ / |P′(ϖ)|            (sign fixed by Z21's own eq. 34–35)
//! ω_θ = θ̇_app − k2(θ_e − θ_app) + z_e v_t f(θ_e, θ_app)/γ
//! ω_ψ = ψ̇_app − k3(ψ_e − ψ_app) − y_e v_t cosθ_e f(ψ_e, ψ_app)/γ
//! q_d = −α̇ + c2 ṡ + sat_L(ω_θ)
//! r_d = cosθ [−β̇ + c1 ṡ + sat_L(ω_ψ)]
//! ```
//! ω_θ, ω_ψ are the flight-path-rate parts of the virtual inputs: on
//! q = q_d, r = r_d the velocity direction obeys θ̇_e = ω_θ, ψ̇_e = ω_ψ.
//! With V1 = ½|d_e|²/γ + ½(θ_e−θ_app)² + ½(ψ_e−ψ_app)² and no limit L,
//! V̇1 = −k1x_e²/γ − k2(θ_e−θ_app)² − k3(ψ_e−ψ_app)² + v_t cosθ_e y_e sinψ_app/γ − v_t z_e sinθ_app/γ ≤ 0.
//! Z21 prints γ = 1, no limit and no cosθ_e on the y_e term ("paper"
//! configuration); γ (m²) and the limit L (rad/s) are what a working design on
//! this vehicle needs (SPEC §8). The approach-angle rates use the exact ḋ_e.
//!
//! α̇, β̇ are not measured. Default: a filtered derivative s/(T_f s + 1) of
//! the exact flow angles, discretised exactly for a zero-order hold:
//! y_{k+1} = y_k + (1 − e^{−dt/T_f})(α_k − y_k), α̇ ≈ (α_k − y_k)/T_f.
//! Option: exact rates from the IMU (the plant's accelerations and angular
//! rates, [`Controller::observe_rates`]).
//!
//! After a measurement gap ([`Kinematic3::recover`], the fault policy of the
//! fuzzy and FSMC laws) ϖ is re-initialised at the foot of the normal from
//! the position ([`crate::guidance::project_target`]) and the α̇, β̇
//! filters restart.

use super::{check_mu0, Controller, VelocityRef};
use crate::error::{finite, positive, Error, RunError};
use crate::guidance::three::{
    errors3, errors3_rate, sin_difference_quotient, ApproachAngles3, Errors3,
};
use crate::guidance::{advance_target, project_target};
use crate::math;
use crate::model::do_pan::rotation;
use crate::path::{Frame3, Path};
use crate::Real;
use nalgebra::{Matrix3, SVector, Vector3};

/// How the kinematic layer obtains α̇, β̇.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FlowRates<T: Real = f64> {
    /// Filtered derivative s/(T_f s + 1) with time constant `t_f` (s).
    Filtered { t_f: T },
    /// Exact rates from the IMU (accelerations and angular rates).
    Imu,
}

/// Configuration of the 3-D kinematic layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematic3Config<T: Real = f64> {
    /// Desired surge speed u_d, m/s.
    pub u_d: T,
    /// Virtual-target gain k1, 1/s.
    pub k1: T,
    /// Elevation gain k2, 1/s.
    pub k2: T,
    /// Azimuth gain k3, 1/s.
    pub k3: T,
    /// Approach angles ψ_a, θ_a ∈ (0, π/2], rad.
    pub psi_a: T,
    pub theta_a: T,
    /// Approach-angle gains k_ψ, k_θ, 1/m.
    pub k_psi: T,
    pub k_theta: T,
    /// Position weight γ in V1, m² (Z21: 1).
    pub gamma: T,
    /// Bound L on the flight-path-rate parts ω_θ, ω_ψ, rad/s (`None`: Z21, unbounded).
    pub rate_limit: Option<T>,
    /// Include cosθ_e on the y_e cross term (exact cancellation; not in Z21).
    pub cos_theta_e: bool,
    /// Source of α̇, β̇.
    pub flow_rates: FlowRates<T>,
    /// |θ| at which the run stops (the Euler kinematics are singular at π/2), rad.
    pub pitch_limit: T,
}

impl Kinematic3Config<f64> {
    /// Z21 §4 gains: ψ_a = π/2, θ_a = π/3, k_ψ = 0.8, k_θ = 0.5, k1 = 0.5,
    /// k2 = 1, k3 = 1.5, u_d = 4 m/s (Case 1), γ = 1, no limit, no cosθ_e,
    /// α̇/β̇ filtered with T_f = 0.1 s, pitch limit 1.5 rad (86°).
    pub const Z21: Kinematic3Config<f64> = Kinematic3Config {
        u_d: 4.0,
        k1: 0.5,
        k2: 1.0,
        k3: 1.5,
        psi_a: core::f64::consts::FRAC_PI_2,
        theta_a: core::f64::consts::FRAC_PI_3,
        k_psi: 0.8,
        k_theta: 0.5,
        gamma: 1.0,
        rate_limit: None,
        cos_theta_e: false,
        flow_rates: FlowRates::Filtered { t_f: 0.1 },
        pitch_limit: 1.5,
    };

    /// The practical design: Z21's gains with γ = 20 m², L = 0.4 rad/s and
    /// the cosθ_e factor (SPEC §8).
    pub const PRACTICAL: Kinematic3Config<f64> = Kinematic3Config {
        gamma: 20.0,
        rate_limit: Some(0.4),
        cos_theta_e: true,
        ..Self::Z21
    };
}

impl<T: Real> Kinematic3Config<T> {
    fn validate(&self) -> Result<ApproachAngles3<T>, Error> {
        positive("u_d", self.u_d)?;
        positive("k1", self.k1)?;
        positive("k2", self.k2)?;
        positive("k3", self.k3)?;
        positive("gamma", self.gamma)?;
        if let Some(l) = self.rate_limit {
            positive("rate_limit", l)?;
        }
        if let FlowRates::Filtered { t_f } = self.flow_rates {
            positive("t_f", t_f)?;
        }
        finite("pitch_limit", self.pitch_limit)?;
        if !(self.pitch_limit > T::c(0.0) && self.pitch_limit < T::frac_pi_2()) {
            return Err(Error::OutOfRange {
                field: "pitch_limit",
                value: self.pitch_limit.to_f64(),
                allowed: "(0, pi/2)",
            });
        }
        ApproachAngles3::new(self.psi_a, self.theta_a, self.k_psi, self.k_theta)
    }
}

/// A filtered derivative s/(T_f s + 1), discretised exactly for a
/// zero-order hold, for angles (differences wrapped) or plain signals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RateFilter<T: Real = f64> {
    t_f: T,
    y: Option<T>,
    wrap: bool,
}

impl<T: Real> RateFilter<T> {
    /// Filter with time constant `t_f` > 0; `wrap` for angles.
    pub fn new(t_f: T, wrap: bool) -> Self {
        RateFilter { t_f, y: None, wrap }
    }
    /// The derivative estimate at input `x`; advances the state by `dt`.
    #[inline]
    pub fn update(&mut self, x: T, dt: T) -> T {
        let y = self.y.unwrap_or(x);
        let mut d = x - y;
        if self.wrap {
            d = math::wrap_angle(d);
        }
        let a = T::c(1.0) - math::exp(-dt / self.t_f);
        let mut next = y + a * d;
        if self.wrap {
            next = math::wrap_angle(next);
        }
        self.y = Some(next);
        d / self.t_f
    }
    /// Forget the state.
    pub fn reset(&mut self) {
        self.y = None;
    }
}

/// What the kinematic layer computes at one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Kinematic3Out<T: Real = f64> {
    /// Path parameter ϖ used at this tick.
    pub varpi: T,
    /// Errors d_e in the path frame, m.
    pub xe: T,
    pub ye: T,
    pub ze: T,
    /// ψ_e, θ_e, ψ_app, θ_app, rad.
    pub psi_e: T,
    pub theta_e: T,
    pub psi_app: T,
    pub theta_app: T,
    /// Flow angles and their rate estimates.
    pub alpha: T,
    pub beta: T,
    pub alphadot: T,
    pub betadot: T,
    /// Total speed, virtual-target rate.
    pub vt: T,
    pub sdot: T,
    /// Virtual inputs.
    pub u_d: T,
    pub q_d: T,
    pub r_d: T,
    /// Flight-path-rate parts before the limit.
    pub omega_theta: T,
    pub omega_psi: T,
    /// V1.
    pub lyapunov: T,
}

/// What a 3-D controller reports about a tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Diagnostics3<T: Real = f64> {
    /// The kinematic layer.
    pub kin: Kinematic3Out<T>,
    /// Velocity errors u_e, q_e, r_e.
    pub errors: [T; 3],
}

/// The path frame, the errors and the body-to-inertial rotation J at one state
/// ([`Kinematic3::errors`]).
pub type Geometry3<T> = (Frame3<T>, Errors3<T>, Matrix3<T>);

/// The 3-D kinematic layer: virtual target, errors, approach angles, q_d, r_d.
#[derive(Clone, Debug, PartialEq)]
pub struct Kinematic3<P, T: Real = f64> {
    path: P,
    cfg: Kinematic3Config<T>,
    approach: ApproachAngles3<T>,
    varpi0: T,
    varpi: T,
    alpha_f: RateFilter<T>,
    beta_f: RateFilter<T>,
    last_rates: Option<SVector<T, 10>>,
}

impl<P: Path<3, T>, T: Real> Kinematic3<P, T> {
    /// The layer on `path` from the parameter `varpi0`.
    pub fn new(path: P, cfg: Kinematic3Config<T>, varpi0: T) -> Result<Self, Error> {
        let approach = cfg.validate()?;
        let varpi0 = check_mu0(varpi0)?;
        let t_f = match cfg.flow_rates {
            FlowRates::Filtered { t_f } => t_f,
            FlowRates::Imu => T::c(1.0),
        };
        Ok(Kinematic3 {
            path,
            cfg,
            approach,
            varpi0,
            varpi: varpi0,
            alpha_f: RateFilter::new(t_f, false),
            beta_f: RateFilter::new(t_f, true),
            last_rates: None,
        })
    }

    /// Current ϖ.
    pub fn varpi(&self) -> T {
        self.varpi
    }
    /// The configuration.
    pub fn config(&self) -> &Kinematic3Config<T> {
        &self.cfg
    }
    /// The path.
    pub fn path(&self) -> &P {
        &self.path
    }
    /// Back to the initial state.
    pub fn reset(&mut self) {
        self.varpi = self.varpi0;
        self.alpha_f.reset();
        self.beta_f.reset();
        self.last_rates = None;
    }

    /// After a measurement gap (the fuzzy and FSMC laws' recovery): ϖ
    /// re-initialised at the foot of the normal from the position of `x`
    /// ([`project_target`], Newton seeded at the current ϖ), and the α̇, β̇
    /// filters restarted (their state is the flow angles of before the gap,
    /// and a backward difference across it would be a spike; the next tick
    /// reads α̇ = β̇ = 0, as the first). The IMU reading of
    /// [`Self::observe_rates`] is kept: it is the coming tick's.
    pub fn recover(&mut self, x: &SVector<T, 10>) -> Result<(), RunError> {
        self.varpi = project_target(&self.path, [x[0], x[1], x[2]], self.varpi)?;
        self.alpha_f.reset();
        self.beta_f.reset();
        Ok(())
    }

    /// The tick at `x`, guiding on `nu`, without advancing anything (ϖ and
    /// the filters are restored): what [`Self::step_with_velocity`] would
    /// return now. For the bumpless
    /// starts, which solve for the first command.
    pub(crate) fn peek(
        &mut self,
        x: &SVector<T, 10>,
        nu: &Vector3<T>,
        dt: T,
    ) -> Result<Kinematic3Out<T>, RunError> {
        let saved = (self.varpi, self.alpha_f, self.beta_f);
        let out = self.step_with_velocity(x, nu, dt);
        (self.varpi, self.alpha_f, self.beta_f) = saved;
        out
    }

    /// Store the plant's state derivative (IMU) for the next tick.
    pub fn observe_rates(&mut self, xdot: &SVector<T, 10>) {
        self.last_rates = Some(*xdot);
    }

    /// Whether this layer reads the IMU.
    pub fn uses_rates(&self) -> bool {
        self.cfg.flow_rates == FlowRates::Imu
    }

    /// Geometry and errors at state `x` and parameter `varpi`.
    pub fn errors(&self, x: &SVector<T, 10>, varpi: T) -> Result<Geometry3<T>, RunError> {
        self.errors_with(x, &state_velocity(x), varpi)
    }

    /// Geometry and errors at the position and attitude of `x`, with `nu` =
    /// (u, v, w) (body axes) the velocity the guidance uses (the state's, or
    /// the water-relative one: [`Self::step_with_velocity`]).
    pub fn errors_with(
        &self,
        x: &SVector<T, 10>,
        nu: &Vector3<T>,
        varpi: T,
    ) -> Result<Geometry3<T>, RunError> {
        let frame = Frame3::from_point(&self.path.point(varpi))
            .ok_or(RunError::PathNotRegular { mu: varpi.to_f64() })?;
        let (theta, psi) = (x[3], x[4]);
        let j = rotation(theta, psi);
        let v_i = j * nu;
        let p = Vector3::new(x[0], x[1], x[2]);
        Ok((frame, errors3(&p, theta, psi, &v_i, &frame), j))
    }

    /// One tick of the kinematic layer: q_d, r_d and diagnostics; advances
    /// ϖ and the rate filters by `dt`. The guidance uses the state's
    /// velocity ([`Self::step_with_velocity`] with ν of `x`).
    pub fn step(&mut self, x: &SVector<T, 10>, dt: T) -> Result<Kinematic3Out<T>, RunError> {
        self.step_with_velocity(x, &state_velocity(x), dt)
    }

    /// One tick with `nu` = (u, v, w) (body axes, m/s) the velocity of the
    /// guidance (SPEC §8: v_I = R_IB ν, the errors' velocity direction ψ_e,
    /// θ_e, the flow angles α, β, v_t, ṡ, ḋ_e all from it): the ground
    /// velocity (the 5-DOF plant's ν) or the water-relative ν_r (SPEC §13).
    /// Position, attitude and q, r are those of `x`. With IMU flow rates the
    /// inertial acceleration a_I is formed from `x` and the plant's
    /// derivative (what an IMU measures); for a constant current
    /// d/dt(R_IB ν_r) = d/dt(R_IB ν) = a_I, so the rates are exact for either
    /// velocity (a sampled current's V̇_c, which no IMU sees, is left out of
    /// the water-relative one).
    pub fn step_with_velocity(
        &mut self,
        x: &SVector<T, 10>,
        nu: &Vector3<T>,
        dt: T,
    ) -> Result<Kinematic3Out<T>, RunError> {
        if !(dt > T::c(0.0) && dt.is_finite()) {
            return Err(RunError::InvalidTimeStep { dt: dt.to_f64() });
        }
        if !(x.iter().all(|v| v.is_finite()) && nu.iter().all(|v| v.is_finite())) {
            return Err(RunError::NonFiniteState);
        }
        let theta = x[3];
        if !(theta.abs() < self.cfg.pitch_limit) {
            return Err(RunError::PitchLimit {
                theta: theta.to_f64(),
            });
        }
        let (frame, e, j) = self.errors_with(x, nu, self.varpi)?;
        let vt = e.vt;
        if !(vt >= T::c(super::MIN_SPEED)) {
            return Err(RunError::SpeedTooLow { vt: vt.to_f64() });
        }
        let c = &self.cfg;
        let (xe, ye, ze) = (e.d_e[0], e.d_e[1], e.d_e[2]);
        let cpe = math::cos(e.psi_e);
        let cte = math::cos(e.theta_e);
        let sdot = vt * cpe * cte + c.k1 * xe;
        let de_dot = errors3_rate(&e, &frame, sdot);
        let (psi_app, dpsi_app) = self.approach.psi_app(ye);
        let (theta_app, dtheta_app) = self.approach.theta_app(ze);
        let psi_app_dot = dpsi_app * de_dot[1];
        let theta_app_dot = dtheta_app * de_dot[2];

        let (alphadot, betadot) = match c.flow_rates {
            FlowRates::Filtered { .. } => (
                self.alpha_f.update(e.alpha, dt),
                self.beta_f.update(e.beta, dt),
            ),
            FlowRates::Imu => match self.last_rates {
                Some(xd) => flow_rates_from_imu(x, &xd, &j, &frame, &e, sdot),
                None => (T::c(0.0), T::c(0.0)),
            },
        };

        let cos_y = if c.cos_theta_e { cte } else { T::c(1.0) };
        let omega_theta = theta_app_dot - c.k2 * (e.theta_e - theta_app)
            + ze * vt * sin_difference_quotient(e.theta_e, theta_app) / c.gamma;
        let omega_psi = psi_app_dot
            - c.k3 * (e.psi_e - psi_app)
            - ye * vt * cos_y * sin_difference_quotient(e.psi_e, psi_app) / c.gamma;
        let lim = |w: T| match c.rate_limit {
            Some(l) => math::clamp(w, -l, l),
            None => w,
        };
        let q_d = -alphadot + frame.c2 * sdot + lim(omega_theta);
        let r_d = math::cos(theta) * (-betadot + frame.c1 * sdot + lim(omega_psi));
        if !(q_d.is_finite() && r_d.is_finite()) {
            return Err(RunError::NonFiniteCommand);
        }
        let varpi = self.varpi;
        self.varpi = advance_target(&self.path, varpi, sdot, dt)?;
        let dth = e.theta_e - theta_app;
        let dps = e.psi_e - psi_app;
        Ok(Kinematic3Out {
            varpi,
            xe,
            ye,
            ze,
            psi_e: e.psi_e,
            theta_e: e.theta_e,
            psi_app,
            theta_app,
            alpha: e.alpha,
            beta: e.beta,
            alphadot,
            betadot,
            vt,
            sdot,
            u_d: c.u_d,
            q_d,
            r_d,
            omega_theta,
            omega_psi,
            lyapunov: T::c(0.5) * e.d_e.norm_squared() / c.gamma
                + T::c(0.5) * (dth * dth + dps * dps),
        })
    }
}

/// The velocity (u, v, w) of the state `x`.
#[inline]
fn state_velocity<T: Real>(x: &SVector<T, 10>) -> Vector3<T> {
    Vector3::new(x[5], x[6], x[7])
}

/// The velocity a 3-D kinematic layer guides on (SPEC §13): the
/// water-relative `nu_r` = (u_r, v_r, w_r) with [`VelocityRef::Water`], the
/// state's ν (the 5-DOF plant's, over ground) with [`VelocityRef::Ground`].
#[inline]
pub fn guidance_velocity<T: Real>(
    mode: VelocityRef,
    x: &SVector<T, 10>,
    nu_r: &[T; 3],
) -> Vector3<T> {
    match mode {
        VelocityRef::Water => Vector3::from(*nu_r),
        VelocityRef::Ground => state_velocity(x),
    }
}

/// Exact α̇, β̇ from the plant's state derivative (IMU): with
/// a_I = J ν̇ + (∂J/∂θ θ̇ + ∂J/∂ψ ψ̇) ν (ν, ν̇ of the plant's state) and
/// v̇_F = R_IFᵀ a_I − ω_F × v_F (v_F of the guidance velocity, `e`),
/// α̇ = θ̇_e + c2 ṡ − q, β̇ = ψ̇_e + c1 ṡ − r/cosθ.
fn flow_rates_from_imu<T: Real>(
    x: &SVector<T, 10>,
    xd: &SVector<T, 10>,
    j: &Matrix3<T>,
    frame: &Frame3<T>,
    e: &Errors3<T>,
    sdot: T,
) -> (T, T) {
    let (theta, psi) = (x[3], x[4]);
    let nu = Vector3::new(x[5], x[6], x[7]);
    let nudot = Vector3::new(xd[5], xd[6], xd[7]);
    let (st, ct) = math::sin_cos(theta);
    let (sp, cp) = math::sin_cos(psi);
    let dj_dtheta = Matrix3::new(
        -st * cp,
        T::c(0.0),
        ct * cp,
        -st * sp,
        T::c(0.0),
        ct * sp,
        -ct,
        T::c(0.0),
        -st,
    );
    let dj_dpsi = Matrix3::new(
        -ct * sp,
        -cp,
        -st * sp,
        ct * cp,
        -sp,
        st * cp,
        T::c(0.0),
        T::c(0.0),
        T::c(0.0),
    );
    let a_i = j * nudot + (dj_dtheta * xd[3] + dj_dpsi * xd[4]) * nu;
    let (stp, ctp) = math::sin_cos(frame.theta_p);
    let w = Vector3::new(-stp * frame.c1, frame.c2, ctp * frame.c1) * sdot;
    let vf = e.v_f;
    let vfd = frame.r_if.transpose() * a_i - w.cross(&vf);
    let h2 = vf[0] * vf[0] + vf[1] * vf[1];
    let h = math::sqrt(h2);
    let psi_e_dot = (vf[0] * vfd[1] - vf[1] * vfd[0]) / h2;
    let hd = (vf[0] * vfd[0] + vf[1] * vfd[1]) / h;
    let theta_e_dot = (-vfd[2] * h + vf[2] * hd) / (h2 + vf[2] * vf[2]);
    (
        theta_e_dot + frame.c2 * sdot - x[8],
        psi_e_dot + frame.c1 * sdot - x[9] / ct,
    )
}

/// Kinematic layer as a controller on its own (for analysis): the command
/// is the virtual input (u_d, q_d, r_d).
impl<P: Path<3, T>, T: Real> Controller<10, T> for Kinematic3<P, T> {
    type Command = [T; 3];
    type Diagnostics = Kinematic3Out<T>;

    fn step(&mut self, x: &SVector<T, 10>, dt: T) -> Result<([T; 3], Kinematic3Out<T>), RunError> {
        let out = Kinematic3::step(self, x, dt)?;
        Ok(([out.u_d, out.q_d, out.r_d], out))
    }
    fn reset(&mut self) {
        Kinematic3::reset(self)
    }
    /// [`Kinematic3::recover`].
    fn recover(&mut self, x: &SVector<T, 10>) -> Result<(), RunError> {
        Kinematic3::recover(self, x)
    }
    fn uses_rates(&self) -> bool {
        Kinematic3::uses_rates(self)
    }
    fn observe_rates(&mut self, xdot: &SVector<T, 10>) {
        Kinematic3::observe_rates(self, xdot)
    }
}

impl_cast!(Kinematic3Config {
    u_d: s,
    k1: s,
    k2: s,
    k3: s,
    psi_a: s,
    theta_a: s,
    k_psi: s,
    k_theta: s,
    gamma: s,
    rate_limit: os,
    cos_theta_e: k,
    flow_rates: c,
    pitch_limit: s
});

impl<T: Real> FlowRates<T> {
    /// The same source in precision `U`.
    pub fn cast<U: Real>(&self) -> FlowRates<U> {
        match *self {
            FlowRates::Filtered { t_f } => FlowRates::Filtered {
                t_f: crate::cast(t_f),
            },
            FlowRates::Imu => FlowRates::Imu,
        }
    }
}
