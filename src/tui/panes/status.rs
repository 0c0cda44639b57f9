//! The status bar: what is computing and how far, engine speed, impact regime per stage, and
//! the last message or the key hints.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use crate::measure::{Impact, SteadyVerdict, Verdict};
use crate::tui::app::App;
use crate::tui::panes::rms::percent;

pub const KEY_HINTS: &str = "? help  q quit  p pause  e export  1/2/3 presets  ↑↓ select  ←→ adjust (H/L coarse)  Enter type  Tab pane  o optimal";
/// The hints where the full ones do not fit (80 columns); `?` lists every key.
pub const KEY_HINTS_SHORT: &str =
    "? help  q quit  e export  ↑↓ select  ←→ adjust  Enter type  Tab pane";

/// The parts of the first line, in the order they stand: what matters most first (the
/// steady-state verdict, the impact regime, the phase's worth).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Part {
    Verdict,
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
/// percentage while running), the sweep's words, the simulation's (left out when steady),
/// the orbit, the phase's worth, the impact words. Then parts are left out in the same order,
/// the RMS after the orbit; the steady-state verdict keeps its long words (a record that has
/// not settled says how to fix it) until the orbit and everything less important is out, and
/// is never left out itself.
const FIT: [Step; 16] = {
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

pub fn render(f: &mut Frame, area: Rect, app: &App) {
    let th = &app.theme;
    let lead = if app.paused {
        Span::styled(" PAUSED", th.error())
    } else {
        Span::styled(" live", th.good())
    };
    let sw = &app.sweep;
    let mut sweep = if sw.complete {
        match app.sweep_took {
            Some(t) => Piece::new(
                vec![Span::styled(
                    format!(" · sweep done {:.1}s", t.as_secs_f64()),
                    th.dim(),
                )],
                // the time goes before the word: "sweep 0.1s" would read as a sweep running
                vec![Span::styled(" · sweep done", th.dim())],
                Part::Sweep,
            ),
            None => {
                let done = vec![Span::styled(" · sweep done", th.dim())];
                Piece::new(done.clone(), done, Part::Sweep)
            }
        }
    } else {
        let n = vec![Span::styled(
            format!(" · sweep {}/{}", sw.partial.len(), sw.points.max(1)),
            th.dim(),
        )];
        Piece::new(n.clone(), n, Part::Sweep)
    };
    // the phase sweep and the map find their steady states this way (key s)
    sweep.full.insert(
        0,
        Span::styled(format!(" · steady {}", app.settings.steady), th.dim()),
    );
    let map = if app.map.complete {
        Piece::new(
            vec![Span::styled(" · map done", th.dim())],
            Vec::new(),
            Part::Map,
        )
    } else {
        let n = app.map.cells.len().max(1);
        Piece::new(
            vec![Span::styled(
                format!(" · map {}/{}", app.map.done, app.map.cells.len()),
                th.dim(),
            )],
            vec![Span::styled(
                format!(" · map {}%", 100 * app.map.done / n),
                th.dim(),
            )],
            Part::Map,
        )
    };
    let mut pieces = vec![sweep, map];
    match &app.live {
        None => pieces.push(Piece::fixed(vec![Span::raw(" · sim starting")], Part::Sim)),
        Some(l) if l.error.is_some() => pieces.push(Piece::new(
            vec![Span::styled(
                " · sim stopped (see Time response)",
                th.error(),
            )],
            vec![Span::styled(" · sim stopped", th.error())],
            Part::Sim,
        )),
        Some(l) => {
            let (full, short) = if l.cycles < l.transient as f64 {
                let n = format!("{:.0}/{}", l.cycles, l.transient);
                (format!(" · sim transient {n}"), format!(" · transient {n}"))
            } else if l.measured.is_none() {
                let n = format!("{:.0}/{}", l.cycles - l.transient as f64, l.record);
                (format!(" · sim recording {n}"), format!(" · recording {n}"))
            } else {
                // (short: the RMS that follows says so)
                (" · sim steady".to_string(), String::new())
            };
            pieces.push(Piece::new(
                vec![Span::raw(full)],
                vec![Span::raw(short)],
                Part::Sim,
            ));
            pieces.push(Piece::new(
                vec![Span::styled(
                    format!(" · {:.0} cyc/s", l.cycles_per_second),
                    th.dim(),
                )],
                Vec::new(),
                Part::Speed,
            ));
            if let Some(m) = &l.measured {
                let s = &m.state;
                let stages = |word: fn(Impact) -> &'static str| {
                    vec![
                        Span::raw(" · impact "),
                        Span::styled("I ", th.stage1()),
                        Span::raw(word(s.impact[0])),
                        Span::styled(" II ", th.stage2()),
                        Span::raw(word(s.impact[1])),
                    ]
                };
                pieces.push(Piece::new(
                    stages(impact_word),
                    stages(impact_short),
                    Part::Impact,
                ));
                let rms = vec![Span::raw(format!(
                    " · RMS {}/{}",
                    rms_text(s.rms[0]),
                    rms_text(s.rms[1])
                ))];
                pieces.push(Piece::fixed(rms, Part::Rms));
                if let Some(v) = &app.verdict {
                    pieces.push(verdict_piece(v, app));
                }
            }
        }
    }
    if let Some(p) = worth_piece(app) {
        pieces.push(p);
    }
    let (full, short) = app.response().text();
    pieces.push(Piece::new(
        vec![Span::raw(format!(" · {full}"))],
        vec![Span::raw(format!(" · {short}"))],
        Part::Orbit,
    ));
    let first = fit(lead, pieces, area.width as usize);
    let hints = if KEY_HINTS.chars().count() < area.width as usize {
        KEY_HINTS
    } else {
        KEY_HINTS_SHORT
    };
    let second = match &app.message {
        Some(m) if m.error => Line::from(Span::styled(format!(" refused: {}", m.text), th.error())),
        Some(m) => Line::from(Span::styled(format!(" {}", m.text), th.good())),
        None => Line::from(Span::styled(format!(" {hints}"), th.dim())),
    };
    f.render_widget(Paragraph::new(vec![first, second]), area);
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

/// The library's one steady-state verdict on the live record: `periodic, period-1 (2 cyc)`,
/// `NOT SETTLED: raise --transient-cycles to ~900`, `NOT PERIODIC`.
fn verdict_piece(v: &SteadyVerdict, app: &App) -> Piece<'static> {
    let th = &app.theme;
    let period = app.model.phasing.system_period_cycles().max(1);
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
                    Some(n) => format!(" · NOT SETTLED: raise --transient-cycles to ~{n}"),
                    None => " · NOT SETTLED: raise --transient-cycles".into(),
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
    }
}

/// What the phase is worth at this Omega for the quantity `v` selects, once the sweep has a
/// pass: `best phi 0.2356: u1' -1.4 %` (short: `u1' -1.4 %`), or that it has no effect.
fn worth_piece(app: &App) -> Option<Piece<'static>> {
    let th = &app.theme;
    let r = app.sweep.result.as_ref()?;
    let j = app.quantity;
    let w = &r.worth[crate::stage::Stage::at(j)];
    if r.phase.is_empty() {
        return None;
    }
    let v = w;
    let name = crate::tui::app::QUANTITY[j].to_string();
    let cut = percent(w.reduction_percent);
    if v.no_effect {
        return Some(Piece::new(
            vec![Span::raw(format!(" · {name} phase no effect (-{cut})"))],
            vec![Span::raw(format!(" · {name} no effect"))],
            Part::Worth,
        ));
    }
    let best = v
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
