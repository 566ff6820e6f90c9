//! A search output folder (`cushion search` writes `ranking.json`,
//! `pareto.json`, `designs/rank-NN.toml`, `checkpoint.json`), read
//! tolerantly for the HTML report: every file and every key is optional,
//! so a report of a folder from another version still renders.

use serde_json::Value;
use std::path::{Path, PathBuf};

/// What a search folder holds (each `None` when missing or unreadable).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SearchOutput {
    /// The search's output folder.
    pub dir: PathBuf,
    /// `ranking.json`.
    pub ranking: Option<Value>,
    /// `pareto.json`.
    pub pareto: Option<Value>,
    /// The search spec's TOML text (`spec.toml`, or the `spec`/`spec_toml`
    /// key of `ranking.json` or `checkpoint.json`).
    pub spec_toml: Option<String>,
    /// The certificate object (`certificate` of `ranking.json`, `pareto.json`
    /// or `certificate.json`).
    pub certificate: Option<Value>,
    /// Design files of the top designs, `(file name, text)`, in name order.
    pub design_files: Vec<(String, String)>,
    /// The cushion depth of the search \[mm\]: the spec's `space.depth_mm`
    /// (from `spec.toml`, or the spec in `ranking.json` or `checkpoint.json`),
    /// when the folder holds a positive finite one.
    pub cushion_depth_mm: Option<f64>,
    /// Files that exist but could not be parsed, with the reason.
    pub problems: Vec<String>,
}

fn read_json(path: &Path, problems: &mut Vec<String>) -> Option<Value> {
    let text = std::fs::read_to_string(path).ok()?;
    match serde_json::from_str(&text) {
        Ok(v) => Some(v),
        Err(e) => {
            problems.push(format!("{}: not valid JSON: {e}", path.display()));
            None
        }
    }
}

fn spec_in(v: &Value) -> Option<String> {
    for k in ["spec_toml", "spec"] {
        match v.get(k) {
            Some(Value::String(s)) if !s.trim().is_empty() => return Some(s.clone()),
            Some(o @ Value::Object(_)) => {
                return toml::to_string_pretty(o)
                    .ok()
                    .or_else(|| Some(o.to_string()))
            }
            _ => {}
        }
    }
    None
}

/// `space.depth_mm` of a spec held in a JSON file (`/spec/space/depth_mm`).
fn depth_in_json(v: &Value) -> Option<f64> {
    v.pointer("/spec/space/depth_mm").and_then(|d| d.as_f64())
}

/// `space.depth_mm` of a spec's TOML text.
fn depth_in_toml(text: &str) -> Option<f64> {
    let t: toml::Table = text.parse().ok()?;
    let d = t.get("space")?.get("depth_mm")?;
    d.as_float().or_else(|| d.as_integer().map(|i| i as f64))
}

/// Whether `dir` looks like a search output (it has `ranking.json`).
pub fn is_search_output(dir: &Path) -> bool {
    dir.is_dir() && dir.join("ranking.json").is_file()
}

/// Reads the search folder `dir` (see the module docs).
pub fn load_search_output(dir: &Path) -> SearchOutput {
    let mut problems = Vec::new();
    let ranking = read_json(&dir.join("ranking.json"), &mut problems);
    let pareto = read_json(&dir.join("pareto.json"), &mut problems);
    let checkpoint = read_json(&dir.join("checkpoint.json"), &mut problems);
    let cert_file = read_json(&dir.join("certificate.json"), &mut problems);
    let spec_file = std::fs::read_to_string(dir.join("spec.toml")).ok();
    let cushion_depth_mm = spec_file
        .as_deref()
        .and_then(depth_in_toml)
        .or_else(|| ranking.as_ref().and_then(depth_in_json))
        .or_else(|| checkpoint.as_ref().and_then(depth_in_json))
        .filter(|d| d.is_finite() && *d > 0.0);
    let spec_toml = spec_file
        .or_else(|| ranking.as_ref().and_then(spec_in))
        .or_else(|| checkpoint.as_ref().and_then(spec_in));
    let certificate = [ranking.as_ref(), pareto.as_ref()]
        .into_iter()
        .flatten()
        .find_map(|v| v.get("certificate").filter(|c| c.is_object()).cloned())
        .or(cert_file);
    let mut design_files: Vec<(String, String)> = std::fs::read_dir(dir.join("designs"))
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| {
            Some((
                p.file_name()?.to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).ok()?,
            ))
        })
        .collect();
    design_files.sort();
    SearchOutput {
        dir: dir.to_path_buf(),
        ranking,
        pareto,
        spec_toml,
        certificate,
        design_files,
        cushion_depth_mm,
        problems,
    }
}

/// The first value under `key` anywhere in `v` (depth first), so that a
/// field found at the top of a ranking row today and inside a nested
/// object tomorrow is still found.
pub fn find_key<'a>(v: &'a Value, key: &str) -> Option<&'a Value> {
    match v {
        Value::Object(m) => m
            .get(key)
            .or_else(|| m.values().find_map(|x| find_key(x, key))),
        Value::Array(a) => a.iter().find_map(|x| find_key(x, key)),
        _ => None,
    }
}

/// [`find_key`] as a finite number.
pub fn find_number(v: &Value, key: &str) -> Option<f64> {
    find_key(v, key)
        .and_then(|x| x.as_f64())
        .filter(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn finds_keys_at_any_depth() {
        let v = json!({"rank": 1, "objectives": {"static": {"static_pmr": 1.4}}, "x": [{"seat_percent": 80.0}]});
        assert_eq!(find_number(&v, "static_pmr"), Some(1.4));
        assert_eq!(find_number(&v, "seat_percent"), Some(80.0));
        assert_eq!(find_number(&v, "rank"), Some(1.0));
        assert_eq!(find_number(&v, "missing"), None);
        let empty = load_search_output(Path::new("/nonexistent/dir"));
        assert!(
            empty.ranking.is_none() && empty.design_files.is_empty() && empty.problems.is_empty()
        );
    }

    #[test]
    fn the_cushion_depth_comes_from_the_spec() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::write(d.join("ranking.json"), json!({"ranking": []}).to_string()).unwrap();
        assert_eq!(
            load_search_output(d).cushion_depth_mm,
            None,
            "no spec: no depth"
        );
        // The checkpoint holds the validated spec as JSON.
        std::fs::write(
            d.join("checkpoint.json"),
            json!({"spec": {"space": {"depth_mm": 450.0}}}).to_string(),
        )
        .unwrap();
        assert_eq!(load_search_output(d).cushion_depth_mm, Some(450.0));
        // ranking.json before the checkpoint, spec.toml before both.
        std::fs::write(
            d.join("ranking.json"),
            json!({"ranking": [], "spec": {"space": {"depth_mm": 420}}}).to_string(),
        )
        .unwrap();
        assert_eq!(load_search_output(d).cushion_depth_mm, Some(420.0));
        std::fs::write(d.join("spec.toml"), "name = 'x'\n[space]\ndepth_mm = 500\n").unwrap();
        assert_eq!(load_search_output(d).cushion_depth_mm, Some(500.0));
        // A spec without a usable depth falls through to the next source.
        std::fs::write(d.join("spec.toml"), "[space]\ndepth_mm = -3\n").unwrap();
        assert_eq!(
            load_search_output(d).cushion_depth_mm,
            None,
            "a non-positive depth is not used"
        );
        std::fs::write(d.join("spec.toml"), "name = 'x'\n").unwrap();
        assert_eq!(load_search_output(d).cushion_depth_mm, Some(420.0));
    }
}
