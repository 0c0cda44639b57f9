//! What one run costs, checked before it starts: the integration steps and the memory an
//! operating point and the settings imply. A run beyond the limits is refused with the setting
//! to change (its hints), instead of spinning for years or aborting on a failed allocation
//! (docs/limits.md).

use super::{Engine, OperatingPoint, Sample, SolveSettings};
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
/// [`MAX_RUN_MEMORY_BYTES`]. A value that is not a number > 0 is refused (not ignored: a user
/// who set it expects it to count).
pub fn memory_limit() -> Result<u64> {
    let Ok(v) = std::env::var(MEMORY_LIMIT_VAR) else {
        return Ok(MAX_RUN_MEMORY_BYTES);
    };
    match v.trim().parse::<f64>() {
        Ok(g) if g.is_finite() && g > 0.0 && g <= 1e9 => {
            Ok((g * (1u64 << 30) as f64).max(1.0) as u64)
        }
        _ => Err(Error::invalid(
            MEMORY_LIMIT_VAR,
            format!("'{}'", crate::numfmt::tidy(v.trim())),
            "must be a number of GiB > 0 and <= 1e9 (or unset, for 2 GiB)",
        )),
    }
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
/// Poincare points (one state a period) and, when kept, the sampled series.
pub fn record_memory_bytes(settings: &SolveSettings, record: u64, period: u32) -> u64 {
    let state = std::mem::size_of::<[f64; 6]>() as u64;
    let poincare = (record / period.max(1) as u64).saturating_mul(state);
    let series = if settings.keep_series {
        record
            .saturating_mul(settings.samples_per_cycle as u64)
            .saturating_mul(std::mem::size_of::<Sample>() as u64)
    } else {
        0
    };
    poincare.saturating_add(series)
}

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
    let period = model.phasing.system_period_cycles();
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

/// The memory limit of the record.
fn check_memory(model: &Model, settings: &SolveSettings) -> Result<()> {
    let period = model.phasing.system_period_cycles();
    let (_, record) = settings.window(period);
    let bytes = record_memory_bytes(settings, record, period);
    let limit = memory_limit()?;
    if bytes > limit {
        return Err(Error::invalid(
            "record",
            format!(
                "{record} mesh cycles x {} samples ({})",
                settings.samples_per_cycle,
                gib(bytes)
            ),
            &format!("too large: the limit is {}", gib(limit)),
        )
        .hinted([Hint::SmallerRecord, Hint::MemoryLimit]));
    }
    Ok(())
}

/// `3.4 GiB`.
pub fn gib(bytes: u64) -> String {
    format!("{:.1} GiB", bytes as f64 / (1u64 << 30) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GearTrainParams;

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
