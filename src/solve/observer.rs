//! What an engine hands to whoever watches a simulation: one step or segment at a time.

use crate::model::Contact;

/// A stretch of the solution on which contact regions and stiffness are constant, with dense
/// output. Times in absolute stage-I mesh cycles.
pub trait Segment {
    fn start(&self) -> f64;
    fn end(&self) -> f64;
    fn contact(&self) -> [Contact; 2];
    fn kappa(&self) -> [f64; 2];
    /// State `[u1, u2, u3, u1', u2', u3']` at `c` in `[start, end]`.
    fn state_at(&self, c: f64) -> [f64; 6];
}

/// Receives the solution segment by segment.
pub trait Observer {
    fn segment(&mut self, seg: &dyn Segment);
}
