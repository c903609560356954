//! Fuzzy sliding-mode baseline (Z21 eq. 43–44, after Yu et al. 2018;
//! SPEC §10): a model-based comparison controller on the same 3-D
//! kinematic layer.
//!
//! ```text
//! τ_u = [u̇_d − f_u − k1f u_e − x_e cosθ_e cosψ_e / cos α − k2f sgn(u_e)]/g_u − ρ̂_u
//! τ_q = [q̇_d − f_q − k3f q_e − θ_e + θ_app − k4f sgn(q_e)]/g_q − ρ̂_q
//! τ_r = [ṙ_d − f_r − k5f r_e − ψ_e + ψ_app − k6f sgn(r_e)]/g_r − ρ̂_r
//! ρ̂_j = ξ̂_jᵀ S_j,   ξ̂̇_j = g_j j_e S_j / ζ_j
//! ```
//! f and g come from the nominal model: f = the free accelerations
//! (u̇, q̇, ṙ with zero input and no disturbance), g = (1/m11, 1/m55, 1/m66).
//! The weight law follows from V = ½ j_e² + ½ ζ_j ξ̃_jᵀξ̃_j with the
//! disturbance written g_j ξ*ᵀS_j. q̇_d, ṙ_d by filtered differentiation;
//! u̇_d = 0 (constant u_d). The fuzzy bases are those of the adaptive
//! controller ([`FuzzyBasis`]).
//!
//! Fault policy ([`super::supervisor`]). After a measurement gap the
//! kinematic layer recovers (ϖ at the 3-D foot of the normal, α̇, β̇
//! filters restarted) and the q̇_d, ṙ_d filters restart; ξ̂ is kept (ρ̂
//! estimates the disturbance, which a gap does not change). The bumpless
//! start moves each ξ̂ along S so that the first command is the applied one.
//!
//! Velocity (SPEC §13; [`FuzzySmc::with_velocity`]), as the adaptive fuzzy
//! controller: the kinetic layer (u_e = u_r − u_d, and the nominal model's
//! f evaluated on ν_r = ν − R_IBᵀV_c, where the physics acts) uses the
//! water-relative velocity handed beside the state; the kinematic layer ν_r
//! ([`VelocityRef::Water`], the default) or the state's ground ν
//! ([`VelocityRef::Ground`]). For a constant current ν̇_r = f(ν_r) + gτ
//! exactly (the plant's kinetics), so the model is the same as in still
//! water.

use super::fuzzy::{FuzzyBasis, NODES};
use super::kinematic3::{
    guidance_velocity, Diagnostics3, Kinematic3, Kinematic3Config, Kinematic3Out, RateFilter,
};
use super::{with_water_velocity, Controller, VelocityRef};
use crate::error::{non_negative, positive, Error, RunError};
use crate::math;
use crate::model::{DoPan, Forces3};
use crate::path::Path;
use crate::Real;
use nalgebra::SVector;

/// Gains of the fuzzy SMC (Z21 §4 / SPEC §10).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FsmcConfig<T: Real = f64> {
    /// The kinematic layer.
    pub kinematic: Kinematic3Config<T>,
    /// k1f … k6f.
    pub kf: [T; 6],
    /// ζ_uf, ζ_qf, ζ_rf.
    pub zeta: [T; 3],
    /// Fuzzy input spans per channel (as the adaptive controller).
    pub span: [T; 3],
    /// Time constant of the filtered derivatives of q_d, r_d, s.
    pub t_f: T,
}

impl FsmcConfig<f64> {
    /// k1f = 0.5, k2f = 0.1, k3f = 0.5, k4f = 0.1, k5f = 0.8, k6f = 0.5,
    /// ζ_uf = 1.0, ζ_qf = 0.5, ζ_rf = 0.2 (SPEC §10), on Z21's kinematic layer.
    pub const Z21: FsmcConfig<f64> = FsmcConfig {
        kinematic: Kinematic3Config::Z21,
        kf: [0.5, 0.1, 0.5, 0.1, 0.8, 0.5],
        zeta: [1.0, 0.5, 0.2],
        span: [2.0, 0.5, 0.5],
        t_f: 0.1,
    };
}

impl<T: Real> FsmcConfig<T> {
    fn validate(&self) -> Result<(), Error> {
        const KF: [&str; 6] = ["k1f", "k2f", "k3f", "k4f", "k5f", "k6f"];
        const ZETA: [&str; 3] = ["zeta_uf", "zeta_qf", "zeta_rf"];
        for (k, name) in self.kf.iter().zip(KF) {
            non_negative(name, *k)?;
        }
        for (z, name) in self.zeta.iter().zip(ZETA) {
            positive(name, *z)?;
        }
        positive("t_fd", self.t_f)?;
        Ok(())
    }
}

/// The fuzzy sliding-mode controller. Output: commanded (τ_u, τ_q, τ_r).
#[derive(Clone, Debug, PartialEq)]
pub struct FuzzySmc<P, T: Real = f64> {
    kin: Kinematic3<P, T>,
    cfg: FsmcConfig<T>,
    model: DoPan<T>,
    basis: [FuzzyBasis<T>; 3],
    xi: [SVector<T, NODES>; 3],
    rho: [T; 3],
    qd_f: RateFilter<T>,
    rd_f: RateFilter<T>,
    velocity: VelocityRef,
    /// ν_r of [`Controller::observe_water_velocity`] for the next tick.
    water: Option<[T; 3]>,
}

impl<P: Path<3, T>, T: Real> FuzzySmc<P, T> {
    /// The controller with nominal `model`, on `path` from `varpi0`.
    pub fn new(model: DoPan<T>, path: P, cfg: FsmcConfig<T>, varpi0: T) -> Result<Self, Error> {
        cfg.validate()?;
        let kin = Kinematic3::new(path, cfg.kinematic, varpi0)?;
        let basis = FuzzyBasis::channels(cfg.span)?;
        Ok(FuzzySmc {
            kin,
            cfg,
            model,
            basis,
            xi: [SVector::zeros(); 3],
            rho: [T::c(0.0); 3],
            qd_f: RateFilter::new(cfg.t_f, false),
            rd_f: RateFilter::new(cfg.t_f, false),
            velocity: VelocityRef::Water,
            water: None,
        })
    }

    /// The velocity the kinematic layer uses (default [`VelocityRef::Water`];
    /// module documentation).
    pub fn with_velocity(mut self, velocity: VelocityRef) -> Self {
        self.velocity = velocity;
        self
    }

    /// The velocity the kinematic layer uses.
    pub fn velocity(&self) -> VelocityRef {
        self.velocity
    }

    /// ρ̂ = ξ̂ᵀS of the last tick, per channel [u, q, r].
    pub fn rho(&self) -> [T; 3] {
        self.rho
    }
    /// The kinematic layer.
    pub fn kinematic(&self) -> &Kinematic3<P, T> {
        &self.kin
    }
    /// The fuzzy weights ξ̂_j per channel [u, q, r] (ρ̂_j = ξ̂_jᵀS_j).
    pub fn xi(&self) -> [[T; NODES]; 3] {
        self.xi.map(Into::into)
    }
    /// Set the fuzzy weights ξ̂ (a warm start, or a prepared state for a test
    /// of the weight law); [`Controller::reset`] sets them back to 0.
    pub fn set_xi(&mut self, xi: [[T; NODES]; 3]) {
        self.xi = xi.map(SVector::from);
    }
}

impl<P: Path<3, T>, T: Real> FuzzySmc<P, T> {
    /// The bracket v of each channel's law (τ_j = v_j/g_j − ρ̂_j), the gains
    /// g and the errors e at `xr` (the state with the water-relative ν_r in
    /// place of ν: what the kinetics act on), from the kinematic layer's tick
    /// `k` and the filtered q̇_d, ṙ_d. Pure.
    #[inline]
    fn model_part(
        &self,
        xr: &SVector<T, 10>,
        k: &Kinematic3Out<T>,
        qd_dot: T,
        rd_dot: T,
    ) -> ([T; 3], [T; 3], [T; 3]) {
        let free = self
            .model
            .kinetics(xr, &Forces3::default(), &[T::c(0.0); 5]);
        let f = [free[0], free[3], free[4]];
        let p = self.model.params();
        let g = [T::c(1.0) / p.m11, T::c(1.0) / p.m55, T::c(1.0) / p.m66];
        let e = [xr[5] - k.u_d, xr[8] - k.q_d, xr[9] - k.r_d];
        let kf = &self.cfg.kf;
        let couple_u = k.xe * math::cos(k.theta_e) * math::cos(k.psi_e) / math::cos(k.alpha);
        let v = [
            T::c(0.0) - f[0] - kf[0] * e[0] - couple_u - kf[1] * math::signum0(e[0]),
            qd_dot - f[1] - kf[2] * e[1] - k.theta_e + k.theta_app - kf[3] * math::signum0(e[1]),
            rd_dot - f[2] - kf[4] * e[2] - k.psi_e + k.psi_app - kf[5] * math::signum0(e[2]),
        ];
        (v, g, e)
    }

    /// One tick from the state `x` (ν over ground) and the water-relative
    /// velocity `nu_r` = (u_r, v_r, w_r) (body axes, m/s): the kinematic
    /// layer on ν_r or ν ([`Self::with_velocity`]), the kinetic layer on ν_r.
    pub fn step_with_water_velocity(
        &mut self,
        x: &SVector<T, 10>,
        nu_r: &[T; 3],
        dt: T,
    ) -> Result<(Forces3<T>, Diagnostics3<T>), RunError> {
        if !nu_r.iter().all(|v| v.is_finite()) {
            return Err(RunError::NonFiniteState);
        }
        let xr = with_water_velocity(x, nu_r);
        let nu = guidance_velocity(self.velocity, x, nu_r);
        let k = self.kin.step_with_velocity(x, &nu, dt)?;
        let qd_dot = self.qd_f.update(k.q_d, dt);
        let rd_dot = self.rd_f.update(k.r_d, dt);
        let (v, g, e) = self.model_part(&xr, &k, qd_dot, rd_dot);
        let mut tau = [T::c(0.0); 3];
        let mut xi = self.xi;
        for i in 0..3 {
            let s = self.basis[i].eval(e[i]);
            self.rho[i] = self.xi[i].dot(&s);
            tau[i] = v[i] / g[i] - self.rho[i];
            xi[i] += s * (g[i] * e[i] / self.cfg.zeta[i] * dt);
        }
        if !tau.iter().all(|t| t.is_finite()) {
            return Err(RunError::NonFiniteCommand);
        }
        if !xi.iter().all(|w| w.iter().all(|v| v.is_finite())) {
            return Err(RunError::NonFiniteEstimate);
        }
        self.xi = xi;
        Ok((
            Forces3 {
                tau_u: tau[0],
                tau_q: tau[1],
                tau_r: tau[2],
            },
            Diagnostics3 { kin: k, errors: e },
        ))
    }
}

impl<P: Path<3, T>, T: Real> Controller<10, T> for FuzzySmc<P, T> {
    type Command = Forces3<T>;
    type Diagnostics = Diagnostics3<T>;

    /// [`FuzzySmc::step_with_water_velocity`] with the ν_r of the last
    /// [`Controller::observe_water_velocity`], or the state's ν (no current).
    fn step(
        &mut self,
        x: &SVector<T, 10>,
        dt: T,
    ) -> Result<(Forces3<T>, Diagnostics3<T>), RunError> {
        let nu_r = self.water.take().unwrap_or([x[5], x[6], x[7]]);
        self.step_with_water_velocity(x, &nu_r, dt)
    }

    fn reset(&mut self) {
        self.kin.reset();
        self.xi = [SVector::zeros(); 3];
        self.rho = [T::c(0.0); 3];
        self.qd_f.reset();
        self.rd_f.reset();
        self.water = None;
    }

    /// After a measurement gap: the kinematic layer recovers
    /// ([`Kinematic3::recover`]: ϖ at the foot of the normal from the
    /// position, the α̇, β̇ filters restarted) and the q̇_d, ṙ_d filters
    /// restart (a backward difference across the gap, with q_d, r_d of a
    /// target that moved, would be a spike; the next tick reads
    /// q̇_d = ṙ_d = 0, as the first). The weights ξ̂ are kept: ρ̂ = ξ̂ᵀS
    /// estimates the disturbance of the vehicle (the model's
    /// g ξ*ᵀS), which the gap did not change — a parameter estimate, not an
    /// integral of a path error.
    fn recover(&mut self, x: &SVector<T, 10>) -> Result<(), RunError> {
        self.kin.recover(x)?;
        self.qd_f.reset();
        self.rd_f.reset();
        Ok(())
    }

    /// Bumpless start: [`Controller::recover`] at `x`, then the smallest
    /// change of each channel's ξ̂ (along S(e)) that makes the first command
    /// at `x` the applied one: τ_j = v_j/g_j − ξ̂_jᵀS_j solved for ξ̂_jᵀS_j,
    /// ξ̂_j += S_j (v_j/g_j − τ_a,j − ξ̂_jᵀS_j)/|S_j|².
    fn bumpless_start(&mut self, x: &SVector<T, 10>, applied: &Forces3<T>) -> Result<(), RunError> {
        self.recover(x)?;
        // The first tick (the filters just restarted read 0 for any dt), on
        // the velocities `step` would use: the last observed ν_r, or ν.
        let nu_r = self.water.unwrap_or([x[5], x[6], x[7]]);
        let nu = guidance_velocity(self.velocity, x, &nu_r);
        let k = self.kin.peek(x, &nu, T::c(1.0))?;
        let (v, g, e) = self.model_part(&with_water_velocity(x, &nu_r), &k, T::c(0.0), T::c(0.0));
        let tau = [applied.tau_u, applied.tau_q, applied.tau_r];
        let mut xi = self.xi;
        for i in 0..3 {
            let s = self.basis[i].eval(e[i]);
            let ss = s.dot(&s);
            if ss > T::c(0.0) {
                xi[i] += s * ((v[i] / g[i] - tau[i] - xi[i].dot(&s)) / ss);
            }
        }
        if !xi.iter().all(|w| w.iter().all(|v| v.is_finite())) {
            return Err(RunError::NonFiniteEstimate);
        }
        self.xi = xi;
        Ok(())
    }

    fn uses_rates(&self) -> bool {
        self.kin.uses_rates()
    }
    fn observe_rates(&mut self, xdot: &SVector<T, 10>) {
        self.kin.observe_rates(xdot)
    }
    fn observe_water_velocity(&mut self, nu_r: &[T; 3]) {
        self.water = Some(*nu_r);
    }
}

impl_cast!(FsmcConfig {
    kinematic: c,
    kf: a,
    zeta: a,
    span: a,
    t_f: s
});
