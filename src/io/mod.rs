//! Output files: a regular file is written to a temporary sibling and renamed, so an interrupt
//! never leaves half a file; a symlink is followed to its target; a FIFO or a device is written
//! through ([`destination`]).

mod destination;
mod lock;
pub mod provenance;

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::Path;

pub use destination::{Destination, temporary_beside};
pub use lock::{DIR_LOCK_FILE, OutputLock};
pub use provenance::Provenance;

use crate::error::{Error, Result};
use crate::measure::TimeSeries;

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
    let placed = draw(&tmp).and_then(|()| {
        match &dest {
            Destination::File(p) => std::fs::rename(&tmp, p),
            Destination::Through(p) => {
                write_through(p, |w| std::io::copy(&mut File::open(&tmp)?, w).map(|_| ()))
            }
        }
        .map_err(io_err)
    });
    if placed.is_err() || matches!(dest, Destination::Through(_)) {
        let _ = std::fs::remove_file(&tmp);
    }
    placed
}

/// The temporary sibling, filled, synced and renamed over `file`.
fn replace(
    file: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let tmp = temporary_beside(file, "");
    let result = (|| {
        let mut w = BufWriter::new(File::create(&tmp)?);
        fill(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, file)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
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

/// CSV header of a steady-state time series (`_nd`: dimensionless as in docs/model.md section
/// 4.6; `k1`, `k2` relative to the mean).
pub const SERIES_HEADER: &str =
    "tau_nd,u1_nd,u1_dot_nd,u2_nd,u2_dot_nd,u3_nd,u3_dot_nd,k1_rel,k2_rel";

/// Write a time series as CSV: the run record, then `tau, u1, u1', u2, u2', u3, u3', k1/kbar1,
/// k2/kbar2`.
pub fn write_series_csv(path: &Path, series: &TimeSeries, run: &Provenance) -> Result<()> {
    write_atomic(path, |w| {
        run.write_csv_comment(w)?;
        write_series(w, series)
    })
}

/// The CSV of [`write_series_csv`] (header and rows) on `w`.
pub fn write_series(w: &mut dyn Write, series: &TimeSeries) -> std::io::Result<()> {
    writeln!(w, "{SERIES_HEADER}")?;
    for s in &series.samples {
        let y = s.y;
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{}",
            s.tau, y[0], y[3], y[1], y[4], y[2], y[5], s.kappa[0], s.kappa[1]
        )?;
    }
    Ok(())
}
