//! The interactive dashboard (`gearphase` with no subcommand, or `gearphase tui`).
//!
//! Threads: the UI thread owns the terminal and the [`App`] state and never simulates; an
//! input thread reads terminal events; four workers ([`worker`]) run the live simulation,
//! the phase sweep, the (Omega, phi) map and the branch of periodic orbits with the library's
//! own functions. Everything meets
//! in one `crossbeam_channel::select!`: the redraw timer is `never()` when nothing changed, so
//! an idle (paused, finished) dashboard sleeps. Frames are drawn at most every
//! [`FRAME_INTERVAL`] (about 30 per second), inside synchronized-output brackets.

pub mod app;
pub mod export;
pub mod fields;
pub mod hints;
pub mod keys;
pub mod layout;
pub mod panes;
pub mod response;
pub mod stiffness_cache;
pub mod terminal;
pub mod theme;
pub mod ui;
pub mod worker;

use std::io::{self, IsTerminal, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use crossbeam_channel::{Receiver, bounded, never, select};
use ratatui::crossterm::event::{self, Event};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{BeginSynchronizedUpdate, EndSynchronizedUpdate};

pub use app::App;
pub use worker::sim::FRAME_INTERVAL;

use worker::Cancel;
use worker::sim::SimCommand;

/// Where the dashboard writes its exports.
#[derive(Debug, Clone)]
pub struct Options {
    pub export_dir: PathBuf,
}

/// Run the dashboard until the user quits or a signal arrives; the terminal is restored on
/// every path out. Refused (before the terminal is touched) unless stdin and stdout are both
/// terminals.
pub fn run(mut app: App, options: Options) -> io::Result<()> {
    if !(io::stdin().is_terminal() && io::stdout().is_terminal()) {
        return Err(io::Error::other(
            "the dashboard needs a terminal (stdin and stdout must be a tty); for plain output \
             use `gearphase simulate`, `gearphase phase-sweep` or `gearphase theory`",
        ));
    }
    let signals = terminal::signals()?;
    let mut guard = terminal::TerminalGuard::enter()?;
    let input = spawn_input();

    let (sim_tx, sim_rx) = bounded::<SimCommand>(16);
    let (frame_tx, frame_rx) = bounded(2);
    let (sweep_job_tx, sweep_job_rx) = bounded(4);
    let (sweep_tx, sweep_rx) = bounded(256);
    let (map_job_tx, map_job_rx) = bounded(4);
    let (map_tx, map_rx) = bounded(256);
    let (branch_job_tx, branch_job_rx) = bounded(4);
    let (branch_tx, branch_rx) = bounded(16);
    let sim_thread = worker::sim::spawn(sim_rx, frame_tx);
    let busy = worker::SweepBusy::default();
    worker::sweep::spawn(sweep_job_rx, sweep_tx, busy.clone());
    worker::map::spawn(map_job_rx, map_tx, busy);
    worker::branch::spawn(branch_job_rx, branch_tx);
    let mut sweep_cancel = Cancel::new();
    let mut map_cancel = Cancel::new();
    let mut branch_cancel = Cancel::new();

    let mut dirty = true;
    let mut last_draw: Option<Instant> = None;
    let started = Instant::now();
    let mut frames_drawn: u64 = 0;
    let result = loop {
        let reqs = app.take_requests();
        if reqs.quit {
            break Ok(());
        }
        if let Some(paused) = reqs.pause {
            let _ = sim_tx.send(if paused {
                SimCommand::Pause
            } else {
                SimCommand::Resume
            });
            dirty = true;
        }
        if reqs.sim {
            let _ = sim_tx.send(SimCommand::Start(app.sim_job()));
        }
        if reqs.sweep {
            sweep_cancel.cancel();
            sweep_cancel = Cancel::new();
            let _ = sweep_job_tx.send(app.sweep_job(sweep_cancel.clone()));
        }
        if reqs.map {
            map_cancel.cancel();
            map_cancel = Cancel::new();
            let _ = map_job_tx.send(app.map_job(map_cancel.clone()));
        }
        if reqs.branch {
            branch_cancel.cancel();
            branch_cancel = Cancel::new();
            let _ = branch_job_tx.send(app.branch_job(branch_cancel.clone()));
        }
        if reqs.export {
            match export::export(&app, &options.export_dir) {
                Ok(msg) => app.info(msg),
                Err(e) => app.refuse(e),
            }
            dirty = true;
        }
        let wait = last_draw.map_or(Duration::ZERO, |t| {
            FRAME_INTERVAL.saturating_sub(t.elapsed())
        });
        if dirty && wait.is_zero() {
            if let Err(e) = draw(&mut guard, &mut app) {
                break Err(e);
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
        select! {
            recv(input) -> ev => match ev {
                Ok(Event::Key(k)) => { keys::on_key(&mut app, k); dirty = true; }
                Ok(Event::Mouse(m)) => { keys::on_mouse(&mut app, m); dirty = true; }
                Ok(Event::Resize(..)) => dirty = true,
                Ok(_) => {}
                Err(_) => break Err(io::Error::other("the terminal input closed")),
            },
            // a worker's channel closes only if the worker died (it panicked): stop cleanly
            recv(frame_rx) -> f => match f {
                Ok(f) => dirty |= app.on_frame(f),
                Err(_) => break Err(worker_died("simulation")),
            },
            recv(sweep_rx) -> m => match m {
                Ok(m) => dirty |= app.on_sweep(m),
                Err(_) => break Err(worker_died("phase-sweep")),
            },
            recv(map_rx) -> m => match m {
                Ok(m) => dirty |= app.on_map(m),
                Err(_) => break Err(worker_died("map")),
            },
            recv(branch_rx) -> m => match m {
                Ok(m) => dirty |= app.on_branch(m),
                Err(_) => break Err(worker_died("branch")),
            },
            recv(signals) -> _ => app.request_quit(),
            recv(tick) -> _ => {},
        }
    };
    sweep_cancel.cancel();
    map_cancel.cancel();
    branch_cancel.cancel();
    let _ = sim_tx.send(SimCommand::Quit);
    drop(sim_tx);
    worker::join_within(sim_thread, QUIT_WAIT);
    drop(guard);
    let secs = started.elapsed().as_secs_f64();
    eprintln!(
        "dashboard: {frames_drawn} frames drawn in {secs:.1} s ({:.1} per second on average)",
        frames_drawn as f64 / secs.max(1e-9)
    );
    result
}

/// Longest wait for the simulation worker on quit: it stops within a few thousand substeps
/// of its job's cancellation (`solve::cancel`); past this the process ends without it.
const QUIT_WAIT: Duration = Duration::from_millis(500);

fn worker_died(name: &str) -> io::Error {
    io::Error::other(format!(
        "the {name} worker stopped unexpectedly (see the message above)"
    ))
}

fn draw(guard: &mut terminal::TerminalGuard, app: &mut App) -> io::Result<()> {
    let mut out = io::stdout();
    execute!(out, BeginSynchronizedUpdate)?;
    guard.terminal.draw(|f| ui::draw(f, app))?;
    execute!(out, EndSynchronizedUpdate)?;
    out.flush()
}

/// Terminal events on a channel (the reader blocks, so it gets its own thread).
fn spawn_input() -> Receiver<Event> {
    let (tx, rx) = bounded(64);
    std::thread::Builder::new()
        .name("gearphase-input".into())
        .spawn(move || {
            while let Ok(ev) = event::read() {
                if tx.send(ev).is_err() {
                    break;
                }
            }
        })
        .expect("spawn the input thread");
    rx
}
