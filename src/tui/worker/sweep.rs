//! The phase-sweep worker: RMS over the complete phasing range at the current Omega, with the
//! optimal phases, by the library's `sweep::phase_sweep`. A coarse pass comes first so the curve
//! appears quickly, then the full-resolution pass; every finished cell is streamed to the UI.

use std::ops::Not;
use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::Sender;

use crate::sweep::{GridCell, PhaseSweep, phase_sweep};
use crate::{Model, SolveSettings};

use super::{Cancel, Latest, Report, SweepBusy, deliver, spawn_worker};
use crate::tui::text::error_text;

/// One phase sweep.
#[derive(Debug, Clone)]
pub struct SweepJob {
    pub generation: u64,
    pub model: Arc<Model>,
    pub omega: f64,
    pub settings: SolveSettings,
    /// Depth an optimal phase must exceed, as a fraction of the mean RMS.
    pub tolerance: f64,
    /// Points of each pass (e.g. a coarse one, then the full one).
    pub passes: Vec<usize>,
    pub cancel: Cancel,
}

/// What the phase-sweep worker reports.
#[derive(Debug, Clone)]
pub enum SweepMsg {
    Cell {
        generation: u64,
        pass: usize,
        points: usize,
        cell: GridCell,
    },
    Done {
        generation: u64,
        pass: usize,
        last: bool,
        sweep: Arc<PhaseSweep>,
    },
    Failed {
        generation: u64,
        error: String,
    },
}

pub fn spawn(jobs: &Latest<SweepJob>, out: Sender<Report>, busy: SweepBusy) -> JoinHandle<()> {
    let jobs = jobs.jobs();
    spawn_worker("sweep", out.clone(), move || {
        while let Ok(job) = jobs.recv() {
            if !job.cancel.is_cancelled() {
                busy.set(true);
                run(&job, &out);
                busy.set(jobs.is_empty().not());
            }
        }
        busy.set(false);
    })
}

/// The library's price of the job's passes (see [`super::admit`]).
pub fn admit(job: &SweepJob) -> crate::Result<()> {
    let phases = vec![0.0; job.passes.iter().sum::<usize>().max(1)];
    let threads = rayon::current_num_threads();
    super::admit(&job.model, vec![job.omega], phases, &job.settings, threads)
}

/// Run the job's passes and send every cell and pass (nothing more once it is cancelled).
pub fn run(job: &SweepJob, out: &Sender<Report>) {
    let failed = |error: String| {
        Report::Sweep(SweepMsg::Failed {
            generation: job.generation,
            error,
        })
    };
    if let Err(e) = admit(job) {
        deliver(out, failed(error_text(&e)), &job.cancel);
        return;
    }
    for (pass, &points) in job.passes.iter().enumerate() {
        let progress = |cell: &GridCell, _: usize, _: usize| {
            let msg = Report::Sweep(SweepMsg::Cell {
                generation: job.generation,
                pass,
                points,
                cell: cell.clone(),
            });
            deliver(out, msg, &job.cancel);
        };
        let result = phase_sweep(
            &job.model,
            job.omega,
            points,
            job.tolerance,
            &job.settings,
            &job.cancel,
            &progress,
        );
        if job.cancel.is_cancelled() {
            return;
        }
        let (msg, stop) = match result {
            Ok(sweep) => {
                let done = SweepMsg::Done {
                    generation: job.generation,
                    pass,
                    last: pass + 1 == job.passes.len(),
                    sweep: Arc::new(sweep),
                };
                (Report::Sweep(done), false)
            }
            Err(e) => (failed(error_text(&e)), true),
        };
        if !deliver(out, msg, &job.cancel) || stop {
            return;
        }
    }
}
