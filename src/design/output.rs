//! A search's outputs, each a pure function of the search, its enumeration and its outcomes (so
//! a merged search writes the same bytes as an unsharded one): `designs.csv`, the ranked table
//! for stdout, `report.md`, the JSON form and the figures' data.
//!
//! Units: `_nd` columns are dimensionless as in docs/model.md section 4.6 (RMS of `u'` in stage-I
//! half backlashes per `1/omega_n`); `_m_per_s` is the same RMS as a velocity, `b1 omega_n u'`;
//! phases in stage-II mesh cycles (`_cycles`); the ranked objective is at the best phase, over
//! the worse response where several coexist.

use std::io::Write;

use serde::Serialize;

use super::assembly::{Assembly, assembly};
use super::enumerate::{Candidate, Enumeration, Refusals};
use super::evaluate::{Coexisting, SetEvaluation};
use super::rank::{failed, ranking};
use super::search::{SetOutcome, SetResult};
use super::spec::{BandUnit, Search};
use crate::numfmt::num;
use crate::phase::TwoStagePhasing;

/// How many sets each stage of the search kept.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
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
        refused: enumeration.refused,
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
    pub teeth: [u32; 4],
    pub ratio: f64,
    pub ratio_error_percent: f64,
    pub stage_ratio: [f64; 2],
    pub centre_distance_mm: [f64; 2],
    pub contact_ratio: [f64; 2],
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
    let t = outcome.teeth;
    let phasing = TwoStagePhasing::new(t);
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
        teeth: t,
        ratio,
        ratio_error_percent: 100.0 * (ratio - target) / target,
        stage_ratio: [t[1] as f64 / t[0] as f64, t[3] as f64 / t[2] as f64],
        centre_distance_mm: candidate.centre_distance_mm,
        contact_ratio: candidate.contact_ratio,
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
    let units = search.units(outcome.teeth[0], e.wn);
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

/// The judged response's name.
pub fn response(search: &Search) -> &'static str {
    ["u1'", "u3'"][search.rules.stage]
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
fn ranked_cells(r: &Row) -> [String; 14] {
    let x = r.result.as_ref().expect("ranked rows are evaluated");
    [
        r.rank.unwrap_or(0).to_string(),
        teeth_text(r.teeth),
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

fn teeth_text(t: [u32; 4]) -> String {
    format!("{}/{}/{}/{}", t[0], t[1], t[2], t[3])
}

/// The summary lines (sets kept and refused) of a search.
pub fn summary_lines(search: &Search, s: &Summary) -> Vec<String> {
    let r = s.refused;
    let stages = |v: [usize; 2]| format!("{} (stage I {}, stage II {})", v[0] + v[1], v[0], v[1]);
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
            stages(r.centre_distance),
            stages(r.interference),
            stages(r.contact_ratio)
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

/// The ranked table for stdout: the top rows and the summary.
pub fn table(search: &Search, enumeration: &Enumeration, outcomes: &[SetOutcome]) -> String {
    let mut out = String::new();
    let rows = all_rows(search, enumeration, outcomes);
    out += &format!(
        "design: total ratio {} within {} %, objective {}, {}; phase tolerance {}\n",
        num(search.space.ratio.value()),
        num(100.0 * search.space.tolerance.value()),
        objective_words(search),
        band_words(search),
        search.spec.phase_tol
    );
    out += &format!(
        "{:>4}  {:<11} {:>8} {:>3} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10} {:>6} {:>10} {:>6}  marks\n",
        "rank",
        "z1/z2/z3/z4",
        "ratio",
        "gcd",
        "range",
        "best phi",
        "gear3 deg",
        "obj m/s",
        "rest m/s",
        "worst m/s",
        "red %",
        "tol m/s",
        "kept %"
    );
    const WIDTHS: [usize; 13] = [4, 11, 8, 3, 9, 9, 9, 10, 10, 10, 6, 10, 6];
    for r in rows
        .iter()
        .filter(|r| r.rank.is_some())
        .take(search.spec.top)
    {
        let cells = ranked_cells(r);
        for (k, (c, w)) in cells.iter().zip(WIDTHS).enumerate() {
            out += &match k {
                0 => format!("{c:>w$}  "),
                1 => format!("{c:<w$} "),
                _ => format!("{c:>w$} "),
            };
        }
        out += &format!(" {}\n", cells[13]);
    }
    out += "obj: at the best phase over the worse response where several coexist (ranked); rest, worst, red, tol, kept: every phase from the static equilibrium\n";
    out += "marks: c coexisting responses at the best phase, u one of them unbounded, * points not settled, ~ not periodic on its band\n";
    for l in summary_lines(search, &summary(enumeration, outcomes)) {
        out += &l;
        out.push('\n');
    }
    for r in rows.iter().filter(|r| r.rank.is_none()) {
        out += &format!("failed {}: {}\n", teeth_text(r.teeth), r.status);
    }
    out
}

/// The JSON form: the inputs, the summary and the top rows.
#[derive(Serialize)]
pub struct Json<'a> {
    pub tool: &'a str,
    pub search: &'a super::spec::DesignSpec,
    pub summary: Summary,
    pub designs: Vec<Row>,
}

/// [`Json`] of a search.
pub fn json<'a>(
    search: &'a Search,
    enumeration: &Enumeration,
    outcomes: &[SetOutcome],
) -> Json<'a> {
    let mut designs = all_rows(search, enumeration, outcomes);
    let ranked = designs.iter().filter(|r| r.rank.is_some()).count();
    designs.truncate(ranked.min(search.spec.top));
    Json {
        tool: super::spec::TOOL,
        search: &search.spec,
        summary: summary(enumeration, outcomes),
        designs,
    }
}

/// The stem of a set's figure files, `set_17-32-17-36`.
pub fn figure_stem(teeth: [u32; 4]) -> String {
    format!("set_{}-{}-{}-{}", teeth[0], teeth[1], teeth[2], teeth[3])
}

/// The band axis of a set's figure: its label and the set's band points in the band's unit.
pub fn figure_axis(search: &Search, e: &SetEvaluation) -> (&'static str, Vec<f64>) {
    match search.spec.band.unit {
        BandUnit::Omega => ("Omega (stage-I mesh frequency / omega_n)", e.omegas.clone()),
        BandUnit::Rpm => ("input speed [rpm]", search.band_values()),
        BandUnit::MeshHz => ("stage-I mesh frequency [Hz]", search.band_values()),
    }
}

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
                num(p.zeta_m),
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
            md += &format!("- {}: {}\n", teeth_text(r.teeth), r.status);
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
        teeth_text(r.teeth)
    );
    s += &format!(
        "- ratio {} ({:+.3} %), stages {} and {}, centre distances {} and {} mm, contact ratios {} and {}\n",
        num(r.ratio),
        r.ratio_error_percent,
        num(r.stage_ratio[0]),
        num(r.stage_ratio[1]),
        num(r.centre_distance_mm[0]),
        num(r.centre_distance_mm[1]),
        num(r.contact_ratio[0]),
        num(r.contact_ratio[1])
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
        let stem = figure_stem(r.teeth);
        s += &format!(
            "\n![RMS {} over the band: max and min over phi, and at the best phase]({stem}.png)\n([SVG]({stem}.svg))\n",
            response(search)
        );
    }
    s
}

fn coexisting_words(c: &Coexisting) -> String {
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
