//! The design data type and its geometric rules.

use crate::occupant::Occupant;
use serde::{Deserialize, Serialize};

/// How the top surface is formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash)]
#[serde(rename_all = "lowercase")]
pub enum Geometry {
    /// Thicknesses as given.
    Flat,
    /// The top layer's thickness is increased by the occupant's unloaded
    /// clearance `D_i⁰`, so that the top surface follows the tissue contour.
    Shaped,
}

impl Geometry {
    /// `"flat"` or `"shaped"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Geometry::Flat => "flat",
            Geometry::Shaped => "shaped",
        }
    }
}

/// One layer: a material name and a base thickness per column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LayerSpec {
    /// Library material name per column, from the centre line outward.
    pub materials: Vec<String>,
    /// Base thickness per column \[m\] (before the shaped rule is applied).
    pub thickness_m: Vec<f64>,
}

/// A cushion design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Design name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Top-surface rule.
    pub geometry: Geometry,
    /// Layers, top first (0 = stiff seat, 1 or 2).
    pub layers: Vec<LayerSpec>,
}

/// Why a design does not fit an occupant.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignProblem {
    /// More than two layers.
    #[error("a design has at most 2 layers, this one has {0}")]
    TooManyLayers(usize),
    /// Wrong column count.
    #[error("layer {layer} has {got} columns; the occupant has {want}")]
    ColumnCount {
        /// Layer index (1 = top).
        layer: usize,
        /// Columns in the layer.
        got: usize,
        /// Columns of the occupant.
        want: usize,
    },
    /// A thickness that is not positive and finite.
    #[error("layer {layer}, column {column}: thickness {value_mm} mm must be positive and finite")]
    BadThickness {
        /// Layer index (1 = top).
        layer: usize,
        /// Column (1-based).
        column: usize,
        /// The value \[mm\].
        value_mm: f64,
    },
}

impl Design {
    /// The stiff seat: no cushion.
    pub fn stiff() -> Design {
        Design {
            name: "stiff".into(),
            description: "stiff seat plate, no cushion".into(),
            geometry: Geometry::Flat,
            layers: vec![],
        }
    }

    /// A design with uniform materials per layer and uniform base thickness.
    pub fn uniform(
        name: &str,
        geometry: Geometry,
        layers: &[(&str, f64)],
        n_columns: usize,
    ) -> Design {
        Design {
            name: name.into(),
            description: String::new(),
            geometry,
            layers: layers
                .iter()
                .map(|(m, t)| LayerSpec {
                    materials: vec![m.to_string(); n_columns],
                    thickness_m: vec![*t; n_columns],
                })
                .collect(),
        }
    }

    /// Checks layer count, column counts and thicknesses against an occupant.
    pub fn check(&self, occupant: &Occupant) -> Result<(), DesignProblem> {
        if self.layers.len() > 2 {
            return Err(DesignProblem::TooManyLayers(self.layers.len()));
        }
        let n = occupant.n_columns();
        for (l, layer) in self.layers.iter().enumerate() {
            for len in [layer.materials.len(), layer.thickness_m.len()] {
                if len != n {
                    return Err(DesignProblem::ColumnCount {
                        layer: l + 1,
                        got: len,
                        want: n,
                    });
                }
            }
            for (i, &t) in layer.thickness_m.iter().enumerate() {
                if !(t.is_finite() && t > 0.0) {
                    return Err(DesignProblem::BadThickness {
                        layer: l + 1,
                        column: i + 1,
                        value_mm: t * 1e3,
                    });
                }
            }
        }
        Ok(())
    }

    /// Actual per-column thicknesses `TC_l,i` \[m\] per layer (top first),
    /// with the shaped rule applied to the top layer.
    pub fn thicknesses_m(&self, occupant: &Occupant) -> Vec<Vec<f64>> {
        self.layers
            .iter()
            .enumerate()
            .map(|(l, layer)| {
                layer
                    .thickness_m
                    .iter()
                    .enumerate()
                    .map(|(i, &t)| {
                        if l == 0 && self.geometry == Geometry::Shaped {
                            t + occupant.columns[i].clearance_m
                        } else {
                            t
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// Effective clearances `D_i` \[m\] between unloaded tissue and the cushion top
    /// (see the module docs).
    pub fn clearances_m(&self, occupant: &Occupant) -> Vec<f64> {
        let th = self.thicknesses_m(occupant);
        let n = occupant.n_columns();
        let height: Vec<f64> = (0..n).map(|i| th.iter().map(|l| l[i]).sum()).collect();
        let lift = (0..n)
            .map(|i| height[i] - occupant.columns[i].clearance_m)
            .fold(f64::NEG_INFINITY, f64::max);
        (0..n)
            .map(|i| (occupant.columns[i].clearance_m - height[i] + lift).max(0.0))
            .collect()
    }

    /// Total unloaded height per column \[m\].
    pub fn heights_m(&self, occupant: &Occupant) -> Vec<f64> {
        let th = self.thicknesses_m(occupant);
        (0..occupant.n_columns())
            .map(|i| th.iter().map(|l| l[i]).sum())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_keeps_clearance_shaped_zeroes_it() {
        let o = crate::io::defaults::reference_occupant();
        let flat = Design::uniform("f", Geometry::Flat, &[("MAT3", 0.04), ("MAT3", 0.04)], 13);
        let shaped = Design::uniform("s", Geometry::Shaped, &[("MAT3", 0.04), ("MAT3", 0.04)], 13);
        let df = flat.clearances_m(&o);
        let ds = shaped.clearances_m(&o);
        for i in 0..13 {
            assert!((df[i] - o.columns[i].clearance_m).abs() < 1e-15);
            assert!(ds[i].abs() < 1e-15);
        }
        let th = shaped.thicknesses_m(&o);
        assert!((th[0][0] - 0.054).abs() < 1e-15);
        assert!((th[1][0] - 0.040).abs() < 1e-15);
        assert_eq!(
            Design::stiff().clearances_m(&o),
            o.columns.iter().map(|c| c.clearance_m).collect::<Vec<_>>()
        );
    }
}
