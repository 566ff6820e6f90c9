//! The cutting list of a design (`cutting-list.csv`): the foam blocks a
//! workshop cuts, per layer and per material zone.
//!
//! The model's cross-section (13 columns of pitch `p` per half, mirrored
//! about the centre line) is extruded over the cushion depth `D` (fore-aft,
//! [`CuttingSpec::cushion_depth_mm`], default [`DEFAULT_CUSHION_DEPTH_MM`]).
//! A zone is a run of adjacent columns of one material in one layer. The
//! zone that starts at the centre line is one block spanning both halves;
//! every other zone is a left and a right block, mirror images:
//!
//! ```text
//! block width  w = n_cols · p            (× 2 for the centre block)
//! block volume V = D · p · Σ_{i∈zone} t_i (× 2 for the centre block)
//! mass         m = ρ V,   cost = price_per_m3 · V
//! design volume  = 2 D p Σ_layers Σ_i t_{l,i}  = Σ_blocks count · V
//! ```
//!
//! `t_i` are the actual column thicknesses (the shaped rule applied).

use crate::cushion::Design;
use crate::io::material_meta::MaterialMeta;
use crate::materials::MaterialLibrary;
use crate::occupant::Occupant;
use serde::Serialize;

/// Default cushion depth (fore-aft) \[mm\]: a typical seat depth (an
/// explicit assumption; seat pans are about 400–450 mm deep).
pub const DEFAULT_CUSHION_DEPTH_MM: f64 = 400.0;

/// Settings of the buildable exports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CuttingSpec {
    /// Fore-aft depth of the cushion over which the cross-section is extruded \[mm\].
    pub cushion_depth_mm: f64,
}

impl Default for CuttingSpec {
    fn default() -> Self {
        CuttingSpec {
            cushion_depth_mm: DEFAULT_CUSHION_DEPTH_MM,
        }
    }
}

/// How a block is cut relative to the centre line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Mirroring {
    /// One block spanning the centre line (both halves).
    CentrePiece,
    /// A left and a right block, mirror images of each other.
    MirroredPair,
}

/// One row of the cutting list: the blocks of one zone of one layer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CutBlock {
    /// Layer, 1 = top.
    pub layer: usize,
    /// Zone within the layer, 1 at the centre line.
    pub zone: usize,
    /// Material name.
    pub material: String,
    /// First column (1-based, from the centre line).
    pub first_column: usize,
    /// Last column (1-based, from the centre line), inclusive.
    pub last_column: usize,
    /// Centre piece or mirrored pair.
    pub mirroring: Mirroring,
    /// Blocks to cut (1 centre piece or 2 mirrored halves).
    pub count: usize,
    /// Width of one block (lateral) \[mm\].
    pub block_width_mm: f64,
    /// Depth of one block (fore-aft) \[mm\].
    pub block_depth_mm: f64,
    /// Thinnest column of the zone \[mm\].
    pub thickness_min_mm: f64,
    /// Thickest column of the zone \[mm\].
    pub thickness_max_mm: f64,
    /// Thickness per column from the centre line outward \[mm\] (`;`-separated in the CSV).
    pub thickness_profile_mm: Vec<f64>,
    /// Volume of one block \[cm³\].
    pub block_volume_cm3: f64,
    /// Volume of all `count` blocks \[cm³\].
    pub total_volume_cm3: f64,
    /// Foam density \[kg/m³\].
    pub density_kg_m3: f64,
    /// Mass of all blocks \[kg\].
    pub total_mass_kg: f64,
    /// Price per m³ from the material file (None: not given).
    pub price_per_m3: Option<f64>,
    /// Currency of the price.
    pub currency: Option<String>,
    /// Cost of all blocks (None: no price).
    pub total_cost: Option<f64>,
}

/// Why a cutting list cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CuttingError {
    /// The design does not fit the occupant.
    #[error("design '{0}': {1}")]
    Design(String, String),
    /// A material is not in the library.
    #[error("design '{design}': material '{material}' is not in the library")]
    UnknownMaterial {
        /// Design name.
        design: String,
        /// Material name.
        material: String,
    },
    /// The cushion depth is not a positive finite number \[mm\].
    #[error("cushion_depth_mm: {0} must be a positive finite number")]
    Depth(f64),
}

/// The blocks of `design` (see the module docs). `meta` gives prices where
/// the material files have them.
pub fn cutting_list(
    design: &Design,
    occupant: &Occupant,
    library: &MaterialLibrary,
    meta: &[MaterialMeta],
    spec: &CuttingSpec,
) -> Result<Vec<CutBlock>, CuttingError> {
    let depth = spec.cushion_depth_mm;
    if !(depth.is_finite() && depth > 0.0) {
        return Err(CuttingError::Depth(depth));
    }
    design
        .check(occupant)
        .map_err(|e| CuttingError::Design(design.name.clone(), e.to_string()))?;
    let pitch_mm = occupant.column_pitch_m * 1e3;
    let th = design.thicknesses_m(occupant);
    let n = occupant.n_columns();
    let mut out = Vec::new();
    for (l, layer) in design.layers.iter().enumerate() {
        let mut start = 0;
        let mut zone = 0;
        for i in 1..=n {
            if i < n && layer.materials[i] == layer.materials[start] {
                continue;
            }
            zone += 1;
            let name = &layer.materials[start];
            let mat = library
                .get(name)
                .ok_or_else(|| CuttingError::UnknownMaterial {
                    design: design.name.clone(),
                    material: name.clone(),
                })?;
            let profile: Vec<f64> = (start..i).map(|k| (th[l][k] * 1e9).round() / 1e6).collect();
            let centre = start == 0;
            let halves = if centre { 2.0 } else { 1.0 };
            let block_volume_cm3 = halves * depth * pitch_mm * profile.iter().sum::<f64>() / 1e3;
            let count = if centre { 1 } else { 2 };
            let total_volume_cm3 = block_volume_cm3 * count as f64;
            let m = meta.iter().find(|m| &m.name == name);
            let price = m.and_then(|m| m.price_per_m3);
            out.push(CutBlock {
                layer: l + 1,
                zone,
                material: name.clone(),
                first_column: start + 1,
                last_column: i,
                mirroring: if centre {
                    Mirroring::CentrePiece
                } else {
                    Mirroring::MirroredPair
                },
                count,
                block_width_mm: halves * (i - start) as f64 * pitch_mm,
                block_depth_mm: depth,
                thickness_min_mm: profile.iter().cloned().fold(f64::INFINITY, f64::min),
                thickness_max_mm: profile.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
                thickness_profile_mm: profile,
                block_volume_cm3,
                total_volume_cm3,
                density_kg_m3: mat.density_kg_m3,
                total_mass_kg: mat.density_kg_m3 * total_volume_cm3 * 1e-6,
                price_per_m3: price,
                currency: m.and_then(|m| m.currency.clone()),
                total_cost: price.map(|p| p * total_volume_cm3 * 1e-6),
            });
            start = i;
        }
    }
    Ok(out)
}

/// Total foam volume of `design` extruded over `depth_mm` \[cm³\]:
/// `2 D p Σ_l Σ_i t_{l,i}`.
pub fn design_volume_cm3(design: &Design, occupant: &Occupant, depth_mm: f64) -> f64 {
    let pitch_mm = occupant.column_pitch_m * 1e3;
    let sum_mm: f64 = design
        .thicknesses_m(occupant)
        .iter()
        .flatten()
        .map(|t| t * 1e3)
        .sum();
    2.0 * depth_mm * pitch_mm * sum_mm / 1e3
}

/// The cutting list as CSV text (units in the column names), with a last
/// `total` row summing volume, mass and (where every block has a price) cost.
pub fn cutting_list_csv(design: &str, blocks: &[CutBlock]) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "design",
        "layer",
        "zone",
        "material",
        "columns",
        "mirroring",
        "count",
        "block_width_mm",
        "block_depth_mm",
        "thickness_min_mm",
        "thickness_max_mm",
        "thickness_profile_mm",
        "block_volume_cm3",
        "total_volume_cm3",
        "density_kg_m3",
        "total_mass_kg",
        "price_per_m3",
        "currency",
        "total_cost",
    ])?;
    let f = |v: f64| format!("{v:.3}");
    for b in blocks {
        let profile: Vec<String> = b
            .thickness_profile_mm
            .iter()
            .map(|&t| super::csv_text::decimal_mm(t))
            .collect();
        w.write_record([
            design.to_string(),
            b.layer.to_string(),
            b.zone.to_string(),
            b.material.clone(),
            format!("{}-{}", b.first_column, b.last_column),
            match b.mirroring {
                Mirroring::CentrePiece => "centre_piece".into(),
                Mirroring::MirroredPair => "mirrored_pair".into(),
            },
            b.count.to_string(),
            f(b.block_width_mm),
            f(b.block_depth_mm),
            f(b.thickness_min_mm),
            f(b.thickness_max_mm),
            profile.join(";"),
            f(b.block_volume_cm3),
            f(b.total_volume_cm3),
            f(b.density_kg_m3),
            format!("{:.4}", b.total_mass_kg),
            b.price_per_m3.map(f).unwrap_or_default(),
            b.currency.clone().unwrap_or_default(),
            b.total_cost.map(|c| format!("{c:.2}")).unwrap_or_default(),
        ])?;
    }
    let vol: f64 = blocks.iter().map(|b| b.total_volume_cm3).sum();
    let mass: f64 = blocks.iter().map(|b| b.total_mass_kg).sum();
    let cost: Option<f64> = blocks.iter().map(|b| b.total_cost).sum();
    let count: usize = blocks.iter().map(|b| b.count).sum();
    let mut total = vec![design.to_string(), "total".into()];
    total.extend(std::iter::repeat_n(String::new(), 4));
    total.push(count.to_string());
    total.extend(std::iter::repeat_n(String::new(), 6));
    total.push(f(vol));
    total.push(String::new());
    total.push(format!("{mass:.4}"));
    total.extend([String::new(), String::new()]);
    total.push(cost.map(|c| format!("{c:.2}")).unwrap_or_default());
    w.write_record(&total)?;
    super::csv_text::writer_text(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::defaults::reference_design;
    use crate::io::material_meta::embedded_material_meta;

    #[test]
    fn shaped_3mat_zones_and_volume_by_hand() {
        let o = crate::io::defaults::reference_occupant();
        let lib = crate::io::defaults::embedded_library();
        let d = reference_design("shaped-3mat").unwrap();
        let spec = CuttingSpec::default();
        let b = cutting_list(&d, &o, &lib, &embedded_material_meta(), &spec).unwrap();
        // Top layer: MAT1 c1-4 (centre piece), MAT2 c5-8, MAT1 c9-13; bottom: MAT3 c1-13.
        let zones: Vec<(usize, &str, usize, usize, usize)> = b
            .iter()
            .map(|b| {
                (
                    b.layer,
                    b.material.as_str(),
                    b.first_column,
                    b.last_column,
                    b.count,
                )
            })
            .collect();
        assert_eq!(
            zones,
            [
                (1, "MAT1", 1, 4, 1),
                (1, "MAT2", 5, 8, 2),
                (1, "MAT1", 9, 13, 2),
                (2, "MAT3", 1, 13, 1)
            ]
        );
        // Centre block of the top layer: 2 × 4 × 12 mm wide; thicknesses 40 + D_i⁰ (docs/model.md §2.1: 14, 10, 6, 3 mm).
        assert_eq!(b[0].block_width_mm, 96.0);
        assert_eq!(b[0].thickness_profile_mm, vec![54.0, 50.0, 46.0, 43.0]);
        let v0 = 2.0 * 400.0 * 12.0 * (54.0 + 50.0 + 46.0 + 43.0) / 1e3;
        assert!((b[0].block_volume_cm3 - v0).abs() < 1e-9);
        // Sum over blocks = design volume; by hand: top Σ(40 + D_i⁰) = 520 + 96.5, bottom 520 mm.
        let by_hand = 2.0 * 400.0 * 12.0 * (520.0 + 96.5 + 520.0) / 1e3;
        let sum: f64 = b.iter().map(|b| b.total_volume_cm3).sum();
        assert!((sum - by_hand).abs() < 1e-6, "{sum} vs {by_hand}");
        assert!((design_volume_cm3(&d, &o, 400.0) - by_hand).abs() < 1e-6);
        // MAT foams are 50 kg/m³.
        let mass: f64 = b.iter().map(|b| b.total_mass_kg).sum();
        assert!((mass - 50.0 * by_hand * 1e-6).abs() < 1e-9);
        let csv = cutting_list_csv(&d.name, &b).unwrap();
        assert_eq!(csv.lines().count(), 6);
        assert!(csv.lines().nth(1).unwrap().contains("54;50;46;43"));
        assert!(cutting_list(
            &d,
            &o,
            &lib,
            &[],
            &CuttingSpec {
                cushion_depth_mm: -1.0
            }
        )
        .is_err());
        assert!(
            cutting_list(&reference_design("stiff").unwrap(), &o, &lib, &[], &spec)
                .unwrap()
                .is_empty()
        );
    }
}
