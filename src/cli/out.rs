//! The one way to stdout: data and summaries are written through [`line`] (the `outln!` and
//! `out!` macros) or [`with_stdout`], never `println!`, which panics when stdout is a closed
//! pipe or a full disk. The first failure is kept and the rest of the output dropped; `main`
//! reports it ([`finish`]): one `error:` line and exit 1, or for a closed pipe a quiet end, as
//! Unix tools end (`gearphase sweep --json | head -1`).

use std::fmt;
use std::io::{self, Write};
use std::sync::Mutex;

/// The first write to stdout that failed.
static FAILED: Mutex<Option<io::Error>> = Mutex::new(None);

/// `outln!` that does not panic: see the module doc.
macro_rules! outln {
    () => {
        $crate::cli::out::line(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::cli::out::line(format_args!($($arg)*))
    };
}

/// `print!` that does not panic: see the module doc.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::out::text(format_args!($($arg)*))
    };
}

/// `eprintln!` that does not panic when stderr is a closed pipe or a full disk: a message
/// that cannot be written is dropped (there is nowhere left to report it).
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::cli::out::error_line(format_args!($($arg)*))
    };
}

/// Write `args` and a newline to stderr, ignoring a failure (see [`errln!`]).
pub fn error_line(args: fmt::Arguments) {
    let mut err = io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|()| err.write_all(b"\n"));
}

/// Write `args` and a newline to stdout (nothing once a write has failed).
pub fn line(args: fmt::Arguments) {
    with_stdout(|w| {
        w.write_fmt(args)?;
        w.write_all(b"\n")
    });
}

/// Write `args` to stdout (nothing once a write has failed).
pub fn text(args: fmt::Arguments) {
    with_stdout(|w| w.write_fmt(args));
}

/// Whether the process started with stdout closed (`>&-`). Rust's runtime then opens
/// `/dev/null` on descriptor 1 before `main`, read-write (a shell's `> /dev/null` opens it
/// write-only), so every write "succeeds" and the output is lost without a word. Linux only
/// (`/proc`); elsewhere false.
pub fn stdout_closed() -> bool {
    static CLOSED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *CLOSED.get_or_init(|| {
        let to_null = std::fs::read_link("/proc/self/fd/1")
            .is_ok_and(|p| p == std::path::Path::new("/dev/null"));
        let read_write = std::fs::read_to_string("/proc/self/fdinfo/1").is_ok_and(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("flags:"))
                .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
                .is_some_and(|flags| flags & 0o3 == 0o2)
        });
        to_null && read_write
    })
}

/// The error of a write to a closed stdout.
pub fn closed_stdout_error() -> io::Error {
    io::Error::other("stdout is closed (>&-): the output has nowhere to go")
}

/// Stands in for a closed stdout: every byte written is an error.
struct ClosedStdout;

impl Write for ClosedStdout {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match buf.is_empty() {
            true => Ok(0),
            false => Err(closed_stdout_error()),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Run `fill` on the locked stdout unless an earlier write failed; keep its failure.
pub fn with_stdout(fill: impl FnOnce(&mut dyn Write) -> io::Result<()>) {
    let mut failed = FAILED.lock().unwrap_or_else(|e| e.into_inner());
    if failed.is_some() {
        return;
    }
    if stdout_closed() {
        // only output that would be lost is an error (a run writing files prints nothing here)
        if let Err(e) = fill(&mut ClosedStdout) {
            *failed = Some(e);
        }
        return;
    }
    let mut out = io::stdout().lock();
    if let Err(e) = fill(&mut out) {
        *failed = Some(e);
    }
}

/// Why stdout could not be written, for `main`.
#[derive(Debug, thiserror::Error)]
#[error("cannot write the output to stdout: {0}")]
pub struct StdoutError(#[source] pub io::Error);

impl StdoutError {
    /// The reader has gone (a closed pipe): not worth a message.
    pub fn is_closed_pipe(&self) -> bool {
        self.0.kind() == io::ErrorKind::BrokenPipe
    }
}

/// Flush stdout and return the first write that failed, if any.
pub fn finish() -> Result<(), StdoutError> {
    with_stdout(|w| w.flush());
    let mut failed = FAILED.lock().unwrap_or_else(|e| e.into_inner());
    match failed.take() {
        Some(e) => Err(StdoutError(e)),
        None => Ok(()),
    }
}
