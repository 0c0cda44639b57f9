//! The stiffness view's samples (key `K`): the library's mesh curves `k(s)` and rectangular
//! waves ([`MeshSchedule::sample_stiffness_over`]) over the phasing window at the current
//! phase. Sampling a geometric method's curve costs far more than a frame (the energy method's
//! above all), so it runs here whenever what the view shows changes (the model, the phase, the
//! window or the pane's width), never in draw.

use std::sync::Arc;
use std::thread::JoinHandle;

use crossbeam_channel::Sender;

use super::{Cancel, Latest, Report, deliver, spawn_worker};
use crate::Model;
use crate::solve::{MeshSchedule, MeshStiffnessSample};

/// What the samples depend on. The model is compared by identity: a new model is a new key.
#[derive(Debug, Clone)]
pub struct StiffnessKey {
    pub model: Arc<Model>,
    pub phase: f64,
    /// Stage-I cycles from the period start.
    pub span: f64,
    /// Samples over the span, both ends included.
    pub n: usize,
}

impl PartialEq for StiffnessKey {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.model, &other.model)
            && (self.phase.to_bits(), self.span.to_bits(), self.n)
                == (other.phase.to_bits(), other.span.to_bits(), other.n)
    }
}

/// The samples of `key` with the stiffness range of each stage (for the axes).
#[derive(Debug, Clone)]
pub struct StiffnessSamples {
    pub key: StiffnessKey,
    pub samples: Arc<[MeshStiffnessSample]>,
    /// Per stage: the curve's and the wave's range, padded by 5 % (a constant one by 0.1 %).
    pub bounds: Vec<[f64; 2]>,
}

impl StiffnessSamples {
    /// Sample `key` with the library.
    pub fn of(key: StiffnessKey) -> Self {
        let schedule = MeshSchedule::new(&key.model, key.phase);
        let samples: Arc<[MeshStiffnessSample]> = schedule
            .sample_stiffness_over(&key.model, key.span, key.n)
            .into();
        let stages = samples.first().map_or(0, |s| s.curve.len());
        let bounds = (0..stages).map(|j| level_bounds(&samples, j)).collect();
        StiffnessSamples {
            key,
            samples,
            bounds,
        }
    }
}

/// Stage `j`'s stiffness range over the samples, padded by 5 % (a constant one by 0.1 %).
fn level_bounds(samples: &[MeshStiffnessSample], j: usize) -> [f64; 2] {
    let values = samples.iter().flat_map(|s| [s.curve[j], s.rect[j]]);
    let lo = values.clone().fold(f64::MAX, f64::min);
    let hi = values.fold(f64::MIN, f64::max);
    let pad = 0.05 * (hi - lo).max(1e-3 * hi.abs());
    [lo - pad, hi + pad]
}

#[derive(Debug, Clone)]
pub struct StiffnessMsg(pub Arc<StiffnessSamples>);

pub fn spawn(jobs: &Latest<StiffnessKey>, out: Sender<Report>) -> JoinHandle<()> {
    let jobs = jobs.jobs();
    spawn_worker("stiffness", out.clone(), move || {
        while let Ok(key) = jobs.recv() {
            let msg = Report::Stiffness(StiffnessMsg(Arc::new(StiffnessSamples::of(key))));
            if !deliver(&out, msg, &Cancel::new()) {
                return;
            }
        }
    })
}
