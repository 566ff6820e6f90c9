//! Occupant surfaces scaled to people (docs/surface.md §3, "Scaled
//! occupants") and surface designs evaluated over a population.

use cushion::io::defaults::{
    embedded_library, reference_occupant, reference_surface_design, reference_surface_shape,
};
use cushion::io::population_file::load_population;
use cushion::population::Anthropometry;
use cushion::surface::simulate::run_surface;
use cushion::surface::{scale_shape, SurfaceGrid, Symmetry};
use std::path::PathBuf;

fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The reference person's surface is the reference surface, cell for cell
/// and bit for bit, on the default grid.
#[test]
fn the_reference_person_gets_the_reference_surface_bit_for_bit() {
    let (shape, grid) = reference_surface_shape();
    let scaled = scale_shape(&shape, &Anthropometry::reference());
    assert_eq!(scaled.on(grid).unwrap(), shape.on(grid).unwrap());
}

/// On a 12 mm grid 600 mm deep, a cell is covered when its centre lies within
/// `b/2` of the centre line and `l` of the back (docs/surface.md §3): with
/// `b/2` = 187 mm, columns 1–16 (centres 6…186 mm); with `l` = 486 mm rows
/// 1–41 (centres 6…486 mm), 656 cells. A person of 548 mm buttock–popliteal
/// length (`λ = 548/486`, `l` = 548 mm) covers rows 1–46 (centre 546 mm;
/// 558 mm is beyond), 736 cells, and one of 441 mm rows 1–37 (centre 438 mm), 592.
#[test]
fn a_longer_person_covers_more_rows() {
    let (shape, _) = reference_surface_shape();
    let grid = SurfaceGrid {
        lateral_pitch_m: 0.012,
        fore_aft_pitch_m: 0.012,
        columns: 20,
        rows: 50,
        symmetry: Symmetry::Half,
    };
    for (bpl, rows) in [(486.0, 41), (548.0, 46), (441.0, 37)] {
        let a = Anthropometry {
            buttock_popliteal_length_mm: Some(bpl),
            ..Anthropometry::reference()
        };
        let s = scale_shape(&shape, &a).on(grid).unwrap();
        let covered_rows = s
            .cell_of_column
            .iter()
            .map(|&k| grid.row_column(k).0 + 1)
            .max()
            .unwrap();
        assert_eq!(covered_rows, rows, "{bpl} mm");
        assert_eq!(s.occupant.n_columns(), 16 * rows, "{bpl} mm");
    }
}

/// Every member of the shipped ANSUR II percentiles, scaled as a surface on
/// the default grid: the static forces of the half seat sum to
/// `½ · 0.75 · m_body · g` on two surface designs.
#[test]
fn scaled_surfaces_of_the_percentile_people_carry_their_weight() {
    let (shape, grid) = reference_surface_shape();
    let pop = load_population(
        &repo("designs/occupants/ansur2-percentiles.toml"),
        &reference_occupant(),
    )
    .unwrap();
    let lib = embedded_library();
    for m in &pop.members {
        assert!(m.anthropometry.buttock_popliteal_length_mm.is_some());
        let s = scale_shape(&shape, &m.anthropometry).on(grid).unwrap();
        let w = 0.5 * 0.75 * m.anthropometry.body_mass_kg * 9.81;
        for name in ["surface-stiff", "surface-shaped-3mat"] {
            let d = reference_surface_design(name).unwrap();
            let run = run_surface(&s, &d, &lib, 0.8, None).unwrap();
            let sum: f64 = run.statics.column_forces_n.iter().sum();
            assert!(rel(sum, w) < 1e-9, "{} on {name}: {sum} vs {w}", m.label);
        }
    }
}

/// Three people who cover different cells of the coarse grid below: with
/// 96 mm rows the short one (441 mm) and the reference (486 mm) cover rows
/// 1–5 (centres 48…432 mm), the long one (548 mm) rows 1–6 (528 mm).
const POPULATION: &str = "name = \"three\"\nsource = \"test\"\n\n\
[[member]]\nlabel = \"short\"\nbody_mass_kg = 55.0\nhip_breadth_mm = 340.0\nbuttock_popliteal_length_mm = 441.0\n\n\
[[member]]\nlabel = \"ref\"\nbody_mass_kg = 68.8\nhip_breadth_mm = 374.0\nbuttock_popliteal_length_mm = 486.0\n\n\
[[member]]\nlabel = \"long\"\nbody_mass_kg = 95.0\nhip_breadth_mm = 420.0\nbuttock_popliteal_length_mm = 548.0\n";

/// A population search over occupant surfaces against every design of its
/// space: 2 × 6 cells of 72 × 96 mm, the reference body covering 10, one
/// layer of MAT1 or MAT3 per cell (sets of 1 and 2: 2¹⁰ = 1,024 designs);
/// constraints loose enough that every design is feasible. Each design is
/// built as its surface design file (uncovered cells from the nearest
/// covered one) and solved for every member on that member's own covered
/// cells with the surface's static solver; the aggregate is the worst PMR.
/// The certified lower bound is at most the enumerated best, the best found
/// is at least it, and equals it when the gap is zero; every member's
/// forces sum to its half-seat weight. The QP stage is off (`[smooth] top =
/// 0`): its contoured designs lie outside the enumerated space.
#[test]
fn surface_population_search_against_every_design() {
    use cushion::contact::statics::solve_static;
    use cushion::search::surface::to_surface_design;
    use cushion::surface::system::surface_system;
    let dir = tempfile::tempdir().unwrap();
    let pop_file = dir.path().join("three.toml");
    std::fs::write(&pop_file, POPULATION).unwrap();
    for objective in ["worst", "mean"] {
        let spec = dir.path().join(format!("spec-{objective}.toml"));
        std::fs::write(
            &spec,
            format!(
                "name = \"sp\"\ntop_k = 2\nranking_size = 6\n[space]\nsurface = true\ngeometry = [\"flat\"]\nlayers = [1]\n\
                 materials = [\"MAT1\", \"MAT3\"]\nset_sizes = [1, 2]\n[space.grid]\nlateral_pitch_mm = 72\nfore_aft_pitch_mm = 96\n\
                 width_mm = 288\ndepth_mm = 576\n[constraints]\nmax_foam_strain = 0.99\nno_tissue_bottoming = false\nmax_sink_mm = 500\n[smooth]\ntop = 0\n\
                 [population]\nfile = \"three.toml\"\nobjective = \"{objective}\"\n"
            ),
        )
        .unwrap();
        let out = dir.path().join(format!("out-{objective}"));
        crate::util::cushion()
            .arg("search")
            .arg(&spec)
            .arg("--out")
            .arg(&out)
            .arg("--quiet")
            .assert()
            .success();
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("population.json")).unwrap())
                .unwrap();
        let cert = &v["certificate"];
        let best = cert["best"].as_f64().unwrap();
        let lower = cert["lower_bound"].as_f64().unwrap();
        let gap = cert["gap"].as_f64().unwrap();
        let top: cushion::search::space::Candidate =
            serde_json::from_value(v["ranking"][0]["candidate"].clone()).unwrap();

        let (shape, _) = reference_surface_shape();
        let grid = SurfaceGrid {
            lateral_pitch_m: 0.072,
            fore_aft_pitch_m: 0.096,
            columns: 2,
            rows: 6,
            symmetry: Symmetry::Half,
        };
        let search_surface = shape.on(grid).unwrap();
        assert_eq!(search_surface.occupant.n_columns(), 10);
        let lib = embedded_library();
        let index = |n: &str| lib.materials().iter().position(|m| m.name == n).unwrap() as u16;
        let (a, b) = (index("MAT1"), index("MAT3"));
        let pop = load_population(&pop_file, &shape.strip).unwrap();
        let members: Vec<_> = pop
            .members
            .iter()
            .map(|m| {
                let mut s = scale_shape(&shape, &m.anthropometry);
                s.name = m.label.clone();
                (s.on(grid).unwrap(), m.anthropometry.body_mass_kg)
            })
            .collect();
        let covered: Vec<usize> = members
            .iter()
            .map(|(s, _)| s.occupant.n_columns())
            .collect();
        assert_eq!(covered, vec![10, 10, 12], "the long member covers row 6");
        let mut enumerated = f64::INFINITY;
        for mask in 0u32..1 << 10 {
            let mut c = top.clone();
            c.upper_materials = (0..10)
                .map(|j| if mask & (1 << j) != 0 { b } else { a })
                .collect();
            let d = to_surface_design(&c, &search_surface, &lib, "b", "");
            let pmr: Vec<f64> = members
                .iter()
                .map(|(s, mass)| {
                    let st = solve_static(&surface_system(s, &d, &lib).unwrap()).unwrap();
                    let f = &st.column_forces_n;
                    let sum: f64 = f.iter().sum();
                    assert!(rel(sum, 0.5 * 0.75 * mass * 9.81) < 1e-9);
                    f.iter().copied().fold(0.0, f64::max) / (sum / f.len() as f64)
                })
                .collect();
            let agg = match objective {
                "worst" => pmr.iter().copied().fold(0.0, f64::max),
                _ => pmr.iter().sum::<f64>() / 3.0,
            };
            enumerated = enumerated.min(agg);
        }
        assert!(
            lower <= enumerated + 1e-9,
            "{objective}: bound {lower} > enumerated {enumerated}"
        );
        assert!(
            best >= enumerated - 1e-9,
            "{objective}: best {best} < enumerated {enumerated}"
        );
        if gap == 0.0 {
            assert!(
                rel(best, enumerated) < 1e-9,
                "{objective}: {best} vs {enumerated}"
            );
        }
        // On this space the candidates (the reference occupant's family
        // optima and ranking) hold the enumerated optimum (worst 3.84603,
        // mean 3.33394), though the certificate's gap is not 0 (2.1e-4 and
        // 0.78: the short member's bound is not its PMR on these designs).
        assert!(
            rel(best, enumerated) < 1e-9,
            "{objective}: {best} vs {enumerated}"
        );
        eprintln!(
            "{objective}: enumerated {enumerated}, best {best}, lower bound {lower}, gap {gap}"
        );
    }
}
