//! Output at the edges, through the real binary: a closed pipe or a full disk on stdout, and
//! `--csv` naming a symlink, a FIFO or a device (docs/files-and-interrupts.md).

#![cfg(unix)]

use crate::cli_support::assert_ok;

use std::os::unix::fs::FileTypeExt;
use std::os::unix::fs::MetadataExt;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_gearphase");

/// A small grid: a fraction of a second.
const GRID: [&str; 4] = ["--omega", "0.5:0.7:3", "--phase", "full:2"];

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gearphase-edges-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn sweep(extra: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.arg("sweep").args(GRID).args(extra);
    c
}

/// Commands that print data to stdout, each cheap.
fn printing_commands() -> Vec<Vec<&'static str>> {
    let mut grid = vec!["sweep"];
    grid.extend(GRID);
    let mut json = grid.clone();
    json.push("--json");
    vec![
        vec!["theory"],
        vec!["simulate", "--omega", "0.8"],
        vec!["simulate", "--omega", "0.8", "--json"],
        vec!["phase-sweep", "--omega", "0.8", "--points", "4"],
        grid,
        json,
        vec!["optimal", "--omega", "0.5:0.7:3", "--phase", "full:4"],
    ]
}

#[test]
fn a_closed_pipe_ends_quietly_as_unix_tools_do() {
    for args in printing_commands() {
        // the reader has gone before the command starts
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(BIN)
            .args(&args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(
            !err.contains("error:"),
            "{args:?}: a closed pipe is no error: {err}"
        );
        assert_eq!(
            out.status.signal(),
            Some(13),
            "{args:?}: ends by SIGPIPE: {:?}",
            out.status
        );
    }
}

#[test]
fn a_full_disk_on_stdout_is_one_error_line_and_exit_1() {
    for args in printing_commands() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = Command::new(BIN).args(&args).stdout(full).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
        assert_eq!(errors.len(), 1, "{args:?}: {err}");
        assert!(
            errors[0].contains("stdout") && errors[0].contains("No space left"),
            "{err}"
        );
    }
}

/// Warnings and progress go to stderr: a full stderr loses them but neither panics nor
/// changes the result (the run's exit status and its stdout stay what they would be).
#[test]
fn a_full_disk_on_stderr_loses_the_messages_not_the_run() {
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    // the presets' geometry warnings go to stderr before the sweep's table on stdout
    let out = sweep(&[]).stderr(full()).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{:?}", out.status);
    assert!(!out.stdout.is_empty());
    // and a refused input still exits 1, its message lost
    let out = Command::new(BIN)
        .args(["simulate", "--module-mm", "1e300"])
        .stderr(full())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{:?}", out.status);
}

/// The header of a CSV result (after its run record's `#` lines).
fn header_of(text: &str) -> &str {
    text.lines().find(|l| !l.starts_with('#')).unwrap_or("")
}

/// The header and the rows of a CSV result.
fn table_lines(text: &str) -> usize {
    text.lines().filter(|l| !l.starts_with('#')).count()
}

#[test]
fn a_symlink_is_followed_and_stays_a_symlink() {
    let dir = scratch("symlink");
    let target = dir.join("target.csv");
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink("target.csv", &link).unwrap();
    let out = sweep(&["--csv", link.to_str().unwrap()]).output().unwrap();
    assert_ok(&out);
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let text = std::fs::read_to_string(&target).unwrap();
    assert!(
        header_of(&text).starts_with("omega_nd,phi_cycles"),
        "{text}"
    );
    assert_eq!(table_lines(&text), 1 + 6);
    // nothing else left beside it (no temporary, no journal, no lock)
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["link.csv", "target.csv"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_fifo_is_written_through_to_its_reader() {
    let dir = scratch("fifo");
    let fifo = dir.join("rows.csv");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = sweep(&["--csv", fifo.to_str().unwrap()]).output().unwrap();
    assert_ok(&out);
    let text = reader.join().unwrap();
    assert!(
        header_of(&text).starts_with("omega_nd,phi_cycles"),
        "{text}"
    );
    assert_eq!(table_lines(&text), 1 + 6);
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn dev_null_stays_a_device() {
    for args in [
        vec![
            "sweep",
            "--omega",
            "0.5:0.7:3",
            "--phase",
            "full:2",
            "--csv",
            "/dev/null",
        ],
        vec![
            "phase-sweep",
            "--omega",
            "0.8",
            "--points",
            "4",
            "--csv",
            "/dev/null",
        ],
    ] {
        let out = Command::new(BIN).args(&args).output().unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let kind = std::fs::symlink_metadata(Path::new("/dev/null"))
            .unwrap()
            .file_type();
        assert!(kind.is_char_device(), "{args:?} replaced /dev/null");
    }
}

fn compare(dir: &Path, sets: [&str; 2]) -> std::process::Output {
    Command::new(BIN)
        .args(["compare", "--preset", sets[0], "--preset", sets[1]])
        .args(["--omega", "0.5:0.7:3", "--phase", "full:4", "--out"])
        .arg(dir)
        .output()
        .unwrap()
}

#[test]
fn a_second_compare_into_one_directory_leaves_no_stale_files() {
    let dir = scratch("stale");
    let out = compare(&dir, ["ratio1", "ratio2"]);
    assert_ok(&out);
    assert!(dir.join("map_ratio2.csv").exists());
    let out = compare(&dir, ["ratio1", "ratio3"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    for stale in ["map_ratio2.csv", "optimal_ratio2.csv", "map_ratio2.png"] {
        assert!(
            !dir.join(stale).exists(),
            "{stale} left beside the new results"
        );
        assert!(
            err.contains(&format!("removed {}", dir.join(stale).display())),
            "{err}"
        );
    }
    assert!(dir.join("map_ratio3.csv").exists() && dir.join("map_ratio1.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `dir`'s lock held as another run would hold it (the lock is released when it is dropped).
fn hold_lock(dir: &Path) -> std::fs::File {
    let lock = dir.join(".gearphase.lock");
    let held = std::fs::File::create(&lock).unwrap();
    std::fs::write(&lock, "pid 4242: gearphase compare (the other run)\n").unwrap();
    held.try_lock().unwrap();
    held
}

/// `response` and `spectrum --out DIR` take the directory's lock too: a run into a directory
/// another run holds is refused naming it, and writes nothing.
#[test]
fn response_and_spectrum_into_a_directory_in_use_are_refused() {
    let dir = scratch("busy-response");
    let held = hold_lock(&dir);
    for cmd in ["response", "spectrum"] {
        let out = Command::new(BIN)
            .args([cmd, "--omega", "0.8", "--out"])
            .arg(&dir)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{cmd}: {err}");
        assert!(
            err.contains("is in use by another gearphase run (pid 4242"),
            "{cmd}: {err}"
        );
    }
    let written: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
    assert_eq!(written.len(), 1, "only the lock file: {written:?}");
    drop(held);
    let out = Command::new(BIN)
        .args(["response", "--omega", "0.8", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_ok(&out);
    assert!(dir.join("response.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_compare_into_a_directory_in_use_is_refused_naming_the_other_run() {
    let dir = scratch("busy");
    let held = hold_lock(&dir);
    let out = compare(&dir, ["ratio1", "ratio2"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("is in use by another gearphase run (pid 4242: gearphase compare"),
        "{err}"
    );
    assert!(!dir.join("map_ratio1.csv").exists(), "nothing written");
    drop(held);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_output_never_replaces_an_input_another_output_or_the_binary() {
    let dir = scratch("same-file");
    let preset = dir.join("my.toml");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/presets/ratio1.toml"),
    )
    .unwrap();
    std::fs::write(&preset, &text).unwrap();
    let same = dir.join("same.svg");
    let before = std::fs::metadata(BIN).unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "simulate",
                "--preset",
                preset.to_str().unwrap(),
                "--csv",
                preset.to_str().unwrap(),
            ],
            "--preset",
        ),
        (
            vec![
                "branch",
                "--omega",
                "0.5:0.6",
                "--csv",
                same.to_str().unwrap(),
                "--plot",
                same.to_str().unwrap(),
            ],
            "--csv",
        ),
        (vec!["simulate", "--csv", BIN], "the running gearphase"),
    ];
    for (args, other) in cases {
        let out = Command::new(BIN).arg("-q").args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains("same file as") && err.contains(other),
            "{args:?}: {err}"
        );
    }
    assert_eq!(
        std::fs::read_to_string(&preset).unwrap(),
        text,
        "preset kept"
    );
    assert!(!same.exists(), "nothing written");
    let after = std::fs::metadata(BIN).unwrap();
    assert_eq!((before.len(), before.mode()), (after.len(), after.mode()));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Whether `dir` holds a temporary of an unfinished write.
fn temporary_in(dir: &Path) -> bool {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .any(|e| e.file_name().to_string_lossy().contains(".tmp"))
}

#[test]
fn a_signal_during_a_long_write_removes_its_temporary_and_exits_128_plus_n() {
    for (sig, n) in [("INT", 2), ("TERM", 15), ("HUP", 1)] {
        let dir = scratch(&format!("signal-{sig}"));
        let csv = dir.join("sig.csv");
        // the write of a long record lasts long enough to be caught; a longer one if not
        let caught = [1500, 6000].iter().any(|cycles| {
            let mut child = Command::new(BIN)
                .args(["-q", "simulate", "--omega", "0.8", "--record-cycles"])
                .arg(cycles.to_string())
                .arg("--csv")
                .arg(&csv)
                .spawn()
                .unwrap();
            while !temporary_in(&dir) && child.try_wait().unwrap().is_none() {
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
            let _ = Command::new("kill")
                .args([format!("-{sig}"), child.id().to_string()])
                .status();
            let status = child.wait().unwrap();
            if status.success() {
                let _ = std::fs::remove_file(&csv);
                return false;
            }
            assert_eq!(status.code(), Some(128 + n), "SIG{sig}: {status:?}");
            true
        });
        assert!(caught, "SIG{sig}: every write finished before the signal");
        // the CSV itself may be there: the signal can land after its rename, which is whole
        assert!(!temporary_in(&dir), "SIG{sig} left a temporary");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
