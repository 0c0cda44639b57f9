//! The `--steady auto` map row of `gearphase bench`: the 121 x 26 map (Omega 0.1..2.5 x the
//! phasing range) with `auto` against the same map marched, in the same run and on the same
//! thread pool, beside issue 14's target.

use serde::Serialize;

use gearphase::solve::{Engine, RmsMethod, Steady};
use gearphase::steady::SteadyPath;
use gearphase::sweep::{GridCell, run_grid};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings};

use super::bench::rel;
use super::bench_cpu::timed_process;

/// Issue 14's target for the auto map, wall clock on two cores.
const TARGET_SECONDS: f64 = 0.3;
/// The map the target is stated for, `(Omega points, phi points)`.
const TARGET_MAP: (usize, usize) = (121, 26);
/// The cores the target is stated for.
const TARGET_THREADS: usize = 2;
/// The gear set the target is judged on: issue 14 states its bench rows for ratio1 (the single
/// steady states by name, the branch and the map after them); the other presets' maps are
/// reported beside it.
const TARGET_PRESET: &str = "ratio1";
/// A cell agrees with marching when both RMS are equal to this (relative).
const SAME_RMS: f64 = 1e-6;

#[derive(Debug, Serialize)]
pub struct AutoMapTiming {
    preset: String,
    task: String,
    points: usize,
    threads: usize,
    /// Best wall seconds of the `auto` map, and the process CPU seconds of that run (every
    /// thread's; null where unmeasurable).
    auto_seconds: f64,
    auto_cpu_seconds: Option<f64>,
    /// The same for the marched map.
    march_seconds: f64,
    march_cpu_seconds: Option<f64>,
    /// `march_seconds / auto_seconds`.
    speedup: f64,
    /// Cells `auto` shot (the others it marched).
    shot: usize,
    /// Cells whose RMS equals the marched map's to `SAME_RMS`.
    same_as_march: usize,
    target_seconds: f64,
    target_threads: usize,
    /// The wall time is within the target, on the target's map and threads (null for another
    /// map, `--quick`, or another gear set than the target's).
    met: Option<bool>,
}

/// The map's points for `model`: `n_omega` speeds over 0.1..2.5 by `n_phi` phases.
pub fn map_points(model: &Model, n_omega: usize, n_phi: usize) -> Vec<OperatingPoint> {
    let phis = model.phasing.grid(n_phi);
    (0..n_omega)
        .flat_map(|i| {
            let omega = 0.1 + 2.4 * i as f64 / (n_omega - 1) as f64;
            phis.iter().map(move |&p| OperatingPoint::new(omega, p))
        })
        .collect()
}

/// The auto map of `preset` against the marched one, best of `repeat` runs each.
pub fn bench_auto_map(
    preset: &str,
    rms: RmsMethod,
    (n_omega, n_phi): (usize, usize),
    repeat: u32,
) -> anyhow::Result<AutoMapTiming> {
    let model = Model::new(&GearTrainParams::load(preset)?)?;
    let points = map_points(&model, n_omega, n_phi);
    let settings = |steady| SolveSettings {
        engine: Engine::Exact,
        rms,
        steady,
        ..SolveSettings::default()
    };
    let (auto_seconds, auto_cpu_seconds, auto) =
        best_grid(&model, &points, &settings(Steady::Auto), repeat)?;
    let (march_seconds, march_cpu_seconds, march) =
        best_grid(&model, &points, &settings(Steady::March), repeat)?;
    let threads = rayon::current_num_threads();
    Ok(AutoMapTiming {
        preset: preset.to_string(),
        task: format!("{n_omega} x {n_phi} (Omega 0.1..2.5 x phi) map, --steady auto vs march"),
        points: points.len(),
        threads,
        auto_seconds,
        auto_cpu_seconds,
        march_seconds,
        march_cpu_seconds,
        speedup: march_seconds / auto_seconds,
        shot: auto
            .iter()
            .filter(|c| c.steady == SteadyPath::AutoShoot)
            .count(),
        same_as_march: auto.iter().zip(&march).filter(|(a, m)| same(a, m)).count(),
        target_seconds: TARGET_SECONDS,
        target_threads: TARGET_THREADS,
        met: judged(preset, (n_omega, n_phi))
            .then_some(auto_seconds <= TARGET_SECONDS && threads == TARGET_THREADS),
    })
}

/// Whether the map of `preset` is the one the target is stated for.
fn judged(preset: &str, map: (usize, usize)) -> bool {
    preset == TARGET_PRESET && map == TARGET_MAP
}

fn same(a: &GridCell, m: &GridCell) -> bool {
    (0..2).all(|j| rel(a.rms[j], m.rms[j]) <= SAME_RMS)
}

/// Best wall seconds of `repeat` grid runs, that run's process CPU seconds, and its cells.
fn best_grid(
    model: &Model,
    points: &[OperatingPoint],
    settings: &SolveSettings,
    repeat: u32,
) -> anyhow::Result<(f64, Option<f64>, Vec<GridCell>)> {
    let cancel = gearphase::solve::Cancel::new();
    let none = |_: &GridCell, _: usize, _: usize| {};
    let mut best: Option<(f64, Option<f64>, Vec<GridCell>)> = None;
    for _ in 0..repeat.max(1) {
        let (wall, cpu, cells) =
            timed_process(|| run_grid(model, points, settings, &cancel, &none));
        let cells = cells?;
        if best.as_ref().is_none_or(|b| wall < b.0) {
            best = Some((wall, cpu, cells));
        }
    }
    Ok(best.expect("at least one run"))
}

/// The row of the table.
pub fn print_auto_map(t: &AutoMapTiming) {
    let cpu = |c: Option<f64>| c.map_or("n/a".to_string(), |c| format!("{c:.3} s"));
    outln!(
        "  {} {}, {} threads:\n    auto {:.3} s wall (CPU {}), march {:.3} s wall (CPU {}): \
         {:.1}x; {} of {} shot, {} equal to march to {SAME_RMS:e}\n    target <= {TARGET_SECONDS} s \
         wall on {TARGET_THREADS} cores: {}",
        t.preset,
        t.task,
        t.threads,
        t.auto_seconds,
        cpu(t.auto_cpu_seconds),
        t.march_seconds,
        cpu(t.march_cpu_seconds),
        t.speedup,
        t.shot,
        t.points,
        t.same_as_march,
        match t.met {
            Some(true) => "met",
            Some(false) => "NOT met",
            None if t.points == TARGET_MAP.0 * TARGET_MAP.1 => {
                "not judged (the target is stated for ratio1)"
            }
            None => "not judged (the target is for the 121 x 26 map)",
        }
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_targets_gear_set_and_map_are_judged() {
        assert!(judged("ratio1", (121, 26)));
        assert!(!judged("ratio2", (121, 26)));
        assert!(!judged("ratio1", (13, 4)));
    }
}
