//! Running a search: the sets in enumeration order, each set's grid in parallel on the grid
//! runner, each finished set handed to a sink (the journal, the progress bar) at once.

use serde::{Deserialize, Serialize};

use super::enumerate::Candidate;
use super::evaluate::{FirstRow, Screening, SetEvaluation, evaluate, evaluate_screened};
use super::rank::kth_best;
use super::spec::Search;
use crate::error::{Error, Result};
use crate::solve::Cancel;
use crate::stage::{Pair, PerStage};

/// What became of one set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetOutcome {
    /// Position in the enumeration.
    pub index: usize,
    #[serde(with = "crate::stage::gear_order")]
    pub teeth: PerStage<Pair<u32>>,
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
            self.units(&outcome.teeth, e.wn)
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
/// is set (`sink` has then seen every set finished).
///
/// With screening, the first band point of every set is evaluated first, and the sets are then
/// taken best first by the lower bound it gives (so the threshold falls early); a set is left
/// out once its lower bound exceeds the `top`-th best ranked value among the sets evaluated
/// before it.
pub fn run_search(
    search: &Search,
    candidates: &[Candidate],
    todo: &[usize],
    resumed: &[SetOutcome],
    cancel: &Cancel,
    sink: &dyn SetSink,
) -> Result<Vec<SetOutcome>> {
    let mut run = Run {
        search,
        cancel,
        sink,
        ranked: resumed
            .iter()
            .filter_map(|o| search.ranked_value(o))
            .collect(),
        out: Vec::with_capacity(todo.len()),
    };
    if !search.spec.screen {
        for &index in todo {
            let teeth = &candidates[index].teeth;
            let result = search
                .model(teeth)
                .and_then(|m| evaluate(&m, &search.band(&m), &search.rules, cancel))
                .map(SetResult::Evaluated);
            run.finish(index, teeth, result)?;
        }
        return Ok(run.out);
    }
    let mut firsts = Vec::new();
    for &index in todo {
        let teeth = &candidates[index].teeth;
        let first = search.model(teeth).and_then(|m| {
            let omegas = search.band(&m);
            let row = FirstRow::of(&m, &omegas, &search.rules, cancel)?;
            let bound = row.lower_bound(&search.rules, omegas.len());
            Ok((search.units(teeth, m.wn).velocity_m_per_s(bound), row))
        });
        match first {
            Ok((bound, row)) => firsts.push((bound, index, row)),
            Err(e) => run.finish(index, teeth, Err(e))?,
        }
    }
    firsts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    for (_, index, row) in firsts {
        let teeth = &candidates[index].teeth;
        let threshold = kth_best(&run.ranked, search.spec.top).unwrap_or(f64::INFINITY);
        let result = screened(search, teeth, threshold, row, cancel);
        run.finish(index, teeth, result)?;
    }
    Ok(run.out)
}

/// A search in progress: the ranked values so far and the outcomes.
struct Run<'a> {
    search: &'a Search,
    cancel: &'a Cancel,
    sink: &'a dyn SetSink,
    ranked: Vec<f64>,
    out: Vec<SetOutcome>,
}

impl Run<'_> {
    /// Record a set's result (an error other than a cancellation is the set's failure); stop
    /// once cancelled.
    fn finish(
        &mut self,
        index: usize,
        teeth: &PerStage<Pair<u32>>,
        result: Result<SetResult>,
    ) -> Result<()> {
        let result = match result {
            Err(Error::Cancelled) => return Err(Error::Cancelled),
            Err(e) => SetResult::Failed {
                error: e.to_string(),
            },
            Ok(r) => r,
        };
        let outcome = SetOutcome {
            index,
            teeth: teeth.clone(),
            result,
        };
        if let Some(v) = self.search.ranked_value(&outcome) {
            self.ranked.push(v);
        }
        self.sink.set_done(&outcome);
        self.out.push(outcome);
        if self.cancel.is_cancelled() {
            return Err(Error::Cancelled);
        }
        Ok(())
    }
}

/// One set screened against `threshold` [m/s], from its first band point.
fn screened(
    search: &Search,
    teeth: &PerStage<Pair<u32>>,
    threshold: f64,
    first: FirstRow,
    cancel: &Cancel,
) -> Result<SetResult> {
    let model = search.model(teeth)?;
    let omegas = search.band(&model);
    let units = search.units(teeth, model.wn);
    let ranked = |x: f64| units.velocity_m_per_s(x);
    let rules = &search.rules;
    Ok(
        match evaluate_screened(
            &model,
            &omegas,
            rules,
            &ranked,
            threshold,
            Some(first),
            cancel,
        )? {
            Screening::Evaluated(e) => SetResult::Evaluated(e),
            Screening::Screened { lower_bound, rows } => SetResult::Screened { lower_bound, rows },
        },
    )
}
