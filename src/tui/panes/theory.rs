//! The theory read-out: contact ratios, gcd, phasing range, system period, natural frequencies.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use super::pane_block;
use crate::tui::app::App;

/// Columns of the labels left of the values.
const LABEL_WIDTH: usize = 14;

/// Draw the read-out; returns how many of its lines did not fit (the largest scroll). Where
/// the pane is too short (the compact layout), its title says which lines are shown, and Up/Down
/// scroll it while it has the focus.
pub fn render(f: &mut Frame, area: Rect, app: &App, focused: bool) -> u16 {
    let th = &app.theme;
    let t = &app.theory;
    let z: Vec<u32> = t.teeth.gears().copied().collect();
    let row = |k: &str, v: String| {
        Line::from(vec![
            Span::styled(format!("{k:<LABEL_WIDTH$}"), th.dim()),
            Span::raw(v),
        ])
    };
    let join = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.3}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let primary: Vec<f64> = t
        .resonances
        .iter()
        .filter(|r| r.harmonic == 1)
        .map(|r| r.omega)
        .collect();
    let mut lines = vec![
        row("teeth", format!("{}/{}/{}/{}", z[0], z[1], z[2], z[3])),
        row(
            "contact ratio",
            format!("I {:.3}  II {:.3}", t.contact_ratio[0], t.contact_ratio[1]),
        ),
        row(
            "gcd(z2, z3)",
            format!(
                "{}  {}",
                t.gcd,
                if t.coprime { "coprime" } else { "not coprime" }
            ),
        ),
        row("phasing range", format!("g/z2 = {:.4}", t.phase_range)),
        row("", shaft_angle(t.phase_range_shaft_deg, area.width)),
        row(
            "system period",
            format!("{} stage-I cycles", t.system_period_mesh_cycles),
        ),
        row("mesh ratio", format!("z3/z2 = {:.4}", t.mesh_ratio)),
        row("w_k / w_n", join(&t.natural_frequencies)),
        row("resonances", join(&primary)),
        Line::from(Span::styled("  (in Omega: linear, primary)", th.dim())),
    ];
    let verdict = if t.coprime {
        "coprime: phase matters little"
    } else {
        "phase matters"
    };
    lines.push(Line::from(Span::styled(verdict.to_string(), th.good())));
    if !t.warnings.is_empty() {
        lines.push(Line::from(Span::styled(
            format!("{} warnings: key w shows them", t.warnings.len()),
            th.error(),
        )));
    }
    let total = lines.len() as u16;
    let rows = area.height.saturating_sub(2);
    let hidden = total.saturating_sub(rows);
    let first = app.theory_scroll.min(hidden);
    // (draw clamps the stored scroll to `hidden` after this frame)
    let title = if hidden > 0 {
        format!("Theory {}-{}/{} Up/Down", first + 1, first + rows, total)
    } else {
        "Theory".to_string()
    };
    f.render_widget(
        Paragraph::new(lines)
            .scroll((first, 0))
            .block(pane_block(title, focused, th)),
        area,
    );
    hidden
}

/// The phasing range as a shaft angle, in the words that fit a pane `width` wide (the
/// compact layout's narrow pane gets the short form).
fn shaft_angle(deg: f64, width: u16) -> String {
    let long = format!("{deg:.3} deg gear 3 vs 2");
    if LABEL_WIDTH + long.chars().count() <= width.saturating_sub(2) as usize {
        long
    } else {
        format!("{deg:.3} deg shaft")
    }
}
