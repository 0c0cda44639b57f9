//! Why a periodic orbit was not found: each failure says what was met and where.

use crate::error::{Error, Hint};
use crate::stage::Stage;

/// The typed failure of [`super::shoot`].
#[derive(Debug, thiserror::Error)]
pub enum OrbitError {
    /// A parameter of the shooting itself or of the model is out of range.
    #[error(transparent)]
    Invalid(Error),
    /// Newton stopped without reaching the tolerance.
    #[error(
        "Newton did not converge: scaled residual {residual:.3e} after {iterations} iterations \
         ({reason})"
    )]
    NotConverged {
        iterations: u32,
        residual: f64,
        tolerance: f64,
        reason: String,
        /// The last iterate.
        state: [f64; 6],
    },
    /// The orbit crosses a backlash boundary tangentially: the period map is not smooth there.
    #[error(
        "the orbit grazes the backlash boundary of stage {} at mesh cycle {cycles:.6} \
         (relative velocity {relative_velocity:.2e}, tangential below {tolerance:.0e}): \
         its monodromy and Floquet multipliers are one-sided there; move Omega or the phase",
        .stage.number()
    )]
    Grazing {
        stage: Stage,
        cycles: f64,
        relative_velocity: f64,
        tolerance: f64,
    },
    /// The propagation from an iterate blew up.
    #[error("the period map from {}: {source}", iterate(*iteration))]
    Diverged {
        iteration: u32,
        #[source]
        source: Error,
    },
}

impl OrbitError {
    /// The settings that might find the orbit: a start nearer to it, or another period.
    pub fn hints(&self) -> Vec<Hint> {
        match self {
            OrbitError::Invalid(e) | OrbitError::Diverged { source: e, .. } => e.hints().to_vec(),
            OrbitError::NotConverged { .. } => vec![Hint::MarchedStart, Hint::PeriodMultiple],
            OrbitError::Grazing { .. } => Vec::new(),
        }
    }
}

impl From<Error> for OrbitError {
    fn from(e: Error) -> Self {
        OrbitError::Invalid(e)
    }
}

/// How an iterate is named in messages: the 0th is the start state.
fn iterate(iteration: u32) -> String {
    match iteration {
        0 => "the start state".to_string(),
        n => format!("Newton iterate {n}"),
    }
}
