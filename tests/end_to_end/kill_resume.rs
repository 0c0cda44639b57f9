//! Work survives a hard stop: a sweep or an optimal killed by SIGKILL at seeded random moments
//! resumes to a CSV identical to an uninterrupted run's, byte for byte; a journal with a
//! non-finite or a duplicated row, or one of another run, is refused naming its line or the
//! options that differ; a second run on the same output is refused while the first holds it
//! (docs/files-and-interrupts.md).

#![cfg(unix)]

use crate::cli_support::assert_ok;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

/// 300 steady states, about half a second on two cores: long enough to be killed in the middle.
const INDEPENDENT: [&str; 4] = ["--omega", "0.3:2.5:60", "--phase", "full:5"];
/// Continuation chains carry final states in the journal.
const CHAINS: [&str; 6] = [
    "--omega",
    "0.3:2.5:60",
    "--phase",
    "full:4",
    "--continuation",
    "up",
];

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearphase-kill-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn sweep(grid: &[&str], csv: &Path, resume: bool) -> Command {
    grid_command("sweep", grid, csv, resume)
}

/// `gearphase COMMAND` (sweep or optimal) on `grid`, writing `csv`.
fn grid_command(command: &str, grid: &[&str], csv: &Path, resume: bool) -> Command {
    let mut c = Command::new(BIN);
    c.arg(command).args(grid).arg("--csv").arg(csv);
    if resume {
        c.arg("--resume");
    }
    c.stdout(Stdio::null()).stderr(Stdio::piped());
    c
}

fn finished(out: Output) -> Output {
    assert_ok(&out);
    out
}

fn journal(csv: &Path) -> PathBuf {
    let mut name = csv.file_name().unwrap().to_os_string();
    name.push(".partial");
    csv.with_file_name(name)
}

/// Rows (lines after the two header lines) in a journal.
fn journal_rows(csv: &Path) -> usize {
    std::fs::read_to_string(journal(csv)).map_or(0, |t| t.lines().count().saturating_sub(2))
}

/// A small deterministic generator (splitmix64) for the kill moments.
fn next(seed: &mut u64) -> u64 {
    *seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *seed;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

fn kill(mut child: Child) {
    child.kill().unwrap();
    child.wait().unwrap();
}

/// Kill the run at `kills` seeded moments within `span`, resuming each time, then let it end.
/// Returns the CSV and the most rows a resume started from.
fn killed_and_resumed(
    command: &str,
    grid: &[&str],
    dir: &Path,
    seed: u64,
    span: Duration,
) -> (Vec<u8>, usize) {
    let csv = dir.join(format!("killed-{seed}.csv"));
    let mut s = seed;
    let mut most = 0;
    for _ in 0..3 {
        let resume = journal(&csv).exists();
        most = most.max(journal_rows(&csv));
        let child = grid_command(command, grid, &csv, resume).spawn().unwrap();
        let wait = Duration::from_micros(next(&mut s) % span.as_micros() as u64);
        std::thread::sleep(wait);
        kill(child);
    }
    let resume = journal(&csv).exists();
    most = most.max(journal_rows(&csv));
    finished(grid_command(command, grid, &csv, resume).output().unwrap());
    assert!(
        !journal(&csv).exists(),
        "the journal is removed once the CSV is written"
    );
    (std::fs::read(&csv).unwrap(), most)
}

fn check_kills(command: &str, grid: &[&str], name: &str) {
    let dir = scratch(name);
    let reference = dir.join("reference.csv");
    let t0 = Instant::now();
    finished(
        grid_command(command, grid, &reference, false)
            .output()
            .unwrap(),
    );
    let span = t0.elapsed();
    let want = std::fs::read(&reference).unwrap();
    let mut resumed = 0;
    for seed in 1..=4 {
        let (got, rows) = killed_and_resumed(command, grid, &dir, seed, span);
        assert!(
            got == want,
            "seed {seed}: the resumed CSV differs from the uninterrupted one"
        );
        resumed = resumed.max(rows);
    }
    // the kills landed inside the runs, not only before or after them
    assert!(resumed > 0, "no kill left a journal with rows");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sigkill_at_random_moments_then_resume_gives_the_same_bytes() {
    check_kills("sweep", &INDEPENDENT, "independent");
}

#[test]
fn sigkill_of_continuation_chains_then_resume_gives_the_same_bytes() {
    check_kills("sweep", &CHAINS, "chains");
}

#[test]
fn sigkill_of_optimal_at_random_moments_then_resume_gives_the_same_bytes() {
    check_kills("optimal", &INDEPENDENT, "optimal");
}

/// Start a run and kill it once its journal holds at least one row.
fn journal_with_rows(csv: &Path) {
    let child = sweep(&INDEPENDENT, csv, false).spawn().unwrap();
    let t0 = Instant::now();
    while journal_rows(csv) < 2 {
        assert!(t0.elapsed() < Duration::from_secs(60), "no journal rows");
        std::thread::sleep(Duration::from_millis(5));
    }
    kill(child);
}

/// Send `signal` to `child` once its journal next to `csv` holds two rows; its output.
fn signal_after_rows(child: Child, csv: &Path, signal: &str) -> Output {
    let t0 = Instant::now();
    while journal_rows(csv) < 2 {
        assert!(t0.elapsed() < Duration::from_secs(60), "no journal rows");
        std::thread::sleep(Duration::from_millis(5));
    }
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    child.wait_with_output().unwrap()
}

#[test]
fn sighup_keeps_the_finished_rows() {
    let dir = scratch("sighup");
    let csv = dir.join("rows.csv");
    let child = sweep(&INDEPENDENT, &csv, false).spawn().unwrap();
    let out = signal_after_rows(child, &csv, "-HUP");
    assert_eq!(out.status.code(), Some(128 + 1));
    assert!(journal_rows(&csv) >= 2);
    finished(sweep(&INDEPENDENT, &csv, true).output().unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_journal_with_a_nan_or_a_duplicated_row_is_refused_naming_the_line() {
    let dir = scratch("bad-journal");
    let csv = dir.join("rows.csv");
    journal_with_rows(&csv);
    let text = std::fs::read_to_string(journal(&csv)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let row = lines[2];
    // the third field is rms_u1_dot_nd
    let mut f: Vec<&str> = row.split(',').collect();
    f[2] = "NaN";
    let nan = f.join(",");
    for (edited, why) in [
        (
            format!("{}\n{}\n{nan}\n", lines[0], lines[1]),
            "rms_u1_dot_nd = NaN",
        ),
        (
            format!("{}\n{}\n{row}\n{row}\n", lines[0], lines[1]),
            "already on line 3",
        ),
    ] {
        std::fs::write(journal(&csv), edited).unwrap();
        let out = sweep(&INDEPENDENT, &csv, true).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains(why), "{why}: {err}");
        let line = if why.contains("NaN") {
            "line 3"
        } else {
            "line 4"
        };
        assert!(err.contains(line), "{line}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_second_run_on_the_same_output_is_refused_naming_the_first() {
    let dir = scratch("lock");
    let csv = dir.join("rows.csv");
    let first = sweep(&INDEPENDENT, &csv, false).spawn().unwrap();
    let t0 = Instant::now();
    while !journal(&csv).exists() {
        assert!(t0.elapsed() < Duration::from_secs(60), "no journal");
        std::thread::sleep(Duration::from_millis(5));
    }
    let out = sweep(&INDEPENDENT, &csv, false).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("in use by another gearphase run")
            && err.contains(&format!("pid {}", first.id())),
        "{err}"
    );
    kill(first);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// 2000 steady states, about 1.5 s on two cores: a journal with rows is caught long before
/// the end.
const LONGER: [&str; 4] = ["--omega", "0.3:2.5:200", "--phase", "full:10"];

/// Exactly one `error:` line containing every needle, exit code 1, no panic.
fn refused(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error")).collect();
    assert_eq!(errors.len(), 1, "{err}");
    for needle in needles {
        assert!(errors[0].contains(needle), "'{needle}' not in: {err}");
    }
}

#[test]
fn an_interrupted_optimal_resumes_only_with_its_own_options() {
    let dir = scratch("optimal-options");
    let csv = dir.join("optimal.csv");
    let optimal = |grid: &[&str], resume: bool| grid_command("optimal", grid, &csv, resume);
    // --resume before there is a journal
    let out = optimal(&LONGER, true).output().unwrap();
    refused(&out, &["nothing to resume", "optimal.csv.partial"]);
    // Ctrl-C keeps the finished rows and says how to go on
    let child = optimal(&LONGER, false).spawn().unwrap();
    let out = signal_after_rows(child, &csv, "-INT");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(128 + 2),
        "as a shell expects: {err}"
    );
    assert!(err.contains("kept") && err.contains("--resume"), "{err}");
    assert!(!csv.exists(), "an interrupted run writes no CSV");
    let kept = std::fs::read(journal(&csv)).unwrap();
    // a plain rerun does not overwrite the journal
    refused(&optimal(&LONGER, false).output().unwrap(), &["--resume"]);
    // other options, another command: refused naming what differs, the journal kept
    let other_grid = ["--omega", "0.3:2.5:201", "--phase", "full:10"];
    let mut rk = LONGER.to_vec();
    rk.extend(["--engine", "rk"]);
    let mut other_set = LONGER.to_vec();
    other_set.extend(["--teeth", "12,25,13,24"]);
    for (out, needles) in [
        (optimal(&other_grid, true), vec!["--omega", "another grid"]),
        (
            optimal(&rk, true),
            vec!["--engine", "other solver settings"],
        ),
        (
            optimal(&other_set, true),
            vec!["--teeth", "gear-set parameters"],
        ),
        (
            grid_command("sweep", &LONGER, &csv, true),
            vec!["journal of `gearphase optimal`"],
        ),
    ]
    .map(|(mut c, n)| (c.output().unwrap(), n))
    {
        let mut needles = needles;
        needles.push("optimal.csv.partial");
        refused(&out, &needles);
        assert_eq!(
            std::fs::read(journal(&csv)).unwrap(),
            kept,
            "journal changed"
        );
    }
    // the same options complete it, as an uninterrupted run would
    finished(optimal(&LONGER, true).output().unwrap());
    assert!(
        !journal(&csv).exists(),
        "the journal is removed with the CSV"
    );
    let reference = dir.join("reference.csv");
    finished(
        grid_command("optimal", &LONGER, &reference, false)
            .output()
            .unwrap(),
    );
    assert!(std::fs::read(&csv).unwrap() == std::fs::read(&reference).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}
