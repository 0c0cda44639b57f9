//! Per-stage and per-shaft options on the command line (issue 26): one value for all or a
//! list, lists of the wrong length refused by name, and `theory`'s per-stage lines aligned for
//! any number of stages.

use crate::cli_support::{gearphase, json};

fn refused(args: &[&str], needles: &[&str]) {
    let out = gearphase(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    for needle in needles {
        assert!(err.contains(needle), "{args:?}: no '{needle}' in: {err}");
    }
}

/// Each shaft's stiffness in `theory --json` is `G pi d^4 / (32 L)` of its own diameter and
/// length (G = 206 GPa / 2.6): 1.99129e5 and 6.07692e5 N m/rad for 40 x 100 mm and 50 x 80 mm.
#[test]
fn shaft_lists_give_each_shaft_its_own_stiffness() {
    let v = json(&[
        "theory",
        "--preset",
        "reducer3",
        "--shaft-diameter-mm",
        "40,50",
        "--shaft-length-mm",
        "100,80",
        "--json",
    ]);
    let shafts = v["shafts"].as_array().unwrap();
    let k: Vec<f64> = shafts
        .iter()
        .map(|s| s["k_shaft"].as_f64().unwrap())
        .collect();
    let pi = std::f64::consts::PI;
    let g = 206e9 / 2.6;
    let hand = [
        g * pi * 0.04f64.powi(4) / (32.0 * 0.1),
        g * pi * 0.05f64.powi(4) / (32.0 * 0.08),
    ];
    assert!((hand[0] - 1.99129e5).abs() < 1.0 && (hand[1] - 6.07692e5).abs() < 1.0);
    for (a, b) in k.iter().zip(hand) {
        assert!((a - b).abs() <= 1e-12 * b, "{a} vs {b}");
    }
    // one value for every shaft
    let v = json(&["theory", "--preset", "reducer4", "--ks", "3e5", "--json"]);
    let all: Vec<f64> = v["shafts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["k_shaft"].as_f64().unwrap())
        .collect();
    assert_eq!(all, [3e5; 3]);
}

#[test]
fn lists_of_the_wrong_length_are_refused_naming_the_option_and_count() {
    refused(
        &["theory", "--preset", "reducer3", "--zeta-m", "0.05,0.04"],
        &["--zeta-m", "three values", "stage III"],
    );
    refused(
        &[
            "theory",
            "--preset",
            "reducer3",
            "--zeta-s",
            "0.02,0.02,0.03",
        ],
        &["--zeta-s", "two values", "shaft 2"],
    );
    refused(
        &["theory", "--preset", "single", "--ks", "1e5,2e5"],
        &["--ks", "no intermediate shaft"],
    );
    refused(
        &[
            "theory",
            "--preset",
            "reducer4",
            "--shaft-length-mm",
            "100,-5,100",
        ],
        &["shaft_length_mm (shaft 2)"],
    );
    refused(&["theory", "--zeta-m", "nan"], &["zeta_m"]);
}

/// `theory`'s stage lines start their columns at the same place for every stage, I to IV.
#[test]
fn theory_stage_lines_are_aligned_for_four_stages() {
    let out = gearphase(&["theory", "--preset", "reducer4"]);
    let text = String::from_utf8_lossy(&out.stdout);
    for column in ["contact ratio", "N = 1 at Omega"] {
        let at: Vec<usize> = text
            .lines()
            .filter(|l| l.trim_start().starts_with("stage ") && l.contains(column))
            .map(|l| l.find(column).unwrap())
            .collect();
        assert_eq!(at.len(), 4, "{column}: {text}");
        assert!(at.iter().all(|&c| c == at[0]), "{column} at {at:?}: {text}");
    }
}

/// A three-stage sweep's phase options: one axis per shaft, a slice's other phases single
/// values, `--phase-axis` only for three or more stages, and no continuation yet.
#[test]
fn three_stage_sweep_phase_options_are_refused_by_name() {
    let base = ["sweep", "--preset", "reducer3", "--omega", "0.8", "-q"];
    fn with<'a>(base: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
        [base, extra].concat()
    }
    refused(&with(&base, &["--phase", "0,0,0"]), &["--phase", "got 3"]);
    refused(
        &with(&base, &["--phase-axis", "2", "--phase", "full:5,full:5"]),
        &["--phase-axis 2", "0,full:21"],
    );
    refused(
        &with(&base, &["--phase-axis", "3"]),
        &["--phase-axis 3", "shafts 1 to 2"],
    );
    refused(&with(&base, &["--continuation", "up"]), &["--continuation"]);
    refused(
        &["sweep", "--preset", "ratio1", "--phase-axis", "1"],
        &["--phase-axis", "three or more stages"],
    );
}
