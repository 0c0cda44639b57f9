//! `e`: the current time series, spectrum and RMS curve to CSV files, written atomically,
//! named after the gear set and the time (`gearphase-ratio1-12-24-12-24-20261217T101500Z-`
//! then `series.csv`, `spectrum.csv`, `rms-vs-phase.csv`), each opening with `#` lines that
//! give every parameter, so two exports neither overwrite each other nor get mixed up.

use std::io::Write;
use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

use crate::io::write_atomic;

use super::app::App;

/// Write what is available now into `dir`; returns the message to show.
pub fn export(app: &App, dir: &Path) -> Result<String, String> {
    let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    let stem = free_stem(&dir, &file_stem(app, SystemTime::now()));
    let header = parameter_header(app);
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
    let measured = app.live.as_ref().and_then(|l| l.measured.clone());
    match &measured {
        Some(m) => {
            write("series", &|w| m.series.write_csv(w))?;
            write("spectrum", &|w| {
                writeln!(w, "order,amplitude_u1_dot,amplitude_u3_dot")?;
                let [a, b] = &m.spectrum;
                for k in 0..a.order.len() {
                    writeln!(w, "{},{},{}", a.order[k], a.amplitude[k], b.amplitude[k])?;
                }
                Ok(())
            })?;
        }
        None => missing.push("time series and spectrum (steady state not reached yet)"),
    }
    match &app.sweep.result {
        Some(r) => write("rms-vs-phase", &|w| {
            let keys: Vec<String> = r.rms.stages().map(|s| s.mesh_key("rms_", "_dot")).collect();
            writeln!(w, "phase,{},periodic", keys.join(","))?;
            for i in 0..r.phase.len() {
                write!(w, "{}", r.phase[i])?;
                for curve in &r.rms {
                    write!(w, ",{}", curve[i])?;
                }
                writeln!(w, ",{}", r.periodic[i])?;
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

/// `gearphase-<set name>-<z1>-<z2>-<z3>-<z4>-<UTC time>`.
pub fn file_stem(app: &App, now: SystemTime) -> String {
    let name: String = app
        .params
        .name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    let teeth = app
        .params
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
pub fn parameter_header(app: &App) -> String {
    let mut out = String::from("# gearphase dashboard export\n");
    let mut section = |title: &str, toml: Result<String, toml::ser::Error>| {
        out.push_str(&format!("# [{title}]\n"));
        for line in toml.unwrap_or_else(|e| format!("(not shown: {e})")).lines() {
            out.push_str(&format!("# {line}\n"));
        }
    };
    section("gear set", toml::to_string(&app.params));
    section("operating point", toml::to_string(&app.op));
    section("solver", toml::to_string(&app.settings));
    out
}

/// `YYYYmmddTHHMMSSZ` of `t` in UTC.
fn utc_stamp(t: SystemTime) -> String {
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
