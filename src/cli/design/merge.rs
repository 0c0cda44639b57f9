//! `gearphase design merge`: the parts of a sharded search joined into its outputs.

use std::path::PathBuf;

use gearphase::design::journal::{Part, merge_parts, read_part};
use gearphase::design::{SetResult, check_screening};
use gearphase::io::{DIR_LOCK_FILE, OutputLock};

use super::super::grid::check_writable_dir;
use super::{MergeArgs, print_result, write_outputs};

/// The part files in `dirs` (`part-K-of-N.jsonl`).
fn find_parts(dirs: &[PathBuf]) -> anyhow::Result<Vec<Part>> {
    let mut parts = Vec::new();
    for dir in dirs {
        let entries = std::fs::read_dir(dir)
            .map_err(|e| anyhow::anyhow!("cannot read directory {}: {e}", dir.display()))?;
        let mut files: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("part-") && n.ends_with(".jsonl"))
            })
            .collect();
        files.sort();
        for f in files {
            parts.push(read_part(&f)?);
        }
    }
    if parts.is_empty() {
        anyhow::bail!(
            "no part files (part-K-of-N.jsonl) in {}",
            dirs.iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(parts)
}

pub fn merge(m: MergeArgs) -> anyhow::Result<()> {
    let parts = find_parts(&m.dirs)?;
    let (search, enumeration, outcomes) = merge_parts(parts)?;
    check_screening(&search, &outcomes)?;
    let failed = outcomes
        .iter()
        .filter(|o| matches!(o.result, SetResult::Failed { .. }))
        .count();
    errln!(
        "design merge: {} sets from the parts ({failed} failed)",
        outcomes.len()
    );
    let dir = m.out.unwrap_or_else(|| m.dirs[0].clone());
    check_writable_dir(&dir)?;
    let _lock = OutputLock::acquire(
        &dir.join(DIR_LOCK_FILE),
        &format!("output directory {}", dir.display()),
        false,
    )?;
    write_outputs(&dir, &search, &enumeration, &outcomes)?;
    print_result(&search, &enumeration, &outcomes, m.json)
}
