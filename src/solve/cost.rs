//! What one run costs, checked before it starts: the integration steps and the memory an
//! operating point and the settings imply. A run beyond the limits is refused with the setting
//! to change (its hints), instead of spinning for years or aborting on a failed allocation
//! (docs/limits.md).

use super::{Engine, OperatingPoint, Sample, SolveSettings, Steady};
use crate::error::{Error, Hint, Result};
use crate::model::Model;
use crate::numfmt::{human_duration, num};

/// CPU seconds per Runge-Kutta step of the reference engine on one core, measured and rounded
/// up (docs/estimates.md): the estimates' figure (`sweep::budget`).
pub const SECONDS_PER_RK_STEP: f64 = 1.0e-7;

/// Seconds per integration step that the refusal of one run assumes, for every engine: the
/// reference step with room for a machine 2.5 times slower, so that no run a user can finish
/// is refused, while years-long ones still are.
pub const BOUND_SECONDS_PER_STEP: f64 = 2.5 * SECONDS_PER_RK_STEP;

/// Estimated time above which a run is refused [s] (12 hours).
pub const MAX_RUN_SECONDS: f64 = 12.0 * 3600.0;

/// Integration steps per stage-I mesh cycle above which a run is refused (25 s a cycle at
/// [`BOUND_SECONDS_PER_STEP`]; the exact engine counts its substeps in 32 bits).
pub const MAX_STEPS_PER_CYCLE: f64 = 1e8;

/// Memory one run may hold [bytes] (2 GiB) unless the environment raises it.
pub const MAX_RUN_MEMORY_BYTES: u64 = 2 << 30;

/// The environment variable that raises [`MAX_RUN_MEMORY_BYTES`], in GiB.
pub const MEMORY_LIMIT_VAR: &str = "GEARPHASE_MEMORY_LIMIT_GIB";

/// The memory limit of one run: [`MEMORY_LIMIT_VAR`] GiB when set, else
/// [`MAX_RUN_MEMORY_BYTES`]; never above the machine's [`physical_memory`] (a run beyond it
/// would abort on a failed allocation, or swap for ever). A value that is not a number > 0 is
/// refused (not ignored: a user who set it expects it to count).
pub fn memory_limit() -> Result<u64> {
    let physical = physical_memory().unwrap_or(u64::MAX);
    let Ok(v) = std::env::var(MEMORY_LIMIT_VAR) else {
        return Ok(MAX_RUN_MEMORY_BYTES.min(physical));
    };
    match v.trim().parse::<f64>() {
        Ok(g) if g.is_finite() && g > 0.0 && g <= 1e9 => {
            Ok(((g * (1u64 << 30) as f64).max(1.0) as u64).min(physical))
        }
        _ => Err(Error::invalid(
            MEMORY_LIMIT_VAR,
            format!("'{}'", crate::numfmt::tidy(v.trim())),
            "must be a number of GiB > 0 and <= 1e9 (or unset, for 2 GiB)",
        )),
    }
}

/// The machine's memory [bytes] (`MemTotal` of `/proc/meminfo`); `None` where it cannot be
/// read (then only the configured limit holds).
pub fn physical_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kib: u64 = text
        .lines()
        .find_map(|l| l.strip_prefix("MemTotal:"))?
        .trim()
        .strip_suffix("kB")?
        .trim()
        .parse()
        .ok()?;
    Some(kib.saturating_mul(1024))
}

/// Integration steps per stage-I cycle at `omega`: Runge-Kutta's `steps_per_cycle`, or for the
/// exact engine the larger of that and its substeps, about one per radian of the fastest mode
/// (`2 pi / Omega x fastest_rate`, [`Model::fastest_rate`]).
pub fn steps_per_cycle(settings: &SolveSettings, omega: f64, fastest_rate: f64) -> f64 {
    // (Runge-Kutta's count does not depend on the rate: its coarse steps are rk::check_step's)
    let fixed = settings.steps_per_cycle as f64;
    match settings.engine {
        Engine::Rk => fixed,
        Engine::Exact => fixed.max(2.0 * std::f64::consts::PI / omega * fastest_rate),
    }
}

/// Bytes a run holds for its record of `record` cycles at system period `period`: the
/// Poincare points (one state a period) and, when kept, the sampled series with the per-stage
/// buffers made from it ([`series_bytes_per_sample`]).
pub fn record_memory_bytes(
    settings: &SolveSettings,
    record: u64,
    period: u32,
    stages: usize,
) -> u64 {
    let state = std::mem::size_of::<super::StateVector>() as u64;
    let poincare = (record / period.max(1) as u64).saturating_mul(state);
    let series = if settings.keep_series {
        record
            .saturating_mul(settings.samples_per_cycle as u64)
            .saturating_mul(series_bytes_per_sample(stages))
    } else {
        0
    };
    poincare.saturating_add(series)
}

/// Bytes per sample of a kept series at its peak: the [`Sample`] and, per stage, the mesh
/// velocity (`f64`), its spectrum's complex buffer (`2 f64`) and its window and outputs
/// (`1.5 f64`). Measured: 152 B a sample for `simulate --steady march` at the two-stage sample
/// of 80 B (the slope of peak RSS over `--record-cycles` 10,000 and 20,000 on ratio1, and over
/// 256 and 512 samples a cycle on 100/9973/9967/100; docs/limits.md, "Cost model").
pub fn series_bytes_per_sample(stages: usize) -> u64 {
    let f64_bytes = std::mem::size_of::<f64>() as u64;
    std::mem::size_of::<Sample>() as u64 + stages as u64 * (3 * f64_bytes + f64_bytes * 3 / 2)
}

/// Bytes the dashboard's live view holds for its point beyond one kept run
/// ([`RunCost::run_bytes`] with `keep_series`): while the last record window is shown with
/// its spectra, the next one is recorded from the window boundary on, a second series of
/// `record x samples_per_cycle` samples (the live point of 100/9973/9967/100 peaked at 2.65 GB
/// against 1.4 GB priced for one window; docs/limits.md).
pub fn live_view_extra_bytes(model: &Model, settings: &SolveSettings) -> u64 {
    let (_, record) = settings.window(period_cycles(model));
    record
        .saturating_mul(settings.samples_per_cycle as u64)
        .saturating_mul(std::mem::size_of::<Sample>() as u64)
}

/// Bytes of the process besides its runs (code, thread stacks, allocator arenas): measured
/// 8 to 20 MiB for small grids on two threads.
pub const BASE_BYTES: u64 = 12 << 20;

/// Bytes per piece of the mesh schedule ([`schedule_pieces`]) one exact-engine steady state
/// holds while it runs (its plan and substep exponentials, 7 x 7 doubles each, grown by
/// doubling): 1 kB for `march`; `shoot` and `auto` build period maps beside it (2.5 kB),
/// calibrated on the 9973-cycle set (docs/limits.md, "Cost model").
pub const RUN_BYTES_PER_PIECE: [u64; 2] = [1000, 2500];

/// Bytes per schedule piece a finished steady state leaves in its Omega's shared parts (the
/// substep exponentials, `exact::OmegaCache`), kept for the last [`KEPT`] Omegas of a grid.
pub const CACHED_BYTES_PER_PIECE: u64 = 430;

pub use super::exact::KEPT;

/// CPU seconds of one exact engine's set-up per schedule piece (its plan and exponentials),
/// and per pair of pieces (its search of equal substep lengths, quadratic in the pieces):
/// fitted on single steady states of 2003-, 4999- and 9973-cycle periods.
pub const SETUP_SECONDS_PER_PIECE: f64 = 6.75e-6;
pub const SETUP_SECONDS_PER_PIECE_PAIR: f64 = 1.125e-10;

/// Engine set-ups per steady state: one for `march`, one and a half on average for `shoot`
/// and `auto` (their period maps share the exponentials but build their plans).
pub fn setups_per_run(settings: &SolveSettings) -> f64 {
    match settings.steady {
        Steady::March => 1.0,
        Steady::Shoot | Steady::Auto => 1.5,
    }
}

/// Pieces of one system period's mesh schedule ([`super::MeshSchedule`]): every switch of
/// each stage's staircase in its cycles of the period (`N r_j` of stage `j`, `N` the torus's
/// group order: `z2/g` and `z3/g` for two stages), in closed form (the schedule itself is built
/// per phase; this counts without building it).
pub fn schedule_pieces(model: &Model) -> u64 {
    let n = model.system_period_cycles();
    let mut pieces = n.saturating_mul(model.stairs[0].starts.len() as u64);
    for (j, r) in model.torus.ratios.iter().enumerate() {
        // N r_j = N num / den, a whole number (den divides N)
        let cycles = (n / r.den).saturating_mul(r.num);
        pieces =
            pieces.saturating_add(cycles.saturating_mul(model.stairs[j + 1].starts.len() as u64));
    }
    pieces.max(1)
}

/// The system period in stage-I cycles as the settings' windows take it (the torus's group
/// order; beyond `u32` the window arithmetic saturates, and the time limits refuse the run).
fn period_cycles(model: &Model) -> u32 {
    u32::try_from(model.system_period_cycles()).unwrap_or(u32::MAX)
}

/// What one steady state of `model` costs with `settings`, before any lengthening of the
/// transient (`sweep::Budget` adds that bound): CPU seconds of its set-up and its cycles, the
/// bytes it holds while it runs and those it leaves in its Omega's shared parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunCost {
    pub setup_seconds: f64,
    /// CPU seconds per stage-I cycle integrated, and per record cycle for its samples.
    pub seconds_per_cycle: f64,
    pub seconds_per_record_cycle: f64,
    pub run_bytes: u64,
    pub cached_bytes: u64,
}

impl RunCost {
    /// The cost at `omega` for a model whose fastest mode is `fastest_rate`.
    pub fn of(model: &Model, omega: f64, settings: &SolveSettings, fastest_rate: f64) -> Self {
        let period = period_cycles(model);
        let (_, record) = settings.window(period);
        let pieces = schedule_pieces(model);
        let p = pieces as f64;
        let steady = usize::from(settings.steady != Steady::March);
        let (setup, seconds_per_cycle, run_bytes, cached) = match settings.engine {
            Engine::Rk => (
                p * RK_SECONDS_PER_PIECE,
                settings.steps_per_cycle as f64 * SECONDS_PER_RK_STEP,
                pieces.saturating_mul(std::mem::size_of::<super::Piece>() as u64),
                0,
            ),
            Engine::Exact => {
                let substeps = 2.0 * std::f64::consts::PI / omega * fastest_rate;
                (
                    setups_per_run(settings)
                        * (p * SETUP_SECONDS_PER_PIECE + p * p * SETUP_SECONDS_PER_PIECE_PAIR),
                    EXACT_SECONDS_PER_CYCLE + substeps * EXACT_SECONDS_PER_SUBSTEP,
                    pieces.saturating_mul(RUN_BYTES_PER_PIECE[steady]),
                    pieces.saturating_mul(CACHED_BYTES_PER_PIECE),
                )
            }
        };
        RunCost {
            setup_seconds: setup,
            seconds_per_cycle,
            seconds_per_record_cycle: settings.samples_per_cycle as f64 * SECONDS_PER_SAMPLE,
            run_bytes: run_bytes.saturating_add(record_memory_bytes(
                settings,
                record,
                period,
                model.stages(),
            )),
            cached_bytes: cached,
        }
    }

    /// CPU seconds of a run of `transient + record` cycles, `records` of them recorded.
    pub fn seconds(&self, cycles: u64, recorded: u64) -> f64 {
        self.setup_seconds
            + cycles as f64 * self.seconds_per_cycle
            + recorded as f64 * self.seconds_per_record_cycle
    }
}

/// CPU seconds per stage-I mesh cycle of the exact engine besides its substeps: the stiffness
/// switches and contact crossings of the cycle (docs/estimates.md).
pub const EXACT_SECONDS_PER_CYCLE: f64 = 0.8e-6;
/// CPU seconds per substep of the exact engine (about one per radian of the fastest mode).
pub const EXACT_SECONDS_PER_SUBSTEP: f64 = 2.0e-8;
/// CPU seconds per sample of the recorded window (`samples_per_cycle` per record cycle).
pub const SECONDS_PER_SAMPLE: f64 = 2.0e-9;
/// CPU seconds per schedule piece of the Runge-Kutta engine's set-up (its switching times).
pub const RK_SECONDS_PER_PIECE: f64 = 1.0e-7;

/// An upper bound of [`Model::fastest_rate`] in a few flops ([`Model::fastest_rate_bound`]).
pub fn fastest_rate_bound(model: &Model) -> f64 {
    model.fastest_rate_bound()
}

/// Refuse a run of `model` at `op` whose steps per cycle, estimated time or memory exceed the
/// limits. `settings` and `op` are assumed valid. The eigenvalues behind the exact engine's
/// step count are computed only when the cheap bound of them does not already pass.
pub fn check_run(model: &Model, op: OperatingPoint, settings: &SolveSettings) -> Result<()> {
    if check_steps(model, op, settings, fastest_rate_bound(model)).is_err() {
        check_steps(model, op, settings, model.fastest_rate())?;
    }
    check_memory(model, settings)
}

/// The steps and time limits for a model whose fastest rate is `rate`.
fn check_steps(
    model: &Model,
    op: OperatingPoint,
    settings: &SolveSettings,
    rate: f64,
) -> Result<()> {
    let period = period_cycles(model);
    let steps = steps_per_cycle(settings, op.omega, rate);
    if !(steps.is_finite() && steps <= MAX_STEPS_PER_CYCLE) {
        return Err(Error::invalid(
            "omega",
            num(op.omega),
            &format!(
                "too small for this gear set: it needs {} integration steps per mesh cycle \
                 (allowed: at most {})",
                num(steps.round()),
                num(MAX_STEPS_PER_CYCLE)
            ),
        )
        .hinted([Hint::LargerOmega]));
    }
    let (transient, record) = settings.window(period);
    let seconds = (transient + record) as f64 * steps * BOUND_SECONDS_PER_STEP;
    if seconds > MAX_RUN_SECONDS {
        return Err(Error::invalid(
            "run length",
            format!(
                "{} mesh cycles at Omega {} (estimated {})",
                transient + record,
                num(op.omega),
                human_duration(seconds)
            ),
            &format!("too long: the limit is {}", human_duration(MAX_RUN_SECONDS)),
        )
        .hinted([Hint::ShorterRun, Hint::LargerOmega]));
    }
    Ok(())
}

/// The memory limit of one run: its record (the series, when kept) and its engine
/// ([`RunCost`]), with the process's [`BASE_BYTES`].
fn check_memory(model: &Model, settings: &SolveSettings) -> Result<()> {
    let period = period_cycles(model);
    let (_, record) = settings.window(period);
    let records = record_memory_bytes(settings, record, period, model.stages());
    // (the memory does not depend on Omega or the fastest rate)
    let cost = RunCost::of(model, 1.0, settings, 1.0);
    let bytes = BASE_BYTES
        .saturating_add(cost.run_bytes)
        .saturating_add(cost.cached_bytes);
    let limit = memory_limit()?;
    if bytes <= limit {
        return Ok(());
    }
    let engine = bytes - records;
    let error = if records >= engine {
        Error::invalid(
            "record",
            format!(
                "{record} mesh cycles x {} samples ({} with the run)",
                settings.samples_per_cycle,
                gib(bytes)
            ),
            &format!("too large: the limit is {}", gib(limit)),
        )
    } else {
        Error::invalid(
            "system period",
            format!(
                "{period} stage-I mesh cycles ({} stiffness pieces, {} for the engine)",
                schedule_pieces(model),
                gib(bytes)
            ),
            &format!("too long for one run: the limit is {}", gib(limit)),
        )
    };
    Err(error.hinted([Hint::SmallerRecord, Hint::MemoryLimit]))
}

/// `3.4 GiB`.
pub fn gib(bytes: u64) -> String {
    format!("{:.1} GiB", bytes as f64 / (1u64 << 30) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GearTrainParams;

    /// The closed-form count of the schedule's pieces is the count of the schedule built, at
    /// any phase: exactly, but for the stage-II switches that fall on stage I's and merge
    /// (as many as there are in the presets at phase 0, none in a coprime set).
    #[test]
    fn the_piece_count_is_the_schedules() {
        let mut long = GearTrainParams::preset("ratio1").unwrap();
        long.teeth = crate::stage::PerStage::from([
            crate::stage::Pair::new(100, 997),
            crate::stage::Pair::new(991, 100),
        ]);
        long.shaft_stiffness = Some(1e9.into());
        let sets = ["ratio1", "ratio2", "ratio3"].map(|n| GearTrainParams::preset(n).unwrap());
        for params in sets.iter().chain([&long]) {
            let m = Model::new(params).unwrap();
            let range = m.phasing.phase_range();
            for phase in [0.0, 0.3 * range, 0.77 * range] {
                let built = super::super::MeshSchedule::new(&m, phase).pieces.len() as u64;
                let counted = schedule_pieces(&m);
                let coincide = if m.phasing.coprime() { 1 } else { counted / 2 };
                assert!(
                    built <= counted && built + coincide >= counted,
                    "{}: {built} built, {counted} counted",
                    params.name
                );
            }
        }
    }

    /// The cheap bound holds above the eigenvalues it stands in for, and not absurdly so.
    #[test]
    fn the_rate_bound_is_above_the_fastest_rate() {
        for name in ["ratio1", "ratio2", "ratio3"] {
            let m = Model::new(&GearTrainParams::preset(name).unwrap()).unwrap();
            let (bound, rate) = (fastest_rate_bound(&m), m.fastest_rate());
            assert!(
                bound >= rate && bound < 10.0 * rate,
                "{name}: {bound} vs {rate}"
            );
        }
    }
}
