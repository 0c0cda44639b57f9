//! The design worker: reads a design search's outputs (`designs.csv` in the directory that
//! `gearphase design ... --out DIR` wrote) with the library's reader
//! ([`crate::design::output::read_designs`]) for the design view, off the UI thread (a search of
//! thousands of sets is a file of megabytes).

use std::path::PathBuf;
use std::thread::JoinHandle;

use crossbeam_channel::Sender;

use super::{Cancel, Latest, Report, deliver, spawn_worker};
use crate::design::output::{Designs, read_designs};
use crate::tui::text::error_text;

/// One search to read, with the load generation the UI gave it.
#[derive(Debug, Clone)]
pub struct DesignJob {
    pub generation: u64,
    pub source: PathBuf,
}

#[derive(Debug, Clone)]
pub struct DesignMsg {
    pub generation: u64,
    pub result: Result<Designs, String>,
}

/// What the design worker answers for `job`.
pub fn read(job: &DesignJob) -> DesignMsg {
    DesignMsg {
        generation: job.generation,
        result: read_designs(&job.source).map_err(|e| error_text(&e)),
    }
}

pub fn spawn(jobs: &Latest<DesignJob>, out: Sender<Report>) -> JoinHandle<()> {
    let jobs = jobs.jobs();
    spawn_worker("design", out.clone(), move || {
        while let Ok(job) = jobs.recv() {
            if !deliver(&out, Report::Design(read(&job)), &Cancel::new()) {
                return;
            }
        }
    })
}
