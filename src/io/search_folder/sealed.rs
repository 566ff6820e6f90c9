//! Files sealed with a SHA-256 checksum of their contents.
//!
//! A sealed file is a JSON object whose first field is the checksum:
//! `{"sha256":"<64 hex digits>",` followed by the rest of the object. The
//! checksum is SHA-256 (FIPS 180-4) of the payload, the object without that
//! field: `{` and everything after the comma. Any change to the file, one
//! byte or more, is refused when it is read (a changed checksum, a changed
//! payload or a broken prefix), so a damaged checkpoint never resumes.

use sha2::{Digest, Sha256};

const PREFIX: &str = "{\"sha256\":\"";
const HEX: usize = 64;

/// SHA-256 of `bytes` as 64 lower-case hex digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    format!("{:x}", Sha256::digest(bytes))
}

/// Seals `payload`, the JSON text of an object (`{…}`).
///
/// # Panics
/// If `payload` does not start with `{`.
pub fn seal(payload: &str) -> String {
    assert!(
        payload.starts_with('{'),
        "a sealed payload is a JSON object"
    );
    let rest = &payload[1..];
    let sep = if rest.trim_start().starts_with('}') {
        ""
    } else {
        ","
    };
    let mut out = String::with_capacity(payload.len() + PREFIX.len() + HEX + 2);
    out.push_str(PREFIX);
    out.push_str(&sha256_hex(payload.as_bytes()));
    out.push('"');
    out.push_str(sep);
    out.push_str(rest);
    out
}

/// Why a sealed file is refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SealError {
    /// The file does not start with a checksum field.
    Unsealed,
    /// The checksum does not match the contents.
    Mismatch {
        /// The checksum the file states.
        stated: String,
        /// The checksum of its contents.
        actual: String,
    },
}

impl std::fmt::Display for SealError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SealError::Unsealed => f.write_str(
                "no checksum: the file does not start with {\"sha256\":\"…\" (damaged, or not written by cushion)",
            ),
            SealError::Mismatch { stated, actual } => write!(
                f,
                "checksum mismatch: the file states sha256 {stated}, its contents have {actual}; the file was changed or damaged after it was written"
            ),
        }
    }
}

/// The payload of a sealed text, its checksum checked.
pub fn unseal(text: &[u8]) -> Result<Vec<u8>, SealError> {
    let n = PREFIX.len();
    if text.len() < n + HEX + 1 || &text[..n] != PREFIX.as_bytes() || text[n + HEX] != b'"' {
        return Err(SealError::Unsealed);
    }
    let stated = &text[n..n + HEX];
    if !stated
        .iter()
        .all(|c| c.is_ascii_digit() || (b'a'..=b'f').contains(c))
    {
        return Err(SealError::Unsealed);
    }
    let mut rest = &text[n + HEX + 1..];
    if rest.first() == Some(&b',') {
        rest = &rest[1..];
    }
    let mut payload = Vec::with_capacity(rest.len() + 1);
    payload.push(b'{');
    payload.extend_from_slice(rest);
    let actual = sha256_hex(&payload);
    if actual.as_bytes() != stated {
        return Err(SealError::Mismatch {
            stated: String::from_utf8_lossy(stated).into_owned(),
            actual,
        });
    }
    Ok(payload)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_checksum_is_the_fips_180_4_sha256_of_the_payload() {
        // FIPS 180-4 example "abc".
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        let payload = r#"{"a":1,"b":[2,3]}"#;
        let sealed = seal(payload);
        assert_eq!(
            sealed,
            format!(
                "{{\"sha256\":\"{}\",\"a\":1,\"b\":[2,3]}}",
                sha256_hex(payload.as_bytes())
            )
        );
        let v: serde_json::Value = serde_json::from_str(&sealed).unwrap();
        assert_eq!(v["a"], 1, "a sealed file is still the JSON object");
        assert_eq!(unseal(sealed.as_bytes()).unwrap(), payload.as_bytes());
        assert_eq!(unseal(seal("{}").as_bytes()).unwrap(), b"{}");
    }

    #[test]
    fn every_one_byte_change_is_refused() {
        let sealed = seal(r#"{"version":5,"x":[1.5,2.25],"s":"text"}"#);
        for i in 0..sealed.len() {
            for replacement in [b'0', b'7', b' ', b'"', b'e'] {
                let mut b = sealed.clone().into_bytes();
                if b[i] == replacement {
                    continue;
                }
                b[i] = replacement;
                assert!(
                    unseal(&b).is_err(),
                    "byte {i} set to {}",
                    replacement as char
                );
            }
        }
        assert_eq!(unseal(b"{\"version\":5}"), Err(SealError::Unsealed));
        assert_eq!(unseal(b""), Err(SealError::Unsealed));
    }
}
