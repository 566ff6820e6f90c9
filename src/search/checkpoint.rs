//! Checkpoints: the whole [`SearchState`] as JSON, written atomically
//! (a temporary file in the same directory, then a rename), so a kill at any
//! moment leaves either the previous or the new checkpoint, never a torn one.
//!
//! The state records the validated spec and a fingerprint of the spec,
//! library and occupant; resuming with anything else is refused. Resuming
//! continues from the completed work units; the merge of work units is
//! order-independent, so the final ranking equals an uninterrupted run's.

use super::driver::{SearchState, STATE_VERSION};
use std::path::Path;

/// File name of the checkpoint inside the out directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";

/// Checkpoint I/O errors, with the file.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// Reading or writing failed.
    #[error("{file}: {reason}")]
    Io {
        /// The file.
        file: String,
        /// OS error.
        reason: String,
    },
    /// Not a checkpoint of this version.
    #[error("{file}: not a usable checkpoint: {reason}")]
    Format {
        /// The file.
        file: String,
        /// Why.
        reason: String,
    },
}

/// Writes `text` to `path` atomically (temp file + rename).
pub fn write_atomic(path: &Path, text: &str) -> Result<(), CheckpointError> {
    let io = |e: std::io::Error| CheckpointError::Io { file: path.display().to_string(), reason: e.to_string() };
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
    }
    let tmp = path.with_extension(format!("tmp{}", std::process::id()));
    std::fs::write(&tmp, text).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// Saves a state.
pub fn save(path: &Path, state: &SearchState) -> Result<(), CheckpointError> {
    let text = serde_json::to_string(state)
        .map_err(|e| CheckpointError::Format { file: path.display().to_string(), reason: e.to_string() })?;
    write_atomic(path, &text)
}

/// Loads a state and checks its version.
pub fn load(path: &Path) -> Result<SearchState, CheckpointError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CheckpointError::Io { file: path.display().to_string(), reason: e.to_string() })?;
    let st: SearchState = serde_json::from_str(&text)
        .map_err(|e| CheckpointError::Format { file: path.display().to_string(), reason: e.to_string() })?;
    if st.version != STATE_VERSION {
        return Err(CheckpointError::Format {
            file: path.display().to_string(),
            reason: format!("version {} (this program writes {STATE_VERSION})", st.version),
        });
    }
    Ok(st)
}
