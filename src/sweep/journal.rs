//! The journal of a grid run in progress: its header and resumed rows written at the start,
//! then every row appended as it finishes (one `write` per finished point, not buffered), so a
//! run stopped in any way (Ctrl-C, SIGKILL, SIGHUP, a full disk) resumes from every row it
//! finished. A stop in the middle of a write leaves at most a torn last line, which
//! [`read_journal`](super::read_journal) drops.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::plan::SweepRow;
use super::table::{write_journal, write_journal_rows};
use crate::error::{Error, Result};

/// A journal open for appending, shared by the worker threads.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    /// The open file, or the first failure to write it (then nothing more is written).
    file: Mutex<std::result::Result<File, Option<std::io::Error>>>,
}

impl Journal {
    /// Start the journal at `path` for the run `fingerprint` with the `resumed` rows
    /// (written atomically, replacing an older journal), open for appending.
    pub fn start(path: &Path, fingerprint: &str, resumed: &[SweepRow]) -> Result<Journal> {
        Self::start_with(path, |w| write_journal(w, fingerprint, resumed))
    }

    /// Start a journal whose first lines `header` writes (atomically, replacing an older
    /// journal), open for appending: for records other than sweep rows.
    pub fn start_with(
        path: &Path,
        header: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<Journal> {
        crate::io::write_atomic(path, header)?;
        let file = OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|source| Error::Io {
                path: path.to_path_buf(),
                source,
            })?;
        Ok(Journal {
            path: path.to_path_buf(),
            file: Mutex::new(Ok(file)),
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Append `rows` in one write; false once a write has failed (the run should stop).
    pub fn append(&self, rows: &[SweepRow]) -> bool {
        let mut text = Vec::new();
        write_journal_rows(&mut text, rows).expect("writing to memory");
        self.append_text(&text)
    }

    /// Append `text` (whole lines) in one write; false once a write has failed.
    pub fn append_text(&self, text: &[u8]) -> bool {
        let mut slot = self.file.lock().unwrap_or_else(|e| e.into_inner());
        let Ok(file) = slot.as_mut() else {
            return false;
        };
        match file.write_all(text) {
            Ok(()) => true,
            Err(e) => {
                *slot = Err(Some(e));
                false
            }
        }
    }

    /// The write that failed, if one did (given once).
    pub fn failure(&self) -> Option<Error> {
        let mut slot = self.file.lock().unwrap_or_else(|e| e.into_inner());
        match &mut *slot {
            Ok(_) => None,
            Err(e) => e.take().map(|source| Error::Io {
                path: self.path.clone(),
                source,
            }),
        }
    }
}
