//! The design explorer (docs/design-explorer.md): every two-stage tooth set that meets a total
//! ratio and the geometry, each at its best assembly phase for a speed band, ranked by what the
//! gearbox does over the band; in parts for a batch cluster, merged to the same outputs.
//!
//! The flow: [`DesignSpec`] (every input) -> [`Search`] -> [`enumerate`] the sets ->
//! [`run_search`] (each set [`evaluate`]d on the grid runner) -> [`SetOutcome`]s -> [`ranking`]
//! and the outputs ([`output`]). A shard runs the [`Shard::members`] of the enumeration and
//! writes a part file ([`journal::write_part`]); [`journal::merge_parts`] joins them.
//! [`objective`] holds the band-objective and phase-tolerance rules, for any command that picks
//! one phase for a band.

mod assembly;
mod enumerate;
mod evaluate;
pub mod exact;
#[cfg(feature = "plot")]
mod figure;
pub mod journal;
pub mod objective;
pub mod output;
mod rank;
mod search;
mod shard;
mod spec;

pub use assembly::{Assembly, assembly};
pub use enumerate::{Candidate, Enumeration, Refusals, SearchSpace, enumerate};
pub use evaluate::{
    BandPoint, Coexisting, EvalRules, FirstRow, Screening, SetEvaluation, evaluate, evaluate_cells,
    evaluate_screened, grid_points, screening_order,
};
#[cfg(feature = "plot")]
pub use figure::band_figure;
pub use rank::{check_screening, failed, kth_best, ranking};
pub use search::{SetOutcome, SetResult, SetSink, run_search};
pub use shard::Shard;
pub use spec::{Band, BandUnit, DesignSpec, Search, TOOL};
