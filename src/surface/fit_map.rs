//! The occupant surface fitted to recorded pressure maps (docs/pressure-mat.md §4).
//!
//! Each cell's force depends only on the pelvis drop `d` and its own stack.
//! For recording `m` on cushion `m` (a design whose top does not follow the
//! body), a cell `k` carrying the recorded force `F_mk = p_mk A` (scaled so
//! that the map carries the seated weight) sits at
//!
//! ```text
//! d_m = D_mk + T⁰_k τ(F_mk; f0_k) + u_mk(F_mk)                                [m]
//! D_mk = D⁰_k − H_mk + c_m            (the clearance rule, c_m = max_j (H_mj − D⁰_j))
//! τ(F; f0) = δ_T(F) / T⁰ = 1 − (1 + F/F0)^(−1/r)   (the tissue law is linear in T⁰)
//! ```
//!
//! with `u_mk` the foam's compression under `F_mk` (and the pieces' own
//! weight) and `H_mk` the cushion's height, both known. With
//! `g_m = d_m − c_m` and `e_mk = u_mk − H_mk`, every loaded cell gives one
//! linear equation in its two unknowns:
//!
//! ```text
//! D⁰_k + τ_mk T⁰_k − g_m = −e_mk
//! ```
//!
//! The tissue thickness is the prior's pattern scaled per region,
//! `T⁰_k = s_ρ(k) T⁰_prior,k` with `ρ` the buttocks (`y < y_t`) or the thighs:
//! at a mat's noise a single cell's thickness is not identified (a 10 %
//! change of `T⁰` moves a thigh cell's drop by about as much as 5 % noise
//! on its force), but a region's, pooled over hundreds of cells, is. The
//! fit minimises, over every `D⁰_k`, `g_2 … g_M` (`g_1 = 0`: clearances are
//! relative) and `s_b, s_t`,
//!
//! ```text
//! Σ_mk ((D⁰_k + τ_mk s_ρ T⁰_prior,k − g_m + e_mk) / σ_d,mk)² + Σ_ρ ((s_ρ − 1) / σ_s)²
//! σ_d,mk = σ_F,mk · ∂d/∂F (the column's compliance),  σ_F = (0.05 p + 1 mmHg) A,  σ_s = 0.25
//! ```
//!
//! (the mat's noise, [`MAT_NOISE_RELATIVE`] and [`MAT_NOISE_MMHG`], turned
//! into a drop through the column's compliance; the prior's spread
//! [`PRIOR_SPREAD`]): a linear least-squares problem. Each cell's `D⁰_k` is
//! eliminated as the weighted mean of its equations (variable projection),
//! leaving an `(M + 1)²` system in the globals.
//!
//! - **One map** gives one equation per cell: `D⁰_k` absorbs it, so the
//!   thickness stays at its prior (`s = 1`) and `D⁰_k` follows exactly —
//!   one map fixes the clearance for a given tissue thickness. `f0` is
//!   never identified and keeps its prior.
//! - **Two or more maps** on different cushions give each cell loaded in
//!   both two equations; their difference, `τ_1k s T⁰ − τ_2k s T⁰ = g_1 −
//!   g_2 − (e_1k − e_2k)`, is free of the clearance, and over the cells it
//!   fixes `s_b`, `s_t` and the sinks' difference together. Cell by cell,
//!   two maps would leave one common number free (the sinks' difference,
//!   which no map records); the regional thickness removes it.
//!
//! Cells loaded in no recording keep the prior's tissue; their clearance is
//! the prior's (moved by the median offset between the fitted and the prior
//! clearances on the loaded cells), raised where needed so that the cell
//! does not touch in any recording. Bounds: `s` within
//! [`THICKNESS_BOUNDS`], `T⁰` within 1–150 mm, `D⁰` within 0–150 mm
//! (after moving the lowest covered cell to 0). The fitted surface is then
//! solved on every recording's cushion and compared with the recording cell
//! by cell ([`MapFit::residuals`]).

use super::design::SurfaceDesign;
use super::grid::SurfaceGrid;
use super::occupant::{OccupantSurface, SurfaceError};
use super::shape::SurfaceShape;
use super::system::{surface_system, SurfaceSystemError};
use crate::contact::statics::{column_drops, solve_static, PA_PER_MMHG};
use crate::contact::ContactError;
use crate::cushion::design::Geometry;
use crate::materials::MaterialLibrary;
use crate::occupant::{Occupant, TissueColumn, TissueLaw, GRAVITY};
use crate::population::Anthropometry;
use crate::pressure::map::{PressureMap, CONTACT_THRESHOLD_MMHG};
use nalgebra::{DMatrix, DVector};

/// Spread `σ_s` of the prior on the tissue-thickness factors (25 %).
pub const PRIOR_SPREAD: f64 = 0.25;

/// A mat's noise, relative part: 5 % of the reading (seat mats are specified
/// to within 5–10 % after calibration).
pub const MAT_NOISE_RELATIVE: f64 = 0.05;

/// A mat's noise, absolute part \[mmHg\] (about a quantisation step).
pub const MAT_NOISE_MMHG: f64 = 1.0;

/// The tissue-thickness factors `s_ρ` stay within these bounds.
pub const THICKNESS_BOUNDS: (f64, f64) = (0.25, 4.0);

/// One recording to fit: the map on the design's whole-seat grid
/// ([`SurfaceGrid::mirrored`]), in the seat's coordinates, and the cushion
/// it was recorded on.
#[derive(Debug, Clone, Copy)]
pub struct FitRecording<'a> {
    /// The map \[kPa\] on `design.grid.mirrored()`.
    pub map: &'a PressureMap,
    /// The cushion.
    pub design: &'a SurfaceDesign,
}

/// One cell of one recording: recorded against fitted.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CellResidual {
    /// The recording (1-based, in the order given).
    pub recording: usize,
    /// Row of the design's grid, 1-based from the back.
    pub row: usize,
    /// Column of the design's grid, 1-based.
    pub column: usize,
    /// The recorded pressure, scaled to the seated weight \[mmHg\].
    pub recorded_mmhg: f64,
    /// The fitted surface's pressure on that recording's cushion \[mmHg\].
    pub fitted_mmhg: f64,
}

/// The result of a fit (see the module docs).
#[derive(Debug, Clone)]
pub struct MapFit {
    /// The fitted occupant surface on the design's grid.
    pub surface: OccupantSurface,
    /// The seated mass `m_s` \[kg\]: given, or the first map's load / g.
    pub seated_mass_kg: f64,
    /// Per recording: the load of the map `Σ p A` \[N\] (whole seat).
    pub map_load_n: Vec<f64>,
    /// Per recording: the factor the map was scaled by to carry the seated weight.
    pub load_scale: Vec<f64>,
    /// Per recording: `g_m − g_1` \[m\] (see the module docs).
    pub sink_offsets_m: Vec<f64>,
    /// The tissue-thickness factors `s_b, s_t` over the prior (buttocks, thighs).
    pub tissue_scale: [f64; 2],
    /// Per recording and covered or loaded cell: recorded against fitted.
    pub residuals: Vec<CellResidual>,
    /// Per recording: the RMS of fitted − recorded over the cells at or
    /// above 5 mmHg in either \[mmHg\].
    pub rms_mmhg: Vec<f64>,
    /// Regions whose tissue-thickness factor met a bound ([`THICKNESS_BOUNDS`]).
    pub thickness_bounded: usize,
    /// Cells whose clearance met the 150 mm bound.
    pub clearance_bounded: usize,
}

/// Why a fit failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// No recording given.
    #[error("no recording to fit")]
    NoRecording,
    /// A cushion's top follows the body.
    #[error("the cushion '{0}' is contoured (geometry = \"shaped\"): its top follows the occupant's clearance, which is what the fit looks for; record on a cushion whose top does not (a flat design)")]
    Contoured(String),
    /// The designs' grids differ.
    #[error("the cushions' grids differ: every recording is fitted on one grid")]
    GridMismatch,
    /// A map is not on the design's whole-seat grid.
    #[error("recording {0}: the map is not on the design's whole-seat grid")]
    MapGrid(usize),
    /// A map carries no load.
    #[error("recording {0}: no sensel reaches {CONTACT_THRESHOLD_MMHG} mmHg: the map carries no load to fit")]
    NoContact(usize),
    /// The surface could not be built.
    #[error(transparent)]
    Surface(#[from] SurfaceError),
    /// A system could not be assembled.
    #[error(transparent)]
    System(#[from] SurfaceSystemError),
    /// A solve failed.
    #[error(transparent)]
    Contact(#[from] ContactError),
    /// The least-squares system is singular.
    #[error("the fit's least-squares system is singular (the recordings do not separate the cushions' sinks)")]
    Singular,
}

/// The per-cell values of a whole-seat map folded onto `grid` (the mean of
/// the cells each modelled cell stands for: both mirror images on a half seat).
pub fn fold(map: &PressureMap, grid: &SurfaceGrid) -> Vec<f64> {
    let mut sum = vec![0.0; grid.n_cells()];
    let mut n = vec![0.0; grid.n_cells()];
    for (full, &k) in grid.mirror_map().iter().enumerate() {
        sum[k] += map.pressures_kpa[full];
        n[k] += 1.0;
    }
    sum.iter().zip(&n).map(|(s, n)| s / n).collect()
}

/// The prior tissue of every grid cell: the shape's where it covers the
/// cell, else that of the nearest covered cell (its clearance `None`).
fn prior_cells(prior: &SurfaceShape, grid: &SurfaceGrid) -> Vec<(TissueColumn, bool)> {
    let own: Vec<Option<TissueColumn>> = (0..grid.n_cells())
        .map(|k| {
            let (r, c) = grid.row_column(k);
            prior.cell(grid, r, c)
        })
        .collect();
    let covered: Vec<usize> = (0..own.len()).filter(|&k| own[k].is_some()).collect();
    (0..own.len())
        .map(|k| match own[k] {
            Some(t) => (t, true),
            None => {
                let (r, c) = grid.row_column(k);
                let near = covered
                    .iter()
                    .min_by_key(|&&j| {
                        let (rj, cj) = grid.row_column(j);
                        r.abs_diff(rj).pow(2) + c.abs_diff(cj).pow(2)
                    })
                    .and_then(|&j| own[j])
                    .unwrap_or(TissueColumn {
                        thickness_m: prior.thigh_thickness_m,
                        clearance_m: 0.0,
                        f0_n: prior.thigh_f0_pa * grid.cell_area_m2(),
                    });
                (near, false)
            }
        })
        .collect()
}

/// The prior of the fit: the body shape `reference` scaled to the person
/// `a` by [`super::scaling::scale_shape`] (the strip section by the rules of
/// [`crate::population::scaling`], the lateral dimensions with the hip
/// breadth, the thighs' tissue with `τ`, the body's length with the
/// buttock–popliteal length where known).
pub fn prior_shape(reference: &SurfaceShape, a: &Anthropometry) -> SurfaceShape {
    super::scaling::scale_shape(reference, a)
}

/// Fits the occupant surface to `recordings` over the prior `prior` (see
/// the module docs). `seated_mass_kg`: the mass the seat pan carries; `None`
/// takes it from the first map's load. The fitted surface keeps the prior's
/// body parameters, load fraction and thigh boundary, and puts its
/// tuberosities at `tuberosity_from_back_m`.
pub fn fit_occupant(
    recordings: &[FitRecording],
    prior: &SurfaceShape,
    library: &MaterialLibrary,
    seated_mass_kg: Option<f64>,
    tuberosity_from_back_m: f64,
) -> Result<MapFit, FitError> {
    let first = recordings.first().ok_or(FitError::NoRecording)?;
    let grid = first.design.grid;
    for (m, r) in recordings.iter().enumerate() {
        if r.design.design.geometry == Geometry::Shaped {
            return Err(FitError::Contoured(r.design.design.name.clone()));
        }
        if r.design.grid != grid {
            return Err(FitError::GridMismatch);
        }
        if r.map.grid != grid.mirrored() || r.map.pressures_kpa.len() != grid.mirrored().n_cells() {
            return Err(FitError::MapGrid(m + 1));
        }
    }
    let n = grid.n_cells();
    let area = grid.cell_area_m2();
    let threshold_kpa = CONTACT_THRESHOLD_MMHG * PA_PER_MMHG / 1e3;
    // Maps folded onto the grid, their loads, the seated weight and the scales.
    let folded: Vec<Vec<f64>> = recordings.iter().map(|r| fold(r.map, &grid)).collect();
    let map_load_n: Vec<f64> = recordings
        .iter()
        .map(|r| r.map.pressures_kpa.iter().sum::<f64>() * 1e3 * area)
        .collect();
    for (m, f) in folded.iter().enumerate() {
        if !f.iter().any(|&p| p >= threshold_kpa) {
            return Err(FitError::NoContact(m + 1));
        }
    }
    let m_s = seated_mass_kg.unwrap_or(map_load_n[0] / (GRAVITY * prior.load_fraction));
    let weight = m_s * GRAVITY * prior.load_fraction;
    let load_scale: Vec<f64> = map_load_n.iter().map(|l| weight / l).collect();
    // Target forces per modelled cell [N] and which cells are loaded.
    let forces: Vec<Vec<f64>> = folded
        .iter()
        .zip(&load_scale)
        .map(|(f, s)| f.iter().map(|p| p * 1e3 * area * s).collect())
        .collect();
    let loaded: Vec<Vec<bool>> = folded
        .iter()
        .map(|f| f.iter().map(|&p| p >= threshold_kpa).collect())
        .collect();
    let any_loaded: Vec<bool> = (0..n).map(|k| loaded.iter().any(|l| l[k])).collect();
    let prior_tissue = prior_cells(prior, &grid);
    let body = Occupant {
        seated_mass_kg: m_s,
        ..prior.strip.clone()
    };
    let covered: Vec<bool> = (0..n).map(|k| prior_tissue[k].1 || any_loaded[k]).collect();
    let provisional: Vec<Option<TissueColumn>> = (0..n)
        .map(|k| {
            covered[k].then_some(TissueColumn {
                clearance_m: 0.0,
                ..prior_tissue[k].0
            })
        })
        .collect();
    let surf0 = OccupantSurface::from_cells(
        &prior.name,
        &body,
        prior.load_fraction,
        grid,
        &provisional,
        prior.thigh_from_m,
        tuberosity_from_back_m,
    )?;
    let cols = &surf0.cell_of_column;
    let r = body.tissue_exponent_r;
    // Per recording and column: e = u(F) − H and e0 = u(0) − H (touching).
    let mut e = Vec::new();
    let mut e0 = Vec::new();
    let mut tau = Vec::new();
    let mut weight: Vec<Vec<f64>> = Vec::new();
    for (m, rec) in recordings.iter().enumerate() {
        let sys = surface_system(&surf0, rec.design, library)?;
        let strip = rec.design.on(&surf0)?;
        let h = strip.heights_m(&surf0.occupant);
        let f: Vec<f64> = cols.iter().map(|&k| forces[m][k]).collect();
        let d = column_drops(&sys, &f)?;
        let d0 = column_drops(&sys, &vec![0.0; cols.len()])?;
        let mut em = Vec::with_capacity(cols.len());
        let mut e0m = Vec::with_capacity(cols.len());
        let mut tm = Vec::with_capacity(cols.len());
        let mut wm = Vec::with_capacity(cols.len());
        for (i, col) in sys.columns.iter().enumerate() {
            let dt = col.tissue.compression_at(f[i]);
            em.push(d[i].0 - col.clearance_m - dt - h[i]);
            e0m.push(d0[i].0 - col.clearance_m - h[i]);
            let sigma_f =
                (MAT_NOISE_RELATIVE * f[i] + MAT_NOISE_MMHG * PA_PER_MMHG * area).max(1e-12);
            wm.push(1.0 / (sigma_f * d[i].1).max(1e-12));
            let unit = TissueLaw {
                thickness_m: 1.0,
                f0_n: col.tissue.f0_n,
                exponent_r: r,
            };
            tm.push(unit.compression_at(f[i]));
        }
        e.push(em);
        e0.push(e0m);
        tau.push(tm);
        weight.push(wm);
    }
    // The globals θ = (g_2 … g_M, s_buttocks, s_thighs); each loaded cell's
    // D⁰ is eliminated as the weighted mean of its equations.
    let mm = recordings.len();
    let ng = mm - 1;
    let nt = ng + 2;
    let region = |k: usize| {
        let (row, _) = grid.row_column(k);
        usize::from(grid.fore_aft_centre_m(row) >= prior.thigh_from_m)
    };
    let mut nmat = DMatrix::<f64>::zeros(nt, nt);
    let mut rhs = DVector::<f64>::zeros(nt);
    let mut add = |alpha: f64, beta: &[f64]| {
        for (a, &ba) in beta.iter().enumerate() {
            rhs[a] -= alpha * ba;
            for (b, &bb) in beta.iter().enumerate() {
                nmat[(a, b)] += ba * bb;
            }
        }
    };
    let loaded_in = |k: usize| -> Vec<usize> { (0..mm).filter(|&m| loaded[m][k]).collect() };
    for (i, &k) in cols.iter().enumerate() {
        let ms = loaded_in(k);
        if ms.len() < 2 {
            continue; // one equation: D⁰ absorbs it, nothing global is learnt
        }
        let tp = prior_tissue[k].0.thickness_m;
        let sw: f64 = ms.iter().map(|&m| weight[m][i].powi(2)).sum();
        let omega = |m: usize| weight[m][i].powi(2) / sw;
        let mean_e: f64 = ms.iter().map(|&m| omega(m) * e[m][i]).sum();
        let mean_tau: f64 = ms.iter().map(|&m| omega(m) * tau[m][i]).sum();
        for &m in &ms {
            let w = weight[m][i];
            let mut beta = vec![0.0; nt];
            for (j, b) in beta.iter_mut().enumerate().take(ng) {
                let own = if loaded[j + 1][k] { omega(j + 1) } else { 0.0 };
                *b = w * (own - if m == j + 1 { 1.0 } else { 0.0 });
            }
            beta[ng + region(k)] = w * tp * (tau[m][i] - mean_tau);
            add(w * (e[m][i] - mean_e), &beta);
        }
    }
    for r in 0..2 {
        let mut beta = vec![0.0; nt];
        beta[ng + r] = 1.0 / PRIOR_SPREAD;
        add(-1.0 / PRIOR_SPREAD, &beta);
    }
    let sol = nmat.lu().solve(&rhs).ok_or(FitError::Singular)?;
    if sol.iter().any(|v| !v.is_finite()) {
        return Err(FitError::Singular);
    }
    let mut g = vec![0.0; mm];
    g[1..].copy_from_slice(&sol.as_slice()[..ng]);
    let mut thickness_bounded = 0;
    let mut clearance_bounded = 0;
    let mut scale = [sol[ng], sol[ng + 1]];
    for s in &mut scale {
        if !(*s >= THICKNESS_BOUNDS.0 && *s <= THICKNESS_BOUNDS.1) {
            thickness_bounded += 1;
            *s = s.clamp(THICKNESS_BOUNDS.0, THICKNESS_BOUNDS.1);
        }
    }
    // Per column: T⁰ = s T⁰_prior (within 1–150 mm), then D⁰ given T⁰.
    let mut thickness = vec![0.0; cols.len()];
    let mut clearance: Vec<Option<f64>> = vec![None; cols.len()];
    for (i, &k) in cols.iter().enumerate() {
        let t = (scale[region(k)] * prior_tissue[k].0.thickness_m).clamp(1e-3, 0.15);
        thickness[i] = t;
        let ms = loaded_in(k);
        if ms.is_empty() {
            continue;
        }
        let w2: Vec<f64> = ms.iter().map(|&m| weight[m][i].powi(2)).collect();
        let d = ms
            .iter()
            .zip(&w2)
            .map(|(&m, w)| w * (g[m] - e[m][i] - tau[m][i] * t))
            .sum::<f64>()
            / w2.iter().sum::<f64>();
        clearance[i] = Some(d);
    }
    // The prior's clearance in the fitted gauge, for the unloaded cells.
    let mut offsets: Vec<f64> = cols
        .iter()
        .enumerate()
        .filter(|&(i, &k)| clearance[i].is_some() && prior_tissue[k].1)
        .map(|(i, &k)| clearance[i].unwrap_or(0.0) - prior_tissue[k].0.clearance_m)
        .collect();
    offsets.sort_by(f64::total_cmp);
    let offset = offsets.get(offsets.len() / 2).copied().unwrap_or(0.0);
    for (i, &k) in cols.iter().enumerate() {
        if clearance[i].is_none() {
            let touch = (0..mm)
                .map(|m| g[m] - e0[m][i])
                .fold(f64::NEG_INFINITY, f64::max);
            clearance[i] = Some((prior_tissue[k].0.clearance_m + offset).max(touch));
        }
    }
    let lowest = clearance
        .iter()
        .flatten()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let mut fitted: Vec<Option<TissueColumn>> = vec![None; n];
    for (i, &k) in cols.iter().enumerate() {
        let mut d = clearance[i].unwrap_or(0.0) - lowest;
        if d > 0.15 {
            d = 0.15;
            clearance_bounded += 1;
        }
        fitted[k] = Some(TissueColumn {
            thickness_m: thickness[i],
            clearance_m: d.max(0.0),
            f0_n: prior_tissue[k].0.f0_n,
        });
    }
    let surface = OccupantSurface::from_cells(
        &prior.name,
        &body,
        prior.load_fraction,
        grid,
        &fitted,
        prior.thigh_from_m,
        tuberosity_from_back_m,
    )?;
    // The fitted surface on every recording's cushion, cell by cell.
    let mut residuals = Vec::new();
    let mut rms_mmhg = Vec::new();
    for (m, rec) in recordings.iter().enumerate() {
        let sys = surface_system(&surface, rec.design, library)?;
        let st = solve_static(&sys)?;
        let mut sim = vec![0.0; n];
        for (i, &k) in surface.cell_of_column.iter().enumerate() {
            sim[k] = st.column_forces_n[i].max(0.0) / area / PA_PER_MMHG;
        }
        let (mut s2, mut cnt) = (0.0, 0usize);
        for (k, &fitted) in sim.iter().enumerate() {
            let recd = forces[m][k] / area / PA_PER_MMHG;
            if recd < 1e-12 && fitted < 1e-12 && !covered[k] {
                continue;
            }
            let (row, column) = grid.row_column(k);
            residuals.push(CellResidual {
                recording: m + 1,
                row: row + 1,
                column: column + 1,
                recorded_mmhg: recd,
                fitted_mmhg: fitted,
            });
            if recd >= CONTACT_THRESHOLD_MMHG || fitted >= CONTACT_THRESHOLD_MMHG {
                s2 += (fitted - recd).powi(2);
                cnt += 1;
            }
        }
        rms_mmhg.push((s2 / cnt.max(1) as f64).sqrt());
    }
    Ok(MapFit {
        surface,
        seated_mass_kg: m_s,
        map_load_n,
        load_scale,
        sink_offsets_m: g,
        tissue_scale: scale,
        residuals,
        rms_mmhg,
        thickness_bounded,
        clearance_bounded,
    })
}
