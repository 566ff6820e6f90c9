//! The QP stage on a whole-seat design (`smooth::surface`): the stencil of
//! the grid against its definition, and the sequential QP against a brute
//! force over the thicknesses of a two-cell seat, on a coarse reference
//! surface the slope limit in both directions, the bounds and the
//! roughness held.

use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::io::defaults::{embedded_library, reference_design, reference_surface_shape};
use cushion::io::surface_file::{parse_occupant_surface, parse_surface_design};
use cushion::search::space::Candidate;
use cushion::smooth::surface::{smooth_surface, surface_stencil};
use cushion::smooth::SmoothOptions;
use cushion::surface::{SurfaceDesign, SurfaceGrid};

fn grid_toml(width_mm: f64, depth_mm: f64) -> String {
    format!("[grid]\nlateral_pitch_mm = 60\nfore_aft_pitch_mm = 60\nwidth_mm = {width_mm}\ndepth_mm = {depth_mm}\nsymmetry = \"half\"\n")
}

/// Two 60 mm cells of a half seat (240 mm wide, 60 mm deep), the outer one 2 mm
/// further from the body.
fn two_cells() -> cushion::surface::OccupantSurface {
    let text = format!(
        "name = \"two\"\nseated_mass_kg = 51.6\nload_fraction = 0.05\nmass_ratio = 7.6\nupper_body_fn_hz = 5\nupper_body_zeta = 0.475\n\
         tissue_exponent_r = 0.4\ntissue_damping_kpa_s_per_m = 86.8\ntuberosity_from_back_mm = 6\nthigh_from_mm = 100\n\
         thickness_mm = 20\nf0_kpa = 17.36\nclearance_mm = [[0, 2]]\n{}",
        grid_toml(240.0, 60.0)
    );
    parse_occupant_surface(&text, "two.toml", None).unwrap()
}

fn flat_design(grid: &str) -> SurfaceDesign {
    let text = format!("name = \"flat\"\ngeometry = \"flat\"\n{grid}\n[[layer]]\nthickness_mm = 40\nmaterial = \"MAT1\"\n");
    parse_surface_design(
        &text,
        "flat.toml",
        None,
        &reference_design,
        Some(&embedded_library()),
    )
    .unwrap()
}

#[test]
fn the_stencil_is_the_grid_neighbours_and_second_differences() {
    let (shape, _) = reference_surface_shape();
    let grid = SurfaceGrid {
        lateral_pitch_m: 0.024,
        fore_aft_pitch_m: 0.024,
        columns: 10,
        rows: 19,
        symmetry: cushion::surface::Symmetry::Half,
    };
    let s = shape.on(grid).unwrap();
    let st = surface_stencil(&s);
    let rc = |i: usize| grid.row_column(s.cell_of_column[i]);
    // Every pair is a lateral or fore-aft neighbour, each counted once, and
    // every such pair of covered cells is there.
    let mut want = 0;
    for a in 0..s.cell_of_column.len() {
        for b in 0..s.cell_of_column.len() {
            let ((ra, ca), (rb, cb)) = (rc(a), rc(b));
            if (ra == rb && cb == ca + 1) || (ca == cb && rb == ra + 1) {
                want += 1;
                assert!(st.pairs.contains(&(a, b)));
            }
        }
    }
    assert_eq!(st.pairs.len(), want);
    // A constant, and a ramp from back to front, have no roughness; a
    // lateral ramp has a kink at the centre line only (half seat: the
    // mirror image), one row per covered cell of column 0 with a covered
    // neighbour.
    let n = s.cell_of_column.len();
    assert_eq!(st.roughness(&vec![40.0; n]), 0.0);
    let fore_aft: Vec<f64> = (0..n).map(|i| 40.0 + 2.0 * rc(i).0 as f64).collect();
    assert!(st.roughness(&fore_aft) < 1e-12);
    let lateral: Vec<f64> = (0..n).map(|i| 40.0 + 2.0 * rc(i).1 as f64).collect();
    let kinks = (0..n)
        .filter(|&i| rc(i).1 == 0 && s.column_of_cell(grid.index(rc(i).0, 1)).is_some())
        .count();
    assert!((st.roughness(&lateral) - 2.0 * (kinks as f64).sqrt()).abs() < 1e-12);
}

/// The full static solve's merit `‖F − F̄‖² + λ‖D t‖²` of thicknesses `t`
/// on the two-cell seat, with the highest tissue compression ratio.
fn merit_by_hand(t: [f64; 2], lambda: f64) -> (f64, f64) {
    let s = two_cells();
    let mut d = flat_design(&grid_toml(240.0, 60.0));
    d.design.layers[0].thickness_m = vec![t[0] * 1e-3, t[1] * 1e-3];
    let strip = d.on(&s).unwrap();
    let sys = ContactSystem::new(&s.occupant, &strip, &embedded_library()).unwrap();
    let st = solve_static(&sys).unwrap();
    let f = &st.column_forces_n;
    let mean = 0.5 * (f[0] + f[1]);
    let misfit = (f[0] - mean).powi(2) + (f[1] - mean).powi(2);
    // The only roughness row: t_1 − t_0 (column 0 against its mirror image).
    (
        misfit + lambda * (t[1] - t[0]).powi(2),
        st.column_forces_n[0] / st.column_forces_n[1],
    )
}

#[test]
fn the_surface_qp_reaches_the_brute_force_optimum_of_two_cells() {
    let s = two_cells();
    let d = flat_design(&grid_toml(240.0, 60.0));
    let opts = SmoothOptions {
        allow_rougher: true,
        slope_limit_mm: Some(12.0),
        ..SmoothOptions::default()
    };
    let r = smooth_surface(&s, &d, &embedded_library(), &opts).unwrap();
    let got = r.result.final_point.merit;
    assert!(got < r.result.initial.merit, "{:?}", r.result.stop);
    // Brute force: every pair of thicknesses on a 0.5 mm grid within the
    // bounds (20–80 mm, the trust region's reach of ±12 mm from 40 mm) and
    // the slope limit, then on a 0.02 mm grid within ±1 mm of its best.
    let lambda = opts.lambda_n2_per_mm2;
    let search = |centre: [f64; 2], half: f64, step: f64| {
        let n = (2.0 * half / step).round() as i64;
        let mut best = (f64::INFINITY, centre);
        for a in 0..=n {
            for b in 0..=n {
                let t = [
                    centre[0] - half + a as f64 * step,
                    centre[1] - half + b as f64 * step,
                ];
                let inside = t
                    .iter()
                    .all(|&x| (20.0..=80.0).contains(&x) && (x - 40.0).abs() <= 12.0);
                if !inside || (t[1] - t[0]).abs() > 12.0 {
                    continue;
                }
                let m = merit_by_hand(t, lambda).0;
                if m < best.0 {
                    best = (m, t);
                }
            }
        }
        best
    };
    let coarse = search([40.0, 40.0], 12.0, 0.5);
    let (best, at) = search(coarse.1, 1.0, 0.02);
    eprintln!(
        "QP {got} at {:?}, brute force {best} at {at:?}",
        r.result.final_point.thickness_mm
    );
    let initial = r.result.initial.merit;
    assert!(
        got <= best + 1e-3 * initial,
        "QP {got} vs brute force {best} (from {initial})"
    );
    assert!(
        best <= got + 1e-3 * initial,
        "brute force {best} below the QP's {got}"
    );
    // The design written back is the one the loop ended on.
    let t: Vec<f64> = r.design.design.layers[0]
        .thickness_m
        .iter()
        .map(|m| m * 1e3)
        .collect();
    assert!((merit_by_hand([t[0], t[1]], lambda).0 - got).abs() < 1e-9 * initial.max(1.0));
}

#[test]
fn a_contoured_seat_is_smoothed_within_its_limits_in_both_directions() {
    let (shape, _) = reference_surface_shape();
    let grid = SurfaceGrid {
        lateral_pitch_m: 0.024,
        fore_aft_pitch_m: 0.024,
        columns: 10,
        rows: 19,
        symmetry: cushion::surface::Symmetry::Half,
    };
    let s = shape.on(grid).unwrap();
    let text = "name = \"flat\"\ngeometry = \"flat\"\n[grid]\nlateral_pitch_mm = 24\nfore_aft_pitch_mm = 24\nwidth_mm = 480\ndepth_mm = 456\nsymmetry = \"half\"\n\
         [[layer]]\nthickness_mm = 40\nmaterial = \"MAT1\"\n[[layer]]\nthickness_mm = 40\nmaterial = \"MAT3\"\n";
    let d = parse_surface_design(
        text,
        "flat.toml",
        None,
        &reference_design,
        Some(&embedded_library()),
    )
    .unwrap();
    let opts = SmoothOptions {
        allow_rougher: true,
        slope_limit_mm: Some(4.0),
        max_iterations: 4,
        ..SmoothOptions::default()
    };
    let r = smooth_surface(&s, &d, &embedded_library(), &opts).unwrap();
    let p = &r.result;
    assert!(p.steps.iter().any(|s| s.accepted), "{:?}", p.stop);
    assert!(p.final_point.pmr <= p.initial.pmr && p.final_point.cv <= p.initial.cv);
    // The slope limit between every pair of covered lateral and fore-aft
    // neighbours, checked on the grid; the bounds; uncovered cells unchanged.
    let top = &r.design.design.layers[0].thickness_m;
    let mut pairs = 0;
    for &k in &s.cell_of_column {
        let (row, c) = grid.row_column(k);
        for (r2, c2) in [(row, c + 1), (row + 1, c)] {
            if r2 < grid.rows && c2 < grid.columns && s.column_of_cell(grid.index(r2, c2)).is_some()
            {
                let dh = (top[grid.index(r2, c2)] - top[k]).abs() * 1e3;
                assert!(
                    dh <= 4.0 + 1e-6,
                    "cells {k} and {}: {dh} mm",
                    grid.index(r2, c2)
                );
                pairs += 1;
            }
        }
        assert!((20.0 - 1e-9..=80.0 + 1e-9).contains(&(top[k] * 1e3)));
    }
    assert!(pairs > 100, "{pairs}");
    for (k, &t) in top.iter().enumerate() {
        if s.column_of_cell(k).is_none() {
            assert_eq!(t, 0.040);
        }
    }
}

/// The surface search's QP stage (docs/search.md, "On the whole seat: the
/// contour in two dimensions"): on 48 mm cells, every smoothed design the
/// search keeps is the one `smooth_surface` makes of its source's design
/// file (to the micrometre a candidate keeps), holds the slope limit between every pair of covered lateral and
/// fore-aft neighbours (walked on the grid here, not through the stencil),
/// the thickness bounds and the height limit, and re-simulated as a surface
/// design has the static PMR the ranking reports, no higher than its source's.
#[test]
fn the_surface_search_smooths_over_the_grid() {
    use cushion::io::search_spec_file::{parse_spec, validate_spec};
    use cushion::search::surface::to_surface_design;
    use cushion::search::{run_search, NoObserver, RunOutcome, SearchSetup};
    use cushion::surface::simulate::run_surface;
    let (shape, _) = reference_surface_shape();
    let surface = shape
        .on(SurfaceGrid {
            lateral_pitch_m: 0.048,
            fore_aft_pitch_m: 0.048,
            columns: 5,
            rows: 10,
            symmetry: cushion::surface::Symmetry::Half,
        })
        .unwrap();
    let lib = embedded_library();
    let text = "name = \"s\"\ntop_k = 1\nranking_size = 8\n[space]\nsurface = true\ngeometry = [\"flat\"]\nlayers = [1, 2]\n\
                materials = [\"MAT1\", \"MAT2\", \"MAT3\"]\nset_sizes = [2]\nupper_thickness_mm = [40]\nlower_thickness_mm = [40]\n\
                [fidelity]\ncandidates = 4\n[smooth]\ntop = 2\n";
    let spec = validate_spec(parse_spec(text, "s.toml").unwrap(), "s.toml", &lib).unwrap();
    let mut setup = SearchSetup::new(spec, lib.clone(), surface.occupant.clone(), vec![]).unwrap();
    setup.set_stencil(surface_stencil(&surface)).unwrap();
    let mut state = setup.initial_state();
    let result = match run_search(&setup, &mut state, &mut NoObserver).unwrap() {
        RunOutcome::Finished(r) => *r,
        other => panic!("expected the end, got {other:?}"),
    };
    let sm = &setup.spec.smooth;
    let opts = SmoothOptions {
        lambda_n2_per_mm2: sm.lambda_n2_per_mm2,
        min_thickness_mm: sm.min_thickness_mm,
        max_thickness_mm: sm.max_thickness_mm,
        slope_limit_mm: Some(sm.slope_limit_mm),
        max_total_height_mm: setup.spec.constraints.max_total_height_mm,
        max_iterations: sm.max_iterations,
        densification_strain: setup.spec.constraints.max_foam_strain,
        ..SmoothOptions::default()
    };
    let g = surface.grid;
    let mut smoothed = 0;
    // The two best by score and the best by static PMR, each once (the best
    // by PMR may be one of the two).
    let sources: Vec<&Candidate> = state.smooth.iter().map(|r| &r.source).collect();
    assert!((2..=3).contains(&sources.len()), "{}", sources.len());
    assert!(sources
        .iter()
        .enumerate()
        .all(|(i, a)| sources[..i].iter().all(|b| b != a)));
    let best_pmr = state
        .linear
        .iter()
        .filter(|e| e.feasible() && e.origin == cushion::search::evaluate::Origin::Exact)
        .min_by(|a, b| {
            a.objectives
                .statics
                .static_pmr
                .total_cmp(&b.objectives.statics.static_pmr)
        })
        .unwrap();
    assert!(sources.contains(&&best_pmr.candidate));
    for rec in &state.smooth {
        let Some(c) = &rec.result else { continue };
        smoothed += 1;
        let source = to_surface_design(&rec.source, &surface, &lib, "source", "");
        let direct = smooth_surface(&surface, &source, &lib, &opts).unwrap();
        let design = to_surface_design(c, &surface, &lib, "smoothed", "");
        let height = |k: usize| -> f64 {
            design
                .design
                .layers
                .iter()
                .map(|l| l.thickness_m[k])
                .sum::<f64>()
                * 1e3
        };
        let mut pairs = 0;
        for r in 0..g.rows {
            for col in 0..g.columns {
                let k = g.index(r, col);
                if surface.column_of_cell(k).is_none() {
                    continue;
                }
                let top = design.design.layers[0].thickness_m[k];
                // Candidates hold thicknesses to the micrometre.
                let want = direct.design.design.layers[0].thickness_m[k];
                assert!(
                    (top - want).abs() <= 0.5e-6 + 1e-15,
                    "cell ({r}, {col}): {top} vs {want}"
                );
                assert!(
                    (0.020 - 1e-9..=0.080 + 1e-9).contains(&top),
                    "cell ({r}, {col}): {top}"
                );
                assert!(height(k) <= 120.0 + 1e-9);
                for (r2, c2) in [(r, col + 1), (r + 1, col)] {
                    if r2 < g.rows
                        && c2 < g.columns
                        && surface.column_of_cell(g.index(r2, c2)).is_some()
                    {
                        pairs += 1;
                        let dh = (height(g.index(r2, c2)) - height(k)).abs();
                        assert!(
                            dh <= sm.slope_limit_mm + 1e-6,
                            "({r}, {col})–({r2}, {c2}): {dh} mm"
                        );
                    }
                }
            }
        }
        assert!(pairs > 20, "{pairs} neighbour pairs");
        let pmr = |d: &cushion::surface::SurfaceDesign| {
            run_surface(&surface, d, &lib, 0.95, None)
                .unwrap()
                .statics
                .uniformity()
                .pmr
        };
        let row = result
            .ranking
            .iter()
            .find(|r| &r.evaluation.candidate == c)
            .expect("the smoothed design is ranked");
        let (after, before) = (pmr(&design), pmr(&source));
        assert!((after - row.evaluation.objectives.statics.static_pmr).abs() < 1e-9 * after);
        assert!(after <= before, "{after} > {before}");
    }
    assert!(smoothed >= 1, "the QP improved at least one design");
}
