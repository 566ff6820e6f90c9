//! `ranking.json` and `pareto.json`: their schema types, written by
//! [`crate::report::search_export`] from a finished search and read back
//! typed and checked by [`read_ranking`] and [`read_pareto`] (the report).
//!
//! Both files are pretty JSON with their keys in alphabetical order (the
//! types are serialised through [`serde_json::Value`]); every number is
//! finite (the writer refuses others).

use super::{FolderError, PARETO_FILE, RANKING_FILE};
use crate::search::evaluate::Origin;
use crate::search::objectives::{Fidelity, Objectives};
use crate::search::state::{Certificate, SearchSummary, SmoothRecord};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// How the score is defined (the `score_definition` of `ranking.json`).
pub const SCORE_DEFINITION: &str = "S = w_pmr (PMR-1) + w_cv CV + w_sink sink/100mm + w_dyn (PMR_dyn-1) + w_res f_res/f_res,stiff + w_peak P/P_stiff + w_seat SEAT/100; lower is better";

/// The whole of `ranking.json`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RankingFile {
    /// The spec's name.
    pub name: String,
    /// [`SCORE_DEFINITION`].
    pub score_definition: String,
    /// The exact stage's certificate.
    pub certificate: Certificate,
    /// The stiff seat the ratios divide by.
    pub stiff_seat: StiffSeat,
    /// Counts of the run.
    pub summary: SearchSummary,
    /// The ranked designs, best first.
    pub ranking: Vec<RankingRow>,
    /// The paper's reference cushions, evaluated alike.
    pub references: Vec<ReferenceRow>,
    /// The QP stage's records.
    pub smooth: Vec<SmoothRecord>,
}

/// The stiff seat's response at each fidelity.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StiffSeat {
    /// Linearised response.
    pub linear: StiffLinear,
    /// Nonlinear sweep (None: not run).
    pub nonlinear: Option<StiffNonlinear>,
    /// What the ratios of a row divide by.
    pub note: String,
}

/// The stiff seat's linearised response.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StiffLinear {
    /// Resonance \[Hz\].
    pub resonance_hz: f64,
    /// Peak column force \[N per m/s²\].
    pub peak_force_n_per_ms2: f64,
    /// Static PMR \[-\].
    pub static_pmr: f64,
}

/// The stiff seat's nonlinear response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StiffNonlinear {
    /// Resonance \[Hz\].
    pub resonance_hz: f64,
    /// Peak column force \[N per m/s²\].
    pub peak_force_n_per_ms2: f64,
}

/// A design's layers in report form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LayoutRow {
    /// `flat` or `shaped`.
    pub geometry: String,
    /// Upper-layer material per column.
    pub upper_materials: Vec<String>,
    /// Actual upper-layer thickness per column \[mm\].
    pub upper_thickness_mm: Vec<f64>,
    /// Lower-layer material per column (None: one layer).
    pub lower_materials: Option<Vec<String>>,
    /// Lower-layer thickness \[mm\].
    pub lower_thickness_mm: Option<f64>,
}

/// One row of `ranking.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RankingRow {
    /// Rank (1 = best).
    pub rank: usize,
    /// Score (lower is better) at `fidelity`.
    pub score: f64,
    /// Fidelity of the score.
    pub fidelity: Fidelity,
    /// Family label.
    pub family: String,
    /// How the design was found.
    pub origin: Origin,
    /// The measures the ranking scores (static, linearised, comfort).
    pub objectives: Objectives,
    /// Geometry, per-column materials and thicknesses of the layers.
    pub layout: LayoutRow,
    /// Static contact forces per column \[N\].
    pub column_forces_n: Vec<f64>,
    /// Dynamic amplitudes per column at the resonance \[N per m/s²\].
    pub dynamic_amplitudes_n_per_ms2: Option<Vec<f64>>,
    /// Remarks of the evaluation (a measure that could not be computed, and why).
    pub notes: Vec<String>,
    /// Design file (top designs only), relative to the out directory.
    pub design_file: Option<String>,
}

/// A reference cushion evaluated like the ranked designs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceRow {
    /// The reference design's name.
    pub name: String,
    /// Score at `fidelity`.
    pub score: f64,
    /// Fidelity of the score.
    pub fidelity: Fidelity,
    /// Whether it meets every constraint.
    pub feasible: bool,
    /// The constraints it violates.
    pub violations: Vec<String>,
    /// The measures the ranking scores (static, linearised, comfort).
    pub objectives: Objectives,
}

/// The whole of `pareto.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoFile {
    /// The objectives of the front, in order.
    pub objectives: Vec<String>,
    /// Their sense.
    pub sense: String,
    /// The points of the front.
    pub front: Vec<ParetoPoint>,
}

/// A point of the Pareto front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoPoint {
    /// Static PMR \[-\].
    pub static_pmr: f64,
    /// Resonance \[Hz\].
    pub resonance_hz: f64,
    /// Peak column force \[N per m/s²\].
    pub peak_force_n_per_ms2: f64,
    /// Fidelity of the values.
    pub fidelity: Fidelity,
    /// The design's rank (None: not ranked).
    pub rank: Option<usize>,
    /// Family label.
    pub family: String,
    /// Upper-layer material per column.
    pub upper_materials: Vec<String>,
    /// Lower-layer material per column (None: one layer).
    pub lower_materials: Option<Vec<String>>,
}

fn read_typed<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, FolderError> {
    let file = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| FolderError::new(&file, format!("cannot read: {e}")))?;
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(FolderError::new(file, "empty"));
    }
    serde_json::from_slice(&bytes)
        .map_err(|e| FolderError::new(file, format!("not a search's file: {e}")))
}

/// Reads `dir/ranking.json` typed and checks it: ranks 1, 2, … in order,
/// every row's per-column arrays as long as the first row's.
pub fn read_ranking(dir: &Path) -> Result<RankingFile, FolderError> {
    let path = dir.join(RANKING_FILE);
    let r: RankingFile = read_typed(&path)?;
    let file = path.display().to_string();
    let columns = r
        .ranking
        .first()
        .map(|row| row.layout.upper_materials.len());
    for (i, row) in r.ranking.iter().enumerate() {
        let bad = |field: &str, reason: String| {
            Err(FolderError::new(
                &file,
                format!("ranking[{i}].{field}: {reason}"),
            ))
        };
        if row.rank != i + 1 {
            return bad(
                "rank",
                format!("{}; the row at position {i} has rank {}", row.rank, i + 1),
            );
        }
        let n = columns.unwrap_or(0);
        let lens = [
            ("layout.upper_materials", row.layout.upper_materials.len()),
            (
                "layout.upper_thickness_mm",
                row.layout.upper_thickness_mm.len(),
            ),
            ("column_forces_n", row.column_forces_n.len()),
        ];
        for (field, len) in lens
            .into_iter()
            .chain(
                row.layout
                    .lower_materials
                    .as_ref()
                    .map(|m| ("layout.lower_materials", m.len())),
            )
            .chain(
                row.dynamic_amplitudes_n_per_ms2
                    .as_ref()
                    .map(|a| ("dynamic_amplitudes_n_per_ms2", a.len())),
            )
        {
            if len != n {
                return bad(
                    field,
                    format!("{len} entries; the first row has {n} columns"),
                );
            }
        }
    }
    Ok(r)
}

/// Reads `dir/pareto.json` typed.
pub fn read_pareto(dir: &Path) -> Result<ParetoFile, FolderError> {
    read_typed(&dir.join(PARETO_FILE))
}
