//! The condition sets of Table 1: one row per (condition id, axis) with its
//! masses \[kg\], stiffnesses \[N/m\] and damping coefficients \[N s/m\].

use super::model::{BodyModel, GroundLink, MovingMass};
use super::BodyError;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// A vibration axis: X fore-and-aft, Y side-to-side, Z vertical.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// Fore and aft.
    X,
    /// Side to side.
    Y,
    /// Vertical.
    Z,
}

impl Axis {
    /// All three axes in order X, Y, Z.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// Lower-case name, `x`, `y` or `z`.
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Axis {
    type Err = BodyError;
    fn from_str(s: &str) -> Result<Self, BodyError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "x" => Ok(Axis::X),
            "y" => Ok(Axis::Y),
            "z" => Ok(Axis::Z),
            _ => Err(super::invalid(
                "axis",
                format!("'{s}' is not an axis (expected x, y or z)"),
            )),
        }
    }
}

/// The effect a row of Table 1 belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Condition {
    /// Reference posture, no backrest, 1 m/s².
    Reference,
    /// With a backrest.
    Backrest,
    /// Stationary footrest at a height (ground term).
    Footrest,
    /// Feet hanging freely (m3 moves on `(K_f, C_f)`).
    FeetUnsupported,
    /// Vibration magnitude other than 1 m/s².
    Magnitude,
    /// Muscle tension / posture.
    MuscleTension,
    /// A user-defined set.
    Custom,
}

impl Condition {
    /// Kebab-case name, as in the data files.
    pub fn name(self) -> &'static str {
        match self {
            Condition::Reference => "reference",
            Condition::Backrest => "backrest",
            Condition::Footrest => "footrest",
            Condition::FeetUnsupported => "feet-unsupported",
            Condition::Magnitude => "magnitude",
            Condition::MuscleTension => "muscle-tension",
            Condition::Custom => "custom",
        }
    }
}

/// One row of Table 1: a condition id on one axis.
///
/// Model built from it ([`ConditionSet::model`]):
/// `M(s) = m2 + m1(K_b + sC_b)/(m1 s² + C_b s + K_b)` plus
/// `m3(K_f + sC_f)/(m3 s² + C_f s + K_f)` when `m3` is given, or the ground
/// term `(K_f + sC_f)/s²` when `K_f, C_f` are given without `m3` and are not
/// both zero (stationary footrest).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConditionSet {
    /// Condition id, e.g. `reference`, `footrest-8cm`.
    pub id: String,
    /// The axis of this row.
    pub axis: Axis,
    /// The effect it belongs to.
    pub condition: Condition,
    /// Table 1's "Parameter" column (e.g. `1 m/s²`, `8 cm`, `Erect`).
    pub setting: String,
    /// Upper-body mass m1 \[kg\].
    pub m1_kg: f64,
    /// Lower-body mass m2 \[kg\], rigid with the seat.
    pub m2_kg: f64,
    /// Feet mass m3 \[kg\], where it moves relative to the seat.
    pub m3_kg: Option<f64>,
    /// `K_b` \[N/m\].
    pub kb_n_per_m: f64,
    /// `C_b` \[N s/m\].
    pub cb_ns_per_m: f64,
    /// `K_f` \[N/m\].
    pub kf_n_per_m: Option<f64>,
    /// `C_f` \[N s/m\].
    pub cf_ns_per_m: Option<f64>,
    /// A warning about the row as printed (e.g. a suspicious value).
    pub flag: Option<String>,
}

impl ConditionSet {
    /// The apparent-mass model of this row (see the type's doc for the rule).
    pub fn model(&self) -> BodyModel {
        let mut moving = vec![MovingMass {
            mass_kg: self.m1_kg,
            stiffness_n_per_m: self.kb_n_per_m,
            damping_ns_per_m: self.cb_ns_per_m,
        }];
        let mut ground = None;
        let kf = self.kf_n_per_m.unwrap_or(0.0);
        let cf = self.cf_ns_per_m.unwrap_or(0.0);
        match self.m3_kg {
            Some(m3) => moving.push(MovingMass {
                mass_kg: m3,
                stiffness_n_per_m: kf,
                damping_ns_per_m: cf,
            }),
            None if kf > 0.0 || cf > 0.0 => {
                ground = Some(GroundLink {
                    stiffness_n_per_m: kf,
                    damping_ns_per_m: cf,
                })
            }
            None => {}
        }
        BodyModel {
            rigid_mass_kg: self.m2_kg,
            moving,
            ground,
        }
    }

    /// The static mass m1 + m2 (+ m3) \[kg\].
    pub fn static_mass_kg(&self) -> f64 {
        self.m1_kg + self.m2_kg + self.m3_kg.unwrap_or(0.0)
    }
}

/// A collection of condition sets, unique by (id, axis), in file order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConditionSets {
    sets: Vec<ConditionSet>,
}

impl ConditionSets {
    /// Wraps `sets`; of rows with the same (id, axis) the later one replaces
    /// the earlier one in its place.
    pub fn new(sets: Vec<ConditionSet>) -> Self {
        let mut out = ConditionSets::default();
        out.merge(ConditionSets { sets });
        out
    }

    /// The row for `id` on `axis`. `magnitude-1` is an alias of `reference`
    /// unless a set of that id exists.
    pub fn get(&self, id: &str, axis: Axis) -> Result<&ConditionSet, BodyError> {
        let id = if id == "magnitude-1" && !self.sets.iter().any(|s| s.id == id) {
            "reference"
        } else {
            id
        };
        if let Some(s) = self.sets.iter().find(|s| s.id == id && s.axis == axis) {
            return Ok(s);
        }
        let axes = self.axes(id);
        if axes.is_empty() {
            Err(BodyError::UnknownCondition {
                id: id.to_string(),
                known: self.ids().join(", "),
            })
        } else {
            Err(BodyError::AxisNotAvailable {
                id: id.to_string(),
                axis,
                available: axes.iter().map(|a| a.name()).collect::<Vec<_>>().join(", "),
            })
        }
    }

    /// The distinct ids, in order of first appearance.
    pub fn ids(&self) -> Vec<&str> {
        let mut ids: Vec<&str> = Vec::new();
        for s in &self.sets {
            if !ids.contains(&s.id.as_str()) {
                ids.push(&s.id);
            }
        }
        ids
    }

    /// The axes that `id` has, in order X, Y, Z.
    pub fn axes(&self, id: &str) -> Vec<Axis> {
        let mut a: Vec<Axis> = self
            .sets
            .iter()
            .filter(|s| s.id == id)
            .map(|s| s.axis)
            .collect();
        a.sort();
        a
    }

    /// Adds `other`'s rows: a row with the same (id, axis) replaces the
    /// existing one in place, new rows are appended.
    pub fn merge(&mut self, other: ConditionSets) {
        for s in other.sets {
            match self
                .sets
                .iter_mut()
                .find(|t| t.id == s.id && t.axis == s.axis)
            {
                Some(t) => *t = s,
                None => self.sets.push(s),
            }
        }
    }

    /// All rows in order.
    pub fn iter(&self) -> impl Iterator<Item = &ConditionSet> {
        self.sets.iter()
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.sets.len()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.sets.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::defaults::{conditions, reference_z};

    #[test]
    fn embedded_table_has_25_rows_with_the_issue_ids_and_axes() {
        let c = conditions();
        assert_eq!(c.len(), 25);
        let expect: [(&str, &[Axis]); 17] = [
            ("reference", &[Axis::X, Axis::Y, Axis::Z]),
            ("backrest", &[Axis::X, Axis::Y, Axis::Z]),
            ("feet-unsupported", &[Axis::Z]),
            ("footrest-0cm", &[Axis::Z]),
            ("footrest-4cm", &[Axis::Z]),
            ("footrest-8cm", &[Axis::Z]),
            ("footrest-12cm", &[Axis::Z]),
            ("footrest-16cm", &[Axis::Z]),
            ("footrest-20cm", &[Axis::Z]),
            ("magnitude-0.25", &[Axis::Z]),
            ("magnitude-0.5", &[Axis::X, Axis::Y, Axis::Z]),
            ("magnitude-2", &[Axis::X, Axis::Y, Axis::Z]),
            ("muscle-slouched", &[Axis::Z]),
            ("muscle-normal", &[Axis::Z]),
            ("muscle-slightly-erect", &[Axis::Z]),
            ("muscle-erect", &[Axis::Z]),
            ("muscle-very-erect", &[Axis::Z]),
        ];
        assert_eq!(c.ids().len(), expect.len());
        for (id, axes) in expect {
            assert_eq!(c.axes(id), axes.to_vec(), "{id}");
        }
    }

    #[test]
    fn rows_carry_table1_values() {
        let c = conditions();
        let x = c.get("reference", Axis::X).unwrap();
        assert_eq!(
            (x.m1_kg, x.m2_kg, x.m3_kg, x.kb_n_per_m, x.cb_ns_per_m),
            (22.8, 6.0, Some(22.8), 506.3, 51.3)
        );
        assert_eq!((x.kf_n_per_m, x.cf_ns_per_m), (Some(5625.6), Some(508.5)));
        let z = reference_z();
        assert_eq!(
            (z.m1_kg, z.m2_kg, z.kb_n_per_m, z.cb_ns_per_m),
            (45.6, 6.0, 45005.3, 1360.0)
        );
        assert_eq!(z.static_mass_kg(), 51.6);
        let n = c.get("muscle-normal", Axis::Z).unwrap();
        assert_eq!(n.kb_n_per_m, 45005.0);
        let fu = c.get("feet-unsupported", Axis::Z).unwrap();
        assert_eq!((fu.m3_kg, fu.cb_ns_per_m), (Some(11.5), 506.0));
        assert_eq!(c.get("magnitude-1", Axis::Z).unwrap().id, "reference");
    }

    #[test]
    fn the_two_suspicious_y_damping_values_are_kept_and_flagged() {
        let c = conditions();
        let a = c.get("magnitude-0.5", Axis::Y).unwrap();
        let b = c.get("magnitude-2", Axis::Y).unwrap();
        assert_eq!(a.cf_ns_per_m, Some(89886.0));
        assert_eq!(b.cf_ns_per_m, Some(13296.0));
        assert!(a.flag.as_deref().unwrap().contains("89886"));
        assert!(b.flag.as_deref().unwrap().contains("13296"));
        assert_eq!(c.iter().filter(|s| s.flag.is_some()).count(), 2);
    }

    #[test]
    fn model_structure_follows_the_footrest_rule() {
        let c = conditions();
        let fr = c.get("footrest-8cm", Axis::Z).unwrap().model();
        assert_eq!(fr.moving.len(), 1);
        assert_eq!(
            fr.ground,
            Some(GroundLink {
                stiffness_n_per_m: 752.0,
                damping_ns_per_m: 92.9
            })
        );
        assert_eq!(fr.static_mass_kg(), 51.6);
        let top = c.get("footrest-20cm", Axis::Z).unwrap().model();
        assert!(top.ground.is_none() && top.moving.len() == 1);
        let fu = c.get("feet-unsupported", Axis::Z).unwrap().model();
        assert!(fu.ground.is_none() && fu.moving.len() == 2);
        assert!((fu.static_mass_kg() - 63.1).abs() < 1e-12);
        let x = c.get("reference", Axis::X).unwrap().model();
        assert!(x.ground.is_none() && x.moving.len() == 2);
    }

    #[test]
    fn unknown_id_and_missing_axis_are_errors_naming_them() {
        let c = conditions();
        let e = c.get("nope", Axis::Z).unwrap_err().to_string();
        assert!(
            e.contains("unknown condition 'nope'") && e.contains("footrest-8cm"),
            "{e}"
        );
        let e = c.get("footrest-8cm", Axis::X).unwrap_err().to_string();
        assert!(e.contains("no x axis") && e.contains("available: z"), "{e}");
        assert!("w".parse::<Axis>().is_err());
        assert_eq!("Y".parse::<Axis>().unwrap(), Axis::Y);
    }
}
