//! A batch of runs of one model: the context that holds the engines' shared parts, so that the
//! runs of a grid, a phase curve or a point's march and period maps build them once.

use std::sync::{Arc, Mutex};

use super::exact::OmegaCache;
use super::{Engine, OperatingPoint, RmsMethod, SimState, Simulation, SolveSettings, cost, rk};
use crate::error::{Error, Result};
use crate::model::Model;

/// The settings the exact engine's shared parts depend on: samples per cycle and RMS method.
type CacheKey = (u32, RmsMethod);

/// Runs of one model that share the exact engine's parts: its systems (which carry no Omega)
/// and, per Omega, its sample tables and substep exponentials. Runs made from one batch reuse
/// what another built, to the same bits; a run made alone (`Simulation::new`,
/// `steady_state`) builds its own. The engines' caches live here, not in [`Model`].
///
/// The batch is `Sync`: the runs of a grid share one across threads.
pub struct Batch<'m> {
    model: &'m Model,
    caches: Mutex<Vec<(CacheKey, Arc<OmegaCache>)>>,
}

impl<'m> Batch<'m> {
    pub fn new(model: &'m Model) -> Self {
        Batch {
            model,
            caches: Mutex::new(Vec::new()),
        }
    }

    pub fn model(&self) -> &'m Model {
        self.model
    }

    /// A simulation of the batch's model at `op`, started at `c = 0` from `settings.initial`
    /// or the static equilibrium, on the batch's shared parts.
    pub fn simulation(
        &self,
        op: OperatingPoint,
        settings: &SolveSettings,
    ) -> Result<Simulation<'m>> {
        start(self.model, op, settings, Some(&self.omega_cache(settings)))
    }

    /// The exact engine's per-Omega parts for runs with `settings` (one cache per set of the
    /// settings they depend on).
    pub(crate) fn omega_cache(&self, settings: &SolveSettings) -> Arc<OmegaCache> {
        let key = (settings.samples_per_cycle, settings.rms);
        let mut caches = self.caches.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, cache)) = caches.iter().find(|(k, _)| *k == key) {
            return Arc::clone(cache);
        }
        let cache = Arc::new(OmegaCache::default());
        caches.push((key, Arc::clone(&cache)));
        cache
    }
}

/// A simulation at `c = 0` after the checks of the operating point, the settings and the run's
/// cost, on the shared parts of `cache` when given.
pub(super) fn start<'m>(
    model: &'m Model,
    op: OperatingPoint,
    settings: &SolveSettings,
    cache: Option<&OmegaCache>,
) -> Result<Simulation<'m>> {
    op.validate_for(model.stages())?;
    super::require_simulated(model, settings.engine)?;
    settings.validate()?;
    cost::check_run(model, op, settings)?;
    if settings.engine == Engine::Rk {
        rk::check_step(model, op.omega, settings.steps_per_cycle)?;
    }
    let y = settings.initial.unwrap_or_else(|| model.static_state());
    if y.dof() != model.dof() {
        return Err(Error::invalid(
            "initial state",
            format!("{} values", y.len()),
            &format!(
                "a train of {} stage(s) has {} state values (2 (2n - 1): displacements, then \
                 velocities)",
                model.stages(),
                2 * model.dof()
            ),
        ));
    }
    Ok(Simulation {
        engine: super::engine(model, op, settings, cache),
        state: SimState::at(model, 0.0, y),
    })
}
