//! Driving the dashboard's `App` in TestBackend tests: keys, the parameter rows and the screen
//! as text, and short solver windows (shared by the tests/tui*.rs files).

#![allow(dead_code)]

use gearphase::SolveSettings;
use gearphase::tui::App;
use gearphase::tui::keys::on_key;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

/// Short windows so the workers measure quickly.
pub fn quick() -> SolveSettings {
    SolveSettings {
        transient_cycles: 40,
        record_cycles: 8,
        samples_per_cycle: 64,
        steps_per_cycle: 128,
        ..SolveSettings::default()
    }
}

pub fn press(a: &mut App, code: KeyCode) {
    on_key(a, KeyEvent::new(code, KeyModifiers::NONE));
}

/// Select the parameter row with this label.
pub fn select(a: &mut App, label: &str) {
    for _ in 0..gearphase::tui::fields::FIELDS.len() {
        if a.field().label() == label {
            return;
        }
        press(a, KeyCode::Down);
    }
    panic!("no parameter {label}");
}

/// The whole screen drawn at `w` x `h`, one line per row.
pub fn screen(a: &mut App, w: u16, h: u16) -> String {
    let mut term = Terminal::new(TestBackend::new(w, h)).unwrap();
    term.draw(|f| gearphase::tui::ui::draw(f, a)).unwrap();
    let buf = term.backend().buffer().clone();
    (0..h)
        .map(|y| (0..w).map(|x| buf[(x, y)].symbol()).collect::<String>())
        .collect::<Vec<_>>()
        .join("\n")
}
