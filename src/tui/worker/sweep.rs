//! The phase-sweep worker: RMS over the complete phasing range at the current Omega, with the
//! optimal phases, by the library's `sweep::phase_sweep`. A coarse pass comes first so the curve
//! appears quickly, then the full-resolution pass; every finished cell is streamed to the UI.

use std::ops::Not;
use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::{Receiver, Sender};

use crate::sweep::{GridCell, PhaseSweep, phase_sweep};
use crate::{Model, SolveSettings};

use super::{Cancel, SweepBusy, deliver, latest};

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

pub fn spawn(jobs: Receiver<SweepJob>, out: Sender<SweepMsg>, busy: SweepBusy) -> JoinHandle<()> {
    std::thread::Builder::new()
        .name("gearphase-sweep".into())
        .spawn(move || {
            while let Ok(job) = jobs.recv() {
                let job = latest(&jobs, job);
                if !job.cancel.is_cancelled() {
                    busy.set(true);
                    run(&job, &out);
                    busy.set(jobs.is_empty().not());
                }
            }
            busy.set(false);
        })
        .expect("spawn the phase-sweep thread")
}

fn run(job: &SweepJob, out: &Sender<SweepMsg>) {
    for (pass, &points) in job.passes.iter().enumerate() {
        let progress = |cell: &GridCell, _: usize, _: usize| {
            let msg = SweepMsg::Cell {
                generation: job.generation,
                pass,
                points,
                cell: cell.clone(),
            };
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
        let msg = match result {
            Ok(sweep) => SweepMsg::Done {
                generation: job.generation,
                pass,
                last: pass + 1 == job.passes.len(),
                sweep: Arc::new(sweep),
            },
            Err(e) => SweepMsg::Failed {
                generation: job.generation,
                error: crate::tui::hints::error_text(&e),
            },
        };
        let failed = matches!(msg, SweepMsg::Failed { .. });
        if !deliver(out, msg, &job.cancel) || failed {
            return;
        }
    }
}
