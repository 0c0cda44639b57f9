//! A start that diverges is a verdict of its row (`diverged`, no RMS), not an error of the run:
//! the grid goes on, and an interrupted run with diverged rows resumes to the uninterrupted
//! result (issue 25).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

/// A start far from the static equilibrium (backlash units): unbounded at Omega 1.6 and
/// periodic at 0.8 and 1.2 (ratio1).
const FAR: &str = "10,10,10,0,0,0";

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearphase-diverged-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The data rows of a sweep CSV, split into fields.
fn rows(csv: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[2], "rms_u1_dot_nd");
    assert_eq!(header[11], "verdict");
    lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn a_diverged_start_is_its_rows_verdict_and_the_grid_goes_on() {
    let d = dir("grid");
    let csv = d.join("far.csv");
    let o = run(&[
        "sweep",
        "--omega",
        "0.8:1.6:3",
        "--phase",
        "0",
        "--initial-state",
        FAR,
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("1 diverged"), "{}", stderr(&o));
    let rows = rows(&csv);
    assert_eq!(rows.len(), 3);
    for r in &rows {
        // the same start solved on its own: the run refuses it exactly where the row says
        let alone = run(&[
            "simulate",
            "--omega",
            &r[0],
            "--initial-state",
            FAR,
            "--json",
        ]);
        if r[11] == "diverged" {
            assert_eq!(r[0], "1.6");
            assert!(!alone.status.success());
            assert!(stderr(&alone).contains("diverged"), "{}", stderr(&alone));
            // no RMS and no impact regime: empty cells, never NaN
            assert!(r[2..6].iter().all(String::is_empty), "{r:?}");
            assert_eq!(r[9], "false");
        } else {
            assert!(alone.status.success(), "{}", stderr(&alone));
            let v: serde_json::Value = serde_json::from_slice(&alone.stdout).unwrap();
            let rms: f64 = r[2].parse().unwrap();
            assert_eq!(rms, v["rms_u1_dot"].as_f64().unwrap(), "Omega {}", r[0]);
        }
    }
    // JSON: null, not NaN
    let o = run(&[
        "sweep",
        "--omega",
        "1.6",
        "--phase",
        "0",
        "--initial-state",
        FAR,
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let p = &v["points"][0];
    assert_eq!(p["verdict"], "diverged");
    assert!(p["rms_u1_dot"].is_null() && p["impact"][0].is_null(), "{p}");
    // continuation goes on past it from the last state it had (here none diverges)
    let o = run(&[
        "sweep",
        "--omega",
        "0.8:1.6:3",
        "--phase",
        "0",
        "--initial-state",
        FAR,
        "--continuation",
        "up",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// Stop `cmd` with SIGINT once its journal holds a row (the run holds after `solves`).
fn interrupt_after(mut cmd: Command, solves: usize, journal: &Path) -> Output {
    let mut child = cmd
        .env("GEARPHASE_HOLD_AFTER_SOLVES", solves.to_string())
        .stderr(Stdio::piped())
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

/// The case: two starts per point, some of which diverge near Omega 1.5.
#[test]
fn a_multistart_grid_with_diverged_starts_resumes_to_the_uninterrupted_result() {
    let d = dir("resume");
    let (full, cut) = (d.join("full.csv"), d.join("cut.csv"));
    let grid = [
        "sweep",
        "-q",
        "--omega",
        "0.3:1.8:40",
        "--phase",
        "0:0.4:3",
        "--initial-states",
        "2",
    ];
    let with = |out: &Path, extra: &[&str]| {
        let mut a: Vec<String> = grid.iter().map(|s| s.to_string()).collect();
        a.extend(["--csv".to_string(), out.to_str().unwrap().to_string()]);
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let o = Command::new(BIN).args(with(&full, &[])).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let all = rows(&full);
    let diverged: Vec<&Vec<String>> = all.iter().filter(|r| r[11] == "diverged").collect();
    assert!(!diverged.is_empty(), "the issue's grid has diverged starts");
    for r in &diverged {
        // Omega, phi and the start are in the row
        assert!(r[0].parse::<f64>().unwrap() > 1.0 && !r[1].is_empty() && !r[7].is_empty());
    }
    let journal = d.join("cut.csv.partial");
    let mut cmd = Command::new(BIN);
    cmd.args(with(&cut, &[]));
    let out = interrupt_after(cmd, 150, &journal);
    assert!(
        !out.status.success(),
        "the run finished before the interrupt"
    );
    let o = Command::new(BIN)
        .args(with(&cut, &["--resume"]))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&cut).unwrap(),
        std::fs::read_to_string(&full).unwrap()
    );
}
