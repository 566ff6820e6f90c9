//! The search's output directory: locked while written, results staged and
//! renamed into place, every file fsynced.
//!
//! - `--out DIR` holds an advisory exclusive lock on `DIR/.lock` for the
//!   whole run ([`std::fs::File::try_lock`]); a second search into the same
//!   folder is refused at once, naming the folder.
//! - A new search (not `--resume`) removes the previous run's results and
//!   checkpoint first, so two runs never mix.
//! - The exports are written into a staging folder inside `DIR`, then the
//!   previous results are removed and the staged files renamed into place.
//! - The checkpoint is written atomically: a temporary file in `DIR`,
//!   fsynced, then renamed over the old one.
//! - Opening the folder (a new run or `--resume`) removes the `.staging-*`
//!   folders and `.tmp*` files an interrupted run left in it.

use super::CHECKPOINT_FILE;
use anyhow::Context;
use std::fs::File;
use std::path::{Path, PathBuf};

/// Result entries a search writes into its out directory.
pub const RESULT_ENTRIES: &[&str] = &[
    "ranking.json",
    "ranking.csv",
    "pareto.json",
    "designs",
    "plots",
    "shard.json",
    "screen.json",
    "population.json",
    "population.csv",
    "regions.json",
];

/// A locked out directory.
#[derive(Debug)]
pub struct OutDir {
    dir: PathBuf,
    _lock: File,
}

fn remove_entry(p: &Path) -> std::io::Result<()> {
    match std::fs::symlink_metadata(p) {
        Ok(m) if m.is_dir() => std::fs::remove_dir_all(p),
        Ok(_) => std::fs::remove_file(p),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
    }
}

impl OutDir {
    /// Creates and locks `dir`. A fresh run (`resuming` false) clears the
    /// previous results and checkpoint.
    pub fn lock(dir: &Path, resuming: bool) -> anyhow::Result<OutDir> {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create directory", dir.display()))?;
        let lock_path = dir.join(".lock");
        let lock = File::create(&lock_path)
            .with_context(|| format!("{}: cannot create the lock file", lock_path.display()))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                anyhow::bail!("{}: another search is writing into this folder; wait for it or choose another --out", dir.display())
            }
            Err(std::fs::TryLockError::Error(e)) => {
                return Err(e).with_context(|| format!("{}: cannot lock", lock_path.display()))
            }
        }
        // Leftovers of an interrupted run: its staging folders and the
        // temporary files of its atomic writes (the lock is ours now).
        if let Ok(entries) = std::fs::read_dir(dir) {
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                if name.starts_with(".staging-") || name.starts_with(".tmp") {
                    let _ = remove_entry(&e.path());
                }
            }
        }
        if !resuming {
            for e in RESULT_ENTRIES.iter().chain([CHECKPOINT_FILE].iter()) {
                remove_entry(&dir.join(e)).with_context(|| {
                    format!(
                        "{}: cannot remove the previous run's file",
                        dir.join(e).display()
                    )
                })?;
            }
        }
        Ok(OutDir {
            dir: dir.to_path_buf(),
            _lock: lock,
        })
    }

    /// A fresh staging folder inside the out directory.
    pub fn staging(&self) -> anyhow::Result<PathBuf> {
        let p = tempfile::Builder::new()
            .prefix(".staging-")
            .tempdir_in(&self.dir)
            .with_context(|| format!("{}: cannot create a staging folder", self.dir.display()))?
            .keep();
        Ok(p)
    }

    /// Replaces the previous results with the staged ones and removes the staging folder.
    pub fn publish(&self, staging: &Path) -> anyhow::Result<()> {
        for e in RESULT_ENTRIES {
            let dst = self.dir.join(e);
            remove_entry(&dst)
                .with_context(|| format!("{}: cannot remove the previous result", dst.display()))?;
            let src = staging.join(e);
            if src.exists() {
                std::fs::rename(&src, &dst).with_context(|| {
                    format!("{}: cannot move the result into place", dst.display())
                })?;
            }
        }
        std::fs::remove_dir_all(staging)
            .with_context(|| format!("{}: cannot remove the staging folder", staging.display()))?;
        if let Ok(d) = File::open(&self.dir) {
            let _ = d.sync_all();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Staging folders and temporary files of an interrupted run are
    /// removed when the folder is next opened, with `--resume` too.
    #[test]
    fn leftovers_of_an_interrupted_run_are_removed() {
        for resuming in [false, true] {
            let d = tempfile::tempdir().unwrap();
            std::fs::create_dir_all(d.path().join(".staging-AbC12/designs")).unwrap();
            std::fs::write(d.path().join(".tmpXy12"), "{\"half").unwrap();
            std::fs::write(d.path().join("notes.txt"), "mine").unwrap();
            let _out = OutDir::lock(d.path(), resuming).unwrap();
            let mut names: Vec<String> = std::fs::read_dir(d.path())
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            names.sort();
            assert_eq!(names, vec![".lock", "notes.txt"], "resuming {resuming}");
        }
    }
}
