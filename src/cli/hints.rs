//! The library's hints said as this command line's flags: a [`Hint`] names a setting, the
//! command line the flag that sets it.

use gearphase::error::{Error, Hint};
use gearphase::measure::{SteadyVerdict, VerdictCounts};
use gearphase::model::GeometryWarning;
use gearphase::orbit::OrbitError;
use gearphase::solve::cost::MEMORY_LIMIT_VAR;

/// One hint as advice in flags, e.g. `raise --transient-cycles to about 600`.
pub fn flag_text(h: &Hint) -> String {
    match *h {
        Hint::Transient {
            cycles,
            at_least: false,
        } => format!("raise --transient-cycles to about {cycles}"),
        Hint::Transient {
            cycles,
            at_least: true,
        } => format!("raise --transient-cycles to at least {cycles} (it settles slowly)"),
        Hint::LongerTransient => "raise --transient-cycles".into(),
        Hint::LongerRecord => "a longer --record-cycles steadies it".into(),
        Hint::LongerWindow => "raise --record-cycles and --transient-cycles".into(),
        Hint::ShorterRun => "use fewer --transient-cycles/--record-cycles".into(),
        Hint::SmallerRecord => "use fewer --record-cycles or --samples-per-cycle".into(),
        Hint::LargerOmega => "a larger Omega".into(),
        Hint::FewerPoints => "use fewer points".into(),
        Hint::SteadyMode(m) => format!("try --steady {m}"),
        Hint::Engine(e) => format!("use --engine {e}"),
        Hint::StepsPerCycle { min, accurate } => format!(
            "use at least {min} steps per cycle (--steps-per-cycle; {accurate} for an accurate RMS)"
        ),
        Hint::MarchedStart => "try --from march with a longer --transient-cycles".into(),
        Hint::PeriodMultiple => "another --period-multiple".into(),
        Hint::FullPhaseRange => "use --phase full:N".into(),
        Hint::ContactRatio(m) => format!("use --contact-ratio {m} to simulate with it"),
        Hint::LargerBacklash => "use a larger --backlash-mm".into(),
        Hint::SmallerTorque => "a smaller --torque".into(),
        Hint::MemoryLimit => format!("raise the limit with {MEMORY_LIMIT_VAR}=GIB"),
        Hint::Force => "--force to run it anyway".into(),
        Hint::StartAfresh => "delete them or rerun without --resume".into(),
    }
}

/// Hints as one piece of advice, `a, or b, or c`; a "use" said once (`use fewer points, or
/// fewer --record-cycles`).
pub fn advice(hints: &[Hint]) -> Option<String> {
    (!hints.is_empty()).then(|| {
        hints
            .iter()
            .enumerate()
            .map(|(i, h)| {
                let text = flag_text(h);
                match text.strip_prefix("use ") {
                    Some(rest) if i > 0 => rest.to_string(),
                    _ => text,
                }
            })
            .collect::<Vec<_>>()
            .join(", or ")
    })
}

/// `message; advice` when there is advice.
fn with_advice(message: String, hints: &[Hint]) -> String {
    match advice(hints) {
        Some(a) => format!("{message}; {a}"),
        None => message,
    }
}

/// A library error with its hints as flags.
pub fn error_text(e: &Error) -> String {
    with_advice(e.to_string(), e.hints())
}

/// A shooting failure with its hints as flags.
pub fn orbit_error_text(e: &OrbitError) -> String {
    with_advice(e.to_string(), &e.hints())
}

/// A geometry warning with its hint as a flag, in parentheses.
pub fn warning_text(w: &GeometryWarning) -> String {
    match &w.hint {
        Some(h) => format!("{} ({})", w.message, flag_text(h)),
        None => w.message.clone(),
    }
}

/// What settles a verdict other than periodic, as the `hint` line and the JSON `verdict_hint`
/// say it: the caveat, then the advice.
pub fn verdict_hint(v: &SteadyVerdict) -> Option<String> {
    let advice = advice(&v.hints());
    match (v.caveat(), advice) {
        (Some(c), Some(a)) => Some(format!("{c}; {a}")),
        (Some(c), None) => Some(c.to_string()),
        (None, a) => a,
    }
}

/// One line on how many points are not periodic, with what fixes them, e.g. "of 41 points: 3
/// not settled (raise --transient-cycles), 2 not periodic (quasi-periodic or chaotic: their
/// RMS is a window average)"; `None` when every one is periodic.
pub fn verdict_counts_text(c: &VerdictCounts) -> Option<String> {
    let mut parts = Vec::new();
    if c.not_settled > 0 {
        let only = VerdictCounts {
            undetermined: 0,
            diverged: 0,
            ..*c
        };
        let fix = advice(&only.hints()).map_or(String::new(), |a| format!(" ({a})"));
        parts.push(format!("{} not settled{fix}", c.not_settled));
    }
    if c.not_periodic > 0 {
        parts.push(format!(
            "{} not periodic (quasi-periodic or chaotic: their RMS is a window average)",
            c.not_periodic
        ));
    }
    if c.undetermined > 0 {
        parts.push(format!(
            "{} undetermined (the record holds too few system periods to tell settling from \
             not periodic: raise --record-cycles)",
            c.undetermined
        ));
    }
    if c.diverged > 0 {
        parts.push(format!(
            "{} diverged (the start grew without bound: no RMS; more damping or a smaller load \
             may help)",
            c.diverged
        ));
    }
    (!parts.is_empty()).then(|| format!("of {} points: {}", c.total, parts.join(", ")))
}
