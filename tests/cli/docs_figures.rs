//! docs/paper-compare/ holds what `gearphase compare` writes: this reruns compare on a slice of
//! the default grid and holds the kept rows to it. When it fails, the engine's output has
//! moved; `sh docs/figures/make.sh` regenerates the files.

use crate::cli_support::assert_ok;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The slice: nine values of the default grid (0.1:2.5:121, step 0.02) around the main
/// resonance, where some phases settle on a periodic response and some do not. Each value is
/// the same f64 as on the full grid, and every point starts from the static equilibrium, so
/// the rows are the full run's rows.
const SLICE: &str = "0.6:0.76:9";
const SETS: [&str; 3] = ["ratio1", "ratio2", "ratio3"];
/// The staleness threshold: relative, with an absolute floor for values near zero.
const RELATIVE: f64 = 1e-6;
const FLOOR: f64 = 1e-12;

fn kept(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("docs/paper-compare")
        .join(file)
}

fn rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    // a result's run record (`#` lines) names the tool version: not compared
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split(',').map(str::to_string).collect());
    let header = lines.next().expect("a header");
    (header, lines.collect())
}

/// Whether two CSV fields agree: numbers (or `;`-separated lists of them) to the tolerance,
/// anything else exactly.
fn agree(kept: &str, fresh: &str) -> bool {
    let (a, b): (Vec<&str>, Vec<&str>) = (kept.split(';').collect(), fresh.split(';').collect());
    a.len() == b.len()
        && a.iter()
            .zip(&b)
            .all(|(x, y)| match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(x), Ok(y)) => (x - y).abs() <= FLOOR.max(RELATIVE * x.abs().max(y.abs())),
                _ => x == y,
            })
}

/// Every fresh row has a kept row with the same key columns, and every field agrees.
fn check(file: &str, fresh_dir: &Path, key_columns: usize, stale: &mut Vec<String>) {
    let (kept_header, kept_rows) = rows(&kept(file));
    let (fresh_header, fresh_rows) = rows(&fresh_dir.join(file));
    assert_eq!(kept_header, fresh_header, "{file}: columns changed");
    assert!(!fresh_rows.is_empty(), "{file}: compare wrote no rows");
    for fresh in &fresh_rows {
        let key = &fresh[..key_columns];
        let Some(kept) = kept_rows.iter().find(|k| &k[..key_columns] == key) else {
            stale.push(format!("{file}: no kept row for {}", key.join(",")));
            continue;
        };
        for ((name, k), f) in fresh_header.iter().zip(kept).zip(fresh) {
            if !agree(k, f) {
                stale.push(format!(
                    "{file} {}: {name} kept {k}, compare writes {f}",
                    key.join(",")
                ));
            }
        }
    }
}

#[test]
fn paper_compare_outputs_are_what_compare_writes() {
    let out = std::env::temp_dir().join(format!("gearphase-docs-figures-{}", std::process::id()));
    let _ = fs::remove_dir_all(&out);
    let mut args = vec!["compare"];
    for set in SETS {
        args.extend(["--preset", set]);
    }
    args.extend(["--omega", SLICE, "--out", out.to_str().unwrap()]);
    let run = Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args(&args)
        .output()
        .expect("the binary runs");
    assert_ok(&run);

    let mut stale = Vec::new();
    check("maxmin.csv", &out, 2, &mut stale);
    for set in SETS {
        check(&format!("optimal_{set}.csv"), &out, 1, &mut stale);
    }
    for table in ["phase_table.csv", "phase_table.md"] {
        let fresh = fs::read_to_string(out.join(table)).unwrap();
        if fs::read_to_string(kept(table)).unwrap() != fresh {
            stale.push(format!("{table} differs"));
        }
    }
    let _ = fs::remove_dir_all(&out);
    assert!(
        stale.is_empty(),
        "docs/paper-compare/ is stale; run `sh docs/figures/make.sh` and commit:\n{}",
        stale.join("\n")
    );
}
