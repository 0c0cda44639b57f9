//! Output files: a regular file is written to a temporary sibling and renamed, so an interrupt
//! never leaves half a file; a symlink is followed to its target; a FIFO or a device is written
//! through ([`destination`]).

mod destination;
mod lock;
mod temporary;

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::Path;

pub use destination::{Destination, temporary_beside};
pub use lock::{DIR_LOCK_FILE, OutputLock};
use temporary::Temporary;
pub use temporary::remove_all_and_exit;

use crate::error::{Error, Result};

/// Write `path` atomically: `fill` writes into a temporary sibling of the file `path` names
/// (its symlinks followed), which is renamed over it on success and removed on failure. A FIFO
/// or a device is opened and written through instead (opening a FIFO waits for its reader).
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let io_err = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    match Destination::of(path).map_err(io_err)? {
        Destination::Through(p) => write_through(&p, fill).map_err(io_err),
        Destination::File(p) => replace(&p, fill).map_err(io_err),
    }
}

/// [`write_atomic`] for an encoder that writes a named file itself (a PNG): `draw` fills the
/// temporary file it is given (its name ends in `suffix`), which then takes `path`'s place, or
/// for a FIFO or a device is copied into it.
pub fn write_atomic_by_name(
    path: &Path,
    suffix: &str,
    draw: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    let io_err = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let (tmp, dest) = match Destination::of(path).map_err(io_err)? {
        Destination::File(p) => (temporary_beside(&p, suffix), Destination::File(p)),
        // the device's directory (/dev) is not for our files
        Destination::Through(p) => {
            let name = std::path::PathBuf::from(p.file_name().unwrap_or_default());
            let tmp = temporary_beside(&std::env::temp_dir().join(name), suffix);
            (tmp, Destination::Through(p))
        }
    };
    let tmp = Temporary::reserve(tmp);
    draw(tmp.path())?;
    match &dest {
        Destination::File(p) => tmp.rename_to(p),
        Destination::Through(p) => write_through(p, |w| {
            std::io::copy(&mut File::open(tmp.path())?, w).map(|_| ())
        }),
    }
    .map_err(io_err)
}

/// The temporary sibling, filled, synced and renamed over `file`.
fn replace(
    file: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let (tmp, file_handle) = Temporary::create(temporary_beside(file, ""))?;
    let mut w = BufWriter::new(file_handle);
    fill(&mut w)?;
    w.flush()?;
    w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
    tmp.rename_to(file)
}

/// Open a FIFO or device as it is (not created, not truncated) and write `fill` into it.
fn write_through(
    file: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let mut w = BufWriter::new(OpenOptions::new().write(true).open(file)?);
    fill(&mut w)?;
    w.flush()
}
