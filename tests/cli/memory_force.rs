//! `--force` lifts the time limit only: a grid whose memory is over the limit (at most the
//! machine's) is refused with or without it, before anything is allocated, so no run aborts on
//! a failed allocation (issue 25: `--force` on an oversized grid aborted with 134).

use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

fn run(limit_gib: Option<&str>, args: &[&str]) -> Output {
    let mut c = Command::new(BIN);
    c.args(args);
    match limit_gib {
        Some(l) => c.env("GEARPHASE_MEMORY_LIMIT_GIB", l),
        None => c.env_remove("GEARPHASE_MEMORY_LIMIT_GIB"),
    };
    c.output().unwrap()
}

fn refused(o: &Output, needles: &[&str]) {
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    assert_eq!(
        e.lines().filter(|l| l.starts_with("error:")).count(),
        1,
        "{e}"
    );
    for n in needles {
        assert!(e.contains(n), "'{n}' not in {e}");
    }
}

/// MemTotal of /proc/meminfo in GiB.
fn physical_gib() -> f64 {
    let t = std::fs::read_to_string("/proc/meminfo").unwrap();
    let kib: f64 = t
        .lines()
        .find_map(|l| l.strip_prefix("MemTotal:"))
        .unwrap()
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .unwrap();
    kib / (1u64 << 20) as f64
}

#[test]
fn force_never_runs_a_grid_over_the_memory_limit() {
    // 16000 rows of 512 B and the process's 12 MiB: above a limit of 15 MiB (one run is within)
    let grid = [
        "sweep",
        "-q",
        "--omega",
        "0.5:0.7:400",
        "--phase",
        "full:40",
    ];
    let forced: Vec<&str> = grid.iter().copied().chain(["--force"]).collect();
    let o = run(Some("0.015"), &forced);
    refused(&o, &["too large", "GEARPHASE_MEMORY_LIMIT_GIB"]);
    // not offered as the way out: it does not lift the memory limit
    assert!(!String::from_utf8_lossy(&o.stderr).contains("--force to run it anyway"));
    // a limit above the machine's memory counts as the machine's: 1e8 rows (48 GiB of rows
    // alone) are refused on any machine with less
    if physical_gib() < 40.0 {
        let o = run(
            Some("1000"),
            &[
                "sweep",
                "--omega",
                "0.1:2.5:100000",
                "--phase",
                "full:1000",
                "--force",
            ],
        );
        refused(&o, &["too large", "GiB"]);
    }
}
