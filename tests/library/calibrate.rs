//! `cushion calibrate`: known damping recovered from synthetic
//! transmissibilities made by the model itself, clean and noisy.

use crate::util;
use cushion::calibrate::{
    calibrate, model_transmissibility, with_damping, CalibrationSpec, MeasuredTransmissibility,
};
use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::io::defaults::reference_design;
use cushion::io::material_file::parse_material;
use cushion::io::transmissibility_csv::transmissibility_csv;
use cushion::materials::Source;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

fn system(name: &str) -> (ContactSystem, cushion::contact::statics::StaticSolution) {
    let sys = ContactSystem::new(
        &cushion::io::defaults::reference_occupant(),
        &reference_design(name).unwrap(),
        &cushion::io::defaults::embedded_library(),
    )
    .unwrap();
    let st = solve_static(&sys).unwrap();
    (sys, st)
}

fn grid() -> Vec<f64> {
    (2..=48).map(|k| 0.25 * k as f64).collect() // 0.5–12 Hz
}

/// The model's transmissibility with `scales` per material and tissue damping `tissue`.
fn synthetic(
    sys: &ContactSystem,
    st: &cushion::contact::statics::StaticSolution,
    scales: &[f64],
    tissue: Option<f64>,
    phase: bool,
) -> MeasuredTransmissibility {
    let f = grid();
    let h = model_transmissibility(&with_damping(sys, scales, tissue), st, &f);
    MeasuredTransmissibility {
        f_hz: f,
        modulus: h.iter().map(|c| c.norm()).collect(),
        phase_deg: phase.then(|| h.iter().map(|c| c.arg().to_degrees()).collect()),
    }
}

#[test]
fn one_scale_and_tissue_damping_recovered_from_clean_data() {
    let (sys, st) = system("flat-2mat");
    let n = sys.materials.len();
    let data = synthetic(&sys, &st, &vec![1.7; n], Some(80.0), true);
    let spec = CalibrationSpec {
        tissue_damping: true,
        ..Default::default()
    };
    let c = calibrate(&sys, &st, &data, &spec).unwrap();
    for m in &c.materials {
        assert!((m.scale / 1.7 - 1.0).abs() < 1e-4, "{m:?}");
        assert!((m.viscosity_pa_s / (1.7 * m.viscosity_before_pa_s) - 1.0).abs() < 1e-4);
    }
    assert!(
        (c.tissue_damping_ns_per_m.unwrap() / 80.0 - 1.0).abs() < 1e-3,
        "{:?}",
        c.tissue_damping_ns_per_m
    );
    assert!(
        c.rms_error < 1e-6 && c.initial_rms_error > 1e-3,
        "{} {}",
        c.rms_error,
        c.initial_rms_error
    );
}

#[test]
fn per_material_scales_recovered_from_clean_data() {
    let (sys, st) = system("flat-2mat");
    let names: Vec<String> = sys.materials.iter().map(|m| m.name.clone()).collect();
    assert_eq!(names.len(), 2, "{names:?}");
    let truth = [1.5, 0.6];
    let data = synthetic(&sys, &st, &truth, None, true);
    let spec = CalibrationSpec {
        per_material: true,
        ..Default::default()
    };
    let c = calibrate(&sys, &st, &data, &spec).unwrap();
    for (m, t) in c.materials.iter().zip(truth) {
        assert!((m.scale / t - 1.0).abs() < 1e-3, "{m:?} vs {t}");
    }
}

#[test]
fn noisy_modulus_gives_the_scale_within_the_noise() {
    // 3 % Gaussian noise on |H| only (no phase): the scale comes back within 10 %.
    let (sys, st) = system("shaped-3mat");
    let n = sys.materials.len();
    let mut data = synthetic(&sys, &st, &vec![2.5; n], None, false);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let nrm = Normal::new(0.0, 0.03).unwrap();
    for m in data.modulus.iter_mut() {
        *m *= 1.0 + nrm.sample(&mut rng);
    }
    let c = calibrate(&sys, &st, &data, &CalibrationSpec::default()).unwrap();
    let s = c.materials[0].scale;
    assert!((s / 2.5 - 1.0).abs() < 0.10, "scale {s}");
    assert!(!c.used_phase);
    // The residual is of the order of the noise (3 % of |H| ≤ 2.5).
    assert!(c.rms_error < 0.06, "{}", c.rms_error);
}

#[test]
fn stiff_seat_has_no_foam_to_calibrate() {
    let (sys, st) = system("stiff");
    let data = synthetic(&sys, &st, &[], Some(120.0), false);
    let e = calibrate(&sys, &st, &data, &CalibrationSpec::default()).unwrap_err();
    assert!(e.to_string().contains("no foam"), "{e}");
    let spec = CalibrationSpec {
        viscosity: false,
        tissue_damping: true,
        ..Default::default()
    };
    let c = calibrate(&sys, &st, &data, &spec).unwrap();
    assert!(
        (c.tissue_damping_ns_per_m.unwrap() / 120.0 - 1.0).abs() < 1e-3,
        "{:?}",
        c.tissue_damping_ns_per_m
    );
}

#[test]
fn cli_writes_fitted_values_plot_and_measured_materials() {
    let (sys, st) = system("flat-2mat");
    let n = sys.materials.len();
    let data = synthetic(&sys, &st, &vec![1.7; n], None, true);
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("measured.csv");
    std::fs::write(&csv, transmissibility_csv(&data)).unwrap();
    let out = dir.path().join("cal");
    let o = util::cushion()
        .args([
            "calibrate",
            "flat-2mat",
            "--transmissibility",
            csv.to_str().unwrap(),
            "--fit",
            "viscosity",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("calibration.json")).unwrap())
            .unwrap();
    assert!((v["materials"][0]["scale"].as_f64().unwrap() / 1.7 - 1.0).abs() < 1e-4);
    assert!(std::fs::read_to_string(out.join("transmissibility.svg"))
        .unwrap()
        .contains("<svg"));
    for m in sys.materials.iter() {
        let text = std::fs::read_to_string(out.join("materials").join(format!("{}.toml", m.name)))
            .unwrap();
        let back = parse_material(&text, "cal.toml").unwrap();
        assert_eq!(back.source, Source::Measured);
        assert!(
            back.reference.contains("measured.csv") && back.reference.contains("flat-2mat"),
            "{}",
            back.reference
        );
        assert!((back.viscosity_pa_s / (1.7 * m.viscosity_pa_s) - 1.0).abs() < 1e-4);
        assert!((back.law.stress(0.5) - m.law.stress(0.5)).abs() < 1e-6 * m.law.stress(0.5));
    }
    // Bad measured files exit 1 naming the file, field, line and value.
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "f_hz,modulus\n1,1.0\n2,-0.5\n3,1.0\n").unwrap();
    let o = util::cushion()
        .args([
            "calibrate",
            "flat-2mat",
            "--transmissibility",
            bad.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.csv")
            && err.contains("'modulus'")
            && err.contains("line 3")
            && err.contains("-0.5"),
        "{err}"
    );
    let o = util::cushion()
        .args([
            "calibrate",
            "flat-2mat",
            "--transmissibility",
            csv.to_str().unwrap(),
            "--fit",
            "stiffness",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("'stiffness'"));
}
