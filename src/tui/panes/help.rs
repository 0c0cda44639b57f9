//! The `?` help: one page per pane that says what it shows and the concept behind it, two
//! pages of keys, the gear set's warnings; Left/Right page through them, Up/Down scroll one
//! that does not fit. The popup is clamped to the frame; every page fits 80x24 unscrolled.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph};

use super::help_text;
use super::pane_block;
use crate::tui::app::{App, Pane};
use crate::tui::keys::KEY_HELP;

/// The help pages, in paging order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Page {
    /// Keys, first and second half.
    Keys(usize),
    Pane(Pane),
    Branch,
    Stiffness,
    Warnings,
    Status,
}

/// Keys on the first keys page.
const KEYS_FIRST_PAGE: usize = 13;

const PAGES: [Page; 13] = [
    Page::Keys(0),
    Page::Keys(1),
    Page::Pane(Pane::Params),
    Page::Pane(Pane::Theory),
    Page::Warnings,
    Page::Pane(Pane::Time),
    Page::Pane(Pane::Phasing),
    Page::Stiffness,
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
pub fn page_of(pane: Pane, branch_shown: bool, stiffness_shown: bool) -> usize {
    let page = match pane {
        Pane::Params => Page::Keys(0),
        Pane::Map if branch_shown => Page::Branch,
        Pane::Phasing if stiffness_shown => Page::Stiffness,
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
            Page::Keys(k) => format!("Keys ({}/2)", k + 1),
            Page::Pane(p) => p.title().to_string(),
            Page::Branch => "Branch view (key b)".into(),
            Page::Stiffness => "Stiffness view (key K)".into(),
            Page::Warnings => "Warnings of this gear set".into(),
            Page::Status => "Status bar".into(),
        }
    }
}

/// The text of `page` for `app`, unwrapped.
pub fn page_lines(page: Page, app: &App) -> Vec<Line<'static>> {
    let th = &app.theme;
    let text = |t: &[&'static str]| t.iter().map(|l| Line::from(*l)).collect::<Vec<_>>();
    match page {
        Page::Keys(k) => {
            let keys = if k == 0 {
                &KEY_HELP[..KEYS_FIRST_PAGE]
            } else {
                &KEY_HELP[KEYS_FIRST_PAGE..]
            };
            keys.iter()
                .map(|(k, what)| {
                    Line::from(vec![
                        Span::styled(format!(" {k:<22}"), th.marker()),
                        Span::raw(*what),
                    ])
                })
                .collect()
        }
        Page::Pane(Pane::Params) => text(help_text::PARAMS),
        Page::Pane(Pane::Theory) => text(help_text::THEORY),
        Page::Pane(Pane::Time) => text(help_text::TIME),
        Page::Pane(Pane::Phasing) => text(help_text::PHASING),
        Page::Pane(Pane::Spectrum) => text(help_text::SPECTRUM),
        Page::Pane(Pane::Rms) => text(help_text::RMS),
        Page::Pane(Pane::Map) => text(help_text::MAP),
        Page::Branch => text(help_text::BRANCH),
        Page::Stiffness => text(help_text::STIFFNESS),
        Page::Status => text(help_text::STATUS),
        Page::Warnings => warnings(app),
    }
}

/// The theory's geometry warnings, one paragraph each.
fn warnings(app: &App) -> Vec<Line<'static>> {
    let w = &app.theory.warnings;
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

/// `line` broken at spaces into rows at most `width` wide (a word longer than the row is cut).
fn wrap(line: &Line<'static>, width: usize) -> Vec<Line<'static>> {
    if line.width() <= width {
        return vec![line.clone()];
    }
    let style = line.spans.last().map(|s| s.style).unwrap_or_default();
    let text: String = line.spans.iter().map(|s| s.content.as_ref()).collect();
    let indent: String = text.chars().take_while(|c| *c == ' ').collect();
    let mut rows: Vec<String> = Vec::new();
    let mut row = String::new();
    for word in text.split_whitespace() {
        let wlen = row.chars().count() + 1 + word.chars().count();
        if !row.trim().is_empty() && wlen > width {
            rows.push(std::mem::take(&mut row));
        }
        if row.is_empty() {
            row.push_str(if rows.is_empty() { &indent } else { "  " });
        } else {
            row.push(' ');
        }
        row.push_str(word);
    }
    rows.push(row);
    rows.into_iter()
        .map(|r| {
            Line::from(Span::styled(
                r.chars().take(width).collect::<String>(),
                style,
            ))
        })
        .collect()
}

pub fn render(f: &mut Frame, app: &mut App) {
    let th = app.theme;
    let area = f.area();
    let n = PAGES.len();
    let index = app.help_page.min(n - 1);
    let page = PAGES[index];
    let w = 78.min(area.width);
    let inside = w.saturating_sub(2).max(1) as usize;
    let lines: Vec<Line> = page_lines(page, app)
        .iter()
        .flat_map(|l| wrap(l, inside))
        .collect();
    // the border and the footer around the page's rows
    let h = (lines.len() as u16 + 3).min(area.height);
    let rows = h.saturating_sub(3) as usize;
    let hidden = lines.len().saturating_sub(rows) as u16;
    app.help_scroll = app.help_scroll.min(hidden);
    let first = app.help_scroll as usize;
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
