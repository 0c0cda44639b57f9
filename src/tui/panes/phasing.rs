//! The phasing diagram: the rectangular stiffness waves of every stage over the first cycles of
//! the system period at the current phases (keys `+`/`-`; a coprime set's long period is
//! otherwise a smear), and the coupled state (pairs in contact in every mesh) as a strip whose
//! glyphs say which stage is high without colour: for two stages the top half of a cell is
//! stage I, the bottom stage II; for one, three or four stages a row per stage.

use std::sync::Arc;

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph};

use super::{inner, pane_block, title_width};
use crate::Model;
use crate::phase::wrap;
use crate::stage::MAX_STAGES;
use crate::tui::stage::roman;
use crate::tui::state::State;
use crate::tui::text::fit_title;
use crate::tui::theme::Theme;

/// Instants the waves are sampled at over the window: finer than any pane's braille dots, so
/// every switch is placed within half a dot.
pub const WAVE_SAMPLES: usize = 2048;

/// The tooth pairs in contact in every stage at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveSample {
    /// Stage-I mesh cycles from the period start.
    pub cycles: f64,
    /// Pairs in contact, stage by stage (the first `stages` entries).
    pub pairs: [u32; MAX_STAGES],
}

/// The waves of every stage over the window at the current phases, sampled when the model,
/// the phases or the window change (not when drawn).
#[derive(Debug, Clone)]
pub struct PhasingWaves {
    model: Arc<Model>,
    phases: Vec<u64>,
    pub span: f64,
    pub period: f64,
    pub samples: Vec<WaveSample>,
}

impl PhasingWaves {
    /// The waves of `model` at the shafts' `phases` over the first `span` stage-I cycles, at
    /// cell centres `c_i = (i + 1/2) span / n`: stage `j` is in mesh state
    /// `s_j = frac(r_j c + phi_(j-1))` (`r_j` the model's mesh-frequency ratio, docs/model.md
    /// section 2), its pairs the model's rectangular wave there.
    pub fn new(model: &Arc<Model>, phases: &[f64], span: f64) -> Self {
        let period = model.system_period_cycles() as f64;
        let span = span.min(period);
        let ratios = model.mesh_frequency_ratios();
        let offset = |j: usize| if j == 0 { 0.0 } else { phases[j - 1] };
        let samples = (0..WAVE_SAMPLES)
            .map(|i| {
                let c = (i as f64 + 0.5) * span / WAVE_SAMPLES as f64;
                let mut pairs = [0; MAX_STAGES];
                for (j, w) in model.waves.iter().enumerate() {
                    pairs[j] = w.pairs(wrap(ratios[j] * c + offset(j), 1.0));
                }
                WaveSample { cycles: c, pairs }
            })
            .collect();
        PhasingWaves {
            model: model.clone(),
            phases: phases.iter().map(|p| p.to_bits()).collect(),
            span,
            period,
            samples,
        }
    }

    /// Whether these are the waves of `model` at `phases` over `span`.
    pub fn is_for(&self, model: &Arc<Model>, phases: &[f64], span: f64) -> bool {
        Arc::ptr_eq(&self.model, model)
            && self
                .phases
                .iter()
                .copied()
                .eq(phases.iter().map(|p| p.to_bits()))
            && self.span == span.min(self.period)
    }

    /// The sample nearest the centre of cell `i` of `n` across the window.
    fn at_cell(&self, i: usize, n: usize) -> &WaveSample {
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

/// The title's words for three or four stages: `phi 0.0000, 0.0500` (the shafts' phases) and
/// `III 0.100 cyc ahead` per later stage (the shift `phi_(j-1) / r_j` of its wave in stage-I
/// cycles).
pub fn torus_title_words(phases: &[f64], ratios: &[f64]) -> (String, String) {
    let phi: Vec<String> = phases.iter().map(|p| format!("{p:.4}")).collect();
    let ahead: Vec<String> = phases
        .iter()
        .enumerate()
        .map(|(i, p)| format!("{} {:.3}", roman(i + 1), p / ratios[i + 1]))
        .collect();
    (
        format!("phi {}", phi.join(", ")),
        format!("{} cyc ahead", ahead.join(", ")),
    )
}

pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = &s.view.theme;
    let model = &s.study.model;
    let stages = model.stages();
    let op = s.study.op;
    let ratios = model.mesh_frequency_ratios();
    let (phi, ahead) = match stages {
        1 => (String::new(), String::new()),
        // a positive phi advances stage II: its wave runs phi / (z3/z2) stage-I cycles ahead
        2 => title_words(
            op.phase(),
            model.phasing.phase_range(),
            op.phase() / ratios[1],
        ),
        _ => torus_title_words(op.phases.as_slice(), ratios.as_slice()),
    };
    // where the title cannot hold the shift, the legend line does; the compact layout's tab
    // already says Phasing, so there the name goes first
    let width = title_width(area);
    let name_rank = if crate::tui::ui::compact(s) { 3 } else { 1 };
    let mut words = vec![(vec![Span::raw("Phasing diagram ")], name_rank)];
    if stages == 1 {
        words.push((vec![Span::raw("· a single pair: no phase")], 2));
    } else {
        words.push((vec![Span::raw(phi)], 0));
        words.push((vec![Span::raw(format!(": {ahead}"))], 2));
    }
    let title = fit_title(words, width);
    let shift_in_legend = stages == 2 && !title.to_string().contains("ahead");
    f.render_widget(pane_block(title, focused, th), area);
    let body = inner(area);
    let Some(waves) = s.results.phasing.as_deref() else {
        return;
    };
    let strip_rows = if stages == 2 { 1 } else { stages as u16 };
    if body.height < 3 + strip_rows || body.width < 20 {
        return;
    }
    let [chart_area, strip_area, legend_area] = Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(strip_rows),
        Constraint::Length(1),
    ])
    .areas(body);
    let n_min: Vec<u32> = model.waves.iter().map(|w| w.min_pairs()).collect();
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
    // the bands' names from the bottom up: the last stage's at the foot, k1 at the top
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
    let shift = shift_in_legend.then(|| format!("· II {:.3} cyc ahead", op.phase() / ratios[1]));
    if stages == 2 {
        two_stage_strip(f, strip_area, legend_area, waves, th, &n_min, shift);
    } else {
        stage_rows_strip(f, strip_area, legend_area, waves, th, &n_min, shift);
    }
}

/// The coupled state of two stages, aligned with the plot area: one row, the top half of a
/// cell stage I, the bottom half stage II.
fn two_stage_strip(
    f: &mut Frame,
    strip_area: Rect,
    legend_area: Rect,
    waves: &PhasingWaves,
    th: &Theme,
    n_min: &[u32],
    shift: Option<String>,
) {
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
    let hi = [n_min[0] + 1, n_min[1] + 1];
    for double in [[true, true], [true, false], [false, true], [false, false]] {
        let (ch, style) = state_style(th, double);
        let count = |j: usize| if double[j] { hi[j] } else { n_min[j] };
        legend.push(Span::styled(ch.to_string(), style));
        legend.push(Span::raw(format!("{}+{} ", count(0), count(1))));
    }
    if let Some(shift) = shift {
        legend.push(Span::styled(shift, th.dim()));
    }
    f.render_widget(Paragraph::new(Line::from(legend)), legend_area);
}

/// The coupled state of one, three or four stages, aligned with the plot area: a row per
/// stage named by its numeral, `█` where it has its higher pair count, `·` its lower.
fn stage_rows_strip(
    f: &mut Frame,
    strip_area: Rect,
    legend_area: Rect,
    waves: &PhasingWaves,
    th: &Theme,
    n_min: &[u32],
    shift: Option<String>,
) {
    let off = 3u16;
    let strip_w = strip_area.width.saturating_sub(off).max(1) as usize;
    let lines: Vec<Line> = n_min
        .iter()
        .enumerate()
        .map(|(j, &n)| {
            let mut spans = vec![Span::styled(format!("{:<3}", roman(j)), th.dim())];
            for i in 0..strip_w {
                let high = waves.at_cell(i, strip_w).pairs[j] > n;
                let (ch, style) = if high {
                    ('█', th.stage(j))
                } else {
                    ('·', th.dim())
                };
                spans.push(Span::styled(ch.to_string(), style));
            }
            Line::from(spans)
        })
        .collect();
    f.render_widget(Paragraph::new(lines), strip_area);
    let counts: Vec<String> = n_min
        .iter()
        .enumerate()
        .map(|(j, n)| format!("{} {}/{}", roman(j), n + 1, n))
        .collect();
    let mut legend = vec![
        Span::styled("pairs: ", th.dim()),
        Span::raw(format!("█ high · low  {}", counts.join(" "))),
    ];
    if let Some(shift) = shift {
        legend.push(Span::styled(format!(" {shift}"), th.dim()));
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
