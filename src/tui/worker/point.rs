//! The steady-state worker: the library's one steady state at the operating point, found the
//! way the dashboard's settings say (`--steady auto` by default: the shot orbit where it is
//! stable and marching reaches it, else the march), exactly what `gearphase simulate` prints
//! for the same gear set and settings. The status bar's verdict and RMS come from it, so they
//! never change while the live view streams on: until it arrives the verdict reads
//! `settling...`.

use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::Sender;

use super::{Cancel, Latest, Report, deliver, spawn_worker};
use crate::measure::{SteadyVerdict, steady_verdict};
use crate::steady::{SteadyOutcome, steady_state};
use crate::tui::text::error_text;
use crate::{Model, OperatingPoint, SolveSettings};

#[derive(Debug, Clone)]
pub struct PointJob {
    pub generation: u64,
    pub model: Arc<Model>,
    pub op: OperatingPoint,
    pub settings: SolveSettings,
    pub cancel: Cancel,
}

/// The steady state and the library's verdict on it.
#[derive(Debug, Clone)]
pub struct Settled {
    pub outcome: SteadyOutcome,
    pub verdict: SteadyVerdict,
}

#[derive(Debug, Clone)]
pub struct PointMsg {
    pub generation: u64,
    pub result: Result<Arc<Settled>, String>,
}

pub fn spawn(jobs: &Latest<PointJob>, out: Sender<Report>) -> JoinHandle<()> {
    let jobs = jobs.jobs();
    spawn_worker("steady-state", out.clone(), move || {
        while let Ok(job) = jobs.recv() {
            if job.cancel.is_cancelled() {
                continue;
            }
            let result = job
                .cancel
                .watch(|| steady_state(&job.model, job.op, &job.settings));
            if job.cancel.is_cancelled() {
                continue;
            }
            let result = result
                .map(|outcome| {
                    let verdict = steady_verdict(&outcome.state);
                    Arc::new(Settled { outcome, verdict })
                })
                .map_err(|e| error_text(&e));
            let msg = Report::Point(PointMsg {
                generation: job.generation,
                result,
            });
            if !deliver(&out, msg, &job.cancel) && !job.cancel.is_cancelled() {
                return;
            }
        }
    })
}
