//! gearphase: dynamics and phase configuration of multi-stage spur gear trains.
//!
//! A two-stage spur gear train with backlash and time-varying mesh stiffness, in the
//! dimensionless form of docs/model.md: how the relative angular position (the *phase*) of the
//! two gears on the intermediate shaft changes the vibration of both meshes.
//!
//! Data flows one way: [`params`] -> [`gear`], [`phase`], [`stiffness`] -> [`model`] ->
//! [`solve`] -> [`measure`] -> [`sweep`]; the command line and the dashboard are views on top
//! (features `cli`, `tui`, `plot`; with `default-features = false` this is the physics alone).
//! The physics is specified in docs/model.md and cited by section in each module.
//!
//! ```
//! use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};
//!
//! // the paper's gear ratio 1 (12/24/12/24 teeth, module 3 mm, 400 N m)
//! let model = Model::new(&GearTrainParams::preset("ratio1")?)?;
//! // dimensionless mesh frequency Omega = 2 pi f_m1 / wn, phase in stage-II mesh cycles
//! let ss = steady_state(&model, OperatingPoint::new(0.6, 0.0), &SolveSettings::default())?;
//! let [u1, u3] = ss.rms; // RMS of the dimensionless mesh velocities u1' and u3'
//! assert!(ss.periodic && u1 > 0.0 && u3 > 0.0);
//! println!("RMS u1' {u1:.4}, u3' {u3:.4}, stage I {}", ss.impact[0]);
//! # Ok::<(), gearphase::Error>(())
//! ```
//!
//! `examples/` holds a phase sweep, a custom gear set and an observer of one's own.

pub mod design;
pub mod error;
pub mod gear;
// Output helpers of the binary (atomic files, CSV series); not part of the API.
#[doc(hidden)]
pub mod io;
pub mod measure;
pub mod model;
pub mod numfmt;
pub mod orbit;
pub mod params;
pub mod phase;
// The binary's figures; not part of the API.
#[cfg(feature = "plot")]
#[doc(hidden)]
pub mod plot;
pub mod report;
pub mod solve;
mod spelling;
pub mod stiffness;
pub mod sweep;
// The dashboard, public for the binary and its tests; not part of the API.
#[cfg(feature = "tui")]
#[doc(hidden)]
pub mod tui;
pub mod units;

pub use error::{Error, Result};
pub use model::Model;
pub use params::GearTrainParams;
pub use solve::{OperatingPoint, SolveSettings, steady_state};
