//! The model worker: builds the library's [`Model`] (and its [`Theory`]) for a gear set the user
//! edited. A model of a geometric stiffness method takes a good part of a second (the energy
//! method integrates the tooth's energy at every contact position), far more than a frame, so
//! the UI never builds one: it posts the edited gear set and gets the model, or the library's
//! refusal, back as a message. Only the newest gear set waiting is built.

use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::Sender;

use super::{Cancel, Latest, Report, deliver, spawn_worker};
use crate::params::GearTrainParams;
use crate::report::Theory;
use crate::tui::panes::harmonics::Excitation;
use crate::tui::text::error_text;
use crate::{Model, OperatingPoint, SolveSettings};

/// One gear set to build, with the request id the UI gave it.
#[derive(Debug, Clone)]
pub struct ModelJob {
    pub id: u64,
    pub params: GearTrainParams,
}

/// A built model and what is known of it before any simulation.
#[derive(Debug, Clone)]
pub struct Built {
    pub model: Arc<Model>,
    pub theory: Arc<Theory>,
    /// The stiffness waves' harmonics and their shaft resultant (the harmonics view).
    pub excitation: Option<Arc<Excitation>>,
}

impl Built {
    /// Build the model of `params` and its theory (the library's own checks decide).
    pub fn new(params: &GearTrainParams) -> crate::Result<Self> {
        let model = Model::new(params)?;
        let theory = Theory::new(&model);
        let excitation = Excitation::new(&model).map(Arc::new);
        Ok(Built {
            model: Arc::new(model),
            theory: Arc::new(theory),
            excitation,
        })
    }

    /// The operating point `op` checked for this model: the rule every run of the library
    /// applies before it starts (`OperatingPoint::validate`, then the steps, time and memory
    /// limits of `solve::cost::check_run`), so the dashboard refuses what the command line
    /// refuses. A train the engines do not simulate yet runs nothing (the panes say why), so
    /// it has no run to price.
    pub fn check_point(&self, op: OperatingPoint, settings: &SolveSettings) -> crate::Result<()> {
        op.validate_for(self.model.stages())?;
        if crate::tui::study::require_simulated(&self.model).is_err() {
            return Ok(());
        }
        crate::solve::cost::check_run(&self.model, op, settings)
    }
}

#[derive(Debug, Clone)]
pub struct ModelMsg {
    pub id: u64,
    pub result: Result<Built, String>,
}

pub fn spawn(jobs: &Latest<ModelJob>, out: Sender<Report>) -> JoinHandle<()> {
    let jobs = jobs.jobs();
    spawn_worker("model", out.clone(), move || {
        while let Ok(job) = jobs.recv() {
            let result = Built::new(&job.params).map_err(|e| error_text(&e));
            let msg = Report::Model(ModelMsg { id: job.id, result });
            if !deliver(&out, msg, &Cancel::new()) {
                return;
            }
        }
    })
}
