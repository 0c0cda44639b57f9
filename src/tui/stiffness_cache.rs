//! The stiffness view's sampled mesh curves, kept between frames. Sampling a geometric
//! method's curve (the energy method's above all) costs far more than drawing it, and the
//! samples change only with the model (gear set, stiffness method, TVMS settings), the
//! schedule's phase and the window drawn (its span and sample count), so a frame reuses the
//! last samples unless one of those changed. The samples are the library's
//! [`MeshSchedule::sample_stiffness_over`], unchanged.

use std::cell::{Cell, RefCell};
use std::sync::Arc;

use crate::Model;
use crate::solve::{MeshSchedule, MeshStiffnessSample};

/// The last samples and what they were sampled from.
#[derive(Default)]
pub struct StiffnessCurves {
    last: RefCell<Option<(CurveKey, Arc<[MeshStiffnessSample]>)>>,
    refreshes: Cell<u64>,
}

/// What the samples depend on. The model is held (not only its address), so a new model can
/// never reuse the address of the one sampled.
struct CurveKey {
    model: Arc<Model>,
    phase: u64,
    period: u64,
    span: u64,
    n: usize,
}

impl CurveKey {
    fn new(model: &Arc<Model>, schedule: &MeshSchedule, span: f64, n: usize) -> Self {
        CurveKey {
            model: model.clone(),
            phase: schedule.phase.to_bits(),
            period: schedule.period.to_bits(),
            span: span.to_bits(),
            n,
        }
    }

    fn same(&self, other: &CurveKey) -> bool {
        Arc::ptr_eq(&self.model, &other.model)
            && (self.phase, self.period, self.span, self.n)
                == (other.phase, other.period, other.span, other.n)
    }
}

impl StiffnessCurves {
    /// The mesh curves and rectangular waves of `model` over the first `span` stage-I cycles
    /// of `schedule` (built from `model`) at `n` instants: the last samples if they were taken
    /// from the same inputs, else sampled again.
    pub fn samples(
        &self,
        model: &Arc<Model>,
        schedule: &MeshSchedule,
        span: f64,
        n: usize,
    ) -> Arc<[MeshStiffnessSample]> {
        let key = CurveKey::new(model, schedule, span, n);
        let mut last = self.last.borrow_mut();
        if let Some((seen, samples)) = last.as_ref()
            && seen.same(&key)
        {
            return samples.clone();
        }
        let samples: Arc<[MeshStiffnessSample]> =
            schedule.sample_stiffness_over(model, span, n).into();
        self.refreshes.set(self.refreshes.get() + 1);
        *last = Some((key, samples.clone()));
        samples
    }

    /// How many times the curves were sampled (not taken from the last frame) so far.
    pub fn refreshes(&self) -> u64 {
        self.refreshes.get()
    }
}
