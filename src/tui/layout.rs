//! Where the panes go: all seven at 110x36 and above, a compact layout (parameters, theory
//! and one view chosen by tabs) down to 60x18, and a clear message below that. The status
//! area at the bottom grows to hold a long message whole.

use ratatui::layout::{Constraint, Layout, Rect};

use super::view::Pane;

/// Smallest size that shows every pane at once.
pub const FULL_MIN: (u16, u16) = (110, 36);
/// Smallest size that shows anything but the "too small" message.
pub const COMPACT_MIN: (u16, u16) = (60, 18);
/// Rows of the Parameters pane that show every row of a two-stage train and Omega's line in
/// physical units, with its border (a train of three or four stages scrolls).
pub const PARAMS_HEIGHT: u16 = 19;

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

/// The layout of `area` with a status area of `status_rows` rows.
pub fn screen(area: Rect, status_rows: u16) -> Screen {
    if area.width < COMPACT_MIN.0 || area.height < COMPACT_MIN.1 {
        return Screen::TooSmall;
    }
    let [body, status] =
        Layout::vertical([Constraint::Min(1), Constraint::Length(status_rows)]).areas(area);
    if area.width >= FULL_MIN.0 && area.height >= FULL_MIN.1 {
        // the top row as tall as the Parameters pane needs while the charts below keep 19
        let top = body.height.saturating_sub(19).clamp(15, PARAMS_HEIGHT);
        let [top, middle, bottom] = Layout::vertical([
            Constraint::Length(top),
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
    // the Theory pane keeps 6 rows; the Parameters pane scrolls to its selected row
    let params = PARAMS_HEIGHT.min(left.height.saturating_sub(8));
    let [params, theory] =
        Layout::vertical([Constraint::Length(params), Constraint::Fill(1)]).areas(left);
    let [tabs, view] = Layout::vertical([Constraint::Length(1), Constraint::Fill(1)]).areas(right);
    Screen::Compact {
        panes: vec![(Pane::Params, params), (Pane::Theory, theory)],
        tabs,
        view,
        status,
    }
}
