//! `checkpoint.json`: the whole [`SearchState`] as JSON, sealed with its
//! SHA-256 checksum ([`super::sealed`]).
//!
//! The state records the validated spec and fingerprints of the spec,
//! library and occupant; resuming with anything else is refused, naming
//! what changed ([`crate::search::SearchSetup::check_state`]). Resuming
//! continues from the completed batches, whose inputs depend only on
//! earlier batches, so the final ranking equals an uninterrupted run's.
//! Reading checks the checksum, the version and the JSON; the contents
//! (every array length and index) are checked against the search's setup
//! before anything uses them ([`crate::search::SearchSetup::validate_state`]).
//! The file is written atomically ([`crate::io::atomic::write_atomic`]).

use super::sealed::{seal, unseal};
pub use super::CHECKPOINT_FILE;
use crate::search::state::{SearchState, STATE_VERSION};

/// A checkpoint that cannot be used.
#[derive(Debug, thiserror::Error)]
#[error("{file}: not a usable checkpoint: {reason}")]
pub struct CheckpointError {
    /// Path of the checkpoint file.
    pub file: String,
    /// What is wrong with it (cannot read, damaged seal, other search, …).
    pub reason: String,
}

/// The state as the checkpoint file's text: its JSON, sealed.
pub fn to_json(state: &SearchState) -> String {
    // Room for the whole text at once (made again at every checkpoint):
    // the family records are written as runs, so what dominates is the
    // solved families' designs and the candidates' evaluations.
    let mut text = Vec::with_capacity(1 << 20);
    serde_json::to_writer(&mut text, state)
        .expect("the search state holds only finite numbers and strings");
    seal(std::str::from_utf8(&text).expect("serde_json writes UTF-8"))
}

/// The payload of a checkpoint's text, its checksum checked; a text
/// without a valid seal is refused, saying its version when it is another
/// program's checkpoint.
fn payload(text: &[u8], file: &str) -> Result<Vec<u8>, CheckpointError> {
    unseal(text).map_err(|e| {
        #[derive(serde::Deserialize)]
        struct Version {
            version: Option<u64>,
        }
        match serde_json::from_slice::<Version>(text) {
            Ok(Version { version: Some(v) }) if v != STATE_VERSION as u64 => {
                version_error(file, Some(v))
            }
            _ => CheckpointError {
                file: file.into(),
                reason: e.to_string(),
            },
        }
    })
}

fn version_error(file: &str, version: Option<u64>) -> CheckpointError {
    CheckpointError {
        file: file.into(),
        reason: format!(
            "version {version:?}; this program writes version {STATE_VERSION}: start the search again"
        ),
    }
}

/// Parses a checkpoint's text: its checksum, then its version and JSON;
/// `file` names it in errors.
///
/// The text is parsed straight into the state (a checkpoint of a large
/// search holds ~10⁵ family records, and a generic JSON tree of them costs
/// more than the merge that reads it); only when that fails is the version
/// read on its own, to say why.
pub fn from_json<T: AsRef<[u8]> + ?Sized>(
    text: &T,
    file: &str,
) -> Result<SearchState, CheckpointError> {
    let text = &payload(text.as_ref(), file)?;
    parse(text, file)
}

/// Parses an unsealed state.
fn parse(text: &[u8], file: &str) -> Result<SearchState, CheckpointError> {
    #[derive(serde::Deserialize)]
    struct Version {
        version: Option<u64>,
    }
    let wrong = |version: Option<u64>| version_error(file, version);
    match serde_json::from_slice::<SearchState>(text) {
        Ok(s) if s.version == STATE_VERSION => Ok(s),
        Ok(s) => Err(wrong(Some(s.version as u64))),
        Err(e) => match serde_json::from_slice::<Version>(text) {
            Ok(Version { version }) if version != Some(STATE_VERSION as u64) => Err(wrong(version)),
            _ => Err(CheckpointError {
                file: file.into(),
                reason: e.to_string(),
            }),
        },
    }
}

/// Parses a state without its family records: the state comes back with
/// `families` empty, together with the number of records the file holds.
///
/// A sweep shard's family records are those of the screened state it was
/// made from (its `screen` fingerprint), alike in every sweep shard of that
/// state, and they are nearly all of the file (one per family of the space);
/// the merge takes them from one shard and reads the others with this. The
/// records are skipped without being parsed into records (so a damaged
/// record there goes unnoticed; nothing reads it). Any other fault, or
/// another version, is refused with the message of [`from_json`].
pub fn from_json_without_families<T: AsRef<[u8]> + ?Sized>(
    text: &T,
    file: &str,
) -> Result<(SearchState, usize), CheckpointError> {
    let text = &payload(text.as_ref(), file)?;
    let skimmed =
        serde_json::from_slice::<Skimmed>(text)
            .ok()
            .and_then(|Skimmed { mut rest, families }| {
                rest.insert("families".into(), serde_json::Value::Array(vec![]));
                let state: SearchState =
                    serde_json::from_value(serde_json::Value::Object(rest)).ok()?;
                (state.version == STATE_VERSION).then_some((state, families?))
            });
    match skimmed {
        Some(read) => Ok(read),
        // Whatever is wrong, the whole parse says it.
        None => parse(text, file).map(|s| {
            let n = s.families.len();
            (
                SearchState {
                    families: vec![],
                    ..s
                },
                n,
            )
        }),
    }
}

/// A state's fields but `families`, as JSON values, and the number of family records.
struct Skimmed {
    rest: serde_json::Map<String, serde_json::Value>,
    families: Option<usize>,
}

impl<'de> serde::Deserialize<'de> for Skimmed {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Fields;
        impl<'de> serde::de::Visitor<'de> for Fields {
            type Value = Skimmed;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a search state")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<Skimmed, A::Error> {
                let mut out = Skimmed {
                    rest: serde_json::Map::new(),
                    families: None,
                };
                while let Some(key) = map.next_key::<String>()? {
                    let repeated = if key == "families" {
                        out.families.replace(map.next_value::<Count>()?.0).is_some()
                    } else {
                        let value = map.next_value()?;
                        out.rest.insert(key, value).is_some()
                    };
                    if repeated {
                        return Err(serde::de::Error::custom("a field repeated"));
                    }
                }
                Ok(out)
            }
        }
        d.deserialize_map(Fields)
    }
}

/// The families a list of family entries stands for
/// ([`crate::search::state::family_runs`]), its records skipped.
struct Count(usize);

/// The families one entry stands for: its `repeat`, or 1.
struct Families(usize);

impl<'de> serde::Deserialize<'de> for Families {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Entry;
        impl<'de> serde::de::Visitor<'de> for Entry {
            type Value = Families;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a family record, null or a run")
            }
            fn visit_unit<E: serde::de::Error>(self) -> Result<Families, E> {
                Ok(Families(1))
            }
            fn visit_none<E: serde::de::Error>(self) -> Result<Families, E> {
                Ok(Families(1))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<Families, A::Error> {
                let mut n = 1;
                while let Some(key) = map.next_key::<String>()? {
                    if key == "repeat" {
                        n = map.next_value::<usize>()?;
                    } else {
                        map.next_value::<serde::de::IgnoredAny>()?;
                    }
                }
                Ok(Families(n))
            }
        }
        d.deserialize_any(Entry)
    }
}

impl<'de> serde::Deserialize<'de> for Count {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Elements;
        impl<'de> serde::de::Visitor<'de> for Elements {
            type Value = Count;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an array")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Count, A::Error> {
                let mut n = 0;
                while let Some(Families(k)) = seq.next_element::<Families>()? {
                    n += k;
                }
                Ok(Count(n))
            }
        }
        d.deserialize_seq(Elements)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_checkpoint_of_another_version_or_no_state_is_refused_with_the_reason() {
        // Another program's checkpoint, without a checksum: its version is named.
        let e = from_json(r#"{"version": 2, "stage": "exact"}"#, "old.json").unwrap_err();
        assert!(
            e.to_string()
                .contains("old.json: not a usable checkpoint: version Some(2)"),
            "{e}"
        );
        let e = from_json(&seal(r#"{"version": 2, "stage": "exact"}"#), "old.json").unwrap_err();
        assert!(
            e.to_string().contains(
                "old.json: not a usable checkpoint: version Some(2); this program writes version"
            ),
            "{e}"
        );
        let e = from_json(&seal(r#"{"stage": "exact"}"#), "none.json").unwrap_err();
        assert!(e.to_string().contains("version None"), "{e}");
        let e = from_json(
            &seal(&format!(
                r#"{{"version": {STATE_VERSION}, "stage": "exact"}}"#
            )),
            "cut.json",
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .contains("cut.json: not a usable checkpoint: missing field"),
            "{e}"
        );
        let e = from_json(&seal("{"), "broken.json").unwrap_err();
        assert!(
            e.to_string()
                .contains("broken.json: not a usable checkpoint: EOF"),
            "{e}"
        );
        let e = from_json("{", "broken.json").unwrap_err();
        assert!(
            e.to_string()
                .contains("broken.json: not a usable checkpoint: no checksum"),
            "{e}"
        );
        // The payload changed after sealing.
        let sealed = seal(&format!(
            r#"{{"version": {STATE_VERSION}, "stage": "exact"}}"#
        ));
        let e = from_json(&sealed.replace("exact", "exacT"), "edited.json").unwrap_err();
        assert!(
            e.to_string()
                .contains("edited.json: not a usable checkpoint: checksum mismatch"),
            "{e}"
        );
    }

    #[test]
    fn a_checkpoint_read_without_its_families_is_refused_as_a_whole_one() {
        let texts = [
            r#"{"version": 2, "stage": "exact"}"#.to_string(),
            r#"{"stage": "exact"}"#.to_string(),
            format!(r#"{{"version": {STATE_VERSION}, "stage": "exact"}}"#),
            format!(r#"{{"version": {STATE_VERSION}, "families": null}}"#),
            format!(r#"{{"version": {STATE_VERSION}, "families": [], "families": []}}"#),
            "{".to_string(),
        ];
        for t in texts
            .iter()
            .map(|t| seal(t))
            .chain(["{".to_string(), "[]".to_string()])
        {
            let t = &t;
            let whole = from_json(t, "f.json").unwrap_err().to_string();
            let skimmed = from_json_without_families(t, "f.json")
                .unwrap_err()
                .to_string();
            assert_eq!(skimmed, whole, "{t}");
        }
    }
}
