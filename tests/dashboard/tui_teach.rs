//! The dashboard as a teaching tool (issue 15), on ratatui's `TestBackend`: what the phase is
//! worth, both curves visible, `v`/`o` over the optima of either quantity, the steady-state
//! verdict, the edit box keeping its field, announced reductions, units in the Omega field,
//! glyphs without colour, the phasing window and exports that do not overwrite each other.
#![cfg(feature = "tui")]

use crate::tui_support::{Dash, app_in as app, finish_sweep, turn};

use std::sync::Arc;

use gearphase::stage::Stage;
use gearphase::sweep::PhaseSweep;
use gearphase::tui::theme::{ColorMode, Theme};
use gearphase::tui::view::Pane;
use gearphase::tui::worker::Report;
use gearphase::units::Units;
use ratatui::crossterm::event::{KeyCode, MouseEventKind};

/// A finished sweep of 12 phases over ratio1's range 0.5: `u1'` varies 1.4 % (0.4143 to
/// 0.4201, one minimum at phi 0.25), `u3'` 30 % with two minima (phi 0.125 and 0.375).
fn sweep_with_a_flat_u1(a: &mut Dash) -> PhaseSweep {
    let n = 12;
    let u1 = (0..n).map(|i| 0.4172 + 0.0029 * turn(i, n).cos()).collect();
    let u3 = (0..n)
        .map(|i| 0.30 + 0.045 * (2.0 * turn(i, n)).cos())
        .collect();
    finish_sweep(a, u1, u3)
}

#[test]
fn the_rms_pane_and_status_bar_say_what_the_phase_is_worth() {
    let mut a = app("ratio1", ColorMode::Mono);
    let sweep = sweep_with_a_flat_u1(&mut a);
    a.s.view.focus_pane(Pane::Rms);
    let s = a.screen(80, 24);
    // by hand: max 0.4201 at phi 0, min 0.4143 at 0.25, (0.4201 - 0.4143)/0.4201 = 1.38 %
    assert!(s.contains("worst 0.0000: 0.4201 -> 0.4143 (-1.4 %)"), "{s}");
    // u3': max 0.345 at 0, min 0.255, 26 %
    assert!(s.contains("0.3450 -> 0.2550 (-26 %)"), "{s}");
    assert!(
        s.contains(">optimal u1'"),
        "u1' is the selected quantity:\n{s}"
    );
    let status = s.lines().nth(22).unwrap();
    assert!(status.contains("u1' -1.4 %"), "{status}");
    // the 1.4 % curve is not drawn flat: its braille dots span most of the plot's rows
    let rows_with_braille = s
        .lines()
        .filter(|l| l.contains("│") && l.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)))
        .count();
    assert!(rows_with_braille >= 8, "{rows_with_braille} rows:\n{s}");
    let _ = sweep;
    // at 120x40 the status bar says the best phase too
    let s = a.screen(120, 40);
    assert!(s.contains("best phi 0.2500: u1' -1.4 %"), "{s}");
}

#[test]
fn v_switches_the_quantity_and_o_cycles_through_its_optima() {
    let mut a = app("ratio1", ColorMode::Mono);
    let sweep = sweep_with_a_flat_u1(&mut a);
    a.press(KeyCode::Char('o'));
    let u1 = &sweep.worth[Stage::I].optimal;
    assert_eq!(u1.len(), 1);
    assert!((a.s.study.op.phase() - u1[0].phase).abs() < 1e-12);
    assert!(
        a.message().contains("optimal phase 1 of 1 for u1'"),
        "{}",
        a.message()
    );
    a.press(KeyCode::Char('v'));
    assert_eq!(a.s.view.quantity, 1);
    let u3: Vec<f64> = sweep.worth[Stage::II]
        .optimal
        .iter()
        .map(|o| o.phase)
        .collect();
    assert_eq!(u3.len(), 2, "{u3:?}");
    let mut visited = Vec::new();
    for _ in 0..3 {
        a.press(KeyCode::Char('o'));
        visited.push(a.s.study.op.phase());
        assert!(a.message().contains("of 2 for u3'"), "{}", a.message());
    }
    // from 0.25: the next u3' optimum 0.375, then round to 0.125, then 0.375 again
    let near = |x: f64, y: f64| (x - y).abs() < 1e-9;
    assert!(near(visited[0], u3[1]) && near(visited[1], u3[0]) && near(visited[2], u3[1]));
    let s = a.screen(120, 40);
    assert!(s.contains("Map RMS u3'"), "the map follows v:\n{s}");
}

#[test]
fn a_refused_edit_keeps_its_box_on_its_own_field() {
    let mut a = app("ratio1", ColorMode::Mono);
    a.select("Omega");
    let before = a.s.study.params.clone();
    a.press(KeyCode::Enter);
    a.type_text("0");
    a.press(KeyCode::Enter);
    assert!(a.s.view.edit.is_some(), "still open");
    assert!(
        a.message().contains("still editing Omega"),
        "{}",
        a.message()
    );
    // keys and the mouse that would leave the box are refused; the selection stays
    for key in [KeyCode::Down, KeyCode::Up, KeyCode::Tab] {
        a.press(key);
        assert_eq!(a.field().label(), "Omega");
        assert!(a.message().contains("still editing Omega"));
    }
    a.mouse(MouseEventKind::ScrollUp, 1, 1);
    assert_eq!(a.s.study.op.omega, 0.81, "the wheel did not step anything");
    let s = a.screen(80, 24);
    assert!(
        s.contains("> 0_"),
        "the refused text is shown on its row:\n{s}"
    );
    // the next value typed replaces the refused one and lands in Omega
    a.type_text("1.1");
    a.press(KeyCode::Enter);
    assert!(a.s.view.edit.is_none());
    assert_eq!(a.s.study.op.omega, 1.1);
    assert_eq!(a.s.study.params, before, "no other field changed");
    // Backspace fixes a refused text instead
    a.press(KeyCode::Enter);
    a.type_text("1.2x");
    a.press(KeyCode::Enter);
    a.press(KeyCode::Backspace);
    a.press(KeyCode::Enter);
    assert_eq!(a.s.study.op.omega, 1.2);
}

#[test]
fn a_reduced_phase_and_an_omega_off_the_map_are_announced() {
    let mut a = app("ratio1", ColorMode::Mono);
    a.select("phase phi");
    a.press(KeyCode::Enter);
    a.type_text("7.3");
    a.press(KeyCode::Enter);
    // g/z2 = 0.5: 7.3 = 14 x 0.5 + 0.3
    assert!((a.s.study.op.phase() - 0.3).abs() < 1e-12);
    let m = a.message();
    assert!(
        m.contains("phi 7.3 is the same system as 0.3000") && m.contains("g/z2 = 0.5000"),
        "{m}"
    );
    let s = a.screen(80, 24);
    assert!(
        s.contains("phi 7.3 is the same system"),
        "on the status line:\n{s}"
    );
    // a map that follows Omega moves to hold it, and says so
    a.select("Omega");
    a.type_value("2.5");
    assert!(
        a.message().contains("the map moved to Omega"),
        "{}",
        a.message()
    );
    assert!(a.s.study.map_range.contains(2.5));
    // a fixed one stays, and Omega off it is announced
    a.select("map Omega");
    a.type_value("0.3-1.8");
    a.select("Omega");
    a.type_value("2.6");
    assert!(
        a.message()
            .contains("Omega 2.6 is above the map's range 0.3-1.8")
    );
    a.s.view.focus_pane(Pane::Map);
    let s = a.screen(120, 40);
    assert!(s.contains("you: Omega 2.600 above the map"), "{s}");
}

#[test]
fn the_omega_field_shows_and_takes_rpm_and_mesh_hz() {
    let mut a = app("ratio1", ColorMode::Mono);
    let u = Units::of(&a.s.study.model);
    a.select("Omega");
    a.press(KeyCode::Enter);
    a.type_text("43000rpm");
    a.press(KeyCode::Enter);
    assert!(
        (a.s.study.op.omega - u.omega_of_rpm(43000.0)).abs() < 1e-12,
        "{}",
        a.s.study.op.omega
    );
    let s = a.screen(80, 24);
    assert!(s.contains("= 43000 rpm, "), "{s}");
    a.press(KeyCode::Enter);
    a.type_text("8.6kHz");
    a.press(KeyCode::Enter);
    assert!((a.s.study.op.omega - u.omega_of_mesh_hz(8600.0)).abs() < 1e-12);
    let s = a.screen(120, 40);
    assert!(s.contains("8.60 kHz mesh"), "{s}");
    a.press(KeyCode::Enter);
    a.type_text("fast");
    a.press(KeyCode::Enter);
    assert!(
        a.message().contains("rpm"),
        "the refusal names the units: {}",
        a.message()
    );
}

#[test]
fn without_colour_curves_and_legends_differ_in_glyphs() {
    let mut a = app("ratio1", ColorMode::Mono);
    a.s.view.focus_pane(Pane::Phasing);
    let s = a.screen(80, 24);
    assert!(s.contains("█2+2 ▀2+1 ▄1+2 ·1+1"), "{s}");
    assert!(!s.contains(" 1 2+1"), "{s}");
    let strip = s
        .lines()
        .find(|l| l.contains('▀') && !l.contains("2+1"))
        .expect("strip");
    assert!(strip.contains('█') && strip.contains('▄'), "{strip}");
    a.s.view.focus_pane(Pane::Time);
    let s = a.screen(80, 24);
    assert!(s.contains("u1'⠒ u3'•"), "legend with glyphs:\n{s}");
    // with colour the names suffice
    let mut c = app("ratio1", ColorMode::Ansi16);
    let s = c.screen(120, 40);
    assert!(s.contains("Time response u1' u3'"), "{s}");
    assert_eq!(ColorMode::from_env("", "", "dumb"), ColorMode::Mono);
}

#[test]
fn a_coprime_sets_phasing_diagram_shows_a_window_of_its_period() {
    let mut a = app("ratio2", ColorMode::Mono);
    a.s.view.focus_pane(Pane::Phasing);
    let s = a.screen(80, 24);
    assert!(s.contains("4 of 25 cyc (+/-)"), "{s}");
    assert!(s.contains("stage II 0.000 cyc ahead"), "{s}");
    for want in ["8 of 25", "16 of 25", "25 stage-I cycles"] {
        a.press(KeyCode::Char('-'));
        let s = a.screen(80, 24);
        assert!(s.contains(want), "{want}:\n{s}");
    }
    a.press(KeyCode::Char('+'));
    assert_eq!(a.s.view.phasing_cycles, 12);
    // ratio1's period of 2 cycles is shown whole
    let mut b = app("ratio1", ColorMode::Mono);
    b.s.view.focus_pane(Pane::Phasing);
    assert!(b.screen(80, 24).contains("2 stage-I cycles"));
}

#[test]
fn exports_are_named_after_the_set_and_time_with_every_parameter() {
    let mut a = app("ratio1", ColorMode::Mono);
    sweep_with_a_flat_u1(&mut a);
    let dir = std::env::temp_dir().join(format!("gearphase-tui-export-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    a.s.export_dir = dir.clone();
    // `e` through the export worker: a notice at once, the files' message when it is done
    let mailbox = gearphase::tui::worker::Latest::default();
    let (tx, rx) = crossbeam_channel::bounded(4);
    gearphase::tui::worker::export::spawn(&mailbox, tx);
    let export = |a: &mut Dash| {
        a.press(KeyCode::Char('e'));
        assert!(a.take_effects().export);
        assert!(a.message().contains("exporting to CSV"), "{}", a.message());
        mailbox.post(a.s.export_job(std::time::SystemTime::now()));
        let r = rx.recv_timeout(std::time::Duration::from_secs(60)).unwrap();
        a.report(r);
        assert!(a.s.results.exporting.is_none());
        a.message()
    };
    let first = export(&mut a);
    let second = export(&mut a);
    assert!(first.starts_with("exported "), "{first}");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names.len(),
        2,
        "two exports, two files: {names:?}\n{first}\n{second}"
    );
    for n in &names {
        assert!(
            n.starts_with("gearphase-ratio1-12-24-12-24-") && n.ends_with("-rms-vs-phase.csv"),
            "{n}"
        );
        let text = std::fs::read_to_string(dir.join(n)).unwrap();
        for want in [
            "# [gear set]",
            "# teeth = [12, 24, 12, 24]",
            "# omega = 0.81",
            "# [solver]",
        ] {
            assert!(text.contains(want), "{want} in {n}:\n{text}");
        }
        let data: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
        assert_eq!(data[0], "phase,rms_u1_dot,rms_u3_dot,periodic");
        assert_eq!(data.len(), 13);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

// issue 28: the harmonics and gears views and the linear baseline

const LESSON_SIZES: [(u16, u16); 2] = [(120, 40), (80, 24)];
const LESSON_COLOURS: [ColorMode; 2] = [ColorMode::Ansi16, ColorMode::Mono];

#[test]
fn harmonics_view_shows_each_stage_the_meeting_and_the_resultant() {
    use gearphase::stiffness::harmonics::ShaftExcitation;
    use gearphase::tui::panes::harmonics::phasor_text;
    for mode in LESSON_COLOURS {
        for (w, h) in LESSON_SIZES {
            let mut a = app("ratio1", mode);
            a.press(KeyCode::Char('f'));
            assert!(a.s.view.harmonics_shown && a.s.view.focus == Pane::Phasing);
            let screen = a.screen(w, h);
            assert!(screen.contains("Harmonics"), "{w}x{h}:\n{screen}");
            // the numbers from the library's own analysis of the model's staircases
            let m = &a.s.study.model;
            let ex = ShaftExcitation::new([&m.stairs[0], &m.stairs[1]], 24, 12);
            let phi = a.s.study.op.phase();
            let first = phasor_text(ex.harmonics(0, 1, phi)[0].phasor);
            assert!(screen.contains(&first), "{w}x{h} {first}:\n{screen}");
            assert_eq!(ex.meetings(1), vec![(1, 2)], "ratio1: I h1 meets II h2");
            assert!(screen.contains("meet at order 1"), "{w}x{h}:\n{screen}");
            assert!(
                screen.contains(&format!("{:.4}", ex.rms(phi))),
                "{w}x{h}:\n{screen}"
            );
            a.press(KeyCode::Char('f'));
            assert!(!a.s.view.harmonics_shown);
            assert!(a.screen(w, h).contains("Phasing"));
        }
    }
}

#[test]
fn gears_view_turns_gear_3_by_the_theorys_angle() {
    use gearphase::tui::panes::gears::{angle_text, drawn_angles};
    for preset in ["ratio1", "ratio2"] {
        for mode in LESSON_COLOURS {
            for (w, h) in LESSON_SIZES {
                let mut a = app(preset, mode);
                a.press(KeyCode::Char('g'));
                assert!(a.s.view.gears_shown);
                let ph = a.s.study.model.phasing;
                // a value typed as written: 0.35 of ratio1's 0.5, 0.028 of ratio2's 0.04
                let phi = (0.7 * ph.phase_range() * 1e4).round() / 1e4;
                a.select("phase phi");
                a.type_value(&format!("{phi}"));
                let (g2, g3, at) = drawn_angles(&a.s);
                assert_eq!((g2.len(), g3.len()), (ph.z2 as usize, ph.z3 as usize));
                // gear 2 at rest, gear 3 turned: the theory's phase of that shaft angle is phi
                assert_eq!(g2[0], 0.0);
                let turned = ph.phase_of_shaft_angle(g3[0] - g2[0]);
                assert!((turned - phi).abs() < 1e-9, "{preset}: {turned} vs {phi}");
                // one tooth pitch of gear 3 apart, the marks are the teeth
                let pitch = g3[1] - g3[0];
                assert!((ph.phase_of_shaft_angle(pitch) - 1.0).abs() < 1e-12);
                let screen = a.screen(w, h);
                for shown in angle_text(&at) {
                    assert!(
                        screen.contains(&shown),
                        "{preset} {w}x{h}: {shown}\n{screen}"
                    );
                }
                assert!(screen.contains("Gears"), "{preset} {w}x{h}:\n{screen}");
            }
        }
    }
}

#[test]
fn linear_key_rebuilds_the_model_without_backlash_and_says_so() {
    use gearphase::params::ContactLaw;
    for mode in LESSON_COLOURS {
        for (w, h) in LESSON_SIZES {
            let mut a = app("ratio1", mode);
            a.press_built(KeyCode::Char('n'));
            assert_eq!(a.s.study.model.params.contact, ContactLaw::Linear);
            assert!(a.message().contains("linear model"), "{}", a.message());
            let screen = a.screen(w, h);
            assert!(screen.contains("LINEAR"), "{w}x{h}:\n{screen}");
            a.press_built(KeyCode::Char('n'));
            assert_eq!(a.s.study.model.params.contact, ContactLaw::Backlash);
            assert!(!a.screen(w, h).contains("LINEAR"));
        }
    }
}

/// The steady state at the dashboard's point, computed and delivered as the steady-state
/// worker does (the library's `steady_state` and verdict).
fn settle_point(a: &mut Dash) {
    use gearphase::tui::worker::point::{PointMsg, Settled};
    let outcome =
        gearphase::steady_state(&a.s.study.model, a.s.study.op, &a.s.study.settings).unwrap();
    let verdict = gearphase::measure::steady_verdict(&outcome.state);
    let generation = a.s.results.generation.point;
    a.report(Report::Point(PointMsg {
        generation,
        result: Ok(Arc::new(Settled { outcome, verdict })),
    }));
}

/// `gearphase simulate --json` at a point: each stage's RMS.
#[cfg(feature = "cli")]
fn simulated_rms(omega: f64, phase: f64) -> [f64; 2] {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gearphase"))
        .args(["simulate", "--preset", "ratio1", "--json"])
        .args(["--omega", &omega.to_string(), "--phase", &phase.to_string()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    ["rms_u1_dot", "rms_u3_dot"].map(|k| v[k].as_f64().unwrap())
}

#[cfg(feature = "cli")]
#[test]
fn ab_comparison_gives_b_against_a_as_two_simulate_runs_do() {
    use gearphase::tui::pin::percent;
    let (a_point, b_point) = ((0.8, 0.0), (0.8, 0.3125));
    let mut a = Dash::preset("ratio1", a_point.0, gearphase::SolveSettings::default());
    a.take_effects();
    a.press(KeyCode::Char('a'));
    assert!(
        a.s.pinned.is_none(),
        "nothing to pin before the steady state"
    );
    settle_point(&mut a);
    a.press(KeyCode::Char('a'));
    assert!(
        a.message()
            .contains("A: Omega 0.800 phi 0.0000 backlash pinned"),
        "{}",
        a.message()
    );
    a.select("phase phi");
    a.type_value(&b_point.1.to_string());
    settle_point(&mut a);
    let (ra, rb) = (
        simulated_rms(a_point.0, a_point.1),
        simulated_rms(b_point.0, b_point.1),
    );
    let want: Vec<String> = (0..2)
        .map(|j| format!("u{}' {:+.1} %", 2 * j + 1, percent(ra[j], rb[j])))
        .collect();
    let b = match &a.s.results.point {
        gearphase::tui::results::PointView::Settled(b) => b.clone(),
        other => panic!("{other:?}"),
    };
    let got = a.s.pinned.as_ref().unwrap().against(&b);
    for j in 0..2 {
        assert!(
            (got[j] - percent(ra[j], rb[j])).abs() < 1e-6,
            "stage {j}: {got:?}"
        );
    }
    for mode in LESSON_COLOURS {
        a.s.view.theme = Theme::new(mode);
        for (w, h) in LESSON_SIZES {
            let screen = a.screen(w, h);
            // the long form, or the short one where the status line is narrow
            let [long, short] = ["B vs A", "B/A"].map(|w| format!("{w} {}", want.join(" ")));
            assert!(
                screen.contains(&long) || screen.contains(&short),
                "{w}x{h} {long}:\n{screen}"
            );
        }
    }
    a.press(KeyCode::Char('a'));
    assert!(a.s.pinned.is_none() && a.message().contains("A unpinned"));
}
