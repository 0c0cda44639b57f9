//! Reading a preset file: a regular file of bounded size holding at least one setting.

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// Largest preset file read [bytes]; the shipped ones are under 2 KiB.
pub const MAX_PRESET_BYTES: u64 = 1 << 20;

/// Largest JSON or CSV result read for its gear set [bytes] (a sweep's JSON of a large map).
pub const MAX_RESULT_BYTES: u64 = 1 << 28;

/// The text of the preset at `path`. The file type is checked before the file is opened, so a
/// FIFO or a device is refused without blocking or reading it.
pub(super) fn read_preset(path: &Path, max_bytes: u64) -> Result<String> {
    let io = |source| Error::Io {
        path: path.into(),
        source,
    };
    let refuse = |message: String| Error::Config {
        path: path.into(),
        message,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a directory"
        } else {
            "a special file (FIFO, device or socket)"
        };
        return Err(refuse(format!("is {what} (allowed: a regular TOML file)")));
    }
    if meta.len() > max_bytes {
        return Err(refuse(format!(
            "is {} bytes (allowed: a preset of at most {max_bytes} bytes)",
            meta.len()
        )));
    }
    let mut text = String::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(max_bytes + 1)
        .read_to_string(&mut text)
        .map_err(io)?;
    Ok(text)
}

/// Refuse a preset with no settings (an empty file, or comments only): it would silently be
/// the defaults.
pub(super) fn require_settings(text: &str) -> std::result::Result<(), String> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| e.to_string())?;
    if table.is_empty() {
        return Err(
            "holds no settings (allowed: a TOML preset with at least one key, \
                    e.g. teeth = [12, 24, 12, 24]; see assets/presets/defaults.toml)"
                .into(),
        );
    }
    Ok(())
}

/// The line of a CSV result before its preset TOML (each TOML line follows as `#   LINE`);
/// written by [`crate::provenance`], read back here.
pub const CSV_PRESET_MARK: &str = "# preset (TOML):";

/// The preset TOML a result carries: a JSON result's `run.preset_toml`, or the `#   ` lines
/// after [`CSV_PRESET_MARK`] of a CSV result; `None` when `text` is neither.
pub(crate) fn preset_of_result(text: &str) -> Option<String> {
    if let Ok(v) = serde_json::from_str::<serde_json::Value>(text) {
        return v["run"]["preset_toml"].as_str().map(str::to_string);
    }
    let mut lines = text.lines().skip_while(|l| *l != CSV_PRESET_MARK);
    lines.next()?;
    let toml: Vec<&str> = lines.map_while(|l| l.strip_prefix("#   ")).collect();
    Some(toml.join("\n") + "\n")
}

/// An error for a result file that carries no gear set.
pub(crate) fn no_preset(path: &std::path::Path) -> Error {
    Error::Config {
        path: path.into(),
        message: "holds no gear set (allowed: a TOML preset, or a JSON or CSV result of \
                  gearphase that carries its run record)"
            .into(),
    }
}
