//! Time-history plots for the report (plotters, SVG backend: text stays `<text>` elements, so
//! no font files or fontconfig are needed).

use plotters::prelude::*;

/// Plot size, pixels.
pub const WIDTH: u32 = 560;
pub const HEIGHT: u32 = 300;

/// At most this many points per curve (longer series are decimated, keeping each bucket's
/// extreme points so peaks survive).
pub const MAX_POINTS: usize = 800;

const COLORS: [RGBColor; 3] = [
    RGBColor(200, 30, 30),
    RGBColor(20, 140, 40),
    RGBColor(30, 60, 200),
];

/// Reduces a curve to at most about `MAX_POINTS` points: in each bucket the first, minimum
/// and maximum points are kept, in time order.
pub fn decimate(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= MAX_POINTS {
        return (0..n).map(|i| (t[i], y[i])).collect();
    }
    let buckets = MAX_POINTS / 3;
    let size = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(3 * buckets + 1);
    for b in (0..n).step_by(size) {
        let end = (b + size).min(n);
        let idx = b..end;
        let imin = idx
            .clone()
            .min_by(|&i, &j| y[i].total_cmp(&y[j]))
            .unwrap_or(b);
        let imax = idx.max_by(|&i, &j| y[i].total_cmp(&y[j])).unwrap_or(b);
        let mut keep = [b, imin, imax];
        keep.sort_unstable();
        for (k, &i) in keep.iter().enumerate() {
            if k == 0 || i != keep[k - 1] {
                out.push((t[i], y[i]));
            }
        }
    }
    if out.last().map(|p| p.0) != Some(t[n - 1]) {
        out.push((t[n - 1], y[n - 1]));
    }
    out
}

fn tick_label(v: f64, span: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if span.abs() < 1e-2 || v.abs() >= 1e5 || v.abs() < 1e-3 {
        format!("{v:.2e}")
    } else {
        let digits = (2.0 - span.log10().floor()).clamp(0.0, 6.0) as usize;
        format!("{v:.digits$}")
    }
}

/// One plot of the three components of a vector quantity against time: an SVG document.
/// Non-finite values are dropped from the curves (and said in the title).
pub fn plot_components(
    title: &str,
    y_label: &str,
    labels: [&str; 3],
    times: &[f64],
    values: &[[f64; 3]],
) -> String {
    match try_plot(title, y_label, labels, times, values) {
        Ok(s) => s,
        Err(e) => format!(
            "<svg width=\"{WIDTH}\" height=\"{HEIGHT}\" xmlns=\"http://www.w3.org/2000/svg\"><text x=\"10\" y=\"20\" font-family=\"sans-serif\" font-size=\"12\">{}: plot failed: {}</text></svg>",
            super::report::esc(title),
            super::report::esc(&e)
        ),
    }
}

/// The three component curves, decimated, without non-finite points; the caption says how
/// many values were not drawn.
fn finite_curves(
    title: &str,
    times: &[f64],
    values: &[[f64; 3]],
) -> (Vec<Vec<(f64, f64)>>, String) {
    let curves = (0..3)
        .map(|k| {
            let y: Vec<f64> = values.iter().map(|v| v[k]).collect();
            decimate(times, &y)
                .into_iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect()
        })
        .collect();
    let dropped = values.iter().flatten().filter(|v| !v.is_finite()).count();
    let caption = if dropped > 0 {
        format!("{title} ({dropped} non-finite values not drawn)")
    } else {
        title.to_string()
    };
    (curves, caption)
}

/// The plotted ranges (t0, t1, y0, y1) of the curves: their extent, the y range padded by 5 %
/// (a flat curve by 1e-9 of its value), defaults when nothing is finite.
fn plot_range(curves: &[Vec<(f64, f64)>]) -> (f64, f64, f64, f64) {
    let all = curves.iter().flatten();
    let (mut t0, mut t1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(t, y) in all {
        t0 = t0.min(t);
        t1 = t1.max(t);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !t0.is_finite() {
        (t0, t1, y0, y1) = (0.0, 1.0, -1.0, 1.0);
    }
    if t1 <= t0 {
        t1 = t0 + 1.0;
    }
    if y1 - y0 <= 1e-300 + 1e-12 * y0.abs().max(y1.abs()) {
        let pad = if y0 == 0.0 { 1e-12 } else { y0.abs() * 1e-9 };
        y0 -= pad;
        y1 += pad;
    } else {
        let pad = 0.05 * (y1 - y0);
        y0 -= pad;
        y1 += pad;
    }
    (t0, t1, y0, y1)
}

fn try_plot(
    title: &str,
    y_label: &str,
    labels: [&str; 3],
    times: &[f64],
    values: &[[f64; 3]],
) -> Result<String, String> {
    let (curves, caption) = finite_curves(title, times, values);
    let (t0, t1, y0, y1) = plot_range(&curves);
    let span = y1 - y0;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        let e = |x: &dyn std::fmt::Display| x.to_string();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 17))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(78)
            .build_cartesian_2d(t0..t1, y0..y1)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(y_label)
            .x_labels(7)
            .y_labels(6)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| tick_label(*v, span))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(&x))?;
        for (k, c) in curves.iter().enumerate() {
            let color = COLORS[k];
            let style = ShapeStyle::from(&color).stroke_width(1);
            chart
                .draw_series(LineSeries::new(c.iter().copied(), style))
                .map_err(|x| e(&x))?
                .label(labels[k])
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
            // Sparse series (reference rows): mark the samples.
            if c.len() <= 60 {
                chart
                    .draw_series(c.iter().map(|&p| Circle::new(p, 2, color.filled())))
                    .map_err(|x| e(&x))?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .draw()
            .map_err(|x| e(&x))?;
        root.present().map_err(|x| e(&x))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plot_is_an_svg_with_text_and_curves() {
        let t: Vec<f64> = (0..481).map(|i| i as f64 * 60.0).collect();
        let v: Vec<[f64; 3]> = t.iter().map(|t| [t.sin(), t.cos(), 1e-7 * t]).collect();
        let s = plot_components("J2000 position", "m", ["X", "Y", "Z"], &t, &v);
        assert!(s.starts_with("<svg"), "{}", &s[..100]);
        assert!(s.contains("J2000 position") && s.contains("time (s)"));
        std::fs::write(std::env::temp_dir().join("sixdof-plot-test.svg"), &s).unwrap();
        for color in ["#C81E1E", "#148C28", "#1E3CC8"] {
            // The curve and its legend mark.
            let n = s
                .matches("<polyline")
                .zip(s.split("<polyline").skip(1))
                .filter(|(_, rest)| rest.split('>').next().unwrap_or("").contains(color))
                .count();
            assert_eq!(n, 2, "{color}");
        }
        for label in ["X", "Y", "Z"] {
            assert!(s.contains(&format!("\n{label}\n</text>")), "legend {label}");
        }
        // Degenerate data still plots.
        let s = plot_components("zero", "m", ["X", "Y", "Z"], &t[..2], &[[0.0; 3]; 2]);
        assert!(s.contains("<svg") && !s.contains("plot failed"));
        let s = plot_components("nan", "m", ["X", "Y", "Z"], &t[..2], &[[f64::NAN; 3]; 2]);
        assert!(s.contains("6 non-finite values not drawn"), "{s}");
    }

    #[test]
    fn decimation_keeps_extremes_and_ends() {
        let t: Vec<f64> = (0..10_000).map(|i| i as f64).collect();
        let mut y = vec![0.0; 10_000];
        y[5_003] = 7.0;
        y[7_777] = -3.0;
        let d = decimate(&t, &y);
        assert!(d.len() <= MAX_POINTS + 1, "{}", d.len());
        assert!(d.contains(&(5_003.0, 7.0)) && d.contains(&(7_777.0, -3.0)));
        assert_eq!(d.first(), Some(&(0.0, 0.0)));
        assert_eq!(d.last(), Some(&(9_999.0, 0.0)));
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
    }
}
