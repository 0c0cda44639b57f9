//! An output may not land on the run's own files: an input, another output of the same run,
//! or the running executable (each happened: a preset replaced by its own CSV, a CSV by the
//! plot, the binary by a CSV of mode 644). Devices and FIFOs are written through, never
//! replaced, so they may be named twice (`--csv /dev/null --plot /dev/null`).

use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

/// What a path is, for telling whether two names are one file.
#[derive(PartialEq, Eq)]
enum Identity {
    /// An existing regular file (its links followed).
    Inode(u64, u64),
    /// A file not yet there: its absolute name.
    New(PathBuf),
}

/// The identity of `path`, or `None` for what is written through (a device, a FIFO) or
/// cannot be named (its folder does not exist: the write itself will say so).
fn identity(path: &Path) -> Option<Identity> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => Some(Identity::Inode(m.dev(), m.ino())),
        Ok(_) => None,
        Err(_) => {
            let parent = match path.parent() {
                Some(p) if !p.as_os_str().is_empty() => p,
                _ => Path::new("."),
            };
            let dir = std::fs::canonicalize(parent).ok()?;
            Some(Identity::New(dir.join(path.file_name()?)))
        }
    }
}

/// The output options that were given, as (option, path).
pub fn given<'a>(options: &[(&'static str, &'a Option<PathBuf>)]) -> Vec<(&'static str, &'a Path)> {
    options
        .iter()
        .filter_map(|&(o, p)| Some((o, p.as_deref()?)))
        .collect()
}

/// Refuse outputs (option, path) that name an input (option, path), each other or the
/// running executable, naming both.
pub fn check_outputs(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> anyhow::Result<()> {
    let exe = std::env::current_exe().ok();
    let mut seen: Vec<(&str, &Path, Identity)> = inputs
        .iter()
        .filter_map(|&(o, p)| Some((o, p, identity(p)?)))
        .collect();
    if let Some(exe) = exe.as_deref().and_then(|e| Some((e, identity(e)?))) {
        seen.push(("the running gearphase", exe.0, exe.1));
    }
    for &(option, path) in outputs {
        let Some(id) = identity(path) else { continue };
        if let Some((other, other_path, _)) = seen.iter().find(|(_, _, i)| *i == id) {
            anyhow::bail!(
                "invalid {option} '{}': it is the same file as {other} '{}' (allowed: a file that is not an input, another output or the gearphase executable)",
                path.display(),
                other_path.display()
            );
        }
        seen.push((option, path, id));
    }
    Ok(())
}

/// Refuse an input file that lies in the output directory `dir` (option `dir_option`) of a
/// command that writes many files there (compare, design): any of its names may be one of the
/// outputs or journals, and nothing is read again once written over.
pub fn check_inputs_outside(
    dir_option: &str,
    dir: &Path,
    inputs: &[(&str, &Path)],
) -> anyhow::Result<()> {
    let Ok(dir_real) = std::fs::canonicalize(dir) else {
        // not there yet: no input can lie in it
        return Ok(());
    };
    for &(option, path) in inputs {
        let Ok(real) = std::fs::canonicalize(path) else {
            continue;
        };
        if real.is_file() && real.parent() == Some(dir_real.as_path()) {
            anyhow::bail!(
                "invalid {option} '{}': it lies in {dir_option} '{}', where this command writes \
                 its outputs and journals (allowed: an input outside the output directory)",
                path.display(),
                dir.display()
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_output_over_an_input_another_output_or_the_binary_is_refused() {
        let dir = std::env::temp_dir().join(format!("gearphase-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let preset = dir.join("my.toml");
        std::fs::write(&preset, "").unwrap();
        let link = dir.join("link.toml");
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink("my.toml", &link).unwrap();
        let csv = dir.join("out.csv");
        let input = [("--preset", preset.as_path())];
        assert!(check_outputs(&input, &[("--csv", &csv)]).is_ok());
        let e = check_outputs(&input, &[("--csv", &link)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("--csv") && e.contains("--preset"), "{e}");
        // a new file named two ways
        let twice = dir.join(".").join("out.csv");
        let e = check_outputs(&[], &[("--csv", &csv), ("--plot", &twice)]).unwrap_err();
        assert!(e.to_string().contains("--plot"), "{e}");
        let exe = std::env::current_exe().unwrap();
        assert!(check_outputs(&[], &[("--csv", &exe)]).is_err());
        let null = Path::new("/dev/null");
        assert!(check_outputs(&[], &[("--csv", null), ("--plot", null)]).is_ok());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
