//! `gearphase tui` (and `gearphase` with no subcommand): the interactive dashboard.

use std::path::PathBuf;

use clap::Args;

use gearphase::tui::{App, Options};

use super::{ParamArgs, PointArgs, SolveArgs};

#[derive(Args, Debug)]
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

pub fn run(a: TuiArgs) -> anyhow::Result<()> {
    let params = a.params.params()?;
    let settings = a.solve.settings()?;
    let point = a.point.point(&gearphase::Model::new(&params)?)?;
    let app = App::new(params, point, settings)?;
    gearphase::tui::run(
        app,
        Options {
            export_dir: a.export_dir,
        },
    )?;
    Ok(())
}
