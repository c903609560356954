//! The fault policy of the C API: every controller is stepped through the
//! core's [`Supervisor`] (auv_core::control::supervisor), so a C tick follows
//! the same policy as a Rust or Python one (docs/firmware.md, "Fault
//! handling").

use crate::state::{part, Rejected};
use crate::{run_status, Prec, AUV_HOLD, AUV_OK, AUV_RECOVERED, AUV_STALE};
use auv_core::control::{Controller, FaultPolicy, FiniteCommand, Status, Supervisor};
use nalgebra::SVector;

/// The C status of a supervised tick that wrote a command.
pub(crate) fn tick_status(s: Status) -> u32 {
    match s {
        Status::Ok => AUV_OK,
        Status::Hold => AUV_HOLD,
        Status::Stale => AUV_STALE,
        Status::Recovered => AUV_RECOVERED,
    }
}

/// The validated policy of a configuration (`timeout`, `gap_limit`,
/// `safe_command`: the core's field names).
pub(crate) fn policy<Cmd: FiniteCommand + Default, T: Prec>(
    timeout: T,
    gap_limit: T,
    safe_command: Cmd,
) -> Result<FaultPolicy<Cmd, T>, Rejected> {
    part("", FaultPolicy::new(timeout, gap_limit, safe_command))
}

/// One supervised tick: the command, the diagnostics when the law ran
/// (`Ok`, `Recovered`), and the C status; or the C error status (nothing
/// changed).
#[allow(clippy::type_complexity)]
pub(crate) fn tick<C, const N: usize, T: Prec>(
    sup: &mut Supervisor<C, N, T>,
    x: Option<&SVector<T, N>>,
    dt: T,
) -> Result<(C::Command, Option<C::Diagnostics>, u32), u32>
where
    C: Controller<N, T>,
    C::Command: FiniteCommand,
    C::Diagnostics: Default,
{
    match sup.step(x, dt) {
        Ok(t) => {
            let ran = matches!(t.status, Status::Ok | Status::Recovered);
            Ok((
                t.command,
                ran.then_some(t.diagnostics),
                tick_status(t.status),
            ))
        }
        Err(e) => Err(run_status(e)),
    }
}
