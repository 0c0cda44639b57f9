//! The phase map of a train of three or four stages in the RMS-vs-phase pane's place: stage
//! I's RMS `u1'` over a grid on the fundamental box of the phase torus, (phi1 across, phi2 up),
//! from the library's `sweep::phase_map` (the map `gearphase phase-map` prints), its optimal
//! phase sets numbered deepest first, and the operating point's phases as the cursor `X`
//! (arrow keys move it while the pane has the focus). Four stages show the slice through the
//! operating point's phi3. A node whose steady state is not periodic is marked `?`.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use super::map::{CURSOR, UNSTEADY};
use super::{fmt_axis, inner, note, pane_block, title_width, waiting_note};
use crate::measure::Verdict;
use crate::sweep::PhaseMap;
use crate::tui::state::State;
use crate::tui::text::fit_title;
use crate::tui::theme::Theme;

/// Columns of the phi2 labels left of the map.
const LABEL_WIDTH: u16 = 7;

/// The grid node of each phase of `phases` on a grid of `points` per side of `sides`.
pub fn node_of(phases: &[f64], sides: &[f64], points: usize) -> Vec<usize> {
    phases
        .iter()
        .zip(sides)
        .map(|(p, side)| ((p / side * points as f64).round() as i64).rem_euclid(points as i64))
        .map(|i| i as usize)
        .collect()
}

/// The node (of `n` along an axis of `cells` cells) at the centre of cell `i`.
pub fn node_at(i: u16, cells: u16, n: usize) -> usize {
    (((i as f64 + 0.5) * n as f64 / cells as f64) as usize).min(n - 1)
}

/// The cell (of `cells` along an axis of `n` nodes) under the centre of node `k`: where its
/// mark goes (with fewer cells than nodes, a cell holds the marks of every node in it).
pub fn cell_at(k: usize, n: usize, cells: u16) -> u16 {
    (((k as f64 + 0.5) * cells as f64 / n as f64) as u16).min(cells - 1)
}

/// The index in the map's node order (row-major, the last phase fastest) of `coords`.
fn index(coords: &[usize], points: usize) -> usize {
    coords.iter().fold(0, |k, c| k * points + c)
}

/// The optimal sets of `map` in the slice `rest` (the nodes of phi3.. of the slice), as
/// `(number, i1, i2)`: numbered deepest first from 1, as the map lists them.
pub fn optima_in_slice(map: &PhaseMap, rest: &[usize]) -> Vec<(usize, usize, usize)> {
    let n = map.points;
    map.worth
        .optimal
        .iter()
        .enumerate()
        .filter_map(|(rank, o)| {
            let c = node_of(&map.phases[o.index], &map.sides, n);
            (c[2..] == *rest).then_some((rank + 1, c[0], c[1]))
        })
        .collect()
}

pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = s.view.theme;
    let t = &s.results.torus;
    let op = s.study.op;
    let phases = op.phases.as_slice();
    let progress = if t.error.is_some() {
        "failed".to_string()
    } else if let Some(m) = &t.map {
        format!("{}^{} nodes", m.points, phases.len())
    } else {
        format!("{}/{}", t.done, t.total.max(1))
    };
    let mut words = vec![
        (vec![Span::raw("Phase map ")], 3),
        (vec![Span::raw(format!("u1' at Omega {:.3}", op.omega))], 0),
    ];
    if phases.len() > 2 {
        words.push((
            vec![Span::raw(format!(" · phi3 {:.4} slice", phases[2]))],
            1,
        ));
    }
    words.push((vec![Span::styled(format!(" · {progress}"), th.dim())], 2));
    let title = fit_title(words, title_width(area));
    f.render_widget(pane_block(title, focused, &th), area);
    let body = inner(area);
    if let Some(e) = &t.error {
        let text = Paragraph::new(Line::from(Span::styled(e.clone(), th.error())))
            .wrap(Wrap { trim: true });
        f.render_widget(text, body);
        return;
    }
    let Some(map) = t.map.as_deref() else {
        let text = waiting_note(s).unwrap_or("computing the phase map over the torus...");
        f.render_widget(note(text, &th), body);
        return;
    };
    if body.width < LABEL_WIDTH + 8 || body.height < 5 {
        return;
    }
    draw_map(f, body, s, map, &th);
}

/// The heat map, its axes and its legend in `body`.
fn draw_map(f: &mut Frame, body: Rect, s: &State, map: &PhaseMap, th: &Theme) {
    let n = map.points;
    let phases = s.study.op.phases.as_slice();
    let cursor = node_of(phases, &map.sides, n);
    let rest = &cursor[2..];
    let heat = Rect {
        x: body.x + LABEL_WIDTH,
        y: body.y,
        width: body.width - LABEL_WIDTH,
        height: body.height - 2,
    };
    let rms = map.rms.first();
    let [lo, hi] = [map.worth.rms_min, map.worth.rms_max];
    let norm = |v: f64| if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
    // the node at a cell's centre: phi1 across, phi2 up (row 0 is the top: the largest phi2)
    let node = |x: u16, row: u16| -> (usize, usize) {
        let i1 = node_at(x, heat.width, n);
        let i2 = n - 1 - node_at(row, heat.height, n);
        (i1, i2)
    };
    let k_of = |i1: usize, i2: usize| {
        let mut c = vec![i1, i2];
        c.extend_from_slice(rest);
        index(&c, n)
    };
    let buf = f.buffer_mut();
    for row in 0..heat.height {
        for x in 0..heat.width {
            let (i1, i2) = node(x, row);
            let k = k_of(i1, i2);
            let v = norm(rms[k]);
            let cell = &mut buf[(heat.x + x, heat.y + row)];
            match th.heat(v) {
                Some(c) => {
                    cell.set_char(' ').set_style(Style::new().bg(c));
                }
                None => {
                    cell.set_char(Theme::heat_char(v));
                }
            }
            if map.cells[k].verdict != Verdict::Periodic {
                cell.set_char(UNSTEADY);
                if th.colored() {
                    cell.set_fg(Color::Red);
                }
            }
        }
    }
    // where a node's marks go: the cell under its centre
    let cell_of = |i1: usize, i2: usize| -> (u16, u16) {
        (
            heat.x + cell_at(i1, n, heat.width),
            heat.y + cell_at(n - 1 - i2, n, heat.height),
        )
    };
    let optima = optima_in_slice(map, rest);
    for &(rank, i1, i2) in &optima {
        let mark = char::from_digit(rank.min(9) as u32, 10).unwrap_or('*');
        let cell = &mut buf[cell_of(i1, i2)];
        cell.set_char(mark);
        if th.colored() {
            cell.set_fg(Color::White).set_bg(Color::Black);
        }
    }
    let cell = &mut buf[cell_of(cursor[0], cursor[1])];
    cell.set_char(CURSOR);
    if th.colored() {
        cell.set_fg(Color::White).set_bg(Color::Black);
    }
    // axes: phi2 up the left, phi1 along the foot, each over its side of the box
    buf.set_string(body.x, heat.y, fmt_axis(map.sides[1]), th.dim());
    buf.set_string(body.x, heat.y + heat.height / 2, "phi2", th.dim());
    buf.set_string(body.x, heat.y + heat.height - 1, "0", th.dim());
    let axis_y = heat.y + heat.height;
    let side1 = fmt_axis(map.sides[0]);
    buf.set_string(heat.x, axis_y, "0 phi1", th.dim());
    let end = (heat.x + heat.width).saturating_sub(side1.len() as u16);
    buf.set_string(end, axis_y, &side1, th.dim());
    let legend = Rect {
        y: axis_y + 1,
        height: 1,
        ..body
    };
    f.render_widget(Paragraph::new(legend_line(s, map, &optima, th)), legend);
}

/// The legend: the cursor's phases, what the phases are worth (max -> min, the reduction, the
/// best set) and the marks, the most telling first (the line is cut at the pane's edge).
fn legend_line(
    s: &State,
    map: &PhaseMap,
    optima: &[(usize, usize, usize)],
    th: &Theme,
) -> Line<'static> {
    let w = &map.worth;
    let phases = s.study.op.phases.as_slice();
    let list = |p: &[f64]| {
        let t: Vec<String> = p.iter().map(|x| format!("{x:.4}")).collect();
        t.join(", ")
    };
    let worth = if w.no_effect {
        "no phase effect at this Omega".to_string()
    } else {
        let best = w.optimal.first().map_or(String::new(), |o| {
            format!(" · 1 ({}) {:.4}", list(&o.phase), o.rms)
        });
        format!(
            "{:.4} -> {:.4} (-{:.1} %){best}",
            w.rms_max, w.rms_min, w.reduction_percent
        )
    };
    let marks = format!(" · optima 1-{} ({} in view)", w.optimal.len(), optima.len());
    let mut spans = vec![
        Span::styled(format!("X ({}) · ", list(phases)), th.dim()),
        Span::raw(worth),
        Span::styled(marks, th.dim()),
    ];
    if map.cells.iter().any(|c| c.verdict != Verdict::Periodic) {
        spans.push(Span::styled(super::map::UNSTEADY_LEGEND, th.dim()));
    }
    Line::from(spans)
}
