//! Sweeps over operating points on `rayon`: the (Omega, phi) grid runner and the phase sweep.

mod grid;
mod phase;

pub use grid::{GridCell, Progress, run_grid};
pub use phase::{PhaseSweep, phase_sweep};
