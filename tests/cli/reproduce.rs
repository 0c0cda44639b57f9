//! A result reproduces itself: the gear set and solver settings a JSON or CSV result records
//! (its run record, docs/units.md) fed back through `--preset` give the same numbers to the bit.

use crate::cli_support::{gearphase, json};

/// A gear set far from the defaults in every key a user is likely to set.
const OWN: [&str; 14] = [
    "--teeth",
    "19,48,17,53",
    "--module-mm",
    "3.2",
    "--face-width-mm",
    "16",
    "--torque",
    "250",
    "--zeta-m",
    "0.07",
    "--backlash-mm",
    "0.04,0.06",
    "--te-amplitude-mm",
    "0.003",
];

/// Settings other than the defaults, recorded in the result.
const SETTINGS: [&str; 4] = ["--transient-cycles", "120", "--record-cycles", "48"];

/// Write `text` to a fresh file `name` in the temporary directory.
fn file(name: &str, text: &[u8]) -> std::path::PathBuf {
    let path = std::env::temp_dir().join(format!("gearphase-repro-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

/// The run record names the tool, the settings given and the whole gear set.
fn assert_recorded(v: &serde_json::Value) {
    let run = &v["run"];
    assert!(run["tool"].as_str().unwrap().starts_with("gearphase "));
    assert_eq!(run["settings"]["transient_cycles"], 120);
    assert_eq!(run["settings"]["record_cycles"], 48);
    assert!(run["settings"]["steady"].is_string());
    let toml = run["preset_toml"].as_str().unwrap();
    for key in [
        "teeth = [19, 48, 17, 53]",
        "module_mm = 3.2",
        "face_width_mm = 16.0",
        "torque_out_nm = 250.0",
        "zeta_m = 0.07",
        "backlash_mm = [0.04, 0.06]",
        "youngs_modulus_pa",
    ] {
        assert!(toml.contains(key), "{key} missing from\n{toml}");
    }
}

/// The JSON of `command` on [`OWN`], and again on its own JSON fed back as the preset; both
/// with [`SETTINGS`].
fn twice(command: &[&str], name: &str) -> (serde_json::Value, serde_json::Value) {
    let run = |preset: &[&str]| json(&[command, preset, &SETTINGS].concat());
    let first = run(&OWN);
    assert_recorded(&first);
    let saved = file(name, first.to_string().as_bytes());
    let again = run(&["--preset", saved.to_str().unwrap()]);
    assert_eq!(first["run"], again["run"]);
    let _ = std::fs::remove_file(saved);
    (first, again)
}

/// The values of `keys` are the same in both (serde_json writes f64 in shortest round-trip
/// form: equal text is equal bits).
fn assert_same_bits(first: &serde_json::Value, again: &serde_json::Value, keys: &[&str]) {
    for key in keys {
        assert!(!first[key].is_null(), "{key}");
        assert_eq!(first[key].to_string(), again[key].to_string(), "{key}");
    }
}

#[test]
fn a_simulate_json_fed_back_as_a_preset_gives_the_same_bits() {
    let command = ["simulate", "--rpm", "3000", "--phase", "0.01", "--json"];
    let (first, again) = twice(&command, "simulate.json");
    let keys = [
        "omega",
        "input_rpm",
        "rms_u1_dot",
        "rms_u3_dot",
        "rms_u1_dot_m_per_s",
        "poincare_mismatch",
    ];
    assert_same_bits(&first, &again, &keys);
}

#[test]
fn a_phase_sweep_json_fed_back_as_a_preset_gives_the_same_bits() {
    let command = ["phase-sweep", "--omega", "1.2", "--points", "6", "--json"];
    let (first, again) = twice(&command, "phase-sweep.json");
    // the geometry warnings are listed as in simulate's JSON
    assert!(first["warnings"].is_array());
    let keys = ["phase", "rms_u1_dot", "rms_u3_dot", "mesh_hz", "input_rpm"];
    assert_same_bits(&first, &again, &keys);
    assert_eq!(first["rms_u1_dot"].as_array().unwrap().len(), 6);
}

#[test]
fn a_sweep_csv_fed_back_as_a_preset_gives_the_same_rows() {
    let dir = std::env::temp_dir();
    let csv = |name: &str| dir.join(format!("gearphase-repro-{}-{name}", std::process::id()));
    let (a, b) = (csv("a.csv"), csv("b.csv"));
    let run = |preset: &[&str], out: &std::path::Path| {
        let mut args: Vec<&str> = vec!["sweep", "--rpm", "2500:3500:2", "--phase", "0", "--csv"];
        args.push(out.to_str().unwrap());
        args.extend(preset);
        args.extend(SETTINGS);
        let o = gearphase(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out).unwrap()
    };
    let first = run(&OWN, &a);
    assert!(first.starts_with("# gearphase "), "{first}");
    let again = run(&["--preset", a.to_str().unwrap()], &b);
    let data = |t: &str| -> Vec<String> {
        t.lines()
            .filter(|l| !l.starts_with('#'))
            .map(str::to_string)
            .collect()
    };
    assert_eq!(data(&first), data(&again));
    assert_eq!(data(&first).len(), 3);
    let _ = (std::fs::remove_file(a), std::fs::remove_file(b));
}

#[test]
fn a_file_without_a_run_record_is_refused_as_a_preset() {
    let saved = file("plain.json", b"{\"rms\": 1}");
    let o = gearphase(&["simulate", "--preset", saved.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("holds no gear set"), "{err}");
    let _ = std::fs::remove_file(saved);
}
