//! The surface search (docs/search.md, "The surface search"): the
//! certificate against brute force on coarse grids (every per-cell design
//! of a small space solved by the full static solver), the design files it
//! writes, and the regions stage's layouts and bound.

use cushion::io::search_spec_file::{parse_spec, validate_spec};
use cushion::io::surface_file::parse_surface_design;
use cushion::io::surface_search_file::surface_design_toml;
use cushion::search::evaluate::Origin;
use cushion::search::space::{Candidate, Context};
use cushion::search::surface::{regions, to_surface_design};
use cushion::search::{run_search, NoObserver, RunOutcome, SearchResult, SearchSetup};
use cushion::surface::simulate::run_surface;
use cushion::surface::{OccupantSurface, SurfaceGrid, Symmetry};

/// The reference body shape on a grid of `columns × rows` cells of
/// `px × py` mm (half seat).
fn coarse(px: f64, py: f64, columns: usize, rows: usize) -> OccupantSurface {
    let (shape, _) = cushion::io::defaults::reference_surface_shape();
    shape
        .on(SurfaceGrid {
            lateral_pitch_m: px * 1e-3,
            fore_aft_pitch_m: py * 1e-3,
            columns,
            rows,
            symmetry: Symmetry::Half,
        })
        .unwrap()
}

fn setup(text: &str, surface: &OccupantSurface) -> SearchSetup {
    let lib = cushion::io::defaults::embedded_library();
    let spec = validate_spec(parse_spec(text, "test.toml").unwrap(), "test.toml", &lib).unwrap();
    assert!(spec.space.is_surface());
    let refs = cushion::search::surface::reference_designs(
        surface,
        &cushion::io::defaults::reference_designs(),
    );
    SearchSetup::new(spec, lib, surface.occupant.clone(), refs).unwrap()
}

fn run_to_end(s: &SearchSetup) -> SearchResult {
    let mut st = s.initial_state();
    match run_search(s, &mut st, &mut NoObserver).unwrap() {
        RunOutcome::Finished(r) => *r,
        other => panic!("expected the end, got {other:?}"),
    }
}

/// Every assignment of `mats` to `n` cells in `layers` layers, as candidates of `ctx`.
fn every_design(ctx: &Context, mats: &[u16], n: usize) -> Vec<Candidate> {
    let layers = ctx.n_layers();
    let k = mats.len() as u64;
    let total = k.pow((layers * n) as u32);
    (0..total)
        .map(|mut x| {
            let mut pick = || {
                let m = mats[(x % k) as usize];
                x /= k;
                m
            };
            let up: Vec<u16> = (0..n).map(|_| pick()).collect();
            let lo: Vec<u16> = if layers == 2 {
                (0..n).map(|_| pick()).collect()
            } else {
                vec![]
            };
            Candidate::new(ctx, &up, &lo)
        })
        .collect()
}

/// The least feasible static PMR over every design of the contexts, by the
/// full static solver, and the number of designs.
fn brute_force(s: &SearchSetup, contexts: &[Context], mats: &[u16]) -> (f64, usize) {
    use rayon::prelude::*;
    let n = s.evaluator.occupant.n_columns();
    let all: Vec<Candidate> = contexts
        .iter()
        .flat_map(|c| every_design(c, mats, n))
        .collect();
    let best = all
        .par_iter()
        .filter_map(|c| {
            let (e, _) = s.evaluator.evaluate_static(c, Origin::Exact);
            e.feasible().then_some(e.objectives.statics.static_pmr)
        })
        .reduce(|| f64::INFINITY, f64::min);
    (best, all.len())
}

fn indices(s: &SearchSetup, names: &[&str]) -> Vec<u16> {
    let lib = s.evaluator.library.names();
    names
        .iter()
        .map(|n| lib.iter().position(|x| x == n).unwrap() as u16)
        .collect()
}

/// Static PMR `max_k F_k / mean_k F_k` of the surface solver's forces.
fn pmr(forces: &[f64]) -> f64 {
    let max = forces.iter().cloned().fold(0.0, f64::max);
    max / (forces.iter().sum::<f64>() / forces.len() as f64)
}

fn check_certificate(
    s: &SearchSetup,
    surface: &OccupantSurface,
    r: &SearchResult,
    best: f64,
    count: usize,
) {
    let cert = &r.certificate;
    assert_eq!(cert.designs_in_space, count as f64, "{cert:?}");
    assert!(
        (cert.best - best).abs() < 1e-6,
        "certified {} vs brute force {best}",
        cert.best
    );
    assert!(cert.lower_bound <= best + 1e-9, "{cert:?}");
    assert!(cert.gap <= 1e-4, "{cert:?}");
    // The certified best is a ranked design, and its surface design file,
    // solved by the surface's own static solver, gives the same PMR.
    let row = r
        .ranking
        .iter()
        .find(|d| (d.evaluation.objectives.statics.static_pmr - cert.best).abs() < 1e-9)
        .expect("the optimum is ranked");
    let lib = &s.evaluator.library;
    let d = to_surface_design(&row.evaluation.candidate, surface, lib, "best", "");
    let text = surface_design_toml(&d, None, "test");
    let back = parse_surface_design(&text, "best.toml", None, &|_| None, Some(lib)).unwrap();
    assert_eq!(back, d, "the design file reads back");
    let run = run_surface(surface, &back, lib, 0.8, None).unwrap();
    assert!(
        (pmr(&run.statics.column_forces_n) - cert.best).abs() < 1e-9,
        "{} vs {}",
        pmr(&run.statics.column_forces_n),
        cert.best
    );
}

#[test]
fn certificate_holds_against_brute_force_on_a_coarse_grid_one_layer_three_foams() {
    // 3 × 3 cells of 60 × 96 mm, every one under the body: 3⁹ = 19,683
    // per-cell designs per geometry, flat and shaped, all solved.
    let surface = coarse(60.0, 96.0, 3, 3);
    let n = surface.occupant.n_columns();
    assert_eq!(n, 9);
    let text = r#"
        name = "surface-brute1"
        top_k = 1
        ranking_size = 5
        [space]
        surface = true
        geometry = ["flat", "shaped"]
        layers = [1]
        materials = ["MAT1", "MAT2", "MAT3"]
        set_sizes = [1, 2, 3]
        upper_thickness_mm = [40]
        [constraints]
        max_total_height_mm = 400
        [fidelity]
        candidates = 8
    "#;
    let s = setup(text, &surface);
    let r = run_to_end(&s);
    let mats = indices(&s, &["MAT1", "MAT2", "MAT3"]);
    let ctxs = [false, true].map(|shaped| Context {
        shaped,
        upper_thickness_um: 40_000,
        lower_thickness_um: None,
    });
    let (best, count) = brute_force(&s, &ctxs, &mats);
    assert_eq!(count, 2 * 3usize.pow(9));
    check_certificate(&s, &surface, &r, best, count);
}

#[test]
fn certificate_holds_against_brute_force_on_a_coarse_grid_two_layers() {
    // 3 × 2 cells of 60 × 96 mm, two layers of MAT1/MAT3 per cell:
    // 4⁶ = 4,096 designs per geometry, all solved.
    let surface = coarse(60.0, 96.0, 3, 2);
    let n = surface.occupant.n_columns();
    assert_eq!(n, 6);
    let text = r#"
        name = "surface-brute2"
        top_k = 1
        ranking_size = 5
        [space]
        surface = true
        geometry = ["flat", "shaped"]
        layers = [2]
        materials = ["MAT1", "MAT3"]
        set_sizes = [1, 2]
        upper_thickness_mm = [30]
        lower_thickness_mm = [40]
        [constraints]
        max_total_height_mm = 400
        [fidelity]
        candidates = 8
    "#;
    let s = setup(text, &surface);
    let r = run_to_end(&s);
    let mats = indices(&s, &["MAT1", "MAT3"]);
    let ctxs = [false, true].map(|shaped| Context {
        shaped,
        upper_thickness_um: 30_000,
        lower_thickness_um: Some(40_000),
    });
    let (best, count) = brute_force(&s, &ctxs, &mats);
    assert_eq!(count, 2 * 4usize.pow(6));
    check_certificate(&s, &surface, &r, best, count);
}

#[test]
fn regions_designs_obey_their_limits_and_the_per_cell_bound() {
    // 24 mm cells (152 under the body), one layer of MAT1–MAT3.
    let surface = coarse(24.0, 24.0, 10, 19);
    let text = r#"
        name = "surface-regions"
        top_k = 1
        ranking_size = 8
        [space]
        surface = true
        geometry = ["flat"]
        layers = [1, 2]
        materials = ["MAT1", "MAT2", "MAT3"]
        set_sizes = [2, 3]
        assignment = "regions"
        max_pieces = 3
        min_piece_mm = 48
        [fidelity]
        candidates = 8
    "#;
    let s = setup(text, &surface);
    let r = run_to_end(&s);
    let out = regions(&s, &r, &surface, 2);
    let best = out.best.as_ref().expect("a feasible regions design");
    let g = surface.grid;
    for l in &best.layers {
        assert!(l.pieces(&g) <= 3, "{l:?}");
        for i in &l.inserts {
            // 48 mm is two 24 mm cells.
            assert!(i.rows.1 + 1 - i.rows.0 >= 2 && i.columns.1 + 1 - i.columns.0 >= 2);
        }
        for (a, x) in l.inserts.iter().enumerate() {
            for y in &l.inserts[a + 1..] {
                let disjoint = x.rows.1 < y.rows.0
                    || y.rows.1 < x.rows.0
                    || x.columns.1 < y.columns.0
                    || y.columns.1 < x.columns.0;
                assert!(disjoint, "{x:?} {y:?}");
            }
        }
    }
    // A regions design is a per-cell design: the per-cell bound holds.
    assert!(best.static_pmr >= out.per_cell_lower_bound - 1e-9);
    assert!((out.gap.unwrap() - (best.static_pmr - out.per_cell_lower_bound)).abs() < 1e-12);
    // Its design file writes the pieces, and reads back as the same design.
    let lib = &s.evaluator.library;
    let pieces = out.pieces(lib).unwrap();
    let d = to_surface_design(&best.candidate, &surface, lib, "regions", "");
    let text = surface_design_toml(&d, Some(&pieces), "test");
    assert!(text.contains("[[region]]") || best.layers.iter().all(|l| l.inserts.is_empty()));
    let back = parse_surface_design(&text, "regions.toml", None, &|_| None, Some(lib)).unwrap();
    assert_eq!(back.design.layers, d.design.layers);
    let run = run_surface(&surface, &back, lib, 0.8, None).unwrap();
    assert!((pmr(&run.statics.column_forces_n) - best.static_pmr).abs() < 1e-9);
    // One piece per layer: homogeneous layers, never better than the bound.
    let mut one = s.spec.clone();
    one.space.max_pieces = 1;
    let lib2 = cushion::io::defaults::embedded_library();
    let s1 = SearchSetup::new(
        validate_spec(one, "test.toml", &lib2).unwrap(),
        lib2,
        surface.occupant.clone(),
        vec![],
    )
    .unwrap();
    let o1 = regions(&s1, &r, &surface, 2);
    let b1 = o1.best.unwrap();
    assert!(b1.layers.iter().all(|l| l.inserts.is_empty()));
    assert!(b1.static_pmr >= best.static_pmr - 1e-9 || b1.static_pmr >= out.per_cell_lower_bound);
}
