//! Solving the model: the engines, a simulation and its settings (docs/model.md section 5); the
//! steady state built on them is the `steady` layer's.

mod batch;
pub mod cancel;
pub mod cost;
pub mod exact;
mod observer;
mod point;
pub mod rk;
pub(crate) mod round;
mod sample;
mod schedule;
mod stiffness_trace;

pub use crate::model::{MAX_STATE, Staged, StateVector};
pub use batch::Batch;
pub use cancel::Cancel;
pub use exact::{ExactEngine, exact_engine};
pub use observer::{Half, Observer, Segment, SegmentIntegrals};
pub use point::{MAX_OMEGA, OperatingPoint, Phases};
pub use rk::{RkEngine, rk_engine};
pub use sample::Sample;
pub use schedule::{MeshSchedule, Piece};
pub use stiffness_trace::{MeshStiffnessSample, StiffnessSample};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Hint, Result};
use crate::model::{Contact, Model};
use exact::OmegaCache;

pub use crate::choices::{Engine, RmsMethod, Steady};

/// The dynamic state and where it is: absolute stage-I mesh cycles `c`, `y = [u, u']`
/// (velocities in `d/dtau`; `[u1, u2, u3, u1', u2', u3']` for two stages), contact region per
/// stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimState {
    pub c: f64,
    pub y: StateVector,
    pub contact: Staged<Contact>,
}

impl SimState {
    /// At `c` in state `y`, each stage's contact region that of `model`'s backlash function.
    pub fn at(model: &Model, c: f64, y: StateVector) -> Self {
        let contact = initial_contact(model, &y);
        SimState { c, y, contact }
    }
}

/// The contact regions of `y` at rest positions, without transmission error (the engines take
/// it from the start time themselves).
fn initial_contact(model: &Model, y: &StateVector) -> Staged<Contact> {
    Staged::from_fn(model.stages(), |j| {
        model.contact_of(j, y.displacement(2 * j))
    })
}

/// An engine: advances a state through the mesh schedule to a given time.
pub trait Propagator {
    fn schedule(&self) -> &MeshSchedule;
    /// Advance `state` to `c_end` stage-I cycles, handing every segment to `obs`.
    fn run(
        &mut self,
        state: &mut SimState,
        c_end: f64,
        obs: Option<&mut dyn Observer>,
    ) -> Result<()>;
}

/// Largest dimensionless displacement or velocity accepted before the run is declared diverged.
pub const DIVERGENCE_LIMIT: f64 = 1e6;

/// Stop with the place of the blow-up if `y` is non-finite or huge.
#[inline]
pub(crate) fn check_finite(y: &[f64], c: f64, dtau_dc: f64) -> Result<()> {
    // the common case in one pass of comparisons (a NaN fails `<=`)
    if y.iter().all(|v| v.abs() <= DIVERGENCE_LIMIT) {
        return Ok(());
    }
    diverged(y, c, dtau_dc)
}

/// The error for a state that [`check_finite`] refused.
#[cold]
fn diverged(y: &[f64], c: f64, dtau_dc: f64) -> Result<()> {
    let dof = y.len() / 2;
    for (i, v) in y.iter().enumerate() {
        if !v.is_finite() || v.abs() > DIVERGENCE_LIMIT {
            let place = coordinate_name(i % dof, dof);
            let what = if i < dof { "displacement" } else { "velocity" };
            return Err(Error::Diverged {
                tau: c * dtau_dc,
                place: place.to_string(),
                what: format!("{what} = {v:e} (limit {DIVERGENCE_LIMIT:e})"),
            });
        }
    }
    Ok(())
}

/// The name of coordinate `k` of a train of `dof` coordinates, for messages: "stage I (u1)",
/// "intermediate shaft (u2)", ... (two stages: as they always read).
fn coordinate_name(k: usize, dof: usize) -> String {
    if k.is_multiple_of(2) {
        format!(
            "stage {} (u{})",
            crate::stage::Stage::at(k / 2).roman(),
            k + 1
        )
    } else if dof == 3 {
        format!("intermediate shaft (u{})", k + 1)
    } else {
        format!("intermediate shaft {} (u{})", k / 2 + 1, k + 1)
    }
}

/// Settings of a steady-state run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolveSettings {
    pub engine: Engine,
    /// Transient discarded, at least this many stage-I cycles (rounded up to whole system periods).
    pub transient_cycles: u32,
    /// Record, at least this many stage-I cycles (rounded up to whole system periods, at least two).
    pub record_cycles: u32,
    /// Uniform samples per stage-I cycle for RMS, series and spectra.
    pub samples_per_cycle: u32,
    /// Runge-Kutta steps per stage-I cycle (before splitting at switching instants).
    pub steps_per_cycle: u32,
    /// Keep the sampled time series (for CSV, spectra, views).
    pub keep_series: bool,
    /// Initial state `[u, u']` (`[u1, u2, u3, u1', u2', u3']` for two stages); static
    /// equilibrium when absent.
    pub initial: Option<StateVector>,
    /// RMS sampled uniformly or integrated exactly.
    #[serde(default)]
    pub rms: RmsMethod,
    /// Marching, shooting or automatic; left out of the JSON form when marching, so the
    /// fingerprints of marched runs (sweep journals) stay as they were.
    #[serde(default = "Steady::absent", skip_serializing_if = "Steady::is_march")]
    pub steady: Steady,
}

impl Default for SolveSettings {
    fn default() -> Self {
        SolveSettings {
            engine: Engine::Exact,
            transient_cycles: 300,
            record_cycles: 200,
            samples_per_cycle: 512,
            steps_per_cycle: 512,
            keep_series: false,
            initial: None,
            rms: RmsMethod::Sampled,
            steady: Steady::default(),
        }
    }
}

impl SolveSettings {
    pub fn validate(&self) -> Result<()> {
        if self.record_cycles == 0 {
            return Err(Error::invalid("record_cycles", 0, "must be >= 1"));
        }
        if !(4..=1_000_000).contains(&self.samples_per_cycle) {
            return Err(Error::invalid(
                "samples_per_cycle",
                self.samples_per_cycle,
                "must lie in 4..=1000000",
            ));
        }
        if !(4..=1_000_000).contains(&self.steps_per_cycle) {
            return Err(Error::invalid(
                "steps_per_cycle",
                self.steps_per_cycle,
                "must lie in 4..=1000000",
            ));
        }
        if self.engine == Engine::Rk && self.steady == Steady::Shoot {
            return Err(Error::invalid(
                "steady-state mode",
                self.steady,
                "shoot uses the exact engine's period map",
            )
            .hinted([
                Hint::Engine(Engine::Exact),
                Hint::SteadyMode(Steady::Auto),
                Hint::SteadyMode(Steady::March),
            ]));
        }
        if let Some(y) = self.initial
            && y.iter()
                .any(|v| !v.is_finite() || v.abs() > DIVERGENCE_LIMIT)
        {
            return Err(Error::invalid(
                "initial state",
                format!("{y:?}"),
                &format!(
                    "all values must be finite and within +-{DIVERGENCE_LIMIT:e} \
                     (dimensionless: half clearances, or per tau; beyond it a state counts \
                     as diverged)"
                ),
            ));
        }
        Ok(())
    }

    /// These settings with the steady-state mode `march`, for a caller that needs the marched
    /// state itself (a branch's or an orbit's start).
    pub fn marching(&self) -> Self {
        SolveSettings {
            steady: Steady::March,
            ..self.clone()
        }
    }

    /// Transient and record lengths in stage-I cycles for a system period of `period` cycles.
    pub fn window(&self, period: u32) -> (u64, u64) {
        let p = period.max(1) as u64;
        let transient = (self.transient_cycles as u64).div_ceil(p) * p;
        let record = (self.record_cycles as u64).div_ceil(p).max(2) * p;
        (transient, record)
    }
}

/// The stage count the exact engine simulates today (the Runge-Kutta engine runs 1 to 4).
pub const SIMULATED_STAGES: usize = 2;

/// Refuse a train the chosen engine cannot yet run: the Runge-Kutta engine runs 1 to 4 stages,
/// the exact engine two.
pub fn require_simulated(model: &Model, engine: Engine) -> Result<()> {
    if engine == Engine::Rk || model.stages() == SIMULATED_STAGES {
        return Ok(());
    }
    Err(Error::invalid(
        "engine",
        format!(
            "exact on {} stage{}",
            model.stages(),
            if model.stages() == 1 { "" } else { "s" }
        ),
        "the exact engine simulates two-stage trains (four tooth counts); a train of 1, 3 or \
         4 stages runs on the Runge-Kutta engine",
    )
    .hinted([Hint::Engine(Engine::Rk)]))
}

/// Build the engine chosen in `settings` for `model` at `op`, on the exact engine's shared
/// parts of `cache` when given (a batch's).
fn engine<'m>(
    model: &'m Model,
    op: OperatingPoint,
    settings: &SolveSettings,
    cache: Option<&OmegaCache>,
) -> Box<dyn Propagator + 'm> {
    match settings.engine {
        Engine::Rk => rk_engine(model, op.omega, &op.phases, settings.steps_per_cycle),
        Engine::Exact => exact_engine(model, op.omega, op.phase(), settings, cache),
    }
}

/// A running simulation: an engine and its state, advanced on demand (the dashboard streams it).
pub struct Simulation<'m> {
    pub engine: Box<dyn Propagator + 'm>,
    pub state: SimState,
}

impl<'m> Simulation<'m> {
    /// Start at `c = 0` from `settings.initial` or the static equilibrium, on engine parts of
    /// its own ([`Batch::simulation`] shares them between runs).
    pub fn new(model: &'m Model, op: OperatingPoint, settings: &SolveSettings) -> Result<Self> {
        batch::start(model, op, settings, None)
    }

    /// Advance to absolute time `c_end` stage-I cycles.
    pub fn advance_to(&mut self, c_end: f64, obs: Option<&mut dyn Observer>) -> Result<()> {
        self.engine.run(&mut self.state, c_end, obs)
    }

    /// System period in stage-I cycles.
    pub fn period(&self) -> u32 {
        self.engine.schedule().period as u32
    }
}
