//! The export worker (`e`): writes the CSV files of [`super::super::export`] off the UI thread
//! (a record of 200 cycles at 512 samples is about 26 MB of text) and reports what it wrote.

use std::thread::JoinHandle;

use crossbeam_channel::Sender;

use super::{Cancel, Latest, Report, deliver, spawn_worker};
use crate::tui::export::{ExportJob, write};

#[derive(Debug, Clone)]
pub struct ExportMsg {
    /// What was exported (its gear set and operating point count as saved), and the message.
    pub job: Box<ExportJob>,
    pub result: Result<String, String>,
}

pub fn spawn(jobs: &Latest<ExportJob>, out: Sender<Report>) -> JoinHandle<()> {
    let jobs = jobs.jobs();
    spawn_worker("export", out.clone(), move || {
        while let Ok(job) = jobs.recv() {
            let result = write(&job);
            let msg = Report::Export(ExportMsg {
                job: Box::new(job),
                result,
            });
            if !deliver(&out, msg, &Cancel::new()) {
                return;
            }
        }
    })
}
