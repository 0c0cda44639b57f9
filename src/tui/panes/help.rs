//! The `?` help overlay: every key, in a popup clamped to the frame.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Wrap};

use super::pane_block;
use crate::tui::app::App;
use crate::tui::keys::KEY_HELP;

/// What the branch view shows, below the keys.
pub const BRANCH_NOTE: [&str; 1] =
    ["branch view: stable solid, unstable ·, ◆ fold ▲ PD ○ NS × grazing, ┊ Omega"];

pub fn render(f: &mut Frame, app: &App) {
    let th = &app.theme;
    let area = f.area();
    let w = 78.min(area.width);
    let mut lines: Vec<Line> = KEY_HELP
        .iter()
        .map(|(k, what)| {
            Line::from(vec![
                Span::styled(format!(" {k:<22}"), th.marker()),
                Span::raw(*what),
            ])
        })
        .collect();
    lines.extend(BRANCH_NOTE.iter().map(|t| Line::from(format!(" {t}"))));
    lines.push(Line::from(Span::styled(
        " any key closes this help",
        th.dim(),
    )));
    // the rows the lines take once wrapped (at least one each), and the border
    let inside = w.saturating_sub(2).max(1) as usize;
    let rows: usize = lines
        .iter()
        .map(|l| l.width().div_ceil(inside).max(1))
        .sum();
    let h = (rows as u16 + 2).min(area.height);
    let popup = Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    };
    f.render_widget(Clear, popup);
    f.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(pane_block("Help: keys", true, th)),
        popup,
    );
}
