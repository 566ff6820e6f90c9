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
