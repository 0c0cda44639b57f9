//! Running the `gearphase` binary in the command-line tests (the cli and end-to-end groups).

#![allow(dead_code)]

use std::process::{Command, Output};

/// The binary's output for `args`.
pub fn gearphase(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args(args)
        .output()
        .expect("binary runs")
}

/// Runs `args`, expects failure with a message naming `needle`, no panic and no output on
/// stdout (a refusal is one error on stderr).
pub fn refused(args: &[&str], needle: &str) {
    let out = gearphase(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} should fail");
    assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    assert!(
        err.contains(needle),
        "{args:?}: message does not name '{needle}': {err}"
    );
    assert!(
        out.stdout.is_empty(),
        "{args:?} printed output: {}",
        String::from_utf8_lossy(&out.stdout)
    );
}

/// Assert that a run succeeded, showing its stderr otherwise.
pub fn assert_ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The JSON `args` print, asserting that the run succeeded (its stderr otherwise).
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = gearphase(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}
