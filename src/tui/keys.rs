//! Keys and mouse: what each press does to the app state. Presses only (not releases).

use ratatui::crossterm::event::{
    KeyCode, KeyEvent, KeyEventKind, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};
use ratatui::layout::{Position, Rect};

use crate::OperatingPoint;

use super::app::{App, MAP_OMEGA, PRESET_KEYS, Pane};

/// Every key, as listed in the help overlay and the docs: (keys, what they do).
pub const KEY_HELP: [(&str, &str); 26] = [
    (
        "Up/Down, k/j",
        "select a parameter (or scroll Theory when focused)",
    ),
    (
        "Left/Right, h/l",
        "adjust the selected parameter (fine step)",
    ),
    (
        "Shift+Left/Right, H/L",
        "adjust by a coarse step (x10; 5 teeth)",
    ),
    (
        "Enter",
        "type a value for the selected parameter (Enter applies, Esc cancels)",
    ),
    ("1 / 2 / 3", "load preset ratio1 / ratio2 / ratio3"),
    ("o", "jump to the next optimal phase of u1' (or u3') here"),
    ("v", "switch the quantity o and the map follow: u1' / u3'"),
    (
        "Tab / Shift+Tab",
        "focus the next / previous pane (the view in the compact layout)",
    ),
    (
        "[ / ]",
        "show fewer / more mesh cycles in the time response",
    ),
    ("+ / -", "show fewer / more cycles in the phasing diagram"),
    ("b", "branch of periodic orbits vs Omega in the map's place"),
    ("K", "mesh stiffness curves in the phasing diagram's place"),
    ("u", "also plot the displacements u1, u3"),
    ("s", "steady states of sweep and map: march/shoot/auto"),
    ("p", "pause / resume the live simulation"),
    ("r", "restart the live simulation from static equilibrium"),
    ("e", "export time series, spectrum and RMS curve to CSV"),
    ("?", "help on the focused pane (Left/Right: other pages)"),
    ("w", "the gear set's warnings (a help page)"),
    ("q, Esc, Ctrl+C", "quit (Esc first closes help or typing)"),
    ("mouse click", "focus a pane"),
    ("click RMS curve", "jump to that phase"),
    ("click map", "jump to that (Omega, phase)"),
    ("click a tab", "show that view (compact layout)"),
    ("mouse wheel", "adjust the selected parameter"),
    (
        "help: arrows",
        "Left/Right page, Up/Down scroll, other keys close",
    ),
];

/// Handle one key event.
pub fn on_key(app: &mut App, key: KeyEvent) {
    if key.kind == KeyEventKind::Release {
        return;
    }
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    if ctrl && matches!(key.code, KeyCode::Char('c')) {
        return app.request_quit();
    }
    if app.input.is_some() {
        match key.code {
            KeyCode::Enter => app.commit_input(),
            KeyCode::Esc => app.cancel_input(),
            KeyCode::Backspace => app.erase_char(),
            KeyCode::Char(c) if !ctrl => app.type_char(c),
            KeyCode::Up | KeyCode::Down | KeyCode::Tab | KeyCode::BackTab => {
                app.refuse_while_typing()
            }
            _ => {}
        }
        return;
    }
    if app.help {
        return help_key(app, key.code);
    }
    let shift = key.modifiers.contains(KeyModifiers::SHIFT);
    match key.code {
        KeyCode::Char('q') | KeyCode::Esc => app.request_quit(),
        KeyCode::Char('?') => app.open_help(),
        KeyCode::Char('w') => app.open_help_at(super::panes::help::Page::Warnings),
        KeyCode::Up | KeyCode::Char('k') if app.focus == Pane::Theory => app.scroll_theory(-1),
        KeyCode::Down | KeyCode::Char('j') if app.focus == Pane::Theory => app.scroll_theory(1),
        KeyCode::Up | KeyCode::Char('k') => app.select(-1),
        KeyCode::Down | KeyCode::Char('j') => app.select(1),
        KeyCode::Left | KeyCode::Char('h') => app.nudge(-1, shift),
        KeyCode::Right | KeyCode::Char('l') => app.nudge(1, shift),
        KeyCode::Char('H') => app.nudge(-1, true),
        KeyCode::Char('L') => app.nudge(1, true),
        KeyCode::Enter => app.start_input(),
        KeyCode::Char(c @ '1'..='3') => {
            let i = (c as u8 - b'1') as usize;
            app.load_preset(PRESET_KEYS[i]);
        }
        KeyCode::Char('o') => app.next_optimal(),
        KeyCode::Char('v') => app.toggle_quantity(),
        KeyCode::Char('+') | KeyCode::Char('=') => app.zoom_phasing(true),
        KeyCode::Char('-') => app.zoom_phasing(false),
        KeyCode::Tab => app.cycle_focus(1),
        KeyCode::BackTab => app.cycle_focus(-1),
        KeyCode::Char('[') => app.set_window(false),
        KeyCode::Char(']') => app.set_window(true),
        KeyCode::Char('b') => app.toggle_branch(),
        KeyCode::Char('K') => app.toggle_stiffness(),
        KeyCode::Char('u') => app.show_displacement = !app.show_displacement,
        KeyCode::Char('s') => app.cycle_steady(),
        KeyCode::Char('p') => app.toggle_pause(),
        KeyCode::Char('r') => app.reset(),
        KeyCode::Char('e') => app.request_export(),
        _ => {}
    }
}

/// Keys while the help is open: pages, scrolling, quit; anything else closes it.
fn help_key(app: &mut App, code: KeyCode) {
    let pages = super::panes::help::pages().len();
    match code {
        KeyCode::Char('q') => app.request_quit(),
        KeyCode::Right | KeyCode::Char('l') | KeyCode::Tab => {
            app.help_page = (app.help_page + 1) % pages;
            app.help_scroll = 0;
        }
        KeyCode::Left | KeyCode::Char('h') | KeyCode::BackTab => {
            app.help_page = (app.help_page + pages - 1) % pages;
            app.help_scroll = 0;
        }
        KeyCode::Down | KeyCode::Char('j') => app.help_scroll = app.help_scroll.saturating_add(1),
        KeyCode::Up | KeyCode::Char('k') => app.help_scroll = app.help_scroll.saturating_sub(1),
        _ => app.help = false,
    }
}

/// Handle one mouse event: clicks focus panes and pick points on the RMS curve and the map.
pub fn on_mouse(app: &mut App, m: MouseEvent) {
    if app.input.is_some() {
        // the edit box keeps its field: nothing else changes until Enter or Esc
        if matches!(
            m.kind,
            MouseEventKind::Down(_) | MouseEventKind::ScrollUp | MouseEventKind::ScrollDown
        ) {
            app.refuse_while_typing();
        }
        return;
    }
    match m.kind {
        MouseEventKind::ScrollUp => return app.nudge(1, false),
        MouseEventKind::ScrollDown => return app.nudge(-1, false),
        MouseEventKind::Down(MouseButton::Left) => {}
        _ => return,
    }
    if app.help {
        app.help = false;
        return;
    }
    let pos = Position::new(m.column, m.row);
    if let Some((pane, _)) = app.hits.tabs.iter().find(|(_, r)| r.contains(pos)) {
        let pane = *pane;
        return app.focus_pane(pane);
    }
    if let Some(r) = app.hits.rms_plot
        && r.contains(pos)
    {
        let (fx, _) = fraction(r, pos);
        let range = app.model.phasing.phase_range();
        app.focus_pane(Pane::Rms);
        return app.set_operating_point(OperatingPoint::new(app.op.omega, fx * range));
    }
    if let Some(r) = app.hits.map_plot
        && r.contains(pos)
    {
        let (fx, fy) = fraction(r, pos);
        let (lo, hi, _) = MAP_OMEGA;
        let omega = ((lo + fx * (hi - lo)) / 0.001).round() * 0.001;
        let range = app.model.phasing.phase_range();
        app.focus_pane(Pane::Map);
        return app.set_operating_point(OperatingPoint::new(omega, (1.0 - fy) * range));
    }
    if let Some((pane, _)) = app.hits.panes.iter().find(|(_, r)| r.contains(pos)) {
        let pane = *pane;
        app.focus_pane(pane);
    }
}

/// Position inside `r` as fractions of its width and height, cell centres.
fn fraction(r: Rect, pos: Position) -> (f64, f64) {
    let fx = (pos.x - r.x) as f64 + 0.5;
    let fy = (pos.y - r.y) as f64 + 0.5;
    (fx / r.width.max(1) as f64, fy / r.height.max(1) as f64)
}
