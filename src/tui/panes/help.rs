//! The `?` help: pages of keys written from the keymap, one page per pane that says what it
//! shows and the concept behind it, the gear set's warnings; Left/Right page through them,
//! Up/Down scroll one that does not fit. The popup is clamped to the frame; every page fits
//! 80x24 unscrolled.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph};

use super::help_text;
use super::pane_block;
use crate::tui::keymap::{Mode, rows};
use crate::tui::state::State;
use crate::tui::text::wrap;
use crate::tui::theme::Theme;
use crate::tui::view::{Pane, View};

/// The help pages, in paging order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Page {
    /// Keys, part `k` of [`KEY_PAGES`].
    Keys(usize),
    Pane(Pane),
    Branch,
    Stiffness,
    Harmonics,
    Gears,
    Warnings,
    Status,
}

/// Width of the popup at most, and of its text inside the border.
const POPUP_WIDTH: u16 = 78;
const TEXT_WIDTH: usize = POPUP_WIDTH as usize - 2;
/// Rows of text a page may take to fit 80x24 with its border and footer.
const PAGE_ROWS: usize = 21;
/// Columns of the keys before what they do.
const KEYS_WIDTH: usize = 23;
/// The key pages the keymap fills.
pub const KEY_PAGES: usize = 3;

const PAGES: [Page; 16] = [
    Page::Keys(0),
    Page::Keys(1),
    Page::Keys(2),
    Page::Pane(Pane::Params),
    Page::Pane(Pane::Theory),
    Page::Warnings,
    Page::Pane(Pane::Time),
    Page::Pane(Pane::Phasing),
    Page::Stiffness,
    Page::Harmonics,
    Page::Gears,
    Page::Pane(Pane::Spectrum),
    Page::Pane(Pane::Rms),
    Page::Pane(Pane::Map),
    Page::Branch,
    Page::Status,
];

pub fn pages() -> &'static [Page] {
    &PAGES
}

/// The page `?` opens on a focused pane (the keys from the Parameters pane, where one starts).
pub fn page_of(pane: Pane, view: &View) -> usize {
    let page = match pane {
        Pane::Params => Page::Keys(0),
        Pane::Map if view.branch_shown => Page::Branch,
        Pane::Phasing if view.stiffness_shown => Page::Stiffness,
        Pane::Phasing if view.harmonics_shown => Page::Harmonics,
        Pane::Phasing if view.gears_shown => Page::Gears,
        p => Page::Pane(p),
    };
    index_of(page)
}

pub fn index_of(page: Page) -> usize {
    PAGES.iter().position(|p| *p == page).unwrap_or(0)
}

impl Page {
    pub fn title(self) -> String {
        match self {
            Page::Keys(k) => format!("Keys ({}/{KEY_PAGES})", k + 1),
            Page::Pane(p) => p.title().to_string(),
            Page::Branch => "Branch view (key b)".into(),
            Page::Stiffness => "Stiffness view (key K)".into(),
            Page::Harmonics => "Harmonics view (key f): why one phase is quieter".into(),
            Page::Gears => "Gears view (key g)".into(),
            Page::Warnings => "Warnings of this gear set".into(),
            Page::Status => "Status bar".into(),
        }
    }
}

/// Every row of the keymap as a help line, under the heading of the first mode it works in.
pub fn key_lines(th: &Theme) -> Vec<Line<'static>> {
    let mut lines = Vec::new();
    for mode in [
        Mode::Normal,
        Mode::Editing,
        Mode::Help,
        Mode::Question,
        Mode::Design,
    ] {
        let mut own = rows(mode).filter(|r| r.modes[0] == mode).peekable();
        if own.peek().is_some() && !mode.heading().is_empty() {
            lines.push(Line::from(Span::styled(mode.heading(), th.dim())));
        }
        for row in own {
            lines.push(Line::from(vec![
                Span::styled(
                    format!(" {:<w$}", row.keys, w = KEYS_WIDTH - 1),
                    th.marker(),
                ),
                Span::raw(row.what),
            ]));
        }
    }
    lines
}

/// The key lines of key page `k`: the lines split into pages of at most [`PAGE_ROWS`] rows as
/// wrapped, a mode's heading kept with its first key (the last page holds the rest).
fn key_page(k: usize, th: &Theme) -> Vec<Line<'static>> {
    let mut pages: Vec<Vec<Line<'static>>> = vec![Vec::new()];
    let mut used = 0;
    for line in key_lines(th) {
        let rows = wrap_line(&line, TEXT_WIDTH).len();
        // a heading is one span; a key line is the keys and what they do
        let heading = usize::from(line.spans.len() == 1);
        if used + rows + heading > PAGE_ROWS && pages.len() < KEY_PAGES {
            pages.push(Vec::new());
            used = 0;
        }
        used += rows;
        pages.last_mut().expect("one page at least").push(line);
    }
    pages.into_iter().nth(k).unwrap_or_default()
}

/// The text of `page` for the state, unwrapped.
pub fn page_lines(page: Page, s: &State) -> Vec<Line<'static>> {
    let th = &s.view.theme;
    let text = |t: Vec<String>| t.into_iter().map(Line::from).collect::<Vec<_>>();
    match page {
        Page::Keys(k) => key_page(k, th),
        Page::Pane(Pane::Params) => text(help_text::params()),
        Page::Pane(Pane::Theory) => text(help_text::THEORY.iter().map(|l| l.to_string()).collect()),
        Page::Pane(Pane::Time) => text(help_text::time()),
        Page::Pane(Pane::Phasing) => text(help_text::phasing()),
        Page::Pane(Pane::Spectrum) => text(help_text::spectrum()),
        Page::Pane(Pane::Rms) => text(help_text::rms()),
        Page::Pane(Pane::Map) => text(help_text::map()),
        Page::Branch => text(help_text::branch()),
        Page::Stiffness => text(help_text::stiffness()),
        Page::Harmonics => text(help_text::harmonics()),
        Page::Gears => text(help_text::gears()),
        Page::Status => text(help_text::status()),
        Page::Warnings => warnings(s),
    }
}

/// The theory's geometry warnings, one paragraph each.
fn warnings(s: &State) -> Vec<Line<'static>> {
    let w = &s.study.theory.warnings;
    if w.is_empty() {
        return vec![Line::from(
            "No warnings: the geometry checks all pass for this set.",
        )];
    }
    let mut lines = vec![Line::from(format!(
        "{} warnings (also printed by `gearphase theory`):",
        w.len()
    ))];
    for warning in w {
        lines.push(Line::from(format!(
            "- {}",
            crate::tui::hints::warning_text(warning)
        )));
    }
    lines
}

/// `line` broken at spaces into rows at most `width` wide: a key line's description under
/// its column, prose continued two columns in.
fn wrap_line(line: &Line<'static>, width: usize) -> Vec<Line<'static>> {
    if line.width() <= width {
        return vec![line.clone()];
    }
    if let [keys, what] = &line.spans[..]
        && keys.width() == KEYS_WIDTH
    {
        let rows = wrap(&what.content, width.saturating_sub(KEYS_WIDTH), 0);
        return rows
            .into_iter()
            .enumerate()
            .map(|(i, r)| {
                let lead = if i == 0 {
                    keys.clone()
                } else {
                    Span::raw(" ".repeat(KEYS_WIDTH))
                };
                Line::from(vec![lead, Span::styled(r, what.style)])
            })
            .collect();
    }
    let style = line.spans.last().map(|s| s.style).unwrap_or_default();
    let text: String = line.spans.iter().map(|s| s.content.as_ref()).collect();
    let lead = text.chars().take_while(|c| *c == ' ').count();
    wrap(text.trim_start(), width.saturating_sub(lead), 2)
        .into_iter()
        .map(|r| Line::from(Span::styled(format!("{}{r}", " ".repeat(lead)), style)))
        .collect()
}

/// The open page's rows as the popup at the state's size shows them, and how many it hides.
fn shown_rows(s: &State) -> (Vec<Line<'static>>, usize) {
    let (w, h) = s.view.size;
    let page = PAGES[s.view.help.map_or(0, |h| h.page).min(PAGES.len() - 1)];
    let inside = POPUP_WIDTH.min(w).saturating_sub(2).max(1) as usize;
    let lines: Vec<Line> = page_lines(page, s)
        .iter()
        .flat_map(|l| wrap_line(l, inside))
        .collect();
    // the border and the footer around the page's rows
    let rows = (lines.len() as u16 + 3).min(h).saturating_sub(3) as usize;
    let hidden = lines.len().saturating_sub(rows);
    (lines, hidden)
}

/// Rows of the open page that do not fit (the largest scroll).
pub fn hidden_rows(s: &State) -> u16 {
    shown_rows(s).1 as u16
}

pub fn render(f: &mut Frame, s: &State) {
    let th = s.view.theme;
    let area = f.area();
    let n = PAGES.len();
    let help = s.view.help.unwrap_or_default();
    let index = help.page.min(n - 1);
    let page = PAGES[index];
    let (lines, hidden) = shown_rows(s);
    let w = POPUP_WIDTH.min(area.width);
    let h = (lines.len() as u16 + 3).min(area.height);
    let rows = h.saturating_sub(3) as usize;
    let first = (help.scroll as usize).min(hidden);
    let mut shown: Vec<Line> = lines.into_iter().skip(first).take(rows).collect();
    let more = if hidden > 0 {
        format!(" · Up/Down {}/{}", first + 1, hidden + 1)
    } else {
        String::new()
    };
    shown.push(Line::from(Span::styled(
        format!(
            " Left/Right: page {}/{n}{more} · any other key closes",
            index + 1
        ),
        th.dim(),
    )));
    let popup = Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    };
    f.render_widget(Clear, popup);
    f.render_widget(
        Paragraph::new(shown).block(pane_block(format!("Help: {}", page.title()), true, &th)),
        popup,
    );
}
