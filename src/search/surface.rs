//! The surface search (docs/search.md, "The surface search"): the strip's
//! search run over the cells of an occupant surface, and buildable regions
//! designs from its per-cell optimum.
//!
//! **Per cell.** An occupant surface's contact model is the strip's
//! occupant with one column per covered cell ([`OccupantSurface`]), each
//! cell's force depending only on the body's position and its own stack.
//! The exact stage's proof (docs/search.md, "The exact static stage and its
//! proof") uses nothing else: every column's drop `d_io(F)` is explicit,
//! continuous and increasing, the columns share one body position `Y`, and
//! the forces sum to the weight. So the search runs unchanged on the surface
//! occupant, with the cells as columns (`A = p_x p_y` per cell), and its
//! certificate is a certificate over per-cell material assignments of both
//! layers. Static PMR is `max_k F_k / mean_k F_k` over the covered cells:
//! every cell has the same area, so it is the pressure ratio of the map.
//! A candidate names the covered cells only; [`to_surface_design`] fills
//! the cells the body does not cover (which carry no load in any state)
//! from the nearest covered cell, so that the design file covers the grid.
//!
//! **Regions.** [`regions`] builds, from the best per-cell designs, layouts
//! of at most `K` rectangular pieces per layer (a base piece and `K − 1`
//! inserts), each at least `min_piece_mm` across in both directions, and
//! improves each piece's material by coordinate descent with the full
//! static solver. It is a heuristic: the result is the best regions design
//! found, reported with its gap to the per-cell lower bound (every regions
//! design is a per-cell design, so the per-cell bound bounds it).

use super::evaluate::{Evaluation, Origin};
use super::setup::SearchSetup;
use super::space::{allowed_materials, Candidate};
use super::spec::SearchSpec;
use super::state::SearchResult;
use crate::cushion::Design;
use crate::io::surface_search_file::PieceRect;
use crate::materials::MaterialLibrary;
use crate::surface::{OccupantSurface, SurfaceDesign, SurfaceGrid};
use serde::Serialize;

/// Column pitch of the paper's strip \[m\]: strip designs are extruded on
/// the surface's grid with it (each cell takes the strip column under its
/// lateral centre).
pub const STRIP_PITCH_M: f64 = 0.012;

/// `log10` of the designs in the space and of those in contexts pruned by
/// height, when the float counts of [`SearchSetup::designs_in_space`]
/// overflow (None otherwise). Under the per-cell rule a family of a
/// `k`-set on `ℓ` layers over `n` cells has
/// `N = Σ_{j=1..k} (−1)^{k−j} C(k, j) j^{ℓn}` members, so
///
/// ```text
/// log10 N = ℓ n log10 k + log10 Σ_j (−1)^{k−j} C(k, j) (j/k)^{ℓn}
/// ```
///
/// (the sum is 1 to within `k (1 − 1/k)^{ℓn}`), and the families' counts
/// add by log-sum-exp.
pub fn designs_log10(setup: &SearchSetup) -> Option<(f64, f64)> {
    let (all, pruned) = setup.designs_in_space;
    if all.is_finite() && pruned.is_finite() {
        return None;
    }
    let spec = &setup.spec;
    let n = setup.evaluator.occupant.n_columns() as f64;
    let m = allowed_materials(&spec.space, &setup.evaluator.library).len();
    let dmax_mm = setup
        .evaluator
        .occupant
        .columns
        .iter()
        .map(|c| c.clearance_m)
        .fold(0.0, f64::max)
        * 1e3;
    let binom = |a: usize, b: usize| -> f64 {
        (0..b).fold(1.0, |acc, i| acc * (a - i) as f64 / (i + 1) as f64)
    };
    let family_log10 = |k: usize, layers: usize| -> f64 {
        let e = layers as f64 * n;
        let kf = k as f64;
        let s: f64 = (1..=k)
            .map(|j| {
                let sign = if (k - j).is_multiple_of(2) { 1.0 } else { -1.0 };
                sign * binom(k, j) * (j as f64 / kf).powf(e)
            })
            .sum();
        e * kf.log10() + s.log10()
    };
    let add = |a: f64, b: f64| -> f64 {
        if a == f64::NEG_INFINITY {
            return b;
        }
        let (hi, lo) = if a > b { (a, b) } else { (b, a) };
        hi + (1.0 + 10f64.powf(lo - hi)).log10()
    };
    let (mut kept, mut tall) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for (ctx, height_mm) in super::space::contexts(&spec.space, dmax_mm) {
        for &k in &spec.space.set_sizes {
            if k > m {
                continue;
            }
            let l = family_log10(k, ctx.n_layers()) + binom(m, k).log10();
            if height_mm > spec.constraints.max_total_height_mm + 1e-9 {
                tall = add(tall, l);
            }
            kept = add(kept, l);
        }
    }
    Some((kept, tall))
}

/// For each cell of the grid, the occupant's column (covered cell) nearest
/// to it by the distance between cell centres (ties: the lowest column); a
/// covered cell is its own.
pub fn nearest_columns(surface: &OccupantSurface) -> Vec<usize> {
    let g = &surface.grid;
    let centre = |k: usize| {
        let (r, c) = g.row_column(k);
        (g.lateral_centre_m(c), g.fore_aft_centre_m(r))
    };
    let cols: Vec<(f64, f64)> = surface.cell_of_column.iter().map(|&k| centre(k)).collect();
    (0..g.n_cells())
        .map(|k| match surface.column_of_cell(k) {
            Some(i) => i,
            None => {
                let (x, y) = centre(k);
                let mut best = (f64::INFINITY, 0);
                for (i, &(cx, cy)) in cols.iter().enumerate() {
                    let d = (cx - x).powi(2) + (cy - y).powi(2);
                    if d < best.0 {
                        best = (d, i);
                    }
                }
                best.1
            }
        })
        .collect()
}

/// The strip designs `strips` extruded on `surface`'s grid
/// ([`SurfaceDesign::extruded`] at the strip's pitch) and laid on its
/// covered cells: the reference cushions a surface search reports beside
/// its ranking.
pub fn reference_designs(surface: &OccupantSurface, strips: &[Design]) -> Vec<Design> {
    strips
        .iter()
        .filter_map(|d| {
            SurfaceDesign::extruded(d, surface.grid, STRIP_PITCH_M)
                .on(surface)
                .ok()
        })
        .collect()
}

/// The surface design of candidate `c` of a surface search: each covered
/// cell takes its column's stack, every other cell the stack of the nearest
/// covered cell ([`nearest_columns`]).
pub fn to_surface_design(
    c: &Candidate,
    surface: &OccupantSurface,
    library: &MaterialLibrary,
    name: &str,
    description: &str,
) -> SurfaceDesign {
    let strip = c.to_design(name, description, library);
    let near = nearest_columns(surface);
    let layers = strip
        .layers
        .iter()
        .map(|l| crate::cushion::LayerSpec {
            materials: near.iter().map(|&i| l.materials[i].clone()).collect(),
            thickness_m: near.iter().map(|&i| l.thickness_m[i]).collect(),
        })
        .collect();
    SurfaceDesign {
        grid: surface.grid,
        design: Design { layers, ..strip },
    }
}

/// An insert of a regions layer: the cells of rows `rows.0..=rows.1` and
/// columns `columns.0..=columns.1` (0-based), of one material.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Insert {
    /// First and last row (0-based, from the back).
    pub rows: (usize, usize),
    /// First and last column (0-based).
    pub columns: (usize, usize),
    /// Material (library index).
    pub material: u16,
}

impl Insert {
    fn contains(&self, r: usize, c: usize) -> bool {
        (self.rows.0..=self.rows.1).contains(&r) && (self.columns.0..=self.columns.1).contains(&c)
    }
    fn overlaps(&self, o: &Insert) -> bool {
        self.rows.0 <= o.rows.1
            && o.rows.0 <= self.rows.1
            && self.columns.0 <= o.columns.1
            && o.columns.0 <= self.columns.1
    }
    fn union(&self, o: &Insert) -> Insert {
        Insert {
            rows: (self.rows.0.min(o.rows.0), self.rows.1.max(o.rows.1)),
            columns: (
                self.columns.0.min(o.columns.0),
                self.columns.1.max(o.columns.1),
            ),
            material: self.material,
        }
    }
}

/// One layer of a regions design: a base material everywhere outside the
/// inserts, which are disjoint rectangles.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RegionLayer {
    /// The base piece's material (library index).
    pub base: u16,
    /// The inserts.
    pub inserts: Vec<Insert>,
}

impl RegionLayer {
    /// Material of the cell at `r`, `c`.
    pub fn material(&self, r: usize, c: usize) -> u16 {
        self.inserts
            .iter()
            .find(|i| i.contains(r, c))
            .map_or(self.base, |i| i.material)
    }
    /// Pieces of the layer: the inserts and the connected parts of the base
    /// (4-connected cells of the grid outside every insert).
    pub fn pieces(&self, g: &SurfaceGrid) -> usize {
        self.inserts.len() + base_parts(self, g).len()
    }
}

/// The connected parts of a layer's base, each as its cells.
fn base_parts(layer: &RegionLayer, g: &SurfaceGrid) -> Vec<Vec<usize>> {
    let free: Vec<bool> = (0..g.n_cells())
        .map(|k| {
            let (r, c) = g.row_column(k);
            !layer.inserts.iter().any(|i| i.contains(r, c))
        })
        .collect();
    components(g, &free)
}

/// 4-connected components of the cells marked `on`, each sorted, in order of
/// their first cell.
fn components(g: &SurfaceGrid, on: &[bool]) -> Vec<Vec<usize>> {
    let mut seen = vec![false; on.len()];
    let mut out = Vec::new();
    for s in 0..on.len() {
        if !on[s] || seen[s] {
            continue;
        }
        seen[s] = true;
        let mut stack = vec![s];
        let mut comp = Vec::new();
        while let Some(k) = stack.pop() {
            comp.push(k);
            let (r, c) = g.row_column(k);
            let mut nb = Vec::with_capacity(4);
            if r > 0 {
                nb.push(g.index(r - 1, c));
            }
            if r + 1 < g.rows {
                nb.push(g.index(r + 1, c));
            }
            if c > 0 {
                nb.push(g.index(r, c - 1));
            }
            if c + 1 < g.columns {
                nb.push(g.index(r, c + 1));
            }
            for n in nb {
                if on[n] && !seen[n] {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        comp.sort_unstable();
        out.push(comp);
    }
    out
}

/// The least number of cells spanning `mm` at `pitch_m`: `⌈mm / p⌉` (at least 1).
fn cells_across(mm: f64, pitch_m: f64) -> usize {
    ((mm * 1e-3 / pitch_m) - 1e-9).ceil().max(1.0) as usize
}

/// Whether every piece of `layer` is at least `(mr, mc)` cells across in
/// both directions: the inserts by their sides, each part of the base by its
/// narrowest run of cells along a row or a column.
fn pieces_fit(layer: &RegionLayer, g: &SurfaceGrid, mr: usize, mc: usize) -> bool {
    if layer
        .inserts
        .iter()
        .any(|i| i.rows.1 + 1 - i.rows.0 < mr || i.columns.1 + 1 - i.columns.0 < mc)
    {
        return false;
    }
    let free = |r: usize, c: usize| !layer.inserts.iter().any(|i| i.contains(r, c));
    // Runs of base cells along each row and each column.
    for r in 0..g.rows {
        let mut run = 0;
        for c in 0..=g.columns {
            if c < g.columns && free(r, c) {
                run += 1;
            } else {
                if run > 0 && run < mc {
                    return false;
                }
                run = 0;
            }
        }
    }
    for c in 0..g.columns {
        let mut run = 0;
        for r in 0..=g.rows {
            if r < g.rows && free(r, c) {
                run += 1;
            } else {
                if run > 0 && run < mr {
                    return false;
                }
                run = 0;
            }
        }
    }
    true
}

/// A regions layout of one layer from per-cell materials `mats` (row-major,
/// every cell): the most used material as the base, each 4-connected group
/// of other cells an insert (its bounding box grown to `(mr, mc)` cells,
/// overlapping inserts merged, and an insert closer than `(mr, mc)` to the
/// grid's edge extended to it), the `k − 1` inserts covering most of the
/// other cells kept, each of the material most used inside it; inserts are
/// then dropped, smallest first, until every piece fits
/// (at least `(mr, mc)` cells across along every row and column) and the
/// layer has at most `k` pieces.
pub fn layout_layer(
    mats: &[u16],
    weight: &[bool],
    g: &SurfaceGrid,
    k: usize,
    mr: usize,
    mc: usize,
) -> RegionLayer {
    let majority = |cells: &mut dyn Iterator<Item = usize>| -> Option<u16> {
        let mut counts: std::collections::BTreeMap<u16, usize> = Default::default();
        for c in cells {
            *counts.entry(mats[c]).or_default() += 1 + 3 * weight[c] as usize;
        }
        counts
            .into_iter()
            .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
            .map(|(m, _)| m)
    };
    let base = majority(&mut (0..mats.len())).unwrap_or(0);
    let other: Vec<bool> = mats.iter().map(|&m| m != base).collect();
    let grow = |lo: usize, hi: usize, min: usize, n: usize| -> (usize, usize) {
        let (mut lo, mut hi) = (lo, hi);
        while hi + 1 - lo < min.min(n) {
            if lo > 0 && (hi + 1 >= n || (hi - lo) % 2 == 0) {
                lo -= 1;
            } else {
                hi += 1;
            }
        }
        // No sliver of base between the insert and the edge.
        if lo > 0 && lo < min {
            lo = 0;
        }
        if hi + 1 < n && n - 1 - hi < min {
            hi = n - 1;
        }
        (lo, hi)
    };
    let mut rects: Vec<Insert> = components(g, &other)
        .iter()
        .map(|comp| {
            let rc: Vec<(usize, usize)> = comp.iter().map(|&k| g.row_column(k)).collect();
            let r0 = rc.iter().map(|x| x.0).min().unwrap_or(0);
            let r1 = rc.iter().map(|x| x.0).max().unwrap_or(0);
            let c0 = rc.iter().map(|x| x.1).min().unwrap_or(0);
            let c1 = rc.iter().map(|x| x.1).max().unwrap_or(0);
            Insert {
                rows: grow(r0, r1, mr, g.rows),
                columns: grow(c0, c1, mc, g.columns),
                material: base,
            }
        })
        .collect();
    // Merge overlapping inserts until they are disjoint.
    loop {
        let mut merged = false;
        'outer: for a in 0..rects.len() {
            for b in a + 1..rects.len() {
                if rects[a].overlaps(&rects[b]) {
                    let u = rects[a].union(&rects[b]);
                    rects[a] = u;
                    rects.remove(b);
                    merged = true;
                    break 'outer;
                }
            }
        }
        if !merged {
            break;
        }
    }
    let cells_of = |i: &Insert| -> Vec<usize> {
        (i.rows.0..=i.rows.1)
            .flat_map(|r| (i.columns.0..=i.columns.1).map(move |c| (r, c)))
            .map(|(r, c)| g.index(r, c))
            .collect()
    };
    let mut scored: Vec<(usize, Insert)> = rects
        .into_iter()
        .filter_map(|mut i| {
            let cells = cells_of(&i);
            let m = majority(&mut cells.iter().copied().filter(|&c| other[c]))?;
            i.material = m;
            let w = cells.iter().filter(|&&c| other[c]).count();
            Some((w, i))
        })
        .collect();
    scored.sort_by(|a, b| {
        b.0.cmp(&a.0)
            .then((a.1.rows, a.1.columns).cmp(&(b.1.rows, b.1.columns)))
    });
    scored.truncate(k.saturating_sub(1));
    let mut layer = RegionLayer {
        base,
        inserts: scored.into_iter().map(|(_, i)| i).collect(),
    };
    while !layer.inserts.is_empty() && (!pieces_fit(&layer, g, mr, mc) || layer.pieces(g) > k) {
        layer.inserts.pop();
    }
    layer
}

/// A regions design: its layers' layouts, its candidate and its full static
/// evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct RegionsDesign {
    /// Per layer (top first), the layout.
    pub layers: Vec<RegionLayer>,
    /// The design (covered cells).
    #[serde(skip)]
    pub candidate: Candidate,
    /// Its full static evaluation.
    #[serde(skip)]
    pub evaluation: Evaluation,
    /// Static PMR by the full static solver.
    pub static_pmr: f64,
    /// Rank of the per-cell design it was made from.
    pub seed_rank: usize,
}

/// What the regions stage found.
#[derive(Debug, Clone, Serialize)]
pub struct RegionsOutcome {
    /// How the design was found, in words (a heuristic, not a proof).
    pub method: String,
    /// `space.max_pieces`.
    pub max_pieces: usize,
    /// `space.min_piece_mm` \[mm\].
    pub min_piece_mm: f64,
    /// The per-cell search's proven lower bound (static PMR): no regions
    /// design can be lower.
    pub per_cell_lower_bound: f64,
    /// The per-cell search's certified best (static PMR).
    pub per_cell_best: f64,
    /// The best feasible regions design found (None: none was feasible).
    pub best: Option<RegionsDesign>,
    /// `best − per_cell_lower_bound`: how far, at most, the regions design
    /// is from the per-cell optimum — the price of buildability, bounded.
    pub gap: Option<f64>,
    /// Full static solves made.
    pub evaluations: usize,
}

/// The candidate of regions layout `layers` on `surface`, in the context of `seed`.
fn layout_candidate(
    seed: &Candidate,
    layers: &[RegionLayer],
    surface: &OccupantSurface,
) -> Candidate {
    let g = &surface.grid;
    let mats = |l: &RegionLayer| -> Vec<u16> {
        surface
            .cell_of_column
            .iter()
            .map(|&k| {
                let (r, c) = g.row_column(k);
                l.material(r, c)
            })
            .collect()
    };
    let mut c = seed.clone();
    c.upper_materials = mats(&layers[0]);
    if let (Some(lower), Some(l)) = (c.lower.as_mut(), layers.get(1)) {
        lower.materials = mats(l);
    }
    c
}

/// Distinct materials of a layout.
fn distinct(layers: &[RegionLayer]) -> usize {
    let mut s: Vec<u16> = layers
        .iter()
        .flat_map(|l| std::iter::once(l.base).chain(l.inserts.iter().map(|i| i.material)))
        .collect();
    s.sort_unstable();
    s.dedup();
    s.len()
}

/// The regions stage (see the module docs): from each of the best
/// `seeds` feasible per-cell designs of `result` (by static PMR), a layout of
/// at most `space.max_pieces` pieces per layer ([`layout_layer`]), whose
/// piece materials are then improved one piece at a time (every material of
/// the space, at most `max(space.set_sizes)` distinct materials in the
/// design, the full static solver, best improvement first, ties to the
/// lower material index) until no piece improves; the best feasible result
/// over the seeds. Deterministic.
pub fn regions(
    setup: &SearchSetup,
    result: &SearchResult,
    surface: &OccupantSurface,
    seeds: usize,
) -> RegionsOutcome {
    use rayon::prelude::*;
    let spec: &SearchSpec = &setup.spec;
    let g = surface.grid;
    let k = spec.space.max_pieces;
    let mr = cells_across(spec.space.min_piece_mm, g.fore_aft_pitch_m);
    let mc = cells_across(spec.space.min_piece_mm, g.lateral_pitch_m);
    let mats = allowed_materials(&spec.space, &setup.evaluator.library);
    let max_set = spec.space.set_sizes.iter().copied().max().unwrap_or(3);
    let near = nearest_columns(surface);
    let covered: Vec<bool> = (0..g.n_cells())
        .map(|c| surface.column_of_cell(c).is_some())
        .collect();
    let mut rows: Vec<&super::state::RankedDesign> = result
        .ranking
        .iter()
        .filter(|r| r.evaluation.feasible() && r.evaluation.candidate.uniform_thickness())
        .collect();
    rows.sort_by(|a, b| {
        let (pa, pb) = (
            a.evaluation.objectives.statics.static_pmr,
            b.evaluation.objectives.statics.static_pmr,
        );
        pa.total_cmp(&pb).then(a.rank.cmp(&b.rank))
    });
    let mut evaluations = 0usize;
    let mut best: Option<RegionsDesign> = None;
    let better = |e: &Evaluation, than: Option<&Evaluation>| match than {
        None => e.feasible(),
        Some(t) => {
            e.feasible()
                && (!t.feasible()
                    || e.objectives.statics.static_pmr < t.objectives.statics.static_pmr - 1e-12)
        }
    };
    for row in rows.into_iter().take(seeds) {
        let seed = &row.evaluation.candidate;
        let mut per_layer = vec![seed.upper_materials.clone()];
        if let Some(l) = &seed.lower {
            per_layer.push(l.materials.clone());
        }
        let mut layers: Vec<RegionLayer> = per_layer
            .iter()
            .map(|m| {
                let grid_mats: Vec<u16> = near.iter().map(|&i| m[i]).collect();
                layout_layer(&grid_mats, &covered, &g, k, mr, mc)
            })
            .collect();
        let eval = |layers: &[RegionLayer]| {
            let c = layout_candidate(seed, layers, surface);
            setup.evaluator.evaluate_static(&c, Origin::Exact).0
        };
        let mut current = eval(&layers);
        evaluations += 1;
        loop {
            let mut improved = false;
            for l in 0..layers.len() {
                for p in 0..=layers[l].inserts.len() {
                    let trials: Vec<(u16, Vec<RegionLayer>)> = mats
                        .iter()
                        .filter_map(|&m| {
                            let mut t = layers.clone();
                            let slot = if p == 0 {
                                &mut t[l].base
                            } else {
                                &mut t[l].inserts[p - 1].material
                            };
                            if *slot == m {
                                return None;
                            }
                            *slot = m;
                            (distinct(&t) <= max_set).then_some((m, t))
                        })
                        .collect();
                    let evals: Vec<Evaluation> = trials.par_iter().map(|(_, t)| eval(t)).collect();
                    evaluations += evals.len();
                    let mut pick: Option<usize> = None;
                    for (i, e) in evals.iter().enumerate() {
                        let against = pick.map(|j| &evals[j]).unwrap_or(&current);
                        if better(e, Some(against)) {
                            pick = Some(i);
                        }
                    }
                    if let Some(i) = pick {
                        layers = trials[i].1.clone();
                        current = evals[i].clone();
                        improved = true;
                    }
                }
            }
            if !improved {
                break;
            }
        }
        if better(&current, best.as_ref().map(|b| &b.evaluation)) {
            best = Some(RegionsDesign {
                candidate: current.candidate.clone(),
                static_pmr: current.objectives.statics.static_pmr,
                evaluation: current,
                layers,
                seed_rank: row.rank,
            });
        }
    }
    let lb = result.certificate.lower_bound;
    RegionsOutcome {
        method: format!(
            "heuristic, not proven optimal: layouts of at most {k} rectangular pieces per layer from the {seeds} best per-cell designs, piece materials improved one at a time with the full static solver"
        ),
        max_pieces: k,
        min_piece_mm: spec.space.min_piece_mm,
        per_cell_lower_bound: lb,
        per_cell_best: result.certificate.best,
        gap: best.as_ref().map(|b| b.static_pmr - lb),
        best,
        evaluations,
    }
}

impl RegionsOutcome {
    /// The pieces of the best design, per layer (base material name, inserts),
    /// as [`crate::io::surface_search_file::surface_design_toml`] writes them.
    pub fn pieces(&self, library: &MaterialLibrary) -> Option<Vec<(String, Vec<PieceRect>)>> {
        let names = library.names();
        let b = self.best.as_ref()?;
        Some(
            b.layers
                .iter()
                .enumerate()
                .map(|(l, layer)| {
                    (
                        names[layer.base as usize].clone(),
                        layer
                            .inserts
                            .iter()
                            .enumerate()
                            .map(|(i, ins)| PieceRect {
                                name: format!("layer{}-insert{}", l + 1, i + 1),
                                rows: ins.rows,
                                columns: ins.columns,
                                material: names[ins.material as usize].clone(),
                            })
                            .collect(),
                    )
                })
                .collect(),
        )
    }
}
