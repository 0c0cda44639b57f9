//! What the grid commands (`sweep`, `optimal`, `compare`) share: the `--omega`/`--phase` axes, the
//! size check, output-location checks, Ctrl-C handling and the progress bar.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use gearphase::io::Destination;
use gearphase::solve::Cancel;
use gearphase::sweep::{
    Axis, Budget, Journal, Mode, SweepPlan, SweepRow, human_duration, run_sweep,
};
use gearphase::units::{Speed, SpeedUnit, Units};
use gearphase::{Model, SolveSettings};

use super::warn_coarse_rk;

/// The (Omega, phi) grid.
#[derive(Args, Debug, Clone)]
#[command(next_help_heading = "Grid")]
pub struct GridArgs {
    /// Omega axis: START:END:N (N values, both ends included) or one value
    #[arg(
        long,
        value_name = "START:END:N",
        default_value = "0.1:2.5:121",
        allow_hyphen_values = true
    )]
    pub omega: String,
    /// Input-shaft speed axis [rpm] instead of --omega: START:END:N or one value
    #[arg(long, value_name = "START:END:N", conflicts_with_all = ["omega", "mesh_hz"], allow_hyphen_values = true)]
    pub rpm: Option<String>,
    /// Stage-I mesh frequency axis [Hz] instead of --omega: START:END:N or one value
    #[arg(
        long,
        value_name = "START:END:N",
        conflicts_with = "omega",
        allow_hyphen_values = true
    )]
    pub mesh_hz: Option<String>,
    /// Phase axis [stage-II mesh cycles]: full:N (N phases over [0, g/z2)), START:END:N, or one value
    #[arg(long, value_name = "full:N|START:END:N", default_value = "full:25")]
    pub phase: String,
    /// Run even when the estimated time or memory exceeds the limits (12 h, 2 GiB)
    #[arg(long)]
    pub force: bool,
}

impl GridArgs {
    /// The speed axis as given, in its unit.
    fn speed_axis(&self) -> anyhow::Result<(Axis, SpeedUnit)> {
        Ok(match (&self.rpm, &self.mesh_hz) {
            (Some(t), _) => (Axis::parse_speed("rpm", t)?, SpeedUnit::Rpm),
            (_, Some(t)) => (Axis::parse_speed("mesh-hz", t)?, SpeedUnit::MeshHz),
            _ => (Axis::parse_omega(&self.omega)?, SpeedUnit::Omega),
        })
    }

    /// The unit the speed axis is given in (the sets of `compare` share its values).
    pub fn speed_unit(&self) -> SpeedUnit {
        match (&self.rpm, &self.mesh_hz) {
            (Some(_), _) => SpeedUnit::Rpm,
            (_, Some(_)) => SpeedUnit::MeshHz,
            _ => SpeedUnit::Omega,
        }
    }

    /// The plan for `model` (rpm and Hz converted with its natural frequency; phases `full:N`
    /// span its phasing range).
    pub fn plan(&self, model: &Model, mode: Mode) -> anyhow::Result<SweepPlan> {
        let (speed, unit) = self.speed_axis()?;
        let ph = Axis::parse_phase(&self.phase)?;
        let units = Units::of(model);
        let plan = SweepPlan {
            omegas: speed
                .values(0.0)
                .into_iter()
                .map(|value| units.omega(Speed { value, unit }))
                .collect(),
            phases: ph.values(model.phasing.phase_range()),
            mode,
        };
        plan.validate()?;
        Ok(plan)
    }
}

/// Refuse plans whose estimated cost is above the limits (unless `force`); returns the estimate.
pub fn check_budget(
    plans: &[(&Model, &SweepPlan)],
    settings: &SolveSettings,
    force: bool,
) -> anyhow::Result<Budget> {
    let threads = rayon::current_num_threads();
    let mut total: Option<Budget> = None;
    for (model, plan) in plans {
        // the plan's Omegas increase: the first has the longest step
        if let Some(&slowest) = plan.omegas.first() {
            warn_coarse_rk(model, settings, slowest);
        }
        let b = Budget::estimate(plan, model, settings, threads, model.fastest_rate());
        total = Some(match total {
            None => b,
            Some(t) => t.then(b),
        });
    }
    let total = total.expect("at least one plan");
    total.check(force)?;
    Ok(total)
}

/// Check that files can be created in `dir` (creating it if needed), before any work starts.
pub fn check_writable_dir(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| {
        format!(
            "output directory {} cannot be created (allowed: a writable directory)",
            dir.display()
        )
    })?;
    let probe = dir.join(format!(".gearphase-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").with_context(|| {
        format!(
            "output directory {} is not writable (allowed: a writable directory)",
            dir.display()
        )
    })?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Check that `file` can be written (its directory exists and is writable). A symlink is
/// checked at its target; a FIFO or a device is written through and not checked here.
pub fn check_writable_file(file: &Path) -> anyhow::Result<()> {
    let named = file;
    let file = match Destination::of(file) {
        Ok(Destination::File(target)) => target,
        Ok(Destination::Through(_)) => return Ok(()),
        Err(e) => anyhow::bail!("cannot write {}: {e}", named.display()),
    };
    let file = file.as_path();
    let dir = match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        anyhow::bail!(
            "cannot write {}: directory {} does not exist",
            file.display(),
            dir.display()
        );
    }
    if file.is_dir() {
        anyhow::bail!("cannot write {}: it is a directory", file.display());
    }
    check_writable_dir(&dir).with_context(|| format!("cannot write {}", file.display()))
}

/// Ctrl-C (SIGINT), SIGTERM and SIGHUP cancel the returned token; a second one ends the
/// process at once (the journal keeps every finished row either way). See [`super::signals`].
pub fn interrupt_flag() -> Cancel {
    Cancel::from(super::signals::interrupt_flag())
}

/// Hidden, for the interrupt tests: with `GEARPHASE_HOLD_AFTER_SOLVES=N` a grid run waits for
/// a stop request once N steady states are done (their rows journaled), so that a signal sent
/// then lands in the middle of the run on a fast machine as on a slow one.
const HOLD_VAR: &str = "GEARPHASE_HOLD_AFTER_SOLVES";

fn hold_after() -> Option<u64> {
    std::env::var(HOLD_VAR).ok()?.parse().ok()
}

/// A progress bar with ETA on stderr, hidden when stderr is not a terminal.
pub fn progress_bar(total: u64, label: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(
        Some(total),
        if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        },
    );
    if let Ok(style) =
        ProgressStyle::with_template("{msg} {bar:30} {pos}/{len} steady states [{elapsed} < {eta}]")
    {
        bar.set_style(style);
    }
    bar.set_message(label.to_string());
    bar
}

/// Everything that identifies a grid run, for its journal's fingerprint: an interrupted run is
/// resumed only by the same command with the same parameters, settings and grid.
pub struct RunIdentity<'a> {
    /// The command that writes the journal (`sweep`, `optimal`, `compare`).
    pub command: &'a str,
    pub params: &'a gearphase::GearTrainParams,
    pub settings: &'a gearphase::SolveSettings,
    pub plan: &'a SweepPlan,
}

/// The parts of a fingerprint, each with the options a user changes it by.
const PARTS: [(&str, &str); 3] = [
    (
        "params",
        "other gear-set parameters (--preset and its file, --teeth and the other gear-set options)",
    ),
    (
        "settings",
        "other solver settings (--engine, --steady, --rms, --transient-cycles, --record-cycles, \
         --steps-per-cycle, --samples-per-cycle, --initial-state)",
    ),
    (
        "grid",
        "another grid (--omega, --rpm, --mesh-hz, --phase; for sweep also --continuation, \
         --initial-states, --distinct-rms, --distinct-poincare)",
    ),
];

impl RunIdentity<'_> {
    /// One hash per part (`command-NAME.params-HASH.settings-HASH.grid-HASH`), so a journal
    /// of another run is refused naming what differs.
    pub fn fingerprint(&self) -> String {
        use gearphase::sweep::fingerprint;
        let hashes = [
            fingerprint(self.params),
            fingerprint(self.settings),
            fingerprint(self.plan),
        ];
        let mut id = format!("command-{}", self.command);
        for ((part, _), hash) in PARTS.iter().zip(hashes) {
            id += &format!(".{part}-{hash}");
        }
        id
    }
}

/// Read the journal at `path` for the run `id` (a [`RunIdentity::fingerprint`]), refusing
/// one of another run with the options that differ.
pub fn read_run_journal(path: &Path, id: &str) -> anyhow::Result<Vec<SweepRow>> {
    let found = gearphase::sweep::journal_fingerprint(path)?;
    if found != id {
        anyhow::bail!(
            "{}: this journal was written by a run with {}; rerun with the options of the \
             interrupted run, or delete the journal to start afresh",
            path.display(),
            differences(&found, id)
        );
    }
    Ok(gearphase::sweep::read_journal(path, id)?)
}

/// What differs between the fingerprints `found` and `want`, in words.
fn differences(found: &str, want: &str) -> String {
    let part = |id: &str, name: &str| -> Option<String> {
        id.split('.')
            .find_map(|p| p.strip_prefix(name)?.strip_prefix('-'))
            .map(str::to_string)
    };
    if let (Some(theirs), Some(ours)) = (part(found, "command"), part(want, "command"))
        && theirs != ours
    {
        return format!(
            "another command (it is the journal of `gearphase {theirs}`, not `{ours}`)"
        );
    }
    let differ: Vec<&str> = PARTS
        .iter()
        .filter(|(name, _)| part(found, name) != part(want, name))
        .map(|(_, options)| *options)
        .collect();
    if differ.is_empty() {
        return "other options".into();
    }
    differ.join(" and ")
}

/// A sweep that ended early: the error and every row finished (resumed ones included).
pub struct Unfinished {
    pub error: gearphase::Error,
    pub rows: Vec<SweepRow>,
}

/// Run `plan` with a progress bar and the interrupt flag, appending each finished row to
/// `journal`; on failure keep the finished rows. A journal that cannot be written (a full
/// disk) stops the run with its error.
pub fn run_with_progress(
    model: &Model,
    plan: &SweepPlan,
    settings: &SolveSettings,
    resume: Vec<SweepRow>,
    cancel: &Cancel,
    label: &str,
    journal: Option<&Journal>,
) -> Result<Vec<SweepRow>, Unfinished> {
    let bar = progress_bar(plan.solves(), label);
    let start = Instant::now();
    let finished = Mutex::new(resume.clone());
    let hold = hold_after();
    let sink = |rows: &[SweepRow], done: u64, _total: u64| {
        if let Some(j) = journal
            && !j.append(rows)
        {
            cancel.cancel();
        }
        finished
            .lock()
            .expect("no panics while holding the row lock")
            .extend_from_slice(rows);
        bar.set_position(done);
        if hold.is_some_and(|n| done >= n) {
            while !cancel.is_cancelled() {
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
        }
    };
    let result = run_sweep(model, plan, settings, resume, cancel, &sink);
    bar.finish_and_clear();
    let result = match journal.and_then(Journal::failure) {
        Some(e) => Err(e),
        None => result,
    };
    match result {
        Ok(rows) => {
            errln!(
                "{label}: {} steady states in {}",
                plan.solves(),
                human_duration(start.elapsed().as_secs_f64())
            );
            Ok(rows)
        }
        Err(error) => {
            let mut rows = finished.into_inner().unwrap_or_default();
            rows.sort_by_key(SweepRow::sort_key);
            Err(Unfinished { error, rows })
        }
    }
}

/// One line on what the phase is worth over the band: the largest reduction, where, with its
/// best and worst phases, and the mean over Omega.
pub fn worth_line(d: &gearphase::sweep::OptimalDistribution) -> Option<String> {
    let f = gearphase::sweep::Findings::of(d, &[])?;
    // where several responses coexist, the phase's effect on one of them, not the jump
    let top = f.most.effect_worth();
    let on = match &f.most.responses {
        Some(r) if r.count > 1 => format!(" on one of {} responses", r.count),
        _ => String::new(),
    };
    Some(format!(
        "worth of the phase for RMS u{}': the best phase lowers it by up to {:.1} %{on} (at Omega {}: \
         best phi {:.6}, worst phi {:.6}, RMS {} against {}), {:.1} % on average over Omega",
        d.stage.mesh_coordinate(),
        100.0 * top.reduction(),
        gearphase::numfmt::num(f.most.omega),
        top.best_phase,
        top.worst_phase,
        super::sig(top.rms_min),
        super::sig(top.rms_max),
        100.0 * f.mean_reduction
    ))
}
