//! Marching to the steady state: discard the transient, record whole system periods, measure.
//! The primitive under every steady state (`steady::steady_state` in mode `march`, `auto`'s
//! fallback) and the start of branches and orbits that need a marched state.

use super::{Recorder, SteadyState};
use crate::error::Result;
use crate::model::Model;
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
    let period = sim.period();
    let (transient, record) = settings.window(period);
    let mut rec = Recorder::new(model, op, transient as f64, record, period, settings);
    sim.advance_to((transient + record) as f64, Some(&mut rec))?;
    Ok(rec.finish(sim.state, transient))
}
