//! `gearphase design` as a user runs it: the top set against `gearphase sweep` on the same grid
//! (to the bit), parts merged byte for byte, parts refused by name, an interrupted search resumed
//! to the same outputs, the screened top against the exhaustive one, and bad input refused.

#![cfg(unix)]

use crate::cli_support::assert_ok;
use crate::design_support::{SEARCH, assert_same_outputs};

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearphase-design-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("binary runs")
}

/// The search with `extra` options, into `out`.
fn search(extra: &[&str], out: &Path) -> Output {
    let mut args: Vec<&str> = SEARCH.to_vec();
    args.extend_from_slice(extra);
    let out_s = out.to_str().unwrap();
    args.extend_from_slice(&["--out", out_s]);
    let o = run(&args);
    assert_ok(&o);
    o
}

/// A search's output folder and what it printed.
struct Searched {
    dir: PathBuf,
    output: Output,
}

/// The search with `extra` options, run once per test process however many tests read it
/// (review finding D5: the tests repeated identical searches). Its folder is only read: a test
/// that writes files makes its own.
fn shared(extra: &[&str]) -> Arc<Searched> {
    type Runs = BTreeMap<Vec<String>, Arc<OnceLock<Arc<Searched>>>>;
    static RUNS: Mutex<Runs> = Mutex::new(BTreeMap::new());
    let key: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    let cell = RUNS.lock().unwrap().entry(key.clone()).or_default().clone();
    // the map's lock is released: different searches run in parallel, the same one once
    cell.get_or_init(|| {
        let name = format!("shared{}", key.join("_").replace('/', "of"));
        let dir = scratch(&name);
        let output = search(extra, &dir);
        Arc::new(Searched { dir, output })
    })
    .clone()
}

/// The part file `k` of `n` of the shared search with `extra` options, copied into `dir`.
fn shared_part(extra: &[&str], k: usize, n: usize, dir: &Path) -> Output {
    let shard = format!("{k}/{n}");
    let searched = shared(&[extra, &["--shard", &shard]].concat());
    let name = format!("part-{k}-of-{n}.jsonl");
    std::fs::copy(searched.dir.join(&name), dir.join(&name)).unwrap();
    searched.output.clone()
}

/// `designs.csv` as rows of named fields.
fn designs(dir: &Path) -> Vec<BTreeMap<String, String>> {
    let text = std::fs::read_to_string(dir.join("designs.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

/// A sweep CSV's `(omega, phi, rms u1')` rows.
fn sweep_rows(csv: &Path) -> Vec<(f64, f64, f64)> {
    std::fs::read_to_string(csv)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').take(3).map(|v| v.parse().unwrap()).collect();
            (f[0], f[1], f[2])
        })
        .collect()
}

/// The top set's best phase and objective (max over the band of RMS u1', responses from rest)
/// are what `gearphase sweep --steady auto` gives on the same grid, computed here from its
/// CSV, to the bit; the ranked objective over the worse response is what `sweep
/// --initial-states 4` finds at that phase.
#[test]
fn the_top_set_is_what_sweep_gives_on_the_same_grid() {
    let whole = shared(&[]);
    let dir = scratch("sweep");
    let top = &designs(&whole.dir)[0];
    assert_eq!(top["rank"], "1");
    let teeth = format!("{},{},{},{}", top["z1"], top["z2"], top["z3"], top["z4"]);
    let grid = dir.join("grid.csv");
    let args = [
        "sweep",
        "--teeth",
        &teeth,
        "--omega",
        "0.6:1.0:5",
        "--phase",
        "full:8",
        "--steady",
        "auto",
        "-q",
        "--csv",
    ];
    let out = run(&[&args[..], &[grid.to_str().unwrap()]].concat());
    assert_ok(&out);
    let rows = sweep_rows(&grid);
    assert_eq!(rows.len(), 40);
    let mut phases: Vec<f64> = rows.iter().map(|r| r.1).collect();
    phases.dedup();
    phases.sort_by(f64::total_cmp);
    phases.dedup();
    assert_eq!(phases.len(), 8);
    let objective = |phi: f64| {
        rows.iter()
            .filter(|r| r.1 == phi)
            .map(|r| r.2)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (best, value) = phases
        .iter()
        .map(|&p| (p, objective(p)))
        .reduce(|a, b| if b.1 < a.1 { b } else { a })
        .unwrap();
    let bits = |s: &str| s.parse::<f64>().unwrap().to_bits();
    assert_eq!(bits(&top["best_phase_cycles"]), best.to_bits());
    assert_eq!(bits(&top["objective_from_rest_nd"]), value.to_bits());
    // the spread starts at the best phase: the worst response per band point
    let starts = dir.join("starts.csv");
    let phase = top["best_phase_cycles"].clone();
    let args = [
        "sweep",
        "--teeth",
        &teeth,
        "--omega",
        "0.6:1.0:5",
        "--phase",
        &phase,
        "--steady",
        "auto",
        "--initial-states",
        "4",
        "-q",
        "--csv",
    ];
    let out = run(&[&args[..], &[starts.to_str().unwrap()]].concat());
    assert_ok(&out);
    let multi = sweep_rows(&starts);
    let omegas: Vec<f64> = (0..5).map(|i| [0.6, 0.7, 0.8, 0.9, 1.0][i]).collect();
    let worse = omegas
        .iter()
        .map(|&w| {
            let from_rest = rows.iter().find(|r| r.0 == w && r.1 == best).unwrap().2;
            multi
                .iter()
                .filter(|r| r.0 == w)
                .map(|r| r.2)
                .fold(from_rest, f64::max)
        })
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(bits(&top["objective_nd"]), worse.max(value).to_bits());
    let several = multi.len() > 5;
    assert_eq!(
        top["coexisting"],
        if several { "found" } else { "not-found" }
    );
}

/// 1, 2, 3 and 7 parts, each computed alone and merged, give the unsharded search's files byte
/// for byte, and its stdout.
#[test]
#[ignore = "slow: four searches; run with --include-ignored (.ci/run)"]
fn parts_merge_to_the_unsharded_outputs_byte_for_byte() {
    let whole = shared(&[]);
    let table = &whole.output.stdout;
    for n in [1, 2, 3, 7] {
        let parts = scratch(&format!("parts{n}"));
        for k in 1..=n {
            let o = shared_part(&[], k, n, &parts);
            let path = String::from_utf8_lossy(&o.stdout);
            assert!(
                path.trim().ends_with(&format!("part-{k}-of-{n}.jsonl")),
                "{path}"
            );
        }
        let merged = scratch(&format!("merged{n}"));
        let o = run(&[
            "design",
            "merge",
            parts.to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
        ]);
        assert_ok(&o);
        assert_same_outputs(&whole.dir, &merged);
        assert_eq!(&o.stdout, table, "stdout of the merge of {n} parts");
    }
}

fn merge_err(dirs: &[&Path]) -> String {
    let mut args = vec!["design", "merge"];
    args.extend(dirs.iter().map(|d| d.to_str().unwrap()));
    let o = run(&args);
    assert!(!o.status.success(), "merge of {dirs:?} succeeded");
    let e = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!e.contains("panicked"), "{e}");
    e
}

/// A missing part, a part given twice, a part of another search and a part cut short are each
/// refused, naming the file.
#[test]
fn merge_refuses_missing_repeated_foreign_and_cut_parts_by_name() {
    let parts = scratch("three");
    for k in 1..=3 {
        shared_part(&[], k, 3, &parts);
    }
    let part = |k: usize| parts.join(format!("part-{k}-of-3.jsonl"));
    let missing = scratch("missing");
    for k in [1, 3] {
        std::fs::copy(part(k), missing.join(format!("part-{k}-of-3.jsonl"))).unwrap();
    }
    let e = merge_err(&[&missing]);
    assert!(
        e.contains("part-2-of-3.jsonl") && e.contains("missing"),
        "{e}"
    );

    let again = scratch("again");
    std::fs::copy(part(1), again.join("part-1-of-3.jsonl")).unwrap();
    let e = merge_err(&[&parts, &again]);
    assert!(e.contains("given twice"), "{e}");
    assert!(
        e.contains(&again.join("part-1-of-3.jsonl").display().to_string()),
        "{e}"
    );

    let other = scratch("other");
    search(&["--objective", "mean", "--shard", "2/3"], &other);
    let foreign = scratch("foreign");
    for k in [1, 3] {
        std::fs::copy(part(k), foreign.join(format!("part-{k}-of-3.jsonl"))).unwrap();
    }
    std::fs::copy(
        other.join("part-2-of-3.jsonl"),
        foreign.join("part-2-of-3.jsonl"),
    )
    .unwrap();
    let e = merge_err(&[&foreign]);
    assert!(
        e.contains("another search") && e.contains("objective"),
        "{e}"
    );
    assert!(
        e.contains(&foreign.join("part-2-of-3.jsonl").display().to_string()),
        "{e}"
    );

    let cut = scratch("cut");
    for k in 1..=3 {
        std::fs::copy(part(k), cut.join(format!("part-{k}-of-3.jsonl"))).unwrap();
    }
    let text = std::fs::read_to_string(part(3)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    std::fs::write(
        cut.join("part-3-of-3.jsonl"),
        lines[..lines.len() - 1].join("\n") + "\n",
    )
    .unwrap();
    let e = merge_err(&[&cut]);
    assert!(
        e.contains("part-3-of-3.jsonl") && e.contains("incomplete"),
        "{e}"
    );
}

/// Finished sets in a journal, as a search writes them.
fn journal_sets(journal: &Path) -> usize {
    std::fs::read_to_string(journal).map_or(0, |t| t.matches('\n').count().saturating_sub(2))
}

/// Run `args` and kill it (SIGKILL) once `journal` holds `sets` finished sets (or it ended);
/// whether the journal was left.
fn kill_after(args: &[&str], journal: &Path, sets: usize) -> bool {
    let mut child = Command::new(BIN)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while journal_sets(journal) < sets && start.elapsed() < Duration::from_secs(120) {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = child.kill();
    child.wait().unwrap();
    journal.exists()
}

/// A search killed (SIGKILL) once it has finished some sets resumes with `--resume` to the
/// outputs of an uninterrupted one, byte for byte; without `--resume` the journal is kept and
/// the run refused.
#[test]
#[ignore = "slow: three searches; run with --include-ignored (.ci/run)"]
fn an_interrupted_search_resumes_to_identical_outputs() {
    let whole = &shared(&[]).dir;
    for (name, after) in [("early", 1), ("late", 8)] {
        let dir = scratch(&format!("killed-{name}"));
        let mut args: Vec<&str> = SEARCH.to_vec();
        args.extend_from_slice(&["--out", dir.to_str().unwrap()]);
        let journal = dir.join("design.partial");
        if !kill_after(&args, &journal, after) {
            // the search finished before the kill: nothing to resume
            assert_same_outputs(whole, &dir);
            continue;
        }
        let kept = journal_sets(&journal);
        assert!(kept >= after, "{kept} sets journaled");
        let mut again: Vec<&str> = SEARCH.to_vec();
        again.extend_from_slice(&["--out", dir.to_str().unwrap()]);
        let o = run(&again);
        assert!(!o.status.success());
        assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
        let o = run(&[&again[..], &["--resume"]].concat());
        assert_ok(&o);
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(&format!("resuming: {kept} sets")),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!journal.exists());
        assert_same_outputs(whole, &dir);
    }
}

/// A part killed once it has finished a set resumes to the same part file as an uninterrupted
/// one, byte for byte.
#[test]
fn an_interrupted_part_resumes_to_the_same_part_file() {
    let whole = scratch("part-whole");
    shared_part(&[], 1, 2, &whole);
    let dir = scratch("part-killed");
    let mut args: Vec<&str> = SEARCH.to_vec();
    args.extend_from_slice(&["--shard", "1/2", "--out", dir.to_str().unwrap()]);
    if kill_after(&args, &dir.join("part-1-of-2.partial"), 2) {
        let o = run(&[&args[..], &["--resume"]].concat());
        assert_ok(&o);
    }
    let part = |d: &Path| std::fs::read(d.join("part-1-of-2.jsonl")).unwrap();
    assert!(part(&whole) == part(&dir), "the resumed part differs");
}

/// An rpm band is the same input speeds for every set, each converted with its own natural
/// frequency: the top set's objective is `sweep --rpm`'s on the same grid, to the bit.
#[test]
fn an_rpm_band_is_each_sets_own_omegas() {
    let dir = scratch("rpm");
    let mut args: Vec<String> = SEARCH.iter().map(|s| s.to_string()).collect();
    let at = args.iter().position(|a| a == "--omega").unwrap();
    args[at] = "--rpm".into();
    args[at + 1] = "20000:30000:3".into();
    args.extend([
        "--initial-states".into(),
        "1".into(),
        "--out".into(),
        dir.display().to_string(),
    ]);
    let o = Command::new(BIN).args(&args).output().unwrap();
    assert_ok(&o);
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(
        report.contains("input speed 20000 to 30000 rpm, 3 points"),
        "{report}"
    );
    let top = &designs(&dir)[0];
    assert_eq!(top["coexisting"], "not-assessed");
    let teeth = format!("{},{},{},{}", top["z1"], top["z2"], top["z3"], top["z4"]);
    let grid = dir.join("grid.csv");
    let sweep = [
        "sweep",
        "--teeth",
        &teeth,
        "--rpm",
        "20000:30000:3",
        "--phase",
        "full:8",
        "--steady",
        "auto",
        "-q",
        "--csv",
    ];
    assert_ok(&run(&[&sweep[..], &[grid.to_str().unwrap()]].concat()));
    let rows = sweep_rows(&grid);
    let best: f64 = top["best_phase_cycles"].parse().unwrap();
    let objective = rows
        .iter()
        .filter(|r| r.1 == best)
        .map(|r| r.2)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(
        top["objective_nd"].parse::<f64>().unwrap().to_bits(),
        objective.to_bits()
    );
}

/// The 17-40 search (118 sets) screened gives the exhaustive top 20, with one start (where
/// screening leaves sets out). About 100 CPU s: run by hand,
/// `cargo test --release --test cli design_cli:: -- --ignored`.
#[test]
#[ignore = "about 100 CPU seconds"]
fn the_screened_17_40_search_has_the_exhaustive_top_20() {
    let base = [
        "design",
        "--ratio",
        "4",
        "--teeth-min",
        "17",
        "--teeth-max",
        "40",
        "--omega",
        "0.3:1.5:25",
        "--initial-states",
        "1",
        "-q",
        "--out",
    ];
    let (full, screened) = (scratch("full-17-40"), scratch("screened-17-40"));
    assert_ok(&run(&[&base[..], &[full.to_str().unwrap()]].concat()));
    let o = run(&[&base[..], &[screened.to_str().unwrap(), "--screen"]].concat());
    assert_ok(&o);
    let all = std::fs::read_to_string(full.join("designs.csv")).unwrap();
    let top: Vec<&str> = all.lines().take(21).collect();
    let csv = std::fs::read_to_string(screened.join("designs.csv")).unwrap();
    assert_eq!(csv, top.join("\n") + "\n");
    println!("{}", String::from_utf8_lossy(&o.stderr));
}

/// Screening evaluates in full only the sets that can enter the top: its designs.csv is the
/// exhaustive one's top rows, byte for byte, and so is that of its parts merged.
#[test]
#[ignore = "slow: two searches; run with --include-ignored (.ci/run)"]
fn the_screened_top_is_the_exhaustive_top() {
    let whole = shared(&[]);
    let full = std::fs::read_to_string(whole.dir.join("designs.csv")).unwrap();
    let top: Vec<&str> = full.lines().take(6).collect();
    let screened = scratch("screened");
    let o = search(&["--screen"], &screened);
    let csv = std::fs::read_to_string(screened.join("designs.csv")).unwrap();
    assert_eq!(csv, top.join("\n") + "\n");
    let table = String::from_utf8_lossy(&o.stdout).to_string();
    let note = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(
        !note.contains(" 0 screened out"),
        "nothing screened: {note}"
    );
    assert!(note.contains("screened out"), "{note}");
    let full_table = String::from_utf8_lossy(&whole.output.stdout).to_string();
    let ranked = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| {
                l.split_whitespace()
                    .nth(1)
                    .is_some_and(|t| t.matches('/').count() == 3)
            })
            .map(String::from)
            .collect()
    };
    assert_eq!(ranked(&table), ranked(&full_table));
    let parts = scratch("screened-parts");
    for k in 1..=3 {
        search(&["--screen", "--shard", &format!("{k}/3")], &parts);
    }
    let merged = scratch("screened-merged");
    assert_ok(&run(&[
        "design",
        "merge",
        parts.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]));
    assert_same_outputs(&screened, &merged);
}

/// The JSON form: the inputs, the counts and the top rows with their assembly instruction.
#[test]
fn json_gives_the_top_with_the_assembly_instruction() {
    let out = run(&[&SEARCH[..], &["--json"]].concat());
    assert_ok(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["summary"]["within_ratio"], 13);
    assert_eq!(v["summary"]["evaluated"], 13);
    let designs = v["designs"].as_array().unwrap();
    assert_eq!(designs.len(), 5);
    let top = &designs[0];
    let z3 = top["teeth"][2].as_f64().unwrap();
    let phi = top["best_phase_cycles"].as_f64().unwrap();
    // docs/model.md 2.1: turning gear 3 by theta changes phi by z3 theta / (2 pi)
    let deg = top["assembly"]["gear3_degrees"].as_f64().unwrap();
    assert!((z3 * deg / 360.0 - phi).abs() < 1e-12);
    assert_eq!(v["search"]["objective"], "max");
}

/// Bad input: one clear message naming the parameter, a non-zero exit, no panic.
#[test]
fn bad_input_is_refused_by_name() {
    // the search with some options replaced (`--x v`) and flags added (a lone `--x`)
    let with = |extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = SEARCH.iter().map(|s| s.to_string()).collect();
        let mut i = 0;
        while i < extra.len() {
            let takes_value = extra.get(i + 1).is_some_and(|n| !n.starts_with("--"));
            match (v.iter().position(|a| a == extra[i]), takes_value) {
                (Some(at), true) => v[at + 1] = extra[i + 1].to_string(),
                (None, true) => v.extend([extra[i].to_string(), extra[i + 1].to_string()]),
                (_, false) => v.push(extra[i].to_string()),
            }
            i += if takes_value { 2 } else { 1 };
        }
        v
    };
    let dir = scratch("bad");
    let out = dir.to_str().unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (with(&["--ratio", "100"]), "invalid ratio"),
        (with(&["--ratio", "abc"]), "invalid ratio"),
        (with(&["--ratio", "0"]), "invalid ratio"),
        (
            with(&["--teeth-min", "30", "--teeth-max", "20"]),
            "invalid teeth-min",
        ),
        (with(&["--teeth-max", "20000"]), "invalid teeth-max"),
        (with(&["--omega", "1:1:0"]), "invalid omega"),
        (with(&["--omega", "1.0:0.6:5"]), "invalid omega"),
        (with(&["--shard", "0/3", "--out", out]), "invalid shard"),
        (with(&["--shard", "4/3", "--out", out]), "invalid shard"),
        (with(&["--phase-tol=-1%"]), "invalid phase-tol"),
        (with(&["--phase-tol", "60%"]), "invalid phase-tol"),
        (with(&["--phase-points", "2"]), "invalid phase-points"),
        (with(&["--initial-states", "0"]), "invalid initial-states"),
        (with(&["--stage-ratio", "2:1"]), "invalid stage-ratio"),
        (
            with(&["--max-centre-distance-mm", "-5"]),
            "invalid max-centre-distance-mm",
        ),
        (with(&["--teeth", "12,24,12,24"]), "invalid --teeth"),
        (with(&["--resume", "--out", out]), "nothing to resume"),
        (
            with(&["--ratio-tol", "0", "--ratio", "1.51"]),
            "invalid ratio",
        ),
    ];
    for (args, want) in cases {
        let o = Command::new(BIN).args(&args).output().unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(e.contains(want), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
    }
    // no band at all
    let o = run(&["design", "--ratio", "4"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--omega"));
}
