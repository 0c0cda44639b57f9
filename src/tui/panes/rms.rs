//! RMS versus phase at the current Omega over the complete phasing range: both curves as they
//! fill in, each on its own scale (its minimum at the bottom, its maximum at the top, so a
//! 1 % variation of one is not drawn flat beside the other), the current phi, the optimal
//! phases marked and listed, and what the phase is worth (worst phase, max -> min, the
//! reduction) from the library's [`PhaseWorth`](crate::measure::PhaseWorth).

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph, Wrap};

use crate::measure::PhaseWorth;
use crate::units::Units;

use super::{fmt_axis, inner, note, pane_block, stage_legend, title_width, waiting_note};
use crate::tui::stage::{STAGES, SweepCurve, sweep_curves};
use crate::tui::state::State;
use crate::tui::text::fit_title;
use crate::tui::theme::Theme;

/// Points, stage and kind of one plotted curve.
type Curve = (Vec<(f64, f64)>, usize, GraphType);

/// Width reserved left of the plot for the y labels (`" max"` and the axis).
const Y_LABEL_WIDTH: u16 = 5;

/// Draw the pane; returns the plot's area (phi across) when a curve is drawn.
pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) -> Option<Rect> {
    let th = s.view.theme;
    let sw = &s.results.sweep;
    let progress = if sw.error.is_some() {
        "failed".to_string()
    } else if s.study.building.is_some() {
        "waits for the model".to_string()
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
    let title = fit_title(
        vec![
            (vec![Span::raw("RMS vs phase ")], 3),
            (
                vec![Span::raw(format!("at Omega {:.3} ", s.study.op.omega))],
                0,
            ),
            (stage_legend(&th, STAGES), 1),
            (vec![Span::styled(format!(" · {progress}"), th.dim())], 2),
        ],
        title_width(area),
    );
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
        return None;
    }
    let range = s.study.model.phasing.phase_range();
    // two lines per quantity where there is room (the list, then the worth), else one
    let two_lines = body.height >= 10;
    let list_height = if two_lines { 2 * STAGES } else { STAGES } as u16;
    let [plot, list] =
        Layout::vertical([Constraint::Fill(1), Constraint::Length(list_height)]).areas(body);
    let mut curves: Vec<Curve> = Vec::new();
    if let Some(r) = &sw.result {
        // periodic: close the curve at phi = range
        for (j, c) in sweep_curves(r).iter().enumerate() {
            let mut p: Vec<(f64, f64)> =
                r.phase.iter().copied().zip(c.rms.iter().copied()).collect();
            if let Some(first) = c.rms.first() {
                p.push((range, *first));
            }
            curves.push((p, j, GraphType::Line));
        }
    }
    if !sw.partial.is_empty() {
        for j in 0..STAGES {
            curves.push((
                sw.partial.iter().map(|c| (c.phase, c.rms[j])).collect(),
                j,
                GraphType::Scatter,
            ));
        }
    }
    if curves.is_empty() || sw.scales.len() < STAGES {
        let text = waiting_note(s).unwrap_or("computing the first points...");
        f.render_widget(note(text, &th), plot);
        return None;
    }
    let norm = |j: usize, v: f64| {
        let [lo, hi] = sw.scales[j];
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
    let cursor = vec![(s.study.op.phase(), -0.05), (s.study.op.phase(), 1.05)];
    let optimal: Vec<(f64, f64)> = sw
        .result
        .as_ref()
        .map(|r| {
            sweep_curves(r)
                .iter()
                .enumerate()
                .flat_map(|(j, c)| {
                    c.worth
                        .optimal
                        .iter()
                        .map(move |o| (o.phase, norm(j, o.rms)))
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
    let lines = match &sw.result {
        None => vec![Line::from(Span::styled(
            "optimal phases after the first pass",
            th.dim(),
        ))],
        Some(r) => {
            let units = Units::of(&s.study.model);
            sweep_curves(r)
                .iter()
                .enumerate()
                .flat_map(|(j, c)| {
                    let selected = s.view.quantity == j;
                    quantity_lines(c, j, selected, two_lines, list.width, &units, &th)
                })
                .collect()
        }
    };
    f.render_widget(Paragraph::new(lines), list);
    Some(Rect {
        x: plot.x + Y_LABEL_WIDTH,
        y: plot.y,
        width: plot.width.saturating_sub(Y_LABEL_WIDTH),
        height: plot.height.saturating_sub(2),
    })
}

/// The lines of stage `j`: its optimal phases (`>` when `o` follows it), and what the phase is
/// worth: `worst 0.0104: 0.4201 -> 0.4143 (-1.4 %)`, with the RMS in m/s where it fits. One
/// line: the list and the reduction.
fn quantity_lines(
    c: &SweepCurve,
    j: usize,
    selected: bool,
    two_lines: bool,
    width: u16,
    units: &Units,
    th: &Theme,
) -> Vec<Line<'static>> {
    let w = c.worth;
    let mark = Span::styled(if selected { ">" } else { " " }, th.marker());
    let name = Span::styled(th.stage_label(j), th.stage(j));
    let mut first = vec![mark];
    if c.worth.no_effect {
        first.extend([name, Span::raw(": phase has no effect")]);
    } else {
        first.extend([
            Span::styled("optimal ", th.marker()),
            name,
            Span::raw(format!(": {}", optimal_list(c.worth))),
        ]);
    }
    let each = c.response_worths(j);
    if each.len() > 1 {
        // the samples' spread is the jump between responses, not the phase's effect
        let list: Vec<String> = each.iter().map(|&p| format!("-{}", percent(p))).collect();
        first.push(Span::styled(
            format!(" ({} responses: {})", each.len(), list.join(", ")),
            th.dim(),
        ));
        if !two_lines {
            return vec![Line::from(first)];
        }
        let second = format!(
            "  the -{} between samples is the jump between responses",
            percent(w.reduction_percent)
        );
        return vec![Line::from(first), Line::from(second)];
    }
    if !two_lines {
        first.push(Span::styled(
            format!(" (-{})", percent(w.reduction_percent)),
            th.dim(),
        ));
        return vec![Line::from(first)];
    }
    let speed = format!(
        " {} -> {} m/s",
        rms_number(units.velocity_m_per_s(w.rms_max)),
        rms_number(units.velocity_m_per_s(w.rms_min))
    );
    let second = fit_title(
        vec![
            (vec![Span::raw(worth_text(w))], 0),
            (vec![Span::styled(speed, th.dim())], 1),
        ],
        width as usize,
    );
    vec![Line::from(first), second]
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
