//! The real binary end to end: the dashboard in a detached tmux session (tests/end_to_end/e2e_tmux.sh),
//! and the refusal to draw without a terminal.
#![cfg(feature = "tui")]

use std::io::Write;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

#[test]
#[ignore = "slow end to end: the dashboard in tmux; run with --include-ignored (.ci/run)"]
fn dashboard_in_tmux_presets_omega_help_export_quit_signals_and_esc() {
    let Some(text) = run_script("e2e_tmux.sh") else {
        return;
    };
    assert!(
        text.contains("run 1 (keys, help, export, quit): ok"),
        "{text}"
    );
    assert!(text.contains("run 2 (SIGTERM): ok"), "{text}");
    assert!(
        text.contains("run 3 (slow Omega, back and again, q): ok")
            || text.contains("run 3 (slow Omega refused in place): ok"),
        "{text}"
    );
    assert!(text.contains("run 4 (Omega 1e-7"), "{text}");
    assert!(
        text.contains("run 5 (SIGHUP at a slow Omega): ok"),
        "{text}"
    );
    assert!(
        text.contains("run 6 (80x24: Esc never quits, q asks, q quits): ok"),
        "{text}"
    );
    assert!(
        text.contains(
            "run 7 (design view at 120x40 and 80x24: list, open at best phase, back): ok"
        ),
        "{text}"
    );
}

/// Run `tests/SCRIPT` on the binary and return its output once it passed; `None` (a visible
/// skip) without tmux.
fn run_script(script: &str) -> Option<String> {
    if Command::new("tmux").arg("-V").output().is_err() {
        skip_without_tmux();
        return None;
    }
    let path = format!("{}/tests/end_to_end/{script}", env!("CARGO_MANIFEST_DIR"));
    let out = Command::new("bash")
        .arg(path)
        .arg(BIN)
        .output()
        .expect("run bash");
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{script} failed:\n{text}");
    Some(text)
}

/// Without tmux the end-to-end test cannot run. Say so where the test output shows it (libtest
/// captures `eprintln!` of a passing test, not a write to the stderr handle), and fail when `CI`
/// is set, since CI installs tmux (`.ci/run`) and a skipped check there is a missing check.
fn skip_without_tmux() {
    let msg = "skipped: tmux not installed (apt-get install tmux); \
               the end-to-end dashboard test did not run";
    let ci = std::env::var("CI").is_ok_and(|v| !matches!(v.as_str(), "" | "0" | "false"));
    assert!(!ci, "{msg}, and CI is set: CI must run it");
    let _ = writeln!(std::io::stderr(), "{msg}");
}

#[test]
fn without_a_terminal_it_says_so_and_exits_non_zero() {
    for args in [&[][..], &["tui", "--preset", "ratio2"][..]] {
        let out = Command::new(BIN)
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .output()
            .expect("run gearphase");
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("needs a terminal"), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "nothing drawn on stdout");
    }
}

#[test]
fn bad_start_values_are_refused_before_drawing() {
    let out = Command::new(BIN)
        .args(["tui", "--zeta-m", "1.5"])
        .stdin(Stdio::null())
        .output()
        .expect("run gearphase");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("zeta_m"));
}

/// The dashboard at 80x24 without colour (NO_COLOR, then TERM=dumb): help pages fit and page,
/// legends carry glyphs, no colour codes reach the screen (tests/end_to_end/e2e_tmux_mono.sh).
#[test]
#[ignore = "slow end to end: the dashboard in tmux; run with --include-ignored (.ci/run)"]
fn dashboard_in_tmux_at_80x24_without_colour() {
    let Some(text) = run_script("e2e_tmux_mono.sh") else {
        return;
    };
    assert!(text.contains("mono run (NO_COLOR=1"), "{text}");
    assert!(text.contains("mono run (TERM=dumb): ok"), "{text}");
    assert!(
        text.contains("mono design run (NO_COLOR=1, 80x24): ok"),
        "{text}"
    );
}

/// The long-period set's phase sweep and map are refused by the cost model in their panes,
/// with the figures, and never computed (tests/end_to_end/e2e_tmux_budget.sh).
#[test]
fn dashboard_in_tmux_refuses_a_map_over_the_memory_budget() {
    let Some(text) = run_script("e2e_tmux_budget.sh") else {
        return;
    };
    assert!(text.contains("budget run (120x40"), "{text}");
    assert!(text.contains("budget run (80x24, NO_COLOR=1"), "{text}");
}

/// A three-stage reducer and a single pair at 80x24 and 120x40, in colour and without: rows
/// per stage and shaft, every stage's wave, the phase map (or the engines' refusal), no phase
/// parts for the single pair (tests/end_to_end/e2e_tmux_nstage.sh).
#[test]
#[ignore = "slow end to end: the dashboard in tmux; run with --include-ignored (.ci/run)"]
fn dashboard_in_tmux_for_three_stages_and_a_single_pair() {
    let Some(text) = run_script("e2e_tmux_nstage.sh") else {
        return;
    };
    for run in ["reducer3 run", "single run"] {
        for size in ["80x24", "120x40"] {
            for env in [
                "TERM=xterm-256color): ok",
                "NO_COLOR=1 TERM=xterm-256color): ok",
            ] {
                let line = format!("{run} ({size}, {env}");
                assert!(text.contains(&line), "{line}: {text}");
            }
        }
    }
}
