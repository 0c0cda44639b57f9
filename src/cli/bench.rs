//! `gearphase bench`: wall-clock figures of the exact engine against the Runge-Kutta reference.
//!
//! For each preset: (a) one steady state at Omega 0.8, (b) a phase curve at Omega 0.8, (c) an
//! (Omega x phi) map over Omega 0.1..2.5 and the full phasing range; each timed for RK and exact
//! (best of `--repeat` runs, five times as many for the single steady state), with the ratio, stage-I mesh cycles per second per core and the
//! largest relative RMS difference between the engines. RK runs at the step per cycle it needs
//! for 1e-4 at the single point (found by doubling from 16) and, for (a), also at the default.
//! Then the shooting rows of `bench_orbit` (ratio1 whatever the presets).

use std::time::Instant;

use clap::Args;
use serde::Serialize;

use gearphase::solve::exact::ExactStats;
use gearphase::solve::exact::system::{PLAIN, WITH_TE};
use gearphase::solve::{Engine, ExactEngine, Propagator, RmsMethod, Simulation};
use gearphase::stage::{Pair, PerStage, gear_order};
use gearphase::sweep::{GridCell, run_grid};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};

use super::bench_auto::{AutoMapTiming, bench_auto_map, map_points, print_auto_map};
use super::bench_orbit::{ShootingBench, bench_shooting, print_shooting};
use super::{Choice, print_json};

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Presets to benchmark (names or TOML paths), comma-separated
    #[arg(long, value_delimiter = ',', default_value = "ratio1,ratio2")]
    pub presets: Vec<String>,
    /// Small curve and map and one repetition, so the whole bench takes seconds
    #[arg(long)]
    pub quick: bool,
    /// Repetitions of each timing, the best reported (single steady states: five times as many,
    /// and as many more as fit in 0.25 s)
    #[arg(long, value_name = "N")]
    pub repeat: Option<u32>,
    /// Runge-Kutta steps per cycle for the curve and map (default: the step needed for 1e-4)
    #[arg(long, value_name = "N")]
    pub rk_steps: Option<u32>,
    /// RMS measurement of the exact engine in the timings (the other one gets a row of its own)
    #[arg(long, default_value_t = RmsMethod::default(), value_parser = Choice::<RmsMethod>::new())]
    pub rms: RmsMethod,
    /// Print JSON instead of the table
    #[arg(long)]
    pub json: bool,
}

/// One timed task for both engines.
#[derive(Debug, Serialize)]
struct Timing {
    task: String,
    points: usize,
    /// Stage-I mesh cycles simulated per point.
    cycles_per_point: u64,
    rk_steps_per_cycle: u32,
    rk_seconds: f64,
    exact_seconds: f64,
    /// `rk_seconds / exact_seconds`.
    speedup: f64,
    threads: usize,
    rk_cycles_per_second_per_core: f64,
    exact_cycles_per_second_per_core: f64,
    /// Largest relative RMS difference between the engines over the settled points.
    max_rms_rel_diff: f64,
    /// Points not periodic, or without a repeating Poincare section, in either engine (excluded
    /// from the difference).
    unsettled: usize,
    /// `[Omega, phi]` of the largest difference.
    worst_point: [f64; 2],
}

/// Work of the exact engine per stage-I cycle at the single point.
#[derive(Debug, Serialize)]
struct Events {
    substeps_per_cycle: f64,
    crossings_per_cycle: f64,
    series_steps_per_cycle: f64,
    exact_checks_per_cycle: f64,
    exponentials_built: u64,
    /// Wall time per (substep + series step + crossing) over the propagation, no observer [ns].
    ns_per_event: f64,
}

#[derive(Debug, Serialize)]
struct PresetBench {
    preset: String,
    #[serde(with = "gear_order")]
    teeth: PerStage<Pair<u32>>,
    system_period_cycles: u32,
    rk_steps_for_1e_4: u32,
    timings: Vec<Timing>,
    exact_events: Events,
}

#[derive(Debug, Serialize)]
struct Report {
    threads: usize,
    quick: bool,
    exact_rms: RmsMethod,
    presets: Vec<PresetBench>,
    /// Shooting and continuation (always ratio1, phi 0).
    shooting: ShootingBench,
    /// The map with `--steady auto` against marching, per preset.
    auto_maps: Vec<AutoMapTiming>,
    /// A whole design search (`gearphase design`).
    design: super::design::DesignBench,
}

/// Repetitions of a single steady state per `--repeat`.
const SINGLE_RUNS_PER_REPEAT: u32 = 5;
/// Single steady states are also repeated until this much time has passed: a run takes about a
/// millisecond, and on a shared machine a burst of load can cover fifteen of them. Both engines
/// get the same rule, so the ratio is not biased.
const SINGLE_SECONDS: f64 = 0.25;

/// Best wall time of `repeat` runs of `f`, and its last result.
pub(super) fn best<T>(
    repeat: u32,
    mut f: impl FnMut() -> anyhow::Result<T>,
) -> anyhow::Result<(f64, T)> {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..repeat.max(1) {
        let t = Instant::now();
        let r = f()?;
        best = best.min(t.elapsed().as_secs_f64());
        out = Some(r);
    }
    Ok((best, out.expect("at least one run")))
}

/// [`best`] of at least `runs` runs and as many more as fit in [`SINGLE_SECONDS`].
pub(super) fn best_single<T>(
    runs: u32,
    mut f: impl FnMut() -> anyhow::Result<T>,
) -> anyhow::Result<(f64, T)> {
    let start = Instant::now();
    let (mut best_t, mut out) = best(runs, &mut f)?;
    while start.elapsed().as_secs_f64() < SINGLE_SECONDS {
        let (t, r) = best(1, &mut f)?;
        best_t = best_t.min(t);
        out = r;
    }
    Ok((best_t, out))
}

pub(super) fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-12)
}

/// The largest [`rel`] over the stages.
fn worst_rel(a: &PerStage<f64>, b: &PerStage<f64>) -> f64 {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| rel(x, y))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Largest relative difference over cells periodic and settled (repeating Poincare section) in
/// both, and the count of the others: where the response is quasi-periodic or chaotic the
/// 500-cycle RMS depends on round-off and step size in either engine, so nothing is compared.
fn compare(rk: &[GridCell], ex: &[GridCell]) -> (f64, usize, [f64; 2]) {
    let mut worst: f64 = 0.0;
    let mut at = [f64::NAN; 2];
    let mut skipped = 0;
    for (a, b) in rk.iter().zip(ex) {
        if a.periodic && b.periodic && a.settled && b.settled {
            let d = rel(b.rms[0], a.rms[0]).max(rel(b.rms[1], a.rms[1]));
            if d > worst {
                worst = d;
                at = [a.omega, a.phase];
            }
        } else {
            skipped += 1;
        }
    }
    (worst, skipped, at)
}

fn grid_timing(
    task: &str,
    model: &Model,
    points: &[OperatingPoint],
    rk: &SolveSettings,
    ex: &SolveSettings,
    repeat: u32,
) -> anyhow::Result<Timing> {
    let cancel = gearphase::solve::Cancel::new();
    let none = |_: &GridCell, _: usize, _: usize| {};
    let (t_rk, c_rk) = best(repeat, || Ok(run_grid(model, points, rk, &cancel, &none)?))?;
    let (t_ex, c_ex) = best(repeat, || Ok(run_grid(model, points, ex, &cancel, &none)?))?;
    Ok(timing_of_cells(
        task,
        model,
        rk,
        ex,
        (t_rk, &c_rk),
        (t_ex, &c_ex),
    ))
}

/// The map: RK row by row at `rk.steps_per_cycle * 0.8 / Omega` steps per cycle (the same step
/// in tau, so the same accuracy, as at Omega 0.8), the exact engine over the whole grid.
fn map_timing(
    task: &str,
    model: &Model,
    points: &[OperatingPoint],
    row: usize,
    rk: &SolveSettings,
    ex: &SolveSettings,
) -> anyhow::Result<Timing> {
    let cancel = gearphase::solve::Cancel::new();
    let none = |_: &GridCell, _: usize, _: usize| {};
    let t = Instant::now();
    let mut c_rk = Vec::with_capacity(points.len());
    for chunk in points.chunks(row) {
        let steps = (rk.steps_per_cycle as f64 * 0.8 / chunk[0].omega).ceil() as u32;
        let settings = SolveSettings {
            steps_per_cycle: steps.clamp(16, 1_000_000),
            ..rk.clone()
        };
        c_rk.extend(run_grid(model, chunk, &settings, &cancel, &none)?);
    }
    let t_rk = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let c_ex = run_grid(model, points, ex, &cancel, &none)?;
    let t_ex = t.elapsed().as_secs_f64();
    Ok(timing_of_cells(
        task,
        model,
        rk,
        ex,
        (t_rk, &c_rk),
        (t_ex, &c_ex),
    ))
}

/// The timing record of a grid task from both engines' cells and wall times.
fn timing_of_cells(
    task: &str,
    model: &Model,
    rk: &SolveSettings,
    ex: &SolveSettings,
    (t_rk, c_rk): (f64, &[GridCell]),
    (t_ex, c_ex): (f64, &[GridCell]),
) -> Timing {
    let (worst, skipped, at) = compare(c_rk, c_ex);
    let (tr, rec) = ex.window(model.phasing.system_period_cycles());
    let threads = rayon::current_num_threads().min(c_ex.len()).max(1);
    let mut t = timing(
        task,
        c_ex.len(),
        tr + rec,
        rk.steps_per_cycle,
        t_rk,
        t_ex,
        threads,
        worst,
        skipped,
    );
    t.worst_point = at;
    t
}

#[allow(clippy::too_many_arguments)]
fn timing(
    task: &str,
    points: usize,
    cycles: u64,
    rk_steps: u32,
    t_rk: f64,
    t_ex: f64,
    threads: usize,
    worst: f64,
    skipped: usize,
) -> Timing {
    let total = (points as u64 * cycles) as f64;
    Timing {
        task: task.to_string(),
        points,
        cycles_per_point: cycles,
        rk_steps_per_cycle: rk_steps,
        rk_seconds: t_rk,
        exact_seconds: t_ex,
        speedup: t_rk / t_ex,
        threads,
        rk_cycles_per_second_per_core: total / (t_rk * threads as f64),
        exact_cycles_per_second_per_core: total / (t_ex * threads as f64),
        max_rms_rel_diff: worst,
        unsettled: skipped,
        worst_point: [0.8, 0.0],
    }
}

/// Work counters of the exact engine over a steady-state run without observer, and its time.
fn exact_events(model: &Model, op: OperatingPoint, settings: &SolveSettings) -> Events {
    fn run<const N: usize>(
        model: &Model,
        op: OperatingPoint,
        settings: &SolveSettings,
        cycles: f64,
    ) -> (ExactStats, f64, f64) {
        let mut best = f64::INFINITY;
        let mut stats = ExactStats::default();
        let mut spc = 0.0;
        for _ in 0..5 {
            let mut sim = Simulation::new(model, op, settings).expect("validated settings");
            let mut e = ExactEngine::<N>::new(model, op.omega, op.phase(), settings);
            let t = Instant::now();
            // a failed run only ends the measurement early
            let _ = e.run(&mut sim.state, cycles, None);
            best = best.min(t.elapsed().as_secs_f64());
            stats = e.stats;
            spc = e.substeps_per_cycle();
        }
        (stats, best, spc)
    }
    let (tr, rec) = settings.window(model.phasing.system_period_cycles());
    let cycles = (tr + rec) as f64;
    let (s, t, spc) = if model.te == [0.0, 0.0] {
        run::<PLAIN>(model, op, settings, cycles)
    } else {
        run::<WITH_TE>(model, op, settings, cycles)
    };
    let events = (s.substeps + s.series_steps + s.crossings) as f64;
    Events {
        substeps_per_cycle: spc,
        crossings_per_cycle: s.crossings as f64 / cycles,
        series_steps_per_cycle: s.series_steps as f64 / cycles,
        exact_checks_per_cycle: s.checks as f64 / cycles,
        exponentials_built: s.exponentials,
        ns_per_event: t * 1e9 / events,
    }
}

/// RK steps per cycle needed to match the exact RMS to 1e-4 at `op`: the first power of two
/// from 16 that does, then the first multiple of 4 above half of it that does (checked upwards,
/// each one run), so that RK is timed at the step it needs and not up to twice as fine.
fn rk_steps_needed(
    model: &Model,
    op: OperatingPoint,
    exact: &PerStage<f64>,
) -> anyhow::Result<u32> {
    let passes = |steps: u32| -> anyhow::Result<bool> {
        let s = steady_state(
            model,
            op,
            &SolveSettings {
                engine: Engine::Rk,
                steps_per_cycle: steps,
                ..SolveSettings::default()
            },
        )?
        .state;
        Ok(s.rms.iter().zip(exact).all(|(&a, &b)| rel(a, b) < 1e-4))
    };
    let mut steps = 16;
    while !passes(steps)? {
        if steps >= 4096 {
            return Ok(steps);
        }
        steps *= 2;
    }
    if steps == 16 {
        return Ok(steps);
    }
    let mut s = steps / 2 + 4;
    while s < steps {
        if passes(s)? {
            return Ok(s);
        }
        s += 4;
    }
    Ok(steps)
}

fn bench_preset(a: &BenchArgs, preset: &str, repeat: u32) -> anyhow::Result<PresetBench> {
    let params = GearTrainParams::load(preset)?;
    let model = Model::new(&params)?;
    let op = OperatingPoint::new(0.8, 0.0);
    let exact = SolveSettings {
        engine: Engine::Exact,
        rms: a.rms,
        ..SolveSettings::default()
    };
    let rk_default = SolveSettings {
        engine: Engine::Rk,
        ..SolveSettings::default()
    };
    let period = model.phasing.system_period_cycles();
    let (tr, rec) = exact.window(period);
    let cycles = tr + rec;

    // (a) one steady state
    // single runs take milliseconds, so the machine's noise needs more of them to average out
    let single = repeat * SINGLE_RUNS_PER_REPEAT;
    let (t_ex, s_ex) = best_single(single, || Ok(steady_state(&model, op, &exact)?.state))?;
    let (other_rms, other_label) = match exact.rms {
        RmsMethod::Sampled => (
            RmsMethod::Exact,
            "single steady state, exact engine with exact RMS (closed form)",
        ),
        RmsMethod::Exact => (
            RmsMethod::Sampled,
            "single steady state, exact engine with sampled RMS (512/cycle)",
        ),
    };
    let other = SolveSettings {
        rms: other_rms,
        ..exact.clone()
    };
    let (t_ex_other, s_other) =
        best_single(single, || Ok(steady_state(&model, op, &other)?.state))?;
    let needed = rk_steps_needed(&model, op, &s_ex.rms)?;
    let rk_steps = a.rk_steps.unwrap_or(needed);
    let rk = SolveSettings {
        steps_per_cycle: rk_steps,
        ..rk_default.clone()
    };
    let mut timings = Vec::new();
    let mut rk_reference = s_ex.rms.clone();
    for (label, rk_set) in [
        (
            format!("single steady state, RK at {rk_steps} steps/cycle"),
            &rk,
        ),
        (
            format!(
                "single steady state, RK at {} steps/cycle (default)",
                rk_default.steps_per_cycle
            ),
            &rk_default,
        ),
    ] {
        let (t_rk, s_rk) = best_single(single, || Ok(steady_state(&model, op, rk_set)?.state))?;
        let d = worst_rel(&s_ex.rms, &s_rk.rms);
        rk_reference = s_rk.rms;
        timings.push(timing(
            &label,
            1,
            cycles,
            rk_set.steps_per_cycle,
            t_rk,
            t_ex,
            1,
            d,
            0,
        ));
    }
    let d = worst_rel(&s_other.rms, &rk_reference);
    timings.push(timing(
        other_label,
        1,
        cycles,
        rk_default.steps_per_cycle,
        timings[1].rk_seconds,
        t_ex_other,
        1,
        d,
        0,
    ));

    // (b) the phase curve and (c) the map
    let n_curve = if a.quick { 9 } else { 41 };
    let (n_omega, n_phi) = map_size(a.quick);
    let curve: Vec<OperatingPoint> = model
        .phasing
        .grid(n_curve)
        .into_iter()
        .map(|p| OperatingPoint::new(0.8, p))
        .collect();
    timings.push(grid_timing(
        &format!("{n_curve}-point phase curve at Omega 0.8"),
        &model,
        &curve,
        &rk,
        &exact,
        repeat,
    )?);
    let map = map_points(&model, n_omega, n_phi);
    timings.push(map_timing(
        &format!("{n_omega} x {n_phi} (Omega 0.1..2.5 x phi) map, RK step scaled by 0.8/Omega"),
        &model,
        &map,
        n_phi,
        &rk,
        &exact,
    )?);
    Ok(PresetBench {
        preset: preset.to_string(),
        teeth: model.teeth.clone(),
        system_period_cycles: period,
        rk_steps_for_1e_4: needed,
        timings,
        exact_events: exact_events(&model, op, &exact),
    })
}

/// The most repetitions `--repeat` takes: a full bench repeated more would run for days.
const MAX_REPEAT: u32 = 100;

pub fn run(a: BenchArgs) -> anyhow::Result<()> {
    let repeat = a.repeat.unwrap_or(if a.quick { 1 } else { 3 });
    if !(1..=MAX_REPEAT).contains(&repeat) {
        anyhow::bail!("invalid --repeat {repeat}: must be a whole number from 1 to {MAX_REPEAT}");
    }
    let mut presets = Vec::new();
    for p in &a.presets {
        errln!("benchmarking {p} ...");
        presets.push(bench_preset(&a, p, repeat)?);
    }
    errln!("benchmarking shooting and continuation (ratio1) ...");
    let shooting = bench_shooting(a.rms, repeat * SINGLE_RUNS_PER_REPEAT, repeat, a.quick)?;
    let mut auto_maps = Vec::new();
    for p in &a.presets {
        errln!("benchmarking the --steady auto map ({p}) ...");
        auto_maps.push(bench_auto_map(p, a.rms, map_size(a.quick), repeat)?);
    }
    errln!("benchmarking a design search ...");
    let design = super::design::bench_search(a.quick)?;
    let report = Report {
        threads: rayon::current_num_threads(),
        quick: a.quick,
        exact_rms: a.rms,
        presets,
        shooting,
        auto_maps,
        design,
    };
    if a.json {
        return print_json(&report);
    }
    outln!(
        "gearphase bench: {} rayon threads; exact engine RMS {:?}; best of {repeat} (single runs: \
         of at least {} and {SINGLE_SECONDS} s){}",
        report.threads,
        a.rms,
        repeat * SINGLE_RUNS_PER_REPEAT,
        if a.quick { " (quick)" } else { "" }
    );
    for p in &report.presets {
        outln!(
            "\n{} (z = {}, system period {} cycles): RK needs {} steps/cycle for 1e-4 at Omega 0.8",
            p.preset,
            super::teeth_text(&p.teeth),
            p.system_period_cycles,
            p.rk_steps_for_1e_4
        );
        outln!(
            "  {:<62} {:>10} {:>10} {:>8} {:>12} {:>12} {:>9}",
            "task",
            "RK [s]",
            "exact [s]",
            "ratio",
            "RK cyc/s/c",
            "ex cyc/s/c",
            "max diff"
        );
        for t in &p.timings {
            outln!(
                "  {:<62} {:>10.4} {:>10.5} {:>8.1} {:>12.3e} {:>12.3e} {:>9.1e}{}",
                t.task,
                t.rk_seconds,
                t.exact_seconds,
                t.speedup,
                t.rk_cycles_per_second_per_core,
                t.exact_cycles_per_second_per_core,
                t.max_rms_rel_diff,
                if t.unsettled > 0 {
                    format!(
                        "  (at Omega {:.3}, phi {:.4}; {} unsettled points excluded)",
                        t.worst_point[0], t.worst_point[1], t.unsettled
                    )
                } else {
                    String::new()
                }
            );
        }
        let e = &p.exact_events;
        outln!(
            "  exact engine per cycle: {:.1} substeps, {:.2} crossings, {:.2} series steps, {:.2} exact checks; \
             {} exponentials built; {:.0} ns per event",
            e.substeps_per_cycle,
            e.crossings_per_cycle,
            e.series_steps_per_cycle,
            e.exact_checks_per_cycle,
            e.exponentials_built,
            e.ns_per_event
        );
    }
    print_shooting(&report.shooting);
    outln!("\nsteady states by auto (shoot where marching comes to an orbit) against marching");
    for t in &report.auto_maps {
        print_auto_map(t);
    }
    let d = &report.design;
    outln!(
        "\n{}: {} sets in {:.2} s wall ({:.2} sets/s), CPU {} ({} sets per CPU s)",
        d.task,
        d.sets,
        d.wall_seconds,
        d.sets_per_second,
        d.cpu_seconds.map_or("n/a".into(), |c| format!("{c:.2} s")),
        d.sets_per_cpu_second
            .map_or("n/a".into(), |r| format!("{r:.2}"))
    );
    Ok(())
}

/// `(Omega points, phi points)` of the map rows.
fn map_size(quick: bool) -> (usize, usize) {
    if quick { (13, 4) } else { (121, 26) }
}
