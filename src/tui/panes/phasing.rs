//! The phasing diagram: the rectangular stiffness waves of both stages over the first cycles of
//! the system period at the current phase (keys `+`/`-`; a coprime set's long period is
//! otherwise a smear), and the coupled state (pairs in contact in both meshes) as a strip whose
//! glyphs say which stage is high without colour: the top half is stage I, the bottom stage II.

use std::sync::Arc;

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph};

use super::{inner, pane_block, title_width};
use crate::Model;
use crate::solve::{MeshSchedule, StiffnessSample};
use crate::tui::state::State;
use crate::tui::text::fit_title;
use crate::tui::theme::Theme;

/// Instants the waves are sampled at over the window: finer than any pane's braille dots, so
/// every switch is placed within half a dot.
pub const WAVE_SAMPLES: usize = 2048;

/// The waves of both stages over the window at the current phase, sampled when the model,
/// the phase or the window changes (not when drawn).
#[derive(Debug, Clone)]
pub struct PhasingWaves {
    model: Arc<Model>,
    phase: u64,
    pub span: f64,
    pub period: f64,
    pub samples: Vec<StiffnessSample>,
}

impl PhasingWaves {
    /// The waves of `schedule` (of `model`) over the first `span` stage-I cycles.
    pub fn new(model: &Arc<Model>, schedule: &MeshSchedule, span: f64) -> Self {
        let span = span.min(schedule.period);
        PhasingWaves {
            model: model.clone(),
            phase: schedule.phase.to_bits(),
            span,
            period: schedule.period,
            samples: schedule.sample_waves_over(span, WAVE_SAMPLES),
        }
    }

    /// Whether these are the waves of `model` at `phase` over `span`.
    pub fn is_for(&self, model: &Arc<Model>, phase: f64, span: f64) -> bool {
        Arc::ptr_eq(&self.model, model)
            && self.phase == phase.to_bits()
            && self.span == span.min(self.period)
    }

    /// The sample nearest the centre of cell `i` of `n` across the window.
    fn at_cell(&self, i: usize, n: usize) -> &StiffnessSample {
        let k = ((i as f64 + 0.5) / n as f64 * self.samples.len() as f64) as usize;
        &self.samples[k.min(self.samples.len() - 1)]
    }
}

/// Glyph and colour of the coupled state, indexed by `(pairs1 > n1, pairs2 > n2)`: the top
/// half of the cell is stage I, the bottom half stage II.
pub fn state_style(th: &Theme, double: [bool; 2]) -> (char, Style) {
    match double {
        [true, true] => ('█', th.fg(Color::Green)),
        [true, false] => ('▀', th.stage(0)),
        [false, true] => ('▄', th.stage(1)),
        [false, false] => ('·', th.dim()),
    }
}

/// The title's words: `phi 0.1000/0.5000` (phi out of its range) and `stage II 0.200 cyc ahead`
/// (the shift `phi z2/z3` of stage II's wave in stage-I cycles).
pub fn title_words(phase: f64, range: f64, shift: f64) -> (String, String) {
    (
        format!("phi {phase:.4}/{range:.4}"),
        format!("stage II {shift:.3} cyc ahead"),
    )
}

pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = &s.view.theme;
    let ph = s.study.model.phasing;
    let op = s.study.op;
    // a positive phi advances stage II: its wave runs phi / (z3/z2) stage-I cycles ahead
    let shift = op.phase() / ph.mesh_ratio();
    let (phi, ahead) = title_words(op.phase(), ph.phase_range(), shift);
    // where the title cannot hold the shift, the legend line does; the compact layout's tab
    // already says Phasing, so there the name goes first
    let width = title_width(area);
    let name_rank = if crate::tui::ui::compact(s) { 3 } else { 1 };
    let title = fit_title(
        vec![
            (vec![Span::raw("Phasing diagram ")], name_rank),
            (vec![Span::raw(phi)], 0),
            (vec![Span::raw(format!(": {ahead}"))], 2),
        ],
        width,
    );
    let shift_in_legend = !title.to_string().contains("ahead");
    f.render_widget(pane_block(title, focused, th), area);
    let body = inner(area);
    let Some(waves) = s.results.phasing.as_deref() else {
        return;
    };
    if body.height < 4 || body.width < 20 {
        return;
    }
    let [chart_area, strip_area, legend_area] = Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(body);
    let n_min = s.study.model.waves.map(|w| w.min_pairs());
    let stages = n_min.len();
    // stage j's wave on its own band of the y axis, stage I on top: low at the band's foot
    // plus 0.2, high one above
    let level = |j: usize, pairs: u32| -> f64 {
        let base = 2.0 * (stages - 1 - j) as f64 + 0.2;
        base + if pairs > n_min[j] { 1.0 } else { 0.0 }
    };
    let trace = |j: usize| -> Vec<(f64, f64)> {
        let mut pts = Vec::new();
        let mut prev: Option<f64> = None;
        for x in &waves.samples {
            let y = level(j, x.pairs[j]);
            if prev != Some(y) {
                if let Some(p) = prev {
                    pts.push((x.cycles, p));
                }
                pts.push((x.cycles, y));
            }
            prev = Some(y);
        }
        if let (Some(p), Some(last)) = (prev, waves.samples.last()) {
            pts.push((last.cycles, p));
        }
        pts
    };
    let traces: Vec<Vec<(f64, f64)>> = (0..stages).map(trace).collect();
    let datasets = traces
        .iter()
        .enumerate()
        .map(|(j, t)| {
            Dataset::default()
                .marker(Marker::Braille)
                .graph_type(GraphType::Line)
                .style(th.stage(j))
                .data(t)
        })
        .collect();
    let x_axis = Axis::default()
        .style(th.dim())
        .bounds([0.0, waves.span])
        .labels(["0".to_string(), window_label(waves.span, waves.period)]);
    // the bands' names from the bottom up: k2 at the foot, k1 at the top
    let names = (0..stages)
        .rev()
        .enumerate()
        .flat_map(|(i, j)| {
            let gap = (i > 0).then(String::new);
            gap.into_iter().chain([format!("k{}", j + 1)])
        })
        .collect::<Vec<_>>();
    let y_axis = Axis::default()
        .style(th.dim())
        .bounds([0.0, 2.0 * stages as f64 - 0.6])
        .labels(names);
    f.render_widget(
        Chart::new(datasets)
            .x_axis(x_axis)
            .y_axis(y_axis)
            .legend_position(None),
        chart_area,
    );
    // the coupled state strip, aligned with the plot area
    let off = 3u16;
    let strip_w = strip_area.width.saturating_sub(off).max(1) as usize;
    let mut spans = vec![Span::styled("   ", th.dim())];
    for i in 0..strip_w {
        let x = waves.at_cell(i, strip_w);
        let (ch, style) = state_style(th, [x.pairs[0] > n_min[0], x.pairs[1] > n_min[1]]);
        spans.push(Span::styled(ch.to_string(), style));
    }
    f.render_widget(Paragraph::new(Line::from(spans)), strip_area);
    let mut legend = vec![Span::styled("I+II: ", th.dim())];
    let hi = n_min.map(|n| n + 1);
    for double in [[true, true], [true, false], [false, true], [false, false]] {
        let (ch, style) = state_style(th, double);
        let count = |j: usize| if double[j] { hi[j] } else { n_min[j] };
        legend.push(Span::styled(ch.to_string(), style));
        legend.push(Span::raw(format!("{}+{} ", count(0), count(1))));
    }
    if shift_in_legend {
        legend.push(Span::styled(format!("· II {shift:.3} cyc ahead"), th.dim()));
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
