//! Estimate of a sweep's cost before it starts, so absurd grids are refused up front.

use serde::Serialize;

use super::plan::SweepPlan;
use crate::error::{Error, Hint, Result};
use crate::solve::cost::{SECONDS_PER_RK_STEP, record_memory_bytes};
use crate::solve::{Engine, SolveSettings};

pub use crate::numfmt::human_duration;

/// CPU seconds per stage-I mesh cycle of the exact engine besides its substeps: the stiffness
/// switches and contact crossings of the cycle (docs/estimates.md).
pub const EXACT_SECONDS_PER_CYCLE: f64 = 0.8e-6;
/// CPU seconds per substep of the exact engine (about one per radian of the fastest mode).
pub const EXACT_SECONDS_PER_SUBSTEP: f64 = 2.0e-8;
/// CPU seconds per sample of the recorded window (`samples_per_cycle` per record cycle).
pub const SECONDS_PER_SAMPLE: f64 = 2.0e-9;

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
    /// A solve costs, per stage-I cycle of transient and record: Runge-Kutta's `steps_per_cycle`
    /// steps, or the exact engine's fixed cost per cycle plus its substeps, about one per radian
    /// of the fastest mode (`2 pi / Omega x fastest_rate` per cycle), which dominate at small
    /// Omega; and per record cycle its `samples_per_cycle` samples. The constants are measured
    /// CPU times (docs/estimates.md); the wall time assumes the threads have the cores to
    /// themselves.
    pub fn estimate(
        plan: &SweepPlan,
        settings: &SolveSettings,
        period: u32,
        threads: usize,
        fastest_rate: f64,
    ) -> Self {
        let per_omega = plan.solves() as f64 / plan.omegas.len().max(1) as f64;
        Self::of_points(
            &plan.omegas,
            per_omega,
            settings,
            period,
            threads,
            fastest_rate,
        )
    }

    /// [`Budget::estimate`] from counts: `per_omega` solves at each of `omegas`, without a plan
    /// (so a request for billions of points is priced before anything is allocated for it).
    pub fn of_points(
        omegas: &[f64],
        per_omega: f64,
        settings: &SolveSettings,
        period: u32,
        threads: usize,
        fastest_rate: f64,
    ) -> Self {
        let (transient, record) = settings.window(period);
        let cycles = transient + record;
        let solves = (per_omega * omegas.len() as f64).min(u64::MAX as f64) as u64;
        let per_cycle = |omega: f64| match settings.engine {
            Engine::Rk => settings.steps_per_cycle as f64 * SECONDS_PER_RK_STEP,
            Engine::Exact => {
                let substeps = 2.0 * std::f64::consts::PI / omega * fastest_rate;
                EXACT_SECONDS_PER_CYCLE + substeps * EXACT_SECONDS_PER_SUBSTEP
            }
        };
        let sampling = record as f64 * settings.samples_per_cycle as f64 * SECONDS_PER_SAMPLE;
        let cpu = omegas
            .iter()
            .map(|&w| per_omega * (cycles as f64 * per_cycle(w) + sampling))
            .sum::<f64>();
        // rows: one per solve at most (several starts may each find a state); and the records of
        // the solves running at once
        let in_flight =
            (threads.max(1) as u64).saturating_mul(record_memory_bytes(settings, record, period));
        let memory = solves
            .saturating_mul(BYTES_PER_ROW)
            .saturating_add(in_flight);
        Budget {
            solves,
            cycles_per_solve: cycles,
            cpu_seconds: cpu,
            wall_seconds: cpu / threads.max(1) as f64,
            memory_bytes: memory,
        }
    }

    /// Refuse the sweep when it exceeds the limits (unless `force`, [`Hint::Force`]).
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
                    "too large: the limit is {} and {} GiB",
                    human_duration(MAX_WALL_SECONDS),
                    MAX_MEMORY_BYTES >> 30
                ),
            )
            .hinted([Hint::FewerPoints, Hint::ShorterRun, Hint::Force]));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::Engine;
    use crate::sweep::Mode;

    fn plan(omegas: Vec<f64>) -> SweepPlan {
        SweepPlan {
            omegas,
            phases: vec![0.0, 0.25],
            mode: Mode::Independent,
        }
    }

    /// RK's cost does not depend on Omega (a fixed count per cycle); the exact engine's grows
    /// as its substeps, `2 pi / Omega x rate` per cycle; both pay for the record's samples.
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
        // default window: 300 + 200 cycles, 512 samples (and RK steps) per cycle
        let (c, record, s) = (500.0, 200.0, 512.0);
        let sampling = record * s * SECONDS_PER_SAMPLE;
        for w in [0.001, 0.01, 0.8] {
            let rk = 2.0 * (c * s * SECONDS_PER_RK_STEP + sampling);
            assert!((cost(Engine::Rk, w) - rk).abs() < 1e-12 * rk);
            let sub = 2.0 * std::f64::consts::PI / w * rate;
            let want =
                2.0 * (c * (EXACT_SECONDS_PER_CYCLE + sub * EXACT_SECONDS_PER_SUBSTEP) + sampling);
            assert!(
                (cost(Engine::Exact, w) - want).abs() < 1e-12 * want,
                "Omega {w}"
            );
        }
        assert!(cost(Engine::Exact, 0.001) > 50.0 * cost(Engine::Exact, 0.8));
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
