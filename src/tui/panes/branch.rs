//! The branch view (key `b`, in the map's place): RMS `u1'` of the periodic orbits against
//! Omega at the current phase, stable parts as braille lines, unstable ones dotted `·`, the
//! bifurcations as one glyph per kind with a legend, the current Omega as a `┊` column.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Context, Line as Segment};
use ratatui::widgets::{Paragraph, Wrap};

use super::{fmt_axis, inner, note, pane_block, title_width, waiting_note};
use crate::orbit::continuation::{BifurcationKind, Branch};
use crate::tui::state::State;
use crate::tui::text::fit_title;
use crate::tui::theme::Theme;
use crate::units::Units;

/// Columns left of the plot for the RMS labels.
const LABEL_WIDTH: u16 = 5;
pub const UNSTABLE: &str = "·";
pub const CURSOR: &str = "┊";

/// The glyph of each bifurcation kind (also in the legend).
pub fn glyph(kind: BifurcationKind) -> &'static str {
    match kind {
        BifurcationKind::Fold => "◆",
        BifurcationKind::PeriodDoubling => "▲",
        BifurcationKind::NeimarkSacker => "○",
        BifurcationKind::Grazing => "×",
    }
}

/// The bifurcation kinds in the legend's order, with their short names.
pub const KINDS: [(BifurcationKind, &str); 4] = [
    (BifurcationKind::Fold, "fold"),
    (BifurcationKind::PeriodDoubling, "PD"),
    (BifurcationKind::NeimarkSacker, "NS"),
    (BifurcationKind::Grazing, "grazing"),
];

pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = s.view.theme;
    let bv = &s.results.branch;
    let state = if bv.error.is_some() {
        "failed".to_string()
    } else if !bv.started {
        "waits for the sweep".to_string()
    } else if !bv.complete {
        "computing".to_string()
    } else {
        let n = bv.branches.len();
        format!("{n} branch{}", if n == 1 { "" } else { "es" })
    };
    let title = fit_title(
        vec![
            (
                vec![
                    Span::raw("Branch RMS "),
                    Span::styled(crate::tui::stage::quantity(0), th.stage(0)),
                    Span::raw(" vs Omega"),
                ],
                0,
            ),
            (vec![Span::raw(format!(" · phi {:.3}", bv.phase))], 2),
            (vec![Span::styled(format!(" · {state}"), th.dim())], 1),
        ],
        title_width(area),
    );
    f.render_widget(pane_block(title, focused, &th), area);
    let body = inner(area);
    if let Some(w) = waiting_note(s) {
        f.render_widget(note(w, &th), body);
        return;
    }
    if let Some(e) = &bv.error {
        let p = Paragraph::new(e.clone()).style(th.error());
        f.render_widget(p.wrap(Wrap { trim: true }), body);
        return;
    }
    if bv.branches.is_empty() {
        let text = if bv.started {
            "computing the branch of periodic orbits..."
        } else {
            "the branch is computed once the phase sweep is done"
        };
        f.render_widget(note(text, &th), body);
        return;
    }
    if body.width <= LABEL_WIDTH + 4 || body.height < 6 {
        return;
    }
    let [plot, axis, legend] = Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(1),
        Constraint::Length(2),
    ])
    .areas(body);
    let [labels, canvas] =
        Layout::horizontal([Constraint::Length(LABEL_WIDTH), Constraint::Fill(1)]).areas(plot);
    let x = [bv.range[0].min(bv.range[1]), bv.range[0].max(bv.range[1])];
    let y = bv.rms_bounds;
    let omega = s.study.op.omega;
    let branches = bv.branches.clone();
    let rows = canvas.height;
    let plot = Canvas::default()
        .marker(Marker::Braille)
        .x_bounds(x)
        .y_bounds(y)
        .paint(|ctx| {
            for (i, b) in branches.iter().enumerate() {
                draw_stable(ctx, b, colour(&th, i));
            }
            ctx.layer();
            cursor(ctx, omega, y, rows, &th);
            for (i, b) in branches.iter().enumerate() {
                draw_unstable(ctx, b, [x, y], canvas, colour_style(&th, i));
            }
            for b in branches.iter() {
                for m in &b.bifurcations {
                    let at = &m.point;
                    let span = Span::styled(glyph(m.kind), th.marker());
                    ctx.print(at.point.omega, at.rms[0], span);
                }
            }
        });
    f.render_widget(plot, canvas);
    f.render_widget(Paragraph::new(fmt_axis(y[1])).style(th.dim()), labels);

    let bottom = Rect {
        y: labels.bottom().saturating_sub(1),
        height: 1,
        ..labels
    };
    f.render_widget(Paragraph::new(fmt_axis(y[0])).style(th.dim()), bottom);
    let [_, axis] =
        Layout::horizontal([Constraint::Length(LABEL_WIDTH), Constraint::Fill(1)]).areas(axis);
    let (lo, hi) = (fmt_axis(x[0]), fmt_axis(x[1]));
    let middle = format!("Omega {omega:.3}");
    let side = (axis.width as usize).saturating_sub(middle.len()) / 2;
    let axis_text = format!("{lo:<side$}{middle}{hi:>side$}");
    f.render_widget(Paragraph::new(axis_text).style(th.dim()), axis);
    let units = Units::of(&s.study.model);
    f.render_widget(
        Paragraph::new(legend_lines(&th, &units)).wrap(Wrap { trim: true }),
        legend,
    );
}

/// The legend: line styles, the bifurcation glyphs, and the RMS scale in m/s.
fn legend_lines(th: &Theme, units: &Units) -> Vec<Line<'static>> {
    let mut spans = vec![
        Span::styled("⠤⠤", colour_style(th, 0)),
        Span::raw(" stable  "),
        Span::styled(UNSTABLE.repeat(2), colour_style(th, 0)),
        Span::raw(" unstable  "),
    ];
    for (kind, name) in KINDS {
        spans.push(Span::styled(glyph(kind), th.marker()));
        spans.push(Span::raw(format!(" {name}  ")));
    }
    let scale = units.velocity_m_per_s(1.0);
    vec![
        Line::from(spans),
        Line::from(vec![
            Span::styled(CURSOR, th.dim()),
            Span::raw(" your Omega   "),
            Span::styled(format!("RMS 1 = {} m/s", fmt_axis(scale)), th.dim()),
        ]),
    ]
}

/// Period-1 branch in the stage-I colour, switched ones in another (none without colour).
fn colour(th: &Theme, branch: usize) -> Color {
    match (th.colored(), branch) {
        (false, _) => Color::Reset,
        (true, 0) => Color::Cyan,
        (true, _) => Color::LightMagenta,
    }
}

fn colour_style(th: &Theme, branch: usize) -> Style {
    th.fg(colour(th, branch))
}

/// Stable stretches as lines between consecutive stable points.
fn draw_stable(ctx: &mut Context, b: &Branch, color: Color) {
    for w in b.points.windows(2) {
        if w[0].stable() && w[1].stable() {
            ctx.draw(&Segment {
                x1: w[0].point.omega,
                y1: w[0].rms[0],
                x2: w[1].point.omega,
                y2: w[1].rms[0],
                color,
            });
        }
    }
}

/// Unstable points as dots, at most one per character cell.
fn draw_unstable(ctx: &mut Context, b: &Branch, bounds: [[f64; 2]; 2], area: Rect, style: Style) {
    let [x, y] = bounds;
    let cell =
        |v: f64, [lo, hi]: [f64; 2], n: u16| ((v - lo) / (hi - lo) * (n.max(2) - 1) as f64) as i64;
    let mut last = None;
    for p in b.points.iter().filter(|p| !p.stable()) {
        let (px, py) = (p.point.omega, p.rms[0]);
        let at = (cell(px, x, area.width), cell(py, y, area.height));
        if last != Some(at) {
            ctx.print(px, py, Span::styled(UNSTABLE, style));
            last = Some(at);
        }
    }
}

/// The current Omega as a dotted column.
fn cursor(ctx: &mut Context, omega: f64, y: [f64; 2], rows: u16, th: &Theme) {
    for r in 0..rows {
        let v = y[1] - (r as f64 + 0.5) / rows.max(1) as f64 * (y[1] - y[0]);
        ctx.print(omega, v, Span::styled(CURSOR, th.dim()));
    }
}
