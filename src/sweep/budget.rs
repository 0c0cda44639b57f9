//! Estimate of a sweep's cost before it starts, so absurd grids are refused up front.

use serde::Serialize;

use super::plan::SweepPlan;
use crate::error::{Error, Result};
use crate::solve::{Engine, SolveSettings};

/// Seconds per Runge-Kutta step of the reference engine on one core, measured and rounded up
/// (docs/engine-perf.md, "Calibrated constants"). Used for every engine, so faster engines get a
/// safe upper bound.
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
    /// Estimate for `plan` at system period `period` (stage-I cycles) on `threads` workers, for a
    /// model whose fastest mode is `fastest_rate` ([`crate::Model::fastest_rate`]).
    ///
    /// A solve is counted as `cycles x steps` reference steps: Runge-Kutta's `steps_per_cycle`, or
    /// for the exact engine the larger of that and its substeps, about one per radian of the
    /// fastest mode (`2 pi / Omega x fastest_rate` per cycle), which outnumber the steps setting
    /// at small Omega (below about 0.02 for the presets at 512).
    pub fn estimate(
        plan: &SweepPlan,
        settings: &SolveSettings,
        period: u32,
        threads: usize,
        fastest_rate: f64,
    ) -> Self {
        let (transient, record) = settings.window(period);
        let cycles = transient + record;
        let solves = plan.solves();
        let per_omega = solves as f64 / plan.omegas.len().max(1) as f64;
        let steps = |omega: f64| {
            let fixed = settings.steps_per_cycle as f64;
            match settings.engine {
                Engine::Rk => fixed,
                Engine::Exact => fixed.max(2.0 * std::f64::consts::PI / omega * fastest_rate),
            }
        };
        let cpu = plan
            .omegas
            .iter()
            .map(|&w| per_omega * cycles as f64 * steps(w) * SECONDS_PER_RK_STEP)
            .sum::<f64>();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Mode;

    fn plan(omegas: Vec<f64>) -> SweepPlan {
        SweepPlan {
            omegas,
            phases: vec![0.0, 0.25],
            mode: Mode::Independent,
        }
    }

    /// RK's cost does not depend on Omega (a fixed count per cycle); the exact engine's grows
    /// as its substeps, `2 pi / Omega x rate` per cycle, once they outnumber the steps setting.
    #[test]
    fn exact_engine_budget_counts_its_substeps_at_small_omega() {
        let rate = 1.7;
        let settings = |engine| SolveSettings {
            engine,
            ..SolveSettings::default()
        };
        let cost = |engine, w: f64| {
            Budget::estimate(&plan(vec![w]), &settings(engine), 2, 1, rate).cpu_seconds
        };
        let (s, c) = (512.0, 500.0);
        for w in [0.001, 0.01, 0.8] {
            assert_eq!(cost(Engine::Rk, w), 2.0 * c * s * SECONDS_PER_RK_STEP);
            let sub = (2.0 * std::f64::consts::PI / w * rate).max(s);
            let want = 2.0 * c * sub * SECONDS_PER_RK_STEP;
            assert!(
                (cost(Engine::Exact, w) - want).abs() < 1e-12 * want,
                "Omega {w}"
            );
        }
        // a grid sums its Omegas
        let both = Budget::estimate(
            &plan(vec![0.001, 0.8]),
            &settings(Engine::Exact),
            2,
            1,
            rate,
        );
        let sum = cost(Engine::Exact, 0.001) + cost(Engine::Exact, 0.8);
        assert!((both.cpu_seconds - sum).abs() < 1e-12 * sum);
    }
}
