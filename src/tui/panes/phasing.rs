//! The phasing diagram: the rectangular stiffness waves of both stages over the first cycles of
//! the system period at the current phase (keys `+`/`-`; a coprime set's long period is
//! otherwise a smear), and the coupled state (pairs in contact in both meshes) as a strip whose
//! glyphs say which stage is high without colour: the top half is stage I, the bottom stage II.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph};

use super::{inner, pane_block};
use crate::tui::app::App;

/// Glyph and colour of the coupled state, indexed by `(pairs1 > n1, pairs2 > n2)`: the top
/// half of the cell is stage I, the bottom half stage II.
fn state_style(app: &App, double: [bool; 2]) -> (char, Style) {
    let th = &app.theme;
    match double {
        [true, true] => ('█', th.fg(Color::Green)),
        [true, false] => ('▀', th.stage1()),
        [false, true] => ('▄', th.stage2()),
        [false, false] => ('·', th.dim()),
    }
}

pub fn render(f: &mut Frame, area: Rect, app: &App, focused: bool) {
    let th = &app.theme;
    let ph = app.model.phasing;
    let range = ph.phase_range();
    // a positive phi advances stage II: its wave runs phi / (z3/z2) stage-I cycles ahead
    let shift = app.op.phase / ph.mesh_ratio();
    let (phi, ahead) = (
        format!("phi {:.4}/{:.4}", app.op.phase, range),
        format!("{shift:.3} cyc ahead"),
    );
    // where the title cannot hold the shift, the legend line does
    let (title, shift_in_legend) = if area.width >= 64 {
        (format!("Phasing diagram {phi}: stage II {ahead}"), false)
    } else if area.width >= 48 {
        (format!("Phasing diagram {phi}"), true)
    } else {
        // the compact layout's tab already says Phasing
        (format!("{phi}: stage II {ahead}"), false)
    };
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
    let period = sched.period;
    let span = (app.phasing_cycles as f64).min(period);
    let samples = sched.sample_waves_over(span, width * 4);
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
        .bounds([0.0, span])
        .labels(["0".to_string(), window_label(span, period)]);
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
    let strip = sched.sample_waves_over(span, strip_w.max(1));
    let mut spans = vec![Span::styled("   ", th.dim())];
    for s in &strip {
        let (ch, style) = state_style(app, [s.pairs[0] > n_min[0], s.pairs[1] > n_min[1]]);
        spans.push(Span::styled(ch.to_string(), style));
    }
    f.render_widget(Paragraph::new(Line::from(spans)), strip_area);
    let mut legend = vec![Span::styled("I+II: ", th.dim())];
    let hi = n_min.map(|n| n + 1);
    for double in [[true, true], [true, false], [false, true], [false, false]] {
        let (ch, style) = state_style(app, double);
        let count = |j: usize| if double[j] { hi[j] } else { n_min[j] };
        legend.push(Span::styled(ch.to_string(), style));
        legend.push(Span::raw(format!("{}+{} ", count(0), count(1))));
    }
    if shift_in_legend {
        legend.push(Span::styled(format!("· II {ahead}"), th.dim()));
    }
    f.render_widget(Paragraph::new(Line::from(legend)), legend_area);
}

/// The x axis's end: `"25 stage-I cycles"` for a whole period, else the window and the
/// period, `"4 of 25 cyc (+/-)"`.
pub(super) fn window_label(span: f64, period: f64) -> String {
    // both are whole numbers of stage-I cycles
    if span >= period {
        format!("{period:.0} stage-I cycles")
    } else {
        format!("{span:.0} of {period:.0} cyc (+/-)")
    }
}
