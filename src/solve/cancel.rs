//! Cancelling a computation in progress from another thread, without a token in every
//! signature: [`watching`] makes a flag the current thread's for the length of a call, and the
//! engines' long loops ask [`requested`] every [`POLL_EVERY`] substeps and per mesh piece, then
//! stop with [`Error::Cancelled`](crate::Error::Cancelled). A run that is not cancelled does the
//! same arithmetic as before, so its results are the same to the bit.
//!
//! The flag belongs to the thread that called [`watching`]: a call that hands work to other
//! threads (a rayon grid) makes each piece of work watch the flag itself (`sweep::run_grid`).

use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};

/// Substeps an engine's inner loop takes between two looks at the flag (a look is a
/// thread-local read; a substep is a 7x7 product, so the looks cost well under 0.1 %).
pub const POLL_EVERY: u32 = 1024;

thread_local! {
    /// The flag watched on this thread, or null.
    static WATCHED: Cell<*const AtomicBool> = const { Cell::new(std::ptr::null()) };
}

/// Run `f` with `flag` watched on this thread: once the flag is set, the engines stop within
/// [`POLL_EVERY`] substeps. Nested calls watch the innermost flag and restore the outer one.
pub fn watching<R>(flag: &AtomicBool, f: impl FnOnce() -> R) -> R {
    struct Restore(*const AtomicBool);
    impl Drop for Restore {
        fn drop(&mut self) {
            WATCHED.with(|w| w.set(self.0));
        }
    }
    let _restore = Restore(WATCHED.with(|w| w.replace(flag)));
    f()
}

/// Whether the flag watched on this thread (if any) is set.
#[inline]
pub fn requested() -> bool {
    let p = WATCHED.with(Cell::get);
    // SAFETY: a non-null pointer was set by `watching` from a reference that outlives the
    // call it wraps, and is restored (by the guard's drop, also on unwind) before it returns.
    !p.is_null() && unsafe { (*p).load(Ordering::Relaxed) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flag_is_seen_only_while_watched_and_nesting_restores() {
        let outer = AtomicBool::new(true);
        let inner = AtomicBool::new(false);
        assert!(!requested());
        watching(&outer, || {
            assert!(requested());
            watching(&inner, || assert!(!requested()));
            assert!(requested());
        });
        assert!(!requested());
    }
}
