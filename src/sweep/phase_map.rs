//! RMS over the phase torus at one Omega (a grid on the fundamental domain) and its optimal
//! phase sets (docs/model.md section 7.5).

use rayon::prelude::*;
use serde::Serialize;

use super::grid::{GridCell, Progress, run_grid_states};
use super::multistart::same_steady_state;
use super::plan::Distinctness;
use super::torus::{TorusGrid, TorusWorth, candidate_minima, torus_optima};
use crate::error::Result;
use crate::measure::SteadyState;
use crate::model::Model;
use crate::solve::{Batch, Cancel, OperatingPoint, Phases, SolveSettings};
use crate::stage::{PerStage, Stage};

/// A phase map: every stage's RMS mesh velocity over `points^(n-1)` phase sets on the
/// fundamental box of the phase torus, and the optimal sets of stage I's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseMap {
    pub omega: f64,
    /// Points per phase.
    pub points: usize,
    /// Sides of the fundamental box, phase by phase.
    pub sides: Vec<f64>,
    /// The grid's phase sets, row-major with the last phase fastest.
    pub phases: Vec<Vec<f64>>,
    /// Each stage's RMS mesh velocity over the grid.
    pub rms: PerStage<Vec<f64>>,
    pub cells: Vec<GridCell>,
    /// What the phases are worth for stage I's RMS: extremes and the optimal sets.
    pub worth: TorusWorth,
    /// Neighbouring nodes, beside an optimal set, that continuation showed to lie on different
    /// responses (the fit there was not used).
    pub jumps: Vec<(usize, usize)>,
    /// Solves the continuation checks took beside the grid's.
    pub extra_solves: usize,
}

/// The map of `points` per phase at `omega`, every node from the usual start; then, around each
/// candidate optimal set, every stencil neighbour continued from it and it from every
/// neighbour: a pair is one response when each continuation reaches the other's state (the
/// curve's rule, docs/model.md section 7.2), and the refinement uses only such pairs.
pub fn phase_map(
    model: &Model,
    omega: f64,
    points: usize,
    tolerance_fraction: f64,
    settings: &SolveSettings,
    cancel: &Cancel,
    progress: &dyn Progress,
) -> Result<PhaseMap> {
    if !(tolerance_fraction.is_finite() && tolerance_fraction >= 0.0) {
        return Err(crate::error::Error::invalid(
            "tolerance",
            tolerance_fraction,
            "must be a finite fraction >= 0",
        ));
    }
    let grid = TorusGrid::new(&model.torus, points)?;
    let phases = grid.phases();
    let ops: Vec<OperatingPoint> = phases
        .iter()
        .map(|p| point(omega, p))
        .collect::<Result<_>>()?;
    let batch = Batch::new(model);
    let solved = run_grid_states(&batch, &ops, settings, cancel, progress)?;
    let (cells, states): (Vec<GridCell>, Vec<SteadyState>) = solved.into_iter().unzip();
    let rms = model
        .teeth
        .map_stages(|stage, _| cells.iter().map(|c| c.rms[stage]).collect::<Vec<f64>>());
    let first = &rms[Stage::I];
    let candidates = candidate_minima(&grid, first, tolerance_fraction);
    let pairs: Vec<(usize, usize)> = candidates
        .iter()
        .flat_map(|&k| grid.neighbours(k).into_iter().map(move |j| (k, j)))
        .collect();
    let mut quiet = settings.clone();
    quiet.keep_series = false;
    // whether the state at `from`, continued to the phases of `to`, reaches the state there
    let reaches = |from: usize, to: usize| -> Result<bool> {
        cancel.check()?;
        let mut s = quiet.clone();
        s.initial = Some(states[from].final_state);
        let reached = cancel.watch(|| batch.steady_state(ops[to], &s))?.state;
        Ok(same_steady_state(
            &reached,
            &states[to],
            &Distinctness::default(),
        ))
    };
    let joined: Vec<bool> = pairs
        .par_iter()
        .map(|&(k, j)| Ok(reaches(k, j)? && reaches(j, k)?))
        .collect::<Result<_>>()?;
    let jumps: Vec<(usize, usize)> = pairs
        .iter()
        .zip(&joined)
        .filter(|(_, ok)| !**ok)
        .map(|(p, _)| *p)
        .collect();
    let worth = torus_optima(&grid, first, tolerance_fraction, &|a, b| {
        !jumps.contains(&(a, b)) && !jumps.contains(&(b, a))
    });
    Ok(PhaseMap {
        omega,
        points,
        sides: grid.sides().to_vec(),
        phases,
        rms,
        cells,
        worth,
        extra_solves: 2 * pairs.len(),
        jumps,
    })
}

/// The operating point at `omega` and the phase set `phi`.
fn point(omega: f64, phi: &[f64]) -> Result<OperatingPoint> {
    Ok(OperatingPoint::with_phases(omega, Phases::from_slice(phi)?))
}
