//! SIGINT, SIGTERM and SIGHUP on the command line. One listener thread serves every command
//! (the dashboard has its own): a stage that can stop cleanly (a grid, a branch, a search)
//! asks for [`interrupt_flag`] and sees the first signal as a request to stop; any other
//! moment, or a second signal, ends the process at once. Either way the temporary files of
//! unfinished writes are removed and the exit status is 128 + N, as a shell expects.

use std::sync::Arc;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

/// The flag of every cancellable stage of this run (one run, one flag).
static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
/// Whether a stage that honours the flag is running or has run.
static CANCELLABLE: AtomicBool = AtomicBool::new(false);
/// The signal that asked the run to stop (0: none).
static RECEIVED: AtomicI32 = AtomicI32::new(0);

fn flag() -> &'static Arc<AtomicBool> {
    FLAG.get_or_init(|| Arc::new(AtomicBool::new(false)))
}

/// Start listening. Before this, a signal ends the process by its default action (there is
/// nothing to remove yet).
pub fn listen() -> std::io::Result<()> {
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::spawn(move || {
        for sig in signals.forever() {
            RECEIVED.store(sig, Ordering::Relaxed);
            if CANCELLABLE.load(Ordering::Relaxed) && !flag().swap(true, Ordering::Relaxed) {
                continue;
            }
            gearphase::io::remove_all_and_exit(128 + sig);
        }
    });
    Ok(())
}

/// The flag a signal sets for a stage that stops cleanly on it (the journal keeps every
/// finished row); a second signal ends the process at once.
pub fn interrupt_flag() -> Arc<AtomicBool> {
    CANCELLABLE.store(true, Ordering::Relaxed);
    Arc::clone(flag())
}

/// The exit status for a run that a signal stopped: 128 + N.
pub fn stopped_by_signal() -> Option<u8> {
    match RECEIVED.load(Ordering::Relaxed) {
        0 => None,
        sig => u8::try_from(128 + sig).ok(),
    }
}
