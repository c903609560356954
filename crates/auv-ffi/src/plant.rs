//! The plants, for software-in-the-loop tests: one control period of RK4
//! with the command held (the core's `Plant::step`).

use crate::config::{
    AuvDoPanParams, AuvForces2, AuvForces2F32, AuvForces2F64, AuvForces3, AuvForces3F32,
    AuvForces3F64, AuvInfanteParams, AuvInfanteParamsF32, AuvInfanteParamsF64,
};
use crate::state::{self, part, Rejected, Slot};
use crate::{
    Prec, AUV_E_CONFIG, AUV_E_NON_FINITE_STATE, AUV_E_NOT_CONFIGURED, AUV_E_NULL, AUV_E_TIME_STEP,
    AUV_OK,
};
use auv_core::model::{
    Disturbance, DoPan, DoPanParams, DoPanPlant, Forces2, Forces3, Infante, InfanteParams, Plant,
};
use auv_core::{Error, Real};
use core::ffi::c_char;
use core::mem::{align_of, size_of};
use nalgebra::SVector;

/// Words of [`AuvInfanteF64`].
pub const AUV_INFANTE_F64_WORDS: usize = 32;

/// Caller-owned storage of the Infante plant (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvInfanteF64 {
    /// Opaque.
    pub opaque: [u64; AUV_INFANTE_F64_WORDS],
}

/// Words of [`AuvInfanteF32`].
pub const AUV_INFANTE_F32_WORDS: usize = 16;

/// Caller-owned storage of the f32 Infante plant (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvInfanteF32 {
    /// Opaque.
    pub opaque: [u64; AUV_INFANTE_F32_WORDS],
}

pub(crate) struct InfanteSlot<T: Prec>(Infante<T>);
impl<T: Prec> Slot for InfanteSlot<T> {
    const TAG: u64 = 0x21 | T::TAG;
}
const _: () = assert!(size_of::<state::State<InfanteSlot<f64>>>() <= size_of::<AuvInfanteF64>());
const _: () = assert!(align_of::<state::State<InfanteSlot<f64>>>() <= align_of::<AuvInfanteF64>());
const _: () = assert!(size_of::<state::State<InfanteSlot<f32>>>() <= size_of::<AuvInfanteF32>());
const _: () = assert!(align_of::<state::State<InfanteSlot<f32>>>() <= align_of::<AuvInfanteF32>());

/// `disturbance`: none.
pub const AUV_DISTURBANCE_NONE: u32 = 0;
/// `disturbance`: Z21 eq. 42 without the sudden part.
pub const AUV_DISTURBANCE_Z21: u32 = 1;
/// `disturbance`: Z21 eq. 42 with the sudden part on 100–105 s.
pub const AUV_DISTURBANCE_Z21_SUDDEN: u32 = 2;
/// `disturbance`: a constant ocean current `current` (inertial NED, m/s).
pub const AUV_DISTURBANCE_CURRENT: u32 = 3;

/// Configuration of the Do & Pan plant.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AuvDoPanConfig<T: Real> {
    /// The vehicle.
    pub params: AuvDoPanParams<T>,
    /// The current (m/s) with `AUV_DISTURBANCE_CURRENT`.
    pub current: [T; 3],
    /// `AUV_DISTURBANCE_*`.
    pub disturbance: u32,
    /// Reserved, 0.
    pub reserved: u32,
}

/// Words of [`AuvDoPanF64`].
pub const AUV_DO_PAN_F64_WORDS: usize = 40;

/// Caller-owned storage of the Do & Pan plant (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvDoPanF64 {
    /// Opaque.
    pub opaque: [u64; AUV_DO_PAN_F64_WORDS],
}

/// Words of [`AuvDoPanF32`] (room for the host build's disturbance, whose
/// `alloc` variants include the sampled current).
pub const AUV_DO_PAN_F32_WORDS: usize = 26;

/// Caller-owned storage of the f32 Do & Pan plant (opaque; 8-byte aligned).
#[repr(C)]
pub struct AuvDoPanF32 {
    /// Opaque.
    pub opaque: [u64; AUV_DO_PAN_F32_WORDS],
}

pub(crate) struct DoPanSlot<T: Prec>(DoPanPlant<T>);
impl<T: Prec> Slot for DoPanSlot<T> {
    const TAG: u64 = 0x22 | T::TAG;
}
const _: () = assert!(size_of::<state::State<DoPanSlot<f64>>>() <= size_of::<AuvDoPanF64>());
const _: () = assert!(align_of::<state::State<DoPanSlot<f64>>>() <= align_of::<AuvDoPanF64>());
const _: () = assert!(size_of::<state::State<DoPanSlot<f32>>>() <= size_of::<AuvDoPanF32>());
const _: () = assert!(align_of::<state::State<DoPanSlot<f32>>>() <= align_of::<AuvDoPanF32>());

/// The Infante preset (PARAMETERS.md).
///
/// # Safety
/// `out` NULL or writable.
pub(crate) unsafe fn infante_default_params<T: Prec>(out: *mut AuvInfanteParams<T>) -> u32 {
    if out.is_null() {
        return AUV_E_NULL;
    }
    // SAFETY: out non-NULL and writable by the caller's contract.
    unsafe { state::write_opt(out, InfanteParams::INFANTE.cast::<T>().into()) };
    AUV_OK
}

/// Initialise the storage: an unconfigured plant.
///
/// # Safety
/// `p` NULL or an `AuvInfanteF64` not used elsewhere during the call.
pub(crate) unsafe fn infante_init<T: Prec, W>(p: *mut W) -> u32 {
    // SAFETY: the caller's contract; AuvInfanteF64 holds a State<InfanteSlot>.
    unsafe { state::init::<InfanteSlot<T>, _>(p) }
}

/// Configure the plant (validated; on `AUV_E_CONFIG` the previous one is kept).
///
/// # Safety
/// `p` initialised; `params` NULL or valid.
pub(crate) unsafe fn infante_configure<T: Prec, W>(
    p: *mut W,
    params: *const AuvInfanteParams<T>,
) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<InfanteSlot<T>, _>(p) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let params = match unsafe { state::read(params) } {
        Ok(v) => v,
        Err(e) => return e,
    };
    match Infante::new(params.into()) {
        Ok(m) => {
            s.value = Some(InfanteSlot(m));
            s.field = [0; state::FIELD_LEN];
            AUV_OK
        }
        Err(e) => {
            s.reject(("", e));
            AUV_E_CONFIG
        }
    }
}

fn check_period<T: Real>(dt: T, substeps: u32) -> Result<(), u32> {
    if dt > T::c(0.0) && dt.is_finite() && substeps > 0 {
        Ok(())
    } else {
        Err(AUV_E_TIME_STEP)
    }
}

/// Integrate `x` = [x, y, ψ, u, v, r] in place over `dt` with `cmd` held
/// (`substeps` RK4 steps). A non-finite result leaves `x` unchanged and
/// returns `AUV_E_NON_FINITE_STATE`.
///
/// # Safety
/// `p` initialised; `x` NULL or 6 writable doubles; `cmd` NULL or valid.
pub(crate) unsafe fn infante_step<T: Prec, W>(
    p: *const W,
    x: *mut T,
    cmd: *const AuvForces2<T>,
    dt: T,
    substeps: u32,
) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get::<InfanteSlot<T>, _>(p) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let (x0, cmd) = match unsafe { (state::read_array::<T, 6>(x), state::read(cmd)) } {
        (Ok(x0), Ok(c)) => (x0, Forces2::from(c)),
        (Err(e), _) | (_, Err(e)) => return e,
    };
    let Some(InfanteSlot(plant)) = s.value.as_ref() else {
        return AUV_E_NOT_CONFIGURED;
    };
    if let Err(e) = check_period(dt, substeps) {
        return e;
    }
    let next = plant.step(T::c(0.0), &SVector::from(x0), &cmd, dt, substeps);
    if !next.iter().all(|v| v.is_finite()) {
        return AUV_E_NON_FINITE_STATE;
    }
    // SAFETY: x non-NULL (read above) and writable by the caller's contract.
    unsafe { state::write_array::<T, 6>(x, next.into()) };
    AUV_OK
}

/// The Do & Pan preset under the Z21 disturbance without its sudden part.
///
/// # Safety
/// `out` NULL or writable.
pub(crate) unsafe fn do_pan_default_config<T: Prec>(out: *mut AuvDoPanConfig<T>) -> u32 {
    if out.is_null() {
        return AUV_E_NULL;
    }
    let cfg = AuvDoPanConfig {
        params: DoPanParams::DO_PAN.cast::<T>().into(),
        current: [T::c(0.0); 3],
        disturbance: AUV_DISTURBANCE_Z21,
        reserved: 0,
    };
    // SAFETY: out non-NULL and writable by the caller's contract.
    unsafe { state::write_opt(out, cfg) };
    AUV_OK
}

/// Initialise the storage: an unconfigured plant.
///
/// # Safety
/// `p` NULL or an `AuvDoPanF64` not used elsewhere during the call.
pub(crate) unsafe fn do_pan_init<T: Prec, W>(p: *mut W) -> u32 {
    // SAFETY: the caller's contract; AuvDoPanF64 holds a State<DoPanSlot>.
    unsafe { state::init::<DoPanSlot<T>, _>(p) }
}

impl<T: Prec> AuvDoPanConfig<T> {
    fn build(&self) -> Result<DoPanPlant<T>, Rejected> {
        let vehicle = part("params.", DoPan::new(self.params.into()))?;
        let disturbance = match self.disturbance {
            AUV_DISTURBANCE_NONE => Disturbance::None,
            AUV_DISTURBANCE_Z21 => Disturbance::Z21 { sudden: false },
            AUV_DISTURBANCE_Z21_SUDDEN => Disturbance::Z21 { sudden: true },
            AUV_DISTURBANCE_CURRENT => Disturbance::Current {
                velocity: self.current,
            },
            v => {
                return Err((
                    "",
                    Error::OutOfRange {
                        field: "disturbance",
                        value: crate::config::u32_to_f64(v),
                        allowed: "one of the AUV_DISTURBANCE_* constants",
                    },
                ))
            }
        };
        part("", DoPanPlant::new(vehicle, disturbance))
    }
}

/// Configure the plant (validated; on `AUV_E_CONFIG` the previous one is kept).
///
/// # Safety
/// `p` initialised; `cfg` NULL or valid.
pub(crate) unsafe fn do_pan_configure<T: Prec, W>(p: *mut W, cfg: *const AuvDoPanConfig<T>) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get_mut::<DoPanSlot<T>, _>(p) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let cfg = match unsafe { state::read(cfg) } {
        Ok(v) => v,
        Err(e) => return e,
    };
    match cfg.build() {
        Ok(plant) => {
            s.value = Some(DoPanSlot(plant));
            s.field = [0; state::FIELD_LEN];
            AUV_OK
        }
        Err(e) => {
            s.reject(e);
            AUV_E_CONFIG
        }
    }
}

/// The velocity through the water at time `t` and state `x` (10 values):
/// ν_r = ν − R_IBᵀV_c in body axes under `AUV_DISTURBANCE_CURRENT`, the
/// state's (u, v, w) otherwise; written to `nu_r` (3 values).
///
/// # Safety
/// `p` NULL or initialised; `x` NULL or 10 readable values; `nu_r` NULL or 3 writable values.
pub(crate) unsafe fn do_pan_water_velocity<T: Prec, W>(
    p: *const W,
    t: T,
    x: *const T,
    nu_r: *mut T,
) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get::<DoPanSlot<T>, _>(p) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let x = match unsafe { state::read_array::<T, 10>(x) } {
        Ok(x) => SVector::<T, 10>::from(x),
        Err(e) => return e,
    };
    if nu_r.is_null() {
        return AUV_E_NULL;
    }
    let Some(DoPanSlot(plant)) = s.value.as_ref() else {
        return AUV_E_NOT_CONFIGURED;
    };
    if !(t.is_finite() && x.iter().all(|v| v.is_finite())) {
        return AUV_E_NON_FINITE_STATE;
    }
    // SAFETY: nu_r non-NULL (checked) and, by the caller's contract, writable.
    unsafe { state::write_array::<T, 3>(nu_r, plant.velocity_through_water(t, &x)) };
    AUV_OK
}

/// Integrate `x` = [x, y, z, θ, ψ, u, v, w, q, r] in place from time `t`
/// over `dt` with the commanded `cmd` held (saturated by the plant;
/// `substeps` RK4 steps); the applied forces go to `applied` if not NULL.
/// A non-finite result leaves `x` unchanged and returns `AUV_E_NON_FINITE_STATE`.
///
/// # Safety
/// `p` initialised; `x` NULL or 10 writable doubles; `cmd` NULL or valid;
/// `applied` NULL or writable.
pub(crate) unsafe fn do_pan_step<T: Prec, W>(
    p: *const W,
    t: T,
    x: *mut T,
    cmd: *const AuvForces3<T>,
    dt: T,
    substeps: u32,
    applied: *mut AuvForces3<T>,
) -> u32 {
    // SAFETY: the caller's contract.
    let s = match unsafe { state::get::<DoPanSlot<T>, _>(p) } {
        Ok(s) => s,
        Err(e) => return e,
    };
    // SAFETY: the caller's contract.
    let (x0, cmd) = match unsafe { (state::read_array::<T, 10>(x), state::read(cmd)) } {
        (Ok(x0), Ok(c)) => (x0, Forces3::from(c)),
        (Err(e), _) | (_, Err(e)) => return e,
    };
    let Some(DoPanSlot(plant)) = s.value.as_ref() else {
        return AUV_E_NOT_CONFIGURED;
    };
    if let Err(e) = check_period(dt, substeps) {
        return e;
    }
    if !t.is_finite() {
        return AUV_E_TIME_STEP;
    }
    let next = plant.step(t, &SVector::from(x0), &cmd, dt, substeps);
    if !next.iter().all(|v| v.is_finite()) {
        return AUV_E_NON_FINITE_STATE;
    }
    // SAFETY: x non-NULL (read above) and writable, applied NULL or
    // writable: the caller's contract.
    unsafe {
        state::write_array::<T, 10>(x, next.into());
        state::write_opt(applied, plant.applied(&cmd).into());
    }
    AUV_OK
}

/// The parameter the last rejected plant configuration named ("" if none).
///
/// # Safety
/// `p` NULL or an `AuvInfanteF64`.
pub(crate) unsafe fn infante_error_field<T: Prec, W>(p: *const W) -> *const c_char {
    // SAFETY: the caller's contract.
    unsafe { state::field::<InfanteSlot<T>, _>(p) }
}

/// The parameter the last rejected plant configuration named ("" if none).
///
/// # Safety
/// `p` NULL or an `AuvDoPanF64`.
pub(crate) unsafe fn do_pan_error_field<T: Prec, W>(p: *const W) -> *const c_char {
    // SAFETY: the caller's contract.
    unsafe { state::field::<DoPanSlot<T>, _>(p) }
}

// ---- the extern "C" functions, f64 and f32 ----

/// Size in bytes of [`AuvInfanteF64`].
#[no_mangle]
pub extern "C" fn auv_infante_f64_size() -> usize {
    size_of::<AuvInfanteF64>()
}

/// Size in bytes of [`AuvInfanteF32`].
#[no_mangle]
pub extern "C" fn auv_infante_f32_size() -> usize {
    size_of::<AuvInfanteF32>()
}

/// The Infante preset (PARAMETERS.md).
///
/// # Safety
/// `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_infante_f64_default_params(out: *mut AuvInfanteParamsF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { infante_default_params::<f64>(out) }
}

/// [`auv_infante_f64_default_params`] in `f32`.
///
/// # Safety
/// As [`auv_infante_f64_default_params`].
#[no_mangle]
pub unsafe extern "C" fn auv_infante_f32_default_params(out: *mut AuvInfanteParamsF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { infante_default_params::<f32>(out) }
}

/// Initialise the storage: an unconfigured plant.
///
/// # Safety
/// `p` NULL or an `AuvInfanteF64` not used elsewhere during the call.
#[no_mangle]
pub unsafe extern "C" fn auv_infante_f64_init(p: *mut AuvInfanteF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { infante_init::<f64, _>(p) }
}

/// [`auv_infante_f64_init`] in `f32`.
///
/// # Safety
/// As [`auv_infante_f64_init`].
#[no_mangle]
pub unsafe extern "C" fn auv_infante_f32_init(p: *mut AuvInfanteF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { infante_init::<f32, _>(p) }
}

/// Configure the plant (validated; on `AUV_E_CONFIG` the previous one is kept).
///
/// # Safety
/// `p` initialised; `params` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_infante_f64_configure(
    p: *mut AuvInfanteF64,
    params: *const AuvInfanteParamsF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { infante_configure::<f64, _>(p, params) }
}

/// [`auv_infante_f64_configure`] in `f32`.
///
/// # Safety
/// As [`auv_infante_f64_configure`].
#[no_mangle]
pub unsafe extern "C" fn auv_infante_f32_configure(
    p: *mut AuvInfanteF32,
    params: *const AuvInfanteParamsF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { infante_configure::<f32, _>(p, params) }
}

/// Integrate `x` = [x, y, ψ, u, v, r] in place over `dt` with `cmd` held
/// (`substeps` RK4 steps). A non-finite result leaves `x` unchanged and
/// returns `AUV_E_NON_FINITE_STATE`.
///
/// # Safety
/// `p` initialised; `x` NULL or 6 writable doubles; `cmd` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_infante_f64_step(
    p: *const AuvInfanteF64,
    x: *mut f64,
    cmd: *const AuvForces2F64,
    dt: f64,
    substeps: u32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { infante_step::<f64, _>(p, x, cmd, dt, substeps) }
}

/// [`auv_infante_f64_step`] in `f32`.
///
/// # Safety
/// As [`auv_infante_f64_step`].
#[no_mangle]
pub unsafe extern "C" fn auv_infante_f32_step(
    p: *const AuvInfanteF32,
    x: *mut f32,
    cmd: *const AuvForces2F32,
    dt: f32,
    substeps: u32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { infante_step::<f32, _>(p, x, cmd, dt, substeps) }
}

/// Size in bytes of [`AuvDoPanF64`].
#[no_mangle]
pub extern "C" fn auv_do_pan_f64_size() -> usize {
    size_of::<AuvDoPanF64>()
}

/// Size in bytes of [`AuvDoPanF32`].
#[no_mangle]
pub extern "C" fn auv_do_pan_f32_size() -> usize {
    size_of::<AuvDoPanF32>()
}

/// The Do & Pan preset under the Z21 disturbance without its sudden part.
///
/// # Safety
/// `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f64_default_config(out: *mut AuvDoPanConfigF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_default_config::<f64>(out) }
}

/// [`auv_do_pan_f64_default_config`] in `f32`.
///
/// # Safety
/// As [`auv_do_pan_f64_default_config`].
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f32_default_config(out: *mut AuvDoPanConfigF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_default_config::<f32>(out) }
}

/// Initialise the storage: an unconfigured plant.
///
/// # Safety
/// `p` NULL or an `AuvDoPanF64` not used elsewhere during the call.
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f64_init(p: *mut AuvDoPanF64) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_init::<f64, _>(p) }
}

/// [`auv_do_pan_f64_init`] in `f32`.
///
/// # Safety
/// As [`auv_do_pan_f64_init`].
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f32_init(p: *mut AuvDoPanF32) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_init::<f32, _>(p) }
}

/// Configure the plant (validated; on `AUV_E_CONFIG` the previous one is kept).
///
/// # Safety
/// `p` initialised; `cfg` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f64_configure(
    p: *mut AuvDoPanF64,
    cfg: *const AuvDoPanConfigF64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_configure::<f64, _>(p, cfg) }
}

/// [`auv_do_pan_f64_configure`] in `f32`.
///
/// # Safety
/// As [`auv_do_pan_f64_configure`].
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f32_configure(
    p: *mut AuvDoPanF32,
    cfg: *const AuvDoPanConfigF32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_configure::<f32, _>(p, cfg) }
}

/// Integrate `x` = [x, y, z, θ, ψ, u, v, w, q, r] in place from time `t`
/// over `dt` with the commanded `cmd` held (saturated by the plant;
/// `substeps` RK4 steps); the applied forces go to `applied` if not NULL.
/// A non-finite result leaves `x` unchanged and returns `AUV_E_NON_FINITE_STATE`.
///
/// # Safety
/// `p` initialised; `x` NULL or 10 writable doubles; `cmd` NULL or valid;
/// `applied` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f64_step(
    p: *const AuvDoPanF64,
    t: f64,
    x: *mut f64,
    cmd: *const AuvForces3F64,
    dt: f64,
    substeps: u32,
    applied: *mut AuvForces3F64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_step::<f64, _>(p, t, x, cmd, dt, substeps, applied) }
}

/// [`auv_do_pan_f64_step`] in `f32`.
///
/// # Safety
/// As [`auv_do_pan_f64_step`].
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f32_step(
    p: *const AuvDoPanF32,
    t: f32,
    x: *mut f32,
    cmd: *const AuvForces3F32,
    dt: f32,
    substeps: u32,
    applied: *mut AuvForces3F32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_step::<f32, _>(p, t, x, cmd, dt, substeps, applied) }
}

/// The velocity through the water (u_r, v_r, w_r) of the plant at time `t`
/// and state `x` (10 doubles) into `nu_r` (3 doubles): the value to hand a
/// controller's `observe_water_velocity` in simulation.
///
/// # Safety
/// `p` initialised; `x` NULL or 10 readable doubles; `nu_r` NULL or 3 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f64_water_velocity(
    p: *const AuvDoPanF64,
    t: f64,
    x: *const f64,
    nu_r: *mut f64,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_water_velocity::<f64, _>(p, t, x, nu_r) }
}

/// [`auv_do_pan_f64_water_velocity`] in `f32`.
///
/// # Safety
/// As [`auv_do_pan_f64_water_velocity`].
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f32_water_velocity(
    p: *const AuvDoPanF32,
    t: f32,
    x: *const f32,
    nu_r: *mut f32,
) -> u32 {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_water_velocity::<f32, _>(p, t, x, nu_r) }
}

/// The parameter the last rejected plant configuration named ("" if none).
///
/// # Safety
/// `p` NULL or an `AuvInfanteF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_infante_f64_error_field(p: *const AuvInfanteF64) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { infante_error_field::<f64, _>(p) }
}

/// [`auv_infante_f64_error_field`] in `f32`.
///
/// # Safety
/// As [`auv_infante_f64_error_field`].
#[no_mangle]
pub unsafe extern "C" fn auv_infante_f32_error_field(p: *const AuvInfanteF32) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { infante_error_field::<f32, _>(p) }
}

/// The parameter the last rejected plant configuration named ("" if none).
///
/// # Safety
/// `p` NULL or an `AuvDoPanF64`.
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f64_error_field(p: *const AuvDoPanF64) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_error_field::<f64, _>(p) }
}

/// [`auv_do_pan_f64_error_field`] in `f32`.
///
/// # Safety
/// As [`auv_do_pan_f64_error_field`].
#[no_mangle]
pub unsafe extern "C" fn auv_do_pan_f32_error_field(p: *const AuvDoPanF32) -> *const c_char {
    // SAFETY: the caller's contract, which is the internal function's.
    unsafe { do_pan_error_field::<f32, _>(p) }
}

/// `AuvDoPanConfig` in f64.
pub type AuvDoPanConfigF64 = AuvDoPanConfig<f64>;
/// `AuvDoPanConfig` in f32.
pub type AuvDoPanConfigF32 = AuvDoPanConfig<f32>;
