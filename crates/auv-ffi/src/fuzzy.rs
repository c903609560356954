//! The 3-D adaptive fuzzy controller with saturation, Z21 (SPEC §8–9), on
//! its kinematic (guidance) layer.

use crate::config::{AuvForces3F64, AuvPath3F64, Path3Ffi};
use crate::state::{self, part, Rejected, Slot};
use crate::{run_status, AUV_E_CONFIG, AUV_E_NOT_CONFIGURED, AUV_E_NULL, AUV_OK};
use auv_core::control::{
    AdaptiveFuzzy, Controller, Diagnostics3, FlowRates, FuzzyConfig, FuzzyLaw, Kinematic3Config,
};
use auv_core::Error;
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
pub struct AuvFuzzyConfigF64 {
    /// The path followed.
    pub path: AuvPath3F64,
    /// Initial virtual-target parameter ϖ₀.
    pub varpi0: f64,
    /// Kinematic layer: desired surge speed u_d, m/s.
    pub u_d: f64,
    /// Kinematic layer: virtual-target gain k1, elevation gain k2, azimuth gain k3 (1/s).
    pub k1: f64,
    /// See `k1`.
    pub k2: f64,
    /// See `k1`.
    pub k3: f64,
    /// Approach angles ψ_a, θ_a ∈ (0, π/2], rad.
    pub psi_a: f64,
    /// See `psi_a`.
    pub theta_a: f64,
    /// Approach-angle gains k_ψ, k_θ, 1/m.
    pub k_psi: f64,
    /// See `k_psi`.
    pub k_theta: f64,
    /// Position weight γ in V1, m².
    pub gamma: f64,
    /// Bound L on the flight-path-rate parts, rad/s (used when `has_rate_limit` ≠ 0).
    pub rate_limit: f64,
    /// Filter time constant T_f of α̇, β̇, s (`AUV_FLOW_RATES_FILTERED`).
    pub t_f: f64,
    /// |θ| at which a step fails with `AUV_E_PITCH_LIMIT`, rad, in (0, π/2).
    pub pitch_limit: f64,
    /// Proportional gains k4, k5, k6 per channel [u, q, r].
    pub k: [f64; 3],
    /// Adaptation gains ζ_ξ per channel.
    pub zeta_xi: [f64; 3],
    /// Adaptation gains ζ_D per channel.
    pub zeta_d: [f64; 3],
    /// Adaptation gains ζ_g per channel.
    pub zeta_g: [f64; 3],
    /// Initial ĝ per channel.
    pub g0: [f64; 3],
    /// Initial D̂ per channel.
    pub d0: [f64; 3],
    /// Fuzzy input spans per channel.
    pub span: [f64; 3],
    /// Output scale b per channel (1: SI; the nominal inertia: acceleration units).
    pub scale: [f64; 3],
    /// Boundary layers ϵ per channel (practical and certainty-equivalent laws).
    pub boundary: [f64; 3],
    /// Dead zones δ per channel (certainty-equivalent law).
    pub dead_zone: [f64; 3],
    /// Projection bound of ĝ (practical and certainty-equivalent laws).
    pub g_max: f64,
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
pub struct AuvFuzzyDiagnosticsF64 {
    /// Path parameter ϖ used in the tick.
    pub varpi: f64,
    /// Errors x_e, y_e, z_e in the path frame, m.
    pub d_e: [f64; 3],
    /// ψ_e, θ_e, ψ_app, θ_app, rad.
    pub psi_e: f64,
    /// See `psi_e`.
    pub theta_e: f64,
    /// See `psi_e`.
    pub psi_app: f64,
    /// See `psi_e`.
    pub theta_app: f64,
    /// Flow angles α, β (rad) and their rate estimates (rad/s).
    pub alpha: f64,
    /// See `alpha`.
    pub beta: f64,
    /// See `alpha`.
    pub alphadot: f64,
    /// See `alpha`.
    pub betadot: f64,
    /// Total speed, virtual-target rate ṡ, m/s.
    pub vt: f64,
    /// See `vt`.
    pub sdot: f64,
    /// Virtual inputs u_d (m/s), q_d, r_d (rad/s).
    pub u_d: f64,
    /// See `u_d`.
    pub q_d: f64,
    /// See `u_d`.
    pub r_d: f64,
    /// Lyapunov value V1.
    pub lyapunov: f64,
    /// Velocity errors u_e, q_e, r_e.
    pub errors: [f64; 3],
    /// ĝ per channel after the tick.
    pub g_hat: [f64; 3],
    /// D̂ per channel after the tick.
    pub d_hat: [f64; 3],
    /// ξ̂ᵀS per channel at the tick.
    pub approx: [f64; 3],
    /// Successful ticks since configure or reset.
    pub ticks: u32,
    /// Reserved.
    pub reserved: u32,
}

/// Words of [`AuvFuzzyF64`].
pub const AUV_FUZZY_F64_WORDS: usize = 200;

/// Caller-owned storage of a fuzzy controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvFuzzyF64 {
    /// Opaque.
    pub opaque: [u64; AUV_FUZZY_F64_WORDS],
}

pub(crate) struct FuzzySlot {
    ctrl: AdaptiveFuzzy<Path3Ffi>,
    diag: AuvFuzzyDiagnosticsF64,
}
impl Slot for FuzzySlot {
    const TAG: u64 = 0x13;
}
const _: () = assert!(size_of::<state::State<FuzzySlot>>() <= size_of::<AuvFuzzyF64>());
const _: () = assert!(align_of::<state::State<FuzzySlot>>() <= align_of::<AuvFuzzyF64>());

impl AuvFuzzyConfigF64 {
    fn from_core(c: &FuzzyConfig, path: AuvPath3F64, varpi0: f64) -> Self {
        let k = &c.kinematic;
        let (law, boundary, g_max, dead_zone) = match c.law {
            FuzzyLaw::Paper => (AUV_FUZZY_LAW_PAPER, [0.1; 3], 1.0, [0.0; 3]),
            FuzzyLaw::Practical { boundary, g_max } => {
                (AUV_FUZZY_LAW_PRACTICAL, boundary, g_max, [0.0; 3])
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
            FlowRates::Imu => (AUV_FLOW_RATES_IMU, 0.1),
        };
        AuvFuzzyConfigF64 {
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
            rate_limit: k.rate_limit.unwrap_or(0.4),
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
        }
    }

    fn build(&self) -> Result<AdaptiveFuzzy<Path3Ffi>, Rejected> {
        let path = part("path.", self.path.build())?;
        let enum_error = |field, value: u32| {
            Err((
                "",
                Error::OutOfRange {
                    field,
                    value: value as f64,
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
        part("", AdaptiveFuzzy::new(path, cfg, self.varpi0))
    }
}

fn diagnostics(
    c: &AdaptiveFuzzy<Path3Ffi>,
    d: &Diagnostics3,
    ticks: u32,
) -> AuvFuzzyDiagnosticsF64 {
    let k = &d.kin;
    let ch = c.channels();
    AuvFuzzyDiagnosticsF64 {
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

/// Size in bytes of [`AuvFuzzyF64`].
#[no_mangle]
pub extern "C" fn auv_fuzzy_f64_size() -> usize {
    size_of::<AuvFuzzyF64>()
}

/// The default configuration: `practical` (SPEC §8–9; the core's
/// `FuzzyConfig::PRACTICAL`) on the Z21 Case 1 line (y = 5 m, z = 50 m
/// along x), ϖ₀ = 0.
///
/// # Safety
/// `out` is NULL or points to writable memory for an `AuvFuzzyConfigF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_default_config(out: *mut AuvFuzzyConfigF64) -> u32 {
    if out.is_null() {
        return AUV_E_NULL;
    }
    let cfg = AuvFuzzyConfigF64::from_core(&FuzzyConfig::PRACTICAL, AuvPath3F64::z21_case1(), 0.0);
    // SAFETY: out is non-NULL and, by the caller's contract, writable.
    unsafe { state::write_opt(out, cfg) };
    AUV_OK
}

/// Initialise the storage: an unconfigured controller.
///
/// # Safety
/// `c` is NULL or points to an `AuvFuzzyF64` not used elsewhere during the call.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_init(c: *mut AuvFuzzyF64) -> u32 {
    // SAFETY: the caller's contract; AuvFuzzyF64 holds a State<FuzzySlot>.
    unsafe { state::init::<FuzzySlot, _>(c) }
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
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<FuzzySlot, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let cfg = match unsafe { state::read(cfg) } {
        Ok(v) => v,
        Err(e) => return e,
    };
    match cfg.build() {
        Ok(ctrl) => {
            s.value = Some(FuzzySlot {
                ctrl,
                diag: AuvFuzzyDiagnosticsF64::default(),
            });
            s.field = [0; state::FIELD_LEN];
            AUV_OK
        }
        Err(e) => {
            s.reject(e);
            AUV_E_CONFIG
        }
    }
}

/// With `AUV_FLOW_RATES_IMU`: the state derivative ẋ (10 doubles, the IMU's
/// accelerations and angular rates) at the coming tick's measurement.
///
/// # Safety
/// `c` initialised; `xdot` NULL or 10 readable doubles.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_observe_rates(c: *mut AuvFuzzyF64, xdot: *const f64) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<FuzzySlot, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let xdot = match unsafe { state::read_array::<f64, 10>(xdot) } {
        Ok(v) => SVector::<f64, 10>::from(v),
        Err(e) => return e,
    };
    let Some(slot) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    slot.ctrl.observe_rates(&xdot);
    AUV_OK
}

/// One control tick from the measured state `x` = [x, y, z, θ, ψ, u, v, w,
/// q, r] over `dt` seconds: writes the commanded (τ_u, τ_q, τ_r) (before the
/// plant's saturation) to `cmd` and, if `diag` is not NULL, the diagnostics.
/// On failure no command is written.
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
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<FuzzySlot, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let x = match unsafe { state::read_array::<f64, 10>(x) } {
        Ok(v) => SVector::<f64, 10>::from(v),
        Err(e) => return e,
    };
    if cmd.is_null() {
        return AUV_E_NULL;
    }
    let Some(slot) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    match slot.ctrl.step(&x, dt) {
        Ok((f, d)) => {
            slot.diag = diagnostics(&slot.ctrl, &d, slot.diag.ticks.wrapping_add(1));
            // SAFETY: cmd non-NULL (checked), diag NULL or writable: the
            // caller's contract.
            unsafe {
                state::write_opt(cmd, f.into());
                state::write_opt(diag, slot.diag);
            }
            AUV_OK
        }
        Err(e) => run_status(e),
    }
}

/// Back to the configured initial state (ϖ₀, filters empty, initial estimates).
///
/// # Safety
/// `c` initialised.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_reset(c: *mut AuvFuzzyF64) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<FuzzySlot, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    let Some(slot) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    slot.ctrl.reset();
    slot.diag = AuvFuzzyDiagnosticsF64::default();
    AUV_OK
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
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get::<FuzzySlot, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    if out.is_null() {
        return AUV_E_NULL;
    }
    let Some(slot) = s.value.as_ref() else {
        return AUV_E_NOT_CONFIGURED;
    };
    // SAFETY: out non-NULL and writable by the caller's contract.
    unsafe { state::write_opt(out, slot.diag) };
    AUV_OK
}

/// The parameter the last rejected configuration named (NUL-terminated,
/// inside `c`; "" if none or `c` is invalid).
///
/// # Safety
/// `c` NULL or an `AuvFuzzyF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_fuzzy_f64_error_field(c: *const AuvFuzzyF64) -> *const c_char {
    // SAFETY: the caller's contract.
    unsafe { state::field::<FuzzySlot, _>(c) }
}
