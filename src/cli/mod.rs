//! The command line: subcommands named for what they do, data to stdout, messages to stderr.

mod args;
mod bench;
mod phase_sweep;
mod simulate;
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
    Theory(theory::TheoryArgs),
    /// Steady-state response at one operating point (Omega, phi)
    Simulate(simulate::SimulateArgs),
    /// RMS versus phase at one Omega over the complete phasing range, with the optimal phases
    PhaseSweep(phase_sweep::PhaseSweepArgs),
    /// Time the exact engine against the Runge-Kutta reference (single run, phase curve, map)
    Bench(bench::BenchArgs),
}

/// Run the parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Some(Command::Theory(a)) => theory::run(a),
        Some(Command::Simulate(a)) => simulate::run(a),
        Some(Command::PhaseSweep(a)) => phase_sweep::run(a),
        Some(Command::Bench(a)) => bench::run(a),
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
