//! What a frequency sweep computes: the grid, how each point is started, and one result row.

use serde::{Deserialize, Serialize, Serializer};

use crate::error::{Error, Result};
use crate::measure::{Impact, Verdict};
use crate::spelling::spelled;
use crate::stage::{Keyed, PerStage};
use crate::steady::SteadyPath;

spelled! {
    /// How a row's steady state was started (docs/model.md section 8).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum Direction for "direction" {
        /// From the static equilibrium (or the given initial state) at every point.
        #[default]
        Independent,
        /// From the final state of the next lower Omega.
        Up,
        /// From the final state of the next higher Omega.
        Down,
    }
}

spelled! {
    /// Continuation along Omega: which passes to run.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    #[strum(serialize_all = "lowercase")]
    pub enum Continuation for "continuation" {
        Up,
        Down,
        Both,
    }
}

impl Continuation {
    pub fn directions(self) -> &'static [Direction] {
        match self {
            Continuation::Up => &[Direction::Up],
            Continuation::Down => &[Direction::Down],
            Continuation::Both => &[Direction::Up, Direction::Down],
        }
    }
}

/// When two steady states at the same point count as distinct (for `--initial-states`).
///
/// Two states are the same when their RMS (both stages) agree within `rms_relative` and, if both
/// are periodic, the last Poincare point of one lies within `poincare` (max-norm, dimensionless
/// state units: backlash `b1` for displacements, `b1` per unit `tau` for velocities) of some
/// Poincare point of the other (so a subharmonic orbit seen one system period later is the same
/// orbit). Non-periodic states are compared by RMS only, with the tolerance widened to twice
/// their halves difference when that is larger.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Distinctness {
    pub rms_relative: f64,
    pub poincare: f64,
}

impl Default for Distinctness {
    fn default() -> Self {
        Distinctness {
            rms_relative: 1e-2,
            poincare: 5e-2,
        }
    }
}

/// How the points of the grid are started.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Mode {
    /// Every point from the same initial state (the static equilibrium unless given).
    Independent,
    /// Sequential along Omega per phase, carrying the final state to the next Omega.
    Continuation(Continuation),
    /// `starts` spread initial states at every point; every distinct steady state is reported.
    MultiStart {
        starts: usize,
        distinct: Distinctness,
    },
}

/// A sweep grid: every Omega against every phase, started as `mode` says.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPlan {
    pub omegas: Vec<f64>,
    pub phases: Vec<f64>,
    pub mode: Mode,
}

impl SweepPlan {
    /// Check the grid: non-empty, finite, Omega > 0 and strictly increasing, phases distinct.
    pub fn validate(&self) -> Result<()> {
        if self.omegas.is_empty() {
            return Err(Error::invalid("omega", "[]", "need at least one Omega"));
        }
        if self.phases.is_empty() {
            return Err(Error::invalid("phase", "[]", "need at least one phase"));
        }
        if let Some(w) = self.omegas.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
            return Err(Error::invalid("omega", w, "must be a finite number > 0"));
        }
        if self.omegas.windows(2).any(|w| w[1] <= w[0]) {
            return Err(Error::invalid(
                "omega",
                format!("{:?}", self.omegas),
                "values must be strictly increasing",
            ));
        }
        if let Some(p) = self.phases.iter().find(|p| !p.is_finite()) {
            return Err(Error::invalid("phase", p, "must be finite"));
        }
        match self.mode {
            Mode::MultiStart { starts, distinct } => {
                if !(1..=10_000).contains(&starts) {
                    return Err(Error::invalid(
                        "initial-states",
                        starts,
                        "must lie in 1..=10000",
                    ));
                }
                for (name, v) in [
                    ("distinct RMS tolerance", distinct.rms_relative),
                    ("distinct Poincare tolerance", distinct.poincare),
                ] {
                    if !(v.is_finite() && v >= 0.0) {
                        return Err(Error::invalid(name, v, "must be a finite number >= 0"));
                    }
                }
            }
            Mode::Continuation(_) | Mode::Independent => {}
        }
        Ok(())
    }

    /// Grid points (Omega, phase) times continuation directions.
    pub fn points(&self) -> usize {
        self.omegas.len() * self.phases.len() * self.directions().len()
    }

    /// Steady-state solves the sweep needs.
    pub fn solves(&self) -> u64 {
        let starts = match self.mode {
            Mode::MultiStart { starts, .. } => starts as u64,
            _ => 1,
        };
        self.points() as u64 * starts
    }

    /// Directions the rows will carry.
    pub fn directions(&self) -> &'static [Direction] {
        match self.mode {
            Mode::Continuation(c) => c.directions(),
            _ => &[Direction::Independent],
        }
    }
}

/// One result of a sweep: the steady state at (Omega, phi) reached by one start. JSON keys
/// as the CSV's: `omega`, `phi`, `rms_u1_dot`, `rms_u3_dot`, ... (one per stage), `impact`,
/// `direction`, `start`, `found_by`, `periodic`, `steady`, `verdict`, `period_mesh_cycles`,
/// `stable`, `max_multiplier`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow {
    pub omega: f64,
    /// Phase as given (stage-II mesh cycles).
    pub phi: f64,
    /// RMS of each stage's mesh velocity.
    #[serde(flatten, serialize_with = "rms_keys")]
    pub rms: PerStage<f64>,
    /// Impact regime of each stage (null for a `diverged` start, whose RMS is NaN: null in
    /// JSON, empty in the CSV).
    pub impact: PerStage<Option<Impact>>,
    pub direction: Direction,
    /// Index of the first initial state that reached this steady state (0 = the default start).
    pub start: usize,
    /// How many of the initial states reached it.
    pub found_by: usize,
    pub periodic: bool,
    /// How the steady state was found (`march`, `shoot`, `auto-shoot`, `auto-march`).
    pub steady: SteadyPath,
    /// The steady-state verdict (docs/verdict.md) and the period in stage-I mesh cycles.
    pub verdict: Verdict,
    pub period_mesh_cycles: Option<u32>,
    /// For a shot orbit (`steady` `shoot` or `auto-shoot`): whether it is stable and its
    /// largest Floquet multiplier's modulus (an unstable one is not what marching reaches);
    /// null for a marched row.
    pub stable: Option<bool>,
    pub max_multiplier: Option<f64>,
    /// State at the end of the record, for continuation and resuming (not part of the output).
    #[serde(skip)]
    pub final_state: Option<crate::solve::StateVector>,
    /// Grid indices (not part of the output).
    #[serde(skip)]
    pub i_omega: usize,
    #[serde(skip)]
    pub i_phi: usize,
}

/// `rms_u1_dot`, `rms_u3_dot`, ...
fn rms_keys<S: Serializer>(rms: &PerStage<f64>, s: S) -> std::result::Result<S::Ok, S::Error> {
    Keyed::new(rms, |stage| stage.mesh_key("rms_", "_dot")).serialize(s)
}

impl SweepRow {
    /// Canonical output order: direction, Omega, phase, start.
    pub fn sort_key(&self) -> (Direction, usize, usize, usize) {
        (self.direction, self.i_omega, self.i_phi, self.start)
    }
}
