//! The dashboard's stiffness view (key `K`) and stiffness field on ratatui's `TestBackend`:
//! the view draws both stages' mesh curves with the method named, in the phasing diagram's
//! place, and cycling the method changes the model the dashboard shows.
#![cfg(feature = "tui")]

mod tui_support;
use tui_support::{press, screen, select};

use gearphase::params::GearTrainParams;
use gearphase::stiffness::StiffnessMethod;
use gearphase::tui::App;
use gearphase::tui::app::Pane;
use gearphase::tui::theme::{ColorMode, Theme};
use gearphase::{Model, OperatingPoint, SolveSettings};
use ratatui::crossterm::event::KeyCode;

fn app(preset: &str) -> App {
    let mut a = App::new(
        GearTrainParams::preset(preset).unwrap(),
        OperatingPoint::new(0.8, 0.0),
        SolveSettings::default(),
    )
    .unwrap();
    a.theme = Theme::new(ColorMode::Mono);
    a.take_requests();
    a
}

#[test]
fn key_k_swaps_the_phasing_diagram_for_the_stiffness_view_and_back() {
    let mut a = app("ratio1");
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("Phasing diagram"), "{s}");
    press(&mut a, KeyCode::Char('K'));
    assert_eq!(a.focus, Pane::Phasing);
    for (w, h) in [(120, 40), (80, 24)] {
        let s = screen(&mut a, w, h);
        assert!(!s.contains("Phasing diagram"), "{s}");
        assert!(s.contains("iso6336"), "method named at {w}x{h}:\n{s}");
        assert!(s.contains("[N/m]"), "units at {w}x{h}:\n{s}");
        assert!(s.contains("curve k(s)"), "legend at {w}x{h}:\n{s}");
        // both stages' axes, with the curve (braille) and the wave (dots) drawn without colour
        assert!(s.contains("I ") && s.contains("II"), "{s}");
        assert!(s.contains('•'), "{s}");
        assert!(
            s.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)),
            "{s}"
        );
    }
    // the compact layout's tab is named after the view
    assert!(screen(&mut a, 80, 24).contains("Stiffness"));
    press(&mut a, KeyCode::Char('K'));
    assert!(screen(&mut a, 120, 40).contains("Phasing diagram"));
}

#[test]
fn the_stiffness_view_draws_the_levels_of_the_wave_in_n_per_m() {
    let mut a = app("ratio1");
    press(&mut a, KeyCode::Char('K'));
    let s = screen(&mut a, 120, 40);
    // iso6336: the curve is the wave, levels k_t and 2 k_t; the axis spans them padded by 5 %
    let k_t = a.theory.k_t[0];
    let (lo, hi) = (k_t - 0.05 * k_t, 2.0 * k_t + 0.05 * k_t);
    for label in [format!("{lo:.2e}"), format!("{hi:.2e}")] {
        assert!(s.contains(&label), "{label} missing:\n{s}");
    }
}

#[test]
fn the_stiffness_field_cycles_the_methods_and_the_model_follows() {
    let mut a = app("ratio1");
    press(&mut a, KeyCode::Char('K'));
    select(&mut a, "stiffness");
    let mut seen = Vec::new();
    for _ in 0..StiffnessMethod::ALL.len() {
        press(&mut a, KeyCode::Right);
        let method = a.params.stiffness;
        seen.push(method);
        // the theory's k_t is the library's single-pair mean of the new method
        let model = Model::new(&a.params).unwrap();
        for j in 0..2 {
            let want = method.single_pair_stiffness(&model.pair_spec(j));
            assert_eq!(a.theory.k_t[j], want, "{method} stage {j}");
        }
        assert_eq!(a.theory.stiffness_method, method.to_string());
        let s = screen(&mut a, 120, 40);
        assert!(s.contains(&method.to_string()), "{method}:\n{s}");
    }
    seen.sort_by_key(|m| m.to_string());
    let mut all = StiffnessMethod::ALL.to_vec();
    all.sort_by_key(|m| m.to_string());
    assert_eq!(seen, all, "every method once");
    assert_eq!(
        a.params.stiffness,
        StiffnessMethod::Iso6336,
        "back to the first"
    );
}

#[test]
fn the_help_on_the_stiffness_view_explains_it() {
    let mut a = app("ratio1");
    press(&mut a, KeyCode::Char('K'));
    press(&mut a, KeyCode::Char('?'));
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("Stiffness view (key K)"), "{s}");
    assert!(s.contains("rectangular wave"), "{s}");
}
