//! A surface design evaluated for every member of a population: each
//! member's occupant surface is the body shape scaled to them
//! ([`crate::surface::scale_shape`]) and sampled on the design's grid, then
//! solved as `cushion simulate SURFACE_DESIGN` solves one occupant surface
//! ([`crate::surface::simulate::run_surface`], docs/surface.md §5).
//!
//! A cell the member does not cover carries no load (it is not a column of
//! the member's contact model), so members of different size load
//! different cells of the same design. Per member:
//!
//! ```text
//! PMR        = max_k F_k / mean_k F_k            over the member's covered cells
//! weight     = ½ f_load m_s g                    (the modelled half seat; m_s = 0.75 m_body)
//! load       = Σ_k p_k A                         over the whole seat's map [N]
//! resonance  = argmax_f |Σ_k F̂_k(f)|              (the seat resonance, docs/surface.md §5)
//! ```
//!
//! The worst case over the members is [`WorstCase`], as for strips.

use super::contact::{Band, WorstCase};
use crate::contact::statics::PA_PER_MMHG;
use crate::materials::MaterialLibrary;
use crate::population::{Member, Population, Sex};
use crate::surface::simulate::{run_surface, SurfaceRunError};
use crate::surface::{scale_shape, OccupantSurface, SurfaceDesign, SurfaceError, SurfaceShape};
use serde::{Deserialize, Serialize};

/// The occupant surface of `member` on the design's grid: `reference`
/// scaled to the member's anthropometry, sampled on `grid`, named after the
/// member's label.
pub fn member_surface(
    reference: &SurfaceShape,
    member: &Member,
    grid: crate::surface::SurfaceGrid,
) -> Result<OccupantSurface, SurfaceError> {
    let mut shape = scale_shape(reference, &member.anthropometry);
    shape.name = member.label.clone();
    shape.on(grid)
}

/// The results of one surface design for one member.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceMemberResult {
    /// Member label.
    pub label: String,
    /// Sex, where known.
    pub sex: Option<Sex>,
    /// Body mass \[kg\].
    pub body_mass_kg: f64,
    /// Sitting hip breadth \[mm\].
    pub hip_breadth_mm: f64,
    /// Buttock–popliteal length \[mm\], where known (else the shape's length is kept).
    pub buttock_popliteal_length_mm: Option<f64>,
    /// Seated mass `m_s` of the scaled occupant \[kg\].
    pub seated_mass_kg: f64,
    /// Cells of the design's grid the member covers (modelled cells).
    pub covered_cells: usize,
    /// Weight the modelled cells carry `½ f_load m_s g` on a half seat \[N\].
    pub weight_n: f64,
    /// Sum of the modelled cells' static forces \[N\] (equals `weight_n`).
    pub total_force_n: f64,
    /// The whole seat's load `Σ p A` \[N\].
    pub load_n: f64,
    /// Static pelvis sink `−x2` \[mm\].
    pub sink_mm: f64,
    /// Static peak-to-mean ratio of the forces of the covered cells.
    pub pmr: f64,
    /// Static coefficient of variation of those forces.
    pub cv: f64,
    /// Largest static cell force \[N\].
    pub peak_force_n: f64,
    /// Largest static interface pressure \[mmHg\].
    pub peak_pressure_mmhg: f64,
    /// Modelled cells in contact (force above 1e-6 N).
    pub contact_cells: usize,
    /// Contact area of the whole seat's map (cells at or above 5 mmHg) \[cm²\].
    pub contact_area_cm2: f64,
    /// Share of the load on the 48 mm band through the tuberosities.
    pub strip_band_share: f64,
    /// Largest tissue compression ratio `δ_T/T⁰`.
    pub max_tissue_compression: f64,
    /// Seat resonance, the maximum of `|Σ F̂_k|` \[Hz\]; `None` at a band edge.
    pub resonance_hz: Option<f64>,
    /// The total force's maximum lies at a band edge.
    pub resonance_outside_band: bool,
    /// Largest total contact force amplitude, whole seat [N per m/s²].
    pub peak_dynamic_force_n_per_ms2: f64,
    /// Raised static flags (columns are the member's covered cells in row-major order).
    pub flags: Vec<String>,
}

impl SurfaceMemberResult {
    /// The strip-shaped result of the same values (for the worst case and
    /// the population plot): `peak_pressure_kpa` the peak pressure,
    /// `contact_columns` the cells in contact.
    pub fn as_member_result(&self) -> super::contact::MemberResult {
        super::contact::MemberResult {
            label: self.label.clone(),
            sex: self.sex,
            body_mass_kg: self.body_mass_kg,
            hip_breadth_mm: self.hip_breadth_mm,
            seated_mass_kg: self.seated_mass_kg,
            weight_n: self.weight_n,
            total_force_n: self.total_force_n,
            sink_mm: self.sink_mm,
            pmr: self.pmr,
            cv: self.cv,
            peak_force_n: self.peak_force_n,
            peak_pressure_kpa: self.peak_pressure_mmhg * PA_PER_MMHG / 1e3,
            contact_columns: self.contact_cells,
            max_tissue_compression: self.max_tissue_compression,
            resonance_hz: self.resonance_hz,
            resonance_outside_band: self.resonance_outside_band,
            peak_dynamic_force_n_per_ms2: self.peak_dynamic_force_n_per_ms2,
            flags: self.flags.clone(),
        }
    }
}

/// One surface design over a whole population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfacePopulationEvaluation {
    /// Design name.
    pub design: String,
    /// Population name.
    pub population: String,
    /// The body shape the members are scaled from.
    pub shape: String,
    /// One result per member, in population order.
    pub members: Vec<SurfaceMemberResult>,
    /// The worst case over the members.
    pub worst: WorstCase,
}

impl SurfacePopulationEvaluation {
    /// The strip-shaped evaluation of the same values
    /// ([`SurfaceMemberResult::as_member_result`]), for the population plot.
    pub fn as_strip(&self) -> super::contact::PopulationEvaluation {
        super::contact::PopulationEvaluation {
            design: self.design.clone(),
            population: self.population.clone(),
            members: self.members.iter().map(|m| m.as_member_result()).collect(),
            worst: self.worst.clone(),
        }
    }
}

/// Why a population could not be evaluated on a surface design.
#[derive(Debug, thiserror::Error)]
pub enum SurfacePopulationError {
    /// The population has no member.
    #[error("the population has no member")]
    Empty,
    /// A member's surface could not be built on the grid.
    #[error("member '{label}': {source}")]
    Surface {
        /// The member's label.
        label: String,
        /// What failed.
        #[source]
        source: SurfaceError,
    },
    /// The model failed for one member.
    #[error("member '{label}': {source}")]
    Member {
        /// The member's label.
        label: String,
        /// What failed.
        #[source]
        source: SurfaceRunError,
    },
}

/// Evaluates `design` for every member of `population`, each on the body
/// shape `reference` scaled to them (module docs). An error names the member.
pub fn evaluate_surface_population(
    population: &Population,
    reference: &SurfaceShape,
    design: &SurfaceDesign,
    library: &MaterialLibrary,
    band: Band,
    densification_strain: f64,
) -> Result<SurfacePopulationEvaluation, SurfacePopulationError> {
    let mut members = Vec::with_capacity(population.len());
    let mut strip_like = Vec::with_capacity(population.len());
    for m in &population.members {
        let surface = member_surface(reference, m, design.grid).map_err(|source| {
            SurfacePopulationError::Surface {
                label: m.label.clone(),
                source,
            }
        })?;
        let run = run_surface(&surface, design, library, densification_strain, Some(band))
            .map_err(|source| SurfacePopulationError::Member {
                label: m.label.clone(),
                source,
            })?;
        let lin = run.linear.as_ref().expect("a band was given");
        let mirror = surface.grid.symmetry.mirror_factor();
        let (load_n, peak_mmhg, area_cm2) = run.measures.as_ref().map_or((0.0, 0.0, 0.0), |x| {
            (x.load_n, x.peak_pressure_mmhg, x.contact_area_cm2)
        });
        let a = &m.anthropometry;
        let r = SurfaceMemberResult {
            label: m.label.clone(),
            sex: a.sex,
            body_mass_kg: a.body_mass_kg,
            hip_breadth_mm: a.hip_breadth_mm,
            buttock_popliteal_length_mm: a.buttock_popliteal_length_mm,
            seated_mass_kg: surface.occupant.seated_mass_kg,
            covered_cells: surface.occupant.n_columns(),
            weight_n: run.report.weight_n,
            total_force_n: run.report.total_force_n,
            load_n,
            sink_mm: run.report.sink_mm,
            pmr: run.report.pmr,
            cv: run.report.cv,
            peak_force_n: run.report.peak_n,
            peak_pressure_mmhg: peak_mmhg,
            contact_cells: run.report.contact_columns,
            contact_area_cm2: area_cm2,
            strip_band_share: run.strip_band_share,
            max_tissue_compression: run
                .report
                .tissue_compression
                .iter()
                .copied()
                .fold(0.0, f64::max),
            resonance_hz: lin.seat_resonance.f_hz(),
            resonance_outside_band: lin.seat_resonance.band_edge().is_some(),
            peak_dynamic_force_n_per_ms2: mirror * lin.seat_resonance.peak(),
            flags: run.report.flags.labels(),
        };
        strip_like.push(r.as_member_result());
        members.push(r);
    }
    let worst = WorstCase::of(&strip_like).ok_or(SurfacePopulationError::Empty)?;
    Ok(SurfacePopulationEvaluation {
        design: design.design.name.clone(),
        population: population.name.clone(),
        shape: reference.name.clone(),
        members,
        worst,
    })
}
