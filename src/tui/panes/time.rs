//! The time response: `u1'` and `u3'` (and optionally `u1`, `u3`) over the last mesh cycles.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType};

use super::{fmt_axis, inner, note, padded_range, pane_block};
use crate::tui::app::App;

pub fn render(f: &mut Frame, area: Rect, app: &App, focused: bool) {
    let th = &app.theme;
    let status = match &app.live {
        None => "starting".to_string(),
        Some(l) if l.error.is_some() => "stopped".to_string(),
        Some(l) if l.cycles < l.transient as f64 => {
            format!("transient {:.0}/{}", l.cycles, l.transient)
        }
        Some(l) if l.measured.is_none() => format!(
            "recording {:.0}/{}",
            l.cycles - l.transient as f64,
            l.record
        ),
        Some(_) => "steady state".to_string(),
    };
    let mut title = vec![
        Span::raw("Time response "),
        Span::styled(th.stage_label(0), th.stage1()),
        Span::raw(" "),
        Span::styled(th.stage_label(1), th.stage2()),
    ];
    if app.show_displacement {
        title.push(Span::raw(" "));
        title.push(Span::styled("u1", th.fg(Color::LightBlue)));
        title.push(Span::raw(" "));
        title.push(Span::styled("u3", th.fg(Color::LightRed)));
    }
    title.push(Span::styled(format!(" · {status}"), th.dim()));
    let block = pane_block(Line::from(title), focused, th);
    let Some(live) = &app.live else {
        f.render_widget(block, area);
        f.render_widget(note("waiting for the simulation...", th), inner(area));
        return;
    };
    if let Some(e) = &live.error {
        f.render_widget(block, area);
        f.render_widget(
            ratatui::widgets::Paragraph::new(e.clone())
                .style(th.error())
                .wrap(ratatui::widgets::Wrap { trim: true }),
            inner(area),
        );
        return;
    }
    let end = live.cycles;
    let start = (end - app.window_cycles as f64).max(0.0);
    let pts = |i: usize| -> Vec<(f64, f64)> {
        live.history
            .iter()
            .filter(|s| s.cycles >= start)
            .map(|s| (s.cycles, s.u[i]))
            .collect()
    };
    let mut series = vec![
        (pts(2), th.stage1(), th.stage_marker(0)),
        (pts(3), th.stage2(), th.stage_marker(1)),
    ];
    if app.show_displacement {
        series.push((pts(0), th.fg(Color::LightBlue), Marker::Braille));
        series.push((pts(1), th.fg(Color::LightRed), Marker::Braille));
    }
    let y = padded_range(series.iter().flat_map(|(p, _, _)| p.iter().map(|q| q.1)));
    let datasets = series
        .iter()
        .map(|(p, style, marker)| {
            Dataset::default()
                .marker(*marker)
                .graph_type(GraphType::Line)
                .style(*style)
                .data(p)
        })
        .collect();
    let x_axis = Axis::default()
        .title("stage-I mesh cycles")
        .style(th.dim())
        .bounds([start, end.max(start + 1e-9)])
        .labels([fmt_axis(start), fmt_axis(end)]);
    let y_axis = Axis::default()
        .style(th.dim())
        .bounds(y)
        .labels([fmt_axis(y[0]), fmt_axis(y[1])]);
    f.render_widget(
        Chart::new(datasets)
            .block(block)
            .x_axis(x_axis)
            .y_axis(y_axis)
            .legend_position(None),
        area,
    );
}
