//! JUnit XML of guideline checks, so a seat maker's CI shows each guideline
//! as a test case. The document holds to the JUnit schema of the Jenkins
//! xUnit plugin (`junit-10.xsd`, vendored in `tests/data/` and checked by the
//! tests), which is also what GitLab, GitHub actions and Azure read:
//!
//! - `<testsuites name="cushion check" tests failures errors time>`;
//! - one `<testsuite name=DESIGN tests failures errors skipped time
//!   timestamp>` per design (time: the seconds the design took to check;
//!   timestamp: when its check began, UTC, `YYYY-MM-DDTHH:MM:SS`);
//! - one `<testcase name=GUIDELINE classname="cushion.guidelines.SET">` per
//!   guideline, with a `<failure type="guideline" message=…>` (the guideline,
//!   its value and the threshold; the text adds the source and the occupant)
//!   when it fails, and `<skipped>` holding the reason as text when it does
//!   not apply. A design's guidelines are judged together from one solve, so
//!   the time is the suite's and a test case has none of its own.

use super::{CheckReport, Outcome};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;

/// One design's check with when it ran and how long it took.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedCheck<'a> {
    /// The design's guideline results.
    pub report: &'a CheckReport,
    /// When the check began (UTC).
    pub started: chrono::DateTime<chrono::Utc>,
    /// How long it took \[s\].
    pub seconds: f64,
}

/// Seconds as the schema's `SUREFIRE_TIME` wants them: digits, a point and
/// three decimals (a negative or non-finite duration is written as 0).
fn seconds_text(s: f64) -> String {
    format!("{:.3}", if s.is_finite() && s > 0.0 { s } else { 0.0 })
}

/// The JUnit XML of `checks` (one suite per design, see the module docs).
pub fn junit_xml(checks: &[TimedCheck]) -> std::io::Result<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let count = |o: Outcome| -> usize {
        checks
            .iter()
            .map(|c| c.report.results.iter().filter(|g| g.outcome == o).count())
            .sum()
    };
    let tests: usize = checks.iter().map(|c| c.report.results.len()).sum();
    let total_s: f64 = checks.iter().map(|c| c.seconds).sum();
    let mut root = BytesStart::new("testsuites");
    root.push_attribute(("name", "cushion check"));
    root.push_attribute(("tests", tests.to_string().as_str()));
    root.push_attribute(("failures", count(Outcome::Fail).to_string().as_str()));
    root.push_attribute(("errors", "0"));
    root.push_attribute(("time", seconds_text(total_s).as_str()));
    w.write_event(Event::Start(root))?;
    for c in checks {
        let r = c.report;
        let n = |o: Outcome| r.results.iter().filter(|g| g.outcome == o).count();
        let mut suite = BytesStart::new("testsuite");
        suite.push_attribute(("name", r.design.as_str()));
        suite.push_attribute(("tests", r.results.len().to_string().as_str()));
        suite.push_attribute(("failures", n(Outcome::Fail).to_string().as_str()));
        suite.push_attribute(("errors", "0"));
        suite.push_attribute(("skipped", n(Outcome::NotApplicable).to_string().as_str()));
        suite.push_attribute(("time", seconds_text(c.seconds).as_str()));
        let stamp = c.started.format("%Y-%m-%dT%H:%M:%S").to_string();
        suite.push_attribute(("timestamp", stamp.as_str()));
        w.write_event(Event::Start(suite))?;
        let classname = format!("cushion.guidelines.{}", r.guidelines);
        for g in &r.results {
            let mut case = BytesStart::new("testcase");
            case.push_attribute(("name", g.guideline.as_str()));
            case.push_attribute(("classname", classname.as_str()));
            match g.outcome {
                Outcome::Pass => w.write_event(Event::Empty(case))?,
                Outcome::NotApplicable => {
                    w.write_event(Event::Start(case))?;
                    w.write_event(Event::Start(BytesStart::new("skipped")))?;
                    w.write_event(Event::Text(BytesText::new(&g.message)))?;
                    w.write_event(Event::End(BytesEnd::new("skipped")))?;
                    w.write_event(Event::End(BytesEnd::new("testcase")))?;
                }
                Outcome::Fail => {
                    w.write_event(Event::Start(case))?;
                    let mut f = BytesStart::new("failure");
                    f.push_attribute(("type", "guideline"));
                    f.push_attribute(("message", g.message.as_str()));
                    w.write_event(Event::Start(f))?;
                    let text = format!(
                        "{}\nsource: {}\noccupant: {}",
                        g.message, g.source, g.occupant
                    );
                    w.write_event(Event::Text(BytesText::new(&text)))?;
                    w.write_event(Event::End(BytesEnd::new("failure")))?;
                    w.write_event(Event::End(BytesEnd::new("testcase")))?;
                }
            }
        }
        w.write_event(Event::End(BytesEnd::new("testsuite")))?;
    }
    w.write_event(Event::End(BytesEnd::new("testsuites")))?;
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    Ok(String::from_utf8(bytes).expect("quick-xml writes the UTF-8 it is given"))
}
