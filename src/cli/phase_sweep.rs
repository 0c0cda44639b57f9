//! `gearphase phase-sweep`: RMS versus phase at one Omega and the optimal phases.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use gearphase::design::objective::{DEFAULT_PHASE_TOLERANCE, PhaseTolerance};
use gearphase::design::{Assembly, assembly};
use gearphase::measure::{OptimalPhase, PhaseVerdict, Verdict, verdict_summary};
use gearphase::orbit::SteadyPath;
use gearphase::sweep::RobustOptimum;
use gearphase::sweep::{Budget, DEFAULT_TOLERANCE_FRACTION, GridCell, PhaseSweep, phase_sweep};
use gearphase::units::Units;
use gearphase::{Model, OperatingPoint};

use super::args::SpeedArgs;
use super::{ParamArgs, SolveArgs, print_json, print_warnings, sig, warn_coarse_rk};

#[derive(Args, Debug)]
pub struct PhaseSweepArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Phases over the complete range [0, g/z2), endpoint excluded
    #[arg(long, default_value_t = 41)]
    pub points: usize,
    /// Depth an optimal phase must exceed, as a fraction of the mean RMS ("calculation error")
    #[arg(long, default_value_t = DEFAULT_TOLERANCE_FRACTION)]
    pub tolerance: f64,
    /// Assembly error for the optimal phases' robustness: a share of the phasing range (2%),
    /// stage-II mesh cycles (0.001) or an angle of gear 3 on the shaft (0.5deg)
    #[arg(long, value_name = "D", default_value_t = DEFAULT_PHASE_TOLERANCE)]
    pub phase_tol: PhaseTolerance,
    /// Print JSON instead of the readable table
    #[arg(long)]
    pub json: bool,
    /// Also write the curve to this CSV file
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Run even when the estimated time or memory exceeds the limits (12 h, 2 GiB)
    #[arg(long)]
    pub force: bool,
}

#[derive(Serialize)]
struct Output<'a> {
    teeth: [u32; 4],
    omega: f64,
    /// Stage-I mesh frequency [Hz] and input-shaft speed [rpm] of Omega (docs/units.md).
    mesh_hz: f64,
    input_rpm: f64,
    /// Multiply a dimensionless RMS by this for the DTE velocity in m/s (`b1 wn`).
    velocity_scale_m_per_s: f64,
    phase_range: f64,
    tolerance: f64,
    phase: &'a [f64],
    rms_u1_dot: &'a [f64],
    rms_u3_dot: &'a [f64],
    periodic: &'a [bool],
    /// The steady-state verdict per point (docs/verdict.md) and the period in mesh cycles.
    verdict: Vec<Verdict>,
    period_mesh_cycles: Vec<Option<u32>>,
    /// How each point's steady state was found (march, shoot, auto-shoot, auto-march).
    steady: Vec<SteadyPath>,
    /// The worth of the phase for u1' (grid values): worst and best phase, max and min RMS,
    /// `100 (max - min) / max`; the same with `_u3` for u3'.
    worst_phase: f64,
    best_phase: f64,
    rms_max: f64,
    rms_min: f64,
    reduction_percent: f64,
    worst_phase_u3: f64,
    best_phase_u3: f64,
    rms_max_u3: f64,
    rms_min_u3: f64,
    reduction_percent_u3: f64,
    /// The same extremes as DTE velocities [m/s].
    rms_max_m_per_s: f64,
    rms_min_m_per_s: f64,
    rms_max_u3_m_per_s: f64,
    rms_min_u3_m_per_s: f64,
    no_effect: bool,
    optimal_phases: Vec<f64>,
    optimal: &'a [OptimalPhase],
    no_effect_u3: bool,
    optimal_phases_u3: Vec<f64>,
    optimal_u3: &'a [OptimalPhase],
    /// True when two or more responses exist at some phase; the grid phases where they do.
    coexisting: bool,
    coexisting_between: &'a [[f64; 2]],
    /// Which response each sample lies on (an index into `responses`).
    sample_response: &'a [usize],
    /// The assembly error [stage-II mesh cycles] the `robust` entries use.
    phase_tol_cycles: f64,
    responses: Vec<ResponseOut<'a>>,
}

/// One response with its optimal phases' assembly instructions and robustness.
#[derive(Serialize)]
struct ResponseOut<'a> {
    #[serde(flatten)]
    response: &'a gearphase::sweep::Response,
    robust_u1: Vec<Robust>,
    robust_u3: Vec<Robust>,
}

#[derive(Serialize)]
struct Robust {
    #[serde(flatten)]
    robust: RobustOptimum,
    /// The optimal phase as the angle of gear 3 against gear 2 (docs/assembly.md).
    assembly: Assembly,
}

pub fn run(a: PhaseSweepArgs) -> anyhow::Result<()> {
    let model = Model::new(&a.params.params()?)?;
    let settings = a.solve.settings()?;
    let omega = a.speed.omega(&model, None)?;
    let half_width = a.phase_tol.checked_cycles(&model.phasing)?;
    let units = Units::of(&model);
    warn_coarse_rk(&model, &settings, omega);
    let one = OperatingPoint::new(omega, 0.0);
    one.validate()?;
    gearphase::solve::cost::check_run(&model, one, &settings)?;
    Budget::of_points(
        &[omega],
        a.points as f64,
        &settings,
        model.phasing.system_period_cycles(),
        rayon::current_num_threads(),
        model.fastest_rate(),
    )
    .check(a.force)?;
    let bar = ProgressBar::new(a.points as u64);
    bar.set_style(ProgressStyle::with_template(
        "{msg} {bar:30} {pos}/{len} [{elapsed} < {eta}]",
    )?);
    bar.set_message(format!("phase sweep at Omega {}", omega));
    let progress = |_: &GridCell, done: usize, _: usize| bar.set_position(done as u64);
    let sweep = phase_sweep(
        &model,
        omega,
        a.points,
        a.tolerance,
        &settings,
        &AtomicBool::new(false),
        &progress,
    )?;
    bar.finish_and_clear();
    if let Some(path) = &a.csv {
        gearphase::io::write_atomic(path, |w| {
            writeln!(
                w,
                "phase,rms_u1_dot,rms_u3_dot,impact_stage1,impact_stage2,periodic,steady,verdict,period_mesh_cycles"
            )?;
            for c in &sweep.cells {
                writeln!(
                    w,
                    "{},{},{},{},{},{},{},{},{}",
                    c.phase,
                    c.rms[0],
                    c.rms[1],
                    c.impact[0],
                    c.impact[1],
                    c.periodic,
                    c.steady,
                    c.verdict,
                    c.period_mesh_cycles
                        .map_or(String::new(), |p| p.to_string())
                )?;
            }
            Ok(())
        })?;
        errln!("wrote {}", path.display());
    }
    let (w1, w3) = (sweep.worth_u1, sweep.worth_u3);
    let phases = |v: &PhaseVerdict| v.optimal.iter().map(|o| o.phase).collect::<Vec<_>>();
    if a.json {
        return print_json(&Output {
            teeth: model.teeth,
            omega,
            mesh_hz: units.mesh_hz(omega),
            input_rpm: units.input_rpm(omega),
            velocity_scale_m_per_s: units.velocity_m_per_s(1.0),
            phase_range: sweep.phase_range,
            tolerance: a.tolerance,
            phase: &sweep.phase,
            rms_u1_dot: &sweep.rms_u1_dot,
            rms_u3_dot: &sweep.rms_u3_dot,
            periodic: &sweep.periodic,
            verdict: sweep.cells.iter().map(|c| c.verdict).collect(),
            period_mesh_cycles: sweep.cells.iter().map(|c| c.period_mesh_cycles).collect(),
            steady: sweep.cells.iter().map(|c| c.steady).collect(),
            worst_phase: w1.worst_phase,
            best_phase: w1.best_phase,
            rms_max: w1.rms_max,
            rms_min: w1.rms_min,
            reduction_percent: w1.reduction_percent,
            worst_phase_u3: w3.worst_phase,
            best_phase_u3: w3.best_phase,
            rms_max_u3: w3.rms_max,
            rms_min_u3: w3.rms_min,
            reduction_percent_u3: w3.reduction_percent,
            rms_max_m_per_s: units.velocity_m_per_s(w1.rms_max),
            rms_min_m_per_s: units.velocity_m_per_s(w1.rms_min),
            rms_max_u3_m_per_s: units.velocity_m_per_s(w3.rms_max),
            rms_min_u3_m_per_s: units.velocity_m_per_s(w3.rms_min),
            no_effect: sweep.verdict_u1.no_effect,
            optimal_phases: phases(&sweep.verdict_u1),
            optimal: &sweep.verdict_u1.optimal,
            no_effect_u3: sweep.verdict_u3.no_effect,
            optimal_phases_u3: phases(&sweep.verdict_u3),
            optimal_u3: &sweep.verdict_u3.optimal,
            coexisting: sweep.responses.coexisting,
            coexisting_between: &sweep.responses.coexisting_between,
            sample_response: &sweep.responses.sample_response,
            phase_tol_cycles: half_width,
            responses: sweep
                .responses
                .responses
                .iter()
                .map(|r| ResponseOut {
                    response: r,
                    robust_u1: robust(&model, &sweep, r, 0, half_width),
                    robust_u3: robust(&model, &sweep, r, 1, half_width),
                })
                .collect(),
        });
    }
    print_warnings(&model.warnings);
    let z = model.teeth;
    outln!(
        "phase sweep  z = {}/{}/{}/{}  Omega = {}  {} phases over [0, {:.6})",
        z[0],
        z[1],
        z[2],
        z[3],
        omega,
        a.points,
        sweep.phase_range
    );
    outln!(
        "             stage-I mesh {:.1} Hz, input shaft {:.0} rpm; RMS 1 = {} m/s DTE velocity",
        units.mesh_hz(omega),
        units.input_rpm(omega),
        sig(units.velocity_m_per_s(1.0))
    );
    outln!(
        "{:>10} {:>12} {:>12}  impact I / II",
        "phi",
        "RMS u1'",
        "RMS u3'"
    );
    for c in &sweep.cells {
        outln!(
            "{:>10.6} {:>12.6} {:>12.6}  {} / {}{}",
            c.phase,
            c.rms[0],
            c.rms[1],
            c.impact[0],
            c.impact[1],
            match c.verdict {
                Verdict::Periodic => "",
                Verdict::NotSettled => "  (not settled)",
                Verdict::NotPeriodic => "  (not periodic)",
            }
        );
    }
    for (j, name, v, w) in [
        (0, "u1'", &sweep.verdict_u1, w1),
        (1, "u3'", &sweep.verdict_u3, w3),
    ] {
        outln!(
            "{name}: best phase {:.6} (RMS {}, {} m/s), worst {:.6} (RMS {}, {} m/s): the best phase \
             lowers the RMS by {:.1} %",
            w.best_phase,
            sig(w.rms_min),
            sig(units.velocity_m_per_s(w.rms_min)),
            w.worst_phase,
            sig(w.rms_max),
            sig(units.velocity_m_per_s(w.rms_max)),
            w.reduction_percent
        );
        if sweep.responses.responses.len() > 1 {
            coexisting_lines(
                name,
                j,
                &sweep,
                w.reduction_percent,
                &model,
                half_width,
                a.phase_tol,
            );
        } else if v.no_effect {
            outln!(
                "{name}: phase has no effect (max - min = {:.2e} < tolerance {:.2e})",
                v.max - v.min,
                v.tolerance
            );
        } else if v.optimal.is_empty() {
            outln!(
                "{name}: no minimum deeper than the tolerance {:.2e}",
                v.tolerance
            );
        } else {
            let list: Vec<String> = v
                .optimal
                .iter()
                .map(|o| format!("{:.6} (RMS {})", o.phase, sig(o.rms)))
                .collect();
            outln!("{name}: optimal phases {}", list.join(", "));
            if let Some(r) = sweep.responses.responses.first() {
                robust_lines(name, &robust(&model, &sweep, r, j, half_width), a.phase_tol);
            }
        }
    }
    if let Some(line) = verdict_summary(sweep.cells.iter().map(|c| c.verdict)) {
        outln!("verdict {line}");
    }
    Ok(())
}

/// The robustness and assembly instruction of response `r`'s optimal phases of stage `j`.
fn robust(
    model: &Model,
    sweep: &PhaseSweep,
    r: &gearphase::sweep::Response,
    j: usize,
    half_width: f64,
) -> Vec<Robust> {
    let samples = [&sweep.rms_u1_dot, &sweep.rms_u3_dot][j];
    r.robust(j, samples, half_width, sweep.phase_range)
        .into_iter()
        .map(|robust| Robust {
            assembly: assembly(&model.phasing, robust.phase),
            robust,
        })
        .collect()
}

/// One line per optimal phase: its assembly instruction and what survives the assembly error.
fn robust_lines(name: &str, list: &[Robust], tol: PhaseTolerance) {
    for r in list {
        let (o, asm) = (&r.robust, &r.assembly);
        outln!(
            "{name}:   phi {:.6}: turn gear 3 {} deg against gear 2 ({} teeth of gear 3); within \
             +-{tol} ({} cycles) the RMS reaches {}, the reduction that survives is {:.1} %{}",
            o.phase,
            sig(asm.gear3_degrees),
            sig(asm.gear3_teeth),
            sig(o.half_width),
            sig(o.worst_rms),
            o.surviving_reduction_percent,
            if o.leaves_response {
                " (the error reaches past this response)"
            } else {
                ""
            }
        );
    }
}

/// Where several responses coexist: the jump said as such, then each response's worth.
fn coexisting_lines(
    name: &str,
    j: usize,
    sweep: &PhaseSweep,
    overall: f64,
    model: &Model,
    half_width: f64,
    tol: PhaseTolerance,
) {
    let rs = &sweep.responses;
    let between: Vec<String> = rs
        .coexisting_between
        .iter()
        .map(|[a, b]| {
            if rs.coexisting_between.len() == 1 && rs.responses.iter().all(|r| r.full_range) {
                "at every phase".to_string()
            } else {
                format!("between phi {a:.6} and {b:.6}")
            }
        })
        .collect();
    let worth = |r: &gearphase::sweep::Response| [r.worth_u1, r.worth_u3][j];
    let each: Vec<String> = rs
        .responses
        .iter()
        .map(|r| format!("{:.1} %", worth(r).reduction_percent))
        .collect();
    if between.is_empty() {
        outln!(
            "{name}: {} responses meeting at jumps (none coexists with another at a grid phase); \
             the {overall:.1} % includes the jumps, the phase effect on each is {}",
            rs.responses.len(),
            each.join(" and ")
        );
    } else {
        outln!(
            "{name}: {} coexisting responses {}; the {overall:.1} % is the jump between them, the \
             phase effect on each is {}",
            rs.responses.len(),
            between.join(", "),
            each.join(" and ")
        );
    }
    for (k, r) in rs.responses.iter().enumerate() {
        let w = worth(r);
        let arc = if r.full_range {
            "every phase".to_string()
        } else {
            format!("phi {:.6} to {:.6}", r.phi_from, r.phi_to)
        };
        let optimal = [&r.optimal_u1, &r.optimal_u3][j];
        let list: Vec<String> = optimal
            .iter()
            .map(|o| format!("{:.6} (RMS {})", o.phase, sig(o.rms)))
            .collect();
        outln!(
            "{name}: response {} ({arc}): RMS {} to {}, best phase {:.6} lowers it by {:.1} %; \
             optimal phases {}",
            k + 1,
            sig(w.rms_min),
            sig(w.rms_max),
            w.best_phase,
            w.reduction_percent,
            if list.is_empty() {
                "none".to_string()
            } else {
                list.join(", ")
            }
        );
        robust_lines(name, &robust(model, sweep, r, j, half_width), tol);
    }
}
