//! RMS versus phase at the current Omega over the complete phasing range: the curve as it
//! fills in, the current phi, the optimal phases marked and listed, or "phase has no effect".

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph, Wrap};

use crate::measure::PhaseVerdict;

use super::{fmt_axis, inner, note, padded_range, pane_block};
use crate::tui::app::App;

/// Points, style and kind of one plotted curve.
type Curve = (Vec<(f64, f64)>, ratatui::style::Style, GraphType);

/// Width reserved left of the plot for the y labels (matches [`fmt_axis`] output).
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
        Span::styled("u1'", th.stage1()),
        Span::raw(" "),
        Span::styled("u3'", th.stage2()),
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
    let list_height = if body.height > 6 { 2 } else { 1 };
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
        curves.push((close(&r.rms_u1_dot), th.stage1(), GraphType::Line));
        curves.push((close(&r.rms_u3_dot), th.stage2(), GraphType::Line));
    }
    if !sw.partial.is_empty() {
        curves.push((
            sw.partial.iter().map(|c| (c.phase, c.rms[0])).collect(),
            th.stage1(),
            GraphType::Scatter,
        ));
        curves.push((
            sw.partial.iter().map(|c| (c.phase, c.rms[1])).collect(),
            th.stage2(),
            GraphType::Scatter,
        ));
    }
    if curves.is_empty() {
        app.hits.rms_plot = None;
        f.render_widget(note("computing the first points...", &th), plot);
        return;
    }
    let y = padded_range(curves.iter().flat_map(|(p, _, _)| p.iter().map(|q| q.1)));
    let cursor = vec![(app.op.phase, y[0]), (app.op.phase, y[1])];
    let optimal: Vec<(f64, f64)> = sw
        .result
        .as_ref()
        .map(|r| {
            let v1 = r.verdict_u1.optimal.iter().map(|o| (o.phase, o.rms));
            let v3 = r.verdict_u3.optimal.iter().map(|o| (o.phase, o.rms));
            v1.chain(v3).collect()
        })
        .unwrap_or_default();
    let mut datasets: Vec<Dataset> = vec![
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(th.dim())
            .data(&cursor),
    ];
    for (p, style, kind) in &curves {
        let marker = if *kind == GraphType::Scatter {
            Marker::Dot
        } else {
            Marker::Braille
        };
        datasets.push(
            Dataset::default()
                .marker(marker)
                .graph_type(*kind)
                .style(*style)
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
        .bounds(y)
        .labels([fmt_axis(y[0]), fmt_axis(y[1])]);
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
        Some(r) => vec![
            verdict_line("u1'", &r.verdict_u1, th.stage1(), &th),
            verdict_line("u3'", &r.verdict_u3, th.stage2(), &th),
        ],
    };
    f.render_widget(Paragraph::new(lines), list);
}

/// "optimal u1': 0.1234 0.3750" or "u1': phase has no effect".
fn verdict_line<'a>(
    name: &'a str,
    v: &PhaseVerdict,
    style: ratatui::style::Style,
    th: &crate::tui::theme::Theme,
) -> Line<'a> {
    if v.no_effect {
        return Line::from(vec![
            Span::styled(name, style),
            Span::raw(": phase has no effect"),
        ]);
    }
    let list = v
        .optimal
        .iter()
        .map(|o| format!("{:.4}", o.phase))
        .collect::<Vec<_>>()
        .join(" ");
    let list = if list.is_empty() {
        "none".to_string()
    } else {
        list
    };
    Line::from(vec![
        Span::styled("optimal ", th.marker()),
        Span::styled(name, style),
        Span::raw(format!(": {list}")),
    ])
}
