//! The 2-D dynamic (backstepping) controller, LS07 Prop. 2 (SPEC §5).

use crate::config::{AuvForces2F64, AuvGains2F64, AuvInfanteParamsF64, AuvPath2F64, Path2Ffi};
use crate::state::{self, part, Rejected, Slot};
use crate::{run_status, AUV_E_CONFIG, AUV_E_NOT_CONFIGURED, AUV_OK};
use auv_core::control::{Backstepping, Controller, Diagnostics2, Gains2};
use auv_core::model::{Infante, InfanteParams};
use core::ffi::c_char;
use core::mem::{align_of, size_of};
use nalgebra::Vector6;

/// Configuration of the dynamic controller.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvDynamicConfigF64 {
    /// Gains (u_d, k1..k5, k_δ, ψ_a).
    pub gains: AuvGains2F64,
    /// The controller's own model of the vehicle.
    pub model: AuvInfanteParamsF64,
    /// The path followed.
    pub path: AuvPath2F64,
    /// Initial virtual-target parameter μ₀.
    pub mu0: f64,
}

/// What a 2-D controller computed at its last successful tick.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvDiagnostics2F64 {
    /// Virtual-target parameter μ used in the tick.
    pub mu: f64,
    /// Along-track error s1, m.
    pub s1: f64,
    /// Cross-track error y1, m.
    pub y1: f64,
    /// Velocity-to-tangent angle ψ, rad.
    pub psi_e: f64,
    /// Approach angle δ(y1), rad.
    pub delta: f64,
    /// Backstepping error ε, rad/s.
    pub eps: f64,
    /// Lyapunov value V2.
    pub lyapunov: f64,
    /// Virtual-target arc-length rate ṡ, m/s.
    pub sdot: f64,
    /// Total speed v_t, m/s.
    pub vt: f64,
    /// Denominator of the solved yaw law.
    pub denominator: f64,
    /// Wraps of ψ across ±π so far.
    pub psi_wraps: u32,
    /// Successful ticks since configure or reset.
    pub ticks: u32,
}

impl AuvDiagnostics2F64 {
    pub(crate) fn from_core(d: &Diagnostics2, ticks: u32) -> Self {
        AuvDiagnostics2F64 {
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
pub const AUV_DYNAMIC_F64_WORDS: usize = 96;

/// Caller-owned storage of a dynamic controller (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvDynamicF64 {
    /// Opaque.
    pub opaque: [u64; AUV_DYNAMIC_F64_WORDS],
}

pub(crate) struct DynamicSlot {
    ctrl: Backstepping<Path2Ffi>,
    diag: AuvDiagnostics2F64,
}
impl Slot for DynamicSlot {
    const TAG: u64 = 0x11;
}
const _: () = assert!(size_of::<state::State<DynamicSlot>>() <= size_of::<AuvDynamicF64>());
const _: () = assert!(align_of::<state::State<DynamicSlot>>() <= align_of::<AuvDynamicF64>());

impl AuvDynamicConfigF64 {
    fn build(&self) -> Result<Backstepping<Path2Ffi>, Rejected> {
        let model = part("model.", Infante::new(self.model.into()))?;
        let path = part("path.", self.path.build())?;
        part(
            "",
            Backstepping::new(model, path, self.gains.into(), self.mu0),
        )
    }
}

/// Size in bytes of [`AuvDynamicF64`].
#[no_mangle]
pub extern "C" fn auv_dynamic_f64_size() -> usize {
    size_of::<AuvDynamicF64>()
}

/// The default configuration: LS07 Table III gains (u_d = 1 m/s), the
/// Infante model, the Table I polynomial path, μ₀ = 0.
///
/// # Safety
/// `out` is NULL or points to writable memory for an `AuvDynamicConfigF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_default_config(out: *mut AuvDynamicConfigF64) -> u32 {
    if out.is_null() {
        return crate::AUV_E_NULL;
    }
    let cfg = AuvDynamicConfigF64 {
        gains: Gains2::LS07.into(),
        model: InfanteParams::INFANTE.into(),
        path: AuvPath2F64::table_i(),
        mu0: 0.0,
    };
    // SAFETY: out is non-NULL and, by the caller's contract, writable.
    unsafe { state::write_opt(out, cfg) };
    AUV_OK
}

/// Initialise the storage: an unconfigured controller.
///
/// # Safety
/// `c` is NULL or points to an `AuvDynamicF64` not used elsewhere during the call.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_init(c: *mut AuvDynamicF64) -> u32 {
    // SAFETY: the caller's contract; AuvDynamicF64 holds a State<DynamicSlot>.
    unsafe { state::init::<DynamicSlot, _>(c) }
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
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<DynamicSlot, _>(c) } {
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
            s.value = Some(DynamicSlot {
                ctrl,
                diag: AuvDiagnostics2F64::default(),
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

/// One control tick from the measured state `x` = [x, y, ψ, u, v, r] over
/// `dt` seconds: writes the command (F, Γ) to `cmd` and, if `diag` is not
/// NULL, the diagnostics. On failure nothing is written and the controller's
/// state is unchanged.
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
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<DynamicSlot, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let x = match unsafe { state::read_array::<f64, 6>(x) } {
        Ok(v) => Vector6::from(v),
        Err(e) => return e,
    };
    if cmd.is_null() {
        return crate::AUV_E_NULL;
    }
    let Some(slot) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    match slot.ctrl.step(&x, dt) {
        Ok((f, d)) => {
            slot.diag = AuvDiagnostics2F64::from_core(&d, slot.diag.ticks.wrapping_add(1));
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

/// Back to the configured initial state (μ = μ₀, no wraps, zeroed diagnostics).
///
/// # Safety
/// `c` initialised.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_reset(c: *mut AuvDynamicF64) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<DynamicSlot, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    let Some(slot) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    slot.ctrl.reset();
    slot.diag = AuvDiagnostics2F64::default();
    AUV_OK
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
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get::<DynamicSlot, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    if out.is_null() {
        return crate::AUV_E_NULL;
    }
    let Some(slot) = s.value.as_ref() else {
        return AUV_E_NOT_CONFIGURED;
    };
    // SAFETY: out non-NULL and writable by the caller's contract.
    unsafe { state::write_opt(out, slot.diag) };
    AUV_OK
}

/// The parameter the last rejected configuration named (NUL-terminated,
/// static storage inside `c`; "" if none or `c` is invalid).
///
/// # Safety
/// `c` NULL or an `AuvDynamicF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_dynamic_f64_error_field(c: *const AuvDynamicF64) -> *const c_char {
    // SAFETY: the caller's contract.
    unsafe { state::field::<DynamicSlot, _>(c) }
}
