//! The snapshot key: the screen as SVG ([`svg`]) and the focused pane's data as PNG
//! ([`chart`], through the plotting module), written atomically on the snapshot worker, named
//! after the gear set and the time (`ratio1-20261225T081530Z.svg`, `.png`; a second snapshot
//! of the same second gets `-2`), for a slide.

pub mod chart;
pub mod svg;

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use ratatui::buffer::Buffer;

use super::state::State;
use crate::io::write_atomic;
use chart::ChartData;

/// Everything one snapshot writes, taken from the dashboard when the key is pressed.
#[derive(Debug, Clone)]
pub struct SnapshotJob {
    pub dir: PathBuf,
    /// The gear set's name (the files' names start with it).
    pub name: String,
    /// What the PNG's title says first: the gear set and the operating point.
    pub label: String,
    /// The screen as last drawn.
    pub screen: Buffer,
    /// The screen's colours (false under `NO_COLOR`: an SVG without colour).
    pub colour: bool,
    /// The focused pane's data.
    pub chart: ChartData,
    pub time: SystemTime,
}

impl SnapshotJob {
    /// The snapshot of `screen` as `s` shows it.
    pub fn of(s: &State, screen: Buffer, time: SystemTime) -> Self {
        SnapshotJob {
            dir: s.export_dir.clone(),
            name: s.study.params.name.clone(),
            label: format!(
                "{}, Omega {}, phi {:.4}",
                s.study.params.name,
                s.study.op.omega,
                s.study.op.phase()
            ),
            screen,
            colour: s.view.theme.colored(),
            chart: ChartData::of(s),
            time,
        }
    }
}

/// Write the SVG and the PNG (or say why there is no PNG); returns the message to show.
pub fn write(job: &SnapshotJob) -> Result<String, String> {
    let dir = std::path::absolute(&job.dir).unwrap_or_else(|_| job.dir.clone());
    let stem = free_stem(&dir, &file_stem(&job.name, job.time));
    let svg_name = format!("{stem}.svg");
    let text = svg::svg(&job.screen, job.colour);
    write_atomic(&dir.join(&svg_name), |w| w.write_all(text.as_bytes()))
        .map_err(|e| e.to_string())?;
    let png_name = format!("{stem}.png");
    let png = match chart::write_png(&job.chart, &job.label, &dir.join(&png_name)) {
        Ok(()) => png_name,
        Err(chart::NoChart(why)) => {
            return Ok(format!(
                "snapshot {svg_name} in {} (no PNG: {why})",
                dir.display()
            ));
        }
    };
    Ok(format!("snapshot {svg_name}, {png} in {}", dir.display()))
}

/// `<set name>-<UTC time>` (the name's characters other than letters and digits as `_`).
pub fn file_stem(name: &str, now: SystemTime) -> String {
    let name: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("{name}-{}", super::export::utc_stamp(now))
}

/// `stem`, or `stem-2`, `stem-3` ... where a snapshot of that name is already there.
fn free_stem(dir: &Path, stem: &str) -> String {
    let taken = |s: &str| {
        ["svg", "png"]
            .iter()
            .any(|e| dir.join(format!("{s}.{e}")).exists())
    };
    if !taken(stem) {
        return stem.to_string();
    }
    (2..)
        .map(|k| format!("{stem}-{k}"))
        .find(|s| !taken(s))
        .expect("a free name")
}
