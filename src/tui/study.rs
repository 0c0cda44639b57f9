//! The study: the gear set and operating point the user explores, the solver settings, and
//! the model built for them. Only an accepted edit changes it; the model of an edited gear set
//! arrives from the model worker ([`super::worker::model`]).

use std::sync::Arc;

use crate::params::GearTrainParams;
use crate::report::Theory;
use crate::solve::Phases;
use crate::{Model, OperatingPoint, SolveSettings};

use super::fields::Field;
use super::panes::harmonics::Excitation;
use super::worker::model::Built;

/// The map's Omega range by default: the paper's range around the primary resonances.
pub const MAP_OMEGA: [f64; 2] = [0.3, 1.8];
/// Omega points of the map and phases over the complete range.
pub const MAP_OMEGAS: usize = 48;
pub const MAP_PHASES: usize = 16;

/// The Omega range of the map: typed, or following the operating point (it moves to keep
/// the operating point inside, keeping its ratio `hi/lo`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapRange {
    pub lo: f64,
    pub hi: f64,
    pub follows: bool,
}

impl Default for MapRange {
    fn default() -> Self {
        MapRange {
            lo: MAP_OMEGA[0],
            hi: MAP_OMEGA[1],
            follows: true,
        }
    }
}

impl MapRange {
    pub fn contains(&self, omega: f64) -> bool {
        (self.lo..=self.hi).contains(&omega)
    }

    /// Which side of the range `omega` lies, if outside.
    pub fn side(&self, omega: f64) -> Option<&'static str> {
        if omega < self.lo {
            Some("below")
        } else if omega > self.hi {
            Some("above")
        } else {
            None
        }
    }

    /// The range that holds `omega`: this one, or, when it follows the operating point and
    /// `omega` is outside, the range of the same ratio centred on it (geometrically).
    pub fn following(self, omega: f64) -> MapRange {
        if !self.follows || self.contains(omega) {
            return self;
        }
        let half = (self.hi / self.lo).sqrt();
        MapRange {
            lo: round3(omega / half),
            hi: round3(omega * half),
            follows: true,
        }
    }

    /// The map's Omega grid.
    pub fn omegas(&self) -> Vec<f64> {
        let n = MAP_OMEGAS;
        (0..n)
            .map(|i| self.lo + (self.hi - self.lo) * i as f64 / (n - 1) as f64)
            .collect()
    }
}

/// `op` with one phase per intermediate shaft of `model` (the first ones kept, a shaft added
/// by a new stage count at 0), at their canonical representative on its phase torus.
fn fit_phases(op: OperatingPoint, model: &Model) -> OperatingPoint {
    let shafts = model.stages().saturating_sub(1);
    let mut phases = op.phases.as_slice().to_vec();
    phases.resize(shafts, 0.0);
    let phases = Phases::from_slice(&phases).unwrap_or(Phases::NONE);
    OperatingPoint::with_phases(op.omega, phases).canonical(model)
}

/// `x` to three significant digits (a range that reads well).
fn round3(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    let scale = 10f64.powi(2 - x.log10().floor() as i32);
    (x * scale).round() / scale
}

/// A model being built for the edited gear set.
#[derive(Debug, Clone, PartialEq)]
pub struct Building {
    pub id: u64,
    /// The row whose edit asked for it (none for a preset), and the text typed (to reopen the
    /// box on a refusal).
    pub field: Option<Field>,
    pub typed: Option<String>,
    /// What to say once the model is there (`preset ratio2 loaded`).
    pub note: Option<String>,
    /// The phase to take with the model (a design set opened at its best phase).
    pub phase: Option<f64>,
}

#[derive(Debug, Clone)]
pub struct Study {
    /// The gear set as edited: what the Parameters pane shows. `model.params` unless
    /// `building` is set.
    pub params: GearTrainParams,
    /// The last model built and what is known of it before any simulation.
    pub model: Arc<Model>,
    pub theory: Arc<Theory>,
    /// The harmonic picture of the first shaft (none for a single pair).
    pub excitation: Option<Arc<Excitation>>,
    /// Current operating point, phase in its canonical range.
    pub op: OperatingPoint,
    pub settings: SolveSettings,
    pub map_range: MapRange,
    pub building: Option<Building>,
    next_id: u64,
    /// The gear set last exported (or started with): quitting with another one asks first
    /// (the exports' `#` lines hold it; nothing else keeps an edited gear set).
    pub saved: GearTrainParams,
}

impl Study {
    /// The study of a built model at `op` (reduced to the canonical phase).
    pub fn new(built: Built, op: OperatingPoint, settings: SolveSettings) -> Self {
        let op = fit_phases(op, &built.model);
        let params = built.model.params.clone();
        Study {
            saved: params.clone(),
            params,
            model: built.model,
            theory: built.theory,
            excitation: built.excitation,
            op,
            settings,
            map_range: MapRange::default().following(op.omega),
            building: None,
            next_id: 0,
        }
    }

    /// Ask for a model of `params`, edited as `building` says (its id is set here).
    pub fn build(&mut self, params: GearTrainParams, building: Building) {
        self.next_id += 1;
        self.params = params;
        self.building = Some(Building {
            id: self.next_id,
            ..building
        });
    }

    /// Take a built model: the phase is reduced to its new range.
    pub fn adopt(&mut self, built: Built) {
        self.op = fit_phases(self.op, &built.model);
        self.params = built.model.params.clone();
        self.model = built.model;
        self.theory = built.theory;
        self.excitation = built.excitation;
        self.building = None;
    }

    /// Give up the gear set being built: back to the model's.
    pub fn revert(&mut self) {
        self.params = self.model.params.clone();
        self.building = None;
    }

    /// Set the operating point (already checked), phase reduced to its canonical range.
    pub fn set_point(&mut self, op: OperatingPoint) {
        self.op = fit_phases(op, &self.model);
    }

    /// Whether the gear set differs from the one last exported (or started with).
    pub fn unsaved(&self) -> bool {
        self.params != self.saved
    }

    /// The number of stages of the model.
    pub fn stages(&self) -> usize {
        self.model.stages()
    }

    /// The system period of the model in stage-I mesh cycles (the phase torus's group order).
    pub fn period(&self) -> f64 {
        self.model.system_period_cycles() as f64
    }

    /// The phases of the map's grid.
    pub fn map_phases(&self) -> Vec<f64> {
        self.model.phasing.grid(MAP_PHASES)
    }

    /// The Omega range of the branch view: the map's, widened to hold the operating point (by
    /// 10 % beyond it).
    pub fn branch_range(&self) -> [f64; 2] {
        let r = self.map_range;
        [r.lo.min(0.9 * self.op.omega), r.hi.max(1.1 * self.op.omega)]
    }
}

/// Refuse a train the dashboard cannot simulate yet: its live view, time and spectrum panes
/// hold two stages, whatever the engine (the command line's Runge-Kutta engine runs 1 to 4).
pub fn require_simulated(model: &Model) -> crate::Result<()> {
    if model.stages() == crate::solve::SIMULATED_STAGES {
        return Ok(());
    }
    Err(crate::Error::invalid(
        "teeth",
        match model.stages() {
            1 => "1 stage".to_string(),
            n => format!("{n} stages"),
        },
        "the dashboard simulates two-stage trains; a train of 1, 3 or 4 stages is not yet \
         simulated here (`gearphase simulate --engine rk` runs it)",
    ))
}
