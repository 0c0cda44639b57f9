//! `e`: the current time series, spectrum and RMS curve to CSV files, written atomically on
//! the export worker, named after the gear set and the time
//! (`gearphase-ratio1-12-24-12-24-20261217T101500Z-` then `series.csv`, `spectrum.csv`,
//! `rms-vs-phase.csv`), each opening with `#` lines that give every parameter, so two exports
//! neither overwrite each other nor get mixed up.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{SystemTime, UNIX_EPOCH};

use crate::io::write_atomic;
use crate::params::GearTrainParams;
use crate::sweep::PhaseSweep;
use crate::tui::worker::sim::Measured;
use crate::{OperatingPoint, SolveSettings};

/// Everything one export writes, taken from the dashboard when `e` is pressed.
#[derive(Debug, Clone)]
pub struct ExportJob {
    pub dir: PathBuf,
    pub params: GearTrainParams,
    pub op: OperatingPoint,
    pub settings: SolveSettings,
    /// The live record (series and spectrum), once measured.
    pub measured: Option<Arc<Measured>>,
    /// The finished phase sweep at this Omega, if any.
    pub sweep: Option<Arc<PhaseSweep>>,
    pub time: SystemTime,
}

/// Write what `job` holds into its folder; returns the message to show.
pub fn write(job: &ExportJob) -> Result<String, String> {
    let dir = std::path::absolute(&job.dir).unwrap_or_else(|_| job.dir.clone());
    let stem = free_stem(&dir, &file_stem(&job.params, job.time));
    let header = parameter_header(job);
    let mut written: Vec<String> = Vec::new();
    let mut missing: Vec<&str> = Vec::new();
    let mut write = |kind: &str, fill: &dyn Fn(&mut dyn Write) -> std::io::Result<()>| {
        let name = format!("{stem}-{kind}.csv");
        write_atomic(&dir.join(&name), |w| {
            w.write_all(header.as_bytes())?;
            fill(w)
        })
        .map_err(|e| e.to_string())?;
        written.push(name);
        Ok::<(), String>(())
    };
    match &job.measured {
        Some(m) => {
            write("series", &|w| m.series.write_csv(w))?;
            write("spectrum", &|w| {
                let names: Vec<String> = (0..m.spectrum.len())
                    .map(|j| format!("amplitude_{}", crate::tui::stage::column(j)))
                    .collect();
                writeln!(w, "order,{}", names.join(","))?;
                let orders = m.spectrum.first().map_or(&[][..], |s| &s.order[..]);
                for (k, order) in orders.iter().enumerate() {
                    let amplitudes: Vec<String> = m
                        .spectrum
                        .iter()
                        .map(|s| s.amplitude[k].to_string())
                        .collect();
                    writeln!(w, "{order},{}", amplitudes.join(","))?;
                }
                Ok(())
            })?;
        }
        None => missing.push("time series and spectrum (steady state not reached yet)"),
    }
    match &job.sweep {
        Some(r) => write("rms-vs-phase", &|w| {
            let curves = crate::tui::stage::sweep_curves(r);
            let names: Vec<String> = (0..curves.len())
                .map(|j| format!("rms_{}", crate::tui::stage::column(j)))
                .collect();
            writeln!(w, "phase,{},periodic", names.join(","))?;
            for i in 0..r.phase.len() {
                let rms: Vec<String> = curves.iter().map(|c| c.rms[i].to_string()).collect();
                writeln!(w, "{},{},{}", r.phase[i], rms.join(","), r.periodic[i])?;
            }
            Ok(())
        })?,
        None => missing.push("RMS curve (phase sweep not finished yet)"),
    }
    if written.is_empty() {
        return Err(format!("nothing to export yet: {}", missing.join("; ")));
    }
    let mut msg = format!("exported {} to {}", written.join(", "), dir.display());
    if !missing.is_empty() {
        msg.push_str(&format!(" (not yet: {})", missing.join("; ")));
    }
    Ok(msg)
}

/// `gearphase-<set name>-<z1>-<z2>-...-<UTC time>`.
pub fn file_stem(params: &GearTrainParams, now: SystemTime) -> String {
    let name: String = params
        .name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    let teeth = params
        .teeth
        .gears()
        .map(u32::to_string)
        .collect::<Vec<_>>()
        .join("-");
    format!("gearphase-{name}-{teeth}-{}", utc_stamp(now))
}

/// `stem`, or `stem-2`, `stem-3` ... where an export of the same second is already there.
fn free_stem(dir: &Path, stem: &str) -> String {
    let taken = |s: &str| -> bool {
        ["series", "spectrum", "rms-vs-phase"]
            .iter()
            .any(|k| dir.join(format!("{s}-{k}.csv")).exists())
    };
    if !taken(stem) {
        return stem.to_string();
    }
    (2..)
        .map(|k| format!("{stem}-{k}"))
        .find(|s| !taken(s))
        .expect("a free name")
}

/// Every parameter of the export as `#` lines: the gear set (its TOML), the operating point
/// and the solver settings.
pub fn parameter_header(job: &ExportJob) -> String {
    let mut out = String::from("# gearphase dashboard export\n");
    let mut section = |title: &str, toml: Result<String, toml::ser::Error>| {
        out.push_str(&format!("# [{title}]\n"));
        for line in toml.unwrap_or_else(|e| format!("(not shown: {e})")).lines() {
            out.push_str(&format!("# {line}\n"));
        }
    };
    section("gear set", toml::to_string(&job.params));
    section("operating point", toml::to_string(&job.op));
    section("solver", toml::to_string(&job.settings));
    out
}

/// `YYYYmmddTHHMMSSZ` of `t` in UTC.
pub fn utc_stamp(t: SystemTime) -> String {
    let secs = t.duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (days, rest) = (secs / 86_400, secs % 86_400);
    let (y, m, d) = civil_from_days(days as i64);
    format!(
        "{y:04}{m:02}{d:02}T{:02}{:02}{:02}Z",
        rest / 3600,
        rest % 3600 / 60,
        rest % 60
    )
}

/// The Gregorian date of `z` days after 1970-01-01 (H. Hinnant, "chrono-Compatible Low-Level
/// Date Algorithms", days_from_civil's inverse).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn utc_stamps_match_known_dates() {
        // 2000-03-01 00:00:00 UTC = 951868800 s; 2026-12-17 12:31:23 UTC = 1797510683 s
        let at = |s| utc_stamp(UNIX_EPOCH + Duration::from_secs(s));
        assert_eq!(at(0), "19700101T000000Z");
        assert_eq!(at(951_868_800), "20000301T000000Z");
        assert_eq!(at(1_797_510_683), "20261217T123123Z");
    }
}
