//! A search's records on disk: the journal of a run in progress (every finished set appended at
//! once through [`crate::sweep::Journal`], so an interrupted run resumes from every set it
//! finished) and the part file a shard leaves for `design merge`. Both are text: a header line
//! with the fingerprint and the part, the search's inputs as one JSON line ([`DesignSpec`]), then
//! one JSON line per set ([`SetOutcome`], numbers in shortest round-trip form, read back to the
//! same bits); a part file ends with a line that counts its sets.

use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::enumerate::{Candidate, gear_list};
use super::search::SetOutcome;
use super::shard::Shard;
use super::spec::{DesignSpec, Search};
use crate::error::{Error, Result};
use crate::sweep::Journal;

const JOURNAL_MAGIC: &str = "# gearphase design journal v1";
const PART_MAGIC: &str = "# gearphase design part v1";
const END_MAGIC: &str = "# end of part";

fn header(magic: &str, fingerprint: &str, shard: Shard) -> String {
    format!("{magic} fingerprint={fingerprint} part={shard}")
}

fn json_line(w: &mut dyn Write, value: &impl serde::Serialize) -> std::io::Result<()> {
    serde_json::to_writer(&mut *w, value)?;
    writeln!(w)
}

/// Start the journal of `search`'s part `shard` at `path` with the `resumed` sets.
pub fn start_journal(
    path: &Path,
    search: &Search,
    shard: Shard,
    resumed: &[SetOutcome],
) -> Result<Journal> {
    Journal::start_with(path, |w| {
        writeln!(w, "{}", header(JOURNAL_MAGIC, &search.fingerprint(), shard))?;
        json_line(w, &search.spec)?;
        resumed.iter().try_for_each(|o| json_line(w, o))
    })
}

/// Append a finished set; false once a write has failed.
pub fn record(journal: &Journal, outcome: &SetOutcome) -> bool {
    let mut line = Vec::new();
    json_line(&mut line, outcome).expect("writing to memory");
    journal.append_text(&line)
}

/// The file's header: fingerprint and part.
struct Header {
    fingerprint: String,
    shard: Shard,
}

fn bad(path: &Path, message: String) -> Error {
    Error::Config {
        path: path.into(),
        message,
    }
}

fn parse_header(path: &Path, line: &str, magic: &str, what: &str) -> Result<Header> {
    let not = || bad(path, format!("not a gearphase design {what}"));
    let rest = line.strip_prefix(magic).ok_or_else(not)?;
    let mut fingerprint = None;
    let mut shard = None;
    for field in rest.split_whitespace() {
        if let Some(f) = field.strip_prefix("fingerprint=") {
            fingerprint = Some(f.to_string());
        } else if let Some(s) = field.strip_prefix("part=") {
            shard = Some(s.parse::<Shard>().map_err(|e| bad(path, e.to_string()))?);
        }
    }
    Ok(Header {
        fingerprint: fingerprint.ok_or_else(not)?,
        shard: shard.ok_or_else(not)?,
    })
}

/// The records of a file: the header, the spec and the outcomes with their line numbers (from
/// 1). A journal's torn last line (a stop in the middle of a write) is not a record.
struct Records {
    header: Header,
    spec: DesignSpec,
    outcomes: Vec<(usize, SetOutcome)>,
    /// A part file's last line: its set count.
    end: Option<usize>,
}

fn parse_records(path: &Path, text: &str, magic: &str, what: &str) -> Result<Records> {
    let whole = if magic == JOURNAL_MAGIC {
        match text.rfind('\n') {
            Some(end) => &text[..=end],
            None => "",
        }
    } else {
        text
    };
    let mut lines = whole.lines().enumerate();
    let first = lines.next().map(|(_, l)| l).unwrap_or("");
    let header = parse_header(path, first, magic, what)?;
    let spec_line = lines
        .next()
        .ok_or_else(|| bad(path, "line 2: the search's inputs are missing".into()))?;
    let spec: DesignSpec = serde_json::from_str(spec_line.1)
        .map_err(|e| bad(path, format!("line 2: not the search's inputs: {e}")))?;
    let mut outcomes = Vec::new();
    let mut end = None;
    for (i, line) in lines {
        if end.is_some() {
            return Err(bad(
                path,
                format!("line {}: text after the end of the part", i + 1),
            ));
        }
        if let Some(rest) = line.strip_prefix(END_MAGIC) {
            let count = rest
                .split_whitespace()
                .find_map(|f| f.strip_prefix("sets="))
                .and_then(|n| n.parse::<usize>().ok())
                .ok_or_else(|| bad(path, format!("line {}: a damaged end line", i + 1)))?;
            end = Some(count);
            continue;
        }
        let o: SetOutcome = serde_json::from_str(line).map_err(|e| {
            bad(
                path,
                format!(
                    "line {}: not a set's result ({e}); the file was edited or damaged: delete it to start afresh",
                    i + 1
                ),
            )
        })?;
        outcomes.push((i + 1, o));
    }
    Ok(Records {
        header,
        spec,
        outcomes,
        end,
    })
}

fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.into(),
        source,
    })
}

/// Refuse sets given twice, not of `shard`, or whose teeth are not the enumeration's.
fn check_members(
    path: &Path,
    outcomes: &[(usize, SetOutcome)],
    shard: Shard,
    candidates: &[Candidate],
) -> Result<()> {
    let mut seen: HashMap<usize, usize> = HashMap::new();
    for (line, o) in outcomes {
        let known = candidates.get(o.index).map(|c| &c.teeth);
        if !shard.holds(o.index) || known != Some(&o.teeth) {
            return Err(bad(
                path,
                format!(
                    "line {line}: set {} ({}) is not one of part {shard} of this search",
                    o.index,
                    gear_list(&o.teeth)
                ),
            ));
        }
        if let Some(first) = seen.insert(o.index, *line) {
            return Err(bad(
                path,
                format!(
                    "line {line}: set {} is already on line {first}",
                    gear_list(&o.teeth)
                ),
            ));
        }
    }
    Ok(())
}

/// The inputs in which two searches differ (top-level keys of their JSON form).
pub fn differences(a: &DesignSpec, b: &DesignSpec) -> Vec<String> {
    let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) =
        (serde_json::to_value(a), serde_json::to_value(b))
    else {
        return vec!["the inputs".into()];
    };
    a.iter()
        .filter(|(k, v)| b.get(*k) != Some(v))
        .map(|(k, _)| k.replace('_', "-"))
        .collect()
}

/// Read the journal at `path` of `search`'s part `shard`, refusing one of another search (naming
/// the inputs that differ) or another part, and damaged or repeated records.
pub fn read_journal(
    path: &Path,
    search: &Search,
    shard: Shard,
    candidates: &[Candidate],
) -> Result<Vec<SetOutcome>> {
    let text = read_text(path)?;
    let r = parse_records(path, &text, JOURNAL_MAGIC, "journal")?;
    if r.header.fingerprint != search.fingerprint() {
        return Err(bad(
            path,
            format!(
                "this journal is of a search with other inputs ({}); rerun with the options of \
                 the interrupted search, or delete it to start afresh",
                differences(&r.spec, &search.spec).join(", ")
            ),
        ));
    }
    if r.header.shard != shard {
        return Err(bad(
            path,
            format!(
                "this journal is of part {} of the search, not {shard}",
                r.header.shard
            ),
        ));
    }
    check_members(path, &r.outcomes, shard, candidates)?;
    Ok(r.outcomes.into_iter().map(|(_, o)| o).collect())
}

/// Write `search`'s part `shard` atomically: its `outcomes` (every set of the part) in
/// enumeration order.
pub fn write_part(
    path: &Path,
    search: &Search,
    shard: Shard,
    outcomes: &[SetOutcome],
) -> Result<()> {
    let mut sorted: Vec<&SetOutcome> = outcomes.iter().collect();
    sorted.sort_by_key(|o| o.index);
    crate::io::write_atomic(path, |w| {
        writeln!(w, "{}", header(PART_MAGIC, &search.fingerprint(), shard))?;
        json_line(w, &search.spec)?;
        sorted.iter().try_for_each(|o| json_line(w, o))?;
        writeln!(w, "{END_MAGIC} {shard} sets={}", sorted.len())
    })
}

/// A part file as read (its records unchecked against the search).
#[derive(Debug, Clone)]
pub struct Part {
    pub path: PathBuf,
    pub fingerprint: String,
    pub shard: Shard,
    pub spec: DesignSpec,
    pub outcomes: Vec<SetOutcome>,
}

/// Read the part file at `path`; one cut short (no end line, or a count that is not its sets')
/// is refused.
pub fn read_part(path: &Path) -> Result<Part> {
    let text = read_text(path)?;
    let r = parse_records(path, &text, PART_MAGIC, "part file")?;
    match r.end {
        Some(n) if n == r.outcomes.len() => {}
        _ => {
            return Err(bad(
                path,
                "the part is incomplete (cut short in a copy?): compute it again".into(),
            ));
        }
    }
    Ok(Part {
        path: path.into(),
        fingerprint: r.header.fingerprint,
        shard: r.header.shard,
        spec: r.spec,
        outcomes: r.outcomes.into_iter().map(|(_, o)| o).collect(),
    })
}

/// Check the parts of one search and join them: the same fingerprint, the same number of parts,
/// each part once, none missing, each holding exactly its sets. Returns the search and every
/// outcome in enumeration order.
pub fn merge_parts(
    parts: Vec<Part>,
) -> Result<(Search, super::enumerate::Enumeration, Vec<SetOutcome>)> {
    let Some(first) = parts.first() else {
        return Err(Error::invalid(
            "merge",
            "no part files",
            "give the directories holding the part-K-of-N.jsonl files of one search",
        ));
    };
    let (fingerprint, spec, count) = (
        first.fingerprint.clone(),
        first.spec.clone(),
        first.shard.count,
    );
    let mut by_index: HashMap<usize, &Part> = HashMap::new();
    for p in &parts {
        if p.fingerprint != fingerprint {
            return Err(bad(
                &p.path,
                format!(
                    "this part is of another search than {} (its inputs differ in {})",
                    first.path.display(),
                    differences(&p.spec, &spec).join(", ")
                ),
            ));
        }
        if p.shard.count != count {
            return Err(bad(
                &p.path,
                format!(
                    "this is part {} but {} is part {} (the search was split into {count} parts)",
                    p.shard,
                    first.path.display(),
                    first.shard
                ),
            ));
        }
        if let Some(other) = by_index.insert(p.shard.index, p) {
            return Err(bad(
                &p.path,
                format!(
                    "part {} is given twice: here and in {}",
                    p.shard,
                    other.path.display()
                ),
            ));
        }
    }
    if let Some(k) = (1..=count).find(|k| !by_index.contains_key(k)) {
        let missing = Shard { index: k, count };
        return Err(Error::invalid(
            "merge",
            missing.file_name(),
            &format!("part {missing} is missing: compute it (--shard {missing}) and merge again"),
        ));
    }
    let search = spec.resolve()?;
    let enumeration = search.enumerate()?;
    let total = enumeration.candidates.len();
    let mut outcomes = Vec::with_capacity(total);
    for k in 1..=count {
        let p = by_index[&k];
        let numbered: Vec<(usize, SetOutcome)> = p
            .outcomes
            .iter()
            .enumerate()
            .map(|(i, o)| (i + 3, o.clone()))
            .collect();
        check_members(&p.path, &numbered, p.shard, &enumeration.candidates)?;
        if p.outcomes.len() != p.shard.members(total).len() {
            return Err(bad(
                &p.path,
                format!(
                    "part {} holds {} of its {} sets: compute it again",
                    p.shard,
                    p.outcomes.len(),
                    p.shard.members(total).len()
                ),
            ));
        }
        outcomes.extend(p.outcomes.iter().cloned());
    }
    outcomes.sort_by_key(|o| o.index);
    Ok((search, enumeration, outcomes))
}
