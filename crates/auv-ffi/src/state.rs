//! Caller-owned state: an opaque, aligned block of `uint64_t` words that
//! holds a [`State`] once `auv_*_init` has written one into it.
//!
//! The first word is a magic number that depends on the object's type, so
//! that a block that was never initialised, or that holds another kind of
//! object, is refused with a status instead of being read as the wrong type.

use crate::{AUV_E_ALIGN, AUV_E_NULL, AUV_E_UNINIT, AUV_OK};
use auv_core::Error;
use core::mem::align_of;

/// Room for the name of a rejected parameter, NUL included.
pub(crate) const FIELD_LEN: usize = 32;

/// Base of the magic number ("auvpath" in ASCII, then a version byte).
const MAGIC: u64 = 0x6175_7670_6174_6801;

/// An object of the API: its type tag and what its block holds.
pub(crate) trait Slot: Sized {
    /// Distinguishes the kinds of object sharing one magic base.
    const TAG: u64;
}

/// The contents of a caller-owned block.
#[repr(C)]
pub(crate) struct State<S> {
    /// [`MAGIC`] ^ `S::TAG` once initialised.
    magic: u64,
    /// The configured object (`None` until the first successful configure).
    pub value: Option<S>,
    /// The parameter named by the last rejected configuration (NUL-terminated).
    pub field: [u8; FIELD_LEN],
}

impl<S: Slot> State<S> {
    /// Record the parameter a configuration error names, as
    /// `prefix` + the core's field name (`"model."` + `"m"`).
    pub fn reject(&mut self, (prefix, e): (&str, Error)) {
        self.field = [0; FIELD_LEN];
        let name = prefix.as_bytes().iter().chain(e.field().as_bytes());
        // The last byte stays NUL.
        for (slot, &b) in self.field[..FIELD_LEN - 1].iter_mut().zip(name) {
            *slot = b;
        }
    }
}

/// Write a fresh, unconfigured [`State`] into the caller's block.
///
/// # Safety
/// `p` is NULL or points to a writable block of at least
/// `size_of::<State<S>>()` bytes that nothing else uses during the call.
pub(crate) unsafe fn init<S: Slot, W>(p: *mut W) -> u32 {
    if p.is_null() {
        return AUV_E_NULL;
    }
    if !(p as usize).is_multiple_of(align_of::<State<S>>()) {
        return AUV_E_ALIGN;
    }
    // SAFETY: p is non-NULL and aligned for State<S> (checked above); the
    // caller guarantees the block is large enough (the public block types are
    // at least size_of::<State<S>>(), asserted at compile time) and not in
    // use; `write` does not read or drop the previous contents.
    unsafe {
        p.cast::<State<S>>().write(State {
            magic: MAGIC ^ S::TAG,
            value: None,
            field: [0; FIELD_LEN],
        })
    };
    AUV_OK
}

/// Check that `p` is a non-NULL, aligned block initialised for `S`.
///
/// # Safety
/// `p` is NULL or points to a readable block of at least 8 bytes.
unsafe fn check<S: Slot, W>(p: *const W) -> u32 {
    if p.is_null() {
        return AUV_E_NULL;
    }
    if !(p as usize).is_multiple_of(align_of::<State<S>>()) {
        return AUV_E_ALIGN;
    }
    // SAFETY: p is non-NULL and 8-byte aligned (State<S> starts with a u64,
    // so its alignment is at least 8), and the caller guarantees 8 readable
    // bytes; every bit pattern is a valid u64.
    let magic = unsafe { p.cast::<u64>().read() };
    if magic != MAGIC ^ S::TAG {
        return AUV_E_UNINIT;
    }
    AUV_OK
}

/// The state in the caller's block, for modification.
///
/// # Safety
/// `p` is NULL or points to a block of the public type for `S` (at least
/// `size_of::<State<S>>()` bytes), not accessed elsewhere while the returned
/// reference lives.
pub(crate) unsafe fn get_mut<'a, S: Slot, W>(p: *mut W) -> Result<&'a mut State<S>, u32> {
    // SAFETY: forwarded from the caller's contract.
    match unsafe { check::<S, W>(p) } {
        AUV_OK => {}
        e => return Err(e),
    }
    // SAFETY: the block is aligned and carries S's magic, which only `init`
    // writes, together with a valid State<S>; later writes go through this
    // function with the same type. Exclusivity is the caller's contract.
    Ok(unsafe { &mut *p.cast::<State<S>>() })
}

/// The state in the caller's block, for reading.
///
/// # Safety
/// As [`get_mut`], with no concurrent modification while the reference lives.
pub(crate) unsafe fn get<'a, S: Slot, W>(p: *const W) -> Result<&'a State<S>, u32> {
    // SAFETY: forwarded from the caller's contract.
    match unsafe { check::<S, W>(p) } {
        AUV_OK => {}
        e => return Err(e),
    }
    // SAFETY: as in `get_mut`; shared access only.
    Ok(unsafe { &*p.cast::<State<S>>() })
}

/// Read a `T` the caller passes by pointer (configurations, commands).
///
/// # Safety
/// `p` is NULL or points to a valid, aligned `T`.
pub(crate) unsafe fn read<T: Copy>(p: *const T) -> Result<T, u32> {
    if p.is_null() {
        return Err(AUV_E_NULL);
    }
    // SAFETY: non-NULL; validity and alignment are the caller's contract
    // (plain-old-data structs of numbers: every bit pattern is valid).
    Ok(unsafe { p.read() })
}

/// Read `N` doubles from a C array (`const double *`).
///
/// # Safety
/// `p` is NULL or points to `N` readable, aligned `T`s.
pub(crate) unsafe fn read_array<T: Copy, const N: usize>(p: *const T) -> Result<[T; N], u32> {
    // SAFETY: [T; N] has the layout and alignment of N consecutive Ts; the
    // caller guarantees N readable elements.
    unsafe { read(p.cast::<[T; N]>()) }
}

/// Write `N` values to a C array (`double *`), which must not be NULL.
///
/// # Safety
/// `p` is non-NULL and points to `N` writable, aligned `T`s.
pub(crate) unsafe fn write_array<T, const N: usize>(p: *mut T, value: [T; N]) {
    // SAFETY: as in `read_array`; non-NULL by the caller's contract.
    unsafe { p.cast::<[T; N]>().write(value) }
}

/// Write a `T` through a caller's pointer; NULL means "not wanted".
///
/// # Safety
/// `p` is NULL or points to writable, aligned memory for a `T`.
pub(crate) unsafe fn write_opt<T>(p: *mut T, value: T) {
    if !p.is_null() {
        // SAFETY: non-NULL; writability and alignment are the caller's
        // contract; T is plain data, nothing to drop.
        unsafe { p.write(value) }
    }
}

/// A configuration error under the key of the part it came from.
pub(crate) type Rejected = (&'static str, Error);

/// Tag the error of one part of a configuration with its key prefix.
pub(crate) fn part<T>(prefix: &'static str, r: Result<T, Error>) -> Result<T, Rejected> {
    r.map_err(|e| (prefix, e))
}

/// A pointer to the NUL-terminated rejected-parameter name of a block ("" if
/// none, or if the block is not a valid `S`).
///
/// # Safety
/// As [`get`].
pub(crate) unsafe fn field<S: Slot, W>(p: *const W) -> *const core::ffi::c_char {
    // SAFETY: forwarded from the caller's contract.
    match unsafe { get::<S, W>(p) } {
        Ok(s) => s.field.as_ptr().cast(),
        Err(_) => c"".as_ptr(),
    }
}
