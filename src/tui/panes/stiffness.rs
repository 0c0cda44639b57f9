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
use super::{inner, pane_block};
use crate::solve::MeshStiffnessSample;
use crate::tui::app::App;

pub fn render(f: &mut Frame, area: Rect, app: &App, focused: bool) {
    let th = &app.theme;
    let method = method_name(app);
    let title = if area.width >= 60 {
        format!("Mesh stiffness [N/m], {method}, phi {:.4}", app.op.phase)
    } else {
        format!("k [N/m] {method} phi {:.4}", app.op.phase)
    };
    f.render_widget(pane_block(title, focused, th), area);
    let body = inner(area);
    if body.height < 5 || body.width < 24 {
        return;
    }
    let [top, bottom, legend] = Layout::vertical([
        Constraint::Fill(1),
        Constraint::Fill(1),
        Constraint::Length(1),
    ])
    .areas(body);
    let sched = &app.schedule;
    let span = (app.phasing_cycles as f64).min(sched.period);
    let width = body.width.saturating_sub(10).max(2) as usize;
    // two braille dots per cell for the curve
    let samples = app
        .stiffness_curves
        .samples(&app.model, sched, span, 2 * width + 1);
    let x_label = window_label(span, sched.period);
    for (j, chart_area) in [(0, top), (1, bottom)] {
        let style = if j == 0 { th.stage1() } else { th.stage2() };
        let curve: Vec<(f64, f64)> = samples.iter().map(|s| (s.cycles, s.curve[j])).collect();
        // every fourth sample: a dotted line that leaves the curve visible between its dots
        let rect: Vec<(f64, f64)> = samples
            .iter()
            .step_by(4)
            .map(|s| (s.cycles, s.rect[j]))
            .collect();
        let bounds = level_bounds(&samples, j);
        let axes = (span, x_label.as_str(), bounds);
        let chart = stage_chart(&curve, &rect, j, axes, style, th.dim());
        f.render_widget(chart, chart_area);
    }
    let legend_line = Line::from(vec![
        Span::styled("⣀⣀ ", th.marker()),
        Span::raw("curve k(s)  "),
        Span::styled("• • ", th.marker()),
        Span::raw("rectangular wave"),
    ]);
    f.render_widget(Paragraph::new(legend_line), legend);
}

/// The method, or that the single-pair stiffness is given directly.
fn method_name(app: &App) -> String {
    match app.model.params.kt {
        Some(_) => "direct k_t".into(),
        None => app.model.params.stiffness.to_string(),
    }
}

/// Stage `j`'s stiffness range over the samples, padded by 5 % (a constant one by 0.1 %).
fn level_bounds(samples: &[MeshStiffnessSample], j: usize) -> [f64; 2] {
    let values = samples.iter().flat_map(|s| [s.curve[j], s.rect[j]]);
    let lo = values.clone().fold(f64::MAX, f64::min);
    let hi = values.fold(f64::MIN, f64::max);
    let pad = 0.05 * (hi - lo).max(1e-3 * hi.abs());
    [lo - pad, hi + pad]
}

/// One stage's chart: the curve as a braille line, the wave as dots; the x axis of the
/// window `span` with its label, the y axis `[lo, hi]` in N/m.
fn stage_chart<'a>(
    curve: &'a [(f64, f64)],
    rect: &'a [(f64, f64)],
    j: usize,
    (span, x_label, [lo, hi]): (f64, &str, [f64; 2]),
    style: Style,
    dim: Style,
) -> Chart<'a> {
    let name = if j == 0 { "I" } else { "II" };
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
        .labels(if j == 1 {
            vec!["0".to_string(), x_label.to_string()]
        } else {
            vec![]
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
