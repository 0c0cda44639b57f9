//! A closed stdout (`>&-`): output that would be lost is an error on stderr and a non-zero
//! exit, never a silent success; a run that writes only files still succeeds, and `> /dev/null`
//! is not mistaken for a closed stdout (issue 25).

#![cfg(target_os = "linux")]

use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

/// Run the binary through `sh` with stdout redirected as `redirect` says.
fn with_stdout(redirect: &str, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!("exec \"$0\" \"$@\" {redirect}"))
        .arg(BIN)
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn output_to_a_closed_stdout_is_an_error_not_a_success() {
    for args in [
        vec!["--help"],
        vec!["theory"],
        vec!["simulate", "--omega", "0.8"],
        vec!["sweep", "--omega", "0.8", "--phase", "0", "--json"],
    ] {
        let o = with_stdout(">&-", &args);
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert!(e.contains("stdout is closed"), "{args:?}: {e}");
        let o = with_stdout("> /dev/null", &args);
        assert!(o.status.success(), "{args:?} to /dev/null");
    }
    // nothing goes to stdout: nothing is lost
    let dir = std::env::temp_dir().join(format!("gearphase-closed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("s.csv");
    let o = with_stdout(
        ">&-",
        &[
            "sweep",
            "--omega",
            "0.8",
            "--phase",
            "0",
            "--csv",
            csv.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(csv.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
