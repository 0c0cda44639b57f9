//! Estimate of a sweep's cost before it starts, so absurd grids are refused up front: the
//! per-run cost model of `solve::cost` summed over the grid, with the memory its runs hold at
//! once and `auto`'s lengthened transient as a bound (docs/estimates.md, docs/limits.md).

use serde::Serialize;

use super::plan::SweepPlan;
use crate::error::{Error, Hint, Result};
use crate::solve::cost::{BASE_BYTES, KEPT, RunCost, gib, memory_limit};
use crate::solve::{Engine, SolveSettings, Steady};
use crate::steady::SETTLE_FACTOR;

pub use crate::numfmt::human_duration;

/// Bytes kept per result row (row, journal and output buffers), rounded up.
pub const BYTES_PER_ROW: u64 = 512;

/// Estimated wall time above which a sweep is refused without `--force` [s] (12 hours).
pub const MAX_WALL_SECONDS: f64 = 12.0 * 3600.0;

/// What a sweep will cost.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Budget {
    pub solves: u64,
    /// Stage-I mesh cycles integrated per solve (transient + record, whole system periods).
    pub cycles_per_solve: u64,
    pub cpu_seconds: f64,
    pub wall_seconds: f64,
    /// The wall time if `auto` lengthens every transient to its bound
    /// ([`lengthened_cycles`]); equal to `wall_seconds` for `march` and `shoot`.
    pub wall_seconds_bound: f64,
    /// Peak memory: the process, the runs in flight, the Omegas' shared parts kept and rows.
    pub memory_bytes: u64,
}

/// The share of `auto` runs of the Runge-Kutta engine (which marches, never shoots) priced at
/// their lengthened bound: about 0.4 of the points of the presets' maps do not settle or
/// repeat within the default window (docs/orbits.md). The exact engine's `auto` is priced at
/// the nominal window: its shots, which skip most of the transient, pay for the lengthened
/// marches (measured within 2x, docs/limits.md).
pub const RK_AUTO_LENGTHENED_SHARE: f64 = 0.4;

/// The stage-I cycles integrated and recorded by one `auto` run whose record never repeats:
/// the transient lengthened to [`SETTLE_FACTOR`] times the one asked for, each lengthening (at
/// least a doubling, so at most `1 + ceil(log2 SETTLE_FACTOR)` records) recording again from
/// its start (`steady::settle`). `(cycles, records)` for a window `(transient, record)`.
pub fn lengthened_cycles(transient: u64, record: u64) -> (u64, u64) {
    let records = 1 + u64::from(SETTLE_FACTOR.next_power_of_two().trailing_zeros());
    (
        SETTLE_FACTOR * transient + records * record,
        records * record,
    )
}

/// `310 MiB` below a GiB, else `3.97 GiB`.
pub fn human_bytes(bytes: u64) -> String {
    let mib = bytes as f64 / (1u64 << 20) as f64;
    if mib < 1024.0 {
        format!("{mib:.0} MiB")
    } else {
        format!("{:.2} GiB", mib / 1024.0)
    }
}

impl Budget {
    /// Estimate for `plan` at system period `period` (stage-I cycles) on `threads` workers, for a
    /// model whose fastest mode is `fastest_rate` ([`crate::Model::fastest_rate`]).
    pub fn estimate(
        plan: &SweepPlan,
        model: &crate::Model,
        settings: &SolveSettings,
        threads: usize,
        fastest_rate: f64,
    ) -> Self {
        let per_omega = plan.solves() as f64 / plan.omegas.len().max(1) as f64;
        Self::of_points(
            &plan.omegas,
            per_omega,
            model,
            settings,
            threads,
            fastest_rate,
        )
    }

    /// [`Budget::estimate`] from counts: `per_omega` solves at each of `omegas`, without a plan
    /// (so a request for billions of points is priced before anything is allocated for it).
    ///
    /// Each solve costs its engine's set-up, its `transient + record` cycles and its record's
    /// samples ([`RunCost`]); the CPU time is summed over the grid and the wall time assumes
    /// the threads have the cores to themselves. The memory is the process, `threads` runs at
    /// once, what each finished run leaves in its Omega's shared parts for the last
    /// [`KEPT`] Omegas, and the rows.
    pub fn of_points(
        omegas: &[f64],
        per_omega: f64,
        model: &crate::Model,
        settings: &SolveSettings,
        threads: usize,
        fastest_rate: f64,
    ) -> Self {
        let (transient, record) = settings.window(model.phasing.system_period_cycles());
        let cycles = transient + record;
        let lengthened = match settings.steady {
            Steady::Auto => lengthened_cycles(transient, record),
            Steady::March | Steady::Shoot => (cycles, record),
        };
        let share = match (settings.steady, settings.engine) {
            (Steady::Auto, Engine::Rk) => RK_AUTO_LENGTHENED_SHARE,
            _ => 0.0,
        };
        let solves = (per_omega * omegas.len() as f64).min(u64::MAX as f64) as u64;
        let (mut cpu, mut bound) = (0.0, 0.0);
        for &w in omegas {
            let run = RunCost::of(model, w, settings, fastest_rate);
            let (nominal, longest) = (
                run.seconds(cycles, record),
                run.seconds(lengthened.0, lengthened.1),
            );
            cpu += per_omega * (nominal + share * (longest - nominal));
            bound += per_omega * longest;
        }
        let run = RunCost::of(model, omegas.first().copied().unwrap_or(1.0), settings, 1.0);
        let threads = threads.max(1);
        let in_flight = (threads as u64).min(solves.max(1));
        // the phases of one Omega share its parts: a run per phase leaves its exponentials
        let kept = (omegas.len().min(KEPT) as f64 * per_omega).min(u64::MAX as f64) as u64;
        let memory = BASE_BYTES
            .saturating_add(in_flight.saturating_mul(run.run_bytes))
            .saturating_add(kept.saturating_mul(run.cached_bytes))
            .saturating_add(solves.saturating_mul(BYTES_PER_ROW));
        Budget {
            solves,
            cycles_per_solve: cycles,
            cpu_seconds: cpu,
            wall_seconds: cpu / threads as f64,
            wall_seconds_bound: bound / threads as f64,
            memory_bytes: memory,
        }
    }

    /// The sum of two estimates (the gear sets of one run one after the other): times and rows
    /// add, the memory is the larger.
    pub fn then(self, next: Budget) -> Budget {
        Budget {
            solves: self.solves + next.solves,
            cycles_per_solve: self.cycles_per_solve.max(next.cycles_per_solve),
            cpu_seconds: self.cpu_seconds + next.cpu_seconds,
            wall_seconds: self.wall_seconds + next.wall_seconds,
            wall_seconds_bound: self.wall_seconds_bound + next.wall_seconds_bound,
            memory_bytes: self.memory_bytes.max(next.memory_bytes),
        }
    }

    /// `estimated 3.9 min on an idle machine (468 CPU s), 2.10 GiB`, with the bound when
    /// `auto` may lengthen it (`; at most 31 min if auto lengthens every transient 10x`).
    pub fn describe(&self) -> String {
        let cpu = if self.cpu_seconds < 10.0 {
            format!("{:.2}", self.cpu_seconds)
        } else {
            format!("{:.0}", self.cpu_seconds)
        };
        let mut text = format!(
            "estimated {} on an idle machine ({cpu} CPU s), {}",
            human_duration(self.wall_seconds),
            human_bytes(self.memory_bytes)
        );
        if self.wall_seconds_bound > 1.5 * self.wall_seconds {
            text.push_str(&format!(
                "; at most {} if auto lengthens every transient {}x",
                human_duration(self.wall_seconds_bound),
                SETTLE_FACTOR
            ));
        }
        text
    }

    /// Refuse the sweep when it exceeds the limits. `force` lifts the time limit only: memory
    /// beyond [`memory_limit`] (at most the machine's, [`crate::solve::cost::physical_memory`]) would abort the
    /// run on a failed allocation, so it is refused with or without it.
    pub fn check(&self, force: bool) -> Result<()> {
        let over_time = self.wall_seconds > MAX_WALL_SECONDS;
        let over_memory = self.memory_bytes > memory_limit()?;
        if !over_memory && (force || !over_time) {
            return Ok(());
        }
        let mut hints = vec![Hint::FewerPoints, Hint::ShorterRun];
        // (--force is no way out while the memory is over too)
        if over_time && !force && !over_memory {
            hints.push(Hint::Force);
        }
        if over_memory {
            hints.push(Hint::MemoryLimit);
        }
        self.within_limits().map_err(|e| e.hinted(hints))
    }

    /// `Err` naming the grid, its estimate and the limits when it exceeds them (12 h,
    /// [`memory_limit`]), without hints: each front end adds its own.
    pub fn within_limits(&self) -> Result<()> {
        let limit = memory_limit()?;
        if self.wall_seconds > MAX_WALL_SECONDS || self.memory_bytes > limit {
            return Err(Error::invalid(
                "grid",
                format!(
                    "{} steady states of {} mesh cycles (estimated {} on this machine, {})",
                    self.solves,
                    self.cycles_per_solve,
                    human_duration(self.wall_seconds),
                    gib(self.memory_bytes)
                ),
                &format!(
                    "too large: the limit is {} and {}",
                    human_duration(MAX_WALL_SECONDS),
                    gib(limit)
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GearTrainParams;
    use crate::model::Model;
    use crate::solve::cost::{
        EXACT_SECONDS_PER_CYCLE, EXACT_SECONDS_PER_SUBSTEP, SECONDS_PER_RK_STEP,
        SECONDS_PER_SAMPLE, schedule_pieces,
    };

    /// RK's cost does not depend on Omega (a fixed count per cycle); the exact engine's grows
    /// as its substeps, `2 pi / Omega x rate` per cycle; both pay for the record's samples and
    /// a set-up per run; a grid sums its Omegas.
    #[test]
    fn exact_engine_budget_counts_its_substeps_at_small_omega() {
        let model = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
        let rate = 1.7;
        let settings = |engine| SolveSettings {
            engine,
            steady: Steady::March,
            ..SolveSettings::default()
        };
        let cost = |engine, w: f64| {
            Budget::of_points(&[w], 2.0, &model, &settings(engine), 1, rate).cpu_seconds
        };
        // ratio1's period is 2 cycles: the default window is 300 + 200 cycles at 512 samples
        // (and RK steps) per cycle; its schedule has two switches per cycle of each stage
        // (2 of stage I, 1 of stage II in a period)
        let (c, record, s) = (500.0, 200.0, 512.0);
        let p = schedule_pieces(&model) as f64;
        assert_eq!(p, 6.0);
        let sampling = record * s * SECONDS_PER_SAMPLE;
        for w in [0.001, 0.01, 0.8] {
            let rk = 2.0 * (p * 1e-7 + c * s * SECONDS_PER_RK_STEP + sampling);
            assert!((cost(Engine::Rk, w) - rk).abs() < 1e-12 * rk);
            let sub = 2.0 * std::f64::consts::PI / w * rate;
            let setup = p * 6.75e-6 + p * p * 1.125e-10;
            let want = 2.0
                * (setup
                    + c * (EXACT_SECONDS_PER_CYCLE + sub * EXACT_SECONDS_PER_SUBSTEP)
                    + sampling);
            assert!(
                (cost(Engine::Exact, w) - want).abs() < 1e-12 * want,
                "Omega {w}"
            );
        }
        assert!(cost(Engine::Exact, 0.001) > 50.0 * cost(Engine::Exact, 0.8));
        let both = Budget::of_points(
            &[0.001, 0.8],
            2.0,
            &model,
            &settings(Engine::Exact),
            1,
            rate,
        );
        let sum = cost(Engine::Exact, 0.001) + cost(Engine::Exact, 0.8);
        assert!((both.cpu_seconds - sum).abs() < 1e-12 * sum);
    }

    /// `auto`'s bound, counted by hand from `settle`'s rule (each transient at least twice the
    /// last, up to 10x, a record after each): 300 -> 600 -> 1200 -> 2400 -> 3000 cycles, five
    /// records of 200.
    #[test]
    fn the_lengthened_transient_bound_follows_settles_doubling() {
        let mut transient = 300;
        let mut records = 1;
        while transient < SETTLE_FACTOR * 300 {
            transient = (2 * transient).min(SETTLE_FACTOR * 300);
            records += 1;
        }
        assert_eq!((transient, records), (3000, 5));
        assert_eq!(
            lengthened_cycles(300, 200),
            (transient + records * 200, records * 200)
        );
    }
}
