//! The status bar: what is computing and how far, engine speed, impact regime per stage, and
//! the last message or the key hints.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use crate::measure::{Impact, SteadyVerdict, Verdict, phase_worth};
use crate::tui::app::App;
use crate::tui::panes::rms::percent;

pub const KEY_HINTS: &str = "? help  q quit  p pause  e export  1/2/3 presets  ↑↓ select  ←→ adjust (H/L coarse)  Enter type  Tab pane  o optimal";
/// The hints where the full ones do not fit (80 columns); `?` lists every key.
pub const KEY_HINTS_SHORT: &str =
    "? help  q quit  e export  ↑↓ select  ←→ adjust  Enter type  Tab pane";

/// A piece of the first line, in its full form and the shorter one used when the line does not
/// fit (empty: left out); pieces go short in the order of `rank`, lowest first. Pieces stand in
/// the order of `keep`, highest first, and if the line is still too wide once all are short
/// they are left out in the order of `keep`, lowest first (never: `NEVER`).
struct Piece<'a> {
    full: Vec<Span<'a>>,
    short: Vec<Span<'a>>,
    rank: u8,
    keep: u8,
}

impl<'a> Piece<'a> {
    /// A piece kept as long as it goes short: `keep` = `rank`.
    fn new(full: Vec<Span<'a>>, short: Vec<Span<'a>>, rank: u8) -> Self {
        Piece {
            full,
            short,
            rank,
            keep: rank,
        }
    }

    fn fixed(spans: Vec<Span<'a>>, keep: u8) -> Self {
        Piece {
            keep,
            ..Piece::new(spans.clone(), spans, NEVER)
        }
    }

    fn keep(self, keep: u8) -> Self {
        Piece { keep, ..self }
    }
}

/// Which pieces go short first when the line is too wide: engine speed, then the map (left out
/// when done, a percentage while running), then the sweep's wording, then the simulation's
/// (left out when steady), then the orbit's verdict, then the phase's worth, then the impact
/// words. Still too wide, they are left out in the same order, the RMS after the orbit; what
/// matters most stands first: the steady-state verdict, the impact regime, the phase's worth.
const SPEED: u8 = 0;
const MAP: u8 = 1;
const SWEEP: u8 = 2;
const SIM: u8 = 3;
const ORBIT: u8 = 4;
const RMS: u8 = 5;
const WORTH: u8 = 6;
/// The verdict's long words go with the sweep's; its short form always stays.
const VERDICT: u8 = 2;
const IMPACT: u8 = 7;
const NEVER: u8 = u8::MAX;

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
                SWEEP,
            ),
            None => {
                let done = vec![Span::styled(" · sweep done", th.dim())];
                Piece::new(done.clone(), done, SWEEP)
            }
        }
    } else {
        let n = vec![Span::styled(
            format!(" · sweep {}/{}", sw.partial.len(), sw.points.max(1)),
            th.dim(),
        )];
        Piece::new(n.clone(), n, SWEEP)
    };
    // the phase sweep and the map find their steady states this way (key s)
    sweep.full.insert(
        0,
        Span::styled(format!(" · steady {}", app.settings.steady), th.dim()),
    );
    let map = if app.map.complete {
        Piece::new(vec![Span::styled(" · map done", th.dim())], Vec::new(), MAP)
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
            MAP,
        )
    };
    let mut pieces = vec![sweep, map];
    match &app.live {
        None => pieces.push(Piece::fixed(vec![Span::raw(" · sim starting")], SIM)),
        Some(l) if l.error.is_some() => pieces.push(Piece::new(
            vec![Span::styled(
                " · sim stopped (see Time response)",
                th.error(),
            )],
            vec![Span::styled(" · sim stopped", th.error())],
            SIM,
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
                SIM,
            ));
            pieces.push(Piece::new(
                vec![Span::styled(
                    format!(" · {:.0} cyc/s", l.cycles_per_second),
                    th.dim(),
                )],
                Vec::new(),
                SPEED,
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
                    IMPACT,
                ));
                let rms = vec![Span::raw(format!(
                    " · RMS {}/{}",
                    rms_text(s.rms[0]),
                    rms_text(s.rms[1])
                ))];
                pieces.push(Piece::fixed(rms, RMS));
                if let Some(v) = &app.verdict {
                    pieces.push(verdict_piece(v, app).keep(NEVER));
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
        ORBIT,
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

/// The first line: pieces in the order of `keep` (highest first), shortened in the order of
/// their rank until it fits in `width` columns, then left out in the order of `keep` (so no
/// word is cut at the edge unless the pieces never left out are too wide themselves).
fn fit<'a>(lead: Span<'a>, mut pieces: Vec<Piece<'a>>, width: usize) -> Line<'a> {
    pieces.sort_by_key(|p| std::cmp::Reverse(p.keep));
    let line_width = |p: &[Piece]| -> usize {
        lead.width()
            + p.iter()
                .flat_map(|x| &x.full)
                .map(Span::width)
                .sum::<usize>()
    };
    let mut order: Vec<usize> = (0..pieces.len())
        .filter(|&i| pieces[i].rank != NEVER)
        .collect();
    order.sort_by_key(|&i| pieces[i].rank);
    for i in order {
        if line_width(&pieces) <= width {
            break;
        }
        let p = &mut pieces[i];
        p.full = std::mem::take(&mut p.short);
    }
    let mut order: Vec<usize> = (0..pieces.len())
        .filter(|&i| pieces[i].keep != NEVER)
        .collect();
    order.sort_by_key(|&i| pieces[i].keep);
    for i in order {
        if line_width(&pieces) <= width {
            break;
        }
        pieces[i].full.clear();
    }
    let mut spans = vec![lead];
    spans.extend(pieces.into_iter().flat_map(|p| p.full));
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
            VERDICT,
        ),
        (Verdict::Periodic, None) => {
            let p = vec![Span::styled(" · periodic", th.good())];
            Piece::new(p.clone(), p, VERDICT)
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
            VERDICT,
        ),
        (Verdict::NotPeriodic, _) => Piece::new(
            vec![Span::styled(
                " · NOT PERIODIC (quasi-periodic/chaotic)",
                th.error(),
            )],
            vec![Span::styled(" · NOT PERIODIC", th.error())],
            VERDICT,
        ),
    }
}

/// What the phase is worth at this Omega for the quantity `v` selects, once the sweep has a
/// pass: `best phi 0.2356: u1' -1.4 %` (short: `u1' -1.4 %`), or that it has no effect.
fn worth_piece(app: &App) -> Option<Piece<'static>> {
    let th = &app.theme;
    let r = app.sweep.result.as_ref()?;
    let j = app.quantity;
    let (v, rms) = if j == 0 {
        (&r.verdict_u1, &r.rms_u1_dot)
    } else {
        (&r.verdict_u3, &r.rms_u3_dot)
    };
    let w = phase_worth(&r.phase, rms)?;
    let name = crate::tui::app::QUANTITY[j].to_string();
    let cut = percent(w.reduction_percent);
    if v.no_effect {
        return Some(Piece::new(
            vec![Span::raw(format!(" · {name} phase no effect (-{cut})"))],
            vec![Span::raw(format!(" · {name} no effect"))],
            WORTH,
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
        WORTH,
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
