//! Background workers: the model builder, the live simulation, the steady state at the
//! operating point, the phase sweep (or the phase map of three or four stages), the (Omega, phi) map, the branch of periodic orbits, the
//! stiffness view's samples, the exports and the snapshots.
//!
//! Each runs on its own thread and takes jobs from a [`Latest`] mailbox: posting a job never
//! blocks and replaces the one still waiting (gitui's pattern), so a held key never queues
//! models or sweeps. Answers come back as [`Report`]s on one channel. Every job carries the
//! generation it was made for; the UI drops any answer whose generation is not current, and a
//! new job cancels the running one through the library's [`Cancel`] token so stale work stops
//! at once: the engines look at it every few thousand substeps while a job watches it
//! (`Cancel::watch`).

pub mod branch;
pub mod design;
pub mod export;
pub mod map;
pub mod model;
pub mod point;
pub mod sim;
pub mod snapshot;
pub mod stiffness;
pub mod sweep;
pub mod torus;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crossbeam_channel::{Receiver, SendTimeoutError, Sender, TrySendError, bounded};

/// What a worker sends to the UI.
#[derive(Debug, Clone)]
pub enum Report {
    Model(model::ModelMsg),
    Frame(sim::LiveFrame),
    Point(point::PointMsg),
    Sweep(sweep::SweepMsg),
    Torus(torus::TorusMsg),
    Map(map::MapMsg),
    Branch(branch::BranchMsg),
    Stiffness(stiffness::StiffnessMsg),
    Export(export::ExportMsg),
    Snapshot(snapshot::SnapshotMsg),
    Design(design::DesignMsg),
    /// A worker panicked (its message is on stderr): the dashboard cannot go on without it.
    Died(&'static str),
}

/// The cancellation token shared between the UI and one job: the library's.
pub use crate::solve::Cancel;

/// Set while a phase sweep runs: the map worker waits between cells so the sweep (what the
/// user is watching) gets the cores.
#[derive(Debug, Clone, Default)]
pub struct SweepBusy(Arc<AtomicBool>);

impl SweepBusy {
    pub fn set(&self, busy: bool) {
        self.0.store(busy, Ordering::Relaxed);
    }
    pub fn get(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// A mailbox that holds at most one waiting job: [`Latest::post`] never blocks and drops the
/// job still waiting, if any, for the new one; the worker takes jobs from [`Latest::jobs`].
#[derive(Debug, Clone)]
pub struct Latest<T> {
    tx: Sender<T>,
    rx: Receiver<T>,
}

impl<T> Default for Latest<T> {
    fn default() -> Self {
        let (tx, rx) = bounded(1);
        Latest { tx, rx }
    }
}

impl<T> Latest<T> {
    /// Leave `job` for the worker in place of any job it has not taken yet.
    pub fn post(&self, job: T) {
        let mut job = job;
        loop {
            match self.tx.try_send(job) {
                Ok(()) | Err(TrySendError::Disconnected(_)) => return,
                Err(TrySendError::Full(j)) => {
                    // the worker may take the waiting job meanwhile: then the slot is free
                    let _ = self.rx.try_recv();
                    job = j;
                }
            }
        }
    }

    /// The worker's end: blocks in `recv` until a job is posted (ends when every poster has
    /// gone).
    pub fn jobs(&self) -> Receiver<T> {
        self.rx.clone()
    }
}

/// Spawn the worker `name` running `body`; if it panics, [`Report::Died`] says so on `out`
/// (the panic hook has restored the terminal and printed the message).
pub(crate) fn spawn_worker(
    name: &'static str,
    out: Sender<Report>,
    body: impl FnOnce() + Send + 'static,
) -> JoinHandle<()> {
    spawn_named(name, move || {
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(body));
        if result.is_err() {
            let _ = out.send_timeout(Report::Died(name), Duration::from_secs(1));
        }
    })
}

/// Spawn a named thread (a failure to spawn one is fatal for the dashboard).
pub(crate) fn spawn_named(name: &str, body: impl FnOnce() + Send + 'static) -> JoinHandle<()> {
    std::thread::Builder::new()
        .name(format!("gearphase-{name}"))
        .spawn(body)
        .unwrap_or_else(|e| panic!("spawn the {name} thread: {e}"))
}

/// The library's price of `omegas x phases` steady states of `model` on `threads` workers, the
/// rule the command line's sweeps apply before they allocate anything (`sweep::Budget`, time
/// and memory), with the memory the live point holds beside the grid (its run with the kept
/// series, the sim worker's): `Err` with its figures when the grid is over it. The one place
/// the sweep and map workers ask.
pub(crate) fn admit(
    model: &crate::Model,
    omegas: Vec<f64>,
    phases: Vec<f64>,
    settings: &crate::SolveSettings,
    threads: usize,
) -> crate::Result<()> {
    use crate::sweep::{Budget, Mode, SweepPlan};
    let plan = SweepPlan {
        omegas,
        phases,
        mode: Mode::Independent,
    };
    let mut budget = Budget::estimate(&plan, model, settings, threads, model.fastest_rate());
    let point = crate::SolveSettings {
        keep_series: true,
        ..settings.clone()
    };
    let live = crate::solve::cost::RunCost::of(model, 1.0, &point, 1.0);
    budget.memory_bytes = budget
        .memory_bytes
        .saturating_add(live.run_bytes)
        .saturating_add(live.cached_bytes)
        .saturating_add(crate::solve::cost::live_view_extra_bytes(model, &point));
    budget.within_limits().map_err(|e| {
        e.hinted([
            crate::error::Hint::FewerPoints,
            crate::error::Hint::ShorterRun,
            crate::error::Hint::MemoryLimit,
        ])
    })
}

/// Send a message that must not be lost (a result) without blocking forever: retry while the
/// UI is busy, give up when the job is cancelled or the UI has gone.
pub(crate) fn deliver(tx: &Sender<Report>, msg: Report, cancel: &Cancel) -> bool {
    let mut msg = msg;
    loop {
        match tx.send_timeout(msg, Duration::from_millis(50)) {
            Ok(()) => return true,
            Err(SendTimeoutError::Disconnected(_)) => return false,
            Err(SendTimeoutError::Timeout(m)) => {
                if cancel.is_cancelled() {
                    return false;
                }
                msg = m;
            }
        }
    }
}

/// Join `thread` if it ends within `limit`; otherwise leave it (it ends with the process).
pub fn join_within(thread: JoinHandle<()>, limit: Duration) {
    let start = Instant::now();
    while !thread.is_finished() && start.elapsed() < limit {
        std::thread::sleep(Duration::from_millis(5));
    }
    if thread.is_finished() {
        let _ = thread.join();
    }
}

#[cfg(test)]
mod tests {
    use super::Latest;

    #[test]
    fn a_posted_job_replaces_the_one_still_waiting() {
        let mailbox = Latest::default();
        for job in 1..=5 {
            mailbox.post(job);
        }
        let jobs = mailbox.jobs();
        assert_eq!(jobs.try_recv(), Ok(5));
        assert!(jobs.try_recv().is_err());
        mailbox.post(6);
        assert_eq!(jobs.try_recv(), Ok(6));
    }
}
