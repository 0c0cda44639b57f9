//! `compare --tvms/--tvms-levels` (issue 17): every gear set's dynamics use the mode asked for,
//! the same numbers `simulate` gives with it, and a bad level count is refused by name.

use crate::cli_support::assert_ok;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearphase-tvms-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A one-Omega, three-phase compare of ratio1 with the energy method.
fn compare(dir: &Path, extra: &[&str]) -> Output {
    Command::new(BIN)
        .args(["compare", "--preset", "ratio1", "--stiffness", "energy"])
        .args(["--omega", "0.8:0.8:1", "--phase", "full:3"])
        .args(extra)
        .arg("--out")
        .arg(dir)
        .output()
        .unwrap()
}

/// RMS u1' and u3' of the map's row at phi = 0.
fn map_at_phase_zero(dir: &Path) -> [f64; 2] {
    let csv = std::fs::read_to_string(dir.join("map_ratio1.csv")).unwrap();
    let row: Vec<&str> = csv
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .find(|l| l.split(',').nth(1) == Some("0"))
        .expect("a row at phi 0")
        .split(',')
        .collect();
    [row[2].parse().unwrap(), row[3].parse().unwrap()]
}

fn simulate(extra: &[&str]) -> [f64; 2] {
    let out = Command::new(BIN)
        .args(["simulate", "--preset", "ratio1", "--stiffness", "energy"])
        .args(["--omega", "0.8", "--phase", "0", "--json"])
        .args(extra)
        .output()
        .unwrap();
    assert_ok(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    ["rms_u1_dot", "rms_u3_dot"].map(|k| v[k].as_f64().unwrap())
}

#[test]
fn compare_takes_tvms_and_its_levels_for_every_set() {
    let curve = ["--tvms", "curve", "--tvms-levels", "8"];
    let (dc, dr) = (scratch("curve"), scratch("rect"));
    let out = compare(&dc, &curve);
    assert_ok(&out);
    let out = compare(&dr, &["--tvms", "rect"]);
    assert_ok(&out);
    // the map's point is simulate's at the same mode, bit for bit (one engine)
    assert_eq!(map_at_phase_zero(&dc), simulate(&curve));
    assert_eq!(map_at_phase_zero(&dr), simulate(&[]));
    // and the curve's staircase is another system than the wave
    let (c, r) = (map_at_phase_zero(&dc), map_at_phase_zero(&dr));
    assert!((c[0] - r[0]).abs() > 1e-3, "curve {c:?} vs rect {r:?}");
    for d in [dc, dr] {
        std::fs::remove_dir_all(d).unwrap();
    }
}

#[test]
fn compare_refuses_a_staircase_level_count_out_of_range() {
    let dir = scratch("bad");
    let out = compare(&dir, &["--tvms", "curve", "--tvms-levels", "1"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("tvms_levels") && err.contains("2 to 64"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}
