//! The search specification: what to search, under which constraints, with
//! which objective weights and budget (the embedded default is
//! `designs/search-default.toml`, the whole seat; the embedded strip
//! search `designs/search-strip.toml`).
//!
//! Every field has a default, so a spec file only names what it changes.
//! The file is read, and every value checked, by
//! [`crate::io::search_spec_file`], whose `validate_spec` returns a
//! [`ValidSpec`], the only form [`crate::search::SearchSetup::new`] accepts,
//! or an error that names the file, the field and the reason. Lengths are in
//! mm, as the field names say.

use crate::contact::nonlinear_peak::PeakMethod;
use crate::cushion::Geometry;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// How each layer's materials are assigned to the columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AssignmentRule {
    /// Any material of the design's set in any column of either layer.
    PerColumn,
    /// Each layer is at most `max_zones` contiguous zones from the centre
    /// line outward (the half strip is already symmetric about it).
    Zones,
    /// Surface searches only: each layer is at most `max_pieces` pieces,
    /// each a connected set of cells at least `min_piece_mm` across in both
    /// directions, with one material per piece. The exact stage proves the
    /// per-cell optimum (a lower bound for every regions design); the
    /// regions design comes from [`crate::search::surface::regions`]
    /// (docs/search.md, "Regions").
    Regions,
}

/// The grid of a surface search (`[space.grid]`), as in a surface file's
/// `[grid]` table (docs/surface.md §1): pitches and seat size in mm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceGridSpec {
    /// Lateral pitch `p_x` \[mm\].
    pub lateral_pitch_mm: f64,
    /// Fore-aft pitch `p_y` \[mm\].
    pub fore_aft_pitch_mm: f64,
    /// Width of the whole seat pan \[mm\] (a half seat models half of it).
    pub width_mm: f64,
    /// Depth of the seat pan \[mm\].
    pub depth_mm: f64,
    /// `half` (mirrored, default) or `full`.
    #[serde(default)]
    pub symmetry: crate::surface::Symmetry,
}

fn is_false(b: &bool) -> bool {
    !*b
}
fn is_default_pieces(k: &usize) -> bool {
    *k == DEFAULT_MAX_PIECES
}
fn is_default_piece_mm(v: &f64) -> bool {
    *v == DEFAULT_MIN_PIECE_MM
}

/// Default `space.max_pieces`: pieces per layer of a regions design.
pub const DEFAULT_MAX_PIECES: usize = 4;
/// Default `space.min_piece_mm` \[mm\]: the smallest extent of a piece in
/// either direction (three 12 mm cells).
pub const DEFAULT_MIN_PIECE_MM: f64 = 36.0;

/// The design space (docs/model.md §3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpaceSpec {
    /// Top-surface rules to search.
    pub geometry: Vec<Geometry>,
    /// Layer counts to search (1 and/or 2).
    pub layers: Vec<usize>,
    /// Library materials the search may use (empty: the whole library).
    pub materials: Vec<String>,
    /// Sizes of the material sets a design uses (1 to 3), counted as distinct
    /// materials in the whole design (both layers): every design has exactly one set.
    pub set_sizes: Vec<usize>,
    /// Base thicknesses of the upper layer to search, 1–300 mm (before the shaped rule).
    pub upper_thickness_mm: Vec<f64>,
    /// Thicknesses of the lower layer to search, 1–300 mm.
    pub lower_thickness_mm: Vec<f64>,
    /// Assignment rule of both layers.
    pub assignment: AssignmentRule,
    /// Most zones per layer under the `zones` rule (1–13).
    pub max_zones: usize,
    /// Depth of the cushion front to back \[mm\] (cutting lists; the model's
    /// strip is 48 mm deep and stands for the loaded region).
    pub depth_mm: f64,
    /// Search the whole seat: the design's columns are the cells of an
    /// occupant surface (docs/surface.md), each with its own stack. Implied
    /// by `grid`.
    #[serde(skip_serializing_if = "is_false")]
    pub surface: bool,
    /// The surface search's grid (None: the occupant surface file's, or the
    /// reference grid of 12 × 12 mm cells).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grid: Option<SurfaceGridSpec>,
    /// Most pieces per layer under `assignment = "regions"` (1–1000).
    #[serde(skip_serializing_if = "is_default_pieces")]
    pub max_pieces: usize,
    /// Smallest extent of a piece in both directions under `regions` \[mm\].
    #[serde(skip_serializing_if = "is_default_piece_mm")]
    pub min_piece_mm: f64,
}

impl SpaceSpec {
    /// Whether this is a surface search (`surface = true` or a `[space.grid]`).
    pub fn is_surface(&self) -> bool {
        self.surface || self.grid.is_some()
    }
}

impl Default for SpaceSpec {
    fn default() -> Self {
        SpaceSpec {
            geometry: vec![Geometry::Flat, Geometry::Shaped],
            layers: vec![1, 2],
            materials: vec![],
            set_sizes: vec![2, 3],
            upper_thickness_mm: vec![40.0],
            lower_thickness_mm: vec![40.0],
            assignment: AssignmentRule::PerColumn,
            max_zones: 5,
            depth_mm: 450.0,
            surface: false,
            grid: None,
            max_pieces: DEFAULT_MAX_PIECES,
            min_piece_mm: DEFAULT_MIN_PIECE_MM,
        }
    }
}

/// Constraints (docs/model.md §3). A design violating one is kept out of the ranking.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ConstraintSpec {
    /// Largest foam strain allowed in any piece (densification limit).
    pub max_foam_strain: f64,
    /// Reject tissue compression at or beyond 0.95 (outside the law's range).
    pub no_tissue_bottoming: bool,
    /// Largest pelvis sink \[mm\].
    pub max_sink_mm: f64,
    /// Largest unloaded cushion height of any column \[mm\].
    pub max_total_height_mm: f64,
}

impl Default for ConstraintSpec {
    fn default() -> Self {
        ConstraintSpec {
            max_foam_strain: 0.8,
            no_tissue_bottoming: true,
            max_sink_mm: 80.0,
            max_total_height_mm: 120.0,
        }
    }
}

/// Weights of the single ranking score (see [`crate::search::objectives`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObjectiveWeights {
    /// Weight of `PMR − 1` (static).
    pub static_pmr: f64,
    /// Weight of the static CV.
    pub static_cv: f64,
    /// Weight of `PMR_dyn − 1` (per-column amplitudes at the contact resonance).
    pub dynamic_pmr: f64,
    /// Weight of `f_res / f_res,stiff`.
    pub resonance: f64,
    /// Weight of `peak / peak_stiff` (peak dynamic column force).
    pub peak_force: f64,
    /// Weight of `sink / 100 mm`.
    pub sink: f64,
    /// Weight of `SEAT / 100 %` (ISO 2631-1 comfort; needs the comfort module).
    pub seat: f64,
    /// ISO 7096 input class for SEAT (`EM1`…`EM9`).
    pub seat_class: String,
}

impl Default for ObjectiveWeights {
    fn default() -> Self {
        ObjectiveWeights {
            static_pmr: 1.0,
            static_cv: 1.0,
            dynamic_pmr: 0.2,
            resonance: 0.5,
            peak_force: 0.5,
            sink: 0.0,
            seat: 0.0,
            seat_class: "EM6".into(),
        }
    }
}

/// Budget of the costlier fidelities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FidelitySpec {
    /// Candidates the exact stage hands to the dynamic stages: the best
    /// design of each of the best families by static PMR (1–100000).
    pub candidates: usize,
    /// Families whose optimum lies more than this above the best PMR give no candidate.
    pub candidate_tolerance_pmr: f64,
    /// Linear resonance search range and grid \[Hz\] (located to 0.01 Hz).
    pub linear_f_min_hz: f64,
    /// Upper end \[Hz\].
    pub linear_f_max_hz: f64,
    /// Coarse grid step \[Hz\].
    pub linear_f_step_hz: f64,
    /// Nonlinear sweep of the top-K designs: first frequency \[Hz\].
    pub nonlinear_f_min_hz: f64,
    /// Last frequency \[Hz\].
    pub nonlinear_f_max_hz: f64,
    /// Step \[Hz\] (default 0.25 Hz, docs/model.md §2.4).
    pub nonlinear_f_step_hz: f64,
    /// The nonlinear resonance is refined around the grid's peak by extra
    /// harmonic runs down to this step \[Hz\] (0: no refinement).
    pub nonlinear_refine_hz: f64,
    /// How the nonlinear resonance is found: `guided` (harmonic balance
    /// chooses the frequencies integrated in time) or `sweep` (every
    /// frequency integrated); see [`crate::contact::nonlinear_peak`].
    pub nonlinear_method: PeakMethod,
    /// Designs swept nonlinearly, from the top of the linear ranking
    /// (0 to `top_k`; `None`: `top_k` on a strip, 0 on a surface, where one
    /// sweep of a 608-cell design takes tens of seconds; see
    /// [`SearchSpec::nonlinear_top_k`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nonlinear_top_k: Option<usize>,
}

impl Default for FidelitySpec {
    fn default() -> Self {
        FidelitySpec {
            candidates: 64,
            candidate_tolerance_pmr: 0.25,
            linear_f_min_hz: 0.25,
            linear_f_max_hz: 20.0,
            linear_f_step_hz: 0.25,
            nonlinear_f_min_hz: 0.25,
            nonlinear_f_max_hz: 20.0,
            nonlinear_f_step_hz: 0.25,
            nonlinear_refine_hz: 0.01,
            nonlinear_method: PeakMethod::Guided,
            nonlinear_top_k: None,
        }
    }
}

/// The QP thickness stage on the top designs (see [`crate::smooth`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SmoothSpec {
    /// How many of the best designs are smoothed (0: none).
    pub top: usize,
    /// Smoothing weight λ \[N²/mm²\] on the second difference of the thickness.
    pub lambda_n2_per_mm2: f64,
    /// Smallest upper-layer thickness \[mm\].
    pub min_thickness_mm: f64,
    /// Largest upper-layer thickness \[mm\].
    pub max_thickness_mm: f64,
    /// Largest height change between neighbouring columns \[mm\].
    pub slope_limit_mm: f64,
    /// Sequential-QP iterations at most.
    pub max_iterations: usize,
}

impl Default for SmoothSpec {
    fn default() -> Self {
        SmoothSpec {
            top: 3,
            lambda_n2_per_mm2: 0.5,
            min_thickness_mm: 20.0,
            max_thickness_mm: 80.0,
            slope_limit_mm: 8.0,
            max_iterations: 12,
        }
    }
}

/// How the objectives of several occupants combine into one value per
/// objective (the `[population]` section of a spec). Written in TOML as
/// `"worst"`, `"mean"` or `"percentile:P"` with `1 ≤ P ≤ 100`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum PopulationObjective {
    /// The worst occupant: the largest value of each objective (every
    /// objective is lower-is-better).
    Worst,
    /// The mean over the occupants (each occupant counts once).
    Mean,
    /// The `P`-th percentile over the occupants, `1 ≤ P ≤ 100` (`100` is the
    /// worst case), by linear interpolation between order statistics.
    Percentile(f64),
}

/// Allowed percentiles of [`PopulationObjective::Percentile`].
pub const PERCENTILE_RANGE: (f64, f64) = (1.0, 100.0);

impl std::str::FromStr for PopulationObjective {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        let t = text.trim();
        match t {
            "worst" => return Ok(PopulationObjective::Worst),
            "mean" => return Ok(PopulationObjective::Mean),
            _ => {}
        }
        let usage = "use \"worst\", \"mean\" or \"percentile:P\" with 1 ≤ P ≤ 100";
        let Some(p) = t.strip_prefix("percentile:") else {
            return Err(format!("'{text}' is not a population objective; {usage}"));
        };
        let v: f64 = p.trim().parse().map_err(|_| {
            format!(
                "'{text}': the percentile '{}' is not a number; {usage}",
                p.trim()
            )
        })?;
        let (lo, hi) = PERCENTILE_RANGE;
        if !(v.is_finite() && v >= lo && v <= hi) {
            return Err(format!(
                "'{text}': the percentile {v} is outside {lo}–{hi}; {usage}"
            ));
        }
        Ok(PopulationObjective::Percentile(v))
    }
}

impl TryFrom<String> for PopulationObjective {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        s.parse()
    }
}

impl From<PopulationObjective> for String {
    fn from(o: PopulationObjective) -> String {
        o.to_string()
    }
}

impl std::fmt::Display for PopulationObjective {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PopulationObjective::Worst => f.write_str("worst"),
            PopulationObjective::Mean => f.write_str("mean"),
            PopulationObjective::Percentile(p) => write!(f, "percentile:{p}"),
        }
    }
}

fn default_population_objective() -> PopulationObjective {
    PopulationObjective::Worst
}

/// The `[population]` section: search for a population of occupants instead
/// of the one occupant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PopulationSpec {
    /// Population file (designs/occupants format). A relative path is
    /// relative to the spec's folder (resolved by
    /// [`crate::io::search_spec_file::resolve_paths`]).
    pub file: PathBuf,
    /// How the occupants' objectives combine (default `worst`).
    #[serde(default = "default_population_objective")]
    pub objective: PopulationObjective,
    /// Target of the certified gap, absolute in the aggregate static PMR
    /// (default 1e-3, range 1e-6–1): the branch and bound stops once the
    /// best found is within it of the proven lower bound.
    #[serde(default = "default_population_gap")]
    pub gap: f64,
    /// Most nodes the branch and bound bounds (default 1,000, range
    /// 1–100,000,000): reaching it stops with the gap reached.
    #[serde(default = "default_population_max_nodes")]
    pub max_nodes: usize,
}

fn default_population_gap() -> f64 {
    super::robust_bnb::DEFAULT_GAP
}

fn default_population_max_nodes() -> usize {
    super::robust_bnb::DEFAULT_MAX_NODES
}

/// A complete search specification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SearchSpec {
    /// Name of the search.
    pub name: String,
    /// Occupant file (None: the embedded reference occupant). Resolved by the CLI.
    pub occupant: Option<String>,
    /// Material library directory (None: the embedded library). Resolved by the CLI.
    pub materials_dir: Option<String>,
    /// Seed of every random stream.
    pub seed: u64,
    /// Top designs written as design files, drawn and swept nonlinearly.
    pub top_k: usize,
    /// Designs listed in the ranking.
    pub ranking_size: usize,
    /// The design space: geometries, layer counts, materials, set sizes and thicknesses
    /// (docs/model.md §3).
    pub space: SpaceSpec,
    /// The limits a ranked design must meet (`[constraints]`).
    pub constraints: ConstraintSpec,
    /// Objective weights.
    pub objectives: ObjectiveWeights,
    /// Fidelity budget.
    pub fidelity: FidelitySpec,
    /// QP thickness stage.
    pub smooth: SmoothSpec,
    /// The occupant population (None: the one occupant).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub population: Option<PopulationSpec>,
}

impl SearchSpec {
    /// How many of the best designs by linear score the nonlinear stage
    /// sweeps: `fidelity.nonlinear_top_k`, by default `top_k` on a strip and
    /// 0 on a surface (docs/search.md, "The surface search"). With 0 the
    /// stage does not run, not even the stiff seat's sweep.
    pub fn nonlinear_top_k(&self) -> usize {
        self.fidelity
            .nonlinear_top_k
            .unwrap_or(if self.space.is_surface() {
                0
            } else {
                self.top_k
            })
    }
}

impl Default for SearchSpec {
    fn default() -> Self {
        SearchSpec {
            name: "search".into(),
            occupant: None,
            materials_dir: None,
            seed: 2003,
            top_k: 5,
            ranking_size: 50,
            space: SpaceSpec::default(),
            constraints: ConstraintSpec::default(),
            objectives: ObjectiveWeights::default(),
            fidelity: FidelitySpec::default(),
            smooth: SmoothSpec::default(),
            population: None,
        }
    }
}

/// A search spec whose every value has been checked by
/// [`crate::io::search_spec_file::validate_spec`], the only way to make one.
/// It reads as a [`SearchSpec`] (`Deref`); it cannot be deserialised, so a
/// spec from a file or a checkpoint is validated again.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct ValidSpec(pub(crate) SearchSpec);

impl ValidSpec {
    /// The validated spec.
    pub fn spec(&self) -> &SearchSpec {
        &self.0
    }

    /// The spec, giving up the proof of validity.
    pub fn into_inner(self) -> SearchSpec {
        self.0
    }
}

impl std::ops::Deref for ValidSpec {
    type Target = SearchSpec;
    fn deref(&self) -> &SearchSpec {
        &self.0
    }
}

/// Most frequencies of the nonlinear sweep (each is a time integration).
pub const MAX_NONLINEAR_POINTS: f64 = 4000.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn population_objective_forms() {
        assert_eq!(
            "worst".parse::<PopulationObjective>().unwrap(),
            PopulationObjective::Worst
        );
        assert_eq!(
            "mean".parse::<PopulationObjective>().unwrap(),
            PopulationObjective::Mean
        );
        assert_eq!(
            "percentile:90".parse::<PopulationObjective>().unwrap(),
            PopulationObjective::Percentile(90.0)
        );
        assert_eq!(
            "percentile:1".parse::<PopulationObjective>().unwrap(),
            PopulationObjective::Percentile(1.0)
        );
        assert_eq!(
            "percentile:100".parse::<PopulationObjective>().unwrap(),
            PopulationObjective::Percentile(100.0)
        );
        for bad in [
            "percentile:0.5",
            "percentile:101",
            "percentile:NaN",
            "percentile:inf",
            "percentile:x",
            "best",
            "",
        ] {
            assert!(bad.parse::<PopulationObjective>().is_err(), "{bad}");
        }
        for o in [
            PopulationObjective::Worst,
            PopulationObjective::Mean,
            PopulationObjective::Percentile(97.5),
        ] {
            assert_eq!(o.to_string().parse::<PopulationObjective>().unwrap(), o);
        }
    }
}
