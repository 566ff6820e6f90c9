//! A search output folder as the HTML report reads it: `ranking.json`
//! (required) and `pareto.json` (when present) read typed and checked
//! ([`super::ranking`]), the spec from the sealed `checkpoint.json`, and the
//! top designs' files. A file that is empty, truncated, damaged or not a
//! search's is refused, naming it.
//!
//! The report's tables read the typed rows ([`SearchOutput::ranking_file`],
//! [`SearchOutput::pareto_file`]) field by field.

use super::ranking::{read_pareto, read_ranking, ParetoFile, RankingFile};
use super::{FolderError, CHECKPOINT_FILE, PARETO_FILE, POPULATION_FILE, RANKING_FILE};
use crate::search::SearchSpec;
use std::path::{Path, PathBuf};

/// What a search folder holds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SearchOutput {
    /// The search output folder that was read.
    pub dir: PathBuf,
    /// `ranking.json`, typed.
    pub ranking_file: RankingFile,
    /// `pareto.json`, typed (None: the folder has none).
    pub pareto_file: Option<ParetoFile>,
    /// The search spec's TOML text (the spec of `checkpoint.json`).
    pub spec_toml: Option<String>,
    /// Design files of the top designs, `(file name, text)`, in name order.
    pub design_files: Vec<(String, String)>,
    /// The cushion depth of the search \[mm\]: the spec's `space.depth_mm`,
    /// when the folder's checkpoint holds a spec with a positive finite one.
    pub cushion_depth_mm: Option<f64>,
    /// `population.json`, typed (None: the search had no population).
    pub population: Option<crate::search::robust::PopulationOutcome>,
    /// Files that exist but could not be used, with the reason (the
    /// checkpoint; the report renders without its spec).
    pub problems: Vec<String>,
}

/// The spec of the folder's sealed checkpoint (only that field is parsed).
fn checkpoint_spec(dir: &Path) -> Result<Option<SearchSpec>, FolderError> {
    let path = dir.join(CHECKPOINT_FILE);
    let file = path.display().to_string();
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(FolderError::new(file, format!("cannot read: {e}"))),
    };
    let payload =
        super::sealed::unseal(&bytes).map_err(|e| FolderError::new(&file, e.to_string()))?;
    #[derive(serde::Deserialize)]
    struct SpecOnly {
        spec: SearchSpec,
    }
    let s: SpecOnly = serde_json::from_slice(&payload)
        .map_err(|e| FolderError::new(&file, format!("no usable spec: {e}")))?;
    Ok(Some(s.spec))
}

/// Whether `dir` looks like a search output (it has `ranking.json`).
pub fn is_search_output(dir: &Path) -> bool {
    dir.is_dir() && dir.join(RANKING_FILE).is_file()
}

/// Reads the search folder `dir` (see the module docs).
pub fn load_search_output(dir: &Path) -> Result<SearchOutput, FolderError> {
    let ranking_file = read_ranking(dir)?;
    let pareto_file = if dir.join(PARETO_FILE).exists() {
        Some(read_pareto(dir)?)
    } else {
        None
    };
    let population = if dir.join(POPULATION_FILE).exists() {
        let path = dir.join(POPULATION_FILE);
        let bytes = std::fs::read(&path).map_err(|e| {
            FolderError::new(path.display().to_string(), format!("cannot read: {e}"))
        })?;
        Some(serde_json::from_slice(&bytes).map_err(|e| {
            FolderError::new(
                path.display().to_string(),
                format!("not a population search's file: {e}"),
            )
        })?)
    } else {
        None
    };
    let mut problems = Vec::new();
    let spec = checkpoint_spec(dir).unwrap_or_else(|e| {
        problems.push(e.to_string());
        None
    });
    let cushion_depth_mm = spec
        .as_ref()
        .map(|s| s.space.depth_mm)
        .filter(|d| d.is_finite() && *d > 0.0);
    let spec_toml = spec.as_ref().and_then(|s| toml::to_string_pretty(s).ok());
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
    Ok(SearchOutput {
        dir: dir.to_path_buf(),
        ranking_file,
        pareto_file,
        spec_toml,
        design_files,
        cushion_depth_mm,
        population,
        problems,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_folder_is_refused() {
        assert!(load_search_output(Path::new("/nonexistent/dir")).is_err());
    }

    #[test]
    fn an_empty_truncated_or_garbage_ranking_is_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        for (text, reason) in [
            ("", "empty"),
            ("{\"name\": \"x\", \"ranking\": [", "not a search's file"),
            ("garbage", "not a search's file"),
            ("{\"ranking\": []}", "missing field"),
        ] {
            std::fs::write(d.join("ranking.json"), text).unwrap();
            let e = load_search_output(d).unwrap_err().to_string();
            assert!(
                e.contains(&format!("{}", d.join("ranking.json").display())) && e.contains(reason),
                "{text:?}: {e}"
            );
        }
    }
}
