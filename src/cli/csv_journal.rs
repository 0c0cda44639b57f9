//! The journal and the lock beside the `--csv FILE` of a grid command (`sweep`, `optimal`): every
//! finished row is kept in `FILE.partial` until the CSV is written, and `--resume` completes an
//! interrupted run from it (docs/files-and-interrupts.md).

use std::io::Write;
use std::path::{Path, PathBuf};

use gearphase::io::{Destination, OutputLock};
use gearphase::sweep::{Journal, SweepRow};

use super::grid::{check_writable_file, read_run_journal};

/// The journal beside the output file.
pub fn journal_path(csv: &Path) -> PathBuf {
    let mut name = csv.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    csv.with_file_name(name)
}

/// The lock beside the output file: one run at a time writes it and its journal.
fn lock_path(csv: &Path) -> PathBuf {
    let mut name = std::ffi::OsString::from(".");
    name.push(csv.file_name().unwrap_or_default());
    name.push(".lock");
    csv.with_file_name(name)
}

/// Whether `journal` holds any row (a journal stopped before its first row does not count).
pub fn journal_has_rows(journal: &Path) -> bool {
    std::fs::read_to_string(journal).is_ok_and(|t| {
        t.lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
            .count()
            > 1
    })
}

/// Where a run's finished rows go, held for the run (with the output's lock).
pub struct CsvJournal {
    /// `None` without `--csv`, or when it names a FIFO or a device (no place beside it).
    path: Option<PathBuf>,
    id: String,
    _lock: Option<OutputLock>,
}

impl CsvJournal {
    /// Check that `csv` can be written, lock it, and read the rows to resume: with `resume`
    /// those of its journal (refused if it is another run's), without it none (refused if a
    /// journal with rows would be overwritten). `id` is the run's fingerprint.
    pub fn open(
        csv: Option<&Path>,
        id: String,
        resume: bool,
    ) -> anyhow::Result<(CsvJournal, Vec<SweepRow>)> {
        let Some(csv) = csv else {
            let none = CsvJournal {
                path: None,
                id,
                _lock: None,
            };
            return Ok((none, Vec::new()));
        };
        check_writable_file(csv)?;
        // the journal and the lock live beside the file the CSV names
        let target = match Destination::of(csv) {
            Ok(Destination::File(p)) => p,
            Ok(Destination::Through(_)) => {
                if resume {
                    anyhow::bail!(
                        "nothing to resume: --csv names a FIFO or a device, which keeps no journal"
                    );
                }
                let through = CsvJournal {
                    path: None,
                    id,
                    _lock: None,
                };
                return Ok((through, Vec::new()));
            }
            Err(e) => anyhow::bail!("cannot write {}: {e}", csv.display()),
        };
        let lock = OutputLock::acquire(&lock_path(&target), &target.display().to_string(), true)?;
        let journal = journal_path(&target);
        let mut rows = Vec::new();
        if resume {
            if !journal.exists() {
                anyhow::bail!(
                    "nothing to resume: {} does not exist (run without --resume to start afresh)",
                    journal.display()
                );
            }
            rows = read_run_journal(&journal, &id)?;
            errln!("resuming: {} rows from {}", rows.len(), journal.display());
        } else if journal_has_rows(&journal) {
            anyhow::bail!(
                "{} holds the rows of an interrupted run: add --resume to complete it, or delete it to start afresh",
                journal.display()
            );
        }
        let open = CsvJournal {
            path: Some(journal),
            id,
            _lock: Some(lock),
        };
        Ok((open, rows))
    }

    /// Start the journal with the `resumed` rows (no journal without a place for it).
    pub fn start(&self, resumed: &[SweepRow]) -> anyhow::Result<Option<Journal>> {
        Ok(match &self.path {
            Some(p) => Some(Journal::start(p, &self.id, resumed)?),
            None => None,
        })
    }
}

/// Say on stderr what a run that ended early keeps: its `rows` in `journal` (removed when it
/// holds none), or nothing without `--csv`.
pub fn report_unfinished(journal: Option<&Journal>, rows: usize, total: u64) {
    match journal {
        Some(j) if rows > 0 => errln!(
            "kept {rows} finished rows in {}; rerun the same command with --resume to complete the {total} steady states",
            j.path().display()
        ),
        Some(j) => {
            let _ = std::fs::remove_file(j.path());
        }
        None => errln!("no --csv FILE given: the finished rows are not kept"),
    }
}

/// Write the CSV atomically, then remove the journal it completes.
pub fn finish(
    csv: &Path,
    journal: Option<&Journal>,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> anyhow::Result<()> {
    gearphase::io::write_atomic(csv, write)?;
    if let Some(j) = journal {
        std::fs::remove_file(j.path())?;
    }
    Ok(())
}
