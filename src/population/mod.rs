//! Populations of occupants: people described by their anthropometry
//! (body mass, sitting hip breadth, optionally sex and stature), each turned
//! into an [`Occupant`] of the contact model by the scaling rules of
//! [`scaling`] (`docs/occupants.md`).
//!
//! - [`anthropometry`]: [`Sex`], [`Anthropometry`] and the reference occupant
//!   as anthropometry (seated-mass fraction 0.75, hip breadth 374 mm);
//! - [`scaling`]: [`scale_occupant`] (identity for the reference, bit for bit);
//! - [`survey`]: the measured people a population is drawn from;
//! - [`percentiles`]: percentile people (matched marginal percentiles);
//! - [`sampling`]: people resampled from a survey with a seeded RNG.
//!
//! This module is about the people only; a design evaluated for every member
//! is [`crate::population_eval`], the search for a population
//! [`crate::search::robust`].
//!
//! ```
//! use cushion::io::defaults::reference_occupant;
//! use cushion::population::{scale_occupant, Anthropometry, Sex};
//!
//! let reference = reference_occupant();
//! // The reference person (68.8 kg, 374 mm) reproduces the reference exactly.
//! assert_eq!(scale_occupant(&reference, &Anthropometry::reference()), reference);
//! // The 95th-percentile man of ANSUR II: 0.75 · 110.7 kg on the seat pan.
//! let man = Anthropometry { body_mass_kg: 110.7, hip_breadth_mm: 431.0, sex: Some(Sex::Male), stature_mm: None, buttock_popliteal_length_mm: None };
//! let o = scale_occupant(&reference, &man);
//! assert!((o.seated_mass_kg - 0.75 * 110.7).abs() < 1e-9);
//! assert_eq!(o.upper_body_fn_hz, 5.0); // K_Isb scales with the mass: f_n is kept
//! ```

pub mod anthropometry;
pub mod percentiles;
pub mod sampling;
pub mod scaling;
pub mod survey;

pub use anthropometry::{
    Anthropometry, Sex, REFERENCE_BUTTOCK_POPLITEAL_MM, REFERENCE_HIP_BREADTH_MM,
    REFERENCE_SEATED_MASS_KG, SEATED_MASS_FRACTION,
};
pub use scaling::{scale_occupant, scale_occupant_with, ScaleFactors, TissueRule};
pub use survey::Survey;

use crate::occupant::Occupant;
use serde::{Deserialize, Serialize};

/// One person of a population: a label, their measures and the occupant
/// scaled from them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Member {
    /// Unique label within the population (`male-p95`, `sample-0003-record-17`).
    pub label: String,
    /// The person's measures.
    pub anthropometry: Anthropometry,
    /// The occupant of the contact model, [`scale_occupant`] of the reference,
    /// named after the label.
    pub occupant: Occupant,
}

/// A named set of people to design a cushion for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Population {
    /// Name shown in reports.
    pub name: String,
    /// Where the people come from (data set, selection, seed).
    pub source: String,
    /// The people, in file order.
    pub members: Vec<Member>,
}

impl Population {
    /// A population of the people `people` (`(label, anthropometry)`), each
    /// occupant scaled from `reference` by [`scale_occupant`] and named after
    /// its label.
    pub fn from_anthropometry(
        name: impl Into<String>,
        source: impl Into<String>,
        reference: &Occupant,
        people: Vec<(String, Anthropometry)>,
    ) -> Population {
        let members = people
            .into_iter()
            .map(|(label, anthropometry)| {
                let mut occupant = scale_occupant(reference, &anthropometry);
                occupant.name = label.clone();
                Member {
                    label,
                    anthropometry,
                    occupant,
                }
            })
            .collect();
        Population {
            name: name.into(),
            source: source.into(),
            members,
        }
    }

    /// Number of members.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    /// Whether the population has no member.
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// The members' occupants, in order.
    pub fn occupants(&self) -> impl Iterator<Item = &Occupant> {
        self.members.iter().map(|m| &m.occupant)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn members_are_scaled_and_named() {
        let r = crate::io::defaults::reference_occupant();
        let big = Anthropometry {
            body_mass_kg: 100.0,
            hip_breadth_mm: 420.0,
            sex: Some(Sex::Male),
            stature_mm: None,
            buttock_popliteal_length_mm: None,
        };
        let p = Population::from_anthropometry(
            "p",
            "test",
            &r,
            vec![
                ("ref".into(), Anthropometry::reference()),
                ("big".into(), big),
            ],
        );
        assert_eq!(p.len(), 2);
        assert_eq!(
            p.members[0].occupant,
            Occupant {
                name: "ref".into(),
                ..r.clone()
            }
        );
        assert_eq!(p.members[1].occupant.name, "big");
        assert!((p.members[1].occupant.seated_mass_kg - 75.0).abs() < 1e-12);
    }
}
