//! The temporary siblings of atomic writes, known to the process: a signal that ends a run
//! (Ctrl-C, SIGTERM, SIGHUP, a timeout) removes them through [`remove_all_and_exit`] instead of
//! leaving `NAME.PID.tmp` behind, which for a long record can be gigabytes.

use std::fs::File;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// The temporaries that exist (or are about to) in this process.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn live() -> MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// A temporary file of this process: removed when dropped unless it was renamed into place.
#[derive(Debug)]
pub struct Temporary {
    path: PathBuf,
    placed: bool,
}

impl Temporary {
    /// Create the temporary `path`, registered before it exists, so that a signal either sees
    /// it or stops this thread before it is created.
    pub fn create(path: PathBuf) -> io::Result<(Temporary, File)> {
        let mut live = live();
        let file = File::create(&path)?;
        live.push(path.clone());
        Ok((
            Temporary {
                path,
                placed: false,
            },
            file,
        ))
    }

    /// Register `path` for an encoder that creates the file itself (a PNG).
    pub fn reserve(path: PathBuf) -> Temporary {
        live().push(path.clone());
        Temporary {
            path,
            placed: false,
        }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Rename the temporary over `dest`; on failure it is removed (by the drop).
    pub fn rename_to(mut self, dest: &Path) -> io::Result<()> {
        std::fs::rename(&self.path, dest)?;
        self.placed = true;
        Ok(())
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        let mut live = live();
        if !self.placed {
            let _ = std::fs::remove_file(&self.path);
        }
        if let Some(i) = live.iter().position(|p| *p == self.path) {
            live.swap_remove(i);
        }
    }
}

/// Remove every temporary of this process and end it with `code`. The registry stays locked
/// until the process is gone, so no other thread creates a new temporary meanwhile.
pub fn remove_all_and_exit(code: i32) -> ! {
    let live = live();
    for path in live.iter() {
        let _ = std::fs::remove_file(path);
    }
    std::process::exit(code)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dropped_temporary_is_removed_and_a_placed_one_kept() {
        let dir = std::env::temp_dir().join(format!("gearphase-temporary-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (t, _) = Temporary::create(dir.join("a.tmp")).unwrap();
        assert!(live().contains(&dir.join("a.tmp")));
        drop(t);
        assert!(!dir.join("a.tmp").exists());
        assert!(!live().contains(&dir.join("a.tmp")));
        let (t, _) = Temporary::create(dir.join("b.tmp")).unwrap();
        t.rename_to(&dir.join("b.csv")).unwrap();
        assert!(dir.join("b.csv").exists());
        assert!(!live().contains(&dir.join("b.tmp")));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
