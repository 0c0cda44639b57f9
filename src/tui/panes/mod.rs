//! One widget per pane, each drawn from the state only (`&State`: nothing is computed or
//! stored while drawing).

pub mod branch;
pub mod design;
pub mod gears;
pub mod harmonics;
pub mod help;
pub mod help_text;
pub mod map;
pub mod params;
pub mod phasing;
pub mod rms;
pub mod spectrum;
pub mod status;
pub mod stiffness;
pub mod theory;
pub mod time;
pub mod torus;

use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, BorderType, Borders};

use super::state::State;
use super::theme::Theme;

/// A pane's frame with its title; focused panes get a bright double border.
pub fn pane_block<'a>(title: impl Into<Line<'a>>, focused: bool, theme: &Theme) -> Block<'a> {
    let title: Line = title.into();
    Block::default()
        .borders(Borders::ALL)
        .border_type(if focused {
            BorderType::Double
        } else {
            BorderType::Plain
        })
        .border_style(theme.border(focused))
        .title(title.style(theme.title(focused)))
}

/// The stage legend of a title: each stage's quantity in its style, `u1' u3'` (with glyphs
/// without colour).
pub fn stage_legend(th: &Theme, stages: usize) -> Vec<Span<'static>> {
    let mut spans = Vec::new();
    for j in 0..stages {
        if j > 0 {
            spans.push(Span::raw(" "));
        }
        spans.push(Span::styled(th.stage_label(j), th.stage(j)));
    }
    spans
}

/// What a pane of results says while there are none because a new gear set's model is being
/// built.
pub fn waiting_note(s: &State) -> Option<&'static str> {
    s.study
        .building
        .is_some()
        .then_some("waiting for the model of the new gear set...")
}

/// A short note centred vertically in `area`.
pub fn note(text: impl Into<String>, theme: &Theme) -> ratatui::widgets::Paragraph<'static> {
    ratatui::widgets::Paragraph::new(Line::from(Span::styled(text.into(), theme.dim())))
        .wrap(ratatui::widgets::Wrap { trim: true })
}

/// Columns a pane's title may take: its top border less both corners and one more, so the
/// border shows after it (a title is fitted whole, never cut by the corner).
pub fn title_width(area: Rect) -> usize {
    area.width.saturating_sub(3) as usize
}

/// `area` minus its border.
pub fn inner(area: Rect) -> Rect {
    Block::default().borders(Borders::ALL).inner(area)
}

/// Compact number for axis labels.
pub fn fmt_axis(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-2..1e4).contains(&a) {
        format!("{v:.0e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// Smallest and largest finite value, `None` when there is none.
/// The y labels of a curve drawn on its own scale (`[lo, hi]` mapped to `[0, 1]` inside the
/// bounds `[-0.05, 1.05]`): the values at the bottom, middle and top, with digits enough to
/// tell them apart, right-aligned with a leading space.
pub fn scale_labels(lo: f64, hi: f64) -> [String; 3] {
    let d = (hi - lo).max(1e-300);
    let at = |t: f64| lo + t * d;
    let mag = at(1.05).abs().max(at(-0.05).abs()).max(1e-300);
    // decimals: two significant digits of the span, at most 5
    let decimals = ((-(0.55 * d).log10()).ceil() + 1.0).clamp(0.0, 5.0) as usize;
    let text = |v: f64| {
        if !(1e-3..1e5).contains(&mag) {
            format!("{v:.2e}")
        } else {
            format!("{v:.decimals$}")
        }
    };
    let labels = [at(-0.05), at(0.5), at(1.05)].map(text);
    let w = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    labels.map(|l| format!(" {l:>w$}"))
}

pub fn finite_bounds(values: impl Iterator<Item = f64>) -> Option<[f64; 2]> {
    values.filter(|v| v.is_finite()).fold(None, |b, v| {
        Some(b.map_or([v, v], |[lo, hi]: [f64; 2]| [lo.min(v), hi.max(v)]))
    })
}

/// Range of finite values with a margin, never empty.
pub fn padded_range(values: impl Iterator<Item = f64>) -> [f64; 2] {
    let Some([lo, hi]) = finite_bounds(values) else {
        return [0.0, 1.0];
    };
    let span = (hi - lo).max(1e-9 * hi.abs().max(1.0));
    [lo - 0.05 * span, hi + 0.05 * span]
}
