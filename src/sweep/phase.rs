//! RMS versus phase at one Omega over the complete phasing range, and its optimal phases.

use std::sync::atomic::AtomicBool;

use serde::Serialize;

use super::grid::{GridCell, Progress, run_grid_states};
use super::responses::{Responses, find_responses};
use crate::error::Result;
use crate::measure::{PhaseVerdict, PhaseWorth, find_optimal_phases_on, phase_worth};
use crate::model::Model;
use crate::solve::{OmegaCache, OperatingPoint, SolveSettings};

/// A phase sweep: `points` phases `i g/z2 / points` (periodic, endpoint excluded).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseSweep {
    pub omega: f64,
    pub phase_range: f64,
    pub phase: Vec<f64>,
    pub rms_u1_dot: Vec<f64>,
    pub rms_u3_dot: Vec<f64>,
    pub periodic: Vec<bool>,
    pub cells: Vec<GridCell>,
    /// Verdicts on `u1'` and `u3'`.
    pub verdict_u1: PhaseVerdict,
    pub verdict_u3: PhaseVerdict,
    /// What the phase is worth for `u1'` and `u3'`: best and worst grid phase, min, max and
    /// the reduction (over the samples, whichever response each is on).
    pub worth_u1: PhaseWorth,
    pub worth_u3: PhaseWorth,
    /// The responses the samples lie on, each continued in phi where it exists, and whether
    /// several coexist (docs/model.md section 7.2).
    pub responses: Responses,
}

/// Sweep `points` phases at `omega` from the usual start, then continue every state found one
/// phase each way until the responses are complete ([`find_responses`]: about twice the
/// sweep's solves per response); `tolerance_fraction` of the mean RMS is the depth an
/// optimal phase must exceed (docs/model.md section 7, default
/// [`DEFAULT_TOLERANCE_FRACTION`](super::DEFAULT_TOLERANCE_FRACTION)).
pub fn phase_sweep(
    model: &Model,
    omega: f64,
    points: usize,
    tolerance_fraction: f64,
    settings: &SolveSettings,
    cancel: &AtomicBool,
    progress: &dyn Progress,
) -> Result<PhaseSweep> {
    if points < 3 {
        return Err(crate::error::Error::invalid(
            "points",
            points,
            "a phase sweep needs at least 3 points",
        ));
    }
    if !(tolerance_fraction.is_finite() && tolerance_fraction >= 0.0) {
        return Err(crate::error::Error::invalid(
            "tolerance",
            tolerance_fraction,
            "must be a finite fraction >= 0",
        ));
    }
    let phases = model.phasing.grid(points);
    let ops: Vec<OperatingPoint> = phases
        .iter()
        .map(|&p| OperatingPoint::new(omega, p))
        .collect();
    let cache = OmegaCache::default();
    let solved = run_grid_states(model, &ops, settings, &cache, cancel, progress)?;
    let (cells, states): (Vec<GridCell>, Vec<_>) = solved.into_iter().unzip();
    let mut settings = settings.clone();
    settings.keep_series = false;
    let responses = find_responses(
        model,
        omega,
        &phases,
        states,
        &settings,
        tolerance_fraction,
        &cache,
        cancel,
    )?;
    Ok(sweep_from_cells(
        model.phasing.phase_range(),
        omega,
        phases,
        cells,
        tolerance_fraction,
        responses,
    ))
}

/// Assemble a [`PhaseSweep`] from finished cells (in phase order) and their responses.
fn sweep_from_cells(
    phase_range: f64,
    omega: f64,
    phase: Vec<f64>,
    cells: Vec<GridCell>,
    tol: f64,
    responses: Responses,
) -> PhaseSweep {
    let n = phase.len();
    let step = phase_range / n as f64;
    let rms_u1_dot: Vec<f64> = cells.iter().map(|c| c.rms[0]).collect();
    let rms_u3_dot: Vec<f64> = cells.iter().map(|c| c.rms[1]).collect();
    let joined = &responses.joined;
    PhaseSweep {
        omega,
        phase_range,
        periodic: cells.iter().map(|c| c.periodic).collect(),
        worth_u1: phase_worth(&phase, &rms_u1_dot).unwrap_or_default(),
        worth_u3: phase_worth(&phase, &rms_u3_dot).unwrap_or_default(),
        verdict_u1: find_optimal_phases_on(&rms_u1_dot, step, tol, joined),
        verdict_u3: find_optimal_phases_on(&rms_u3_dot, step, tol, joined),
        phase,
        rms_u1_dot,
        rms_u3_dot,
        cells,
        responses,
    }
}
