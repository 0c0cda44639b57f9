//! The gears view (key `g`, in the phasing diagram's place): gears 2 and 3 on the intermediate
//! shaft as discs with a mark per tooth, seen along the shaft, gear 3 turned against gear 2 by
//! the angle the phase asks for ([`crate::design::assembly`](crate::design::assembly())), the angle in degrees and tooth
//! pitches written under them; it follows phi as it changes.

use std::f64::consts::PI;

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use ratatui::widgets::canvas::{Canvas, Circle, Line as Segment};

use super::{inner, note, pane_block, title_width};
use crate::design::{Assembly, assembly};
use crate::tui::state::State;
use crate::tui::text::fit_title;

/// The tooth marks of one gear: the angle of each tooth's centre from the top, clockwise
/// positive (the sense the shaft turns on screen) \[rad\]; tooth 0 the reference tooth.
pub fn tooth_angles(teeth: u32, turn_deg: f64) -> Vec<f64> {
    (0..teeth)
        .map(|k| turn_deg.to_radians() + 2.0 * PI * k as f64 / teeth as f64)
        .collect()
}

/// The two gears' tooth angles at the current phase: gear 2 at rest, gear 3 turned.
pub fn drawn_angles(s: &State) -> (Vec<f64>, Vec<f64>, Assembly) {
    let ph = s.study.model.phasing;
    let a = assembly(&ph, s.study.op.phase());
    (
        tooth_angles(ph.z2, 0.0),
        tooth_angles(ph.z3, a.gear3_degrees),
        a,
    )
}

/// The lines under the discs: `gear 3 turned 7.500° = 0.2500 teeth` and `against gear 2 ·
/// same every 15.000°` (the turn that gives the same system again).
pub fn angle_text(a: &Assembly) -> [String; 2] {
    [
        format!(
            "gear 3 turned {:.3}° = {:.4} teeth",
            a.gear3_degrees, a.gear3_teeth
        ),
        format!("against gear 2 · same every {:.3}°", a.repeat_degrees),
    ]
}

pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = s.view.theme;
    let ph = s.study.model.phasing;
    let title = fit_title(
        vec![
            (vec![Span::raw("Gears 2 and 3 ")], 1),
            (vec![Span::raw(format!("phi {:.4}", s.study.op.phase()))], 0),
            (
                vec![Span::styled(
                    format!(" · z2 {} z3 {}", ph.z2, ph.z3),
                    th.dim(),
                )],
                2,
            ),
        ],
        title_width(area),
    );
    f.render_widget(pane_block(title, focused, &th), area);
    let body = inner(area);
    if s.stages() < 2 {
        f.render_widget(note("a single pair has no intermediate shaft", &th), body);
        return;
    }
    if body.height < 5 || body.width < 24 {
        return;
    }
    let (g2, g3, a) = drawn_angles(s);
    let [discs, text] = Layout::vertical([Constraint::Fill(1), Constraint::Length(2)]).areas(body);
    let [left, right] = Layout::horizontal([Constraint::Fill(1), Constraint::Fill(1)]).areas(discs);
    let looks = |j: usize| Looks {
        disc: th.stage(j),
        mark: th.marker(),
        reference: th.dim(),
    };
    draw_gear(f, left, &g2, "gear 2", looks(0));
    draw_gear(f, right, &g3, "gear 3", looks(1));
    let [turned, repeat] = angle_text(&a);
    f.render_widget(
        Paragraph::new(vec![
            Line::from(turned),
            Line::from(Span::styled(repeat, th.dim())),
        ]),
        text,
    );
}

/// The styles of a drawn gear.
#[derive(Clone, Copy)]
struct Looks {
    disc: Style,
    mark: Style,
    reference: Style,
}

/// One gear: its pitch circle, a radial mark per tooth, the reference tooth longer and in
/// `mark`, and the shaft's top (0°) as a short reference line above the disc.
fn draw_gear(f: &mut Frame, area: Rect, teeth: &[f64], name: &str, looks: Looks) {
    let Looks {
        disc: style,
        mark,
        reference,
    } = looks;
    // a braille cell is about twice as high as wide: x spans twice the y range per cell
    let aspect = area.width as f64 / (area.height as f64 * 2.0).max(1.0);
    let colour = |st: Style| st.fg.unwrap_or_default();
    let name = name.to_string();
    let teeth = teeth.to_vec();
    let canvas = Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([-1.2 * aspect, 1.2 * aspect])
        .y_bounds([-1.2, 1.2])
        .paint(move |ctx| {
            ctx.draw(&Circle {
                x: 0.0,
                y: 0.0,
                radius: 0.8,
                color: colour(style),
            });
            ctx.draw(&Segment {
                x1: 0.0,
                y1: 1.05,
                x2: 0.0,
                y2: 1.2,
                color: colour(reference),
            });
            for (k, &t) in teeth.iter().enumerate() {
                let (inner, outer, st) = if k == 0 {
                    (0.2, 1.15, mark)
                } else {
                    (0.8, 1.0, style)
                };
                // clockwise from the top: x = sin, y = cos
                ctx.draw(&Segment {
                    x1: inner * t.sin(),
                    y1: inner * t.cos(),
                    x2: outer * t.sin(),
                    y2: outer * t.cos(),
                    color: colour(st),
                });
            }
            ctx.print(-0.3, -1.15, Span::styled(name.clone(), style));
        });
    f.render_widget(canvas, area);
}
