//! The QP thickness stage (`cushion smooth`): never rougher than the profile
//! it is given unless asked to trade, and its outcome said in words.

use cushion::io::defaults::{embedded_library, reference_design, reference_occupant};
use cushion::smooth::sqp::ROUGHNESS_TOLERANCE_MM;
use cushion::smooth::{smooth_design, SmoothOptions};

#[test]
fn never_rougher_than_the_input_unless_asked() {
    let occ = reference_occupant();
    let lib = embedded_library();
    for name in [
        "shaped-3mat",
        "shaped-2mat",
        "shaped-homogeneous",
        "flat-3mat",
        "flat-2mat",
        "flat-homogeneous",
    ] {
        let d = reference_design(name).unwrap();
        let r = smooth_design(&occ, &d, &lib, &SmoothOptions::default()).unwrap();
        let (i, f) = (&r.initial, &r.final_point);
        assert!(
            f.roughness_mm <= i.roughness_mm + ROUGHNESS_TOLERANCE_MM,
            "{name}: roughness {} → {} mm",
            i.roughness_mm,
            f.roughness_mm
        );
        assert!(f.pmr <= i.pmr && f.cv <= i.cv, "{name}");
        // The returned design is the reported end point.
        let t: Vec<f64> = r.design.thicknesses_m(&occ)[0]
            .iter()
            .map(|t| t * 1e3)
            .collect();
        assert!((cushion::smooth::roughness(&t) - f.roughness_mm).abs() < 1e-9);
    }
    // Asked to trade, the stage may make shaped-3mat rougher for uniformity
    // (regression values of this code: 3.24 → 5.82 mm, PMR 1.363 → below 1.25).
    let d = reference_design("shaped-3mat").unwrap();
    let trade = SmoothOptions {
        allow_rougher: true,
        ..SmoothOptions::default()
    };
    let r = smooth_design(&occ, &d, &lib, &trade).unwrap();
    assert!(r.final_point.roughness_mm > r.initial.roughness_mm + 1.0);
    let keep = smooth_design(&occ, &d, &lib, &SmoothOptions::default()).unwrap();
    assert!(r.final_point.pmr <= keep.final_point.pmr + 1e-12);
}

#[test]
fn smooth_says_what_happened_in_words() {
    let out = crate::util::cushion()
        .args(["smooth", "shaped-3mat", "--out", "-"])
        .assert()
        .success()
        .get_output()
        .clone();
    let log = String::from_utf8_lossy(&out.stderr);
    for internal in [
        "TrustRegionCollapsed",
        "Stalled",
        "MaxIterations",
        "QpFailed",
        "Solved",
    ] {
        assert!(!log.contains(internal), "'{internal}' in:\n{log}");
    }
    assert!(log.contains("result: "), "{log}");
    assert!(log.contains("never rougher than the input"), "{log}");
    let design = String::from_utf8_lossy(&out.stdout);
    assert!(design.contains("[[layer]]"), "{design}");
}

/// `cushion smooth` on a surface design writes a surface design (`--out -`)
/// whose top layer is the library's `smooth_surface` of it on the
/// reference body sampled on the design's grid, the log on standard error.
#[test]
fn smooth_takes_a_surface_design() {
    use cushion::io::surface_file::parse_surface_design;
    let dir = tempfile::tempdir().unwrap();
    let text = "name = \"flat48\"\ngeometry = \"flat\"\n[grid]\nlateral_pitch_mm = 48\nfore_aft_pitch_mm = 48\n\
                width_mm = 480\ndepth_mm = 480\nsymmetry = \"half\"\n[[layer]]\nthickness_mm = 40\nmaterial = \"MAT2\"\n";
    let p = crate::util::write(dir.path(), "flat48.toml", text);
    let out = crate::util::cushion()
        .arg("smooth")
        .arg(&p)
        .args(["--out", "-"])
        .assert()
        .success()
        .get_output()
        .clone();
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(log.contains("cells under the body"), "{log}");
    let lib = embedded_library();
    let written = parse_surface_design(
        &String::from_utf8_lossy(&out.stdout),
        "-",
        None,
        &reference_design,
        Some(&lib),
    )
    .unwrap();
    let input =
        parse_surface_design(text, "flat48.toml", None, &reference_design, Some(&lib)).unwrap();
    let (shape, _) = cushion::io::defaults::reference_surface_shape();
    let surface = shape.on(input.grid).unwrap();
    let direct =
        cushion::smooth::surface::smooth_surface(&surface, &input, &lib, &SmoothOptions::default())
            .unwrap();
    assert!(
        direct.result.steps.iter().any(|s| s.accepted),
        "the QP changes the design"
    );
    for (a, b) in written.design.layers[0]
        .thickness_m
        .iter()
        .zip(&direct.design.design.layers[0].thickness_m)
    {
        // The file holds thicknesses to the micrometre.
        assert!((a - b).abs() <= 0.5e-6 + 1e-15, "{a} vs {b}");
    }
    assert_eq!(written.grid, input.grid);
}
