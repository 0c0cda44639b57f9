//! The map worker: RMS over an (Omega, phi) grid, filled cell by cell on the library's grid
//! runner (`sweep::run_grid`, parallel, cancellable). It runs on its own rayon pool (one thread
//! fewer than the machine has, at least one) and waits between cells while a phase sweep runs,
//! so the sweep the user is watching never queues behind hundreds of map cells.

use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use crossbeam_channel::{Receiver, Sender};

use crate::sweep::{GridCell, run_grid};
use crate::{Model, OperatingPoint, SolveSettings};

use super::{Cancel, SweepBusy, deliver, latest};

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

pub fn spawn(jobs: Receiver<MapJob>, out: Sender<MapMsg>, busy: SweepBusy) -> JoinHandle<()> {
    std::thread::Builder::new()
        .name("gearphase-map".into())
        .spawn(move || {
            let threads = rayon::current_num_threads().saturating_sub(1).max(1);
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .thread_name(|i| format!("gearphase-map-{i}"))
                .build();
            while let Ok(job) = jobs.recv() {
                let job = latest(&jobs, job);
                if !job.cancel.is_cancelled() {
                    match &pool {
                        Ok(pool) => pool.install(|| run(&job, &out, &busy)),
                        Err(_) => run(&job, &out, &busy),
                    }
                }
            }
        })
        .expect("spawn the map thread")
}

fn run(job: &MapJob, out: &Sender<MapMsg>, busy: &SweepBusy) {
    let points: Vec<OperatingPoint> = job
        .omegas
        .iter()
        .flat_map(|&o| job.phases.iter().map(move |&p| OperatingPoint::new(o, p)))
        .collect();
    let progress = |cell: &GridCell, _: usize, _: usize| {
        let msg = MapMsg::Cell {
            generation: job.generation,
            cell: cell.clone(),
        };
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
        Ok(_) => MapMsg::Done {
            generation: job.generation,
        },
        Err(e) => MapMsg::Failed {
            generation: job.generation,
            error: crate::tui::hints::error_text(&e),
        },
    };
    deliver(out, msg, &job.cancel);
}
