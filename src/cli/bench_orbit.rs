//! The shooting rows of `gearphase bench` (ratio1, phi 0): (a) one cold steady state by
//! shooting from the static state against marching, (b) one whole branch over Omega 0.3-2.0,
//! each beside the targets of the project's issue 14.

use anyhow::Context;
use serde::Serialize;

use gearphase::measure::{POINCARE_TOLERANCE, poincare_period};
use gearphase::orbit::continuation::{
    BifurcationKind, Branch, BranchPoint, BranchSettings, Parameter, continue_branch,
};
use gearphase::orbit::{OrbitSettings, PeriodMap, measure};
use gearphase::solve::{Engine, RmsMethod};
use gearphase::{GearTrainParams, Model, OperatingPoint, SolveSettings, steady_state};

use super::bench::{best_single, rel};
use super::bench_cpu::best_wall_cpu;

/// The gear set and phase of the shooting rows (the targets are stated for it).
const PRESET: &str = "ratio1";
const PHASE: f64 = 0.0;
/// Period-1 points that Newton reaches from the static state.
const SINGLE_OMEGAS: [f64; 2] = [1.3, 0.5];
const BRANCH_RANGE: [f64; 2] = [0.3, 2.0];
/// Issue 14's targets.
const TARGET_SHOOT_SECONDS: f64 = 1e-4;
const TARGET_SPEEDUP: f64 = 8.0;
const TARGET_BRANCH_SECONDS: f64 = 0.5;
/// A marched Poincare point this close (scaled, like Newton's residual) to the shot state is
/// the same orbit: marching from static may settle on another attractor where orbits coexist.
const SAME_ORBIT: f64 = 1e-4;
/// The shot orbit's RMS is marching's to this (relative) where marching settles on it.
const RMS_TOLERANCE: f64 = 1e-6;

/// One steady state by shooting (new period map, Newton from the static state, the RMS
/// measured on one period) against `steady_state` (exact engine, 300 + 200 cycles).
#[derive(Debug, Serialize)]
pub struct ShootTiming {
    task: String,
    omega: f64,
    phase: f64,
    newton_iterations: u32,
    shoot_seconds: f64,
    marching_seconds: f64,
    /// `marching_seconds / shoot_seconds`.
    speedup: f64,
    target_shoot_seconds: f64,
    target_speedup: f64,
    met: bool,
    /// Relative RMS difference (u1', u3', the larger) between the shot orbit and marching.
    max_rms_rel_diff: f64,
    /// Marching's Poincare section repeats with period 1 (to `POINCARE_TOLERANCE`): where it
    /// does not, its transient's remainder is in the difference.
    marching_settled: bool,
}

/// One branch as `gearphase branch --preset ratio1 --phase 0 --omega 0.3:2.0 --no-switch`
/// computes it: the marched start orbit and the continuation.
#[derive(Debug, Serialize)]
pub struct BranchTiming {
    task: String,
    points: usize,
    /// Best wall-clock seconds of the runs.
    seconds: f64,
    /// Best CPU seconds of the runs (this thread's; null where unmeasurable).
    cpu_seconds: Option<f64>,
    target_seconds: f64,
    /// Which time `met` is judged by: `cpu` (the continuation is one thread, and on a shared
    /// machine its wall clock is mostly other processes'), or `wall` where no CPU time is.
    judged_by: &'static str,
    met: bool,
    folds_omega: Vec<f64>,
    /// Branch points where marching from the static state settled on the same orbit, and
    /// the largest relative RMS difference over them.
    compared: usize,
    max_rms_rel_diff: f64,
    /// `[Omega, phi]` of the largest difference (none when nothing was compared).
    worst_point: Option<[f64; 2]>,
    /// `max_rms_rel_diff` is at most `RMS_TOLERANCE`.
    rms_agrees: bool,
    /// Branch points where marching did not settle with period 1 or settled elsewhere.
    not_compared: usize,
}

#[derive(Debug, Serialize)]
pub struct ShootingBench {
    preset: String,
    steady_states: Vec<ShootTiming>,
    branch: BranchTiming,
}

fn exact_settings(rms: RmsMethod) -> SolveSettings {
    SolveSettings {
        engine: Engine::Exact,
        rms,
        ..SolveSettings::default()
    }
}

/// The shooting rows; `repeat` as for the other rows (single states: at least `single` runs).
pub fn bench_shooting(
    rms: RmsMethod,
    single: u32,
    repeat: u32,
    quick: bool,
) -> anyhow::Result<ShootingBench> {
    let model = Model::new(&GearTrainParams::load(PRESET)?)?;
    let solve = exact_settings(rms);
    let steady_states = SINGLE_OMEGAS
        .iter()
        .map(|&w| shoot_timing(&model, OperatingPoint::new(w, PHASE), &solve, single))
        .collect::<anyhow::Result<_>>()?;
    let branch = branch_timing(&model, &solve, repeat, quick)?;
    Ok(ShootingBench {
        preset: PRESET.into(),
        steady_states,
        branch,
    })
}

fn shoot_timing(
    model: &Model,
    op: OperatingPoint,
    solve: &SolveSettings,
    single: u32,
) -> anyhow::Result<ShootTiming> {
    let orbit_settings = OrbitSettings::default();
    let start = model.static_state().fixed::<6>();
    let (t_shoot, (orbit, record)) = best_single(single, || {
        let mut map = PeriodMap::new(model, op, orbit_settings.period_multiple, solve)?;
        let orbit = map
            .shoot(start, &orbit_settings)
            .with_context(|| format!("shooting at Omega {}", op.omega))?;
        let record = measure(&mut map, orbit.state)?;
        Ok((orbit, record))
    })?;
    let (t_march, marched) = best_single(single, || {
        Ok(steady_state(model, op, &solve.marching())?.state)
    })?;
    let diff = rel(record.rms[0], marched.rms[0]).max(rel(record.rms[1], marched.rms[1]));
    let speedup = t_march / t_shoot;
    Ok(ShootTiming {
        task: format!(
            "steady state by shooting from static, Omega {} (new map + Newton + RMS)",
            op.omega
        ),
        omega: op.omega,
        phase: op.phase(),
        newton_iterations: orbit.newton_iterations,
        shoot_seconds: t_shoot,
        marching_seconds: t_march,
        speedup,
        target_shoot_seconds: TARGET_SHOOT_SECONDS,
        target_speedup: TARGET_SPEEDUP,
        met: t_shoot <= TARGET_SHOOT_SECONDS && speedup >= TARGET_SPEEDUP,
        max_rms_rel_diff: diff,
        marching_settled: settled_period_1(&marched.poincare),
    })
}

fn settled_period_1(poincare: &[gearphase::solve::StateVector]) -> bool {
    poincare_period(poincare, POINCARE_TOLERANCE) == Some(1)
}

/// The whole branch, as the `branch` command makes it, timed; then each point against
/// marching from the static state (every point, or every fourth with `quick`).
fn branch_timing(
    model: &Model,
    solve: &SolveSettings,
    repeat: u32,
    quick: bool,
) -> anyhow::Result<BranchTiming> {
    let settings = BranchSettings {
        max_points: 1000,
        ..BranchSettings::default()
    };
    let start_op = OperatingPoint::new(BRANCH_RANGE[0], PHASE);
    let (seconds, cpu_seconds, branch) = best_wall_cpu(repeat, || {
        let marched = steady_state(model, start_op, &solve.marching())?.state;
        continue_branch(
            model,
            start_op,
            Parameter::Omega,
            BRANCH_RANGE,
            marched.poincare[0].fixed::<6>(),
            &settings,
            solve,
        )
        .context("the ratio1 branch from Omega 0.3")
    })?;
    let check = against_marching(model, solve, &branch, if quick { 4 } else { 1 })?;
    let judged = cpu_seconds.unwrap_or(seconds);
    Ok(BranchTiming {
        task: format!(
            "branch over Omega {}-{} at phi {PHASE}, no switching (march to the start + continue)",
            BRANCH_RANGE[0], BRANCH_RANGE[1]
        ),
        points: branch.points.len(),
        seconds,
        cpu_seconds,
        target_seconds: TARGET_BRANCH_SECONDS,
        judged_by: if cpu_seconds.is_some() { "cpu" } else { "wall" },
        met: judged <= TARGET_BRANCH_SECONDS,
        folds_omega: folds_omega(&branch),
        compared: check.compared,
        max_rms_rel_diff: check.worst,
        worst_point: check.at,
        rms_agrees: check.worst <= RMS_TOLERANCE,
        not_compared: check.skipped,
    })
}

/// Omega of the branch's folds, in the order met.
pub fn folds_omega(branch: &Branch) -> Vec<f64> {
    branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Fold)
        .map(|b| b.point.point.omega)
        .collect()
}

struct Check {
    compared: usize,
    worst: f64,
    at: Option<[f64; 2]>,
    skipped: usize,
}

/// Every `every`-th branch point against `steady_state` from static at its operating point,
/// where marching settles with period 1 on the same orbit.
fn against_marching(
    model: &Model,
    solve: &SolveSettings,
    branch: &Branch,
    every: usize,
) -> anyhow::Result<Check> {
    let mut c = Check {
        compared: 0,
        worst: 0.0,
        at: None,
        skipped: 0,
    };
    for p in branch.points.iter().step_by(every) {
        let Some(d) = marching_difference(model, solve, p)? else {
            c.skipped += 1;
            continue;
        };
        c.compared += 1;
        if d > c.worst || c.at.is_none() {
            c.worst = d;
            c.at = Some([p.point.omega, p.point.phase()]);
        }
    }
    Ok(c)
}

fn marching_difference(
    model: &Model,
    solve: &SolveSettings,
    p: &BranchPoint,
) -> anyhow::Result<Option<f64>> {
    let Ok(marched) = steady_state(model, p.point, &solve.marching()).map(|m| m.state) else {
        return Ok(None);
    };
    if !settled_period_1(&marched.poincare) {
        return Ok(None);
    }
    let distance =
        gearphase::orbit::scaled_residual(&p.orbit.state, &marched.poincare[0].fixed::<6>());
    if distance > SAME_ORBIT {
        return Ok(None);
    }
    Ok(Some(
        rel(p.rms[0], marched.rms[0]).max(rel(p.rms[1], marched.rms[1])),
    ))
}

fn yes_no(met: bool) -> &'static str {
    if met { "met" } else { "NOT met" }
}

/// The table of the shooting rows.
pub fn print_shooting(s: &ShootingBench) {
    outln!(
        "\nshooting, {} phi {PHASE} (targets: <= {} ms and >= {TARGET_SPEEDUP}x marching per steady state, \
         best-of wall time; <= {TARGET_BRANCH_SECONDS} s per branch, CPU time)",
        s.preset,
        TARGET_SHOOT_SECONDS * 1e3
    );
    outln!(
        "  {:<8} {:>6} {:>12} {:>13} {:>8} {:>9}  {:<8}",
        "Omega",
        "Newton",
        "shoot [ms]",
        "marching [ms]",
        "ratio",
        "max diff",
        "target"
    );
    for t in &s.steady_states {
        outln!(
            "  {:<8} {:>6} {:>12.4} {:>13.4} {:>8.1} {:>9.1e}  {:<8}{}",
            t.omega,
            t.newton_iterations,
            t.shoot_seconds * 1e3,
            t.marching_seconds * 1e3,
            t.speedup,
            t.max_rms_rel_diff,
            yes_no(t.met),
            if t.marching_settled {
                ""
            } else {
                "  (marching not settled: its transient's remainder is in the difference)"
            }
        );
    }
    let b = &s.branch;
    let at = b
        .worst_point
        .map_or(String::new(), |p| format!(" at Omega {:.4}", p[0]));
    let cpu = b
        .cpu_seconds
        .map_or("n/a".to_string(), |c| format!("{c:.4} s"));
    outln!(
        "  {}:\n    {} points, {} folds, CPU {cpu}, wall {:.4} s: target {} (judged by {} time)\n    \
         max_rms_rel_diff {:.1e}{at} over {} points where marching settles on the orbit ({} not \
         compared): {} to {RMS_TOLERANCE:e}",
        b.task,
        b.points,
        b.folds_omega.len(),
        b.seconds,
        yes_no(b.met),
        b.judged_by,
        b.max_rms_rel_diff,
        b.compared,
        b.not_compared,
        if b.rms_agrees { "agrees" } else { "DIFFERS" }
    );
}
