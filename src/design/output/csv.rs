//! `designs.csv`: one row per set, units in the column names.

use std::io::Write;

use super::all_rows;
use crate::design::enumerate::{Enumeration, STAGES};
use crate::design::evaluate::Coexisting;
use crate::design::search::SetOutcome;
use crate::design::spec::Search;

/// The columns of `designs.csv` after the per-stage ones.
const SET_COLUMNS: &str = "gcd,phase_range_cycles,system_period_mesh_cycles,best_phase_cycles,gear3_angle_deg,gear3_offset_teeth,objective_nd,objective_m_per_s,objective_from_rest_nd,objective_from_rest_m_per_s,worst_phase_cycles,objective_worst_nd,objective_worst_m_per_s,reduction_percent,phase_tol_cycles,objective_within_tol_nd,objective_within_tol_m_per_s,reduction_within_tol_percent,coexisting,coexisting_starts,coexisting_points,not_settled_points,not_periodic_points,not_settled_at_best,not_periodic_at_best,status";

/// Header of `designs.csv` for sets of `stages` stages: rank, the teeth `z1..z{2n}`, the
/// ratio, per stage its ratio, centre distance and contact ratio, then the set's columns.
pub fn designs_header(stages: usize) -> String {
    let each = |name: &dyn Fn(usize) -> String| (1..=stages).map(name).collect::<Vec<_>>();
    let mut cols = vec!["rank".to_string()];
    cols.extend((1..=2 * stages).map(|k| format!("z{k}")));
    cols.extend(["ratio".into(), "ratio_error_percent".into()]);
    cols.extend(each(&|i| format!("stage{i}_ratio")));
    cols.extend(each(&|i| format!("centre_distance{i}_mm")));
    cols.extend(each(&|i| format!("contact_ratio{i}")));
    cols.push(SET_COLUMNS.into());
    cols.join(",")
}

/// `coexisting` column: `found`, `not-found`, `not-assessed` or `unbounded` (a start diverged);
/// the starts; the band points with several responses.
fn coexisting_cells(c: &Coexisting) -> [String; 3] {
    match *c {
        Coexisting::NotAssessed => ["not-assessed".into(), "1".into(), String::new()],
        Coexisting::NotFound { starts } => ["not-found".into(), starts.to_string(), "0".into()],
        Coexisting::Found { starts, omegas, .. } => {
            ["found".into(), starts.to_string(), omegas.to_string()]
        }
        Coexisting::Unbounded { starts, .. } => {
            ["unbounded".into(), starts.to_string(), String::new()]
        }
    }
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Write `designs.csv`: one row per set (numbers in shortest round-trip form).
pub fn write_designs_csv(
    w: &mut dyn Write,
    search: &Search,
    enumeration: &Enumeration,
    outcomes: &[SetOutcome],
) -> std::io::Result<()> {
    writeln!(w, "{}", designs_header(STAGES))?;
    for r in all_rows(search, enumeration, outcomes) {
        let mut cells: Vec<String> = vec![r.rank.map_or(String::new(), |k| k.to_string())];
        cells.extend(r.teeth.gears().map(|z| z.to_string()));
        cells.extend([r.ratio, r.ratio_error_percent].map(|v| v.to_string()));
        cells.extend(
            [&r.stage_ratio, &r.centre_distance_mm, &r.contact_ratio]
                .into_iter()
                .flatten()
                .map(|v| v.to_string()),
        );
        cells.push(r.gcd.to_string());
        cells.push(r.phase_range_cycles.to_string());
        cells.push(r.system_period_mesh_cycles.to_string());
        match &r.result {
            Some(x) => {
                cells.extend(
                    [
                        x.best_phase_cycles,
                        x.assembly.gear3_degrees,
                        x.assembly.gear3_teeth,
                        x.objective_nd,
                        x.objective_m_per_s,
                        x.objective_from_rest_nd,
                        x.objective_from_rest_m_per_s,
                        x.worst_phase_cycles,
                        x.objective_worst_nd,
                        x.objective_worst_m_per_s,
                        x.reduction_percent,
                        x.phase_tol_cycles,
                        x.objective_within_tol_nd,
                        x.objective_within_tol_m_per_s,
                        x.reduction_within_tol_percent,
                    ]
                    .map(|v| v.to_string()),
                );
                cells.extend(coexisting_cells(&x.coexisting));
                cells.extend(
                    [
                        x.not_settled_points,
                        x.not_periodic_points,
                        x.not_settled_at_best,
                        x.not_periodic_at_best,
                    ]
                    .map(|v| v.to_string()),
                );
            }
            None => cells.extend(std::iter::repeat_n(String::new(), 22)),
        }
        cells.push(field(&r.status));
        writeln!(w, "{}", cells.join(","))?;
    }
    Ok(())
}
