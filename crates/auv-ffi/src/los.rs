//! The 2-D line-of-sight controller (SPEC §12): PLOS (heading and course
//! forms), ILOS or ALOS guidance with the yaw and surge autopilots of
//! `auv_core::control::los`.

use crate::config::{
    AuvForces2, AuvForces2F32, AuvForces2F64, AuvInfanteParams, AuvPath2, Path2Ffi,
};
use crate::dynamic::AuvDiagnostics2;
use crate::fault;
use crate::object::{self, Object};
use crate::state::{self, part, Rejected, Slot};
use crate::{Prec, AUV_E_NULL, AUV_OK};
use auv_core::control::{supervisor, Los, LosConfig, LosDiagnostics, LosGuidance, Supervisor};
use auv_core::model::{Infante, InfanteParams};
use auv_core::{cast, Error, Real};
use core::ffi::c_char;
use core::mem::{align_of, size_of};

/// Proportional LOS, heading form (ψ_d = ψ_F − atan(y1/Δ)).
pub const AUV_LOS_PLOS_HEADING: u32 = 0;
/// Proportional LOS, course form (the measured sideslip β subtracted).
pub const AUV_LOS_PLOS_COURSE: u32 = 1;
/// Integral LOS (Børhaug, Pavlov & Pettersen 2008).
pub const AUV_LOS_ILOS: u32 = 2;
/// Adaptive LOS (Fossen, Pettersen & Galeazzi 2015): the default.
pub const AUV_LOS_ALOS: u32 = 3;

/// Configuration of the LOS controller (the core's `LosConfig` fields and
/// units).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvLosConfig<T: Real> {
    /// The controller's own model of the vehicle.
    pub model: AuvInfanteParams<T>,
    /// The path followed.
    pub path: AuvPath2<T>,
    /// Initial virtual-target parameter μ₀.
    pub mu0: T,
    /// Lookahead distance Δ, m (> 0).
    pub lookahead: T,
    /// ILOS integral gain κ (> 0).
    pub kappa: T,
    /// ALOS adaptation gain γ, 1/m² (> 0).
    pub gamma: T,
    /// ALOS bound β_max on |β̂|, rad, in (0, π/2).
    pub beta_max: T,
    /// Yaw autopilot: heading gain k_ψ, 1/s² (> 0).
    pub k_psi: T,
    /// Yaw autopilot: yaw-rate gain k_r, 1/s (> 0).
    pub k_r: T,
    /// Yaw autopilot: integral gain k_i, 1/s³ (≥ 0).
    pub k_i: T,
    /// Time constant T_f of the ṙ_d filter, s (≥ 0; 0: backward difference).
    pub rate_filter: T,
    /// Desired surge speed u_d, m/s (> 0).
    pub u_d: T,
    /// Surge-speed gain k4, 1/s (> 0).
    pub k4: T,
    /// Virtual-target gain k2, 1/s (> 0).
    pub k2: T,
    /// Fault policy: time without a valid measurement after which
    /// `safe_command` replaces the held command, s (> 0; inf: never).
    pub timeout: T,
    /// Fault policy: measurement gap beyond which the controller recovers, s
    /// (> 0; inf: never).
    pub gap_limit: T,
    /// Fault policy: the command of a stale tick (finite).
    pub safe_command: AuvForces2<T>,
    /// `AUV_LOS_*`: the guidance law.
    pub guidance: u32,
}

/// What the LOS controller computed at its last successful tick.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvLosDiagnostics<T: Real> {
    /// The 2-D diagnostics; `delta` holds the LOS heading offset
    /// ssa(ψ_d − ψ_F), `eps` = r − r_d, `lyapunov` = ½ψ̃² + ½(r − r_d)².
    pub base: AuvDiagnostics2<T>,
    /// Desired heading ψ_d, rad.
    pub psi_d: T,
    /// Yaw-rate reference r_d = ψ̇_d, rad/s.
    pub r_d: T,
    /// The filtered ṙ_d, rad/s².
    pub rdot_d: T,
    /// Heading error ψ̃ = ssa(ψ − ψ_d), rad.
    pub psi_tilde: T,
    /// The estimate used in the tick: y_int (ILOS, m), β̂ (ALOS, rad), 0 (PLOS).
    pub estimate: T,
}

impl<T: Real> AuvLosDiagnostics<T> {
    fn from_core(d: &LosDiagnostics<T>, ticks: u32) -> Self {
        AuvLosDiagnostics {
            base: AuvDiagnostics2::from_core(&d.common, ticks),
            psi_d: d.psi_d,
            r_d: d.r_d,
            rdot_d: d.rdot_d,
            psi_tilde: d.psi_tilde,
            estimate: d.estimate,
        }
    }
}

/// Words of [`AuvLosF64`].
pub const AUV_LOS_F64_WORDS: usize = 139;

/// Caller-owned storage of an f64 LOS controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvLosF64 {
    /// Opaque.
    pub opaque: [u64; AUV_LOS_F64_WORDS],
}

/// Words of [`AuvLosF32`].
pub const AUV_LOS_F32_WORDS: usize = 78;

/// Caller-owned storage of an f32 LOS controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvLosF32 {
    /// Opaque.
    pub opaque: [u64; AUV_LOS_F32_WORDS],
}

pub(crate) struct LosSlot<T: Prec> {
    ctrl: Supervisor<Los<Path2Ffi<T>, T>, 6, T>,
    diag: AuvLosDiagnostics<T>,
}
impl<T: Prec> Slot for LosSlot<T> {
    const TAG: u64 = 0x14 | T::TAG;
}
const _: () = assert!(size_of::<state::State<LosSlot<f64>>>() <= size_of::<AuvLosF64>());
const _: () = assert!(align_of::<state::State<LosSlot<f64>>>() <= align_of::<AuvLosF64>());
const _: () = assert!(size_of::<state::State<LosSlot<f32>>>() <= size_of::<AuvLosF32>());
const _: () = assert!(align_of::<state::State<LosSlot<f32>>>() <= align_of::<AuvLosF32>());

impl<T: Prec> AuvLosConfig<T> {
    fn build(&self) -> Result<Supervisor<Los<Path2Ffi<T>, T>, 6, T>, Rejected> {
        let model = part("model.", Infante::new(self.model.into()))?;
        let path = part("path.", self.path.build())?;
        let guidance = match self.guidance {
            AUV_LOS_PLOS_HEADING => LosGuidance::PlosHeading,
            AUV_LOS_PLOS_COURSE => LosGuidance::PlosCourse,
            AUV_LOS_ILOS => LosGuidance::Ilos,
            AUV_LOS_ALOS => LosGuidance::Alos,
            v => {
                return Err((
                    "",
                    Error::OutOfRange {
                        field: "guidance",
                        value: crate::config::u32_to_f64(v),
                        allowed: "one of its AUV_LOS_* constants",
                    },
                ))
            }
        };
        let cfg = LosConfig {
            guidance,
            lookahead: self.lookahead,
            kappa: self.kappa,
            gamma: self.gamma,
            beta_max: self.beta_max,
            k_psi: self.k_psi,
            k_r: self.k_r,
            k_i: self.k_i,
            rate_filter: self.rate_filter,
            u_d: self.u_d,
            k4: self.k4,
            k2: self.k2,
        };
        let ctrl = part("", Los::new(model, path, cfg, self.mu0))?;
        let policy = fault::policy(self.timeout, self.gap_limit, self.safe_command.into())?;
        Ok(Supervisor::new(ctrl, policy))
    }
}

/// The default configuration (see [`auv_los_f64_default_config`]).
///
/// # Safety
/// `out` is NULL or points to writable memory for an `AuvLosConfig<T>`.
pub(crate) unsafe fn default_config<T: Prec>(out: *mut AuvLosConfig<T>) -> u32 {
    if out.is_null() {
        return AUV_E_NULL;
    }
    let d = LosConfig::DEFAULT;
    let cfg = AuvLosConfig {
        model: InfanteParams::INFANTE.cast::<T>().into(),
        path: AuvPath2::table_i(),
        mu0: T::c(0.0),
        lookahead: cast(d.lookahead),
        kappa: cast(d.kappa),
        gamma: cast(d.gamma),
        beta_max: cast(d.beta_max),
        k_psi: cast(d.k_psi),
        k_r: cast(d.k_r),
        k_i: cast(d.k_i),
        rate_filter: cast(d.rate_filter),
        u_d: cast(d.u_d),
        k4: cast(d.k4),
        k2: cast(d.k2),
        timeout: T::c(supervisor::DEFAULT_TIMEOUT),
        gap_limit: T::c(supervisor::DEFAULT_GAP_LIMIT),
        safe_command: AuvForces2::default(),
        guidance: AUV_LOS_ALOS,
    };
    // SAFETY: out is non-NULL and, by the caller's contract, writable.
    unsafe { state::write_opt(out, cfg) };
    AUV_OK
}

impl<T: Prec> Object<6> for LosSlot<T> {
    type T = T;
    type Ctrl = Los<Path2Ffi<T>, T>;
    type CoreCmd = auv_core::model::Forces2<T>;
    type CoreDiag = LosDiagnostics<T>;
    type Config = AuvLosConfig<T>;
    type Cmd = AuvForces2<T>;
    type Diag = AuvLosDiagnostics<T>;

    fn build(cfg: &AuvLosConfig<T>) -> Result<Self, Rejected> {
        let ctrl = cfg.build()?;
        let diag = AuvLosDiagnostics::default();
        Ok(LosSlot { ctrl, diag })
    }
    #[inline(always)]
    fn sup(&mut self) -> &mut Supervisor<Self::Ctrl, 6, T> {
        &mut self.ctrl
    }
    #[inline(always)]
    fn diag(&self) -> Self::Diag {
        self.diag
    }
    #[inline(always)]
    fn record(&mut self, d: &Self::CoreDiag) {
        self.diag = AuvLosDiagnostics::from_core(d, self.diag.base.ticks.wrapping_add(1));
    }
    #[inline(always)]
    fn clear(&mut self) {
        self.diag = AuvLosDiagnostics::default();
    }
}

// ---- the extern "C" functions, f64 and f32 ----

/// Size in bytes of [`AuvLosF64`].
#[no_mangle]
pub extern "C" fn auv_los_f64_size() -> usize {
    size_of::<AuvLosF64>()
}

/// Size in bytes of [`AuvLosF32`].
#[no_mangle]
pub extern "C" fn auv_los_f32_size() -> usize {
    size_of::<AuvLosF32>()
}

/// The default configuration: the core's `LosConfig::DEFAULT` (ALOS,
/// Δ = 10 m, κ = 0.3, γ = 0.002, β_max = 20°, autopilot poles at −1 rad/s,
/// T_f = 0.1 s, u_d = 1 m/s, k2 = k4 = 1), the Infante model, the Table I
/// polynomial path, μ₀ = 0; the fault policy's defaults (timeout 1 s, gap
/// limit 0.5 s, zero safe command).
///
/// # Safety
/// `out` is NULL or points to writable memory for an `AuvLosConfigF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_los_f64_default_config(out: *mut AuvLosConfigF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { default_config::<f64>(out) }
}

/// [`auv_los_f64_default_config`] in `f32`.
///
/// # Safety
/// As [`auv_los_f64_default_config`].
#[no_mangle]
pub unsafe extern "C" fn auv_los_f32_default_config(out: *mut AuvLosConfigF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { default_config::<f32>(out) }
}

/// Initialise the storage: an unconfigured controller.
///
/// # Safety
/// `c` is NULL or points to an `AuvLosF64` not used elsewhere during the call.
#[no_mangle]
pub unsafe extern "C" fn auv_los_f64_init(c: *mut AuvLosF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::init::<LosSlot<f64>, _>(c) }
}

/// [`auv_los_f64_init`] in `f32`.
///
/// # Safety
/// As [`auv_los_f64_init`].
#[no_mangle]
pub unsafe extern "C" fn auv_los_f32_init(c: *mut AuvLosF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::init::<LosSlot<f32>, _>(c) }
}

/// Configure (validating every parameter) and start from μ₀ with
/// y_int = β̂ = 0. On
/// `AUV_E_CONFIG` the previous configuration and state are kept and
/// [`auv_los_f64_error_field`] names the parameter.
///
/// # Safety
/// `c` as for [`auv_los_f64_init`], initialised; `cfg` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_los_f64_configure(
    c: *mut AuvLosF64,
    cfg: *const AuvLosConfigF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::configure::<LosSlot<f64>, 6, _>(c, cfg) }
}

/// [`auv_los_f64_configure`] in `f32`.
///
/// # Safety
/// As [`auv_los_f64_configure`].
#[no_mangle]
pub unsafe extern "C" fn auv_los_f32_configure(
    c: *mut AuvLosF32,
    cfg: *const AuvLosConfigF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::configure::<LosSlot<f32>, 6, _>(c, cfg) }
}

/// One control tick from the measured state `x` = [x, y, ψ, u, v, r] (NULL:
/// no measurement arrived) after the actual `dt` seconds, under the fault
/// policy: writes the command (F, Γ) to `cmd` and, if `diag` is not NULL,
/// the diagnostics of the last tick that ran the law (ψ_d, r_d, the estimate
/// y_int or β̂ …). Returns `AUV_OK`,
/// `AUV_HOLD` (NULL or non-finite `x`: the last command, states untouched),
/// `AUV_STALE` (the safe command after `timeout`) or `AUV_RECOVERED` (after
/// a gap > `gap_limit`); on an error status (dt ≤ 0 or non-finite, a failure
/// of the law) nothing is written and the state is unchanged.
///
/// # Safety
/// `c` initialised; `x` NULL or 6 readable doubles; `cmd` NULL or writable;
/// `diag` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_los_f64_step(
    c: *mut AuvLosF64,
    x: *const f64,
    dt: f64,
    cmd: *mut AuvForces2F64,
    diag: *mut AuvLosDiagnosticsF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::step::<LosSlot<f64>, 6, _>(c, x, dt, cmd, diag) }
}

/// [`auv_los_f64_step`] in `f32`.
///
/// # Safety
/// As [`auv_los_f64_step`].
#[no_mangle]
pub unsafe extern "C" fn auv_los_f32_step(
    c: *mut AuvLosF32,
    x: *const f32,
    dt: f32,
    cmd: *mut AuvForces2F32,
    diag: *mut AuvLosDiagnosticsF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::step::<LosSlot<f32>, 6, _>(c, x, dt, cmd, diag) }
}

/// Back to the configured initial state (μ = μ₀, y_int = β̂ = 0, ∫ψ̃ = 0,
/// zeroed diagnostics).
///
/// # Safety
/// `c` initialised.
#[no_mangle]
pub unsafe extern "C" fn auv_los_f64_reset(c: *mut AuvLosF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::reset::<LosSlot<f64>, 6, _>(c) }
}

/// [`auv_los_f64_reset`] in `f32`.
///
/// # Safety
/// As [`auv_los_f64_reset`].
#[no_mangle]
pub unsafe extern "C" fn auv_los_f32_reset(c: *mut AuvLosF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::reset::<LosSlot<f32>, 6, _>(c) }
}

/// Anti-windup: the command the actuators applied for the last tick's
/// `commanded` (the LOS law does not use it yet: accepted, no effect).
///
/// # Safety
/// `c` initialised; `commanded`, `applied` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_los_f64_observe_applied(
    c: *mut AuvLosF64,
    commanded: *const AuvForces2F64,
    applied: *const AuvForces2F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::observe_applied::<LosSlot<f64>, 6, _>(c, commanded, applied) }
}

/// [`auv_los_f64_observe_applied`] in `f32`.
///
/// # Safety
/// As [`auv_los_f64_observe_applied`].
#[no_mangle]
pub unsafe extern "C" fn auv_los_f32_observe_applied(
    c: *mut AuvLosF32,
    commanded: *const AuvForces2F32,
    applied: *const AuvForces2F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::observe_applied::<LosSlot<f32>, 6, _>(c, commanded, applied) }
}

/// Bumpless start from the current state `x` (6 values) with the actuators
/// holding `applied` (the held command from now on); a non-finite `x` or
/// `applied` is an error and changes nothing.
///
/// # Safety
/// `c` initialised; `x` NULL or 6 readable doubles; `applied` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_los_f64_start_from(
    c: *mut AuvLosF64,
    x: *const f64,
    applied: *const AuvForces2F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::start_from::<LosSlot<f64>, 6, _>(c, x, applied) }
}

/// [`auv_los_f64_start_from`] in `f32`.
///
/// # Safety
/// As [`auv_los_f64_start_from`].
#[no_mangle]
pub unsafe extern "C" fn auv_los_f32_start_from(
    c: *mut AuvLosF32,
    x: *const f32,
    applied: *const AuvForces2F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::start_from::<LosSlot<f32>, 6, _>(c, x, applied) }
}

/// The diagnostics of the last successful tick (zeros before the first).
///
/// # Safety
/// `c` initialised; `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_los_f64_diagnostics(
    c: *const AuvLosF64,
    out: *mut AuvLosDiagnosticsF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::diagnostics::<LosSlot<f64>, 6, _>(c, out) }
}

/// [`auv_los_f64_diagnostics`] in `f32`.
///
/// # Safety
/// As [`auv_los_f64_diagnostics`].
#[no_mangle]
pub unsafe extern "C" fn auv_los_f32_diagnostics(
    c: *const AuvLosF32,
    out: *mut AuvLosDiagnosticsF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::diagnostics::<LosSlot<f32>, 6, _>(c, out) }
}

/// The parameter the last rejected configuration named (NUL-terminated,
/// static storage inside `c`; "" if none or `c` is invalid).
///
/// # Safety
/// `c` NULL or an `AuvLosF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_los_f64_error_field(c: *const AuvLosF64) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::error_field::<LosSlot<f64>, _>(c) }
}

/// [`auv_los_f64_error_field`] in `f32`.
///
/// # Safety
/// As [`auv_los_f64_error_field`].
#[no_mangle]
pub unsafe extern "C" fn auv_los_f32_error_field(c: *const AuvLosF32) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::error_field::<LosSlot<f32>, _>(c) }
}

/// `AuvLosConfig` in f64.
pub type AuvLosConfigF64 = AuvLosConfig<f64>;
/// `AuvLosConfig` in f32.
pub type AuvLosConfigF32 = AuvLosConfig<f32>;

/// `AuvLosDiagnostics` in f64.
pub type AuvLosDiagnosticsF64 = AuvLosDiagnostics<f64>;
/// `AuvLosDiagnostics` in f32.
pub type AuvLosDiagnosticsF32 = AuvLosDiagnostics<f32>;
