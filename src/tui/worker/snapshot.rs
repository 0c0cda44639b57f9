//! The snapshot worker: writes the SVG of the screen and the PNG of the focused pane
//! ([`super::super::snapshot`]) off the UI thread and reports what it wrote.

use std::thread::JoinHandle;

use crossbeam_channel::Sender;

use super::{Cancel, Latest, Report, deliver, spawn_worker};
use crate::tui::snapshot::{SnapshotJob, write};

#[derive(Debug, Clone)]
pub struct SnapshotMsg {
    /// The message naming the files written, or the error.
    pub result: Result<String, String>,
}

pub fn spawn(jobs: &Latest<SnapshotJob>, out: Sender<Report>) -> JoinHandle<()> {
    let jobs = jobs.jobs();
    spawn_worker("snapshot", out.clone(), move || {
        while let Ok(job) = jobs.recv() {
            let msg = Report::Snapshot(SnapshotMsg {
                result: write(&job),
            });
            if !deliver(&out, msg, &Cancel::new()) {
                return;
            }
        }
    })
}
