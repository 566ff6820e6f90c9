//! The checkpoint format: the whole [`SearchState`] as JSON.
//!
//! The state records the validated spec and fingerprints of the spec,
//! library and occupant; resuming with anything else is refused, naming
//! what changed ([`crate::search::SearchSetup::check_state`]). Resuming
//! continues from the completed batches, whose inputs depend only on
//! earlier batches, so the final ranking equals an uninterrupted run's.
//! Writing the file (atomically, fsynced) is the CLI's job.

use super::driver::{SearchState, STATE_VERSION};

/// File name of the checkpoint inside the out directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";

/// A checkpoint that cannot be used.
#[derive(Debug, thiserror::Error)]
#[error("{file}: not a usable checkpoint: {reason}")]
pub struct CheckpointError {
    /// The file.
    pub file: String,
    /// Why.
    pub reason: String,
}

/// The state as JSON text.
pub fn to_json(state: &SearchState) -> String {
    serde_json::to_string(state).expect("the search state holds only finite numbers and strings")
}

/// Parses a state and checks its version; `file` names it in errors.
///
/// The text is parsed straight into the state (a checkpoint of a large
/// search holds ~10⁵ family records, and a generic JSON tree of them costs
/// more than the merge that reads it); only when that fails is the version
/// read on its own, to say why.
pub fn from_json(text: &str, file: &str) -> Result<SearchState, CheckpointError> {
    #[derive(serde::Deserialize)]
    struct Version {
        version: Option<u64>,
    }
    let wrong = |version: Option<u64>| CheckpointError {
        file: file.into(),
        reason: format!("version {version:?}; this program writes version {STATE_VERSION}: start the search again"),
    };
    match serde_json::from_str::<SearchState>(text) {
        Ok(s) if s.version == STATE_VERSION => Ok(s),
        Ok(s) => Err(wrong(Some(s.version as u64))),
        Err(e) => match serde_json::from_str::<Version>(text) {
            Ok(Version { version }) if version != Some(STATE_VERSION as u64) => Err(wrong(version)),
            _ => Err(CheckpointError { file: file.into(), reason: e.to_string() }),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_checkpoint_of_another_version_or_no_state_is_refused_with_the_reason() {
        let e = from_json(r#"{"version": 2, "stage": "exact"}"#, "old.json").unwrap_err();
        assert!(e.to_string().contains("old.json: not a usable checkpoint: version Some(2); this program writes version"), "{e}");
        let e = from_json(r#"{"stage": "exact"}"#, "none.json").unwrap_err();
        assert!(e.to_string().contains("version None"), "{e}");
        let e = from_json(&format!(r#"{{"version": {STATE_VERSION}, "stage": "exact"}}"#), "cut.json").unwrap_err();
        assert!(e.to_string().contains("cut.json: not a usable checkpoint: missing field"), "{e}");
        let e = from_json("{", "broken.json").unwrap_err();
        assert!(e.to_string().contains("broken.json: not a usable checkpoint: EOF"), "{e}");
    }
}
