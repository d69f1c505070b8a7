//! The verification as JUnit XML (`junit.xml` beside the report), so CI servers show it as
//! tests: one `<testsuite>` per case, one `<testcase>` per check (classname = case, name =
//! quantity).
//!
//! - a check that fails its criterion or goal: `<failure>` whose message states the measured
//!   value and the limit it exceeds;
//! - a failed check marked as a known reference-data discrepancy (not counted in the exit
//!   status): `<skipped>` with the same statement and the discrepancy's note;
//! - an information row (no criterion or goal): a passed testcase whose `<system-out>` says so
//!   and gives the value;
//! - a case that could not run: one testcase `run` with an `<error>` saying why.
//!
//! Every testcase carries `<properties>`: max_error, unit, criterion, goal, goal_grounds,
//! outcome (the report's label).

use super::{CaseResult, Check, Outcome};
use quick_xml::escape::escape;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn num(v: f64) -> String {
    format!("{v:.6e}")
}

/// "max error X unit exceeds the criterion C (scenario book)" and/or the goal, for a check
/// that does not pass.
pub fn failure_message(c: &Check) -> String {
    if !c.max_error.is_finite() {
        return format!("{}: no finite value ({})", c.quantity, c.max_error);
    }
    let mut over = Vec::new();
    if let Some(l) = c.criterion.filter(|l| c.max_error > *l) {
        over.push(format!(
            "the criterion {} {} (scenario book)",
            num(l),
            c.unit
        ));
    }
    if let Some(g) = c.goal.filter(|g| c.max_error > g.value) {
        over.push(format!(
            "the goal {} {} ({})",
            num(g.value),
            c.unit,
            g.label
        ));
    }
    format!(
        "max error {} {} exceeds {}",
        num(c.max_error),
        c.unit,
        over.join(" and ")
    )
}

fn properties(c: &Check) -> String {
    let mut p = vec![
        ("max_error", num(c.max_error)),
        ("unit", c.unit.to_string()),
        ("outcome", c.outcome().label().to_string()),
    ];
    if let Some(l) = c.criterion {
        p.push(("criterion", num(l)));
    }
    if let Some(g) = c.goal {
        p.push(("goal", num(g.value)));
        p.push(("goal_grounds", g.rationale.to_string()));
    }
    if let Some(n) = &c.note {
        p.push(("note", n.clone()));
    }
    let mut s = String::from("<properties>");
    for (k, v) in p {
        let _ = write!(s, "<property name=\"{k}\" value=\"{}\"/>", escape(&v));
    }
    s + "</properties>"
}

fn testcase(s: &mut String, c: &Check) {
    let _ = write!(
        s,
        "    <testcase classname=\"{}\" name=\"{}\" time=\"0\">{}",
        escape(&c.case),
        escape(&c.quantity),
        properties(c)
    );
    let o = c.outcome();
    if o == Outcome::Fail {
        let _ = write!(
            s,
            "<failure message=\"{}\" type=\"{}\"/>",
            escape(failure_message(c)),
            o.label()
        );
    } else if o == Outcome::Info {
        let _ = write!(
            s,
            "<system-out>information only (no criterion or goal): max error {} {}</system-out>",
            num(c.max_error),
            escape(c.unit)
        );
    } else if o != Outcome::Pass {
        // A failed check that does not count in the exit status (known discrepancy).
        let _ = write!(
            s,
            "<skipped message=\"{} [{}: {}]\"/>",
            escape(failure_message(c)),
            o.label(),
            escape(c.known_issue.unwrap_or(""))
        );
    }
    s.push_str("</testcase>\n");
}

/// The JUnit XML document of a verification.
pub fn render(results: &[CaseResult]) -> String {
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let count = |r: &CaseResult, o: Outcome| r.checks.iter().filter(|c| c.outcome() == o).count();
    let (mut tests, mut failures, mut errors) = (0, 0, 0);
    let mut suites = String::new();
    for r in results {
        let fail = count(r, Outcome::Fail);
        let other = r
            .checks
            .iter()
            .filter(|c| ![Outcome::Fail, Outcome::Pass, Outcome::Info].contains(&c.outcome()))
            .count();
        let n = r.checks.len() + usize::from(r.not_run.is_some());
        let err = usize::from(r.not_run.is_some());
        tests += n;
        failures += fail;
        errors += err;
        let _ = writeln!(
            suites,
            "  <testsuite name=\"{}\" tests=\"{n}\" failures=\"{fail}\" errors=\"{err}\" skipped=\"{other}\" time=\"{:.3}\">",
            escape(&r.case),
            r.seconds
        );
        if let Some(why) = &r.not_run {
            let _ = writeln!(
                suites,
                "    <testcase classname=\"{0}\" name=\"run\" time=\"0\"><error message=\"case {0} not run: {1}\" type=\"NOT RUN\"/></testcase>",
                escape(&r.case),
                escape(why)
            );
        }
        for c in &r.checks {
            testcase(&mut suites, c);
        }
        suites.push_str("  </testsuite>\n");
    }
    let _ = writeln!(
        s,
        "<testsuites name=\"sixdof verify\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\">"
    );
    s += &suites;
    s += "</testsuites>\n";
    s
}

/// Writes `dir/junit.xml`; returns its path.
pub fn write(results: &[CaseResult], dir: &Path) -> std::io::Result<PathBuf> {
    super::report::write_atomically(dir, "junit.xml", &render(results))
}

#[cfg(test)]
mod tests {
    use super::super::Goal;
    /// A known reference-data defect, as the table would declare one.
    const KNOWN_NOTE: &str = "reference rows defect (test)";
    use super::*;
    use quick_xml::events::Event;

    /// Every element of the document, with its attributes (a well-formedness check: any
    /// syntax error fails).
    fn parse(xml: &str) -> Vec<(String, Vec<(String, String)>)> {
        let mut rd = quick_xml::Reader::from_str(xml);
        rd.config_mut().check_end_names = true;
        let mut out = Vec::new();
        loop {
            match rd.read_event().unwrap_or_else(|e| panic!("{e}\n{xml}")) {
                Event::Eof => break,
                Event::Start(e) | Event::Empty(e) => {
                    let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                    let attrs = e
                        .attributes()
                        .map(|a| {
                            let a = a.unwrap();
                            (
                                String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                                a.unescape_value().unwrap().into_owned(),
                            )
                        })
                        .collect();
                    out.push((name, attrs));
                }
                _ => {}
            }
        }
        out
    }

    fn attr<'a>(e: &'a (String, Vec<(String, String)>), k: &str) -> &'a str {
        e.1.iter().find(|a| a.0 == k).map_or("", |a| a.1.as_str())
    }

    #[test]
    fn one_testcase_per_check_with_failures_stating_value_and_limit() {
        let g = Goal {
            value: 1e-2,
            label: "10× inside the book",
            rationale: "a reason with <markup> & \"quotes\"",
        };
        let mut pass = Check::new("3B", "J2000 position vs reference rows", 1e-3, "m");
        pass.with_criterion(Some(0.1)).with_goal(Some(g));
        let mut fail = Check::new("3B", "J2000 velocity", 2e-5, "m/s");
        fail.with_goal(Some(Goal { value: 1e-5, ..g }));
        let mut known = Check::new("7A", "J2000 position", 5.2, "m");
        known.with_criterion(Some(0.1)).with_known(Some(KNOWN_NOTE));
        let info = Check::new("7A", "energy drift", 3e-9, "");
        let results = vec![
            CaseResult {
                case: "3B".into(),
                checks: vec![pass, fail],
                ..Default::default()
            },
            CaseResult {
                case: "7A".into(),
                checks: vec![known, info],
                ..Default::default()
            },
            CaseResult {
                case: "X".into(),
                not_run: Some("model <Y> unavailable".into()),
                ..Default::default()
            },
        ];
        let xml = render(&results);
        let els = parse(&xml);
        let cases: Vec<_> = els.iter().filter(|e| e.0 == "testcase").collect();
        assert_eq!(cases.len(), 5);
        assert_eq!(attr(cases[0], "classname"), "3B");
        assert_eq!(attr(cases[0], "name"), "J2000 position vs reference rows");
        let failures: Vec<_> = els.iter().filter(|e| e.0 == "failure").collect();
        assert_eq!(failures.len(), 1);
        assert_eq!(
            attr(failures[0], "message"),
            "max error 2.000000e-5 m/s exceeds the goal 1.000000e-5 m/s (10× inside the book)"
        );
        let skipped: Vec<_> = els.iter().filter(|e| e.0 == "skipped").collect();
        assert_eq!(skipped.len(), 1);
        assert!(attr(skipped[0], "message").starts_with(
            "max error 5.200000e0 m exceeds the criterion 1.000000e-1 m (scenario book) [FAIL*: reference rows defect (test)"
        ));
        let errors: Vec<_> = els.iter().filter(|e| e.0 == "error").collect();
        assert_eq!(
            attr(errors[0], "message"),
            "case X not run: model <Y> unavailable"
        );
        let root = els.iter().find(|e| e.0 == "testsuites").unwrap();
        assert_eq!(
            (
                attr(root, "tests"),
                attr(root, "failures"),
                attr(root, "errors")
            ),
            ("5", "1", "1")
        );
        let suites: Vec<_> = els.iter().filter(|e| e.0 == "testsuite").collect();
        assert_eq!(attr(suites[1], "skipped"), "1");
        assert!(els.iter().any(|e| e.0 == "property"
            && attr(e, "name") == "goal_grounds"
            && attr(e, "value") == g.rationale));
        assert!(xml.contains("<system-out>information only (no criterion or goal): max error 3.000000e-9 </system-out>"));
    }
}
