//! The measures of a person that the occupant scaling uses, and the
//! reference occupant of docs/model.md §2.1 expressed in them.
//!
//! The reference occupant's seated mass `m_s = 51.6 kg` (m1 + m2 of Table 1,
//! Z reference) is the mass the seat pan carries. Expressed as a body mass it
//! is `m_body = m_s / f_seat` with the seated-mass fraction
//! [`SEATED_MASS_FRACTION`] `f_seat = 0.75`, so the reference person weighs
//! 68.8 kg. Its sitting hip breadth is [`REFERENCE_HIP_BREADTH_MM`] (374 mm),
//! the median of the ANSUR II adults of that body mass. `docs/occupants.md`
//! gives the sources and the reasoning.

use serde::{Deserialize, Serialize};

/// Fraction of the body mass carried by the seat pan, `f_seat = m_s / m_body`
/// (sitting upright, feet supported, no backrest): about three quarters of the
/// body mass in seated-vibration studies (the feet and the floor carry the
/// rest). A stated round value; see `docs/occupants.md`.
pub const SEATED_MASS_FRACTION: f64 = 0.75;

/// Seated mass of the reference occupant `m_s` \[kg\] (docs/model.md §2.1: m1 + m2
/// of Table 1, Z reference).
pub const REFERENCE_SEATED_MASS_KG: f64 = 51.6;

/// Sitting hip breadth of the reference occupant \[mm\]: the median sitting hip
/// breadth of the ANSUR II adults (men and women) whose body mass lies within
/// ±2.5 kg of the reference body mass `51.6 / 0.75 = 68.8 kg` (729 people;
/// a test recomputes it from the shipped data).
pub const REFERENCE_HIP_BREADTH_MM: f64 = 374.0;

/// Buttock–popliteal length of the reference occupant \[mm\]: the median
/// buttock–popliteal length of the same 729 ANSUR II adults (a test
/// recomputes it from the shipped data). It is the fore-aft length `l` of
/// the reference body shape (docs/surface.md §3).
pub const REFERENCE_BUTTOCK_POPLITEAL_MM: f64 = 486.0;

/// Sex of a person (TOML and CSV: `male`, `female`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sex {
    /// Male.
    Male,
    /// Female.
    Female,
}

impl Sex {
    /// `male` or `female`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Sex::Male => "male",
            Sex::Female => "female",
        }
    }

    /// Parses `male` / `female` (any case).
    pub fn parse(s: &str) -> Option<Sex> {
        match s.trim().to_ascii_lowercase().as_str() {
            "male" => Some(Sex::Male),
            "female" => Some(Sex::Female),
            _ => None,
        }
    }
}

impl std::fmt::Display for Sex {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A person's measures: body mass and sitting hip breadth drive the
/// scaling of the strip occupant; the buttock–popliteal length, where known,
/// the fore-aft dimensions of an occupant surface (docs/surface.md §3); sex
/// and stature are carried along (for labels, filters and reports) and
/// change nothing in the scaled occupant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Anthropometry {
    /// Body mass `m_body` \[kg\] (ANSUR II `weightkg`/10).
    pub body_mass_kg: f64,
    /// Hip breadth, sitting \[mm\] (ANSUR II `hipbreadthsitting`): the widest
    /// lateral extent of the hips and thighs of the seated person.
    pub hip_breadth_mm: f64,
    /// Sex, where known.
    pub sex: Option<Sex>,
    /// Stature \[mm\], where known.
    pub stature_mm: Option<f64>,
    /// Buttock–popliteal length \[mm\] (ANSUR II `buttockpopliteallength`:
    /// seated, from the rearmost point of the buttocks to the back of the
    /// knee), where known; unknown keeps the fore-aft dimensions of a body
    /// shape.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub buttock_popliteal_length_mm: Option<f64>,
}

impl Anthropometry {
    /// The reference occupant of docs/model.md §2.1 as anthropometry: body mass
    /// `51.6 kg / 0.75 = 68.8 kg`, hip breadth 374 mm, buttock–popliteal
    /// length 486 mm, no sex, no stature. Scaling the reference occupant (or
    /// the reference body shape) to it reproduces it bit for bit.
    pub fn reference() -> Anthropometry {
        Anthropometry {
            body_mass_kg: REFERENCE_SEATED_MASS_KG / SEATED_MASS_FRACTION,
            hip_breadth_mm: REFERENCE_HIP_BREADTH_MM,
            sex: None,
            stature_mm: None,
            buttock_popliteal_length_mm: Some(REFERENCE_BUTTOCK_POPLITEAL_MM),
        }
    }

    /// The mass the seat pan carries, `m_s = f_seat · m_body` \[kg\].
    pub fn seated_mass_kg(&self) -> f64 {
        SEATED_MASS_FRACTION * self.body_mass_kg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_body_mass_is_seated_mass_over_fraction() {
        let r = Anthropometry::reference();
        assert!((r.body_mass_kg - 68.8).abs() < 1e-12);
        assert!((r.seated_mass_kg() - 51.6).abs() < 1e-12);
        assert_eq!(Sex::parse(" Female "), Some(Sex::Female));
        assert_eq!(Sex::parse("f"), None);
    }
}
