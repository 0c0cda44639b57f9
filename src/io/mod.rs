//! Output files: written to a temporary sibling and renamed, so an interrupt never leaves half a file.

use std::io::{BufWriter, Write};
use std::path::Path;

use crate::error::{Error, Result};
use crate::measure::TimeSeries;

/// Write `path` atomically: `fill` writes into `path.tmp`, which is renamed over `path` on success
/// and removed on failure.
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let io_err = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut tmp_name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    let tmp = path.with_file_name(tmp_name);
    let result = (|| {
        let file = std::fs::File::create(&tmp)?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io_err)
}

/// CSV header of a steady-state time series (dimensionless; `k1`, `k2` relative to the mean).
pub const SERIES_HEADER: &str = "tau,u1,u1_dot,u2,u2_dot,u3,u3_dot,k1_rel,k2_rel";

/// Write a time series as CSV: `tau, u1, u1', u2, u2', u3, u3', k1/kbar1, k2/kbar2`.
pub fn write_series_csv(path: &Path, series: &TimeSeries) -> Result<()> {
    write_atomic(path, |w| {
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
    })
}
