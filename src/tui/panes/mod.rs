//! One widget per pane, each drawn from the app state only.

pub mod branch;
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

use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, BorderType, Borders};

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

/// A short note centred vertically in `area`.
pub fn note(text: impl Into<String>, theme: &Theme) -> ratatui::widgets::Paragraph<'static> {
    ratatui::widgets::Paragraph::new(Line::from(Span::styled(text.into(), theme.dim())))
        .wrap(ratatui::widgets::Wrap { trim: true })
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
