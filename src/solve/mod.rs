//! Solving the model: engines, the steady-state driver and its settings (docs/model.md section 5).

pub mod cancel;
pub mod cost;
pub mod exact;
mod observer;
pub mod rk;
pub(crate) mod round;
mod schedule;
mod stiffness_trace;

pub use exact::{ExactEngine, OmegaCache, exact_engine};
pub use observer::{Half, Observer, Segment, SegmentIntegrals};
pub use rk::RkEngine;
pub use schedule::{MeshSchedule, Piece};
pub use stiffness_trace::{MeshStiffnessSample, StiffnessSample};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::measure::{Recorder, SteadyState};
use crate::model::{Contact, Model};

crate::spelling::spelled! {
    /// Which engine integrates the equations of motion.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum Engine for "engine" {
        /// Exact piecewise-linear propagation (matrix exponentials), the fast default.
        #[default]
        Exact,
        /// Classical Runge-Kutta, the reference.
        Rk,
    }
}

crate::spelling::spelled! {
    /// How the RMS over the record is measured (docs/model.md section 6.1).
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum RmsMethod for "RMS method" {
        /// Uniform samples (`samples_per_cycle` per stage-I cycle from the window start).
        #[default]
        Sampled,
        /// Integrated exactly per segment (exact engine only; the RK engine samples).
        Exact,
    }
}

crate::spelling::spelled! {
    /// How a steady state is found (docs/orbits.md, "Steady states by shooting").
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
    #[strum(serialize_all = "lowercase")]
    pub enum Steady for "steady-state mode" {
        /// March through the whole transient and record ([`steady_state`]).
        March,
        /// March a short transient, then shoot the periodic orbit; fail if shooting fails.
        Shoot,
        /// March, shooting once the marched states repeat; keep the orbit only when it is stable
        /// and marching reaches it, otherwise march on, the transient lengthened while the
        /// record has not settled (the default: the settled answer).
        #[default]
        Auto,
    }
}

impl Steady {
    pub fn is_march(&self) -> bool {
        *self == Steady::March
    }

    /// The mode of a settings file that names none: marching, the mode such files were
    /// written with before `auto` became the default (and the one left out of the JSON form).
    pub fn absent() -> Steady {
        Steady::March
    }
}

/// The dynamic state and where it is: absolute stage-I mesh cycles `c`,
/// `y = [u1, u2, u3, u1', u2', u3']` (velocities in `d/dtau`), contact region per stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimState {
    pub c: f64,
    pub y: [f64; 6],
    pub contact: [Contact; 2],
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
pub(crate) fn check_finite(y: &[f64; 6], c: f64, dtau_dc: f64) -> Result<()> {
    // the common case in one pass of comparisons (a NaN fails `<=`)
    if y.iter().all(|v| v.abs() <= DIVERGENCE_LIMIT) {
        return Ok(());
    }
    diverged(y, c, dtau_dc)
}

/// The error for a state that [`check_finite`] refused.
#[cold]
fn diverged(y: &[f64; 6], c: f64, dtau_dc: f64) -> Result<()> {
    for (i, v) in y.iter().enumerate() {
        if !v.is_finite() || v.abs() > DIVERGENCE_LIMIT {
            let place = ["stage I (u1)", "intermediate shaft (u2)", "stage II (u3)"][i % 3];
            let what = if i < 3 { "displacement" } else { "velocity" };
            return Err(Error::Diverged {
                tau: c * dtau_dc,
                place: place.to_string(),
                what: format!("{what} = {v:e} (limit {DIVERGENCE_LIMIT:e})"),
            });
        }
    }
    Ok(())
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
    /// Initial state `[u1, u2, u3, u1', u2', u3']`; static equilibrium when absent.
    pub initial: Option<[f64; 6]>,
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
                "shoot uses the exact engine's period map: use --engine exact, or --steady \
                 march or auto (which marches with the Runge-Kutta engine) with --engine rk",
            ));
        }
        if let Some(y) = self.initial
            && y.iter()
                .any(|v| !v.is_finite() || v.abs() > DIVERGENCE_LIMIT)
        {
            return Err(Error::invalid(
                "initial state",
                format!("{y:?}"),
                &format!(
                    "all six values must be finite and within +-{DIVERGENCE_LIMIT:e} \
                     (dimensionless: half clearances, or per tau; beyond it a state counts \
                     as diverged)"
                ),
            ));
        }
        Ok(())
    }

    /// Transient and record lengths in stage-I cycles for a system period of `period` cycles.
    pub fn window(&self, period: u32) -> (u64, u64) {
        let p = period.max(1) as u64;
        let transient = (self.transient_cycles as u64).div_ceil(p) * p;
        let record = (self.record_cycles as u64).div_ceil(p).max(2) * p;
        (transient, record)
    }
}

/// Largest dimensionless mesh frequency `Omega` accepted: the top of
/// [`crate::model::NATURAL_FREQUENCY_RANGE`], above which the mesh excites no mode.
pub const MAX_OMEGA: f64 = 1e3;

/// An operating point: dimensionless mesh frequency `Omega` and phase `phi` (stage-II cycles).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperatingPoint {
    pub omega: f64,
    pub phase: f64,
}

impl OperatingPoint {
    pub fn new(omega: f64, phase: f64) -> Self {
        OperatingPoint { omega, phase }
    }

    pub fn validate(&self) -> Result<()> {
        if !(self.omega.is_finite() && self.omega > 0.0 && self.omega <= MAX_OMEGA) {
            return Err(Error::invalid(
                "omega",
                self.omega,
                "dimensionless mesh frequency must be a finite number > 0 and <= 1000 (the \
                 highest natural frequency a model may have, docs/limits.md)",
            ));
        }
        if !self.phase.is_finite() {
            return Err(Error::invalid(
                "phase",
                self.phase,
                "must be a finite number (stage-II mesh cycles)",
            ));
        }
        Ok(())
    }
}

/// Build the engine chosen in `settings` for `model` at `op`.
pub fn engine<'m>(
    model: &'m Model,
    op: OperatingPoint,
    settings: &SolveSettings,
    cache: Option<&OmegaCache>,
) -> Box<dyn Propagator + 'm> {
    match settings.engine {
        Engine::Rk => Box::new(RkEngine::new(
            model,
            op.omega,
            op.phase,
            settings.steps_per_cycle,
        )),
        Engine::Exact => exact_engine(model, op.omega, op.phase, settings, cache),
    }
}

/// A running simulation: an engine and its state, advanced on demand (the dashboard streams it).
pub struct Simulation<'m> {
    pub engine: Box<dyn Propagator + 'm>,
    pub state: SimState,
}

impl<'m> Simulation<'m> {
    /// Start at `c = 0` from `settings.initial` or the static equilibrium.
    pub fn new(model: &'m Model, op: OperatingPoint, settings: &SolveSettings) -> Result<Self> {
        Self::new_in(model, op, settings, None)
    }

    /// [`Simulation::new`] with the exact engine's Omega-only parts from `cache` (a grid's).
    pub fn new_in(
        model: &'m Model,
        op: OperatingPoint,
        settings: &SolveSettings,
        cache: Option<&OmegaCache>,
    ) -> Result<Self> {
        op.validate()?;
        settings.validate()?;
        cost::check_run(model, op, settings)?;
        if settings.engine == Engine::Rk {
            rk::check_step(model, op.omega, settings.steps_per_cycle)?;
        }
        let y = settings.initial.unwrap_or_else(|| model.static_state());
        let contact = [
            Contact::of(y[0], model.beta[0]),
            Contact::of(y[2], model.beta[1]),
        ];
        Ok(Simulation {
            engine: engine(model, op, settings, cache),
            state: SimState { c: 0.0, y, contact },
        })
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

/// Steady-state response at one operating point: discard the transient, record whole system
/// periods, measure RMS, impact regime and periodicity.
pub fn steady_state(
    model: &Model,
    op: OperatingPoint,
    settings: &SolveSettings,
) -> Result<SteadyState> {
    steady_state_in(model, op, settings, None)
}

/// [`steady_state`] with the exact engine's Omega-only parts from `cache`: the grid runner
/// shares them between the points of one Omega (the same results, to the bit).
pub fn steady_state_in(
    model: &Model,
    op: OperatingPoint,
    settings: &SolveSettings,
    cache: Option<&OmegaCache>,
) -> Result<SteadyState> {
    let mut sim = Simulation::new_in(model, op, settings, cache)?;
    let period = sim.period();
    let (transient, record) = settings.window(period);
    sim.advance_to(transient as f64, None)?;
    let mut rec = Recorder::new(model, op, transient as f64, record, period, settings);
    sim.advance_to((transient + record) as f64, Some(&mut rec))?;
    Ok(rec.finish(sim.state, transient))
}
