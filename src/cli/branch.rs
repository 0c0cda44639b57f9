//! `gearphase branch`: a branch of periodic orbits by pseudo-arclength continuation in Omega
//! (or phi), its bifurcations, and the period-doubled branches switched to.

mod progress;
mod report;

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::Args;

use gearphase::orbit::continuation::{
    Branch, BranchEnd, BranchSettings, Covering, Parameter, Short, Task, continue_branch_watched,
    cover_range, step_failure, switch_at_period_doubling_watched,
};
use gearphase::orbit::{OrbitError, OrbitSettings};
use gearphase::solve::{OperatingPoint, cancel};
use gearphase::units::Units;
use gearphase::{Model, steady_state};

pub use progress::{BranchBar, Stage};
pub(super) use report::{end_text, short_text};

use super::args::SpeedArgs;
use super::{ParamArgs, SolveArgs, note_long_run, print_warnings};

#[derive(Args, Debug)]
pub struct BranchArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub speed: BranchSpeed,
    /// Phase phi [stage-II mesh cycles]: one value, or the range A:B when the speed is one value
    #[arg(
        long,
        value_name = "VALUE|A:B",
        default_value = "0",
        help_heading = "Branch"
    )]
    pub phase: String,
    /// System periods per orbit: 1, or 2, 4, ... for a period-doubled branch
    #[arg(long, value_name = "K", default_value_t = 1, help_heading = "Branch")]
    pub period_multiple: u32,
    /// Largest continuation step (arclength in state and parameter)
    #[arg(long, value_name = "H", default_value_t = 0.1, help_heading = "Branch")]
    pub max_step: f64,
    /// Points per branch at most (the branch then ends "budget")
    #[arg(
        long,
        value_name = "N",
        default_value_t = MAX_POINTS,
        help_heading = "Branch"
    )]
    pub max_points: usize,
    /// Do not switch to the period-2k branches at the period doublings of stable orbits
    #[arg(long, help_heading = "Branch")]
    pub no_switch: bool,
    /// Where a branch stops short of the range's end, do not start another from the orbit
    /// marching reaches just beyond
    #[arg(long, help_heading = "Branch")]
    pub no_restart: bool,
    /// Print JSON instead of the readable summary
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    /// Write the points of every branch as CSV
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub csv: Option<PathBuf>,
    /// Draw RMS u1' against the parameter (FILE.png or FILE.svg), with marching sweeps
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub plot: Option<PathBuf>,
    /// Omega values of the up and down marching sweeps drawn with --plot (0: none)
    #[arg(long, value_name = "N", default_value_t = 60, help_heading = "Output")]
    pub sweep_points: usize,
}

/// Points per branch at most, by default: a branch over Omega 0.05-2.5 of the paper's gear sets
/// takes about 1300 (docs/branches.md).
pub const MAX_POINTS: usize = 3000;

/// The speed: one of Omega, the input speed or the stage-I mesh frequency, as a range or one
/// value (docs/units.md).
#[derive(Args, Debug)]
#[group(required = true, multiple = false)]
pub struct BranchSpeed {
    /// Omega: the range A:B to continue over (either direction), or one value when --phase is
    /// the range
    #[arg(
        long,
        value_name = "A:B|VALUE",
        allow_hyphen_values = true,
        help_heading = "Branch"
    )]
    pub omega: Option<String>,
    /// Input-shaft speed [rpm] instead of --omega: the range A:B or one value
    #[arg(
        long,
        value_name = "A:B|VALUE",
        allow_hyphen_values = true,
        help_heading = "Branch"
    )]
    pub rpm: Option<String>,
    /// Stage-I mesh frequency [Hz] instead of --omega: the range A:B or one value
    #[arg(
        long,
        value_name = "A:B|VALUE",
        allow_hyphen_values = true,
        help_heading = "Branch"
    )]
    pub mesh_hz: Option<String>,
}

/// `A:B` or one number.
enum Value {
    One(f64),
    Range([f64; 2]),
}

fn parse_value(name: &str, text: &str) -> anyhow::Result<Value> {
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .with_context(|| {
                format!("invalid --{name} '{text}': '{t}' is not a finite number (give A:B or one value)")
            })
    };
    match text.split_once(':') {
        Some((a, b)) => Ok(Value::Range([num(a)?, num(b)?])),
        None => Ok(Value::One(num(text)?)),
    }
}

impl BranchSpeed {
    /// The speed in Omega for `model`: each end read as the one-speed options of the other
    /// commands read it ([`SpeedArgs`]: the same checks, the same conversion).
    fn omega(&self, model: &Model) -> anyhow::Result<Value> {
        let (name, text, given): (&str, &str, fn(f64) -> SpeedArgs) =
            match (&self.omega, &self.rpm, &self.mesh_hz) {
                (Some(t), _, _) => ("omega", t, |v| SpeedArgs {
                    omega: Some(v),
                    ..SpeedArgs::default()
                }),
                (_, Some(t), _) => ("rpm", t, |v| SpeedArgs {
                    rpm: Some(v),
                    ..SpeedArgs::default()
                }),
                (_, _, Some(t)) => ("mesh-hz", t, |v| SpeedArgs {
                    mesh_hz: Some(v),
                    ..SpeedArgs::default()
                }),
                _ => anyhow::bail!("give the speed: one of --omega, --rpm or --mesh-hz"),
            };
        let omega = |v: f64| given(v).omega(model, None);
        Ok(match parse_value(name, text)? {
            Value::One(v) => Value::One(omega(v)?),
            Value::Range([a, b]) => {
                if a == b {
                    anyhow::bail!(
                        "invalid --{name}: the range {a}:{b} is empty (give two different ends A:B)"
                    );
                }
                Value::Range([omega(a)?, omega(b)?])
            }
        })
    }
}

/// The continuation parameter, its range and the fixed coordinate.
fn parameter(
    a: &BranchArgs,
    model: &Model,
) -> anyhow::Result<(Parameter, [f64; 2], OperatingPoint)> {
    match (a.speed.omega(model)?, parse_value("phase", &a.phase)?) {
        (Value::Range(r), Value::One(phi)) => {
            Ok((Parameter::Omega, r, OperatingPoint::new(r[0], phi)))
        }
        (Value::One(om), Value::Range(r)) => {
            if r[0] == r[1] {
                anyhow::bail!(
                    "invalid --phase: the range {}:{} is empty (give two different ends A:B)",
                    r[0],
                    r[1]
                );
            }
            Ok((Parameter::Phase, r, OperatingPoint::new(om, r[0])))
        }
        (Value::Range(_), Value::Range(_)) => anyhow::bail!(
            "invalid --omega/--phase: only one of them can be a range A:B (the parameter)"
        ),
        (Value::One(_), Value::One(_)) => anyhow::bail!(
            "invalid --omega: give the range A:B to continue over (or a range for --phase)"
        ),
    }
}

/// Most Omega values of the plot's marching sweeps: more than a figure's pixel columns.
const MAX_SWEEP_POINTS: usize = 10_000;

pub fn run(a: BranchArgs) -> anyhow::Result<()> {
    super::files::check_outputs(
        &a.params.preset_file(),
        &super::files::given(&[("--csv", &a.csv), ("--plot", &a.plot)]),
    )?;
    if a.sweep_points > MAX_SWEEP_POINTS {
        anyhow::bail!(
            "invalid --sweep-points {}: must be at most {MAX_SWEEP_POINTS} (more Omega values \
             than the plot has pixel columns)",
            a.sweep_points
        );
    }
    let model = Model::new(&a.params.params()?)?;
    let solve = a.solve.settings()?;
    let (parameter, range, start_op) = parameter(&a, &model)?;
    let settings = BranchSettings {
        orbit: OrbitSettings {
            period_multiple: a.period_multiple,
            ..OrbitSettings::default()
        },
        max_step: a.max_step,
        max_points: a.max_points,
        initial_step: BranchSettings::default().initial_step.min(a.max_step),
        ..BranchSettings::default()
    };
    settings.validate()?;
    if let Some(path) = &a.plot {
        let ext = path.extension().and_then(|e| e.to_str());
        if !ext.is_some_and(|e| e.eq_ignore_ascii_case("png") || e.eq_ignore_ascii_case("svg")) {
            anyhow::bail!(
                "invalid --plot '{}': the file name must end in .png or .svg",
                path.display()
            );
        }
    }
    note_long_run(&model, &solve, start_op.omega, 1);
    let started = Instant::now();
    let interrupt = super::grid::interrupt_flag();
    let task = Task {
        model: &model,
        base: start_op,
        parameter,
        range,
        settings: &settings,
        solve: &solve,
    };
    let how = How {
        switch: !a.no_switch,
        restart: !a.no_restart,
    };
    let found = interrupt.watch(|| branches(&task, how))?;
    let run = gearphase::provenance::Provenance::new(&model.params, &solve);
    if let Some(path) = &a.csv {
        let text = report::csv(&model, &found);
        gearphase::io::write_atomic(path, |w| {
            run.write_csv_comment(w)?;
            w.write_all(text.as_bytes())
        })?;
    }
    #[cfg(feature = "plot")]
    if let Some(path) = &a.plot {
        let req = super::branch_plot::PlotRequest {
            path,
            parameter,
            base: start_op,
            range,
            sweep_points: a.sweep_points,
            interrupt: &interrupt,
        };
        super::branch_plot::draw(&req, &model, &solve, &found.all())?;
    }
    #[cfg(not(feature = "plot"))]
    if a.plot.is_some() {
        anyhow::bail!("--plot needs the `plot` feature (this build has none)");
    }
    if a.json {
        report::print_json(&model, &found, run)?;
    } else {
        print_warnings(&model.warnings);
        report::print_summary(&model, &found, started.elapsed().as_secs_f64());
    }
    let cancelled = found
        .all()
        .iter()
        .any(|b| matches!(b.end, BranchEnd::Cancelled { .. }));
    if cancelled {
        anyhow::bail!(
            "interrupted: the branches so far are written, the last ending \"cancelled\""
        );
    }
    Ok(())
}

/// What else to compute beside the branch from the marched start.
#[derive(Clone, Copy)]
struct How {
    /// The period-2k branches at the switchable period doublings.
    switch: bool,
    /// Branches from marching past where one stops short of the range's end.
    restart: bool,
}

/// The branches of one command: the one from the marched start, those restarted from marching
/// past where one stopped, and those switched to at their period doublings.
pub struct Found {
    pub covering: Vec<Branch>,
    /// Why the covering branches stop short of the range's end, if they do.
    pub short: Option<Short>,
    pub switched: Vec<Branch>,
}

impl Found {
    /// Every branch, covering ones first.
    pub fn all(&self) -> Vec<&Branch> {
        self.covering.iter().chain(&self.switched).collect()
    }
}

/// The branches over the range from the marched start (and on from marching where one stops
/// short, with `how.restart`), and the period-2k branches switched to at their switchable
/// period doublings (with `how.switch`), each with a progress bar.
fn branches(task: &Task, how: How) -> anyhow::Result<Found> {
    let name = task.parameter.name();
    let marched = steady_state(task.model, task.base, &task.solve.marching())
        .map(|m| m.state)
        .with_context(|| {
            format!(
                "marching to the start orbit at {name} {}",
                super::sig(task.range[0])
            )
        })?;
    let units = Units::of(task.model);
    let mut bar = progress::BranchBar::new("branch", task.parameter, task.range, units);
    let start = marched.poincare[0].fixed::<6>();
    let Covering {
        branches: covering,
        short,
    } = if how.restart {
        cover_range(task, start, &mut |p| bar.watch(p))
    } else {
        continue_branch_watched(task, start, &mut |p| bar.watch(p)).map(|b| Covering {
            branches: vec![b],
            short: None,
        })
    }
    .map_err(|e| start_error(e, task.parameter, task.range[0]))?;
    drop(bar);
    let mut switched = Vec::new();
    for b in covering.iter().filter(|_| how.switch) {
        for pd in b.switchable_doublings() {
            if cancel::requested() {
                break;
            }
            let label = format!("period-{} branch", 2 * b.period_multiple);
            let mut bar = progress::BranchBar::new(&label, task.parameter, task.range, units);
            match switch_at_period_doubling_watched(task, pd, &mut |p| bar.watch(p)) {
                Ok(s) => switched.push(s),
                Err(e) => errln!(
                    "note: no period-{} branch from the period doubling at {name} = {}: {}",
                    2 * b.period_multiple,
                    super::sig(pd.point.parameter),
                    step_failure(&e)
                ),
            }
        }
    }
    Ok(Found {
        covering,
        short,
        switched,
    })
}

/// The failure of the first point, naming where it was.
fn start_error(e: OrbitError, parameter: Parameter, at: f64) -> anyhow::Error {
    match e {
        OrbitError::Invalid(e) => anyhow::Error::new(e),
        e => anyhow::anyhow!(
            "no periodic orbit at the start of the range, {} {} (shooting from the marched \
             state): {}",
            parameter.name(),
            super::sig(at),
            super::orbit_error_text(&e)
        ),
    }
}
