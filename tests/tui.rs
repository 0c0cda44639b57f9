//! The dashboard without a terminal: app-state tests (keys, refusals, presets, generations),
//! the workers against the library functions they wrap, rendering on ratatui's `TestBackend`
//! at 120x40, 80x24, the smallest size drawn and below it (asserting what a person reads), and
//! a property test of random keys, clicks and resizes.
#![cfg(feature = "tui")]

mod tui_support;
use tui_support::{press, quick, screen, select};

use std::sync::{Arc, OnceLock};
use std::time::Duration;

use gearphase::orbit::continuation::{BifurcationKind, BranchSettings, Parameter, continue_branch};
use gearphase::params::GearTrainParams;
use gearphase::sweep::{GridCell, phase_sweep};
use gearphase::tui::App;
use gearphase::tui::app::{Pane, SWEEP_TOLERANCE};
use gearphase::tui::keys::{KEY_HELP, on_key, on_mouse};
use gearphase::tui::layout::COMPACT_MIN;
use gearphase::tui::theme::{ColorMode, Theme};
use gearphase::tui::worker::Cancel;
use gearphase::tui::worker::branch::{self, BranchMsg};
use gearphase::tui::worker::map::MapMsg;
use gearphase::tui::worker::sim::{self, LiveFrame, SimCommand, SimJob};
use gearphase::tui::worker::sweep::{self, SweepMsg};
use gearphase::{Model, OperatingPoint, SolveSettings, steady_state};
use ratatui::crossterm::event::{
    KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};

fn app(preset: &str) -> App {
    let mut a = App::new(
        GearTrainParams::preset(preset).unwrap(),
        OperatingPoint::new(0.8, 0.0),
        quick(),
    )
    .unwrap();
    a.theme = Theme::new(ColorMode::Mono);
    a.take_requests();
    a
}

fn press_shift(a: &mut App, code: KeyCode) {
    on_key(a, KeyEvent::new(code, KeyModifiers::SHIFT));
}

fn type_value(a: &mut App, text: &str) {
    press(a, KeyCode::Enter);
    for c in text.chars() {
        press(a, KeyCode::Char(c));
    }
    press(a, KeyCode::Enter);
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

// ---------------------------------------------------------------- app state

#[test]
fn arrows_and_hl_adjust_omega_by_fine_and_coarse_steps() {
    let mut a = app("ratio1");
    select(&mut a, "Omega");
    press(&mut a, KeyCode::Right);
    assert!((a.op.omega - 0.81).abs() < 1e-12, "{}", a.op.omega);
    press_shift(&mut a, KeyCode::Right);
    assert!((a.op.omega - 0.91).abs() < 1e-12);
    press(&mut a, KeyCode::Char('H'));
    press(&mut a, KeyCode::Char('h'));
    assert!((a.op.omega - 0.80).abs() < 1e-12);
    // the teeth and the rest of the gear set are untouched
    assert_eq!(a.params, GearTrainParams::preset("ratio1").unwrap());
}

#[test]
fn j_k_select_rows_and_wrap_around() {
    let mut a = app("ratio1");
    assert_eq!(a.field().label(), "z1");
    press(&mut a, KeyCode::Char('k'));
    assert_eq!(a.field().label(), "stiffness");
    press(&mut a, KeyCode::Char('j'));
    press(&mut a, KeyCode::Char('j'));
    assert_eq!(a.field().label(), "z2");
    press(&mut a, KeyCode::Right);
    assert_eq!(teeth(&a.params), [12, 25, 12, 24]);
    // 12/25 are coprime: the phasing range becomes g/z2 = 1/25
    assert!((a.theory.phase_range - 0.04).abs() < 1e-15);
}

#[test]
fn a_teeth_change_restarts_every_worker_and_discards_old_results() {
    let mut a = app("ratio1");
    let g0 = a.generation;
    assert!(a.on_frame(frame(g0.sim)));
    select(&mut a, "z3");
    press(&mut a, KeyCode::Right);
    let g1 = a.generation;
    assert!(g1.sim > g0.sim && g1.sweep > g0.sweep && g1.map > g0.map);
    assert!(a.live.is_none(), "old frame cleared");
    let r = a.take_requests();
    assert!(r.sim && r.sweep, "{r:?}");
    assert!(!r.map, "the map waits for the phase sweep");
    // stale messages of every worker are refused
    assert!(!a.on_frame(frame(g0.sim)));
    assert!(a.live.is_none());
    assert!(!a.on_sweep(SweepMsg::Cell {
        generation: g0.sweep,
        pass: 0,
        points: 12,
        cell: cell(0)
    }));
    assert!(a.sweep.partial.is_empty());
    assert!(!a.on_map(MapMsg::Cell {
        generation: g0.map,
        cell: cell(3)
    }));
    assert_eq!(a.map.done, 0);
    // current ones are accepted
    assert!(a.on_frame(frame(g1.sim)));
    assert!(a.on_map(MapMsg::Cell {
        generation: g1.map,
        cell: cell(3)
    }));
    assert_eq!(a.map.done, 1);
}

#[test]
fn an_omega_change_restarts_the_sweep_but_keeps_the_map() {
    let mut a = app("ratio1");
    assert!(a.on_map(MapMsg::Cell {
        generation: a.generation.map,
        cell: cell(0)
    }));
    let g0 = a.generation;
    select(&mut a, "Omega");
    press(&mut a, KeyCode::Left);
    assert_eq!(a.generation.map, g0.map);
    assert!(a.generation.sweep > g0.sweep && a.generation.sim > g0.sim);
    assert_eq!(a.map.done, 1, "the map does not depend on Omega");
    // a phase change restarts only the live simulation
    let g1 = a.generation;
    select(&mut a, "phase phi");
    press(&mut a, KeyCode::Right);
    assert_eq!((a.generation.sweep, a.generation.map), (g1.sweep, g1.map));
    assert!(a.generation.sim > g1.sim);
    let r = a.take_requests();
    assert!(r.sim && r.sweep && !r.map);
}

/// The map's optimal-phase ridge is worked out when a cell arrives, not when it is drawn: a
/// column is marked once complete, at its minimum (a V with one deep minimum, found here by
/// brute force), and the colour scale spans the cells so far.
#[test]
fn a_complete_map_column_marks_its_minimum_on_the_ridge() {
    let mut a = app("ratio1");
    let g = a.generation.map;
    let np = a.map.phases.len();
    // column 2: RMS u1' = 1 + |ip - 5| / 10 round the circle of phases
    let rms: Vec<f64> = (0..np)
        .map(|ip| 1.0 + (ip as f64 - 5.0).abs() / 10.0)
        .collect();
    let lowest = (0..np).min_by(|&i, &j| rms[i].total_cmp(&rms[j])).unwrap();
    let first = 2 * np;
    for (ip, &v) in rms.iter().enumerate() {
        assert!(
            a.map.ridge.iter().all(|r| !r),
            "no ridge before the column is complete"
        );
        let mut c = cell(first + ip);
        c.rms = [v, 0.3].into();
        assert!(a.on_map(MapMsg::Cell {
            generation: g,
            cell: c
        }));
    }
    let marked: Vec<usize> = (0..a.map.ridge.len()).filter(|&i| a.map.ridge[i]).collect();
    assert_eq!(marked, vec![first + lowest]);
    let (lo, hi) = rms
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    assert_eq!(a.map.rms_range, Some([lo, hi]));
    // the map view draws it in the heat map
    a.focus_pane(Pane::Map);
    let s = screen(&mut a, 80, 24);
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
/// neither.
#[test]
fn a_map_cell_that_is_not_settled_is_marked_with_a_legend() {
    for mode in [ColorMode::Mono, ColorMode::TrueColor] {
        let mut a = app("ratio1");
        a.theme = Theme::new(mode);
        a.focus_pane(Pane::Map);
        let g = a.generation.map;
        let heat_marks = |a: &mut App, w, h| {
            let s = screen(a, w, h);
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
        assert!(a.on_map(MapMsg::Cell {
            generation: g,
            cell: cell(1)
        }));
        let (s, marks) = heat_marks(&mut a, 120, 40);
        assert_eq!(marks, 0, "{s}");
        assert!(!s.contains("verdict not periodic"), "{s}");
        let mut c = cell(0);
        c.verdict = gearphase::measure::Verdict::NotSettled;
        c.settled = false;
        assert!(a.on_map(MapMsg::Cell {
            generation: g,
            cell: c
        }));
        for (w, h) in [(80, 24), (120, 40)] {
            let (s, marks) = heat_marks(&mut a, w, h);
            assert!(marks >= 1, "{mode:?} {w}x{h}: no mark\n{s}");
            assert!(
                s.contains("? verdict not periodic"),
                "{mode:?} {w}x{h}\n{s}"
            );
            // the marks' keys follow whole, or not at all: none is cut at the pane's edge
            let line = s
                .lines()
                .find(|l| l.contains("verdict not periodic"))
                .unwrap();
            let rest = line.split("verdict not periodic").nth(1).unwrap();
            let rest = rest.split(['│', '║']).next().unwrap().trim_end();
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
    select(&mut a, "Omega");
    type_value(&mut a, "1.25");
    assert_eq!(a.op.omega, 1.25);
    select(&mut a, "phase phi");
    type_value(&mut a, "0.6");
    // g/z2 = 0.5 for 12/24/12/24: 0.6 is the same system as 0.1
    assert!((a.op.phase - 0.1).abs() < 1e-12, "{}", a.op.phase);
    select(&mut a, "load Tout");
    type_value(&mut a, "250");
    assert_eq!(a.params.torque_out_nm, 250.0);
}

#[test]
fn invalid_values_are_refused_in_place_with_the_library_message() {
    let mut a = app("ratio1");
    let before = (a.params.clone(), a.op, a.generation);
    select(&mut a, "z1");
    type_value(&mut a, "3");
    let m = a.message.clone().expect("a refusal");
    assert!(m.error);
    assert!(
        m.text.contains("teeth z1") && m.text.contains("from 5 to 10000"),
        "{}",
        m.text
    );
    assert!(a.input.is_some(), "the typed text stays for fixing");
    press(&mut a, KeyCode::Esc);
    assert!(a.input.is_none());
    select(&mut a, "Omega");
    type_value(&mut a, "-1");
    assert!(
        a.message
            .as_ref()
            .unwrap()
            .text
            .contains("invalid omega = -1")
    );
    press(&mut a, KeyCode::Esc);
    type_value(&mut a, "fast");
    assert!(a.message.as_ref().unwrap().text.contains("'fast'"));
    press(&mut a, KeyCode::Esc);
    select(&mut a, "zeta mesh");
    for _ in 0..3 {
        press(&mut a, KeyCode::Char('H'));
    }
    assert!(a.message.as_ref().unwrap().text.contains("invalid zeta_m"));
    assert_eq!(a.params.zeta_m, 0.0, "stopped at the last valid value");
    a.params.zeta_m = before.0.zeta_m;
    assert_eq!(a.op, before.1);
}

#[test]
fn presets_load_on_keys_1_2_3() {
    let mut a = app("ratio1");
    press(&mut a, KeyCode::Char('2'));
    assert_eq!(teeth(&a.params), [12, 25, 13, 24]);
    assert_eq!(a.theory.gcd, 1);
    assert!(a.take_requests().sim);
    press(&mut a, KeyCode::Char('3'));
    assert_eq!(teeth(&a.params), [11, 24, 12, 23]);
    press(&mut a, KeyCode::Char('1'));
    assert_eq!(teeth(&a.params), [12, 24, 12, 24]);
    assert!(a.message.as_ref().unwrap().text.contains("ratio1"));
}

#[test]
fn pause_help_quit_and_export_are_requests() {
    let mut a = app("ratio1");
    press(&mut a, KeyCode::Char('p'));
    assert!(a.paused);
    assert_eq!(a.take_requests().pause, Some(true));
    press(&mut a, KeyCode::Char('?'));
    assert!(a.help);
    press(&mut a, KeyCode::Char('x'));
    assert!(!a.help, "any key closes the help");
    press(&mut a, KeyCode::Char('e'));
    assert!(a.take_requests().export);
    press(&mut a, KeyCode::Tab);
    assert_eq!(a.focus, Pane::Theory);
    press(&mut a, KeyCode::Esc);
    assert!(a.quit && a.take_requests().quit);
}

// ---------------------------------------------------------------- workers

fn recv_measured(frames: &crossbeam_channel::Receiver<LiveFrame>) -> LiveFrame {
    loop {
        let f = frames
            .recv_timeout(Duration::from_secs(60))
            .expect("the simulation worker answers");
        if f.measured.is_some() || f.error.is_some() {
            return f;
        }
    }
}

/// The live view measures with the library's recorder from the same start: its first record
/// window is exactly what `steady_state` returns for the same settings.
#[test]
fn live_worker_first_measurement_is_the_libraries_steady_state() {
    let a = app("ratio1");
    let (tx, rx) = crossbeam_channel::bounded(16);
    let (ftx, frx) = crossbeam_channel::bounded(2);
    let handle = sim::spawn(rx, ftx);
    tx.send(SimCommand::Start(a.sim_job())).unwrap();
    let f = recv_measured(&frx);
    let m = f.measured.expect("measured");
    let reference = steady_state(&a.model, a.op, &a.settings).unwrap().state;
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
/// of the old job follows the new one's first), and a quit ends the thread.
#[test]
fn live_worker_runs_only_the_newest_start_and_obeys_pause_resume_and_quit() {
    let a = app("ratio1");
    let job = |generation| {
        SimCommand::Start(SimJob {
            generation,
            ..a.sim_job()
        })
    };
    let (tx, rx) = crossbeam_channel::bounded(16);
    let (ftx, frx) = crossbeam_channel::bounded(2);
    // queued before the worker looks at its channel: it sees them all at once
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
    let f = frx.recv_timeout(Duration::from_secs(60)).expect("resumed");
    assert_eq!(f.generation, 3, "the stale starts 1 and 2 never ran");
    tx.send(job(4)).unwrap();
    tx.send(job(5)).unwrap();
    let mut seen_5 = false;
    loop {
        let f = frx.recv_timeout(Duration::from_secs(60)).expect("frames");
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
    tx.send(SimCommand::Quit).unwrap();
    handle.join().unwrap();
}

/// The phase-sweep worker reports exactly what `phase_sweep` computes, coarse pass first.
#[test]
fn sweep_worker_reports_the_library_phase_sweep_pass_by_pass() {
    let mut a = app("ratio1");
    let (tx, rx) = crossbeam_channel::bounded(4);
    let (otx, orx) = crossbeam_channel::bounded(64);
    sweep::spawn(rx, otx, Default::default());
    let mut job = a.sweep_job(Cancel::new());
    job.passes = vec![4, 8];
    tx.send(job).unwrap();
    let mut done = Vec::new();
    let mut cells = 0;
    while done.len() < 2 {
        match orx.recv_timeout(Duration::from_secs(60)).unwrap() {
            SweepMsg::Cell { .. } => cells += 1,
            SweepMsg::Done { sweep, last, .. } => done.push((sweep, last)),
            SweepMsg::Failed { error, .. } => panic!("{error}"),
        }
    }
    assert_eq!(cells, 12);
    assert_eq!(done[0].0.phase.len(), 4);
    assert!(!done[0].1 && done[1].1);
    let reference = phase_sweep(
        &a.model,
        0.8,
        8,
        SWEEP_TOLERANCE,
        &a.settings,
        &Cancel::new(),
        &|_: &GridCell, _: usize, _: usize| {},
    )
    .unwrap();
    assert_eq!(done[1].0.rms, reference.rms);
    assert_eq!(done[1].0.worth, reference.worth);
}

// ---------------------------------------------------------------- rendering

#[test]
fn full_layout_at_120x40_shows_every_pane_and_the_ratio1_theory() {
    let mut a = app("ratio1");
    let s = screen(&mut a, 120, 40);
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
    assert!(s.contains("? help"), "key hints: {s}");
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
    let sweep = phase_sweep(
        &a.model,
        0.8,
        n,
        SWEEP_TOLERANCE,
        &settings,
        &Cancel::new(),
        &|_: &GridCell, _: usize, _: usize| {},
    )
    .unwrap();
    let range = a.model.phasing.phase_range();
    let step = range / n as f64;
    let curves = [
        (a.theme.stage_label(0), sweep.rms[0].clone()),
        (a.theme.stage_label(1), sweep.rms[1].clone()),
    ];
    let g = a.generation.sweep;
    a.on_sweep(SweepMsg::Done {
        generation: g,
        pass: 1,
        last: true,
        sweep: Arc::new(sweep),
    });
    let s = screen(&mut a, 120, 40);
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
        // listed to 4 decimals: allow the rounding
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
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("Parameters") && s.contains("Theory"), "{s}");
    for tab in ["Time", "Phasing", "Spectrum", "RMS/phase", "Map"] {
        assert!(s.contains(tab), "tab {tab}:\n{s}");
    }
    assert!(s.contains("Time response"));
    assert!(s.contains("g/z2 = 0.5000"));
    // Tab moves the focus through the views; the compact layout shows the focused one
    for _ in 0..5 {
        press(&mut a, KeyCode::Tab);
    }
    assert_eq!(a.focus, Pane::Rms);
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("RMS vs phase"), "{s}");
    assert!(!s.contains("Time response"));
    // a click on a tab shows that view
    let (_, r) = *a.hits.tabs.iter().find(|(p, _)| *p == Pane::Map).unwrap();
    on_mouse(
        &mut a,
        MouseEvent {
            kind: MouseEventKind::Down(MouseButton::Left),
            column: r.x + 1,
            row: r.y,
            modifiers: KeyModifiers::NONE,
        },
    );
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("Map RMS"), "{s}");
}

#[test]
fn compact_theory_pane_says_what_it_shows_and_scrolls_when_focused() {
    let mut a = app("ratio1");
    // 80x24: the theory pane has 6 rows for its 12 lines
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("Theory 1-6/12 Up/Down"), "{s}");
    assert!(s.contains("teeth"), "{s}");
    assert!(!s.contains("phase matters"), "{s}");
    assert_eq!(a.hits.theory_hidden, 6);
    // Down scrolls only while the pane has the focus; the parameter selection stays
    let selected = a.selected;
    press(&mut a, KeyCode::Tab);
    assert_eq!(a.focus, Pane::Theory);
    for _ in 0..9 {
        press(&mut a, KeyCode::Down);
    }
    assert_eq!(a.selected, selected);
    assert_eq!(a.theory_scroll, 6, "clamped to the hidden lines");
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("Theory 7-12/12 Up/Down"), "{s}");
    assert!(s.contains("phase matters"), "{s}");
    assert!(!s.contains("g/z2 = 0.5000"), "{s}");
    press(&mut a, KeyCode::Char('k'));
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("Theory 6-11/12 Up/Down"), "{s}");
    // the full layout shows every line, untitled by a range
    let s = screen(&mut a, 120, 40);
    assert!(
        s.contains("phase matters") && s.contains("g/z2 = 0.5000"),
        "{s}"
    );
    assert!(!s.contains("Up/Down"), "{s}");
    assert_eq!(a.hits.theory_hidden, 0);
}

/// The status bar fits 80 columns: pieces go short, then are left out, in a fixed order
/// (engine speed, the map, the sweep's and simulation's words, the orbit, the impact words) so
/// the steady-state verdict stands first and the impact regime and the RMS stay on screen, no
/// piece cut at the edge; the key hints fall back to the short set (? lists the rest). At 120
/// columns the long words are back. The theory pane's shaft angle fits either width.
#[test]
fn status_bar_shortens_to_fit_80_columns_and_keeps_the_rms() {
    let mut a = app("ratio1");
    let (tx, rx) = crossbeam_channel::bounded(16);
    let (ftx, frx) = crossbeam_channel::bounded(2);
    let handle = sim::spawn(rx, ftx);
    tx.send(SimCommand::Start(a.sim_job())).unwrap();
    let f = recv_measured(&frx);
    tx.send(SimCommand::Quit).unwrap();
    handle.join().unwrap();
    let rms = f.measured.as_ref().expect("measured").state.rms.clone();
    assert!(a.on_frame(f));
    let want = format!("RMS {:.3}/{:.3}", rms[0], rms[1]);
    let verdict = a.verdict.expect("a verdict on the measured record");
    // the verdict right after the lead, whole, and nothing reaching the edge (a cut piece would)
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

    let s = screen(&mut a, 80, 24);
    let lines: Vec<&str> = s.lines().collect();
    let (status, hints) = (lines[22], lines[23]);
    strict(status, 80);
    assert!(status.contains(&want), "{status}");
    assert!(status.contains("impact I "), "{status}");
    assert!(
        !status.contains("cyc/s") && !status.contains("-sided"),
        "{status}"
    );
    assert!(
        hints.contains("Tab pane") && !hints.contains("H/L coarse"),
        "{hints}"
    );
    assert!(s.contains("15.000 deg shaft"), "{s}");

    let s = screen(&mut a, 120, 40);
    let lines: Vec<&str> = s.lines().collect();
    let (status, hints) = (lines[38], lines[39]);
    strict(status, 120);
    // the orbit (short or long) and the impact regime stay beside the steady-state verdict
    assert!(
        status.contains(&want) && status.contains("orbit"),
        "{status}"
    );
    assert!(status.contains("impact I "), "{status}");
    assert!(
        hints.contains("H/L coarse") && hints.contains("o optimal"),
        "{hints}"
    );
    assert!(s.contains("15.000 deg gear 3 vs 2"), "{s}");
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
            a.help = help;
            // the message wraps at word boundaries: read it with the line breaks as spaces
            let s = screen(&mut a, tw, th);
            let text = s.split_whitespace().collect::<Vec<_>>().join(" ");
            assert!(
                text.contains(&format!("terminal too small: {tw}x{th}.")),
                "{s}"
            );
            assert!(text.contains(&need), "{s}");
            assert!(!s.contains("Parameters"), "{s}");
        }
    }
    a.help = false;
    let s = screen(&mut a, w, h);
    assert!(!s.contains("too small"), "{s}");
    for title in ["Parameters", "Theory", "Time response"] {
        assert!(s.contains(title), "{title} at {w}x{h}:\n{s}");
    }
    assert!(s.contains("? help"), "key hints at {w}x{h}:\n{s}");
    // far too small for the message: still no panic
    let _ = screen(&mut a, 1, 1);
}

/// Every help page fits 80x24 unscrolled (its last line and the footer on screen), and the
/// pages together list every key.
#[test]
fn help_pages_fit_80x24_and_list_every_key() {
    use gearphase::tui::panes::help::{page_lines, pages};
    let mut a = app("ratio1");
    press(&mut a, KeyCode::Char('?'));
    let mut all = String::new();
    for (i, page) in pages().iter().enumerate() {
        assert_eq!(a.help_page, i);
        let s = screen(&mut a, 80, 24);
        assert!(s.contains(&format!("Help: {}", page.title())), "{s}");
        assert!(
            s.contains(&format!("page {}/{}", i + 1, pages().len())),
            "{s}"
        );
        assert!(
            !s.contains("Up/Down 1/"),
            "page {i} needs scrolling at 80x24:\n{s}"
        );
        let lines = page_lines(*page, &a);
        // the end of the last line (a long one wraps)
        let last = lines.last().unwrap().to_string();
        let words: Vec<&str> = last.split_whitespace().collect();
        let end = words[words.len().saturating_sub(3)..].join(" ");
        assert!(s.contains(&end), "last line of page {i} cut off:\n{s}");
        all.push_str(&s);
        press(&mut a, KeyCode::Right);
    }
    assert_eq!(a.help_page, 0, "Right wraps to the first page");
    for (keys, _) in KEY_HELP {
        assert!(all.contains(keys), "help lacks {keys}");
    }
    assert!(
        all.contains("Help: Branch view") && all.contains("▲ PD"),
        "{all}"
    );
    press(&mut a, KeyCode::Char('x'));
    assert!(!a.help, "other keys close it");
}

/// `?` opens the page of the focused pane; `w` the warnings, which a set with warnings lists.
#[test]
fn help_opens_on_the_focused_pane_and_w_shows_the_warnings() {
    let mut a = app("ratio1");
    a.focus_pane(Pane::Phasing);
    press(&mut a, KeyCode::Char('?'));
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("Help: Phasing diagram"), "{s}");
    assert!(s.contains("II+0.200") || s.contains("cyc ahead"), "{s}");
    assert!(s.contains("▀ stage I high only"), "{s}");
    press(&mut a, KeyCode::Esc);
    press(&mut a, KeyCode::Char('w'));
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("Help: Warnings of this gear set"), "{s}");
    let n = a.theory.warnings.len();
    if n > 0 {
        assert!(s.contains(&format!("{n} warnings")), "{s}");
        let first: String = a.theory.warnings[0].message.chars().take(30).collect();
        assert!(s.contains(&first), "{first}:\n{s}");
    } else {
        assert!(s.contains("No warnings"), "{s}");
    }
}

#[test]
fn help_text_lines_fit_the_popup_at_80_columns() {
    use gearphase::tui::panes::help_text::*;
    for page in [
        PARAMS, THEORY, TIME, PHASING, SPECTRUM, RMS, MAP, BRANCH, STATUS,
    ] {
        assert!(page.len() <= 21, "{} lines: {page:?}", page.len());
        for line in page {
            assert!(line.chars().count() <= 76, "too wide: {line}");
        }
    }
}

#[test]
fn dashboard_doc_lists_every_key_of_the_help() {
    let docs =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/dashboard.md")).unwrap();
    for (keys, _) in KEY_HELP {
        let row = format!("| {keys} | ");
        assert!(
            docs.contains(&row),
            "docs/dashboard.md lacks the key row {row}"
        );
    }
}

#[test]
fn refusal_is_shown_in_the_parameters_pane_and_the_status_bar() {
    let mut a = app("ratio1");
    select(&mut a, "Omega");
    type_value(&mut a, "0");
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("refused: invalid omega = 0"), "{s}");
    assert!(s.contains("> 0_"), "the typed text stays: {s}");
}

#[test]
fn clicks_on_the_rms_curve_and_the_map_move_the_operating_point() {
    let mut a = app("ratio1");
    let g = a.generation.sweep;
    let sweep = phase_sweep(
        &a.model,
        0.8,
        4,
        SWEEP_TOLERANCE,
        &quick(),
        &Cancel::new(),
        &|_: &GridCell, _: usize, _: usize| {},
    )
    .unwrap();
    a.on_sweep(SweepMsg::Done {
        generation: g,
        pass: 1,
        last: true,
        sweep: Arc::new(sweep),
    });
    let _ = screen(&mut a, 120, 40);
    let r = a.hits.rms_plot.expect("rms plot drawn");
    let click = |x, y| MouseEvent {
        kind: MouseEventKind::Down(MouseButton::Left),
        column: x,
        row: y,
        modifiers: KeyModifiers::NONE,
    };
    on_mouse(&mut a, click(r.x + r.width / 2, r.y + 1));
    assert!(
        (a.op.phase - 0.25).abs() < 0.5 / r.width as f64,
        "{}",
        a.op.phase
    );
    assert_eq!(a.focus, Pane::Rms);
    let m = a.hits.map_plot.expect("map drawn");
    on_mouse(&mut a, click(m.x, m.y + m.height - 1));
    assert!(
        (a.op.omega - 0.3).abs() < 1.5 / m.width as f64 * 1.5,
        "{}",
        a.op.omega
    );
    assert!(a.op.phase < 0.5 / m.height as f64, "{}", a.op.phase);
    assert_eq!(a.focus, Pane::Map);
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
                "hjklHL123?pouer[]-.0123456789e+x q"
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
                        on_key(&mut a, KeyEvent::new(k, m));
                    }
                    Ev::Resize(nw, nh) => { w = nw; h = nh; }
                    Ev::Click(x, y) => on_mouse(&mut a, MouseEvent {
                        kind: MouseEventKind::Down(MouseButton::Left), column: x, row: y, modifiers: KeyModifiers::NONE,
                    }),
                }
                a.quit = false;
                let _ = screen(&mut a, w, h);
                prop_assert!(Model::new(&a.params).is_ok());
                prop_assert!(a.op.validate().is_ok());
                let range = a.model.phasing.phase_range();
                prop_assert!(a.op.phase >= 0.0 && a.op.phase < range);
                prop_assert_eq!(&a.model.teeth, &a.params.teeth);
            }
        }
    }
}

#[test]
fn key_s_cycles_the_steady_state_mode_of_sweep_and_map() {
    use gearphase::solve::Steady;
    let mut a = app("ratio1");
    assert_eq!(a.settings.steady, Steady::March);
    assert!(screen(&mut a, 120, 40).contains("steady march"));
    press(&mut a, KeyCode::Char('s'));
    assert_eq!(a.settings.steady, Steady::Shoot);
    press(&mut a, KeyCode::Char('s'));
    assert_eq!(a.settings.steady, Steady::Auto);
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("steady auto"), "{s}");
    press(&mut a, KeyCode::Char('s'));
    assert_eq!(a.settings.steady, Steady::March);
}

// ---------------------------------------------------------------- branch view

/// Omega range of the branch tests: down from 0.8 past the period doubling at 0.789 (where
/// marching doubles) and the fold near 0.775.
const BRANCH_RANGE: [f64; 2] = [0.8, 0.75];

/// The branch worker's messages for ratio1 at phi 0 over [`BRANCH_RANGE`], computed once.
fn branch_messages() -> &'static [BranchMsg] {
    static MSGS: OnceLock<Vec<BranchMsg>> = OnceLock::new();
    MSGS.get_or_init(|| {
        let mut a = app("ratio1");
        a.branch.range = BRANCH_RANGE;
        let job = a.branch_job(Cancel::new());
        let (tx, rx) = crossbeam_channel::bounded(64);
        branch::run(&job, &tx);
        drop(tx);
        rx.iter().collect()
    })
}

/// An app showing the branch view with the worker's branches delivered (at Omega 0.8).
fn app_with_branch() -> App {
    let mut a = app("ratio1");
    a.branch.range = BRANCH_RANGE;
    a.branch_job(Cancel::new());
    for m in branch_messages() {
        assert!(a.on_branch(m.clone()));
    }
    press(&mut a, KeyCode::Char('b'));
    a
}

#[test]
fn branch_worker_delivers_the_library_branch_and_the_switched_period_2() {
    let msgs = branch_messages();
    let branches: Vec<&Arc<gearphase::orbit::continuation::Branch>> = msgs
        .iter()
        .filter_map(|m| match m {
            BranchMsg::Branch { branch, .. } => Some(branch),
            _ => None,
        })
        .collect();
    assert!(
        matches!(msgs.last(), Some(BranchMsg::Done { .. })),
        "{msgs:?}"
    );
    // the main branch is the library's, from the same marched start
    let model = Model::new(&GearTrainParams::preset("ratio1").unwrap()).unwrap();
    let start = OperatingPoint::new(BRANCH_RANGE[0], 0.0);
    let marched = steady_state(&model, start, &quick()).unwrap().state;
    let library = continue_branch(
        &model,
        start,
        Parameter::Omega,
        BRANCH_RANGE,
        marched.poincare[0],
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
    let s = screen(&mut a, 120, 40);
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
    ] {
        assert!(s.contains(label), "legend lacks {label}:\n{s}");
    }
    // the stable parts are braille lines
    assert!(
        s.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)),
        "{s}"
    );
    // compact layout: the map's tab becomes the branch view
    let s = screen(&mut a, 80, 24);
    assert!(s.contains("│Branch") && s.contains("Branch RMS"), "{s}");
    // b again: the map is back
    press(&mut a, KeyCode::Char('b'));
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("Map RMS") && !s.contains("Branch RMS"), "{s}");
}

#[test]
fn status_bar_names_the_orbit_at_the_current_omega() {
    let mut a = app_with_branch();
    // 0.8: the period-1 orbit is unstable, the period-2 branch switched to is stable
    let s = screen(&mut a, 120, 40);
    let status = s.lines().nth(38).unwrap();
    assert!(status.contains("period-2 after PD at 0.789"), "{status}");
    // 0.77: the stable period-1 orbit below the doubling
    select(&mut a, "Omega");
    type_value(&mut a, "0.77");
    assert_eq!(a.branch.branches.len(), branch_messages().len() - 1);
    let s = screen(&mut a, 120, 40);
    let status = s.lines().nth(38).unwrap();
    assert!(status.contains("period-1 stable |mu| 0."), "{status}");
    let s = screen(&mut a, 80, 24);
    let status = s.lines().nth(22).unwrap();
    assert!(status.contains("period-1 stable"), "{status}");
    assert!(status.chars().count() <= 80);
}

#[test]
fn branch_view_says_it_is_computing_and_a_new_phase_replaces_the_branch() {
    let mut a = app("ratio1");
    press(&mut a, KeyCode::Char('b'));
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("computed once the phase sweep is done"), "{s}");
    a.sweep.complete = true;
    a.branch_job(Cancel::new());
    let s = screen(&mut a, 120, 40);
    assert!(s.contains("computing the branch"), "{s}");
    assert!(
        s.lines().nth(38).unwrap().contains("orbit: computing"),
        "{s}"
    );

    let mut a = app_with_branch();
    a.sweep.complete = true;
    let old = a.generation.branch;
    select(&mut a, "phase phi");
    press(&mut a, KeyCode::Right);
    assert_eq!(a.generation.branch, old + 1);
    assert!(a.branch.branches.is_empty() && !a.branch.started);
    assert!(
        a.take_requests().branch,
        "a new phase asks for a new branch"
    );
    // the old generation's branches are dropped
    for m in branch_messages() {
        assert!(!a.on_branch(m.clone()));
    }
    let job = a.branch_job(Cancel::new());
    assert_eq!(job.generation, old + 1);
    assert_eq!(job.phase, a.op.phase);
}

#[test]
fn branch_worker_skips_a_cancelled_job_and_runs_the_newest() {
    let (jtx, jrx) = crossbeam_channel::bounded(4);
    let (tx, rx) = crossbeam_channel::bounded(64);
    let handle = branch::spawn(jrx, tx);
    let mut a = app("ratio1");
    a.branch.range = BRANCH_RANGE;
    let stale = Cancel::new();
    let old = a.branch_job(stale.clone());
    stale.cancel();
    jtx.send(old).unwrap();
    a.generation.branch += 1;
    jtx.send(a.branch_job(Cancel::new())).unwrap();
    let mut got = Vec::new();
    loop {
        let m = rx
            .recv_timeout(Duration::from_secs(120))
            .expect("a message");
        let done = matches!(m, BranchMsg::Done { .. } | BranchMsg::Failed { .. });
        got.push(m);
        if done {
            break;
        }
    }
    drop(jtx);
    handle.join().unwrap();
    for m in &got {
        let g = match m {
            BranchMsg::Branch { generation, .. }
            | BranchMsg::Done { generation }
            | BranchMsg::Failed { generation, .. } => *generation,
        };
        assert_eq!(g, a.generation.branch, "{got:?}");
    }
}

/// The gear set's teeth in gear order.
fn teeth(p: &gearphase::GearTrainParams) -> Vec<u32> {
    p.teeth.gears().copied().collect()
}
