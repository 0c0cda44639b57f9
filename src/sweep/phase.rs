//! RMS versus phase at one Omega over the complete phasing range, and its optimal phases.

use serde::Serialize;

use super::grid::{GridCell, Progress, run_grid};
use crate::error::Result;
use crate::measure::PhaseWorth;
use crate::model::Model;
use crate::solve::{Cancel, OperatingPoint, SolveSettings};
use crate::stage::PerStage;

/// A phase sweep: `points` phases `i g/z2 / points` (periodic, endpoint excluded).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseSweep {
    pub omega: f64,
    pub phase_range: f64,
    pub phase: Vec<f64>,
    /// Each stage's RMS mesh velocity over the phases.
    pub rms: PerStage<Vec<f64>>,
    pub periodic: Vec<bool>,
    pub cells: Vec<GridCell>,
    /// What the phase is worth for each stage: best and worst grid phase, extremes, the
    /// reduction and the optimal phases.
    pub worth: PerStage<PhaseWorth>,
}

/// Sweep `points` phases at `omega`; `tolerance_fraction` of the mean RMS is the depth an
/// optimal phase must exceed (docs/model.md section 7, default
/// [`DEFAULT_TOLERANCE_FRACTION`](super::DEFAULT_TOLERANCE_FRACTION)).
pub fn phase_sweep(
    model: &Model,
    omega: f64,
    points: usize,
    tolerance_fraction: f64,
    settings: &SolveSettings,
    cancel: &Cancel,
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
    let cells = run_grid(model, &ops, settings, cancel, progress)?;
    Ok(sweep_from_cells(
        model,
        omega,
        phases,
        cells,
        tolerance_fraction,
    ))
}

/// Assemble a [`PhaseSweep`] from finished cells (in phase order).
pub fn sweep_from_cells(
    model: &Model,
    omega: f64,
    phase: Vec<f64>,
    cells: Vec<GridCell>,
    tol: f64,
) -> PhaseSweep {
    let range = model.phasing.phase_range();
    let rms = model
        .teeth
        .map_stages(|stage, _| cells.iter().map(|c| c.rms[stage]).collect::<Vec<f64>>());
    PhaseSweep {
        omega,
        phase_range: range,
        periodic: cells.iter().map(|c| c.periodic).collect(),
        worth: rms.map(|curve| PhaseWorth::of_curve(&phase, curve, range, tol)),
        phase,
        rms,
        cells,
    }
}
