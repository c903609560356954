//! The 3-D adaptive fuzzy controller with saturation, Z21 (SPEC §8–9), on
//! its kinematic (guidance) layer.
//!
//! Currents (SPEC §13): the 5-DOF state's velocity is over ground. A vehicle
//! that also measures its velocity through the water (a DVL in water-track)
//! hands it with `auv_fuzzy_*_observe_water_velocity` before the tick: the
//! kinetic layer acts on it (u_e = u_r − u_d), and so does the kinematic
//! layer (the core's default water-velocity mode). Without it a tick uses
//! the state's velocity in both layers. In simulation
//! `auv_do_pan_*_water_velocity` gives the plant's.

use crate::config::{AuvForces3, AuvForces3F32, AuvForces3F64, AuvPath3, Path3Ffi};
use crate::fault;
use crate::object::{self, Object};
use crate::state::{self, part, Rejected, Slot};
use crate::{Prec, AUV_E_NON_FINITE_STATE, AUV_E_NOT_CONFIGURED, AUV_E_NULL, AUV_OK};
use auv_core::control::{
    supervisor, AdaptiveFuzzy, Controller, Diagnostics3, FlowRates, FuzzyConfig, FuzzyLaw,
    Kinematic3Config, Supervisor,
};
use auv_core::{Error, Real};
use core::ffi::c_char;
use core::mem::{align_of, size_of};
use nalgebra::SVector;

/// `law`: Z21 eq. 30–32 as printed (sign(), ĝ unbounded).
pub const AUV_FUZZY_LAW_PAPER: u32 = 0;
/// `law`: the bound form with boundary layers and ĝ ∈ [0, g_max] (`practical_si`).
pub const AUV_FUZZY_LAW_PRACTICAL: u32 = 1;
/// `law`: certainty-equivalent, dead zone, ĝ ∈ [0, g_max] (`practical`, the default).
pub const AUV_FUZZY_LAW_CERTAINTY_EQUIVALENT: u32 = 2;
/// `flow_rates`: α̇, β̇ by a filtered derivative with time constant `t_f`.
pub const AUV_FLOW_RATES_FILTERED: u32 = 0;
/// `flow_rates`: α̇, β̇ from the IMU (`auv_fuzzy_f64_observe_rates` before each step).
pub const AUV_FLOW_RATES_IMU: u32 = 1;

/// Configuration of the 3-D fuzzy controller (defaults: the `practical`
/// configuration of SPEC §8–9 on the Z21 Case 1 line, u_d = 4 m/s).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvFuzzyConfig<T: Real> {
    /// The path followed.
    pub path: AuvPath3<T>,
    /// Initial virtual-target parameter ϖ₀.
    pub varpi0: T,
    /// Kinematic layer: desired surge speed u_d, m/s.
    pub u_d: T,
    /// Kinematic layer: virtual-target gain k1, elevation gain k2, azimuth gain k3 (1/s).
    pub k1: T,
    /// See `k1`.
    pub k2: T,
    /// See `k1`.
    pub k3: T,
    /// Approach angles ψ_a, θ_a ∈ (0, π/2], rad.
    pub psi_a: T,
    /// See `psi_a`.
    pub theta_a: T,
    /// Approach-angle gains k_ψ, k_θ, 1/m.
    pub k_psi: T,
    /// See `k_psi`.
    pub k_theta: T,
    /// Position weight γ in V1, m².
    pub gamma: T,
    /// Bound L on the flight-path-rate parts, rad/s (used when `has_rate_limit` ≠ 0).
    pub rate_limit: T,
    /// Filter time constant T_f of α̇, β̇, s (`AUV_FLOW_RATES_FILTERED`).
    pub t_f: T,
    /// |θ| at which a step fails with `AUV_E_PITCH_LIMIT`, rad, in (0, π/2).
    pub pitch_limit: T,
    /// Proportional gains k4, k5, k6 per channel [u, q, r].
    pub k: [T; 3],
    /// Adaptation gains ζ_ξ per channel.
    pub zeta_xi: [T; 3],
    /// Adaptation gains ζ_D per channel.
    pub zeta_d: [T; 3],
    /// Adaptation gains ζ_g per channel.
    pub zeta_g: [T; 3],
    /// Initial ĝ per channel.
    pub g0: [T; 3],
    /// Initial D̂ per channel.
    pub d0: [T; 3],
    /// Fuzzy input spans per channel.
    pub span: [T; 3],
    /// Output scale b per channel (1: SI; the nominal inertia: acceleration units).
    pub scale: [T; 3],
    /// Boundary layers ϵ per channel (practical and certainty-equivalent laws).
    pub boundary: [T; 3],
    /// Dead zones δ per channel (certainty-equivalent law).
    pub dead_zone: [T; 3],
    /// Projection bound of ĝ (practical and certainty-equivalent laws).
    pub g_max: T,
    /// Fault policy: time without a valid measurement after which
    /// `safe_command` replaces the held command, s (> 0; inf: never).
    pub timeout: T,
    /// Fault policy: measurement gap beyond which the controller recovers, s
    /// (> 0; inf: never).
    pub gap_limit: T,
    /// Fault policy: the command of a stale tick (finite).
    pub safe_command: AuvForces3<T>,
    /// `AUV_FUZZY_LAW_*`.
    pub law: u32,
    /// `AUV_FLOW_RATES_*`.
    pub flow_rates: u32,
    /// Non-zero: bound the flight-path-rate parts by `rate_limit`.
    pub has_rate_limit: u32,
    /// Non-zero: cosθ_e on the y_e cross term (exact cancellation).
    pub cos_theta_e: u32,
}

/// What the fuzzy controller computed at its last successful tick.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvFuzzyDiagnostics<T: Real> {
    /// Path parameter ϖ used in the tick.
    pub varpi: T,
    /// Errors x_e, y_e, z_e in the path frame, m.
    pub d_e: [T; 3],
    /// ψ_e, θ_e, ψ_app, θ_app, rad.
    pub psi_e: T,
    /// See `psi_e`.
    pub theta_e: T,
    /// See `psi_e`.
    pub psi_app: T,
    /// See `psi_e`.
    pub theta_app: T,
    /// Flow angles α, β (rad) and their rate estimates (rad/s).
    pub alpha: T,
    /// See `alpha`.
    pub beta: T,
    /// See `alpha`.
    pub alphadot: T,
    /// See `alpha`.
    pub betadot: T,
    /// Total speed, virtual-target rate ṡ, m/s.
    pub vt: T,
    /// See `vt`.
    pub sdot: T,
    /// Virtual inputs u_d (m/s), q_d, r_d (rad/s).
    pub u_d: T,
    /// See `u_d`.
    pub q_d: T,
    /// See `u_d`.
    pub r_d: T,
    /// Lyapunov value V1.
    pub lyapunov: T,
    /// Velocity errors u_e, q_e, r_e.
    pub errors: [T; 3],
    /// ĝ per channel after the tick.
    pub g_hat: [T; 3],
    /// D̂ per channel after the tick.
    pub d_hat: [T; 3],
    /// ξ̂ᵀS per channel at the tick.
    pub approx: [T; 3],
    /// Successful ticks since configure or reset.
    pub ticks: u32,
    /// Reserved.
    pub reserved: u32,
}

/// Words of [`AuvFuzzyF64`].
pub const AUV_FUZZY_F64_WORDS: usize = 232;

/// Caller-owned storage of a fuzzy controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvFuzzyF64 {
    /// Opaque.
    pub opaque: [u64; AUV_FUZZY_F64_WORDS],
}

/// Words of [`AuvFuzzyF32`].
pub const AUV_FUZZY_F32_WORDS: usize = 124;

/// Caller-owned storage of an f32 fuzzy controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvFuzzyF32 {
    /// Opaque.
    pub opaque: [u64; AUV_FUZZY_F32_WORDS],
}

pub(crate) struct FuzzySlot<T: Prec> {
    ctrl: Supervisor<AdaptiveFuzzy<Path3Ffi<T>, T>, 10, T>,
    diag: AuvFuzzyDiagnostics<T>,
}
impl<T: Prec> Slot for FuzzySlot<T> {
    const TAG: u64 = 0x13 | T::TAG;
}
const _: () = assert!(size_of::<state::State<FuzzySlot<f64>>>() <= size_of::<AuvFuzzyF64>());
const _: () = assert!(align_of::<state::State<FuzzySlot<f64>>>() <= align_of::<AuvFuzzyF64>());
const _: () = assert!(size_of::<state::State<FuzzySlot<f32>>>() <= size_of::<AuvFuzzyF32>());
const _: () = assert!(align_of::<state::State<FuzzySlot<f32>>>() <= align_of::<AuvFuzzyF32>());

impl<T: Prec> AuvFuzzyConfig<T> {
    fn from_core(c: &FuzzyConfig<T>, path: AuvPath3<T>, varpi0: T) -> Self {
        let k = &c.kinematic;
        let (law, boundary, g_max, dead_zone) = match c.law {
            FuzzyLaw::Paper => (
                AUV_FUZZY_LAW_PAPER,
                [T::c(0.1); 3],
                T::c(1.0),
                [T::c(0.0); 3],
            ),
            FuzzyLaw::Practical { boundary, g_max } => {
                (AUV_FUZZY_LAW_PRACTICAL, boundary, g_max, [T::c(0.0); 3])
            }
            FuzzyLaw::CertaintyEquivalent {
                boundary,
                g_max,
                dead_zone,
            } => (
                AUV_FUZZY_LAW_CERTAINTY_EQUIVALENT,
                boundary,
                g_max,
                dead_zone,
            ),
        };
        let (flow_rates, t_f) = match k.flow_rates {
            FlowRates::Filtered { t_f } => (AUV_FLOW_RATES_FILTERED, t_f),
            FlowRates::Imu => (AUV_FLOW_RATES_IMU, T::c(0.1)),
        };
        AuvFuzzyConfig {
            path,
            varpi0,
            u_d: k.u_d,
            k1: k.k1,
            k2: k.k2,
            k3: k.k3,
            psi_a: k.psi_a,
            theta_a: k.theta_a,
            k_psi: k.k_psi,
            k_theta: k.k_theta,
            gamma: k.gamma,
            rate_limit: k.rate_limit.unwrap_or(T::c(0.4)),
            t_f,
            pitch_limit: k.pitch_limit,
            k: c.k,
            zeta_xi: c.zeta_xi,
            zeta_d: c.zeta_d,
            zeta_g: c.zeta_g,
            g0: c.g0,
            d0: c.d0,
            span: c.span,
            scale: c.scale,
            boundary,
            dead_zone,
            g_max,
            law,
            flow_rates,
            has_rate_limit: k.rate_limit.is_some() as u32,
            cos_theta_e: k.cos_theta_e as u32,
            timeout: T::c(supervisor::DEFAULT_TIMEOUT),
            gap_limit: T::c(supervisor::DEFAULT_GAP_LIMIT),
            safe_command: AuvForces3::default(),
        }
    }

    fn build(&self) -> Result<Supervisor<AdaptiveFuzzy<Path3Ffi<T>, T>, 10, T>, Rejected> {
        let path = part("path.", self.path.build())?;
        let enum_error = |field, value: u32| {
            Err((
                "",
                Error::OutOfRange {
                    field,
                    value: crate::config::u32_to_f64(value),
                    allowed: "one of its AUV_* constants",
                },
            ))
        };
        let flow_rates = match self.flow_rates {
            AUV_FLOW_RATES_FILTERED => FlowRates::Filtered { t_f: self.t_f },
            AUV_FLOW_RATES_IMU => FlowRates::Imu,
            v => return enum_error("flow_rates", v),
        };
        let law = match self.law {
            AUV_FUZZY_LAW_PAPER => FuzzyLaw::Paper,
            AUV_FUZZY_LAW_PRACTICAL => FuzzyLaw::Practical {
                boundary: self.boundary,
                g_max: self.g_max,
            },
            AUV_FUZZY_LAW_CERTAINTY_EQUIVALENT => FuzzyLaw::CertaintyEquivalent {
                boundary: self.boundary,
                g_max: self.g_max,
                dead_zone: self.dead_zone,
            },
            v => return enum_error("law", v),
        };
        let cfg = FuzzyConfig {
            kinematic: Kinematic3Config {
                u_d: self.u_d,
                k1: self.k1,
                k2: self.k2,
                k3: self.k3,
                psi_a: self.psi_a,
                theta_a: self.theta_a,
                k_psi: self.k_psi,
                k_theta: self.k_theta,
                gamma: self.gamma,
                rate_limit: (self.has_rate_limit != 0).then_some(self.rate_limit),
                cos_theta_e: self.cos_theta_e != 0,
                flow_rates,
                pitch_limit: self.pitch_limit,
            },
            k: self.k,
            zeta_xi: self.zeta_xi,
            zeta_d: self.zeta_d,
            zeta_g: self.zeta_g,
            g0: self.g0,
            d0: self.d0,
            span: self.span,
            scale: self.scale,
            law,
        };
        let ctrl = part("", AdaptiveFuzzy::new(path, cfg, self.varpi0))?;
        let policy = fault::policy(self.timeout, self.gap_limit, self.safe_command.into())?;
        Ok(Supervisor::new(ctrl, policy))
    }
}

fn make_diagnostics<T: Prec>(
    c: &AdaptiveFuzzy<Path3Ffi<T>, T>,
    d: &Diagnostics3<T>,
    ticks: u32,
) -> AuvFuzzyDiagnostics<T> {
    let k = &d.kin;
    let ch = c.channels();
    AuvFuzzyDiagnostics {
        varpi: k.varpi,
        d_e: [k.xe, k.ye, k.ze],
        psi_e: k.psi_e,
        theta_e: k.theta_e,
        psi_app: k.psi_app,
        theta_app: k.theta_app,
        alpha: k.alpha,
        beta: k.beta,
        alphadot: k.alphadot,
        betadot: k.betadot,
        vt: k.vt,
        sdot: k.sdot,
        u_d: k.u_d,
        q_d: k.q_d,
        r_d: k.r_d,
        lyapunov: k.lyapunov,
        errors: d.errors,
        g_hat: [ch[0].g, ch[1].g, ch[2].g],
        d_hat: [ch[0].d, ch[1].d, ch[2].d],
        approx: [ch[0].approx, ch[1].approx, ch[2].approx],
        ticks,
        reserved: 0,
    }
}

/// The default configuration: `practical` (SPEC §8–9; the core's
/// `FuzzyConfig::PRACTICAL`) on the Z21 Case 1 line (y = 5 m, z = 50 m
/// along x), ϖ₀ = 0.
///
/// # Safety
/// `out` is NULL or points to writable memory for an `AuvFuzzyConfig<T>`.
pub(crate) unsafe fn default_config<T: Prec>(out: *mut AuvFuzzyConfig<T>) -> u32 {
    if out.is_null() {
        return AUV_E_NULL;
    }
    let cfg = AuvFuzzyConfig::from_core(
        &FuzzyConfig::PRACTICAL.cast::<T>(),
        AuvPath3::z21_case1(),
        T::c(0.0),
    );
    // SAFETY: out is non-NULL and, by the caller's contract, writable.
    unsafe { state::write_opt(out, cfg) };
    AUV_OK
}

/// An `observe_*` call: the configured controller of `c` and the `K` values
/// at `p` handed to `f` — the statuses of a bad block or pointer first, then
/// `AUV_E_NOT_CONFIGURED`.
///
/// # Safety
/// `c` initialised; `p` NULL or `K` readable values.
unsafe fn observe<T: Prec, W, const K: usize>(
    c: *mut W,
    p: *const T,
    f: impl FnOnce(&mut AdaptiveFuzzy<Path3Ffi<T>, T>, [T; K]) -> u32,
) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<FuzzySlot<T>, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let values = match unsafe { state::read_array::<T, K>(p) } {
        Ok(v) => v,
        Err(e) => return e,
    };
    let Some(slot) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    f(slot.ctrl.inner_mut(), values)
}

/// With `AUV_FLOW_RATES_IMU`: the state derivative ẋ (10 doubles, the IMU's
/// accelerations and angular rates) at the coming tick's measurement.
///
/// # Safety
/// `c` initialised; `xdot` NULL or 10 readable doubles.
pub(crate) unsafe fn observe_rates<T: Prec, W>(c: *mut W, xdot: *const T) -> u32 {
    // SAFETY: the caller's contract, which is `observe`'s.
    unsafe {
        observe::<T, W, 10>(c, xdot, |ctrl, xdot| {
            ctrl.observe_rates(&SVector::from(xdot));
            AUV_OK
        })
    }
}

/// The velocity through the water ν_r = (u_r, v_r, w_r) (body axes, m/s: a
/// DVL in water-track) that goes with the coming tick's measurement, when the
/// measured state's velocity is over ground (SPEC §13; the core's
/// `Controller::observe_water_velocity`). The next tick that runs the law
/// uses it (its kinetic layer always; its kinematic layer with the
/// water-velocity mode, the default) and forgets it; without one a tick uses
/// the state's velocity. A non-finite ν_r is refused
/// (`AUV_E_NON_FINITE_STATE`) and nothing is kept.
///
/// # Safety
/// `c` initialised; `nu_r` NULL or 3 readable values.
pub(crate) unsafe fn observe_water_velocity<T: Prec, W>(c: *mut W, nu_r: *const T) -> u32 {
    // SAFETY: the caller's contract, which is `observe`'s.
    unsafe {
        observe::<T, W, 3>(c, nu_r, |ctrl, nu_r| {
            if !nu_r.iter().all(|v| v.is_finite()) {
                return AUV_E_NON_FINITE_STATE;
            }
            ctrl.observe_water_velocity(&nu_r);
            AUV_OK
        })
    }
}

impl<T: Prec> Object<10> for FuzzySlot<T> {
    type T = T;
    type Ctrl = AdaptiveFuzzy<Path3Ffi<T>, T>;
    type CoreCmd = auv_core::model::Forces3<T>;
    type CoreDiag = Diagnostics3<T>;
    type Config = AuvFuzzyConfig<T>;
    type Cmd = AuvForces3<T>;
    type Diag = AuvFuzzyDiagnostics<T>;

    fn build(cfg: &AuvFuzzyConfig<T>) -> Result<Self, Rejected> {
        let ctrl = cfg.build()?;
        let diag = AuvFuzzyDiagnostics::default();
        Ok(FuzzySlot { ctrl, diag })
    }
    #[inline(always)]
    fn sup(&mut self) -> &mut Supervisor<Self::Ctrl, 10, T> {
        &mut self.ctrl
    }
    #[inline(always)]
    fn diag(&self) -> Self::Diag {
        self.diag
    }
    #[inline(always)]
    fn record(&mut self, d: &Self::CoreDiag) {
        let ticks = self.diag.ticks.wrapping_add(1);
        self.diag = make_diagnostics(self.ctrl.inner(), d, ticks);
    }
    #[inline(always)]
    fn clear(&mut self) {
        self.diag = AuvFuzzyDiagnostics::default();
    }
}

// ---- the extern "C" functions, f64 and f32 ----

/// Size in bytes of [`AuvFuzzyF64`].
#[no_mangle]
pub extern "C" fn auv_fuzzy_f64_size() -> usize {
    size_of::<AuvFuzzyF64>()
}

/// Size in bytes of [`AuvFuzzyF32`].
#[no_mangle]
pub extern "C" fn auv_fuzzy_f32_size() -> usize {
    size_of::<AuvFuzzyF32>()
}

/// The default configuration: `practical` (SPEC §8–9; the core's
/// `FuzzyConfig::PRACTICAL`) on the Z21 Case 1 line (y = 5 m, z = 50 m
/// along x), ϖ₀ = 0.
///
/// # Safety
/// `out` is NULL or points to writable memory for an `AuvFuzzyConfigF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_default_config(out: *mut AuvFuzzyConfigF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { default_config::<f64>(out) }
}

/// [`auv_fuzzy_f64_default_config`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_default_config`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_default_config(out: *mut AuvFuzzyConfigF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { default_config::<f32>(out) }
}

/// Initialise the storage: an unconfigured controller.
///
/// # Safety
/// `c` is NULL or points to an `AuvFuzzyF64` not used elsewhere during the call.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_init(c: *mut AuvFuzzyF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::init::<FuzzySlot<f64>, _>(c) }
}

/// [`auv_fuzzy_f64_init`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_init`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_init(c: *mut AuvFuzzyF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::init::<FuzzySlot<f32>, _>(c) }
}

/// Configure (validating every parameter) and start from ϖ₀. On
/// `AUV_E_CONFIG` the previous configuration and state are kept and
/// [`auv_fuzzy_f64_error_field`] names the parameter.
///
/// # Safety
/// `c` initialised; `cfg` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_configure(
    c: *mut AuvFuzzyF64,
    cfg: *const AuvFuzzyConfigF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::configure::<FuzzySlot<f64>, 10, _>(c, cfg) }
}

/// [`auv_fuzzy_f64_configure`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_configure`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_configure(
    c: *mut AuvFuzzyF32,
    cfg: *const AuvFuzzyConfigF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::configure::<FuzzySlot<f32>, 10, _>(c, cfg) }
}

/// With `AUV_FLOW_RATES_IMU`: the state derivative ẋ (10 doubles, the IMU's
/// accelerations and angular rates) at the coming tick's measurement.
///
/// # Safety
/// `c` initialised; `xdot` NULL or 10 readable doubles.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_observe_rates(c: *mut AuvFuzzyF64, xdot: *const f64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { observe_rates::<f64, _>(c, xdot) }
}

/// [`auv_fuzzy_f64_observe_rates`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_observe_rates`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_observe_rates(c: *mut AuvFuzzyF32, xdot: *const f32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { observe_rates::<f32, _>(c, xdot) }
}

/// The velocity through the water (3 doubles: u_r, v_r, w_r in body axes,
/// m/s) for the coming tick, in a current: the next tick that runs the law
/// uses it and forgets it; a non-finite one is refused
/// (`AUV_E_NON_FINITE_STATE`, nothing kept).
///
/// # Safety
/// `c` initialised; `nu_r` NULL or 3 readable doubles.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_observe_water_velocity(
    c: *mut AuvFuzzyF64,
    nu_r: *const f64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { observe_water_velocity::<f64, _>(c, nu_r) }
}

/// [`auv_fuzzy_f64_observe_water_velocity`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_observe_water_velocity`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_observe_water_velocity(
    c: *mut AuvFuzzyF32,
    nu_r: *const f32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { observe_water_velocity::<f32, _>(c, nu_r) }
}

/// One control tick from the measured state `x` = [x, y, z, θ, ψ, u, v, w, q, r] (NULL: no
/// measurement arrived) after the actual `dt` seconds, under the fault
/// policy: writes the command to `cmd` and, if `diag` is not NULL, the
/// diagnostics of the last tick that ran the law. Returns `AUV_OK`,
/// `AUV_HOLD` (NULL or non-finite `x`: the last command, states untouched),
/// `AUV_STALE` (the safe command after `timeout`) or `AUV_RECOVERED` (after
/// a gap > `gap_limit`); on an error status (dt ≤ 0 or non-finite, a failure
/// of the law) nothing is written and the state is unchanged.
/// The command is (τ_u, τ_q, τ_r) before the plant's saturation.
///
/// # Safety
/// `c` initialised; `x` NULL or 10 readable doubles; `cmd` NULL or writable;
/// `diag` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_step(
    c: *mut AuvFuzzyF64,
    x: *const f64,
    dt: f64,
    cmd: *mut AuvForces3F64,
    diag: *mut AuvFuzzyDiagnosticsF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::step::<FuzzySlot<f64>, 10, _>(c, x, dt, cmd, diag) }
}

/// [`auv_fuzzy_f64_step`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_step`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_step(
    c: *mut AuvFuzzyF32,
    x: *const f32,
    dt: f32,
    cmd: *mut AuvForces3F32,
    diag: *mut AuvFuzzyDiagnosticsF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::step::<FuzzySlot<f32>, 10, _>(c, x, dt, cmd, diag) }
}

/// Back to the configured initial state (ϖ₀, filters empty, initial estimates).
///
/// # Safety
/// `c` initialised.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_reset(c: *mut AuvFuzzyF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::reset::<FuzzySlot<f64>, 10, _>(c) }
}

/// [`auv_fuzzy_f64_reset`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_reset`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_reset(c: *mut AuvFuzzyF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::reset::<FuzzySlot<f32>, 10, _>(c) }
}

/// Anti-windup: the command the actuators applied for the last tick's
/// `commanded` (passed to the core; the fuzzy law ignores it today).
///
/// # Safety
/// `c` initialised; `commanded`, `applied` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_observe_applied(
    c: *mut AuvFuzzyF64,
    commanded: *const AuvForces3F64,
    applied: *const AuvForces3F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::observe_applied::<FuzzySlot<f64>, 10, _>(c, commanded, applied) }
}

/// [`auv_fuzzy_f64_observe_applied`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_observe_applied`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_observe_applied(
    c: *mut AuvFuzzyF32,
    commanded: *const AuvForces3F32,
    applied: *const AuvForces3F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::observe_applied::<FuzzySlot<f32>, 10, _>(c, commanded, applied) }
}

/// Bumpless start from the current state `x` (10 values) with the actuators
/// holding `applied` (the held command from now on); a non-finite `x` or
/// `applied` is an error and changes nothing.
///
/// # Safety
/// `c` initialised; `x` NULL or 10 readable doubles; `applied` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_start_from(
    c: *mut AuvFuzzyF64,
    x: *const f64,
    applied: *const AuvForces3F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::start_from::<FuzzySlot<f64>, 10, _>(c, x, applied) }
}

/// [`auv_fuzzy_f64_start_from`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_start_from`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_start_from(
    c: *mut AuvFuzzyF32,
    x: *const f32,
    applied: *const AuvForces3F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::start_from::<FuzzySlot<f32>, 10, _>(c, x, applied) }
}

/// The diagnostics of the last successful tick (zeros before the first).
///
/// # Safety
/// `c` initialised; `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_diagnostics(
    c: *const AuvFuzzyF64,
    out: *mut AuvFuzzyDiagnosticsF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::diagnostics::<FuzzySlot<f64>, 10, _>(c, out) }
}

/// [`auv_fuzzy_f64_diagnostics`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_diagnostics`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_diagnostics(
    c: *const AuvFuzzyF32,
    out: *mut AuvFuzzyDiagnosticsF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::diagnostics::<FuzzySlot<f32>, 10, _>(c, out) }
}

/// The parameter the last rejected configuration named (NUL-terminated,
/// inside `c`; "" if none or `c` is invalid).
///
/// # Safety
/// `c` NULL or an `AuvFuzzyF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_error_field(c: *const AuvFuzzyF64) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::error_field::<FuzzySlot<f64>, _>(c) }
}

/// [`auv_fuzzy_f64_error_field`] in `f32`.
///
/// # Safety
/// As [`auv_fuzzy_f64_error_field`].
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f32_error_field(c: *const AuvFuzzyF32) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::error_field::<FuzzySlot<f32>, _>(c) }
}

/// `AuvFuzzyConfig` in f64.
pub type AuvFuzzyConfigF64 = AuvFuzzyConfig<f64>;
/// `AuvFuzzyConfig` in f32.
pub type AuvFuzzyConfigF32 = AuvFuzzyConfig<f32>;

/// `AuvFuzzyDiagnostics` in f64.
pub type AuvFuzzyDiagnosticsF64 = AuvFuzzyDiagnostics<f64>;
/// `AuvFuzzyDiagnostics` in f32.
pub type AuvFuzzyDiagnosticsF32 = AuvFuzzyDiagnostics<f32>;
