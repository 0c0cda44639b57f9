//! Marching to the steady state: discard the transient, record whole system periods, measure.
//! The primitive under every steady state (`steady::steady_state` in mode `march`, `auto`'s
//! fallback) and the start of branches and orbits that need a marched state.

use super::{Recorder, SteadyState, steady_verdict};
use crate::error::Result;
use crate::model::Model;
use crate::solve::cost::check_run;
use crate::solve::{Batch, OperatingPoint, Simulation, SolveSettings};

/// March: discard the transient, record whole system periods, measure RMS, impact regime and
/// periodicity (whatever `settings.steady` says).
pub fn march(batch: &Batch, op: OperatingPoint, settings: &SolveSettings) -> Result<SteadyState> {
    let mut sim = batch.simulation(op, settings)?;
    let (transient, _) = settings.window(sim.period());
    sim.advance_to(transient as f64, None)?;
    record(batch.model(), op, sim, settings)
}

/// The rest of [`march`]'s run from `sim` (at most at the transient's end): the transient's
/// remainder, then the record.
pub fn march_on(
    model: &Model,
    op: OperatingPoint,
    mut sim: Simulation,
    settings: &SolveSettings,
) -> Result<SteadyState> {
    let (transient, _) = settings.window(sim.period());
    if sim.state.c < transient as f64 {
        sim.advance_to(transient as f64, None)?;
    }
    record(model, op, sim, settings)
}

/// The record from the transient's end: whole system periods, measured.
fn record(
    model: &Model,
    op: OperatingPoint,
    mut sim: Simulation,
    settings: &SolveSettings,
) -> Result<SteadyState> {
    let (transient, record) = settings.window(sim.period());
    record_whole(model, op, &mut sim, transient, record, settings)
}

/// The record of `record` cycles from `sim` at `transient` (a system period's start),
/// measured. When the response repeats with a period that does not divide the record, it is
/// recorded again from the same start over the next whole number of its periods (within the
/// run limits): an RMS over part of a period depends on where the record starts (up to about
/// 1e-3 on a 96-cycle period in a 240-cycle record, docs/verdict.md), one over whole periods
/// is the orbit's at any record length.
pub(crate) fn record_whole(
    model: &Model,
    op: OperatingPoint,
    sim: &mut Simulation,
    transient: u64,
    record: u64,
    settings: &SolveSettings,
) -> Result<SteadyState> {
    let period = sim.period();
    let start = sim.state;
    let mut rec = Recorder::new(model, op, transient as f64, record, period, settings);
    sim.advance_to((transient + record) as f64, Some(&mut rec))?;
    let state = rec.finish(sim.state, transient);
    let Some(repeat) = steady_verdict(&state).period_mesh_cycles.map(u64::from) else {
        return Ok(state);
    };
    let whole = record.div_ceil(repeat) * repeat;
    let longer = SolveSettings {
        record_cycles: u32::try_from(whole).unwrap_or(u32::MAX),
        ..settings.clone()
    };
    if whole == record || check_run(model, op, &longer).is_err() {
        return Ok(state);
    }
    sim.state = start;
    let mut rec = Recorder::new(model, op, transient as f64, whole, period, settings);
    sim.advance_to((transient + whole) as f64, Some(&mut rec))?;
    Ok(rec.finish(sim.state, transient))
}
