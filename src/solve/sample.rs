//! One sample of the dense output: the state at an instant, read by name.

use serde::Serialize;

use crate::stage::{Shaft, Stage};

/// Degrees of freedom of the state `[u1, u2, u3, u1', u2', u3']` (two stages: two meshes and a
/// shaft, `2n - 1`); the velocities follow the displacements.
pub const DOF: usize = 3;

/// One uniform sample of the steady state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Stage-I mesh cycles from the start of the run.
    pub cycles: f64,
    /// Dimensionless time `tau = wn t`.
    pub tau: f64,
    /// `[u1, u2, u3, u1', u2', u3']` (the named accessors below read it).
    pub y: [f64; 6],
    /// `k_j / kbar_j` per stage, by position.
    pub kappa: [f64; 2],
}

impl Sample {
    /// The mesh displacement of `stage`, `u_{2i-1}` (half clearances).
    pub fn mesh_displacement(&self, stage: Stage) -> f64 {
        self.y[stage.mesh_coordinate() - 1]
    }

    /// The mesh velocity of `stage`, `u_{2i-1}'` (per tau).
    pub fn mesh_velocity(&self, stage: Stage) -> f64 {
        self.y[DOF + stage.mesh_coordinate() - 1]
    }

    /// The twist of `shaft`, `u_{2i}`.
    pub fn shaft_twist(&self, shaft: Shaft) -> f64 {
        self.y[shaft.twist_coordinate() - 1]
    }

    /// The twist rate of `shaft`, `u_{2i}'`.
    pub fn shaft_twist_rate(&self, shaft: Shaft) -> f64 {
        self.y[DOF + shaft.twist_coordinate() - 1]
    }

    /// The relative mesh stiffness `k / kbar` of `stage`.
    pub fn stiffness(&self, stage: Stage) -> f64 {
        self.kappa[stage.index()]
    }
}
