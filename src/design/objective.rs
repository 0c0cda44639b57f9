//! The band-objective and phase-tolerance rules, kept in [`crate::measure::objective`] (below
//! `sweep`, whose band and robust optima use them too) and named here for the design search.

pub use crate::measure::objective::*;
