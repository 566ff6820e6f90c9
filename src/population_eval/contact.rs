//! A design evaluated for every member of a population: the static
//! equilibrium and the linearised contact resonance per occupant
//! (docs/model.md §2.4), and the worst case over the population.
//!
//! Worst case, per measure (each with the member it belongs to):
//! the largest PMR, the largest sink, the largest peak dynamic force, and the
//! highest contact resonance (the least shifted below the body's 4–8 Hz
//! sensitive band); members with raised flags (tissue bottoming out, foam
//! densified) are listed.

use crate::contact::statics::solve_static;
use crate::contact::{ContactError, ContactSystem, LinearModel};
use crate::cushion::Design;
use crate::materials::MaterialLibrary;
use crate::population::Sex;
use crate::population::{Member, Population};
use serde::{Deserialize, Serialize};

pub use crate::contact::linear::Band;

/// The results of one design for one member.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MemberResult {
    /// Member label.
    pub label: String,
    /// Sex, where known.
    pub sex: Option<Sex>,
    /// Body mass \[kg\].
    pub body_mass_kg: f64,
    /// Sitting hip breadth \[mm\].
    pub hip_breadth_mm: f64,
    /// Seated mass `m_s` of the scaled occupant \[kg\].
    pub seated_mass_kg: f64,
    /// Weight of the half strip `(M_Is1 + M_Is2) g` \[N\].
    pub weight_n: f64,
    /// Sum of the static column forces \[N\] (equals `weight_n`).
    pub total_force_n: f64,
    /// Static pelvis sink `−x2` \[mm\].
    pub sink_mm: f64,
    /// Static peak-to-mean ratio of the column forces.
    pub pmr: f64,
    /// Static coefficient of variation of the column forces.
    pub cv: f64,
    /// Largest static column force \[N\].
    pub peak_force_n: f64,
    /// Largest static interface pressure \[kPa\].
    pub peak_pressure_kpa: f64,
    /// Columns in contact.
    pub contact_columns: usize,
    /// Largest tissue compression ratio `δ_T/T⁰`.
    pub max_tissue_compression: f64,
    /// Linearised contact resonance \[Hz\]; `None` when the largest response lies
    /// at a band edge (the resonance is outside the band).
    pub resonance_hz: Option<f64>,
    /// The largest response lies at a band edge.
    pub resonance_outside_band: bool,
    /// Largest `max_i |F̂_i|` in the band [N per m/s²].
    pub peak_dynamic_force_n_per_ms2: f64,
    /// Raised static flags (`tissue_bottoming_out:column6`, `foam_densified:layer1:column5`, …).
    pub flags: Vec<String>,
}

/// Solves `design` for `member`: static equilibrium, flags at
/// `densification_strain`, and the linearised resonance over `band`.
pub fn evaluate_member(
    member: &Member,
    design: &Design,
    library: &MaterialLibrary,
    band: Band,
    densification_strain: f64,
) -> Result<MemberResult, ContactError> {
    let sys = ContactSystem::new(&member.occupant, design, library)?;
    let st = solve_static(&sys)?;
    let rep = st.report(&sys, densification_strain);
    let res = LinearModel::new(&sys, &st).contact_resonance(
        band.f_min_hz,
        band.f_max_hz,
        band.f_step_hz,
    )?;
    let a = &member.anthropometry;
    Ok(MemberResult {
        label: member.label.clone(),
        sex: a.sex,
        body_mass_kg: a.body_mass_kg,
        hip_breadth_mm: a.hip_breadth_mm,
        seated_mass_kg: member.occupant.seated_mass_kg,
        weight_n: rep.weight_n,
        total_force_n: rep.total_force_n,
        sink_mm: rep.sink_mm,
        pmr: rep.pmr,
        cv: rep.cv,
        peak_force_n: rep.peak_n,
        peak_pressure_kpa: rep.pressures_kpa.iter().copied().fold(0.0, f64::max),
        contact_columns: rep.contact_columns,
        max_tissue_compression: rep.tissue_compression.iter().copied().fold(0.0, f64::max),
        resonance_hz: res.f_hz(),
        resonance_outside_band: res.band_edge().is_some(),
        peak_dynamic_force_n_per_ms2: res.peak(),
        flags: rep.flags.labels(),
    })
}

/// The largest value of one measure over the population and whose it is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Extreme {
    /// Member label.
    pub label: String,
    /// The value (in the unit of the field that holds it).
    pub value: f64,
}

/// The worst case of a design over a population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorstCase {
    /// Largest static PMR.
    pub pmr: Extreme,
    /// Largest static sink \[mm\].
    pub sink_mm: Extreme,
    /// Largest peak dynamic force [N per m/s²].
    pub peak_dynamic_force_n_per_ms2: Extreme,
    /// Highest contact resonance inside the band \[Hz\] (`None`: none inside).
    pub resonance_hz: Option<Extreme>,
    /// Lowest contact resonance inside the band \[Hz\] (`None`: none inside).
    pub lowest_resonance_hz: Option<Extreme>,
    /// Members whose resonance lies outside the band.
    pub resonance_outside_band: Vec<String>,
    /// Members with a raised static flag.
    pub flagged: Vec<String>,
}

fn extreme(
    results: &[MemberResult],
    value: impl Fn(&MemberResult) -> Option<f64>,
    largest: bool,
) -> Option<Extreme> {
    let mut best: Option<Extreme> = None;
    for r in results {
        if let Some(v) = value(r) {
            let better = best
                .as_ref()
                .is_none_or(|b| if largest { v > b.value } else { v < b.value });
            if better {
                best = Some(Extreme {
                    label: r.label.clone(),
                    value: v,
                });
            }
        }
    }
    best
}

impl WorstCase {
    /// The worst case of `results`; `None` for no results.
    pub fn of(results: &[MemberResult]) -> Option<WorstCase> {
        Some(WorstCase {
            pmr: extreme(results, |r| Some(r.pmr), true)?,
            sink_mm: extreme(results, |r| Some(r.sink_mm), true)?,
            peak_dynamic_force_n_per_ms2: extreme(
                results,
                |r| Some(r.peak_dynamic_force_n_per_ms2),
                true,
            )?,
            resonance_hz: extreme(results, |r| r.resonance_hz, true),
            lowest_resonance_hz: extreme(results, |r| r.resonance_hz, false),
            resonance_outside_band: results
                .iter()
                .filter(|r| r.resonance_outside_band)
                .map(|r| r.label.clone())
                .collect(),
            flagged: results
                .iter()
                .filter(|r| !r.flags.is_empty())
                .map(|r| r.label.clone())
                .collect(),
        })
    }
}

/// One design over a whole population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PopulationEvaluation {
    /// Design name.
    pub design: String,
    /// Population name.
    pub population: String,
    /// One result per member, in population order.
    pub members: Vec<MemberResult>,
    /// The worst case over the members.
    pub worst: WorstCase,
}

/// Why a population could not be evaluated.
#[derive(Debug, thiserror::Error)]
pub enum PopulationError {
    /// The population has no member.
    #[error("the population has no member")]
    Empty,
    /// The contact model failed for one member.
    #[error("member '{label}': {source}")]
    Member {
        /// The member's label.
        label: String,
        /// What failed.
        #[source]
        source: ContactError,
    },
}

/// Evaluates `design` for every member of `population` (see [`evaluate_member`]).
/// An error names the member.
pub fn evaluate_population(
    population: &Population,
    design: &Design,
    library: &MaterialLibrary,
    band: Band,
    densification_strain: f64,
) -> Result<PopulationEvaluation, PopulationError> {
    let members = population
        .members
        .iter()
        .map(|m| {
            evaluate_member(m, design, library, band, densification_strain).map_err(|source| {
                PopulationError::Member {
                    label: m.label.clone(),
                    source,
                }
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let worst = WorstCase::of(&members).ok_or(PopulationError::Empty)?;
    Ok(PopulationEvaluation {
        design: design.name.clone(),
        population: population.name.clone(),
        members,
        worst,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(label: &str, pmr: f64, sink: f64, f: Option<f64>) -> MemberResult {
        MemberResult {
            label: label.into(),
            sex: None,
            body_mass_kg: 70.0,
            hip_breadth_mm: 370.0,
            seated_mass_kg: 52.5,
            weight_n: 1.0,
            total_force_n: 1.0,
            sink_mm: sink,
            pmr,
            cv: 0.1,
            peak_force_n: 1.0,
            peak_pressure_kpa: 1.0,
            contact_columns: 13,
            max_tissue_compression: 0.8,
            resonance_hz: f,
            resonance_outside_band: f.is_none(),
            peak_dynamic_force_n_per_ms2: pmr * 10.0,
            flags: if sink > 30.0 {
                vec!["tissue_bottoming_out:column6".into()]
            } else {
                vec![]
            },
        }
    }

    #[test]
    fn worst_case_picks_each_extreme() {
        let r = [
            result("a", 1.5, 20.0, Some(2.0)),
            result("b", 1.2, 35.0, Some(3.0)),
            result("c", 1.3, 10.0, None),
        ];
        let w = WorstCase::of(&r).unwrap();
        assert_eq!((w.pmr.label.as_str(), w.pmr.value), ("a", 1.5));
        assert_eq!((w.sink_mm.label.as_str(), w.sink_mm.value), ("b", 35.0));
        assert_eq!(w.peak_dynamic_force_n_per_ms2.label, "a");
        assert_eq!(w.resonance_hz.unwrap().label, "b");
        assert_eq!(w.lowest_resonance_hz.unwrap().label, "a");
        assert_eq!(w.resonance_outside_band, vec!["c"]);
        assert_eq!(w.flagged, vec!["b"]);
        assert!(WorstCase::of(&[]).is_none());
    }
}
