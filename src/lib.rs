//! gearphase: dynamics and phase configuration of multi-stage spur gear trains.
//!
//! A two-stage spur gear train with backlash and time-varying mesh stiffness, in the
//! dimensionless form of docs/model.md: how the relative angular position (the *phase*) of the
//! two gears on the intermediate shaft changes the vibration of both meshes. What each stage
//! has is a [`stage::PerStage`] list, indexed by [`stage::Stage`].
//!
//! Data flows one way: [`params`] -> [`gear`], [`phase`], [`stiffness`] -> [`model`] ->
//! [`solve`] (the engines) -> [`measure`], [`orbit`] -> [`steady`] (the steady state) ->
//! [`sweep`]; the command line and the dashboard are views on top (features `cli`, `tui`,
//! `plot`; with `default-features = false` this is the physics alone). docs/design.md draws
//! the layers; the physics is specified in docs/model.md and cited by section in each module.
//!
//! ```
//! use gearphase::stage::Stage;
//! use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};
//!
//! // the paper's gear ratio 1 (12/24/12/24 teeth, module 3 mm, 400 N m)
//! let model = Model::new(&GearTrainParams::preset("ratio1")?)?;
//! // dimensionless mesh frequency Omega = 2 pi f_m1 / wn, phase in stage-II mesh cycles;
//! // the settings' steady-state mode (march by default) says how the steady state is found
//! let found = steady_state(&model, OperatingPoint::new(0.6, 0.0), &SolveSettings::default())?;
//! let ss = &found.state;
//! // RMS of each stage's dimensionless mesh velocity, u1' and u3'
//! let (u1, u3) = (ss.rms[Stage::I], ss.rms[Stage::II]);
//! assert!(ss.periodic && u1 > 0.0 && u3 > 0.0);
//! println!("RMS u1' {u1:.4}, u3' {u3:.4}, stage I {}, {}", ss.impact[Stage::I], found.path);
//! # Ok::<(), gearphase::Error>(())
//! ```
//!
//! Runs that share the engines' parts (a grid, a curve, a batch of one's own) go through a
//! [`Batch`]: `Batch::new(&model).steady_state(op, &settings)`. Long calls take a
//! [`solve::Cancel`] token.
//!
//! `examples/` holds a phase sweep, a custom gear set and an observer of one's own.

mod choices;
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
pub mod provenance;
pub mod report;
pub mod solve;
mod spelling;
pub mod stage;
pub mod steady;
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
pub use solve::{Batch, OperatingPoint, SolveSettings};
pub use steady::steady_state;

/// docs/design.md's example, compiled and run with the crate's doctests.
#[cfg(doctest)]
#[doc = include_str!("../docs/design.md")]
struct DesignDoc;
