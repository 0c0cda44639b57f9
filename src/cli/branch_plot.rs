//! The picture of `gearphase branch --plot`: the branches over the marching sweeps up and
//! down (the library's continuation sweeps), where the jumps sit at the folds.

use std::path::Path;
use std::sync::Mutex;

use gearphase::orbit::continuation::{BifurcationKind, Branch, BranchEnd, Parameter};
use gearphase::plot::{BranchCurve, BranchPlot, Dots, Marks, save_as};
use gearphase::solve::OperatingPoint;
use gearphase::sweep::{Continuation, Direction, Mode, SweepPlan, SweepRow, run_sweep};
use gearphase::{Model, SolveSettings};

/// Where the figure goes and what it overlays.
pub struct PlotRequest<'a> {
    pub path: &'a Path,
    pub parameter: Parameter,
    pub base: OperatingPoint,
    pub range: [f64; 2],
    /// Omega values of each marching sweep (0: none; Omega branches only).
    pub sweep_points: usize,
    /// Set to stop the marching sweeps (Ctrl-C).
    pub interrupt: &'a gearphase::solve::Cancel,
}

pub fn draw(
    req: &PlotRequest,
    model: &Model,
    solve: &SolveSettings,
    branches: &[&Branch],
) -> anyhow::Result<()> {
    let mut curves = Vec::new();
    let mut named = Vec::new();
    for &b in branches {
        let first = !named.contains(&b.period_multiple);
        named.push(b.period_multiple);
        curves.push(BranchCurve {
            name: if first {
                format!(
                    "period {} (solid stable, dashed unstable)",
                    b.period_multiple
                )
            } else {
                String::new()
            },
            runs: runs(b, req.parameter),
        });
    }
    let kinds = [
        BifurcationKind::Fold,
        BifurcationKind::PeriodDoubling,
        BifurcationKind::NeimarkSacker,
        BifurcationKind::Grazing,
    ];
    let marks = kinds
        .iter()
        .enumerate()
        .map(|(symbol, &kind)| Marks {
            label: kind.name().to_string(),
            symbol,
            points: branches
                .iter()
                .flat_map(|b| b.bifurcations.iter())
                .filter(|f| f.kind == kind)
                .map(|f| (req.parameter.value(f.point.point), f.point.rms[0]))
                .collect(),
        })
        .chain(ends(branches, req.parameter))
        .filter(|m| !m.points.is_empty())
        .collect();
    let dots = if req.parameter == Parameter::Omega && req.sweep_points > 0 {
        sweeps(req, model, solve)?
    } else {
        Vec::new()
    };
    let x_label = match req.parameter {
        Parameter::Omega => "Omega (dimensionless mesh frequency)",
        Parameter::Phase => "phi (stage-II mesh cycles)",
    };
    let fixed = match req.parameter {
        Parameter::Omega => format!("phi = {}", req.base.phase()),
        Parameter::Phase => format!("Omega = {}", req.base.omega),
    };
    let fig = BranchPlot {
        title: format!(
            "{}: branches of periodic orbits at {fixed}",
            model.params.name
        ),
        x_label: x_label.into(),
        y_label: "RMS u1' (stage I)".into(),
        y_max: y_max(&dots, branches[0]),
        curves,
        marks,
        dots,
    };
    save_as(req.path, &fig)?;
    errln!("wrote {}", req.path.display());
    Ok(())
}

/// Where branches stopped short of their range (the cause of each is in the text and JSON).
fn ends(branches: &[&Branch], parameter: Parameter) -> Option<Marks> {
    let points: Vec<(f64, f64)> = branches
        .iter()
        .filter(|b| b.end.at().is_some() && !matches!(b.end, BranchEnd::Rejoined { .. }))
        .filter_map(|b| b.points.last())
        .map(|p| (parameter.value(p.point), p.rms[0]))
        .collect();
    Some(Marks {
        label: "a branch stops short (cause: its end)".into(),
        symbol: 4,
        points,
    })
}

/// The y axis ends at twice the largest RMS marching found (or the main branch's start): a
/// branch climbing towards an instability would flatten everything else.
fn y_max(dots: &[Dots], main: &Branch) -> Option<f64> {
    let marched = dots
        .iter()
        .flat_map(|d| d.points.iter().map(|p| p.1))
        .fold(0.0, f64::max);
    let start = main.points.first().map_or(0.0, |p| p.rms[0]);
    let top = 2.0 * marched.max(start);
    (top > 0.0).then_some(top)
}

/// The branch as runs of equal stability, each run sharing its end point with the next so
/// the curve stays joined.
fn runs(b: &Branch, parameter: Parameter) -> Vec<(bool, Vec<(f64, f64)>)> {
    let mut out: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    for p in &b.points {
        let xy = (parameter.value(p.point), p.rms[0]);
        match out.last_mut() {
            Some((stable, pts)) if *stable == p.stable() => pts.push(xy),
            Some((_, pts)) => {
                let joint = *pts.last().expect("a run has points");
                out.push((p.stable(), vec![joint, xy]));
            }
            None => out.push((p.stable(), vec![xy])),
        }
    }
    out
}

/// The marching sweeps up and down over the range (library continuation sweeps).
fn sweeps(req: &PlotRequest, model: &Model, solve: &SolveSettings) -> anyhow::Result<Vec<Dots>> {
    let (lo, hi) = (
        req.range[0].min(req.range[1]),
        req.range[0].max(req.range[1]),
    );
    let n = req.sweep_points.max(2);
    let plan = SweepPlan {
        omegas: (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect(),
        phases: vec![req.base.phase()],
        mode: Mode::Continuation(Continuation::Both),
    };
    let stage = Mutex::new(super::branch::Stage::new("marching sweeps", plan.solves()));
    let rows = run_sweep(
        model,
        &plan,
        solve,
        Vec::new(),
        req.interrupt,
        &|_: &[SweepRow], done: u64, total: u64| {
            if let Ok(mut s) = stage.lock() {
                s.set(done, format!("{done}/{total} steady states"));
            }
        },
    )?;
    let dots = |d: Direction, name: &str| Dots {
        name: name.to_string(),
        points: rows
            .iter()
            .filter(|r| r.direction == d)
            .map(|r| (r.omega, r.rms[gearphase::stage::Stage::I]))
            .collect(),
    };
    Ok(vec![
        dots(Direction::Up, "marching sweep up"),
        dots(Direction::Down, "marching sweep down"),
    ])
}
