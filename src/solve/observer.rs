//! What an engine hands to whoever watches a simulation: one step or segment at a time.

use crate::model::Contact;

/// Exact integrals over one segment, in stage-I mesh cycles `c`: its length and, for `u1'` and
/// `u3'`, `int v dc` and `int v^2 dc` (the exact engine's closed-form RMS).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SegmentIntegrals {
    pub duration: f64,
    pub sum: [f64; 2],
    pub sumsq: [f64; 2],
}

/// A stretch of the solution on which contact regions and stiffness are constant, with dense
/// output. Times in absolute stage-I mesh cycles.
pub trait Segment {
    fn start(&self) -> f64;
    fn end(&self) -> f64;
    fn contact(&self) -> [Contact; 2];
    fn kappa(&self) -> [f64; 2];
    /// State `[u1, u2, u3, u1', u2', u3']` at `c` in `[start, end]`.
    fn state_at(&self, c: f64) -> [f64; 6];
    /// Exact integrals over the segment, when the engine provides them (asked for with
    /// `SolveSettings::rms = Exact`).
    fn integrals(&self) -> Option<SegmentIntegrals> {
        None
    }
    /// `[sum v, sum v^2]` for `u1'` and `u3'` over `n` uniform samples from `c_first`, the
    /// engine's sample spacing apart (`SolveSettings::samples_per_cycle`), all inside the
    /// segment, when the engine sums them in closed form; otherwise the caller samples
    /// [`Segment::state_at`]. The engine may defer them ([`SampleSums::Deferred`]): it then
    /// hands them, added up with others of the same `tag`, to [`Observer::deferred_sums`]
    /// before its `run` returns.
    fn sample_sums(&self, _c_first: f64, _n: u64, _tag: u8) -> Option<SampleSums> {
        None
    }
}

/// Closed-form sample sums, now or at the end of the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SampleSums {
    Now([[f64; 2]; 2]),
    Deferred,
}

/// Receives the solution segment by segment.
pub trait Observer {
    fn segment(&mut self, seg: &dyn Segment);
    /// Deferred [`Segment::sample_sums`] of `tag`: `samples` samples in all, and their sums.
    fn deferred_sums(&mut self, _tag: u8, _samples: u64, _sums: [[f64; 2]; 2]) {}
}
