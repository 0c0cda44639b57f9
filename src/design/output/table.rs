//! The ranked table for stdout and the JSON form.

use serde::Serialize;

use super::{
    Row, Summary, all_rows, band_words, objective_words, ranked_cells, summary, summary_lines,
    teeth_text,
};
use crate::design::enumerate::Enumeration;
use crate::design::search::SetOutcome;
use crate::design::spec::Search;
use crate::numfmt::num;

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
        out += &format!("failed {}: {}\n", teeth_text(&r.teeth), r.status);
    }
    out
}

/// The JSON form: the inputs, the summary and the top rows.
#[derive(Serialize)]
pub struct Json<'a> {
    pub tool: &'a str,
    pub search: &'a crate::design::spec::DesignSpec,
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
        tool: crate::design::spec::TOOL,
        search: &search.spec,
        summary: summary(enumeration, outcomes),
        designs,
    }
}
