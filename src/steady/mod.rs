//! The steady state: the layer above the engines (`solve`), the measurements (`measure`) and
//! the periodic orbits (`orbit`). One entry, [`steady_state`] (or [`Batch::steady_state`] for
//! runs that share the engines' parts), honours `SolveSettings::steady`: marching (transient,
//! then record), shooting the periodic orbit, or `auto`, shooting checked against marching
//! (docs/orbits.md, "Steady states by shooting").

mod shoot;

pub use shoot::{
    AUTO_START_RESIDUAL, CLOSE_DISTANCE, MAX_ATTEMPTS, MAX_PERIOD_MULTIPLE, RETRY_DROP,
    SHORT_TRANSIENT_CYCLES, START_RESIDUAL, STEADY_NEWTON_ITERATIONS,
};

use serde::Serialize;

use crate::error::Result;
pub(crate) use crate::measure::march_on;
use crate::measure::{SteadyState, march};
use crate::model::Model;
use crate::orbit::Critical;
use crate::solve::{Batch, OperatingPoint, SolveSettings, Steady};

crate::spelling::spelled! {
    /// Which way a steady state was found; the JSON and CSV key is `steady`.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "kebab-case")]
    pub enum SteadyPath for "steady path" {
        /// Marched (steady-state mode `march`).
        #[default]
        March,
        /// Shot (mode `shoot`).
        Shoot,
        /// Mode `auto` kept the shot orbit.
        AutoShoot,
        /// Mode `auto` fell back to marching.
        AutoMarch,
    }
}

impl SteadyPath {
    /// Whether the measured record is a shot orbit's.
    pub fn shot(self) -> bool {
        matches!(self, SteadyPath::Shoot | SteadyPath::AutoShoot)
    }
}

/// What the shooting found, for the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShotOrbit {
    pub period_multiple: u32,
    /// The orbit's period in stage-I mesh cycles.
    pub period_cycles: u32,
    pub max_multiplier: f64,
    pub stable: bool,
    pub critical: Critical,
    /// Newton iterations of every multiple tried, summed.
    pub newton_iterations: u32,
    pub residual: f64,
    /// Scaled distance of the marched state from the orbit state: after the short transient
    /// (`shoot`), or where `auto` stopped marching towards the orbit.
    pub marched_distance: f64,
    /// Stage-I cycles marched from the start before the state came within `CLOSE_DISTANCE`
    /// of the orbit (`auto`; null when it did not within the transient, or with `shoot`).
    pub approached_in: Option<u64>,
}

/// A steady state and how it was found.
#[derive(Debug, Clone)]
pub struct SteadyOutcome {
    pub state: SteadyState,
    pub path: SteadyPath,
    /// The orbit shot (also the rejected one behind `auto-march`, when shooting converged).
    pub orbit: Option<ShotOrbit>,
    /// Why `auto` fell back to marching.
    pub fallback: Option<String>,
}

/// The steady state of `model` at `op` the way `settings.steady` says: marched, shot, or
/// `auto`. A run of its own; [`Batch::steady_state`] shares the engines' parts between runs.
pub fn steady_state(
    model: &Model,
    op: OperatingPoint,
    settings: &SolveSettings,
) -> Result<SteadyOutcome> {
    Batch::new(model).steady_state(op, settings)
}

impl Batch<'_> {
    /// [`steady_state`] of the batch's model, on the batch's shared parts (the same results,
    /// to the bit).
    pub fn steady_state(
        &self,
        op: OperatingPoint,
        settings: &SolveSettings,
    ) -> Result<SteadyOutcome> {
        settings.validate()?;
        match settings.steady {
            Steady::March => Ok(SteadyOutcome {
                state: march(self, op, settings)?,
                path: SteadyPath::March,
                orbit: None,
                fallback: None,
            }),
            Steady::Shoot => shoot::shoot(self, op, settings),
            Steady::Auto => shoot::auto(self, op, settings),
        }
    }
}
