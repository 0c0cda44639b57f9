//! Mesh stiffness (MODEL.md section 3): the single-pair stiffness `k_t` by a selectable method
//! and the rectangular mesh-stiffness wave built on it.

mod iso6336;
mod wave;

pub use iso6336::iso6336_single_stiffness;
pub use wave::RectangularWave;

use serde::{Deserialize, Serialize};

use crate::spelling::spelled;

/// How the single-pair stiffness `k_t` of a stage is obtained (a value in N/m is given as
/// `kt`, which overrides the method).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Serialize,
    Deserialize,
    Default,
    strum::Display,
    strum::IntoStaticStr,
    strum::VariantArray,
)]
#[serde(into = "&'static str", try_from = "String")]
#[strum(serialize_all = "lowercase")]
pub enum StiffnessMethod {
    /// ISO 6336-1 method B single stiffness (default).
    #[default]
    Iso6336,
}
spelled!(StiffnessMethod, "stiffness method");

impl StiffnessMethod {
    /// Every method, in the order the dashboard cycles through them.
    pub const ALL: &'static [StiffnessMethod] = <Self as strum::VariantArray>::VARIANTS;

    /// Single-pair stiffness [N/m] of a spur pair with teeth `za`, `zb`, face width [m]
    /// and pressure angle [rad].
    pub fn single_pair_stiffness(self, za: u32, zb: u32, face_width: f64, alpha0: f64) -> f64 {
        match self {
            StiffnessMethod::Iso6336 => iso6336_single_stiffness(za, zb, face_width, alpha0),
        }
    }
}
