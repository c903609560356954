//! The fault policy of every controller: what a tick does with a missing or
//! non-finite measurement, a stale sensor, a jittery or invalid time step, a
//! long gap, a reset or a switch of controllers in flight.
//!
//! [`Supervisor`] wraps any [`Controller`] (2-D or 3-D) and applies one policy
//! ([`FaultPolicy`]); it needs no simulator and no allocation, so firmware and
//! the C API use it as it is. Per tick, with `dt` the actual time since the
//! previous tick (jitter allowed) and `x` the measurement or `None`:
//!
//! | condition | command | status | internal states |
//! |---|---|---|---|
//! | `dt` ≤ 0 or non-finite | — | error [`RunError::InvalidTimeStep`] | untouched |
//! | `x` missing or non-finite, missing for ≤ `timeout` | the last command | [`Status::Hold`] | untouched |
//! | `x` missing or non-finite for > `timeout` | `safe_command` | [`Status::Stale`] | untouched |
//! | `x` valid after a gap > `gap_limit` | the law's | [`Status::Recovered`] | [`Controller::recover`] first (integrators reset, virtual target re-initialised from the position) |
//! | `x` valid otherwise | the law's | [`Status::Ok`] | advanced by the gap |
//!
//! The gap is the time since the last valid measurement: the `dt` of the
//! ticks without one plus the `dt` of this tick (so one tick with a `dt`
//! beyond `gap_limit` also counts). On a valid tick the controller's states
//! (virtual target, estimates) are advanced over the gap — `dt` when no tick
//! was held — so held ticks delay the target's motion but do not lose it
//! (without this, 10 % dropouts leave the target lagging by a steady
//! s1 ≈ 0.1 m on LS07); after a recovery, over `dt`. Before the first valid measurement the
//! held command is `safe_command`. An error of the law itself on a valid
//! measurement (v_t → 0, a singular denominator, …) is returned as it is.
//!
//! [`Supervisor::reset`] restores the initial state; [`Supervisor::start_from`]
//! is the bumpless start ([`Controller::bumpless_start`] from the current state
//! and the command the actuators hold, which also becomes the held command).

use super::{Controller, FiniteCommand};
use crate::error::{Error, RunError};
use crate::Real;
use nalgebra::SVector;

/// What a supervised tick did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Status {
    /// A valid measurement: the law's command.
    #[default]
    Ok = 0,
    /// No valid measurement: the last command held, states untouched.
    Hold = 1,
    /// No valid measurement for longer than the timeout: the safe command.
    Stale = 2,
    /// A valid measurement after a gap longer than the gap limit: the
    /// controller recovered (integrators reset, target re-initialised), then
    /// the law's command.
    Recovered = 3,
}

impl Status {
    /// The status's name (`"ok"`, `"hold"`, `"stale"`, `"recovered"`).
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Hold => "hold",
            Status::Stale => "stale",
            Status::Recovered => "recovered",
        }
    }
}

/// The fault policy's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultPolicy<Cmd, T: Real = f64> {
    /// Time without a valid measurement after which the safe command replaces
    /// the held one, s (> 0; `inf`: never).
    pub timeout: T,
    /// Gap in the measurements beyond which the controller recovers
    /// (integrators reset, target re-initialised), s (> 0; `inf`: never).
    pub gap_limit: T,
    /// The command sent when the measurement is stale (finite).
    pub safe_command: Cmd,
}

/// Default timeout of a [`FaultPolicy`], s: one second without a
/// measurement (100 ticks at the bundled scenarios' 100 Hz).
pub const DEFAULT_TIMEOUT: f64 = 1.0;
/// Default gap limit of a [`FaultPolicy`], s.
pub const DEFAULT_GAP_LIMIT: f64 = 0.5;

impl<Cmd: FiniteCommand + Default, T: Real> FaultPolicy<Cmd, T> {
    /// Validated policy: `timeout`, `gap_limit` > 0 (infinity allowed), a
    /// finite `safe_command`.
    pub fn new(timeout: T, gap_limit: T, safe_command: Cmd) -> Result<Self, Error> {
        positive_or_inf("timeout", timeout)?;
        positive_or_inf("gap_limit", gap_limit)?;
        if !safe_command.is_finite() {
            return Err(Error::NotFinite {
                field: "safe_command",
            });
        }
        Ok(FaultPolicy {
            timeout,
            gap_limit,
            safe_command,
        })
    }
}

impl<Cmd: FiniteCommand + Default, T: Real> Default for FaultPolicy<Cmd, T> {
    /// [`DEFAULT_TIMEOUT`], [`DEFAULT_GAP_LIMIT`], a zero safe command.
    fn default() -> Self {
        FaultPolicy {
            timeout: T::c(DEFAULT_TIMEOUT),
            gap_limit: T::c(DEFAULT_GAP_LIMIT),
            safe_command: Cmd::default(),
        }
    }
}

fn positive_or_inf<T: Real>(field: &'static str, v: T) -> Result<T, Error> {
    if v > T::c(0.0) {
        Ok(v)
    } else if v.is_nan() {
        Err(Error::NotFinite { field })
    } else {
        Err(Error::OutOfRange {
            field,
            value: v.to_f64(),
            allowed: "(0, inf]",
        })
    }
}

/// Ticks of each status so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FaultCounts {
    pub ok: u64,
    pub hold: u64,
    pub stale: u64,
    pub recovered: u64,
}

/// One supervised tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tick<Cmd, D> {
    /// The command to send.
    pub command: Cmd,
    /// What the tick did.
    pub status: Status,
    /// The diagnostics of the last tick that ran the law (the default before
    /// the first).
    pub diagnostics: D,
}

/// A controller under the fault policy (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Supervisor<C: Controller<N, T>, const N: usize, T: Real = f64> {
    inner: C,
    policy: FaultPolicy<C::Command, T>,
    last: C::Command,
    last_diag: C::Diagnostics,
    /// Time since the last valid measurement, not counting the coming tick, s.
    missing: T,
    /// A valid measurement has been seen since the start or the last reset.
    started: bool,
    counts: FaultCounts,
}

impl<C, const N: usize, T: Real> Supervisor<C, N, T>
where
    C: Controller<N, T>,
    C::Command: FiniteCommand,
    C::Diagnostics: Default,
{
    /// `inner` under `policy`.
    pub fn new(inner: C, policy: FaultPolicy<C::Command, T>) -> Self {
        Supervisor {
            inner,
            last: policy.safe_command,
            policy,
            last_diag: C::Diagnostics::default(),
            missing: T::c(0.0),
            started: false,
            counts: FaultCounts::default(),
        }
    }

    /// One tick from the measurement `x` (`None`: none arrived) after `dt`
    /// seconds (module documentation).
    pub fn step(
        &mut self,
        x: Option<&SVector<T, N>>,
        dt: T,
    ) -> Result<Tick<C::Command, C::Diagnostics>, RunError> {
        if !(dt > T::c(0.0) && dt.is_finite()) {
            return Err(RunError::InvalidTimeStep { dt: dt.to_f64() });
        }
        let valid = x.filter(|x| x.iter().all(|v| v.is_finite()));
        let Some(x) = valid else {
            self.missing += dt;
            let status = if self.missing > self.policy.timeout {
                self.counts.stale += 1;
                Status::Stale
            } else {
                self.counts.hold += 1;
                Status::Hold
            };
            let command = if status == Status::Stale {
                self.policy.safe_command
            } else {
                self.last
            };
            return Ok(Tick {
                command,
                status,
                diagnostics: self.last_diag,
            });
        };
        let gap = self.missing + dt;
        let status = if self.started && gap > self.policy.gap_limit {
            self.inner.recover(x)?;
            Status::Recovered
        } else {
            Status::Ok
        };
        // The states advance over the time since their last update: a held
        // tick delays the target's motion (and the adaptation) but does not
        // lose it. After a recovery the target starts afresh: one period.
        let elapsed = if status == Status::Recovered { dt } else { gap };
        let (command, diagnostics) = self.inner.step(x, elapsed)?;
        match status {
            Status::Recovered => self.counts.recovered += 1,
            _ => self.counts.ok += 1,
        }
        self.started = true;
        self.missing = T::c(0.0);
        self.last = command;
        self.last_diag = diagnostics;
        Ok(Tick {
            command,
            status,
            diagnostics,
        })
    }

    /// Anti-windup: pass on the command the actuators applied for this
    /// tick's command ([`Controller::observe_applied`]); only after a tick
    /// that ran the law (`Ok`, `Recovered`).
    pub fn observe_applied(&mut self, commanded: &C::Command, applied: &C::Command) {
        self.inner.observe_applied(commanded, applied);
    }

    /// Back to the initial state (the controller's [`Controller::reset`], the
    /// held command the safe one, the counts zero).
    pub fn reset(&mut self) {
        self.inner.reset();
        self.last = self.policy.safe_command;
        self.last_diag = C::Diagnostics::default();
        self.missing = T::c(0.0);
        self.started = false;
        self.counts = FaultCounts::default();
    }

    /// Bumpless start from the current state `x` with the actuators holding
    /// `applied` ([`Controller::bumpless_start`]); `applied` becomes the held
    /// command. A non-finite `x` or `applied` is an error and changes nothing.
    pub fn start_from(&mut self, x: &SVector<T, N>, applied: C::Command) -> Result<(), RunError> {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(RunError::NonFiniteState);
        }
        if !applied.is_finite() {
            return Err(RunError::NonFiniteCommand);
        }
        self.inner.bumpless_start(x, &applied)?;
        self.last = applied;
        self.missing = T::c(0.0);
        self.started = true;
        Ok(())
    }

    /// The wrapped controller.
    pub fn inner(&self) -> &C {
        &self.inner
    }
    /// The wrapped controller, mutably (its own setters).
    pub fn inner_mut(&mut self) -> &mut C {
        &mut self.inner
    }
    /// The policy.
    pub fn policy(&self) -> &FaultPolicy<C::Command, T> {
        &self.policy
    }
    /// The command held on a `Hold` tick.
    pub fn last_command(&self) -> C::Command {
        self.last
    }
    /// Ticks of each status since the start or the last reset.
    pub fn counts(&self) -> FaultCounts {
        self.counts
    }
    /// Time since the last valid measurement, s.
    pub fn missing(&self) -> T {
        self.missing
    }
}
