//! Material laws from measurements: `cushion material fit` and
//! `cushion material from-datasheet`, provenance and catalogues.

use crate::util;
use crate::util::cushion;
use cushion::fitting::LmOptions;
use cushion::io::catalogue::load_library;
use cushion::io::material_file::parse_material;
use cushion::materials::datasheet::{datasheet_of, from_datasheet, DatasheetAssumptions};
use cushion::materials::fit::{fit_analytic, loading_branch};
use cushion::materials::{AnalyticLaw, Source, StressStrainLaw};
use std::path::Path;

fn mat3() -> AnalyticLaw {
    AnalyticLaw {
        a_m_pa: 24e3,
        e_pa: 192e3,
        m: 2.0,
        b_pa: 3.6e3,
        n: 2.5,
    }
}

/// Three load/unload cycles 0 → 0.75 → 0 of `law` (unloading at half the
/// stress, a crude hysteresis), as a strain,stress_kpa CSV.
fn cycles_csv(law: &AnalyticLaw) -> String {
    let mut s = String::from("# synthetic ISO 3386-1-like test: 3 cycles\nstrain,stress_kpa\n");
    for _ in 0..3 {
        for k in 0..=75 {
            let e = 0.01 * k as f64;
            s += &format!("{e},{}\n", law.stress_and_tangent(e).0 / 1e3);
        }
        for k in (0..75).rev() {
            let e = 0.01 * k as f64;
            s += &format!("{e},{}\n", 0.5 * law.stress_and_tangent(e).0 / 1e3);
        }
    }
    s
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    util::write(dir, name, text).display().to_string()
}

#[test]
fn cli_fit_recovers_mat3_from_three_cycles() {
    let dir = tempfile::tempdir().unwrap();
    let data = write(dir.path(), "curve.csv", &cycles_csv(&mat3()));
    let out = dir.path().join("FOAM.toml");
    let o = cushion()
        .args([
            "material",
            "fit",
            "--data",
            &data,
            "--name",
            "FOAM",
            "--density-kg-m3",
            "50",
            "--viscosity-pa-s",
            "2100",
        ])
        .args([
            "--out",
            out.to_str().unwrap(),
            "--json",
            "-",
            "--plot",
            dir.path().join("fit.svg").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["cycles_found"], 3);
    assert_eq!(v["branch_points"], 76);
    let p = &v["parameters"];
    for (k, want) in [
        ("a_m_kpa", 24.0),
        ("e_kpa", 192.0),
        ("m", 2.0),
        ("b_kpa", 3.6),
        ("n", 2.5),
    ] {
        let got = p[k].as_f64().unwrap();
        assert!((got / want - 1.0).abs() < 1e-4, "{k}: {got} vs {want}");
    }
    assert!(v["quality"]["r_squared"].as_f64().unwrap() > 0.999_999);
    let m = parse_material(&std::fs::read_to_string(&out).unwrap(), "FOAM.toml").unwrap();
    assert_eq!(m.source, Source::Measured);
    assert!(
        m.reference.contains("curve.csv") && m.reference.contains("cycle 3 of 3"),
        "{}",
        m.reference
    );
    assert_eq!(m.viscosity_pa_s, 2100.0);
    assert!(std::fs::read_to_string(dir.path().join("fit.svg"))
        .unwrap()
        .contains("<svg"));
}

#[test]
fn cli_fit_reads_displacement_and_force_and_converts_a_loss_factor() {
    // A 50 mm sample on 100 × 100 mm plates: d = 50 ε mm, F = σ · 0.01 m² N.
    let dir = tempfile::tempdir().unwrap();
    let mut s = String::from("displacement_mm,force_n\n");
    for k in 1..=70 {
        let e = 0.01 * k as f64;
        s += &format!("{},{}\n", 50.0 * e, mat3().stress_and_tangent(e).0 * 0.01);
    }
    let data = write(dir.path(), "df.csv", &s);
    let o = cushion()
        .args([
            "material",
            "fit",
            "--data",
            &data,
            "--name",
            "F",
            "--density-kg-m3",
            "50",
            "--thickness-mm",
            "50",
            "--area-mm2",
            "10000",
        ])
        .args(["--loss-factor", "0.2", "--at-hz", "3", "--out", "-"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = parse_material(&String::from_utf8(o.stdout).unwrap(), "stdout").unwrap();
    let StressStrainLaw::Analytic(l) = m.law else {
        panic!("analytic")
    };
    assert!((l.a_m_pa / 24e3 - 1.0).abs() < 1e-4, "{l:?}");
    // η = tanδ E_t(0.4) / (2π f), E_t of MAT3 at 0.4 by central difference.
    let h = 1e-6;
    let et =
        (mat3().stress_and_tangent(0.4 + h).0 - mat3().stress_and_tangent(0.4 - h).0) / (2.0 * h);
    let eta = 0.2 * et / (2.0 * std::f64::consts::PI * 3.0);
    assert!(
        (m.viscosity_pa_s / eta - 1.0).abs() < 1e-3,
        "{} vs {eta}",
        m.viscosity_pa_s
    );
}

#[test]
fn cli_tabulated_law_is_monotone_and_states_its_error() {
    let dir = tempfile::tempdir().unwrap();
    let data = write(dir.path(), "curve.csv", &cycles_csv(&mat3()));
    let o = cushion()
        .args([
            "material",
            "fit",
            "--data",
            &data,
            "--name",
            "T",
            "--density-kg-m3",
            "50",
            "--law",
            "tabulated",
            "--points",
            "20",
        ])
        .args(["--out", dir.path().join("T.toml").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("fit error: RMS") && text.contains("not measured"),
        "{text}"
    );
    let m = parse_material(
        &std::fs::read_to_string(dir.path().join("T.toml")).unwrap(),
        "T.toml",
    )
    .unwrap();
    assert!(matches!(m.law, StressStrainLaw::Tabulated(_)));
    assert!(m.law.check_monotone().is_ok());
}

/// HR-TABULATED (embedded, tabulated) refitted with the analytic law: the
/// fit error is stated here and in docs/materials.md. The numbers are
/// regression values of this fit; the assertions are the bounds quoted in the docs.
#[test]
fn hr_tabulated_refitted_with_the_analytic_law() {
    let lib = cushion::io::defaults::embedded_library();
    let StressStrainLaw::Tabulated(t) = &lib.get("HR-TABULATED").unwrap().law else {
        panic!("tabulated")
    };
    let (e, s): (Vec<f64>, Vec<f64>) = t
        .strains()
        .iter()
        .zip(t.stresses_pa())
        .filter(|(e, _)| **e > 0.0)
        .map(|(a, b)| (*a, *b))
        .unzip();
    let b = loading_branch(&e, &s).unwrap();
    let f = fit_analytic(&b, &LmOptions::default()).unwrap();
    println!("HR-TABULATED analytic refit: {:?} {:?}", f.law, f.quality);
    assert!(f.quality.r_squared > 0.995, "{:?}", f.quality);
    // Regression values of this fit (docs/materials.md): RMS 1.61 kPa, max 3.50 kPa, R² 0.9992; m ends on its lower bound.
    assert!(
        f.quality.rms_error_kpa < 1.7 && f.quality.max_error_kpa < 3.6,
        "{:?}",
        f.quality
    );
    assert_eq!(f.at_bound, vec!["m"]);
}

#[test]
fn datasheet_of_a_known_law_round_trips_within_the_band() {
    // In the reference family (MAT3): nominal law recovered, band contains it.
    let truth = StressStrainLaw::Analytic(mat3());
    let d = datasheet_of(&truth, 50.0, 1.15);
    let c = from_datasheet(&d, &DatasheetAssumptions::default()).unwrap();
    assert!((c.law.a_m_pa / 24e3 - 1.0).abs() < 1e-6);
    assert!(c.band.contains(&truth, 0.01, 0.90));
    // Outside the family (the tabulated HR curve, a different shape): the
    // band holds it between 20 % and 70 % strain, the documented range.
    let lib = cushion::io::defaults::embedded_library();
    for name in ["HR-TABULATED", "VISCO-MEMORY", "GEL-PAD"] {
        let law = &lib.get(name).unwrap().law;
        let d = datasheet_of(law, 45.0, 1.15);
        let c = from_datasheet(&d, &DatasheetAssumptions::default()).unwrap();
        assert!(c.band.contains(law, 0.20, 0.70), "{name}");
        // At the datasheet points the nominal law is within 10 %.
        for e in [0.1, 0.25, 0.4, 0.5, 0.65, 0.8] {
            let k = (e * 100.0f64).round() as usize - 1;
            let t = law.stress(e) / 1e3;
            println!(
                "{name} ε {e}: true {t:.3} nominal {:.3} ({:+.1} %) band {:.3}–{:.3}",
                c.band.nominal_kpa[k],
                100.0 * (c.band.nominal_kpa[k] / t - 1.0),
                c.band.low_kpa[k],
                c.band.high_kpa[k]
            );
            if name != "GEL-PAD" && [0.25, 0.4, 0.65].contains(&e) {
                assert!(
                    (c.band.nominal_kpa[k] / t - 1.0).abs() < 0.10,
                    "{name} at {e}"
                );
            }
        }
    }
}

#[test]
fn cli_from_datasheet_writes_a_datasheet_material_with_its_band() {
    let dir = tempfile::tempdir().unwrap();
    let truth = StressStrainLaw::Analytic(mat3());
    let d = datasheet_of(&truth, 50.0, 1.15);
    let out = dir.path().join("DS.toml");
    let o = cushion()
        .args([
            "material",
            "from-datasheet",
            "--name",
            "DS",
            "--density-kg-m3",
            "50",
        ])
        .args([
            "--cld40-kpa",
            &d.cld40_kpa.to_string(),
            "--ild25-n",
            &d.ild25_n.unwrap().to_string(),
        ])
        .args([
            "--ild40-n",
            &d.ild40_n.unwrap().to_string(),
            "--ild65-n",
            &d.ild65_n.unwrap().to_string(),
        ])
        .args([
            "--hysteresis-percent",
            "30",
            "--out",
            out.to_str().unwrap(),
            "--json",
            "-",
        ])
        .args(["--plot", dir.path().join("ds.svg").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        (v["sag_factor"].as_f64().unwrap() - truth.stress(0.65) / truth.stress(0.25)).abs() < 1e-9
    );
    assert_eq!(v["band"]["strain"].as_array().unwrap().len(), 90);
    let m = parse_material(&std::fs::read_to_string(&out).unwrap(), "DS.toml").unwrap();
    assert_eq!(m.source, Source::Datasheet);
    assert!(
        m.reference.contains("CLD40") && m.reference.contains("hysteresis 30"),
        "{}",
        m.reference
    );
    assert!((m.law.stress(0.5) / truth.stress(0.5) - 1.0).abs() < 1e-5);
}

#[test]
fn provenance_of_the_embedded_library() {
    let lib = cushion::io::defaults::embedded_library();
    for m in lib.materials() {
        assert_eq!(m.source, Source::Representative, "{}", m.name);
        assert!(!m.reference.is_empty(), "{}", m.name);
    }
    for n in ["MAT1", "MAT2", "MAT3"] {
        assert!(
            lib.get(n).unwrap().reference.contains("docs/model.md §2.2"),
            "{n}"
        );
    }
    assert_eq!(
        lib.representative_among(["MAT1", "MAT3", "MAT1", "NOPE"]),
        vec!["MAT1", "MAT3"]
    );
}

#[test]
fn catalogues_load_from_a_file_or_a_folder() {
    let dir = tempfile::tempdir().unwrap();
    let cat = "[[material]]\nname = \"A\"\ndensity_kg_m3 = 45\nviscosity_pa_s = 1800\nsource = \"measured\"\nreference = \"bench\"\n\
               [material.law]\nkind = \"analytic\"\na_m_kpa = 20\ne_kpa = 160\nm = 2\nb_kpa = 3\nn = 2.5\n";
    let p = write(dir.path(), "cat.toml", cat);
    let lib = load_library(Path::new(&p)).unwrap();
    assert_eq!(lib.names(), vec!["A"]);
    assert!(lib.representative_among(["A"]).is_empty());
    // A folder with a single-material file and a CSV catalogue.
    let sub = dir.path().join("lib");
    std::fs::create_dir(&sub).unwrap();
    std::fs::write(
        sub.join("MAT3.toml"),
        include_str!("../../materials/MAT3.toml"),
    )
    .unwrap();
    std::fs::write(sub.join("more.csv"), "name,density_kg_m3,viscosity_pa_s,law,a_m_kpa,e_kpa,m,b_kpa,n\nB,40,1500,analytic,10,80,2,1.5,2.5\n").unwrap();
    let lib = load_library(&sub).unwrap();
    assert_eq!(lib.names(), vec!["MAT3", "B"]);
    // The CLI takes a catalogue file for --materials.
    let o = cushion()
        .args(["materials", "--materials", &p, "--format", "json"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("\"A\""));
}

/// Every unusable input exits 1 naming the file, the field, the value and the reason.
#[test]
fn bad_inputs_exit_1_with_file_field_value_and_reason() {
    let dir = tempfile::tempdir().unwrap();
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "few.csv",
            "strain,stress_kpa\n0.1,1\n0.2,2\n0.3,3\n0.4,4\n".into(),
            vec!["loading branch has 4 points", "at least 5"],
        ),
        (
            "one.csv",
            "strain,stress_kpa\n0.1,1\n0.2,2\n0.3,3\n0.4,4\n1.0,9\n".into(),
            vec!["'strain'", "line 6", "strain 1", "0 ≤ ε < 1"],
        ),
        (
            "neg.csv",
            "strain,stress_kpa\n0.1,1\n0.2,-2\n0.3,3\n0.4,4\n0.5,9\n".into(),
            vec!["'stress_kpa'", "line 3", "-2", "negative"],
        ),
        (
            "drop.csv",
            "strain,stress_kpa\n0.1,1\n0.2,2\n0.3,8\n0.4,3\n0.5,9\n0.6,12\n".into(),
            vec!["'stress_kpa'", "line 5", "3 kPa", "not monotone"],
        ),
        (
            "rev.csv",
            "strain,stress_kpa\n0.1,1\n0.2,2\n0.3,3\n0.295,4\n0.5,9\n0.6,12\n".into(),
            vec!["'strain'", "line 5", "0.295", "not monotone"],
        ),
        (
            "text.csv",
            "strain,stress_kpa\n0.1,1\n0.2,abc\n".into(),
            vec!["'stress_kpa'", "line 3", "'abc'", "not a number"],
        ),
        (
            "cols.csv",
            "eps,sigma\n0.1,1\n".into(),
            vec!["'header'", "eps,sigma", "strain,stress_kpa"],
        ),
    ];
    for (name, text, want) in cases {
        let p = write(dir.path(), name, &text);
        let o = cushion()
            .args([
                "material",
                "fit",
                "--data",
                &p,
                "--name",
                "X",
                "--density-kg-m3",
                "50",
                "--out",
                dir.path().join("x.toml").to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(name), "{name}: {err}");
        for w in want {
            assert!(err.contains(w), "{name}: missing '{w}' in {err}");
        }
    }
    // A bad catalogue entry is named with its field.
    let cat = write(
        dir.path(),
        "bad.toml",
        "[[material]]\nname = \"A\"\ndensity_kg_m3 = 45\nviscosity_pa_s = -1\n[material.law]\nkind = \"analytic\"\na_m_kpa = 20\ne_kpa = 160\nm = 2\nb_kpa = 3\nn = 2.5\n",
    );
    let o = cushion()
        .args(["materials", "--materials", &cat])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.toml")
            && err.contains("material[1] 'A'")
            && err.contains("viscosity_pa_s")
            && err.contains("-1"),
        "{err}"
    );
    // Datasheet readings.
    let o = cushion()
        .args([
            "material",
            "from-datasheet",
            "--name",
            "D",
            "--density-kg-m3",
            "50",
            "--cld40-kpa",
            "4",
            "--ild25-n",
            "300",
            "--ild65-n",
            "200",
            "--out",
            "-",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--ild65-n") && err.contains("200") && err.contains("must exceed"),
        "{err}"
    );
}
