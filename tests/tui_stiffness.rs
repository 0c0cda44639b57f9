//! The dashboard's stiffness view (key `K`) and stiffness field on ratatui's `TestBackend`:
//! the view draws both stages' mesh curves with the method named, in the phasing diagram's
//! place, cycling the method changes the model the dashboard shows, and the view's samples
//! are taken once and again only when the model, the phase or the window changes.
#![cfg(feature = "tui")]

mod tui_support;
use tui_support::{press, screen, select};

use gearphase::params::GearTrainParams;
use gearphase::stiffness::StiffnessMethod;
use gearphase::tui::App;
use gearphase::tui::app::Pane;
use gearphase::tui::keys::on_key;
use gearphase::tui::theme::{ColorMode, Theme};
use gearphase::{Model, OperatingPoint, SolveSettings};
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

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
    // iso6336: the curve is the wave, levels k_t and 2 k_t; each stage's axis spans them
    // padded by 5 %, its lower end named after the stage
    for (j, stage) in ["I ", "II"].into_iter().enumerate() {
        let k_t = a.theory.k_t[j];
        let (lo, hi) = (k_t - 0.05 * k_t, 2.0 * k_t + 0.05 * k_t);
        for label in [format!("{stage} {lo:.2e}"), format!("   {hi:.2e}")] {
            assert!(s.contains(&label), "{label} missing:\n{s}");
        }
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
            let want =
                method.single_pair_stiffness(&model.pair_spec(gearphase::stage::Stage::at(j)));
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

/// An app on `preset` with the `method` of stiffness, showing the stiffness view at phase `phi`.
fn stiffness_app(preset: &str, method: StiffnessMethod, phi: f64) -> App {
    let mut params = GearTrainParams::preset(preset).unwrap();
    params.stiffness = method;
    let mut a = App::new(
        params,
        OperatingPoint::new(0.8, phi),
        SolveSettings::default(),
    )
    .unwrap();
    a.theme = Theme::new(ColorMode::Mono);
    a.take_requests();
    press(&mut a, KeyCode::Char('K'));
    a
}

/// The stiffness view's rows as drawn at `w` x `h` (the phasing diagram's place).
fn view(a: &mut App, w: u16, h: u16) -> String {
    let s = screen(a, w, h);
    let (_, r) = a
        .hits
        .panes
        .iter()
        .find(|(p, _)| *p == Pane::Phasing)
        .unwrap();
    let (x, width) = (r.x as usize, r.width as usize);
    s.lines()
        .skip(r.y as usize)
        .take(r.height as usize)
        .map(|l| l.chars().skip(x).take(width).collect::<String>())
        .collect::<Vec<_>>()
        .join("\n")
}

/// Redrawing reuses the samples (one sampling for many frames) and draws exactly what it drew;
/// after each change of what the curves depend on (phase, stiffness method, gear set, zoom,
/// terminal width) the view is sampled once more and draws what a dashboard started in that
/// state draws, so a reused sample never shows stale curves.
#[test]
fn the_stiffness_view_samples_again_only_when_what_it_shows_changes() {
    let mut a = stiffness_app("ratio1", StiffnessMethod::Energy, 0.0);
    let first = view(&mut a, 120, 40);
    assert_eq!(a.stiffness_curves.refreshes(), 1);
    for _ in 0..3 {
        assert_eq!(view(&mut a, 120, 40), first);
    }
    assert_eq!(
        a.stiffness_curves.refreshes(),
        1,
        "redraws reuse the samples"
    );
    assert_eq!(
        view(&mut a, 120, 40),
        view(
            &mut stiffness_app("ratio1", StiffnessMethod::Energy, 0.0),
            120,
            40
        )
    );

    let mut refreshes = 1;
    let mut check = |a: &mut App, what: &str, fresh: &mut App, before: &str| {
        let now = view(a, 120, 40);
        refreshes += 1;
        assert_eq!(
            a.stiffness_curves.refreshes(),
            refreshes,
            "{what}: sampled again"
        );
        assert_ne!(now, before, "{what}: the view changed");
        assert_eq!(
            now,
            view(fresh, 120, 40),
            "{what}: as a fresh dashboard draws it"
        );
        assert_eq!(view(a, 120, 40), now);
        assert_eq!(a.stiffness_curves.refreshes(), refreshes, "{what}: once");
        now
    };
    let phi = 0.1;
    a.set_operating_point(OperatingPoint::new(a.op.omega, phi));
    let fresh = &mut stiffness_app("ratio1", StiffnessMethod::Energy, phi);
    let now = check(&mut a, "phase", fresh, &first);

    let mut params = a.params.clone();
    params.stiffness = StiffnessMethod::Ishikawa;
    a.set_params(params);
    let fresh = &mut stiffness_app("ratio1", StiffnessMethod::Ishikawa, phi);
    let now = check(&mut a, "method", fresh, &now);

    a.load_preset("ratio2");
    a.message = None;
    let fresh = &mut stiffness_app("ratio2", StiffnessMethod::Iso6336, a.op.phase);
    let now = check(&mut a, "gear set", fresh, &now);

    let cycles = a.phasing_cycles;
    on_key(
        &mut a,
        KeyEvent::new(KeyCode::Char('+'), KeyModifiers::NONE),
    );
    assert_ne!(a.phasing_cycles, cycles);
    fresh.zoom_phasing(true);
    check(&mut a, "zoom", fresh, &now);

    // another width: other sample instants
    let before = a.stiffness_curves.refreshes();
    view(&mut a, 80, 24);
    assert_eq!(a.stiffness_curves.refreshes(), before + 1, "width");
    // the phasing diagram shown instead: nothing sampled
    press(&mut a, KeyCode::Char('K'));
    screen(&mut a, 80, 24);
    assert_eq!(a.stiffness_curves.refreshes(), before + 1);
}
