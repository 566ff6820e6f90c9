//! `cushion check --junit` against the Jenkins xUnit plugin's JUnit schema
//! (`tests/data/junit-10.xsd`), validated with the Python `xmlschema`
//! package (`tests/validators/junit_schema.py`).

/// The JUnit XML of `cushion check shaped-3mat stiff` (stiff fails guidelines,
/// and its foam strain does not apply: one of each outcome).
fn junit_of_check() -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("junit.xml");
    crate::util::cushion()
        .args(["check", "shaped-3mat", "stiff", "--junit"])
        .arg(&path)
        .assert()
        .code(1);
    std::fs::read_to_string(&path).unwrap()
}

#[test]
fn junit_has_times_a_timestamp_and_no_attribute_outside_the_schema() {
    let xml = junit_of_check();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "testsuites");
    // The schema's <testsuites> has name, time, tests, failures and errors only.
    for a in root.attributes() {
        assert!(
            ["name", "time", "tests", "failures", "errors"].contains(&a.name()),
            "<testsuites {}=…> is not in the schema",
            a.name()
        );
    }
    assert!(root.attribute("time").is_some());
    let suites: Vec<_> = root.children().filter(|n| n.is_element()).collect();
    assert_eq!(suites.len(), 2);
    let (mut skipped, mut failures) = (0, 0);
    for s in &suites {
        let t: f64 = s.attribute("time").unwrap().parse().unwrap();
        assert!(t >= 0.0);
        let stamp = s.attribute("timestamp").unwrap();
        assert!(
            chrono::NaiveDateTime::parse_from_str(stamp, "%Y-%m-%dT%H:%M:%S").is_ok(),
            "{stamp}"
        );
        for sk in s.descendants().filter(|n| n.has_tag_name("skipped")) {
            assert_eq!(sk.attributes().count(), 0, "the reason is the text");
            assert!(sk.text().unwrap().contains("does not apply"));
            skipped += 1;
        }
        for f in s.descendants().filter(|n| n.has_tag_name("failure")) {
            let m = f.attribute("message").unwrap();
            assert!(m.contains("required") && !m.contains("FAIL"), "{m}");
            failures += 1;
        }
    }
    assert!(
        skipped >= 1 && failures >= 2,
        "{skipped} skipped, {failures} failures"
    );
    assert_eq!(
        root.attribute("failures")
            .unwrap()
            .parse::<usize>()
            .unwrap(),
        failures
    );
}

#[test]
fn junit_is_valid_against_the_jenkins_schema() {
    let Some(py) = crate::util::validators("JUnit XML against junit-10.xsd") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let xml = dir.path().join("junit.xml");
    std::fs::write(&xml, junit_of_check()).unwrap();
    let xsd = crate::util::test_data("junit-10.xsd");
    crate::util::run_validator(&py, "junit_schema.py", &[xsd.as_os_str(), xml.as_os_str()]);
    // Negative control: the validator refuses a `skipped` attribute on <testsuites>.
    let bad = dir.path().join("bad.xml");
    std::fs::write(
        &bad,
        "<?xml version=\"1.0\"?>\n<testsuites tests=\"0\" skipped=\"0\"></testsuites>\n",
    )
    .unwrap();
    let out = std::process::Command::new(&py)
        .arg(crate::util::validator_script("junit_schema.py"))
        .arg(&xsd)
        .arg(&bad)
        .output()
        .unwrap();
    assert!(
        !out.status.success(),
        "the validator accepted an invalid file"
    );
}
