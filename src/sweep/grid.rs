//! The grid runner: independent steady states over a list of operating points, in parallel,
//! with a cancellation token and a progress callback (shared by the CLI, sweeps and dashboard).

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::error::Result;
use crate::measure::{Impact, SteadyState, Verdict, steady_verdict};
use crate::model::Model;
use crate::solve::{Batch, Cancel, Engine, OperatingPoint, SolveSettings, rk};
use crate::stage::PerStage;
use crate::steady::SteadyPath;

/// The result at one grid point (without the time series).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridCell {
    /// Row-major index in the grid as given.
    pub index: usize,
    pub omega: f64,
    pub phase: f64,
    /// RMS of each stage's mesh velocity.
    pub rms: PerStage<f64>,
    pub impact: PerStage<Impact>,
    pub periodic: bool,
    /// Whether the steady-state verdict is `periodic` (docs/verdict.md): false for
    /// quasi-periodic, chaotic or unsettled responses, which can pass the halves test.
    pub settled: bool,
    /// The steady-state verdict and the response's period in stage-I mesh cycles.
    pub verdict: Verdict,
    pub period_mesh_cycles: Option<u32>,
    /// How the steady state was found (`march`, `shoot`, `auto-shoot`, `auto-march`).
    pub steady: SteadyPath,
}

impl GridCell {
    fn from_state(index: usize, s: &SteadyState, steady: SteadyPath) -> Self {
        let v = steady_verdict(s);
        GridCell {
            index,
            omega: s.omega,
            phase: s.phase,
            rms: s.rms.clone(),
            impact: s.impact.clone(),
            periodic: s.periodic,
            settled: v.is_periodic(),
            verdict: v.verdict,
            period_mesh_cycles: v.period_mesh_cycles,
            steady,
        }
    }
}

/// Watches a grid run: called from worker threads with each finished cell.
pub trait Progress: Sync {
    fn cell_done(&self, cell: &GridCell, done: usize, total: usize);
}

impl<F: Fn(&GridCell, usize, usize) + Sync> Progress for F {
    fn cell_done(&self, cell: &GridCell, done: usize, total: usize) {
        self(cell, done, total)
    }
}

/// Steady states at every point of `points`, in parallel. Returns the cells in input order, or
/// [`Error::Cancelled`] as soon as `cancel` is cancelled (cells still running stop within a few
/// thousand substeps, [`Cancel::watch`]; no new ones start), or the first simulation error.
/// The cells share one [`Batch`]: the exact engine's parts are built once per Omega.
pub fn run_grid(
    model: &Model,
    points: &[OperatingPoint],
    settings: &SolveSettings,
    cancel: &Cancel,
    progress: &dyn Progress,
) -> Result<Vec<GridCell>> {
    for p in points {
        p.validate()?;
    }
    settings.validate()?;
    if settings.engine == Engine::Rk
        && let Some(slowest) = points.iter().map(|p| p.omega).min_by(f64::total_cmp)
    {
        // refused before any work (each solve would refuse it too)
        rk::check_step(model, slowest, settings.steps_per_cycle)?;
    }
    let mut settings = settings.clone();
    settings.keep_series = false;
    let done = AtomicUsize::new(0);
    let total = points.len();
    let batch = Batch::new(model);
    points
        .par_iter()
        .enumerate()
        .map(|(i, op)| {
            cancel.check()?;
            // the engine stops within the cell too (a small Omega can take hours)
            let s = cancel.watch(|| batch.steady_state(*op, &settings))?;
            let cell = GridCell::from_state(i, &s.state, s.path);
            let d = done.fetch_add(1, Ordering::Relaxed) + 1;
            progress.cell_done(&cell, d, total);
            Ok(cell)
        })
        .collect()
}
