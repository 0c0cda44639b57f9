//! A search's outputs, each a pure function of the search, its enumeration and its outcomes (so
//! a merged search writes the same bytes as an unsharded one): `designs.csv`, the ranked table
//! for stdout, `report.md`, the JSON form and the figures' data.
//!
//! Units: `_nd` columns are dimensionless as in docs/model.md section 4.6 (RMS of `u'` in stage-I
//! half backlashes per `1/omega_n`); `_m_per_s` is the same RMS as a velocity, `b1 omega_n u'`;
//! phases in stage-II mesh cycles (`_cycles`); the ranked objective is at the best phase, over
//! the worse response where several coexist.

mod csv;
mod read;
mod report;
mod table;

pub use csv::{designs_header, write_designs_csv};
pub use read::{DesignRow, Designs, RankedSet, parse_designs, read_designs};
pub use report::report_md;
pub use table::{Json, json, table};

use serde::Serialize;

use super::assembly::{Assembly, assembly};
use super::enumerate::{Candidate, Enumeration, Refusals};
use super::evaluate::{Coexisting, SetEvaluation};
use super::rank::{failed, ranking};
use super::search::{SetOutcome, SetResult};
use super::spec::{BandUnit, Search};
use crate::numfmt::num;
use crate::phase::TwoStagePhasing;
use crate::stage::{Pair, PerStage};

/// How many sets each stage of the search kept.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Sets whose total ratio is within the tolerance.
    pub within_ratio: usize,
    pub refused: Refusals,
    /// Sets that pass every check.
    pub candidates: usize,
    pub evaluated: usize,
    pub failed: usize,
    pub screened: usize,
}

/// The counts of `outcomes` of `enumeration`.
pub fn summary(enumeration: &Enumeration, outcomes: &[SetOutcome]) -> Summary {
    let count = |f: fn(&SetResult) -> bool| outcomes.iter().filter(|o| f(&o.result)).count();
    Summary {
        within_ratio: enumeration.within_ratio,
        refused: enumeration.refused.clone(),
        candidates: enumeration.candidates.len(),
        evaluated: count(|r| matches!(r, SetResult::Evaluated(_))),
        failed: count(|r| matches!(r, SetResult::Failed { .. })),
        screened: count(|r| matches!(r, SetResult::Screened { .. })),
    }
}

/// The rows the tables hold: ranked sets (with screening, the top ones only, which are the
/// exhaustive search's), then failed ones (none with screening: which sets fail depends on
/// which were screened).
pub fn rows<'a>(search: &Search, outcomes: &'a [SetOutcome]) -> Vec<&'a SetOutcome> {
    let mut rows = ranking(search, outcomes);
    if search.spec.screen {
        rows.truncate(search.spec.top);
    } else {
        rows.extend(failed(outcomes));
    }
    rows
}

/// Everything a row states about one set, as numbers.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// From 1; `None` for a failed set.
    pub rank: Option<usize>,
    #[serde(with = "crate::stage::gear_order")]
    pub teeth: PerStage<Pair<u32>>,
    pub ratio: f64,
    pub ratio_error_percent: f64,
    /// Per stage: driven over driver teeth, centre distance, contact ratio.
    pub stage_ratio: PerStage<f64>,
    pub centre_distance_mm: PerStage<f64>,
    pub contact_ratio: PerStage<f64>,
    pub gcd: u32,
    pub phase_range_cycles: f64,
    pub system_period_mesh_cycles: u32,
    #[serde(flatten)]
    pub result: Option<RowResult>,
    /// `evaluated`, or `failed: ` and the message.
    pub status: String,
}

/// What an evaluated row adds.
#[derive(Debug, Clone, Serialize)]
pub struct RowResult {
    pub best_phase_cycles: f64,
    pub assembly: Assembly,
    pub objective_nd: f64,
    pub objective_m_per_s: f64,
    pub objective_from_rest_nd: f64,
    pub objective_from_rest_m_per_s: f64,
    pub worst_phase_cycles: f64,
    pub objective_worst_nd: f64,
    pub objective_worst_m_per_s: f64,
    pub reduction_percent: f64,
    pub phase_tol_cycles: f64,
    pub objective_within_tol_nd: f64,
    pub objective_within_tol_m_per_s: f64,
    pub reduction_within_tol_percent: f64,
    pub coexisting: Coexisting,
    pub not_settled_points: usize,
    pub not_periodic_points: usize,
    pub not_settled_at_best: usize,
    pub not_periodic_at_best: usize,
}

/// The row of `outcome` (ranked `rank`).
pub fn row(
    search: &Search,
    candidate: &Candidate,
    outcome: &SetOutcome,
    rank: Option<usize>,
) -> Row {
    let t = &outcome.teeth;
    let phasing = TwoStagePhasing::new(two_stage(t));
    let target = search.space.ratio.value();
    let ratio = candidate.ratio.value();
    let result = outcome
        .evaluation()
        .map(|e| row_result(search, &phasing, outcome, e));
    let status = match &outcome.result {
        SetResult::Failed { error } => format!("failed: {error}"),
        SetResult::Screened { .. } => "screened".into(),
        SetResult::Evaluated(_) => "evaluated".into(),
    };
    Row {
        rank,
        teeth: t.clone(),
        ratio,
        ratio_error_percent: 100.0 * (ratio - target) / target,
        stage_ratio: t.map(|p| p.driven as f64 / p.driver as f64),
        centre_distance_mm: candidate.centre_distance_mm.clone(),
        contact_ratio: candidate.contact_ratio.clone(),
        gcd: phasing.gcd(),
        phase_range_cycles: phasing.phase_range(),
        system_period_mesh_cycles: phasing.system_period_cycles(),
        result,
        status,
    }
}

fn row_result(
    search: &Search,
    phasing: &TwoStagePhasing,
    outcome: &SetOutcome,
    e: &SetEvaluation,
) -> RowResult {
    let grid = phasing.grid(search.spec.phase_points);
    let best = grid[e.optimum.best];
    let units = search.units(&outcome.teeth, e.wn);
    RowResult {
        best_phase_cycles: best,
        assembly: assembly(phasing, best),
        objective_nd: e.objective(),
        objective_m_per_s: search.ranked_value(outcome).unwrap_or(f64::NAN),
        objective_from_rest_nd: e.optimum.best_value,
        objective_from_rest_m_per_s: units.velocity_m_per_s(e.optimum.best_value),
        worst_phase_cycles: grid[e.optimum.worst],
        objective_worst_nd: e.optimum.worst_value,
        objective_worst_m_per_s: units.velocity_m_per_s(e.optimum.worst_value),
        reduction_percent: 100.0 * e.reduction(),
        phase_tol_cycles: e.tolerance_cycles,
        objective_within_tol_nd: e.objective_within_tolerance,
        objective_within_tol_m_per_s: units.velocity_m_per_s(e.objective_within_tolerance),
        reduction_within_tol_percent: 100.0 * e.reduction_within_tolerance(),
        coexisting: e.coexisting,
        not_settled_points: e.not_settled,
        not_periodic_points: e.not_periodic,
        not_settled_at_best: e.not_settled_at_best,
        not_periodic_at_best: e.not_periodic_at_best,
    }
}

/// Every row of the tables, in order.
pub fn all_rows(search: &Search, enumeration: &Enumeration, outcomes: &[SetOutcome]) -> Vec<Row> {
    let mut rank = 0;
    rows(search, outcomes)
        .into_iter()
        .map(|o| {
            let r = o.evaluation().map(|_| {
                rank += 1;
                rank
            });
            row(search, &enumeration.candidates[o.index], o, r)
        })
        .collect()
}

/// The judged response's name.
pub fn response(search: &Search) -> String {
    format!("u{}'", search.rules.stage.mesh_coordinate())
}

/// What the objective is, in words: `max over the band of RMS u1'`.
pub fn objective_words(search: &Search) -> String {
    let what = match search.rules.objective {
        super::objective::Objective::Max => "the largest",
        super::objective::Objective::Mean => "the mean",
        super::objective::Objective::P95 => "the 95th percentile (nearest rank)",
    };
    format!("{what} over the band of RMS {}", response(search))
}

/// The band in words: `input speed 2000 to 4000 rpm, 25 points`.
pub fn band_words(search: &Search) -> String {
    let v = search.band_values();
    let (name, unit) = match search.spec.band.unit {
        BandUnit::Omega => ("Omega (each set's own)", ""),
        BandUnit::Rpm => ("input speed", " rpm"),
        BandUnit::MeshHz => ("stage-I mesh frequency", " Hz"),
    };
    match v.as_slice() {
        [one] => format!("{name} {}{unit}", num(*one)),
        _ => format!(
            "{name} {} to {}{unit}, {} points",
            num(v[0]),
            num(v[v.len() - 1]),
            v.len()
        ),
    }
}

/// The cells of a ranked row in the table and the report: rank, teeth, ratio, gcd, phasing
/// range, best phase, gear 3's angle, the objective, from rest, at the worst phase, the
/// reduction, within the tolerance, the reduction kept, the marks.
pub(super) fn ranked_cells(r: &Row) -> [String; 14] {
    let x = r.result.as_ref().expect("ranked rows are evaluated");
    [
        r.rank.unwrap_or(0).to_string(),
        teeth_text(&r.teeth),
        num(r.ratio),
        r.gcd.to_string(),
        num(r.phase_range_cycles),
        num(x.best_phase_cycles),
        num(x.assembly.gear3_degrees),
        num(x.objective_m_per_s),
        num(x.objective_from_rest_m_per_s),
        num(x.objective_worst_m_per_s),
        format!("{:.1}", x.reduction_percent),
        num(x.objective_within_tol_m_per_s),
        format!("{:.1}", x.reduction_within_tol_percent),
        marks(x),
    ]
}

/// The marks of a row: `c` coexisting responses found at the best phase, `u` one of them
/// unbounded, `*` points not settled, `~` not periodic on the best phase's band.
fn marks(x: &RowResult) -> String {
    let mut m = String::new();
    match x.coexisting {
        Coexisting::Found { .. } => m.push('c'),
        Coexisting::Unbounded { .. } => m.push('u'),
        _ => {}
    }
    if x.not_settled_at_best > 0 {
        m.push('*');
    }
    if x.not_periodic_at_best > 0 {
        m.push('~');
    }
    m
}

/// The teeth in gear order, `17/32/17/36`.
pub fn teeth_text(t: &PerStage<Pair<u32>>) -> String {
    gears_joined(t, "/")
}

fn gears_joined(t: &PerStage<Pair<u32>>, sep: &str) -> String {
    let gears: Vec<String> = t.gears().map(|z| z.to_string()).collect();
    gears.join(sep)
}

/// The teeth as the two-stage phasing rules take them, `[z1, z2, z3, z4]` (the design search
/// enumerates two-stage sets).
fn two_stage(t: &PerStage<Pair<u32>>) -> [u32; 4] {
    let [a, b] = t.to_array().expect("a design set has two stages");
    [a.driver, a.driven, b.driver, b.driven]
}

/// Per-stage values in words: `a and b`, `a, b and c`.
pub(super) fn listed(values: &PerStage<f64>) -> String {
    let words: Vec<String> = values.iter().map(|&v| num(v)).collect();
    match words.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// The summary lines (sets kept and refused) of a search.
pub fn summary_lines(search: &Search, s: &Summary) -> Vec<String> {
    let r = &s.refused;
    let stages = |v: &PerStage<usize>| {
        let each: Vec<String> = v
            .enumerate()
            .map(|(s, n)| format!("stage {s} {n}"))
            .collect();
        format!("{} ({})", v.iter().sum::<usize>(), each.join(", "))
    };
    let mut lines = vec![
        format!(
            "{} tooth sets with teeth {}-{} have a total ratio within {} % of {}",
            s.within_ratio,
            search.space.teeth[0],
            search.space.teeth[1],
            num(100.0 * search.space.tolerance.value()),
            num(search.space.ratio.value())
        ),
        format!(
            "refused {}: stage ratio {}, centre distance {}, interference {}, contact ratio {}",
            r.total(),
            r.stage_ratio,
            stages(&r.centre_distance),
            stages(&r.interference),
            stages(&r.contact_ratio)
        ),
    ];
    if search.spec.screen {
        lines.push(format!(
            "{} pass every check; screened: the top {} are evaluated in full, the others only until they cannot enter it",
            s.candidates, search.spec.top
        ));
    } else {
        lines.push(format!(
            "{} pass every check: {} evaluated, {} failed",
            s.candidates, s.evaluated, s.failed
        ));
    }
    lines
}

/// The stem of a set's figure files, `set_17-32-17-36`.
pub fn figure_stem(teeth: &PerStage<Pair<u32>>) -> String {
    format!("set_{}", gears_joined(teeth, "-"))
}

pub(super) fn coexisting_words(c: &Coexisting) -> String {
    match *c {
        Coexisting::NotAssessed => "not assessed".into(),
        Coexisting::NotFound { starts } => format!(
            "none reached from {starts} starts at the best phase (which does not prove there are none)"
        ),
        Coexisting::Found {
            starts,
            omegas,
            objective,
        } => format!(
            "{omegas} band points of the best phase reach several responses from {starts} starts; the objective over the worse is {} (ranked)",
            num(objective)
        ),
        Coexisting::Unbounded { starts, omega } => format!(
            "one of {starts} starts at the best phase diverges at Omega {}: an unbounded response coexists, so the set ranks last",
            num(omega)
        ),
    }
}
