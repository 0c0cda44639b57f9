//! The Parameters pane: the editable values, the selection, typing and refusals in place.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use super::pane_block;
use crate::tui::app::App;
use crate::tui::fields::{FIELDS, Field};
use crate::units::Units;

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
        if *field == Field::Omega {
            lines.push(Line::from(Span::styled(speed_line(app), th.dim())));
        }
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

/// Omega in physical units, under the Omega row: `  = 43134 rpm, 8.63 kHz mesh` (input
/// shaft speed and stage-I mesh frequency).
fn speed_line(app: &App) -> String {
    let u = Units::of(&app.model);
    let (rpm, hz) = (u.input_rpm(app.op.omega), u.mesh_hz(app.op.omega));
    let hz = if hz >= 1e3 {
        format!("{:.2} kHz", hz / 1e3)
    } else {
        format!("{hz:.1} Hz")
    };
    format!("  = {rpm:.0} rpm, {hz} mesh")
}
