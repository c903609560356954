//! # auv-ffi: the C API of auv-core
//!
//! For vehicle firmware and software-in-the-loop tests in C: the 2-D dynamic
//! (backstepping, LS07 Prop. 2), robust (LJ08) and line-of-sight (PLOS,
//! ILOS, ALOS; SPEC §12) controllers, the 3-D
//! adaptive fuzzy controller (Z21, practical configuration by default), and
//! the plants they are tested on (Infante, Do & Pan; RK4 with the input held).
//! The header `include/auvpath.h` is generated from this crate by cbindgen
//! (`tests/header.rs` fails when it is stale).
//!
//! ## Conventions (`docs/firmware.md`)
//! * **Caller-owned state.** Every object is an opaque, 8-byte-aligned block
//!   of `uint64_t` words ([`AuvDynamicF64`], …) that the caller allocates
//!   (static, stack or pool): its size is the compile-time constant
//!   `AUV_*_WORDS` × 8, also returned by `auv_*_size()`. Nothing allocates.
//! * **Life cycle.** `auv_*_init` (once, before anything else) →
//!   `auv_*_configure` (validates everything; on a bad parameter it returns
//!   [`AUV_E_CONFIG`], names the parameter in `auv_*_error_field` and keeps
//!   the previous configuration and state) → `auv_*_step` per tick →
//!   `auv_*_reset` (back to the configured initial state) →
//!   `auv_*_diagnostics` (what the last successful tick computed).
//! * **Status codes** are `uint32_t` constants (`AUV_OK`, `AUV_E_*`), not C
//!   enums (ARM GCC's short enums would change the ABI).
//! * **Failures never panic.** A failed step writes no command, leaves the
//!   controller's state as it was, and returns the cause.
//! * **Fault policy.** Each controller is stepped through the core's
//!   `Supervisor`: a NULL or non-finite measurement holds the last command
//!   ([`AUV_HOLD`], states untouched), past the configured `timeout` the
//!   `safe_command` is sent ([`AUV_STALE`]), a valid measurement after a gap
//!   longer than `gap_limit` recovers ([`AUV_RECOVERED`]).
//!
//! Every equation lives in auv-core; this crate converts only.
#![no_std]
#![allow(non_snake_case)] // parameter names follow the papers (X_udot, Iz, …)

// On a hosted target the staticlib links std, which brings the panic handler
// and the unwinding runtime a C program linking it needs. On bare metal
// (`target_os = "none"`) nothing is linked: the handler below hands over to
// the firmware's C side. auv-core has no panic handler of its own.
#[cfg(not(target_os = "none"))]
extern crate std;

/// Bare metal: a panic calls the firmware's `void auv_panic(void)`, which
/// must not return. No code path of the API panics — the images
/// tools/firmware links contain no panic symbol (it checks), because the
/// linker drops this handler when nothing refers to it.
#[cfg(all(target_os = "none", not(test)))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    extern "C" {
        fn auv_panic() -> !;
    }
    // SAFETY: auv_panic takes no arguments and never returns (the C side's
    // contract, docs/firmware.md).
    unsafe { auv_panic() }
}

pub mod config;
pub mod dynamic;
mod fault;
pub mod fuzzy;
pub mod los;
mod object;
pub mod plant;
pub mod robust;
mod state;

pub use config::*;
pub use dynamic::*;
pub use fuzzy::*;
pub use los::*;
pub use plant::*;
pub use robust::*;

use auv_core::{Real, RunError};

/// The precisions of the API, `f32` and `f64`: the core's scalar and a bit
/// that tells apart the state blocks of the two (their magic numbers).
pub trait Prec: Real {
    /// Or-ed into an object's type tag.
    const TAG: u64;
}
impl Prec for f64 {
    const TAG: u64 = 0;
}
impl Prec for f32 {
    const TAG: u64 = 0x100;
}

/// Success.
pub const AUV_OK: u32 = 0;
/// A required pointer argument is NULL.
pub const AUV_E_NULL: u32 = 1;
/// The state storage is not 8-byte aligned.
pub const AUV_E_ALIGN: u32 = 2;
/// The state storage was not initialised by its `auv_*_init`.
pub const AUV_E_UNINIT: u32 = 3;
/// `auv_*_step` or `auv_*_reset` before a successful `auv_*_configure`.
pub const AUV_E_NOT_CONFIGURED: u32 = 4;
/// A configuration parameter was rejected (named by `auv_*_error_field`);
/// the previous configuration and state are kept.
pub const AUV_E_CONFIG: u32 = 5;
/// The time step is not a finite positive number (or `substeps` is 0).
pub const AUV_E_TIME_STEP: u32 = 6;
/// The measurement (or the integrated plant state) holds a NaN or infinity.
pub const AUV_E_NON_FINITE_STATE: u32 = 7;
/// The law produced a non-finite command or internal state.
pub const AUV_E_NON_FINITE_COMMAND: u32 = 8;
/// An adaptive estimate went non-finite.
pub const AUV_E_NON_FINITE_ESTIMATE: u32 = 9;
/// The total speed is too low for the 2-D laws (β, ψ undefined at v_t = 0).
pub const AUV_E_SPEED_TOO_LOW: u32 = 10;
/// The denominator of the solved yaw law vanished.
pub const AUV_E_SINGULAR: u32 = 11;
/// |P′| vanished at the virtual target (the path is not regular there).
pub const AUV_E_PATH_NOT_REGULAR: u32 = 12;
/// The pitch angle reached the configured limit (3-D).
pub const AUV_E_PITCH_LIMIT: u32 = 13;
/// A run-time failure this version of the API does not name.
pub const AUV_E_OTHER: u32 = 14;

/// The status code of a run-time failure of the core.
pub(crate) fn run_status(e: RunError) -> u32 {
    match e {
        RunError::NonFiniteState => AUV_E_NON_FINITE_STATE,
        RunError::InvalidTimeStep { .. } => AUV_E_TIME_STEP,
        RunError::NonFiniteCommand => AUV_E_NON_FINITE_COMMAND,
        RunError::NonFiniteEstimate => AUV_E_NON_FINITE_ESTIMATE,
        RunError::SpeedTooLow { .. } => AUV_E_SPEED_TOO_LOW,
        RunError::SingularDenominator { .. } => AUV_E_SINGULAR,
        RunError::PathNotRegular { .. } => AUV_E_PATH_NOT_REGULAR,
        RunError::PitchLimit { .. } => AUV_E_PITCH_LIMIT,
        _ => AUV_E_OTHER,
    }
}

/// Bit set in the status of a tick that wrote a command other than the law's
/// ordinary one ([`AUV_HOLD`], [`AUV_STALE`], [`AUV_RECOVERED`]): a step wrote
/// a command iff it returned [`AUV_OK`] or a status with this bit.
pub const AUV_TICK_FLAG: u32 = 0x100;
/// The measurement was missing (NULL) or non-finite: the last command is
/// held and the controller's states are untouched.
pub const AUV_HOLD: u32 = AUV_TICK_FLAG | 1;
/// No valid measurement for longer than the configured `timeout`: the
/// configured `safe_command`; states untouched.
pub const AUV_STALE: u32 = AUV_TICK_FLAG | 2;
/// A valid measurement after a gap longer than `gap_limit`: the controller
/// recovered (integrators reset, virtual target re-initialised from the
/// position), then the law's command.
pub const AUV_RECOVERED: u32 = AUV_TICK_FLAG | 3;

/// A NUL-terminated, static, human-readable name of a status code
/// ("ok", "null pointer", …; "unknown status" for other values).
#[no_mangle]
pub extern "C" fn auv_status_name(status: u32) -> *const core::ffi::c_char {
    let s: &'static core::ffi::CStr = match status {
        AUV_OK => c"ok",
        AUV_E_NULL => c"null pointer",
        AUV_E_ALIGN => c"state storage not 8-byte aligned",
        AUV_E_UNINIT => c"state storage not initialised (auv_*_init)",
        AUV_E_NOT_CONFIGURED => c"not configured",
        AUV_E_CONFIG => c"configuration parameter rejected",
        AUV_E_TIME_STEP => c"time step not finite positive (or substeps = 0)",
        AUV_E_NON_FINITE_STATE => c"non-finite state",
        AUV_E_NON_FINITE_COMMAND => c"non-finite command",
        AUV_E_NON_FINITE_ESTIMATE => c"non-finite adaptive estimate",
        AUV_E_SPEED_TOO_LOW => c"total speed too low",
        AUV_E_SINGULAR => c"singular yaw-law denominator",
        AUV_E_PATH_NOT_REGULAR => c"path not regular at the virtual target",
        AUV_E_PITCH_LIMIT => c"pitch beyond limit",
        AUV_E_OTHER => c"run-time failure",
        AUV_HOLD => c"hold (measurement missing or non-finite)",
        AUV_STALE => c"stale (safe command after the timeout)",
        AUV_RECOVERED => c"recovered after a measurement gap",
        _ => c"unknown status",
    };
    s.as_ptr()
}

/// Sizes of the Rust objects behind the opaque blocks (for the size tests).
#[doc(hidden)]
pub fn object_sizes() -> [(&'static str, usize, usize); 12] {
    use core::mem::size_of;
    use state::State;
    [
        (
            "dynamic f64",
            size_of::<State<dynamic::DynamicSlot<f64>>>(),
            size_of::<AuvDynamicF64>(),
        ),
        (
            "dynamic f32",
            size_of::<State<dynamic::DynamicSlot<f32>>>(),
            size_of::<AuvDynamicF32>(),
        ),
        (
            "robust f64",
            size_of::<State<robust::RobustSlot<f64>>>(),
            size_of::<AuvRobustF64>(),
        ),
        (
            "robust f32",
            size_of::<State<robust::RobustSlot<f32>>>(),
            size_of::<AuvRobustF32>(),
        ),
        (
            "fuzzy f64",
            size_of::<State<fuzzy::FuzzySlot<f64>>>(),
            size_of::<AuvFuzzyF64>(),
        ),
        (
            "fuzzy f32",
            size_of::<State<fuzzy::FuzzySlot<f32>>>(),
            size_of::<AuvFuzzyF32>(),
        ),
        (
            "los f64",
            size_of::<State<los::LosSlot<f64>>>(),
            size_of::<AuvLosF64>(),
        ),
        (
            "los f32",
            size_of::<State<los::LosSlot<f32>>>(),
            size_of::<AuvLosF32>(),
        ),
        (
            "infante f64",
            size_of::<State<plant::InfanteSlot<f64>>>(),
            size_of::<AuvInfanteF64>(),
        ),
        (
            "infante f32",
            size_of::<State<plant::InfanteSlot<f32>>>(),
            size_of::<AuvInfanteF32>(),
        ),
        (
            "do_pan f64",
            size_of::<State<plant::DoPanSlot<f64>>>(),
            size_of::<AuvDoPanF64>(),
        ),
        (
            "do_pan f32",
            size_of::<State<plant::DoPanSlot<f32>>>(),
            size_of::<AuvDoPanF32>(),
        ),
    ]
}
