//! `gearphase optimal`: the optimal-phase distribution over Omega (count and positions), the
//! critical Omega, and max/min RMS over phi versus Omega (the paper's Figs. 12-14).

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use gearphase::Model;
use gearphase::design::objective::{DEFAULT_PHASE_TOLERANCE, Objective, PhaseTolerance};
use gearphase::design::{Assembly, assembly};
use gearphase::numfmt::num;
use gearphase::provenance::Provenance;
use gearphase::stage::{Pair, PerStage, Stage, gear_order};
use gearphase::sweep::{
    BandPhase, DEFAULT_TOLERANCE_FRACTION, Direction, MapResponses, Mode, OptimalDistribution,
    PhaseStats, RobustOptimum, SweepPlan, SweepRow, band_phase, optimal_distribution,
    responses_budget, robust_optima, screen_sweep_rows,
};
use gearphase::units::Units;

use super::csv_journal::{CsvJournal, finish, report_unfinished};
use super::grid::{
    GridArgs, RunIdentity, Unfinished, check_budget, interrupt_flag, run_with_progress, worth_line,
};
use super::{Choice, ParamArgs, SolveArgs, print_json, print_warnings, sig};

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
    /// Band objective for the single phase best over the band: max, mean or p95 (nearest rank)
    /// of the RMS over the band's Omegas
    #[arg(long, default_value_t = Objective::Max, value_parser = Choice::<Objective>::new(), help_heading = "Optimal phase")]
    pub objective: Objective,
    /// Assembly error for the optimal phases' robustness: a share of the phasing range (2%),
    /// stage-II mesh cycles (0.001) or an angle of gear 3 on the shaft (0.5deg)
    #[arg(long, value_name = "D", default_value_t = DEFAULT_PHASE_TOLERANCE, help_heading = "Optimal phase")]
    pub phase_tol: PhaseTolerance,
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
/// `reduction_percent` is the curve's (over the samples, whichever response each is on);
/// `phase_effect_percent` the largest on one response alone where the row was analysed for
/// responses (`responses_checked`) and several were found (docs/model.md section 7.2).
pub const OPTIMAL_HEADER: &str = "omega_nd,input_rpm,mesh_hz,optimal_count,optimal_phases_cycles,no_effect,rms_max_nd,rms_min_nd,rms_mean_nd,best_phase_cycles,worst_phase_cycles,reduction_percent,not_settled_points,not_periodic_points,undetermined_points,responses_checked,responses,coexisting_points,phase_effect_percent,response_reduction_percent";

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
        let (checked, count, coexisting, each) = match &s.responses {
            Some(r) => (
                true,
                r.count,
                r.coexisting_points,
                r.per_response
                    .iter()
                    .map(|x| x.worth.reduction_percent.to_string())
                    .collect::<Vec<_>>()
                    .join(";"),
            ),
            None => (false, 1, 0, (100.0 * v.reduction()).to_string()),
        };
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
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
            s.not_periodic,
            s.undetermined,
            checked,
            count,
            coexisting,
            100.0 * s.phase_effect(),
            each
        )?;
    }
    Ok(())
}

/// The mark of an Omega whose curve has points not settled (`*`), not periodic (`~`) or
/// undetermined (`?`).
fn unjudged(s: &PhaseStats) -> String {
    let mut m = String::new();
    if s.not_settled > 0 {
        m += &format!("  * {} not settled", s.not_settled);
    }
    if s.not_periodic > 0 {
        m += &format!("  ~ {} not periodic", s.not_periodic);
    }
    if s.undetermined > 0 {
        m += &format!("  ? {} undetermined", s.undetermined);
    }
    if let Some(r) = s.responses.as_ref().filter(|r| r.count > 1) {
        let each: Vec<String> = r
            .per_response
            .iter()
            .map(|x| format!("{:.1} %", x.worth.reduction_percent))
            .collect();
        m += &format!(
            "  # {} responses ({} phases coexisting): the reduction is the jump, on each {}",
            r.count,
            r.coexisting_points,
            each.join(" / ")
        );
    }
    m
}

/// The coexisting responses of a map's Omega rows (docs/model.md section 7.2): the rows whose
/// own cells show a jump or several states ([`screen_sweep_rows`]) are continued in phi, priced
/// and announced on stderr first (refused over the budget without `--force`). `None` when the
/// phases are not the periodic grid of the complete range (no circle to continue on).
#[allow(clippy::too_many_arguments)]
pub fn map_responses_of(
    model: &Model,
    plan: &SweepPlan,
    rows: &[SweepRow],
    settings: &gearphase::SolveSettings,
    tolerance: f64,
    force: bool,
    cancel: &gearphase::solve::Cancel,
    label: &str,
) -> anyhow::Result<Option<MapResponses>> {
    let range = model.phasing.phase_range();
    let Ok(grid) = gearphase::sweep::periodic_phase_grid(&plan.phases, range) else {
        return Ok(None);
    };
    let phases: Vec<f64> = grid.iter().map(|&i| plan.phases[i]).collect();
    let n = phases.len();
    let on_grid: Vec<SweepRow> = rows.iter().filter(|r| r.i_phi < n).cloned().collect();
    let check = screen_sweep_rows(&on_grid, plan.omegas.len(), n);
    let omegas: Vec<f64> = plan
        .omegas
        .iter()
        .zip(&check)
        .filter(|(_, c)| **c)
        .map(|(w, _)| *w)
        .collect();
    if !omegas.is_empty() {
        let b = responses_budget(model, &omegas, n, settings, rayon::current_num_threads());
        b.check(force)?;
        errln!(
            "{label}: {} of {} Omegas show a jump or several states over phi: continuing their \
             responses in phi (about {} steady states, {})",
            omegas.len(),
            plan.omegas.len(),
            b.solves,
            b.describe()
        );
    }
    let starts = match plan.mode {
        Mode::MultiStart { starts, .. } => starts,
        _ => 1,
    };
    let seeds: Vec<(usize, usize, usize)> = on_grid
        .iter()
        .filter(|r| r.start > 0)
        .map(|r| (r.i_omega, r.i_phi, r.start))
        .collect();
    let m = gearphase::sweep::map_responses(
        model,
        &plan.omegas,
        &phases,
        &check,
        &seeds,
        starts,
        settings,
        tolerance,
        cancel,
    )
    .map_err(|e| match e {
        gearphase::Error::Cancelled => anyhow::anyhow!("interrupted"),
        e => e.into(),
    })?;
    Ok(Some(m))
}

/// One line on the responses of a map: where several coexist, in how many cells, and how many
/// Omegas were analysed.
pub fn responses_line(m: &MapResponses) -> String {
    let checked = m.rows.len();
    let several = m
        .rows
        .iter()
        .filter(|r| r.responses.responses.len() > 1)
        .count();
    if several == 0 {
        return format!(
            "responses: one per Omega ({checked} of {} Omegas with a jump or several states \
             checked by continuation in phi, the others show none)",
            m.rows_total
        );
    }
    format!(
        "responses: several at {several} of {} Omegas, coexisting at {} Omegas ({} cells); \
         where several, the worth of the phase is taken on each response alone ({checked} \
         Omegas checked by continuation in phi, the others show no jump)",
        m.rows_total,
        m.coexisting_rows(),
        m.coexisting_cells()
    )
}

#[derive(Serialize)]
struct Output<'a> {
    gear_set: &'a str,
    #[serde(with = "gear_order")]
    teeth: PerStage<Pair<u32>>,
    #[serde(flatten)]
    distribution: &'a OptimalDistribution,
    /// Per Omega, each optimal phase under the assembly error and as an angle of gear 3.
    phase_tol_cycles: f64,
    robust: &'a [Vec<RobustOptimum>],
    optimal_assembly: Vec<Vec<Assembly>>,
    /// The single phase best over the band (null for one Omega), as an angle of gear 3 too.
    band: Option<&'a BandPhase>,
    band_assembly: Option<Assembly>,
    /// Whether two or more responses coexist at some Omega and phase, and the map's responses
    /// (the Omegas analysed).
    coexisting: bool,
    responses: Option<&'a MapResponses>,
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
    let half_width = a.phase_tol.checked_cycles(&model.phasing)?;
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
    let cancel = interrupt_flag();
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
    let responses = map_responses_of(
        &model,
        &plan,
        &rows,
        &settings,
        a.tolerance,
        a.grid.force,
        &cancel,
        "optimal",
    )?;
    let d = match &responses {
        Some(m) => d.with_responses(m),
        None => d,
    };
    let robust = robust_optima(&d, &rows, &plan.omegas, &plan.phases, half_width)?;
    let band = (plan.omegas.len() > 1)
        .then(|| {
            band_phase(
                &rows,
                &plan.omegas,
                &plan.phases,
                range,
                d.stage,
                a.objective,
                half_width,
            )
        })
        .transpose()?;
    let band_assembly = band
        .as_ref()
        .map(|b| assembly(&model.phasing, b.best_phase));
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
            phase_tol_cycles: half_width,
            robust: &robust,
            optimal_assembly: d
                .per_omega
                .iter()
                .map(|s| {
                    s.worth
                        .optimal
                        .iter()
                        .map(|o| assembly(&model.phasing, o.phase))
                        .collect()
                })
                .collect(),
            band: band.as_ref(),
            band_assembly,
            coexisting: responses.as_ref().is_some_and(|m| m.coexisting_rows() > 0),
            responses: responses.as_ref(),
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
        "{:>9} {:>8} {:>5} {:>10} {:>10} {:>9} {:>9} {:>9} {:>9}  optimal phases",
        "Omega",
        "rpm",
        "count",
        "max RMS",
        "min RMS",
        "reduction",
        "kept",
        "best phi",
        "worst phi"
    );
    for (s, robust) in d.per_omega.iter().zip(&robust) {
        let v = &s.worth;
        // the reduction the deepest optimum keeps within the assembly error
        let kept = robust
            .iter()
            .map(|r| r.surviving_reduction_percent)
            .fold(f64::NEG_INFINITY, f64::max);
        let kept = if kept.is_finite() {
            format!("{kept:.1}%")
        } else {
            "-".to_string()
        };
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
            "{:>9} {:>8} {:>5} {:>10.5} {:>10.5} {:>8.1}% {:>9} {:>9.5} {:>9.5}  {list}{}",
            num(s.omega),
            num(units.input_rpm(s.omega)),
            v.optimal.len(),
            v.rms_max,
            v.rms_min,
            100.0 * v.reduction(),
            kept,
            v.best_phase,
            v.worst_phase,
            unjudged(s)
        );
    }
    if let Some(line) = worth_line(&d) {
        outln!("{line}");
    }
    outln!(
        "kept: the reduction the best optimal phase keeps within +-{} ({} stage-II mesh cycles) of it",
        a.phase_tol,
        super::sig(half_width)
    );
    if let (Some(b), Some(asm)) = (&band, &band_assembly) {
        band_lines(b, asm, a.phase_tol);
    }
    if let Some(line) = super::verdict_counts_text(&gearphase::measure::VerdictCounts::of(
        rows.iter().map(|r| r.verdict),
    )) {
        outln!("verdict {line}; such Omegas are marked");
    }
    if let Some(m) = &responses {
        outln!("{}; such Omegas are marked #", responses_line(m));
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

/// The single phase best over the band: where, the objective there and at the worst phase,
/// against the per-Omega optima, what survives the assembly error, and the assembly angle.
fn band_lines(b: &BandPhase, asm: &Assembly, tol: PhaseTolerance) {
    outln!(
        "band: best single phase {:.6} ({} RMS over the band {}), worst phase {:.6} ({}): the \
         best lowers it by {:.1} %",
        b.best_phase,
        b.objective,
        sig(b.best_value),
        b.worst_phase,
        sig(b.worst_value),
        b.reduction_percent
    );
    outln!(
        "band: the per-Omega optima (a phase chosen anew at every speed) give {} {}; the one \
         phase is {:.1} % above that",
        b.objective,
        sig(b.per_omega_optima_value),
        b.above_per_omega_percent
    );
    outln!(
        "band: within +-{tol} of it the {} reaches {}, the reduction that survives is {:.1} %; \
         assemble gear 3 turned {} deg against gear 2 ({} teeth of gear 3)",
        b.objective,
        sig(b.worst_within),
        b.surviving_reduction_percent,
        sig(asm.gear3_degrees),
        sig(asm.gear3_teeth)
    );
}
