//! The (Omega, phi) map of the RMS of one stage's quantity (key `v`): half-block heat map (two
//! cells per character), legend with the scale in m/s, the optimal-phase ridge of every
//! finished Omega column (kept in [`MapView`]), a `?` on cells whose steady state is not
//! periodic, a `≈` where two or more responses coexist, the current operating point as a cursor `X` and the linear resonances marked on
//! the Omega axis.
//!
//! [`MapView`]: crate::tui::results::MapView

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};

use super::{fmt_axis, inner, note, pane_block, title_width, waiting_note};
use crate::tui::stage;
use crate::tui::state::State;
use crate::tui::text::fit_title;
use crate::tui::theme::Theme;
use crate::units::Units;

/// The operating point on the map: a letter the ASCII ramp does not use.
pub const CURSOR: char = 'X';
/// A cell whose steady state is not periodic (not settled or not periodic): its RMS is a
/// window average. Not in the ASCII ramp, so it reads under NO_COLOR too.
pub const UNSTEADY: char = '?';
/// What [`UNSTEADY`] means, in the legend while any cell carries it.
pub const UNSTEADY_LEGEND: &str = " ? verdict not periodic";
/// A cell where two or more responses coexist (the library's analysis of the map's rows):
/// its RMS is one of them. Not in the ASCII ramp.
pub const COEXISTING: char = '≈';
/// What [`COEXISTING`] means, in the legend while any cell carries it.
pub const COEXISTING_LEGEND: &str = " ≈ several responses";
/// Columns left of the heat map for the phi labels.
const LABEL_WIDTH: u16 = 5;

/// The indices of `n` grid cells that screen cell `i` of `screen` covers (at least one).
fn covered(i: usize, screen: usize, n: usize) -> std::ops::Range<usize> {
    let lo = (i * n / screen).min(n - 1);
    lo..((i + 1) * n / screen).clamp(lo + 1, n)
}

/// The marks' keys in the legend, each shown only when it fits whole.
pub const MARK_KEYS: [&str; 3] = [" • optimum", " X you", " ^ resonance"];

/// Draw the pane; returns the heat map's area (Omega across, phi up).
pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) -> Option<Rect> {
    let th = s.view.theme;
    let map = &s.results.map;
    let op = s.study.op;
    let total = map.cells.len();
    // a refusal's figures are read in the body: a title is fitted, and would drop them
    let state = if map.error.is_some() {
        "failed".to_string()
    } else if map.complete {
        format!("{total} cells")
    } else if !map.started {
        "waits for the phase sweep".to_string()
    } else {
        format!("{}/{} cells", map.done, total)
    };
    let j = s.view.quantity;
    let mut title = vec![(
        vec![
            Span::raw("Map RMS "),
            Span::styled(stage::quantity(j), th.stage(j)),
        ],
        0,
    )];
    // off the map, the note takes the place of the axes' names
    match s.study.map_range.side(op.omega) {
        Some(side) => title.push((
            vec![Span::styled(
                format!(" · you: Omega {:.3} {side} the map", op.omega),
                th.error(),
            )],
            0,
        )),
        None => title.push((vec![Span::raw(" over (Omega, phi)")], 2)),
    }
    title.push((vec![Span::styled(format!(" · {state}"), th.dim())], 1));
    let title = fit_title(title, title_width(area));
    f.render_widget(pane_block(title, focused, &th), area);
    let body = inner(area);
    if let Some(w) = waiting_note(s) {
        f.render_widget(note(w, &th), body);
        return None;
    }
    if let Some(e) = &map.error {
        f.render_widget(note(format!("failed: {e}"), &th), body);
        return None;
    }
    if body.width <= LABEL_WIDTH + 4 || body.height < 5 || map.omegas.is_empty() {
        return None;
    }
    let heat = Rect {
        x: body.x + LABEL_WIDTH,
        y: body.y,
        width: body.width - LABEL_WIDTH,
        height: body.height - 3,
    };
    let (no, np) = (map.omegas.len(), map.phases.len());
    let range = s.study.model.phasing.phase_range();
    let layer = map.layers.get(j)?;
    let [lo, hi] = layer.range.unwrap_or([f64::INFINITY, f64::NEG_INFINITY]);
    let ridge = &layer.ridge;
    let norm = |v: f64| if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
    let (olo, ohi) = (map.omegas[0], map.omegas[no - 1]);
    let col_of = |omega: f64| -> Option<u16> {
        let t = (omega - olo) / (ohi - olo);
        (0.0..=1.0)
            .contains(&t)
            .then(|| ((t * (heat.width - 1) as f64).round()) as u16)
    };
    let pixel_rows = heat.height as usize * 2;
    let cell_at = |x: u16, py: usize| -> usize {
        let io = (x as usize * no / heat.width as usize).min(no - 1);
        // pixel row 0 is the top: the largest phase
        let ip = np - 1 - (py * np / pixel_rows).min(np - 1);
        io * np + ip
    };
    // every grid cell under a character, not just the one drawn: a caveat is never sampled away
    let unsteady_under = |x: u16, row: u16| -> bool {
        let io = covered(x as usize, heat.width as usize, no);
        let kp = covered(row as usize, heat.height as usize, np);
        io.flat_map(|io| kp.clone().map(move |k| io * np + np - 1 - k))
            .any(|i| map.unsteady[i])
    };
    let coexisting_under = |x: u16, row: u16| -> bool {
        let io = covered(x as usize, heat.width as usize, no);
        let kp = covered(row as usize, heat.height as usize, np);
        io.flat_map(|io| kp.clone().map(move |k| io * np + np - 1 - k))
            .any(|i| map.coexisting.get(i).copied().unwrap_or(false))
    };
    let cursor = (
        col_of(op.omega),
        ((1.0 - op.phase() / range) * heat.height as f64)
            .floor()
            .min((heat.height - 1) as f64) as u16,
    );
    let buf = f.buffer_mut();
    for row in 0..heat.height {
        for x in 0..heat.width {
            let (a, b) = (
                cell_at(x, 2 * row as usize),
                cell_at(x, 2 * row as usize + 1),
            );
            let (va, vb) = (
                map.cells[a].map(|c| norm(c[j])),
                map.cells[b].map(|c| norm(c[j])),
            );
            let pos = (heat.x + x, heat.y + row);
            let cell = &mut buf[pos];
            match (th.heat(va.unwrap_or(0.0)), th.heat(vb.unwrap_or(0.0))) {
                (Some(ca), Some(cb)) => {
                    let fg = if va.is_some() { ca } else { Color::Reset };
                    let bg = if vb.is_some() { cb } else { Color::Reset };
                    let sym = if va.is_none() && vb.is_none() {
                        "·"
                    } else {
                        "▀"
                    };
                    cell.set_symbol(sym).set_style(Style::new().fg(fg).bg(bg));
                    if va.is_none() && vb.is_none() {
                        cell.set_style(th.dim());
                    }
                }
                _ => {
                    let ch = match (va, vb) {
                        (None, None) => ' ',
                        (Some(v), None) | (None, Some(v)) => Theme::heat_char(v),
                        (Some(v), Some(w)) => Theme::heat_char(0.5 * (v + w)),
                    };
                    cell.set_char(ch);
                }
            }
            if ridge[a] || ridge[b] {
                let cell = &mut buf[pos];
                cell.set_char('•');
                if th.colored() {
                    cell.set_fg(Color::White);
                }
            }
            // over the ridge: an optimum across a jump between responses is in doubt
            if coexisting_under(x, row) {
                let cell = &mut buf[pos];
                cell.set_char(COEXISTING);
                if th.colored() {
                    cell.set_fg(Color::Yellow);
                }
            }
            // over the ridge: an optimum of a window average is in doubt
            if unsteady_under(x, row) {
                let cell = &mut buf[pos];
                cell.set_char(UNSTEADY);
                if th.colored() {
                    cell.set_fg(Color::Red);
                }
            }
        }
    }
    if let (Some(cx), cy) = cursor {
        let cell = &mut buf[(heat.x + cx, heat.y + cy)];
        cell.set_char(CURSOR);
        if th.colored() {
            cell.set_fg(Color::White).set_bg(Color::Black);
        }
    }
    // phi labels
    buf.set_string(body.x, heat.y, fmt_axis(range), th.dim());
    buf.set_string(body.x, heat.y + heat.height / 2, "phi", th.dim());
    buf.set_string(body.x, heat.y + heat.height - 1, "0", th.dim());
    // resonance marks (linear, primary) and the cursor column on the Omega axis
    let axis_y = heat.y + heat.height;
    buf.set_string(body.x, axis_y, "res", th.dim());
    for r in s.study.theory.resonances.iter().filter(|r| r.harmonic == 1) {
        if let Some(cx) = col_of(r.omega) {
            buf.set_string(heat.x + cx, axis_y, "^", th.marker());
        }
    }
    let labels_y = axis_y + 1;
    buf.set_string(body.x, labels_y, "Omega", th.dim());
    buf.set_string(heat.x, labels_y, fmt_axis(olo), th.dim());
    let mid = fmt_axis(0.5 * (olo + ohi));
    buf.set_string(
        heat.x + heat.width / 2 - mid.len() as u16 / 2,
        labels_y,
        &mid,
        th.dim(),
    );
    let hi_label = fmt_axis(ohi);
    buf.set_string(
        heat.x + heat.width - hi_label.len() as u16,
        labels_y,
        &hi_label,
        th.dim(),
    );
    // legend
    let legend_y = labels_y + 1;
    let mut spans = vec![Span::styled(
        if lo.is_finite() {
            fmt_axis(lo)
        } else {
            "-".into()
        },
        th.dim(),
    )];
    spans.push(Span::raw(" "));
    for i in 0..10 {
        let t = i as f64 / 9.0;
        match th.heat(t) {
            Some(c) => spans.push(Span::styled("█", Style::new().fg(c))),
            None => spans.push(Span::raw(Theme::heat_char(t).to_string())),
        }
    }
    spans.push(Span::raw(" "));
    spans.push(Span::styled(
        if hi.is_finite() {
            fmt_axis(hi)
        } else {
            "-".into()
        },
        th.dim(),
    ));
    // the caveat first: it is cut last at the pane's edge
    if map.unsteady.iter().any(|&u| u) {
        spans.push(Span::styled(UNSTEADY_LEGEND, th.error()));
    }
    if map.coexisting.iter().any(|&c| c) {
        spans.push(Span::styled(COEXISTING_LEGEND, th.error()));
    }
    // the scale in m/s and the marks' keys, each only when it fits whole
    let mut used: usize = spans.iter().map(|s| s.width()).sum();
    let units = Units::of(&s.study.model);
    let speed = (lo.is_finite() && hi.is_finite()).then(|| {
        format!(
            " ({}-{} m/s)",
            fmt_axis(units.velocity_m_per_s(lo)),
            fmt_axis(units.velocity_m_per_s(hi))
        )
    });
    let fits = |used: usize, key: &str| used + Span::raw(key).width() <= body.width as usize;
    if let Some(speed) = speed.filter(|k| fits(used, k)) {
        used += Span::raw(speed.as_str()).width();
        spans.push(Span::styled(speed, th.dim()));
    }
    for key in MARK_KEYS {
        if !fits(used, key) {
            break;
        }
        used += Span::raw(key).width();
        spans.push(Span::styled(key, th.dim()));
    }
    buf.set_line(body.x, legend_y, &Line::from(spans), body.width);
    Some(heat)
}
