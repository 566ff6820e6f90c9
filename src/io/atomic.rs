//! The one atomic file writer of the project: every single file the
//! command line writes (`--json`, `--csv`, `--out`, a plot) and every file
//! of a search folder (the checkpoint, the ranking, the staged results)
//! goes through [`write_atomic_with`], so that a failed or interrupted
//! write never leaves a half-written file where a whole one was.

use std::path::{Path, PathBuf};

/// The prefix of the temporary file beside `path` that an atomic write of
/// `path` fills before renaming it into place: `.NAME.tmp`.
fn temp_prefix(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    format!(".{name}.tmp")
}

/// Writes the single file `path` atomically, the one way every single-file
/// output of the command line is written: parent directories are created,
/// `fill` writes a temporary file beside `path` (`.NAME.tmpXXXXXX`), which
/// is fsynced and renamed over `path` ([`tempfile::NamedTempFile::persist`]).
/// A failed or interrupted write leaves the previous `path` as it was; the
/// temporary files such a write left behind are removed by the next write
/// of the same file. Every failure names the file (exit code 1).
///
/// A `path` that exists and is neither a regular file nor a directory (a
/// device such as `/dev/null`, a FIFO, a process substitution's pipe) is
/// written in place: renaming a file over it would replace the device or
/// pipe with a regular file.
pub fn write_atomic_with<E: std::fmt::Display>(
    path: &Path,
    fill: impl FnOnce(&Path) -> Result<(), E>,
) -> anyhow::Result<()> {
    let fail =
        |what: &str, e: &dyn std::fmt::Display| anyhow::anyhow!("{}: {what}: {e}", path.display());
    if path.is_dir() {
        return Err(fail("cannot write", &"it is a directory; give a file name"));
    }
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        return fill(path).map_err(|e| fail("cannot write", &e));
    }
    let dir = match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(parent) => {
            std::fs::create_dir_all(parent).map_err(|e| {
                anyhow::anyhow!("{}: cannot create directory: {e}", parent.display())
            })?;
            parent.to_path_buf()
        }
        None => PathBuf::from("."),
    };
    let prefix = temp_prefix(path);
    remove_leftovers(&dir, &prefix);
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix);
    // The permissions of a plain write (0o666 less the umask), not the
    // owner-only ones of a temporary file.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let tmp = builder
        .tempfile_in(&dir)
        .map_err(|e| fail("cannot write", &e))?;
    fill(tmp.path()).map_err(|e| fail("cannot write", &e))?;
    tmp.as_file()
        .sync_all()
        .map_err(|e| fail("cannot write", &e))?;
    tmp.persist(path)
        .map_err(|e| fail("cannot write", &e.error))?;
    Ok(())
}

/// Removes the temporary files `PREFIX*` in `dir` that an interrupted
/// atomic write left; a file that cannot be removed is left alone.
fn remove_leftovers(dir: &Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        if e.file_name().to_string_lossy().starts_with(prefix)
            && e.file_type().is_ok_and(|t| t.is_file())
        {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Writes `text` to `path` atomically ([`write_atomic_with`]).
pub fn write_atomic(path: &Path, text: &str) -> anyhow::Result<()> {
    write_atomic_with(path, |tmp| std::fs::write(tmp, text))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A write replaces the file whole or not at all: a failed write leaves
    /// the old content, and leftovers of an interrupted write are removed.
    #[test]
    fn single_file_writes_are_atomic() {
        let d = tempfile::tempdir().unwrap();
        let f = d.path().join("old.json");
        std::fs::write(&f, "{\"good\": 1}").unwrap();
        // An interrupted earlier write of the same file, and an unrelated file.
        std::fs::write(d.path().join(".old.json.tmpAbC123"), "{\"goo").unwrap();
        std::fs::write(d.path().join(".other.tmp1"), "x").unwrap();
        let e = write_atomic_with(&f, |tmp| {
            std::fs::write(tmp, "{\"half").unwrap();
            Err("disk full")
        })
        .unwrap_err()
        .to_string();
        assert!(e.contains("old.json") && e.contains("disk full"), "{e}");
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "{\"good\": 1}");
        write_atomic(&f, "{\"new\": 2}").unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "{\"new\": 2}");
        let mut names: Vec<String> = std::fs::read_dir(d.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, vec![".other.tmp1", "old.json"]);
        // A directory in the way is an error naming it, not a panic.
        let e = write_atomic(d.path(), "x").unwrap_err().to_string();
        assert!(e.contains("is a directory"), "{e}");
    }

    /// A pipe or device in the way is written in place, not replaced by a
    /// renamed regular file (which, as root, `-o /dev/null` would do).
    #[cfg(unix)]
    #[test]
    fn pipes_and_devices_are_written_in_place() {
        use std::os::unix::fs::FileTypeExt;
        let d = tempfile::tempdir().unwrap();
        let fifo = d.path().join("pipe");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
        };
        write_atomic(&fifo, "{\"new\": 2}").unwrap();
        // Checked before joining: a replaced pipe would leave the reader waiting.
        let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
        assert!(kind.is_fifo(), "{kind:?}");
        assert_eq!(reader.join().unwrap(), "{\"new\": 2}");
        // No temporary file was left beside it.
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
    }
}
