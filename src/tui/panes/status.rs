//! The status bar: the library's steady state at the operating point first (its verdict, the
//! impact regime, the RMS with m/s), the phase's worth, the orbit, what is computing and how
//! far; then the last message, wrapped whole, or the key hints of the keymap.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use crate::measure::{Impact, SteadyVerdict, Verdict};
use crate::tui::keymap;
use crate::tui::panes::rms::percent;
use crate::tui::results::PointView;
use crate::tui::stage::{self, sweep_curves};
use crate::tui::state::State;
use crate::tui::text::wrap;
use crate::units::Units;

/// The parts of the first line, in the order they stand: what matters most first (the
/// steady-state verdict, the impact regime, the phase's worth).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Part {
    Verdict,
    /// The model shown (linear) and B against a pinned A: never left out.
    Compare,
    Impact,
    Worth,
    Rms,
    Orbit,
    Sim,
    Sweep,
    Map,
    Speed,
}

/// One step of making the first line fit: a part goes short, or is left out.
#[derive(Debug, Clone, Copy)]
enum Step {
    Short(Part),
    Out(Part),
}

/// The steps taken in turn until the first line fits. The other parts go short before any is
/// left out, the least important first: engine speed, the map (left out when done, a
/// percentage while running), the sweep's words, the simulation's, the orbit, the phase's
/// worth, the impact words. Then parts are left out in the same order, the RMS in m/s going
/// before the orbit and the RMS after it; the steady-state verdict keeps its long words (a
/// record that has not settled says how long it needs) until the orbit and everything less
/// important is out, and is never left out itself.
const FIT: [Step; 18] = {
    use Part::*;
    use Step::{Out, Short};
    [
        Short(Speed),
        Short(Map),
        Short(Sweep),
        Short(Sim),
        Short(Orbit),
        Short(Worth),
        Short(Impact),
        Out(Speed),
        Out(Map),
        Out(Sweep),
        Out(Sim),
        Short(Compare),
        Short(Rms),
        Out(Orbit),
        Short(Verdict),
        Out(Rms),
        Out(Worth),
        Out(Impact),
    ]
};

/// How a piece is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Form {
    Full,
    Short,
    Out,
}

/// A part of the first line in its full form and the shorter one used when the line does not
/// fit (empty: nothing shown).
struct Piece<'a> {
    part: Part,
    full: Vec<Span<'a>>,
    short: Vec<Span<'a>>,
    form: Form,
}

impl<'a> Piece<'a> {
    fn new(full: Vec<Span<'a>>, short: Vec<Span<'a>>, part: Part) -> Self {
        Piece {
            part,
            full,
            short,
            form: Form::Full,
        }
    }

    /// A piece with no shorter form.
    fn fixed(spans: Vec<Span<'a>>, part: Part) -> Self {
        Piece::new(spans.clone(), spans, part)
    }

    fn shown(&self) -> &[Span<'a>] {
        match self.form {
            Form::Full => &self.full,
            Form::Short => &self.short,
            Form::Out => &[],
        }
    }
}

/// The lead of the first line: the live simulation runs or is paused (`p`).
pub const LIVE: [&str; 2] = [" live", " PAUSED"];
/// The verdict while the steady state at the operating point is not known yet.
pub const SETTLING: &str = "settling...";
/// Most rows the message takes (a longer one is cut at a word with `…`).
const MESSAGE_ROWS: usize = 4;

/// Rows of the status area at `width` columns: the first line and the message (wrapped whole)
/// or the key hints.
pub fn rows(s: &State, width: u16) -> u16 {
    1 + message_rows(s, width).len().max(1) as u16
}

/// The message as the status area shows it: wrapped at spaces, refusals marked.
fn message_rows(s: &State, width: u16) -> Vec<String> {
    let Some(m) = &s.view.message else {
        return Vec::new();
    };
    let prefix = if m.error { "refused: " } else { "" };
    let text = format!("{prefix}{}", m.text);
    let mut rows = wrap(&text, width.saturating_sub(1) as usize, 2);
    if rows.len() > MESSAGE_ROWS {
        rows.truncate(MESSAGE_ROWS);
        let last = &mut rows[MESSAGE_ROWS - 1];
        let keep = width.saturating_sub(2) as usize;
        if last.chars().count() > keep {
            let cut: String = last.chars().take(keep).collect();
            *last = cut.rfind(' ').map_or(cut.clone(), |i| cut[..i].to_string());
        }
        last.push('…');
    }
    rows
}

pub fn render(f: &mut Frame, area: Rect, s: &State) {
    let th = &s.view.theme;
    let lead = if s.view.paused {
        Span::styled(LIVE[1], th.error())
    } else {
        Span::styled(LIVE[0], th.good())
    };
    let mut pieces = vec![sweep_piece(s), map_piece(s)];
    pieces.extend(live_pieces(s));
    pieces.extend(point_pieces(s));
    pieces.extend(worth_piece(s));
    pieces.extend(compare_piece(s));
    if s.study.building.is_none() {
        let (full, short) = s.results.branch.response.text();
        pieces.push(Piece::new(
            vec![Span::raw(format!(" · {full}"))],
            vec![Span::raw(format!(" · {short}"))],
            Part::Orbit,
        ));
    }
    let mut lines = vec![fit(lead, pieces, area.width as usize)];
    let style = match &s.view.message {
        Some(m) if m.error => th.error(),
        Some(_) => th.good(),
        None => th.dim(),
    };
    let message = message_rows(s, area.width);
    if message.is_empty() {
        let hints = keymap::hints(s.mode(), area.width.saturating_sub(1) as usize);
        lines.push(Line::from(Span::styled(format!(" {hints}"), th.dim())));
    }
    for row in message {
        lines.push(Line::from(Span::styled(format!(" {row}"), style)));
    }
    f.render_widget(Paragraph::new(lines), area);
}

/// The steady-state mode and the phase sweep's progress.
fn sweep_piece(s: &State) -> Piece<'static> {
    let th = &s.view.theme;
    let sw = &s.results.sweep;
    let mut sweep = if s.study.building.is_some() || s.stages() == 1 {
        // nothing runs until the new gear set's model is built (the sim piece says so); a
        // single pair has no phase to sweep
        Piece::new(Vec::new(), Vec::new(), Part::Sweep)
    } else if s.stages() >= 3 {
        torus_piece(s)
    } else if sw.complete {
        let done = vec![Span::styled(" · sweep done", th.dim())];
        match (sw.took, &sw.error) {
            (_, Some(_)) => {
                let failed = vec![Span::styled(" · sweep failed", th.error())];
                Piece::new(failed.clone(), failed, Part::Sweep)
            }
            (Some(t), None) => Piece::new(
                vec![Span::styled(
                    format!(" · sweep done {:.1}s", t.as_secs_f64()),
                    th.dim(),
                )],
                // the time goes before the word: "sweep 0.1s" would read as a sweep running
                done,
                Part::Sweep,
            ),
            (None, None) => Piece::new(done.clone(), done, Part::Sweep),
        }
    } else {
        let n = vec![Span::styled(
            format!(" · sweep {}/{}", sw.partial.len(), sw.points.max(1)),
            th.dim(),
        )];
        Piece::new(n.clone(), n, Part::Sweep)
    };
    // the status, the phase sweep and the map find their steady states this way (key s)
    sweep.full.insert(
        0,
        Span::styled(format!(" · steady {}", s.study.settings.steady), th.dim()),
    );
    sweep
}

/// The phase map's progress (three or four stages, in the sweep's place).
fn torus_piece(s: &State) -> Piece<'static> {
    let th = &s.view.theme;
    let t = &s.results.torus;
    let span = match (&t.error, &t.map, t.took) {
        (Some(_), _, _) => Span::styled(" · phase map failed", th.error()),
        (None, Some(_), Some(took)) => Span::styled(
            format!(" · phase map done {:.1}s", took.as_secs_f64()),
            th.dim(),
        ),
        (None, Some(_), None) => Span::styled(" · phase map done", th.dim()),
        (None, None, _) => Span::styled(
            format!(" · phase map {}/{}", t.done, t.total.max(1)),
            th.dim(),
        ),
    };
    Piece::new(vec![span.clone()], vec![span], Part::Sweep)
}

/// Which model the panes show when it is not the paper's (`n`) and B against the point pinned
/// as A (`a`): `LINEAR model · B vs A u1' -12.3 % u3' +4.1 %`.
fn compare_piece(s: &State) -> Option<Piece<'static>> {
    let th = &s.view.theme;
    let linear = !s.study.model.params.contact.is_backlash();
    let ab = s.pinned.as_ref().map(|a| match &s.results.point {
        PointView::Settled(b) => a.against_text(b),
        _ => "settling...".to_string(),
    });
    if !linear && ab.is_none() {
        return None;
    }
    let text = |model: &str, vs: &str| {
        let mut t = String::new();
        if linear {
            t += &format!(" · {model}");
        }
        if let Some(ab) = &ab {
            t += &format!(" · {vs} {ab}");
        }
        vec![Span::styled(t, th.marker())]
    };
    Some(Piece::new(
        text("LINEAR model", "B vs A"),
        text("LINEAR", "B/A"),
        Part::Compare,
    ))
}

fn map_piece(s: &State) -> Piece<'static> {
    let th = &s.view.theme;
    let map = &s.results.map;
    if s.study.building.is_some() {
        return Piece::new(Vec::new(), Vec::new(), Part::Map);
    }
    if map.error.is_some() {
        let failed = vec![Span::styled(" · map refused", th.error())];
        return Piece::new(failed, Vec::new(), Part::Map);
    }
    if map.complete {
        return Piece::new(
            vec![Span::styled(" · map done", th.dim())],
            Vec::new(),
            Part::Map,
        );
    }
    let n = map.cells.len().max(1);
    Piece::new(
        vec![Span::styled(
            format!(" · map {}/{}", map.done, map.cells.len()),
            th.dim(),
        )],
        vec![Span::styled(
            format!(" · map {}%", 100 * map.done / n),
            th.dim(),
        )],
        Part::Map,
    )
}

/// The live simulation: its stage and the engine's speed.
fn live_pieces(s: &State) -> Vec<Piece<'static>> {
    let th = &s.view.theme;
    match &s.results.live {
        None if s.study.building.is_some() => {
            vec![Piece::fixed(
                vec![Span::raw(" · building the model")],
                Part::Sim,
            )]
        }
        None => vec![Piece::fixed(vec![Span::raw(" · sim starting")], Part::Sim)],
        Some(l) if l.error.is_some() => vec![Piece::new(
            vec![Span::styled(
                " · sim stopped (see Time response)",
                th.error(),
            )],
            vec![Span::styled(" · sim stopped", th.error())],
            Part::Sim,
        )],
        Some(l) => {
            let progress = super::time::progress(Some(l));
            vec![
                Piece::new(
                    vec![Span::raw(format!(" · sim {progress}"))],
                    vec![Span::raw(format!(" · {progress}"))],
                    Part::Sim,
                ),
                Piece::new(
                    vec![Span::styled(
                        format!(" · {:.0} cyc/s", l.cycles_per_second),
                        th.dim(),
                    )],
                    Vec::new(),
                    Part::Speed,
                ),
            ]
        }
    }
}

/// The library's steady state at the operating point: the verdict, the impact regime and the
/// RMS (with m/s); `settling...` until it is known.
fn point_pieces(s: &State) -> Vec<Piece<'static>> {
    let th = &s.view.theme;
    let settled = match &s.results.point {
        PointView::Settling => {
            let text = vec![Span::styled(format!(" · {SETTLING}"), th.marker())];
            return vec![Piece::new(text.clone(), text, Part::Verdict)];
        }
        PointView::Failed(_) => {
            return vec![Piece::new(
                vec![Span::styled(
                    " · steady state failed (see Time response)",
                    th.error(),
                )],
                vec![Span::styled(" · steady state failed", th.error())],
                Part::Verdict,
            )];
        }
        PointView::Settled(settled) => settled,
    };
    let state = &settled.outcome.state;
    let stages = |word: fn(Impact) -> &'static str| {
        let mut spans = vec![Span::raw(" · impact")];
        for (j, i) in state.impact.iter().enumerate() {
            spans.push(Span::styled(format!(" {} ", stage::roman(j)), th.stage(j)));
            spans.push(Span::raw(word(*i)));
        }
        spans
    };
    let units = Units::of(&s.study.model);
    let rms: Vec<String> = state.rms.iter().map(|&r| rms_text(r)).collect();
    let speeds: Vec<String> = state
        .rms
        .iter()
        .map(|&r| rms_text(units.velocity_m_per_s(r)))
        .collect();
    let rms_short = format!(" · RMS {}", rms.join("/"));
    vec![
        verdict_piece(&settled.verdict, s),
        Piece::new(stages(impact_word), stages(impact_short), Part::Impact),
        Piece::new(
            vec![Span::raw(format!("{rms_short} ({} m/s)", speeds.join("/")))],
            vec![Span::raw(rms_short)],
            Part::Rms,
        ),
    ]
}

/// The first line: the pieces in the order of their parts, the steps of [`FIT`] taken until it
/// fits in `width` columns (so no word is cut at the edge unless the pieces never left out are
/// too wide themselves). A piece left out before a later step made room comes back in its short
/// form where it fits, the most important first.
fn fit<'a>(lead: Span<'a>, mut pieces: Vec<Piece<'a>>, width: usize) -> Line<'a> {
    pieces.sort_by_key(|p| p.part);
    let fits = |p: &[Piece]| {
        lead.width()
            + p.iter()
                .flat_map(Piece::shown)
                .map(Span::width)
                .sum::<usize>()
            <= width
    };
    let mut left_out = Vec::new();
    for step in FIT {
        if fits(&pieces) {
            break;
        }
        for (i, p) in pieces.iter_mut().enumerate() {
            match step {
                Step::Short(part) if p.part == part => p.form = Form::Short,
                Step::Out(part) if p.part == part => {
                    p.form = Form::Out;
                    left_out.push(i);
                }
                _ => {}
            }
        }
    }
    for i in left_out.into_iter().rev() {
        pieces[i].form = Form::Short;
        if !fits(&pieces) {
            pieces[i].form = Form::Out;
        }
    }
    let mut spans = vec![lead];
    for p in &mut pieces {
        spans.append(match p.form {
            Form::Full => &mut p.full,
            Form::Short => &mut p.short,
            Form::Out => continue,
        });
    }
    Line::from(spans)
}

/// The library's one steady-state verdict at the operating point: `period-1 (2 cyc)`,
/// `NOT SETTLED (~900 cycles to settle)`, `NOT PERIODIC`.
fn verdict_piece(v: &SteadyVerdict, s: &State) -> Piece<'static> {
    let th = &s.view.theme;
    let period = s.study.model.phasing.system_period_cycles().max(1);
    match (v.verdict, v.period_mesh_cycles) {
        (Verdict::Periodic, Some(c)) => Piece::new(
            vec![Span::styled(
                format!(" · period-{} ({c} cyc)", c / period),
                th.good(),
            )],
            vec![Span::styled(format!(" · period-{}", c / period), th.good())],
            Part::Verdict,
        ),
        (Verdict::Periodic, None) => {
            let p = vec![Span::styled(" · periodic", th.good())];
            Piece::new(p.clone(), p, Part::Verdict)
        }
        (Verdict::NotSettled, _) => Piece::new(
            vec![Span::styled(
                match v.suggested_transient_cycles {
                    Some(n) => format!(" · NOT SETTLED (settles in ~{n} cyc)"),
                    None => " · NOT SETTLED (needs a longer transient)".into(),
                },
                th.error(),
            )],
            vec![Span::styled(" · NOT SETTLED", th.error())],
            Part::Verdict,
        ),
        (Verdict::NotPeriodic, _) => Piece::new(
            vec![Span::styled(
                " · NOT PERIODIC (quasi-periodic/chaotic)",
                th.error(),
            )],
            vec![Span::styled(" · NOT PERIODIC", th.error())],
            Part::Verdict,
        ),
        (Verdict::Undetermined, _) => Piece::new(
            vec![Span::styled(
                " · UNDETERMINED (record too short to tell)",
                th.error(),
            )],
            vec![Span::styled(" · UNDETERMINED", th.error())],
            Part::Verdict,
        ),
        (Verdict::Diverged, _) => Piece::new(
            vec![Span::styled(" · DIVERGED (unbounded)", th.error())],
            vec![Span::styled(" · DIVERGED", th.error())],
            Part::Verdict,
        ),
    }
}

/// What the phase is worth at this Omega for the quantity `v` selects, once the sweep has a
/// pass: `best phi 0.2356: u1' -1.4 %` (short: `u1' -1.4 %`), or that it has no effect.
fn worth_piece(s: &State) -> Option<Piece<'static>> {
    let th = &s.view.theme;
    let r = s.results.sweep.result.as_ref()?;
    let j = s.view.quantity;
    let curves = sweep_curves(r);
    let c = curves.get(j)?;
    let w = c.worth;
    let name = stage::quantity(j);
    let cut = percent(w.reduction_percent);
    let each: Vec<String> = c.response_worths(j).into_iter().map(percent).collect();
    if each.len() > 1 {
        // the samples' spread is the jump between responses, not the phase's effect
        return Some(Piece::new(
            vec![
                Span::raw(" · "),
                Span::styled(name.clone(), th.stage(j)),
                Span::raw(format!(
                    " {} responses: -{} each (jump {cut})",
                    each.len(),
                    each.join(", -")
                )),
            ],
            vec![
                Span::raw(" · "),
                Span::styled(name, th.stage(j)),
                Span::raw(format!(" {} resp -{}", each.len(), each.join("/-"))),
            ],
            Part::Worth,
        ));
    }
    if c.worth.no_effect {
        return Some(Piece::new(
            vec![Span::raw(format!(" · {name} phase no effect (-{cut})"))],
            vec![Span::raw(format!(" · {name} no effect"))],
            Part::Worth,
        ));
    }
    let best = c
        .worth
        .optimal
        .iter()
        .min_by(|a, b| a.rms.total_cmp(&b.rms))
        .map_or(w.best_phase, |o| o.phase);
    Some(Piece::new(
        vec![
            Span::raw(format!(" · best phi {best:.4}: ")),
            Span::styled(name.clone(), th.stage(j)),
            Span::raw(format!(" -{cut}")),
        ],
        vec![
            Span::raw(" · "),
            Span::styled(name, th.stage(j)),
            Span::raw(format!(" -{cut}")),
        ],
        Part::Worth,
    ))
}

/// "no impact", "single-sided", "double-sided" (short enough for the status bar).
fn impact_word(i: Impact) -> &'static str {
    match i {
        Impact::None => "no impact",
        other => other.into(),
    }
}

/// "none", "single", "double": for a narrow status bar.
fn impact_short(i: Impact) -> &'static str {
    match i {
        Impact::None => "none",
        Impact::SingleSided => "single",
        Impact::DoubleSided => "double",
    }
}

/// Three decimals, or three significant digits below 0.01 (a tiny RMS is not `0.000`).
fn rms_text(x: f64) -> String {
    if x != 0.0 && x.abs() < 0.01 {
        format!("{x:.2e}")
    } else {
        format!("{x:.3}")
    }
}
