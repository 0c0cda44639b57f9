//! Drawing one frame from the state, in the layout the terminal size allows. [`draw`] reads
//! the state only and returns where things went, for the mouse.

use ratatui::Frame;
use ratatui::layout::{Position, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use super::keymap::{Spot, Target};
use super::layout::{COMPACT_MIN, FULL_MIN, Screen, screen};
use super::panes;
use super::state::State;
use super::view::Pane;

/// Where the last frame drew things (for the mouse).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HitAreas {
    pub panes: Vec<(Pane, Rect)>,
    pub tabs: Vec<(Pane, Rect)>,
    /// Plot areas: phi across the RMS curve; Omega across and phi up the map.
    pub rms_plot: Option<Rect>,
    pub map_plot: Option<Rect>,
}

impl HitAreas {
    /// What lies under `pos`, the most specific first: a tab, a plot, a pane.
    pub fn spot(&self, pos: Position) -> Option<Spot> {
        let hit = |r: &Rect| r.contains(pos);
        if let Some((pane, r)) = self.tabs.iter().find(|(_, r)| hit(r)) {
            return Some(Spot::new(Target::Tab, *pane, *r, pos));
        }
        if let Some(r) = self.rms_plot.filter(hit) {
            return Some(Spot::new(Target::RmsPlot, Pane::Rms, r, pos));
        }
        if let Some(r) = self.map_plot.filter(hit) {
            return Some(Spot::new(Target::MapPlot, Pane::Map, r, pos));
        }
        let (pane, r) = self.panes.iter().find(|(_, r)| hit(r))?;
        Some(Spot::new(Target::Pane, *pane, *r, pos))
    }
}

/// The layout of the state's terminal size.
pub fn layout(s: &State) -> Screen {
    let (w, h) = s.view.size;
    let area = Rect::new(0, 0, w, h);
    screen(area, panes::status::rows(s, w))
}

/// Whether the state's terminal shows the compact layout (one view under a tab bar).
pub fn compact(s: &State) -> bool {
    matches!(layout(s), Screen::Compact { .. })
}

/// Where `pane` is drawn now (`None`: not on screen).
pub fn pane_area(s: &State, pane: Pane) -> Option<Rect> {
    match layout(s) {
        Screen::TooSmall => None,
        Screen::Full { panes, .. } => panes.iter().find(|(p, _)| *p == pane).map(|(_, r)| *r),
        Screen::Compact { panes, view, .. } => panes
            .iter()
            .find(|(p, _)| *p == pane)
            .map(|(_, r)| *r)
            .or((s.view.tab == pane).then_some(view)),
    }
}

/// Draw the dashboard in the frame (of the state's size).
pub fn draw(f: &mut Frame, s: &State) -> HitAreas {
    let mut hits = HitAreas::default();
    let size = f.area();
    let status_rows = panes::status::rows(s, size.width);
    match screen(size, status_rows) {
        Screen::TooSmall => {
            too_small(f, s);
            return hits;
        }
        Screen::Full { panes, status } => {
            for (pane, area) in &panes {
                draw_pane(f, *pane, *area, s, &mut hits);
            }
            hits.panes = panes;
            panes::status::render(f, status, s);
        }
        Screen::Compact {
            panes,
            tabs,
            view,
            status,
        } => {
            for (pane, area) in &panes {
                draw_pane(f, *pane, *area, s, &mut hits);
            }
            hits.tabs = draw_tabs(f, tabs, s);
            draw_pane(f, s.view.tab, view, s, &mut hits);
            hits.panes = panes;
            hits.panes.push((s.view.tab, view));
            panes::status::render(f, status, s);
        }
    }
    if s.design.open {
        let panes = Rect {
            height: size.height.saturating_sub(status_rows),
            ..size
        };
        panes::design::render(f, panes, s);
    }
    if s.view.help.is_some() {
        panes::help::render(f, s);
    }
    hits
}

fn draw_pane(f: &mut Frame, pane: Pane, area: Rect, s: &State, hits: &mut HitAreas) {
    let focused = s.view.focus == pane;
    match pane {
        Pane::Params => panes::params::render(f, area, s, focused),
        Pane::Theory => panes::theory::render(f, area, s, focused),
        Pane::Time => panes::time::render(f, area, s, focused),
        Pane::Phasing if s.view.stiffness_shown => panes::stiffness::render(f, area, s, focused),
        Pane::Phasing if s.view.harmonics_shown => panes::harmonics::render(f, area, s, focused),
        Pane::Phasing if s.view.gears_shown => panes::gears::render(f, area, s, focused),
        Pane::Phasing => panes::phasing::render(f, area, s, focused),
        Pane::Spectrum => panes::spectrum::render(f, area, s, focused),
        Pane::Rms if s.stages() >= 3 => panes::torus::render(f, area, s, focused),
        Pane::Rms if s.stages() == 1 => no_phase(f, area, s, focused),
        Pane::Rms => hits.rms_plot = panes::rms::render(f, area, s, focused),
        Pane::Map if s.view.branch_shown => panes::branch::render(f, area, s, focused),
        Pane::Map => hits.map_plot = panes::map::render(f, area, s, focused),
    }
}

/// The RMS-vs-phase pane of a single pair: it has no shaft and so no phase.
fn no_phase(f: &mut Frame, area: Rect, s: &State, focused: bool) {
    let th = &s.view.theme;
    f.render_widget(panes::pane_block("No phase", focused, th), area);
    let text = "a single gear pair has no intermediate shaft, so no phase to choose: the RMS \
                over Omega is in the map and the status bar";
    f.render_widget(panes::note(text, th), panes::inner(area));
}

/// Short tab names for the compact layout.
pub fn tab_name(p: Pane, s: &State) -> &'static str {
    match p {
        Pane::Map if s.view.branch_shown => "Branch",
        Pane::Phasing if s.view.stiffness_shown => "Stiffness",
        Pane::Phasing if s.view.harmonics_shown => "Harmonics",
        Pane::Phasing if s.view.gears_shown => "Gears",
        Pane::Time => "Time",
        Pane::Phasing => "Phasing",
        Pane::Spectrum => "Spectrum",
        Pane::Rms if s.stages() >= 3 => "Phase map",
        Pane::Rms => "RMS/phase",
        Pane::Map => "Map",
        Pane::Params => "Parameters",
        Pane::Theory => "Theory",
    }
}

/// The tab bar; returns where each tab went.
fn draw_tabs(f: &mut Frame, area: Rect, s: &State) -> Vec<(Pane, Rect)> {
    let th = s.view.theme;
    let mut x = area.x;
    let mut spans = Vec::new();
    let mut tabs = Vec::new();
    // names padded where they all fit (the branch view's name is the longer one)
    let padded: usize = Pane::VIEWS
        .iter()
        .map(|p| tab_name(*p, s).chars().count() + 3)
        .sum();
    let pad = if padded <= area.width as usize {
        " "
    } else {
        ""
    };
    for p in Pane::VIEWS {
        let name = format!("{pad}{}{pad}", tab_name(p, s));
        let w = name.chars().count() as u16;
        if x + w > area.x + area.width {
            break;
        }
        tabs.push((p, Rect::new(x, area.y, w, 1)));
        let style = if p == s.view.tab {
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
    tabs
}

fn too_small(f: &mut Frame, s: &State) {
    let a = f.area();
    let text = format!(
        "terminal too small: {}x{}. Need at least {}x{} ({}x{} shows every pane). Press q to quit.",
        a.width, a.height, COMPACT_MIN.0, COMPACT_MIN.1, FULL_MIN.0, FULL_MIN.1
    );
    f.render_widget(
        Paragraph::new(text)
            .style(s.view.theme.error())
            .wrap(Wrap { trim: true }),
        a,
    );
}
