//! `cushion::guidelines::check` and `cushion check` on the reference
//! cushions with the shipped default set: the paper's best cushion
//! (shaped-3mat, paper §3.2) passes and the stiff seat fails, on the
//! guidelines whose values docs/model.md §2.4 fixes independently of this code.

use crate::util;
use cushion::guidelines::{check, CheckContext, Outcome};
use cushion::io::defaults::reference_design;
use cushion::io::guideline_file::{default_guidelines, parse_guidelines};

fn outcome(report: &cushion::guidelines::CheckReport, id: &str) -> (Outcome, Option<f64>) {
    let r = report
        .results
        .iter()
        .find(|r| r.guideline == id)
        .unwrap_or_else(|| panic!("no guideline {id}"));
    (r.outcome, r.value)
}

#[test]
fn best_cushion_passes_stiff_seat_fails_for_the_right_reasons() {
    let lib = cushion::io::defaults::embedded_library();
    let occ = [cushion::io::defaults::reference_occupant()];
    let ctx = CheckContext::new(&occ, &lib);
    let g = default_guidelines();
    let best = check(&reference_design("shaped-3mat").unwrap(), &g, &ctx).unwrap();
    assert!(best.passed(), "{}", best.failures_text());
    let stiff = check(&reference_design("stiff").unwrap(), &g, &ctx).unwrap();
    assert!(!stiff.passed());
    // check values (docs/model.md §2.4) of the stiff seat: contact resonance 4.23 Hz (> 4 Hz guideline).
    let (o, v) = outcome(&stiff, "contact-resonance");
    assert_eq!(o, Outcome::Fail);
    assert!((v.unwrap() - 4.23).abs() < 0.005, "{v:?}");
    // Peak pressure: column 6 carries 81.86 N on 12 mm × 48 mm = 142.1 kPa = 1066 mmHg.
    let (o, v) = outcome(&stiff, "peak-pressure");
    assert_eq!(o, Outcome::Fail);
    let expect = 81.86 / 576e-6 / 133.322_387_415;
    assert!((v.unwrap() - expect).abs() < 0.1, "{v:?} vs {expect}");
    // The stiff seat has no foam: its strain guideline does not apply.
    assert_eq!(outcome(&stiff, "foam-strain").0, Outcome::NotApplicable);
    // Sink 11.85 mm passes the sink guideline.
    let (o, v) = outcome(&stiff, "sink");
    assert_eq!(o, Outcome::Pass);
    assert!((v.unwrap() - 11.85).abs() < 0.005);
}

#[test]
fn population_is_judged_on_its_worst_occupant() {
    let lib = cushion::io::defaults::embedded_library();
    let light = cushion::io::defaults::reference_occupant();
    let mut heavy = cushion::io::defaults::reference_occupant();
    heavy.name = "heavy".into();
    heavy.seated_mass_kg *= 1.5;
    let g = parse_guidelines(
        "name = \"t\"\n[[guideline]]\nid = \"sink\"\nmetric = \"sink_mm\"\nmax = 1000\nsource = \"test\"\n",
        "t.toml",
    )
    .unwrap();
    let d = reference_design("shaped-3mat").unwrap();
    let both = [light.clone(), heavy.clone()];
    let r = check(&d, &g, &CheckContext::new(&both, &lib)).unwrap();
    let alone = check(
        &d,
        &g,
        &CheckContext::new(std::slice::from_ref(&heavy), &lib),
    )
    .unwrap();
    // The heavier occupant sinks deeper; the population's value is the heavy one's.
    assert_eq!(r.results[0].occupant, "heavy");
    assert_eq!(r.results[0].value, alone.results[0].value);
    let light_only = check(
        &d,
        &g,
        &CheckContext::new(std::slice::from_ref(&light), &lib),
    )
    .unwrap();
    assert!(r.results[0].value.unwrap() > light_only.results[0].value.unwrap());
}

#[test]
fn cli_exit_codes_messages_and_junit() {
    let dir = tempfile::tempdir().unwrap();
    let junit = dir.path().join("junit.xml");
    util::cushion()
        .args(["check", "shaped-3mat", "shaped-2mat"])
        .assert()
        .success();
    let out = util::cushion()
        .args([
            "check",
            "shaped-3mat",
            "stiff",
            "--junit",
            junit.to_str().unwrap(),
            "--json",
            "-",
        ])
        .assert()
        .failure()
        .code(1)
        .get_output()
        .clone();
    let err = String::from_utf8_lossy(&out.stderr);
    // Each failure names the guideline, the value and the threshold.
    assert!(
        err.contains("stiff: contact-resonance: contact_resonance_hz = 4.23"),
        "{err}"
    );
    assert!(err.contains("required ≤ 4 Hz"), "{err}");
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json.as_array().unwrap().len(), 2);
    assert_eq!(json[1]["design"], "stiff");

    // JUnit XML: the required elements and attributes of the JUnit schema.
    let xml = std::fs::read_to_string(&junit).unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "testsuites");
    let suites: Vec<_> = root
        .children()
        .filter(|n| n.has_tag_name("testsuite"))
        .collect();
    assert_eq!(suites.len(), 2);
    let n_guidelines = default_guidelines().guidelines.len();
    for s in &suites {
        for a in ["name", "tests", "failures", "errors"] {
            assert!(s.attribute(a).is_some(), "testsuite lacks '{a}'");
        }
        let cases: Vec<_> = s
            .children()
            .filter(|n| n.has_tag_name("testcase"))
            .collect();
        assert_eq!(cases.len(), n_guidelines);
        assert_eq!(
            s.attribute("tests").unwrap().parse::<usize>().unwrap(),
            n_guidelines
        );
        let failures = cases
            .iter()
            .filter(|c| c.children().any(|x| x.has_tag_name("failure")))
            .count();
        assert_eq!(
            s.attribute("failures").unwrap().parse::<usize>().unwrap(),
            failures
        );
        for c in &cases {
            assert!(c.attribute("name").is_some() && c.attribute("classname").is_some());
            for f in c.children().filter(|x| x.has_tag_name("failure")) {
                assert!(f.attribute("message").unwrap().contains("required"));
            }
        }
    }
    assert_eq!(suites[0].attribute("name"), Some("shaped-3mat"));
    assert_eq!(suites[0].attribute("failures"), Some("0"));
    assert!(
        suites[1]
            .attribute("failures")
            .unwrap()
            .parse::<usize>()
            .unwrap()
            >= 2
    );

    // A bad guideline file: exit 1 with the file, field and reason.
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "name = \"b\"\n[[guideline]]\nid = \"x\"\nmetric = \"static_pmr\"\nsource = \"s\"\n",
    )
    .unwrap();
    let out = util::cushion()
        .args(["check", "stiff", "--guidelines", bad.to_str().unwrap()])
        .assert()
        .code(1);
    let err = String::from_utf8_lossy(&out.get_output().stderr).into_owned();
    assert!(
        err.contains("bad.toml") && err.contains("guideline[1].max"),
        "{err}"
    );
}
