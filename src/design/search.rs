//! Running a search: the sets in enumeration order, each set's grid in parallel on the grid
//! runner, each finished set handed to a sink (the journal, the progress bar) at once.

use std::sync::atomic::{AtomicBool, Ordering};

use serde::{Deserialize, Serialize};

use super::enumerate::Candidate;
use super::evaluate::{Screening, SetEvaluation, evaluate, evaluate_screened};
use super::rank::kth_best;
use super::spec::Search;
use crate::error::{Error, Result};

/// What became of one set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetOutcome {
    /// Position in the enumeration.
    pub index: usize,
    pub teeth: [u32; 4],
    pub result: SetResult,
}

/// A set evaluated, left out by the screening, or failed (the model refused it, or a steady
/// state diverged or was refused: the message says which).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SetResult {
    Evaluated(SetEvaluation),
    /// Its objective's lower bound (dimensionless) after `rows` band points exceeded the
    /// ranking's threshold: it cannot enter the top.
    Screened {
        lower_bound: f64,
        rows: usize,
    },
    Failed {
        error: String,
    },
}

impl SetOutcome {
    pub fn evaluation(&self) -> Option<&SetEvaluation> {
        match &self.result {
            SetResult::Evaluated(e) => Some(e),
            _ => None,
        }
    }
}

impl Search {
    /// The value the ranking sorts by: the objective at the best phase as an RMS velocity
    /// [m/s] (`b1 wn` times the dimensionless RMS, comparable between sets whose natural
    /// frequencies differ); `None` unless evaluated.
    pub fn ranked_value(&self, outcome: &SetOutcome) -> Option<f64> {
        let e = outcome.evaluation()?;
        Some(
            self.units(outcome.teeth[0], e.wn)
                .velocity_m_per_s(e.objective()),
        )
    }
}

/// Receives every finished set (from the thread that ran the search).
pub trait SetSink {
    fn set_done(&self, outcome: &SetOutcome);
}

impl<F: Fn(&SetOutcome)> SetSink for F {
    fn set_done(&self, outcome: &SetOutcome) {
        self(outcome)
    }
}

/// Evaluate the candidates at `todo` (indices into `candidates`, ascending), after the `resumed`
/// outcomes of an earlier run. Returns the new outcomes, or [`Error::Cancelled`] once `cancel`
/// is set (`sink` has then seen every set finished). With screening, a set is left out once its
/// lower bound exceeds the `top`-th best ranked value among the sets evaluated before it.
pub fn run_search(
    search: &Search,
    candidates: &[Candidate],
    todo: &[usize],
    resumed: &[SetOutcome],
    cancel: &AtomicBool,
    sink: &dyn SetSink,
) -> Result<Vec<SetOutcome>> {
    let mut ranked: Vec<f64> = resumed
        .iter()
        .filter_map(|o| search.ranked_value(o))
        .collect();
    let mut out = Vec::with_capacity(todo.len());
    for &index in todo {
        if cancel.load(Ordering::Relaxed) {
            return Err(Error::Cancelled);
        }
        let teeth = candidates[index].teeth;
        let threshold = kth_best(&ranked, search.spec.top).unwrap_or(f64::INFINITY);
        let result = match evaluate_set(search, teeth, search.spec.screen, threshold, cancel) {
            Err(Error::Cancelled) => return Err(Error::Cancelled),
            Err(e) => SetResult::Failed {
                error: e.to_string(),
            },
            Ok(r) => r,
        };
        let outcome = SetOutcome {
            index,
            teeth,
            result,
        };
        if let Some(v) = search.ranked_value(&outcome) {
            ranked.push(v);
        }
        sink.set_done(&outcome);
        out.push(outcome);
    }
    Ok(out)
}

/// One set, screened against `threshold` [m/s] when `screen`.
fn evaluate_set(
    search: &Search,
    teeth: [u32; 4],
    screen: bool,
    threshold: f64,
    cancel: &AtomicBool,
) -> Result<SetResult> {
    let model = search.model(teeth)?;
    let omegas = search.band(&model);
    let rules = &search.rules;
    if !screen {
        return evaluate(&model, &omegas, rules, cancel).map(SetResult::Evaluated);
    }
    let units = search.units(teeth[0], model.wn);
    let ranked = |x: f64| units.velocity_m_per_s(x);
    Ok(
        match evaluate_screened(&model, &omegas, rules, &ranked, threshold, cancel)? {
            Screening::Evaluated(e) => SetResult::Evaluated(e),
            Screening::Screened { lower_bound, rows } => SetResult::Screened { lower_bound, rows },
        },
    )
}
