//! The period map `P`: the state at the start of a system period carried over `k` system
//! periods by the exact engine, with its exact derivative when asked.

use nalgebra::Matrix6;

use super::monodromy::{Exponentials, Graze, MonodromyObserver, TeClock};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::solve::{
    Batch, DIVERGENCE_LIMIT, Engine, Observer, OperatingPoint, SimState, Simulation, SolveSettings,
    Steady,
};

/// `P(y0)` and, from [`PeriodMap::with_monodromy`], `dP/dy0`, `dP/dOmega` (without static
/// transmission error) and the slowest crossing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapImage {
    pub y: [f64; 6],
    pub monodromy: Option<Matrix6<f64>>,
    /// `dP/dOmega` at fixed `y0`, exact (see `monodromy::OmegaDerivative`); `None` with
    /// static transmission error.
    pub omega_derivative: Option<[f64; 6]>,
    pub slowest_crossing: Option<Graze>,
}

/// The map over `k` system periods at one operating point, reusing one exact engine.
pub struct PeriodMap<'m> {
    model: &'m Model,
    op: OperatingPoint,
    settings: SolveSettings,
    sim: Simulation<'m>,
    clock: TeClock,
    cycles: f64,
    exps: Exponentials,
}

impl<'m> PeriodMap<'m> {
    /// The map over `period_multiple` system periods of `model` at `op`, on an exact engine of
    /// its own ([`Batch::period_map`] shares the engine's parts between runs).
    /// `settings` give the sample grid of [`PeriodMap::observe`]'s observers (the engine is
    /// always the exact one, the initial state is the map's argument).
    pub fn new(
        model: &'m Model,
        op: OperatingPoint,
        period_multiple: u32,
        settings: &SolveSettings,
    ) -> Result<Self> {
        let settings = map_settings(period_multiple, settings)?;
        let sim = Simulation::new(model, op, &settings)?;
        Ok(Self::on(model, op, period_multiple, settings, sim))
    }

    /// The map on the simulation `sim` of `model` at `op`, built with `settings`.
    fn on(
        model: &'m Model,
        op: OperatingPoint,
        period_multiple: u32,
        settings: SolveSettings,
        sim: Simulation<'m>,
    ) -> Self {
        let sched = sim.engine.schedule();
        let clock = TeClock {
            te: model
                .te
                .to_array()
                .expect("the period map is written for two stages"),
            ratio: sched.ratio,
            phase: sched.phase,
            dtau_dc: 2.0 * std::f64::consts::PI / op.omega,
        };
        let cycles = sched.period * period_multiple as f64;
        PeriodMap {
            model,
            op,
            settings,
            sim,
            clock,
            cycles,
            exps: Exponentials::default(),
        }
    }

    pub fn model(&self) -> &'m Model {
        self.model
    }

    pub fn operating_point(&self) -> OperatingPoint {
        self.op
    }

    /// The settings the engine was built with (the exact engine, no initial state).
    pub fn settings(&self) -> &SolveSettings {
        &self.settings
    }

    /// The system period in stage-I mesh cycles.
    pub fn system_period(&self) -> u32 {
        self.sim.period()
    }

    /// Length of the map in stage-I mesh cycles (`k` system periods).
    pub fn cycles(&self) -> f64 {
        self.cycles
    }

    /// `P(y0)`.
    pub fn map(&mut self, y0: [f64; 6]) -> Result<[f64; 6]> {
        self.run(y0, false).map(|im| im.y)
    }

    /// `P(y0)` with the exact monodromy `dP/dy0`.
    pub fn with_monodromy(&mut self, y0: [f64; 6]) -> Result<MapImage> {
        self.run(y0, true)
    }

    /// Run the map from `y0` with `obs` watching; the state it ends in.
    pub fn observe(&mut self, y0: [f64; 6], obs: &mut dyn Observer) -> Result<SimState> {
        self.observe_over(y0, 1, obs)
    }

    /// [`PeriodMap::observe`] over `maps` applications of the map.
    pub fn observe_over(
        &mut self,
        y0: [f64; 6],
        maps: u32,
        obs: &mut dyn Observer,
    ) -> Result<SimState> {
        self.restart(y0)?;
        self.sim.advance_to(self.cycles * maps as f64, Some(obs))?;
        Ok(self.sim.state)
    }

    /// The leg of the map from `from` to `to` stage-I cycles after its start, from `y0` at
    /// `from` (multiple shooting: the orbit as several legs), with the leg's exact
    /// monodromy when asked (its slowest crossing's `cycles` counted from the map's start).
    pub fn leg(&mut self, from: f64, to: f64, y0: [f64; 6], monodromy: bool) -> Result<MapImage> {
        self.run_over(from, to, y0, monodromy)
    }

    /// Run the legs `(from, to, y0)` one after the other with `obs` watching (each from its
    /// own start state); the state the last ends in.
    pub fn observe_legs(
        &mut self,
        legs: &[(f64, f64, [f64; 6])],
        obs: &mut dyn Observer,
    ) -> Result<SimState> {
        for &(from, to, y0) in legs {
            self.restart_at(from, y0)?;
            self.sim.advance_to(to, Some(&mut *obs))?;
        }
        Ok(self.sim.state)
    }

    /// Put the engine at `c = 0` in state `y0`: the schedule is periodic, so every map starts
    /// there.
    fn restart(&mut self, y0: [f64; 6]) -> Result<()> {
        self.restart_at(0.0, y0)
    }

    /// Put the engine at `c` stage-I cycles in state `y0`.
    fn restart_at(&mut self, c: f64, y0: [f64; 6]) -> Result<()> {
        check_state(&y0)?;
        let e = self
            .model
            .transmission_error(self.sim.engine.schedule().mesh_states(c));
        let contact = [
            self.model.contact_of(0, y0[0] - e[0]),
            self.model.contact_of(1, y0[2] - e[1]),
        ];
        self.sim.state = SimState {
            c,
            y: y0.into(),
            contact: contact.into(),
        };
        Ok(())
    }

    fn run(&mut self, y0: [f64; 6], monodromy: bool) -> Result<MapImage> {
        self.run_over(0.0, self.cycles, y0, monodromy)
    }

    fn run_over(&mut self, from: f64, to: f64, y0: [f64; 6], monodromy: bool) -> Result<MapImage> {
        self.restart_at(from, y0)?;
        if !monodromy {
            self.sim.advance_to(to, None)?;
            return Ok(MapImage {
                y: self.sim.state.y.fixed::<6>(),
                monodromy: None,
                omega_derivative: None,
                slowest_crossing: None,
            });
        }
        let omega = Some(self.op.omega);
        let mut obs = MonodromyObserver::new(self.model, self.clock, 0.0, &mut self.exps, omega);
        self.sim.advance_to(to, Some(&mut obs))?;
        let (m, omega_derivative, slowest) = obs.finish(&self.sim.state.y.fixed::<6>());
        Ok(MapImage {
            y: self.sim.state.y.fixed::<6>(),
            monodromy: Some(m),
            omega_derivative,
            slowest_crossing: slowest,
        })
    }
}

impl<'m> Batch<'m> {
    /// [`PeriodMap::new`] for the batch's model, on the batch's shared engine parts.
    pub fn period_map(
        &self,
        op: OperatingPoint,
        period_multiple: u32,
        settings: &SolveSettings,
    ) -> Result<PeriodMap<'m>> {
        let settings = map_settings(period_multiple, settings)?;
        let sim = self.simulation(op, &settings)?;
        Ok(PeriodMap::on(
            self.model(),
            op,
            period_multiple,
            settings,
            sim,
        ))
    }
}

/// The settings of a map's engine: the exact one, no initial state, marching; the rest as
/// given. Refuses a period multiple of 0.
fn map_settings(period_multiple: u32, settings: &SolveSettings) -> Result<SolveSettings> {
    if period_multiple == 0 {
        return Err(Error::invalid(
            "period_multiple",
            0,
            "must be a whole number >= 1 (system periods per orbit)",
        ));
    }
    Ok(SolveSettings {
        engine: Engine::Exact,
        initial: None,
        steady: Steady::March,
        ..settings.clone()
    })
}

/// A state the engine accepts: finite and within the divergence limit.
fn check_state(y: &[f64; 6]) -> Result<()> {
    if y.iter().all(|v| v.abs() <= DIVERGENCE_LIMIT) {
        return Ok(());
    }
    Err(Error::invalid(
        "orbit start state",
        format!("{y:?}"),
        &format!("all six values must be finite and within +-{DIVERGENCE_LIMIT:e}"),
    ))
}
