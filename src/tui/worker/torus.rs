//! The phase-map worker: for a train of three or four stages, the RMS over a grid on the
//! fundamental box of the phase torus at the current Omega and its optimal phase sets, by the
//! library's `sweep::phase_map` (what `gearphase phase-map` prints), in the RMS-vs-phase
//! pane's place. Cancelled by a new job (a new Omega, model or setting).

use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::Sender;

use crate::sweep::{GridCell, PhaseMap, phase_map};
use crate::{Model, SolveSettings};

use super::{Cancel, Latest, Report, deliver, spawn_worker};
use crate::tui::text::error_text;

/// Points per phase of the dashboard's phase map: 16 x 16 for three stages, 8 x 8 x 8 for four
/// (the pane shows the slice through the operating point).
pub fn points_for(stages: usize) -> usize {
    if stages >= 4 { 8 } else { 16 }
}

/// One phase map.
#[derive(Debug, Clone)]
pub struct TorusJob {
    pub generation: u64,
    pub model: Arc<Model>,
    pub omega: f64,
    pub points: usize,
    pub settings: SolveSettings,
    /// Depth an optimal set must exceed, as a fraction of the mean RMS.
    pub tolerance: f64,
    pub cancel: Cancel,
}

/// What the phase-map worker reports.
#[derive(Debug, Clone)]
pub enum TorusMsg {
    /// `done` of `total` grid nodes solved (a lost one is made good by the next).
    Progress {
        generation: u64,
        done: usize,
        total: usize,
    },
    Done {
        generation: u64,
        map: Arc<PhaseMap>,
    },
    Failed {
        generation: u64,
        error: String,
    },
}

pub fn spawn(jobs: &Latest<TorusJob>, out: Sender<Report>) -> JoinHandle<()> {
    let jobs = jobs.jobs();
    spawn_worker("phase map", out.clone(), move || {
        while let Ok(job) = jobs.recv() {
            if !job.cancel.is_cancelled() {
                run(&job, &out);
            }
        }
    })
}

/// The library's price of the job's grid (see [`super::admit`]).
pub fn admit(job: &TorusJob) -> crate::Result<()> {
    let shafts = job.model.stages().saturating_sub(1) as u32;
    let phases = vec![0.0; job.points.pow(shafts).max(1)];
    let threads = rayon::current_num_threads();
    super::admit(&job.model, vec![job.omega], phases, &job.settings, threads)
}

/// Run the job and send its progress and its map (nothing once it is cancelled).
pub fn run(job: &TorusJob, out: &Sender<Report>) {
    let generation = job.generation;
    let failed = |error: String| Report::Torus(TorusMsg::Failed { generation, error });
    if let Err(e) = admit(job) {
        deliver(out, failed(error_text(&e)), &job.cancel);
        return;
    }
    let progress = |_: &GridCell, done: usize, total: usize| {
        let msg = TorusMsg::Progress {
            generation,
            done,
            total,
        };
        let _ = out.try_send(Report::Torus(msg));
    };
    let result = phase_map(
        &job.model,
        job.omega,
        job.points,
        job.tolerance,
        &job.settings,
        &job.cancel,
        &progress,
    );
    if job.cancel.is_cancelled() {
        return;
    }
    let msg = match result {
        Ok(map) => Report::Torus(TorusMsg::Done {
            generation,
            map: Arc::new(map),
        }),
        Err(e) => failed(error_text(&e)),
    };
    deliver(out, msg, &job.cancel);
}
