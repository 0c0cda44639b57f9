//! `gearphase design`: every tooth set of a total ratio at its best assembly phase for a band,
//! ranked (docs/design-explorer.md); `--shard K/N` computes one part of it, `design merge` joins
//! the parts into the same outputs.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use gearphase::design::journal::{read_journal, record, start_journal, write_part};
use gearphase::design::objective::{DEFAULT_PHASE_TOLERANCE, Objective, PhaseTolerance};
use gearphase::design::{
    Band, BandUnit, DesignSpec, Enumeration, Search, SetOutcome, Shard, TOOL, check_screening,
    output, run_search,
};
use gearphase::io::{DIR_LOCK_FILE, OutputLock};
use gearphase::sweep::{Budget, human_duration};

mod bench;
mod merge;

pub use bench::{DesignBench, bench_search};

use super::bench_cpu::process_cpu_seconds;
use super::grid::{check_writable_dir, interrupt_flag};
use super::{Choice, ParamArgs, SolveArgs, print_json};

/// Estimated wall time above which a search is refused without `--yes` [s] (10 min).
pub const MAX_DESIGN_SECONDS: f64 = 600.0;

#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct DesignArgs {
    #[command(subcommand)]
    pub command: Option<DesignCommand>,
    #[command(flatten)]
    pub search: SearchArgs,
}

#[derive(Subcommand, Debug)]
pub enum DesignCommand {
    /// Join the part files of a sharded search (--shard K/N) into the outputs of the unsharded
    /// search, byte for byte
    Merge(MergeArgs),
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Directories holding the part-K-of-N.jsonl files (every part exactly once)
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Write designs.csv, report.md and the figures here (default: the first DIR)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print JSON instead of the ranked table
    #[arg(long)]
    pub json: bool,
}

/// The band: one of three units.
#[derive(Args, Debug, Clone)]
#[group(required = true, multiple = false)]
pub struct BandArgs {
    /// Omega band START:END:N (each set's own dimensionless mesh frequency)
    #[arg(long, value_name = "START:END:N")]
    pub omega: Option<String>,
    /// Input-shaft speed band [rpm] START:END:N, the same speeds for every set
    #[arg(long, value_name = "START:END:N")]
    pub rpm: Option<String>,
    /// Stage-I mesh frequency band [Hz] START:END:N
    #[arg(long, value_name = "START:END:N")]
    pub mesh_hz: Option<String>,
}

#[derive(Args, Debug)]
#[command(mut_arg("teeth", |a| a.hide(true)))]
pub struct SearchArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    #[command(flatten)]
    pub solve: SolveArgs,
    /// Total ratio z2 z4 / (z1 z3): a decimal (4, 3.95) or a fraction (51/13)
    #[arg(long, value_name = "R", required = true, help_heading = "Search")]
    pub ratio: Option<String>,
    /// Relative tolerance of the total ratio: 0.01 or 1% (edges included)
    #[arg(
        long,
        value_name = "TOL",
        default_value = "0.01",
        help_heading = "Search"
    )]
    pub ratio_tol: String,
    /// Fewest teeth of any gear
    #[arg(long, value_name = "Z", default_value_t = 14, help_heading = "Search")]
    pub teeth_min: u32,
    /// Most teeth of any gear
    #[arg(long, value_name = "Z", default_value_t = 60, help_heading = "Search")]
    pub teeth_max: u32,
    /// Limits A:B of the stage-I ratio z2/z1 (both included)
    #[arg(long, value_name = "A:B", help_heading = "Search")]
    pub stage_ratio: Option<String>,
    /// Largest centre distance of either stage [mm]
    #[arg(long, value_name = "MM", help_heading = "Search")]
    pub max_centre_distance_mm: Option<f64>,
    #[command(flatten, next_help_heading = "Band")]
    pub band: BandArgs,
    /// Phases over each set's phasing range g/z2
    #[arg(long, value_name = "N", default_value_t = 24, help_heading = "Band")]
    pub phase_points: usize,
    /// Band objective per phase: max, mean or p95 (nearest rank) of the RMS over the band
    #[arg(long, default_value_t = Objective::Max, value_parser = Choice::<Objective>::new(), help_heading = "Band")]
    pub objective: Objective,
    /// Response judged: 1 (u1', the paper's choice) or 2 (u3')
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=2), help_heading = "Band")]
    pub stage: u8,
    /// Assembly error: a share of the phasing range (2%), stage-II mesh cycles (0.001) or an
    /// angle of gear 3 on the shaft (0.5deg)
    #[arg(long, value_name = "D", default_value_t = DEFAULT_PHASE_TOLERANCE, help_heading = "Band")]
    pub phase_tol: PhaseTolerance,
    /// Spread starts at every band point of the best phase, for coexisting responses (1: not assessed)
    #[arg(long, value_name = "K", default_value_t = 4, help_heading = "Band")]
    pub initial_states: usize,
    /// Sets in the ranked table and the report
    #[arg(long, value_name = "N", default_value_t = 20, help_heading = "Output")]
    pub top: usize,
    /// Evaluate in full only the sets that can enter the top (the top is the same; designs.csv
    /// then lists the top alone)
    #[arg(long, help_heading = "Output")]
    pub screen: bool,
    /// Print JSON instead of the ranked table
    #[arg(long, help_heading = "Output")]
    pub json: bool,
    /// Write designs.csv, report.md and the figures here, journaling every finished set
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out: Option<PathBuf>,
    /// Continue an interrupted search from its journal in --out DIR (same options)
    #[arg(long, requires = "out", help_heading = "Output")]
    pub resume: bool,
    /// Compute part K of N of the search into --out DIR/part-K-of-N.jsonl (for `design merge`)
    #[arg(
        long,
        value_name = "K/N",
        requires = "out",
        conflicts_with = "json",
        help_heading = "Output"
    )]
    pub shard: Option<Shard>,
    /// Run even when the estimated time exceeds 10 minutes
    #[arg(long, help_heading = "Output")]
    pub yes: bool,
}

pub fn run(a: DesignArgs) -> anyhow::Result<()> {
    match a.command {
        Some(DesignCommand::Merge(m)) => merge::merge(m),
        None => search(a.search),
    }
}

/// The search's inputs from the command line.
fn spec(a: &SearchArgs) -> anyhow::Result<DesignSpec> {
    if a.params.teeth.is_some() {
        anyhow::bail!(
            "invalid --teeth: design chooses the teeth (allowed: --teeth-min, --teeth-max, --ratio)"
        );
    }
    let params = a.params.params()?;
    let band = match (&a.band.omega, &a.band.rpm, &a.band.mesh_hz) {
        (Some(t), _, _) => (BandUnit::Omega, t),
        (_, Some(t), _) => (BandUnit::Rpm, t),
        (_, _, Some(t)) => (BandUnit::MeshHz, t),
        _ => anyhow::bail!("give the band: one of --omega, --rpm or --mesh-hz"),
    };
    Ok(DesignSpec {
        tool: TOOL.into(),
        ratio: a.ratio.clone().unwrap_or_default(),
        ratio_tol: a.ratio_tol.clone(),
        teeth_min: a.teeth_min,
        teeth_max: a.teeth_max,
        stage_ratio: a.stage_ratio.clone(),
        max_centre_distance_mm: a.max_centre_distance_mm,
        gear_set: DesignSpec::gear_set_toml(&params)?,
        settings: a.solve.settings()?,
        band: Band {
            unit: band.0,
            axis: band.1.clone(),
        },
        phase_points: a.phase_points,
        objective: a.objective,
        stage: a.stage as usize,
        phase_tol: a.phase_tol,
        initial_states: a.initial_states,
        top: a.top,
        screen: a.screen,
    })
}

/// Where a search keeps its journal and its lock in `dir`.
fn journal_path(dir: &Path, shard: Option<Shard>) -> PathBuf {
    match shard {
        None => dir.join("design.partial"),
        Some(s) => dir.join(s.file_name().replace(".jsonl", ".partial")),
    }
}

fn search(a: SearchArgs) -> anyhow::Result<()> {
    let search = spec(&a)?.resolve()?;
    let enumeration = search.enumerate()?;
    let summary = output::summary(&enumeration, &[]);
    for line in output::summary_lines(&search, &summary).iter().take(2) {
        errln!("design: {line}");
    }
    if enumeration.candidates.is_empty() {
        anyhow::bail!(
            "no tooth set passes the checks (see the counts above): widen the teeth range or the limits"
        );
    }
    let shard = a.shard.unwrap_or(Shard::WHOLE);
    let _lock = lock(&a)?;
    let journal = a.out.as_deref().map(|d| journal_path(d, a.shard));
    let resumed = resumed(&a, &search, &enumeration, shard, journal.as_deref())?;
    let done: std::collections::HashSet<usize> = resumed.iter().map(|o| o.index).collect();
    let members = shard.members(enumeration.candidates.len());
    let todo: Vec<usize> = members
        .iter()
        .copied()
        .filter(|i| !done.contains(i))
        .collect();
    check_budget(&a, &search, &enumeration, &todo, members.len())?;
    let outcomes = run_with_progress(
        &search,
        &enumeration,
        shard,
        &todo,
        resumed,
        journal.as_deref(),
    )?;
    match (a.shard, &a.out) {
        (Some(s), Some(dir)) => {
            let part = dir.join(s.file_name());
            write_part(&part, &search, s, &outcomes)?;
            remove_journal(journal.as_deref())?;
            outln!("{}", part.display());
            Ok(())
        }
        _ => {
            check_screening(&search, &outcomes)?;
            if let Some(dir) = &a.out {
                write_outputs(dir, &search, &enumeration, &outcomes)?;
                remove_journal(journal.as_deref())?;
            }
            print_result(&search, &enumeration, &outcomes, a.json)
        }
    }
}

/// One run at a time per output: the directory's lock, or a part's own (parts of one search
/// may share a directory).
fn lock(a: &SearchArgs) -> anyhow::Result<Option<OutputLock>> {
    let Some(dir) = &a.out else {
        return Ok(None);
    };
    check_writable_dir(dir)?;
    let preset: &std::path::Path = a.params.preset.as_ref();
    super::files::check_inputs_outside("--out", dir, &[("--preset", preset)])?;
    Ok(Some(match a.shard {
        None => OutputLock::acquire(
            &dir.join(DIR_LOCK_FILE),
            &format!("output directory {}", dir.display()),
            false,
        )?,
        Some(s) => OutputLock::acquire(
            &dir.join(format!(".{}.lock", s.file_name())),
            &format!("part {s} in {}", dir.display()),
            true,
        )?,
    }))
}

/// Print the estimate of the sets at `todo`, and refuse it above [`MAX_DESIGN_SECONDS`]
/// unless `--yes`.
fn check_budget(
    a: &SearchArgs,
    search: &Search,
    enumeration: &Enumeration,
    todo: &[usize],
    members: usize,
) -> anyhow::Result<()> {
    let budget = estimate(search, enumeration, todo)?;
    errln!(
        "design: {} sets to evaluate{} ({} steady states), estimated {} on this machine ({} threads)",
        todo.len(),
        match a.shard {
            Some(s) => format!(" in part {s} of {members}"),
            None => String::new(),
        },
        budget.solves,
        human_duration(budget.wall_seconds),
        rayon::current_num_threads()
    );
    if budget.wall_seconds > MAX_DESIGN_SECONDS && !a.yes {
        anyhow::bail!(
            "the search is estimated at {} on this machine (above the limit of {}): add --yes to \
             run it anyway, or split it with --shard K/N over a cluster (docs/design-explorer.md; \
             N two-core nodes take about 1/N of the time each)",
            human_duration(budget.wall_seconds),
            human_duration(MAX_DESIGN_SECONDS)
        );
    }
    Ok(())
}

/// Run the sets at `todo` with a progress bar and the interrupt flag, journaling each finished
/// set in `journal`; every outcome (the `resumed` ones too) in enumeration order, or the error
/// after saying what was kept.
fn run_with_progress(
    search: &Search,
    enumeration: &Enumeration,
    shard: Shard,
    todo: &[usize],
    resumed: Vec<SetOutcome>,
    journal: Option<&Path>,
) -> anyhow::Result<Vec<SetOutcome>> {
    let writer = match journal {
        Some(p) => Some(start_journal(p, search, shard, &resumed)?),
        None => None,
    };
    let cancel = interrupt_flag();
    let bar = set_bar((todo.len() + resumed.len()) as u64, resumed.len() as u64);
    let started = Instant::now();
    let cpu0 = process_cpu_seconds();
    let sink = |o: &SetOutcome| {
        // a journal that cannot be written (a full disk) stops the search with its error
        if let Some(j) = &writer
            && !record(j, o)
        {
            cancel.cancel();
        }
        bar.inc(1);
    };
    let run = run_search(
        search,
        &enumeration.candidates,
        todo,
        &resumed,
        &cancel,
        &sink,
    );
    bar.finish_and_clear();
    if let Some(e) = writer.as_ref().and_then(|j| j.failure()) {
        return Err(e.into());
    }
    let new = run.map_err(|e| {
        match journal {
            Some(p) => errln!(
                "kept every finished set in {}; rerun the same command with --resume to continue",
                p.display()
            ),
            None => errln!("no --out DIR given: the finished sets are not kept"),
        }
        match e {
            gearphase::Error::Cancelled => anyhow::anyhow!("interrupted"),
            e => e.into(),
        }
    })?;
    let wall = started.elapsed().as_secs_f64();
    let cpu = cpu0.zip(process_cpu_seconds()).map(|(a, b)| b - a);
    errln!(
        "design: {} sets in {} ({:.2} sets/s{})",
        new.len(),
        human_duration(wall),
        new.len() as f64 / wall.max(1e-9),
        cpu.map_or(String::new(), |c| format!(", {} CPU", human_duration(c)))
    );
    let mut outcomes = resumed;
    outcomes.extend(new);
    outcomes.sort_by_key(|o| o.index);
    if search.spec.screen {
        let s = output::summary(enumeration, &outcomes);
        errln!(
            "design: {} sets evaluated in full, {} screened out, {} failed",
            s.evaluated,
            s.screened,
            s.failed
        );
    }
    Ok(outcomes)
}

/// The sets an interrupted run finished (with `--resume`), or none; a journal with sets is
/// not overwritten without `--resume`.
fn resumed(
    a: &SearchArgs,
    search: &Search,
    enumeration: &Enumeration,
    shard: Shard,
    journal: Option<&Path>,
) -> anyhow::Result<Vec<SetOutcome>> {
    let Some(path) = journal else {
        return Ok(Vec::new());
    };
    if !a.resume {
        if journal_has_sets(path) {
            anyhow::bail!(
                "{} holds the sets of an interrupted search: add --resume to continue it, or delete it to start afresh",
                path.display()
            );
        }
        return Ok(Vec::new());
    }
    if !path.exists() {
        anyhow::bail!(
            "nothing to resume: {} does not exist (run without --resume to start afresh)",
            path.display()
        );
    }
    let sets = read_journal(path, search, shard, &enumeration.candidates)?;
    errln!("resuming: {} sets from {}", sets.len(), path.display());
    Ok(sets)
}

/// Whether the journal at `path` holds a finished set (beyond its two header lines).
fn journal_has_sets(path: &Path) -> bool {
    std::fs::read_to_string(path).is_ok_and(|t| t.lines().count() > 2)
}

fn remove_journal(journal: Option<&Path>) -> anyhow::Result<()> {
    if let Some(p) = journal {
        std::fs::remove_file(p)?;
    }
    Ok(())
}

/// The project's cost model ([`Budget::of_points`]) summed over the sets at `todo`: the grid and
/// the spread starts at the best phase, at every band point.
fn estimate(search: &Search, enumeration: &Enumeration, todo: &[usize]) -> anyhow::Result<Budget> {
    let threads = rayon::current_num_threads();
    let starts = match search.spec.initial_states {
        1 => 0,
        k => k,
    };
    let per_omega = (search.spec.phase_points + starts) as f64;
    let mut total = Budget {
        solves: 0,
        cycles_per_solve: 0,
        cpu_seconds: 0.0,
        wall_seconds: 0.0,
        wall_seconds_bound: 0.0,
        memory_bytes: 0,
    };
    for &i in todo {
        // a set the model refuses fails at once and costs nothing
        let Ok(model) = search.model(&enumeration.candidates[i].teeth) else {
            continue;
        };
        let b = Budget::of_points(
            &search.band(&model),
            per_omega,
            &model,
            &search.rules.settings,
            threads,
            model.fastest_rate(),
        );
        total.solves += b.solves;
        total.cycles_per_solve = total.cycles_per_solve.max(b.cycles_per_solve);
        total.cpu_seconds += b.cpu_seconds;
        total.wall_seconds += b.wall_seconds;
        total.wall_seconds_bound += b.wall_seconds_bound;
        total.memory_bytes = total.memory_bytes.max(b.memory_bytes);
    }
    Ok(total)
}

/// A progress bar of sets on stderr (rate and time left), hidden when stderr is not a terminal.
fn set_bar(total: u64, done: u64) -> ProgressBar {
    let target = if std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(total), target);
    if let Ok(style) = ProgressStyle::with_template(
        "design {bar:30} {pos}/{len} sets, {per_sec} [{elapsed} < {eta}]",
    ) {
        bar.set_style(style);
    }
    bar.set_position(done);
    bar
}

/// `designs.csv`, `report.md` and the top sets' figures in `dir`.
fn write_outputs(
    dir: &Path,
    search: &Search,
    enumeration: &Enumeration,
    outcomes: &[SetOutcome],
) -> anyhow::Result<()> {
    let csv = dir.join("designs.csv");
    gearphase::io::write_atomic(&csv, |w| {
        output::write_designs_csv(w, search, enumeration, outcomes)
    })?;
    let figures = write_figures(dir, search, outcomes)?;
    let report = output::report_md(search, enumeration, outcomes, figures);
    gearphase::io::write_atomic(&dir.join("report.md"), |w| w.write_all(report.as_bytes()))?;
    errln!(
        "wrote {} and {}",
        csv.display(),
        dir.join("report.md").display()
    );
    Ok(())
}

/// The top sets' curves over the band (max and min over phi, at the best phase), as PNG and SVG;
/// false without the `plot` feature.
#[cfg(feature = "plot")]
fn write_figures(dir: &Path, search: &Search, outcomes: &[SetOutcome]) -> anyhow::Result<bool> {
    let ranked = gearphase::design::ranking(search, outcomes);
    for o in ranked.into_iter().take(search.spec.top) {
        let e = o.evaluation().expect("ranked sets are evaluated");
        let fig = gearphase::design::band_figure(search, o, e);
        gearphase::plot::save(&dir.join(output::figure_stem(&o.teeth)), &fig)?;
    }
    Ok(true)
}

#[cfg(not(feature = "plot"))]
fn write_figures(_: &Path, _: &Search, _: &[SetOutcome]) -> anyhow::Result<bool> {
    Ok(false)
}

/// The ranked table or the JSON form on stdout.
fn print_result(
    search: &Search,
    enumeration: &Enumeration,
    outcomes: &[SetOutcome],
    json: bool,
) -> anyhow::Result<()> {
    if json {
        return print_json(&output::json(search, enumeration, outcomes));
    }
    out!("{}", output::table(search, enumeration, outcomes));
    Ok(())
}
