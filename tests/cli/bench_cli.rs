//! `gearphase bench --quick --json` runs in seconds and reports both engines' figures and the
//! shooting rows (no assertion on wall-clock time: only that the figures exist and the engines
//! agree).

use crate::cli_support::assert_ok;

use std::process::Command;

#[test]
fn quick_bench_reports_both_engines() {
    let out = Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args(["bench", "--quick", "--json", "--presets", "ratio1"])
        .output()
        .expect("run gearphase bench");
    assert_ok(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let preset = &v["presets"][0];
    assert_eq!(preset["preset"], "ratio1");
    let timings = preset["timings"].as_array().unwrap();
    assert_eq!(timings.len(), 5);
    for t in timings {
        for key in [
            "rk_seconds",
            "exact_seconds",
            "speedup",
            "exact_cycles_per_second_per_core",
        ] {
            assert!(t[key].as_f64().unwrap() > 0.0, "{key} in {t}");
        }
    }
    // the single steady state agrees between the engines to RK's accuracy at its step
    assert!(timings[1]["max_rms_rel_diff"].as_f64().unwrap() < 1e-4);
    assert!(
        preset["exact_events"]["crossings_per_cycle"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    shooting_rows_have_finite_figures(&v["shooting"]);
    auto_map_row_counts_every_cell(&v["auto_maps"]);
    // the quick design search: its 13 sets, all evaluated
    assert_eq!(v["design"]["sets"], 13, "{}", v["design"]);
    assert!(v["design"]["sets_per_second"].as_f64().unwrap() > 0.0);
}

/// The auto map row: one per preset, its cells all counted, shot or marched; the quick map
/// is not the target's, so it is not judged.
fn auto_map_row_counts_every_cell(rows: &serde_json::Value) {
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 1);
    let t = &rows[0];
    assert_eq!(t["points"], 52, "{t}");
    let shot = t["shot"].as_u64().unwrap();
    let same = t["same_as_march"].as_u64().unwrap();
    assert!(shot > 0 && shot <= 52 && same <= 52, "{t}");
    for key in ["auto_seconds", "march_seconds", "speedup", "target_seconds"] {
        let x = t[key].as_f64().unwrap_or(f64::NAN);
        assert!(x.is_finite() && x > 0.0, "{key} in {t}");
    }
    assert!(t["met"].is_null(), "{t}");
}

/// The shooting rows: two steady states and one branch, every figure finite (no timing
/// targets asserted: the machine's load decides those).
fn shooting_rows_have_finite_figures(s: &serde_json::Value) {
    let finite = |v: &serde_json::Value, key: &str| {
        let x = v[key].as_f64().unwrap_or(f64::NAN);
        assert!(x.is_finite() && x >= 0.0, "{key} in {v}");
        x
    };
    let states = s["steady_states"].as_array().unwrap();
    assert_eq!(states.len(), 2);
    for t in states {
        for key in [
            "shoot_seconds",
            "marching_seconds",
            "speedup",
            "target_shoot_seconds",
            "target_speedup",
            "max_rms_rel_diff",
        ] {
            finite(t, key);
        }
        assert!(t["met"].is_boolean(), "{t}");
    }
    let b = &s["branch"];
    for key in [
        "seconds",
        "cpu_seconds",
        "target_seconds",
        "max_rms_rel_diff",
    ] {
        finite(b, key);
    }
    assert!(b["points"].as_u64().unwrap() > 10, "{b}");
    assert!(b["compared"].as_u64().unwrap() > 0, "{b}");
    assert!(b["met"].is_boolean() && b["rms_agrees"].is_boolean(), "{b}");
    assert!(b["folds_omega"].as_array().is_some(), "{b}");
}

#[test]
fn engine_flag_rejects_unknown_engines() {
    let out = Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args(["simulate", "--engine", "euler"])
        .output()
        .expect("run gearphase");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("allowed: exact, rk"), "{err}");
}
