//! A shot orbit's row says whether it is stable, with its largest Floquet multiplier: an
//! unstable orbit is not what marching reaches, so it is never the steady state unmarked
//! (issue 25: `sweep --omega 1.6 --phase 0.04 --steady shoot`, multiplier 1.18, march 0.1488).

use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

fn run(args: &[&str]) -> Output {
    let o = Command::new(BIN).args(args).output().unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// `(rms_u1_dot, stable, max_multiplier)` of the one row of `sweep --steady shoot`.
fn shot_row(omega: &str, phi: &str) -> (f64, bool, f64, String) {
    let o = run(&[
        "sweep", "--omega", omega, "--phase", phi, "--steady", "shoot", "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let p = &v["points"][0];
    assert_eq!(p["steady"], "shoot");
    (
        p["rms_u1_dot"].as_f64().unwrap(),
        p["stable"].as_bool().unwrap(),
        p["max_multiplier"].as_f64().unwrap(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// RMS of u1' marched from the static equilibrium over a long transient.
fn marched(omega: &str, phi: &str) -> f64 {
    let o = run(&[
        "simulate",
        "--omega",
        omega,
        "--phase",
        phi,
        "--steady",
        "march",
        "--transient-cycles",
        "3000",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    v["rms_u1_dot"].as_f64().unwrap()
}

#[test]
fn a_stable_shot_orbit_is_what_marching_reaches_and_an_unstable_one_is_marked() {
    // stable: the multiplier below 1 and the march settles onto the orbit
    let (rms, stable, mult, _) = shot_row("0.8", "0");
    assert!(stable && mult < 1.0, "{mult}");
    assert!((rms - marched("0.8", "0")).abs() < 1e-6 * rms, "{rms}");
    // unstable: the multiplier above 1, the march goes elsewhere, and the run says so
    let (rms, stable, mult, stderr) = shot_row("1.6", "0.04");
    assert!(!stable && mult > 1.0, "{mult}");
    let march = marched("1.6", "0.04");
    assert!(
        (rms - march).abs() > 0.1 * march,
        "shot {rms}, marched {march}"
    );
    assert!(stderr.contains("UNSTABLE: 1 of 1 rows"), "{stderr}");
    // a marched row has no multiplier
    let o = run(&[
        "sweep", "--omega", "0.8", "--phase", "0", "--steady", "march", "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["points"][0]["stable"].is_null() && v["points"][0]["max_multiplier"].is_null());
}
