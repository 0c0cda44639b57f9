//! The parts of the exact engine that depend on Omega and not on the phase: the 36 systems
//! ([`Lti`]) and the recorder's sample tables ([`SampleTable`], built per state on first use).
//! The engines of one Omega (a phase curve's points, a map's row) share them through an
//! [`OmegaCache`], so that each table is built once per Omega instead of once per point. What
//! depends on the phase (the schedule, its substep lengths and their exponentials) stays with
//! each engine.

use std::any::Any;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use super::expm::{Mat, expm};
use super::ladder::Ladder;
use super::sampling::SampleTable;
use super::system::{Lti, PLAIN, state_count};
use super::systems_cache::SystemsCache;
use crate::model::Model;
use crate::solve::{RmsMethod, SolveSettings};

/// Rows of `u1'` and `u3'` in the augmented state.
pub const RMS_ROWS: [usize; 2] = [3, 5];

/// The Omega-only parts of the exact engine with augmented dimension `N`.
pub struct Shared<const N: usize> {
    /// The model's systems (shared by all its engines without transmission error).
    pub lti: Arc<Lti<N>>,
    /// `d tau / d c = 2 pi / Omega`, and its inverse (products in the loop, not divisions).
    pub dtau_dc: f64,
    pub dc_dtau: f64,
    /// Recorder sample spacing in tau, and its inverse.
    pub sample_dt: f64,
    pub per_sample: f64,
    /// Closed-form RMS (its tables need only `e^{A d}`), else the sampled RMS's block sums.
    pub exact_rms: bool,
    sample: Vec<OnceLock<SampleTable<N>>>,
    ladder: Vec<OnceLock<Ladder<N>>>,
    /// Substep exponentials `e^{A_s h}` per `(h bits, s)`: the engines of one operating point
    /// (an `auto` point's march and its period maps) take the same substeps.
    steps: Mutex<HashMap<(u64, usize), Mat<N>>>,
}

impl<const N: usize> Shared<N> {
    /// The parts for `model` at `omega`, on the systems of `systems` when given (a batch's).
    pub fn new(
        model: &Model,
        omega: f64,
        settings: &SolveSettings,
        systems: Option<&SystemsCache>,
    ) -> Self {
        let dtau_dc = 2.0 * std::f64::consts::PI / omega;
        let sample_dt = dtau_dc / settings.samples_per_cycle as f64;
        Shared {
            lti: lti(model, omega, systems),
            dtau_dc,
            dc_dtau: 1.0 / dtau_dc,
            sample_dt,
            per_sample: 1.0 / sample_dt,
            exact_rms: settings.rms == RmsMethod::Exact,
            sample: (0..state_count(model)).map(|_| OnceLock::new()).collect(),
            ladder: (0..state_count(model)).map(|_| OnceLock::new()).collect(),
            steps: Mutex::new(HashMap::new()),
        }
    }

    /// The parts for `omega` from `cache` (shared with the other engines of that Omega), or
    /// built for one engine alone.
    pub fn from_cache(
        cache: Option<&OmegaCache>,
        model: &Model,
        omega: f64,
        settings: &SolveSettings,
    ) -> Arc<Self> {
        match cache {
            Some(c) => c.get::<N>(model, omega, settings),
            None => Arc::new(Shared::new(model, omega, settings, None)),
        }
    }

    /// The sample table of state `s`, and whether this call built it.
    pub fn sample(&self, s: usize) -> (&SampleTable<N>, bool) {
        let mut built = false;
        let table = self.sample[s].get_or_init(|| {
            built = true;
            let a: &Mat<N> = &self.lti.a[s];
            if self.exact_rms {
                SampleTable::step_only(a, self.sample_dt)
            } else {
                SampleTable::new(a, self.sample_dt, RMS_ROWS, self.lti.drift[s])
            }
        });
        (table, built)
    }

    /// The ladder of state `s` up to the longest substep (`1 / rho`), built on first use.
    pub fn ladder(&self, s: usize) -> &Ladder<N> {
        self.ladder[s].get_or_init(|| Ladder::new(&self.lti.a[s], 1.0 / self.lti.rho))
    }

    /// `e^{A_s h}`, and whether this call formed it. The same bits whoever forms it, so a
    /// point's result does not depend on which engines ran before it.
    pub fn step(&self, s: usize, h: f64) -> (Mat<N>, bool) {
        let key = (h.to_bits(), s);
        let lock = || self.steps.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(e) = lock().get(&key) {
            return (*e, false);
        }
        // formed outside the lock: another thread may form it too, to the same bits
        let e = expm(&self.lti.a[s], h);
        lock().insert(key, e);
        (e, true)
    }

    /// The sample table of state `s` if it is built.
    pub fn sample_built(&self, s: usize) -> Option<&SampleTable<N>> {
        self.sample[s].get()
    }
}

/// The systems of `model` at `omega`: without transmission error those of `systems` when given
/// (they carry no Omega, `systems_cache`), else built for this Omega.
fn lti<const N: usize>(model: &Model, omega: f64, systems: Option<&SystemsCache>) -> Arc<Lti<N>> {
    if N == PLAIN
        && let Some(systems) = systems
    {
        let plain: Arc<dyn Any + Send + Sync> = systems.plain(model);
        if let Ok(lti) = plain.downcast::<Lti<N>>() {
            return lti;
        }
    }
    Arc::new(Lti::new(model, omega))
}

/// Omegas kept at once (grids run Omega by Omega, a thread at a time on each); the oldest goes
/// first, and lives on in the engines that still hold it.
pub const KEPT: usize = 16;

/// One Omega's shared parts: `(Omega's bits, N, Shared<N>)`.
type Entry = (u64, usize, Arc<dyn Any + Send + Sync>);

/// The [`Shared`] parts per Omega for a batch of runs with one model and one set of settings
/// (`solve::Batch` keeps one per set of settings), each built on first use of its Omega, and
/// the model's systems that every Omega's parts share.
#[derive(Default)]
pub struct OmegaCache {
    entries: Mutex<Vec<Entry>>,
    systems: SystemsCache,
}

impl OmegaCache {
    /// The shared parts for `omega` (with augmented dimension `N`).
    pub fn get<const N: usize>(
        &self,
        model: &Model,
        omega: f64,
        settings: &SolveSettings,
    ) -> Arc<Shared<N>> {
        let key = omega.to_bits();
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, _, any)) = entries.iter().find(|(k, n, _)| *k == key && *n == N)
            && let Ok(shared) = Arc::clone(any).downcast::<Shared<N>>()
        {
            return shared;
        }
        let shared = Arc::new(Shared::<N>::new(
            model,
            omega,
            settings,
            Some(&self.systems),
        ));
        if entries.len() >= KEPT {
            entries.remove(0);
        }
        entries.push((key, N, shared.clone()));
        shared
    }
}
