//! The dashboard without a terminal: state tests (keys, refusals, presets, generations), the
//! workers against the library functions they wrap, rendering on ratatui's `TestBackend` at
//! 120x40, 80x24, the smallest size drawn and below it (asserting what a person reads), and a
//! property test of random keys, clicks and resizes.
#![cfg(feature = "tui")]

use crate::tui_support::{Dash, quick};

use std::sync::{Arc, OnceLock};
use std::time::Duration;

use crossbeam_channel::Receiver;
use gearphase::orbit::continuation::{BifurcationKind, BranchSettings, Parameter, continue_branch};
use gearphase::params::GearTrainParams;
use gearphase::sweep::{GridCell, phase_sweep};
use gearphase::tui::action::Action;
use gearphase::tui::keymap::{KEYMAP, Mode, rows};
use gearphase::tui::layout::COMPACT_MIN;
use gearphase::tui::results::SWEEP_TOLERANCE;
use gearphase::tui::theme::{ColorMode, Theme};
use gearphase::tui::view::Pane;
use gearphase::tui::worker::branch::{self, BranchMsg};
use gearphase::tui::worker::map::MapMsg;
use gearphase::tui::worker::sim::{self, LiveFrame, SimCommand, SimJob};
use gearphase::tui::worker::sweep::{self, SweepMsg};
use gearphase::tui::worker::{Cancel, Latest, Report};
use gearphase::{Model, OperatingPoint, SolveSettings, steady_state};
use ratatui::crossterm::event::{KeyCode, KeyModifiers, MouseEventKind};

fn app(preset: &str) -> Dash {
    let mut d = Dash::preset(preset, 0.8, quick());
    d.take_effects();
    d
}

fn frame(generation: u64) -> LiveFrame {
    LiveFrame {
        generation,
        cycles: 1.0,
        transient: 40,
        record: 8,
        history: Arc::new(Vec::new()),
        measured: None,
        cycles_per_second: 1.0,
        computing: true,
        error: None,
    }
}

fn cell(index: usize) -> GridCell {
    GridCell {
        index,
        omega: 0.8,
        phase: 0.0,
        rms: [0.5, 0.3].into(),
        impact: [gearphase::measure::Impact::None; 2].into(),
        periodic: true,
        settled: true,
        verdict: gearphase::measure::Verdict::Periodic,
        period_mesh_cycles: Some(2),
        steady: gearphase::steady::SteadyPath::March,
    }
}

fn map_cell(d: &mut Dash, generation: u64, c: GridCell) {
    d.report(Report::Map(MapMsg::Cell {
        generation,
        cell: c,
    }));
}

// ---------------------------------------------------------------- state

#[test]
fn arrows_and_hl_adjust_omega_by_fine_and_coarse_steps() {
    let mut a = app("ratio1");
    a.select("Omega");
    a.press(KeyCode::Right);
    assert!(
        (a.s.study.op.omega - 0.81).abs() < 1e-12,
        "{}",
        a.s.study.op.omega
    );
    a.press_shift(KeyCode::Right);
    assert!((a.s.study.op.omega - 0.91).abs() < 1e-12);
    a.press(KeyCode::Char('H'));
    a.press(KeyCode::Char('h'));
    assert!((a.s.study.op.omega - 0.80).abs() < 1e-12);
    // the teeth and the rest of the gear set are untouched
    assert_eq!(a.s.study.params, GearTrainParams::preset("ratio1").unwrap());
}

#[test]
fn j_k_select_rows_and_wrap_around() {
    let mut a = app("ratio1");
    assert_eq!(a.field().label(), "z1");
    a.press(KeyCode::Char('k'));
    assert_eq!(a.field().label(), "stages");
    a.press(KeyCode::Char('k'));
    assert_eq!(a.field().label(), "steady");
    a.press(KeyCode::Char('j'));
    a.press(KeyCode::Char('j'));
    a.press(KeyCode::Char('j'));
    assert_eq!(a.field().label(), "z2");
    a.press_built(KeyCode::Right);
    assert_eq!(teeth(&a.s.study.params.teeth), [12, 25, 12, 24]);
    // 12/25 are coprime: the phasing range becomes g/z2 = 1/25
    assert!((a.s.study.theory.phase_range - 0.04).abs() < 1e-15);
}

/// A gear set's model is built once per accepted edit on the model worker: the edit asks for
/// it and clears every old result at once (new generations: stale messages are dropped); no
/// job starts for the old model meanwhile; the model's arrival starts the live simulation,
/// the steady state and the sweep (the map waits for the sweep).
#[test]
fn a_teeth_change_builds_its_model_on_the_worker_then_restarts_everything() {
    let mut a = app("ratio1");
    let g0 = a.s.results.generation;
    a.report(Report::Frame(frame(g0.sim)));
    assert!(a.s.results.live.is_some());
    a.select("z3");
    a.press(KeyCode::Right);
    let fx = a.take_effects();
    assert!(fx.model, "{fx:?}");
    assert!(
        !(fx.sim || fx.sweep || fx.point || fx.map),
        "jobs wait: {fx:?}"
    );
    assert_eq!(
        teeth(&a.s.study.params.teeth),
        [12, 24, 13, 24],
        "shown at once"
    );
    assert_eq!(
        teeth(&a.s.study.model.teeth),
        [12, 24, 12, 24],
        "the old model until built"
    );
    let g1 = a.s.results.generation;
    assert!(g1.sim > g0.sim && g1.sweep > g0.sweep && g1.map > g0.map && g1.point > g0.point);
    assert!(a.s.results.live.is_none(), "old frame cleared");
    // stale messages of every worker are dropped
    a.report(Report::Frame(frame(g0.sim)));
    assert!(a.s.results.live.is_none());
    a.report(Report::Sweep(SweepMsg::Cell {
        generation: g0.sweep,
        pass: 0,
        points: 12,
        cell: cell(0),
    }));
    assert!(a.s.results.sweep.partial.is_empty());
    map_cell(&mut a, g0.map, cell(3));
    assert_eq!(a.s.results.map.done, 0);
    let s = a.screen(120, 40);
    assert!(s.contains("Parameters · building..."), "{s}");
    assert!(
        s.contains("waiting for the model of the new gear set"),
        "{s}"
    );
    a.build_model();
    let fx = a.take_effects();
    assert!(fx.sim && fx.sweep && fx.point && !fx.map, "{fx:?}");
    assert_eq!(teeth(&a.s.study.model.teeth), [12, 24, 13, 24]);
    let g2 = a.s.results.generation;
    a.report(Report::Frame(frame(g2.sim)));
    assert!(a.s.results.live.is_some());
    map_cell(&mut a, g2.map, cell(3));
    assert_eq!(a.s.results.map.done, 1);
}

/// A held key posts a model per press, but only the newest is taken: an older model arriving
/// late is dropped, and the gear set shown is the last one asked for.
#[test]
fn a_held_key_keeps_only_the_newest_model() {
    let mut a = app("ratio1");
    a.select("z1");
    let mut jobs = Vec::new();
    for _ in 0..5 {
        a.press(KeyCode::Right);
        jobs.push(a.s.model_job().unwrap());
    }
    assert_eq!(*a.s.study.params.teeth.gear(0), 17);
    // the first request's model arrives after the fifth was asked for: dropped
    let built = gearphase::tui::worker::model::Built::new(&jobs[0].params).unwrap();
    a.report(Report::Model(gearphase::tui::worker::model::ModelMsg {
        id: jobs[0].id,
        result: Ok(built),
    }));
    assert_eq!(
        *a.s.study.model.teeth.gear(0),
        12,
        "a stale model is not taken"
    );
    assert!(a.s.study.building.is_some());
    a.build_model();
    assert_eq!(*a.s.study.model.teeth.gear(0), 17);
    assert!(a.s.study.building.is_none());
}

/// The model worker's mailbox keeps only the newest gear set waiting: five posted while it
/// is busy are one model built.
#[test]
fn the_model_worker_builds_only_the_newest_gear_set_waiting() {
    use gearphase::tui::worker::model::{self, ModelJob};
    let mailbox: Latest<ModelJob> = Latest::default();
    let mut p = GearTrainParams::preset("ratio1").unwrap();
    for (id, z) in (1..=5).zip(13..) {
        *p.teeth.gear_mut(0) = z;
        mailbox.post(ModelJob {
            id,
            params: p.clone(),
        });
    }
    let (tx, rx) = crossbeam_channel::bounded(16);
    let handle = model::spawn(&mailbox, tx);
    let Report::Model(m) = rx.recv_timeout(Duration::from_secs(60)).unwrap() else {
        panic!("not a model");
    };
    assert_eq!(m.id, 5);
    assert_eq!(*m.result.unwrap().model.teeth.gear(0), 17);
    assert!(rx.recv_timeout(Duration::from_millis(300)).is_err());
    drop(mailbox);
    handle.join().unwrap();
}

/// A gear set within the ranges whose model the library refuses (here a contact ratio <= 1)
/// comes back to its row: the box reopens with the typed text and the library's message, and
/// the last model stays.
#[test]
fn a_model_the_library_refuses_is_shown_in_its_field() {
    let mut p = GearTrainParams::preset("ratio1").unwrap();
    p.addendum_coeff = 0.6;
    p.teeth = gear_set(&[13, 32, 24, 48]);
    let mut a = Dash::with(p.clone(), OperatingPoint::new(0.8, 0.0), quick());
    a.select("z1");
    a.type_value("12");
    assert_eq!(a.s.study.params, p, "back to the last valid gear set");
    assert_eq!(teeth(&a.s.study.model.teeth), [13, 32, 24, 48]);
    let edit = a.s.view.edit.clone().expect("the box is open again");
    assert_eq!(edit.text, "12");
    assert!(edit.refused);
    let m = a.message();
    assert!(
        m.contains("contact ratio") && m.contains("still editing z1"),
        "{m}"
    );
    assert_eq!(a.field().label(), "z1");
    let fx = a.take_effects();
    assert!(fx.sim && fx.sweep, "the old model's jobs again: {fx:?}");
}

#[test]
fn an_omega_change_restarts_the_sweep_but_keeps_the_map() {
    let mut a = app("ratio1");
    let g = a.s.results.generation.map;
    map_cell(&mut a, g, cell(0));
    let g0 = a.s.results.generation;
    a.select("Omega");
    a.press(KeyCode::Left);
    let g1 = a.s.results.generation;
    assert_eq!(g1.map, g0.map);
    assert!(g1.sweep > g0.sweep && g1.sim > g0.sim && g1.point > g0.point);
    assert_eq!(a.s.results.map.done, 1, "the map does not depend on Omega");
    // a phase change restarts the live simulation and the steady state only
    a.select("phase phi");
    a.press(KeyCode::Right);
    let g2 = a.s.results.generation;
    assert_eq!((g2.sweep, g2.map), (g1.sweep, g1.map));
    assert!(g2.sim > g1.sim && g2.point > g1.point);
    let fx = a.take_effects();
    assert!(
        fx.sim && fx.sweep && fx.point && !fx.map && !fx.model,
        "{fx:?}"
    );
}

/// The map's Omega range follows the operating point: an Omega off it moves the map (a new
/// generation, the same ratio of its ends) and says so; a typed range stays put and the title
/// says the operating point is off it; `auto` follows again; a reversed range is refused.
#[test]
fn the_maps_omega_range_follows_omega_or_is_typed() {
    let mut a = app("ratio1");
    let g0 = a.s.results.generation.map;
    a.select("Omega");
    a.type_value("2.5");
    let r = a.s.study.map_range;
    assert!(r.contains(2.5) && r.follows, "{r:?}");
    assert!((r.hi / r.lo - 6.0).abs() < 0.1, "{r:?}");
    assert!(a.s.results.generation.map > g0);
    assert_eq!(a.s.results.map.omegas.first().copied(), Some(r.lo));
    assert!(
        a.message().contains("the map moved to Omega"),
        "{}",
        a.message()
    );
    a.select("map Omega");
    a.type_value("0.3-1.8");
    assert_eq!((a.s.study.map_range.lo, a.s.study.map_range.hi), (0.3, 1.8));
    assert!(!a.s.study.map_range.follows);
    a.select("Omega");
    a.type_value("2.4");
    assert!(
        a.message()
            .contains("Omega 2.4 is above the map's range 0.3-1.8")
    );
    a.s.view.focus_pane(Pane::Map);
    let s = a.screen(120, 40);
    assert!(s.contains("you: Omega 2.400 above the map"), "{s}");
    a.select("map Omega");
    a.type_value("1.8-0.3");
    assert!(
        a.message().contains("lower Omega must be below"),
        "{}",
        a.message()
    );
    a.press(KeyCode::Esc);
    a.type_value("auto");
    assert!(a.s.study.map_range.contains(2.4) && a.s.study.map_range.follows);
}

/// The map's ridge is worked out when a cell arrives, not when it is drawn: a column is
/// marked once complete, at its minimum (a V with one deep minimum, found here by brute
/// force), and the colour scale spans the cells so far.
#[test]
fn a_complete_map_column_marks_its_minimum_on_the_ridge() {
    let mut a = app("ratio1");
    let g = a.s.results.generation.map;
    let np = a.s.results.map.phases.len();
    let rms: Vec<f64> = (0..np)
        .map(|ip| 1.0 + (ip as f64 - 5.0).abs() / 10.0)
        .collect();
    let lowest = (0..np).min_by(|&i, &j| rms[i].total_cmp(&rms[j])).unwrap();
    let first = 2 * np;
    for (ip, &v) in rms.iter().enumerate() {
        assert!(
            a.s.results.map.layers[0].ridge.iter().all(|r| !r),
            "no ridge before the column is complete"
        );
        let mut c = cell(first + ip);
        c.rms = [v, 0.3].into();
        map_cell(&mut a, g, c);
    }
    let ridge = &a.s.results.map.layers[0].ridge;
    let marked: Vec<usize> = (0..ridge.len()).filter(|&i| ridge[i]).collect();
    assert_eq!(marked, vec![first + lowest]);
    let (lo, hi) = rms
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    assert_eq!(a.s.results.map.layers[0].range, Some([lo, hi]));
    a.s.view.focus_pane(Pane::Map);
    let s = a.screen(80, 24);
    let heat = a.hits.map_plot.expect("map drawn");
    let ridge_cells = s
        .lines()
        .skip(heat.y as usize)
        .take(heat.height as usize)
        .flat_map(|l| l.chars().skip(heat.x as usize).take(heat.width as usize))
        .filter(|&c| c == '•')
        .count();
    assert!(ridge_cells >= 1, "{s}");
}

/// A map cell whose steady-state verdict is not periodic carries `?` in the heat map, in
/// colour and under NO_COLOR, and the legend says what `?` means; a map without one has
/// neither. The legend's other pieces follow whole or not at all.
#[test]
fn a_map_cell_that_is_not_settled_is_marked_with_a_legend() {
    for mode in [ColorMode::Mono, ColorMode::TrueColor] {
        let mut a = app("ratio1");
        a.s.view.theme = Theme::new(mode);
        a.s.view.focus_pane(Pane::Map);
        let g = a.s.results.generation.map;
        let heat_marks = |a: &mut Dash, w, h| {
            let s = a.screen(w, h);
            let heat = a.hits.map_plot.expect("map drawn");
            let marks = s
                .lines()
                .skip(heat.y as usize)
                .take(heat.height as usize)
                .flat_map(|l| l.chars().skip(heat.x as usize).take(heat.width as usize))
                .filter(|&c| c == '?')
                .count();
            (s, marks)
        };
        map_cell(&mut a, g, cell(1));
        let (s, marks) = heat_marks(&mut a, 120, 40);
        assert_eq!(marks, 0, "{s}");
        assert!(!s.contains("verdict not periodic"), "{s}");
        let mut c = cell(0);
        c.verdict = gearphase::measure::Verdict::NotSettled;
        c.settled = false;
        map_cell(&mut a, g, c);
        for (w, h) in [(80, 24), (120, 40)] {
            let (s, marks) = heat_marks(&mut a, w, h);
            assert!(marks >= 1, "{mode:?} {w}x{h}: no mark\n{s}");
            assert!(
                s.contains("? verdict not periodic"),
                "{mode:?} {w}x{h}\n{s}"
            );
            let line = s
                .lines()
                .find(|l| l.contains("verdict not periodic"))
                .unwrap();
            let rest = line.split("verdict not periodic").nth(1).unwrap();
            let rest = rest.split(['│', '║']).next().unwrap().trim_end();
            // the scale in m/s, then the marks' keys, each whole
            let rest = match rest.find(" m/s)") {
                Some(i) => {
                    assert!(rest.starts_with(" ("), "{rest}");
                    &rest[i + 5..]
                }
                None => rest,
            };
            let whole = [
                "",
                " • optimum",
                " • optimum X you",
                " • optimum X you ^ resonance",
            ];
            assert!(
                whole.contains(&rest),
                "{w}x{h}: legend ends '{rest}'\n{line}"
            );
        }
    }
}

#[test]
fn typed_values_apply_and_phase_is_reduced_to_its_canonical_range() {
    let mut a = app("ratio1");
    a.select("Omega");
    a.type_value("1.25");
    assert_eq!(a.s.study.op.omega, 1.25);
    a.select("phase phi");
    a.type_value("0.6");
    // g/z2 = 0.5 for 12/24/12/24: 0.6 is the same system as 0.1
    assert!(
        (a.s.study.op.phase() - 0.1).abs() < 1e-12,
        "{}",
        a.s.study.op.phase()
    );
    a.select("load Tout");
    a.type_value("250");
    assert_eq!(a.s.study.params.torque_out_nm, 250.0);
    a.select("module");
    a.type_value("3.2");
    assert_eq!(a.s.study.model.params.module_mm, 3.2);
    a.select("face width");
    a.type_value("16");
    assert_eq!(a.s.study.model.params.face_width_mm, 16.0);
    let s = a.screen(120, 40);
    for row in [
        "module           3.20 mm",
        "face width       16.0 mm",
        "load Tout         250 N m",
    ] {
        assert!(s.contains(row), "{row}:\n{s}");
    }
}

#[test]
fn invalid_values_are_refused_in_place_with_the_library_message() {
    let mut a = app("ratio1");
    let before = (a.s.study.params.clone(), a.s.study.op);
    a.select("z1");
    a.type_value("3");
    let m = a.s.view.message.clone().expect("a refusal");
    assert!(m.error);
    assert!(
        m.text.contains("teeth z1") && m.text.contains("from 5 to 10000"),
        "{}",
        m.text
    );
    assert!(a.s.view.edit.is_some(), "the typed text stays for fixing");
    assert!(a.s.study.building.is_none(), "refused before any model");
    a.press(KeyCode::Esc);
    assert!(a.s.view.edit.is_none());
    a.select("Omega");
    a.type_value("-1");
    assert!(
        a.message().contains("invalid omega = -1"),
        "{}",
        a.message()
    );
    a.press(KeyCode::Esc);
    a.type_value("fast");
    assert!(a.message().contains("'fast'"));
    a.press(KeyCode::Esc);
    a.select("module");
    a.type_value("0");
    assert!(a.message().contains("module_mm"), "{}", a.message());
    a.press(KeyCode::Esc);
    a.select("zeta mesh");
    for _ in 0..3 {
        a.press(KeyCode::Char('H'));
        a.build_model();
    }
    assert!(a.message().contains("invalid zeta_m"), "{}", a.message());
    assert_eq!(
        a.s.study.params.zeta_m.first(),
        0.0,
        "stopped at the last valid value"
    );
    assert_eq!(a.s.study.op, before.1);
}

/// Omega values the command line refuses are refused in the field by the same library rule
/// (the operating point's, then the run limits every run checks): 1e-320 and 1e-7 never
/// reach a worker.
#[test]
fn omegas_the_command_line_refuses_are_refused_in_the_field() {
    let mut a = app("ratio1");
    let model = a.s.study.model.clone();
    for text in ["1e-320", "1e-7", "0", "1e400"] {
        a.select("Omega");
        a.press(KeyCode::Esc);
        a.take_effects();
        a.type_value(text);
        let m = a.message();
        assert!(m.contains("invalid omega"), "{text}: {m}");
        assert!(a.s.view.edit.is_some(), "{text}: the box stays");
        assert_eq!(a.s.study.op.omega, 0.8, "{text}");
        let fx = a.take_effects();
        assert!(!(fx.sim || fx.sweep || fx.point), "{text}: {fx:?}");
        // the library refuses the run itself the same way
        let op = OperatingPoint::new(text.parse().unwrap(), 0.0);
        let library = op
            .validate()
            .and_then(|_| gearphase::solve::cost::check_run(&model, op, &quick()));
        assert!(library.is_err(), "{text}");
        assert!(
            m.starts_with(&library.unwrap_err().to_string()),
            "{text}: {m}"
        );
    }
    a.press(KeyCode::Esc);
    // so is a start there, before anything is drawn
    let built = gearphase::tui::worker::model::Built::new(&model.params).unwrap();
    let start = gearphase::tui::State::new(built, OperatingPoint::new(1e-7, 0.0), quick());
    assert!(start.is_err());
}

#[test]
fn presets_load_on_keys_1_2_3() {
    let mut a = app("ratio1");
    a.press_built(KeyCode::Char('2'));
    assert_eq!(teeth(&a.s.study.params.teeth), [12, 25, 13, 24]);
    assert_eq!(a.s.study.theory.gcd, 1);
    assert!(a.take_effects().sim);
    a.press_built(KeyCode::Char('3'));
    assert_eq!(teeth(&a.s.study.params.teeth), [11, 24, 12, 23]);
    a.press_built(KeyCode::Char('1'));
    assert_eq!(teeth(&a.s.study.params.teeth), [12, 24, 12, 24]);
    assert!(a.message().contains("ratio1"), "{}", a.message());
}

#[test]
fn pause_help_export_and_focus_are_effects_and_view_changes() {
    let mut a = app("ratio1");
    a.press(KeyCode::Char('p'));
    assert!(a.s.view.paused);
    assert_eq!(a.take_effects().pause, Some(true));
    a.press(KeyCode::Char('?'));
    assert!(a.s.view.help.is_some());
    a.press(KeyCode::Char('x'));
    assert!(a.s.view.help.is_none(), "any key closes the help");
    a.press(KeyCode::Char('e'));
    assert!(a.take_effects().export);
    assert!(a.message().contains("exporting"), "{}", a.message());
    // a second export while the first is written is refused, not queued
    a.press(KeyCode::Char('e'));
    assert!(!a.take_effects().export);
    assert!(
        a.message().contains("still being written"),
        "{}",
        a.message()
    );
    a.press(KeyCode::Tab);
    assert_eq!(a.s.view.focus, Pane::Theory);
}

/// Esc never quits: it leaves the edit box, the help, the quit question, or clears the
/// message. `q` quits at once with the gear set it started with; after an edit not exported
/// it asks, and `q` again (or `y`) quits, `e` exports, another key stays. Ctrl+C quits at
/// once from anywhere.
#[test]
fn esc_never_quits_and_q_asks_before_losing_an_edited_gear_set() {
    use gearphase::tui::view::Exit;
    let mut a = app("ratio1");
    a.press(KeyCode::Esc);
    assert_eq!(a.s.view.exit, None);
    a.select("z1");
    a.type_value("13");
    assert_eq!(*a.s.study.params.teeth.gear(0), 13);
    for _ in 0..3 {
        a.press(KeyCode::Esc);
    }
    assert_eq!(
        a.s.view.exit, None,
        "Esc after an accepted edit does not quit"
    );
    a.press(KeyCode::Char('q'));
    assert_eq!(a.s.view.exit, None);
    assert_eq!(a.s.mode(), Mode::Question);
    let s = a.screen(80, 24);
    assert!(s.contains("quit? gear set 13/24/12/24 was edited"), "{s}");
    a.press(KeyCode::Esc);
    assert_eq!((a.s.mode(), a.s.view.exit), (Mode::Normal, None));
    a.press(KeyCode::Char('q'));
    a.press(KeyCode::Char('e'));
    assert!(a.take_effects().export, "e at the question exports");
    assert_eq!(a.s.mode(), Mode::Normal);
    // the export's report marks the gear set saved: q then quits at once
    let job = a.s.export_job(std::time::SystemTime::now());
    a.report(Report::Export(gearphase::tui::worker::export::ExportMsg {
        job: Box::new(job),
        result: Ok("exported".into()),
    }));
    a.press(KeyCode::Char('q'));
    assert_eq!(a.s.view.exit, Some(Exit::Quit));

    let mut b = app("ratio1");
    b.select("z1");
    b.type_value("13");
    b.press(KeyCode::Char('q'));
    b.press(KeyCode::Char('q'));
    assert_eq!(b.s.view.exit, Some(Exit::Quit), "q twice quits");
    let mut c = app("ratio1");
    c.press(KeyCode::Enter);
    c.key(KeyCode::Char('c'), KeyModifiers::CONTROL);
    assert_eq!(c.s.view.exit, Some(Exit::Quit), "Ctrl+C while typing");
    let mut d = app("ratio1");
    d.act(Action::Signal(15));
    assert_eq!(d.s.view.exit.map(Exit::code), Some(143), "128 + SIGTERM");
}

// ---------------------------------------------------------------- workers

fn recv_frame(frames: &Receiver<Report>) -> LiveFrame {
    loop {
        match frames.recv_timeout(Duration::from_secs(60)) {
            Ok(Report::Frame(f)) => return f,
            Ok(_) => {}
            Err(e) => panic!("the simulation worker answers: {e}"),
        }
    }
}

fn recv_measured(frames: &Receiver<Report>) -> LiveFrame {
    loop {
        let f = recv_frame(frames);
        if f.measured.is_some() || f.error.is_some() {
            return f;
        }
    }
}

/// The live view measures with the library's recorder from the same start: its first record
/// window is exactly what `steady_state` returns for the same (marching) settings.
#[test]
fn live_worker_first_measurement_is_the_libraries_steady_state() {
    let a = app("ratio1");
    let (tx, rx) = crossbeam_channel::bounded(16);
    let (ftx, frx) = crossbeam_channel::bounded(2);
    let handle = sim::spawn(rx, ftx);
    tx.send(SimCommand::Start(Box::new(a.s.sim_job()))).unwrap();
    let f = recv_measured(&frx);
    let m = f.measured.expect("measured");
    let reference = steady_state(
        &a.s.study.model,
        a.s.study.op,
        &a.s.study.settings.marching(),
    )
    .unwrap()
    .state;
    assert_eq!(m.state.rms, reference.rms);
    assert_eq!(m.state.impact, reference.impact);
    assert_eq!(m.window_start, reference.transient_cycles);
    assert!(!f.history.is_empty());
    // paused: no more frames
    tx.send(SimCommand::Pause).unwrap();
    while frx.recv_timeout(Duration::from_millis(200)).is_ok() {}
    assert!(
        frx.recv_timeout(Duration::from_millis(400)).is_err(),
        "a paused worker is silent"
    );
    tx.send(SimCommand::Quit).unwrap();
    handle.join().unwrap();
}

/// Only the newest parameter set is worked on: starts queued together count as the last one,
/// a pause holds the job until a resume, a start while a job runs replaces it at once (no frame
/// of the old job follows the new one's first), a stop silences it, and a quit ends the thread.
#[test]
fn live_worker_runs_only_the_newest_start_and_obeys_pause_resume_stop_and_quit() {
    let a = app("ratio1");
    let job = |generation| {
        SimCommand::Start(Box::new(SimJob {
            generation,
            ..a.s.sim_job()
        }))
    };
    let (tx, rx) = crossbeam_channel::bounded(16);
    let (ftx, frx) = crossbeam_channel::bounded(2);
    tx.send(SimCommand::Pause).unwrap();
    for g in [1, 2, 3] {
        tx.send(job(g)).unwrap();
    }
    let handle = sim::spawn(rx, ftx);
    assert!(
        frx.recv_timeout(Duration::from_millis(400)).is_err(),
        "paused: the job waits"
    );
    tx.send(SimCommand::Resume).unwrap();
    let f = recv_frame(&frx);
    assert_eq!(f.generation, 3, "the stale starts 1 and 2 never ran");
    tx.send(job(4)).unwrap();
    tx.send(job(5)).unwrap();
    let mut seen_5 = false;
    loop {
        let f = recv_frame(&frx);
        seen_5 |= f.generation == 5;
        if seen_5 {
            assert_eq!(f.generation, 5, "an old job after the newest started");
            if f.measured.is_some() {
                break;
            }
        } else {
            assert!(f.generation == 3 || f.generation == 4, "{}", f.generation);
        }
    }
    tx.send(SimCommand::Stop).unwrap();
    while frx.recv_timeout(Duration::from_millis(300)).is_ok() {}
    assert!(
        frx.recv_timeout(Duration::from_millis(400)).is_err(),
        "a stopped worker is silent"
    );
    tx.send(SimCommand::Quit).unwrap();
    handle.join().unwrap();
}

/// The phase-sweep worker reports exactly what `phase_sweep` computes, coarse pass first.
#[test]
fn sweep_worker_reports_the_library_phase_sweep_pass_by_pass() {
    let a = app("ratio1");
    let mailbox = Latest::default();
    let (otx, orx) = crossbeam_channel::bounded(64);
    sweep::spawn(&mailbox, otx, Default::default());
    let mut job = a.s.sweep_job(Cancel::new());
    job.passes = vec![4, 8];
    mailbox.post(job);
    let mut done = Vec::new();
    let mut cells = 0;
    while done.len() < 2 {
        match orx.recv_timeout(Duration::from_secs(60)).unwrap() {
            Report::Sweep(SweepMsg::Cell { .. }) => cells += 1,
            Report::Sweep(SweepMsg::Done { sweep, last, .. }) => done.push((sweep, last)),
            Report::Sweep(SweepMsg::Failed { error, .. }) => panic!("{error}"),
            other => panic!("{other:?}"),
        }
    }
    assert_eq!(cells, 12);
    assert_eq!(done[0].0.phase.len(), 4);
    assert!(!done[0].1 && done[1].1);
    let reference = phase_sweep(
        &a.s.study.model,
        0.8,
        8,
        SWEEP_TOLERANCE,
        &a.s.study.settings,
        &Cancel::new(),
        &|_: &GridCell, _: usize, _: usize| {},
    )
    .unwrap();
    assert_eq!(done[1].0.rms, reference.rms);
    assert_eq!(done[1].0.worth, reference.worth);
}

/// The steady-state worker's answer is the library's one steady state with the dashboard's
/// settings (auto by default), and the status bar says `settling...` until it arrives.
#[test]
fn the_status_verdict_is_the_librarys_steady_state_and_settles_once() {
    use gearphase::tui::results::PointView;
    use gearphase::tui::worker::point;
    let settings = SolveSettings {
        steady: gearphase::solve::Steady::Auto,
        ..SolveSettings::default()
    };
    let mut a = Dash::preset("ratio1", 0.8, settings);
    let s = a.screen(120, 40);
    assert!(s.lines().nth(38).unwrap().contains("settling..."), "{s}");
    let mailbox = Latest::default();
    let (tx, rx) = crossbeam_channel::bounded(4);
    point::spawn(&mailbox, tx);
    mailbox.post(a.s.point_job(Cancel::new()));
    let r = rx.recv_timeout(Duration::from_secs(60)).unwrap();
    a.report(r);
    let PointView::Settled(settled) = &a.s.results.point else {
        panic!("{:?}", a.s.results.point);
    };
    let library =
        gearphase::steady_state(&a.s.study.model, a.s.study.op, &a.s.study.settings).unwrap();
    assert_eq!(settled.outcome.state.rms, library.state.rms);
    assert_eq!(settled.outcome.path, library.path);
    let want = format!(
        "RMS {:.3}/{:.3}",
        library.state.rms[0], library.state.rms[1]
    );
    let s = a.screen(120, 40);
    let status = s.lines().nth(38).unwrap();
    assert!(
        status.contains(&want) && !status.contains("settling"),
        "{status}"
    );
    // the RMS in m/s beside it: b1 wn u'
    let u = gearphase::units::Units::of(&a.s.study.model);
    let ms = format!("{:.3}", u.velocity_m_per_s(library.state.rms[0]));
    assert!(status.contains(&format!("({ms}/")), "{ms} in {status}");
    // a later live frame does not change the verdict or the RMS (only the live run's words)
    let g = a.s.results.generation.sim;
    a.report(Report::Frame(frame(g)));
    let settled = |line: &str| line.split(" · orbit").next().unwrap().to_string();
    let s = a.screen(120, 40);
    assert_eq!(settled(s.lines().nth(38).unwrap()), settled(status));
}

// ---------------------------------------------------------------- rendering

#[test]
fn full_layout_at_120x40_shows_every_pane_and_the_ratio1_theory() {
    let mut a = app("ratio1");
    let s = a.screen(120, 40);
    for title in [
        "Parameters",
        "Theory",
        "Time response",
        "Phasing diagram",
        "Spectrum",
        "RMS vs phase",
        "Map",
    ] {
        assert!(s.contains(title), "missing {title}:\n{s}");
    }
    assert!(s.contains("g/z2 = 0.5000"), "{s}");
    assert!(s.contains("12  not coprime"), "{s}");
    assert!(s.contains("I 1.511  II 1.511"), "{s}");
    assert!(s.contains("12/24/12/24"));
    assert!(s.contains("2 stage-I cycles"), "system period: {s}");
    assert!(s.contains("Omega           0.800"), "{s}");
    assert!(
        s.contains("steady           auto") || s.contains("steady          march"),
        "{s}"
    );
    assert!(s.contains("? help"), "key hints: {s}");
    // every row of a two-stage train is on screen at 120x40
    for field in a.s.rows() {
        assert!(
            s.contains(&format!(" {:<11}", field.label())),
            "{field:?}:\n{s}"
        );
    }
}

/// The numbers after `label` on a screen line, up to the pane's right border.
fn listed_after(line: &str, label: &str) -> Vec<f64> {
    let rest = &line[line.find(label).expect("label on the line") + label.len()..];
    let rest = rest.split(['│', '║', '(']).next().unwrap_or("");
    rest.split_whitespace()
        .map(|t| t.parse().unwrap_or_else(|_| panic!("{t:?} in {line}")))
        .collect()
}

/// Distance of two phases on the circle of circumference `range`.
fn circular_distance(a: f64, b: f64, range: f64) -> f64 {
    let d = (a - b).rem_euclid(range);
    d.min(range - d)
}

/// The library's phase sweep of `n` points at the dashboard's model and Omega 0.8.
fn library_sweep(a: &Dash, n: usize, settings: &SolveSettings) -> gearphase::sweep::PhaseSweep {
    phase_sweep(
        &a.s.study.model,
        0.8,
        n,
        SWEEP_TOLERANCE,
        settings,
        &Cancel::new(),
        &|_: &GridCell, _: usize, _: usize| {},
    )
    .unwrap()
}

fn finished_sweep(a: &mut Dash, sweep: gearphase::sweep::PhaseSweep) {
    let g = a.s.results.generation.sweep;
    a.report(Report::Sweep(SweepMsg::Done {
        generation: g,
        pass: 1,
        last: true,
        sweep: Arc::new(sweep),
    }));
}

/// The RMS pane lists the optimal phases of the sweep: checked against the sweep's own RMS
/// values by brute force here, every phase listed is within half a grid step (the parabola
/// refinement) of a circular local minimum of the grid, and the lowest grid point is listed.
#[test]
fn the_rms_pane_lists_the_optimal_phases_of_the_sweep() {
    let mut a = app("ratio1");
    let settings = SolveSettings {
        transient_cycles: 60,
        record_cycles: 4,
        ..quick()
    };
    let n = 12;
    let sweep = library_sweep(&a, n, &settings);
    let range = a.s.study.model.phasing.phase_range();
    let step = range / n as f64;
    let th = a.s.view.theme;
    let curves = [
        (th.stage_label(0), sweep.rms[0].clone()),
        (th.stage_label(1), sweep.rms[1].clone()),
    ];
    finished_sweep(&mut a, sweep);
    let s = a.screen(120, 40);
    assert!(s.contains("12 points"), "{s}");
    for (name, rms) in curves {
        let label = format!("optimal {name}: ");
        let line = s
            .lines()
            .find(|l| l.contains(&label))
            .unwrap_or_else(|| panic!("no {label}(phase matters for ratio1 at 0.8):\n{s}"));
        let listed = listed_after(line, &label);
        assert!(!listed.is_empty(), "{line}");
        let phase = |i: usize| i as f64 * step;
        let local_minima: Vec<usize> = (0..n)
            .filter(|&i| rms[i] <= rms[(i + n - 1) % n] && rms[i] <= rms[(i + 1) % n])
            .collect();
        let near = |p: f64, i: usize| circular_distance(p, phase(i), range) <= 0.5 * step + 1e-4;
        for &p in &listed {
            assert!(
                local_minima.iter().any(|&i| near(p, i)),
                "{name}: {p} is not at a grid minimum {local_minima:?} of {rms:?}"
            );
        }
        let lowest = (0..n).min_by(|&i, &j| rms[i].total_cmp(&rms[j])).unwrap();
        assert!(
            listed.iter().any(|&p| near(p, lowest)),
            "{name}: the lowest point phi = {} is not listed in {listed:?}",
            phase(lowest)
        );
    }
}

#[test]
fn compact_layout_at_80x24_uses_tabs_and_never_garbles() {
    let mut a = app("ratio1");
    let s = a.screen(80, 24);
    assert!(s.contains("Parameters") && s.contains("Theory"), "{s}");
    for tab in ["Time", "Phasing", "Spectrum", "RMS/phase", "Map"] {
        assert!(s.contains(tab), "tab {tab}:\n{s}");
    }
    assert!(s.contains("Time response"));
    assert!(s.contains("g/z2 = 0.5000"));
    for _ in 0..5 {
        a.press(KeyCode::Tab);
    }
    assert_eq!(a.s.view.focus, Pane::Rms);
    let s = a.screen(80, 24);
    assert!(s.contains("at Omega 0.800"), "{s}");
    assert!(!s.contains("Time response"));
    // a click on a tab shows that view
    let (_, r) = *a.hits.tabs.iter().find(|(p, _)| *p == Pane::Map).unwrap();
    a.click(r.x + 1, r.y);
    let s = a.screen(80, 24);
    assert!(s.contains("Map RMS"), "{s}");
}

#[test]
fn compact_theory_pane_says_what_it_shows_and_scrolls_when_focused() {
    let mut a = app("ratio1");
    // 80x24: the theory pane has 6 rows for its 12 lines
    let s = a.screen(80, 24);
    assert!(s.contains("Theory 1-6/12 Up/Down"), "{s}");
    assert!(s.contains("teeth"), "{s}");
    assert!(!s.contains("phase matters"), "{s}");
    let selected = a.s.view.selected;
    a.press(KeyCode::Tab);
    assert_eq!(a.s.view.focus, Pane::Theory);
    for _ in 0..9 {
        a.press(KeyCode::Down);
    }
    assert_eq!(a.s.view.selected, selected);
    assert_eq!(a.s.view.theory_scroll, 6, "clamped to the hidden lines");
    let s = a.screen(80, 24);
    assert!(s.contains("Theory 7-12/12 Up/Down"), "{s}");
    assert!(s.contains("phase matters"), "{s}");
    assert!(!s.contains("g/z2 = 0.5000"), "{s}");
    a.press(KeyCode::Char('k'));
    let s = a.screen(80, 24);
    assert!(s.contains("Theory 6-11/12 Up/Down"), "{s}");
    let s = a.screen(120, 40);
    assert!(
        s.contains("phase matters") && s.contains("g/z2 = 0.5000"),
        "{s}"
    );
    assert!(!s.contains("Up/Down"), "{s}");
}

/// The compact Parameters pane shows the rows around the selection and says which.
#[test]
fn compact_parameters_pane_scrolls_to_its_selected_row() {
    let mut a = app("ratio1");
    let s = a.screen(80, 24);
    let total = a.s.rows().len() + 1;
    assert!(s.contains(&format!("Parameters 1-12/{total}")), "{s}");
    a.select("steady");
    let s = a.screen(80, 24);
    assert!(s.contains(" steady "), "{s}");
    assert!(!s.contains(" z1 "), "{s}");
}

/// The status bar fits 80 columns: pieces go short, then are left out, in a fixed order so the
/// steady-state verdict stands first and the impact regime and the RMS stay on screen, no
/// piece cut at the edge; the key hints are the keymap's, as many whole as fit. At 120
/// columns the long words are back.
#[test]
fn status_bar_shortens_to_fit_80_columns_and_keeps_the_rms() {
    use gearphase::tui::worker::point::{PointMsg, Settled};
    let mut a = Dash::preset("ratio1", 0.8, SolveSettings::default());
    let outcome =
        gearphase::steady_state(&a.s.study.model, a.s.study.op, &a.s.study.settings).unwrap();
    let verdict = gearphase::measure::steady_verdict(&outcome.state);
    let rms = outcome.state.rms.clone();
    let g = a.s.results.generation.point;
    a.report(Report::Point(PointMsg {
        generation: g,
        result: Ok(Arc::new(Settled { outcome, verdict })),
    }));
    let want = format!("RMS {:.3}/{:.3}", rms[0], rms[1]);
    let strict = |status: &str, w: usize| {
        let words = status.split(" · ").nth(1).unwrap_or_default();
        let ok = match verdict.verdict {
            gearphase::measure::Verdict::Periodic => words.starts_with("period"),
            _ => words.to_lowercase().starts_with("not "),
        };
        assert!(ok, "verdict not first: {status}");
        assert!(
            status.trim_end().chars().count() < w,
            "cut at the edge: {status}"
        );
        assert!(!status.trim_end().ends_with('·'), "{status}");
    };
    let s = a.screen(80, 24);
    let lines: Vec<&str> = s.lines().collect();
    let (status, hints) = (lines[22], lines[23]);
    strict(status, 80);
    assert!(status.contains(&want), "{status}");
    assert!(status.contains("impact I "), "{status}");
    assert!(
        !status.contains("cyc/s") && !status.contains("-sided"),
        "{status}"
    );
    assert_eq!(
        hints.trim(),
        gearphase::tui::keymap::hints(Mode::Normal, 79),
        "{hints}"
    );
    assert!(
        hints.contains("Tab pane") && hints.contains("? help"),
        "{hints}"
    );
    assert!(s.contains("15.000 deg shaft"), "{s}");
    let s = a.screen(120, 40);
    let lines: Vec<&str> = s.lines().collect();
    let (status, hints) = (lines[38], lines[39]);
    strict(status, 120);
    assert!(
        status.contains(&want) && status.contains("orbit"),
        "{status}"
    );
    assert!(
        status.contains("impact I ") && status.contains(" m/s)"),
        "{status}"
    );
    assert!(
        hints.contains("H/L coarse") && hints.contains("o optimal"),
        "{hints}"
    );
    assert!(s.contains("15.000 deg gear 3 vs 2"), "{s}");
}

/// A refusal longer than a line is wrapped at spaces in the status area (never cut in a word)
/// and every pane title fits its border whole, at 80x24 and 120x40, with and without colour.
#[test]
fn messages_wrap_and_titles_fit_whole_at_80_and_120_columns() {
    for mode in [ColorMode::Mono, ColorMode::Ansi16] {
        let mut a = app("ratio1");
        a.s.view.theme = Theme::new(mode);
        a.select("Omega");
        a.type_value("1e-7");
        let m = a.s.view.message.clone().unwrap();
        assert!(m.text.len() > 120, "a long message: {}", m.text);
        for (w, h) in [(80u16, 24u16), (120, 40)] {
            let s = a.screen(w, h);
            let rows = gearphase::tui::panes::status::rows(&a.s, w) as usize;
            let shown: Vec<&str> = s.lines().skip(h as usize - rows + 1).collect();
            let joined = shown.join(" ");
            let words = joined.split_whitespace().collect::<Vec<_>>().join(" ");
            assert!(
                words.contains(
                    &format!("refused: {}", m.text)
                        .split_whitespace()
                        .collect::<Vec<_>>()
                        .join(" ")
                ),
                "{w}x{h}: the message is not whole:\n{s}"
            );
            for line in &shown {
                assert!(line.trim_end().chars().count() < w as usize, "{line}");
            }
            for (pane, r) in a.hits.panes.clone() {
                let top: String = s
                    .lines()
                    .nth(r.y as usize)
                    .unwrap()
                    .chars()
                    .skip(r.x as usize)
                    .take(r.width as usize)
                    .collect();
                let corner = top.chars().last().unwrap();
                assert!(
                    matches!(corner, '┐' | '╗'),
                    "{w}x{h} {pane:?}: title runs over the corner: {top}"
                );
            }
        }
    }
}

/// Below the compact layout's minimum (in either direction) the screen says the terminal is
/// too small, its size and the size needed, help open or not; at the minimum the compact
/// layout is drawn.
#[test]
fn tiny_terminal_says_it_is_too_small() {
    let (w, h) = COMPACT_MIN;
    let need = format!("Need at least {w}x{h}");
    let mut a = app("ratio1");
    for (tw, th) in [(w - 1, h), (w, h - 1), (40, 12)] {
        for help in [false, true] {
            if help {
                a.press(KeyCode::Char('?'));
            }
            let s = a.screen(tw, th);
            let text = s.split_whitespace().collect::<Vec<_>>().join(" ");
            assert!(
                text.contains(&format!("terminal too small: {tw}x{th}.")),
                "{s}"
            );
            assert!(text.contains(&need), "{s}");
            assert!(!s.contains("Parameters"), "{s}");
            a.s.view.help = None;
        }
    }
    let s = a.screen(w, h);
    assert!(!s.contains("too small"), "{s}");
    for title in ["Parameters", "Theory", "Time response"] {
        assert!(s.contains(title), "{title} at {w}x{h}:\n{s}");
    }
    assert!(s.contains("? help"), "key hints at {w}x{h}:\n{s}");
    let _ = a.screen(1, 1);
}

/// Every help page fits 80x24 unscrolled (its last line and the footer on screen), and the
/// key pages list every row of the keymap, the one table keys are dispatched from.
#[test]
fn help_pages_fit_80x24_and_list_every_row_of_the_keymap() {
    use gearphase::tui::panes::help::{page_lines, pages};
    let mut a = app("ratio1");
    a.press(KeyCode::Char('?'));
    let mut all = String::new();
    for (i, page) in pages().iter().enumerate() {
        assert_eq!(a.s.view.help.unwrap().page, i);
        let s = a.screen(80, 24);
        assert!(s.contains(&format!("Help: {}", page.title())), "{s}");
        assert!(
            s.contains(&format!("page {}/{}", i + 1, pages().len())),
            "{s}"
        );
        assert!(
            !s.contains("Up/Down 1/"),
            "page {i} needs scrolling at 80x24:\n{s}"
        );
        let lines = page_lines(*page, &a.s);
        let last = lines.last().unwrap().to_string();
        let words: Vec<&str> = last.split_whitespace().collect();
        let end = words[words.len().saturating_sub(3)..].join(" ");
        let flat_screen = s.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(
            flat_screen.contains(&end),
            "last line of page {i} cut off:\n{s}"
        );
        all.push_str(&s);
        a.press(KeyCode::Right);
    }
    assert_eq!(
        a.s.view.help.unwrap().page,
        0,
        "Right wraps to the first page"
    );
    let flat = all.split_whitespace().collect::<Vec<_>>().join(" ");
    for row in KEYMAP {
        assert!(all.contains(row.keys), "help lacks {}", row.keys);
        let what: String = row
            .what
            .split_whitespace()
            .take(4)
            .collect::<Vec<_>>()
            .join(" ");
        assert!(flat.contains(&what), "help lacks '{}'", row.what);
    }
    assert!(
        all.contains("Help: Branch view") && all.contains("▲ PD"),
        "{all}"
    );
    a.press(KeyCode::Char('x'));
    assert!(a.s.view.help.is_none(), "other keys close it");
}

/// Every binding of the keymap does what its row says it does: each input of a row maps to
/// its action in the row's modes, and no key means two things in one mode.
#[test]
fn no_key_is_bound_twice_in_one_mode() {
    use gearphase::tui::keymap::Input;
    for mode in [Mode::Normal, Mode::Editing, Mode::Help, Mode::Question] {
        let inputs: Vec<Input> = rows(mode)
            .flat_map(|r| r.inputs.iter().map(|(i, _)| *i))
            .filter(|i| !matches!(i, Input::Other | Input::Char))
            .collect();
        for (k, i) in inputs.iter().enumerate() {
            assert!(!inputs[k + 1..].contains(i), "{mode:?}: {i:?} bound twice");
        }
    }
}

/// `?` opens the page of the focused pane; `w` the warnings, which a set with warnings lists.
/// The phasing page quotes the title as the pane draws it.
#[test]
fn help_opens_on_the_focused_pane_and_w_shows_the_warnings() {
    let mut a = app("ratio1");
    a.s.view.focus_pane(Pane::Phasing);
    a.press(KeyCode::Char('?'));
    let s = a.screen(80, 24);
    assert!(s.contains("Help: Phasing diagram"), "{s}");
    let (phi, ahead) = gearphase::tui::panes::phasing::title_words(0.1, 0.5, 0.2);
    assert!(s.contains(&format!("\"{phi}: {ahead}\"")), "{s}");
    assert!(s.contains("▀ stage I high only"), "{s}");
    a.press(KeyCode::Esc);
    a.press(KeyCode::Char('w'));
    let s = a.screen(80, 24);
    assert!(s.contains("Help: Warnings of this gear set"), "{s}");
    let n = a.s.study.theory.warnings.len();
    if n > 0 {
        assert!(s.contains(&format!("{n} warnings")), "{s}");
        let first: String = a.s.study.theory.warnings[0]
            .message
            .chars()
            .take(30)
            .collect();
        assert!(s.contains(&first), "{first}:\n{s}");
    } else {
        assert!(s.contains("No warnings"), "{s}");
    }
}

#[test]
fn help_text_lines_fit_the_popup_at_80_columns() {
    use gearphase::tui::panes::help_text::*;
    let pages = [
        params(),
        THEORY.iter().map(|l| l.to_string()).collect(),
        time(),
        phasing(),
        spectrum(),
        rms(),
        map(),
        branch(),
        stiffness(),
        status(),
    ];
    for page in pages {
        assert!(page.len() <= 21, "{} lines: {page:?}", page.len());
        for line in &page {
            assert!(line.chars().count() <= 76, "too wide: {line}");
        }
    }
}

/// docs/dashboard.md's keys table is the keymap's: every row, in its words.
#[test]
fn dashboard_doc_lists_every_row_of_the_keymap() {
    let docs =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/dashboard.md")).unwrap();
    for row in KEYMAP {
        let line = format!("| {} | {} |", row.keys, row.what);
        assert!(
            docs.contains(&line),
            "docs/dashboard.md lacks the key row {line}"
        );
    }
}

#[test]
fn refusal_is_shown_in_the_status_area_with_the_text_in_its_box() {
    let mut a = app("ratio1");
    a.select("Omega");
    a.type_value("0");
    let s = a.screen(120, 40);
    assert!(s.contains("refused: invalid omega = 0"), "{s}");
    assert!(s.contains("> 0_"), "the typed text stays: {s}");
}

#[test]
fn clicks_on_the_rms_curve_and_the_map_move_the_operating_point() {
    let mut a = app("ratio1");
    let sweep = library_sweep(&a, 4, &quick());
    finished_sweep(&mut a, sweep);
    let _ = a.screen(120, 40);
    let r = a.hits.rms_plot.expect("rms plot drawn");
    a.click(r.x + r.width / 2, r.y + 1);
    assert!(
        (a.s.study.op.phase() - 0.25).abs() < 0.5 / r.width as f64,
        "{}",
        a.s.study.op.phase()
    );
    assert_eq!(a.s.view.focus, Pane::Rms);
    let _ = a.screen(120, 40);
    let m = a.hits.map_plot.expect("map drawn");
    a.click(m.x, m.y + m.height - 1);
    assert!(
        (a.s.study.op.omega - 0.3).abs() < 1.5 / m.width as f64 * 1.5,
        "{}",
        a.s.study.op.omega
    );
    assert!(
        a.s.study.op.phase() < 0.5 / m.height as f64,
        "{}",
        a.s.study.op.phase()
    );
    assert_eq!(a.s.view.focus, Pane::Map);
    // the wheel steps the selected row; while typing it is refused
    a.select("Omega");
    let before = a.s.study.op.omega;
    a.mouse(MouseEventKind::ScrollUp, 1, 1);
    assert!((a.s.study.op.omega - before - 0.01).abs() < 1e-9);
}

// ---------------------------------------------------------------- property test

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    #[derive(Debug, Clone)]
    enum Ev {
        Key(KeyCode, bool),
        Resize(u16, u16),
        Click(u16, u16),
    }

    fn key() -> impl Strategy<Value = KeyCode> {
        prop_oneof![
            Just(KeyCode::Up),
            Just(KeyCode::Down),
            Just(KeyCode::Left),
            Just(KeyCode::Right),
            Just(KeyCode::Enter),
            Just(KeyCode::Esc),
            Just(KeyCode::Backspace),
            Just(KeyCode::Tab),
            Just(KeyCode::BackTab),
            prop::sample::select(
                "hjklHL123?pouer[]-.0123456789e+x qybK"
                    .chars()
                    .collect::<Vec<_>>()
            )
            .prop_map(KeyCode::Char),
        ]
    }

    fn ev() -> impl Strategy<Value = Ev> {
        prop_oneof![
            6 => (key(), any::<bool>()).prop_map(|(k, s)| Ev::Key(k, s)),
            1 => (1u16..200, 1u16..60).prop_map(|(w, h)| Ev::Resize(w, h)),
            1 => (0u16..200, 0u16..60).prop_map(|(x, y)| Ev::Click(x, y)),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
        #[test]
        fn random_keys_clicks_and_resizes_never_panic_or_leave_invalid_parameters(
            evs in prop::collection::vec(ev(), 1..60)
        ) {
            let mut a = app("ratio1");
            let (mut w, mut h) = (120u16, 40u16);
            for e in evs {
                match e {
                    Ev::Key(k, shift) => {
                        let m = if shift { KeyModifiers::SHIFT } else { KeyModifiers::NONE };
                        a.key(k, m);
                    }
                    Ev::Resize(nw, nh) => { w = nw; h = nh; }
                    Ev::Click(x, y) => a.click(x, y),
                }
                a.build_model();
                a.s.view.exit = None;
                let _ = a.screen(w, h);
                prop_assert!(Model::new(&a.s.study.params).is_ok());
                prop_assert!(a.s.study.op.validate().is_ok());
                let range = a.s.study.model.phasing.phase_range();
                prop_assert!(a.s.study.op.phase() >= 0.0 && a.s.study.op.phase() < range);
                prop_assert_eq!(&a.s.study.model.teeth, &a.s.study.params.teeth);
            }
        }
    }
}

#[test]
fn key_s_cycles_the_steady_state_mode_of_status_sweep_and_map() {
    use gearphase::solve::Steady;
    let mut a = Dash::preset(
        "ratio1",
        0.8,
        SolveSettings {
            steady: Steady::Auto,
            ..quick()
        },
    );
    assert!(a.screen(120, 40).contains("steady           auto"));
    let g = a.s.results.generation;
    a.press(KeyCode::Char('s'));
    assert_eq!(a.s.study.settings.steady, Steady::March);
    let g1 = a.s.results.generation;
    assert!(g1.point > g.point && g1.sweep > g.sweep && g1.map > g.map);
    assert_eq!(
        g1.sim, g.sim,
        "the live simulation marches whatever the mode"
    );
    a.press(KeyCode::Char('s'));
    assert_eq!(a.s.study.settings.steady, Steady::Shoot);
    a.press(KeyCode::Char('s'));
    assert_eq!(a.s.study.settings.steady, Steady::Auto);
    assert!(
        a.message()
            .contains("steady states of status, sweep and map: auto")
    );
}

// ---------------------------------------------------------------- branch view

/// Omega range of the branch tests: down from 0.8 past the period doubling at 0.789 (where
/// marching doubles) and the fold near 0.775.
const BRANCH_RANGE: [f64; 2] = [0.8, 0.75];

/// The branch worker's messages for ratio1 at phi 0 over [`BRANCH_RANGE`], computed once.
fn branch_messages() -> &'static [Report] {
    static MSGS: OnceLock<Vec<Report>> = OnceLock::new();
    MSGS.get_or_init(|| {
        let mut a = app("ratio1");
        a.s.results.branch.range = BRANCH_RANGE;
        let job = a.s.branch_job(Cancel::new());
        let (tx, rx) = crossbeam_channel::bounded(64);
        branch::run(&job, &tx);
        drop(tx);
        rx.iter().collect()
    })
}

fn branches_of(msgs: &[Report]) -> Vec<Arc<gearphase::orbit::continuation::Branch>> {
    msgs.iter()
        .filter_map(|m| match m {
            Report::Branch(BranchMsg::Branch { branch, .. }) => Some(branch.clone()),
            _ => None,
        })
        .collect()
}

/// A dashboard showing the branch view with the worker's branches delivered (at Omega 0.8).
fn app_with_branch() -> Dash {
    let mut a = app("ratio1");
    a.s.results.branch.range = BRANCH_RANGE;
    a.s.results.branch.started = true;
    for m in branch_messages() {
        a.report(m.clone());
    }
    a.press(KeyCode::Char('b'));
    a
}

#[test]
fn branch_worker_delivers_the_library_branch_and_the_switched_period_2() {
    let msgs = branch_messages();
    let branches = branches_of(msgs);
    assert!(
        matches!(msgs.last(), Some(Report::Branch(BranchMsg::Done { .. }))),
        "{msgs:?}"
    );
    let model = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
    let start = OperatingPoint::new(BRANCH_RANGE[0], 0.0);
    let marched = steady_state(&model, start, &quick().marching())
        .unwrap()
        .state;
    let library = continue_branch(
        &model,
        start,
        Parameter::Omega,
        BRANCH_RANGE,
        marched.poincare[0].fixed::<6>(),
        &BranchSettings::default(),
        &quick(),
    )
    .unwrap();
    assert_eq!(*branches[0].as_ref(), library);
    let pd = library
        .bifurcations
        .iter()
        .find(|b| b.kind == BifurcationKind::PeriodDoubling)
        .expect("a period doubling");
    assert!(
        (pd.point.point.omega - 0.789).abs() < 0.002,
        "{}",
        pd.point.point.omega
    );
    assert!(
        branches.iter().skip(1).any(|b| b.period_multiple == 2),
        "no switched period-2 branch"
    );
}

#[test]
fn branch_view_draws_the_curves_marks_legend_and_current_omega() {
    let mut a = app_with_branch();
    let s = a.screen(120, 40);
    assert!(s.contains("Branch RMS u1' vs Omega · phi 0.000"), "{s}");
    assert!(!s.contains("Map RMS"), "{s}");
    for glyph in ["▲", "◆", "·", "┊"] {
        assert!(s.contains(glyph), "no {glyph}:\n{s}");
    }
    for label in [
        "stable",
        "unstable",
        "fold",
        "PD",
        "NS",
        "grazing",
        "Omega 0.800",
        "m/s",
    ] {
        assert!(s.contains(label), "legend lacks {label}:\n{s}");
    }
    assert!(
        s.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)),
        "{s}"
    );
    let s = a.screen(80, 24);
    assert!(s.contains("│Branch") && s.contains("Branch RMS"), "{s}");
    a.press(KeyCode::Char('b'));
    let s = a.screen(120, 40);
    assert!(s.contains("Map RMS") && !s.contains("Branch RMS"), "{s}");
}

/// The orbit at the current Omega is named only once every branch has arrived (a switched
/// branch arriving later may hold the stable orbit the main one lacks), then read off them.
#[test]
fn status_bar_names_the_orbit_once_every_branch_is_in() {
    let msgs = branch_messages();
    let mut a = app("ratio1");
    a.s.results.branch.range = BRANCH_RANGE;
    a.s.results.branch.started = true;
    // the main branch alone: at 0.8 its period-1 orbit is unstable, but a switched stable
    // period-2 one follows: nothing is said yet
    a.report(msgs[0].clone());
    let s = a.screen(120, 40);
    assert!(
        s.lines().nth(38).unwrap().contains("orbit: computing"),
        "{s}"
    );
    for m in &msgs[1..] {
        a.report(m.clone());
    }
    let s = a.screen(120, 40);
    let status = s.lines().nth(38).unwrap();
    assert!(status.contains("period-2 after PD at 0.789"), "{status}");
    a.select("Omega");
    a.type_value("0.77");
    assert_eq!(a.s.results.branch.branches.len(), branches_of(msgs).len());
    let s = a.screen(120, 40);
    let status = s.lines().nth(38).unwrap();
    assert!(status.contains("period-1 stable |mu| 0."), "{status}");
    // at 80 columns, beside `settling...`, the orbit takes its short form
    let s = a.screen(80, 24);
    let status = s.lines().nth(22).unwrap();
    assert!(status.contains("P1 stable"), "{status}");
    assert!(status.chars().count() <= 80);
}

#[test]
fn branch_view_says_it_is_computing_and_a_new_phase_replaces_the_branch() {
    let mut a = app("ratio1");
    a.press(KeyCode::Char('b'));
    let s = a.screen(120, 40);
    assert!(s.contains("computed once the phase sweep is done"), "{s}");
    let g = a.s.results.generation.sweep;
    let sweep = library_sweep(&a, 4, &quick());
    a.report(Report::Sweep(SweepMsg::Done {
        generation: g,
        pass: 1,
        last: true,
        sweep: Arc::new(sweep),
    }));
    let fx = a.take_effects();
    assert!(fx.branch && fx.map, "the sweep done starts them: {fx:?}");
    let s = a.screen(120, 40);
    assert!(s.contains("computing the branch"), "{s}");
    assert!(
        s.lines().nth(38).unwrap().contains("orbit: computing"),
        "{s}"
    );
    let old = a.s.results.generation.branch;
    a.select("phase phi");
    a.press(KeyCode::Right);
    assert_eq!(a.s.results.generation.branch, old + 1);
    assert!(a.s.results.branch.branches.is_empty());
    assert!(a.take_effects().branch, "a new phase asks for a new branch");
    for m in branch_messages() {
        a.report(m.clone());
    }
    assert!(
        a.s.results.branch.branches.is_empty(),
        "the old generation's are dropped"
    );
    let job = a.s.branch_job(Cancel::new());
    assert_eq!(job.generation, old + 1);
    assert_eq!(job.phase, a.s.study.op.phase());
}

#[test]
fn branch_worker_skips_a_cancelled_job_and_runs_the_newest() {
    let mailbox = Latest::default();
    let (tx, rx) = crossbeam_channel::bounded(64);
    let handle = branch::spawn(&mailbox, tx);
    let mut a = app("ratio1");
    a.s.results.branch.range = BRANCH_RANGE;
    let stale = Cancel::new();
    let old = a.s.branch_job(stale.clone());
    stale.cancel();
    mailbox.post(old);
    a.s.results.generation.branch += 1;
    mailbox.post(a.s.branch_job(Cancel::new()));
    let mut got = Vec::new();
    loop {
        let m = rx
            .recv_timeout(Duration::from_secs(120))
            .expect("a message");
        let done = matches!(
            m,
            Report::Branch(BranchMsg::Done { .. } | BranchMsg::Failed { .. })
        );
        got.push(m);
        if done {
            break;
        }
    }
    drop(mailbox);
    handle.join().unwrap();
    for m in &got {
        let Report::Branch(
            BranchMsg::Branch { generation, .. }
            | BranchMsg::Done { generation }
            | BranchMsg::Failed { generation, .. },
        ) = m
        else {
            panic!("{m:?}");
        };
        assert_eq!(*generation, a.s.results.generation.branch, "{got:?}");
    }
}

/// The gear set's teeth in gear order.
fn teeth(t: &gearphase::stage::PerStage<gearphase::stage::Pair<u32>>) -> Vec<u32> {
    t.gears().copied().collect()
}

/// Teeth given in gear order as the per-stage pairs.
fn gear_set(z: &[u32]) -> gearphase::stage::PerStage<gearphase::stage::Pair<u32>> {
    gearphase::stage::PerStage::from_gears(z.to_vec()).unwrap()
}
