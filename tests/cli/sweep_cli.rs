//! The grid commands as a user runs them: output files, bad input, interrupts and resuming.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");
const SHORT: [&str; 8] = [
    "--transient-cycles",
    "40",
    "--record-cycles",
    "20",
    "--steps-per-cycle",
    "128",
    "--samples-per-cycle",
    "64",
];

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearphase-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn gearphase(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Exactly one `error:` line, non-zero exit, no panic.
fn assert_one_error(o: &Output, needle: &str) {
    let e = stderr(o);
    assert!(!o.status.success(), "expected failure, stderr: {e}");
    assert!(!e.contains("panicked"), "{e}");
    let errors: Vec<&str> = e.lines().filter(|l| l.starts_with("error")).collect();
    assert_eq!(errors.len(), 1, "{e}");
    assert!(errors[0].contains(needle), "'{needle}' not in: {e}");
}

#[test]
fn malformed_ranges_are_refused_with_one_message() {
    for (flag, value, needle) in [
        ("--omega", "0.5:0.1:10", "invalid omega"),
        ("--omega", "0.1:0.5:0", "at least 1"),
        ("--omega", "a:1:3", "not a number"),
        ("--omega", "0:1:3", "> 0"),
        ("--phase", "full:0", "invalid phase"),
        ("--phase", "0:x:3", "not a number"),
    ] {
        let o = gearphase(&["sweep", flag, value]);
        assert_one_error(&o, needle);
    }
    // several gear sets in one --preset: the message says how to give them
    let out = std::env::temp_dir();
    let o = gearphase(&[
        "compare",
        "--preset",
        "ratio1,ratio2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_one_error(&o, "--preset ratio1 --preset ratio2");
}

#[test]
fn huge_grids_are_refused_before_work_unless_forced() {
    // over the time limit only: --force runs it
    let o = gearphase(&[
        "sweep",
        "--omega",
        "0.1:2.5:1000",
        "--phase",
        "full:100",
        "--transient-cycles",
        "2000000",
    ]);
    assert_one_error(&o, "too large");
    assert!(stderr(&o).contains("--force"));
    // over the memory limit: --force would abort on allocation, the limit is the way out
    let o = gearphase(&["sweep", "--omega", "0.1:2.5:100000", "--phase", "full:1000"]);
    assert_one_error(&o, "too large");
    assert!(stderr(&o).contains("GEARPHASE_MEMORY_LIMIT_GIB"));
    assert!(!stderr(&o).contains("--force"));
    let o = gearphase(&[
        "compare",
        "--preset",
        "ratio1",
        "--omega",
        "0.1:2.5:100000",
        "--phase",
        "full:1000",
        "--out",
        "/tmp",
    ]);
    assert_one_error(&o, "too large");
}

#[test]
fn unwritable_outputs_are_refused_before_work() {
    let d = dir("unwritable");
    let file = d.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let below = file.join("sub");
    let o = gearphase(&[
        "compare",
        "--preset",
        "ratio1",
        "--out",
        below.to_str().unwrap(),
    ]);
    assert_one_error(&o, "cannot be created");
    let csv = d.join("missing-dir").join("x.csv");
    let o = gearphase(&[
        "sweep",
        "--omega",
        "0.8",
        "--phase",
        "0",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_one_error(&o, "does not exist");
    let o = gearphase(&["spectrum", "--out", below.to_str().unwrap()]);
    assert_one_error(&o, "cannot be created");
}

/// The data rows of a CSV result (after its run record's `#` lines and the header).
fn rows(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn sweep_csv_and_json_hold_every_point_once_and_match_simulate() {
    let d = dir("csv");
    let csv = d.join("s.csv");
    let mut args = vec![
        "sweep",
        "--omega",
        "0.6:1.0:3",
        "--phase",
        "full:3",
        "--json",
        "--csv",
        csv.to_str().unwrap(),
    ];
    args.extend(SHORT);
    let o = gearphase(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let header = std::fs::read_to_string(&csv)
        .unwrap()
        .lines()
        .find(|l| !l.starts_with('#'))
        .unwrap()
        .to_string();
    assert_eq!(
        header,
        format!(
            "{},{}",
            gearphase::sweep::sweep_header(2),
            gearphase::units::SPEED_COLUMNS
        )
    );
    let table = rows(&csv);
    assert_eq!(table.len(), 9);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 9);
    let mut seen = std::collections::HashSet::new();
    for (row, p) in table.iter().zip(points) {
        assert!(
            seen.insert((row[0].clone(), row[1].clone())),
            "duplicate point {row:?}"
        );
        // serde_json's float parser is not correctly rounded (1 ulp); the library test checks bits
        let same = |a: f64, b: &str| {
            let b: f64 = b.parse().unwrap();
            assert!((a - b).abs() <= 4.0 * f64::EPSILON * b.abs(), "{a} vs {b}");
        };
        same(p["omega"].as_f64().unwrap(), &row[0]);
        assert_eq!(p["direction"], "independent");
        assert_eq!(p["impact"][0], row[4].as_str());
        // the same point through `simulate`
        let mut sim = vec!["simulate", "--json", "--omega", &row[0], "--phase", &row[1]];
        sim.extend(SHORT);
        let s: serde_json::Value = serde_json::from_slice(&gearphase(&sim).stdout).unwrap();
        same(s["rms_u1_dot"].as_f64().unwrap(), &row[2]);
        same(s["rms_u3_dot"].as_f64().unwrap(), &row[3]);
        assert_eq!(s["impact"], p["impact"]);
    }
}

/// Run `cmd`, which waits for a stop request once `solves` steady states are done (the hidden
/// `GEARPHASE_HOLD_AFTER_SOLVES`), and send SIGINT once `journal` holds a finished row (after
/// its two header lines): the interrupt lands in the middle of the run however fast or loaded
/// the machine is.
fn interrupt_after(mut cmd: Command, solves: usize, journal: &Path) -> Output {
    let mut child = cmd
        .env("GEARPHASE_HOLD_AFTER_SOLVES", solves.to_string())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let lines = || std::fs::read_to_string(journal).map_or(0, |t| t.lines().count());
    let start = std::time::Instant::now();
    while lines() < 3 {
        assert!(child.try_wait().unwrap().is_none(), "ended without a row");
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no row journaled"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    let _ = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    child.wait_with_output().unwrap()
}

fn no_temporaries(d: &Path) {
    for e in std::fs::read_dir(d).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!n.contains(".tmp"), "temporary file left: {n}");
    }
}

#[test]
fn interrupted_sweep_leaves_no_partial_output_and_resume_completes_it_identically() {
    let d = dir("resume");
    let (full, cut) = (d.join("full.csv"), d.join("cut.csv"));
    let grid = [
        "sweep",
        "--omega",
        "0.8:1.6:60",
        "--phase",
        "0:0.2:3",
        "--continuation",
        "up",
    ];
    let with = |out: &Path, extra: &[&str]| {
        let mut a: Vec<String> = grid.iter().map(|s| s.to_string()).collect();
        a.extend(["--csv".to_string(), out.to_str().unwrap().to_string()]);
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    // interrupted run, held after 30 of its 180 rows
    let journal = d.join("cut.csv.partial");
    let mut cmd = Command::new(BIN);
    cmd.args(with(&cut, &[]));
    let out = interrupt_after(cmd, 30, &journal);
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !out.status.success(),
        "the run finished before the interrupt: {e}"
    );
    assert!(e.contains("interrupted"), "{e}");
    assert!(
        !cut.exists(),
        "an interrupted run must not write its output"
    );
    assert!(journal.exists(), "finished rows not kept: {e}");
    no_temporaries(&d);
    let kept = std::fs::read_to_string(&journal).unwrap().lines().count() - 2;
    assert!(kept > 0 && kept < 120, "kept {kept} rows");
    // without --resume the journal is not silently overwritten
    let o = Command::new(BIN).args(with(&cut, &[])).output().unwrap();
    assert_one_error(&o, "--resume");
    // resume, and compare with an uninterrupted run
    let o = Command::new(BIN)
        .args(with(&cut, &["--resume"]))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!journal.exists());
    let o = Command::new(BIN).args(with(&full, &[])).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&cut).unwrap(),
        std::fs::read_to_string(&full).unwrap()
    );
    no_temporaries(&d);
}

#[test]
fn compare_writes_tables_plots_and_a_report_whose_numbers_are_the_csvs() {
    let d = dir("compare");
    let mut args = vec![
        "compare",
        "--preset",
        "ratio1",
        "--teeth",
        "12,25,13,24",
        "--omega",
        "0.6:0.8:3",
        "--phase",
        "full:4",
        "--out",
        d.to_str().unwrap(),
    ];
    args.extend(SHORT);
    let o = gearphase(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "phase_table.md",
        "phase_table.csv",
        "map_ratio1.csv",
        "map_z12-25-13-24.csv",
        "optimal_ratio1.csv",
        "maxmin.csv",
        "resonances.csv",
        "summary.csv",
        "report.md",
    ] {
        assert!(d.join(f).exists(), "{f} missing");
    }
    if cfg!(feature = "plot") {
        for f in [
            "map_ratio1",
            "rms_max",
            "rms_min",
            "optimal_distribution",
            "optimal_count",
        ] {
            for ext in ["png", "svg"] {
                let p = d.join(format!("{f}.{ext}"));
                assert!(
                    std::fs::metadata(&p)
                        .map(|m| m.len() > 1000)
                        .unwrap_or(false),
                    "{p:?}"
                );
            }
        }
    }
    no_temporaries(&d);
    let table = std::fs::read_to_string(d.join("phase_table.csv")).unwrap();
    assert!(table.contains("ratio1,12,24,12,24,12,false,0.5,"));
    assert!(table.contains("z12-25-13-24,12,25,13,24,1,true,0.04,"));
    let report = std::fs::read_to_string(d.join("report.md")).unwrap();
    // every summary row appears verbatim as a row of the report's findings table
    for r in rows(&d.join("summary.csv")) {
        let md = format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r[0], r[1], r[3], r[4], r[5], r[6], r[7], r[8], r[9]
        );
        assert!(report.contains(&md), "{md} not in report");
    }
    for r in rows(&d.join("resonances.csv")) {
        assert!(report.contains(&format!(
            "| {} | {} | {} | {} | {} |",
            r[1], r[2], r[3], r[4], r[5]
        )));
    }
    // and the summary is the max/min CSV reduced: max reduction and mean max RMS per set
    // (maxmin.csv: gear_set, omega_nd, input_rpm, mesh_hz, rms_max_nd, rms_min_nd,
    // rms_mean_nd, reduction_percent, optimal_count, no_effect, phase_effect_percent: the
    // reduction on one response where several were found)
    let mm = rows(&d.join("maxmin.csv"));
    for r in rows(&d.join("summary.csv")) {
        let set: Vec<&Vec<String>> = mm.iter().filter(|m| m[0] == r[0]).collect();
        let red = set
            .iter()
            .map(|m| m[10].parse::<f64>().unwrap())
            .fold(0.0, f64::max);
        assert_eq!(format!("{red:.1}"), r[5]);
        let mean_max = set
            .iter()
            .map(|m| m[4].parse::<f64>().unwrap())
            .sum::<f64>()
            / set.len() as f64;
        assert_eq!(format!("{mean_max:.5}"), r[7]);
    }
}

/// The report's table of folds of the phi = 0 branch says what `gearphase branch` finds over
/// the same Omega range (ratio1 folds at Omega 1.6916 between 1.6 and 1.8), and the branch
/// figure of each set is a PNG that decodes.
#[test]
fn compare_reports_the_folds_of_the_phi_0_branch_and_draws_it() {
    let d = dir("compare-branch");
    let mut args = vec![
        "compare",
        "--preset",
        "ratio1",
        "--omega",
        "1.6:1.8:3",
        "--phase",
        "full:3",
        "--out",
        d.to_str().unwrap(),
    ];
    args.extend(SHORT);
    let o = gearphase(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut args = vec![
        "branch",
        "--preset",
        "ratio1",
        "--omega",
        "1.6:1.8",
        "--phase",
        "0",
        "--no-switch",
        "--json",
    ];
    args.extend(SHORT);
    let o = gearphase(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // the branch from the start and those restarted from marching where one stops short
    let restarted = v["restarted"].as_array().unwrap();
    let branches: Vec<&serde_json::Value> = std::iter::once(&v).chain(restarted).collect();
    let folds: Vec<String> = branches
        .iter()
        .flat_map(|b| b["bifurcations"].as_array().unwrap())
        .filter(|b| b["kind"] == "fold")
        .map(|b| format!("{:.4}", b["omega"].as_f64().unwrap()))
        .collect();
    assert!(!folds.is_empty(), "no fold in 1.6-1.8: {v}");
    let points: usize = branches
        .iter()
        .map(|b| b["points"].as_array().unwrap().len())
        .sum();
    let ends: Vec<String> = branches
        .iter()
        .map(|b| {
            let end = b["end"].as_str().unwrap().to_string();
            match b["restarted_at"].as_f64() {
                Some(q) => format!("restarted from marching at {q:.4}: {end}"),
                None => end,
            }
        })
        .collect();
    let report = std::fs::read_to_string(d.join("report.md")).unwrap();
    let row = format!(
        "| ratio1 | 1.6-1.8 | {points} | {} | {} |",
        ends.join("; "),
        folds.join(", ")
    );
    assert!(
        report.contains("folds of the phi = 0 branch: Omega"),
        "{report}"
    );
    assert!(report.contains(&row), "{row} not in {report}");
    if cfg!(feature = "plot") {
        assert!(report.contains("](branch_ratio1.png)"), "{report}");
        let file = std::fs::File::open(d.join("branch_ratio1.png")).unwrap();
        let mut reader = png::Decoder::new(file).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert!(info.width >= 400 && info.height >= 300, "{info:?}");
        // more than a blank canvas: curve, marks and legend colours
        let px = info.color_type.samples();
        let mut colours: Vec<&[u8]> = buf[..info.buffer_size()].chunks(px).collect();
        colours.sort();
        colours.dedup();
        assert!(colours.len() > 10, "{} colours", colours.len());
    }
    no_temporaries(&d);
}

#[test]
fn spectrum_and_response_write_csv_and_plots() {
    let d = dir("spectrum");
    let mut args = vec![
        "spectrum",
        "--omega",
        "0.8",
        "--phase",
        "0",
        "--phase",
        "0.25",
        "--out",
        d.to_str().unwrap(),
    ];
    args.extend(SHORT);
    let o = gearphase(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(d.join("spectrum.csv")).unwrap();
    let data = || text.lines().filter(|l| !l.starts_with('#'));
    assert!(
        data()
            .next()
            .unwrap()
            .starts_with("omega_nd,input_rpm,mesh_hz,phi_cycles,order_stage1_mesh,")
    );
    assert!(text.lines().count() > 100);
    let mut args = vec![
        "response",
        "--omega",
        "0.8",
        "--cycles",
        "5",
        "--out",
        d.to_str().unwrap(),
    ];
    args.extend(SHORT);
    let o = gearphase(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(d.join("response.csv")).unwrap();
    assert_eq!(
        text.lines().filter(|l| !l.starts_with('#')).count(),
        1 + 5 * 64
    );
    if cfg!(feature = "plot") {
        for f in [
            "spectrum_u1_dot.png",
            "spectrum_u3_dot.svg",
            "response_u1_dot.png",
            "response_u3_dot.svg",
        ] {
            assert!(d.join(f).exists(), "{f} missing");
        }
    }
}

#[test]
fn interrupted_compare_leaves_only_complete_files_and_resume_completes_it_identically() {
    let d = dir("compare-int");
    let full = dir("compare-full");
    let grid = [
        "compare",
        "--preset",
        "ratio1",
        "--preset",
        "ratio3",
        "--omega",
        "0.3:1.5:30",
        "--phase",
        "full:8",
    ];
    // interrupted, held after 40 of ratio1's 240 rows
    let mut cmd = Command::new(BIN);
    cmd.args(grid).args(["--out", d.to_str().unwrap()]);
    let out = interrupt_after(cmd, 40, &d.join("compare_ratio1.partial"));
    let e = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "finished before the interrupt: {e}");
    assert!(e.contains("interrupted"), "{e}");
    assert!(e.contains("--resume"), "{e}");
    assert!(!d.join("report.md").exists());
    no_temporaries(&d);
    // whatever was written is whole: every map CSV has all 30 x 8 rows
    for entry in std::fs::read_dir(&d).unwrap() {
        let p = entry.unwrap().path();
        if p.file_name().unwrap().to_string_lossy().starts_with("map_") {
            assert_eq!(rows(&p).len(), 240, "{p:?}");
        }
    }
    // the finished rows are kept in a journal, which a plain rerun does not overwrite
    assert!(d.join("compare_ratio1.partial").exists(), "{e}");
    let o = Command::new(BIN)
        .args(grid)
        .args(["--out", d.to_str().unwrap()])
        .output()
        .unwrap();
    assert_one_error(&o, "--resume");
    // a resume with another list of gear sets would mix two comparisons in one directory
    let mut other = grid;
    other[4] = "ratio2";
    let o = Command::new(BIN)
        .args(other)
        .args(["--out", d.to_str().unwrap(), "--resume"])
        .output()
        .unwrap();
    assert_one_error(&o, "gear sets ratio1, ratio3");
    // resume, and compare with an uninterrupted run
    let o = Command::new(BIN)
        .args(grid)
        .args(["--out", d.to_str().unwrap(), "--resume"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("resuming ratio1"), "{}", stderr(&o));
    let o = Command::new(BIN)
        .args(grid)
        .args(["--out", full.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "map_ratio1.csv",
        "map_ratio3.csv",
        "optimal_ratio1.csv",
        "optimal_ratio3.csv",
        "maxmin.csv",
        "summary.csv",
        "resonances.csv",
    ] {
        assert_eq!(
            std::fs::read_to_string(d.join(f)).unwrap(),
            std::fs::read_to_string(full.join(f)).unwrap(),
            "{f}"
        );
    }
    for entry in std::fs::read_dir(&d).unwrap() {
        let n = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            !n.ends_with(".partial"),
            "journal left after completion: {n}"
        );
    }
    no_temporaries(&d);
    // nothing to resume in a finished directory
    let o = Command::new(BIN)
        .args(grid)
        .args(["--out", d.to_str().unwrap(), "--resume"])
        .output()
        .unwrap();
    assert_one_error(&o, "nothing to resume");
}
