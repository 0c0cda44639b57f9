//! `gearphase phase-map` and the n-stage inputs and theory, as a user runs them.

use crate::cli_support::{json, refused};

const QUICK: [&str; 4] = ["--transient-cycles", "60", "--record-cycles", "20"];

/// For two stages the torus is the phasing circle: the map is the phase sweep's curve (the same
/// solves) and its optimal sets are the sweep's optimal phases (a separate implementation of
/// the rule, src/measure/optimal.rs).
#[test]
fn a_two_stage_map_is_the_phase_sweeps_curve_and_optimal_phases() {
    let base = [
        "--preset", "ratio1", "--omega", "0.8", "--points", "21", "--json",
    ];
    let map = json(&[&["phase-map"][..], &base, &QUICK].concat());
    let sweep = json(&[&["phase-sweep"][..], &base, &QUICK].concat());
    assert_eq!(map["rms_u1_dot"], sweep["rms_u1_dot"]);
    let phases: Vec<f64> = map["phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p[0].as_f64().unwrap())
        .collect();
    let swept: Vec<f64> = sweep["phase"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_f64().unwrap())
        .collect();
    assert_eq!(phases, swept);
    let opt = map["optimal"].as_array().unwrap();
    let want = sweep["optimal"].as_array().unwrap();
    assert_eq!(opt.len(), want.len());
    for o in opt {
        let p = o["phase"][0].as_f64().unwrap();
        assert!(
            want.iter()
                .any(|w| (w["phase"].as_f64().unwrap() - p).abs() < 1e-12
                    && (w["depth"].as_f64().unwrap() - o["depth"].as_f64().unwrap()).abs() < 1e-12),
            "{o} not among {want:?}"
        );
    }
    assert_eq!(map["no_effect"], sweep["no_effect"]);
}

/// The theory of three stages by hand: 18/54/16/48/15/45 has r_2 = 16/54 = 8/27 and
/// r_3 = 8/27 x 15/48 = 5/54, a group of order lcm(27, 54) = 54, box sides 1/27 and
/// 1/(54 / gcd(54, 27)) = 1/2, a period of 54, 16 and 5 cycles of stages I, II, III; the
/// shafts' gcds are gcd(54, 16) = 2 and gcd(48, 15) = 3.
#[test]
fn three_stage_theory_names_every_shaft_and_the_torus() {
    let t = json(&["theory", "--teeth", "18,54,16,48,15,45", "--json"]);
    let torus = &t["phasing"]["torus"];
    assert_eq!(torus["group_order"], 54);
    assert_eq!(
        torus["system_period_mesh_cycles"],
        serde_json::json!([54, 16, 5])
    );
    let sides = torus["fundamental_sides"].as_array().unwrap();
    assert!((sides[0].as_f64().unwrap() - 1.0 / 27.0).abs() < 1e-15);
    assert_eq!(sides[1], 0.5);
    let shafts = t["phasing"]["shafts"].as_array().unwrap();
    assert_eq!(
        (shafts[0]["gcd"].clone(), shafts[1]["gcd"].clone()),
        (2.into(), 3.into())
    );
    assert_eq!(t["shafts"].as_array().unwrap().len(), 2);
    // a single pair: no shaft, no phase
    let t = json(&["theory", "--teeth", "21,37", "--json"]);
    assert!(t["phasing"]["shafts"].as_array().unwrap().is_empty());
    assert!(t.get("k_shaft").is_none());
}

#[test]
fn n_stage_inputs_are_refused_by_name() {
    refused(
        &["theory", "--teeth", "12,24,12,24,12"],
        "even number of tooth counts",
    );
    refused(
        &["theory", "--teeth", "12,24,12,24,12,24,12,24,12,24"],
        "at most 4 stages",
    );
    refused(
        &["simulate", "--preset", "reducer3", "--phase", "0.1"],
        "takes two phases PHI2,PHI3",
    );
    refused(
        &["simulate", "--preset", "single", "--phase", "0.1"],
        "single gear pair has no phase",
    );
    refused(
        &[
            "simulate",
            "--preset",
            "reducer3",
            "--backlash-mm",
            "0.05,0.04",
        ],
        "--backlash-mm",
    );
    refused(
        &["phase-map", "--preset", "single", "--omega", "0.8"],
        "no phase to map",
    );
    refused(
        &["phase-map", "--omega", "0.8", "--points", "2"],
        "3 or more points",
    );
    refused(
        &["phase-map", "--omega", "0.8", "--plot", "map.txt"],
        ".png or .svg",
    );
    refused(
        &[
            "phase-map",
            "--preset",
            "reducer4",
            "--omega",
            "0.8",
            "--plot",
            "m.svg",
        ],
        "has no plot",
    );
    refused(&["phase-map", "--preset", "ratio1"], "give the speed");
}

/// SIGINT ends `phase-sweep` and `phase-map` through the graceful cancel: exit 130 with
/// "interrupted", and their outputs complete or absent, never partial (no temporary left).
#[cfg(unix)]
#[test]
fn a_signal_ends_the_phase_commands_with_no_partial_output() {
    use std::process::{Command, Stdio};
    let dir = std::env::temp_dir().join(format!("gearphase-phase-sig-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, plot) = (dir.join("curve.csv"), dir.join("map.svg"));
    let runs: [Vec<&str>; 2] = [
        vec![
            "phase-sweep",
            "--omega",
            "0.8",
            "--points",
            "20000",
            "--csv",
            csv.to_str().unwrap(),
        ],
        vec![
            "phase-map",
            "--preset",
            "ratio1",
            "--omega",
            "0.8",
            "--points",
            "20000",
            "--plot",
            plot.to_str().unwrap(),
        ],
    ];
    for args in runs {
        let child = Command::new(env!("CARGO_BIN_EXE_gearphase"))
            .args(&args)
            .args(["--force"])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(700));
        let _ = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status();
        let out = child.wait_with_output().unwrap();
        let e = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "{args:?}: {e}");
        assert!(e.contains("interrupted"), "{args:?}: {e}");
        let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert!(left.is_empty(), "{args:?} left {left:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
