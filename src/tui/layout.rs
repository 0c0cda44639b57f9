//! Where the panes go: all seven at 110x36 and above, a compact layout (parameters, theory
//! and one view chosen by tabs) down to 60x18, and a clear message below that.

use ratatui::layout::{Constraint, Layout, Rect};

use super::app::Pane;

/// Smallest size that shows every pane at once.
pub const FULL_MIN: (u16, u16) = (110, 36);
/// Smallest size that shows anything but the "too small" message.
pub const COMPACT_MIN: (u16, u16) = (60, 18);

/// The areas of one frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Screen {
    /// Every pane.
    Full {
        panes: Vec<(Pane, Rect)>,
        status: Rect,
    },
    /// Parameters and theory beside one view with a tab bar.
    Compact {
        panes: Vec<(Pane, Rect)>,
        tabs: Rect,
        view: Rect,
        status: Rect,
    },
    TooSmall,
}

pub fn screen(area: Rect) -> Screen {
    if area.width < COMPACT_MIN.0 || area.height < COMPACT_MIN.1 {
        return Screen::TooSmall;
    }
    let [body, status] = Layout::vertical([Constraint::Min(1), Constraint::Length(2)]).areas(area);
    if area.width >= FULL_MIN.0 && area.height >= FULL_MIN.1 {
        let [top, middle, bottom] = Layout::vertical([
            Constraint::Length(15),
            Constraint::Fill(1),
            Constraint::Fill(1),
        ])
        .areas(body);
        let [params, theory, phasing] = Layout::horizontal([
            Constraint::Length(31),
            Constraint::Length(39),
            Constraint::Fill(1),
        ])
        .areas(top);
        let [time, spectrum] =
            Layout::horizontal([Constraint::Fill(1), Constraint::Fill(1)]).areas(middle);
        let [rms, map] =
            Layout::horizontal([Constraint::Fill(1), Constraint::Fill(1)]).areas(bottom);
        return Screen::Full {
            panes: vec![
                (Pane::Params, params),
                (Pane::Theory, theory),
                (Pane::Phasing, phasing),
                (Pane::Time, time),
                (Pane::Spectrum, spectrum),
                (Pane::Rms, rms),
                (Pane::Map, map),
            ],
            status,
        };
    }
    let [left, right] =
        Layout::horizontal([Constraint::Length(34), Constraint::Fill(1)]).areas(body);
    let [params, theory] = Layout::vertical([
        // 11 rows, Omega's line in physical units and the border: messages also go to the
        // status bar
        Constraint::Length(14.min(left.height.saturating_sub(3))),
        Constraint::Fill(1),
    ])
    .areas(left);
    let [tabs, view] = Layout::vertical([Constraint::Length(1), Constraint::Fill(1)]).areas(right);
    Screen::Compact {
        panes: vec![(Pane::Params, params), (Pane::Theory, theory)],
        tabs,
        view,
        status,
    }
}
