//! The dashboard's stiffness view (key `K`) and stiffness field on ratatui's `TestBackend`:
//! the view draws both stages' mesh curves with the method named, in the phasing diagram's
//! place, cycling the method changes the model the dashboard shows, and the view's samples
//! are asked of their worker once, and again only when the model, the phase, the window or
//! the pane's width changes (never while drawing).
#![cfg(feature = "tui")]

use crate::tui_support::Dash;

use std::sync::Arc;

use gearphase::params::GearTrainParams;
use gearphase::stiffness::StiffnessMethod;
use gearphase::tui::view::Pane;
use gearphase::tui::worker::Report;
use gearphase::tui::worker::stiffness::{StiffnessMsg, StiffnessSamples};
use gearphase::{Model, OperatingPoint, SolveSettings};
use ratatui::crossterm::event::KeyCode;

fn app(preset: &str) -> Dash {
    Dash::preset(preset, 0.8, SolveSettings::default())
}

/// The samples the stiffness view asked for, computed as its worker does and delivered;
/// returns whether there was a request.
fn deliver(a: &mut Dash) -> bool {
    let fx = a.take_effects();
    if !fx.stiffness {
        return false;
    }
    let key =
        a.s.results
            .stiffness_asked
            .clone()
            .expect("a key asked for");
    let samples = StiffnessSamples::of(key);
    a.report(Report::Stiffness(StiffnessMsg(Arc::new(samples))));
    true
}

/// The screen at `w` x `h` once the samples it asks for are in.
fn screen(a: &mut Dash, w: u16, h: u16) -> String {
    a.screen(w, h);
    deliver(a);
    a.screen(w, h)
}

#[test]
fn key_k_swaps_the_phasing_diagram_for_the_stiffness_view_and_back() {
    let mut a = app("ratio1");
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("Phasing diagram"), "{s}");
    a.press(KeyCode::Char('K'));
    assert_eq!(a.s.view.focus, Pane::Phasing);
    for (w, h) in [(120, 40), (80, 24)] {
        let s = screen(&mut a, w, h);
        assert!(!s.contains("Phasing diagram"), "{s}");
        assert!(s.contains("iso6336"), "method named at {w}x{h}:\n{s}");
        assert!(s.contains("[N/m]"), "units at {w}x{h}:\n{s}");
        assert!(s.contains("curve k(s)"), "legend at {w}x{h}:\n{s}");
        assert!(s.contains("I ") && s.contains("II"), "{s}");
        assert!(s.contains('•'), "{s}");
        assert!(
            s.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)),
            "{s}"
        );
    }
    assert!(screen(&mut a, 80, 24).contains("Stiffness"));
    a.press(KeyCode::Char('K'));
    assert!(screen(&mut a, 120, 40).contains("Phasing diagram"));
}

/// Until its samples arrive, the view says it is sampling (nothing is sampled in draw).
#[test]
fn the_stiffness_view_says_it_samples_until_the_worker_answers() {
    let mut a = app("ratio1");
    a.press(KeyCode::Char('K'));
    let s = a.screen(120, 40);
    assert!(s.contains("sampling the mesh stiffness curves"), "{s}");
    assert!(a.take_effects().stiffness, "asked of the worker");
}

#[test]
fn the_stiffness_view_draws_the_levels_of_the_wave_in_n_per_m() {
    let mut a = app("ratio1");
    a.press(KeyCode::Char('K'));
    let s = screen(&mut a, 120, 40);
    // iso6336: the curve is the wave, levels k_t and 2 k_t; each stage's axis spans them
    // padded by 5 %, its lower end named after the stage
    for (j, stage) in ["I ", "II"].into_iter().enumerate() {
        let k_t = a.s.study.theory.k_t[j];
        let (lo, hi) = (k_t - 0.05 * k_t, 2.0 * k_t + 0.05 * k_t);
        for label in [format!("{stage} {lo:.2e}"), format!("   {hi:.2e}")] {
            assert!(s.contains(&label), "{label} missing:\n{s}");
        }
    }
}

#[test]
fn the_stiffness_field_cycles_the_methods_and_the_model_follows() {
    let mut a = app("ratio1");
    a.press(KeyCode::Char('K'));
    a.select("stiffness");
    let mut seen = Vec::new();
    for _ in 0..StiffnessMethod::ALL.len() {
        a.press_built(KeyCode::Right);
        let method = a.s.study.params.stiffness;
        seen.push(method);
        // the theory's k_t is the library's single-pair mean of the new method
        let model = Model::new(&a.s.study.params).unwrap();
        for j in 0..2 {
            let want =
                method.single_pair_stiffness(&model.pair_spec(gearphase::stage::Stage::at(j)));
            assert_eq!(a.s.study.theory.k_t[j], want, "{method} stage {j}");
        }
        assert_eq!(a.s.study.theory.stiffness_method, method.to_string());
        let s = screen(&mut a, 120, 40);
        assert!(s.contains(&method.to_string()), "{method}:\n{s}");
    }
    seen.sort_by_key(|m| m.to_string());
    let mut all = StiffnessMethod::ALL.to_vec();
    all.sort_by_key(|m| m.to_string());
    assert_eq!(seen, all, "every method once");
    assert_eq!(
        a.s.study.params.stiffness,
        StiffnessMethod::Iso6336,
        "back to the first"
    );
}

#[test]
fn the_help_on_the_stiffness_view_explains_it() {
    let mut a = app("ratio1");
    a.press(KeyCode::Char('K'));
    a.press(KeyCode::Char('?'));
    let s = a.screen(80, 24);
    assert!(s.contains("Stiffness view (key K)"), "{s}");
    assert!(s.contains("rectangular wave"), "{s}");
}

/// A dashboard on `preset` with the `method` of stiffness, showing the stiffness view at
/// phase `phi`, its samples delivered.
fn stiffness_app(preset: &str, method: StiffnessMethod, phi: f64) -> Dash {
    let mut params = GearTrainParams::preset(preset).unwrap();
    params.stiffness = method;
    let mut a = Dash::with(
        params,
        OperatingPoint::new(0.8, phi),
        SolveSettings::default(),
    );
    a.press(KeyCode::Char('K'));
    deliver(&mut a);
    a
}

/// The stiffness view's rows as drawn at `w` x `h` (the phasing diagram's place).
fn view(a: &mut Dash, w: u16, h: u16) -> String {
    // focused, as a fresh dashboard after K is (the border's style shows the focus)
    a.s.view.focus_pane(Pane::Phasing);
    let s = a.screen(w, h);
    let (_, r) = *a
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

/// Redrawing asks for nothing and draws exactly what it drew; after each change of what the
/// curves depend on (phase, stiffness method, gear set, zoom, terminal width) the view asks
/// once for new samples and, with them, draws what a dashboard started in that state draws,
/// so a kept sample never shows stale curves.
#[test]
fn the_stiffness_view_asks_again_only_when_what_it_shows_changes() {
    let mut a = stiffness_app("ratio1", StiffnessMethod::Energy, 0.0);
    let first = view(&mut a, 120, 40);
    for _ in 0..3 {
        assert_eq!(view(&mut a, 120, 40), first);
        assert!(!deliver(&mut a), "redraws ask for nothing");
    }
    let fresh = &mut stiffness_app("ratio1", StiffnessMethod::Energy, 0.0);
    assert_eq!(first, view(fresh, 120, 40));

    let check = |a: &mut Dash, what: &str, fresh: &mut Dash, before: &str| {
        assert!(deliver(a), "{what}: asked again");
        let now = view(a, 120, 40);
        view(fresh, 120, 40);
        deliver(fresh);
        assert_ne!(now, before, "{what}: the view changed");
        assert_eq!(
            now,
            view(fresh, 120, 40),
            "{what}: as a fresh dashboard draws it"
        );
        assert_eq!(view(a, 120, 40), now);
        assert!(!deliver(a), "{what}: once");
        now
    };
    let phi = 0.1;
    a.select("phase phi");
    a.press(KeyCode::Enter);
    a.type_text("0.1");
    a.press(KeyCode::Enter);
    let fresh = &mut stiffness_app("ratio1", StiffnessMethod::Energy, phi);
    let now = check(&mut a, "phase", fresh, &first);

    a.select("stiffness");
    a.press(KeyCode::Left);
    assert_eq!(a.s.study.params.stiffness, StiffnessMethod::Ishikawa);
    assert!(!deliver(&mut a), "nothing sampled while the model is built");
    a.build_model();
    let fresh = &mut stiffness_app("ratio1", StiffnessMethod::Ishikawa, phi);
    let now = check(&mut a, "method", fresh, &now);

    a.press_built(KeyCode::Char('2'));
    let fresh = &mut stiffness_app("ratio2", StiffnessMethod::Iso6336, a.s.study.op.phase());
    let now = check(&mut a, "gear set", fresh, &now);

    let cycles = a.s.view.phasing_cycles;
    a.press(KeyCode::Char('+'));
    assert_ne!(a.s.view.phasing_cycles, cycles);
    fresh.press(KeyCode::Char('+'));
    check(&mut a, "zoom", fresh, &now);

    // another width: other sample instants
    view(&mut a, 80, 24);
    assert!(deliver(&mut a), "width");
    // the phasing diagram shown instead: nothing asked
    a.press(KeyCode::Char('K'));
    a.screen(80, 24);
    assert!(!deliver(&mut a));
}
