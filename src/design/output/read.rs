//! Reading `designs.csv` back: the ranked sets of a finished search (`gearphase design --out
//! DIR`, or `design merge`), for a front end that lists them (the dashboard's design view).
//! Columns are found by name, so a file with more columns than these still reads.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::stage::{Pair, PerStage};

/// One row of `designs.csv` as a front end lists it (units as in the column names).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignRow {
    /// From 1; `None` for a failed set.
    pub rank: Option<usize>,
    pub teeth: PerStage<Pair<u32>>,
    pub ratio: f64,
    pub gcd: u32,
    pub phase_range_cycles: f64,
    /// `None` for a failed set.
    pub ranked: Option<RankedSet>,
    /// `evaluated`, or `failed: ` and the message.
    pub status: String,
}

/// What an evaluated row says of its set.
#[derive(Debug, Clone, PartialEq)]
pub struct RankedSet {
    pub best_phase_cycles: f64,
    pub gear3_angle_deg: f64,
    /// The ranked objective (over the worse response where several coexist) [m/s].
    pub objective_m_per_s: f64,
    pub objective_from_rest_m_per_s: f64,
    pub objective_worst_m_per_s: f64,
    pub reduction_percent: f64,
    pub reduction_within_tol_percent: f64,
    /// `found`, `not-found`, `not-assessed` or `unbounded`.
    pub coexisting: String,
    pub not_settled_at_best: usize,
    pub not_periodic_at_best: usize,
}

/// The rows of a search's outputs, as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Designs {
    /// The file read.
    pub path: PathBuf,
    pub rows: Vec<DesignRow>,
}

/// Read `DIR/designs.csv` (`dir` may also name the file itself).
pub fn read_designs(dir: &Path) -> Result<Designs> {
    let path = if dir.is_dir() {
        dir.join("designs.csv")
    } else {
        dir.to_path_buf()
    };
    let text = std::fs::read_to_string(&path).map_err(|source| Error::Io {
        path: path.clone(),
        source,
    })?;
    let rows = parse_designs(&text, &path)?;
    Ok(Designs { path, rows })
}

/// Parse the text of a `designs.csv` (`source` names it in errors).
pub fn parse_designs(text: &str, source: &Path) -> Result<Vec<DesignRow>> {
    let bad = |message: String| Error::Config {
        path: source.into(),
        message,
    };
    let mut records = records(text).map_err(&bad)?.into_iter();
    let header = records
        .next()
        .ok_or_else(|| bad("empty file, expected the designs.csv header".into()))?;
    let columns = Columns::of(&header.1).map_err(&bad)?;
    records
        .map(|(line, fields)| {
            columns
                .row(&fields)
                .map_err(|why| bad(format!("line {line}: {why}")))
        })
        .collect()
}

/// Where each column read is.
struct Columns {
    rank: usize,
    /// `z1, z2, ...`, in gear order.
    teeth: Vec<usize>,
    at: HashMap<&'static str, usize>,
    width: usize,
}

/// The columns read besides the rank and the teeth.
const NAMES: [&str; 14] = [
    "ratio",
    "gcd",
    "phase_range_cycles",
    "best_phase_cycles",
    "gear3_angle_deg",
    "objective_m_per_s",
    "objective_from_rest_m_per_s",
    "objective_worst_m_per_s",
    "reduction_percent",
    "reduction_within_tol_percent",
    "coexisting",
    "not_settled_at_best",
    "not_periodic_at_best",
    "status",
];

impl Columns {
    fn of(header: &[String]) -> std::result::Result<Self, String> {
        let find = |name: &str| {
            header.iter().position(|h| h == name).ok_or_else(|| {
                format!("line 1: no column '{name}': not a designs.csv of gearphase design")
            })
        };
        let rank = find("rank")?;
        // a driver and a driven gear per stage: z1 and z2, then z3 and z4 while there are more
        let mut teeth = Vec::new();
        while teeth.is_empty() || header.contains(&format!("z{}", teeth.len() + 1)) {
            for k in teeth.len() + 1..=teeth.len() + 2 {
                teeth.push(find(&format!("z{k}"))?);
            }
        }
        let at = NAMES
            .iter()
            .map(|&name| Ok((name, find(name)?)))
            .collect::<std::result::Result<_, String>>()?;
        Ok(Columns {
            rank,
            teeth,
            at,
            width: header.len(),
        })
    }

    fn row(&self, f: &[String]) -> std::result::Result<DesignRow, String> {
        if f.len() != self.width {
            return Err(format!("{} fields, expected {}", f.len(), self.width));
        }
        let cell = |name: &str| f[self.at[name]].as_str();
        let num = |name: &str| -> std::result::Result<f64, String> {
            cell(name)
                .parse::<f64>()
                .map_err(|_| format!("{name} '{}' is not a number", cell(name)))
        };
        let int = |name: &str, text: &str| -> std::result::Result<usize, String> {
            text.parse::<usize>()
                .map_err(|_| format!("{name} '{text}' is not a whole number"))
        };
        let count = |name: &str| int(name, cell(name));
        let gears = self
            .teeth
            .iter()
            .enumerate()
            .map(|(i, &at)| int(&format!("z{}", i + 1), &f[at]).map(|z| z as u32))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let teeth = PerStage::from_gears(gears).map_err(|e| format!("teeth: {e}"))?;
        let rank = match f[self.rank].as_str() {
            "" => None,
            text => Some(int("rank", text)?),
        };
        let ranked = match rank {
            None => None,
            Some(_) => Some(RankedSet {
                best_phase_cycles: num("best_phase_cycles")?,
                gear3_angle_deg: num("gear3_angle_deg")?,
                objective_m_per_s: num("objective_m_per_s")?,
                objective_from_rest_m_per_s: num("objective_from_rest_m_per_s")?,
                objective_worst_m_per_s: num("objective_worst_m_per_s")?,
                reduction_percent: num("reduction_percent")?,
                reduction_within_tol_percent: num("reduction_within_tol_percent")?,
                coexisting: cell("coexisting").to_string(),
                not_settled_at_best: count("not_settled_at_best")?,
                not_periodic_at_best: count("not_periodic_at_best")?,
            }),
        };
        Ok(DesignRow {
            rank,
            teeth,
            ratio: num("ratio")?,
            gcd: count("gcd")? as u32,
            phase_range_cycles: num("phase_range_cycles")?,
            ranked,
            status: cell("status").to_string(),
        })
    }
}

/// The CSV records of `text` with the line each starts on (from 1): fields split at commas,
/// a quoted field (`"..."`, `""` for a quote) may hold commas and line breaks.
fn records(text: &str) -> std::result::Result<Vec<(usize, Vec<String>)>, String> {
    let mut out = Vec::new();
    let (mut fields, mut field) = (Vec::new(), String::new());
    let (mut line, mut start) = (1, 1);
    let mut quoted = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            (true, '"') => quoted = false,
            (false, '"') if field.is_empty() => quoted = true,
            (false, ',') => fields.push(std::mem::take(&mut field)),
            (false, '\n') => {
                fields.push(std::mem::take(&mut field));
                out.push((start, std::mem::take(&mut fields)));
                line += 1;
                start = line;
            }
            (false, '\r') if chars.peek() == Some(&'\n') => {}
            (_, c) => {
                if c == '\n' {
                    line += 1;
                }
                field.push(c);
            }
        }
    }
    if quoted {
        return Err(format!("line {start}: a quoted field is not closed"));
    }
    if !field.is_empty() || !fields.is_empty() {
        fields.push(field);
        out.push((start, fields));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_fields_hold_commas_quotes_and_line_breaks() {
        let r = records("a,b\n1,\"x, \"\"y\"\"\nz\"\n2,w").unwrap();
        assert_eq!(r.len(), 3);
        assert_eq!(r[1], (2, vec!["1".into(), "x, \"y\"\nz".into()]));
        assert_eq!(r[2], (4, vec!["2".into(), "w".into()]));
        assert!(records("a,\"b\n").is_err());
    }

    #[test]
    fn a_file_without_the_columns_is_refused_by_name() {
        let e = parse_designs("rank,z1\n1,17\n", Path::new("x.csv")).unwrap_err();
        assert!(e.to_string().contains("no column 'z2'"), "{e}");
    }
}
