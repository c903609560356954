//! The 2-D robust hybrid adaptive/switching controller, LJ08 §III-D (SPEC §6).

use crate::config::{AuvForces2F64, AuvGains2F64, AuvInfanteParamsF64, AuvPath2F64, Path2Ffi};
use crate::dynamic::AuvDiagnostics2F64;
use crate::state::{self, part, Rejected, Slot};
use crate::{run_status, AUV_E_CONFIG, AUV_E_NOT_CONFIGURED, AUV_E_NULL, AUV_OK};
use auv_core::control::robust::{DEFAULT_LAMBDA_D, DEFAULT_LAMBDA_P, LJ08_Q_BOUNDS};
use auv_core::control::{Controller, Gains2, Projection, Q3Rule, Robust, RobustConfig, Variant};
use auv_core::model::{Infante, InfanteParams};
use auv_core::Error;
use core::ffi::c_char;
use core::mem::{align_of, size_of};
use nalgebra::Vector6;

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
pub struct AuvRobustConfigF64 {
    /// Gains (u_d, k1..k5, k_δ, ψ_a).
    pub gains: AuvGains2F64,
    /// The controller's model (initial p̂, d̂ and the fixed q̂ without switching).
    pub model: AuvInfanteParamsF64,
    /// The path followed.
    pub path: AuvPath2F64,
    /// Initial virtual-target parameter μ₀.
    pub mu0: f64,
    /// Switching bounds [lo, hi] of q1, q2, q3.
    pub q_bounds: [[f64; 2]; 3],
    /// Adaptation gains of p̂ (≥ 0).
    pub lambda_p: [f64; 7],
    /// Adaptation gains of d̂ (≥ 0).
    pub lambda_d: [f64; 3],
    /// Shortest time between two switches of one q̂ᵢ, s (0: none).
    pub dwell_time: f64,
    /// Hysteresis band of each switching function (0: none).
    pub hysteresis: [f64; 3],
    /// Projection intervals [lo, hi] of the seven p̂ (when `projection` ≠ 0).
    pub p_bounds: [[f64; 2]; 7],
    /// Projection intervals [lo, hi] of the three d̂ (when `projection` ≠ 0).
    pub d_bounds: [[f64; 2]; 3],
    /// `AUV_ROBUST_VARIANT_*`.
    pub variant: u32,
    /// `AUV_ROBUST_Q3_*`.
    pub q3_rule: u32,
    /// Non-zero: q̂ switches; 0: q̂ fixed at the model's q.
    pub switching: u32,
    /// Non-zero: project p̂, d̂ onto `p_bounds`, `d_bounds`.
    pub projection: u32,
}

/// What the robust controller computed at its last successful tick.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvRobustDiagnosticsF64 {
    /// The 2-D diagnostics (errors, ṡ, V, …).
    pub base: AuvDiagnostics2F64,
    /// Switched estimates q̂1, q̂2, q̂3.
    pub q_hat: [f64; 3],
    /// Adapted p̂ = [m_r, m_r q3, m_r q1, m_r q2, N_v, N_v|v|, N_r].
    pub p_hat: [f64; 7],
    /// Adapted d̂ = [m_u, X_uu, X_vv].
    pub d_hat: [f64; 3],
    /// Switches of each q̂ᵢ so far.
    pub switches: [u64; 3],
}

/// Words of [`AuvRobustF64`].
pub const AUV_ROBUST_F64_WORDS: usize = 192;

/// Caller-owned storage of a robust controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvRobustF64 {
    /// Opaque.
    pub opaque: [u64; AUV_ROBUST_F64_WORDS],
}

pub(crate) struct RobustSlot {
    ctrl: Robust<Path2Ffi>,
    diag: AuvRobustDiagnosticsF64,
}
impl Slot for RobustSlot {
    const TAG: u64 = 0x12;
}
const _: () = assert!(size_of::<state::State<RobustSlot>>() <= size_of::<AuvRobustF64>());
const _: () = assert!(align_of::<state::State<RobustSlot>>() <= align_of::<AuvRobustF64>());

fn enum_error(field: &'static str, value: u32) -> Error {
    Error::OutOfRange {
        field,
        value: value as f64,
        allowed: "one of its AUV_ROBUST_* constants",
    }
}

impl AuvRobustConfigF64 {
    fn build(&self) -> Result<Robust<Path2Ffi>, Rejected> {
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
        };
        part("", Robust::new(model, path, cfg, self.mu0))
    }
}

fn diagnostics(c: &Robust<Path2Ffi>, base: AuvDiagnostics2F64) -> AuvRobustDiagnosticsF64 {
    AuvRobustDiagnosticsF64 {
        base,
        q_hat: c.q_hat(),
        p_hat: c.p_hat(),
        d_hat: c.d_hat(),
        switches: c.switches(),
    }
}

/// Size in bytes of [`AuvRobustF64`].
#[no_mangle]
pub extern "C" fn auv_robust_f64_size() -> usize {
    size_of::<AuvRobustF64>()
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
    if out.is_null() {
        return AUV_E_NULL;
    }
    // Infante::new rather than the preset's `infante()`, whose `expect` would
    // leave a panic path in the image.
    let Ok(model) = Infante::new(InfanteParams::INFANTE) else {
        return crate::AUV_E_OTHER;
    };
    let p0 = Robust::<Path2Ffi>::p_of(&model);
    let d0 = Robust::<Path2Ffi>::d_of(&model);
    let around = |x: f64| {
        let (a, b) = (0.5 * x, 1.5 * x);
        [a.min(b), a.max(b)]
    };
    let cfg = AuvRobustConfigF64 {
        gains: Gains2 {
            u_d: 2.0,
            ..Gains2::LS07
        }
        .into(),
        model: InfanteParams::INFANTE.into(),
        path: AuvPath2F64::table_i(),
        mu0: 0.0,
        q_bounds: LJ08_Q_BOUNDS,
        lambda_p: DEFAULT_LAMBDA_P,
        lambda_d: DEFAULT_LAMBDA_D,
        dwell_time: 0.0,
        hysteresis: [0.0; 3],
        p_bounds: p0.map(around),
        d_bounds: d0.map(around),
        variant: AUV_ROBUST_VARIANT_PAPER,
        q3_rule: AUV_ROBUST_Q3_DERIVED,
        switching: 1,
        projection: 0,
    };
    // SAFETY: out is non-NULL and, by the caller's contract, writable.
    unsafe { state::write_opt(out, cfg) };
    AUV_OK
}

/// Initialise the storage: an unconfigured controller.
///
/// # Safety
/// `c` is NULL or points to an `AuvRobustF64` not used elsewhere during the call.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_init(c: *mut AuvRobustF64) -> u32 {
    // SAFETY: the caller's contract; AuvRobustF64 holds a State<RobustSlot>.
    unsafe { state::init::<RobustSlot, _>(c) }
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
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<RobustSlot, _>(c) } {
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
            let diag = diagnostics(&ctrl, AuvDiagnostics2F64::default());
            s.value = Some(RobustSlot { ctrl, diag });
            s.field = [0; state::FIELD_LEN];
            AUV_OK
        }
        Err(e) => {
            s.reject(e);
            AUV_E_CONFIG
        }
    }
}

/// One control tick from the measured state `x` = [x, y, ψ, u, v, r] over
/// `dt` seconds: writes (F, Γ) to `cmd` and, if `diag` is not NULL, the
/// diagnostics. On failure no command is written (a non-finite measurement
/// or dt leaves every state unchanged).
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
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<RobustSlot, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let x = match unsafe { state::read_array::<f64, 6>(x) } {
        Ok(v) => Vector6::from(v),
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
            let ticks = slot.diag.base.ticks.wrapping_add(1);
            slot.diag = diagnostics(&slot.ctrl, AuvDiagnostics2F64::from_core(&d, ticks));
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

/// Back to the configured initial state (μ₀, the model's p̂, d̂, no switches).
///
/// # Safety
/// `c` initialised.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_reset(c: *mut AuvRobustF64) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<RobustSlot, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    let Some(slot) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    slot.ctrl.reset();
    slot.diag = diagnostics(&slot.ctrl, AuvDiagnostics2F64::default());
    AUV_OK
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
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get::<RobustSlot, _>(c) } {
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
/// `c` NULL or an `AuvRobustF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_robust_f64_error_field(c: *const AuvRobustF64) -> *const c_char {
    // SAFETY: the caller's contract.
    unsafe { state::field::<RobustSlot, _>(c) }
}
