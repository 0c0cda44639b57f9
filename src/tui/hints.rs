//! The library's hints said as the dashboard's fields and keys (the command line says them as
//! its flags, `cli::hints`); a setting the dashboard has no control for is named as the start
//! option that sets it.

use crate::error::{Error, Hint};
use crate::model::GeometryWarning;

/// One hint as advice in the dashboard's terms, e.g. `press s for steady auto`.
pub fn key_text(h: &Hint) -> String {
    match *h {
        Hint::SteadyMode(m) => format!("press s for steady {m}"),
        Hint::LargerOmega => "raise Omega".into(),
        Hint::LargerBacklash => "raise backlash b".into(),
        Hint::SmallerTorque => "lower load Tout".into(),
        Hint::Transient { cycles, .. } => format!("restart with --transient-cycles {cycles}"),
        Hint::ContactRatio(m) => format!("restart with --contact-ratio {m} to simulate with it"),
        Hint::Engine(e) => format!("restart with --engine {e}"),
        Hint::MemoryLimit => format!("restart with {}=GIB", crate::solve::cost::MEMORY_LIMIT_VAR),
        ref h => h.to_string(),
    }
}

/// A library error with its hints in the dashboard's terms.
pub fn error_text(e: &Error) -> String {
    let hints: Vec<String> = e.hints().iter().map(key_text).collect();
    if hints.is_empty() {
        e.to_string()
    } else {
        format!("{e}; {}", hints.join(", or "))
    }
}

/// A geometry warning with its hint in the dashboard's terms, in parentheses.
pub fn warning_text(w: &GeometryWarning) -> String {
    match &w.hint {
        Some(h) => format!("{} ({})", w.message, key_text(h)),
        None => w.message.clone(),
    }
}
