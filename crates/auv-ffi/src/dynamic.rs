//! The 2-D dynamic (backstepping) controller, LS07 Prop. 2 (SPEC §5).

use crate::config::{
    AuvForces2, AuvForces2F32, AuvForces2F64, AuvGains2, AuvInfanteParams, AuvPath2, Path2Ffi,
};
use crate::fault;
use crate::object::{self, Object};
use crate::state::{self, part, Rejected, Slot};
use crate::{Prec, AUV_OK};
use auv_core::control::{supervisor, Backstepping, Diagnostics2, Gains2, Supervisor};
use auv_core::model::{Infante, InfanteParams};
use auv_core::Real;
use core::ffi::c_char;
use core::mem::{align_of, size_of};

/// Configuration of the dynamic controller.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvDynamicConfig<T: Real> {
    /// Gains (u_d, k1..k5, k_δ, ψ_a).
    pub gains: AuvGains2<T>,
    /// The controller's own model of the vehicle.
    pub model: AuvInfanteParams<T>,
    /// The path followed.
    pub path: AuvPath2<T>,
    /// Initial virtual-target parameter μ₀.
    pub mu0: T,
    /// Fault policy: time without a valid measurement after which
    /// `safe_command` replaces the held command, s (> 0; inf: never).
    pub timeout: T,
    /// Fault policy: measurement gap beyond which the controller recovers, s
    /// (> 0; inf: never).
    pub gap_limit: T,
    /// Fault policy: the command of a stale tick (finite).
    pub safe_command: AuvForces2<T>,
}

/// What a 2-D controller computed at its last successful tick.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvDiagnostics2<T: Real> {
    /// Virtual-target parameter μ used in the tick.
    pub mu: T,
    /// Along-track error s1, m.
    pub s1: T,
    /// Cross-track error y1, m.
    pub y1: T,
    /// Velocity-to-tangent angle ψ, rad.
    pub psi_e: T,
    /// Approach angle δ(y1), rad.
    pub delta: T,
    /// Backstepping error ε, rad/s.
    pub eps: T,
    /// Lyapunov value V2.
    pub lyapunov: T,
    /// Virtual-target arc-length rate ṡ, m/s.
    pub sdot: T,
    /// Total speed v_t, m/s.
    pub vt: T,
    /// Denominator of the solved yaw law.
    pub denominator: T,
    /// Wraps of ψ across ±π so far.
    pub psi_wraps: u32,
    /// Ticks that ran the law (`AUV_OK`, `AUV_RECOVERED`) since configure or reset.
    pub ticks: u32,
}

impl<T: Real> AuvDiagnostics2<T> {
    pub(crate) fn from_core(d: &Diagnostics2<T>, ticks: u32) -> Self {
        AuvDiagnostics2 {
            mu: d.mu,
            s1: d.s1,
            y1: d.y1,
            psi_e: d.psi_e,
            delta: d.delta,
            eps: d.eps,
            lyapunov: d.lyapunov,
            sdot: d.sdot,
            vt: d.vt,
            denominator: d.denominator,
            psi_wraps: d.psi_wraps,
            ticks,
        }
    }
}

/// Words of [`AuvDynamicF64`].
pub const AUV_DYNAMIC_F64_WORDS: usize = 112;

/// Caller-owned storage of an f64 dynamic controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvDynamicF64 {
    /// Opaque.
    pub opaque: [u64; AUV_DYNAMIC_F64_WORDS],
}

/// Words of [`AuvDynamicF32`].
pub const AUV_DYNAMIC_F32_WORDS: usize = 64;

/// Caller-owned storage of an f32 dynamic controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvDynamicF32 {
    /// Opaque.
    pub opaque: [u64; AUV_DYNAMIC_F32_WORDS],
}

pub(crate) struct DynamicSlot<T: Prec> {
    ctrl: Supervisor<Backstepping<Path2Ffi<T>, T>, 6, T>,
    diag: AuvDiagnostics2<T>,
}
impl<T: Prec> Slot for DynamicSlot<T> {
    const TAG: u64 = 0x11 | T::TAG;
}
const _: () = assert!(size_of::<state::State<DynamicSlot<f64>>>() <= size_of::<AuvDynamicF64>());
const _: () = assert!(align_of::<state::State<DynamicSlot<f64>>>() <= align_of::<AuvDynamicF64>());
const _: () = assert!(size_of::<state::State<DynamicSlot<f32>>>() <= size_of::<AuvDynamicF32>());
const _: () = assert!(align_of::<state::State<DynamicSlot<f32>>>() <= align_of::<AuvDynamicF32>());

impl<T: Prec> AuvDynamicConfig<T> {
    fn build(&self) -> Result<Supervisor<Backstepping<Path2Ffi<T>, T>, 6, T>, Rejected> {
        let model = part("model.", Infante::new(self.model.into()))?;
        let path = part("path.", self.path.build())?;
        let ctrl = part(
            "",
            Backstepping::new(model, path, self.gains.into(), self.mu0),
        )?;
        let policy = fault::policy(self.timeout, self.gap_limit, self.safe_command.into())?;
        Ok(Supervisor::new(ctrl, policy))
    }
}

/// The default configuration: LS07 Table III gains (u_d = 1 m/s), the
/// Infante model, the Table I polynomial path, μ₀ = 0; the fault policy's
/// defaults (timeout 1 s, gap limit 0.5 s, zero safe command).
///
/// # Safety
/// `out` is NULL or points to writable memory for an `AuvDynamicConfig<T>`.
pub(crate) unsafe fn default_config<T: Prec>(out: *mut AuvDynamicConfig<T>) -> u32 {
    if out.is_null() {
        return crate::AUV_E_NULL;
    }
    let cfg = AuvDynamicConfig {
        gains: Gains2::LS07.cast::<T>().into(),
        model: InfanteParams::INFANTE.cast::<T>().into(),
        path: AuvPath2::table_i(),
        mu0: T::c(0.0),
        timeout: T::c(supervisor::DEFAULT_TIMEOUT),
        gap_limit: T::c(supervisor::DEFAULT_GAP_LIMIT),
        safe_command: AuvForces2::default(),
    };
    // SAFETY: out is non-NULL and, by the caller's contract, writable.
    unsafe { state::write_opt(out, cfg) };
    AUV_OK
}

impl<T: Prec> Object<6> for DynamicSlot<T> {
    type T = T;
    type Ctrl = Backstepping<Path2Ffi<T>, T>;
    type CoreCmd = auv_core::model::Forces2<T>;
    type CoreDiag = Diagnostics2<T>;
    type Config = AuvDynamicConfig<T>;
    type Cmd = AuvForces2<T>;
    type Diag = AuvDiagnostics2<T>;

    fn build(cfg: &AuvDynamicConfig<T>) -> Result<Self, Rejected> {
        let ctrl = cfg.build()?;
        let diag = AuvDiagnostics2::default();
        Ok(DynamicSlot { ctrl, diag })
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
        self.diag = AuvDiagnostics2::from_core(d, self.diag.ticks.wrapping_add(1));
    }
    #[inline(always)]
    fn clear(&mut self) {
        self.diag = AuvDiagnostics2::default();
    }
}

// ---- the extern "C" functions, f64 and f32 ----

/// Size in bytes of [`AuvDynamicF64`].
#[no_mangle]
pub extern "C" fn auv_dynamic_f64_size() -> usize {
    size_of::<AuvDynamicF64>()
}

/// Size in bytes of [`AuvDynamicF32`].
#[no_mangle]
pub extern "C" fn auv_dynamic_f32_size() -> usize {
    size_of::<AuvDynamicF32>()
}

/// The default configuration: LS07 Table III gains (u_d = 1 m/s), the
/// Infante model, the Table I polynomial path, μ₀ = 0; the fault policy's
/// defaults (timeout 1 s, gap limit 0.5 s, zero safe command).
///
/// # Safety
/// `out` is NULL or points to writable memory for an `AuvDynamicConfigF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_default_config(out: *mut AuvDynamicConfigF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { default_config::<f64>(out) }
}

/// [`auv_dynamic_f64_default_config`] in `f32`.
///
/// # Safety
/// As [`auv_dynamic_f64_default_config`].
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f32_default_config(out: *mut AuvDynamicConfigF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { default_config::<f32>(out) }
}

/// Initialise the storage: an unconfigured controller.
///
/// # Safety
/// `c` is NULL or points to an `AuvDynamicF64` not used elsewhere during the call.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_init(c: *mut AuvDynamicF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::init::<DynamicSlot<f64>, _>(c) }
}

/// [`auv_dynamic_f64_init`] in `f32`.
///
/// # Safety
/// As [`auv_dynamic_f64_init`].
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f32_init(c: *mut AuvDynamicF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::init::<DynamicSlot<f32>, _>(c) }
}

/// Configure (validating every parameter) and start from μ₀. On
/// `AUV_E_CONFIG` the previous configuration and state are kept and
/// [`auv_dynamic_f64_error_field`] names the parameter.
///
/// # Safety
/// `c` as for [`auv_dynamic_f64_init`], initialised; `cfg` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_configure(
    c: *mut AuvDynamicF64,
    cfg: *const AuvDynamicConfigF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::configure::<DynamicSlot<f64>, 6, _>(c, cfg) }
}

/// [`auv_dynamic_f64_configure`] in `f32`.
///
/// # Safety
/// As [`auv_dynamic_f64_configure`].
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f32_configure(
    c: *mut AuvDynamicF32,
    cfg: *const AuvDynamicConfigF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::configure::<DynamicSlot<f32>, 6, _>(c, cfg) }
}

/// One control tick from the measured state `x` = [x, y, ψ, u, v, r] (NULL:
/// no measurement arrived) after the actual `dt` seconds, under the fault
/// policy: writes the command (F, Γ) to `cmd` and, if `diag` is not NULL,
/// the diagnostics of the last tick that ran the law. Returns `AUV_OK`,
/// `AUV_HOLD` (NULL or non-finite `x`: the last command, states untouched),
/// `AUV_STALE` (the safe command after `timeout`) or `AUV_RECOVERED` (after
/// a gap > `gap_limit`); on an error status (dt ≤ 0 or non-finite, a failure
/// of the law) nothing is written and the state is unchanged.
///
/// # Safety
/// `c` initialised; `x` NULL or 6 readable doubles; `cmd` NULL or writable;
/// `diag` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_step(
    c: *mut AuvDynamicF64,
    x: *const f64,
    dt: f64,
    cmd: *mut AuvForces2F64,
    diag: *mut AuvDiagnostics2F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::step::<DynamicSlot<f64>, 6, _>(c, x, dt, cmd, diag) }
}

/// [`auv_dynamic_f64_step`] in `f32`.
///
/// # Safety
/// As [`auv_dynamic_f64_step`].
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f32_step(
    c: *mut AuvDynamicF32,
    x: *const f32,
    dt: f32,
    cmd: *mut AuvForces2F32,
    diag: *mut AuvDiagnostics2F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::step::<DynamicSlot<f32>, 6, _>(c, x, dt, cmd, diag) }
}

/// Back to the configured initial state (μ = μ₀, no wraps, zeroed diagnostics).
///
/// # Safety
/// `c` initialised.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_reset(c: *mut AuvDynamicF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::reset::<DynamicSlot<f64>, 6, _>(c) }
}

/// [`auv_dynamic_f64_reset`] in `f32`.
///
/// # Safety
/// As [`auv_dynamic_f64_reset`].
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f32_reset(c: *mut AuvDynamicF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::reset::<DynamicSlot<f32>, 6, _>(c) }
}

/// Anti-windup: the command the actuators applied for the last tick's
/// `commanded` (the dynamic law has no integrator: accepted, no effect).
///
/// # Safety
/// `c` initialised; `commanded`, `applied` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_observe_applied(
    c: *mut AuvDynamicF64,
    commanded: *const AuvForces2F64,
    applied: *const AuvForces2F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::observe_applied::<DynamicSlot<f64>, 6, _>(c, commanded, applied) }
}

/// [`auv_dynamic_f64_observe_applied`] in `f32`.
///
/// # Safety
/// As [`auv_dynamic_f64_observe_applied`].
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f32_observe_applied(
    c: *mut AuvDynamicF32,
    commanded: *const AuvForces2F32,
    applied: *const AuvForces2F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::observe_applied::<DynamicSlot<f32>, 6, _>(c, commanded, applied) }
}

/// Bumpless start from the current state `x` (6 values) with the actuators
/// holding `applied` (the held command from now on); a non-finite `x` or
/// `applied` is an error and changes nothing.
///
/// # Safety
/// `c` initialised; `x` NULL or 6 readable doubles; `applied` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_start_from(
    c: *mut AuvDynamicF64,
    x: *const f64,
    applied: *const AuvForces2F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::start_from::<DynamicSlot<f64>, 6, _>(c, x, applied) }
}

/// [`auv_dynamic_f64_start_from`] in `f32`.
///
/// # Safety
/// As [`auv_dynamic_f64_start_from`].
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f32_start_from(
    c: *mut AuvDynamicF32,
    x: *const f32,
    applied: *const AuvForces2F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::start_from::<DynamicSlot<f32>, 6, _>(c, x, applied) }
}

/// The diagnostics of the last successful tick (zeros before the first).
///
/// # Safety
/// `c` initialised; `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_diagnostics(
    c: *const AuvDynamicF64,
    out: *mut AuvDiagnostics2F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::diagnostics::<DynamicSlot<f64>, 6, _>(c, out) }
}

/// [`auv_dynamic_f64_diagnostics`] in `f32`.
///
/// # Safety
/// As [`auv_dynamic_f64_diagnostics`].
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f32_diagnostics(
    c: *const AuvDynamicF32,
    out: *mut AuvDiagnostics2F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::diagnostics::<DynamicSlot<f32>, 6, _>(c, out) }
}

/// The parameter the last rejected configuration named (NUL-terminated,
/// static storage inside `c`; "" if none or `c` is invalid).
///
/// # Safety
/// `c` NULL or an `AuvDynamicF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_error_field(c: *const AuvDynamicF64) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::error_field::<DynamicSlot<f64>, _>(c) }
}

/// [`auv_dynamic_f64_error_field`] in `f32`.
///
/// # Safety
/// As [`auv_dynamic_f64_error_field`].
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f32_error_field(c: *const AuvDynamicF32) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::error_field::<DynamicSlot<f32>, _>(c) }
}

/// `AuvDynamicConfig` in f64.
pub type AuvDynamicConfigF64 = AuvDynamicConfig<f64>;
/// `AuvDynamicConfig` in f32.
pub type AuvDynamicConfigF32 = AuvDynamicConfig<f32>;

/// `AuvDiagnostics2` in f64.
pub type AuvDiagnostics2F64 = AuvDiagnostics2<f64>;
/// `AuvDiagnostics2` in f32.
pub type AuvDiagnostics2F32 = AuvDiagnostics2<f32>;
