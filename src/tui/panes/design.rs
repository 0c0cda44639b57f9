//! The design view (`d`): a design search's ranked tooth sets over the live panes, the status
//! bar left in sight. The columns that do not fit the width are left out, the least telling
//! first; the selected set's assembly instruction stands under the list.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Wrap};

use super::pane_block;
use crate::design::output::{DesignRow, Designs, RankedSet};
use crate::numfmt::num;
use crate::tui::design::{DesignList, teeth_text};
use crate::tui::state::State;
use crate::tui::text::wrap;
use crate::tui::theme::Theme;

/// What the marks column says, for the legend.
pub const MARKS_LEGEND: &str = "marks: c coexisting responses (ranked over the worse), u one \
    unbounded, * points not settled, ~ not periodic, on the best phase's band";

/// A column of the list: its heading, width, when it goes (the lower the sooner), and its
/// cell; a failed set (no ranked result) has `None` where its status takes the rest of the line.
struct Column {
    head: &'static str,
    width: usize,
    keep: u8,
    cell: fn(&DesignRow, Option<&RankedSet>) -> Option<String>,
}

/// The teeth column: text, left-aligned (the others are numbers, right-aligned).
const TEETH: &str = "z1/z2/z3/z4";

const fn column(
    head: &'static str,
    width: usize,
    keep: u8,
    cell: fn(&DesignRow, Option<&RankedSet>) -> Option<String>,
) -> Column {
    Column {
        head,
        width,
        keep,
        cell,
    }
}

const COLUMNS: [Column; 11] = [
    column("rank", 4, 9, |r, _| {
        Some(r.rank.map_or("-".into(), |k| k.to_string()))
    }),
    column(TEETH, 12, 9, |r, _| Some(teeth_text(&r.teeth))),
    column("ratio", 8, 6, |r, _| Some(num(r.ratio))),
    column("gcd", 3, 3, |r, _| Some(r.gcd.to_string())),
    column("range", 9, 1, |r, x| x.map(|_| num(r.phase_range_cycles))),
    column("best phi", 9, 8, |_, x| x.map(|x| num(x.best_phase_cycles))),
    column("gear3 deg", 9, 2, |_, x| x.map(|x| num(x.gear3_angle_deg))),
    column("obj m/s", 9, 9, |_, x| x.map(|x| num(x.objective_m_per_s))),
    column("worst m/s", 9, 5, |_, x| {
        x.map(|x| num(x.objective_worst_m_per_s))
    }),
    column("red %", 6, 7, |_, x| {
        x.map(|x| format!("{:.1}", x.reduction_percent))
    }),
    column("kept %", 6, 4, |_, x| {
        x.map(|x| format!("{:.1}", x.reduction_within_tol_percent))
    }),
];

/// The marks of a ranked set, as `gearphase design` writes them.
pub fn marks(x: &RankedSet) -> String {
    let mut m = String::new();
    match x.coexisting.as_str() {
        "found" => m.push('c'),
        "unbounded" => m.push('u'),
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

/// The columns shown in `width` cells (the selection marker and the marks column beside them).
fn columns(width: usize) -> Vec<&'static Column> {
    let mut shown: Vec<&Column> = COLUMNS.iter().collect();
    let used = |c: &[&Column]| 2 + c.iter().map(|c| c.width + 1).sum::<usize>() + 5;
    while used(&shown) > width {
        let Some(i) = (0..shown.len())
            .filter(|&i| shown[i].keep < 9)
            .min_by_key(|&i| shown[i].keep)
        else {
            break;
        };
        shown.remove(i);
    }
    shown
}

/// `text` in column `c`'s width, the teeth left-aligned, numbers right-aligned (never cut: a
/// number keeps every digit).
fn aligned(c: &Column, text: &str) -> String {
    match c.head {
        TEETH => format!("{text:<w$}", w = c.width),
        _ => format!("{text:>w$}", w = c.width),
    }
}

fn header_line(cols: &[&Column], th: &Theme) -> Line<'static> {
    let heads: Vec<String> = cols.iter().map(|c| aligned(c, c.head)).collect();
    Line::from(Span::styled(
        format!("  {} marks", heads.join(" ")),
        th.dim(),
    ))
}

fn row_line(
    row: &DesignRow,
    cols: &[&Column],
    selected: bool,
    width: usize,
    th: &Theme,
) -> Line<'static> {
    let mut t = String::from(if selected { "> " } else { "  " });
    let mut rest = None;
    for (i, c) in cols.iter().enumerate() {
        let sep = if i == 0 { "" } else { " " };
        let Some(text) = (c.cell)(row, row.ranked.as_ref()) else {
            rest = Some(format!("{sep}{}", row.status));
            break;
        };
        t.push_str(&format!("{sep}{}", aligned(c, &text)));
    }
    let style = match (&row.ranked, selected) {
        (_, true) => th.selected(),
        (None, false) => th.error(),
        _ => Style::default(),
    };
    match (rest, &row.ranked) {
        (Some(status), _) => t.push_str(&status),
        (None, Some(x)) => t.push_str(&format!(" {}", marks(x))),
        (None, None) => {}
    }
    let t: String = t.chars().take(width).collect();
    Line::from(Span::styled(t, style))
}

/// What the selected set is, in words: its assembly instruction, or why it has none.
pub fn detail(row: &DesignRow) -> String {
    let name = teeth_text(&row.teeth);
    match &row.ranked {
        Some(x) => format!(
            "{name}: best phase phi {} stage-II mesh cycles = gear 3 turned {} deg forward \
             against gear 2; objective {} m/s ({} from rest, {} at the worst phase)",
            num(x.best_phase_cycles),
            num(x.gear3_angle_deg),
            num(x.objective_m_per_s),
            num(x.objective_from_rest_m_per_s),
            num(x.objective_worst_m_per_s),
        ),
        None => format!("{name}: {}", row.status),
    }
}

/// The list's lines for `area` (inside the frame), the selected row kept in sight.
fn list_lines(d: &Designs, selected: usize, area: Rect, th: &Theme) -> Vec<Line<'static>> {
    let evaluated = d.rows.iter().filter(|r| r.ranked.is_some()).count();
    let info = format!(
        "{evaluated} sets ranked by the objective at the best phase, {} failed; the search's \
         inputs are in its report.md",
        d.rows.len() - evaluated
    );
    if d.rows.is_empty() {
        return vec![Line::from("the search holds no set")];
    }
    let width = area.width as usize;
    let detail = d.rows.get(selected).map(detail).unwrap_or_default();
    // the list gets what the info, the header, the detail and the legend leave, as wrapped
    let rows_of = |t: &str| wrap(t, width.max(1), 0).len().max(1);
    let fixed = rows_of(&info) + 1 + rows_of(&detail) + rows_of(MARKS_LEGEND);
    let room = (area.height as usize).saturating_sub(fixed).max(1);
    let first = (selected + 1).saturating_sub(room);
    let cols = columns(width);
    let wrapped = |t: &str, style: Style| {
        wrap(t, width.max(1), 0)
            .into_iter()
            .map(move |r| Line::from(Span::styled(r, style)))
    };
    let mut lines: Vec<Line> = wrapped(&info, th.dim()).collect();
    lines.push(header_line(&cols, th));
    for (i, row) in d.rows.iter().enumerate().skip(first).take(room) {
        lines.push(row_line(row, &cols, i == selected, width, th));
    }
    lines.extend(wrapped(&detail, Style::default()));
    lines.extend(wrapped(MARKS_LEGEND, th.dim()));
    lines
}

/// The view's title: `Design: PATH (3/13)`.
fn title(s: &State) -> String {
    let d = &s.design;
    let path = d
        .source
        .as_ref()
        .map_or(String::new(), |p| format!(" {}", p.display()));
    let place = match &d.list {
        DesignList::Loaded(x) if !x.rows.is_empty() => {
            format!(" ({}/{})", d.selected + 1, x.rows.len())
        }
        _ => String::new(),
    };
    format!("Design:{path}{place}")
}

/// Draw the design view over `area` (the panes' place).
pub fn render(f: &mut Frame, area: Rect, s: &State) {
    let th = s.view.theme;
    let block = pane_block(title(s), true, &th);
    let inner = block.inner(area);
    let lines = match &s.design.list {
        DesignList::NoSource => vec![Line::from(
            "No design search loaded. Run `gearphase design ... --out DIR`, then start the \
             dashboard with `gearphase tui --design DIR` to list its ranked tooth sets here.",
        )],
        DesignList::Loading => vec![Line::from("reading the design search...")],
        DesignList::Failed(e) => vec![Line::from(Span::styled(
            format!("refused: {e}"),
            th.error(),
        ))],
        DesignList::Loaded(d) => list_lines(d, s.design.selected, inner, &th),
    };
    f.render_widget(Clear, area);
    f.render_widget(
        Paragraph::new(lines)
            .block(block)
            .wrap(Wrap { trim: false }),
        area,
    );
}
