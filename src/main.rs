//! The `gearphase` binary: command line (and, with the `tui` feature, the dashboard).

mod cli;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_or_help(&e),
    };
    let result = cli::run(cli);
    // stdout's failure first: an error that followed it (a progress line) is its echo
    let result = match cli::out::finish() {
        Err(e) => Err(e.into()),
        Ok(()) => result,
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if closed_pipe(&e) => end_as_unix_tools_do(),
        Err(e) => {
            // not eprintln!: it panics when stderr is a full disk
            let _ = writeln!(std::io::stderr(), "error: {}", message(&e));
            // a run a signal stopped ends as a shell expects: 128 + N
            cli::signals::stopped_by_signal().map_or(ExitCode::FAILURE, ExitCode::from)
        }
    }
}

/// Print clap's usage error, help or version; a help that cannot be written (`--help >
/// /dev/full`) is an error, not a silent success.
fn usage_or_help(e: &clap::Error) -> ExitCode {
    let printed = if !e.use_stderr() && cli::out::stdout_closed() {
        Err(cli::out::closed_stdout_error())
    } else {
        e.print().and_then(|()| std::io::stdout().flush())
    };
    match printed {
        Ok(()) => ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2)),
        Err(w) => {
            let _ = writeln!(std::io::stderr(), "error: cannot write to stdout: {w}");
            ExitCode::FAILURE
        }
    }
}

/// Whether `e` is stdout's reader having gone (`gearphase sweep --json | head -1`).
fn closed_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<cli::out::StdoutError>()
            .is_some_and(|s| s.is_closed_pipe())
    })
}

/// End as a Unix tool whose reader went away ends: by SIGPIPE, quietly (a shell reports 141).
fn end_as_unix_tools_do() -> ExitCode {
    let _ = signal_hook::low_level::emulate_default_handler(signal_hook::consts::SIGPIPE);
    ExitCode::from(141)
}

/// The error and its causes, `outer: inner`, leaving out a cause whose text the message
/// already holds (the library's I/O errors print their source themselves); the library's
/// hints said as flags.
fn message(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = if let Some(e) = cause.downcast_ref::<gearphase::Error>() {
            cli::error_text(e)
        } else if let Some(e) = cause.downcast_ref::<gearphase::orbit::OrbitError>() {
            cli::orbit_error_text(e)
        } else {
            cause.to_string()
        };
        if text.contains(&part) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&part);
    }
    text
}
