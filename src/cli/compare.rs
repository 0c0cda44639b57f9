//! `gearphase compare`: the paper's study for several gear sets side by side: the phase-parameter
//! table (Tables 2-3), RMS maps (Figs. 6, 9, 10), optimal-phase distributions (Fig. 12), max/min
//! RMS over phi (Figs. 13-14), plots and a report whose numbers are the CSV's.
//! Each set's branch of periodic orbits at phi = 0 (its folds and `branch_SET.png`) is added
//! by `compare_branch`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{ArgAction, Args};

use gearphase::Model;
use gearphase::io::{DIR_LOCK_FILE, OutputLock};
use gearphase::provenance::Provenance;
use gearphase::stage::Stage;
use gearphase::sweep::{
    DEFAULT_TOLERANCE_FRACTION, Direction, Findings, Journal, Mode, OptimalDistribution,
    PEAK_PROMINENCE, Peak, SweepPlan, SweepRow, optimal_distribution, periodic_phase_grid,
    write_result_csv,
};
use gearphase::units::{SPEED_COLUMNS, SpeedUnit, Units};

use super::compare_branch::{PHASE as PHI0, Phi0Branch, phi0_branch};
use super::csv_journal::journal_has_rows;
use super::grid::{
    GridArgs, RunIdentity, Unfinished, check_budget, check_writable_dir, interrupt_flag,
    read_run_journal, run_with_progress,
};
use super::optimal::write_distribution;
use super::{ParamArgs, SolveArgs, print_warnings};

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// A gear set by preset name or TOML path (repeatable; sets appear in the order given)
    #[arg(long = "preset", value_name = "NAME|PATH", action = ArgAction::Append, help_heading = "Gear sets")]
    pub presets: Vec<String>,
    /// A gear set by teeth Z1,Z2,Z3,Z4 (repeatable), other parameters from --base
    #[arg(long = "teeth", value_name = "Z1,Z2,Z3,Z4", action = ArgAction::Append, help_heading = "Gear sets")]
    pub teeth: Vec<String>,
    /// Preset or TOML file whose parameters the --teeth sets use
    #[arg(
        long,
        value_name = "NAME|PATH",
        default_value = "defaults",
        help_heading = "Gear sets"
    )]
    pub base: String,
    /// Single-pair stiffness of every set: a method (iso6336, ishikawa, energy) or N/m
    /// (default: each preset's own)
    #[arg(long, value_name = "METHOD|N_PER_M", value_parser = super::args::parse_stiffness, help_heading = "Gear sets")]
    pub stiffness: Option<super::args::StiffnessArg>,
    /// Hub bore diameter [mm] of every set's gears: one value or D1,D2,D3,D4
    #[arg(long, value_name = "MM[,MM,MM,MM]", value_parser = super::args::parse_list, help_heading = "Gear sets")]
    pub bore_mm: Option<super::args::List>,
    /// Stiffness in the dynamics of every set: the rectangular wave (rect) or the method's mesh
    /// curve (curve: a staircase of --tvms-levels levels per cycle in the exact engine)
    #[arg(long, value_parser = super::args::Choice::<gearphase::stiffness::Tvms>::new(), help_heading = "Gear sets")]
    pub tvms: Option<gearphase::stiffness::Tvms>,
    /// Staircase levels per mesh cycle for --tvms curve in the exact engine (2 to 64)
    #[arg(long, value_name = "N", help_heading = "Gear sets")]
    pub tvms_levels: Option<u32>,
    #[command(flatten)]
    pub solve: SolveArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// Depth an optimal phase must exceed, as a fraction of the mean RMS over phi ("calculation error")
    #[arg(long, default_value_t = DEFAULT_TOLERANCE_FRACTION, help_heading = "Optimal phase")]
    pub tolerance: f64,
    /// Output directory (created if needed)
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out: PathBuf,
    /// Complete an interrupted compare from the journals it left in DIR (same options as the
    /// interrupted run)
    #[arg(long, help_heading = "Output")]
    pub resume: bool,
}

/// One gear set of the comparison.
struct GearSet {
    name: String,
    params: gearphase::GearTrainParams,
    model: Model,
}

/// Its results.
struct SetResult {
    plan: SweepPlan,
    rows: Vec<SweepRow>,
    dist: OptimalDistribution,
    /// The coexisting responses of its Omega rows (docs/model.md section 7.2).
    responses: Option<gearphase::sweep::MapResponses>,
}

/// File-safe name: letters, digits, '-' and '_'.
fn file_name(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The list of the files the last complete compare wrote into its directory.
const MANIFEST: &str = ".gearphase-files";

/// Record the files this compare wrote in DIR and remove those a previous compare wrote that
/// this one did not (another grid or other gear sets), so old and new never sit side by side.
/// Only files named in the previous list are removed.
fn clear_stale(dir: &Path, written: &[PathBuf]) -> anyhow::Result<()> {
    let manifest = dir.join(MANIFEST);
    let names: Vec<String> = written
        .iter()
        .filter_map(|f| f.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .collect();
    let previous = std::fs::read_to_string(&manifest).unwrap_or_default();
    for old in previous.lines().filter(|l| !l.is_empty()) {
        let plain = !old.contains('/') && !old.starts_with('.');
        if plain && !names.iter().any(|n| n == old) {
            let stale = dir.join(old);
            match std::fs::remove_file(&stale) {
                Ok(()) => errln!("removed {} (from a previous compare)", stale.display()),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => errln!(
                    "warning: {} is left from a previous compare: {e}",
                    stale.display()
                ),
            }
        }
    }
    gearphase::io::write_atomic(&manifest, |w| {
        names.iter().try_for_each(|n| writeln!(w, "{n}"))
    })?;
    Ok(())
}

/// The gear sets of an unfinished compare, kept beside their journals so that `--resume` can
/// refuse another list (it would mix two comparisons in one directory).
const SET_LIST: &str = "compare_sets.partial";

/// Refuse a `--resume` whose gear sets are not those of the interrupted run in `dir`.
fn check_same_sets(dir: &Path, sets: &[GearSet]) -> anyhow::Result<()> {
    let names: Vec<&str> = sets.iter().map(|s| s.name.as_str()).collect();
    let list = dir.join(SET_LIST);
    let before: Vec<String> = match std::fs::read_to_string(&list) {
        Ok(text) => text.lines().map(str::to_string).collect(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
        Err(e) => return Err(anyhow::anyhow!("cannot read {}: {e}", list.display())),
    };
    let journaled = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter_map(|n| {
            Some(
                n.strip_prefix("compare_")?
                    .strip_suffix(".partial")?
                    .to_string(),
            )
        })
        .filter(|n| n != "sets");
    let foreign = journaled.into_iter().find(|n| !names.contains(&n.as_str()));
    let differs = !before.is_empty() && before != names;
    if differs || foreign.is_some() {
        let was = if before.is_empty() {
            format!(
                "it holds the journal of gear set {}",
                foreign.unwrap_or_default()
            )
        } else {
            format!("it was run with the gear sets {}", before.join(", "))
        };
        anyhow::bail!(
            "cannot resume the compare in {}: {was}, this run compares {}; rerun with the interrupted run's gear sets, or delete {} and its compare_*.partial files to start afresh",
            dir.display(),
            names.join(", "),
            list.display()
        );
    }
    Ok(())
}

/// Keep the list of `sets` beside their journals until the compare is written.
fn write_set_list(dir: &Path, sets: &[GearSet]) -> anyhow::Result<()> {
    gearphase::io::write_atomic(&dir.join(SET_LIST), |w| {
        sets.iter().try_for_each(|s| writeln!(w, "{}", s.name))
    })?;
    Ok(())
}

/// The journal of set `name`'s finished rows in the output directory.
fn journal_path(dir: &Path, name: &str) -> PathBuf {
    dir.join(format!("compare_{name}.partial"))
}

/// Build the gear sets through the same path as every other command ([`ParamArgs::params`]).
fn gear_sets(a: &CompareArgs) -> anyhow::Result<Vec<GearSet>> {
    let mut sets = Vec::new();
    for p in &a.presets {
        if p.contains(',') && !Path::new(p).exists() {
            anyhow::bail!(
                "invalid --preset {p}: one gear set per --preset (allowed: repeat it, e.g. \
                 --preset {})",
                p.split(',').collect::<Vec<_>>().join(" --preset ")
            );
        }
        let params = ParamArgs {
            preset: p.clone(),
            stiffness: a.stiffness,
            bore_mm: a.bore_mm.clone(),
            tvms: a.tvms,
            tvms_levels: a.tvms_levels,
            ..Default::default()
        }
        .params()?;
        let name = if params.name == "custom" || params.name.is_empty() {
            Path::new(p)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| p.clone())
        } else {
            params.name.clone()
        };
        sets.push((name, params));
    }
    for t in &a.teeth {
        let teeth =
            super::args::parse_teeth(t).map_err(|e| anyhow::anyhow!("invalid --teeth {t}: {e}"))?;
        let params = ParamArgs {
            preset: a.base.clone(),
            teeth: Some(teeth.clone()),
            stiffness: a.stiffness,
            bore_mm: a.bore_mm.clone(),
            tvms: a.tvms,
            tvms_levels: a.tvms_levels,
            ..Default::default()
        }
        .params()?;
        let name = format!(
            "z{}",
            teeth
                .0
                .iter()
                .map(|z| z.to_string())
                .collect::<Vec<_>>()
                .join("-")
        );
        sets.push((name, params));
    }
    if sets.is_empty() {
        anyhow::bail!("no gear set: give at least one --preset NAME|PATH or --teeth Z1,Z2,Z3,Z4");
    }
    let mut out: Vec<GearSet> = Vec::new();
    for (name, mut params) in sets
        .into_iter()
        .map(|(n, p): (String, gearphase::GearTrainParams)| (n, p))
    {
        let name = file_name(&name);
        if out.iter().any(|s| s.name == name) {
            anyhow::bail!(
                "gear set '{name}' is given twice (each --preset/--teeth must be distinct)"
            );
        }
        params.name = name.clone();
        let model = Model::new(&params).with_context(|| format!("gear set {name}"))?;
        out.push(GearSet {
            name,
            params,
            model,
        });
    }
    Ok(out)
}

/// Seconds per gear set beyond its grid: the branch at phi = 0 by continuation and the plots
/// (measured, docs/estimates.md).
const BRANCH_AND_PLOTS_SECONDS: f64 = 2.5;

pub fn run(a: CompareArgs) -> anyhow::Result<()> {
    if !(a.tolerance.is_finite() && a.tolerance >= 0.0) {
        anyhow::bail!(
            "invalid --tolerance {}: must be a finite fraction >= 0",
            a.tolerance
        );
    }
    let sets = gear_sets(&a)?;
    let settings = a.solve.settings()?;
    let mut plans = Vec::new();
    for s in &sets {
        let plan = a.grid.plan(&s.model, Mode::Independent)?;
        periodic_phase_grid(&plan.phases, s.model.phasing.phase_range())
            .with_context(|| format!("gear set {}", s.name))?;
        plans.push(plan);
    }
    let pairs: Vec<(&Model, &SweepPlan)> = sets.iter().map(|s| &s.model).zip(&plans).collect();
    let budget = check_budget(&pairs, &settings, a.grid.force)?;
    check_writable_dir(&a.out)?;
    let inputs: Vec<(&str, &std::path::Path)> =
        a.presets.iter().map(|p| ("--preset", p.as_ref())).collect();
    super::files::check_inputs_outside("--out", &a.out, &inputs)?;
    // one compare at a time in DIR: a second one would interleave its files with this one's
    let _lock = OutputLock::acquire(
        &a.out.join(DIR_LOCK_FILE),
        &format!("output directory {}", a.out.display()),
        false,
    )?;
    // each set's finished rows are kept in a journal in DIR until the whole comparison is
    // written, so an interrupted compare resumes without solving a finished point again
    let ids: Vec<String> = sets
        .iter()
        .zip(&plans)
        .map(|(s, plan)| {
            RunIdentity {
                command: "compare",
                params: &s.params,
                settings: &settings,
                plan,
            }
            .fingerprint()
        })
        .collect();
    let journals: Vec<PathBuf> = sets.iter().map(|s| journal_path(&a.out, &s.name)).collect();
    let mut resumed = vec![Vec::new(); sets.len()];
    if a.resume {
        if !journals.iter().any(|j| j.exists()) {
            anyhow::bail!(
                "nothing to resume: {} holds no journal of an interrupted compare (compare_SET.partial); run without --resume to start afresh",
                a.out.display()
            );
        }
        check_same_sets(&a.out, &sets)?;
        for ((rows, j), (id, s)) in resumed.iter_mut().zip(&journals).zip(ids.iter().zip(&sets)) {
            if j.exists() {
                *rows = read_run_journal(j, id)?;
                errln!(
                    "resuming {}: {} rows from {}",
                    s.name,
                    rows.len(),
                    j.display()
                );
            }
        }
    } else if let Some(j) = journals.iter().find(|j| journal_has_rows(j)) {
        anyhow::bail!(
            "{} holds the rows of an interrupted compare: add --resume to complete it, or delete it to start afresh",
            j.display()
        );
    }
    errln!(
        "compare: {} gear sets, {} steady states (estimated {} on an idle machine, with the \
         branches and plots)",
        sets.len(),
        budget.solves,
        gearphase::sweep::human_duration(
            budget.wall_seconds + sets.len() as f64 * BRANCH_AND_PLOTS_SECONDS
        )
    );
    let resumed_rows: usize = resumed.iter().map(Vec::len).sum();
    write_set_list(&a.out, &sets)?;
    let cancel = interrupt_flag();
    let started = std::time::Instant::now();
    let mut results = Vec::new();
    let mut files: Vec<PathBuf> = Vec::new();
    for (i, (s, plan)) in sets.iter().zip(plans).enumerate() {
        print_warnings(&s.model.warnings);
        let resume = std::mem::take(&mut resumed[i]);
        let journal = Journal::start(&journals[i], &ids[i], &resume)?;
        let run = run_with_progress(
            &s.model,
            &plan,
            &settings,
            resume,
            &cancel,
            &s.name,
            Some(&journal),
        );
        drop(journal);
        let rows = match run {
            Ok(rows) => rows,
            Err(Unfinished { error, rows }) => {
                if rows.is_empty() {
                    let _ = std::fs::remove_file(&journals[i]);
                }
                let kept = journals.iter().any(|j| j.exists());
                if !kept {
                    let _ = std::fs::remove_file(a.out.join(SET_LIST));
                }
                let hint = if kept {
                    "; rerun the same command with --resume to complete it"
                } else {
                    ""
                };
                return Err(match error {
                    gearphase::Error::Cancelled => anyhow::anyhow!(
                        "interrupted: the files already in {} are complete; nothing is half-written{hint}",
                        a.out.display()
                    ),
                    e => anyhow::anyhow!("{}{hint}", super::error_text(&e)),
                });
            }
        };
        let dist = optimal_distribution(
            &rows,
            &plan.omegas,
            &plan.phases,
            s.model.phasing.phase_range(),
            Direction::Independent,
            Stage::I,
            a.tolerance,
        )?;
        let responses = super::optimal::map_responses_of(
            &s.model,
            &plan,
            &rows,
            &settings,
            a.tolerance,
            a.grid.force,
            &cancel,
            &s.name,
        )?;
        let dist = match &responses {
            Some(m) => dist.with_responses(m),
            None => dist,
        };
        let units = Units::of(&s.model);
        let run = Provenance::new(&s.params, &settings);
        let map = a.out.join(format!("map_{}.csv", s.name));
        gearphase::io::write_atomic(&map, |w| write_result_csv(w, &rows, &units, &run))?;
        let opt = a.out.join(format!("optimal_{}.csv", s.name));
        gearphase::io::write_atomic(&opt, |w| write_distribution(w, &dist, &units, &run))?;
        files.extend([map, opt]);
        results.push(SetResult {
            plan,
            rows,
            dist,
            responses,
        });
    }
    let elapsed = started.elapsed().as_secs_f64();
    let branches: Vec<Phi0Branch> = sets
        .iter()
        .zip(&results)
        .map(|(s, r)| phi0_branch(&s.model, &settings, &r.plan.omegas, &cancel))
        .collect();
    // the first signal stops here as it does in the maps: the journals stay, so --resume
    // completes the run without solving a map point again
    let stopped = || -> anyhow::Result<()> {
        if cancel.is_cancelled() {
            anyhow::bail!(
                "interrupted after the maps: the files already in {} are complete; rerun the same command with --resume to complete it",
                a.out.display()
            );
        }
        Ok(())
    };
    stopped()?;
    files.extend(write_tables(&a.out, &sets, &results)?);
    #[cfg(feature = "plot")]
    {
        files.extend(plots::write_all(
            &a.out,
            &sets,
            &results,
            a.grid.speed_unit(),
        )?);
        stopped()?;
        for ((s, r), b) in sets.iter().zip(&results).zip(&branches) {
            let sweep = r.plan.omegas.len();
            files.extend(super::compare_branch::draw(
                &a.out, &s.name, &s.model, &settings, b, sweep,
            )?);
            stopped()?;
        }
    }
    let report = a.out.join("report.md");
    let mut computed = gearphase::sweep::human_duration(elapsed);
    if resumed_rows > 0 {
        computed += &format!(" (this run, after resuming {resumed_rows} finished rows)");
    }
    let text = report_md(
        &sets,
        &results,
        &branches,
        &settings,
        &computed,
        a.tolerance,
        a.grid.speed_unit(),
    );
    gearphase::io::write_atomic(&report, |w| w.write_all(text.as_bytes()))?;
    files.push(report);
    for j in journals.iter().filter(|j| j.exists()) {
        std::fs::remove_file(j)?;
    }
    std::fs::remove_file(a.out.join(SET_LIST))?;
    clear_stale(&a.out, &files)?;
    for f in &files {
        outln!("{}", f.display());
    }
    Ok(())
}

/// `omega` of `set` in `unit`, for the report: `Omega 0.8`, `43134.4 rpm`, `8626.73 Hz`.
fn speed_of(set: &GearSet, unit: SpeedUnit, omega: f64) -> String {
    let v = gearphase::numfmt::num(Units::of(&set.model).in_unit(omega, unit));
    match unit {
        SpeedUnit::Omega => format!("Omega {v}"),
        SpeedUnit::Rpm => format!("{v} rpm input"),
        SpeedUnit::MeshHz => format!("{v} Hz stage-I mesh"),
    }
}

fn omega_text(w: f64) -> String {
    format!("{w:.4}")
}

fn rms_text(v: f64) -> String {
    format!("{v:.5}")
}

fn percent_text(fraction: f64) -> String {
    format!("{:.1}", 100.0 * fraction)
}

/// The findings as the summary's columns after the gear set's own: critical Omega, mean and max
/// reduction [%], Omega of the max, mean max and min RMS, mean optimal count (so the report
/// and the CSV say the same).
fn findings_cells(f: &Findings) -> [String; 7] {
    [
        f.critical_omega
            .map_or_else(|| "not reached".into(), omega_text),
        percent_text(f.mean_reduction),
        percent_text(f.most.phase_effect()),
        omega_text(f.most.omega),
        rms_text(f.mean_rms_max),
        rms_text(f.mean_rms_min),
        format!("{:.2}", f.mean_optimal_count),
    ]
}

/// A peak's columns: Omega, max and min RMS, reduction [%], best and worst phase, nearest
/// linear resonance.
fn peak_cells(p: &Peak) -> [String; 7] {
    let nearest = p
        .nearest
        .as_ref()
        .map(|res| {
            format!(
                "mode {} by stage {} harmonic {} (linear {:.4})",
                res.mode, res.stage, res.harmonic, res.omega
            )
        })
        .unwrap_or_default();
    let w = &p.stats.worth;
    [
        omega_text(p.stats.omega),
        rms_text(w.rms_max),
        rms_text(w.rms_min),
        percent_text(w.reduction()),
        format!("{:.5}", w.best_phase),
        format!("{:.5}", w.worst_phase),
        nearest,
    ]
}

/// The findings of one set's distribution, its peaks matched to its linear resonances.
fn findings(s: &GearSet, r: &SetResult) -> Findings {
    Findings::of(&r.dist, &s.model.linear_modes().resonances).expect("at least one Omega")
}

/// Phase-parameter table (Markdown and CSV), max/min curves, resonances and summary CSVs.
fn write_tables(
    out: &Path,
    sets: &[GearSet],
    results: &[SetResult],
) -> anyhow::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    // phase-parameter table (the paper's Tables 2-3)
    let csv = out.join("phase_table.csv");
    gearphase::io::write_atomic(&csv, |w| {
        writeln!(
            w,
            "gear_set,z1,z2,z3,z4,gcd_z2_z3,coprime,phase_range_cycles,shaft_angle_range_deg,system_period_stage1_cycles,system_period_stage2_cycles,contact_ratio_stage1,contact_ratio_stage2"
        )?;
        for s in sets {
            let ph = s.model.phasing;
            let z: Vec<String> = s.model.teeth.gears().map(u32::to_string).collect();
            let eps: Vec<String> = s
                .model
                .contact_ratio_paper
                .iter()
                .map(|e| format!("{e:.4}"))
                .collect();
            writeln!(
                w,
                "{},{},{},{},{},{:.6},{},{},{}",
                s.name,
                z.join(","),
                ph.gcd(),
                ph.coprime(),
                ph.phase_range(),
                ph.shaft_angle_range().to_degrees(),
                ph.system_period_cycles(),
                ph.system_period_stage2_cycles(),
                eps.join(",")
            )?;
        }
        Ok(())
    })?;
    files.push(csv);
    let md = out.join("phase_table.md");
    let text = phase_table_md(sets);
    gearphase::io::write_atomic(&md, |w| w.write_all(text.as_bytes()))?;
    files.push(md);
    // max/min RMS over phi (Figs. 13-14)
    let mm = out.join("maxmin.csv");
    gearphase::io::write_atomic(&mm, |w| {
        writeln!(
            w,
            "gear_set,omega_nd,{SPEED_COLUMNS},rms_max_nd,rms_min_nd,rms_mean_nd,reduction_percent,optimal_count,no_effect,phase_effect_percent"
        )?;
        for (s, r) in sets.iter().zip(results) {
            let units = Units::of(&s.model);
            for p in &r.dist.per_omega {
                writeln!(
                    w,
                    "{},{},{},{},{},{},{},{},{},{}",
                    s.name,
                    p.omega,
                    units.speed_columns(p.omega),
                    p.worth.rms_max,
                    p.worth.rms_min,
                    p.worth.rms_mean,
                    100.0 * p.worth.reduction(),
                    p.worth.optimal.len(),
                    p.worth.no_effect,
                    100.0 * p.phase_effect()
                )?;
            }
        }
        Ok(())
    })?;
    files.push(mm);
    let res = out.join("resonances.csv");
    let sum = out.join("summary.csv");
    let all: Vec<Findings> = sets
        .iter()
        .zip(results)
        .map(|(s, r)| findings(s, r))
        .collect();
    gearphase::io::write_atomic(&res, |w| {
        writeln!(
            w,
            "gear_set,omega_nd,rms_max_nd,rms_min_nd,reduction_percent,best_phase_cycles,worst_phase_cycles,nearest_linear_resonance"
        )?;
        for (s, f) in sets.iter().zip(&all) {
            for p in &f.peaks {
                writeln!(w, "{},{}", s.name, peak_cells(p).join(","))?;
            }
        }
        Ok(())
    })?;
    gearphase::io::write_atomic(&sum, |w| {
        writeln!(
            w,
            "gear_set,phase_range_cycles,system_period_stage1_cycles,critical_omega_nd,mean_reduction_percent,max_reduction_percent,omega_of_max_reduction_nd,mean_rms_max_nd,mean_rms_min_nd,mean_optimal_count"
        )?;
        for (s, f) in sets.iter().zip(&all) {
            writeln!(
                w,
                "{},{},{},{}",
                s.name,
                s.model.phasing.phase_range(),
                s.model.phasing.system_period_cycles(),
                findings_cells(f).join(",")
            )?;
        }
        Ok(())
    })?;
    files.extend([res, sum]);
    Ok(files)
}

fn phase_table_md(sets: &[GearSet]) -> String {
    let mut t = String::new();
    let _ = write!(t, "| parameter |");
    for s in sets {
        let _ = write!(t, " {} |", s.name);
    }
    let _ = write!(t, "\n|---|");
    for _ in sets {
        let _ = write!(t, "---|");
    }
    let row = |t: &mut String, label: &str, f: &dyn Fn(&GearSet) -> String| {
        let _ = write!(t, "\n| {label} |");
        for s in sets {
            let _ = write!(t, " {} |", f(s));
        }
    };
    row(&mut t, "teeth z1; z2; z3; z4", &|s| {
        let z: Vec<String> = s.model.teeth.gears().map(u32::to_string).collect();
        z.join("; ")
    });
    row(&mut t, "gcd(z2, z3)", &|s| {
        s.model.phasing.gcd().to_string()
    });
    row(&mut t, "dimensionless phase range g/z2", &|s| {
        format!("{}", s.model.phasing.phase_range())
    });
    row(&mut t, "shaft angle range [deg]", &|s| {
        format!("{:.4}", s.model.phasing.shaft_angle_range().to_degrees())
    });
    row(&mut t, "system period", &|s| {
        let p = s.model.phasing;
        format!(
            "{} T1 = {} T2",
            p.system_period_cycles(),
            p.system_period_stage2_cycles()
        )
    });
    row(&mut t, "contact ratio eps1, eps2", &|s| {
        let eps: Vec<String> = s
            .model
            .contact_ratio_paper
            .iter()
            .map(|e| format!("{e:.4}"))
            .collect();
        eps.join(", ")
    });
    t.push('\n');
    t
}

/// Per gear set the stiffness method and each stage's rectangular-wave levels and mean
/// (docs/stiffness.md).
fn stiffness_table_md(sets: &[GearSet]) -> String {
    let mut t = String::from(
        "| gear set | method | stage I levels [N/m] | stage I mean [N/m] | stage II levels [N/m] | stage II mean [N/m] |\n|---|---|---|---|---|---|\n",
    );
    for s in sets {
        let method = if s.params.kt.is_some() {
            "given".to_string()
        } else {
            s.params.stiffness.to_string()
        };
        let _ = write!(t, "| {} | {method} |", s.name);
        for w in s.model.waves.iter() {
            let n = w.min_pairs() as f64;
            let _ = write!(
                t,
                " {:.4e} / {:.4e} | {:.4e} |",
                n * w.k_t,
                (n + 1.0) * w.k_t,
                w.mean()
            );
        }
        t.push('\n');
    }
    t
}

fn report_md(
    sets: &[GearSet],
    results: &[SetResult],
    branches: &[Phi0Branch],
    settings: &gearphase::SolveSettings,
    computed: &str,
    tol: f64,
    unit: SpeedUnit,
) -> String {
    let mut r = String::new();
    let names: Vec<&str> = sets.iter().map(|s| s.name.as_str()).collect();
    let _ = writeln!(r, "# Gear-set comparison: {}\n", names.join(", "));
    let p0 = &results[0].plan;
    let _ = writeln!(
        r,
        "Grid: {} speeds from {} to {}, {} phases over each set's complete phasing range; \
         engine {}, transient {} + record {} stage-I mesh cycles (at least; whole system periods); \
         optimal phases are minima deeper than {} of the mean RMS over phi. Computed in {}. \
         All values dimensionless (docs/model.md section 4.6); phases in stage-II mesh cycles.\n",
        p0.omegas.len(),
        speed_of(&sets[0], unit, p0.omegas[0]),
        speed_of(&sets[0], unit, p0.omegas[p0.omegas.len() - 1]),
        results[0].dist.phase_points,
        settings.engine,
        settings.transient_cycles,
        settings.record_cycles,
        tol,
        computed
    );
    let _ = writeln!(
        r,
        "Speeds of each set (the sets share the grid values of the {}):\n",
        unit.axis_label()
    );
    for (s, res) in sets.iter().zip(results) {
        let u = Units::of(&s.model);
        let w = &res.plan.omegas;
        let _ = writeln!(
            r,
            "- {}: {} to {}",
            s.name,
            u.speed_text(w[0]),
            u.speed_text(w[w.len() - 1])
        );
    }
    let _ = writeln!(r);
    let _ = writeln!(r, "## Phase parameters (the paper's Tables 2-3)\n");
    let _ = writeln!(r, "{}", phase_table_md(sets));
    let _ = writeln!(
        r,
        "Files: [phase_table.md](phase_table.md), [phase_table.csv](phase_table.csv).\n"
    );
    let _ = writeln!(r, "## Mesh stiffness\n");
    let _ = writeln!(r, "{}", stiffness_table_md(sets));
    let _ = writeln!(r, "## Findings\n");
    let _ = writeln!(
        r,
        "Reduction = (max - min)/max of RMS u1' over phi at one Omega: how much the best phase lowers the RMS against the worst one. \
         Numbers from [summary.csv](summary.csv) and [resonances.csv](resonances.csv).\n"
    );
    let _ = writeln!(
        r,
        "| gear set | phase range | critical Omega | mean reduction [%] | max reduction [%] | at Omega | mean max RMS | mean min RMS | mean optimal count |"
    );
    let _ = writeln!(r, "|---|---|---|---|---|---|---|---|---|");
    let all: Vec<Findings> = sets
        .iter()
        .zip(results)
        .map(|(s, r)| findings(s, r))
        .collect();
    for (s, f) in sets.iter().zip(&all) {
        let _ = writeln!(
            r,
            "| {} | {} | {} |",
            s.name,
            s.model.phasing.phase_range(),
            findings_cells(f).join(" | ")
        );
    }
    let _ = writeln!(r);
    branch_table_md(&mut r, sets, branches);
    for ((s, f), b) in sets.iter().zip(&all).zip(branches) {
        let _ = writeln!(r, "### {}\n", s.name);
        let crit = match f.critical_omega {
            None => "the phase still has an effect at the top of the band".to_string(),
            Some(w) => format!(
                "above Omega = {} the phase has no effect (max - min below the tolerance)",
                omega_text(w)
            ),
        };
        let _ = writeln!(
            r,
            "The best phase lowers RMS u1' by {} % on average over the band and by up to {} % (at Omega = {}: best phase {:.5}, worst {:.5}); {}.\n",
            percent_text(f.mean_reduction),
            percent_text(f.most.phase_effect()),
            omega_text(f.most.omega),
            f.most.effect_worth().best_phase,
            f.most.effect_worth().worst_phase,
            crit
        );
        if f.peaks.is_empty() {
            let _ = writeln!(
                r,
                "No resonance peak (prominence >= {} of the peak) in the band.\n",
                PEAK_PROMINENCE
            );
        } else {
            let _ = writeln!(
                r,
                "Resonance peaks of the max-over-phi curve and what the best phase does there:\n"
            );
            let _ = writeln!(
                r,
                "| Omega | max RMS u1' | min RMS u1' | reduction [%] | best phase | worst phase | nearest linear resonance |"
            );
            let _ = writeln!(r, "|---|---|---|---|---|---|---|");
            for p in &f.peaks {
                let _ = writeln!(r, "| {} |", peak_cells(p).join(" | "));
            }
            let _ = writeln!(r);
        }
        let n = &s.name;
        let _ = writeln!(
            r,
            "Data: [map_{n}.csv](map_{n}.csv) (every grid point), [optimal_{n}.csv](optimal_{n}.csv) (optimal phases per Omega).{}\n",
            if cfg!(feature = "plot") {
                format!(" RMS map: ![map {n}](map_{n}.png) ([SVG](map_{n}.svg))")
            } else {
                String::new()
            }
        );
        if cfg!(feature = "plot") && b.branch.is_ok() {
            let _ = writeln!(
                r,
                "Branch of periodic orbits at phi = {PHI0}, over marching sweeps up and down: ![branch {n}](branch_{n}.png)\n"
            );
        }
        let unjudged = results
            .iter()
            .zip(sets)
            .find(|(_, x)| x.name == *n)
            .and_then(|(res, _)| {
                super::verdict_counts_text(&gearphase::measure::VerdictCounts::of(
                    res.rows.iter().map(|row| row.verdict),
                ))
            });
        if let Some(line) = unjudged {
            let _ = writeln!(
                r,
                "Steady-state verdict (docs/verdict.md) {line}; the `verdict` column of the sweep CSV marks them.\n"
            );
        }
        if let Some(m) = results
            .iter()
            .zip(sets)
            .find(|(_, x)| x.name == *n)
            .and_then(|(res, _)| res.responses.as_ref())
        {
            let _ = writeln!(
                r,
                "Coexisting {} (docs/model.md section 7.2); the `responses` columns of the optimal CSV give each Omega's, and the RMS map rings the cells where several coexist.\n",
                super::optimal::responses_line(m)
            );
        }
    }
    let _ = writeln!(r, "## Curves\n");
    let _ = writeln!(
        r,
        "Max/min RMS over phi versus Omega: [maxmin.csv](maxmin.csv).\n"
    );
    if cfg!(feature = "plot") {
        for (stem, what) in [
            ("rms_max", "Maximum RMS u1' over phi (Fig. 13)"),
            ("rms_min", "Minimum RMS u1' over phi (Fig. 14)"),
            (
                "optimal_distribution",
                "Optimal phases over Omega, as a fraction of each set's phasing range (Fig. 12)",
            ),
            ("optimal_count", "Number of optimal phases over Omega"),
        ] {
            let _ = writeln!(r, "{what}: ![{stem}]({stem}.png) ([SVG]({stem}.svg))\n");
        }
    }
    r
}

/// The folds of each set's phi = 0 branch: where the response jumps as Omega moves.
fn branch_table_md(r: &mut String, sets: &[GearSet], branches: &[Phi0Branch]) {
    let _ = writeln!(
        r,
        "Folds of the phi = {PHI0} branch of periodic orbits (shooting and continuation over the \
         grid's Omega range, as `gearphase branch --phase 0 --no-switch`; docs/branches.md): \
         where the branch turns back and the response jumps.\n"
    );
    let _ = writeln!(
        r,
        "| gear set | Omega range | branch points | ended | folds of the phi = {PHI0} branch: Omega |"
    );
    let _ = writeln!(r, "|---|---|---|---|---|");
    for (s, b) in sets.iter().zip(branches) {
        let (points, end) = b.points_and_ends();
        let _ = writeln!(
            r,
            "| {} | {}-{} | {points} | {end} | {} |",
            s.name,
            b.range[0],
            b.range[1],
            b.folds_text()
        );
    }
    let _ = writeln!(r);
}

#[cfg(feature = "plot")]
mod plots {
    //! The comparison's figures.

    use std::path::{Path, PathBuf};

    use gearphase::plot::{HeatMap, LinePlot, Series, SeriesStyle, save};

    use gearphase::units::{SpeedUnit, Units};

    use super::{GearSet, SetResult};

    /// The plots, over the speed in `unit` (the unit of the grid: input rpm puts the sets
    /// at the speeds they share, each at its own Omega).
    pub fn write_all(
        out: &Path,
        sets: &[GearSet],
        results: &[SetResult],
        unit: SpeedUnit,
    ) -> anyhow::Result<Vec<PathBuf>> {
        let mut files = Vec::new();
        let x = |s: &GearSet, omega: f64| Units::of(&s.model).in_unit(omega, unit);
        for (s, r) in sets.iter().zip(results) {
            let xs: Vec<f64> = r.plan.omegas.iter().map(|&w| x(s, w)).collect();
            let (no, np) = (r.plan.omegas.len(), r.plan.phases.len());
            let mut z = vec![f64::NAN; no * np];
            let mut unsteady = vec![false; no * np];
            let mut marks = Vec::new();
            for row in r.rows.iter().filter(|x| x.start == 0) {
                z[row.i_omega * np + row.i_phi] = row.rms[gearphase::stage::Stage::I];
                unsteady[row.i_omega * np + row.i_phi] =
                    row.verdict != gearphase::measure::Verdict::Periodic;
                if let Some(m) = &r.responses
                    && m.cell(row.i_omega, row.i_phi).coexisting
                {
                    marks.push((xs[row.i_omega], row.phi));
                }
            }
            files.extend(save(
                &out.join(format!("map_{}", s.name)),
                &HeatMap {
                    title: format!(
                        "RMS of u1' - {} (z = {})",
                        s.name,
                        super::super::teeth_text(&s.model.teeth)
                    ),
                    x_label: unit.axis_label().into(),
                    y_label: "phase phi [stage-II mesh cycles]".into(),
                    z_label: "RMS u1'".into(),
                    x: &xs,
                    y: &r.plan.phases,
                    z: &z,
                    unsteady: &unsteady,
                    marks: &marks,
                    marks_legend: "ring: two or more responses coexist",
                },
            )?);
        }
        let curve = |f: &dyn Fn(&gearphase::sweep::PhaseStats) -> f64, style| -> Vec<Series> {
            sets.iter()
                .zip(results)
                .enumerate()
                .map(|(k, (s, r))| Series {
                    name: s.name.clone(),
                    points: r
                        .dist
                        .per_omega
                        .iter()
                        .map(|p| (x(s, p.omega), f(p)))
                        .collect(),
                    style,
                    colour: k,
                })
                .collect()
        };
        let omega = unit.axis_label().to_string();
        for (stem, title, f) in [
            (
                "rms_max",
                "Maximum RMS of u1' over phi",
                (|p: &gearphase::sweep::PhaseStats| p.worth.rms_max)
                    as fn(&gearphase::sweep::PhaseStats) -> f64,
            ),
            ("rms_min", "Minimum RMS of u1' over phi", |p| {
                p.worth.rms_min
            }),
        ] {
            files.extend(save(
                &out.join(stem),
                &LinePlot {
                    title: title.into(),
                    x_label: omega.clone(),
                    y_label: "RMS u1'".into(),
                    series: curve(&f, SeriesStyle::Line),
                    markers: vec![],
                    y_range: None,
                },
            )?);
        }
        files.extend(save(
            &out.join("optimal_count"),
            &LinePlot {
                title: "Number of optimal phases".into(),
                x_label: omega.clone(),
                y_label: "optimal phases".into(),
                series: curve(&|p| p.worth.optimal.len() as f64, SeriesStyle::Line),
                markers: vec![],
                y_range: None,
            },
        )?);
        let scatter: Vec<Series> = sets
            .iter()
            .zip(results)
            .enumerate()
            .map(|(k, (s, r))| Series {
                name: s.name.clone(),
                points: r
                    .dist
                    .per_omega
                    .iter()
                    .flat_map(|p| {
                        p.worth
                            .optimal
                            .iter()
                            .map(move |o| (x(s, p.omega), o.phase / r.dist.phase_range))
                    })
                    .collect(),
                style: SeriesStyle::Points,
                colour: k,
            })
            .collect();
        files.extend(save(
            &out.join("optimal_distribution"),
            &LinePlot {
                title: "Distribution of optimal phases".into(),
                x_label: omega,
                y_label: "optimal phase / phasing range g/z2".into(),
                series: scatter,
                markers: vec![],
                y_range: Some((0.0, 1.0)),
            },
        )?);
        Ok(files)
    }
}
