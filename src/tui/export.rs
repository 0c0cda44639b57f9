//! `e`: the current time series, spectrum and RMS curve to CSV files, written atomically.

use std::path::Path;

use crate::io::{write_atomic, write_series_csv};

use super::app::App;

/// Write what is available now into `dir`; returns the message to show.
pub fn export(app: &App, dir: &Path) -> Result<String, String> {
    let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    let mut written: Vec<String> = Vec::new();
    let mut missing: Vec<&str> = Vec::new();
    let measured = app.live.as_ref().and_then(|l| l.measured.clone());
    match &measured {
        Some(m) => {
            let series = dir.join("gearphase-series.csv");
            write_series_csv(&series, &m.series).map_err(|e| e.to_string())?;
            written.push("gearphase-series.csv".into());
            let path = dir.join("gearphase-spectrum.csv");
            write_atomic(&path, |w| {
                writeln!(w, "order,amplitude_u1_dot,amplitude_u3_dot")?;
                let [a, b] = &m.spectrum;
                for k in 0..a.order.len() {
                    writeln!(w, "{},{},{}", a.order[k], a.amplitude[k], b.amplitude[k])?;
                }
                Ok(())
            })
            .map_err(|e| e.to_string())?;
            written.push("gearphase-spectrum.csv".into());
        }
        None => missing.push("time series and spectrum (steady state not reached yet)"),
    }
    match &app.sweep.result {
        Some(r) => {
            let path = dir.join("gearphase-rms-vs-phase.csv");
            write_atomic(&path, |w| {
                writeln!(w, "phase,rms_u1_dot,rms_u3_dot,periodic")?;
                for i in 0..r.phase.len() {
                    writeln!(
                        w,
                        "{},{},{},{}",
                        r.phase[i], r.rms_u1_dot[i], r.rms_u3_dot[i], r.periodic[i]
                    )?;
                }
                Ok(())
            })
            .map_err(|e| e.to_string())?;
            written.push("gearphase-rms-vs-phase.csv".into());
        }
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
