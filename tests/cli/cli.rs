//! The command line as a user runs it: JSON fields, CSV output, and every bad input.

use crate::cli_support::{gearphase, json, refused};

const QUICK: [&str; 4] = ["--transient-cycles", "60", "--record-cycles", "20"];

#[test]
fn theory_json_has_the_documented_fields() {
    let v = json(&["theory", "--preset", "ratio1", "--json"]);
    assert_eq!(v["teeth"], serde_json::json!([12, 24, 12, 24]));
    assert_eq!(v["gcd"], 12);
    assert_eq!(v["phase_range"], 0.5);
    assert_eq!(v["system_period_mesh_cycles"], 2);
    let eps = v["contact_ratio"].as_array().unwrap();
    assert!((eps[0].as_f64().unwrap() - 1.5111).abs() < 1e-4);
    for key in ["k_t", "k_mean"] {
        assert_eq!(v[key].as_array().unwrap().len(), 2);
        assert!(v[key][0].as_f64().unwrap() > 1e8);
    }
    assert!(v["omega_n"].as_f64().unwrap() > 1e4);
    let w: Vec<f64> = v["natural_frequencies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(w.len(), 3);
    assert!(w.windows(2).all(|p| p[0] <= p[1]));
    let r = &v["resonances"][0];
    for key in ["mode", "stage", "harmonic", "omega"] {
        assert!(!r[key].is_null(), "resonance lacks {key}");
    }
    let warnings = v["warnings"].as_array().unwrap();
    assert!(warnings.iter().any(|w| w["kind"] == "undercut"));
    let inter = warnings
        .iter()
        .find(|w| w["kind"] == "interference")
        .unwrap();
    assert!(inter["overshoot_mm"].as_f64().unwrap() > 0.4);
    assert!(inter["capped_contact_ratio"].as_f64().unwrap() < 1.5111);
    // --teeth gives the same as the preset
    let t = json(&["theory", "--teeth", "12,24,12,24", "--json"]);
    assert_eq!(t["phase_range"], v["phase_range"]);
}

#[test]
fn theory_text_is_readable() {
    let out = gearphase(&["theory", "--preset", "ratio2"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(text.contains("coprime"), "{text}");
    assert!(text.contains("0.040000"), "{text}");
    assert!(text.contains("25 stage-I"), "{text}");
}

#[test]
fn simulate_json_reports_rms_impact_periodicity_and_reduced_phase() {
    let mut args = vec![
        "simulate", "--preset", "ratio1", "--omega", "0.8", "--phase", "0.6", "--json",
    ];
    args.extend(QUICK);
    let v = json(&args);
    for key in ["rms_u1_dot", "rms_u3_dot", "phase_canonical"] {
        assert!(v[key].as_f64().unwrap().is_finite(), "{key}");
    }
    assert!((v["phase_canonical"].as_f64().unwrap() - 0.1).abs() < 1e-12);
    assert_eq!(v["phase_reduced"], true);
    assert!(v["periodic"].is_boolean());
    for i in v["impact"].as_array().unwrap() {
        assert!(["none", "single-sided", "double-sided"].contains(&i.as_str().unwrap()));
    }
    // the readable summary says the phase was reduced
    let mut args = vec!["simulate", "--omega", "0.8", "--phase", "0.6"];
    args.extend(QUICK);
    let text = String::from_utf8_lossy(&gearphase(&args).stdout).to_string();
    assert!(text.contains("reduced to its canonical value"), "{text}");
    assert!(text.contains("RMS u1'"), "{text}");
}

#[test]
fn simulate_csv_writes_the_steady_state_series() {
    let dir = std::env::temp_dir().join(format!("gearphase-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("series.csv");
    let p = path.to_str().unwrap();
    let mut args = vec![
        "simulate",
        "--omega",
        "1.1",
        "--csv",
        p,
        "--json",
        "--samples-per-cycle",
        "64",
    ];
    args.extend(QUICK);
    let v = json(&args);
    let text = std::fs::read_to_string(&path).unwrap();
    // the run record's `#` lines, then the header
    let mut lines = text.lines().skip_while(|l| l.starts_with('#'));
    assert_eq!(
        lines.next().unwrap(),
        "tau_nd,u1_nd,u1_dot_nd,u2_nd,u2_dot_nd,u3_nd,u3_dot_nd,k1_rel,k2_rel"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len() as u64, v["record_cycles"].as_u64().unwrap() * 64);
    assert!(
        rows.iter()
            .all(|r| r.len() == 9 && r.iter().all(|x| x.is_finite()))
    );
    // tau increases uniformly
    let dt = rows[1][0] - rows[0][0];
    assert!(
        rows.windows(2)
            .all(|w| ((w[1][0] - w[0][0]) - dt).abs() < 1e-9)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn phase_sweep_json_lists_phases_rms_and_optima() {
    let mut args = vec![
        "phase-sweep",
        "--preset",
        "ratio1",
        "--omega",
        "0.8",
        "--points",
        "9",
        "--json",
    ];
    args.extend(QUICK);
    let v = json(&args);
    let phase = v["phase"].as_array().unwrap();
    assert_eq!(phase.len(), 9);
    assert_eq!(phase[0], 0.0);
    assert!((phase[1].as_f64().unwrap() - 0.5 / 9.0).abs() < 1e-12);
    assert_eq!(v["rms_u1_dot"].as_array().unwrap().len(), 9);
    assert!(v["optimal_phases"].is_array());
    for p in v["optimal_phases"].as_array().unwrap() {
        assert!((0.0..0.5).contains(&p.as_f64().unwrap()));
    }
}

#[test]
fn bad_values_are_refused_with_the_parameter_named() {
    refused(&["simulate", "--teeth", "4,24,12,24"], "--teeth");
    refused(&["simulate", "--teeth", "12.5,24,12,24"], "whole number");
    refused(
        &["simulate", "--teeth", "12,24,12"],
        "even number of tooth counts",
    );
    refused(
        &["simulate", "--teeth", "12,24,12,24,12,24,12,24,12,24"],
        "at most 4 stages",
    );
    refused(&["simulate", "--teeth", "12, 24"], "without spaces");
    refused(&["simulate", "--backlash-mm", " 0.05"], "without spaces");
    refused(
        &["simulate", "--phase", "1000000000000000.3"],
        "loses its fraction",
    );
    refused(
        &["sweep", "--omega", "0.8", "--phase", "1e15"],
        "loses its fraction",
    );
    refused(&["simulate", "--phase", "0.1,0.2"], "takes one phase");
    refused(&["simulate", "--addendum-coeff", "0.3"], "contact ratio");
    refused(
        &["theory", "--teeth", "5,5,5,5", "--contact-ratio", "capped"],
        "contact ratio",
    );
    refused(&["simulate", "--zeta-m", "nan"], "zeta_m");
    refused(&["simulate", "--zeta-m", "-0.1"], "zeta_m");
    refused(&["simulate", "--torque", "0"], "torque");
    refused(&["simulate", "--module-mm", "-3"], "module_mm");
    refused(&["simulate", "--face-width-mm", "inf"], "face_width_mm");
    refused(&["simulate", "--backlash-mm", "0"], "backlash");
    refused(
        &["simulate", "--backlash-mm", "0.05,0.05,1"],
        "--backlash-mm",
    );
    refused(&["simulate", "--ks", "-1"], "shaft_stiffness");
    refused(&["simulate", "--kt", "1e8,x"], "--kt");
    refused(&["simulate", "--omega", "0"], "omega");
    refused(&["simulate", "--omega", "-1"], "omega");
    refused(&["simulate", "--omega", "nan"], "omega");
    refused(&["simulate", "--phase", "inf"], "phase");
    refused(
        &["simulate", "--preset", "ratio9"],
        "unknown preset 'ratio9'",
    );
    refused(&["simulate", "--record-cycles", "0"], "record_cycles");
    refused(&["simulate", "--initial-state", "1,2,3"], "--initial-state");
    refused(
        &["simulate", "--initial-state", "1e9,0,0,0,0,0"],
        "invalid initial state",
    );
    refused(
        &["phase-sweep", "--omega", "0.8", "--points", "2"],
        "points",
    );
    refused(&["simulate", "--stiffness", "magic"], "stiffness");
}

#[test]
fn malformed_toml_is_reported_with_file_and_line() {
    let dir = std::env::temp_dir().join(format!("gearphase-toml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "teeth = [12, 24, 12, 24]\nzeta_m = \"high\"\n").unwrap();
    let p = bad.to_str().unwrap();
    refused(&["theory", "--preset", p], "line 2");
    refused(&["theory", "--preset", p], "bad.toml");
    std::fs::write(&bad, "teeth = [12, 24, 12, 24]\nzeta = 0.1\n").unwrap();
    refused(&["theory", "--preset", p], "unknown field `zeta`");
    std::fs::write(&bad, "teeth = [12, 24, 12, 24]\ntorque_out_nm = -5.0\n").unwrap();
    refused(&["theory", "--preset", p], "torque_out_nm");
    refused(
        &[
            "theory",
            "--preset",
            dir.join("missing.toml").to_str().unwrap(),
        ],
        "missing.toml",
    );
    // a good file loads, and flags override it
    let good = dir.join("good.toml");
    std::fs::write(&good, "teeth = [17, 41, 19, 37]\n").unwrap();
    let v = json(&["theory", "--preset", good.to_str().unwrap(), "--json"]);
    assert_eq!(v["gcd"], 1);
    let v = json(&[
        "theory",
        "--preset",
        good.to_str().unwrap(),
        "--teeth",
        "12,24,12,24",
        "--json",
    ]);
    assert_eq!(v["gcd"], 12);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_shipped_preset_loads() {
    for p in ["ratio1", "ratio2", "ratio3", "defaults"] {
        let v = json(&["theory", "--preset", p, "--json"]);
        assert!(v["phase_range"].as_f64().unwrap() > 0.0, "{p}");
    }
    // the presets on disk are the ones compiled in
    let v = json(&[
        "theory",
        "--preset",
        concat!(env!("CARGO_MANIFEST_DIR"), "/assets/presets/ratio2.toml"),
        "--json",
    ]);
    assert_eq!(v["teeth"], serde_json::json!([12, 25, 13, 24]));
}

/// Small Omega with the RK engine: a step outside RK4's stability region is refused with the
/// steps it needs; a stable but coarse one runs with one warning on stderr.
#[test]
fn rk_steps_too_coarse_for_small_omega_are_refused_or_warned() {
    refused(
        &["simulate", "--engine", "rk", "--omega", "0.003"],
        "invalid steps_per_cycle = 512",
    );
    refused(
        &[
            "sweep",
            "--engine",
            "rk",
            "--omega",
            "0.002:0.8:3",
            "--phase",
            "0",
        ],
        "stability region",
    );
    let mut args = vec!["simulate", "--engine", "rk", "--omega", "0.01"];
    args.extend(QUICK);
    let out = gearphase(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert_eq!(
        err.matches("warning: at Omega = 0.01 a Runge-Kutta step")
            .count(),
        1,
        "{err}"
    );
    // the exact engine has no such limit, and RK at Omega 0.8 no warning
    let mut args = vec!["simulate", "--omega", "0.003"];
    args.extend(QUICK);
    assert!(gearphase(&args).status.success());
    let mut args = vec!["simulate", "--engine", "rk", "--omega", "0.8"];
    args.extend(QUICK);
    assert!(!String::from_utf8_lossy(&gearphase(&args).stderr).contains("Runge-Kutta step"));
}

/// A missing preset file is named once with the reason once (the I/O error's source is not
/// repeated after it).
#[test]
fn a_missing_preset_file_is_reported_once() {
    let path = std::env::temp_dir().join("gearphase-no-such-preset.toml");
    let out = gearphase(&["simulate", "--preset", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("gearphase-no-such-preset.toml"), "{err}");
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
}
