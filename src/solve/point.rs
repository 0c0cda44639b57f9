//! Where a train runs: the stage-I mesh frequency and the phase of every intermediate shaft.

use std::ops::Index;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::error::{Error, Result};
use crate::stage::{MAX_STAGES, Shaft};

/// Largest dimensionless mesh frequency `Omega` accepted: the top of
/// [`crate::model::NATURAL_FREQUENCY_RANGE`], above which the mesh excites no mode.
pub const MAX_OMEGA: f64 = 1e3;

/// The phase `phi_i` of each intermediate shaft `i` (the mesh state of stage `i + 1` when
/// stage I's is 0, in stage-(i+1) mesh cycles; docs/model.md section 2): none for a single
/// pair, one for two stages, `n - 1` for `n`. A fixed-capacity list, so an operating point
/// stays `Copy`. Serialized as a list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phases {
    len: u8,
    values: [f64; MAX_STAGES - 1],
}

impl Phases {
    /// No shaft: a single pair.
    pub const NONE: Phases = Phases {
        len: 0,
        values: [0.0; MAX_STAGES - 1],
    };

    /// The one phase of a two-stage train.
    pub const fn one(phase: f64) -> Phases {
        let mut values = [0.0; MAX_STAGES - 1];
        values[0] = phase;
        Phases { len: 1, values }
    }

    /// One phase per shaft, in shaft order (at most `MAX_STAGES - 1`).
    pub fn from_slice(phases: &[f64]) -> Result<Phases> {
        if phases.len() >= MAX_STAGES {
            return Err(Error::invalid(
                "phase",
                format!("{} values", phases.len()),
                &format!(
                    "one phase per intermediate shaft: at most {} ({MAX_STAGES} stages)",
                    MAX_STAGES - 1
                ),
            ));
        }
        let mut values = [0.0; MAX_STAGES - 1];
        values[..phases.len()].copy_from_slice(phases);
        Ok(Phases {
            len: phases.len() as u8,
            values,
        })
    }

    /// `phase` for every one of `shafts` shafts (below `MAX_STAGES`).
    pub fn splat(shafts: usize, phase: f64) -> Phases {
        assert!(
            shafts < MAX_STAGES,
            "a train has at most MAX_STAGES - 1 shafts"
        );
        let mut values = [0.0; MAX_STAGES - 1];
        values[..shafts].fill(phase);
        Phases {
            len: shafts as u8,
            values,
        }
    }

    /// Number of shafts.
    pub fn len(&self) -> usize {
        self.len as usize
    }

    /// True for a single pair.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn as_slice(&self) -> &[f64] {
        &self.values[..self.len()]
    }

    /// The first shaft's phase (the two-stage train's one), 0 for a single pair.
    pub fn first(&self) -> f64 {
        self.values[0]
    }

    /// These phases with the first shaft's replaced by `phase` (a one-phase list from none).
    pub fn with_first(mut self, phase: f64) -> Phases {
        self.values[0] = phase;
        self.len = self.len.max(1);
        self
    }
}

impl Index<Shaft> for Phases {
    type Output = f64;
    fn index(&self, shaft: Shaft) -> &f64 {
        &self.as_slice()[shaft.index()]
    }
}

impl Serialize for Phases {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.as_slice().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Phases {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let v = Vec::<f64>::deserialize(d)?;
        Phases::from_slice(&v).map_err(serde::de::Error::custom)
    }
}

/// An operating point: dimensionless mesh frequency `Omega` and the shafts' phases.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperatingPoint {
    pub omega: f64,
    pub phases: Phases,
}

impl OperatingPoint {
    /// A two-stage train's point: `Omega` and the one phase `phi` (stage-II mesh cycles).
    pub fn new(omega: f64, phase: f64) -> Self {
        OperatingPoint {
            omega,
            phases: Phases::one(phase),
        }
    }

    /// A point of a train of any stage count.
    pub fn with_phases(omega: f64, phases: Phases) -> Self {
        OperatingPoint { omega, phases }
    }

    /// The first shaft's phase (the two-stage train's phase), 0 for a single pair.
    pub fn phase(&self) -> f64 {
        self.phases.first()
    }

    /// This point with the first shaft's phase replaced (a phase sweep's or branch's step).
    pub fn with_phase(self, phase: f64) -> Self {
        OperatingPoint {
            phases: self.phases.with_first(phase),
            ..self
        }
    }

    /// This point at another `Omega`.
    pub fn with_omega(self, omega: f64) -> Self {
        OperatingPoint { omega, ..self }
    }

    /// Refuse a non-finite or out-of-range `Omega` or phase.
    pub fn validate(&self) -> Result<()> {
        if !(self.omega.is_finite() && self.omega > 0.0 && self.omega <= MAX_OMEGA) {
            return Err(Error::invalid(
                "omega",
                self.omega,
                "dimensionless mesh frequency must be a finite number > 0 and <= 1000 (the \
                 highest natural frequency a model may have, docs/limits.md)",
            ));
        }
        for (i, &phase) in self.phases.as_slice().iter().enumerate() {
            if !phase.is_finite() {
                let param = if self.phases.len() == 1 {
                    "phase".to_string()
                } else {
                    format!("phase (shaft {})", i + 1)
                };
                return Err(Error::invalid(
                    &param,
                    phase,
                    &format!(
                        "must be a finite number (stage-{} mesh cycles)",
                        roman(i + 2)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// [`OperatingPoint::validate`], and one phase per intermediate shaft of a train of
    /// `stages`.
    pub fn validate_for(&self, stages: usize) -> Result<()> {
        self.validate()?;
        let shafts = stages.saturating_sub(1);
        if self.phases.len() != shafts {
            return Err(Error::invalid(
                "phase",
                format!(
                    "{} value{}",
                    self.phases.len(),
                    if self.phases.len() == 1 { "" } else { "s" }
                ),
                &format!(
                    "one phase per intermediate shaft: {shafts} for a train of {stages} stage{}",
                    if stages == 1 { "" } else { "s" }
                ),
            ));
        }
        Ok(())
    }
}

/// The Roman numeral of stage `number` (1-based).
fn roman(number: usize) -> &'static str {
    crate::stage::Stage::at(number - 1).roman()
}
