//! What an engine hands to whoever watches a simulation: one step or segment at a time.

use crate::model::Contact;
use crate::model::{Staged, StateVector};
use crate::stage::MAX_STAGES;

/// Exact integrals over one segment, in stage-I mesh cycles `c`: its length and, for each
/// stage's mesh velocity (`u1'`, `u3'`, ... in stage order; entries past the train's stages are
/// 0), `int v dc` and `int v^2 dc` (the exact engine's closed-form RMS).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SegmentIntegrals {
    pub duration: f64,
    pub sum: [f64; MAX_STAGES],
    pub sumsq: [f64; MAX_STAGES],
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
    /// Contact region per stage.
    fn contact(&self) -> Staged<Contact>;
    /// `k_j / kbar_j` per stage.
    fn kappa(&self) -> Staged<f64>;
    /// State `[u, u']` at `c` in `[start, end]`.
    fn state_at(&self, c: f64) -> StateVector;
    /// Exact integrals over the segment, when the engine provides them (asked for with
    /// `SolveSettings::rms = Exact`).
    fn integrals(&self) -> Option<SegmentIntegrals> {
        None
    }
    /// Ask for `[sum v, sum v^2]` of every mesh velocity over `n` uniform samples from `c_first`,
    /// the engine's sample spacing apart (`SolveSettings::samples_per_cycle`), all inside the
    /// segment and all in `half` of the record. Returns whether the engine sums them in closed
    /// form: it then hands them to [`Observer::sample_sums`] by the end of its `run`; otherwise
    /// the caller samples [`Segment::state_at`].
    fn request_sample_sums(&self, _c_first: f64, _n: u64, _half: Half) -> bool {
        false
    }
    /// The flow of the physical state over the whole segment, `d y(end) / d y(start)`, when the
    /// engine formed the segment from its own cached exponentials (the exact engine's whole
    /// substeps): written to `out` column-major, `M x M` with `M = 2 dof` (`out` holds at least
    /// `M^2` values), and `true`; `false` otherwise (`out` untouched), and the caller forms
    /// `e^{A dtau}` itself. Allocates nothing.
    fn flow_into(&self, _out: &mut [f64]) -> bool {
        false
    }
}

/// Receives the solution segment by segment.
pub trait Observer {
    fn segment(&mut self, seg: &dyn Segment);
    /// Sample sums asked for with [`Segment::request_sample_sums`]: `samples` samples of `half`
    /// in all (one request's, or several added up) and their `[sum v, sum v^2]` per stage (one
    /// entry per stage, stage order). They
    /// come after the segment they were asked on, or at the latest before the engine's `run`
    /// returns (whatever its outcome). An observer that hands segments on to others hands these
    /// on too.
    fn sample_sums(&mut self, _half: Half, _samples: u64, _sums: &[[f64; 2]]) {}
}
