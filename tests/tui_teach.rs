//! The dashboard as a teaching tool (issue 15), on ratatui's `TestBackend`: what the phase is
//! worth, both curves visible, `v`/`o` over the optima of either quantity, the steady-state
//! verdict, the edit box keeping its field, announced reductions, units in the Omega field,
//! glyphs without colour, the phasing window and exports that do not overwrite each other.
#![cfg(feature = "tui")]

mod tui_support;
use tui_support::{press, quick, screen, select};

use std::sync::Arc;
use std::time::Duration;

use gearphase::OperatingPoint;
use gearphase::measure::{PhaseWorth, Verdict, steady_verdict};
use gearphase::params::GearTrainParams;
use gearphase::stage::{PerStage, Stage};
use gearphase::sweep::PhaseSweep;
use gearphase::tui::App;
use gearphase::tui::app::{Pane, SWEEP_TOLERANCE};
use gearphase::tui::keys::on_mouse;
use gearphase::tui::theme::{ColorMode, Theme};
use gearphase::tui::worker::sim::{self, LiveFrame, SimCommand};
use gearphase::tui::worker::sweep::SweepMsg;
use gearphase::units::Units;
use ratatui::crossterm::event::{KeyCode, KeyModifiers, MouseEvent, MouseEventKind};

fn app(preset: &str, mode: ColorMode) -> App {
    let mut a = App::new(
        GearTrainParams::preset(preset).unwrap(),
        OperatingPoint::new(0.81, 0.0),
        quick(),
    )
    .unwrap();
    a.theme = Theme::new(mode);
    a.take_requests();
    a
}

fn type_text(a: &mut App, text: &str) {
    for c in text.chars() {
        press(a, KeyCode::Char(c));
    }
}

fn message(a: &App) -> String {
    a.message
        .as_ref()
        .map(|m| m.text.clone())
        .unwrap_or_default()
}

/// A finished sweep of 12 phases over ratio1's range 0.5: `u1'` varies 1.4 % (0.4143 to
/// 0.4201, one minimum at phi 0.25), `u3'` 30 % with two minima (phi 0.125 and 0.375).
fn sweep_with_a_flat_u1(a: &mut App) -> PhaseSweep {
    let n = 12;
    let range = a.model.phasing.phase_range();
    let phase: Vec<f64> = (0..n).map(|i| range * i as f64 / n as f64).collect();
    let t = |i: usize| std::f64::consts::TAU * i as f64 / n as f64;
    let u1: Vec<f64> = (0..n).map(|i| 0.4172 + 0.0029 * t(i).cos()).collect();
    let u3: Vec<f64> = (0..n).map(|i| 0.30 + 0.045 * (2.0 * t(i)).cos()).collect();
    let rms = PerStage::from([u1, u3]);
    let sweep = PhaseSweep {
        omega: a.op.omega,
        phase_range: range,
        worth: rms.map(|curve| PhaseWorth::of_curve(&phase, curve, range, SWEEP_TOLERANCE)),
        phase,
        rms,
        periodic: vec![true; n],
        cells: Vec::new(),
    };
    let g = a.generation.sweep;
    a.on_sweep(SweepMsg::Done {
        generation: g,
        pass: 1,
        last: true,
        sweep: Arc::new(sweep.clone()),
    });
    sweep
}

#[test]
fn the_rms_pane_and_status_bar_say_what_the_phase_is_worth() {
    let mut a = app("ratio1", ColorMode::Mono);
    let sweep = sweep_with_a_flat_u1(&mut a);
    a.focus_pane(Pane::Rms);
    let s = screen(&mut a, 80, 24);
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
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("best phi 0.2500: u1' -1.4 %"), "{s}");
}

#[test]
fn v_switches_the_quantity_and_o_cycles_through_its_optima() {
    let mut a = app("ratio1", ColorMode::Mono);
    let sweep = sweep_with_a_flat_u1(&mut a);
    press(&mut a, KeyCode::Char('o'));
    let u1 = &sweep.worth[Stage::I].optimal;
    assert_eq!(u1.len(), 1);
    assert!((a.op.phase - u1[0].phase).abs() < 1e-12);
    assert!(
        message(&a).contains("optimal phase 1 of 1 for u1'"),
        "{}",
        message(&a)
    );
    press(&mut a, KeyCode::Char('v'));
    assert_eq!(a.quantity, 1);
    let u3: Vec<f64> = sweep.worth[Stage::II]
        .optimal
        .iter()
        .map(|o| o.phase)
        .collect();
    assert_eq!(u3.len(), 2, "{u3:?}");
    let mut visited = Vec::new();
    for _ in 0..3 {
        press(&mut a, KeyCode::Char('o'));
        visited.push(a.op.phase);
        assert!(message(&a).contains("of 2 for u3'"), "{}", message(&a));
    }
    // from 0.25: the next u3' optimum 0.375, then round to 0.125, then 0.375 again
    let near = |x: f64, y: f64| (x - y).abs() < 1e-9;
    assert!(near(visited[0], u3[1]) && near(visited[1], u3[0]) && near(visited[2], u3[1]));
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("Map RMS u3'"), "the map follows v:\n{s}");
}

#[test]
fn the_status_bar_shows_the_librarys_steady_state_verdict() {
    let mut a = app("ratio1", ColorMode::Mono);
    let (tx, rx) = crossbeam_channel::bounded(16);
    let (ftx, frx) = crossbeam_channel::bounded(2);
    let handle = sim::spawn(rx, ftx);
    tx.send(SimCommand::Start(a.sim_job())).unwrap();
    let f: LiveFrame = loop {
        let f = frx.recv_timeout(Duration::from_secs(60)).expect("a frame");
        if f.measured.is_some() {
            break f;
        }
    };
    tx.send(SimCommand::Quit).unwrap();
    handle.join().unwrap();
    let v = steady_verdict(&f.measured.as_ref().unwrap().state);
    assert!(a.on_frame(f));
    assert_eq!(a.verdict, Some(v));
    let s = screen(&mut a, 120, 40);
    let status = s.lines().nth(38).unwrap();
    let period = a.model.phasing.system_period_cycles();
    // the full or the short form, whichever fits; first after the lead
    assert!(
        status.to_lowercase().starts_with(" live · period")
            || status.to_lowercase().starts_with(" live · not "),
        "{status}"
    );
    let want = match v.verdict {
        Verdict::Periodic => format!("period-{}", v.period_mesh_cycles.unwrap() / period),
        Verdict::NotSettled => "not settled".into(),
        Verdict::NotPeriodic => "not periodic".into(),
    };
    assert!(status.to_lowercase().contains(&want), "{want} in {status}");
}

#[test]
fn a_refused_edit_keeps_its_box_on_its_own_field() {
    let mut a = app("ratio1", ColorMode::Mono);
    select(&mut a, "Omega");
    let before = a.params.clone();
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "0");
    press(&mut a, KeyCode::Enter);
    assert!(a.input.is_some(), "still open");
    assert!(
        message(&a).contains("still editing Omega"),
        "{}",
        message(&a)
    );
    // keys and the mouse that would leave the box are refused; the selection stays
    for key in [KeyCode::Down, KeyCode::Up, KeyCode::Tab] {
        press(&mut a, key);
        assert_eq!(a.field().label(), "Omega");
        assert!(message(&a).contains("still editing Omega"));
    }
    on_mouse(
        &mut a,
        MouseEvent {
            kind: MouseEventKind::ScrollUp,
            column: 1,
            row: 1,
            modifiers: KeyModifiers::NONE,
        },
    );
    assert_eq!(a.op.omega, 0.81, "the wheel did not step anything");
    let s = screen(&mut a, 80, 24);
    assert!(
        s.contains("> 0_"),
        "the refused text is shown on its row:\n{s}"
    );
    // the next value typed replaces the refused one and lands in Omega
    type_text(&mut a, "1.1");
    press(&mut a, KeyCode::Enter);
    assert!(a.input.is_none());
    assert_eq!(a.op.omega, 1.1);
    assert_eq!(a.params, before, "no other field changed");
    // Backspace fixes a refused text instead
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "1.2x");
    press(&mut a, KeyCode::Enter);
    press(&mut a, KeyCode::Backspace);
    press(&mut a, KeyCode::Enter);
    assert_eq!(a.op.omega, 1.2);
}

#[test]
fn a_reduced_phase_and_an_omega_off_the_map_are_announced() {
    let mut a = app("ratio1", ColorMode::Mono);
    select(&mut a, "phase phi");
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "7.3");
    press(&mut a, KeyCode::Enter);
    // g/z2 = 0.5: 7.3 = 14 x 0.5 + 0.3
    assert!((a.op.phase - 0.3).abs() < 1e-12);
    let m = message(&a);
    assert!(
        m.contains("phi 7.3 is the same system as 0.3000") && m.contains("g/z2 = 0.5000"),
        "{m}"
    );
    let s = screen(&mut a, 80, 24);
    assert!(
        s.contains("phi 7.3 is the same system"),
        "on the status line:\n{s}"
    );
    select(&mut a, "Omega");
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "2.5");
    press(&mut a, KeyCode::Enter);
    assert!(message(&a).contains("Omega 2.5 is above the map's range 0.3-1.8"));
    a.focus_pane(Pane::Map);
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("you: Omega 2.500 above the map"), "{s}");
}

#[test]
fn the_omega_field_shows_and_takes_rpm_and_mesh_hz() {
    let mut a = app("ratio1", ColorMode::Mono);
    let u = Units::of(&a.model);
    select(&mut a, "Omega");
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "43000rpm");
    press(&mut a, KeyCode::Enter);
    assert!(
        (a.op.omega - u.omega_of_rpm(43000.0)).abs() < 1e-12,
        "{}",
        a.op.omega
    );
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("= 43000 rpm, "), "{s}");
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "8.6kHz");
    press(&mut a, KeyCode::Enter);
    assert!((a.op.omega - u.omega_of_mesh_hz(8600.0)).abs() < 1e-12);
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("8.60 kHz mesh"), "{s}");
    press(&mut a, KeyCode::Enter);
    type_text(&mut a, "fast");
    press(&mut a, KeyCode::Enter);
    assert!(
        message(&a).contains("rpm"),
        "the refusal names the units: {}",
        message(&a)
    );
}

#[test]
fn without_colour_curves_and_legends_differ_in_glyphs() {
    let mut a = app("ratio1", ColorMode::Mono);
    a.focus_pane(Pane::Phasing);
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("█2+2 ▀2+1 ▄1+2 ·1+1"), "{s}");
    assert!(!s.contains(" 1 2+1"), "{s}");
    let strip = s
        .lines()
        .find(|l| l.contains('▀') && !l.contains("2+1"))
        .expect("strip");
    assert!(strip.contains('█') && strip.contains('▄'), "{strip}");
    a.focus_pane(Pane::Time);
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("u1'⠒ u3'•"), "legend with glyphs:\n{s}");
    // with colour the names suffice
    let mut c = app("ratio1", ColorMode::Ansi16);
    let s = screen(&mut c, 120, 40);
    assert!(s.contains("Time response u1' u3'"), "{s}");
    assert_eq!(ColorMode::from_env("", "", "dumb"), ColorMode::Mono);
}

#[test]
fn a_coprime_sets_phasing_diagram_shows_a_window_of_its_period() {
    let mut a = app("ratio2", ColorMode::Mono);
    a.focus_pane(Pane::Phasing);
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("4 of 25 cyc (+/-)"), "{s}");
    assert!(s.contains("stage II 0.000 cyc ahead"), "{s}");
    for want in ["8 of 25", "16 of 25", "25 stage-I cycles"] {
        press(&mut a, KeyCode::Char('-'));
        let s = screen(&mut a, 80, 24);
        assert!(s.contains(want), "{want}:\n{s}");
    }
    press(&mut a, KeyCode::Char('+'));
    assert_eq!(a.phasing_cycles, 12);
    // ratio1's period of 2 cycles is shown whole
    let mut b = app("ratio1", ColorMode::Mono);
    b.focus_pane(Pane::Phasing);
    assert!(screen(&mut b, 80, 24).contains("2 stage-I cycles"));
}

#[test]
fn exports_are_named_after_the_set_and_time_with_every_parameter() {
    let mut a = app("ratio1", ColorMode::Mono);
    sweep_with_a_flat_u1(&mut a);
    let dir = std::env::temp_dir().join(format!("gearphase-tui-export-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let first = gearphase::tui::export::export(&a, &dir).unwrap();
    let second = gearphase::tui::export::export(&a, &dir).unwrap();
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
