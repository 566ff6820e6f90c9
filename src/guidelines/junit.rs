//! JUnit XML of guideline checks (`quick-junit`), so a seat maker's CI shows
//! each guideline as a test case: one `<testsuite>` per design, one
//! `<testcase>` per guideline (classname `cushion.guidelines.SET`), a
//! `<failure>` with the message (guideline, value, threshold) when it fails
//! and `<skipped>` when it does not apply.

use super::{CheckReport, Outcome};
use quick_junit::{NonSuccessKind, Report, TestCase, TestCaseStatus, TestSuite};

/// The JUnit XML of `reports` (one suite per design).
pub fn junit_xml(reports: &[CheckReport]) -> Result<String, quick_junit::SerializeError> {
    let mut report = Report::new("cushion check");
    for r in reports {
        let mut suite = TestSuite::new(r.design.clone());
        for g in &r.results {
            let status = match g.outcome {
                Outcome::Pass => TestCaseStatus::success(),
                Outcome::NotApplicable => {
                    let mut s = TestCaseStatus::skipped();
                    s.set_message(g.message.clone());
                    s
                }
                Outcome::Fail => {
                    let mut s = TestCaseStatus::non_success(NonSuccessKind::Failure);
                    s.set_message(g.message.clone())
                        .set_type("guideline")
                        .set_description(format!(
                            "{}\nsource: {}\noccupant: {}",
                            g.message, g.source, g.occupant
                        ));
                    s
                }
            };
            let mut case = TestCase::new(g.guideline.clone(), status);
            case.set_classname(format!("cushion.guidelines.{}", r.guidelines));
            suite.add_test_case(case);
        }
        report.add_test_suite(suite);
    }
    report.to_string()
}
