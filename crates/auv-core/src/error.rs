//! Typed errors: configuration errors at construction ([`Error`]) and run-time
//! failures of a control tick or a simulation ([`RunError`]).
//!
//! Construction validates everything once; afterwards the step path never
//! panics and reports trouble as a [`RunError`] the caller can test.

use crate::Real;
use core::fmt;

/// A parameter or configuration rejected at construction.
///
/// `field` is the parameter's public name (the scenario key, e.g. `"k1"`,
/// `"psi_a"`, `"radius"`); `allowed` states the accepted range in words.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A number is NaN or infinite.
    NotFinite { field: &'static str },
    /// A number is outside its allowed range.
    OutOfRange {
        field: &'static str,
        value: f64,
        allowed: &'static str,
    },
    /// A path that is not a regular curve (zero length, repeated waypoints,
    /// P′ = 0, …). `index` names the offending waypoint or coefficient when
    /// there is one.
    DegeneratePath {
        field: &'static str,
        reason: &'static str,
        index: Option<usize>,
    },
    /// A list with too few or too many entries.
    BadLength {
        field: &'static str,
        len: usize,
        allowed: &'static str,
    },
}

impl Error {
    /// The public name of the offending parameter.
    pub fn field(&self) -> &'static str {
        match *self {
            Error::NotFinite { field }
            | Error::OutOfRange { field, .. }
            | Error::DegeneratePath { field, .. }
            | Error::BadLength { field, .. } => field,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::NotFinite { field } => write!(f, "{field}: must be a finite number"),
            Error::OutOfRange {
                field,
                value,
                allowed,
            } => write!(f, "{field} = {value}: out of range, allowed {allowed}"),
            Error::DegeneratePath {
                field,
                reason,
                index: Some(i),
            } => write!(f, "{field}: degenerate path at index {i}: {reason}"),
            Error::DegeneratePath {
                field,
                reason,
                index: None,
            } => write!(f, "{field}: degenerate path: {reason}"),
            Error::BadLength {
                field,
                len,
                allowed,
            } => write!(f, "{field}: has {len} entries, allowed {allowed}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for Error {}

/// Why a control tick or a simulation could not go on.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum RunError {
    /// The measurement (or the integrated state) holds a NaN or infinity.
    NonFiniteState,
    /// The control period given to a tick is not a finite positive number.
    InvalidTimeStep { dt: f64 },
    /// The controller produced a non-finite command or internal state.
    NonFiniteCommand,
    /// An adaptive estimate (p̂, d̂, …) went non-finite.
    NonFiniteEstimate,
    /// The total speed v_t = √(u² + v²) fell below the controller's minimum:
    /// the sideslip β and the path-angle error ψ are undefined at v_t = 0.
    SpeedTooLow { vt: f64 },
    /// The denominator 1 − q3 cos²β (or 1 − q̂3 g3) of the solved yaw law
    /// vanished or changed sign.
    SingularDenominator { value: f64 },
    /// |P′(μ)| vanished at the virtual target: the path is not regular there.
    PathNotRegular { mu: f64 },
    /// The pitch angle reached the limit where the Euler kinematics are
    /// singular (3-D models).
    PitchLimit { theta: f64 },
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            RunError::NonFiniteState => write!(f, "non-finite state"),
            RunError::InvalidTimeStep { dt } => {
                write!(f, "time step dt = {dt} is not a finite positive number")
            }
            RunError::NonFiniteCommand => write!(f, "non-finite command or controller state"),
            RunError::NonFiniteEstimate => write!(f, "an adaptive estimate went non-finite"),
            RunError::SpeedTooLow { vt } => write!(f, "total speed v_t = {vt:e} m/s too low"),
            RunError::SingularDenominator { value } => {
                write!(f, "denominator 1 - q3 cos^2(beta) = {value:e} not positive")
            }
            RunError::PathNotRegular { mu } => {
                write!(f, "path not regular (|P'| = 0) at mu = {mu}")
            }
            RunError::PitchLimit { theta } => write!(f, "pitch beyond limit (theta = {theta} rad)"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for RunError {}

/// Check that `value` is finite.
pub(crate) fn finite<T: Real>(field: &'static str, value: T) -> Result<T, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::NotFinite { field })
    }
}

/// Check that `value` is finite and strictly positive.
pub(crate) fn positive<T: Real>(field: &'static str, value: T) -> Result<T, Error> {
    finite(field, value)?;
    if value > T::zero() {
        Ok(value)
    } else {
        Err(Error::OutOfRange {
            field,
            value: value.to_f64(),
            allowed: "(0, inf)",
        })
    }
}

/// Check that `value` is finite and ≥ 0.
pub(crate) fn non_negative<T: Real>(field: &'static str, value: T) -> Result<T, Error> {
    finite(field, value)?;
    if value >= T::zero() {
        Ok(value)
    } else {
        Err(Error::OutOfRange {
            field,
            value: value.to_f64(),
            allowed: "[0, inf)",
        })
    }
}
