//! The self-contained HTML report of a verification (`target/verify/report.html`): the
//! scorecard (one row per case and the margin picture, [`super::scorecard`]), the counts, then
//! per case its checks (information rows folded), for every plotted quantity the absolute time
//! history and the difference against the case's reference, and for the MET cases the
//! atmosphere along the run (inline SVG, no external files).

use super::{plots, scorecard, CaseResult, Check, Goal, Quantity, Summary};
use crate::sim::outputs::Outputs;
use crate::sim::scenario::{self, AtmosphereModelKind};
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
td.num { text-align: right; font-family: monospace; white-space: nowrap; }
tr.pass td.res { background: #d8f0d8; }
tr.info td.res { background: #eee; }
tr.fail td.res { background: #f5c6c6; font-weight: bold; }
tr.known td.res { background: #f8e0b0; font-weight: bold; }
table.scorecard td { vertical-align: top; }
figure.margins { margin: 0.5em 0 1em 0; border: 1px solid #ddd; display: inline-block; }
figure.margins figcaption { font-size: 12px; padding: 2px 6px; background: #f6f6f6; }
figure.margins a:hover rect { fill: #eef3ff; }
details > summary { cursor: pointer; font-size: 13px; color: #333; margin: 0.3em 0; }
.plots { display: flex; flex-wrap: wrap; gap: 6px; }
figure.plot { margin: 0; border: 1px solid #ddd; }
figure.plot figcaption { font-size: 12px; padding: 2px 6px; background: #f6f6f6; }
section.case { border-top: 2px solid #888; margin-top: 2em; }
p.note { font-size: 13px; color: #444; }
"#;

/// The table rows of the case's checks that `keep` selects.
fn check_rows(out: &mut String, r: &CaseResult, with_case: bool, keep: &dyn Fn(&Check) -> bool) {
    for c in r.checks.iter().filter(|c| keep(c)) {
        let o = c.outcome();
        let class = scorecard::css_class(o.label());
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

/// Whether a check has a criterion or goal (the others are information rows).
fn limited(c: &Check) -> bool {
    scorecard::worst_margin(c).is_some()
}

/// The report as an HTML string. `header` is a line about the run (runner, time).
///
/// The body carries `data-plots`, the number of plots (SVG figures) the report holds; a short
/// inline script counts those the browser actually lays out into `data-rendered-plots`, which
/// the browser test compares.
pub fn render(results: &[CaseResult], header: &str) -> String {
    let mut body = String::with_capacity(1 << 20);
    scorecard::render(&mut body, results);
    summary(&mut body, results);
    for r in results {
        case_section(&mut body, r);
    }
    let plots = body.matches("<figure class=\"plot\"").count()
        - body.matches("data-kind=\"none\"").count()
        + body.matches("<figure class=\"margins\"").count();
    let mut h = String::with_capacity(body.len() + 4096);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>sixdof verification</title><link rel=\"icon\" href=\"data:,\"><style>{STYLE}</style></head><body data-plots=\"{plots}\">\n<h1>sixdof verification: NESC orbital check cases</h1>\n<p class=\"note\">{}</p>\n",
        esc(header)
    );
    h += &body;
    h += RENDER_COUNT;
    h += "</body></html>\n";
    h
}

/// Counts the plots the browser lays out (non-empty boxes) into `data-rendered-plots`.
const RENDER_COUNT: &str = "<script>(function () { var n = 0; document.querySelectorAll('figure.plot svg, figure.margins svg').forEach(function (s) { var b = s.getBoundingClientRect(); if (b.width > 0 && b.height > 0) { n++; } }); document.body.setAttribute('data-rendered-plots', String(n)); })();</script>\n";

/// The counts, how to read the tables, and every check of every case (folded).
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
    *h += "<p class=\"note\">Criterion: the originating comparison process's per-point criterion (scenario book). Goal: the project's goal and a short label of what its number is grounded on (the full rationale on hover and under each case). FAIL* would mark a known, documented defect of the reference data (none is declared: the harmonics cases run the reference's own field, GGM05C): shown and not relaxed, but not counted in the exit status. Differences are ours − reference. Machine-readable: junit.xml (one test case per check) and summary.json beside this file.</p>\n";
    let n: usize = results.iter().map(|r| r.checks.len()).sum();
    let _ = writeln!(
        h,
        "<details class=\"all-checks\"><summary>Every check of every case ({n} rows)</summary>"
    );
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
        check_rows(h, r, true, &|_| true);
    }
    *h += "</table></details>\n";
}

/// One case: notes, constants, checks with their goals' grounds (information rows folded),
/// and the plots.
fn case_section(h: &mut String, r: &CaseResult) {
    let _ = writeln!(
        h,
        "<section class=\"case\" id=\"case-{0}\"><h2>Case {0}</h2><p>{1} <span class=\"note\">({2:.1} s; <a href=\"#scorecard\">scorecard</a>)</span></p>",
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
    let checked = r.checks.iter().filter(|c| limited(c)).count();
    if checked > 0 {
        *h += &table_head(false);
        check_rows(h, r, false, &limited);
        *h += "</table>\n";
        goal_list(h, r);
    }
    let info = r.checks.len() - checked;
    if info > 0 {
        let _ = writeln!(
            h,
            "<details class=\"info\"><summary>{info} information row(s): no criterion or goal</summary>"
        );
        *h += &table_head(false);
        check_rows(h, r, false, &|c| !limited(c));
        *h += "</table></details>\n";
    }
    if r.rows.is_empty() {
        *h += "</section>\n";
        return;
    }
    plot_figures(h, r);
    atmosphere_figures(h, r);
    *h += "</section>\n";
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
    *h += "</div>\n";
}

/// An atmosphere history: id, title, unit, and its value in a row.
type AtmosphereSeries = (
    &'static str,
    &'static str,
    &'static str,
    fn(&Outputs) -> f64,
);

/// The atmosphere along the run of a MET case (density, temperature, geodetic altitude), as
/// the NESC report's atmospheric property plots show them.
fn atmosphere_figures(h: &mut String, r: &CaseResult) {
    let met =
        scenario::case(&r.case).is_ok_and(|sc| sc.atmosphere.model == AtmosphereModelKind::Met);
    if !met {
        return;
    }
    let t: Vec<f64> = r.rows.iter().map(|o| o.time_s).collect();
    let mut note = String::from(
        "MET density and temperature at the centre of mass, and its geodetic altitude (WGS-84), at every output row. ",
    );
    note += if super::cases::case_entry(&r.case).is_some_and(|c| c.rows().is_some()) {
        "The case's reference rows carry no density, temperature or altitude columns, so only the run is drawn"
    } else {
        "The case has no reference rows; only the run is drawn"
    };
    if r.checks.iter().any(|c| c.quantity.starts_with("drag")) {
        note +=
            "; the drag acceleration check above compares the density through the drag it makes";
    }
    let _ = writeln!(
        h,
        "<h3>Atmosphere along the run</h3><p class=\"note\">{}.</p><div class=\"plots\">",
        esc(&note)
    );
    let series: [AtmosphereSeries; 3] = [
        ("density", "density", "kg/m³", |o| o.density_kg_m3),
        ("temperature", "temperature", "K", |o| o.temperature_k),
        ("altitude", "geodetic altitude", "m", |o| o.altitude_m),
    ];
    for (id, title, unit, get) in series {
        let y: Vec<f64> = r.rows.iter().map(get).collect();
        let svg = plots::plot_scalar(&format!("{} {title}", r.case), unit, (&t, &y), None);
        let _ = writeln!(
            h,
            "<figure class=\"plot\" data-case=\"{}\" data-quantity=\"{id}\" data-kind=\"atmosphere\">{svg}<figcaption>{title} ({unit})</figcaption></figure>",
            esc(&r.case)
        );
    }
    *h += "</div>\n";
}

/// Writes `dir/report.html`; returns its path.
pub fn write_report(results: &[CaseResult], header: &str, dir: &Path) -> std::io::Result<PathBuf> {
    write_atomically(dir, "report.html", &render(results, header))
}

/// Writes `dir/name` through a temporary file and a rename (a reader never sees half a
/// file); returns its path.
pub(super) fn write_atomically(dir: &Path, name: &str, text: &str) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join(name);
    let tmp = dir.join(format!("{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, text)?;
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
        // Two plots per quantity and case (neither flies the MET atmosphere), and the
        // scorecard's margin picture; the body says how many.
        assert_eq!(html.matches("<svg").count(), 2 * 6 * 2 + 1);
        assert!(html.contains("<body data-plots=\"25\">"));
        assert_eq!(html.matches("data-kind=\"atmosphere\"").count(), 0);
        // The page opens on the scorecard, a row per case linking to its section.
        let at = |s: &str| html.find(s).unwrap_or_else(|| panic!("{s}"));
        assert!(at("<h2 id=\"scorecard\">") < at("<h2 id=\"summary\">"));
        for id in ["2", "9D"] {
            assert!(html.contains(&format!("<td><a href=\"#case-{id}\">{id}</a></td>")));
        }
        // Information rows are folded under each case (case 2 has its conservation drifts).
        let info = results[0].checks.iter().filter(|c| !limited(c)).count();
        assert!(info > 0);
        assert!(html.contains(&format!(
            "<details class=\"info\"><summary>{info} information row(s)"
        )));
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
    /// A MET case shows the atmosphere along the run: density, temperature and geodetic
    /// altitude, with the run's values (a case without the atmosphere shows none).
    #[test]
    fn met_cases_plot_the_atmosphere_along_the_run() {
        let opts = VerifyOptions {
            runner: Runner::Library,
            data: DataDir::default_for_cli(),
            max_duration_s: Some(600.0),
        };
        let results = verify_all(&["5A".to_string()], &opts, 1, &|_, _| {});
        let r = &results[0];
        assert!(r.not_run.is_none(), "{:?}", r.not_run);
        // The rows hold the MET values: a density of a few 1e-12 kg/m³ near 400 km.
        let rho = r.rows[0].density_kg_m3;
        assert!(rho > 1e-13 && rho < 1e-10, "{rho}");
        assert!(r.rows[0].temperature_k > 500.0 && r.rows[0].altitude_m > 1e5);
        let html = render(&results, "test");
        for q in ["density", "temperature", "altitude"] {
            let tag = format!(
                "<figure class=\"plot\" data-case=\"5A\" data-quantity=\"{q}\" data-kind=\"atmosphere\"><svg"
            );
            assert_eq!(html.matches(&tag).count(), 1, "{tag}");
        }
        let at = html.find("data-quantity=\"density\"").unwrap();
        assert!(
            html.contains("The case has no reference rows"),
            "{}",
            &html[at..at + 3000]
        );
        let fig = &html[at..at + html[at..].find("</figure>").unwrap()];
        let texts: Vec<&str> = fig
            .split("</text>")
            .filter_map(|x| x.rsplit('>').next())
            .map(str::trim)
            .collect();
        // Density ticks carry a common exponent on the unit, not exponents on every tick.
        assert!(
            texts
                .iter()
                .any(|t| t.starts_with("×1e-") && t.ends_with(" kg/m³")),
            "{texts:?}"
        );
        assert!(
            texts.iter().all(|t| !t.contains("e-") || t.contains("kg")),
            "{texts:?}"
        );
        assert!(html.contains(&format!(
            "<body data-plots=\"{}\">",
            6 + r.diffs.len() + 3 + 1
        )));
    }
}
