//! `gearphase branch`: a branch of periodic orbits by pseudo-arclength continuation in Omega
//! (or phi), its bifurcations, and the period-doubled branches switched to.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use serde::Serialize;

use gearphase::measure::Impact;
use gearphase::orbit::continuation::{
    Bifurcation, Branch, BranchEnd, BranchPoint, BranchSettings, Parameter, continue_branch,
    switch_at_period_doubling,
};
use gearphase::orbit::{OrbitError, OrbitSettings};
use gearphase::solve::OperatingPoint;
use gearphase::{Model, steady_state};

use super::{ParamArgs, SolveArgs, note_long_run, print_json, print_warnings, sig};

#[derive(Args, Debug)]
pub struct BranchArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    /// Omega: the range A:B to continue over (either direction), or one value when --phase is
    /// the range
    #[arg(long, value_name = "A:B|VALUE", help_heading = "Branch")]
    pub omega: String,
    /// Phase phi [stage-II mesh cycles]: one value, or the range A:B when --omega is one value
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
    /// Points per branch at most
    #[arg(
        long,
        value_name = "N",
        default_value_t = 1000,
        help_heading = "Branch"
    )]
    pub max_points: usize,
    /// Do not switch to the period-2k branches at the period doublings of stable orbits
    #[arg(long, help_heading = "Branch")]
    pub no_switch: bool,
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

/// The continuation parameter, its range and the fixed coordinate.
fn parameter(a: &BranchArgs) -> anyhow::Result<(Parameter, [f64; 2], OperatingPoint)> {
    match (
        parse_value("omega", &a.omega)?,
        parse_value("phase", &a.phase)?,
    ) {
        (Value::Range(r), Value::One(phi)) => {
            Ok((Parameter::Omega, r, OperatingPoint::new(r[0], phi)))
        }
        (Value::One(om), Value::Range(r)) => {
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

#[derive(Serialize)]
struct PointOut {
    omega: f64,
    phase: f64,
    state: [f64; 6],
    rms_u1_dot: f64,
    rms_u3_dot: f64,
    stable: bool,
    max_multiplier: f64,
    impact: [Impact; 2],
    period_mesh_cycles: u32,
    residual: f64,
}

#[derive(Serialize)]
struct BifurcationOut {
    kind: &'static str,
    omega: f64,
    phase: f64,
    rms_u1_dot: f64,
    state: [f64; 6],
    /// `[re, im]` of the multiplier nearest the unit circle.
    multiplier: [f64; 2],
    parameter_turns: bool,
}

#[derive(Serialize)]
struct BranchOut {
    parameter: Parameter,
    period_multiple: u32,
    end: String,
    points: Vec<PointOut>,
    bifurcations: Vec<BifurcationOut>,
}

#[derive(Serialize)]
struct Output {
    #[serde(flatten)]
    main: BranchOut,
    switched: Vec<BranchOut>,
}

fn point_out(p: &BranchPoint) -> PointOut {
    PointOut {
        omega: p.point.omega,
        phase: p.point.phase,
        state: p.orbit.state,
        rms_u1_dot: p.rms[0],
        rms_u3_dot: p.rms[1],
        stable: p.stable(),
        max_multiplier: p.max_multiplier(),
        impact: p.impact.to_array().expect("two stages"),
        period_mesh_cycles: p.orbit.period_cycles,
        residual: p.orbit.residual,
    }
}

fn bifurcation_out(b: &Bifurcation) -> BifurcationOut {
    BifurcationOut {
        kind: b.kind.name(),
        omega: b.point.point.omega,
        phase: b.point.point.phase,
        rms_u1_dot: b.point.rms[0],
        state: b.point.orbit.state,
        multiplier: [b.multiplier.re, b.multiplier.im],
        parameter_turns: b.parameter_turns,
    }
}

pub(super) fn end_text(e: &BranchEnd) -> String {
    match e {
        BranchEnd::RangeEnd => "range end".into(),
        BranchEnd::StepTooSmall(why) => format!("step below the minimum: {why}"),
        BranchEnd::PointLimit => "point limit (--max-points)".into(),
        BranchEnd::StateLimit => "the amplitude grew 100-fold".into(),
        BranchEnd::Rejoined => "rejoined the period-k branch".into(),
    }
}

fn branch_out(b: &Branch) -> BranchOut {
    BranchOut {
        parameter: b.parameter,
        period_multiple: b.period_multiple,
        end: end_text(&b.end),
        points: b.points.iter().map(point_out).collect(),
        bifurcations: b.bifurcations.iter().map(bifurcation_out).collect(),
    }
}

/// Most Omega values of the plot's marching sweeps: more than a figure's pixel columns.
const MAX_SWEEP_POINTS: usize = 10_000;

pub fn run(a: BranchArgs) -> anyhow::Result<()> {
    if a.sweep_points > MAX_SWEEP_POINTS {
        anyhow::bail!(
            "invalid --sweep-points {}: must be at most {MAX_SWEEP_POINTS} (more Omega values \
             than the plot has pixel columns)",
            a.sweep_points
        );
    }
    let model = Model::new(&a.params.params()?)?;
    let solve = a.solve.settings()?;
    let (parameter, range, start_op) = parameter(&a)?;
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
    if range[0] == range[1] {
        anyhow::bail!(
            "invalid --{}: the range {}:{} is empty (give two different ends A:B)",
            parameter.name(),
            range[0],
            range[1]
        );
    }
    if let Some(path) = &a.plot {
        let ext = path.extension().and_then(|e| e.to_str());
        if !matches!(ext, Some("png" | "svg")) {
            anyhow::bail!(
                "invalid --plot '{}': the file name must end in .png or .svg",
                path.display()
            );
        }
    }
    note_long_run(&model, &solve, start_op.omega, 1);
    let marched = steady_state(&model, start_op, &solve.marching())
        .map(|m| m.state)
        .map_err(|e| anyhow::anyhow!("{e}"))
        .with_context(|| {
            format!(
                "marching to the start orbit at --{} {}",
                parameter.name(),
                range[0]
            )
        })?;
    let main = continue_branch(
        &model,
        start_op,
        parameter,
        range,
        marched.poincare[0],
        &settings,
        &solve,
    )
    .map_err(|e| start_error(e, parameter, range[0]))?;
    let mut switched = Vec::new();
    if !a.no_switch {
        for pd in main.switchable_doublings() {
            match switch_at_period_doubling(
                &model, start_op, parameter, range, pd, &settings, &solve,
            ) {
                Ok(b) => switched.push(b),
                Err(e) => errln!(
                    "note: no period-{} branch from the period doubling at {} = {}: {}",
                    2 * main.period_multiple,
                    parameter.name(),
                    pd.point.parameter,
                    e
                ),
            }
        }
    }
    if let Some(path) = &a.csv {
        write_csv(path, &main, &switched)?;
    }
    #[cfg(feature = "plot")]
    if let Some(path) = &a.plot {
        let req = super::branch_plot::PlotRequest {
            path,
            parameter,
            base: start_op,
            range,
            sweep_points: a.sweep_points,
        };
        super::branch_plot::draw(&req, &model, &solve, &main, &switched)?;
    }
    #[cfg(not(feature = "plot"))]
    if a.plot.is_some() {
        anyhow::bail!("--plot needs the `plot` feature (this build has none)");
    }
    if a.json {
        return print_json(&Output {
            main: branch_out(&main),
            switched: switched.iter().map(branch_out).collect(),
        });
    }
    print_warnings(&model.warnings);
    print_summary(&model, &main, &switched);
    Ok(())
}

/// The failure of the first point, naming where it was.
fn start_error(e: OrbitError, parameter: Parameter, at: f64) -> anyhow::Error {
    match e {
        OrbitError::Invalid(e) => anyhow::Error::new(e),
        e => anyhow::anyhow!(
            "no periodic orbit at the start --{} {at} (shooting from the marched state): {e}",
            parameter.name()
        ),
    }
}

fn write_csv(path: &std::path::Path, main: &Branch, switched: &[Branch]) -> anyhow::Result<()> {
    let mut text = String::from(
        "branch,period_multiple,omega,phase,rms_u1_dot,rms_u3_dot,stable,max_multiplier,impact_1,impact_2,period_mesh_cycles\n",
    );
    for (i, b) in std::iter::once(main).chain(switched).enumerate() {
        for p in &b.points {
            text.push_str(&format!(
                "{i},{},{},{},{},{},{},{},{},{},{}\n",
                b.period_multiple,
                p.point.omega,
                p.point.phase,
                p.rms[0],
                p.rms[1],
                p.stable(),
                p.max_multiplier(),
                p.impact[0],
                p.impact[1],
                p.orbit.period_cycles
            ));
        }
    }
    gearphase::io::write_atomic(path, |w| w.write_all(text.as_bytes()))?;
    Ok(())
}

/// Rows of the readable table at most (every n-th point, and every bifurcation).
const TABLE_ROWS: usize = 25;

fn print_summary(model: &Model, main: &Branch, switched: &[Branch]) {
    outln!(
        "gear set {} : z = {}",
        model.params.name,
        super::teeth_text(&model.teeth)
    );
    for (i, b) in std::iter::once(main).chain(switched).enumerate() {
        outln!();
        let what = if i == 0 { "branch" } else { "switched branch" };
        outln!(
            "{what}: period {} system period{} in {}, {} points, ended: {}",
            b.period_multiple,
            if b.period_multiple == 1 { "" } else { "s" },
            b.parameter.name(),
            b.points.len(),
            end_text(&b.end)
        );
        print_table(b);
        print_bifurcations(b);
    }
}

fn print_table(b: &Branch) {
    outln!(
        "  {:>10} {:>10} {:>12} {:>12} {:>9} {:>10}  impact I / II",
        "omega",
        "phase",
        "RMS u1'",
        "RMS u3'",
        "stable",
        "max |m|"
    );
    let every = b.points.len().div_ceil(TABLE_ROWS).max(1);
    let last = b.points.len().saturating_sub(1);
    for (i, p) in b.points.iter().enumerate() {
        if i % every != 0 && i != last {
            continue;
        }
        outln!(
            "  {:>10} {:>10} {:>12} {:>12} {:>9} {:>10}  {} / {}",
            sig(p.point.omega),
            sig(p.point.phase),
            sig(p.rms[0]),
            sig(p.rms[1]),
            if p.stable() { "yes" } else { "no" },
            sig(p.max_multiplier()),
            p.impact[0],
            p.impact[1]
        );
    }
}

fn print_bifurcations(b: &Branch) {
    if b.bifurcations.is_empty() {
        outln!("  no bifurcations");
        return;
    }
    outln!("  bifurcations:");
    for f in &b.bifurcations {
        let m = f.multiplier;
        outln!(
            "  {:<16} omega {:>10}  phase {:>10}  RMS u1' {:>10}  multiplier {} {:+}i{}",
            f.kind.name(),
            sig(f.point.point.omega),
            sig(f.point.point.phase),
            sig(f.point.rms[0]),
            sig(m.re),
            sig(m.im),
            if f.parameter_turns { "  (turns)" } else { "" }
        );
    }
}
