//! gearphase: dynamics and phase configuration of multi-stage spur gear trains.
//!
//! Data flows one way: [`params`] -> [`gear`], [`phase`], [`stiffness`] -> [`model`] ->
//! [`solve`] -> [`measure`] -> [`sweep`]; the command line and the dashboard are views on top.
//! The physics is specified in MODEL.md (kept beside the project) and cited in each module.

pub mod error;
pub mod gear;
pub mod io;
pub mod measure;
pub mod model;
pub mod params;
pub mod phase;
#[cfg(feature = "plot")]
pub mod plot;
pub mod report;
pub mod solve;
mod spelling;
pub mod stiffness;
pub mod sweep;
#[cfg(feature = "tui")]
pub mod tui;

pub use error::{Error, Result};
pub use model::Model;
pub use params::GearTrainParams;
pub use solve::{OperatingPoint, SolveSettings, steady_state};
