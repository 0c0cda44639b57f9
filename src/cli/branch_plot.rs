//! The picture of `gearphase branch --plot`: the branches over the marching sweeps up and
//! down (the library's continuation sweeps), where the jumps sit at the folds.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use gearphase::orbit::continuation::{Branch, Parameter};
use gearphase::plot::{BranchCurve, BranchPlot, Dots, Mark, save_as};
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
}

pub fn draw(
    req: &PlotRequest,
    model: &Model,
    solve: &SolveSettings,
    main: &Branch,
    switched: &[Branch],
) -> anyhow::Result<()> {
    let mut curves = Vec::new();
    let mut marks = Vec::new();
    for b in std::iter::once(main).chain(switched) {
        curves.push(BranchCurve {
            name: format!(
                "period {} (solid stable, dashed unstable)",
                b.period_multiple
            ),
            runs: runs(b, req.parameter),
        });
        marks.extend(b.bifurcations.iter().map(|f| Mark {
            x: req.parameter.value(f.point.point),
            y: f.point.rms[0],
            label: f.kind.name().to_string(),
        }));
    }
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
        Parameter::Omega => format!("phi = {}", req.base.phase),
        Parameter::Phase => format!("Omega = {}", req.base.omega),
    };
    let fig = BranchPlot {
        title: format!(
            "{}: branches of periodic orbits at {fixed}",
            model.params.name
        ),
        x_label: x_label.into(),
        y_label: "RMS u1' (stage I)".into(),
        curves,
        marks,
        dots,
    };
    save_as(req.path, &fig)?;
    eprintln!("wrote {}", req.path.display());
    Ok(())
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
        phases: vec![req.base.phase],
        mode: Mode::Continuation(Continuation::Both),
    };
    let cancel = AtomicBool::new(false);
    let rows = run_sweep(
        model,
        &plan,
        solve,
        Vec::new(),
        &cancel,
        &|_: &[SweepRow], _: u64, _: u64| {},
    )?;
    let dots = |d: Direction, name: &str| Dots {
        name: name.to_string(),
        points: rows
            .iter()
            .filter(|r| r.direction == d)
            .map(|r| (r.omega, r.rms_u1_dot))
            .collect(),
    };
    Ok(vec![
        dots(Direction::Up, "marching sweep up"),
        dots(Direction::Down, "marching sweep down"),
    ])
}
