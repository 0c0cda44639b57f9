//! `gearphase phase-map`: RMS over the phase torus at one Omega and the optimal phase sets.

use std::path::PathBuf;

use super::grid::progress_bar;
use clap::Args;
use serde::Serialize;

use gearphase::provenance::Provenance;
use gearphase::sweep::{
    Budget, DEFAULT_TOLERANCE_FRACTION, GridCell, OptimalSet, PhaseMap, TorusGrid, phase_map,
};
use gearphase::units::Units;
use gearphase::{Model, OperatingPoint};

use super::args::SpeedArgs;
use super::{ParamArgs, SolveArgs, print_json, print_warnings, sig, warn_coarse_rk};

#[derive(Args, Debug)]
pub struct PhaseMapArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Points per phase over the fundamental domain of the phase torus, endpoints excluded
    /// (N^(n-1) steady states for n stages)
    #[arg(long, value_name = "N", default_value_t = 21)]
    pub points: usize,
    /// Depth an optimal set must exceed, as a fraction of the mean RMS ("calculation error")
    #[arg(long, default_value_t = DEFAULT_TOLERANCE_FRACTION)]
    pub tolerance: f64,
    /// Print JSON instead of the readable summary
    #[arg(long)]
    pub json: bool,
    /// Draw the map to FILE.png or FILE.svg: the heat map over (phi_2, phi_3) for three stages
    /// with the optimal sets ringed (two stages: the curve)
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Run even when the estimated time or memory exceeds the limits (12 h, 2 GiB)
    #[arg(long)]
    pub force: bool,
}

/// The JSON output. `phases` lists the grid's phase sets (row-major, the last phase fastest),
/// `rms_u1_dot` stage I's RMS there (the map the optimal sets are of), `rms_mesh_dot` every
/// stage's; `optimal` the optimal sets, deepest first.
#[derive(Serialize)]
struct Output<'a> {
    teeth: Vec<u32>,
    omega: f64,
    mesh_hz: f64,
    input_rpm: f64,
    velocity_scale_m_per_s: f64,
    points: usize,
    fundamental_sides: &'a [f64],
    group_order: u64,
    tolerance: f64,
    phases: &'a [Vec<f64>],
    rms_u1_dot: &'a [f64],
    rms_mesh_dot: Vec<&'a [f64]>,
    verdict: Vec<gearphase::measure::Verdict>,
    period_mesh_cycles: Vec<Option<u32>>,
    rms_min: f64,
    rms_max: f64,
    best_phase: &'a [f64],
    worst_phase: &'a [f64],
    reduction_percent: f64,
    no_effect: bool,
    optimal: &'a [OptimalSet],
    /// Neighbouring nodes beside an optimal set on different responses (their fit refused).
    jumps: &'a [(usize, usize)],
    extra_solves: usize,
    warnings: Vec<String>,
    run: Provenance,
}

pub fn run(a: PhaseMapArgs) -> anyhow::Result<()> {
    let plot = a.plot.as_ref().map(|p| ("--plot", p));
    super::files::check_outputs(
        &a.params.preset_file(),
        &super::files::given(&[("--plot", &a.plot)]),
    )?;
    let params = a.params.params()?;
    let model = Model::new(&params)?;
    let settings = a.solve.settings()?;
    let run = Provenance::new(&params, &settings);
    let omega = a.speed.omega(&model, None)?;
    let grid = TorusGrid::new(&model.torus, a.points)?;
    if let Some((_, path)) = plot {
        check_plot(grid.dims(), path)?;
    }
    let units = Units::of(&model);
    warn_coarse_rk(&model, &settings, omega);
    let one = OperatingPoint::with_phases(omega, gearphase::solve::Phases::splat(grid.dims(), 0.0));
    one.validate()?;
    gearphase::solve::cost::check_run(&model, one, &settings)?;
    Budget::of_points(
        &[omega],
        grid.len() as f64,
        &model,
        &settings,
        rayon::current_num_threads(),
        model.fastest_rate(),
    )
    .check(a.force)?;
    let bar = progress_bar(
        grid.len() as u64,
        &format!("phase map at Omega {}", gearphase::numfmt::num(omega)),
    );
    let progress = |_: &GridCell, done: usize, _: usize| bar.set_position(done as u64);
    let map = phase_map(
        &model,
        omega,
        a.points,
        a.tolerance,
        &settings,
        &super::grid::interrupt_flag(),
        &progress,
    )
    .map_err(|e| match e {
        // the signal's graceful end: nothing was written
        gearphase::Error::Cancelled => anyhow::anyhow!("interrupted: nothing written"),
        e => e.into(),
    })?;
    bar.finish_and_clear();
    if let Some((_, path)) = plot {
        draw(&model, &map, path)?;
        errln!("wrote {}", path.display());
    }
    let w = &map.worth;
    if a.json {
        return print_json(&Output {
            teeth: model.teeth.gears().copied().collect(),
            omega,
            mesh_hz: units.mesh_hz(omega),
            input_rpm: units.input_rpm(omega),
            velocity_scale_m_per_s: units.velocity_m_per_s(1.0),
            points: a.points,
            fundamental_sides: &map.sides,
            group_order: model.torus.group_order(),
            tolerance: a.tolerance,
            phases: &map.phases,
            rms_u1_dot: &map.rms[gearphase::stage::Stage::I],
            rms_mesh_dot: map.rms.iter().map(Vec::as_slice).collect(),
            verdict: map.cells.iter().map(|c| c.verdict).collect(),
            period_mesh_cycles: map.cells.iter().map(|c| c.period_mesh_cycles).collect(),
            rms_min: w.rms_min,
            rms_max: w.rms_max,
            best_phase: &w.best_phase,
            worst_phase: &w.worst_phase,
            reduction_percent: w.reduction_percent,
            no_effect: w.no_effect,
            optimal: &w.optimal,
            jumps: &map.jumps,
            extra_solves: map.extra_solves,
            warnings: model.warnings.iter().map(super::warning_text).collect(),
            run,
        });
    }
    print_warnings(&model.warnings);
    out!("{}", render(&model, &map, &units));
    Ok(())
}

/// The readable summary: the grid, the extremes and the optimal sets.
fn render(model: &Model, map: &PhaseMap, units: &Units) -> String {
    use std::fmt::Write;
    let w = &map.worth;
    let mut s = String::new();
    let sides: Vec<String> = map.sides.iter().map(|x| format!("[0, {x:.6})")).collect();
    let _ = writeln!(
        s,
        "phase map  z = {}  Omega = {}  {} points per phase over {} ({} steady states)",
        super::teeth_text(&model.teeth),
        gearphase::numfmt::num(map.omega),
        map.points,
        sides.join(" x "),
        map.phases.len()
    );
    let _ = writeln!(
        s,
        "           stage-I mesh {} Hz, input shaft {} rpm; RMS 1 = {} m/s DTE velocity",
        gearphase::numfmt::num(units.mesh_hz(map.omega)),
        gearphase::numfmt::num(units.input_rpm(map.omega)),
        sig(units.velocity_m_per_s(1.0))
    );
    let phases = |p: &[f64]| {
        p.iter()
            .map(|x| format!("{x:.6}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        s,
        "RMS u1'  min {} at ({})  max {} at ({})  reduction {:.1} % (grid values)",
        sig(w.rms_min),
        phases(&w.best_phase),
        sig(w.rms_max),
        phases(&w.worst_phase),
        w.reduction_percent
    );
    let unsettled = map.cells.iter().filter(|c| !c.settled).count();
    if unsettled > 0 {
        let _ = writeln!(
            s,
            "note: {unsettled} of {} steady states are not periodic (not settled, quasi-periodic \
             or chaotic): their RMS is a window average",
            map.cells.len()
        );
    }
    if w.no_effect {
        let _ = writeln!(
            s,
            "no phase effect: the RMS varies less than the tolerance {} over the torus",
            sig(w.tolerance)
        );
        return s;
    }
    let _ = writeln!(
        s,
        "optimal phase sets (local minima on the torus deeper than {}), deepest first:",
        sig(w.tolerance)
    );
    for o in &w.optimal {
        let _ = writeln!(
            s,
            "  ({})  RMS {}  depth {}{}",
            phases(&o.phase),
            sig(o.rms),
            sig(o.depth),
            if o.refined {
                ""
            } else {
                "  (grid point: not refined)"
            }
        );
    }
    s
}

/// Refuse a plot the map's dimension cannot draw, before any work.
fn check_plot(dims: usize, path: &std::path::Path) -> anyhow::Result<()> {
    if !cfg!(feature = "plot") {
        anyhow::bail!(
            "invalid --plot {}: this build has no plots (the plot feature)",
            path.display()
        );
    }
    if dims > 2 {
        anyhow::bail!(
            "invalid --plot {}: a map of {dims} phases has no plot (--plot draws two and three \
             stages)",
            path.display()
        );
    }
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    if !matches!(ext.to_ascii_lowercase().as_str(), "png" | "svg") {
        anyhow::bail!(
            "invalid --plot {}: the file name must end in .png or .svg",
            path.display()
        );
    }
    Ok(())
}

#[cfg(feature = "plot")]
fn draw(model: &Model, map: &PhaseMap, path: &std::path::Path) -> anyhow::Result<()> {
    use gearphase::plot::{HeatMap, LinePlot, Series, SeriesStyle, save_as};
    let rms = &map.rms[gearphase::stage::Stage::I];
    let n = map.points;
    let axis =
        |d: usize| -> Vec<f64> { (0..n).map(|i| map.sides[d] * i as f64 / n as f64).collect() };
    let title = format!(
        "RMS of u1' over the phases (z = {}, Omega = {})",
        super::teeth_text(&model.teeth),
        gearphase::numfmt::num(map.omega)
    );
    if map.sides.len() == 1 {
        let points = axis(0).into_iter().zip(rms.iter().copied()).collect();
        let markers = map
            .worth
            .optimal
            .iter()
            .map(|o| (o.phase[0], format!("optimal {:.4}", o.phase[0])))
            .collect();
        save_as(
            path,
            &LinePlot {
                title,
                x_label: "phase phi_2 [stage-II mesh cycles]".into(),
                y_label: "RMS u1'".into(),
                series: vec![Series {
                    name: "RMS u1'".into(),
                    points,
                    style: SeriesStyle::Line,
                    colour: 0,
                }],
                markers,
                y_range: None,
            },
        )?;
        return Ok(());
    }
    let unsteady: Vec<bool> = map.cells.iter().map(|c| !c.settled).collect();
    let marks: Vec<(f64, f64)> = map
        .worth
        .optimal
        .iter()
        .map(|o| (o.phase[0], o.phase[1]))
        .collect();
    save_as(
        path,
        &HeatMap {
            title,
            x_label: "phase phi_2 [stage-II mesh cycles]".into(),
            y_label: "phase phi_3 [stage-III mesh cycles]".into(),
            z_label: "RMS u1'".into(),
            x: &axis(0),
            y: &axis(1),
            z: rms,
            unsteady: &unsteady,
            marks: &marks,
            marks_legend: "optimal phase sets (local minima on the torus)",
        },
    )?;
    Ok(())
}

#[cfg(not(feature = "plot"))]
fn draw(_: &Model, _: &PhaseMap, _: &std::path::Path) -> anyhow::Result<()> {
    unreachable!("check_plot refuses --plot without the plot feature")
}
