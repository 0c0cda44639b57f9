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

/// The part of a record a sample belongs to, for the periodicity test: the first or the last
/// half of its whole system periods, or the middle period of an odd count (in neither half).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Half {
    First,
    Last,
    Middle,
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
    /// Ask for `[sum v, sum v^2]` of `u1'` and `u3'` over `n` uniform samples from `c_first`,
    /// the engine's sample spacing apart (`SolveSettings::samples_per_cycle`), all inside the
    /// segment and all in `half` of the record. Returns whether the engine sums them in closed
    /// form: it then hands them to [`Observer::sample_sums`] by the end of its `run`; otherwise
    /// the caller samples [`Segment::state_at`].
    fn request_sample_sums(&self, _c_first: f64, _n: u64, _half: Half) -> bool {
        false
    }
    /// The flow of the physical state over the whole segment, `d y(end) / d y(start)`, when the
    /// engine formed the segment from its own cached exponentials (the exact engine's whole
    /// substeps); `None` otherwise, and the caller forms `e^{A dtau}` itself.
    fn flow(&self) -> Option<nalgebra::Matrix6<f64>> {
        None
    }
}

/// Receives the solution segment by segment.
pub trait Observer {
    fn segment(&mut self, seg: &dyn Segment);
    /// Sample sums asked for with [`Segment::request_sample_sums`]: `samples` samples of `half`
    /// in all (one request's, or several added up) and their `[sum v, sum v^2]` per stage. They
    /// come after the segment they were asked on, or at the latest before the engine's `run`
    /// returns (whatever its outcome). An observer that hands segments on to others hands these
    /// on too.
    fn sample_sums(&mut self, _half: Half, _samples: u64, _sums: [[f64; 2]; 2]) {}
}
