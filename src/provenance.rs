//! What a result was computed from, written into every JSON and CSV result so it can be run
//! again to the bit: the tool and its version, the whole gear set as preset TOML, and the
//! solver settings (docs/units.md, "Reproducible results").
//!
//! A JSON result is itself a preset: `--preset result.json` reads its `run.preset_toml`
//! ([`crate::GearTrainParams::load`]); a CSV result carries the same TOML in `#` lines.

use std::io::Write;

use serde::Serialize;

use crate::params::GearTrainParams;
use crate::solve::SolveSettings;

/// The tool and version that wrote a result.
pub const TOOL: &str = concat!("gearphase ", env!("CARGO_PKG_VERSION"));

pub use crate::params::CSV_PRESET_MARK;

/// The record of a run: the `run` object of a JSON result, the `#` lines of a CSV result.
#[derive(Debug, Clone, Serialize)]
pub struct Provenance {
    /// `gearphase X.Y.Z`.
    pub tool: &'static str,
    /// The whole gear set as a preset file: every key, defaults included.
    pub preset_toml: String,
    /// The solver settings, every field (the default `steady` included).
    pub settings: serde_json::Value,
}

impl Provenance {
    /// The record of a run of `params` with `settings`.
    pub fn new(params: &GearTrainParams, settings: &SolveSettings) -> Self {
        let mut settings_json = serde_json::to_value(settings).unwrap_or_default();
        if let serde_json::Value::Object(map) = &mut settings_json {
            // SolveSettings leaves out a marching `steady` (for its fingerprints); a record
            // names it, so it stays true whatever the default becomes
            map.insert("steady".into(), serde_json::json!(settings.steady));
        }
        Provenance {
            tool: TOOL,
            preset_toml: preset_toml(params),
            settings: settings_json,
        }
    }

    /// Write the record as CSV comment lines (before the header row).
    pub fn write_csv_comment(&self, w: &mut dyn Write) -> std::io::Result<()> {
        writeln!(w, "# {}", self.tool)?;
        writeln!(w, "# settings: {}", self.settings)?;
        writeln!(w, "{CSV_PRESET_MARK}")?;
        for line in self.preset_toml.lines() {
            writeln!(w, "#   {line}")?;
        }
        Ok(())
    }
}

/// `params` as preset TOML (floats in shortest round-trip form, so reading it back gives the
/// same bits; absent optional keys left out).
pub fn preset_toml(params: &GearTrainParams) -> String {
    toml::to_string(params).unwrap_or_default()
}
