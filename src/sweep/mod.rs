//! Sweeps over operating points on `rayon`: the (Omega, phi) grid runner, the phase sweep,
//! frequency sweeps (independent, continuation, several starts), their maps and output tables.

mod budget;
mod findings;
mod grid;
mod journal;
mod map_responses;
mod maps;
mod multistart;
mod phase;
mod phase_map;
mod plan;
mod range;
mod responses;
mod run;
mod table;
mod torus;
mod torus_sweep;

pub use budget::{Budget, human_duration};
pub use findings::{Findings, PEAK_PROMINENCE, Peak};
pub use grid::{GridCell, Progress, run_grid};
pub use journal::Journal;
pub use map_responses::{
    CellResponse, JUMP_RATIO, JUMP_STEP, MapResponses, RowResponses, map_responses,
    responses_budget, screen_rows, screen_sweep_rows, several_at, sweep_responses,
};
pub use maps::{
    BandPhase, BranchDifference, DEFAULT_TOLERANCE_FRACTION, OptimalDistribution, PhaseStats,
    band_phase, branch_differences, optimal_distribution, periodic_phase_grid, resonance_peaks,
    robust_optima,
};
pub use multistart::{
    distinct_states, poincare_distance, same_steady_state, spread_initial_states,
};
pub use phase::{PhaseSweep, phase_sweep};
pub use phase_map::{PhaseMap, phase_map};
pub use plan::{Continuation, Direction, Distinctness, Mode, SweepPlan, SweepRow};
pub use range::{Axis, parse_axis};
pub use responses::{
    MAX_STATES_PER_PHASE, Response, Responses, RobustOptimum, find_responses, find_responses_seeded,
};
pub use run::{RowSink, run_sweep};
pub use table::{
    fingerprint, journal_fingerprint, parse_csv, read_journal, sweep_header, write_csv,
    write_journal, write_result_csv,
};
pub use torus::{MAX_TORUS_NODES, OptimalSet, TorusGrid, TorusWorth, torus_optima};
pub use torus_sweep::{TorusRow, torus_phase_sets, torus_sweep, write_torus_csv};
