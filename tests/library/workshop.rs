//! The workshop's files of surface designs (docs/workshop.md): pieces and
//! cutting list against hand counts and an independent volume sum, STL
//! solids under trimesh (`tests/validators/stl_check.py`: watertight,
//! outward, their volumes the cutting list's), the DXF under ezdxf's audit.

use cushion::io::defaults::{
    embedded_library, reference_surface, reference_surface_design, reference_surface_design_names,
};
use cushion::io::material_meta::embedded_material_meta;
use cushion::report::dxf_drawing::drawing_to_string;
use cushion::report::workshop::cutting::{surface_cutting_csv, surface_cutting_list};
use cushion::report::workshop::drawing::surface_drawing;
use cushion::report::workshop::stl::surface_stl_files;
use cushion::surface::pieces::SeatLayout;
use cushion::surface::{OccupantSurface, SurfaceDesign};

/// The cushion's foam volume summed straight from the design and the
/// occupant surface, not through the layout: each modelled cell counted
/// once per mirrored copy, its top layer raised by `D⁰` where shaped and
/// covered \[cm³\].
fn volume_by_hand(d: &SurfaceDesign, s: &OccupantSurface) -> f64 {
    let area_mm2 = d.grid.lateral_pitch_m * d.grid.fore_aft_pitch_m * 1e6;
    let shaped = d.design.geometry == cushion::cushion::Geometry::Shaped;
    let mut mm = 0.0;
    for (l, layer) in d.design.layers.iter().enumerate() {
        for k in 0..d.grid.n_cells() {
            let lift = match s.column_of_cell(k) {
                Some(i) if l == 0 && shaped => s.occupant.columns[i].clearance_m,
                _ => 0.0,
            };
            mm += (layer.thickness_m[k] + lift) * 1e3;
        }
    }
    d.grid.symmetry.mirror_factor() * area_mm2 * mm / 1e3
}

#[test]
fn the_insert_design_has_the_pieces_counted_by_hand() {
    let d = reference_surface_design("surface-tuberosity-insert").unwrap();
    let s = reference_surface();
    let layout = SeatLayout::new(&d, &s).unwrap();
    let pieces = layout.pieces();
    let list = surface_cutting_list(
        &layout,
        &pieces,
        &embedded_library(),
        &embedded_material_meta(),
    )
    .unwrap();
    let rows: Vec<(usize, &str, usize, usize)> = list
        .pieces
        .iter()
        .map(|p| (p.layer, p.material.as_str(), p.count, p.cells))
        .collect();
    // A 480 × 456 mm seat of 12 mm cells: 20 × 38 per half, 40 × 38 in all; the inserts
    // span lateral 48–96 mm (4 columns) and fore-aft 72–168 mm (8 rows).
    assert_eq!(
        rows,
        [
            (1, "MAT1", 1, 40 * 38 - 64),
            (1, "MAT2", 2, 32),
            (2, "MAT3", 1, 40 * 38)
        ]
    );
    let insert = &list.pieces[1];
    assert_eq!(
        (
            insert.x_min_mm,
            insert.x_max_mm,
            insert.y_min_mm,
            insert.y_max_mm
        ),
        (-96.0, -48.0, 72.0, 168.0)
    );
    assert_eq!(insert.area_cm2, 46.08);
    // The flat lower layer: 1520 cells × 1.44 cm² × 4 cm.
    assert_eq!(list.pieces[2].total_volume_cm3, 8755.2);
    assert_eq!(
        (
            list.pieces[2].thickness_min_mm,
            list.pieces[2].thickness_max_mm
        ),
        (40.0, 40.0)
    );
    let total = list.totals.last().unwrap();
    assert!(
        (total.total_volume_cm3 - volume_by_hand(&d, &s)).abs() < 0.15,
        "{} vs {}",
        total.total_volume_cm3,
        volume_by_hand(&d, &s)
    );
    // MAT foams are 50 kg/m³.
    assert!((total.total_mass_kg - 50.0 * total.total_volume_cm3 * 1e-6).abs() < 1e-3);
    let csv = surface_cutting_csv(&list).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3 + 3 + 1);
    assert!(
        csv.lines()
            .all(|l| !l.contains("0000") && !l.contains("9999")),
        "float noise:\n{csv}"
    );
}

#[test]
fn every_shipped_surface_design_cuts_to_its_volume_and_meshes_closed() {
    let s = reference_surface();
    let lib = embedded_library();
    let py = crate::util::validators("STL solids under trimesh, DXF under ezdxf");
    let dir = tempfile::tempdir().unwrap();
    for name in reference_surface_design_names() {
        let d = reference_surface_design(name).unwrap();
        let layout = SeatLayout::new(&d, &s).unwrap();
        let pieces = layout.pieces();
        let list = surface_cutting_list(&layout, &pieces, &lib, &[]).unwrap();
        let total = list.totals.last().unwrap().total_volume_cm3;
        let want = volume_by_hand(&d, &s);
        assert!(
            (total - want).abs() < 0.05 * list.pieces.len().max(1) as f64 + 0.05,
            "{name}: {total} vs {want}"
        );
        let files = surface_stl_files(&layout, &pieces);
        if d.design.layers.is_empty() {
            assert!(files.is_empty(), "{name}: the stiff seat has no foam");
            continue;
        }
        // One file per copy, plus the whole cushion.
        let copies: usize = list.pieces.iter().map(|p| p.count).sum();
        assert_eq!(files.len(), copies + 1, "{name}");
        let cushion = files.last().unwrap();
        assert!(
            (cushion.volume_cm3 - want).abs() < 1e-4 * want,
            "{name}: mesh {} vs {want}",
            cushion.volume_cm3
        );
        let Some(py) = &py else { continue };
        let sub = dir.path().join(name);
        std::fs::create_dir_all(&sub).unwrap();
        let paths: Vec<std::path::PathBuf> = files
            .iter()
            .map(|f| {
                let p = sub.join(&f.name);
                std::fs::write(&p, &f.bytes).unwrap();
                p
            })
            .collect();
        let args: Vec<&std::ffi::OsStr> = paths.iter().map(|p| p.as_os_str()).collect();
        let out = crate::util::run_validator(py, "stl_check.py", &args);
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        // Each piece's trimesh volume is its cutting-list volume (one copy).
        for p in &list.pieces {
            let prefix = format!("layer{}-piece{:02}-", p.layer, p.piece);
            let meshes: Vec<f64> = report
                .as_object()
                .unwrap()
                .iter()
                .filter(|(k, _)| k.starts_with(&prefix))
                .map(|(_, v)| v["volume_cm3"].as_f64().unwrap())
                .collect();
            assert_eq!(meshes.len(), p.count, "{name}: {prefix}");
            for v in meshes {
                assert!(
                    (v - p.volume_cm3).abs() < 0.06 + 1e-4 * v,
                    "{name} {prefix}: trimesh {v} cm³ vs cutting list {}",
                    p.volume_cm3
                );
            }
        }
        let whole = report["cushion.stl"]["volume_cm3"].as_f64().unwrap();
        assert!(
            (whole - total).abs() < 0.06 * copies as f64 + 1e-4 * whole,
            "{name}: trimesh {whole} vs {total}"
        );
        let dxf = sub.join("drawing.dxf");
        std::fs::write(
            &dxf,
            drawing_to_string(&surface_drawing(&layout, &pieces)).unwrap(),
        )
        .unwrap();
        crate::util::run_validator(py, "dxf_audit.py", &[dxf.as_os_str()]);
    }
}

#[test]
fn the_drawing_puts_each_piece_on_its_material_layer() {
    let d = reference_surface_design("surface-shaped-3mat").unwrap();
    let layout = SeatLayout::new(&d, &reference_surface()).unwrap();
    let pieces = layout.pieces();
    let drawing = surface_drawing(&layout, &pieces);
    let layers: Vec<String> = drawing.layers().map(|l| l.name.clone()).collect();
    for m in ["MAT1", "MAT2", "MAT3", "LABELS"] {
        assert!(layers.iter().any(|l| l == m), "{m} not in {layers:?}");
    }
    let mut closed = 0;
    for e in drawing.entities() {
        if let dxf::entities::EntityType::LwPolyline(p) = &e.specific {
            assert!(p.is_closed());
            assert!(["MAT1", "MAT2", "MAT3"].contains(&e.common.layer.as_str()));
            closed += 1;
        }
    }
    // Each copy's outline in the top views, at least one run per piece in the section.
    let copies: usize = pieces.iter().map(|p| p.count()).sum();
    assert!(
        closed >= 2 * copies - 1,
        "{closed} polylines for {copies} copies"
    );
}
