//! `gearphase optimal`: the optimal-phase distribution over Omega (count and positions), the
//! critical Omega, and max/min RMS over phi versus Omega (the paper's Figs. 12-14).

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use gearphase::Model;
use gearphase::numfmt::num;
use gearphase::provenance::Provenance;
use gearphase::stage::{Pair, PerStage, Stage, gear_order};
use gearphase::sweep::{
    DEFAULT_TOLERANCE_FRACTION, Direction, Mode, OptimalDistribution, PhaseStats,
    optimal_distribution,
};
use gearphase::units::Units;

use super::csv_journal::{CsvJournal, finish, report_unfinished};
use super::grid::{
    GridArgs, RunIdentity, Unfinished, check_budget, interrupt_flag, run_with_progress, worth_line,
};
use super::{ParamArgs, SolveArgs, print_json, print_warnings};

#[derive(Args, Debug)]
pub struct OptimalArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// Depth an optimal phase must exceed, as a fraction of the mean RMS over phi ("calculation error")
    #[arg(long, default_value_t = DEFAULT_TOLERANCE_FRACTION, help_heading = "Optimal phase")]
    pub tolerance: f64,
    /// Stage whose RMS is judged: 1 (u1', the paper's choice) or 2 (u3')
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=2), help_heading = "Optimal phase")]
    pub stage: u8,
    /// Write the distribution (one row per Omega) to this CSV file (atomically); an interrupted
    /// run keeps its finished grid rows in FILE.partial
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub csv: Option<PathBuf>,
    /// Print JSON instead of the readable table
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    /// Complete an interrupted run from FILE.partial (same parameters, settings and grid as the
    /// interrupted run)
    #[arg(long, requires = "csv", help_heading = "Output")]
    pub resume: bool,
}

/// Header of the distribution CSV (after the run record's `#` lines).
pub const OPTIMAL_HEADER: &str = "omega_nd,input_rpm,mesh_hz,optimal_count,optimal_phases_cycles,no_effect,rms_max_nd,rms_min_nd,rms_mean_nd,best_phase_cycles,worst_phase_cycles,reduction_percent,not_settled_points,not_periodic_points";

/// Write a distribution as CSV (optimal phases `;`-separated in one column), after the run
/// record.
pub fn write_distribution(
    w: &mut dyn Write,
    d: &OptimalDistribution,
    units: &Units,
    run: &Provenance,
) -> std::io::Result<()> {
    run.write_csv_comment(w)?;
    writeln!(w, "{OPTIMAL_HEADER}")?;
    for s in &d.per_omega {
        let v = &s.worth;
        let phases: Vec<String> = v.optimal.iter().map(|o| o.phase.to_string()).collect();
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            s.omega,
            units.speed_columns(s.omega),
            v.optimal.len(),
            phases.join(";"),
            v.no_effect,
            v.rms_max,
            v.rms_min,
            v.rms_mean,
            v.best_phase,
            v.worst_phase,
            100.0 * v.reduction(),
            s.not_settled,
            s.not_periodic
        )?;
    }
    Ok(())
}

/// The mark of an Omega whose curve has points not settled (`*`) or not periodic (`~`).
fn unjudged(s: &PhaseStats) -> String {
    let mut m = String::new();
    if s.not_settled > 0 {
        m += &format!("  * {} not settled", s.not_settled);
    }
    if s.not_periodic > 0 {
        m += &format!("  ~ {} not periodic", s.not_periodic);
    }
    m
}

#[derive(Serialize)]
struct Output<'a> {
    gear_set: &'a str,
    #[serde(with = "gear_order")]
    teeth: PerStage<Pair<u32>>,
    #[serde(flatten)]
    distribution: &'a OptimalDistribution,
    /// `per_omega`'s speeds as input rpm and stage-I mesh Hz, and the critical Omega's.
    input_rpm: Vec<f64>,
    mesh_hz: Vec<f64>,
    critical_input_rpm: Option<f64>,
    critical_mesh_hz: Option<f64>,
    /// What the result was computed from (`--preset` reads the gear set back).
    run: Provenance,
    warnings: Vec<String>,
}

pub fn run(a: OptimalArgs) -> anyhow::Result<()> {
    super::files::check_outputs(
        &a.params.preset_file(),
        &super::files::given(&[("--csv", &a.csv)]),
    )?;
    if !(a.tolerance.is_finite() && a.tolerance >= 0.0) {
        anyhow::bail!(
            "invalid --tolerance {}: must be a finite fraction >= 0",
            a.tolerance
        );
    }
    let params = a.params.params()?;
    let model = Model::new(&params)?;
    let settings = a.solve.settings()?;
    let plan = a.grid.plan(&model, Mode::Independent)?;
    let range = model.phasing.phase_range();
    gearphase::sweep::periodic_phase_grid(&plan.phases, range)?;
    check_budget(&[(&model, &plan)], &settings, a.grid.force)?;
    // --tolerance and --stage only judge the finished rows: they are not part of the run
    let id = RunIdentity {
        command: "optimal",
        params: &params,
        settings: &settings,
        plan: &plan,
    }
    .fingerprint();
    let (place, resume) = CsvJournal::open(a.csv.as_deref(), id, a.resume)?;
    print_warnings(&model.warnings);
    let cancel = interrupt_flag()?;
    let journal = place.start(&resume)?;
    let rows = run_with_progress(
        &model,
        &plan,
        &settings,
        resume,
        &cancel,
        &format!("optimal {}", params.name),
        journal.as_ref(),
    )
    .map_err(|Unfinished { error, rows }| {
        report_unfinished(journal.as_ref(), rows.len(), plan.solves());
        match error {
            gearphase::Error::Cancelled => anyhow::anyhow!("interrupted"),
            e => e.into(),
        }
    })?;
    let d = optimal_distribution(
        &rows,
        &plan.omegas,
        &plan.phases,
        range,
        Direction::Independent,
        Stage::numbered(a.stage as usize).expect("--stage is 1 or 2"),
        a.tolerance,
    )?;
    let units = Units::of(&model);
    let run = Provenance::new(&params, &settings);
    if let Some(csv) = &a.csv {
        finish(csv, journal.as_ref(), |w| {
            write_distribution(w, &d, &units, &run)
        })?;
        errln!("wrote {}", csv.display());
    }
    if a.json {
        let speeds = || d.per_omega.iter().map(|s| s.omega);
        return print_json(&Output {
            gear_set: &params.name,
            teeth: model.teeth.clone(),
            distribution: &d,
            input_rpm: speeds().map(|w| units.input_rpm(w)).collect(),
            mesh_hz: speeds().map(|w| units.mesh_hz(w)).collect(),
            critical_input_rpm: d.critical_omega.map(|w| units.input_rpm(w)),
            critical_mesh_hz: d.critical_omega.map(|w| units.mesh_hz(w)),
            run,
            warnings: model.warnings.iter().map(super::warning_text).collect(),
        });
    }
    let sig = d.stage.mesh_key("", "'");
    outln!(
        "optimal phases of RMS {sig}  z = {}  {} phases over [0, {range:.6})  tolerance {} of the mean",
        super::teeth_text(&model.teeth),
        d.phase_points,
        a.tolerance
    );
    outln!(
        "{:>9} {:>8} {:>5} {:>10} {:>10} {:>9} {:>9} {:>9}  optimal phases",
        "Omega",
        "rpm",
        "count",
        "max RMS",
        "min RMS",
        "reduction",
        "best phi",
        "worst phi"
    );
    for s in &d.per_omega {
        let v = &s.worth;
        let list = if v.no_effect {
            "(phase has no effect)".to_string()
        } else {
            v.optimal
                .iter()
                .map(|o| format!("{:.4}", o.phase))
                .collect::<Vec<_>>()
                .join(" ")
        };
        outln!(
            "{:>9} {:>8} {:>5} {:>10.5} {:>10.5} {:>8.1}% {:>9.5} {:>9.5}  {list}{}",
            num(s.omega),
            num(units.input_rpm(s.omega)),
            v.optimal.len(),
            v.rms_max,
            v.rms_min,
            100.0 * v.reduction(),
            v.best_phase,
            v.worst_phase,
            unjudged(s)
        );
    }
    if let Some(line) = worth_line(&d) {
        outln!("{line}");
    }
    if let Some(line) = super::verdict_counts_text(&gearphase::measure::VerdictCounts::of(
        rows.iter().map(|r| r.verdict),
    )) {
        outln!("verdict {line}; such Omegas are marked");
    }
    match d.critical_omega {
        Some(w) => outln!(
            "critical speed: above {} the phase has no effect (up to the band's top)",
            units.speed_text(w)
        ),
        None => outln!(
            "critical speed: not reached (the phase still has an effect at {})",
            units.speed_text(plan.omegas[plan.omegas.len() - 1])
        ),
    }
    Ok(())
}
