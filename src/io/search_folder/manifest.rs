//! `shard.json` and `screen.json`: what a finished shard and a screened
//! search say about themselves, for people and scripts, sealed with their
//! checksum ([`super::sealed`]). `cushion merge` reads every shard's
//! `shard.json` and refuses one that is missing, damaged or at odds with
//! the shard's checkpoint; `cushion sweep` does the same with `screen.json`.

use super::sealed::{seal, unseal};
use super::{FolderError, SCREEN_FILE, SHARD_FILE};
use crate::search::shard::{Phase, Shard};
use crate::search::state::{Fingerprint, SearchState};
use crate::search::SearchSetup;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What a finished shard's `shard.json` says.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardManifest {
    /// The spec's name.
    pub spec_name: String,
    /// "family" (exact stage) or "sweep" (nonlinear sweeps).
    pub phase: String,
    /// What the units are: "families" or "sweeps".
    pub phase_units: String,
    /// This shard's index, 0-based.
    pub shard_index: usize,
    /// Number of shards.
    pub shard_count: usize,
    /// Units of the phase in the whole search.
    pub units_total: usize,
    /// Units this shard owns.
    pub units_in_shard: usize,
    /// Fingerprints of spec, library and occupant.
    pub fingerprint: Fingerprint,
    /// A sweep shard's screened state (its fingerprint).
    pub screen: Option<String>,
}

impl ShardManifest {
    /// The manifest of shard `shard` of `setup` in `state`.
    pub fn of(setup: &SearchSetup, shard: Shard, state: &SearchState) -> ShardManifest {
        let phase = Phase::of(state).unwrap_or(Phase::Families);
        ShardManifest {
            spec_name: setup.spec.name.clone(),
            phase: phase.to_string(),
            phase_units: phase.units().to_string(),
            shard_index: shard.index,
            shard_count: shard.count,
            units_total: phase.len(state),
            units_in_shard: phase.progress(state, shard).1,
            fingerprint: setup.fingerprint.clone(),
            screen: state.screen.clone(),
        }
    }
}

/// What a screened search's `screen.json` says: the sweeps left for
/// `cushion sweep` (unit 0 is the stiff seat, `j + 1` the target `j`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScreenManifest {
    /// The spec's name.
    pub spec_name: String,
    /// Units of the nonlinear stage (the targets and the stiff seat).
    pub sweep_units: usize,
    /// Families of the rank's targets, by unit 1, 2, ….
    pub targets: Vec<String>,
    /// Fingerprints of spec, library and occupant.
    pub fingerprint: Fingerprint,
}

impl ScreenManifest {
    /// The manifest of the screened `state` of `setup`.
    pub fn of(setup: &SearchSetup, state: &SearchState) -> ScreenManifest {
        ScreenManifest {
            spec_name: setup.spec.name.clone(),
            sweep_units: state.sweeps.len(),
            targets: state
                .nonlinear_targets
                .iter()
                .flatten()
                .map(|c| c.family_label(&setup.evaluator.library))
                .collect(),
            fingerprint: setup.fingerprint.clone(),
        }
    }
}

/// A manifest's file text: pretty JSON, sealed.
pub fn manifest_text<T: Serialize>(manifest: &T) -> String {
    seal(&serde_json::to_string_pretty(manifest).expect("a manifest holds strings and counts"))
}

fn read<T: for<'de> Deserialize<'de>>(
    dir: &Path,
    name: &str,
    missing: &str,
) -> Result<T, FolderError> {
    let path = dir.join(name);
    let file = path.display().to_string();
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(FolderError::new(file, format!("missing: {missing}")))
        }
        Err(e) => return Err(FolderError::new(file, format!("cannot read: {e}"))),
    };
    let payload = unseal(&bytes).map_err(|e| FolderError::new(&file, e.to_string()))?;
    serde_json::from_slice(&payload)
        .map_err(|e| FolderError::new(&file, format!("not a {name}: {e}")))
}

/// Reads `dir/shard.json` and checks it against the shard's checkpointed
/// `state`: same shard, phase, fingerprints and screened search.
pub fn read_shard_manifest(dir: &Path, state: &SearchState) -> Result<ShardManifest, FolderError> {
    let m: ShardManifest = read(
        dir,
        SHARD_FILE,
        "a finished shard leaves it beside its checkpoint; run or resume the shard again",
    )?;
    let file = dir.join(SHARD_FILE).display().to_string();
    let differs = |field: &str, manifest: String, checkpoint: String| {
        FolderError::new(
            &file,
            format!("{field} is {manifest} but the shard's checkpoint says {checkpoint}; the folder mixes two runs"),
        )
    };
    let shard = state.shard.map_or("none".to_string(), |s| s.to_string());
    let stated = format!("{}/{}", m.shard_index, m.shard_count);
    if stated != shard {
        return Err(differs("shard_index/shard_count", stated, shard));
    }
    let phase = Phase::of(state).map_or("none".to_string(), |p| p.to_string());
    if m.phase != phase {
        return Err(differs("phase", m.phase.clone(), phase));
    }
    if m.fingerprint != state.fingerprint {
        return Err(differs(
            "fingerprint",
            format!("{:?}", m.fingerprint),
            format!("{:?}", state.fingerprint),
        ));
    }
    if m.screen != state.screen {
        return Err(differs(
            "screen",
            format!("{:?}", m.screen),
            format!("{:?}", state.screen),
        ));
    }
    Ok(m)
}

/// Reads `dir/screen.json` and checks it against the screened `state`.
pub fn read_screen_manifest(
    dir: &Path,
    state: &SearchState,
) -> Result<ScreenManifest, FolderError> {
    let m: ScreenManifest = read(
        dir,
        SCREEN_FILE,
        "a screened search (cushion merge --screen) leaves it beside its checkpoint",
    )?;
    let file = dir.join(SCREEN_FILE).display().to_string();
    if m.fingerprint != state.fingerprint || m.sweep_units != state.sweeps.len() {
        return Err(FolderError::new(
            file,
            "fingerprint or sweep_units differ from the screened checkpoint's; the folder mixes two runs",
        ));
    }
    Ok(m)
}
