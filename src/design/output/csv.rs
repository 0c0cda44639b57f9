//! `designs.csv`: one row per set, units in the column names.

use std::io::Write;

use super::all_rows;
use crate::design::enumerate::Enumeration;
use crate::design::evaluate::Coexisting;
use crate::design::search::SetOutcome;
use crate::design::spec::Search;

/// Header of `designs.csv`.
pub const DESIGNS_HEADER: &str = "rank,z1,z2,z3,z4,ratio,ratio_error_percent,stage1_ratio,stage2_ratio,centre_distance1_mm,centre_distance2_mm,contact_ratio1,contact_ratio2,gcd,phase_range_cycles,system_period_mesh_cycles,best_phase_cycles,gear3_angle_deg,gear3_offset_teeth,objective_nd,objective_m_per_s,objective_from_rest_nd,objective_from_rest_m_per_s,worst_phase_cycles,objective_worst_nd,objective_worst_m_per_s,reduction_percent,phase_tol_cycles,objective_within_tol_nd,objective_within_tol_m_per_s,reduction_within_tol_percent,coexisting,coexisting_starts,coexisting_points,not_settled_points,not_periodic_points,not_settled_at_best,not_periodic_at_best,status";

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
    writeln!(w, "{DESIGNS_HEADER}")?;
    for r in all_rows(search, enumeration, outcomes) {
        let mut cells: Vec<String> = vec![r.rank.map_or(String::new(), |k| k.to_string())];
        cells.extend(r.teeth.iter().map(|z| z.to_string()));
        cells.extend(
            [
                r.ratio,
                r.ratio_error_percent,
                r.stage_ratio[0],
                r.stage_ratio[1],
                r.centre_distance_mm[0],
                r.centre_distance_mm[1],
                r.contact_ratio[0],
                r.contact_ratio[1],
            ]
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
