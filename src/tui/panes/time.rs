//! The time response: each stage's mesh velocity (and optionally its displacement) over the
//! last mesh cycles of the live simulation.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph, Wrap};

use super::{
    fmt_axis, inner, note, padded_range, pane_block, stage_legend, title_width, waiting_note,
};
use crate::tui::stage::{self, STAGES};
use crate::tui::state::State;
use crate::tui::text::fit_title;
use crate::tui::worker::sim::LiveFrame;

/// Colours of the displacements, per stage.
const DISPLACEMENT_COLOURS: [Color; 4] = [
    Color::LightBlue,
    Color::LightRed,
    Color::LightGreen,
    Color::LightMagenta,
];

/// One curve: its points, style and marker.
type Series = (Vec<(f64, f64)>, ratatui::style::Style, Marker);

/// Where the live run stands: `transient n/N`, `recording n/N`, then the cycle count (the
/// status bar gives the steady state's verdict).
pub fn progress(live: Option<&LiveFrame>) -> String {
    match live {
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
        Some(l) => format!("cycle {:.0}", l.cycles),
    }
}

pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = &s.view.theme;
    let live = s.results.live.as_ref();
    let mut title = vec![(vec![Span::raw("Time response ")], 0)];
    title.push((stage_legend(th, STAGES), 0));
    if s.view.show_displacement {
        let spans = (0..STAGES)
            .flat_map(|j| {
                [
                    Span::raw(" "),
                    Span::styled(stage::displacement(j), th.fg(DISPLACEMENT_COLOURS[j])),
                ]
            })
            .collect();
        title.push((spans, 2));
    }
    title.push((
        vec![Span::styled(format!(" · {}", progress(live)), th.dim())],
        1,
    ));
    let title = fit_title(title, title_width(area));
    let block = pane_block(title, focused, th);
    let Some(live) = live else {
        f.render_widget(block, area);
        let text = waiting_note(s).unwrap_or("waiting for the simulation...");
        f.render_widget(note(text, th), inner(area));
        return;
    };
    if let Some(e) = &live.error {
        f.render_widget(block, area);
        f.render_widget(
            Paragraph::new(e.clone())
                .style(th.error())
                .wrap(Wrap { trim: true }),
            inner(area),
        );
        return;
    }
    let end = live.cycles;
    let start = (end - s.view.window_cycles as f64).max(0.0);
    let pts = |value: &dyn Fn(&crate::tui::worker::sim::LiveSample) -> f64| -> Vec<(f64, f64)> {
        live.history
            .iter()
            .filter(|x| x.cycles >= start)
            .map(|x| (x.cycles, value(x)))
            .collect()
    };
    let mut series: Vec<Series> = (0..STAGES)
        .map(|j| (pts(&|x| x.velocity[j]), th.stage(j), th.stage_marker(j)))
        .collect();
    if s.view.show_displacement {
        for (j, colour) in DISPLACEMENT_COLOURS.iter().enumerate().take(STAGES) {
            series.push((pts(&|x| x.displacement[j]), th.fg(*colour), Marker::Braille));
        }
    }
    if let Some(a) = &s.pinned {
        // A (key a) dimmed, dotted: its record moved to end with this window
        for j in 0..STAGES {
            let p = a.time_points(j, end, end - start);
            series.insert(0, (p, th.dim(), Marker::Dot));
        }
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
