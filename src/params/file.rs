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
