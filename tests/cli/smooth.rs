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
