//! The harmonics view (key `f`, in the phasing diagram's place): why one phase is quieter in
//! the linear picture. The first mesh harmonics of both stages' stiffness waves (amplitude and
//! phase, stage II turned by phi), the phasors of the lowest pair that meets on the intermediate
//! shaft and their resultant, and the shaft torque's RMS over the phasing range beside the
//! simulated RMS curve, the optima of both marked. The physics is
//! [`crate::stiffness::harmonics`]; this module only draws it.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Circle, Line as Segment};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph};
use rustfft::num_complex::Complex64;

use super::{fmt_axis, inner, note, pane_block, scale_labels, title_width};
use crate::Model;
use crate::stage::Stage;
use crate::stiffness::harmonics::{Optimum, ShaftExcitation};
use crate::tui::stage::sweep_curves;
use crate::tui::state::State;
use crate::tui::text::fit_title;

/// Harmonics listed per stage.
pub const LISTED: u32 = 3;
/// Phases of the resultant's curve over the phasing range.
pub const CURVE_POINTS: usize = 240;

/// The model's shaft excitation and its curve over phase, computed with the model (on the
/// model worker), never when drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    pub shaft: ShaftExcitation,
    /// `(phi, RMS)` over `[0, range)`, in units of the static shaft torque.
    pub curve: Vec<(f64, f64)>,
    pub optima: Vec<Optimum>,
}

impl Excitation {
    /// The first shaft's (stages I and II); none for a single pair.
    pub fn new(model: &Model) -> Option<Self> {
        if model.teeth.len() < 2 {
            return None;
        }
        let shaft = ShaftExcitation::new(
            [&model.stairs[0], &model.stairs[1]],
            model.teeth[Stage::I].driven,
            model.teeth[Stage::II].driver,
        );
        let (curve, optima) = shaft.curve(model.phasing.phase_range(), CURVE_POINTS);
        Some(Excitation {
            shaft,
            curve,
            optima,
        })
    }
}

/// `0.231∠-90°`: a harmonic's real amplitude `2|c|` (of the mean stiffness) and its phase.
pub fn phasor_text(c: Complex64) -> String {
    format!("{:.3}∠{:.0}°", 2.0 * c.norm(), c.arg().to_degrees())
}

/// The lines under the title: each stage's first harmonics, the pair that meets and its
/// resultant, the shaft torque's RMS now and at its optimum.
pub fn text_lines(s: &State, ex: &Excitation) -> Vec<Line<'static>> {
    let th = &s.view.theme;
    let phi = s.study.op.phase();
    let mut lines = Vec::new();
    for (j, name) in ["I ", "II"].into_iter().enumerate() {
        let mut spans = vec![Span::styled(format!("{name} "), th.stage(j))];
        for h in ex.shaft.harmonics(j, LISTED, phi) {
            // labelled by order (stage-I mesh orders): equal labels meet on the shaft
            spans.push(Span::raw(format!(
                "{}x {}  ",
                fmt_axis(h.order),
                phasor_text(h.phasor)
            )));
        }
        lines.push(Line::from(spans));
    }
    match ex.shaft.meetings(1).first() {
        Some(&(h, m)) => {
            let r = ex.shaft.resultant((h, m), phi);
            lines.push(Line::from(format!(
                "meet at order {h}: I h{h} - II h{m} = {}",
                phasor_text(r)
            )));
        }
        None => lines.push(Line::from("the waves meet at no listed harmonic")),
    }
    let now = ex.shaft.rms(phi);
    let best = match ex.optima.first() {
        Some(o) if ex.optima.len() == 1 && (o.to - o.from).abs() > 1e-12 => format!(
            "least {:.4} at phi {}-{}",
            o.rms,
            fmt_axis(o.from),
            fmt_axis(o.to)
        ),
        Some(o) => format!("least {:.4} at phi {}", o.rms, fmt_axis(o.phase)),
        None => "flat over phase".into(),
    };
    lines.push(Line::from(format!("shaft RMS {now:.4} · {best}")));
    lines
}

pub fn render(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = s.view.theme;
    let title = fit_title(
        vec![
            (vec![Span::raw("Harmonics ")], 1),
            (vec![Span::raw(format!("phi {:.4}", s.study.op.phase()))], 0),
            (vec![Span::styled(" · linear picture", th.dim())], 2),
        ],
        title_width(area),
    );
    f.render_widget(pane_block(title, focused, &th), area);
    let body = inner(area);
    let Some(ex) = s.study.excitation.as_deref() else {
        f.render_widget(note("a single pair has no shaft to cancel on", &th), body);
        return;
    };
    if body.height < 6 || body.width < 30 {
        return;
    }
    let [text_area, rest] =
        Layout::vertical([Constraint::Length(4), Constraint::Fill(1)]).areas(body);
    f.render_widget(Paragraph::new(text_lines(s, ex)), text_area);
    let disc = (rest.height * 2).min(rest.width / 3);
    let [phasor_area, chart_area] =
        Layout::horizontal([Constraint::Length(disc), Constraint::Fill(1)]).areas(rest);
    render_phasors(f, phasor_area, s, ex);
    render_curves(f, chart_area, s, ex);
}

/// The lowest meeting pair: stage I's phasor from the origin, minus stage II's (turned by phi)
/// from its tip, and their resultant.
fn render_phasors(f: &mut Frame, area: Rect, s: &State, ex: &Excitation) {
    let th = s.view.theme;
    let Some(&(h, m)) = ex.shaft.meetings(1).first() else {
        return;
    };
    let phi = s.study.op.phase();
    let a = ex.shaft.harmonics(0, h, phi)[h as usize - 1].phasor * 2.0;
    let b = ex.shaft.harmonics(1, m, phi)[m as usize - 1].phasor * 2.0;
    let r = a - b;
    let scale = a.norm().max(b.norm()).max(r.norm()).max(1e-12) * 1.15;
    // a braille cell is 2 dots wide and 4 high, about twice as high as wide on screen
    let aspect = area.width as f64 / (area.height as f64 * 2.0).max(1.0);
    let style = |j: usize| -> Style { th.stage(j) };
    let canvas = Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([-scale * aspect, scale * aspect])
        .y_bounds([-scale, scale])
        .paint(move |ctx| {
            ctx.draw(&Circle {
                x: 0.0,
                y: 0.0,
                radius: scale / 1.15,
                color: th.dim().fg.unwrap_or_default(),
            });
            let seg = |from: Complex64, to: Complex64, st: Style| Segment {
                x1: from.re,
                y1: from.im,
                x2: to.re,
                y2: to.im,
                color: st.fg.unwrap_or_default(),
            };
            ctx.draw(&seg(Complex64::default(), a, style(0)));
            ctx.draw(&seg(a, r, style(1)));
            ctx.draw(&seg(Complex64::default(), r, th.marker()));
            ctx.print(a.re, a.im, Span::styled("I", style(0)));
            ctx.print(r.re, r.im, Span::styled("R", th.marker()));
        });
    f.render_widget(canvas, area);
}

/// The resultant's RMS and the simulated RMS of the followed stage over phase, each on its own
/// scale, with the current phi and both optima.
fn render_curves(f: &mut Frame, area: Rect, s: &State, ex: &Excitation) {
    let th = s.view.theme;
    let range = s.study.model.phasing.phase_range();
    let own = |p: &[(f64, f64)]| {
        let (lo, hi) = p
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), q| (a.min(q.1), b.max(q.1)));
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, lo + 0.5)
        };
        (lo, hi)
    };
    let (rlo, rhi) = own(&ex.curve);
    let norm_r = |v: f64| (v - rlo) / (rhi - rlo);
    let resultant: Vec<(f64, f64)> = ex.curve.iter().map(|&(x, y)| (x, norm_r(y))).collect();
    let linear_best: Vec<(f64, f64)> = ex.optima.iter().map(|o| (o.phase, norm_r(o.rms))).collect();
    let j = s.view.quantity;
    let (simulated, sim_best) = match &s.results.sweep.result {
        Some(r) => {
            let curves = sweep_curves(r);
            let c = &curves[j.min(curves.len() - 1)];
            let p: Vec<(f64, f64)> = r.phase.iter().copied().zip(c.rms.iter().copied()).collect();
            let (lo, hi) = own(&p);
            let n = |v: f64| (v - lo) / (hi - lo);
            (
                p.iter().map(|&(x, y)| (x, n(y))).collect::<Vec<_>>(),
                c.worth
                    .optimal
                    .iter()
                    .map(|o| (o.phase, n(o.rms)))
                    .collect::<Vec<_>>(),
            )
        }
        None => (Vec::new(), Vec::new()),
    };
    let cursor = vec![(s.study.op.phase(), -0.05), (s.study.op.phase(), 1.05)];
    let datasets = vec![
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(th.dim())
            .data(&cursor),
        Dataset::default()
            .marker(Marker::Braille)
            .graph_type(GraphType::Line)
            .style(th.marker())
            .data(&resultant),
        Dataset::default()
            .marker(th.stage_marker(j))
            .graph_type(GraphType::Line)
            .style(th.stage(j))
            .data(&simulated),
        Dataset::default()
            .marker(Marker::Block)
            .graph_type(GraphType::Scatter)
            .style(th.marker())
            .data(&linear_best),
        Dataset::default()
            .marker(Marker::Block)
            .graph_type(GraphType::Scatter)
            .style(th.stage(j))
            .data(&sim_best),
    ];
    let [legend, plot] = Layout::vertical([Constraint::Length(1), Constraint::Fill(1)]).areas(area);
    f.render_widget(
        Paragraph::new(Line::from(vec![
            Span::styled("— shaft torque (linear)  ", th.marker()),
            Span::styled(format!("{} simulated", th.stage_label(j)), th.stage(j)),
        ])),
        legend,
    );
    let x_axis = Axis::default()
        .style(th.dim())
        .bounds([0.0, range])
        .labels(["0".to_string(), format!("phi {}", fmt_axis(range))]);
    // numbered in the shaft torque's RMS (of the static torque)
    let y_axis = Axis::default()
        .style(th.dim())
        .bounds([-0.05, 1.05])
        .labels(scale_labels(rlo, rhi));
    f.render_widget(
        Chart::new(datasets)
            .x_axis(x_axis)
            .y_axis(y_axis)
            .legend_position(None),
        plot,
    );
}
