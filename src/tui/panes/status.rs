//! The status bar: what is computing and how far, engine speed, impact regime per stage, and
//! the last message or the key hints.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

use crate::tui::app::App;

pub const KEY_HINTS: &str = "? help  q quit  p pause  e export  1/2/3 presets  ↑↓ select  ←→ adjust (H/L coarse)  Enter type  Tab pane  o optimal";

pub fn render(f: &mut Frame, area: Rect, app: &App) {
    let th = &app.theme;
    let mut spans: Vec<Span> = Vec::new();
    if app.paused {
        spans.push(Span::styled(" PAUSED", th.error()));
    } else {
        spans.push(Span::styled(" live", th.good()));
    }
    let sw = &app.sweep;
    let sweep = if sw.complete {
        match app.sweep_took {
            Some(t) => format!(" · sweep done {:.1}s", t.as_secs_f64()),
            None => " · sweep done".to_string(),
        }
    } else {
        format!(" · sweep {}/{}", sw.partial.len(), sw.points.max(1))
    };
    spans.push(Span::styled(sweep, th.dim()));
    let map = if app.map.complete {
        " · map done".to_string()
    } else {
        format!(" · map {}/{}", app.map.done, app.map.cells.len())
    };
    spans.push(Span::styled(map, th.dim()));
    match &app.live {
        None => spans.push(Span::raw(" · sim starting")),
        Some(l) if l.error.is_some() => spans.push(Span::styled(
            " · sim stopped (see Time response)",
            th.error(),
        )),
        Some(l) => {
            let what = if l.cycles < l.transient as f64 {
                format!(" · sim transient {:.0}/{}", l.cycles, l.transient)
            } else if l.measured.is_none() {
                format!(
                    " sim: recording {:.0}/{}",
                    l.cycles - l.transient as f64,
                    l.record
                )
            } else {
                " · sim steady".to_string()
            };
            spans.push(Span::raw(what));
            spans.push(Span::styled(
                format!(" · {:.0} cyc/s", l.cycles_per_second),
                th.dim(),
            ));
            if let Some(m) = &l.measured {
                let s = &m.state;
                spans.push(Span::raw(" · impact "));
                spans.push(Span::styled("I ", th.stage1()));
                spans.push(Span::raw(impact_word(s.impact[0])));
                spans.push(Span::styled(" II ", th.stage2()));
                spans.push(Span::raw(impact_word(s.impact[1])));
                spans.push(Span::raw(format!(" · RMS {:.3}/{:.3}", s.rms[0], s.rms[1])));
                if !s.periodic {
                    spans.push(Span::styled(" NOT periodic", th.error()));
                }
            }
        }
    }
    let second = match &app.message {
        Some(m) if m.error => Line::from(Span::styled(format!(" refused: {}", m.text), th.error())),
        Some(m) => Line::from(Span::styled(format!(" {}", m.text), th.good())),
        None => Line::from(Span::styled(format!(" {KEY_HINTS}"), th.dim())),
    };
    f.render_widget(Paragraph::new(vec![Line::from(spans), second]), area);
}

/// "no impact", "single-sided", "double-sided" (short enough for the status bar).
fn impact_word(i: crate::measure::Impact) -> &'static str {
    match i {
        crate::measure::Impact::None => "no impact",
        other => other.name(),
    }
}
