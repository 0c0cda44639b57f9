//! `report.md`: the inputs, the counts, the ranking and each top set with its assembly
//! instruction and figure.

use super::{
    Row, all_rows, band_words, coexisting_words, figure_stem, listed, objective_words,
    ranked_cells, response, summary, summary_lines, teeth_text,
};
use crate::design::enumerate::Enumeration;
use crate::design::search::SetOutcome;
use crate::design::spec::Search;
use crate::numfmt::num;

/// `report.md`: the inputs, the summary, the ranking and each top set with its assembly
/// instruction and figure (`figures`: whether the figure files are written).
pub fn report_md(
    search: &Search,
    enumeration: &Enumeration,
    outcomes: &[SetOutcome],
    figures: bool,
) -> String {
    let spec = &search.spec;
    let p = &search.params;
    let st = &spec.settings;
    let mut md = String::new();
    md += &format!(
        "# Design search: total ratio {} within {} %, teeth {}-{}\n\n",
        num(search.space.ratio.value()),
        num(100.0 * search.space.tolerance.value()),
        spec.teeth_min,
        spec.teeth_max
    );
    md += &format!(
        "Written by `gearphase design` ({}). Every two-stage set z1/z2/z3/z4 (gears 2 and 3 on the \
         intermediate shaft) within the ratio and the checks below, each at the single assembly \
         phase that is best over the band, ranked by {} at that phase, as a velocity (`b1 omega_n` \
         times the dimensionless RMS).\n\n",
        spec.tool,
        objective_words(search)
    );
    md += "## The search\n\n| input | value |\n|---|---|\n";
    let limit = |v: Option<String>| v.unwrap_or_else(|| "none".into());
    let rows = [
        (
            "total ratio z2 z4 / (z1 z3)",
            format!(
                "{} within {} % (edges included)",
                spec.ratio,
                num(100.0 * search.space.tolerance.value())
            ),
        ),
        (
            "teeth per gear",
            format!("{} to {}", spec.teeth_min, spec.teeth_max),
        ),
        ("stage-I ratio z2/z1", limit(spec.stage_ratio.clone())),
        (
            "largest centre distance",
            limit(
                spec.max_centre_distance_mm
                    .map(|c| format!("{} mm", num(c))),
            ),
        ),
        (
            "gear set",
            format!(
                "module {} mm, pressure angle {} deg, face width {} mm, torque {} N m, half backlash {} mm, zeta_m {}, stiffness {}, contact ratio {} (the rest from `{}`)",
                num(p.module_mm),
                num(p.pressure_angle_deg),
                num(p.face_width_mm),
                num(p.torque_out_nm),
                num(p.backlash_mm[0]),
                p.zeta_m
                    .values()
                    .iter()
                    .map(|&z| num(z))
                    .collect::<Vec<_>>()
                    .join("/"),
                p.stiffness,
                p.contact_ratio,
                p.name
            ),
        ),
        ("band", band_words(search)),
        (
            "phases",
            format!("{} over each set's phasing range g/z2", spec.phase_points),
        ),
        ("objective", objective_words(search)),
        (
            "assembly error",
            format!(
                "{} (the worst objective within it is given)",
                spec.phase_tol
            ),
        ),
        (
            "coexisting responses",
            if spec.initial_states > 1 {
                format!(
                    "{} spread starts at every band point of the best phase",
                    spec.initial_states
                )
            } else {
                "not assessed (--initial-states 1)".into()
            },
        ),
        (
            "steady state",
            format!(
                "{}, engine {}, transient {} and record {} stage-I cycles (whole system periods)",
                st.steady, st.engine, st.transient_cycles, st.record_cycles
            ),
        ),
    ];
    for (k, v) in rows {
        md += &format!("| {k} | {v} |\n");
    }
    md += "\n## The sets\n\n";
    for l in summary_lines(search, &summary(enumeration, outcomes)) {
        md += &format!("- {l}\n");
    }
    let all = all_rows(search, enumeration, outcomes);
    let top: Vec<&Row> = all
        .iter()
        .filter(|r| r.rank.is_some())
        .take(spec.top)
        .collect();
    md += &format!("\n## The ranking (top {})\n\n", top.len());
    md += "| rank | z1/z2/z3/z4 | ratio | gcd | phasing range | best phi | gear 3 [deg] | objective [m/s] | from rest [m/s] | worst phase [m/s] | reduction [%] | within the tolerance [m/s] | kept [%] | marks |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for r in &top {
        md += &format!("| {} |\n", ranked_cells(r).join(" | "));
    }
    md += "\nThe objective is at the best phase, over the worse response where several coexist (what is ranked); from rest, worst phase, reduction, within the tolerance and kept compare every phase like for like, each response from the static equilibrium. Marks: `c` coexisting responses at the best phase, `u` one of them unbounded, `*` points not settled, `~` not periodic on the best phase's band.\n";
    md += "\n## The top sets\n";
    for r in &top {
        md += &set_section(search, r, figures);
    }
    let failed: Vec<&Row> = all.iter().filter(|r| r.rank.is_none()).collect();
    if !failed.is_empty() {
        md += "\n## Sets that failed\n\n";
        for r in failed {
            md += &format!("- {}: {}\n", teeth_text(&r.teeth), r.status);
        }
    }
    md
}

/// One top set's section: theory, phase, assembly instruction, figure.
fn set_section(search: &Search, r: &Row, figures: bool) -> String {
    let x = r.result.as_ref().expect("ranked rows are evaluated");
    let a = x.assembly;
    let mut s = format!(
        "\n### {}. z = {}\n\n",
        r.rank.unwrap_or(0),
        teeth_text(&r.teeth)
    );
    s += &format!(
        "- ratio {} ({:+.3} %), stages {}, centre distances {} mm, contact ratios {}\n",
        num(r.ratio),
        r.ratio_error_percent,
        listed(&r.stage_ratio),
        listed(&r.centre_distance_mm),
        listed(&r.contact_ratio)
    );
    s += &format!(
        "- phasing: gcd(z2, z3) = {}, phasing range g/z2 = {} stage-II mesh cycles, system period {} stage-I mesh cycles\n",
        r.gcd,
        num(r.phase_range_cycles),
        r.system_period_mesh_cycles
    );
    s += &format!(
        "- best phase phi = {} stage-II mesh cycles: objective {} ({} m/s) from rest; worst phase {}: {}; reduction {:.1} %\n",
        num(x.best_phase_cycles),
        num(x.objective_from_rest_nd),
        num(x.objective_from_rest_m_per_s),
        num(x.worst_phase_cycles),
        num(x.objective_worst_nd),
        x.reduction_percent
    );
    s += &format!(
        "- within an assembly error of +-{} cycles: objective up to {}, reduction kept {:.1} %\n",
        num(x.phase_tol_cycles),
        num(x.objective_within_tol_nd),
        x.reduction_within_tol_percent
    );
    s += &format!(
        "- coexisting responses: {}\n",
        coexisting_words(&x.coexisting)
    );
    s += &format!(
        "- ranked objective: {} ({} m/s)\n",
        num(x.objective_nd),
        num(x.objective_m_per_s)
    );
    if x.not_settled_points + x.not_periodic_points > 0 {
        s += &format!(
            "- verdicts: {} of the grid's points not settled, {} not periodic ({} and {} on the best phase's band)\n",
            x.not_settled_points,
            x.not_periodic_points,
            x.not_settled_at_best,
            x.not_periodic_at_best
        );
    }
    s += &format!(
        "- **assembly**: turn gear 3 forward by {} deg ({} of its tooth pitches) against gear 2 from the reference position (a stage-II pair entering contact as a stage-I pair does); any multiple of {} deg may be added\n",
        num(a.gear3_degrees),
        num(a.gear3_teeth),
        num(a.repeat_degrees)
    );
    if figures {
        let stem = figure_stem(&r.teeth);
        s += &format!(
            "\n![RMS {} over the band: max and min over phi, and at the best phase]({stem}.png)\n([SVG]({stem}.svg))\n",
            response(search)
        );
    }
    s
}
