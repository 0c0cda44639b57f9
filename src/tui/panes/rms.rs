//! RMS versus phase at the current Omega over the complete phasing range: both curves as they
//! fill in, each on its own scale (its minimum at the bottom, its maximum at the top, so a
//! 1 % variation of one is not drawn flat beside the other), the current phi, the optimal
//! phases marked and listed, and what the phase is worth (worst phase, max -> min, the
//! reduction) from the library's [`PhaseWorth`].

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph, Wrap};

use crate::measure::PhaseWorth;
use crate::stage::Stage;
use crate::sweep::PhaseSweep;

use super::{fmt_axis, inner, note, pane_block};
use crate::tui::app::{App, SWEEP_TOLERANCE};
use crate::tui::theme::Theme;

/// Points, stage and kind of one plotted curve.
type Curve = (Vec<(f64, f64)>, usize, GraphType);

/// Width reserved left of the plot for the y labels (`" max"` and the axis).
const Y_LABEL_WIDTH: u16 = 5;

pub fn render(f: &mut Frame, area: Rect, app: &mut App, focused: bool) {
    let th = app.theme;
    let sw = &app.sweep;
    let progress = if sw.error.is_some() {
        "failed".to_string()
    } else if sw.complete {
        format!("{} points", sw.result.as_ref().map_or(0, |r| r.phase.len()))
    } else {
        format!(
            "pass {} · {}/{}",
            sw.pass + 1,
            sw.partial.len(),
            sw.points.max(1)
        )
    };
    let title = Line::from(vec![
        Span::raw(format!("RMS vs phase at Omega {:.3} ", app.op.omega)),
        Span::styled(th.stage_label(0), th.stage1()),
        Span::raw(" "),
        Span::styled(th.stage_label(1), th.stage2()),
        Span::styled(format!(" · {progress}"), th.dim()),
    ]);
    let block = pane_block(title, focused, &th);
    let body = inner(area);
    f.render_widget(block, area);
    if let Some(e) = &sw.error {
        f.render_widget(
            Paragraph::new(e.clone())
                .style(th.error())
                .wrap(Wrap { trim: true }),
            body,
        );
        return;
    }
    let range = app.model.phasing.phase_range();
    // two lines per quantity where there is room (the list, then the worth), else one
    let two_lines = body.height >= 10;
    let list_height = if two_lines { 4 } else { 2 };
    let [plot, list] =
        Layout::vertical([Constraint::Fill(1), Constraint::Length(list_height)]).areas(body);
    let mut curves: Vec<Curve> = Vec::new();
    if let Some(r) = &sw.result {
        // periodic: close the curve at phi = range
        let close = |v: &[f64]| -> Vec<(f64, f64)> {
            let mut p: Vec<(f64, f64)> = r.phase.iter().copied().zip(v.iter().copied()).collect();
            if let Some(first) = v.first() {
                p.push((range, *first));
            }
            p
        };
        for (stage, rms) in r.rms.enumerate() {
            curves.push((close(rms), stage.index(), GraphType::Line));
        }
    }
    if !sw.partial.is_empty() {
        for j in 0..2 {
            curves.push((
                sw.partial.iter().map(|c| (c.phase, c.rms[j])).collect(),
                j,
                GraphType::Scatter,
            ));
        }
    }
    if curves.is_empty() {
        app.hits.rms_plot = None;
        f.render_widget(note("computing the first points...", &th), plot);
        return;
    }
    // each stage's own scale, from all its points (the finished curve and the pass running),
    // at least the optimal-phase tolerance tall: a curve the phase does not change stays flat
    // instead of blowing its numerical noise up to the pane's height
    let scale: [[f64; 2]; 2] = [0, 1].map(|j| {
        let values: Vec<f64> = curves
            .iter()
            .filter(|c| c.1 == j)
            .flat_map(|c| c.0.iter().map(|p| p.1))
            .collect();
        let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
        own_range(values.into_iter(), SWEEP_TOLERANCE * mean.abs())
    });
    let norm = |j: usize, v: f64| {
        let [lo, hi] = scale[j];
        if hi > lo { (v - lo) / (hi - lo) } else { 0.5 }
    };
    let normalised: Vec<Curve> = curves
        .iter()
        .map(|(p, j, kind)| {
            (
                p.iter().map(|&(x, y)| (x, norm(*j, y))).collect(),
                *j,
                *kind,
            )
        })
        .collect();
    let cursor = vec![(app.op.phase, -0.05), (app.op.phase, 1.05)];
    let optimal: Vec<(f64, f64)> = sw
        .result
        .as_ref()
        .map(|r| {
            r.worth
                .enumerate()
                .flat_map(|(stage, w)| {
                    w.optimal
                        .iter()
                        .map(move |o| (o.phase, norm(stage.index(), o.rms)))
                })
                .collect()
        })
        .unwrap_or_default();
    let mut datasets: Vec<Dataset> = vec![
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(th.dim())
            .data(&cursor),
    ];
    for (p, j, kind) in &normalised {
        let marker = if *kind == GraphType::Scatter {
            Marker::Dot
        } else {
            th.stage_marker(*j)
        };
        datasets.push(
            Dataset::default()
                .marker(marker)
                .graph_type(*kind)
                .style(th.stage(*j))
                .data(p),
        );
    }
    datasets.push(
        Dataset::default()
            .marker(Marker::Block)
            .graph_type(GraphType::Scatter)
            .style(th.marker())
            .data(&optimal),
    );
    let x_axis = Axis::default()
        .style(th.dim())
        .bounds([0.0, range])
        .labels(["0".to_string(), format!("phi  {}", fmt_axis(range))]);
    let y_axis = Axis::default()
        .style(th.dim())
        .bounds([-0.05, 1.05])
        .labels([" min", " max"]);
    f.render_widget(
        Chart::new(datasets)
            .x_axis(x_axis)
            .y_axis(y_axis)
            .legend_position(None),
        plot,
    );
    app.hits.rms_plot = Some(Rect {
        x: plot.x + Y_LABEL_WIDTH,
        y: plot.y,
        width: plot.width.saturating_sub(Y_LABEL_WIDTH),
        height: plot.height.saturating_sub(2),
    });
    let lines = match &sw.result {
        None => vec![Line::from(Span::styled(
            "optimal phases after the first pass",
            th.dim(),
        ))],
        Some(r) => (0..2)
            .flat_map(|j| quantity_lines(r, j, app.quantity == j, two_lines, &th))
            .collect(),
    };
    f.render_widget(Paragraph::new(lines), list);
}

/// Smallest and largest finite value, widened about its middle to at least `min_span`;
/// `[0, 1]` when there is none.
fn own_range(values: impl Iterator<Item = f64>, min_span: f64) -> [f64; 2] {
    let Some([lo, hi]) = super::finite_bounds(values) else {
        return [0.0, 1.0];
    };
    let grow = 0.5 * (min_span - (hi - lo)).max(0.0);
    [lo - grow, hi + grow]
}

/// The lines of stage `j`: its optimal phases (`>` when `o` follows it), and what the phase is
/// worth: `worst 0.0104: 0.4201 -> 0.4143 (-1.4 %)`. One line: the list and the reduction.
fn quantity_lines(
    r: &PhaseSweep,
    j: usize,
    selected: bool,
    two_lines: bool,
    th: &Theme,
) -> Vec<Line<'static>> {
    let v = &r.worth[Stage::at(j)];
    let worth = (!r.phase.is_empty()).then_some(v);
    let mark = Span::styled(if selected { ">" } else { " " }, th.marker());
    let name = Span::styled(th.stage_label(j), th.stage(j));
    let mut first = vec![mark];
    if v.no_effect {
        first.extend([name, Span::raw(": phase has no effect")]);
    } else {
        first.extend([
            Span::styled("optimal ", th.marker()),
            name,
            Span::raw(format!(": {}", optimal_list(v))),
        ]);
    }
    let Some(w) = worth else {
        return vec![Line::from(first)];
    };
    if !two_lines {
        first.push(Span::styled(
            format!(" (-{})", percent(w.reduction_percent)),
            th.dim(),
        ));
        return vec![Line::from(first)];
    }
    vec![Line::from(first), Line::from(worth_text(w))]
}

/// `"0.1234 0.3750"`, or `"none"`.
fn optimal_list(v: &PhaseWorth) -> String {
    let list = v
        .optimal
        .iter()
        .map(|o| format!("{:.4}", o.phase))
        .collect::<Vec<_>>()
        .join(" ");
    if list.is_empty() { "none".into() } else { list }
}

/// `"  worst 0.0104: 0.4201 -> 0.4143 (-1.4 %)"`.
pub fn worth_text(w: &PhaseWorth) -> String {
    format!(
        "  worst {:.4}: {} -> {} (-{})",
        w.worst_phase,
        rms_number(w.rms_max),
        rms_number(w.rms_min),
        percent(w.reduction_percent)
    )
}

/// A reduction in percent to two significant digits (`1.4 %`, `23 %`, `0.052 %`).
pub fn percent(p: f64) -> String {
    if p >= 10.0 {
        format!("{p:.0} %")
    } else if p >= 1.0 {
        format!("{p:.1} %")
    } else if p >= 0.1 {
        format!("{p:.2} %")
    } else {
        format!("{p:.1e} %")
    }
}

/// Four decimals, or three significant digits below 0.01.
fn rms_number(x: f64) -> String {
    if x != 0.0 && x.abs() < 0.01 {
        format!("{x:.2e}")
    } else {
        format!("{x:.4}")
    }
}
