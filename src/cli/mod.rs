//! The command line: subcommands named for what they do, data to stdout, messages to stderr.

#[macro_use]
pub mod out;
mod args;
mod bench;
mod bench_auto;
mod bench_cpu;
mod bench_orbit;
mod branch;
#[cfg(feature = "plot")]
mod branch_plot;
mod compare;
mod compare_branch;
mod csv_journal;
mod design;
mod files;
mod grid;
mod hints;
mod optimal;
mod orbit;
mod phase_map;
mod phase_sweep;
mod response;
pub mod signals;
mod simulate;
mod stiffness;
mod sweep;
mod sweep_torus;
mod theory;
#[cfg(feature = "tui")]
mod tui;

pub use args::{Choice, ParamArgs, PointArgs, SolveArgs};
pub use hints::{error_text, orbit_error_text, verdict_counts_text, verdict_hint, warning_text};

use clap::{Parser, Subcommand};
use gearphase::Model;
use gearphase::solve::rk;

/// Dynamics and phase configuration of multi-stage spur gear trains (1 to 4 stages).
#[derive(Parser, Debug)]
#[command(name = "gearphase", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Do not print the gear set's geometry warnings (undercut, interference) on stderr; JSON
    /// outputs still list them
    #[arg(long, short, global = true)]
    pub quiet: bool,
}

/// Set once from `--quiet` before the command runs; read by [`print_warnings`].
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Phase-configuration theory, geometry, stiffness and linear modes of a gear set
    #[command(allow_negative_numbers = true)]
    Theory(theory::TheoryArgs),
    /// Mesh stiffness of a gear set's stages or of a bare pair: single-pair and mesh curves
    Stiffness(stiffness::StiffnessArgs),
    /// Steady-state response at one operating point (Omega, phi)
    #[command(allow_negative_numbers = true)]
    Simulate(simulate::SimulateArgs),
    /// RMS versus phase at one Omega over the complete phasing range, with the optimal phases
    #[command(allow_negative_numbers = true)]
    PhaseSweep(phase_sweep::PhaseSweepArgs),
    /// RMS over the phase torus at one Omega (a grid on its fundamental domain), with the
    /// optimal phase sets: the curve for two stages, a heat map for three
    #[command(allow_negative_numbers = true)]
    PhaseMap(phase_map::PhaseMapArgs),
    /// RMS over an (Omega, phi) grid: independent, by continuation up/down, or from several starts
    #[command(allow_negative_numbers = true)]
    Sweep(sweep::SweepArgs),
    /// Optimal-phase distribution over Omega, the critical Omega, and max/min RMS over phi
    #[command(allow_negative_numbers = true)]
    Optimal(optimal::OptimalArgs),
    /// Compare gear sets: phase-parameter table, RMS maps, optimal phases, plots and report.md
    #[command(allow_negative_numbers = true)]
    Compare(compare::CompareArgs),
    /// Hann-windowed FFT of the steady state at one Omega and one or more phases (CSV, plots)
    #[command(allow_negative_numbers = true)]
    Spectrum(response::SpectrumArgs),
    /// Time response of the steady state at one Omega and one or more phases (CSV, plots)
    #[command(allow_negative_numbers = true)]
    Response(response::ResponseArgs),
    /// The interactive dashboard (the default when no subcommand is given)
    #[cfg(feature = "tui")]
    #[command(allow_negative_numbers = true)]
    Tui(tui::TuiArgs),
    /// The periodic orbit at one operating point by shooting: Floquet multipliers and stability
    #[command(allow_negative_numbers = true)]
    Orbit(orbit::OrbitArgs),
    /// A branch of periodic orbits over Omega (or phi) by continuation, with its bifurcations
    #[command(allow_negative_numbers = true)]
    Branch(branch::BranchArgs),
    /// Search the tooth sets of a total ratio, each at its best assembly phase for a speed band,
    /// ranked by vibration; in parts for a cluster (--shard K/N, design merge)
    #[command(allow_negative_numbers = true)]
    Design(design::DesignArgs),
    /// Time the exact engine against the Runge-Kutta reference (single run, phase curve, map)
    Bench(bench::BenchArgs),
}

/// Run the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    QUIET.store(cli.quiet, std::sync::atomic::Ordering::Relaxed);
    if !runs_dashboard(&cli) {
        signals::listen()?;
    }
    match cli.command {
        Some(Command::Theory(a)) => theory::run(a),
        Some(Command::Simulate(a)) => simulate::run(a),
        Some(Command::Stiffness(a)) => stiffness::run(a),
        Some(Command::PhaseSweep(a)) => phase_sweep::run(a),
        Some(Command::PhaseMap(a)) => phase_map::run(a),
        Some(Command::Sweep(a)) => sweep::run(a),
        Some(Command::Optimal(a)) => optimal::run(a),
        Some(Command::Orbit(a)) => orbit::run(a),
        Some(Command::Branch(a)) => branch::run(a),
        Some(Command::Compare(a)) => compare::run(a),
        Some(Command::Spectrum(a)) => response::run_spectrum(a),
        Some(Command::Response(a)) => response::run_response(a),
        #[cfg(feature = "tui")]
        Some(Command::Tui(a)) => tui::run(a),
        #[cfg(feature = "tui")]
        None => tui::run(tui::TuiArgs::default_start()),
        #[cfg(not(feature = "tui"))]
        None => simulate::run(simulate::SimulateArgs::default_summary()),
        Some(Command::Design(a)) => design::run(a),
        Some(Command::Bench(a)) => bench::run(a),
    }
}

/// Whether `cli` starts the dashboard, which handles its own signals.
fn runs_dashboard(cli: &Cli) -> bool {
    match cli.command {
        #[cfg(feature = "tui")]
        Some(Command::Tui(_)) | None => true,
        _ => false,
    }
}

/// Print geometry warnings to stderr (data stays on stdout), unless `--quiet`.
pub fn print_warnings(warnings: &[gearphase::model::GeometryWarning]) {
    if QUIET.load(std::sync::atomic::Ordering::Relaxed) {
        return;
    }
    for w in warnings {
        errln!("warning: {}", warning_text(w));
    }
}

/// Tooth counts in gear order, `12/24/12/24`.
pub fn teeth_text(teeth: &gearphase::stage::PerStage<gearphase::stage::Pair<u32>>) -> String {
    teeth
        .gears()
        .map(u32::to_string)
        .collect::<Vec<_>>()
        .join("/")
}

/// Seconds above which a single steady state's estimated time is announced on stderr.
const LONG_RUN_SECONDS: f64 = 10.0;

/// Announce on stderr a single steady state at `omega` that may take long (see
/// [`long_run_note`]).
pub fn note_long_run(model: &Model, settings: &gearphase::SolveSettings, omega: f64, runs: usize) {
    if let Some(note) = long_run_note(model, settings, omega, runs) {
        errln!("{note}");
    }
}

/// The note for `runs` steady states at `omega` whose estimated time, the sweep budget's
/// ([`gearphase::sweep::Budget`]), exceeds [`LONG_RUN_SECONDS`]. The exact engine's cost
/// grows as `1/Omega` (its substeps follow the fastest mode), so a small Omega can take minutes
/// with no other output.
fn long_run_note(
    model: &Model,
    settings: &gearphase::SolveSettings,
    omega: f64,
    runs: usize,
) -> Option<String> {
    use gearphase::sweep::{Budget, Mode, SweepPlan, human_duration};
    let op = gearphase::OperatingPoint::new(omega, 0.0);
    if op.validate().is_err() || gearphase::solve::cost::check_run(model, op, settings).is_err() {
        return None; // the run is refused with its own message: no estimate before it
    }
    let plan = SweepPlan {
        omegas: vec![omega],
        phases: vec![0.0; runs.max(1)],
        mode: Mode::Independent,
    };
    let b = Budget::estimate(&plan, model, settings, 1, model.fastest_rate());
    (b.wall_seconds > LONG_RUN_SECONDS).then(|| {
        format!(
            "note: at Omega = {} this may take about {} ({} mesh cycles of {:.3e} time \
             units each)",
            gearphase::numfmt::num(omega),
            human_duration(b.wall_seconds),
            b.cycles_per_solve,
            2.0 * std::f64::consts::PI / omega
        )
    })
}

/// Warn on stderr when `settings` run the Runge-Kutta engine with a step at `omega` that
/// resolves the fastest mode coarsely (`|lambda| h` above [`rk::RK4_RESOLVED`]); steps outside
/// RK4's stability region are refused by the library itself ([`rk::check_step`]).
pub fn warn_coarse_rk(model: &Model, settings: &gearphase::SolveSettings, omega: f64) {
    if settings.engine != gearphase::solve::Engine::Rk {
        return;
    }
    let steps = settings.steps_per_cycle;
    let z = rk::step_rate(model, omega, steps);
    if z > rk::RK4_RESOLVED && z <= rk::RK4_STABILITY_RADIUS {
        errln!(
            "warning: at Omega = {} a Runge-Kutta step spans |lambda| h = {z:.2} of the fastest \
             mode (above {}): the RMS may be off (for ratio1 0.5 % at 1, 12 % at 2.1); use \
             --steps-per-cycle {} or more, or the exact engine",
            gearphase::numfmt::num(omega),
            rk::RK4_RESOLVED,
            rk::steps_for(model, omega, rk::RK4_RESOLVED)
        );
    }
}

/// `x` with six significant digits for the readable summaries: fixed point from 1e-3 to 1e6
/// (`0.524885`, `13629.2`), exponent outside (`1.23457e-7`), so a small RMS is not printed as
/// `0.000000`. JSON and CSV carry full precision.
pub fn sig(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || !a.is_finite() {
        return format!("{x}");
    }
    if (1e-3..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.5e}")
    }
}

/// Print a JSON value to stdout.
pub fn print_json(value: &impl serde::Serialize) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    outln!("{text}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{long_run_note, sig};

    /// A small Omega is announced with its estimate (the exact engine's substeps grow as
    /// 1/Omega); the bench point is not.
    #[test]
    fn long_runs_at_small_omega_are_announced() {
        let m = gearphase::Model::new(&gearphase::GearTrainParams::default()).unwrap();
        let st = gearphase::SolveSettings::default();
        let note = long_run_note(&m, &st, 1e-6, 1).expect("announced");
        assert!(
            note.contains("Omega = 1e-6") && note.contains("about"),
            "{note}"
        );
        // 2e-7 takes five times as long: minutes (1e-7 is past the steps limit and refused)
        let note = long_run_note(&m, &st, 2e-7, 1).expect("announced");
        assert!(note.contains("min"), "{note}");
        assert!(long_run_note(&m, &st, 0.8, 1).is_none());
        assert!(long_run_note(&m, &st, 0.01, 1).is_none());
    }

    #[test]
    fn sig_keeps_six_significant_digits() {
        assert_eq!(sig(0.5248851261701785), "0.524885");
        assert_eq!(sig(13629.244232), "13629.2");
        assert_eq!(sig(7.480506122391968e-9), "7.48051e-9");
        assert_eq!(sig(2.5e6), "2.50000e6");
        assert_eq!(sig(0.001), "0.00100000");
        assert_eq!(sig(-0.25), "-0.250000");
        assert_eq!(sig(0.0), "0");
    }
}
