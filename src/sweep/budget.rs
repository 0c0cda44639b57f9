//! Estimate of a sweep's cost before it starts, so absurd grids are refused up front.

use serde::Serialize;

use super::plan::SweepPlan;
use crate::error::{Error, Result};
use crate::solve::SolveSettings;

/// Seconds per Runge-Kutta step of the reference engine on one core (measured with
/// `gearphase sweep` on this project's 2-core build machine: ~30 ms per 500-cycle x 512-step
/// steady state, rounded up). Used for every engine, so faster engines get a safe upper bound.
pub const SECONDS_PER_RK_STEP: f64 = 2.5e-7;

/// Bytes kept per result row (row, journal and output buffers), rounded up.
pub const BYTES_PER_ROW: u64 = 512;

/// Estimated wall time above which a sweep is refused without `--force` [s] (12 hours).
pub const MAX_WALL_SECONDS: f64 = 12.0 * 3600.0;

/// Estimated memory above which a sweep is refused without `--force` [bytes] (2 GiB).
pub const MAX_MEMORY_BYTES: u64 = 2 << 30;

/// What a sweep will cost.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Budget {
    pub solves: u64,
    /// Stage-I mesh cycles integrated per solve (transient + record, whole system periods).
    pub cycles_per_solve: u64,
    pub cpu_seconds: f64,
    pub wall_seconds: f64,
    pub memory_bytes: u64,
}

impl Budget {
    /// Estimate for `plan` at system period `period` (stage-I cycles) on `threads` workers.
    pub fn estimate(
        plan: &SweepPlan,
        settings: &SolveSettings,
        period: u32,
        threads: usize,
    ) -> Self {
        let (transient, record) = settings.window(period);
        let cycles = transient + record;
        let solves = plan.solves();
        let cpu =
            solves as f64 * cycles as f64 * settings.steps_per_cycle as f64 * SECONDS_PER_RK_STEP;
        // rows: one per solve at most (several starts may each find a state)
        let memory = solves.saturating_mul(BYTES_PER_ROW);
        Budget {
            solves,
            cycles_per_solve: cycles,
            cpu_seconds: cpu,
            wall_seconds: cpu / threads.max(1) as f64,
            memory_bytes: memory,
        }
    }

    /// Refuse the sweep when it exceeds the limits (unless `force`).
    pub fn check(&self, force: bool) -> Result<()> {
        if force {
            return Ok(());
        }
        if self.wall_seconds > MAX_WALL_SECONDS || self.memory_bytes > MAX_MEMORY_BYTES {
            return Err(Error::invalid(
                "grid",
                format!(
                    "{} steady states of {} mesh cycles (estimated {} on this machine, {:.1} GiB)",
                    self.solves,
                    self.cycles_per_solve,
                    human_duration(self.wall_seconds),
                    self.memory_bytes as f64 / (1u64 << 30) as f64
                ),
                &format!(
                    "too large: the limit is {} and {} GiB; use fewer points, shorter --transient-cycles/--record-cycles, or --force to run it anyway",
                    human_duration(MAX_WALL_SECONDS),
                    MAX_MEMORY_BYTES >> 30
                ),
            ));
        }
        Ok(())
    }
}

/// `90 s`, `12.5 min`, `3.2 h`, `4.1 days`.
pub fn human_duration(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{seconds:.0} s")
    } else if seconds < 7200.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 2.0 * 86400.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.1} days", seconds / 86400.0)
    }
}
