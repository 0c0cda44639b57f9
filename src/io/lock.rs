//! One run at a time per output: an advisory lock (`flock`, through `File::try_lock`) on a lock
//! file, held while the run writes. The kernel drops it when the process ends, however it ends
//! (SIGKILL included), so a lock is never stale; the file names the holder for the message.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The lock file of an output directory (`compare --out`, `response`/`spectrum --out`): one
/// run at a time writes into a directory, whichever command it is.
pub const DIR_LOCK_FILE: &str = ".gearphase.lock";

/// A held lock; released (and its file removed, if asked) when dropped.
#[derive(Debug)]
pub struct OutputLock {
    file: File,
    path: PathBuf,
    remove: bool,
}

impl OutputLock {
    /// Lock `path` (created if absent) for the output `what` names, or say which run holds it.
    /// `remove` deletes the lock file on release (for a lock beside a single output file).
    pub fn acquire(path: &Path, what: &str, remove: bool) -> Result<OutputLock> {
        let io_err = |source| Error::Io {
            path: path.to_path_buf(),
            source,
        };
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(io_err)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = file.read_to_string(&mut holder);
                let holder = holder.trim();
                let holder = if holder.is_empty() {
                    "another gearphase run".to_string()
                } else {
                    format!("another gearphase run ({holder})")
                };
                return Err(Error::Config {
                    path: path.to_path_buf(),
                    message: format!(
                        "{what} is in use by {holder}; wait for it to end, or write elsewhere"
                    ),
                });
            }
            Err(TryLockError::Error(e)) => return Err(io_err(e)),
        }
        let me = format!(
            "pid {}: {}\n",
            std::process::id(),
            std::env::args().collect::<Vec<_>>().join(" ")
        );
        file.set_len(0)
            .and_then(|()| file.rewind())
            .and_then(|()| file.write_all(me.as_bytes()))
            .map_err(io_err)?;
        Ok(OutputLock {
            file,
            path: path.to_path_buf(),
            remove,
        })
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        if self.remove {
            let _ = std::fs::remove_file(&self.path);
        }
        let _ = self.file.unlock();
    }
}
