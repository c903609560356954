//! The 2-D robust hybrid adaptive/switching controller, LJ08 §III-D (SPEC §6).

use crate::config::{
    AuvForces2, AuvForces2F32, AuvForces2F64, AuvGains2, AuvInfanteParams, AuvPath2, Path2Ffi,
};
use crate::dynamic::AuvDiagnostics2;
use crate::fault;
use crate::object::{self, Object};
use crate::state::{self, part, Rejected, Slot};
use crate::{Prec, AUV_E_NULL, AUV_OK};
use auv_core::control::robust::{DEFAULT_LAMBDA_D, DEFAULT_LAMBDA_P, LJ08_Q_BOUNDS};
use auv_core::control::{
    supervisor, Gains2, Projection, Q3Rule, Robust, RobustConfig, Supervisor, Variant,
};
use auv_core::model::{Infante, InfanteParams};
use auv_core::{cast_array, Error, Real};
use core::ffi::c_char;
use core::mem::{align_of, size_of};

/// `variant`: LJ08 as published, f1 = R0 − k3 ε̃ − k5(ψ−δ).
pub const AUV_ROBUST_VARIANT_PAPER: u32 = 0;
/// `variant`: f1 = R0 − k3 ε̃ − k5(1 − q̂3 g3)(ψ−δ), the cross term cancelled.
pub const AUV_ROBUST_VARIANT_LYAPUNOV: u32 = 1;
/// `q3_rule`: q̂3 = q3_lo if (ψ−δ) r > 0 else q3_hi (derived, SPEC §6).
pub const AUV_ROBUST_Q3_DERIVED: u32 = 0;
/// `q3_rule`: LJ08 eq. 28 as printed (the opposite).
pub const AUV_ROBUST_Q3_LJ08_PRINTED: u32 = 1;

/// Configuration of the robust controller (the defaults: LJ08's law with
/// LS07 gains, u_d = 2 m/s, the LJ08 switching bounds, λ_p = 30, λ_d = 100).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvRobustConfig<T: Real> {
    /// Gains (u_d, k1..k5, k_δ, ψ_a).
    pub gains: AuvGains2<T>,
    /// The controller's model (initial p̂, d̂ and the fixed q̂ without switching).
    pub model: AuvInfanteParams<T>,
    /// The path followed.
    pub path: AuvPath2<T>,
    /// Initial virtual-target parameter μ₀.
    pub mu0: T,
    /// Switching bounds [lo, hi] of q1, q2, q3.
    pub q_bounds: [[T; 2]; 3],
    /// Adaptation gains of p̂ (≥ 0).
    pub lambda_p: [T; 7],
    /// Adaptation gains of d̂ (≥ 0).
    pub lambda_d: [T; 3],
    /// Shortest time between two switches of one q̂ᵢ, s (0: none).
    pub dwell_time: T,
    /// Hysteresis band of each switching function (0: none).
    pub hysteresis: [T; 3],
    /// Projection intervals [lo, hi] of the seven p̂ (when `projection` ≠ 0).
    pub p_bounds: [[T; 2]; 7],
    /// Projection intervals [lo, hi] of the three d̂ (when `projection` ≠ 0).
    pub d_bounds: [[T; 2]; 3],
    /// Fault policy: time without a valid measurement after which
    /// `safe_command` replaces the held command, s (> 0; inf: never).
    pub timeout: T,
    /// Fault policy: measurement gap beyond which the controller recovers, s
    /// (> 0; inf: never).
    pub gap_limit: T,
    /// Fault policy: the command of a stale tick (finite).
    pub safe_command: AuvForces2<T>,
    /// `AUV_ROBUST_VARIANT_*`.
    pub variant: u32,
    /// `AUV_ROBUST_Q3_*`.
    pub q3_rule: u32,
    /// Non-zero: q̂ switches; 0: q̂ fixed at the model's q.
    pub switching: u32,
    /// Non-zero: project p̂, d̂ onto `p_bounds`, `d_bounds`.
    pub projection: u32,
    /// 1: conditional integration — a tick whose applied Γ
    /// (`auv_robust_*_observe_applied`) differs from the commanded one undoes
    /// its adaptation of p̂, an applied F that differs that of d̂; 0:
    /// unprotected adaptation. Default 1.
    pub anti_windup: u32,
}

/// What the robust controller computed at its last successful tick.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvRobustDiagnostics<T: Real> {
    /// The 2-D diagnostics (errors, ṡ, V, …).
    pub base: AuvDiagnostics2<T>,
    /// Switched estimates q̂1, q̂2, q̂3.
    pub q_hat: [T; 3],
    /// Adapted p̂ = [m_r, m_r q3, m_r q1, m_r q2, N_v, N_v|v|, N_r].
    pub p_hat: [T; 7],
    /// Adapted d̂ = [m_u, X_uu, X_vv].
    pub d_hat: [T; 3],
    /// Switches of each q̂ᵢ so far.
    pub switches: [u64; 3],
}

/// Words of [`AuvRobustF64`].
pub const AUV_ROBUST_F64_WORDS: usize = 216;

/// Caller-owned storage of a robust controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvRobustF64 {
    /// Opaque.
    pub opaque: [u64; AUV_ROBUST_F64_WORDS],
}

/// Words of [`AuvRobustF32`].
pub const AUV_ROBUST_F32_WORDS: usize = 120;

/// Caller-owned storage of an f32 robust controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvRobustF32 {
    /// Opaque.
    pub opaque: [u64; AUV_ROBUST_F32_WORDS],
}

pub(crate) struct RobustSlot<T: Prec> {
    ctrl: Supervisor<Robust<Path2Ffi<T>, T>, 6, T>,
    diag: AuvRobustDiagnostics<T>,
}
impl<T: Prec> Slot for RobustSlot<T> {
    const TAG: u64 = 0x12 | T::TAG;
}
const _: () = assert!(size_of::<state::State<RobustSlot<f64>>>() <= size_of::<AuvRobustF64>());
const _: () = assert!(align_of::<state::State<RobustSlot<f64>>>() <= align_of::<AuvRobustF64>());
const _: () = assert!(size_of::<state::State<RobustSlot<f32>>>() <= size_of::<AuvRobustF32>());
const _: () = assert!(align_of::<state::State<RobustSlot<f32>>>() <= align_of::<AuvRobustF32>());

fn enum_error(field: &'static str, value: u32) -> Error {
    Error::OutOfRange {
        field,
        value: crate::config::u32_to_f64(value),
        allowed: "one of its AUV_ROBUST_* constants",
    }
}

impl<T: Prec> AuvRobustConfig<T> {
    fn build(&self) -> Result<Supervisor<Robust<Path2Ffi<T>, T>, 6, T>, Rejected> {
        let model = part("model.", Infante::new(self.model.into()))?;
        let path = part("path.", self.path.build())?;
        let variant = match self.variant {
            AUV_ROBUST_VARIANT_PAPER => Variant::Paper,
            AUV_ROBUST_VARIANT_LYAPUNOV => Variant::Lyapunov,
            v => return Err(("", enum_error("variant", v))),
        };
        let q3_rule = match self.q3_rule {
            AUV_ROBUST_Q3_DERIVED => Q3Rule::Derived,
            AUV_ROBUST_Q3_LJ08_PRINTED => Q3Rule::Lj08Printed,
            v => return Err(("", enum_error("q3_rule", v))),
        };
        let cfg = RobustConfig {
            gains: self.gains.into(),
            q_bounds: self.q_bounds,
            lambda_p: self.lambda_p,
            lambda_d: self.lambda_d,
            variant,
            q3_rule,
            switching: self.switching != 0,
            dwell_time: self.dwell_time,
            hysteresis: self.hysteresis,
            projection: (self.projection != 0).then_some(Projection {
                p: self.p_bounds,
                d: self.d_bounds,
            }),
            // Conditional integration while an input saturates (the C
            // caller reports the applied command).
            anti_windup: match self.anti_windup {
                0 => false,
                1 => true,
                v => {
                    return Err((
                        "",
                        Error::OutOfRange {
                            field: "anti_windup",
                            value: crate::config::u32_to_f64(v),
                            allowed: "0 or 1",
                        },
                    ))
                }
            },
        };
        let ctrl = part("", Robust::new(model, path, cfg, self.mu0))?;
        let policy = fault::policy(self.timeout, self.gap_limit, self.safe_command.into())?;
        Ok(Supervisor::new(ctrl, policy))
    }
}

fn make_diagnostics<T: Prec>(
    c: &Robust<Path2Ffi<T>, T>,
    base: AuvDiagnostics2<T>,
) -> AuvRobustDiagnostics<T> {
    AuvRobustDiagnostics {
        base,
        q_hat: c.q_hat(),
        p_hat: c.p_hat(),
        d_hat: c.d_hat(),
        switches: c.switches(),
    }
}

/// The default configuration: LJ08's law (paper variant, derived q̂3 rule,
/// switching on, no dwell, no hysteresis, no projection), LS07 gains with
/// u_d = 2 m/s, the Infante model, the Table I path, μ₀ = 0, the LJ08
/// switching bounds, λ_p = 30, λ_d = 100. `p_bounds`, `d_bounds` are ±50 %
/// about the model's p, d (used only when `projection` is set).
///
/// # Safety
/// `out` is NULL or points to writable memory for an `AuvRobustConfig<T>`.
pub(crate) unsafe fn default_config<T: Prec>(out: *mut AuvRobustConfig<T>) -> u32 {
    if out.is_null() {
        return AUV_E_NULL;
    }
    // Infante::new rather than the preset's `infante()`, whose `expect` would
    // leave a panic path in the image.
    let params = InfanteParams::INFANTE.cast::<T>();
    let Ok(model) = Infante::new(params) else {
        return crate::AUV_E_OTHER;
    };
    let p0 = Robust::<Path2Ffi<T>, T>::p_of(&model);
    let d0 = Robust::<Path2Ffi<T>, T>::d_of(&model);
    let around = |x: T| {
        let (a, b) = (T::c(0.5) * x, T::c(1.5) * x);
        [a.min(b), a.max(b)]
    };
    let gains = Gains2 {
        u_d: 2.0,
        ..Gains2::LS07
    };
    let cfg = AuvRobustConfig {
        gains: gains.cast::<T>().into(),
        model: params.into(),
        path: AuvPath2::table_i(),
        mu0: T::c(0.0),
        q_bounds: LJ08_Q_BOUNDS.map(cast_array),
        lambda_p: cast_array(DEFAULT_LAMBDA_P),
        lambda_d: cast_array(DEFAULT_LAMBDA_D),
        dwell_time: T::c(0.0),
        hysteresis: [T::c(0.0); 3],
        p_bounds: p0.map(around),
        d_bounds: d0.map(around),
        variant: AUV_ROBUST_VARIANT_PAPER,
        q3_rule: AUV_ROBUST_Q3_DERIVED,
        switching: 1,
        projection: 0,
        anti_windup: 1,
        timeout: T::c(supervisor::DEFAULT_TIMEOUT),
        gap_limit: T::c(supervisor::DEFAULT_GAP_LIMIT),
        safe_command: AuvForces2::default(),
    };
    // SAFETY: out is non-NULL and, by the caller's contract, writable.
    unsafe { state::write_opt(out, cfg) };
    AUV_OK
}

impl<T: Prec> Object<6> for RobustSlot<T> {
    type T = T;
    type Ctrl = Robust<Path2Ffi<T>, T>;
    type CoreCmd = auv_core::model::Forces2<T>;
    type CoreDiag = auv_core::control::Diagnostics2<T>;
    type Config = AuvRobustConfig<T>;
    type Cmd = AuvForces2<T>;
    type Diag = AuvRobustDiagnostics<T>;

    fn build(cfg: &AuvRobustConfig<T>) -> Result<Self, Rejected> {
        let ctrl = cfg.build()?;
        let diag = make_diagnostics(ctrl.inner(), AuvDiagnostics2::default());
        Ok(RobustSlot { ctrl, diag })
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
        let ticks = self.diag.base.ticks.wrapping_add(1);
        self.diag = make_diagnostics(self.ctrl.inner(), AuvDiagnostics2::from_core(d, ticks));
    }
    #[inline(always)]
    fn clear(&mut self) {
        self.diag = make_diagnostics(self.ctrl.inner(), AuvDiagnostics2::default());
    }
}

// ---- the extern "C" functions, f64 and f32 ----

/// Size in bytes of [`AuvRobustF64`].
#[no_mangle]
pub extern "C" fn auv_robust_f64_size() -> usize {
    size_of::<AuvRobustF64>()
}

/// Size in bytes of [`AuvRobustF32`].
#[no_mangle]
pub extern "C" fn auv_robust_f32_size() -> usize {
    size_of::<AuvRobustF32>()
}

/// The default configuration: LJ08's law (paper variant, derived q̂3 rule,
/// switching on, no dwell, no hysteresis, no projection), LS07 gains with
/// u_d = 2 m/s, the Infante model, the Table I path, μ₀ = 0, the LJ08
/// switching bounds, λ_p = 30, λ_d = 100. `p_bounds`, `d_bounds` are ±50 %
/// about the model's p, d (used only when `projection` is set).
///
/// # Safety
/// `out` is NULL or points to writable memory for an `AuvRobustConfigF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_default_config(out: *mut AuvRobustConfigF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { default_config::<f64>(out) }
}

/// [`auv_robust_f64_default_config`] in `f32`.
///
/// # Safety
/// As [`auv_robust_f64_default_config`].
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f32_default_config(out: *mut AuvRobustConfigF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { default_config::<f32>(out) }
}

/// Initialise the storage: an unconfigured controller.
///
/// # Safety
/// `c` is NULL or points to an `AuvRobustF64` not used elsewhere during the call.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_init(c: *mut AuvRobustF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::init::<RobustSlot<f64>, _>(c) }
}

/// [`auv_robust_f64_init`] in `f32`.
///
/// # Safety
/// As [`auv_robust_f64_init`].
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f32_init(c: *mut AuvRobustF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::init::<RobustSlot<f32>, _>(c) }
}

/// Configure (validating every parameter) and start from μ₀ with the
/// model's p̂, d̂. On `AUV_E_CONFIG` the previous configuration and state
/// are kept and [`auv_robust_f64_error_field`] names the parameter.
///
/// # Safety
/// `c` initialised; `cfg` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_configure(
    c: *mut AuvRobustF64,
    cfg: *const AuvRobustConfigF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::configure::<RobustSlot<f64>, 6, _>(c, cfg) }
}

/// [`auv_robust_f64_configure`] in `f32`.
///
/// # Safety
/// As [`auv_robust_f64_configure`].
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f32_configure(
    c: *mut AuvRobustF32,
    cfg: *const AuvRobustConfigF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::configure::<RobustSlot<f32>, 6, _>(c, cfg) }
}

/// One control tick from the measured state `x` = [x, y, ψ, u, v, r] (NULL: no
/// measurement arrived) after the actual `dt` seconds, under the fault
/// policy: writes the command to `cmd` and, if `diag` is not NULL, the
/// diagnostics of the last tick that ran the law. Returns `AUV_OK`,
/// `AUV_HOLD` (NULL or non-finite `x`: the last command, states untouched),
/// `AUV_STALE` (the safe command after `timeout`) or `AUV_RECOVERED` (after
/// a gap > `gap_limit`); on an error status (dt ≤ 0 or non-finite, a failure
/// of the law) nothing is written and the state is unchanged.
///
/// # Safety
/// `c` initialised; `x` NULL or 6 readable doubles; `cmd` NULL or writable;
/// `diag` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_step(
    c: *mut AuvRobustF64,
    x: *const f64,
    dt: f64,
    cmd: *mut AuvForces2F64,
    diag: *mut AuvRobustDiagnosticsF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::step::<RobustSlot<f64>, 6, _>(c, x, dt, cmd, diag) }
}

/// [`auv_robust_f64_step`] in `f32`.
///
/// # Safety
/// As [`auv_robust_f64_step`].
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f32_step(
    c: *mut AuvRobustF32,
    x: *const f32,
    dt: f32,
    cmd: *mut AuvForces2F32,
    diag: *mut AuvRobustDiagnosticsF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::step::<RobustSlot<f32>, 6, _>(c, x, dt, cmd, diag) }
}

/// Back to the configured initial state (μ₀, the model's p̂, d̂, no switches).
///
/// # Safety
/// `c` initialised.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_reset(c: *mut AuvRobustF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::reset::<RobustSlot<f64>, 6, _>(c) }
}

/// [`auv_robust_f64_reset`] in `f32`.
///
/// # Safety
/// As [`auv_robust_f64_reset`].
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f32_reset(c: *mut AuvRobustF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::reset::<RobustSlot<f32>, 6, _>(c) }
}

/// Anti-windup: the command the actuators applied for the last tick's
/// `commanded` (with `anti_windup`: the tick's adaptation is undone when they differ).
///
/// # Safety
/// `c` initialised; `commanded`, `applied` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_observe_applied(
    c: *mut AuvRobustF64,
    commanded: *const AuvForces2F64,
    applied: *const AuvForces2F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::observe_applied::<RobustSlot<f64>, 6, _>(c, commanded, applied) }
}

/// [`auv_robust_f64_observe_applied`] in `f32`.
///
/// # Safety
/// As [`auv_robust_f64_observe_applied`].
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f32_observe_applied(
    c: *mut AuvRobustF32,
    commanded: *const AuvForces2F32,
    applied: *const AuvForces2F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::observe_applied::<RobustSlot<f32>, 6, _>(c, commanded, applied) }
}

/// Bumpless start from the current state `x` (6 values) with the actuators
/// holding `applied` (the held command from now on); a non-finite `x` or
/// `applied` is an error and changes nothing.
///
/// # Safety
/// `c` initialised; `x` NULL or 6 readable doubles; `applied` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_start_from(
    c: *mut AuvRobustF64,
    x: *const f64,
    applied: *const AuvForces2F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::start_from::<RobustSlot<f64>, 6, _>(c, x, applied) }
}

/// [`auv_robust_f64_start_from`] in `f32`.
///
/// # Safety
/// As [`auv_robust_f64_start_from`].
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f32_start_from(
    c: *mut AuvRobustF32,
    x: *const f32,
    applied: *const AuvForces2F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::start_from::<RobustSlot<f32>, 6, _>(c, x, applied) }
}

/// The diagnostics of the last successful tick (before the first: zeros and
/// the initial estimates).
///
/// # Safety
/// `c` initialised; `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_diagnostics(
    c: *const AuvRobustF64,
    out: *mut AuvRobustDiagnosticsF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::diagnostics::<RobustSlot<f64>, 6, _>(c, out) }
}

/// [`auv_robust_f64_diagnostics`] in `f32`.
///
/// # Safety
/// As [`auv_robust_f64_diagnostics`].
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f32_diagnostics(
    c: *const AuvRobustF32,
    out: *mut AuvRobustDiagnosticsF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::diagnostics::<RobustSlot<f32>, 6, _>(c, out) }
}

/// The parameter the last rejected configuration named (NUL-terminated,
/// inside `c`; "" if none or `c` is invalid).
///
/// # Safety
/// `c` NULL or an `AuvRobustF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_error_field(c: *const AuvRobustF64) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::error_field::<RobustSlot<f64>, _>(c) }
}

/// [`auv_robust_f64_error_field`] in `f32`.
///
/// # Safety
/// As [`auv_robust_f64_error_field`].
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f32_error_field(c: *const AuvRobustF32) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { object::error_field::<RobustSlot<f32>, _>(c) }
}

/// `AuvRobustConfig` in f64.
pub type AuvRobustConfigF64 = AuvRobustConfig<f64>;
/// `AuvRobustConfig` in f32.
pub type AuvRobustConfigF32 = AuvRobustConfig<f32>;

/// `AuvRobustDiagnostics` in f64.
pub type AuvRobustDiagnosticsF64 = AuvRobustDiagnostics<f64>;
/// `AuvRobustDiagnostics` in f32.
pub type AuvRobustDiagnosticsF32 = AuvRobustDiagnostics<f32>;
