//! The UI thread only draws and dispatches: driven as the runtime drives it, with the real
//! workers behind it and a gear set whose model takes a good part of a second to build
//! (`--stiffness energy`), every key is handled (keymap, update, dispatch to the workers)
//! within one frame of 16 ms while the workers catch up, and so is every worker report.
//!
//! This bounds the UI step, not the machine: the step does a fixed, small amount of work, so a
//! step over the bound is measured again on a copy of the state before it, up to five times,
//! and the fastest counts (a loaded machine may preempt one step, not five in a row). The
//! worst times are printed (`cargo test --release --test dashboard tui_latency:: -- --nocapture`).
#![cfg(feature = "tui")]

use std::time::{Duration, Instant};

use crossbeam_channel::{Receiver, bounded};
use gearphase::params::GearTrainParams;
use gearphase::stiffness::StiffnessMethod;
use gearphase::tui::action::Action;
use gearphase::tui::dispatch::Workers;
use gearphase::tui::theme::{ColorMode, Theme};
use gearphase::tui::ui::{self, HitAreas};
use gearphase::tui::update::{self, Effects};
use gearphase::tui::worker::Report;
use gearphase::tui::worker::model::Built;
use gearphase::tui::{State, action_of};
use gearphase::{OperatingPoint, SolveSettings};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyModifiers, MouseEvent, MouseEventKind,
};

/// One frame at 60 per second.
const FRAME: Duration = Duration::from_millis(16);
/// The interval between key repeats of a held key (a fast typist's, a terminal's repeat).
const REPEAT: Duration = Duration::from_millis(30);

fn key(code: KeyCode) -> Event {
    Event::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

/// The keys: the stiffness view, a held Right on z1 and z2 (a model each), the phase, Omega
/// (held), the stiffness method, a preset, an export and the mouse wheel.
fn keys() -> Vec<Event> {
    use KeyCode::*;
    let mut k = vec![key(Char('K'))];
    k.extend((0..8).map(|_| key(Right)));
    k.extend([key(Down), key(Right), key(Right)]);
    k.extend([key(Down), key(Down), key(Right), key(Right)]);
    k.push(key(Down));
    k.extend((0..8).map(|_| key(Right)));
    k.extend((0..9).map(|_| key(Down)));
    k.extend([key(Left), key(Left), key(Char('3')), key(Char('e'))]);
    k.extend((0..4).map(|_| {
        Event::Mouse(MouseEvent {
            kind: MouseEventKind::ScrollUp,
            column: 2,
            row: 2,
            modifiers: KeyModifiers::NONE,
        })
    }));
    k
}

/// A folder of its own for the exports the keys ask for, removed with its files at the end.
struct ExportDir(std::path::PathBuf);

impl ExportDir {
    fn new() -> Self {
        let dir = std::env::temp_dir().join(format!("gearphase-latency-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        ExportDir(dir)
    }
}

impl Drop for ExportDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The time of one UI step: the action applied and its jobs dispatched.
fn step(s: &mut State, workers: &mut Workers, action: Action) -> (Duration, Effects) {
    let t = Instant::now();
    let fx = update::update(s, action);
    workers.dispatch(s, fx);
    (t.elapsed(), fx)
}

/// The step's time, measured again on copies of the state before it while over a frame: the
/// fastest of up to five (a loaded machine preempts one step, not five in a row).
fn bounded_step(
    s: &mut State,
    workers: &mut Workers,
    spare: &mut Workers,
    action: Action,
) -> Duration {
    let before = s.clone();
    let (mut best, _) = step(s, workers, action.clone());
    for _ in 0..5 {
        if best <= FRAME {
            break;
        }
        let mut copy = before.clone();
        best = best.min(step(&mut copy, spare, action.clone()).0);
    }
    best
}

fn draw(term: &mut Terminal<TestBackend>, s: &State) -> (Duration, HitAreas) {
    let t = Instant::now();
    let mut hits = HitAreas::default();
    term.draw(|f| hits = ui::draw(f, s)).unwrap();
    (t.elapsed(), hits)
}

/// Apply every report waiting, each as one timed step; returns the worst and the models.
fn drain(
    s: &mut State,
    workers: &mut Workers,
    spare: &mut Workers,
    reports: &Receiver<Report>,
    until: Instant,
) -> (Duration, usize) {
    let (mut worst, mut models) = (Duration::ZERO, 0);
    while let Some(left) = until.checked_duration_since(Instant::now()) {
        let Ok(r) = reports.recv_timeout(left) else {
            break;
        };
        models += usize::from(matches!(r, Report::Model(_)));
        worst = worst.max(bounded_step(s, workers, spare, Action::Report(r)));
    }
    (worst, models)
}

#[test]
fn every_key_is_handled_within_a_frame_while_the_workers_catch_up() {
    let mut params = GearTrainParams::preset("ratio1").unwrap();
    params.stiffness = StiffnessMethod::Energy;
    let t = Instant::now();
    let built = Built::new(&params).unwrap();
    let build = t.elapsed();
    let mut s = State::new(
        built,
        OperatingPoint::new(0.8, 0.0),
        SolveSettings::default(),
    )
    .unwrap();
    s.view.theme = Theme::new(ColorMode::Mono);
    // the export the keys ask for goes there, not into the current folder
    let exports = ExportDir::new();
    s.export_dir = exports.0.clone();
    let (tx, reports) = bounded(256);
    let mut workers = Workers::spawn(tx);
    // re-measured steps post their jobs here, not to the dashboard's workers
    let (spare_tx, _spare_reports) = bounded(4096);
    let mut spare = Workers::spawn(spare_tx);
    let mut term = Terminal::new(TestBackend::new(120, 40)).unwrap();
    update::update(&mut s, Action::Resize(120, 40));
    let fx = update::start(&mut s);
    workers.dispatch(&s, fx);
    let (_, mut hits) = draw(&mut term, &s);

    let (mut worst_key, mut worst_report, mut worst_draw) =
        (Duration::ZERO, Duration::ZERO, Duration::ZERO);
    let mut models = 0;
    let mut edits = 0;
    let events = keys();
    for ev in &events {
        let Some(action) = action_of(&s, &hits, ev) else {
            continue;
        };
        let params_before = s.study.params.clone();
        let took = bounded_step(&mut s, &mut workers, &mut spare, action.clone());
        edits += usize::from(s.study.params != params_before);
        assert!(
            took <= FRAME,
            "{action:?} took {:.1} ms on the UI thread",
            took.as_secs_f64() * 1e3
        );
        worst_key = worst_key.max(took);
        let (d, h) = draw(&mut term, &s);
        worst_draw = worst_draw.max(d);
        hits = h;
        let (r, m) = drain(
            &mut s,
            &mut workers,
            &mut spare,
            &reports,
            Instant::now() + REPEAT,
        );
        worst_report = worst_report.max(r);
        models += m;
    }
    // the workers catch up: the model of the gear set the keys left is built and taken
    let deadline = Instant::now() + Duration::from_secs(120);
    while s.study.building.is_some() && Instant::now() < deadline {
        let (r, m) = drain(
            &mut s,
            &mut workers,
            &mut spare,
            &reports,
            Instant::now() + Duration::from_millis(100),
        );
        worst_report = worst_report.max(r);
        models += m;
    }
    assert!(s.study.building.is_none(), "the last model never arrived");
    assert_eq!(s.study.model.params, s.study.params);
    assert_eq!(
        s.study.params.teeth.gears().copied().collect::<Vec<_>>(),
        [11, 24, 12, 23],
        "preset ratio3"
    );
    assert!(
        models < edits,
        "{models} models built for {edits} edits: a held key queued models"
    );
    let (d, _) = draw(&mut term, &s);
    worst_draw = worst_draw.max(d);
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    eprintln!(
        "UI step, worst of {} keys: {:.3} ms (reports: {:.3} ms); draw at 120x40: {:.2} ms; \
         {models} models built for {edits} edits, one build {:.0} ms",
        events.len(),
        ms(worst_key),
        ms(worst_report),
        ms(worst_draw),
        ms(build)
    );
    assert!(
        worst_report <= FRAME,
        "a report took {:.1} ms",
        ms(worst_report)
    );
    workers.stop();
    spare.stop();
}
