//! The map worker: RMS over an (Omega, phi) grid, filled cell by cell on the library's grid
//! runner (`sweep::run_grid`, parallel, cancellable). It runs on its own rayon pool (one thread
//! fewer than the machine has, at least one) and waits between cells while a phase sweep runs,
//! so the sweep the user is watching never queues behind hundreds of map cells.

use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use crossbeam_channel::Sender;

use crate::sweep::{GridCell, run_grid};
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
    Cell { generation: u64, cell: GridCell },
    Done { generation: u64 },
    Failed { generation: u64, error: String },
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
    let msg = match result {
        Ok(_) => Report::Map(MapMsg::Done {
            generation: job.generation,
        }),
        Err(e) => failed(error_text(&e)),
    };
    deliver(out, msg, &job.cancel);
}
