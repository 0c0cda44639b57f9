//! The dashboard as a teaching tool (issue 15), on ratatui's `TestBackend`: what the phase is
//! worth, both curves visible, `v`/`o` over the optima of either quantity, the steady-state
//! verdict, the edit box keeping its field, announced reductions, units in the Omega field,
//! glyphs without colour, the phasing window and exports that do not overwrite each other.
#![cfg(feature = "tui")]

use crate::tui_support::{Dash, quick};

use std::sync::Arc;

use gearphase::measure::PhaseWorth;
use gearphase::stage::{PerStage, Stage};
use gearphase::sweep::PhaseSweep;
use gearphase::tui::results::SWEEP_TOLERANCE;
use gearphase::tui::theme::{ColorMode, Theme};
use gearphase::tui::view::Pane;
use gearphase::tui::worker::Report;
use gearphase::tui::worker::sweep::SweepMsg;
use gearphase::units::Units;
use ratatui::crossterm::event::{KeyCode, MouseEventKind};

fn app(preset: &str, mode: ColorMode) -> Dash {
    let mut a = Dash::preset(preset, 0.81, quick());
    a.s.view.theme = Theme::new(mode);
    a.take_effects();
    a
}

/// A finished sweep of 12 phases over ratio1's range 0.5: `u1'` varies 1.4 % (0.4143 to
/// 0.4201, one minimum at phi 0.25), `u3'` 30 % with two minima (phi 0.125 and 0.375).
fn sweep_with_a_flat_u1(a: &mut Dash) -> PhaseSweep {
    let n = 12;
    let range = a.s.study.model.phasing.phase_range();
    let phase: Vec<f64> = (0..n).map(|i| range * i as f64 / n as f64).collect();
    let t = |i: usize| std::f64::consts::TAU * i as f64 / n as f64;
    let u1: Vec<f64> = (0..n).map(|i| 0.4172 + 0.0029 * t(i).cos()).collect();
    let u3: Vec<f64> = (0..n).map(|i| 0.30 + 0.045 * (2.0 * t(i)).cos()).collect();
    let rms = PerStage::from([u1, u3]);
    let sweep = PhaseSweep {
        omega: a.s.study.op.omega,
        phase_range: range,
        worth: rms.map(|curve| PhaseWorth::of_curve(&phase, curve, range, SWEEP_TOLERANCE)),
        phase,
        rms,
        periodic: vec![true; n],
        cells: Vec::new(),
        responses: Default::default(),
    };
    let g = a.s.results.generation.sweep;
    a.report(Report::Sweep(SweepMsg::Done {
        generation: g,
        pass: 1,
        last: true,
        sweep: Arc::new(sweep.clone()),
    }));
    sweep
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
