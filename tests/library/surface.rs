//! The whole-seat surface model (docs/surface.md): the paper's strip
//! embedded as a surface, the area scaling of cells, the reference surface's
//! calibration, symmetry, conservation and the pitch convergence study.

use cushion::contact::harmonic::HarmonicOptions;
use cushion::contact::nonlinear::harmonic_response;
use cushion::contact::statics::solve_static;
use cushion::contact::{ContactSystem, LinearModel};
use cushion::io::defaults::{
    embedded_library, reference_design, reference_design_names, reference_occupant,
    reference_surface, reference_surface_design, reference_surface_design_names,
    reference_surface_shape,
};
use cushion::occupant::TissueColumn;
use cushion::surface::shape::STRIP_DEPTH_M;
use cushion::surface::simulate::{run_surface, Band};
use cushion::surface::system::{strip_band_share, surface_system};
use cushion::surface::{OccupantSurface, SurfaceDesign, SurfaceGrid, Symmetry};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The strip as a surface of one row of 12 × 48 mm cells gives the strip
/// model's results bit for bit: static forces and sink, the linearised
/// resonance and peak, and nonlinear first harmonics, for all seven cushions.
#[test]
fn the_strip_as_a_surface_is_the_strip_for_the_seven_cushions() {
    let occ = reference_occupant();
    let lib = embedded_library();
    let surface = OccupantSurface::from_strip(&occ);
    for name in reference_design_names() {
        let strip = reference_design(name).unwrap();
        let d = SurfaceDesign::extruded(&strip, surface.grid, occ.column_pitch_m);
        let a = ContactSystem::new(&occ, &strip, &lib).unwrap();
        let b = surface_system(&surface, &d, &lib).unwrap();
        let (sa, sb) = (solve_static(&a).unwrap(), solve_static(&b).unwrap());
        assert_eq!(sa.x2_m.to_bits(), sb.x2_m.to_bits(), "{name}: sink");
        for i in 0..13 {
            assert_eq!(
                sa.column_forces_n[i].to_bits(),
                sb.column_forces_n[i].to_bits(),
                "{name}: column {}",
                i + 1
            );
        }
        let (la, lb) = (LinearModel::new(&a, &sa), LinearModel::new(&b, &sb));
        let (ra, rb) = (
            la.sweep(0.25, 20.0, 0.25).unwrap(),
            lb.sweep(0.25, 20.0, 0.25).unwrap(),
        );
        assert_eq!(ra, rb, "{name}: linear sweep");
        let opts = HarmonicOptions::default();
        for f in [2.0, 5.0] {
            let (ha, hb) = (
                harmonic_response(&a, &sa, f, &opts).unwrap(),
                harmonic_response(&b, &sb, f, &opts).unwrap(),
            );
            assert_eq!(
                ha.column_first_harmonic_n, hb.column_first_harmonic_n,
                "{name} at {f} Hz"
            );
        }
    }
}

/// The strip cut into four 12 mm rows (each cell a quarter of a strip
/// column: F0/4, tissue damping/4, foam masses and dashpots by area) carries
/// what the strip carries: per strip column the four cells' forces sum to
/// the strip column's force, and the sink and the resonance are the strip's,
/// to 1e-12 relative (1e-9 N for the forces, from the solvers' tolerances).
#[test]
fn a_strip_split_into_rows_of_smaller_cells_is_the_strip() {
    let occ = reference_occupant();
    let lib = embedded_library();
    let grid = SurfaceGrid {
        lateral_pitch_m: 0.012,
        fore_aft_pitch_m: 0.012,
        columns: 13,
        rows: 4,
        symmetry: Symmetry::Half,
    };
    let cells: Vec<Option<TissueColumn>> = (0..grid.n_cells())
        .map(|k| {
            let c = occ.columns[k % 13];
            Some(TissueColumn {
                f0_n: c.f0_n / 4.0,
                ..c
            })
        })
        .collect();
    let surface =
        OccupantSurface::from_cells("split", &occ, occ.strip_fraction, grid, &cells, 1.0, 0.024)
            .unwrap();
    for name in reference_design_names() {
        let strip = reference_design(name).unwrap();
        let a = ContactSystem::new(&occ, &strip, &lib).unwrap();
        let d = SurfaceDesign::extruded(&strip, grid, 0.012);
        let b = surface_system(&surface, &d, &lib).unwrap();
        let (sa, sb) = (solve_static(&a).unwrap(), solve_static(&b).unwrap());
        assert!(
            rel(sb.x2_m, sa.x2_m) < 1e-12,
            "{name}: sink {} vs {}",
            sb.x2_m,
            sa.x2_m
        );
        for i in 0..13 {
            let sum: f64 = (0..4).map(|r| sb.column_forces_n[r * 13 + i]).sum();
            assert!(
                (sum - sa.column_forces_n[i]).abs() < 1e-9,
                "{name} column {}: {sum} vs {}",
                i + 1,
                sa.column_forces_n[i]
            );
        }
        let ra = LinearModel::new(&a, &sa)
            .total_force_resonance(0.25, 20.0, 0.25)
            .unwrap();
        let rb = LinearModel::new(&b, &sb)
            .total_force_resonance(0.25, 20.0, 0.25)
            .unwrap();
        assert_eq!(ra.peak_frequency_hz(), rb.peak_frequency_hz(), "{name}");
        assert!(
            rel(rb.peak(), ra.peak()) < 1e-10,
            "{name}: {} vs {}",
            rb.peak(),
            ra.peak()
        );
    }
}

/// The reference surface embeds the strip: at the default 12 mm pitch the
/// four rows of the 48 mm band through the tuberosities carry exactly the
/// strip's T⁰, D⁰ and F0 per area in its 13 columns.
#[test]
fn the_band_through_the_tuberosities_is_the_strip() {
    let occ = reference_occupant();
    let s = reference_surface();
    let g = s.grid;
    let a_strip = occ.column_area_m2();
    let mut rows_seen = 0;
    for r in 0..g.rows {
        let y = g.fore_aft_centre_m(r);
        if (y - s.tuberosity_from_back_m).abs() >= 0.5 * STRIP_DEPTH_M {
            continue;
        }
        rows_seen += 1;
        for c in 0..13 {
            let i = s
                .column_of_cell(g.index(r, c))
                .expect("the band is covered");
            let (cell, col) = (s.occupant.columns[i], occ.columns[c]);
            assert_eq!(
                cell.thickness_m,
                col.thickness_m,
                "row {} column {}",
                r + 1,
                c + 1
            );
            assert_eq!(
                cell.clearance_m,
                col.clearance_m,
                "row {} column {}",
                r + 1,
                c + 1
            );
            let (fa, fb) = (cell.f0_n / g.cell_area_m2(), col.f0_n / a_strip);
            assert!(
                rel(fa, fb) < 1e-12,
                "row {} column {}: {fa} vs {fb}",
                r + 1,
                c + 1
            );
        }
    }
    assert_eq!(rows_seen, 4);
}

/// The cross-section through the tuberosities of a design extruded from the
/// paper's shaped-3mat is the paper's strip: the reference occupant's `T⁰`
/// and `D⁰` and shaped-3mat's materials and thicknesses over its 13 columns,
/// bit for bit, from a row inside the 48 mm band.
#[test]
fn the_section_through_the_tuberosities_is_the_strip() {
    let occ = reference_occupant();
    let s = reference_surface();
    let d = reference_surface_design("surface-shaped-3mat").unwrap();
    let strip = reference_design("shaped-3mat").unwrap();
    let sec = cushion::surface::section::tuberosity_section(&s, &d)
        .unwrap()
        .unwrap();
    let y = s.grid.fore_aft_centre_m(sec.row);
    assert!((y - s.tuberosity_from_back_m).abs() < 0.5 * STRIP_DEPTH_M);
    assert!(sec.columns.len() >= 13, "{} cells", sec.columns.len());
    let want = strip.thicknesses_m(&occ);
    let got = sec.design.thicknesses_m(&sec.occupant);
    for c in 0..13 {
        let (cell, col) = (sec.occupant.columns[c], occ.columns[c]);
        assert_eq!(cell.thickness_m, col.thickness_m, "column {}", c + 1);
        assert_eq!(cell.clearance_m, col.clearance_m, "column {}", c + 1);
        for (l, layer) in strip.layers.iter().enumerate() {
            assert_eq!(
                sec.design.layers[l].materials[c],
                layer.materials[c],
                "layer {} column {}",
                l + 1,
                c + 1
            );
            assert_eq!(got[l][c], want[l][c], "layer {} column {}", l + 1, c + 1);
        }
    }
    // The section is drawn as the strip's cross-section is.
    cushion::report::contact_plots::layout_svg("section", &sec.occupant, &sec.design, None)
        .unwrap();
}

/// On the stiff seat, the 48 mm band through the tuberosities carries the
/// paper's 60 % of the load (±5 %), and the shipped thigh clearance is the
/// calibration's root (to 0.05 mm).
#[test]
fn the_stiff_seat_band_carries_sixty_percent() {
    let (shape, grid) = reference_surface_shape();
    let share = shape.stiff_seat_band_share(grid).unwrap();
    assert!((share - 0.60).abs() <= 0.05, "share {share}");
    let d = shape
        .calibrate_thigh_clearance(grid, 0.60, 0.0, 0.02)
        .unwrap()
        .unwrap();
    assert!(
        (d - shape.thigh_clearance_m).abs() < 5e-5,
        "calibrated {d} m vs shipped {} m",
        shape.thigh_clearance_m
    );
    // With the band at 60 %, the pelvis sinks as far as on the strip (11.85 mm, docs/model.md §2.4).
    let surface = shape.on(grid).unwrap();
    let stiff = reference_surface_design("surface-stiff").unwrap();
    let sys = surface_system(&surface, &stiff, &embedded_library()).unwrap();
    let st = solve_static(&sys).unwrap();
    assert!(
        (-st.x2_m * 1e3 - 11.85).abs() < 0.02,
        "sink {} mm",
        -st.x2_m * 1e3
    );
}

/// Static forces sum to the weight of the half seat (½ · 51.6 kg · g) on
/// every reference surface design, and the map's load is the whole seat's.
#[test]
fn static_forces_sum_to_the_weight_on_every_surface_design() {
    let s = reference_surface();
    let lib = embedded_library();
    let w = 0.5 * 51.6 * 9.81;
    for name in reference_surface_design_names() {
        let d = reference_surface_design(name).unwrap();
        let run = run_surface(&s, &d, &lib, 0.8, None).unwrap();
        let sum: f64 = run.statics.column_forces_n.iter().sum();
        assert!(rel(sum, w) < 1e-9, "{name}: {sum} vs {w}");
        let m = run.measures.expect("contact");
        assert!(
            rel(m.load_n, 2.0 * w) < 1e-9,
            "{name}: map load {}",
            m.load_n
        );
        assert!((m.thigh_load_share + m.buttock_load_share - 1.0).abs() < 1e-12);
    }
}

/// The full (unmirrored) seat of the reference shape gives the half seat's
/// results: the same sink, and the same whole-seat map cell for cell.
#[test]
fn the_full_seat_is_the_mirrored_half_seat() {
    let (shape, grid) = reference_surface_shape();
    let full_grid = grid.mirrored();
    let (half, full) = (shape.on(grid).unwrap(), shape.on(full_grid).unwrap());
    assert_eq!(full.occupant.n_columns(), 2 * half.occupant.n_columns());
    let lib = embedded_library();
    let strip = reference_design("shaped-3mat").unwrap();
    let dh = SurfaceDesign::extruded(&strip, grid, 0.012);
    let df = SurfaceDesign::extruded(&strip, full_grid, 0.012);
    let band = Some(Band {
        f_min_hz: 0.25,
        f_max_hz: 20.0,
        f_step_hz: 0.25,
    });
    let (rh, rf) = (
        run_surface(&half, &dh, &lib, 0.8, band).unwrap(),
        run_surface(&full, &df, &lib, 0.8, band).unwrap(),
    );
    assert!(rel(rh.report.sink_mm, rf.report.sink_mm) < 1e-9);
    for (a, b) in rh.map.pressures_kpa.iter().zip(&rf.map.pressures_kpa) {
        assert!((a - b).abs() < 1e-9 * (1.0 + a), "{a} vs {b}");
    }
    let (lh, lf) = (rh.linear.unwrap(), rf.linear.unwrap());
    assert_eq!(
        lh.seat_resonance.peak_frequency_hz(),
        lf.seat_resonance.peak_frequency_hz()
    );
}

/// Convergence under the pitch (docs/surface.md §7): on the stiff seat and
/// on shaped-3mat, the sink and the band's share at the default 12 mm pitch
/// lie within 3 % of their values at 6 mm (24 mm is 10 % off on the stiff
/// seat's sink, which is why it is not the default). (The
/// outline is sampled at cell centres, so the values jitter by about 1 %
/// from one pitch to the next rather than converging monotonically; the
/// study in docs/surface.md gives 24 to 3 mm.)
#[test]
fn measures_converge_as_the_pitch_is_halved() {
    let (shape, base) = reference_surface_shape();
    let lib = embedded_library();
    let at = |p: f64, design: &str| {
        let grid = SurfaceGrid {
            lateral_pitch_m: p,
            fore_aft_pitch_m: p,
            columns: (0.240 / p).round() as usize,
            rows: (0.456 / p).round() as usize,
            ..base
        };
        let s = shape.on(grid).unwrap();
        let d = SurfaceDesign::extruded(&reference_design(design).unwrap(), grid, 0.012);
        let sys = surface_system(&s, &d, &lib).unwrap();
        let st = solve_static(&sys).unwrap();
        (
            -st.x2_m,
            strip_band_share(&s, &st.column_forces_n, STRIP_DEPTH_M),
        )
    };
    for design in ["stiff", "shaped-3mat"] {
        let (b, c) = (at(0.012, design), at(0.006, design));
        for (what, x12, x6) in [("sink", b.0, c.0), ("band share", b.1, c.1)] {
            assert!(
                rel(x12, x6) < 0.03,
                "{design} {what}: 12 mm {x12} vs 6 mm {x6}"
            );
        }
    }
}

/// The reference surface at 24 mm (152 cells under the body) and its grid.
fn reference_surface_24mm() -> (OccupantSurface, SurfaceGrid) {
    let (shape, base) = reference_surface_shape();
    let grid = SurfaceGrid {
        lateral_pitch_m: 0.024,
        fore_aft_pitch_m: 0.024,
        columns: 10,
        rows: 19,
        ..base
    };
    (shape.on(grid).unwrap(), grid)
}

/// The harmonic-balance curve on the whole seat (docs/harmonic-balance.md):
/// on the reference surface at 24 mm (152 cells) with shaped-3mat extruded,
/// the curve is complete, passes its harmonic test, and at every fourth point
/// the steady cycle integrated in time has the same first harmonic, max and
/// min in every cell within 0.5 % of the curve's peak.
#[test]
fn harmonic_balance_on_a_surface_agrees_with_time_integration() {
    use cushion::contact::harmonic_balance::{hb_curve, HbOptions, HbStatus, StabilityMode};
    use cushion::contact::nonlinear::HarmonicStart;
    let (s, grid) = reference_surface_24mm();
    let lib = embedded_library();
    let d = SurfaceDesign::extruded(&reference_design("shaped-3mat").unwrap(), grid, 0.012);
    let sys = surface_system(&s, &d, &lib).unwrap();
    let st = solve_static(&sys).unwrap();
    let o = HbOptions {
        stability: StabilityMode::Off,
        ..Default::default()
    };
    let c = hb_curve(&sys, &st, 0.25, 20.0, &o).unwrap();
    assert_eq!(c.status, HbStatus::Complete);
    assert!(c.harmonic_check.at_resonance.unwrap() <= o.harmonic_tol);
    let peak = c
        .points
        .iter()
        .map(|p| p.peak_first_harmonic_n)
        .fold(0.0, f64::max);
    let ti = HarmonicOptions {
        start: HarmonicStart::LinearSteadyState,
        ..Default::default()
    };
    let mut compared = 0;
    for p in c.points.iter().step_by(4) {
        let t = harmonic_response(&sys, &st, p.f_hz, &ti).unwrap();
        for i in 0..sys.n_columns() {
            for (what, hb, time) in [
                (
                    "first harmonic",
                    p.column_first_harmonic_n[i],
                    t.column_first_harmonic_n[i],
                ),
                ("max", p.column_max_n[i], t.column_max_n[i]),
                ("min", p.column_min_n[i], t.column_min_n[i]),
            ] {
                assert!(
                    (hb - time).abs() <= 5e-3 * peak,
                    "{} Hz, cell {}: {what} {hb} (hb) vs {time} (time), peak {peak}",
                    p.f_hz,
                    i + 1
                );
            }
        }
        compared += 1;
    }
    assert!(compared >= 5, "{compared} points compared");
}

/// The total contact force's first harmonic of the time integration
/// (`HarmonicResult::total_first_harmonic_n`, the seat's nonlinear
/// resonance measure) is the linearised model's `|Σ_k F̂_k|` in the limit of
/// a tiny input: on the reference surface at 24 mm (152 cells) with
/// flat-3mat extruded and on the stiff seat, at a = 0.01 m/s² and 2, 4 and
/// 8 Hz, per unit input within 0.2 %. The phasors are summed, not the
/// magnitudes: the sum of the cells' first harmonics is larger by more
/// than that wherever the cells move out of phase, and is checked to be
/// no smaller.
#[test]
fn the_seat_first_harmonic_is_the_linear_total_force_at_small_amplitude() {
    use cushion::contact::nonlinear::HarmonicStart;
    let (s, grid) = reference_surface_24mm();
    let lib = embedded_library();
    let a = 0.01;
    let ti = HarmonicOptions {
        amplitude_ms2: a,
        start: HarmonicStart::LinearSteadyState,
        ..Default::default()
    };
    for design in [
        SurfaceDesign::extruded(&reference_design("flat-3mat").unwrap(), grid, 0.012),
        SurfaceDesign::extruded(&reference_design("stiff").unwrap(), grid, 0.012),
    ] {
        let sys = surface_system(&s, &design, &lib).unwrap();
        let st = solve_static(&sys).unwrap();
        let lm = LinearModel::new(&sys, &st);
        for f in [2.0, 4.0, 8.0] {
            let t = harmonic_response(&sys, &st, f, &ti).unwrap();
            let linear = lm.total_force_amplitude(f);
            let nonlinear = t.total_first_harmonic_n / a;
            assert!(
                rel(nonlinear, linear) <= 2e-3,
                "{} at {f} Hz: {nonlinear} (time integration) vs {linear} (linear)",
                design.design.name
            );
            let summed: f64 = t.column_first_harmonic_n.iter().sum();
            assert!(summed >= t.total_first_harmonic_n * (1.0 - 1e-12));
        }
    }
}
