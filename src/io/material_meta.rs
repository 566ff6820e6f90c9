//! Descriptive fields of material files, read tolerantly for reports and
//! cutting lists: provenance (`source`, `reference`) and an optional price
//! (`price_per_m3`, with an optional `currency`). Each is looked for at the
//! top level and in a `[provenance]` table; a missing or mistyped field is
//! simply absent (the material parser proper validates the file).

use crate::materials::MaterialLibrary;
use serde::Serialize;
use std::path::Path;

/// What a material file says about where it comes from and what it costs.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct MaterialMeta {
    /// Material name.
    pub name: String,
    /// Free description.
    pub description: Option<String>,
    /// Where the data come from (datasheet, measurement, docs/model.md…).
    pub source: Option<String>,
    /// Bibliographic reference or URL.
    pub reference: Option<String>,
    /// Price per cubic metre of foam, in `currency`.
    pub price_per_m3: Option<f64>,
    /// Currency of the price (e.g. `EUR`).
    pub currency: Option<String>,
    /// Density \[kg/m³\] as written in the file.
    pub density_kg_m3: Option<f64>,
}

fn text_field(v: &toml::Value, key: &str) -> Option<String> {
    let get = |t: &toml::Value| {
        t.get(key)
            .and_then(|x| x.as_str())
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
    };
    get(v).or_else(|| v.get("provenance").and_then(get))
}

fn number_field(v: &toml::Value, key: &str) -> Option<f64> {
    let get = |t: &toml::Value| {
        t.get(key)
            .and_then(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
            .filter(|x| x.is_finite())
    };
    get(v).or_else(|| v.get("provenance").and_then(get))
}

/// Reads the descriptive fields of one material file's text (`None`: not TOML or no `name`).
pub fn parse_material_meta(text: &str) -> Option<MaterialMeta> {
    let v: toml::Value = toml::from_str(text).ok()?;
    Some(MaterialMeta {
        name: v.get("name")?.as_str()?.to_string(),
        description: text_field(&v, "description"),
        source: text_field(&v, "source"),
        reference: text_field(&v, "reference"),
        price_per_m3: number_field(&v, "price_per_m3").filter(|p| *p >= 0.0),
        currency: text_field(&v, "currency"),
        density_kg_m3: number_field(&v, "density_kg_m3"),
    })
}

/// The descriptive fields of the embedded material files.
pub fn embedded_material_meta() -> Vec<MaterialMeta> {
    super::defaults::EMBEDDED_MATERIALS
        .iter()
        .filter_map(|(_, t)| parse_material_meta(t))
        .collect()
}

/// The descriptive fields of the `*.toml` files in `dir` (unreadable files are skipped).
pub fn material_meta_dir(dir: &Path) -> Vec<MaterialMeta> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
        .iter()
        .filter_map(|p| std::fs::read_to_string(p).ok())
        .filter_map(|t| parse_material_meta(&t))
        .collect()
}

/// One entry per material of `library`, from `meta` where a file matched its
/// name (else only the name).
pub fn meta_for_library(library: &MaterialLibrary, meta: &[MaterialMeta]) -> Vec<MaterialMeta> {
    library
        .materials()
        .iter()
        .map(|m| {
            meta.iter()
                .find(|x| x.name == m.name)
                .cloned()
                .unwrap_or_else(|| MaterialMeta {
                    name: m.name.clone(),
                    density_kg_m3: Some(m.density_kg_m3),
                    ..Default::default()
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_provenance_and_price_tolerantly() {
        let t = "name = \"X\"\nsource = \"datasheet\"\nprice_per_m3 = 120\n[provenance]\nreference = \"doi:1\"\n";
        let m = parse_material_meta(t).unwrap();
        assert_eq!(m.source.as_deref(), Some("datasheet"));
        assert_eq!(m.reference.as_deref(), Some("doi:1"));
        assert_eq!(m.price_per_m3, Some(120.0));
        let m =
            parse_material_meta("name = \"Y\"\nprice_per_m3 = \"cheap\"\nsource = 3\n").unwrap();
        assert_eq!((m.price_per_m3, m.source), (None, None));
        assert!(parse_material_meta("not toml [").is_none());
        assert_eq!(
            embedded_material_meta().len(),
            crate::io::defaults::EMBEDDED_MATERIALS.len()
        );
    }
}
