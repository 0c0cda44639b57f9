//! `gearphase bench --quick --json` runs in seconds and reports both engines' figures (no
//! assertion on wall-clock time: only that the figures exist and the engines agree).

use std::process::Command;

#[test]
fn quick_bench_reports_both_engines() {
    let out = Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args(["bench", "--quick", "--json", "--presets", "ratio1"])
        .output()
        .expect("run gearphase bench");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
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
