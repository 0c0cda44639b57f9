//! The ranking: evaluated sets by their ranked value ([`Search::ranked_value`], the objective at
//! the best phase in m/s), ties in enumeration order; failed sets after them, screened ones left
//! out.

use super::enumerate::gear_list;
use super::search::{SetOutcome, SetResult};
use super::spec::Search;
use crate::error::{Error, Result};

/// The evaluated outcomes, best first.
pub fn ranking<'a>(search: &Search, outcomes: &'a [SetOutcome]) -> Vec<&'a SetOutcome> {
    let mut ranked: Vec<(f64, &SetOutcome)> = outcomes
        .iter()
        .filter_map(|o| search.ranked_value(o).map(|v| (v, o)))
        .collect();
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.index.cmp(&b.1.index)));
    ranked.into_iter().map(|(_, o)| o).collect()
}

/// The failed outcomes, in enumeration order.
pub fn failed(outcomes: &[SetOutcome]) -> Vec<&SetOutcome> {
    let mut f: Vec<&SetOutcome> = outcomes
        .iter()
        .filter(|o| matches!(o.result, SetResult::Failed { .. }))
        .collect();
    f.sort_by_key(|o| o.index);
    f
}

/// The `k`-th smallest of `values` (1-based), `None` with fewer than `k`.
pub fn kth_best(values: &[f64], k: usize) -> Option<f64> {
    if k == 0 || values.len() < k {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    Some(v[k - 1])
}

/// Check that every screened set's lower bound exceeds the `top`-th best of the evaluated ones,
/// which is what makes the screened top the exhaustive top: at least `top` sets rank before it.
pub fn check_screening(search: &Search, outcomes: &[SetOutcome]) -> Result<()> {
    let values: Vec<f64> = outcomes
        .iter()
        .filter_map(|o| search.ranked_value(o))
        .collect();
    let threshold = kth_best(&values, search.spec.top);
    for o in outcomes {
        if let SetResult::Screened { lower_bound, .. } = o.result {
            let bound = search
                .model(&o.teeth)
                .map(|m| search.units(&o.teeth, m.wn).velocity_m_per_s(lower_bound));
            let ok = matches!((bound, threshold), (Ok(b), Some(t)) if b > t);
            if !ok {
                return Err(Error::invalid(
                    "screened set",
                    gear_list(&o.teeth),
                    "its lower bound does not exceed the top of the ranking: the results are \
                     not those of one screened search",
                ));
            }
        }
    }
    Ok(())
}
