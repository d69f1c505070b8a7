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

/// How an axis prints its numbers: values are divided by `factor` and the unit carries the
/// SI prefix (`km`, `µrad/s`) or, for units a prefix would garble (`kg/m³`, `K`, none), a
/// common exponent (`×1e-12 kg/m³`).
#[derive(Debug, Clone, PartialEq)]
pub struct AxisScale {
    pub factor: f64,
    pub unit: String,
}

const PREFIXES: [(i32, &str); 11] = [
    (-18, "a"),
    (-15, "f"),
    (-12, "p"),
    (-9, "n"),
    (-6, "µ"),
    (-3, "m"),
    (0, ""),
    (3, "k"),
    (6, "M"),
    (9, "G"),
    (12, "T"),
];

/// The scale of an axis spanning `lo..hi` in `unit`: engineering exponent of the larger end.
pub fn axis_scale(lo: f64, hi: f64, unit: &str) -> AxisScale {
    let m = lo.abs().max(hi.abs());
    let e3 = if m > 0.0 && m.is_finite() {
        (m.log10() / 3.0).floor() as i32 * 3
    } else {
        0
    };
    // "m" and "rad" (and their quotients) take a prefix; a kilogram or kelvin one does not
    // read well, and plain numbers have no unit to carry it.
    let prefixable = unit.starts_with('m') || unit.starts_with("rad");
    // Without a prefix, thousands (a 1000 K temperature) read best as they are.
    if e3 == 0 || (!prefixable && e3 == 3) {
        return AxisScale {
            factor: 1.0,
            unit: unit.to_string(),
        };
    }
    match PREFIXES.iter().find(|(e, _)| *e == e3) {
        // Kilo- and mega-metres are read as km and 1000 km.
        Some((e, p)) if prefixable && !(unit.starts_with('m') && *e == 6) => AxisScale {
            factor: 10f64.powi(*e),
            unit: format!("{p}{unit}"),
        },
        Some((6, _)) if unit.starts_with('m') => AxisScale {
            factor: 1e3,
            unit: format!("k{unit}"),
        },
        _ => AxisScale {
            factor: 10f64.powi(e3),
            unit: format!("×1e{e3} {unit}").trim_end().to_string(),
        },
    }
}

/// A tick label: `v` in the scale's units with the digits the tick spacing needs; values that
/// are round-off of zero (below 1e-9 of the span) print as 0.
pub fn tick_label(v: f64, span: f64, scale: &AxisScale) -> String {
    if v.abs() <= 1e-9 * span.abs() || v == 0.0 {
        return "0".into();
    }
    let x = v / scale.factor;
    // About six ticks: their spacing in scaled units sets the decimals.
    let step = (span / scale.factor / 6.0).abs();
    let digits = if step > 0.0 && step.is_finite() {
        (1.0 - step.log10().floor()).clamp(0.0, 9.0) as usize
    } else {
        3
    };
    let s = format!("{x:.digits$}");
    // "-0.00" is round-off too.
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        s
    }
}

/// One curve of a plot: a legend label, its points, and whether its samples are marked.
pub struct Curve {
    pub label: String,
    pub color: RGBColor,
    pub points: Vec<(f64, f64)>,
    /// Mark every sample (sparse series such as reference rows).
    pub markers: bool,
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
    let (points, caption) = finite_curves(title, times, values);
    let curves: Vec<Curve> = points
        .into_iter()
        .enumerate()
        .map(|(k, points)| Curve {
            label: labels[k].to_string(),
            color: COLORS[k],
            markers: points.len() <= 60,
            points,
        })
        .collect();
    plot_curves(&caption, y_label, &curves)
}

/// A scalar time history of the run, with a reference's samples where it has them.
pub fn plot_scalar(
    title: &str,
    unit: &str,
    run: (&[f64], &[f64]),
    reference: Option<(&str, &[f64], &[f64])>,
) -> String {
    let finite = |t: &[f64], y: &[f64]| -> Vec<(f64, f64)> {
        decimate(t, y)
            .into_iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect()
    };
    let mut curves = vec![Curve {
        label: "run".into(),
        color: COLORS[2],
        points: finite(run.0, run.1),
        markers: false,
    }];
    if let Some((label, t, y)) = reference {
        curves.push(Curve {
            label: label.into(),
            color: COLORS[0],
            points: finite(t, y),
            markers: true,
        });
    }
    plot_curves(title, unit, &curves)
}

/// Any set of curves against time: an SVG document (a short error text if plotting fails).
pub fn plot_curves(title: &str, unit: &str, curves: &[Curve]) -> String {
    match try_plot(title, unit, curves) {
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
fn plot_range(curves: &[Curve]) -> (f64, f64, f64, f64) {
    let all = curves.iter().flat_map(|c| &c.points);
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
        // An identically zero curve spans ±1 of the unit (it reads as zero, not as pico-units).
        let pad = if y0 == 0.0 { 1.0 } else { y0.abs() * 1e-9 };
        y0 -= pad;
        y1 += pad;
    } else {
        let pad = 0.05 * (y1 - y0);
        y0 -= pad;
        y1 += pad;
    }
    (t0, t1, y0, y1)
}

fn try_plot(title: &str, unit: &str, curves: &[Curve]) -> Result<String, String> {
    let (t0, t1, y0, y1) = plot_range(curves);
    let span = y1 - y0;
    let scale = axis_scale(y0, y1, unit);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        let e = |x: &dyn std::fmt::Display| x.to_string();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 17))
            .margin(8)
            .x_label_area_size(34)
            .y_label_area_size(78)
            .build_cartesian_2d(t0..t1, y0..y1)
            .map_err(|x| e(&x))?;
        // Seconds as they are: the case times (1000 s, 28 800 s) read best unscaled.
        let seconds = AxisScale {
            factor: 1.0,
            unit: "s".into(),
        };
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(&scale.unit)
            .x_labels(7)
            .y_labels(6)
            .x_label_formatter(&|v| tick_label(*v, t1 - t0, &seconds))
            .y_label_formatter(&|v| tick_label(*v, span, &scale))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(&x))?;
        for c in curves {
            let color = c.color;
            let style = ShapeStyle::from(&color).stroke_width(1);
            chart
                .draw_series(LineSeries::new(c.points.iter().copied(), style))
                .map_err(|x| e(&x))?
                .label(c.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color));
            if c.markers {
                chart
                    .draw_series(c.points.iter().map(|&p| Circle::new(p, 2, color.filled())))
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
        assert!(
            !s.contains("pm"),
            "a zero curve is labelled in the base unit"
        );
        let s = plot_components("nan", "m", ["X", "Y", "Z"], &t[..2], &[[f64::NAN; 3]; 2]);
        assert!(s.contains("6 non-finite values not drawn"), "{s}");
    }

    #[test]
    fn ticks_read_without_round_off_noise() {
        let km = axis_scale(-7.2e6, 7.1e6, "m");
        assert_eq!((km.factor, km.unit.as_str()), (1e3, "km"));
        assert_eq!(tick_label(5000e3, 14.3e6, &km), "5000");
        assert_eq!(axis_scale(-2e-6, 1e-6, "rad/s").unit, "µrad/s");
        assert_eq!(axis_scale(0.0, 0.2, "rad").unit, "mrad");
        assert_eq!(axis_scale(1e3, 9e5, "m").unit, "km");
        let rho = axis_scale(1e-12, 1.9e-11, "kg/m³");
        assert_eq!((rho.factor, rho.unit.as_str()), (1e-12, "×1e-12 kg/m³"));
        assert_eq!(tick_label(1.5e-11, 1.8e-11, &rho), "15.0");
        assert_eq!(
            axis_scale(940.0, 1160.0, "K").unit,
            "K",
            "kelvin as they are"
        );
        assert_eq!(axis_scale(0.0, 0.0, "m").unit, "m");
        // The tick plotters puts at round-off of zero prints as 0, also negative.
        let um = axis_scale(-9e-5, 8e-5, "m");
        assert_eq!(um.unit, "µm");
        assert_eq!(tick_label(5.17e-26, 1.7e-4, &um), "0");
        assert_eq!(tick_label(-3.1e-21, 1.7e-4, &um), "0");
        assert_eq!(tick_label(-5e-5, 1.7e-4, &um), "-50");
        // A whole difference plot around zero: no tick in exponent notation.
        let t: Vec<f64> = (0..500).map(|i| i as f64 * 60.0).collect();
        let v: Vec<[f64; 3]> = t
            .iter()
            .map(|t| [1e-4 * (t / 3e3).sin(), -7e-5 * (t / 2e3).cos(), 0.0])
            .collect();
        let s = plot_components("Δ position", "m", ["X", "Y", "Z"], &t, &v);
        assert!(s.contains("µm"), "the unit carries the prefix");
        let texts: Vec<&str> = s
            .split("<text")
            .skip(1)
            .filter_map(|x| x.split_once('>'))
            .map(|(_, x)| x.split("</text").next().unwrap_or("").trim())
            .collect();
        assert!(texts.contains(&"0"), "{texts:?}");
        assert!(texts.iter().all(|x| !x.contains("e-")), "{texts:?}");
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
