//! Material catalogues: one file holding many materials, in TOML or CSV, and
//! the library loader that takes a folder or a file.
//!
//! TOML: an array of material tables, each as in a material file.
//!
//! ```toml
//! [[material]]
//! name = "FOAM-A"
//! density_kg_m3 = 45
//! viscosity_pa_s = 1800
//! source = "datasheet"
//! reference = "supplier sheet 2024-03"
//! [material.law]
//! kind = "analytic"
//! a_m_kpa = 20
//! e_kpa = 160
//! m = 2
//! b_kpa = 3
//! n = 2.5
//! ```
//!
//! CSV: one material per row; the columns `name, density_kg_m3,
//! viscosity_pa_s, law` are required, `description, source, reference` are
//! optional, and the law takes `a_m_kpa, e_kpa, m, b_kpa, n` (analytic) or
//! `strain, stress_kpa` as `;`-separated lists (tabulated). Cells a row's law
//! does not use are left empty.
//!
//! Every entry is checked as a material file is, and an error names the file,
//! the entry (`material[2] 'FOAM-B'`, or the CSV line) and the field.

use super::material_file::parse_material;
use super::{field_err, read_text, InputError};
use crate::materials::{Material, MaterialLibrary};
use std::path::Path;

/// Whether TOML `text` is a catalogue (a top-level `material` array) rather than one material.
pub fn is_toml_catalogue(text: &str) -> bool {
    toml::from_str::<toml::Table>(text)
        .map(|t| t.get("material").is_some_and(|m| m.is_array()))
        .unwrap_or(false)
}

/// Parses a TOML catalogue; `file` names it in errors.
pub fn parse_toml_catalogue(text: &str, file: &str) -> Result<Vec<Material>, InputError> {
    let table: toml::Table = super::parse_toml(text, file)?;
    for k in table.keys() {
        if k != "material" {
            return Err(field_err(
                file,
                k,
                "unknown top-level key in a catalogue (expected only [[material]] tables)",
            ));
        }
    }
    let arr = table
        .get("material")
        .and_then(|v| v.as_array())
        .ok_or_else(|| field_err(file, "material", "a catalogue needs [[material]] tables"))?;
    let mut out = Vec::new();
    for (i, entry) in arr.iter().enumerate() {
        let name = entry.get("name").and_then(|n| n.as_str()).unwrap_or("?");
        let label = format!("{file}: material[{}] '{name}'", i + 1);
        let tbl = entry
            .as_table()
            .ok_or_else(|| field_err(file, &format!("material[{}]", i + 1), "must be a table"))?;
        let text = toml::to_string(tbl).map_err(|e| InputError::Parse {
            file: label.clone(),
            reason: e.to_string(),
        })?;
        out.push(parse_material(&text, &label)?);
    }
    if out.is_empty() {
        return Err(field_err(
            file,
            "material",
            "the catalogue holds no material",
        ));
    }
    Ok(out)
}

const CSV_COLUMNS: [&str; 14] = [
    "name",
    "description",
    "source",
    "reference",
    "density_kg_m3",
    "viscosity_pa_s",
    "law",
    "a_m_kpa",
    "e_kpa",
    "m",
    "b_kpa",
    "n",
    "strain",
    "stress_kpa",
];

/// Parses a CSV catalogue (module docs); `file` names it in errors.
pub fn parse_csv_catalogue(text: &str, file: &str) -> Result<Vec<Material>, InputError> {
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = super::numeric_csv::csv_header(&mut rdr, file)?;
    for h in &header {
        if !CSV_COLUMNS.contains(&h.as_str()) {
            return Err(field_err(
                file,
                h,
                format!("unknown column (known: {})", CSV_COLUMNS.join(", ")),
            ));
        }
    }
    for req in ["name", "density_kg_m3", "viscosity_pa_s", "law"] {
        if !header.iter().any(|h| h == req) {
            return Err(field_err(file, req, "required column is missing"));
        }
    }
    let mut out = Vec::new();
    let mut lines = super::numeric_csv::LineCounter::new(text);
    for rec in rdr.records() {
        let rec = rec.map_err(|e| InputError::Parse {
            file: file.to_string(),
            reason: format!("malformed CSV: {e}"),
        })?;
        let line = lines.line_of(rec.position());
        let cell = |c: &str| {
            header
                .iter()
                .position(|h| h == c)
                .and_then(|j| rec.get(j))
                .unwrap_or("")
        };
        let name = cell("name");
        let label = format!("{file}: line {line} '{name}'");
        let number = |c: &str| -> Result<toml::Value, InputError> {
            let s = cell(c);
            s.parse::<f64>()
                .map(toml::Value::Float)
                .map_err(|_| field_err(&label, c, format!("'{s}' is not a number")))
        };
        let mut t = toml::Table::new();
        t.insert("name".into(), toml::Value::String(name.into()));
        for c in ["description", "source", "reference"] {
            if !cell(c).is_empty() {
                t.insert(c.into(), toml::Value::String(cell(c).into()));
            }
        }
        for c in ["density_kg_m3", "viscosity_pa_s"] {
            t.insert(c.into(), number(c)?);
        }
        let mut law = toml::Table::new();
        let kind = cell("law");
        law.insert("kind".into(), toml::Value::String(kind.into()));
        match kind {
            "analytic" => {
                for c in ["a_m_kpa", "e_kpa", "m", "b_kpa", "n"] {
                    law.insert(c.into(), number(c)?);
                }
            }
            "tabulated" => {
                for c in ["strain", "stress_kpa"] {
                    let mut v = Vec::new();
                    for (k, s) in cell(c)
                        .split(';')
                        .map(str::trim)
                        .filter(|s| !s.is_empty())
                        .enumerate()
                    {
                        let x: f64 = s.parse().map_err(|_| {
                            field_err(
                                &label,
                                &format!("{c}[{}]", k + 1),
                                format!("'{s}' is not a number"),
                            )
                        })?;
                        v.push(toml::Value::Float(x));
                    }
                    law.insert(c.into(), toml::Value::Array(v));
                }
            }
            other => {
                return Err(field_err(
                    &label,
                    "law",
                    format!("'{other}' is not a law kind (analytic or tabulated)"),
                ))
            }
        }
        t.insert("law".into(), toml::Value::Table(law));
        let text = toml::to_string(&t).map_err(|e| InputError::Parse {
            file: label.clone(),
            reason: e.to_string(),
        })?;
        out.push(parse_material(&text, &label)?);
    }
    if out.is_empty() {
        return Err(field_err(file, "name", "the catalogue holds no material"));
    }
    Ok(out)
}

/// The materials of one file: a CSV catalogue (`*.csv`), a TOML catalogue,
/// or a single material file.
pub fn load_file(path: &Path) -> Result<Vec<Material>, InputError> {
    let text = read_text(path)?;
    let file = path.display().to_string();
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
    {
        parse_csv_catalogue(&text, &file)
    } else if is_toml_catalogue(&text) {
        parse_toml_catalogue(&text, &file)
    } else {
        Ok(vec![parse_material(&text, &file)?])
    }
}

/// A library from `--materials PATH`: a folder of material files and
/// catalogues, or one catalogue or material file. A name defined twice is an error.
pub fn load_library(path: &Path) -> Result<MaterialLibrary, InputError> {
    if path.is_dir() {
        return load_library_dir(path);
    }
    let mut lib = MaterialLibrary::new();
    for m in load_file(path)? {
        insert_new(&mut lib, m, path)?;
    }
    Ok(lib)
}

/// Loads every `*.toml` (a material file or a TOML catalogue) and `*.csv`
/// (a CSV catalogue, [`super::catalogue`]) in `dir`, sorted by file name,
/// into a library. A material name defined twice is an error.
pub fn load_library_dir(dir: &Path) -> Result<MaterialLibrary, InputError> {
    let rd = std::fs::read_dir(dir).map_err(|e| InputError::Read {
        file: dir.display().to_string(),
        reason: e.to_string(),
    })?;
    let mut paths: Vec<_> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .map(|x| x == "toml" || x == "csv")
                .unwrap_or(false)
        })
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(InputError::Read {
            file: dir.display().to_string(),
            reason: "no *.toml material files or *.csv catalogues".into(),
        });
    }
    let mut lib = MaterialLibrary::new();
    for p in paths {
        for m in load_file(&p)? {
            insert_new(&mut lib, m, &p)?;
        }
    }
    Ok(lib)
}

/// Adds `m`, read from `file`, to `lib`; a name already in `lib` is an
/// error naming `file` and the field `name`.
pub fn insert_new(lib: &mut MaterialLibrary, m: Material, file: &Path) -> Result<(), InputError> {
    if lib.get(&m.name).is_some() {
        return Err(field_err(
            &file.display().to_string(),
            "name",
            format!("material '{}' is defined twice", m.name),
        ));
    }
    lib.insert(m);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::materials::Source;

    const TOML_CAT: &str = r#"
[[material]]
name = "A"
density_kg_m3 = 45
viscosity_pa_s = 1800
source = "datasheet"
reference = "sheet 1"
[material.law]
kind = "analytic"
a_m_kpa = 20
e_kpa = 160
m = 2
b_kpa = 3
n = 2.5

[[material]]
name = "B"
density_kg_m3 = 45
viscosity_pa_s = 1800
[material.law]
kind = "tabulated"
strain = [0.1, 0.5, 0.8]
stress_kpa = [5, 10, 40]
"#;

    #[test]
    fn toml_catalogue_reads_and_names_a_bad_entry() {
        assert!(is_toml_catalogue(TOML_CAT));
        let v = parse_toml_catalogue(TOML_CAT, "cat.toml").unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(v[0].source, Source::Datasheet);
        assert_eq!(v[1].source, Source::Representative);
        let bad = TOML_CAT.replace("e_kpa = 160", "e_kpa = -160");
        let e = parse_toml_catalogue(&bad, "cat.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("cat.toml")
                && e.contains("material[1] 'A'")
                && e.contains("law.e_kpa")
                && e.contains("-160"),
            "{e}"
        );
        let bad = TOML_CAT.replace("source = \"datasheet\"", "source = \"guess\"");
        let e = parse_toml_catalogue(&bad, "cat.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("material[1] 'A'") && e.contains("guess"), "{e}");
    }

    #[test]
    fn csv_catalogue_reads_and_names_a_bad_entry() {
        let csv = "name,source,reference,density_kg_m3,viscosity_pa_s,law,a_m_kpa,e_kpa,m,b_kpa,n,strain,stress_kpa\n\
                   A,measured,bench 3,45,1800,analytic,20,160,2,3,2.5,,\n\
                   B,,,45,1800,tabulated,,,,,,0.1;0.5;0.8,5;10;40\n";
        let v = parse_csv_catalogue(csv, "cat.csv").unwrap();
        assert_eq!(v.len(), 2);
        assert_eq!(
            (v[0].source, v[0].reference.as_str()),
            (Source::Measured, "bench 3")
        );
        assert!((v[1].law.stress(0.5) - 10e3).abs() < 1e-9);
        let e = parse_csv_catalogue(
            &csv.replace("45,1800,tabulated", "45,abc,tabulated"),
            "cat.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("cat.csv: line 3 'B'") && e.contains("viscosity_pa_s") && e.contains("abc"),
            "{e}"
        );
        let e = parse_csv_catalogue(&csv.replace("0.1;0.5;0.8", "0.1;0.5;0.4"), "cat.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 3 'B'") && e.contains("law.strain[3]"),
            "{e}"
        );
    }
}
