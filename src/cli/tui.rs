//! `gearphase tui` (and `gearphase` with no subcommand): the interactive dashboard.

use std::path::PathBuf;

use clap::Args;

use gearphase::OperatingPoint;
use gearphase::tui::{App, Options};

use super::{ParamArgs, SolveArgs};

#[derive(Args, Debug)]
pub struct TuiArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    /// Starting dimensionless mesh frequency Omega = 2 pi f_m1 / omega_n
    #[arg(long, default_value_t = 0.8)]
    pub omega: f64,
    /// Starting phase phi of stage II against stage I [stage-II mesh cycles]; reduced to [0, g/z2)
    #[arg(long, default_value_t = 0.0)]
    pub phase: f64,
    /// Folder the `e` key writes its CSV files to
    #[arg(long, value_name = "DIR", default_value = ".")]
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
    if !gearphase::tui::has_terminal() {
        anyhow::bail!(
            "the dashboard needs a terminal (stdin and stdout must be a tty); \
             for plain output use `gearphase simulate`, `gearphase phase-sweep` or `gearphase theory`"
        );
    }
    let app = App::new(params, OperatingPoint::new(a.omega, a.phase), settings)?;
    gearphase::tui::run(
        app,
        Options {
            export_dir: a.export_dir,
        },
    )?;
    Ok(())
}
