//! Where a write to a path lands: a regular file is replaced atomically (a temporary sibling,
//! then a rename), a symlink is followed to its target (which is then written the same way),
//! and a FIFO, device or socket is opened and written through, never replaced
//! (`--csv /dev/null` must leave `/dev/null` a device). See docs/files-and-interrupts.md.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

/// Symlinks followed before giving up (as the kernel's `ELOOP` limit).
const MAX_LINKS: usize = 40;

/// What a path names, once its symlinks are followed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    /// A regular file, or nothing yet: written to a temporary sibling and renamed over it.
    File(PathBuf),
    /// A FIFO, a device or a socket: opened and written directly.
    Through(PathBuf),
}

impl Destination {
    /// Follow `path`'s symlinks (relative targets from the link's directory) to what they name.
    /// A directory is an error: a file is wanted.
    pub fn of(path: &Path) -> io::Result<Destination> {
        let mut p = path.to_path_buf();
        for _ in 0..MAX_LINKS {
            let meta = match fs::symlink_metadata(&p) {
                Ok(m) => m,
                Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Destination::File(p)),
                Err(e) => return Err(e),
            };
            let kind = meta.file_type();
            if kind.is_symlink() {
                let target = fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            } else if kind.is_file() {
                return Ok(Destination::File(p));
            } else if kind.is_dir() {
                return Err(io::Error::new(
                    io::ErrorKind::IsADirectory,
                    "it is a directory (a file is wanted)",
                ));
            } else {
                return Ok(Destination::Through(p));
            }
        }
        Err(io::Error::other(format!(
            "more than {MAX_LINKS} symbolic links to follow"
        )))
    }
}

/// A temporary name beside `file` for this process: `NAME.PID.tmpSUFFIX` (a suffix such as
/// `.png` lets an encoder pick its format from the extension).
pub fn temporary_beside(file: &Path, suffix: &str) -> PathBuf {
    let mut name = file
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(format!(".{}.tmp{suffix}", std::process::id()));
    file.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn links_are_followed_and_special_files_written_through() {
        let dir = std::env::temp_dir().join(format!("gearphase-dest-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("target.csv");
        let link = dir.join("link.csv");
        let _ = fs::remove_file(&link);
        std::os::unix::fs::symlink("target.csv", &link).unwrap();
        assert_eq!(Destination::of(&link).unwrap(), Destination::File(target));
        assert_eq!(
            Destination::of(Path::new("/dev/null")).unwrap(),
            Destination::Through("/dev/null".into())
        );
        assert!(Destination::of(&dir).is_err());
        fs::remove_dir_all(&dir).unwrap();
    }
}
