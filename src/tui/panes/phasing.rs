//! The phasing diagram: the rectangular stiffness waves of both stages over one system period
//! at the current phase, and the coupled state (pairs in contact in both meshes) as a strip.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph};

use super::{fmt_axis, inner, pane_block};
use crate::tui::app::App;

/// Colours (or characters) of the coupled states, indexed by `(pairs1 > n1, pairs2 > n2)`.
fn state_style(app: &App, double: [bool; 2]) -> (char, Style) {
    let th = &app.theme;
    match double {
        [true, true] => ('#', th.fg(Color::Green)),
        [true, false] => ('1', th.stage1()),
        [false, true] => ('2', th.stage2()),
        [false, false] => ('.', th.dim()),
    }
}

pub fn render(f: &mut Frame, area: Rect, app: &App, focused: bool) {
    let th = &app.theme;
    let ph = app.model.phasing;
    let range = ph.phase_range();
    let shift = app.op.phase / ph.mesh_ratio();
    let title = format!(
        "Phasing diagram phi {:.4}/{:.4} II{:+.3} cyc",
        app.op.phase, range, shift
    );
    f.render_widget(pane_block(title, focused, th), area);
    let body = inner(area);
    if body.height < 4 || body.width < 20 {
        return;
    }
    let [chart_area, strip_area, legend_area] = Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(body);
    let sched = &app.schedule;
    let n_min = app.model.waves.map(|w| w.min_pairs());
    let width = chart_area.width.saturating_sub(6).max(1) as usize;
    // two braille dots per cell: enough samples to place every switch within half a dot
    let samples = sched.sample_waves(width * 4);
    let level = |j: usize, pairs: u32| -> f64 {
        let base = if j == 0 { 2.2 } else { 0.2 };
        base + if pairs > n_min[j] { 1.0 } else { 0.0 }
    };
    let trace = |j: usize| -> Vec<(f64, f64)> {
        let mut pts = Vec::with_capacity(samples.len() * 2);
        let mut prev: Option<f64> = None;
        for s in &samples {
            let y = level(j, s.pairs[j]);
            if let Some(p) = prev
                && p != y
            {
                pts.push((s.cycles, p));
            }
            pts.push((s.cycles, y));
            prev = Some(y);
        }
        pts
    };
    let (k1, k2) = (trace(0), trace(1));
    let period = sched.period;
    let datasets = vec![
        Dataset::default()
            .name("k1")
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(th.stage1())
            .data(&k1),
        Dataset::default()
            .name("k2")
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(th.stage2())
            .data(&k2),
    ];
    let x_axis = Axis::default()
        .style(th.dim())
        .bounds([0.0, period])
        .labels([
            "0".to_string(),
            format!("{} stage-I cycles", fmt_axis(period)),
        ]);
    let y_axis = Axis::default()
        .style(th.dim())
        .bounds([0.0, 3.4])
        .labels(["k2", "", "k1"].map(String::from).to_vec());
    f.render_widget(
        Chart::new(datasets)
            .x_axis(x_axis)
            .y_axis(y_axis)
            .legend_position(None),
        chart_area,
    );
    // the coupled state strip, aligned with the plot area
    let off = 3u16;
    let strip_w = strip_area.width.saturating_sub(off) as usize;
    let strip = sched.sample_waves(strip_w.max(1));
    let mut spans = vec![Span::styled("   ", th.dim())];
    for s in &strip {
        let (ch, style) = state_style(app, [s.pairs[0] > n_min[0], s.pairs[1] > n_min[1]]);
        let ch = if th.colored() { '█' } else { ch };
        spans.push(Span::styled(ch.to_string(), style));
    }
    f.render_widget(Paragraph::new(Line::from(spans)), strip_area);
    let mut legend = vec![Span::styled("pairs I+II: ", th.dim())];
    for (double, text) in [
        ([true, true], "2+2"),
        ([true, false], "2+1"),
        ([false, true], "1+2"),
        ([false, false], "1+1"),
    ] {
        let (ch, style) = state_style(app, double);
        let ch = if th.colored() { '█' } else { ch };
        legend.push(Span::styled(ch.to_string(), style));
        legend.push(Span::raw(format!(" {text} ")));
    }
    f.render_widget(Paragraph::new(Line::from(legend)), legend_area);
}
