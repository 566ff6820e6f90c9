//! The assembled contact system of one occupant on one cushion design.

use super::dynamics_error::DynamicsError;
use crate::cushion::design::DesignProblem;
use crate::cushion::Design;
use crate::materials::{Material, MaterialLibrary};
use crate::numerics::root::RootFailure;
use crate::occupant::{Occupant, TissueLaw, GRAVITY};
use std::sync::Arc;

/// Most layers a column can have.
pub const MAX_LAYERS: usize = 2;

/// Errors building or solving a contact system.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// A design names a material the library does not have.
    #[error("layer {layer}, column {column}: unknown material '{name}' (library has: {known})")]
    UnknownMaterial {
        /// Layer (1 = top).
        layer: usize,
        /// Column (1-based).
        column: usize,
        /// The material name the design asked for.
        name: String,
        /// Names the library has, comma-separated.
        known: String,
    },
    /// The design does not fit the occupant.
    #[error(transparent)]
    Design(#[from] DesignProblem),
    /// The occupant's parameters are unusable.
    #[error("occupant: {0}")]
    Occupant(String),
    /// A nonlinear (time-integration) run failed or was refused.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A scalar solve inside the static equilibrium did not converge.
    #[error("static equilibrium: {what}{} did not converge: {failure}", .column.map_or(String::new(), |c| format!(" of column {c}")))]
    StaticRoot {
        /// Column (1-based), `None` for the pelvis level.
        column: Option<usize>,
        /// Which unknown was being solved for.
        what: &'static str,
        /// Where the root finder stopped and why.
        failure: RootFailure,
    },
    /// A solve produced NaN or an infinity: the inputs are outside the range
    /// the model represents in floating point.
    #[error("{solve}: non-finite result ({detail})")]
    NonFinite {
        /// Which solve.
        solve: &'static str,
        /// Which quantity, where, and its value.
        detail: String,
    },
    /// The static solver did not converge.
    #[error("static equilibrium did not converge after {iterations} iterations (force residual {residual_n:.3e} N)")]
    StaticNotConverged {
        /// Iterations taken.
        iterations: usize,
        /// Remaining force imbalance \[N\].
        residual_n: f64,
    },
}

/// One lumped cushion piece of a column (one layer of it), a Voigt element
/// with its mass (docs/model.md §2.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Index into [`ContactSystem::materials`].
    pub material: usize,
    /// Thickness `L` \[m\].
    pub thickness_m: f64,
    /// Mass `ρ A L` \[kg\].
    pub mass_kg: f64,
    /// Dashpot `c = η A / L` [N s/m].
    pub damping_ns_per_m: f64,
}

/// One column: tissue over 0, 1 or 2 cushion pieces (top first).
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Contact area `A_i` of the column (a strip column or a surface cell) \[m²\]:
    /// the tissue, the pieces' elastic forces `A_i σ(ε)`, masses `ρ A_i L` and
    /// dashpots `η A_i / L` all scale with it.
    pub area_m2: f64,
    /// Effective clearance `D_i` \[m\].
    pub clearance_m: f64,
    /// Tissue elastic law, eq. (2).
    pub tissue: TissueLaw,
    /// Tissue dashpot `c` [N s/m], eq. (3).
    pub tissue_damping_ns_per_m: f64,
    /// Number of cushion pieces (layers) under this column.
    pub n_pieces: usize,
    /// Pieces, top first; only the first `n_pieces` are meaningful.
    pub pieces: [Piece; MAX_LAYERS],
}

impl Column {
    /// The cushion pieces, top first.
    #[inline]
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces[..self.n_pieces]
    }
}

/// An occupant on a design, ready to solve (SI units throughout).
#[derive(Debug, Clone)]
pub struct ContactSystem {
    /// Design name.
    pub name: String,
    /// Upper body `M_Is1` \[kg\].
    pub m_is1_kg: f64,
    /// Pelvis `M_Is2` \[kg\].
    pub m_is2_kg: f64,
    /// `K_Isb` \[N/m\].
    pub k_b_n_per_m: f64,
    /// `C_Isb` [N s/m].
    pub c_b_ns_per_m: f64,
    /// Number of layers (0 = stiff seat).
    pub n_layers: usize,
    /// Columns from the centre line outward.
    pub columns: Vec<Column>,
    /// Materials the pieces refer to.
    pub materials: Vec<Arc<Material>>,
}

const EMPTY_PIECE: Piece = Piece {
    material: 0,
    thickness_m: 1.0,
    mass_kg: 0.0,
    damping_ns_per_m: 0.0,
};

impl ContactSystem {
    /// Assembles an occupant on a design whose materials come from `library`.
    pub fn new(
        occupant: &Occupant,
        design: &Design,
        library: &MaterialLibrary,
    ) -> Result<Self, ContactError> {
        design.check(occupant)?;
        let mut mats: Vec<Arc<Material>> = Vec::new();
        let mut index = Vec::with_capacity(design.layers.len());
        for (l, layer) in design.layers.iter().enumerate() {
            let mut idx = Vec::with_capacity(layer.materials.len());
            for (i, name) in layer.materials.iter().enumerate() {
                let pos = match mats.iter().position(|m| &m.name == name) {
                    Some(p) => p,
                    None => {
                        let m = library
                            .get(name)
                            .ok_or_else(|| ContactError::UnknownMaterial {
                                layer: l + 1,
                                column: i + 1,
                                name: name.clone(),
                                known: library.names().join(", "),
                            })?;
                        mats.push(Arc::new(m.clone()));
                        mats.len() - 1
                    }
                };
                idx.push(pos);
            }
            index.push(idx);
        }
        let thick = design.thicknesses_m(occupant);
        Self::from_parts(
            occupant,
            &design.name,
            &design.clearances_m(occupant),
            &thick,
            &index,
            mats,
        )
    }

    /// Assembles from resolved parts: per-layer thicknesses \[m\] and material
    /// indices into `materials`, and the effective clearances \[m\]. This is the
    /// fast path the design search uses.
    pub fn from_parts(
        occupant: &Occupant,
        name: &str,
        clearances_m: &[f64],
        thickness_m: &[Vec<f64>],
        material_index: &[Vec<usize>],
        materials: Vec<Arc<Material>>,
    ) -> Result<Self, ContactError> {
        check_occupant(occupant)?;
        let n_layers = thickness_m.len();
        if n_layers > MAX_LAYERS {
            return Err(DesignProblem::TooManyLayers(n_layers).into());
        }
        let area = occupant.column_area_m2();
        let columns = (0..occupant.n_columns())
            .map(|i| {
                let mut pieces = [EMPTY_PIECE; MAX_LAYERS];
                for l in 0..n_layers {
                    let m = &materials[material_index[l][i]];
                    let t = thickness_m[l][i];
                    pieces[l] = Piece {
                        material: material_index[l][i],
                        thickness_m: t,
                        mass_kg: m.density_kg_m3 * area * t,
                        damping_ns_per_m: m.viscosity_pa_s * area / t,
                    };
                }
                Column {
                    area_m2: area,
                    clearance_m: clearances_m[i],
                    tissue: occupant.tissue_law(i),
                    tissue_damping_ns_per_m: occupant.tissue_damping_ns_per_m,
                    n_pieces: n_layers,
                    pieces,
                }
            })
            .collect();
        Ok(ContactSystem {
            name: name.to_string(),
            m_is1_kg: occupant.m_is1_kg(),
            m_is2_kg: occupant.m_is2_kg(),
            k_b_n_per_m: occupant.k_isb_n_per_m(),
            c_b_ns_per_m: occupant.c_isb_ns_per_m(),
            n_layers,
            columns,
            materials,
        })
    }

    /// Body weight carried by the columns, `(M_Is1 + M_Is2) g` \[N\].
    pub fn weight_n(&self) -> f64 {
        (self.m_is1_kg + self.m_is2_kg) * GRAVITY
    }

    /// Column area `A` of the strip \[m²\]: every strip column has the same
    /// area, so the strip's pressure measures (peak, mean, contact area
    /// `2|L|A`) use this one value. A surface's cells keep their own
    /// [`Column::area_m2`]; for a system without columns this is 0.
    pub fn strip_area_m2(&self) -> f64 {
        self.columns.first().map_or(0.0, |c| c.area_m2)
    }

    /// Number of columns.
    pub fn n_columns(&self) -> usize {
        self.columns.len()
    }

    /// Degrees of freedom of the full model: x1, x2 and one per piece.
    pub fn n_dof(&self) -> usize {
        2 + self.columns.iter().map(|c| c.n_pieces).sum::<usize>()
    }
}

fn check_occupant(o: &Occupant) -> Result<(), ContactError> {
    let pos = |v: f64| v.is_finite() && v > 0.0;
    let bad = |what: &str, v: f64| {
        Err(ContactError::Occupant(format!(
            "{what} = {v} must be positive and finite"
        )))
    };
    for (what, v) in [
        ("seated_mass_kg", o.seated_mass_kg),
        ("strip_fraction", o.strip_fraction),
        ("mass_ratio", o.mass_ratio),
        ("upper_body_fn_hz", o.upper_body_fn_hz),
        ("upper_body_zeta", o.upper_body_zeta),
        ("column_pitch", o.column_pitch_m),
        ("column_depth", o.column_depth_m),
        ("tissue_exponent_r", o.tissue_exponent_r),
        ("tissue_damping_ns_per_m", o.tissue_damping_ns_per_m),
    ] {
        if !pos(v) {
            return bad(what, v);
        }
    }
    if o.columns.is_empty() {
        return Err(ContactError::Occupant("no tissue columns".into()));
    }
    for (i, c) in o.columns.iter().enumerate() {
        if !(pos(c.thickness_m) && pos(c.f0_n) && c.clearance_m.is_finite() && c.clearance_m >= 0.0)
        {
            return Err(ContactError::Occupant(format!(
                "column {}: thickness and F0 must be positive, clearance non-negative (got {} m, {} N, {} m)",
                i + 1,
                c.thickness_m,
                c.f0_n,
                c.clearance_m
            )));
        }
    }
    Ok(())
}
