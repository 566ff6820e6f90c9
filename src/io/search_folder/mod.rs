//! The search's output folder, one home for its format: every file
//! `cushion search`, `merge` and `sweep` write into `--out DIR`, their schema
//! types, how they are written and how they are read back (typed, with
//! serde) by `search --resume`, `merge`, `sweep` and `report`.
//!
//! | file | written by | read by | module |
//! | --- | --- | --- | --- |
//! | `checkpoint.json` | every run, atomically | `--resume`, `merge`, `sweep`, `report` | [`checkpoint`] |
//! | `shard.json`, `screen.json` | a finished shard, a screened merge | `merge` | [`manifest`] |
//! | `ranking.json`, `pareto.json` | a finished search | `report` | [`ranking`] |
//! | `population.json` | a finished population search | `report` | [`crate::search::robust::PopulationOutcome`] |
//! | `ranking.csv`, `designs/`, `plots/`, `population.*` | a finished search | people | [`crate::report::search_export`], [`crate::report::search_plots`] |
//!
//! - [`out_dir`]: the folder's lock, staging and atomic publication;
//! - [`sealed`]: the SHA-256 checksum that `checkpoint.json`, `shard.json`
//!   and `screen.json` carry as their first field; a file whose checksum
//!   does not match its contents is refused, naming the file;
//! - [`report_input`]: the folder as the HTML report reads it.

pub mod checkpoint;
pub mod manifest;
pub mod out_dir;
pub mod ranking;
pub mod report_input;
pub mod sealed;

/// File name of the checkpoint inside the out directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";
/// File name of a finished shard's manifest.
pub const SHARD_FILE: &str = "shard.json";
/// File name of a screened search's manifest.
pub const SCREEN_FILE: &str = "screen.json";
/// File name of the ranking.
pub const RANKING_FILE: &str = "ranking.json";
/// File name of a population search's outcome.
pub const POPULATION_FILE: &str = "population.json";
/// File name of the Pareto front.
pub const PARETO_FILE: &str = "pareto.json";

/// A file of the folder that cannot be used: the file and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {reason}")]
pub struct FolderError {
    /// Path of the file that cannot be used.
    pub file: String,
    /// What is wrong with it (cannot read, empty, not a search's file, …).
    pub reason: String,
}

impl FolderError {
    /// An error about `file`.
    pub fn new(file: impl Into<String>, reason: impl Into<String>) -> FolderError {
        FolderError {
            file: file.into(),
            reason: reason.into(),
        }
    }
}
