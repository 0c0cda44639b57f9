//! The stiffness view in the phasing diagram's place (key `K`): the mesh curve `k(s)` of the
//! chosen method for both stages over the phasing diagram's window of the system period at the
//! current phase, each beside its rectangular wave of the same mean (docs/stiffness.md). The
//! curve is a braille line, the wave a dotted one, so they differ without colour.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph};

use super::phasing::window_label;
use super::{inner, note, pane_block, title_width};
use crate::tui::state::State;
use crate::tui::text::fit_title;

/// The legend's glyphs: the curve (braille) and the wave (dots).
pub const LEGEND: [(&str, &str); 2] = [("⣀⣀", "curve k(s)"), ("• •", "rectangular wave")];

/// Samples the view draws in a pane of `area`: two braille dots per cell of the plot (the
/// pane minus its border and the y labels), both ends included; `None` where nothing is drawn.
pub fn samples_for(area: Rect) -> Option<usize> {
    let body = inner(area);
    if body.height < 5 || body.width < 24 {
        return None;
    }
    let width = body.width.saturating_sub(10).max(2) as usize;
    Some(2 * width + 1)
}

/// The method, or that the single-pair stiffness is given directly.
fn method_name(s: &State) -> String {
    let p = &s.study.model.params;
    match p.kt {
        Some(_) => "direct k_t".into(),
        None => p.stiffness.to_string(),
    }
}

pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = &s.view.theme;
    let method = method_name(s);
    let phase = s.study.op.phase();
    let title = fit_title(
        vec![
            (vec![Span::raw("Mesh stiffness ")], 2),
            (vec![Span::raw(format!("[N/m] {method}"))], 0),
            (vec![Span::raw(format!(" phi {phase:.4}"))], 1),
        ],
        title_width(area),
    );
    f.render_widget(pane_block(title, focused, th), area);
    let body = inner(area);
    if samples_for(area).is_none() {
        return;
    }
    // the samples of what is shown now, once the worker has them
    let wanted = s.stiffness_wanted();
    let samples = s
        .results
        .stiffness
        .as_ref()
        .filter(|m| wanted.as_ref() == Some(&m.key));
    let Some(m) = samples else {
        let text = if s.stages() != 2 {
            "the stiffness view samples two-stage trains today (K again: the phasing diagram)"
        } else {
            super::waiting_note(s).unwrap_or("sampling the mesh stiffness curves...")
        };
        f.render_widget(note(text, th), body);
        return;
    };
    // one chart per stage, stage I on top, and the legend
    let stages = m.bounds.len();
    let mut rows = vec![Constraint::Fill(1); stages];
    rows.push(Constraint::Length(1));
    let areas = Layout::vertical(rows).split(body);
    let legend = areas[stages];
    let span = m.key.span;
    let x_label = window_label(span, s.study.period());
    for (j, &chart_area) in areas.iter().take(stages).enumerate() {
        let curve: Vec<(f64, f64)> = m.samples.iter().map(|x| (x.cycles, x.curve[j])).collect();
        // every fourth sample: a dotted line that leaves the curve visible between its dots
        let rect: Vec<(f64, f64)> = m
            .samples
            .iter()
            .step_by(4)
            .map(|x| (x.cycles, x.rect[j]))
            .collect();
        // the x axis's labels under the lowest chart only
        let x_label = if j + 1 == stages {
            x_label.as_str()
        } else {
            ""
        };
        let axes = (span, x_label, m.bounds[j]);
        let chart = stage_chart(&curve, &rect, j, axes, th.stage(j), th.dim());
        f.render_widget(chart, chart_area);
    }
    let legend_line = Line::from(vec![
        Span::styled(format!("{} ", LEGEND[0].0), th.marker()),
        Span::raw(format!("{}  ", LEGEND[0].1)),
        Span::styled(format!("{} ", LEGEND[1].0), th.marker()),
        Span::raw(LEGEND[1].1),
    ]);
    f.render_widget(Paragraph::new(legend_line), legend);
}

/// Stage `j`'s chart: the curve as a braille line, the wave as dots; the x axis of the
/// window `span` with its label (an empty one: no labels), the y axis `[lo, hi]` in N/m.
fn stage_chart<'a>(
    curve: &'a [(f64, f64)],
    rect: &'a [(f64, f64)],
    j: usize,
    (span, x_label, [lo, hi]): (f64, &str, [f64; 2]),
    style: Style,
    dim: Style,
) -> Chart<'a> {
    let name = crate::tui::stage::roman(j);
    let datasets = vec![
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(style)
            .data(curve),
        Dataset::default()
            .marker(Marker::Dot)
            .graph_type(GraphType::Scatter)
            .style(style)
            .data(rect),
    ];
    let x_axis = Axis::default()
        .style(dim)
        .bounds([0.0, span])
        .labels(if x_label.is_empty() {
            vec![]
        } else {
            vec!["0".to_string(), x_label.to_string()]
        });
    let y_axis = Axis::default()
        .style(dim)
        .bounds([lo, hi])
        .labels(vec![format!("{name:<2} {lo:.2e}"), format!("   {hi:.2e}")]);
    Chart::new(datasets)
        .x_axis(x_axis)
        .y_axis(y_axis)
        .legend_position(None)
}
