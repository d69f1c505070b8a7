//! The self-contained HTML report of a verification (`target/verify/report.html`): the
//! summary table, then per case its checks and, for every plotted quantity, the absolute time
//! history and the difference against the case's reference (inline SVG, no external files).

use super::{plots, CaseResult, Check, Goal, Outcome, Quantity, Summary};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Text escaped for HTML and SVG (element content and attribute values).
pub(super) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.1e}"))
}

const STYLE: &str = r#"
body { font-family: sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; font-size: 13px; margin: 0.5em 0 1em 0; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: left; }
td.num { text-align: right; font-family: monospace; }
tr.pass td.res { background: #d8f0d8; }
tr.info td.res { background: #eee; }
tr.fail td.res { background: #f5c6c6; font-weight: bold; }
tr.known td.res { background: #f8e0b0; font-weight: bold; }
.plots { display: flex; flex-wrap: wrap; gap: 6px; }
figure.plot { margin: 0; border: 1px solid #ddd; }
figure.plot figcaption { font-size: 12px; padding: 2px 6px; background: #f6f6f6; }
section.case { border-top: 2px solid #888; margin-top: 2em; }
p.note { font-size: 13px; color: #444; }
"#;

fn check_rows(out: &mut String, r: &CaseResult, with_case: bool) {
    for c in &r.checks {
        let o = c.outcome();
        let class = match o {
            Outcome::Pass => "pass",
            Outcome::Fail => "fail",
            Outcome::KnownFail => "known",
            Outcome::Info => "info",
        };
        let mut note = c.note.clone().unwrap_or_default();
        if let Some(k) = c.known_issue {
            if !note.is_empty() {
                note += "; ";
            }
            note += &format!("known issue: {k}");
        }
        let case = if with_case {
            format!("<td><a href=\"#case-{0}\">{0}</a></td>", esc(&c.case))
        } else {
            String::new()
        };
        let _ = writeln!(
            out,
            "<tr class=\"{class}\">{case}<td>{}</td><td class=\"num\">{:.3e}</td><td>{}</td><td class=\"num\">{}</td>{}<td class=\"res\">{}</td><td>{}</td></tr>",
            esc(&c.quantity),
            c.max_error,
            esc(c.unit),
            fmt_opt(c.criterion),
            goal_cell(c.goal),
            o.label(),
            esc(&note)
        );
    }
}

/// The goal's value and label; the full rationale as the cell's tooltip.
fn goal_cell(goal: Option<Goal>) -> String {
    match goal {
        None => "<td>–</td>".into(),
        Some(g) => format!(
            "<td title=\"{}\">{:.1e} ({})</td>",
            esc(g.rationale),
            g.value,
            esc(g.label)
        ),
    }
}

/// Every goal of a case's checks with its full rationale (what the number is grounded on).
fn goal_list(out: &mut String, r: &CaseResult) {
    let goals: Vec<(&Check, Goal)> = r
        .checks
        .iter()
        .filter_map(|c| c.goal.map(|g| (c, g)))
        .collect();
    if goals.is_empty() {
        return;
    }
    out.push_str("<p class=\"note\">Goals and their grounds:</p><ul class=\"goals\">\n");
    for (c, g) in goals {
        let _ = writeln!(
            out,
            "<li><b>{}</b> ≤ {:.1e} {}: {}</li>",
            esc(&c.quantity),
            g.value,
            esc(c.unit),
            esc(g.rationale)
        );
    }
    out.push_str("</ul>\n");
}

fn table_head(with_case: bool) -> String {
    format!(
        "<table><tr>{}<th>quantity</th><th>max error</th><th>unit</th><th>criterion (scenario book)</th><th>project goal (grounds)</th><th>result</th><th>note</th></tr>\n",
        if with_case { "<th>case</th>" } else { "" }
    )
}

/// The report as an HTML string. `header` is a line about the run (runner, time).
pub fn render(results: &[CaseResult], header: &str) -> String {
    let mut h = String::with_capacity(1 << 20);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>sixdof verification</title><style>{STYLE}</style></head><body>\n<h1>sixdof verification: NESC orbital check cases</h1>\n<p class=\"note\">{}</p>\n",
        esc(header)
    );
    summary(&mut h, results);
    for r in results {
        case_section(&mut h, r);
    }
    h += "</body></html>\n";
    h
}

/// The summary: counts, how to read the table, every check of every case.
fn summary(h: &mut String, results: &[CaseResult]) {
    let sm = Summary::of(results);
    let _ = writeln!(h, "<h2 id=\"summary\">Summary</h2>");
    let _ = writeln!(
        h,
        "<p><b>{}</b> pass, <b>{}</b> FAIL, <b>{}</b> FAIL* (known reference-data discrepancy), {} info, {} case(s) not run. Exit status {}.</p>",
        sm.pass,
        sm.fail,
        sm.known_fail,
        sm.info,
        sm.not_run,
        if sm.ok() { 0 } else { 1 }
    );
    *h += "<p class=\"note\">Criterion: the originating comparison process's per-point criterion (scenario book). Goal: the project's goal and a short label of what its number is grounded on (the full rationale on hover and under each case). FAIL* marks a known, documented discrepancy of the reference data (the harmonics reference rows were produced with GGM05C, not the GEM-T1 the book names and the project ships; see the README, \"What we learned\"): shown and not relaxed, but not counted in the exit status. Differences are ours − reference.</p>\n";
    *h += &table_head(true);
    for r in results {
        if let Some(why) = &r.not_run {
            let _ = writeln!(
                h,
                "<tr class=\"fail\"><td><a href=\"#case-{0}\">{0}</a></td><td colspan=\"5\">NOT RUN: {1}</td><td class=\"res\">FAIL</td><td></td></tr>",
                esc(&r.case),
                esc(why)
            );
        }
        check_rows(h, r, true);
    }
    *h += "</table>\n";
}

/// One case: notes, constants, checks with their goals' grounds, and the plots.
fn case_section(h: &mut String, r: &CaseResult) {
    let _ = writeln!(
        h,
        "<section class=\"case\" id=\"case-{0}\"><h2>Case {0}</h2><p>{1} <span class=\"note\">({2:.1} s)</span></p>",
        esc(&r.case),
        esc(&r.description),
        r.seconds
    );
    if let Some(why) = &r.not_run {
        let _ = writeln!(h, "<p><b>Not run:</b> {}</p></section>", esc(why));
        return;
    }
    for n in &r.notes {
        let _ = writeln!(h, "<p class=\"note\">{}</p>", esc(n));
    }
    if !r.constants.is_empty() {
        *h += "<table><tr><th>constant</th><th>value</th><th>unit</th></tr>\n";
        for (n, v, u) in &r.constants {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td class=\"num\">{v:e}</td><td>{}</td></tr>",
                esc(n),
                esc(u)
            );
        }
        *h += "</table>\n";
    }
    if !r.checks.is_empty() {
        *h += &table_head(false);
        check_rows(h, r, false);
        *h += "</table>\n";
        goal_list(h, r);
    }
    if r.rows.is_empty() {
        *h += "</section>\n";
        return;
    }
    plot_figures(h, r);
}

/// For every quantity, the absolute time history and the difference against the case's reference.
fn plot_figures(h: &mut String, r: &CaseResult) {
    *h += "<div class=\"plots\">\n";
    let t: Vec<f64> = r.rows.iter().map(|o| o.time_s).collect();
    for q in Quantity::ALL {
        let v: Vec<[f64; 3]> = r.rows.iter().map(|o| q.get(o)).collect();
        let svg = plots::plot_components(
            &format!("{} {}", r.case, q.title()),
            q.unit(),
            q.components(),
            &t,
            &v,
        );
        let _ = writeln!(
            h,
            "<figure class=\"plot\" data-case=\"{}\" data-quantity=\"{}\" data-kind=\"absolute\">{svg}<figcaption>{} ({})</figcaption></figure>",
            esc(&r.case),
            q.id(),
            esc(q.title()),
            esc(q.unit())
        );
        match r.diffs.iter().find(|d| d.quantity == q) {
            Some(d) => {
                let svg = plots::plot_components(
                    &format!("{} Δ {}", r.case, q.title()),
                    q.unit(),
                    q.components(),
                    &d.times,
                    &d.diff,
                );
                let _ = writeln!(
                    h,
                    "<figure class=\"plot\" data-case=\"{}\" data-quantity=\"{}\" data-kind=\"difference\">{svg}<figcaption>difference: ours − {}</figcaption></figure>",
                    esc(&r.case),
                    q.id(),
                    esc(&d.against)
                );
            }
            None => {
                let _ = writeln!(
                    h,
                    "<figure class=\"plot\" data-case=\"{}\" data-quantity=\"{}\" data-kind=\"none\"><figcaption>no reference for this quantity</figcaption></figure>",
                    esc(&r.case),
                    q.id()
                );
            }
        }
    }
    *h += "</div></section>\n";
}

/// Writes `dir/report.html`; returns its path.
pub fn write_report(results: &[CaseResult], header: &str, dir: &Path) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join("report.html");
    let tmp = dir.join(format!("report.html.tmp{}", std::process::id()));
    std::fs::write(&tmp, render(results, header))?;
    std::fs::rename(&tmp, &path)?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::super::*;
    use super::*;
    use crate::sim::simulation::DataDir;

    /// The report for two shortened cases, run in-process: the summary, a section per case,
    /// and an absolute and a difference plot for every quantity.
    #[test]
    fn report_has_sections_and_a_plot_per_quantity() {
        let opts = VerifyOptions {
            runner: Runner::Library,
            data: DataDir::default_for_cli(),
            max_duration_s: Some(1200.0),
        };
        let ids = ["2".to_string(), "9D".to_string()];
        let results = verify_all(&ids, &opts, 2, &|_, _| {});
        for r in &results {
            assert!(r.not_run.is_none(), "{:?}", r.not_run);
            assert!(
                r.checks.iter().all(|c| c.max_error.is_finite()),
                "{:#?}",
                r.checks
            );
        }
        // Case 2 differences against Kepler for position; 9D against the reference rows.
        let d = |r: &CaseResult, q| {
            r.diffs
                .iter()
                .find(|d| d.quantity == q)
                .unwrap()
                .against
                .clone()
        };
        assert_eq!(d(&results[0], Quantity::Position), "Kepler solution");
        assert!(d(&results[0], Quantity::EulerLvlh).starts_with("Bulirsch"));
        assert_eq!(d(&results[1], Quantity::Position), "reference rows (JEOD)");
        assert!(d(&results[1], Quantity::EarthFixedPosition).starts_with("Bulirsch"));
        let dir = std::env::temp_dir().join(format!("sixdof-report-test-{}", std::process::id()));
        let path = write_report(&results, "test", &dir).unwrap();
        let html = std::fs::read_to_string(&path).unwrap();
        assert!(html.contains("<h2 id=\"summary\">Summary</h2>"));
        for id in ["2", "9D"] {
            assert!(html.contains(&format!("<section class=\"case\" id=\"case-{id}\">")));
            for q in Quantity::ALL {
                for kind in ["absolute", "difference"] {
                    let tag = format!(
                        "<figure class=\"plot\" data-case=\"{id}\" data-quantity=\"{}\" data-kind=\"{kind}\"><svg",
                        q.id()
                    );
                    assert_eq!(html.matches(&tag).count(), 1, "{tag}");
                }
            }
        }
        assert_eq!(html.matches("<svg").count(), 2 * 6 * 2);
        assert!(html.contains("J2000 position vs Kepler"));
        assert!(html.contains("J2000 position vs reference rows"));
        // Goals print value and label; their full rationale is on hover and under the case.
        let g = cases::reference_row_goals("9D")
            .and_then(|g| g.position)
            .unwrap();
        assert!(html.contains(&format!("<td title=\"{}\">", esc(g.rationale))));
        assert!(html.contains(&format!("{:.1e} ({})</td>", g.value, esc(g.label))));
        assert_eq!(
            html.matches("Goals and their grounds").count(),
            2,
            "cases 2 and 9D"
        );
        assert!(!html.contains("src=\"http"), "self-contained");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
