//! The interactive dashboard (`gearphase` with no subcommand, or `gearphase tui`).
//!
//! The shape of ratatui's templates: the UI thread turns terminal events into [`Action`]s
//! through the one [`keymap`], applies them to the [`State`] in [`update`](update::update), and
//! draws the state with [`ui::draw`], which only reads it. Everything that costs more than a
//! frame (building a model, simulating, sweeping, sampling a stiffness curve, writing a file)
//! is a job for a worker ([`worker`]) whose answer arrives as a message; the UI thread only
//! draws and dispatches. Everything meets in one `crossbeam_channel::select!`: the redraw timer
//! is `never()` when nothing changed, so an idle (paused, finished) dashboard sleeps. Frames are
//! drawn at most every [`FRAME_INTERVAL`] (about 30 per second), inside synchronized-output
//! brackets.

pub mod action;
pub mod design;
pub mod dispatch;
pub mod export;
pub mod fields;
pub mod hints;
pub mod keymap;
pub mod layout;
pub mod panes;
pub mod pin;
pub mod response;
pub mod results;
pub mod snapshot;
pub mod stage;
pub mod state;
pub mod study;
pub mod terminal;
pub mod text;
pub mod theme;
pub mod ui;
pub mod update;
pub mod view;
pub mod worker;

use std::io::{self, IsTerminal, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant, SystemTime};

use crossbeam_channel::{Receiver, bounded, never, select};
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{self, Event};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{BeginSynchronizedUpdate, EndSynchronizedUpdate};

pub use action::Action;
pub use state::State;
pub use view::Exit;
pub use worker::sim::FRAME_INTERVAL;

use dispatch::Workers;
use ui::HitAreas;
use worker::Report;

/// Longest wait on quit for an export still being written: the files a user asked for.
const EXPORT_WAIT: Duration = Duration::from_secs(60);

/// Where the dashboard writes its exports, and the design search it lists (opened at start).
#[derive(Debug, Clone)]
pub struct Options {
    pub export_dir: PathBuf,
    pub design: Option<PathBuf>,
}

/// Turn one terminal event into the action it asks for, if any.
pub fn action_of(s: &State, hits: &HitAreas, ev: &Event) -> Option<Action> {
    match ev {
        Event::Key(k) => keymap::key_action(s.mode(), k),
        Event::Mouse(m) => keymap::mouse_action(s.mode(), hits, m),
        Event::Resize(w, h) => Some(Action::Resize(*w, *h)),
        _ => None,
    }
}

/// Run the dashboard until the user quits or a signal arrives; the terminal is restored on
/// every path out. Refused (before the terminal is touched) unless stdin and stdout are both
/// terminals. Returns how it ended (a signal's exit status is `128 + N`).
pub fn run(mut state: State, options: Options) -> io::Result<Exit> {
    if !(io::stdin().is_terminal() && io::stdout().is_terminal()) {
        return Err(io::Error::other(
            "the dashboard needs a terminal (stdin and stdout must be a tty); for plain output \
             use `gearphase simulate`, `gearphase phase-sweep` or `gearphase theory`",
        ));
    }
    state.export_dir = options.export_dir.clone();
    let signals = terminal::signals()?;
    let mut guard = terminal::TerminalGuard::enter()?;
    let input = spawn_input();
    let (report_tx, reports) = bounded::<Report>(256);
    let mut workers = Workers::spawn(report_tx);
    let size = guard.terminal.size()?;
    update::update(&mut state, Action::Resize(size.width, size.height));
    let mut fx = update::start(&mut state);
    if let Some(dir) = options.design {
        fx |= design::load(&mut state, dir);
        design::open(&mut state);
    }

    let mut hits = HitAreas::default();
    // the screen as last drawn: what a snapshot writes
    let mut screen = Buffer::empty(ratatui::layout::Rect::new(0, 0, size.width, size.height));
    let mut dirty = true;
    let mut last_draw: Option<Instant> = None;
    let started = Instant::now();
    let mut frames_drawn: u64 = 0;
    let result = loop {
        if fx.snapshot {
            let job = snapshot::SnapshotJob::of(&state, screen.clone(), SystemTime::now());
            workers.snapshot(job);
        }
        workers.dispatch(&state, fx);
        fx = update::Effects::default();
        if let Some(exit) = state.view.exit {
            break Ok(exit);
        }
        let wait = last_draw.map_or(Duration::ZERO, |t| {
            FRAME_INTERVAL.saturating_sub(t.elapsed())
        });
        if dirty && wait.is_zero() {
            match draw(&mut guard, &state) {
                Ok((h, b)) => (hits, screen) = (h, b),
                Err(e) => break Err(e),
            }
            dirty = false;
            frames_drawn += 1;
            last_draw = Some(Instant::now());
        }
        let tick = if dirty {
            crossbeam_channel::after(wait)
        } else {
            never()
        };
        let action = select! {
            recv(input) -> ev => match ev {
                Ok(ev) => action_of(&state, &hits, &ev),
                Err(_) => break Err(io::Error::other("the terminal input closed")),
            },
            // the channel closes only if every worker died (they panicked): stop cleanly
            recv(reports) -> r => match r {
                Ok(Report::Died(name)) => break Err(io::Error::other(format!(
                    "the {name} worker stopped unexpectedly (see the message above)"
                ))),
                Ok(r) => Some(Action::Report(r)),
                Err(_) => break Err(io::Error::other("the workers stopped unexpectedly")),
            },
            recv(signals) -> n => Some(Action::Signal(n.unwrap_or(signal_hook::consts::SIGTERM))),
            recv(tick) -> _ => None,
        };
        if let Some(action) = action {
            fx = update::update(&mut state, action);
            dirty = true;
        }
    };
    let exporting = state.results.exporting.is_some();
    let snapshotting = state.results.snapshotting.is_some();
    workers.stop();
    drop(guard);
    if exporting || snapshotting {
        finish_writing(&reports, exporting, snapshotting);
    }
    let secs = started.elapsed().as_secs_f64();
    eprintln!(
        "dashboard: {frames_drawn} frames drawn in {secs:.1} s ({:.1} per second on average)",
        frames_drawn as f64 / secs.max(1e-9)
    );
    result
}

/// Wait (the terminal restored) for the export and the snapshot in progress to be written,
/// and say so.
fn finish_writing(reports: &Receiver<Report>, mut export: bool, mut snapshot: bool) {
    if export {
        eprintln!("dashboard: finishing the export...");
    }
    if snapshot {
        eprintln!("dashboard: finishing the snapshot...");
    }
    let deadline = Instant::now() + EXPORT_WAIT;
    while export || snapshot {
        let Some(left) = deadline.checked_duration_since(Instant::now()) else {
            break;
        };
        let (what, result) = match reports.recv_timeout(left) {
            Ok(Report::Export(m)) => {
                export = false;
                ("export", m.result)
            }
            Ok(Report::Snapshot(m)) => {
                snapshot = false;
                ("snapshot", m.result)
            }
            Ok(_) => continue,
            Err(_) => break,
        };
        match result {
            Ok(text) => eprintln!("dashboard: {text}"),
            Err(e) => eprintln!("dashboard: {what} failed: {e}"),
        }
    }
    if export || snapshot {
        eprintln!("dashboard: the files did not finish within {EXPORT_WAIT:?}");
    }
}

/// Draw `state`; returns where things went and the screen drawn.
fn draw(guard: &mut terminal::TerminalGuard, state: &State) -> io::Result<(HitAreas, Buffer)> {
    let mut out = io::stdout();
    execute!(out, BeginSynchronizedUpdate)?;
    let mut hits = HitAreas::default();
    let screen = guard
        .terminal
        .draw(|f| hits = ui::draw(f, state))?
        .buffer
        .clone();
    execute!(out, EndSynchronizedUpdate)?;
    out.flush()?;
    Ok((hits, screen))
}

/// Terminal events on a channel (the reader blocks, so it gets its own thread).
fn spawn_input() -> Receiver<Event> {
    let (tx, rx) = bounded(64);
    worker::spawn_named("input", move || {
        while let Ok(ev) = event::read() {
            if tx.send(ev).is_err() {
                break;
            }
        }
    });
    rx
}
