//! The Parameters pane: the editable values, the selection and the edit box in place. Where
//! the pane is shorter than its rows it shows the ones around the selection and its title says
//! which. A gear set whose model is being built says so in the title.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use super::{pane_block, title_width};
use crate::tui::fields::Field;
use crate::tui::state::State;
use crate::tui::text::fit_title;
use crate::units::Units;

pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = &s.view.theme;
    let rows = s.rows();
    let mut lines: Vec<Line> = Vec::with_capacity(rows.len() + 2);
    let mut selected_line = 0;
    for (i, field) in rows.iter().enumerate() {
        let selected = i == s.view.selected;
        let value = match (&s.view.edit, selected) {
            (Some(edit), true) => format!("> {}_", edit.text),
            _ => field.show(&s.study),
        };
        let text = format!(
            " {:<11}{:>10} {:<4}",
            field.label(),
            value,
            field.unit(&s.study)
        );
        let style = match (selected, &s.view.edit) {
            (true, Some(e)) if e.refused => th.selected().patch(th.error()),
            (true, _) => th.selected(),
            _ => ratatui::style::Style::new(),
        };
        if selected {
            selected_line = lines.len();
        }
        lines.push(Line::from(Span::styled(text, style)));
        if *field == Field::Omega {
            lines.push(Line::from(Span::styled(speed_line(s), th.dim())));
        }
    }
    // the rows around the selection where the pane is too short for all of them
    let height = area.height.saturating_sub(2) as usize;
    let total = lines.len();
    let first = (selected_line + 2)
        .saturating_sub(height)
        .min(total.saturating_sub(height));
    let mut title = vec![(vec![Span::raw("Parameters")], 0)];
    if total > height {
        let last = (first + height).min(total);
        title.push((vec![Span::raw(format!(" {}-{last}/{total}", first + 1))], 1));
    }
    if s.study.building.is_some() {
        // the new gear set's model is being built (the theory and results are not its yet)
        title.push((vec![Span::styled(" · building...", th.marker())], 0));
    }
    title.push((vec![Span::raw(format!(" · {}", s.study.params.name))], 2));
    let title = fit_title(title, title_width(area));
    let shown: Vec<Line> = lines.into_iter().skip(first).collect();
    f.render_widget(
        Paragraph::new(shown).block(pane_block(title, focused, th)),
        area,
    );
}

/// Omega in physical units, under the Omega row: `  = 43134 rpm, 8.63 kHz mesh` (input
/// shaft speed and stage-I mesh frequency).
fn speed_line(s: &State) -> String {
    if s.study.building.is_some() {
        // the units are the model's: the new gear set's wait for its model
        return "  = (rpm and Hz once built)".into();
    }
    let u = Units::of(&s.study.model);
    let omega = s.study.op.omega;
    let (rpm, hz) = (u.input_rpm(omega), u.mesh_hz(omega));
    let hz = if hz >= 1e3 {
        format!("{:.2} kHz", hz / 1e3)
    } else {
        format!("{hz:.1} Hz")
    };
    format!("  = {rpm:.0} rpm, {hz} mesh")
}
