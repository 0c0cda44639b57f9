//! The live spectrum: Hann-windowed amplitude of the steady-state velocities, log scale, in
//! stage-I mesh orders, with the mesh harmonics of both stages marked.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::{Axis, Chart, Dataset, GraphType};

use crate::measure::mesh_harmonics;

use super::{inner, note, pane_block, stage_legend, title_width, waiting_note};
use crate::tui::stage::STAGES;
use crate::tui::state::State;
use crate::tui::text::fit_title;

/// Highest order shown.
pub const MAX_ORDER: f64 = 4.0;
/// Decades of amplitude shown below the peak.
const DECADES: f64 = 4.0;

/// The harmonics' marks as the legend writes them: stage I's, stage II's.
pub const MARKS: [&str; 2] = ["|", ":"];

pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = &s.view.theme;
    let title = vec![
        (vec![Span::raw("Spectrum ")], 0),
        (stage_legend(th, STAGES), 0),
        (
            vec![
                Span::styled(" · marks: ", th.dim()),
                Span::styled(format!("{} stage I", MARKS[0]), th.marker()),
                Span::raw(" "),
                Span::styled(format!("{} stage II", MARKS[1]), th.dim()),
            ],
            1,
        ),
    ];
    let title = fit_title(title, title_width(area));
    let block = pane_block(title, focused, th);
    let measured = s.results.live.as_ref().and_then(|l| l.measured.clone());
    let Some(m) = measured else {
        f.render_widget(block, area);
        let text = match (&s.results.live, waiting_note(s)) {
            (_, Some(w)) => w.to_string(),
            (Some(l), _) if l.error.is_none() => format!(
                "the spectrum of the first record: {:.0} of {} cycles (transient {} + record {})",
                l.cycles,
                l.transient + l.record,
                l.transient,
                l.record
            ),
            _ => "waiting for the simulation...".to_string(),
        };
        f.render_widget(note(text, th), inner(area));
        return;
    };
    let curves: Vec<Vec<(f64, f64)>> = m
        .spectrum
        .iter()
        .map(|s| {
            s.order
                .iter()
                .zip(&s.amplitude)
                .skip(1)
                .take_while(|(o, _)| **o <= MAX_ORDER)
                .map(|(o, a)| (*o, a.max(1e-300).log10()))
                .collect()
        })
        .collect();
    let top = curves
        .iter()
        .flatten()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    let top = if top.is_finite() { top.ceil() } else { 0.0 };
    let bottom = top - DECADES;
    let clamp = |v: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        v.into_iter().map(|(x, y)| (x, y.max(bottom))).collect()
    };
    let curves: Vec<_> = curves.into_iter().map(clamp).collect();
    // A (key a) dimmed, dotted, on B's decades
    let pinned: Vec<Vec<(f64, f64)>> = s
        .pinned
        .as_ref()
        .and_then(|a| a.measured.as_ref())
        .map(|m| {
            m.spectrum
                .iter()
                .map(|sp| {
                    sp.order
                        .iter()
                        .zip(&sp.amplitude)
                        .skip(1)
                        .take_while(|(o, _)| **o <= MAX_ORDER)
                        .map(|(o, a)| (*o, a.max(1e-300).log10().max(bottom)))
                        .collect()
                })
                .collect()
        })
        .unwrap_or_default();
    let harmonics = mesh_harmonics(&s.study.model.mesh_frequency_ratios(), 9);
    // each stage's harmonics as vertical marks: stage I's solid, the others' dotted
    let marks: Vec<(usize, Vec<(f64, f64)>)> = harmonics
        .iter()
        .enumerate()
        .flat_map(|(j, orders)| {
            orders
                .iter()
                .filter(|o| **o <= MAX_ORDER)
                .map(move |&o| (j, vec![(o, bottom), (o, top)]))
        })
        .collect();
    let mut datasets: Vec<Dataset> = Vec::new();
    // stage I's marks drawn last, over the others where they meet
    for (j, line) in marks.iter().rev() {
        let (marker, style) = match j {
            0 => (Marker::Braille, th.marker()),
            _ => (Marker::Dot, th.dim()),
        };
        datasets.push(
            Dataset::default()
                .marker(marker)
                .graph_type(GraphType::Line)
                .style(style)
                .data(line),
        );
    }
    for curve in &pinned {
        datasets.push(
            Dataset::default()
                .marker(Marker::Dot)
                .graph_type(GraphType::Scatter)
                .style(th.dim())
                .data(curve),
        );
    }
    for (j, curve) in curves.iter().enumerate() {
        datasets.push(
            Dataset::default()
                .marker(th.stage_marker(j))
                .graph_type(GraphType::Line)
                .style(th.stage(j))
                .data(curve),
        );
    }
    let x_axis = Axis::default()
        .title("order of stage-I mesh frequency")
        .style(th.dim())
        .bounds([0.0, MAX_ORDER])
        .labels(["0", "1", "2", "3", "4"].map(String::from).to_vec());
    let y_axis = Axis::default()
        .style(th.dim())
        .bounds([bottom, top])
        .labels([format!("1e{bottom:.0}"), format!("1e{top:.0}")]);
    f.render_widget(
        Chart::new(datasets)
            .block(block)
            .x_axis(x_axis)
            .y_axis(y_axis)
            .legend_position(None),
        area,
    );
}
