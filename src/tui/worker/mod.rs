//! Background workers: the live simulation, the phase sweep, the (Omega, phi) map and the
//! branch of periodic orbits.
//!
//! Each runs on its own thread, takes jobs over a bounded `crossbeam-channel` and answers over
//! another bounded channel. Every job carries the generation it was made for; the UI drops any
//! answer whose generation is not current, and a new job cancels the running one through an
//! the library's [`Cancel`] token so stale work stops at once: the engines look at it every few
//! thousand substeps while a job watches it (`Cancel::watch`).

pub mod branch;
pub mod map;
pub mod sim;
pub mod sweep;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crossbeam_channel::{Receiver, SendTimeoutError, Sender};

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

/// Send a message that must not be lost (a result) without blocking forever: retry while the
/// UI is busy, give up when the job is cancelled or the UI has gone.
pub(crate) fn deliver<T>(tx: &Sender<T>, mut msg: T, cancel: &Cancel) -> bool {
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

/// The newest job waiting in `rx`, if any (older ones are stale and skipped).
pub(crate) fn latest<T>(rx: &Receiver<T>, first: T) -> T {
    let mut job = first;
    while let Ok(next) = rx.try_recv() {
        job = next;
    }
    job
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
