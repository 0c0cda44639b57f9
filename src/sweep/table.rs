//! The sweep's tidy CSV (one row per steady state) and the journal an interrupted sweep leaves
//! for `--resume` (the same rows plus final states, under a fingerprint of the run).
//!
//! Units: `_nd` columns are dimensionless as in docs/model.md section 4.6 (Omega = 2 pi f_m1 /
//! wn, velocities du/dtau in backlash units); `phi_cycles` is in stage-II mesh cycles.

use std::io::Write;
use std::path::Path;

use serde::Serialize;

use super::plan::{Direction, SweepRow};
use crate::error::{Error, Result};
use crate::measure::{Impact, Verdict};
use crate::provenance::Provenance;
use crate::solve::SIMULATED_STAGES;
use crate::stage::PerStage;
use crate::steady::SteadyPath;
use crate::units::{SPEED_COLUMNS, Units};

/// The columns after the per-stage ones, in the order the table has them; older tables lack
/// the last ones (`steady`, then `verdict` and `period_mesh_cycles`: read as marched, with the
/// halves test's word and no period; then `stable` and `max_multiplier`: read as unknown).
const TRAILING: [&str; 9] = [
    "direction",
    "start",
    "found_by",
    "periodic",
    "steady",
    "verdict",
    "period_mesh_cycles",
    "stable",
    "max_multiplier",
];

/// How many of [`TRAILING`] the tables of each version have, newest first.
const VERSIONS: [usize; 4] = [9, 7, 5, 4];

/// Extra journal columns: the final state `[u1, u2, u3, u1', u2', u3']`.
const JOURNAL_EXTRA: &str =
    "final_u1_nd,final_u2_nd,final_u3_nd,final_u1_dot_nd,final_u2_dot_nd,final_u3_dot_nd";

/// First line of a journal; the fingerprint follows.
const JOURNAL_MAGIC: &str = "# gearphase sweep journal v1 fingerprint=";

/// The stages the sweep tables are written for (the model's).
const STAGES: usize = SIMULATED_STAGES;

/// The columns of a table with the first `trailing` of [`TRAILING`]: `omega_nd`,
/// `phi_cycles`, each stage's `rms_u{k}_dot_nd` and `impact_stage{i}`, then the trailing ones.
fn columns(stages: usize, trailing: usize) -> Vec<String> {
    let mut c = vec!["omega_nd".to_string(), "phi_cycles".to_string()];
    let stage_list = PerStage::splat(stages, ());
    c.extend(stage_list.stages().map(|s| s.mesh_key("rms_", "_dot_nd")));
    c.extend(
        stage_list
            .stages()
            .map(|s| format!("impact_stage{}", s.number())),
    );
    c.extend(TRAILING[..trailing].iter().map(|t| t.to_string()));
    c
}

/// Header of the sweep CSV for a train of `stages`; `verdict` is docs/verdict.md's (`periodic`,
/// `not-settled`, `not-periodic`, `undetermined`, `diverged`: then the RMS and impact cells are
/// empty), `period_mesh_cycles` empty unless periodic, `stable` and `max_multiplier` (the
/// largest Floquet multiplier's modulus) empty unless the row is a shot orbit. Units: `_nd`
/// dimensionless, `phi_cycles` in stage-II mesh cycles.
pub fn sweep_header(stages: usize) -> String {
    columns(stages, TRAILING.len()).join(",")
}

/// Write one row (f64 in shortest round-trip form, so reading back gives the same bits), with
/// the speed in physical units when `units` is given.
fn write_row(
    w: &mut dyn Write,
    r: &SweepRow,
    journal: bool,
    units: Option<&Units>,
) -> std::io::Result<()> {
    write!(w, "{},{}", r.omega, r.phi)?;
    // a diverged start has no RMS and no impact regime: empty cells
    let diverged = r.verdict == Verdict::Diverged;
    for v in &r.rms {
        match diverged {
            true => write!(w, ",")?,
            false => write!(w, ",{v}")?,
        }
    }
    for i in &r.impact {
        match i {
            Some(i) => write!(w, ",{i}")?,
            None => write!(w, ",")?,
        }
    }
    let blank = |v: Option<String>| v.unwrap_or_default();
    write!(
        w,
        ",{},{},{},{},{},{},{},{},{}",
        r.direction,
        r.start,
        r.found_by,
        r.periodic,
        r.steady,
        r.verdict,
        blank(r.period_mesh_cycles.map(|c| c.to_string())),
        blank(r.stable.map(|s| s.to_string())),
        blank(r.max_multiplier.map(|m| m.to_string())),
    )?;
    if journal {
        match r.final_state {
            Some(y) => write!(w, ",{},{},{},{},{},{}", y[0], y[1], y[2], y[3], y[4], y[5])?,
            None => write!(w, ",,,,,,")?,
        }
    }
    if let Some(u) = units {
        write!(w, ",{}", u.speed_columns(r.omega))?;
    }
    writeln!(w)
}

/// Write `rows` as the sweep CSV.
pub fn write_csv(w: &mut dyn Write, rows: &[SweepRow]) -> std::io::Result<()> {
    writeln!(w, "{}", sweep_header(STAGES))?;
    for r in rows {
        write_row(w, r, false, None)?;
    }
    Ok(())
}

/// Write `rows` as a result: the run record in `#` lines, then the sweep CSV with the speed
/// also in input rpm and stage-I mesh Hz ([`SPEED_COLUMNS`]); [`parse_csv`] reads it back.
pub fn write_result_csv(
    w: &mut dyn Write,
    rows: &[SweepRow],
    units: &Units,
    run: &Provenance,
) -> std::io::Result<()> {
    run.write_csv_comment(w)?;
    writeln!(w, "{},{SPEED_COLUMNS}", sweep_header(STAGES))?;
    for r in rows {
        write_row(w, r, false, Some(units))?;
    }
    Ok(())
}

/// Write the journal of an interrupted run.
pub fn write_journal(
    w: &mut dyn Write,
    fingerprint: &str,
    rows: &[SweepRow],
) -> std::io::Result<()> {
    writeln!(w, "{JOURNAL_MAGIC}{fingerprint}")?;
    writeln!(w, "{},{JOURNAL_EXTRA}", sweep_header(STAGES))?;
    write_journal_rows(w, rows)
}

/// Journal rows without the header (what a run in progress appends).
pub(super) fn write_journal_rows(w: &mut dyn Write, rows: &[SweepRow]) -> std::io::Result<()> {
    for r in rows {
        write_row(w, r, true, None)?;
    }
    Ok(())
}

/// Parse sweep CSV text (the output, or a journal's body) back into rows.
pub fn parse_csv(text: &str, source: &Path) -> Result<Vec<SweepRow>> {
    Ok(parse_numbered(text, source)?
        .into_iter()
        .map(|(_, r)| r)
        .collect())
}

/// [`parse_csv`] with each row's line number (from 1).
fn parse_numbered(text: &str, source: &Path) -> Result<Vec<(usize, SweepRow)>> {
    let bad = |line: usize, why: String| Error::Config {
        path: source.into(),
        message: format!("line {line}: {why}"),
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty());
    let Some((hl, header)) = lines.next() else {
        return Err(bad(1, "empty file, expected the sweep header".into()));
    };
    let (names, journal, speed_columns) = VERSIONS
        .iter()
        .find_map(|&trailing| {
            let names = columns(STAGES, trailing);
            let h = names.join(",");
            if header == h {
                Some((names, false, 0))
            } else if header == format!("{h},{JOURNAL_EXTRA}") {
                Some((names, true, 0))
            } else if header == format!("{h},{SPEED_COLUMNS}") {
                Some((names, false, 2))
            } else {
                None
            }
        })
        .ok_or_else(|| {
            bad(
                hl + 1,
                format!("unexpected header, expected '{}'", sweep_header(STAGES)),
            )
        })?;
    let at = |name: &str| names.iter().position(|n| n == name);
    let col = |name: &str| at(name).expect("a column of every version");
    let stages = PerStage::splat(STAGES, ());
    let rms_cols = stages.map_stages(|s, _| col(&s.mesh_key("rms_", "_dot_nd")));
    let impact_cols = stages.map_stages(|s, _| col(&format!("impact_stage{}", s.number())));
    let mut rows = Vec::new();
    for (i, line) in lines {
        let f: Vec<&str> = line.split(',').collect();
        let want = if journal {
            names.len() + 6
        } else {
            names.len() + speed_columns
        };
        if f.len() != want {
            return Err(bad(i + 1, format!("{} fields, expected {want}", f.len())));
        }
        let num = |k: usize| -> Result<f64> {
            f[k].parse::<f64>()
                .map_err(|_| bad(i + 1, format!("'{}' is not a number", f[k])))
        };
        let int = |k: usize| -> Result<usize> {
            f[k].parse::<usize>()
                .map_err(|_| bad(i + 1, format!("'{}' is not a whole number", f[k])))
        };
        let impact = |k: usize| f[k].parse::<Impact>().map_err(|e| bad(i + 1, e));
        let direction: Direction = f[col("direction")]
            .parse()
            .map_err(|e: String| bad(i + 1, e))?;
        let steady = match at("steady") {
            Some(k) => f[k].parse().map_err(|e: String| bad(i + 1, e))?,
            None => SteadyPath::March,
        };
        let periodic = match f[col("periodic")] {
            "true" => true,
            "false" => false,
            v => return Err(bad(i + 1, format!("'{v}' is not true/false"))),
        };
        let (verdict, period_mesh_cycles) = match (at("verdict"), at("period_mesh_cycles")) {
            (Some(kv), Some(kp)) => {
                let period = match f[kp] {
                    "" => None,
                    c => Some(c.parse::<u32>().map_err(|_| {
                        bad(
                            i + 1,
                            format!("period '{c}' is not a whole number of cycles"),
                        )
                    })?),
                };
                (f[kv].parse().map_err(|e: String| bad(i + 1, e))?, period)
            }
            _ if periodic => (Verdict::Periodic, None),
            _ => (Verdict::NotPeriodic, None),
        };
        let stable = match at("stable").map(|k| f[k]) {
            None | Some("") => None,
            Some("true") => Some(true),
            Some("false") => Some(false),
            Some(v) => return Err(bad(i + 1, format!("stable '{v}' is not true/false"))),
        };
        let max_multiplier = match at("max_multiplier") {
            Some(k) if !f[k].is_empty() => Some(num(k)?),
            _ => None,
        };
        let final_state = if journal && !f[names.len()].is_empty() {
            let mut y = [0.0; 6];
            for (k, v) in y.iter_mut().enumerate() {
                *v = num(names.len() + k)?;
            }
            Some(y.into())
        } else {
            None
        };
        // a diverged row's empty cells: NaN RMS, no impact regime
        let diverged = verdict == Verdict::Diverged;
        let rms = rms_cols
            .iter()
            .map(|&k| match (diverged, f[k]) {
                (true, "") => Ok(f64::NAN),
                _ => num(k),
            })
            .collect::<Result<Vec<_>>>()?;
        let impacts = impact_cols
            .iter()
            .map(|&k| match (diverged, f[k]) {
                (true, "") => Ok(None),
                _ => impact(k).map(Some),
            })
            .collect::<Result<Vec<_>>>()?;
        rows.push((
            i + 1,
            SweepRow {
                omega: num(col("omega_nd"))?,
                phi: num(col("phi_cycles"))?,
                rms: PerStage::try_from(rms).expect("one per stage"),
                impact: PerStage::try_from(impacts).expect("one per stage"),
                direction,
                start: int(col("start"))?,
                found_by: int(col("found_by"))?,
                periodic,
                steady,
                verdict,
                period_mesh_cycles,
                stable,
                max_multiplier,
                final_state,
                i_omega: 0,
                i_phi: 0,
            },
        ));
    }
    Ok(rows)
}

/// The fingerprint a journal's first line carries (the run that wrote it).
pub fn journal_fingerprint(path: &Path) -> Result<String> {
    let text = read_text(path)?;
    fingerprint_of(&text, path).map(str::to_string)
}

fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.into(),
        source,
    })
}

fn fingerprint_of<'t>(text: &'t str, path: &Path) -> Result<&'t str> {
    let first = text.lines().next().unwrap_or("");
    first
        .strip_prefix(JOURNAL_MAGIC)
        .ok_or_else(|| Error::Config {
            path: path.into(),
            message: "not a gearphase sweep journal".into(),
        })
}

/// Read a journal, refusing one written by a different run (fingerprint mismatch).
pub fn read_journal(path: &Path, fingerprint: &str) -> Result<Vec<SweepRow>> {
    let text = read_text(path)?;
    let found = fingerprint_of(&text, path)?;
    if found != fingerprint {
        return Err(Error::Config {
            path: path.into(),
            message: "this journal was written by a run with other parameters, settings or grid; \
                      rerun with the same options, or delete it to start afresh"
                .into(),
        });
    }
    // a run stopped while appending leaves a torn last line: it is not one of the rows
    let whole = match text.rfind('\n') {
        Some(end) => &text[..=end],
        None => "",
    };
    let rows = parse_numbered(whole, path)?;
    check_rows(&rows, path)?;
    Ok(rows.into_iter().map(|(_, r)| r).collect())
}

/// Refuse a journal row that no run writes (a value not finite or out of range) or a point
/// given twice, naming the line.
fn check_rows(rows: &[(usize, SweepRow)], path: &Path) -> Result<()> {
    let bad = |line: usize, why: String| Error::Config {
        path: path.into(),
        message: format!(
            "line {line}: {why}; the journal was edited or damaged: fix or delete the line, \
             or delete the journal to start afresh"
        ),
    };
    let mut seen = std::collections::HashMap::new();
    for (line, r) in rows {
        let mut values = vec![
            ("omega_nd".to_string(), r.omega, r.omega > 0.0),
            ("phi_cycles".to_string(), r.phi, true),
        ];
        if r.verdict != Verdict::Diverged {
            values.extend(
                r.rms
                    .enumerate()
                    .map(|(s, &v)| (s.mesh_key("rms_", "_dot_nd"), v, v >= 0.0)),
            );
        }
        for (name, v, in_range) in values {
            if !(v.is_finite() && in_range) {
                return Err(bad(
                    *line,
                    format!("{name} = {v} is not a finite value in range"),
                ));
            }
        }
        if let Some(y) = r.final_state
            && y.iter()
                .any(|v| !v.is_finite() || v.abs() > crate::solve::DIVERGENCE_LIMIT)
        {
            return Err(bad(
                *line,
                format!("final state {y:?} is not finite and bounded"),
            ));
        }
        if r.found_by == 0 {
            return Err(bad(
                *line,
                "found_by = 0 (at least the start itself)".into(),
            ));
        }
        let key = (r.direction, r.omega.to_bits(), r.phi.to_bits(), r.start);
        if let Some(first) = seen.insert(key, *line) {
            return Err(bad(
                *line,
                format!(
                    "the point Omega {}, phi {} ({}, start {}) is already on line {first}",
                    r.omega, r.phi, r.direction, r.start
                ),
            ));
        }
    }
    Ok(())
}

/// A short stable fingerprint (64-bit FNV-1a, hex) of the JSON form of `value`.
pub fn fingerprint(value: &impl Serialize) -> String {
    let json = serde_json::to_string(value).unwrap_or_default();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in json.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}
