//! The branch worker: the branch of periodic orbits over an Omega range at the current phase,
//! by the library's `orbit::continuation::continue_branch` from a marched start at the range's
//! first end (as `gearphase branch` does), then the period-2 branches switched to at the
//! period doublings marching meets. The main branch is sent as soon as it is done, each
//! switched branch after it. A cancelled job stops within the engine's step in progress (the job
//! watches its flag, `solve::cancel`) and sends nothing more.

use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::Sender;

use crate::orbit::continuation::{
    Branch, BranchSettings, Parameter, continue_branch, switch_at_period_doubling,
};
use crate::{Model, OperatingPoint, SolveSettings, steady_state};

use super::{Cancel, Latest, Report, deliver, spawn_worker};
use crate::tui::text::error_text;

/// One branch computation.
#[derive(Debug, Clone)]
pub struct BranchJob {
    pub generation: u64,
    pub model: Arc<Model>,
    pub phase: f64,
    /// Omega from `range[0]` (the marched start) towards `range[1]`.
    pub range: [f64; 2],
    pub settings: SolveSettings,
    /// Also switch to the period-2 branches at the period doublings.
    pub switch: bool,
    pub cancel: Cancel,
}

#[derive(Debug, Clone)]
pub enum BranchMsg {
    /// A finished branch: the main one first, then the switched ones.
    Branch {
        generation: u64,
        branch: Arc<Branch>,
    },
    Done {
        generation: u64,
    },
    Failed {
        generation: u64,
        error: String,
    },
}

pub fn spawn(jobs: &Latest<BranchJob>, out: Sender<Report>) -> JoinHandle<()> {
    let jobs = jobs.jobs();
    spawn_worker("branch", out.clone(), move || {
        while let Ok(job) = jobs.recv() {
            if !job.cancel.is_cancelled() {
                job.cancel.watch(|| run(&job, &out));
            }
        }
    })
}

/// Compute the job's branches and send them (nothing more once it is cancelled).
pub fn run(job: &BranchJob, out: &Sender<Report>) {
    let generation = job.generation;
    let failed = |error: String| Report::Branch(BranchMsg::Failed { generation, error });
    let start = OperatingPoint::new(job.range[0], job.phase);
    let marched = match steady_state(&job.model, start, &job.settings.marching()) {
        Ok(m) => m.state,
        Err(e) => {
            let msg = failed(format!(
                "march to Omega {}: {}",
                job.range[0],
                error_text(&e)
            ));
            deliver(out, msg, &job.cancel);
            return;
        }
    };
    if job.cancel.is_cancelled() {
        return;
    }
    let settings = BranchSettings::default();
    let main = match continue_branch(
        &job.model,
        start,
        Parameter::Omega,
        job.range,
        marched.poincare[0].fixed::<6>(),
        &settings,
        &job.settings,
    ) {
        Ok(b) => Arc::new(b),
        Err(e) => {
            // (an orbit error: its own words)
            let msg = failed(format!("no orbit at Omega {}: {e}", job.range[0]));
            deliver(out, msg, &job.cancel);
            return;
        }
    };
    let msg = Report::Branch(BranchMsg::Branch {
        generation,
        branch: main.clone(),
    });
    if !deliver(out, msg, &job.cancel) {
        return;
    }
    if job.switch {
        for pd in main.switchable_doublings() {
            if job.cancel.is_cancelled() {
                return;
            }
            let switched = switch_at_period_doubling(
                &job.model,
                start,
                Parameter::Omega,
                job.range,
                pd,
                &settings,
                &job.settings,
            );
            // a doubling that cannot be switched at leaves the main branch as it is
            if let Ok(b) = switched {
                let msg = Report::Branch(BranchMsg::Branch {
                    generation,
                    branch: Arc::new(b),
                });
                if !deliver(out, msg, &job.cancel) {
                    return;
                }
            }
        }
    }
    deliver(
        out,
        Report::Branch(BranchMsg::Done { generation }),
        &job.cancel,
    );
}
