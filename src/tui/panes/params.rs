//! The Parameters pane: the editable values, the selection, typing and refusals in place.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use super::pane_block;
use crate::tui::app::App;
use crate::tui::fields::FIELDS;

pub fn render(f: &mut Frame, area: Rect, app: &App, focused: bool) {
    let th = &app.theme;
    let mut lines: Vec<Line> = Vec::with_capacity(FIELDS.len() + 2);
    for (i, field) in FIELDS.iter().enumerate() {
        let selected = i == app.selected;
        let value = match (&app.input, selected) {
            (Some(buf), true) => format!("> {buf}_"),
            _ => field.show(&app.params, app.op),
        };
        let text = format!(" {:<11}{:>10} {:<4}", field.label(), value, field.unit());
        let style = if selected {
            th.selected()
        } else {
            ratatui::style::Style::new()
        };
        lines.push(Line::from(Span::styled(text, style)));
    }
    if let Some(m) = &app.message {
        let style = if m.error { th.error() } else { th.good() };
        let prefix = if m.error { "refused: " } else { "" };
        lines.push(Line::from(Span::styled(
            format!("{prefix}{}", m.text),
            style,
        )));
    } else if app.input.is_some() {
        lines.push(Line::from(Span::styled(
            "Enter applies, Esc cancels",
            th.dim(),
        )));
    }
    let title = format!("Parameters · {}", app.params.name);
    f.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(pane_block(title, focused, th)),
        area,
    );
}
