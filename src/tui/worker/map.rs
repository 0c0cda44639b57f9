//! The map worker: RMS over an (Omega, phi) grid, filled cell by cell on the library's grid
//! runner (`sweep::run_grid`, parallel, cancellable). It runs on its own rayon pool (one thread
//! fewer than the machine has, at least one) and waits between cells while a phase sweep runs,
//! so the sweep the user is watching never queues behind hundreds of map cells.

use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use crossbeam_channel::Sender;

use crate::sweep::{GridCell, map_responses, periodic_phase_grid, run_grid, screen_rows};
use crate::{Model, OperatingPoint, SolveSettings};

use super::{Cancel, Latest, Report, SweepBusy, deliver, spawn_worker};
use crate::tui::text::error_text;

/// One map: `omegas x phases`, cells in Omega-major order (index = io * phases + ip).
#[derive(Debug, Clone)]
pub struct MapJob {
    pub generation: u64,
    pub model: Arc<Model>,
    pub omegas: Vec<f64>,
    pub phases: Vec<f64>,
    pub settings: SolveSettings,
    pub cancel: Cancel,
}

#[derive(Debug, Clone)]
pub enum MapMsg {
    Cell {
        generation: u64,
        cell: GridCell,
    },
    /// Per cell (Omega-major): two or more responses coexist at its phase, from the library's
    /// analysis of the rows that show a sign of several ([`map_responses`]).
    Coexisting {
        generation: u64,
        cells: Vec<bool>,
    },
    Done {
        generation: u64,
    },
    Failed {
        generation: u64,
        error: String,
    },
}

/// Threads of the map's pool: one fewer than the machine has, at least one.
fn pool_threads() -> usize {
    rayon::current_num_threads().saturating_sub(1).max(1)
}

pub fn spawn(jobs: &Latest<MapJob>, out: Sender<Report>, busy: SweepBusy) -> JoinHandle<()> {
    let jobs = jobs.jobs();
    spawn_worker("map", out.clone(), move || {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(pool_threads())
            .thread_name(|i| format!("gearphase-map-{i}"))
            .build();
        while let Ok(job) = jobs.recv() {
            if !job.cancel.is_cancelled() {
                match &pool {
                    Ok(pool) => pool.install(|| run(&job, &out, &busy)),
                    Err(_) => run(&job, &out, &busy),
                }
            }
        }
    })
}

/// The library's price of the map before anything is allocated for it (see
/// [`super::admit`]): over it, the map is refused and the pane says why.
pub fn admit(job: &MapJob) -> crate::Result<()> {
    let (omegas, phases) = (job.omegas.clone(), job.phases.clone());
    super::admit(&job.model, omegas, phases, &job.settings, pool_threads())
}

fn run(job: &MapJob, out: &Sender<Report>, busy: &SweepBusy) {
    let failed = |error: String| {
        Report::Map(MapMsg::Failed {
            generation: job.generation,
            error,
        })
    };
    if let Err(e) = admit(job) {
        deliver(out, failed(error_text(&e)), &job.cancel);
        return;
    }
    let points: Vec<OperatingPoint> = job
        .omegas
        .iter()
        .flat_map(|&o| job.phases.iter().map(move |&p| OperatingPoint::new(o, p)))
        .collect();
    let progress = |cell: &GridCell, _: usize, _: usize| {
        let msg = Report::Map(MapMsg::Cell {
            generation: job.generation,
            cell: cell.clone(),
        });
        deliver(out, msg, &job.cancel);
        while busy.get() && !job.cancel.is_cancelled() {
            std::thread::sleep(Duration::from_millis(20));
        }
    };
    let result = run_grid(&job.model, &points, &job.settings, &job.cancel, &progress);
    if job.cancel.is_cancelled() {
        return;
    }
    let msg = match result.and_then(|cells| coexisting(job, &cells)) {
        Ok(cells) => {
            if let Some(cells) = cells {
                let msg = Report::Map(MapMsg::Coexisting {
                    generation: job.generation,
                    cells,
                });
                deliver(out, msg, &job.cancel);
            }
            Report::Map(MapMsg::Done {
                generation: job.generation,
            })
        }
        Err(e) => failed(error_text(&e)),
    };
    if !job.cancel.is_cancelled() {
        deliver(out, msg, &job.cancel);
    }
}

/// Which cells sit where two or more responses coexist: the rows whose cells show a jump or
/// a change of period continued in phi (the library's [`map_responses`], its work bounded by
/// the rows screened); `None` when no row shows a sign or the phases are not the periodic grid.
fn coexisting(job: &MapJob, cells: &[GridCell]) -> crate::Result<Option<Vec<bool>>> {
    let np = job.phases.len();
    let range = job.model.phasing.phase_range();
    if np == 0
        || periodic_phase_grid(&job.phases, range)
            .map(|g| g.len())
            .ok()
            != Some(np)
    {
        return Ok(None);
    }
    let rms: Vec<_> = cells.iter().map(|c| c.rms.clone()).collect();
    let periods: Vec<_> = cells.iter().map(|c| c.period_mesh_cycles).collect();
    let check = screen_rows(&rms, &periods, np, &vec![false; job.omegas.len()]);
    if !check.iter().any(|&c| c) {
        return Ok(None);
    }
    let m = map_responses(
        &job.model,
        &job.omegas,
        &job.phases,
        &check,
        &[],
        1,
        &job.settings,
        crate::sweep::DEFAULT_TOLERANCE_FRACTION,
        &job.cancel,
    )?;
    Ok(Some(
        (0..cells.len())
            .map(|i| m.cell(i / np, i % np).coexisting)
            .collect(),
    ))
}
