//! `gearphase tui` (and `gearphase` with no subcommand): the interactive dashboard.

use std::path::PathBuf;

use clap::Args;

use gearphase::tui::worker::model::Built;
use gearphase::tui::{Options, State};

use super::{ParamArgs, PointArgs, SolveArgs};

#[derive(Args, Debug)]
// the dashboard shows the settled answer by default: the steady state `auto` finds (the shot
// orbit where it is stable and marching reaches it, else the march); `--steady march` keeps
// marching
#[command(mut_arg("steady", |a| a.default_value("auto")))]
pub struct TuiArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub point: PointArgs,
    /// Folder the `e` key writes its CSV files to
    #[arg(long, value_name = "DIR", default_value = ".", help_heading = "Output")]
    pub export_dir: PathBuf,
    /// List the ranked tooth sets of a design search (the DIR `gearphase design ... --out DIR`
    /// wrote) in the design view (key d), open at start
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub design: Option<PathBuf>,
}

impl TuiArgs {
    /// `gearphase` with no subcommand: the dashboard on ratio1 at the defaults.
    pub fn default_start() -> Self {
        use clap::Parser;
        #[derive(Parser)]
        struct Wrap {
            #[command(flatten)]
            a: TuiArgs,
        }
        Wrap::parse_from(["gearphase"]).a
    }
}

/// Run the dashboard; a signal ends the process with the status a shell expects (`128 + N`)
/// once the terminal is restored.
pub fn run(a: TuiArgs) -> anyhow::Result<()> {
    if let Some(dir) = &a.design {
        check_design_dir(dir)?;
    }
    let params = a.params.params()?;
    let settings = a.solve.settings()?;
    // the one model of the start (a geometric stiffness method takes a good part of a second)
    let built = Built::new(&params)?;
    let point = a.point.point(&built.model)?;
    let state = State::new(built, point, settings)?;
    let exit = gearphase::tui::run(
        state,
        Options {
            export_dir: a.export_dir,
            design: a.design,
        },
    )?;
    if exit.code() != 0 {
        std::process::exit(exit.code());
    }
    Ok(())
}

/// `--design DIR` names a search's outputs: a directory holding `designs.csv`, or the file.
fn check_design_dir(dir: &std::path::Path) -> anyhow::Result<()> {
    if dir.join("designs.csv").is_file() || dir.is_file() {
        return Ok(());
    }
    anyhow::bail!(
        "invalid --design {}: no designs.csv there (allowed: the DIR that `gearphase design ... \
         --out DIR` wrote, or its designs.csv)",
        dir.display()
    )
}
