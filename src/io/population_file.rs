//! Population files (TOML): a name, a source and one `[[member]]` table per
//! person with their anthropometry. The occupants are built when the file is
//! loaded, by [`crate::population::scale_occupant`] of a reference occupant;
//! the file itself holds no occupant parameters.
//!
//! ```toml
//! name = "ansur2-percentiles"
//! source = "ANSUR II (2012), designs/occupants/ansur2-seated.csv"
//!
//! [[member]]
//! label = "male-p95"
//! sex = "male"              # optional: male | female
//! body_mass_kg = 110.7
//! hip_breadth_mm = 431      # hip breadth, sitting
//! stature_mm = 1891         # optional
//! buttock_popliteal_length_mm = 536   # optional: scales an occupant surface fore and aft
//! ```
//!
//! Every number is checked against its range ([`BODY_MASS_KG`],
//! [`HIP_BREADTH_MM`], [`STATURE_MM`], [`BUTTOCK_POPLITEAL_MM`]); an error names the file, the field
//! path (`member[3].body_mass_kg`, 1-based), the value and the reason.

use super::range::{check_count, Range};
use super::{field_err, parse_toml, read_text, InputError};
use crate::occupant::Occupant;
use crate::population::{Anthropometry, Population, Sex};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::path::Path;

/// Body mass of a member \[kg\].
pub const BODY_MASS_KG: Range = Range::closed(
    30.0,
    250.0,
    "kg",
    "from a small adult to the heaviest seat occupants (ANSUR II: 35.8–144.2 kg); the scaled seated mass 0.75·m stays within the occupant's 20–250 kg",
    "body mass in kg, not the seated mass",
);
/// Sitting hip breadth of a member \[mm\].
pub const HIP_BREADTH_MM: Range = Range::closed(
    200.0,
    700.0,
    "mm",
    "the seated hips of adults span 280–541 mm in ANSUR II; outside 200–700 mm the lateral scale factor moves the pelvis section off the 13-column strip",
    "hip breadth, sitting, in mm: 380 means 38 cm",
);
/// Stature of a member \[mm\].
pub const STATURE_MM: Range = Range::closed(
    1000.0,
    2500.0,
    "mm",
    "adult statures lie within 1.0–2.5 m (ANSUR II: 1409–1993 mm)",
    "stature in mm: 1750 means 1.75 m",
);
/// Buttock–popliteal length of a member \[mm\].
pub const BUTTOCK_POPLITEAL_MM: Range = Range::closed(
    300.0,
    700.0,
    "mm",
    "adult buttock–popliteal lengths span 367–605 mm in ANSUR II; outside 300–700 mm the body's fore-aft length leaves the seat pans modelled",
    "buttock–popliteal length in mm: 490 means 49 cm",
);
/// Fewest and most members of a population.
pub const MEMBERS: (usize, usize) = (1, 10_000);

/// Every range of a population file: `(field, range)`, as `docs/occupants.md` lists them.
pub const TABLE: &[(&str, Range)] = &[
    ("member[k].body_mass_kg", BODY_MASS_KG),
    ("member[k].hip_breadth_mm", HIP_BREADTH_MM),
    ("member[k].stature_mm", STATURE_MM),
    (
        "member[k].buttock_popliteal_length_mm",
        BUTTOCK_POPLITEAL_MM,
    ),
];

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    name: String,
    #[serde(default)]
    source: String,
    member: Vec<RawMember>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMember {
    label: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sex: Option<Sex>,
    body_mass_kg: f64,
    hip_breadth_mm: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    stature_mm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    buttock_popliteal_length_mm: Option<f64>,
}

/// Checks one person's measures; `prefix` is the field path of the member
/// (`member[3]`) or of a CSV row (`line 12`), `fields` the names of the
/// mass, breadth, stature and buttock–popliteal length fields there.
pub fn check_anthropometry(
    file: &str,
    prefix: &str,
    fields: [&str; 4],
    a: &Anthropometry,
) -> Result<(), InputError> {
    let path = |f: &str| {
        if prefix.is_empty() {
            f.to_string()
        } else {
            format!("{prefix}.{f}")
        }
    };
    BODY_MASS_KG.check(file, &path(fields[0]), a.body_mass_kg)?;
    HIP_BREADTH_MM.check(file, &path(fields[1]), a.hip_breadth_mm)?;
    if let Some(s) = a.stature_mm {
        STATURE_MM.check(file, &path(fields[2]), s)?;
    }
    if let Some(l) = a.buttock_popliteal_length_mm {
        BUTTOCK_POPLITEAL_MM.check(file, &path(fields[3]), l)?;
    }
    Ok(())
}

/// Parses a population from TOML text; `file` names it in errors. Every
/// member's occupant is [`crate::population::scale_occupant`] of `reference`.
pub fn parse_population(
    text: &str,
    file: &str,
    reference: &Occupant,
) -> Result<Population, InputError> {
    let raw: RawFile = parse_toml(text, file)?;
    if raw.name.trim().is_empty() {
        return Err(field_err(file, "name", "must not be empty"));
    }
    check_count(
        file,
        "member",
        raw.member.len(),
        MEMBERS.0,
        MEMBERS.1,
        "members",
    )?;
    let mut seen = HashSet::new();
    let mut people = Vec::with_capacity(raw.member.len());
    for (k, m) in raw.member.into_iter().enumerate() {
        let prefix = format!("member[{}]", k + 1);
        if m.label.trim().is_empty() {
            return Err(field_err(
                file,
                &format!("{prefix}.label"),
                "must not be empty",
            ));
        }
        if !seen.insert(m.label.clone()) {
            return Err(field_err(
                file,
                &format!("{prefix}.label"),
                format!(
                    "'{}' is used by an earlier member; labels must be unique",
                    m.label
                ),
            ));
        }
        let a = Anthropometry {
            body_mass_kg: m.body_mass_kg,
            hip_breadth_mm: m.hip_breadth_mm,
            sex: m.sex,
            stature_mm: m.stature_mm,
            buttock_popliteal_length_mm: m.buttock_popliteal_length_mm,
        };
        check_anthropometry(
            file,
            &prefix,
            [
                "body_mass_kg",
                "hip_breadth_mm",
                "stature_mm",
                "buttock_popliteal_length_mm",
            ],
            &a,
        )?;
        people.push((m.label, a));
    }
    Ok(Population::from_anthropometry(
        raw.name, raw.source, reference, people,
    ))
}

/// Loads a population file (see [`parse_population`]).
pub fn load_population(path: &Path, reference: &Occupant) -> Result<Population, InputError> {
    parse_population(&read_text(path)?, &path.display().to_string(), reference)
}

/// The shipped population `designs/occupants/ansur2-percentiles.toml`
/// (5th, 50th and 95th percentile men and women of ANSUR II), embedded.
pub const PERCENTILES_TOML: &str = include_str!("../../designs/occupants/ansur2-percentiles.toml");

/// The word that names [`PERCENTILES_TOML`] where a population file is asked for.
pub const PERCENTILES: &str = "percentiles";

/// Loads the population file `path`, or the embedded ANSUR II percentiles
/// when `path` is named `percentiles` and no such file exists.
pub fn load_population_or_percentiles(
    path: &Path,
    reference: &Occupant,
) -> Result<Population, InputError> {
    if path.file_name().is_some_and(|n| n == PERCENTILES) && !path.exists() {
        return parse_population(
            PERCENTILES_TOML,
            "designs/occupants/ansur2-percentiles.toml (embedded)",
            reference,
        );
    }
    load_population(path, reference)
}

/// The population file of `p`: its name, source and members' anthropometry
/// (the occupants are rebuilt from them on loading). Numbers are written in
/// their shortest exact form, so the text parses back to `p`.
pub fn population_to_toml(p: &Population) -> String {
    let raw = RawFile {
        name: p.name.clone(),
        source: p.source.clone(),
        member: p
            .members
            .iter()
            .map(|m| RawMember {
                label: m.label.clone(),
                sex: m.anthropometry.sex,
                body_mass_kg: m.anthropometry.body_mass_kg,
                hip_breadth_mm: m.anthropometry.hip_breadth_mm,
                stature_mm: m.anthropometry.stature_mm,
                buttock_popliteal_length_mm: m.anthropometry.buttock_popliteal_length_mm,
            })
            .collect(),
    };
    let body = toml::to_string(&raw).expect("a population serialises to TOML");
    format!(
        "# A population of occupants (cushion population file). Each member's occupant is\n\
         # scaled from the reference occupant by its body mass and sitting hip breadth\n\
         # (docs/occupants.md), an occupant surface also by its buttock-popliteal length\n\
         # (docs/surface.md §3). Masses in kg, lengths in mm.\n\n{body}"
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::defaults::reference_occupant;

    const TEXT: &str = "name = \"t\"\nsource = \"test\"\n\n[[member]]\nlabel = \"a\"\nsex = \"female\"\nbody_mass_kg = 51.3\nhip_breadth_mm = 348\n\n[[member]]\nlabel = \"b\"\nbody_mass_kg = 110.7\nhip_breadth_mm = 431\nstature_mm = 1891\n";

    #[test]
    fn parses_and_round_trips() {
        let r = reference_occupant();
        let p = parse_population(TEXT, "p.toml", &r).unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p.members[0].anthropometry.sex, Some(Sex::Female));
        assert_eq!(p.members[1].anthropometry.stature_mm, Some(1891.0));
        assert_eq!(
            parse_population(&population_to_toml(&p), "q.toml", &r).unwrap(),
            p
        );
    }

    #[test]
    fn bad_values_name_file_field_value_and_reason() {
        let r = reference_occupant();
        for (from, to, parts) in [
            (
                "body_mass_kg = 110.7",
                "body_mass_kg = 1107",
                &[
                    "p.toml: ",
                    "'member[2].body_mass_kg'",
                    "value 1107",
                    "30 ≤ x ≤ 250 kg",
                ][..],
            ),
            (
                "hip_breadth_mm = 348",
                "hip_breadth_mm = 3.48",
                &[
                    "'member[1].hip_breadth_mm'",
                    "value 3.48",
                    "200 ≤ x ≤ 700 mm",
                ],
            ),
            (
                "stature_mm = 1891",
                "stature_mm = 1.891",
                &["'member[2].stature_mm'", "value 1.891"],
            ),
            (
                "sex = \"female\"",
                "sex = \"F\"",
                &["member[1].sex", "unknown variant"],
            ),
            (
                "label = \"b\"",
                "label = \"a\"",
                &["'member[2].label'", "unique"],
            ),
            ("name = \"t\"", "name = \" \"", &["'name'", "empty"]),
            (
                "hip_breadth_mm = 431",
                "hip_breadth_mm = 431\nwidth_mm = 3",
                &["width_mm"],
            ),
        ] {
            let e = parse_population(&TEXT.replacen(from, to, 1), "p.toml", &r)
                .unwrap_err()
                .to_string();
            for p in parts {
                assert!(e.contains(p), "{p}: {e}");
            }
        }
        let e = parse_population("name = \"t\"\nmember = []\n", "p.toml", &r)
            .unwrap_err()
            .to_string();
        assert!(e.contains("'member'") && e.contains("0 members"), "{e}");
    }

    #[test]
    fn docs_list_every_range() {
        let doc = include_str!("../../docs/occupants.md");
        for (field, r) in TABLE {
            let row = doc.lines().find(|l| {
                l.starts_with('|') && l.contains(&format!("`{field}`")) && l.contains(&r.describe())
            });
            assert!(
                row.is_some(),
                "docs/occupants.md has no row for `{field}` with `{}`",
                r.describe()
            );
        }
    }
}
