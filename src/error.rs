//! Typed errors of the library: every variant names the parameter and what is allowed, and
//! carries [`Hint`]s, the settings that would get past it, for each front end to say in its
//! own words (the command line names its flags, the dashboard its fields and keys). The
//! library's messages name no front end's controls.

use std::path::PathBuf;

use crate::choices::{ContactRatioMode, Engine, Steady};
use crate::numfmt::{num, tidy};
use crate::stage::Stage;

/// A setting to change that would get past a refusal, an unsettled answer or a warning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hint {
    /// A transient of about `cycles` stage-I mesh cycles; `at_least`: the response settles so
    /// slowly that this is a lower bound.
    Transient { cycles: u64, at_least: bool },
    /// A longer transient, no figure known.
    LongerTransient,
    /// A longer record (a window average steadies).
    LongerRecord,
    /// A longer record and a longer transient.
    LongerWindow,
    /// A shorter run: fewer transient and record cycles.
    ShorterRun,
    /// A smaller record: fewer record cycles or samples per cycle.
    SmallerRecord,
    /// A larger Omega.
    LargerOmega,
    /// Fewer grid points.
    FewerPoints,
    /// Another steady-state mode.
    SteadyMode(Steady),
    /// Another engine.
    Engine(Engine),
    /// At least `min` Runge-Kutta steps per mesh cycle, `accurate` for an accurate RMS.
    StepsPerCycle { min: u64, accurate: u64 },
    /// Shooting from the state a (longer) march reaches, rather than the static one.
    MarchedStart,
    /// Another period multiple of the orbit.
    PeriodMultiple,
    /// A phase grid over the complete phasing range.
    FullPhaseRange,
    /// Another contact-ratio mode.
    ContactRatio(ContactRatioMode),
    /// A larger backlash.
    LargerBacklash,
    /// A smaller load torque.
    SmallerTorque,
    /// A higher memory limit (the environment variable `solve::cost::MEMORY_LIMIT_VAR`).
    MemoryLimit,
    /// Running beyond the estimate's limits anyway.
    Force,
    /// Starting afresh instead of completing the partial results.
    StartAfresh,
}

impl std::fmt::Display for Hint {
    /// The setting in words, naming no front end's controls: "a transient of about 600
    /// stage-I mesh cycles".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Hint::Transient {
                cycles,
                at_least: false,
            } => write!(f, "a transient of about {cycles} stage-I mesh cycles"),
            Hint::Transient {
                cycles,
                at_least: true,
            } => write!(f, "a transient of at least {cycles} stage-I mesh cycles"),
            Hint::LongerTransient => f.write_str("a longer transient"),
            Hint::LongerRecord => f.write_str("a longer record"),
            Hint::LongerWindow => f.write_str("a longer record and transient"),
            Hint::ShorterRun => f.write_str("fewer transient and record cycles"),
            Hint::SmallerRecord => f.write_str("fewer record cycles or samples per cycle"),
            Hint::LargerOmega => f.write_str("a larger Omega"),
            Hint::FewerPoints => f.write_str("fewer grid points"),
            Hint::SteadyMode(m) => write!(f, "the steady-state mode {m}"),
            Hint::Engine(e) => write!(f, "the {e} engine"),
            Hint::StepsPerCycle { min, accurate } => write!(
                f,
                "at least {min} Runge-Kutta steps per mesh cycle ({accurate} for an accurate RMS)"
            ),
            Hint::MarchedStart => f.write_str("a start from a longer march"),
            Hint::PeriodMultiple => f.write_str("another period multiple"),
            Hint::FullPhaseRange => f.write_str("phases over the complete phasing range"),
            Hint::ContactRatio(m) => write!(f, "the {m} contact ratio"),
            Hint::LargerBacklash => f.write_str("a larger backlash"),
            Hint::SmallerTorque => f.write_str("a smaller load torque"),
            Hint::MemoryLimit => f.write_str("a higher memory limit"),
            Hint::Force => f.write_str("running it beyond the limits anyway"),
            Hint::StartAfresh => f.write_str("starting afresh"),
        }
    }
}

/// The library's error type.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter is outside its allowed range.
    #[error("invalid {param} = {value}: {allowed}")]
    InvalidParameter {
        param: String,
        value: String,
        allowed: String,
        /// What would be allowed instead.
        hints: Vec<Hint>,
    },
    /// A gear pair whose contact ratio does not exceed one.
    #[error(
        "stage {} (z = {za}/{zb}): contact ratio {eps:.4} <= 1, the pair cannot transmit motion continuously \
         (allowed: contact ratio > 1; use more teeth or a larger addendum)",
        .stage.number()
    )]
    ContactRatio {
        stage: Stage,
        za: u32,
        zb: u32,
        eps: f64,
    },
    /// A preset name that is not shipped.
    #[error("unknown preset '{name}' (available: {available}; or give a path to a .toml file)")]
    UnknownPreset { name: String, available: String },
    /// A configuration file that cannot be read or parsed.
    #[error("{path}: {message}")]
    Config { path: PathBuf, message: String },
    /// The state blew up or turned non-finite.
    #[error(
        "simulation diverged at tau = {} in {place}: {what}; the response is unbounded for these parameters (more damping or a smaller load may help)",
        num(*.tau)
    )]
    Diverged {
        tau: f64,
        place: String,
        what: String,
    },
    /// The steady-state mode `shoot` found no periodic orbit (the orbit module's message);
    /// `auto` marches where shooting fails.
    #[error(
        "steady state by shooting at Omega {}, phi {}: {message}",
        num(*.omega),
        num(*.phase)
    )]
    Shooting {
        omega: f64,
        phase: f64,
        message: String,
    },
    /// A long computation was cancelled by its caller.
    #[error("cancelled")]
    Cancelled,
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// Shorthand result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Build an [`Error::InvalidParameter`].
    pub fn invalid(param: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        Error::InvalidParameter {
            param: param.to_string(),
            value: tidy(&value.to_string()),
            allowed: allowed.to_string(),
            hints: Vec::new(),
        }
    }

    /// The error with `hints` added (for an [`Error::InvalidParameter`]; others keep theirs).
    pub fn hinted(mut self, more: impl IntoIterator<Item = Hint>) -> Self {
        if let Error::InvalidParameter { hints, .. } = &mut self {
            hints.extend(more);
        }
        self
    }

    /// The settings that would get past this error (none when nothing a user sets would).
    pub fn hints(&self) -> &[Hint] {
        match self {
            Error::InvalidParameter { hints, .. } => hints,
            Error::Shooting { .. } => &[Hint::SteadyMode(Steady::Auto)],
            _ => &[],
        }
    }
}

/// Check that `value` is finite and lies in `[lo, hi]` (`unit` names what it is measured in).
pub(crate) fn require_range(param: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<()> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(Error::invalid(
            param,
            value,
            &format!(
                "must lie in [{}, {}]{unit} (docs/limits.md)",
                num(lo),
                num(hi)
            ),
        ))
    }
}

/// Check that `value` is finite and strictly positive.
pub(crate) fn require_positive(param: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(param, value, "must be a finite number > 0"))
    }
}

/// Check that `value` is finite and non-negative.
pub(crate) fn require_non_negative(param: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(param, value, "must be a finite number >= 0"))
    }
}
