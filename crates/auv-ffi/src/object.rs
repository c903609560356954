//! The life cycle every controller of the C API shares, written once:
//! configure, the supervised step, reset, the applied command, the bumpless
//! start, the diagnostics and the rejected parameter's name, generic over the
//! object ([`Object`]: what differs between the dynamic, robust, LOS and
//! fuzzy controllers is only their configuration, their core controller and
//! how their diagnostics are assembled). Each `extern "C"` function of the
//! API is one call of these.

use crate::fault;
use crate::state::{self, Rejected, Slot};
use crate::{run_status, Prec, AUV_E_CONFIG, AUV_E_NOT_CONFIGURED, AUV_E_NULL, AUV_OK};
use auv_core::control::{Controller, FiniteCommand, Supervisor};
use core::ffi::c_char;
use nalgebra::SVector;

/// A supervised controller of an N-state plant held in a caller-owned block.
pub(crate) trait Object<const N: usize>: Slot {
    /// The scalar.
    type T: Prec;
    /// The core controller.
    type Ctrl: Controller<N, Self::T, Command = Self::CoreCmd, Diagnostics = Self::CoreDiag>;
    /// The core's command.
    type CoreCmd: FiniteCommand + From<Self::Cmd>;
    /// The core's diagnostics of a tick.
    type CoreDiag: Copy + Default;
    /// The C configuration.
    type Config: Copy;
    /// The C command.
    type Cmd: Copy + From<Self::CoreCmd>;
    /// The C diagnostics.
    type Diag: Copy;

    /// The object a configuration describes (every parameter validated).
    fn build(cfg: &Self::Config) -> Result<Self, Rejected>;
    /// Its supervised controller.
    fn sup(&mut self) -> &mut Supervisor<Self::Ctrl, N, Self::T>;
    /// The diagnostics of the last tick that ran the law.
    fn diag(&self) -> Self::Diag;
    /// Record the core diagnostics of a tick that ran the law (its count
    /// advanced by one).
    fn record(&mut self, d: &Self::CoreDiag);
    /// The diagnostics after a reset (zero ticks).
    fn clear(&mut self);
}

/// Initialise the storage: an unconfigured object.
///
/// # Safety
/// `c` is NULL or points to the object's block, not used elsewhere during
/// the call.
pub(crate) unsafe fn init<S: Slot, W>(c: *mut W) -> u32 {
    // SAFETY: the caller's contract; the block holds a State<S>.
    unsafe { state::init::<S, _>(c) }
}

/// Configure (validating every parameter). On `AUV_E_CONFIG` the previous
/// configuration and state are kept and the parameter is named.
///
/// # Safety
/// `c` initialised; `cfg` NULL or valid.
pub(crate) unsafe fn configure<S: Object<N>, const N: usize, W>(
    c: *mut W,
    cfg: *const S::Config,
) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<S, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let cfg = match unsafe { state::read(cfg) } {
        Ok(v) => v,
        Err(e) => return e,
    };
    match S::build(&cfg) {
        Ok(obj) => {
            s.value = Some(obj);
            s.field = [0; state::FIELD_LEN];
            AUV_OK
        }
        Err(e) => {
            s.reject(e);
            AUV_E_CONFIG
        }
    }
}

/// One supervised tick from the measured state `x` (N values; NULL: no
/// measurement arrived) after the actual `dt` seconds: writes the command
/// to `cmd` and, if `diag` is not NULL, the diagnostics of the last tick
/// that ran the law; on an error status nothing is written and the state
/// is unchanged.
///
/// # Safety
/// `c` initialised; `x` NULL or N readable values; `cmd` NULL or writable;
/// `diag` NULL or writable.
pub(crate) unsafe fn step<S: Object<N>, const N: usize, W>(
    c: *mut W,
    x: *const S::T,
    dt: S::T,
    cmd: *mut S::Cmd,
    diag: *mut S::Diag,
) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<S, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let x = unsafe { state::read_array_opt::<S::T, N>(x) }.map(SVector::<S::T, N>::from);
    if cmd.is_null() {
        return AUV_E_NULL;
    }
    let Some(obj) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    match fault::tick(obj.sup(), x.as_ref(), dt) {
        Ok((f, d, status)) => {
            if let Some(d) = d {
                obj.record(&d);
            }
            // SAFETY: cmd non-NULL (checked), diag NULL or writable: the
            // caller's contract.
            unsafe {
                state::write_opt(cmd, f.into());
                state::write_opt(diag, obj.diag());
            }
            status
        }
        Err(e) => e,
    }
}

/// Back to the configured initial state (zeroed diagnostics, the held
/// command the safe one).
///
/// # Safety
/// `c` initialised.
pub(crate) unsafe fn reset<S: Object<N>, const N: usize, W>(c: *mut W) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<S, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    let Some(obj) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    obj.sup().reset();
    obj.clear();
    AUV_OK
}

/// Anti-windup: the command the actuators applied for the last tick's
/// `commanded` (the core's `observe_applied`).
///
/// # Safety
/// `c` initialised; `commanded`, `applied` NULL or valid.
pub(crate) unsafe fn observe_applied<S: Object<N>, const N: usize, W>(
    c: *mut W,
    commanded: *const S::Cmd,
    applied: *const S::Cmd,
) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<S, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let (commanded, applied) = match unsafe { (state::read(commanded), state::read(applied)) } {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => return e,
    };
    let Some(obj) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    obj.sup()
        .observe_applied(&commanded.into(), &applied.into());
    AUV_OK
}

/// Bumpless start from the current state `x` (N values) with the actuators
/// holding `applied` (the held command from now on); a non-finite `x` or
/// `applied` is an error and changes nothing.
///
/// # Safety
/// `c` initialised; `x` NULL or N readable values; `applied` NULL or valid.
pub(crate) unsafe fn start_from<S: Object<N>, const N: usize, W>(
    c: *mut W,
    x: *const S::T,
    applied: *const S::Cmd,
) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<S, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let (x, applied) = match unsafe { (state::read_array::<S::T, N>(x), state::read(applied)) } {
        (Ok(a), Ok(b)) => (SVector::<S::T, N>::from(a), b),
        (Err(e), _) | (_, Err(e)) => return e,
    };
    let Some(obj) = s.value.as_mut() else {
        return AUV_E_NOT_CONFIGURED;
    };
    match obj.sup().start_from(&x, applied.into()) {
        Ok(()) => AUV_OK,
        Err(e) => run_status(e),
    }
}

/// The diagnostics of the last tick that ran the law.
///
/// # Safety
/// `c` initialised; `out` NULL or writable.
pub(crate) unsafe fn diagnostics<S: Object<N>, const N: usize, W>(
    c: *const W,
    out: *mut S::Diag,
) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get::<S, _>(c) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    if out.is_null() {
        return AUV_E_NULL;
    }
    let Some(obj) = s.value.as_ref() else {
        return AUV_E_NOT_CONFIGURED;
    };
    // SAFETY: out non-NULL and writable by the caller's contract.
    unsafe { state::write_opt(out, obj.diag()) };
    AUV_OK
}

/// The parameter the last rejected configuration named (NUL-terminated,
/// static storage inside `c`; "" if none or `c` is invalid).
///
/// # Safety
/// `c` NULL or the object's block.
pub(crate) unsafe fn error_field<S: Slot, W>(c: *const W) -> *const c_char {
    // SAFETY: the caller's contract.
    unsafe { state::field::<S, _>(c) }
}
