//! `gearphase phase-sweep`: RMS versus phase at one Omega and the optimal phases.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use gearphase::io::Provenance;
use gearphase::measure::{OptimalPhase, PhaseVerdict, Verdict, verdict_summary};
use gearphase::orbit::SteadyPath;
use gearphase::sweep::{Budget, DEFAULT_TOLERANCE_FRACTION, GridCell, phase_sweep};
use gearphase::units::{SPEED_COLUMNS, Units};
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
    warnings: Vec<String>,
    /// What the result was computed from (`--preset` reads the gear set back).
    run: Provenance,
}

pub fn run(a: PhaseSweepArgs) -> anyhow::Result<()> {
    let params = a.params.params()?;
    let model = Model::new(&params)?;
    let settings = a.solve.settings()?;
    let run = Provenance::new(&params, &settings);
    let omega = a.speed.omega(&model, None)?;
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
    bar.set_message(format!(
        "phase sweep at Omega {}",
        gearphase::numfmt::num(omega)
    ));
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
            run.write_csv_comment(w)?;
            writeln!(
                w,
                "omega_nd,{SPEED_COLUMNS},phi_cycles,rms_u1_dot_nd,rms_u3_dot_nd,impact_stage1,impact_stage2,periodic,steady,verdict,period_mesh_cycles"
            )?;
            for c in &sweep.cells {
                writeln!(
                    w,
                    "{},{},{},{},{},{},{},{},{},{},{}",
                    omega,
                    units.speed_columns(omega),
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
            warnings: model.warnings.iter().map(|w| w.message.clone()).collect(),
            run,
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
        gearphase::numfmt::num(omega),
        a.points,
        sweep.phase_range
    );
    outln!(
        "             stage-I mesh {} Hz, input shaft {} rpm; RMS 1 = {} m/s DTE velocity",
        gearphase::numfmt::num(units.mesh_hz(omega)),
        gearphase::numfmt::num(units.input_rpm(omega)),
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
    for (name, v, w) in [
        ("u1'", &sweep.verdict_u1, w1),
        ("u3'", &sweep.verdict_u3, w3),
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
        if v.no_effect {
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
        }
    }
    if let Some(line) = verdict_summary(sweep.cells.iter().map(|c| c.verdict)) {
        outln!("verdict {line}");
    }
    Ok(())
}
