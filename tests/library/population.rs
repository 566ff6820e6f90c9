//! Occupant scaling and populations (docs/occupants.md): the scaling identity,
//! the population file round trip, conservation for scaled occupants, the
//! shipped ANSUR II data against its README's percentile table, sampling
//! against the data's mass–breadth correlation, the sensitivity to the tissue
//! rule, and the command line's bad-input errors.

use crate::util::cushion;
use cushion::contact::statics::solve_static;
use cushion::contact::ContactSystem;
use cushion::io::anthropometry_csv::load_anthropometry_csv;
use cushion::io::defaults::{
    embedded_library, reference_design, reference_occupant, reference_surface_shape,
};
use cushion::io::population_file::{load_population, parse_population, population_to_toml};
use cushion::population::percentiles::percentile_people;
use cushion::population::sampling::sample_people;
use cushion::population::{
    scale_occupant, scale_occupant_with, Anthropometry, Population, Sex, Survey, TissueRule,
};
use std::path::{Path, PathBuf};

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn survey() -> Survey {
    load_anthropometry_csv(&repo("designs/occupants/ansur2-seated.csv")).unwrap()
}

fn shipped() -> Population {
    load_population(
        &repo("designs/occupants/ansur2-percentiles.toml"),
        &reference_occupant(),
    )
    .unwrap()
}

/// Pearson's r, written out here independently of the library's.
fn pearson(pairs: &[(f64, f64)]) -> f64 {
    let n = pairs.len() as f64;
    let (sx, sy) = pairs
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let cov: f64 = pairs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let vx: f64 = pairs.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let vy: f64 = pairs.iter().map(|(_, y)| (y - my).powi(2)).sum();
    cov / (vx * vy).sqrt()
}

#[test]
fn scaling_the_reference_to_itself_is_the_identity_bit_for_bit() {
    let r = reference_occupant();
    assert_eq!(scale_occupant(&r, &Anthropometry::reference()), r);
    // Also through a population, where only the name becomes the label.
    let p = Population::from_anthropometry(
        "p",
        "s",
        &r,
        vec![("ref".into(), Anthropometry::reference())],
    );
    let mut o = p.members[0].occupant.clone();
    o.name = r.name.clone();
    assert_eq!(o, r);
    // And through a population file that stores the reference anthropometry.
    let q = parse_population(&population_to_toml(&p), "p.toml", &r).unwrap();
    assert_eq!(q.members[0].occupant, p.members[0].occupant);
}

#[test]
fn population_files_round_trip() {
    let r = reference_occupant();
    let p = shipped();
    assert_eq!(p.len(), 6);
    assert_eq!(
        parse_population(&population_to_toml(&p), "a.toml", &r).unwrap(),
        p
    );
    // A sample, with interpolation-free values and labels naming the records.
    let s = Population::from_anthropometry(
        "s",
        "sample",
        &r,
        sample_people(&survey(), None, 40, 3).unwrap(),
    );
    assert_eq!(
        parse_population(&population_to_toml(&s), "b.toml", &r).unwrap(),
        s
    );
}

/// Static forces sum to the scaled weight `0.5 · 0.6 · 0.75 · m_body · g`,
/// computed here from the body mass alone.
#[test]
fn static_forces_carry_the_scaled_weight() {
    let lib = embedded_library();
    for design in ["stiff", "flat-homogeneous", "shaped-3mat"] {
        let d = reference_design(design).unwrap();
        for m in &shipped().members {
            let sys = ContactSystem::new(&m.occupant, &d, &lib).unwrap();
            let st = solve_static(&sys).unwrap();
            let total: f64 = st.column_forces_n.iter().sum();
            let weight = 0.5 * 0.6 * 0.75 * m.anthropometry.body_mass_kg * 9.81;
            assert!(
                (total - weight).abs() < 1e-6 * weight,
                "{design}, {}: {total} N vs {weight} N",
                m.label
            );
        }
    }
}

/// The shipped data reproduce the percentile table of the data's README
/// (`../shared/data/README.md`, quoted in docs/occupants.md), and so do the
/// shipped percentile people.
#[test]
fn percentiles_match_the_data_readme() {
    let table = [
        (Sex::Male, [64.4, 84.6, 110.7], [333.0, 378.0, 431.0]),
        (Sex::Female, [51.3, 66.8, 87.1], [348.0, 397.0, 456.0]),
    ];
    let s = survey();
    assert_eq!(s.people.len(), 6068);
    assert_eq!(s.select(Some(Sex::Male)).len(), 4082);
    assert_eq!(s.select(Some(Sex::Female)).len(), 1986);
    let pop = shipped();
    for (sex, mass, breadth) in table {
        let people = percentile_people(&s, Some(sex), &[5.0, 50.0, 95.0]).unwrap();
        for (k, (label, a)) in people.iter().enumerate() {
            assert!(
                (a.body_mass_kg - mass[k]).abs() <= 0.05,
                "{label}: {} kg vs {}",
                a.body_mass_kg,
                mass[k]
            );
            assert!(
                (a.hip_breadth_mm - breadth[k]).abs() <= 0.5,
                "{label}: {} mm vs {}",
                a.hip_breadth_mm,
                breadth[k]
            );
            let shipped = pop.members.iter().find(|m| &m.label == label).unwrap();
            assert_eq!(shipped.anthropometry, *a, "{label}");
        }
    }
}

/// The reference hip breadth (374 mm) is the median sitting hip breadth of
/// the ANSUR II adults within ±2.5 kg of the reference body mass 68.8 kg.
#[test]
fn reference_hip_breadth_comes_from_the_data() {
    let mut b: Vec<f64> = survey()
        .people
        .iter()
        .filter(|p| (p.body_mass_kg - 68.8).abs() <= 2.5)
        .map(|p| p.hip_breadth_mm)
        .collect();
    b.sort_by(f64::total_cmp);
    assert_eq!(b.len(), 729);
    assert_eq!(
        b[b.len() / 2],
        cushion::population::REFERENCE_HIP_BREADTH_MM
    );
}

/// The reference buttock–popliteal length (486 mm, the reference body
/// shape's length) is the median of the same 729 adults.
#[test]
fn reference_buttock_popliteal_length_comes_from_the_data() {
    let mut l: Vec<f64> = survey()
        .people
        .iter()
        .filter(|p| (p.body_mass_kg - 68.8).abs() <= 2.5)
        .map(|p| p.buttock_popliteal_length_mm.unwrap())
        .collect();
    l.sort_by(f64::total_cmp);
    assert_eq!(l.len(), 729);
    assert_eq!(
        l[l.len() / 2],
        cushion::population::REFERENCE_BUTTOCK_POPLITEAL_MM
    );
    assert_eq!(
        reference_surface_shape().0.length_m,
        cushion::population::REFERENCE_BUTTOCK_POPLITEAL_MM / 1e3
    );
}

/// Resampling whole people keeps the mass–breadth correlation of the data
/// (about 0.85 within each sex); treating the two as independent would not.
#[test]
fn sampling_preserves_the_mass_breadth_correlation() {
    let s = survey();
    for (sex, seed) in [(Some(Sex::Male), 11), (Some(Sex::Female), 12), (None, 13)] {
        let data: Vec<(f64, f64)> = s
            .select(sex)
            .iter()
            .map(|(_, p)| (p.body_mass_kg, p.hip_breadth_mm))
            .collect();
        let r_data = pearson(&data);
        if sex.is_some() {
            assert!((0.8..0.9).contains(&r_data), "{sex:?}: data r = {r_data}");
        }
        let sample: Vec<(f64, f64)> = sample_people(&s, sex, 4000, seed)
            .unwrap()
            .iter()
            .map(|(_, p)| (p.body_mass_kg, p.hip_breadth_mm))
            .collect();
        let r_sample = pearson(&sample);
        // The standard error of r at n = 4000 is (1 − r²)/√n < 0.011.
        assert!(
            (r_sample - r_data).abs() < 0.035,
            "{sex:?}: sample r = {r_sample}, data r = {r_data}"
        );
        assert_eq!(
            sample_people(&s, sex, 5, seed),
            sample_people(&s, sex, 5, seed)
        );
    }
}

/// How much the results depend on the tissue-thickness rule (an assumption,
/// docs/occupants.md): the 95th-percentile man under the three rules. The
/// printed numbers are the model's own (regression values for the docs); the
/// assertions are physics: with `F0` fixed, tissue compression at a given
/// force is proportional to `T⁰`, so the rule with the thicker tissue gives
/// the larger sink on the stiff seat (there, exactly in proportion to τ), and
/// the weight carried is the same.
#[test]
fn tissue_rule_sensitivity() {
    let r = reference_occupant();
    let lib = embedded_library();
    let man = Anthropometry {
        body_mass_kg: 110.7,
        hip_breadth_mm: 431.0,
        sex: Some(Sex::Male),
        stature_mm: None,
        buttock_popliteal_length_mm: None,
    };
    let rules = [
        TissueRule::Fixed,
        TissueRule::Isometric,
        TissueRule::BreadthNormalised,
    ];
    let taus: Vec<f64> = rules
        .iter()
        .map(|rule| cushion::population::ScaleFactors::of(&r, &man, *rule).tissue)
        .collect();
    assert!(taus[0] < taus[1] && taus[1] < taus[2], "{taus:?}");
    for design in ["stiff", "shaped-3mat"] {
        let d = reference_design(design).unwrap();
        let mut sinks = Vec::new();
        for (rule, tau) in rules.iter().zip(&taus) {
            let o = scale_occupant_with(&r, &man, *rule);
            let sys = ContactSystem::new(&o, &d, &lib).unwrap();
            let st = solve_static(&sys).unwrap();
            let rep = st.report(&sys, 0.8);
            let res = cushion::contact::LinearModel::new(&sys, &st)
                .contact_resonance(0.25, 20.0, 0.25)
                .unwrap();
            eprintln!(
                "| {design} | {rule:?} | {tau:.3} | {:.2} | {:.3} | {} |",
                rep.sink_mm,
                rep.pmr,
                res.f_hz().map_or("–".into(), |f| format!("{f:.2}"))
            );
            assert!((rep.total_force_n - o.weight_n()).abs() < 1e-6 * o.weight_n());
            sinks.push(rep.sink_mm);
        }
        if design == "stiff" {
            assert!(
                sinks[0] < sinks[1] && sinks[1] < sinks[2],
                "{design}: {sinks:?}"
            );
            // Analytic: on the rigid plate, scaling both T⁰ and D⁰ by τ leaves the
            // compression ratios δ/T⁰ at equilibrium unchanged and scales the sink by τ.
            for k in 1..3 {
                let ratio = sinks[k] / sinks[0];
                assert!(
                    (ratio - taus[k] / taus[0]).abs() < 1e-6,
                    "sink ratio {ratio} vs τ ratio {}",
                    taus[k] / taus[0]
                );
            }
        }
    }
}

fn stderr_of(args: &[&str]) -> String {
    let out = cushion().args(args).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stderr).unwrap()
}

#[test]
fn population_command_writes_a_loadable_file_to_stdout() {
    let csv = repo("designs/occupants/ansur2-seated.csv");
    let out = cushion()
        .args([
            "population",
            "--from",
            csv.to_str().unwrap(),
            "--sex",
            "female",
            "--percentiles",
            "5,95",
            "--out",
            "-",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let p = parse_population(
        &String::from_utf8(out.stdout).unwrap(),
        "stdout",
        &reference_occupant(),
    )
    .unwrap();
    let labels: Vec<&str> = p.members.iter().map(|m| m.label.as_str()).collect();
    assert_eq!(labels, ["female-p05", "female-p95"]);
    assert!((p.members[1].anthropometry.hip_breadth_mm - 456.0).abs() <= 0.5);

    let out = cushion()
        .args([
            "population",
            "--from",
            csv.to_str().unwrap(),
            "--sample",
            "25",
            "--seed",
            "9",
            "--out",
            "-",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let p = parse_population(
        &String::from_utf8(out.stdout).unwrap(),
        "stdout",
        &reference_occupant(),
    )
    .unwrap();
    assert_eq!(p.len(), 25);
}

#[test]
fn bad_inputs_exit_1_naming_file_field_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("bad.csv");
    std::fs::write(
        &csv,
        "sex,body_mass_kg,hip_breadth_sitting_mm\nmale,80,370\nmale,800,370\n",
    )
    .unwrap();
    let e = stderr_of(&[
        "population",
        "--from",
        csv.to_str().unwrap(),
        "--sample",
        "3",
        "--out",
        "-",
    ]);
    for part in [
        "bad.csv",
        "line 3, body_mass_kg",
        "value 800",
        "30 ≤ x ≤ 250 kg",
    ] {
        assert!(e.contains(part), "{part}: {e}");
    }
    let good = repo("designs/occupants/ansur2-seated.csv");
    let e = stderr_of(&[
        "population",
        "--from",
        good.to_str().unwrap(),
        "--percentiles",
        "5,150",
        "--out",
        "-",
    ]);
    assert!(e.contains("--percentiles") && e.contains("150"), "{e}");
    let e = stderr_of(&[
        "population",
        "--from",
        "no-such.csv",
        "--sample",
        "3",
        "--out",
        "-",
    ]);
    assert!(
        e.contains("no-such.csv") && e.contains("cannot read"),
        "{e}"
    );

    let pop = dir.path().join("pop.toml");
    let text = std::fs::read_to_string(repo("designs/occupants/ansur2-percentiles.toml")).unwrap();
    std::fs::write(
        &pop,
        text.replacen("hip_breadth_mm = 431.0", "hip_breadth_mm = 43.1", 1),
    )
    .unwrap();
    for cmd in [
        &["simulate", "stiff"][..],
        &["comfort", "stiff", "--spectrum", "EM6"],
    ] {
        let mut args = cmd.to_vec();
        args.extend(["--population", pop.to_str().unwrap()]);
        let e = stderr_of(&args);
        for part in [
            "pop.toml",
            "'member[3].hip_breadth_mm'",
            "value 43.1",
            "200 ≤ x ≤ 700 mm",
        ] {
            assert!(e.contains(part), "{cmd:?}: {part}: {e}");
        }
    }
    std::fs::write(&pop, text.replacen("sex = \"male\"", "sex = \"man\"", 1)).unwrap();
    let e = stderr_of(&["simulate", "stiff", "--population", pop.to_str().unwrap()]);
    assert!(
        e.contains("pop.toml") && e.contains("member[1].sex") && e.contains("man"),
        "{e}"
    );
}

/// `simulate --population`: one result per member, the worst case equal to
/// the brute-force maximum over the members, CSV with units, the plot.
#[test]
fn simulate_over_a_population() {
    let dir = tempfile::tempdir().unwrap();
    let pop = repo("designs/occupants/ansur2-percentiles.toml");
    let out = cushion()
        .args([
            "simulate",
            "stiff",
            "shaped-3mat",
            "--population",
            pop.to_str().unwrap(),
            "--json",
            "-",
        ])
        .args([
            "--csv",
            dir.path().join("p.csv").to_str().unwrap(),
            "--plot",
            dir.path().to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let designs = v.as_array().unwrap();
    assert_eq!(designs.len(), 2);
    for d in designs {
        let members = d["members"].as_array().unwrap();
        assert_eq!(members.len(), 6);
        let max_pmr = members
            .iter()
            .map(|m| m["pmr"].as_f64().unwrap())
            .fold(f64::MIN, f64::max);
        assert_eq!(d["worst"]["pmr"]["value"].as_f64().unwrap(), max_pmr);
        let max_sink = members
            .iter()
            .map(|m| m["sink_mm"].as_f64().unwrap())
            .fold(f64::MIN, f64::max);
        assert_eq!(d["worst"]["sink_mm"]["value"].as_f64().unwrap(), max_sink);
        for m in members {
            let w = m["weight_n"].as_f64().unwrap();
            assert!(
                (w - 0.5 * 0.6 * 0.75 * m["body_mass_kg"].as_f64().unwrap() * 9.81).abs()
                    < 1e-9 * w
            );
        }
    }
    // The heaviest man sinks deepest into the shaped cushion.
    assert_eq!(designs[1]["worst"]["sink_mm"]["label"], "male-p95");
    let csv = std::fs::read_to_string(dir.path().join("p.csv")).unwrap();
    assert!(
        csv.starts_with("design,label,sex,body_mass_kg,hip_breadth_mm,seated_mass_kg,weight_n"),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 1 + 12);
    let svg = std::fs::read_to_string(dir.path().join("population.svg")).unwrap();
    assert!(
        svg.contains("<svg")
            && svg.contains("body mass [kg]")
            && svg.contains("contact resonance [Hz]")
    );
}

mod fuzz {
    //! Mutated population files and survey CSVs: the parsers never panic, what
    //! they accept lies within the documented ranges and every scaled occupant
    //! is finite and positive, and every error names the file.
    use super::*;
    use cushion::io::anthropometry_csv::parse_anthropometry_csv;
    use cushion::io::population_file::{BODY_MASS_KG, HIP_BREADTH_MM, STATURE_MM};
    use proptest::prelude::*;

    const POP: &str = include_str!("../../designs/occupants/ansur2-percentiles.toml");
    const CSV: &str = "# survey\nsex,body_mass_kg,stature_mm,hip_breadth_sitting_mm\nmale,81.5,1776,366\nfemale,60.2,1650,390\nmale,95,1800,400\n";

    fn replacement() -> impl Strategy<Value = String> {
        prop_oneof![
            any::<f64>().prop_map(|v| format!("{v:?}")),
            (-1e4f64..1e4).prop_map(|v| format!("{v}")),
            Just("nan".to_string()),
            Just("inf".to_string()),
            Just("-1e308".to_string()),
            Just("\"x\"".to_string()),
            Just("[1, 2]".to_string()),
            Just("".to_string()),
            Just("male".to_string()),
            Just("\"female\"".to_string()),
        ]
    }

    /// `text` with the `k`-th number (mod the count) replaced by `with`, and
    /// optionally the line `drop` (mod the count) removed.
    fn mutate(text: &str, k: usize, with: &str, drop: Option<usize>) -> String {
        let mut spans = Vec::new();
        let b = text.as_bytes();
        let mut i = 0;
        while i < b.len() {
            if b[i].is_ascii_digit()
                && (i == 0
                    || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'-'))
            {
                let s = i;
                while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                    i += 1;
                }
                spans.push((s, i));
            } else {
                i += 1;
            }
        }
        let mut t = text.to_string();
        if !spans.is_empty() {
            let (s, e) = spans[k % spans.len()];
            t.replace_range(s..e, with);
        }
        if let Some(d) = drop {
            let lines: Vec<&str> = t.lines().collect();
            let d = d % lines.len();
            t = lines
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != d)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n");
        }
        t
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 1500, ..ProptestConfig::default() })]

        #[test]
        fn population_file(k in 0usize..1000, with in replacement(), drop in proptest::option::of(0usize..100)) {
            let text = mutate(POP, k, &with, drop);
            match parse_population(&text, "fuzz.toml", &reference_occupant()) {
                Ok(p) => {
                    for m in &p.members {
                        let a = &m.anthropometry;
                        prop_assert!(BODY_MASS_KG.contains(a.body_mass_kg) && HIP_BREADTH_MM.contains(a.hip_breadth_mm));
                        prop_assert!(a.stature_mm.is_none_or(|s| STATURE_MM.contains(s)));
                        let o = &m.occupant;
                        for x in [o.seated_mass_kg, o.m_is1_kg(), o.k_isb_n_per_m(), o.c_isb_ns_per_m()] {
                            prop_assert!(x.is_finite() && x > 0.0);
                        }
                        for c in &o.columns {
                            prop_assert!(c.thickness_m > 0.0 && c.thickness_m <= 0.150 && c.clearance_m >= 0.0 && c.clearance_m <= 0.150 && c.f0_n > 0.0);
                        }
                    }
                }
                Err(e) => prop_assert!(e.to_string().starts_with("fuzz.toml: "), "{e}"),
            }
        }

        #[test]
        fn survey_csv(k in 0usize..1000, with in replacement(), drop in proptest::option::of(0usize..10)) {
            let text = mutate(CSV, k, &with, drop);
            match parse_anthropometry_csv(&text, "fuzz.csv") {
                Ok(s) => {
                    for a in &s.people {
                        prop_assert!(BODY_MASS_KG.contains(a.body_mass_kg) && HIP_BREADTH_MM.contains(a.hip_breadth_mm));
                        prop_assert!(a.stature_mm.is_none_or(|v| STATURE_MM.contains(v)));
                    }
                }
                Err(e) => prop_assert!(e.to_string().starts_with("fuzz.csv: "), "{e}"),
            }
        }
    }
}

/// `comfort --population`: one assessment per member, the worst SEAT equal to
/// the brute-force maximum, the CSV on standard output, the plot.
#[test]
fn comfort_over_a_population() {
    let dir = tempfile::tempdir().unwrap();
    let pop = repo("designs/occupants/ansur2-percentiles.toml");
    let json = dir.path().join("c.json");
    let out = cushion()
        .args([
            "comfort",
            "shaped-3mat",
            "--spectrum",
            "EM6",
            "--population",
            pop.to_str().unwrap(),
            "--csv",
            "-",
        ])
        .args([
            "--json",
            json.to_str().unwrap(),
            "--plot",
            dir.path().to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = String::from_utf8(out.stdout).unwrap();
    assert!(csv.starts_with("label,sex,body_mass_kg,hip_breadth_mm,seated_mass_kg,seat_percent,seat_weighted_rms_ms2"), "{csv}");
    assert_eq!(csv.lines().count(), 1 + 6);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let members = v["members"].as_array().unwrap();
    let (label, max) = members
        .iter()
        .map(|m| {
            (
                m["label"].as_str().unwrap(),
                m["seat_percent"].as_f64().unwrap(),
            )
        })
        .fold(("", f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
    assert_eq!(v["worst"]["seat_percent"]["value"].as_f64().unwrap(), max);
    assert_eq!(v["worst"]["seat_percent"]["label"], label);
    let svg = std::fs::read_to_string(dir.path().join("population-comfort.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("SEAT [%]"));
    // --csv belongs to --population.
    let out = cushion()
        .args(["comfort", "shaped-3mat", "--spectrum", "EM6", "--csv", "-"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
