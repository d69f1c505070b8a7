//! `report.html` of a campaign: one self-contained page of inline SVG (plotters, as the
//! verification report): the percentile bands (0.135 / 50 / 99.865 %, the ±3σ points of a
//! normal) of every recorded output against time, the LVLH scatter of the final position error
//! with its 3σ ellipse (from the sample covariance), histograms of the figures of merit, and
//! the dispersion table.

use crate::campaign::dispersion::{parse, Plan};
use crate::campaign::results::{series_by_run, Column, Table};
use crate::campaign::stats::percentile_sorted;
use crate::verify::plots::{plot_curves, Curve};
use plotters::prelude::*;
use std::fmt::Write as _;

/// The band's percentiles, as fractions: the ±3σ points of a normal and the median.
pub const BAND: [f64; 3] = [0.001_35, 0.5, 0.998_65];

const W: u32 = 560;
const H: u32 = 360;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Per sample time, the [`BAND`] percentiles of output `j` over the runs.
pub fn percentile_bands(
    plan: &Plan,
    ts: &Table,
    j: usize,
) -> Result<(Vec<f64>, [Vec<f64>; 3]), String> {
    let runs = series_by_run(plan, ts)?;
    let m = plan.campaign.outputs.len();
    let n = plan.samples_per_run();
    let times: Vec<f64> = runs
        .values()
        .next()
        .map(|s| s.times_s.clone())
        .unwrap_or_default();
    let mut bands = [Vec::new(), Vec::new(), Vec::new()];
    let mut col = Vec::with_capacity(runs.len());
    for k in 0..n.min(times.len()) {
        col.clear();
        col.extend(
            runs.values()
                .filter(|s| s.times_s.len() == n)
                .map(|s| s.values[k * m + j]),
        );
        col.sort_by(|a, b| a.total_cmp(b));
        for (b, q) in bands.iter_mut().zip(BAND) {
            b.push(percentile_sorted(&col, q));
        }
    }
    Ok((times, bands))
}

fn svg_error(title: &str, e: &str) -> String {
    format!(
        "<svg width=\"{W}\" height=\"{H}\" xmlns=\"http://www.w3.org/2000/svg\"><text x=\"10\" y=\"20\" font-family=\"sans-serif\" font-size=\"12\">{}: {}</text></svg>",
        esc(title),
        esc(e)
    )
}

/// The 3σ ellipse of 2-D points (sample covariance), as a closed polyline.
pub fn ellipse_3sigma(xs: &[f64], ys: &[f64]) -> Vec<(f64, f64)> {
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for (x, y) in xs.iter().zip(ys) {
        sxx += (x - mx) * (x - mx);
        syy += (y - my) * (y - my);
        sxy += (x - mx) * (y - my);
    }
    let d = n - 1.0;
    let (sxx, syy, sxy) = (sxx / d, syy / d, sxy / d);
    // Cholesky of the 2×2 covariance: p = m + 3 L (cos t, sin t).
    let l11 = sxx.max(0.0).sqrt();
    let l21 = if l11 > 0.0 { sxy / l11 } else { 0.0 };
    let l22 = (syy - l21 * l21).max(0.0).sqrt();
    (0..=180)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / 180.0;
            let (c, s) = (3.0 * t.cos(), 3.0 * t.sin());
            (mx + l11 * c, my + l21 * c + l22 * s)
        })
        .collect()
}

fn scatter_svg(title: &str, xl: &str, yl: &str, xs: &[f64], ys: &[f64]) -> String {
    let ell = ellipse_3sigma(xs, ys);
    let all_x = xs.iter().chain(ell.iter().map(|p| &p.0));
    let all_y = ys.iter().chain(ell.iter().map(|p| &p.1));
    let (x0, x1) = all_x.fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
        (a.0.min(*v), a.1.max(*v))
    });
    let (y0, y1) = all_y.fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
        (a.0.min(*v), a.1.max(*v))
    });
    let pad = |a: f64, b: f64| {
        let p = 0.05 * (b - a).max(1e-9);
        (a - p, b + p)
    };
    let ((x0, x1), (y0, y1)) = (pad(x0, x1), pad(y0, y1));
    let mut svg = String::new();
    let r: Result<(), String> = (|| {
        let root = SVGBackend::with_string(&mut svg, (W, H)).into_drawing_area();
        let e = |x: &dyn std::fmt::Display| x.to_string();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 17))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(xl)
            .y_desc(yl)
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(&x))?;
        let blue = RGBColor(30, 60, 200);
        chart
            .draw_series(
                xs.iter()
                    .zip(ys)
                    .map(|(x, y)| Circle::new((*x, *y), 2, blue.mix(0.6).filled())),
            )
            .map_err(|x| e(&x))?
            .label("runs")
            .legend(move |(x, y)| Circle::new((x + 9, y), 3, blue.filled()));
        let red = RGBColor(200, 30, 30);
        chart
            .draw_series(LineSeries::new(ell.iter().copied(), red.stroke_width(2)))
            .map_err(|x| e(&x))?
            .label("3σ ellipse (sample covariance)")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], red));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .draw()
            .map_err(|x| e(&x))?;
        root.present().map_err(|x| e(&x))?;
        Ok(())
    })();
    match r {
        Ok(()) => svg,
        Err(e) => svg_error(title, &e),
    }
}

/// Histogram counts of `xs` in `bins` equal bins over [min, max].
pub fn histogram(xs: &[f64], bins: usize) -> (f64, f64, Vec<usize>) {
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let mut hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if hi <= lo {
        hi = lo + 1e-9_f64.max(lo.abs() * 1e-9);
    }
    let mut c = vec![0; bins];
    for x in xs {
        let k = (((x - lo) / (hi - lo)) * bins as f64) as usize;
        c[k.min(bins - 1)] += 1;
    }
    (lo, hi, c)
}

fn histogram_svg(title: &str, xs: &[f64]) -> String {
    let bins = ((xs.len() as f64).sqrt().ceil() as usize).clamp(5, 60);
    let (lo, hi, c) = histogram(xs, bins);
    let top = *c.iter().max().unwrap_or(&1) as f64 * 1.08;
    let wdt = (hi - lo) / bins as f64;
    let mut svg = String::new();
    let r: Result<(), String> = (|| {
        let root = SVGBackend::with_string(&mut svg, (W, H)).into_drawing_area();
        let e = |x: &dyn std::fmt::Display| x.to_string();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 17))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(50)
            .build_cartesian_2d(lo..hi, 0.0..top.max(1.0))
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .y_desc("runs")
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(&x))?;
        let blue = RGBColor(30, 60, 200);
        chart
            .draw_series(c.iter().enumerate().map(|(k, n)| {
                let x = lo + k as f64 * wdt;
                Rectangle::new([(x, 0.0), (x + wdt, *n as f64)], blue.mix(0.5).filled())
            }))
            .map_err(|x| e(&x))?;
        root.present().map_err(|x| e(&x))?;
        Ok(())
    })();
    match r {
        Ok(()) => svg,
        Err(e) => svg_error(title, &e),
    }
}

/// The dispersion table: one row per dispersed quantity (from the plan's dispersion file).
fn dispersion_rows(plan: &Plan) -> Vec<(String, String)> {
    let Ok(f) = parse(&plan.campaign.dispersion_toml, "dispersion") else {
        return Vec::new();
    };
    let mut rows = Vec::new();
    let mut add3 = |name: &str, d: &Option<[crate::campaign::dist::Dist; 3]>| {
        if let Some(d) = d {
            for (ax, x) in ["X", "Y", "Z"].iter().zip(d) {
                rows.push((format!("{name} {ax}"), x.describe()));
            }
        }
    };
    if let Some(s) = &f.initial_state {
        add3("initial position error, LVLH (m)", &s.position_lvlh_m);
        add3("initial velocity error, LVLH (m/s)", &s.velocity_lvlh_m_s);
    }
    if let Some(a) = &f.attitude {
        add3("attitude error, body (rad)", &a.error_body_rad);
        add3("body-rate error (deg/s)", &a.rate_error_body_deg_s);
    }
    if let Some(m) = &f.mass_properties {
        add3("CoM error, structural (m)", &m.cm_structural_m);
        add3(
            "principal moments error (kg·m²)",
            &m.principal_moments_kg_m2,
        );
        add3(
            "principal axes rotation (rad)",
            &m.principal_axes_rotation_rad,
        );
    }
    for l in &f.loads {
        add3(
            &format!("loads[{}] direction (rad)", l.index),
            &l.direction_rad,
        );
    }
    if let Some(s) = &f.initial_state {
        if let Some(c) = &s.covariance_lvlh {
            for (i, ax) in ["x", "y", "z", "vx", "vy", "vz"].iter().enumerate() {
                rows.push((
                    format!("initial state error {ax}, LVLH (covariance)"),
                    format!("N(0, {}²)", c[i][i].sqrt()),
                ));
            }
        }
    }
    let mut add1 = |name: String, d: &Option<crate::campaign::dist::Dist>| {
        if let Some(d) = d {
            rows.push((name, d.describe()));
        }
    };
    if let Some(m) = &f.mass_properties {
        add1("mass (kg)".into(), &m.mass_kg);
    }
    if let Some(d) = &f.drag {
        add1("drag Cd".into(), &d.cd);
        add1("drag area (m²)".into(), &d.area_m2);
    }
    if let Some(a) = &f.atmosphere {
        add1("F10.7 (sfu)".into(), &a.f107);
        add1("F10.7 81-day mean (sfu)".into(), &a.f107_avg);
        add1("Ap".into(), &a.ap);
    }
    for l in &f.loads {
        add1(
            format!("loads[{}] magnitude (N or N·m)", l.index),
            &l.magnitude,
        );
        add1(format!("loads[{}] start time (s)", l.index), &l.start_s);
    }
    rows
}

/// The report page.
pub fn report_html(plan: &Plan, ts: &Table, runs: &Table) -> Result<String, String> {
    let c = &plan.campaign;
    let mut h = String::new();
    let ok = runs
        .column("status")
        .map(|s| match s {
            Column::Str(v) => v.iter().filter(|x| *x == "ok").count(),
            _ => 0,
        })
        .unwrap_or(0);
    let _ = write!(
        h,
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>Monte Carlo: {}</title><style>body{{font-family:sans-serif;max-width:1200px;margin:auto}} figure{{display:inline-block;margin:4px}} table{{border-collapse:collapse}} td,th{{border:1px solid #ccc;padding:2px 8px}}</style></head><body>",
        esc(&c.name)
    );
    let _ = write!(
        h,
        "<h1>Monte Carlo campaign {}</h1><p>{} runs ({} succeeded), seed {}, base {:?}, stop time {} s, output interval {} s.</p>",
        esc(&c.name),
        c.runs,
        ok,
        c.seed,
        match &c.base {
            crate::campaign::dispersion::Base::Case(id) => format!("case {id}"),
            crate::campaign::dispersion::Base::ScenarioToml(_) => "scenario file".into(),
        },
        c.stop_time_s,
        c.output_interval_s
    );
    h.push_str("<h2>Dispersions</h2><table id=\"dispersions\"><tr><th>quantity</th><th>error distribution</th></tr>");
    for (q, d) in dispersion_rows(plan) {
        let _ = write!(h, "<tr><td>{}</td><td>{}</td></tr>", esc(&q), esc(&d));
    }
    h.push_str("</table>");
    h.push_str("<h2>Percentile bands (0.135 %, 50 %, 99.865 %)</h2>");
    let colors = [
        RGBColor(30, 60, 200),
        RGBColor(0, 0, 0),
        RGBColor(200, 30, 30),
    ];
    let labels = ["0.135 %", "median", "99.865 %"];
    for (j, o) in c.outputs.iter().enumerate() {
        let (t, mut bands) = percentile_bands(plan, ts, j)?;
        // A spread far below the value (positions on an orbit) reads only as deviations: plot
        // the band minus the median then, and say so.
        let width = (0..t.len())
            .map(|k| bands[2][k] - bands[0][k])
            .fold(0.0, f64::max);
        let size = bands[1].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let title = if width < 1e-3 * size {
            let median = bands[1].clone();
            for b in bands.iter_mut() {
                for (x, m) in b.iter_mut().zip(&median) {
                    *x -= m;
                }
            }
            format!("{o} − median")
        } else {
            o.clone()
        };
        let curves: Vec<Curve> = bands
            .iter()
            .enumerate()
            .map(|(k, b)| Curve {
                label: labels[k].into(),
                color: colors[k],
                points: t.iter().copied().zip(b.iter().copied()).collect(),
                markers: false,
            })
            .collect();
        let _ = write!(
            h,
            "<figure class=\"band\" data-output=\"{}\">{}</figure>",
            esc(o),
            plot_curves(&title, "", &curves)
        );
    }
    let f = |n: &str| -> Option<Vec<f64>> {
        runs.column(n)
            .and_then(Column::f64s)
            .map(|v| v.iter().copied().filter(|x| x.is_finite()).collect())
    };
    if let (Some(x), Some(y), Some(z)) = (
        f("fom_final_position_error_lvlh_m_X"),
        f("fom_final_position_error_lvlh_m_Y"),
        f("fom_final_position_error_lvlh_m_Z"),
    ) {
        if x.len() >= 3 {
            h.push_str("<h2>Final position error, LVLH of the nominal final state</h2>");
            let _ = write!(
                h,
                "<figure class=\"scatter\">{}</figure><figure class=\"scatter\">{}</figure>",
                scatter_svg(
                    "final position error: X (along track) vs Z (radial, down)",
                    "X (m)",
                    "Z (m)",
                    &x,
                    &z
                ),
                scatter_svg(
                    "final position error: X (along track) vs Y (−orbit normal)",
                    "X (m)",
                    "Y (m)",
                    &x,
                    &y
                )
            );
        }
    }
    h.push_str("<h2>Figures of merit</h2>");
    for n in runs.names.iter().filter(|n| n.starts_with("fom_")) {
        if let Some(v) = f(n) {
            if !v.is_empty() {
                let _ = write!(
                    h,
                    "<figure class=\"histogram\" data-fom=\"{}\">{}</figure>",
                    esc(n),
                    histogram_svg(n, &v)
                );
            }
        }
    }
    h.push_str("</body></html>\n");
    Ok(h)
}
