//! Whole-body vibration comfort of a design for every member of a
//! population ([`crate::comfort::assess`] per scaled occupant) and the worst
//! case: the largest SEAT, seat weighted r.m.s. and VDV, each with its member.

use super::contact::Extreme;
use crate::comfort::assess::{assess, ComfortInput, ComfortOptions};
use crate::comfort::ComfortError;
use crate::contact::statics::solve_static;
use crate::contact::ContactSystem;
use crate::cushion::Design;
use crate::materials::MaterialLibrary;
use crate::population::Population;
use crate::population::Sex;
use serde::{Deserialize, Serialize};

/// The comfort of one design for one member.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComfortMemberResult {
    /// Member label.
    pub label: String,
    /// Sex, where known.
    pub sex: Option<Sex>,
    /// Body mass \[kg\].
    pub body_mass_kg: f64,
    /// Sitting hip breadth \[mm\].
    pub hip_breadth_mm: f64,
    /// Seated mass of the scaled occupant \[kg\].
    pub seated_mass_kg: f64,
    /// SEAT, seat over floor weighted r.m.s. \[%\].
    pub seat_percent: f64,
    /// Weighted r.m.s. acceleration of the seat surface \[m/s²\].
    pub seat_weighted_rms_ms2: f64,
    /// Vibration dose value of the seat surface [m/s^1.75] (time-domain runs only).
    pub vdv_ms175: Option<f64>,
    /// Largest seat transmissibility `|H|` in the comfort band.
    pub transmissibility_peak: f64,
    /// Frequency of that peak \[Hz\].
    pub transmissibility_peak_hz: f64,
    /// Tissue bottoming out during a time-domain run (`None`: not a time-domain run).
    pub tissue_bottoming_out: Option<bool>,
}

/// The worst comfort over a population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComfortWorstCase {
    /// Largest SEAT \[%\].
    pub seat_percent: Extreme,
    /// Largest seat weighted r.m.s. \[m/s²\].
    pub seat_weighted_rms_ms2: Extreme,
    /// Largest VDV [m/s^1.75] (`None`: no time-domain run).
    pub vdv_ms175: Option<Extreme>,
    /// Members whose tissue bottomed out.
    pub tissue_bottoming_out: Vec<String>,
}

/// One design's comfort over a population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComfortEvaluation {
    /// Design name.
    pub design: String,
    /// Population name.
    pub population: String,
    /// Input (ISO 7096 class or file).
    pub input: String,
    /// One result per member.
    pub members: Vec<ComfortMemberResult>,
    /// The worst comfort over the members.
    pub worst: ComfortWorstCase,
}

fn largest(
    members: &[ComfortMemberResult],
    v: impl Fn(&ComfortMemberResult) -> Option<f64>,
) -> Option<Extreme> {
    members
        .iter()
        .filter_map(|m| {
            v(m).map(|x| Extreme {
                label: m.label.clone(),
                value: x,
            })
        })
        .fold(None, |best, e| match best {
            Some(b) if b.value >= e.value => Some(b),
            _ => Some(e),
        })
}

/// Assesses `design` under `input` for every member of `population`; an error
/// names the member (an empty population is an error too).
pub fn evaluate_comfort(
    population: &Population,
    design: &Design,
    library: &MaterialLibrary,
    input: &ComfortInput,
    input_label: &str,
    options: &ComfortOptions,
) -> Result<ComfortEvaluation, (String, ComfortError)> {
    let mut members = Vec::with_capacity(population.len());
    for m in &population.members {
        let err = |e: ComfortError| (m.label.clone(), e);
        let sys = ContactSystem::new(&m.occupant, design, library).map_err(|e| err(e.into()))?;
        let st = solve_static(&sys).map_err(|e| err(e.into()))?;
        let a = assess(&sys, &st, input, input_label, options).map_err(err)?;
        members.push(ComfortMemberResult {
            label: m.label.clone(),
            sex: m.anthropometry.sex,
            body_mass_kg: m.anthropometry.body_mass_kg,
            hip_breadth_mm: m.anthropometry.hip_breadth_mm,
            seated_mass_kg: m.occupant.seated_mass_kg,
            seat_percent: a.seat_percent,
            seat_weighted_rms_ms2: a.seat_weighted_rms_ms2,
            vdv_ms175: a.vdv_ms175,
            transmissibility_peak: a.transmissibility_peak,
            transmissibility_peak_hz: a.transmissibility_peak_hz,
            tissue_bottoming_out: a.tissue_bottoming_out,
        });
    }
    let empty = || {
        (
            String::new(),
            ComfortError::Contact(crate::contact::ContactError::Occupant(
                "the population has no member".into(),
            )),
        )
    };
    let worst = ComfortWorstCase {
        seat_percent: largest(&members, |m| Some(m.seat_percent)).ok_or_else(empty)?,
        seat_weighted_rms_ms2: largest(&members, |m| Some(m.seat_weighted_rms_ms2))
            .ok_or_else(empty)?,
        vdv_ms175: largest(&members, |m| m.vdv_ms175),
        tissue_bottoming_out: members
            .iter()
            .filter(|m| m.tissue_bottoming_out == Some(true))
            .map(|m| m.label.clone())
            .collect(),
    };
    Ok(ComfortEvaluation {
        design: design.name.clone(),
        population: population.name.clone(),
        input: input_label.to_string(),
        members,
        worst,
    })
}
