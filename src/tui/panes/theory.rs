//! The theory read-out: contact ratios, gcd, phasing range, system period, natural frequencies.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use super::{pane_block, title_width};
use crate::tui::stage;
use crate::tui::state::State;

/// Columns of the labels left of the values.
const LABEL_WIDTH: usize = 14;

/// The read-out's lines for a pane `width` wide.
pub fn lines(s: &State, width: u16) -> Vec<Line<'static>> {
    let th = &s.view.theme;
    let t = &s.study.theory;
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
    let per_stage = |v: &[f64]| {
        v.iter()
            .enumerate()
            .map(|(j, x)| format!("{} {x:.3}", stage::roman(j)))
            .collect::<Vec<_>>()
            .join("  ")
    };
    let teeth: Vec<String> = t.teeth.gears().map(u32::to_string).collect();
    let primary: Vec<f64> = t
        .resonances
        .iter()
        .filter(|r| r.harmonic == 1)
        .map(|r| r.omega)
        .collect();
    if t.teeth.len() != 2 {
        let mut lines = vec![
            row("teeth", teeth.join("/")),
            row("contact ratio", per_stage(t.contact_ratio.as_slice())),
        ];
        lines.extend(torus_lines(s, &row));
        lines.extend([
            row("w_k / w_n", join(&t.natural_frequencies)),
            row("resonances", join(&primary)),
            Line::from(Span::styled("  (in Omega: linear, primary)", th.dim())),
        ]);
        return lines;
    }
    let mut lines = vec![
        row("teeth", teeth.join("/")),
        row("contact ratio", per_stage(t.contact_ratio.as_slice())),
        row(
            "gcd(z2, z3)",
            format!(
                "{}  {}",
                t.gcd,
                if t.coprime { "coprime" } else { "not coprime" }
            ),
        ),
        row("phasing range", format!("g/z2 = {:.4}", t.phase_range)),
        row("", shaft_angle(t.phase_range_shaft_deg, width)),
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
    lines
}

/// The phasing theory of one, three or four stages (`phase::PhasingTheory`): each shaft's gcd
/// and phasing range, the torus's fundamental box and group order (the system period).
fn torus_lines(s: &State, row: &dyn Fn(&str, String) -> Line<'static>) -> Vec<Line<'static>> {
    let p = &s.study.theory.phasing;
    if p.shafts.is_empty() {
        return vec![
            row("phase", "none: a single pair has no shaft".into()),
            row("system period", "1 stage-I cycle".into()),
        ];
    }
    let mut lines: Vec<Line<'static>> = p
        .shafts
        .iter()
        .map(|sh| {
            let g = if sh.coprime {
                "coprime".to_string()
            } else {
                format!("g {}", sh.gcd)
            };
            row(
                &format!("shaft {} z{}/z{}", sh.shaft, 2 * sh.shaft, 2 * sh.shaft + 1),
                format!("{g}, range {:.4}", sh.phase_range),
            )
        })
        .collect();
    let sides: Vec<String> = p
        .torus
        .fundamental_sides
        .iter()
        .map(|x| format!("{x:.4}"))
        .collect();
    lines.push(row("phase box", sides.join(" x ")));
    lines.push(row(
        "system period",
        format!("{} stage-I cycles", p.torus.group_order),
    ));
    lines
}

/// Lines of the read-out its pane cannot show now (the largest scroll).
pub fn hidden_rows(s: &State) -> u16 {
    let Some(area) = crate::tui::ui::pane_area(s, crate::tui::view::Pane::Theory) else {
        return 0;
    };
    let total = lines(s, area.width).len() as u16;
    total.saturating_sub(area.height.saturating_sub(2))
}

/// Draw the read-out. Where the pane is too short (the compact layout), its title says which
/// lines are shown, and Up/Down scroll it while it has the focus. While a new gear set's model
/// is being built the old read-out is dimmed and its title says so.
pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = &s.view.theme;
    let lines = lines(s, area.width);
    let total = lines.len() as u16;
    let rows = area.height.saturating_sub(2);
    let hidden = total.saturating_sub(rows);
    let first = s.view.theory_scroll.min(hidden);
    let mut title = vec![(vec![Span::raw("Theory")], 0)];
    if hidden > 0 {
        let range = format!(" {}-{}/{} Up/Down", first + 1, first + rows, total);
        title.push((vec![Span::raw(range)], 1));
    }
    let style = if s.study.building.is_some() {
        title.push((vec![Span::styled(" · previous gear set", th.error())], 0));
        th.dim()
    } else {
        Style::new()
    };
    let title = crate::tui::text::fit_title(title, title_width(area));
    f.render_widget(
        Paragraph::new(lines)
            .style(style)
            .scroll((first, 0))
            .block(pane_block(title, focused, th)),
        area,
    );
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
