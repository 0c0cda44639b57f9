//! `gearphase phase-sweep`: RMS versus phase at one Omega and the optimal phases.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use gearphase::measure::{OptimalPhase, PhaseVerdict};
use gearphase::orbit::SteadyPath;
use gearphase::sweep::{Budget, DEFAULT_TOLERANCE_FRACTION, GridCell, phase_sweep};
use gearphase::{Model, OperatingPoint};

use super::{ParamArgs, SolveArgs, print_json, print_warnings, sig, warn_coarse_rk};

#[derive(Args, Debug)]
pub struct PhaseSweepArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    /// Dimensionless mesh frequency Omega
    #[arg(long)]
    pub omega: f64,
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
    phase_range: f64,
    tolerance: f64,
    phase: &'a [f64],
    rms_u1_dot: &'a [f64],
    rms_u3_dot: &'a [f64],
    periodic: &'a [bool],
    /// How each point's steady state was found (march, shoot, auto-shoot, auto-march).
    steady: Vec<SteadyPath>,
    no_effect: bool,
    optimal_phases: Vec<f64>,
    optimal: &'a [OptimalPhase],
    no_effect_u3: bool,
    optimal_phases_u3: Vec<f64>,
    optimal_u3: &'a [OptimalPhase],
}

pub fn run(a: PhaseSweepArgs) -> anyhow::Result<()> {
    let model = Model::new(&a.params.params()?)?;
    let settings = a.solve.settings()?;
    warn_coarse_rk(&model, &settings, a.omega);
    let one = OperatingPoint::new(a.omega, 0.0);
    one.validate()?;
    gearphase::solve::cost::check_run(&model, one, &settings)?;
    Budget::of_points(
        &[a.omega],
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
    bar.set_message(format!("phase sweep at Omega {}", a.omega));
    let progress = |_: &GridCell, done: usize, _: usize| bar.set_position(done as u64);
    let sweep = phase_sweep(
        &model,
        a.omega,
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
                "phase,rms_u1_dot,rms_u3_dot,impact_stage1,impact_stage2,periodic,steady"
            )?;
            for c in &sweep.cells {
                writeln!(
                    w,
                    "{},{},{},{},{},{},{}",
                    c.phase, c.rms[0], c.rms[1], c.impact[0], c.impact[1], c.periodic, c.steady
                )?;
            }
            Ok(())
        })?;
        eprintln!("wrote {}", path.display());
    }
    let phases = |v: &PhaseVerdict| v.optimal.iter().map(|o| o.phase).collect::<Vec<_>>();
    if a.json {
        return print_json(&Output {
            teeth: model.teeth,
            omega: a.omega,
            phase_range: sweep.phase_range,
            tolerance: a.tolerance,
            phase: &sweep.phase,
            rms_u1_dot: &sweep.rms_u1_dot,
            rms_u3_dot: &sweep.rms_u3_dot,
            periodic: &sweep.periodic,
            steady: sweep.cells.iter().map(|c| c.steady).collect(),
            no_effect: sweep.verdict_u1.no_effect,
            optimal_phases: phases(&sweep.verdict_u1),
            optimal: &sweep.verdict_u1.optimal,
            no_effect_u3: sweep.verdict_u3.no_effect,
            optimal_phases_u3: phases(&sweep.verdict_u3),
            optimal_u3: &sweep.verdict_u3.optimal,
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
        a.omega,
        a.points,
        sweep.phase_range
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
            if c.periodic { "" } else { "  (not periodic)" }
        );
    }
    for (name, v) in [("u1'", &sweep.verdict_u1), ("u3'", &sweep.verdict_u3)] {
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
    if sweep.periodic.iter().any(|p| !p) {
        outln!(
            "note: some points are not periodic (halves differ by > 1e-3); their RMS is a window average"
        );
    }
    Ok(())
}
