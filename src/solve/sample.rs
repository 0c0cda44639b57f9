//! One sample of the dense output: the state at an instant, read by name.

use serde::Serialize;

use crate::model::{Staged, StateVector};
use crate::stage::{Shaft, Stage};

/// One uniform sample of the steady state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Stage-I mesh cycles from the start of the run.
    pub cycles: f64,
    /// Dimensionless time `tau = wn t`.
    pub tau: f64,
    /// `[u, u']` (the named accessors below read it).
    pub y: StateVector,
    /// `k_j / kbar_j` per stage, by position.
    pub kappa: Staged<f64>,
}

impl Sample {
    /// The mesh displacement of `stage`, `u_{2i-1}` (half clearances).
    pub fn mesh_displacement(&self, stage: Stage) -> f64 {
        self.y.mesh_displacement(stage)
    }

    /// The mesh velocity of `stage`, `u_{2i-1}'` (per tau).
    pub fn mesh_velocity(&self, stage: Stage) -> f64 {
        self.y.mesh_velocity(stage)
    }

    /// The twist of `shaft`, `u_{2i}`.
    pub fn shaft_twist(&self, shaft: Shaft) -> f64 {
        self.y.shaft_twist(shaft)
    }

    /// The twist rate of `shaft`, `u_{2i}'`.
    pub fn shaft_twist_rate(&self, shaft: Shaft) -> f64 {
        self.y.shaft_twist_rate(shaft)
    }

    /// The relative mesh stiffness `k / kbar` of `stage`.
    pub fn stiffness(&self, stage: Stage) -> f64 {
        self.kappa[stage.index()]
    }

    /// Number of stages.
    pub fn stages(&self) -> usize {
        self.kappa.len()
    }
}
