//! `gearphase sweep`: RMS over an (Omega, phi) grid, independent, by continuation or from
//! several initial states; tidy CSV or JSON; interruptible and resumable.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use gearphase::Model;
use gearphase::provenance::Provenance;
use gearphase::stage::{Pair, PerStage, gear_order};
use gearphase::sweep::{Continuation, Distinctness, Mode, SweepPlan, SweepRow, write_result_csv};
use gearphase::units::Units;

use super::csv_journal::{CsvJournal, finish, report_unfinished};
use super::grid::{
    GridArgs, RunIdentity, Unfinished, check_budget, interrupt_flag, run_with_progress, worth_line,
};
use super::{Choice, ParamArgs, SolveArgs, print_json, print_warnings};

#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// Carry the final state from one Omega to the next: up, down or both (exposes jumps)
    #[arg(long, value_parser = Choice::<Continuation>::new(), help_heading = "Sweep")]
    pub continuation: Option<Continuation>,
    /// Start every point from K spread initial states and report every distinct steady state
    #[arg(long, value_name = "K", help_heading = "Sweep")]
    pub initial_states: Option<usize>,
    /// Two steady states are distinct when an RMS differs by more than this fraction ...
    #[arg(long, value_name = "FRACTION", default_value_t = Distinctness::default().rms_relative, help_heading = "Sweep")]
    pub distinct_rms: f64,
    /// ... or their Poincare points differ by more than this (dimensionless state, max-norm)
    #[arg(long, value_name = "DIST", default_value_t = Distinctness::default().poincare, help_heading = "Sweep")]
    pub distinct_poincare: f64,
    /// Write the tidy CSV here (atomically); an interrupted run keeps its rows in FILE.partial
    #[arg(long, value_name = "FILE", help_heading = "Output")]
    pub csv: Option<PathBuf>,
    /// Print JSON ({"points": [...]}) to stdout instead of CSV
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    /// Complete an interrupted run from FILE.partial (same options as the interrupted run)
    #[arg(long, requires = "csv", help_heading = "Output")]
    pub resume: bool,
    /// Three or more stages: sweep shaft I's phase only (1-based), the others held at the
    /// values --phase gives them (--phase-axis 2 --phase 0.01,full:21); without it, --phase
    /// is one axis for every shaft or one per shaft, a grid on the fundamental domain
    #[arg(long, value_name = "I", help_heading = "Sweep")]
    pub phase_axis: Option<usize>,
}

#[derive(Serialize)]
struct Output<'a> {
    gear_set: &'a str,
    #[serde(with = "gear_order")]
    teeth: PerStage<Pair<u32>>,
    phase_range: f64,
    mode: &'a Mode,
    engine: String,
    points: Vec<Point<'a>>,
    /// Whether two or more responses coexist at some point, and the responses of the Omegas
    /// analysed (null when the phases are not the complete periodic grid).
    coexisting: bool,
    responses: Option<&'a gearphase::sweep::MapResponses>,
    /// What the result was computed from (`--preset` reads the gear set back).
    run: Provenance,
    warnings: Vec<String>,
}

/// A row with its speed also in physical units.
#[derive(Serialize)]
struct Point<'a> {
    #[serde(flatten)]
    row: &'a SweepRow,
    input_rpm: f64,
    mesh_hz: f64,
    /// Two or more responses exist at the point's phase, and which one the row lies on (null
    /// where its Omega was not analysed: its cells showed no sign of several).
    coexisting: bool,
    response: Option<usize>,
}

pub fn run(a: SweepArgs) -> anyhow::Result<()> {
    super::files::check_outputs(
        &a.params.preset_file(),
        &super::files::given(&[("--csv", &a.csv)]),
    )?;
    let params = a.params.params()?;
    let model = Model::new(&params)?;
    let settings = a.solve.settings()?;
    if model.stages() >= 3 {
        return super::sweep_torus::run(&a, &params, &model, &settings);
    }
    if a.phase_axis.is_some() {
        anyhow::bail!(
            "invalid --phase-axis: a train of {} stage{} has {} phase{}; --phase-axis picks one \
             of the phases of three or more stages (leave it out)",
            model.stages(),
            if model.stages() == 1 { "" } else { "s" },
            if model.stages() == 1 { "no" } else { "one" },
            if model.stages() == 1 { "s" } else { "" }
        );
    }
    let mode = match (a.continuation, a.initial_states) {
        (Some(_), Some(_)) => anyhow::bail!(
            "invalid options: --continuation and --initial-states cannot be combined (allowed: one of them)"
        ),
        (Some(c), None) => Mode::Continuation(c),
        (None, Some(k)) => Mode::MultiStart {
            starts: k,
            distinct: Distinctness {
                rms_relative: a.distinct_rms,
                poincare: a.distinct_poincare,
            },
        },
        (None, None) => Mode::Independent,
    };
    let plan = a.grid.plan(&model, mode)?;
    let budget = check_budget(&[(&model, &plan)], &settings, a.grid.force)?;
    let id = RunIdentity {
        command: "sweep",
        params: &params,
        settings: &settings,
        plan: &plan,
    }
    .fingerprint();
    let (place, resume) = CsvJournal::open(a.csv.as_deref(), id, a.resume)?;
    print_warnings(&model.warnings);
    errln!(
        "sweep: {} steady states ({})",
        budget.solves,
        budget.describe()
    );
    let cancel = interrupt_flag();
    let label = format!("sweep {}", params.name);
    let journal = place.start(&resume)?;
    let run = run_with_progress(
        &model,
        &plan,
        &settings,
        resume,
        &cancel,
        &label,
        journal.as_ref(),
    );
    let rows = match run {
        Ok(rows) => rows,
        Err(Unfinished { error, rows }) => {
            report_unfinished(journal.as_ref(), rows.len(), plan.solves());
            return Err(match error {
                gearphase::Error::Cancelled => anyhow::anyhow!("interrupted"),
                e => e.into(),
            });
        }
    };
    let units = Units::of(&model);
    let run = Provenance::new(&params, &settings);
    if let Some(csv) = &a.csv {
        finish(csv, journal.as_ref(), |w| {
            write_result_csv(w, &rows, &units, &run)
        })?;
        errln!("wrote {} rows to {}", rows.len(), csv.display());
    }
    summarize(&plan, &rows);
    let responses = super::optimal::map_responses_of(
        &model,
        &plan,
        &rows,
        &settings,
        gearphase::sweep::DEFAULT_TOLERANCE_FRACTION,
        a.grid.force,
        &cancel,
        "sweep",
    )?;
    if let Some(m) = &responses {
        errln!("{}", super::optimal::responses_line(m));
    }
    summarize_worth(
        &plan,
        &rows,
        model.phasing.phase_range(),
        responses.as_ref(),
    );
    if a.json {
        return print_json(&Output {
            gear_set: &params.name,
            teeth: model.teeth.clone(),
            phase_range: model.phasing.phase_range(),
            mode: &plan.mode,
            engine: settings.engine.to_string(),
            points: rows
                .iter()
                .map(|row| {
                    let (coexisting, response) = cell_response(responses.as_ref(), row);
                    Point {
                        row,
                        input_rpm: units.input_rpm(row.omega),
                        mesh_hz: units.mesh_hz(row.omega),
                        coexisting,
                        response,
                    }
                })
                .collect(),
            coexisting: responses.as_ref().is_some_and(|m| m.coexisting_rows() > 0),
            responses: responses.as_ref(),
            run,
            warnings: model.warnings.iter().map(super::warning_text).collect(),
        });
    }
    if a.csv.is_none() {
        super::out::with_stdout(|w| write_result_csv(w, &rows, &units, &run));
    }
    Ok(())
}

/// Where `row` sits among its Omega's responses: coexisting, and on which (`None` where its
/// Omega was not analysed).
fn cell_response(
    m: Option<&gearphase::sweep::MapResponses>,
    row: &SweepRow,
) -> (bool, Option<usize>) {
    let Some(r) = m.and_then(|m| m.row(row.i_omega)) else {
        return (false, None);
    };
    let rs = &r.responses;
    let n = rs.sample_response.len().max(1);
    let ip = row.i_phi % n;
    let response = if row.start == 0 {
        rs.sample_response.get(ip).copied()
    } else {
        r.seed_response(ip, row.start)
    };
    (gearphase::sweep::several_at(rs, ip), response)
}

/// The worth of the phase on stderr, when the phases cover the complete range evenly.
fn summarize_worth(
    plan: &SweepPlan,
    rows: &[SweepRow],
    range: f64,
    responses: Option<&gearphase::sweep::MapResponses>,
) {
    let Some(direction) = rows.first().map(|r| r.direction) else {
        return;
    };
    for stage in rows[0].rms.stages() {
        let d = gearphase::sweep::optimal_distribution(
            rows,
            &plan.omegas,
            &plan.phases,
            range,
            direction,
            stage,
            gearphase::sweep::DEFAULT_TOLERANCE_FRACTION,
        )
        .map(|d| match responses {
            Some(m) => d.with_responses(m),
            None => d,
        });
        if let Some(line) = d.ok().as_ref().and_then(worth_line) {
            errln!("{line}");
        }
    }
}

/// Findings on stderr: non-periodic points, branches that differ, several states per point.
fn summarize(plan: &SweepPlan, rows: &[SweepRow]) {
    let fell_back = rows
        .iter()
        .filter(|r| r.steady == gearphase::steady::SteadyPath::AutoMarch)
        .count();
    if rows
        .iter()
        .any(|r| r.steady != gearphase::steady::SteadyPath::March)
    {
        let shot = rows.iter().filter(|r| r.steady.shot()).count();
        errln!(
            "steady: {shot} of {} rows shot, {fell_back} marched by auto's fallback",
            rows.len()
        );
    }
    if let Some(line) = super::verdict_counts_text(&gearphase::measure::VerdictCounts::of(
        rows.iter().map(|r| r.verdict),
    )) {
        errln!("verdict {line}; see the verdict column");
    }
    let unstable: Vec<f64> = rows
        .iter()
        .filter(|r| r.stable == Some(false))
        .filter_map(|r| r.max_multiplier)
        .collect();
    if !unstable.is_empty() {
        let worst = unstable.iter().copied().fold(0.0, f64::max);
        errln!(
            "UNSTABLE: {} of {} rows are unstable orbits (largest multiplier up to {}): a \
             march does not reach them, so they are not the steady state (see the stable \
             column; --steady auto marches instead)",
            unstable.len(),
            rows.len(),
            gearphase::numfmt::num(worst)
        );
    }
    if let Mode::Continuation(Continuation::Both) = plan.mode {
        let diffs = gearphase::sweep::branch_differences(rows, 0.01);
        if diffs.is_empty() {
            errln!("up and down continuation agree within 1% at every point");
        } else {
            let lo = diffs.iter().map(|d| d.omega).fold(f64::INFINITY, f64::min);
            let hi = diffs.iter().map(|d| d.omega).fold(0.0, f64::max);
            errln!(
                "up and down continuation differ by > 1% at {} points, Omega {lo} to {hi} (jumps / coexisting solutions)",
                diffs.len()
            );
        }
    }
    if let Mode::MultiStart { starts, .. } = plan.mode {
        let multi = rows
            .iter()
            .filter(|r| r.start > 0 && r.verdict != gearphase::measure::Verdict::Diverged)
            .count();
        errln!("{starts} initial states per point: {multi} extra distinct steady states found");
    }
}
