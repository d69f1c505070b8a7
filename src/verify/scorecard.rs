//! The report's opening scorecard: one row per case (models on, worst check, its margins to
//! the criterion and the goal, verdict) and one picture of every checked quantity's margin
//! (max error / limit, log scale, grouped by case). Generic over the cases and checks the
//! results hold and over the outcome kinds: nothing here names a case or a check.

use super::report::esc;
use super::{CaseResult, Check, Outcome};
use crate::sim::scenario::{self, AtmosphereModelKind, GravityModelKind, LoadKind, Scenario};
use std::fmt::Write as _;

/// A check's margins: max error / criterion and max error / goal (None where there is no
/// such limit; NaN for a check that could not be made).
pub fn margins(c: &Check) -> (Option<f64>, Option<f64>) {
    (
        c.criterion.map(|l| ratio(c.max_error, l)),
        c.goal.map(|g| ratio(c.max_error, g.value)),
    )
}

/// `err / limit`; against a zero limit (exact equality, case 1's constants) 0 when met and
/// infinite when not.
fn ratio(err: f64, limit: f64) -> f64 {
    if limit > 0.0 || err.is_nan() {
        err / limit
    } else if err <= limit {
        0.0
    } else {
        f64::INFINITY
    }
}

/// The larger of a check's margins: None for an information row, NaN for a check without a
/// finite value (it fails, limit or not).
pub fn worst_margin(c: &Check) -> Option<f64> {
    if !c.max_error.is_finite() {
        return Some(f64::NAN);
    }
    let (a, b) = margins(c);
    match (a, b) {
        (None, None) => None,
        (Some(x), None) | (None, Some(x)) => Some(x),
        (Some(x), Some(y)) => Some(x.max(y)),
    }
}

/// Severity of an outcome for the case verdict: info < pass < any other outcome < FAIL.
fn severity(o: Outcome) -> u8 {
    if o == Outcome::Info {
        0
    } else if o == Outcome::Pass {
        1
    } else if o == Outcome::Fail {
        3
    } else {
        2
    }
}

/// The worst check of a case: a check that could not be made (NaN) first, then the largest
/// margin; among cases without limits, none.
pub fn worst_check(r: &CaseResult) -> Option<&Check> {
    r.checks
        .iter()
        .filter_map(|c| worst_margin(c).map(|m| (c, m)))
        .max_by(|a, b| {
            let key = |m: f64| if m.is_nan() { f64::INFINITY } else { m };
            (severity(a.0.outcome()), key(a.1))
                .partial_cmp(&(severity(b.0.outcome()), key(b.1)))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .map(|(c, _)| c)
}

/// The case's verdict: "NOT RUN", or the label of its worst outcome ("pass", "FAIL", ...;
/// "info" when nothing has a limit).
pub fn verdict(r: &CaseResult) -> &'static str {
    if r.not_run.is_some() {
        return "NOT RUN";
    }
    r.checks
        .iter()
        .map(Check::outcome)
        .max_by_key(|o| severity(*o))
        .map_or("info", Outcome::label)
}

/// CSS class of an outcome label.
pub fn css_class(label: &str) -> &'static str {
    match label {
        "pass" => "pass",
        "info" => "info",
        "FAIL" | "NOT RUN" => "fail",
        _ => "known",
    }
}

/// The models a scenario flies, in words ("GEMT1 8×8, Sun, Moon, MET atmosphere, drag").
pub fn models_on(sc: &Scenario) -> String {
    if sc.constants_only {
        return "constants only (no vehicle)".into();
    }
    let mut m = Vec::new();
    match sc.gravity.model {
        GravityModelKind::PointMass => m.push("point-mass gravity".to_string()),
        GravityModelKind::SphericalHarmonics => {
            let field = sc
                .gravity
                .field
                .trim_start_matches("earth_")
                .trim_end_matches(".gfc");
            m.push(format!(
                "{field} {}×{}",
                sc.gravity.degree, sc.gravity.order
            ));
        }
    }
    if sc.gravity.gravity_gradient_torque {
        m.push("gravity-gradient torque".into());
    }
    if sc.third_body.sun {
        m.push("Sun".into());
    }
    if sc.third_body.moon {
        m.push("Moon".into());
    }
    match sc.atmosphere.model {
        AtmosphereModelKind::None => {}
        AtmosphereModelKind::Met => m.push("MET atmosphere".into()),
        AtmosphereModelKind::Constant => m.push("constant density".into()),
    }
    if sc.drag.enabled {
        m.push("drag".into());
    }
    for (kind, word) in [(LoadKind::Force, "force"), (LoadKind::Torque, "torque")] {
        if sc.loads.iter().any(|l| l.kind == kind) {
            m.push(format!("applied {word}"));
        }
    }
    m.join(", ")
}

/// The models of a case of the library (empty for an id the library lacks).
fn case_models(id: &str) -> String {
    scenario::case(id).map_or(String::new(), |sc| models_on(&sc))
}

fn fmt_margin(m: Option<f64>) -> String {
    match m {
        None => "–".into(),
        Some(m) if m.is_nan() => "no value".into(),
        Some(m) if m.is_infinite() => "∞".into(),
        Some(m) => format!("{m:.1e}"),
    }
}

/// The scorecard: the case table and the margin picture.
pub fn render(h: &mut String, results: &[CaseResult]) {
    *h += "<h2 id=\"scorecard\">Scorecard</h2>\n";
    *h += "<p class=\"note\">One row per case: its worst check (the largest max error / limit of any check with a criterion or goal) and that check's margins — max error ÷ the scenario book's criterion and ÷ the project's goal; below 1 is inside. Click a case for its section.</p>\n";
    *h += "<table class=\"scorecard\"><tr><th>case</th><th>models on</th><th>worst check</th><th>max error</th><th>÷ criterion</th><th>÷ goal</th><th>checks</th><th>verdict</th></tr>\n";
    for r in results {
        let v = verdict(r);
        let limited = r
            .checks
            .iter()
            .filter(|c| worst_margin(c).is_some())
            .count();
        let (worst, err, mc, mg) = match (&r.not_run, worst_check(r)) {
            (Some(why), _) => (format!("not run: {}", esc(why)), "–".into(), None, None),
            (None, None) => (
                "no criterion or goal (information only)".into(),
                "–".into(),
                None,
                None,
            ),
            (None, Some(c)) => {
                let (mc, mg) = margins(c);
                (
                    esc(&c.quantity),
                    format!("{:.2e} {}", c.max_error, esc(c.unit)),
                    mc,
                    mg,
                )
            }
        };
        let _ = writeln!(
            h,
            "<tr class=\"{cls}\"><td><a href=\"#case-{id}\">{id}</a></td><td>{}</td><td>{worst}</td><td class=\"num\">{err}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{limited} + {} info</td><td class=\"res\">{}</td></tr>",
            esc(&case_models(&r.case)),
            fmt_margin(mc),
            fmt_margin(mg),
            r.checks.len() - limited,
            esc(v),
            cls = css_class(v),
            id = esc(&r.case),
        );
    }
    *h += "</table>\n";
    *h += &margin_picture(results);
}

// Layout of the margin picture, pixels.
const LABEL_W: f64 = 330.0;
const PLOT_W: f64 = 560.0;
const ROW_H: f64 = 14.0;
const GROUP_GAP: f64 = 8.0;
const TOP: f64 = 34.0;

/// The margin picture: every check with a limit, one row each, grouped by case; a filled
/// circle for max error / criterion, an open diamond for max error / goal, on a log axis
/// with the limit (1) marked. Each row links to its case's section.
pub fn margin_picture(results: &[CaseResult]) -> String {
    let rows: Vec<(&CaseResult, &Check)> = results
        .iter()
        .flat_map(|r| r.checks.iter().map(move |c| (r, c)))
        .filter(|(_, c)| worst_margin(c).is_some())
        .collect();
    if rows.is_empty() {
        return String::new();
    }
    let logs: Vec<f64> = rows
        .iter()
        .flat_map(|(_, c)| {
            let (a, b) = margins(c);
            [a, b]
        })
        .flatten()
        .filter(|m| m.is_finite() && *m > 0.0)
        .map(f64::log10)
        .collect();
    let lo = logs
        .iter()
        .cloned()
        .fold(0.0f64, f64::min)
        .floor()
        .max(-18.0)
        - 1.0;
    let hi = logs.iter().cloned().fold(0.0f64, f64::max).ceil() + 1.0;
    let x = |m: f64| -> f64 {
        let l = if m > 0.0 && m.is_finite() {
            m.log10().clamp(lo, hi)
        } else if m.is_infinite() || m.is_nan() {
            hi
        } else {
            lo
        };
        LABEL_W + (l - lo) / (hi - lo) * PLOT_W
    };
    let groups = rows
        .windows(2)
        .filter(|w| w[0].0.case != w[1].0.case)
        .count()
        + 1;
    let height = TOP + rows.len() as f64 * ROW_H + groups as f64 * GROUP_GAP + 30.0;
    let width = LABEL_W + PLOT_W + 20.0;
    let mut s = format!(
        "<figure class=\"margins\" data-kind=\"margins\"><svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" font-family=\"sans-serif\" font-size=\"11\">\n<text x=\"{}\" y=\"14\" font-size=\"14\" text-anchor=\"middle\">max error ÷ limit, every checked quantity (● criterion, ◇ goal)</text>\n",
        LABEL_W + PLOT_W / 2.0
    );
    // Decade grid and labels, the limit line.
    let bottom = height - 24.0;
    for d in (lo as i32)..=(hi as i32) {
        let xd = x(10f64.powi(d));
        let (stroke, w) = if d == 0 { ("#c00", 1.5) } else { ("#ddd", 1.0) };
        let _ = writeln!(
            s,
            "<line x1=\"{xd:.1}\" y1=\"{}\" x2=\"{xd:.1}\" y2=\"{bottom}\" stroke=\"{stroke}\" stroke-width=\"{w}\"/><text x=\"{xd:.1}\" y=\"{}\" text-anchor=\"middle\" fill=\"#444\">{}</text>",
            TOP - 8.0,
            bottom + 14.0,
            if d == 0 { "1 (limit)".to_string() } else { format!("1e{d}") }
        );
    }
    let mut y = TOP;
    let mut prev: Option<&str> = None;
    for (r, c) in rows {
        if prev != Some(r.case.as_str()) {
            if prev.is_some() {
                y += GROUP_GAP;
                let _ = writeln!(
                    s,
                    "<line x1=\"0\" y1=\"{:.1}\" x2=\"{width}\" y2=\"{:.1}\" stroke=\"#bbb\"/>",
                    y - GROUP_GAP / 2.0,
                    y - GROUP_GAP / 2.0
                );
            }
            prev = Some(r.case.as_str());
        }
        let (mc, mg) = margins(c);
        let cy = y + ROW_H / 2.0;
        let fail = !c.pass();
        let color = if fail { "#c00" } else { "#1e3cc8" };
        let tip = format!(
            "{} — {}: max error {:.3e} {}; ÷ criterion {}; ÷ goal {}",
            r.case,
            c.quantity,
            c.max_error,
            c.unit,
            fmt_margin(mc),
            fmt_margin(mg)
        );
        let _ = write!(
            s,
            "<a href=\"#case-{}\"><g class=\"margin-row\"><title>{}</title><rect x=\"0\" y=\"{y:.1}\" width=\"{width}\" height=\"{ROW_H}\" fill=\"transparent\"/><text x=\"4\" y=\"{:.1}\" font-weight=\"bold\">{}</text><text x=\"70\" y=\"{:.1}\">{}</text>",
            esc(&r.case),
            esc(&tip),
            cy + 4.0,
            esc(&r.case),
            cy + 4.0,
            esc(&shorten(&c.quantity, 46))
        );
        if let Some(m) = mc {
            let _ = write!(
                s,
                "<circle cx=\"{:.1}\" cy=\"{cy:.1}\" r=\"4\" fill=\"{color}\"/>",
                x(m)
            );
        }
        if let Some(m) = mg {
            let xm = x(m);
            let _ = write!(
                s,
                "<path d=\"M{:.1} {cy:.1} l5 -5 l5 5 l-5 5 z\" fill=\"none\" stroke=\"{color}\" stroke-width=\"1.5\"/>",
                xm - 5.0
            );
        }
        if !c.max_error.is_finite() {
            let _ = write!(
                s,
                "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#c00\" text-anchor=\"end\">no value ✕</text>",
                LABEL_W + PLOT_W,
                cy + 4.0
            );
        }
        s += "</g></a>\n";
        y += ROW_H;
    }
    s += "</svg><figcaption>Margins: a point right of the red line exceeds its limit; a zero error sits at the left edge. Each row links to its case.</figcaption></figure>\n";
    s
}

/// `s` cut to `n` characters with an ellipsis.
fn shorten(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        s.chars().take(n - 1).chain(['…']).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::super::Goal;
    use super::*;

    const G: Goal = Goal {
        value: 1e-2,
        label: "a label",
        rationale: "why the number is what it is",
    };

    fn check(case: &str, q: &str, err: f64, crit: Option<f64>, goal: Option<f64>) -> Check {
        let mut c = Check::new(case, q, err, "m");
        c.with_criterion(crit)
            .with_goal(goal.map(|value| Goal { value, ..G }));
        c
    }

    fn result(case: &str, checks: Vec<Check>) -> CaseResult {
        CaseResult {
            case: case.into(),
            checks,
            ..Default::default()
        }
    }

    #[test]
    fn worst_check_margins_and_verdict() {
        let r = result(
            "3B",
            vec![
                check("3B", "a", 1e-3, Some(0.1), Some(1e-2)),
                check("3B", "b", 5e-3, Some(0.1), None),
                check("3B", "drift", 1e3, None, None),
            ],
        );
        let w = worst_check(&r).unwrap();
        assert_eq!(w.quantity, "a", "1e-3/1e-2 = 0.1 beats 5e-3/0.1 = 0.05");
        assert_eq!(margins(w), (Some(1e-2), Some(0.1)));
        assert_eq!(verdict(&r), "pass");
        // A failing check is the worst and sets the verdict, whatever the other margins.
        let mut failing = r.checks.clone();
        failing.push(check("3B", "c", 2.0, Some(1.0), None));
        let r2 = result("3B", failing);
        assert_eq!(worst_check(&r2).unwrap().quantity, "c");
        assert_eq!(verdict(&r2), "FAIL");
        // Known discrepancies rank between pass and FAIL.
        let mut known = check("7A", "k", 5.0, Some(0.1), None);
        known.with_known(Some("reference rows defect (test)"));
        let r3 = result("7A", vec![known, check("7A", "ok", 1e-9, Some(1.0), None)]);
        assert_eq!(worst_check(&r3).unwrap().quantity, "k");
        assert_eq!(verdict(&r3), Outcome::KnownFail.label());
        // A check that could not be made is worst; info-only cases have no worst check.
        let r4 = result("x", vec![check("x", "nan", f64::NAN, Some(1.0), None)]);
        assert_eq!(verdict(&r4), "FAIL");
        assert!(worst_margin(&r4.checks[0]).unwrap().is_nan());
        // An exact criterion (zero) met is a zero margin, not 0/0.
        let exact = check("1", "Earth μ", 0.0, Some(0.0), None);
        assert_eq!(margins(&exact), (Some(0.0), None));
        let off = check("1", "Earth μ", 1.0, Some(0.0), None);
        assert_eq!(margins(&off), (Some(f64::INFINITY), None));
        let r5 = result("x", vec![check("x", "drift", 1.0, None, None)]);
        assert!(worst_check(&r5).is_none());
        assert_eq!(verdict(&r5), "info");
        let r6 = CaseResult {
            not_run: Some("model X unavailable".into()),
            ..result("y", vec![])
        };
        assert_eq!(verdict(&r6), "NOT RUN");
    }

    #[test]
    fn models_come_from_the_scenario() {
        let m = |id: &str| models_on(&scenario::case(id).unwrap());
        assert_eq!(m("1"), "constants only (no vehicle)");
        assert_eq!(m("2"), "point-mass gravity");
        assert!(
            m("6B").contains("MET atmosphere") && m("6B").contains("drag"),
            "{}",
            m("6B")
        );
        assert!(m("7A").contains("Sun, Moon"), "{}", m("7A"));
        assert!(m("9D").contains("applied force") && m("9D").contains("applied torque"));
        assert!(m("10A").contains("gravity-gradient torque"));
    }

    #[test]
    fn the_scorecard_has_a_row_per_case_and_a_point_per_limit() {
        let results = vec![
            result(
                "2",
                vec![
                    check("2", "position", 5e-6, Some(1e-3), Some(1e-5)),
                    check("2", "energy drift", 1e-9, None, None),
                ],
            ),
            result("9C", vec![check("9C", "rate", 0.0, None, Some(1e-18))]),
            result(
                "NEW",
                vec![check("NEW", "something <new>", 3.0, Some(1.0), None)],
            ),
        ];
        let mut h = String::new();
        render(&mut h, &results);
        assert_eq!(h.matches("<tr class=").count(), 3, "{h}");
        for id in ["2", "9C", "NEW"] {
            assert!(h.contains(&format!("<td><a href=\"#case-{id}\">{id}</a></td>")));
        }
        assert!(h.contains("<td class=\"num\">5.0e-3</td><td class=\"num\">5.0e-1</td>"));
        assert!(h.contains("1 + 1 info") && h.contains("something &lt;new&gt;"));
        // Three checks with limits: three rows; 2 has a circle and a diamond, 9C a diamond
        // only, NEW a circle beyond the limit (red).
        assert_eq!(h.matches("<g class=\"margin-row\">").count(), 3);
        assert_eq!(h.matches("<circle").count(), 2);
        assert_eq!(h.matches("<path d=").count(), 2);
        assert!(h.contains("<circle cx=") && h.contains("fill=\"#c00\"/>"));
        assert!(h.contains("1 (limit)"));
        // Well-formed XML (the SVG).
        let start = h.find("<svg").unwrap();
        let end = h.find("</svg>").unwrap() + 6;
        let mut rd = quick_xml::Reader::from_str(&h[start..end]);
        loop {
            match rd.read_event() {
                Ok(quick_xml::events::Event::Eof) => break,
                Ok(_) => {}
                Err(e) => panic!("{e}"),
            }
        }
    }
}
