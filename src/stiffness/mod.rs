//! Mesh stiffness (docs/model.md section 3): the single-pair stiffness `k_t` by a selectable method
//! and the rectangular mesh-stiffness wave built on it.

mod iso6336;
mod wave;

pub use iso6336::iso6336_single_stiffness;
pub use wave::RectangularWave;

use serde::{Deserialize, Serialize};

/// How the single-pair stiffness `k_t` of a stage is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum StiffnessMethod {
    /// ISO 6336-1 method B single stiffness (default).
    #[default]
    Iso6336,
}

impl StiffnessMethod {
    pub const ALL: [StiffnessMethod; 1] = [StiffnessMethod::Iso6336];

    pub fn name(self) -> &'static str {
        match self {
            StiffnessMethod::Iso6336 => "iso6336",
        }
    }

    /// Single-pair stiffness [N/m] of a spur pair with teeth `za`, `zb`, face width [m]
    /// and pressure angle [rad].
    pub fn single_pair_stiffness(self, za: u32, zb: u32, face_width: f64, alpha0: f64) -> f64 {
        match self {
            StiffnessMethod::Iso6336 => iso6336_single_stiffness(za, zb, face_width, alpha0),
        }
    }
}

impl std::str::FromStr for StiffnessMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        StiffnessMethod::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("unknown stiffness method '{s}' (allowed: iso6336)"))
    }
}
