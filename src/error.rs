//! Typed errors of the library: every variant names the parameter and what is allowed.

use std::path::PathBuf;

use crate::numfmt::{num, tidy};

/// The library's error type.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter is outside its allowed range.
    #[error("invalid {param} = {value}: {allowed}")]
    InvalidParameter {
        param: String,
        value: String,
        allowed: String,
    },
    /// A gear pair whose contact ratio does not exceed one.
    #[error(
        "stage {stage} (z = {za}/{zb}): contact ratio {eps:.4} <= 1, the pair cannot transmit motion continuously \
         (allowed: contact ratio > 1; use more teeth or a larger addendum)"
    )]
    ContactRatio {
        stage: usize,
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
    /// `--steady shoot` found no periodic orbit (the orbit module's message).
    #[error(
        "steady state by shooting at Omega {}, phi {}: {message}; \
         --steady auto marches where shooting fails",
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
