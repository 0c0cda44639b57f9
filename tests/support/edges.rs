//! Running the binary with a deadline, for the edge and fuzz tests: a run that outlives it is
//! killed and reported as a hang instead of stalling the test suite.

#![allow(dead_code)]

use std::io::Read;
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// What one run did.
pub struct Run {
    pub args: Vec<String>,
    /// Exit code; `None` when killed at the deadline.
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
    pub elapsed: Duration,
}

impl Run {
    pub fn hung(&self) -> bool {
        self.code.is_none()
    }

    /// The `error:` lines on stderr.
    pub fn errors(&self) -> Vec<&str> {
        self.stderr
            .lines()
            .filter(|l| l.starts_with("error:"))
            .collect()
    }

    /// Failure with exactly one `error:` line, no panic, no hang, and every one of `needles` in
    /// the message (the error line and what follows it: a TOML error quotes the offending line
    /// below).
    pub fn assert_refused(&self, needles: &[&str]) {
        assert!(!self.hung(), "{:?} ran past its deadline", self.args);
        assert!(
            !self.panicked(),
            "{:?} panicked: {}",
            self.args,
            self.stderr
        );
        assert_eq!(self.code, Some(1), "{:?}: {}", self.args, self.stderr);
        let errors = self.errors();
        assert_eq!(errors.len(), 1, "{:?}: {}", self.args, self.stderr);
        let message = &self.stderr[self.stderr.find("error:").unwrap_or(0)..];
        for n in needles {
            assert!(
                message.contains(n),
                "{:?}: the message does not name '{n}': {message}",
                self.args
            );
        }
    }

    pub fn panicked(&self) -> bool {
        self.code == Some(101) || self.stderr.contains("panicked")
    }

    /// A word of stdout that is NaN or infinite (as Rust prints them).
    pub fn non_finite_output(&self) -> Option<&str> {
        self.stdout
            .split(|c: char| !(c.is_alphanumeric() || c == '-' || c == '+'))
            .find(|w| {
                let w = w.trim_start_matches(['-', '+']);
                w.eq_ignore_ascii_case("nan") || w.eq_ignore_ascii_case("inf")
            })
    }
}

/// The binary under test: `GEARPHASE_BIN` when set (to run these tests against another build,
/// e.g. the one before a fix), else the one cargo built.
pub fn binary() -> PathBuf {
    std::env::var_os("GEARPHASE_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_gearphase")))
}

/// Run the binary with `args`, killed after `limit`.
pub fn run_with(args: &[&str], limit: Duration) -> Run {
    let start = Instant::now();
    let mut child = Command::new(binary())
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    let out = drain(&mut child, |c| {
        c.stdout.take().map(|p| Box::new(p) as Box<dyn Read + Send>)
    });
    let err = drain(&mut child, |c| {
        c.stderr.take().map(|p| Box::new(p) as Box<dyn Read + Send>)
    });
    let code = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status.code();
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Run {
        args: args.iter().map(|s| s.to_string()).collect(),
        code,
        stdout: out.join().unwrap_or_default(),
        stderr: err.join().unwrap_or_default(),
        elapsed: start.elapsed(),
    }
}

/// Run with the default deadline of 20 s (the refusals take milliseconds; the margin is for a
/// busy CI machine).
pub fn run(args: &[&str]) -> Run {
    run_with(args, Duration::from_secs(20))
}

fn drain(
    child: &mut Child,
    take: impl FnOnce(&mut Child) -> Option<Box<dyn Read + Send>>,
) -> std::thread::JoinHandle<String> {
    let pipe = take(child);
    std::thread::spawn(move || {
        let mut text = Vec::new();
        if let Some(mut p) = pipe {
            let _ = p.read_to_end(&mut text);
        }
        String::from_utf8_lossy(&text).into_owned()
    })
}

/// A fresh scratch directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearphase-edges-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
