//! Cancelling a computation in progress from another thread: the library's one mechanism.
//!
//! A [`Cancel`] token is what a caller hands to every long library call (`sweep::run_grid`,
//! `sweep::phase_sweep`, `sweep::run_sweep`) and keeps a clone of, to [`Cancel::cancel`] it
//! from anywhere (a signal handler, the dashboard's UI thread). The calls stop between their
//! points with [`Error::Cancelled`](crate::Error::Cancelled); inside a point, the engines see
//! the token without it being passed through every signature: [`Cancel::watch`] makes it the
//! current thread's for the length of a call, and the engines' long loops ask [`requested`]
//! every [`POLL_EVERY`] substeps and per mesh piece. A run that is not cancelled does the same
//! arithmetic as before, so its results are the same to the bit.
//!
//! A watch belongs to the thread that made it: a call that hands work to other threads (a
//! rayon grid) watches the token again in each piece of work (`sweep::run_grid` does).

use std::cell::Cell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};

/// Substeps an engine's inner loop takes between two looks at the token (a look is a
/// thread-local read; a substep is a 7x7 product, so the looks cost well under 0.1 %).
pub const POLL_EVERY: u32 = 1024;

/// A cancellation token: cheap to clone, every clone the same token.
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A token not cancelled.
    pub fn new() -> Self {
        Self::default()
    }

    /// Cancel every computation that has this token.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// `Err(Cancelled)` once cancelled.
    pub fn check(&self) -> Result<()> {
        if self.is_cancelled() {
            Err(Error::Cancelled)
        } else {
            Ok(())
        }
    }

    /// Run `f` with this token watched on this thread: once it is cancelled, the engines stop
    /// within [`POLL_EVERY`] substeps. Nested watches see the innermost token and restore the
    /// outer one.
    pub fn watch<R>(&self, f: impl FnOnce() -> R) -> R {
        struct Restore(*const AtomicBool);
        impl Drop for Restore {
            fn drop(&mut self) {
                WATCHED.with(|w| w.set(self.0));
            }
        }
        let flag: &AtomicBool = &self.0;
        let _restore = Restore(WATCHED.with(|w| w.replace(flag)));
        f()
    }
}

impl From<Arc<AtomicBool>> for Cancel {
    /// A token on a flag that something else sets too (a signal handler registered on it).
    fn from(flag: Arc<AtomicBool>) -> Self {
        Cancel(flag)
    }
}

thread_local! {
    /// The flag of the token watched on this thread, or null.
    static WATCHED: Cell<*const AtomicBool> = const { Cell::new(std::ptr::null()) };
}

/// Whether the token watched on this thread (if any) is cancelled: what the engines ask.
#[inline]
pub fn requested() -> bool {
    let p = WATCHED.with(Cell::get);
    // SAFETY: a non-null pointer was set by `Cancel::watch` from the token's flag, which its
    // `&self` keeps alive for the call it wraps, and is restored (by the guard's drop, also on
    // unwind) before that call returns.
    !p.is_null() && unsafe { (*p).load(Ordering::Relaxed) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_token_is_seen_only_while_watched_and_nesting_restores() {
        let (outer, inner) = (Cancel::new(), Cancel::new());
        outer.cancel();
        assert!(!requested());
        outer.watch(|| {
            assert!(requested());
            inner.watch(|| assert!(!requested()));
            assert!(requested());
        });
        assert!(!requested());
        assert!(matches!(outer.check(), Err(Error::Cancelled)));
        assert!(inner.check().is_ok());
    }

    #[test]
    fn clones_are_one_token() {
        let a = Cancel::new();
        let b = a.clone();
        b.cancel();
        assert!(a.is_cancelled());
    }
}
