//! Drawing one frame from the app state, in the layout the terminal size allows.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use super::app::{App, HitAreas, Pane};
use super::layout::{COMPACT_MIN, FULL_MIN, Screen, screen};
use super::panes;

/// Draw the dashboard; records where things went for the mouse.
pub fn draw(f: &mut Frame, app: &mut App) {
    app.hits = HitAreas::default();
    match screen(f.area()) {
        Screen::TooSmall => return too_small(f, app),
        Screen::Full { panes, status } => {
            for (pane, area) in &panes {
                draw_pane(f, *pane, *area, app);
            }
            app.hits.panes = panes;
            panes::status::render(f, status, app);
        }
        Screen::Compact {
            panes,
            tabs,
            view,
            status,
        } => {
            for (pane, area) in &panes {
                draw_pane(f, *pane, *area, app);
            }
            draw_tabs(f, tabs, app);
            draw_pane(f, app.view, view, app);
            app.hits.panes = panes;
            app.hits.panes.push((app.view, view));
            panes::status::render(f, status, app);
        }
    }
    if app.help {
        panes::help::render(f, app);
    }
}

fn draw_pane(f: &mut Frame, pane: Pane, area: Rect, app: &mut App) {
    let focused = app.focus == pane;
    match pane {
        Pane::Params => panes::params::render(f, area, app, focused),
        Pane::Theory => {
            let hidden = panes::theory::render(f, area, app, focused);
            // a taller pane shows more: the scroll never stays past what is hidden
            app.hits.theory_hidden = hidden;
            app.theory_scroll = app.theory_scroll.min(hidden);
        }
        Pane::Time => panes::time::render(f, area, app, focused),
        Pane::Phasing if app.stiffness_shown => panes::stiffness::render(f, area, app, focused),
        Pane::Phasing => panes::phasing::render(f, area, app, focused),
        Pane::Spectrum => panes::spectrum::render(f, area, app, focused),
        Pane::Rms => panes::rms::render(f, area, app, focused),
        Pane::Map if app.branch_shown => panes::branch::render(f, area, app, focused),
        Pane::Map => panes::map::render(f, area, app, focused),
    }
}

/// Short tab names for the compact layout.
fn tab_name(p: Pane, app: &App) -> &'static str {
    match p {
        Pane::Map if app.branch_shown => "Branch",
        Pane::Phasing if app.stiffness_shown => "Stiffness",
        Pane::Time => "Time",
        Pane::Phasing => "Phasing",
        Pane::Spectrum => "Spectrum",
        Pane::Rms => "RMS/phase",
        Pane::Map => "Map",
        Pane::Params => "Parameters",
        Pane::Theory => "Theory",
    }
}

fn draw_tabs(f: &mut Frame, area: Rect, app: &mut App) {
    let th = app.theme;
    let mut x = area.x;
    let mut spans = Vec::new();
    // names padded where they all fit (the branch view's name is the longer one)
    let padded: usize = Pane::VIEWS
        .iter()
        .map(|p| tab_name(*p, app).chars().count() + 3)
        .sum();
    let pad = if padded <= area.width as usize {
        " "
    } else {
        ""
    };
    for p in Pane::VIEWS {
        let name = format!("{pad}{}{pad}", tab_name(p, app));
        let w = name.chars().count() as u16;
        if x + w > area.x + area.width {
            break;
        }
        app.hits.tabs.push((p, Rect::new(x, area.y, w, 1)));
        let style = if p == app.view {
            th.selected()
        } else {
            th.dim()
        };
        spans.push(Span::styled(name, style));
        x += w;
        if x < area.x + area.width {
            spans.push(Span::raw("│"));
            x += 1;
        }
    }
    f.render_widget(Paragraph::new(Line::from(spans)), area);
}

fn too_small(f: &mut Frame, app: &App) {
    let a = f.area();
    let text = format!(
        "terminal too small: {}x{}. Need at least {}x{} ({}x{} shows every pane). Press q to quit.",
        a.width, a.height, COMPACT_MIN.0, COMPACT_MIN.1, FULL_MIN.0, FULL_MIN.1
    );
    f.render_widget(
        Paragraph::new(text)
            .style(app.theme.error())
            .wrap(Wrap { trim: true }),
        a,
    );
}
