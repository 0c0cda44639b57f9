//! The command line: subcommands named for what they do, data to stdout, messages to stderr.

mod args;
mod compare;
mod grid;
mod optimal;
mod phase_sweep;
mod response;
mod simulate;
mod sweep;
mod theory;

pub use args::{ParamArgs, SolveArgs};

use clap::{Parser, Subcommand};

/// Dynamics and phase configuration of two-stage spur gear trains.
#[derive(Parser, Debug)]
#[command(name = "gearphase", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Phase-configuration theory, geometry, stiffness and linear modes of a gear set
    #[command(allow_negative_numbers = true)]
    Theory(theory::TheoryArgs),
    /// Steady-state response at one operating point (Omega, phi)
    #[command(allow_negative_numbers = true)]
    Simulate(simulate::SimulateArgs),
    /// RMS versus phase at one Omega over the complete phasing range, with the optimal phases
    #[command(allow_negative_numbers = true)]
    PhaseSweep(phase_sweep::PhaseSweepArgs),
    /// RMS over an (Omega, phi) grid: independent, by continuation up/down, or from several starts
    Sweep(sweep::SweepArgs),
    /// Optimal-phase distribution over Omega, the critical Omega, and max/min RMS over phi
    Optimal(optimal::OptimalArgs),
    /// Compare gear sets: phase-parameter table, RMS maps, optimal phases, plots and report.md
    Compare(compare::CompareArgs),
    /// Hann-windowed FFT of the steady state at one Omega and one or more phases (CSV, plots)
    Spectrum(response::SpectrumArgs),
    /// Time response of the steady state at one Omega and one or more phases (CSV, plots)
    Response(response::ResponseArgs),
}

/// Run the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Some(Command::Theory(a)) => theory::run(a),
        Some(Command::Simulate(a)) => simulate::run(a),
        Some(Command::PhaseSweep(a)) => phase_sweep::run(a),
        Some(Command::Sweep(a)) => sweep::run(a),
        Some(Command::Optimal(a)) => optimal::run(a),
        Some(Command::Compare(a)) => compare::run(a),
        Some(Command::Spectrum(a)) => response::run_spectrum(a),
        Some(Command::Response(a)) => response::run_response(a),
        None => {
            let a = simulate::SimulateArgs::default_summary();
            simulate::run(a)
        }
    }
}

/// Print geometry warnings to stderr (data stays on stdout).
pub fn print_warnings(warnings: &[gearphase::model::GeometryWarning]) {
    for w in warnings {
        eprintln!("warning: {}", w.message);
    }
}

/// Print a JSON value to stdout.
pub fn print_json(value: &impl serde::Serialize) -> anyhow::Result<()> {
    println!("{}", serde_json::to_string_pretty(value)?);
    Ok(())
}
