//! Static equilibrium under gravity, the cushion's own weight included
//! (docs/model.md §2.4): the types of the result, and the solve.
//!
//! At rest every column is a series chain, so for a pelvis drop `d = −x2` the
//! contact force `F_i` of column `i` solves
//!
//! ```text
//! d = D_i + δ_T(F_i) + Σ_j L_j ε_j,     A σ_j(ε_j) = F_i + Σ_{k ≤ j} m_k g
//! ```
//!
//! and the drop solves `Σ_i F_i(d) = (M_Is1 + M_Is2) g`. [`solve_static`]
//! does this in two steps:
//!
//! 1. **Coupled Newton** (`statics_newton`, the default path): one
//!    Newton iteration on every unknown at once (drop, forces, strains),
//!    condensed column by column so an iteration costs one evaluation of each
//!    element law. It is not globally safeguarded; when it has not converged
//!    to `|Σ F − W| ≤ 1e-11 W` in 40 iterations it reports so and step 2 runs.
//! 2. **Bracketed nested solve** (`statics_bracketed`): the column
//!    level (force at a drop) and the pelvis level (drop for the weight), each
//!    a monotone scalar equation solved by the bracketed Newton of
//!    [`crate::numerics::root`]. It cannot diverge; a solve that ends with any
//!    status but converged is a [`ContactError`] naming the level and column.
//!
//! The foam inverses of both (per piece, `σ_j(ε) = (F_i + w_ij)/A`) use the
//! same root finder (`statics_column`); the tissue inverse is in
//! closed form. The two paths agree to 1e-10 m in the sink and 1e-8 relative
//! in the forces (unit test in `statics_newton`). A result with a NaN or an
//! infinity anywhere is refused as [`ContactError::NonFinite`].

use super::statics_column::{
    drop_for_force, piece_loads, strain_near, Equilibrium, Prepared, Warm,
};
use super::system::{ContactError, ContactSystem, MAX_LAYERS};
use super::uniformity::{Uniformity, CONTACT_THRESHOLD_N};
use crate::occupant::tissue::TISSUE_LINEAR_FROM;
use crate::occupant::GRAVITY;
use serde::{Deserialize, Serialize};

/// Default densification strain limit for flags and constraints (docs/model.md §3).
pub const DEFAULT_DENSIFICATION_STRAIN: f64 = 0.8;

/// Pascals per mmHg.
pub const PA_PER_MMHG: f64 = 133.322_387_415;

/// Full static state: every coordinate of docs/model.md §2.3 at rest.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticSolution {
    /// Upper body `x1` \[m\].
    pub x1_m: f64,
    /// Pelvis `x2` \[m\] (sink = −x2).
    pub x2_m: f64,
    /// Contact (tissue/cushion interface) force per column `F_i` \[N\].
    pub column_forces_n: Vec<f64>,
    /// Tissue compression `δ_T,i` \[m\] (negative: out of contact).
    pub tissue_compression_m: Vec<f64>,
    /// Piece positions per column, top first \[m\].
    pub piece_position_m: Vec<[f64; MAX_LAYERS]>,
    /// Piece strains per column, top first.
    pub piece_strain: Vec<[f64; MAX_LAYERS]>,
    /// Outer iterations used.
    pub iterations: usize,
}

/// Conditions flagged on a static result. Serialised as the list of
/// [`StaticFlags::labels`] (`"tissue_bottoming_out:column6"`, …).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(into = "Vec<String>", try_from = "Vec<String>")]
pub struct StaticFlags {
    /// Columns (1-based) whose tissue compression is at or beyond 0.95 (outside the law).
    pub tissue_bottoming_out: Vec<usize>,
    /// `(layer, column)` (1-based) whose foam strain exceeds the densification limit.
    pub foam_densified: Vec<(usize, usize)>,
    /// `(layer, column)` (1-based) whose foam strain reaches 1: the load cannot be carried.
    pub foam_fully_compressed: Vec<(usize, usize)>,
}

impl StaticFlags {
    /// No flag raised.
    pub fn is_clear(&self) -> bool {
        self.tissue_bottoming_out.is_empty()
            && self.foam_densified.is_empty()
            && self.foam_fully_compressed.is_empty()
    }
    /// Flags as short strings for reports.
    pub fn labels(&self) -> Vec<String> {
        let mut v = Vec::new();
        for c in &self.tissue_bottoming_out {
            v.push(format!("tissue_bottoming_out:column{c}"));
        }
        for (l, c) in &self.foam_densified {
            v.push(format!("foam_densified:layer{l}:column{c}"));
        }
        for (l, c) in &self.foam_fully_compressed {
            v.push(format!("foam_fully_compressed:layer{l}:column{c}"));
        }
        v
    }
}

impl From<StaticFlags> for Vec<String> {
    fn from(f: StaticFlags) -> Self {
        f.labels()
    }
}

impl TryFrom<Vec<String>> for StaticFlags {
    type Error = String;
    /// Parses [`StaticFlags::labels`] back.
    fn try_from(labels: Vec<String>) -> Result<Self, String> {
        let mut f = StaticFlags::default();
        let num =
            |s: &str, prefix: &str| s.strip_prefix(prefix).and_then(|n| n.parse::<usize>().ok());
        for l in &labels {
            let parts: Vec<&str> = l.split(':').collect();
            let bad = || format!("unknown static flag '{l}'");
            match parts.as_slice() {
                ["tissue_bottoming_out", c] => f
                    .tissue_bottoming_out
                    .push(num(c, "column").ok_or_else(bad)?),
                [kind @ ("foam_densified" | "foam_fully_compressed"), layer, c] => {
                    let v = (
                        num(layer, "layer").ok_or_else(bad)?,
                        num(c, "column").ok_or_else(bad)?,
                    );
                    if *kind == "foam_densified" {
                        f.foam_densified.push(v)
                    } else {
                        f.foam_fully_compressed.push(v)
                    }
                }
                _ => return Err(bad()),
            }
        }
        Ok(f)
    }
}

/// The static results of docs/model.md §2.4 in report units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticReport {
    /// Pelvis sink `−x2` \[mm\].
    pub sink_mm: f64,
    /// Contact force per column \[N\].
    pub column_forces_n: Vec<f64>,
    /// `F_i / A` \[kPa\].
    pub pressures_kpa: Vec<f64>,
    /// `F_i / A` \[mmHg\].
    pub pressures_mmhg: Vec<f64>,
    /// Largest column force \[N\].
    pub peak_n: f64,
    /// Peak-to-mean ratio.
    pub pmr: f64,
    /// Coefficient of variation.
    pub cv: f64,
    /// Columns in contact (F > 1e-6 N).
    pub contact_columns: usize,
    /// Largest strain of the top layer (None: no such layer).
    pub max_strain_upper: Option<f64>,
    /// Largest strain of the bottom layer of a two-layer design (None: no such layer).
    pub max_strain_lower: Option<f64>,
    /// Tissue compression ratio `δ_T/T⁰` per column (0 out of contact).
    pub tissue_compression: Vec<f64>,
    /// Sum of the column forces \[N\]: equals the weight.
    pub total_force_n: f64,
    /// Weight carried `(M_Is1 + M_Is2) g` \[N\].
    pub weight_n: f64,
    /// Raised flags.
    pub flags: StaticFlags,
}

/// The pelvis drop at which each column carries a given contact force: for
/// column `i` and force `F_i = forces_n[i]` \[N\], the drop and its
/// compliance `dd_i/dF_i` \[m/N\],
///
/// ```text
/// d_i(F_i) = D_i + δ_T(F_i) + Σ_j L_j ε_j,   A σ_j(ε_j) = F_i + w_ij      [m]
/// ```
///
/// (the column's series chain at rest, the foam carrying the pieces' own
/// weight `w_ij`). At `F_i = 0` it is the drop at which the column begins to
/// touch. The inverse problem of [`solve_static`]: a map's forces give each
/// column's drop without a solve of the pelvis.
pub fn column_drops(
    sys: &ContactSystem,
    forces_n: &[f64],
) -> Result<Vec<(f64, f64)>, ContactError> {
    let prep = Prepared::new(sys);
    (0..sys.n_columns())
        .map(|i| {
            let loads = piece_loads(sys, i);
            let mut warm = Warm {
                force: 0.0,
                strain: [0.0; MAX_LAYERS],
            };
            drop_for_force(sys, &prep, i, &loads, forces_n[i].max(0.0), &mut warm)
        })
        .collect()
}

/// Solves the static equilibrium of `sys`: the coupled Newton iteration of
/// `statics_newton` first, the bracketed nested solve of
/// `statics_bracketed` when it does not converge. The result is
/// checked to be finite.
pub fn solve_static(sys: &ContactSystem) -> Result<StaticSolution, ContactError> {
    solve_static_with(sys, true)
}

/// Solves the static equilibrium with the bracketed nested method only
/// (slower, cannot diverge): the reference the fast path is tested against.
pub fn solve_static_bracketed(sys: &ContactSystem) -> Result<StaticSolution, ContactError> {
    solve_static_with(sys, false)
}

fn solve_static_with(sys: &ContactSystem, fast: bool) -> Result<StaticSolution, ContactError> {
    let n = sys.n_columns();
    let prep = Prepared::new(sys);
    let mut loads = Vec::with_capacity(n);
    let mut d0 = Vec::with_capacity(n);
    let mut warm = vec![
        Warm {
            force: 0.0,
            strain: [0.0; MAX_LAYERS]
        };
        n
    ];
    for (i, w) in warm.iter_mut().enumerate() {
        // Drop at first contact, strains under the cushion's own weight.
        let l = piece_loads(sys, i);
        let (d, _) = drop_for_force(sys, &prep, i, &l, 0.0, w)?;
        loads.push(l);
        d0.push(d);
    }
    let first_contact = d0.iter().cloned().fold(f64::INFINITY, f64::min);
    let coupled = if fast {
        let self_strain: Vec<[f64; MAX_LAYERS]> = warm.iter().map(|w| w.strain).collect();
        super::statics_newton::coupled_newton(
            sys,
            &prep,
            &loads,
            &d0,
            &self_strain,
            first_contact + 0.01,
        )
    } else {
        None
    };
    let eq = match coupled {
        Some(c) => c,
        None => super::statics_bracketed::solve(sys, &prep, &loads, &d0, &mut warm)?,
    };
    let st = finish(sys, &prep, eq, &loads)?;
    check_finite(&st)?;
    Ok(st)
}

/// Every number of a static solution must be finite.
fn check_finite(st: &StaticSolution) -> Result<(), ContactError> {
    let bad = |what: &str, i: usize, v: f64| {
        Err(ContactError::NonFinite {
            solve: "static equilibrium",
            detail: format!("{what} of column {} is {v}", i + 1),
        })
    };
    if !st.x1_m.is_finite() || !st.x2_m.is_finite() {
        return Err(ContactError::NonFinite {
            solve: "static equilibrium",
            detail: format!("body positions x1 = {}, x2 = {}", st.x1_m, st.x2_m),
        });
    }
    for i in 0..st.column_forces_n.len() {
        if !st.column_forces_n[i].is_finite() {
            return bad("contact force", i, st.column_forces_n[i]);
        }
        if !st.tissue_compression_m[i].is_finite() {
            return bad("tissue compression", i, st.tissue_compression_m[i]);
        }
        if let Some(v) = st.piece_strain[i]
            .iter()
            .chain(&st.piece_position_m[i])
            .find(|v| !v.is_finite())
        {
            return bad("a piece strain or position", i, *v);
        }
    }
    Ok(())
}

/// Positions and strains of every piece once the drop and the forces are known.
fn finish(
    sys: &ContactSystem,
    prep: &Prepared,
    eq: Equilibrium,
    loads: &[[f64; MAX_LAYERS]],
) -> Result<StaticSolution, ContactError> {
    let n = sys.n_columns();
    let x2 = -eq.drop_m;
    let forces = eq.forces_n;
    let mut tissue_compression = Vec::with_capacity(n);
    let mut piece_position = Vec::with_capacity(n);
    let mut piece_strain = Vec::with_capacity(n);
    for i in 0..n {
        let col = &sys.columns[i];
        let mut strain = [0.0; MAX_LAYERS];
        let mut pos = [0.0; MAX_LAYERS];
        let np = col.n_pieces;
        let mut below = 0.0; // position of what is under piece j (seat at 0)
        for j in (0..np).rev() {
            let p = &col.pieces[j];
            strain[j] = strain_near(
                &prep.laws[p.material],
                (forces[i] + loads[i][j]) / col.area_m2,
                eq.strain[i][j],
            )
            .map_err(|failure| ContactError::StaticRoot {
                column: Some(i + 1),
                what: "foam strain of a piece",
                failure,
            })?
            .0;
            pos[j] = below - p.thickness_m * strain[j];
            below = pos[j];
        }
        let top = if np > 0 { pos[0] } else { 0.0 };
        tissue_compression.push(top - x2 - col.clearance_m);
        piece_position.push(pos);
        piece_strain.push(strain);
    }
    let x1 = x2 - sys.m_is1_kg * GRAVITY / sys.k_b_n_per_m;
    Ok(StaticSolution {
        x1_m: x1,
        x2_m: x2,
        column_forces_n: forces,
        tissue_compression_m: tissue_compression,
        piece_position_m: piece_position,
        piece_strain,
        iterations: eq.iterations,
    })
}

impl StaticSolution {
    /// Uniformity of the static column forces.
    pub fn uniformity(&self) -> Uniformity {
        Uniformity::of(&self.column_forces_n)
    }

    /// Flags for tissue bottoming out and foam strain beyond `densification_strain`.
    pub fn flags(&self, sys: &ContactSystem, densification_strain: f64) -> StaticFlags {
        let mut fl = StaticFlags::default();
        for (i, col) in sys.columns.iter().enumerate() {
            if self.tissue_compression_m[i] / col.tissue.thickness_m >= TISSUE_LINEAR_FROM {
                fl.tissue_bottoming_out.push(i + 1);
            }
            for j in 0..col.n_pieces {
                let e = self.piece_strain[i][j];
                if e >= 1.0 {
                    fl.foam_fully_compressed.push((j + 1, i + 1));
                } else if e > densification_strain {
                    fl.foam_densified.push((j + 1, i + 1));
                }
            }
        }
        fl
    }

    /// The docs/model.md §2.4 static report.
    pub fn report(&self, sys: &ContactSystem, densification_strain: f64) -> StaticReport {
        let u = self.uniformity();
        let layer_max = |j: usize| {
            (j < sys.n_layers).then(|| {
                self.piece_strain
                    .iter()
                    .map(|s| s[j])
                    .fold(f64::NEG_INFINITY, f64::max)
            })
        };
        StaticReport {
            sink_mm: -self.x2_m * 1e3,
            column_forces_n: self.column_forces_n.clone(),
            pressures_kpa: self
                .column_forces_n
                .iter()
                .zip(&sys.columns)
                .map(|(f, c)| f / c.area_m2 / 1e3)
                .collect(),
            pressures_mmhg: self
                .column_forces_n
                .iter()
                .zip(&sys.columns)
                .map(|(f, c)| f / c.area_m2 / PA_PER_MMHG)
                .collect(),
            peak_n: u.peak_n,
            pmr: u.pmr,
            cv: u.cv,
            contact_columns: u.contact_columns,
            max_strain_upper: layer_max(0),
            max_strain_lower: if sys.n_layers == 2 {
                layer_max(1)
            } else {
                None
            },
            tissue_compression: sys
                .columns
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    if self.column_forces_n[i] > CONTACT_THRESHOLD_N {
                        (self.tissue_compression_m[i] / c.tissue.thickness_m).max(0.0)
                    } else {
                        0.0
                    }
                })
                .collect(),
            total_force_n: self.column_forces_n.iter().sum(),
            weight_n: sys.weight_n(),
            flags: self.flags(sys, densification_strain),
        }
    }
}
