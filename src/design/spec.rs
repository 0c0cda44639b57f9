//! Every input of a search, as given and serializable ([`DesignSpec`]): what a part file carries
//! so that `design merge` can redo the enumeration and write the same outputs, and what the
//! fingerprint hashes. [`Search`] is the same, parsed and checked.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::enumerate::{Enumeration, SearchSpace, enumerate};
use super::evaluate::EvalRules;
use super::exact::Exact;
use super::objective::{Objective, PhaseTolerance};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::params::GearTrainParams;
use crate::solve::SolveSettings;
use crate::stage::{Pair, PerStage, Stage};
use crate::sweep::Axis;
use crate::units::{Speed, SpeedUnit, Units};

/// The tool that computes a search, part of every fingerprint.
pub const TOOL: &str = concat!("gearphase ", env!("CARGO_PKG_VERSION"));

/// Most phases per set.
pub const MAX_PHASE_POINTS: usize = 10_000;

/// Most spread starts at the best phase.
pub const MAX_INITIAL_STATES: usize = 64;

crate::spelling::spelled! {
    /// The unit of the band's speed axis.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    #[strum(serialize_all = "kebab-case")]
    pub enum BandUnit for "band unit" {
        /// Omega, each set's own dimensionless mesh frequency.
        Omega,
        /// Input-shaft speed [rpm], the same for every set.
        Rpm,
        /// Stage-I mesh frequency [Hz], the same for every set.
        MeshHz,
    }
}

impl BandUnit {
    fn speed(self) -> SpeedUnit {
        match self {
            BandUnit::Omega => SpeedUnit::Omega,
            BandUnit::Rpm => SpeedUnit::Rpm,
            BandUnit::MeshHz => SpeedUnit::MeshHz,
        }
    }
}

/// The operating band as given: `START:END:N` (or one value) in `unit`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Band {
    pub unit: BandUnit,
    pub axis: String,
}

/// Every input of a search, as given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpec {
    /// The tool and version that computes it ([`TOOL`]).
    pub tool: String,
    /// Total ratio `z2 z4 / (z1 z3)` and its relative tolerance, as typed (exact rationals).
    pub ratio: String,
    pub ratio_tol: String,
    pub teeth_min: u32,
    pub teeth_max: u32,
    /// Stage-I ratio limits `A:B`.
    pub stage_ratio: Option<String>,
    pub max_centre_distance_mm: Option<f64>,
    /// The gear set every tooth set shares (its teeth replaced), as a preset TOML.
    pub gear_set: String,
    pub settings: SolveSettings,
    pub band: Band,
    pub phase_points: usize,
    pub objective: Objective,
    /// The judged response: 1 for `u1'`, 2 for `u3'`.
    pub stage: usize,
    pub phase_tol: PhaseTolerance,
    pub initial_states: usize,
    /// Sets in the ranked table and the report (and, screened, the only ones evaluated fully).
    pub top: usize,
    /// Leave out sets that provably cannot enter the top (docs/design-explorer.md).
    pub screen: bool,
}

/// A search ready to run: the spec parsed and checked.
#[derive(Debug, Clone)]
pub struct Search {
    pub spec: DesignSpec,
    pub params: GearTrainParams,
    pub space: SearchSpace,
    pub rules: EvalRules,
    band: Axis,
}

impl DesignSpec {
    /// The gear set's TOML for `params` (the form a preset file takes).
    pub fn gear_set_toml(params: &GearTrainParams) -> Result<String> {
        toml::to_string(params)
            .map_err(|e| Error::invalid("gear set", &params.name, &e.to_string()))
    }

    /// Parse and check every input.
    pub fn resolve(self) -> Result<Search> {
        if self.tool != TOOL {
            return Err(Error::invalid(
                "search",
                &self.tool,
                &format!("it was written by another version of the tool; this is {TOOL}"),
            ));
        }
        let ratio = Exact::parse("ratio", &self.ratio, false, false)?;
        let tolerance = Exact::parse("ratio-tol", &self.ratio_tol, true, true)?;
        let stage_ratio = match &self.stage_ratio {
            None => None,
            Some(t) => Some(parse_stage_ratio(t)?),
        };
        let space = SearchSpace {
            ratio,
            tolerance,
            teeth: [self.teeth_min, self.teeth_max],
            stage_ratio,
            max_centre_distance_mm: self.max_centre_distance_mm,
        };
        space.validate()?;
        let params =
            GearTrainParams::from_toml(&self.gear_set, Path::new("the search's gear set"))?;
        let band = Axis::parse_speed(self.band.unit.into(), &self.band.axis)?;
        if !(3..=MAX_PHASE_POINTS).contains(&self.phase_points) {
            return Err(Error::invalid(
                "phase-points",
                self.phase_points,
                &format!(
                    "a band objective needs 3 to {MAX_PHASE_POINTS} phases over the phasing range"
                ),
            ));
        }
        if !(1..=2).contains(&self.stage) {
            return Err(Error::invalid("stage", self.stage, "1 (u1') or 2 (u3')"));
        }
        if !(1..=MAX_INITIAL_STATES).contains(&self.initial_states) {
            return Err(Error::invalid(
                "initial-states",
                self.initial_states,
                &format!(
                    "must lie in 1..={MAX_INITIAL_STATES} (1: coexisting responses not assessed)"
                ),
            ));
        }
        if self.top == 0 {
            return Err(Error::invalid("top", 0, "must be at least 1"));
        }
        self.settings.validate()?;
        let rules = EvalRules {
            objective: self.objective,
            stage: Stage::at(self.stage - 1),
            phase_points: self.phase_points,
            phase_tolerance: self.phase_tol,
            initial_states: self.initial_states,
            settings: SolveSettings {
                keep_series: false,
                ..self.settings.clone()
            },
        };
        Ok(Search {
            spec: self,
            params,
            space,
            rules,
            band,
        })
    }
}

/// `A:B` as two exact stage-I ratio limits.
fn parse_stage_ratio(text: &str) -> Result<[Exact; 2]> {
    let Some((a, b)) = text.split_once(':') else {
        return Err(Error::invalid(
            "stage-ratio",
            format!("'{text}'"),
            "give the limits of the stage-I ratio z2/z1 as A:B (e.g. 1.5:2.5)",
        ));
    };
    Ok([
        Exact::parse("stage-ratio", a, false, false)?,
        Exact::parse("stage-ratio", b, false, false)?,
    ])
}

impl Search {
    /// The run's fingerprint: a hash of every input (the tool's version included).
    pub fn fingerprint(&self) -> String {
        crate::sweep::fingerprint(&self.spec)
    }

    /// The tooth sets.
    pub fn enumerate(&self) -> Result<Enumeration> {
        enumerate(&self.space, &self.params)
    }

    /// The gear set with `teeth`, built and checked.
    pub fn model(&self, teeth: &PerStage<Pair<u32>>) -> Result<Model> {
        let params = GearTrainParams {
            teeth: teeth.clone(),
            ..self.params.clone()
        };
        Model::new(&params)
    }

    /// The band in `model`'s Omega (rpm and Hz converted with its natural frequency).
    pub fn band(&self, model: &Model) -> Vec<f64> {
        let units = Units::of(model);
        self.band
            .values(0.0)
            .into_iter()
            .map(|value| {
                units.omega(Speed {
                    value,
                    unit: self.spec.band.unit.speed(),
                })
            })
            .collect()
    }

    /// Band points.
    pub fn band_points(&self) -> usize {
        self.band.len()
    }

    /// The band's values as given (in its unit).
    pub fn band_values(&self) -> Vec<f64> {
        self.band.values(0.0)
    }

    /// The physical scales of a set with `teeth` (its input gear's) and reference frequency
    /// `wn`.
    pub fn units(&self, teeth: &PerStage<Pair<u32>>, wn: f64) -> Units {
        Units {
            wn,
            z1: teeth[Stage::I].driver,
            b1: self.params.backlash_mm[0] * 1e-3,
        }
    }
}
