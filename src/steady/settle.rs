//! `auto`'s march when shooting is not kept: marching on with the transient lengthened while
//! the record has not settled (docs/verdict.md, "Under auto").

use crate::error::Result;
use crate::measure::{
    MIN_VERDICT_POINTS, SteadyState, SteadyVerdict, Verdict, record_whole, steady_verdict,
};
use crate::model::Model;
use crate::solve::cost::check_run;
use crate::solve::{OperatingPoint, Simulation, SolveSettings};

/// `auto` lengthens the transient of a record that has not settled up to this many times the
/// one asked for (docs/verdict.md, "Under auto"): a "not periodic" verdict then rests on a
/// transient ten times longer, and a slow approach is settled rather than reported.
pub const SETTLE_FACTOR: u64 = 10;
/// The Poincare points a record is lengthened to when its section is too short to tell
/// (twice `MIN_VERDICT_POINTS`: enough equations for the approach fit at periods 1 and 2).
pub const TELLING_POINTS: u64 = 2 * MIN_VERDICT_POINTS as u64;

/// The rest of `march`'s run from `sim` (at most at the transient's end): the transient's
/// remainder, then the record, as [`march_on`](crate::measure::march_on) does; while the
/// record's verdict is not `periodic`, marching on to a transient at least twice as long (or
/// the one the decay asks for) and recording again, up to [`SETTLE_FACTOR`] times the
/// transient asked for and the run limits. The state is the last record's, with the transient
/// it rests on: a march with that `--transient-cycles` gives the same record to rounding (the
/// runs stop at other whole periods), which a chaotic response amplifies. A record whose
/// section is too short to tell (`undetermined`) is lengthened to [`TELLING_POINTS`]
/// system periods for the records that follow (within the run limits).
pub(super) fn settle_on(
    model: &Model,
    op: OperatingPoint,
    mut sim: Simulation,
    settings: &SolveSettings,
) -> Result<SteadyState> {
    let period = sim.period();
    let (mut transient, mut record) = settings.window(period);
    let most = SETTLE_FACTOR * transient;
    loop {
        if sim.state.c < transient as f64 {
            sim.advance_to(transient as f64, None)?;
        }
        // marching on goes from the record's start, unobserved, as `march` would
        let start = sim.state;
        let state = record_whole(model, op, &mut sim, transient, record, settings)?;
        let verdict = steady_verdict(&state);
        if verdict.verdict == Verdict::Undetermined {
            let telling = telling_record(model, op, settings, record, period as u64);
            if telling > record {
                // the same start again, on a record long enough to tell
                (record, sim.state) = (telling, start);
                continue;
            }
        }
        match longer_transient(model, op, settings, &verdict, transient, record, most) {
            Some(next) => (transient, sim.state) = (next, start),
            None => return Ok(state),
        }
    }
}

/// A record of at least [`TELLING_POINTS`] system periods, when the run limits allow it
/// (else `record`).
fn telling_record(
    model: &Model,
    op: OperatingPoint,
    settings: &SolveSettings,
    record: u64,
    period: u64,
) -> u64 {
    let telling = record.max(TELLING_POINTS * period);
    let longer = SolveSettings {
        record_cycles: u32::try_from(telling).unwrap_or(u32::MAX),
        ..settings.clone()
    };
    match check_run(model, op, &longer) {
        Ok(()) => telling,
        Err(_) => record,
    }
}

/// The next transient after a record from `transient` with `verdict`: none when it is
/// periodic or the transient has reached `most`; otherwise twice it, or the suggested one when
/// longer, in whole system periods, at most `most` and within the run limits.
fn longer_transient(
    model: &Model,
    op: OperatingPoint,
    settings: &SolveSettings,
    verdict: &SteadyVerdict,
    transient: u64,
    record: u64,
    most: u64,
) -> Option<u64> {
    if verdict.is_periodic() || transient >= most {
        return None;
    }
    let period = model.phasing.system_period_cycles().max(1) as u64;
    let wanted = (2 * transient)
        .max(verdict.suggested_transient_cycles.unwrap_or(0))
        .max(transient + record);
    let next = (wanted.div_ceil(period) * period).min(most);
    let lengthened = SolveSettings {
        transient_cycles: u32::try_from(next).ok()?,
        ..settings.clone()
    };
    check_run(model, op, &lengthened).ok()?;
    Some(next)
}
