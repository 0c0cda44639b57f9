//! A model's 36 systems without transmission error, kept for a batch of runs (`OmegaCache`).
//!
//! Without the transmission-error oscillators (N = 7) the systems `A_s` are in `tau` and carry
//! no Omega: the schedule's timing (`d tau / d c`) and the sample spacing hold all of it. So
//! one [`Lti`] serves every engine of every Omega of a gear set, where building it per engine
//! cost a sixth of a cold shot. It is built on first use and keyed by the model's numbers it is
//! formed from, so a model changed in place (its fields are public) or another model gets
//! its own systems, never stale ones.

use std::sync::{Arc, Mutex};

use super::system::{Lti, PLAIN};
use crate::model::{DofMatrix, DofVector, Model};
use crate::stage::PerStage;

/// What [`Lti::new`] reads of the model without transmission error.
#[derive(Debug, Clone, PartialEq)]
struct Key {
    k: DofMatrix,
    c: DofMatrix,
    p: DofVector,
    beta: PerStage<f64>,
    kappa: PerStage<Vec<f64>>,
}

impl Key {
    fn of(model: &Model) -> Self {
        Key {
            k: model.k,
            c: model.c,
            p: model.p,
            beta: model.beta.clone(),
            kappa: model.stairs.map(|s| s.kappa.clone()),
        }
    }
}

/// The model's systems without transmission error, once built (see the module notes).
#[derive(Default)]
pub struct SystemsCache(Mutex<Option<Kept>>);

/// The systems and the numbers they were built from.
#[derive(Clone)]
struct Kept {
    key: Key,
    lti: Arc<Lti<PLAIN>>,
}

impl SystemsCache {
    /// The systems of `model`, built now if the model is not the one they were built for.
    pub fn plain(&self, model: &Model) -> Arc<Lti<PLAIN>> {
        let key = Key::of(model);
        let mut slot = self.0.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(kept) = slot.as_ref()
            && kept.key == key
        {
            return Arc::clone(&kept.lti);
        }
        // the oscillators' frequencies enter only their rows, which N = 7 does not have
        let lti = Arc::new(Lti::<PLAIN>::new(model, 0.0));
        *slot = Some(Kept {
            key,
            lti: Arc::clone(&lti),
        });
        lti
    }
}

impl std::fmt::Debug for SystemsCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SystemsCache")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> Model {
        Model::new(&crate::GearTrainParams::load("ratio1").unwrap()).unwrap()
    }

    /// Engines of a model share one set of systems, equal to the ones built afresh at any
    /// Omega; a model changed in place (or a changed clone) gets systems of its own numbers.
    #[test]
    fn systems_are_shared_and_never_stale() {
        let mut m = model();
        let cache = SystemsCache::default();
        let first = cache.plain(&m);
        assert!(Arc::ptr_eq(&first, &cache.plain(&m)));
        for omega in [0.3, 1.7] {
            let fresh = Lti::<PLAIN>::new(&m, omega);
            assert_eq!(fresh.a, first.a);
            assert_eq!(fresh.drift, first.drift);
            assert_eq!(fresh.rho.to_bits(), first.rho.to_bits());
        }
        let mut changed = m.clone();
        changed.k[0][0] *= 2.0;
        let theirs = cache.plain(&changed);
        assert_eq!(theirs.a, Lti::<PLAIN>::new(&changed, 1.0).a);
        assert_ne!(theirs.a, first.a);
        m.stairs[0].kappa[0] *= 0.9;
        assert_eq!(cache.plain(&m).a, Lti::<PLAIN>::new(&m, 1.0).a);
    }
}
