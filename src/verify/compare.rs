//! Comparison arithmetic: two output tables with the same column names (our CSV format,
//! `outputs::COLUMNS`) matched row by row on time, and the maximum error per column group
//! (position, velocity, acceleration, …). Used by `sixdof run --compare FILE` and by the
//! verification's integration-error checks.

use crate::math::wrap_pi;
use crate::reference::refdata::RefRows;
use crate::sim::outputs::{Outputs, COLUMNS};

/// Two rows match when their times differ by less than this, s.
pub const TIME_MATCH_S: f64 = 1e-6;

/// How a group's per-row difference is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GroupKind {
    /// Euclidean norm of the component differences.
    Vector,
    /// Angles: differences wrapped to (−π, π], then as `Vector`.
    Angles,
    /// Unit quaternion: the smaller of |q − p| and |q + p| (q and −q are the same attitude).
    Quaternion,
}

/// A column group of the output table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Group {
    pub label: &'static str,
    /// Column names.
    pub columns: &'static [&'static str],
    pub unit: &'static str,
    pub kind: GroupKind,
}

macro_rules! group {
    ($label:literal, $unit:literal, $kind:ident, [$($c:literal),+]) => {
        Group { label: $label, unit: $unit, kind: GroupKind::$kind, columns: &[$($c),+] }
    };
}

/// Every output column (but `time`) in exactly one group, in table order.
pub static GROUPS: &[Group] = &[
    group!(
        "position",
        "m",
        Vector,
        ["eiPosition_m_X", "eiPosition_m_Y", "eiPosition_m_Z"]
    ),
    group!(
        "velocity",
        "m/s",
        Vector,
        ["eiVelocity_m_s_X", "eiVelocity_m_s_Y", "eiVelocity_m_s_Z"]
    ),
    group!(
        "acceleration",
        "m/s2",
        Vector,
        ["eiAccel_m_s2_X", "eiAccel_m_s2_Y", "eiAccel_m_s2_Z"]
    ),
    group!(
        "gravitation",
        "m/s2",
        Vector,
        [
            "eiGravitation_m_s2_X",
            "eiGravitation_m_s2_Y",
            "eiGravitation_m_s2_Z"
        ]
    ),
    group!(
        "Earth-fixed position",
        "m",
        Vector,
        ["gePosition_m_X", "gePosition_m_Y", "gePosition_m_Z"]
    ),
    group!("semi-major axis", "m", Vector, ["semiMajorAxis_m"]),
    group!("GAST", "rad", Angles, ["gast_rad"]),
    group!(
        "latitude, longitude",
        "rad",
        Angles,
        ["latitude_rad", "longitude_rad"]
    ),
    group!("altitude", "m", Vector, ["altitudeMsl_m"]),
    group!("air density", "kg/m3", Vector, ["airDensity_kg_m3"]),
    group!("temperature", "K", Vector, ["ambientTemperature_dgK"]),
    group!(
        "Euler angles wrt LVLH",
        "rad",
        Angles,
        [
            "eulerAngle_rad_Roll",
            "eulerAngle_rad_Pitch",
            "eulerAngle_rad_Yaw"
        ]
    ),
    group!(
        "Euler angles wrt J2000",
        "rad",
        Angles,
        [
            "eulerAngleWrtEi_rad_Roll",
            "eulerAngleWrtEi_rad_Pitch",
            "eulerAngleWrtEi_rad_Yaw"
        ]
    ),
    group!(
        "body rates",
        "rad/s",
        Vector,
        [
            "bodyAngularVelocityWrtEi_rad_s_Roll",
            "bodyAngularVelocityWrtEi_rad_s_Pitch",
            "bodyAngularVelocityWrtEi_rad_s_Yaw"
        ]
    ),
    group!(
        "quaternion",
        "1",
        Quaternion,
        [
            "q_eiToBody_s",
            "q_eiToBody_x",
            "q_eiToBody_y",
            "q_eiToBody_z"
        ]
    ),
];

/// The difference of one row's group values (`a − b`, angles wrapped, quaternion sign
/// aligned) and its size.
pub fn group_difference(kind: GroupKind, a: &[f64], b: &[f64]) -> (Vec<f64>, f64) {
    let mut d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    match kind {
        GroupKind::Vector => {}
        GroupKind::Angles => d.iter_mut().for_each(|x| *x = wrap_pi(*x)),
        GroupKind::Quaternion => {
            let plus: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + y).collect();
            if norm(&plus) < norm(&d) {
                d = plus;
            }
        }
    }
    let n = norm(&d);
    (d, n)
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Maximum error of one column group.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupError {
    pub group: Group,
    /// Largest size of the per-row difference (norm over the group's columns).
    pub max_norm: f64,
    /// Largest absolute difference of a single column, and that column.
    pub max_component: f64,
    pub worst_column: &'static str,
    /// Time of the row with the largest `max_norm`.
    pub at_time: f64,
}

/// Result of comparing a run with a reference table.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Rows of the run that found a reference row at the same time.
    pub matched: usize,
    pub run_rows: usize,
    pub reference_rows: usize,
    pub groups: Vec<GroupError>,
    /// Groups the reference table lacks (some column missing).
    pub missing: Vec<&'static str>,
}

/// The run's rows as a table with the CSV column names.
pub fn table_from_outputs(rows: &[Outputs]) -> RefRows {
    RefRows {
        source: "run".into(),
        names: COLUMNS.iter().map(|c| c.name.to_string()).collect(),
        rows: rows
            .iter()
            .map(|o| COLUMNS.iter().map(|c| (c.get)(o)).collect())
            .collect(),
    }
}

/// The row at time `t` (within [`TIME_MATCH_S`]), if the run has one.
pub fn row_at(rows: &[Outputs], t: f64) -> Option<&Outputs> {
    rows.iter().find(|o| (o.time_s - t).abs() < TIME_MATCH_S)
}

/// Pairs (run row, reference row) with equal times (within [`TIME_MATCH_S`]).
pub fn match_times(run: &[f64], reference: &[f64]) -> Vec<(usize, usize)> {
    let mut order: Vec<usize> = (0..reference.len()).collect();
    order.sort_by(|&i, &j| reference[i].total_cmp(&reference[j]));
    let sorted: Vec<f64> = order.iter().map(|&i| reference[i]).collect();
    let mut pairs = Vec::new();
    for (i, &t) in run.iter().enumerate() {
        let k = sorted.partition_point(|&x| x < t - TIME_MATCH_S);
        if k < sorted.len() && (sorted[k] - t).abs() < TIME_MATCH_S {
            pairs.push((i, order[k]));
        }
    }
    pairs
}

/// Compares two tables column group by column group at every common time.
pub fn compare_tables(run: &RefRows, reference: &RefRows) -> Result<Comparison, String> {
    let col = |t: &RefRows, name: &str| t.names.iter().position(|n| n == name);
    let t_run = col(run, "time").ok_or("the run has no 'time' column")?;
    let t_ref = col(reference, "time").ok_or_else(|| {
        format!(
            "{}: no 'time' column (expected the run's CSV column names)",
            reference.source
        )
    })?;
    let times = |t: &RefRows, j: usize| t.rows.iter().map(|r| r[j]).collect::<Vec<f64>>();
    let pairs = match_times(&times(run, t_run), &times(reference, t_ref));
    let mut out = Comparison {
        matched: pairs.len(),
        run_rows: run.rows.len(),
        reference_rows: reference.rows.len(),
        groups: Vec::new(),
        missing: Vec::new(),
    };
    for g in GROUPS {
        let idx: Option<Vec<(usize, usize)>> = g
            .columns
            .iter()
            .map(|c| Some((col(run, c)?, col(reference, c)?)))
            .collect();
        let Some(idx) = idx else {
            out.missing.push(g.label);
            continue;
        };
        let mut e = GroupError {
            group: *g,
            max_norm: 0.0,
            max_component: 0.0,
            worst_column: g.columns[0],
            at_time: f64::NAN,
        };
        for &(i, k) in &pairs {
            let a: Vec<f64> = idx.iter().map(|&(ja, _)| run.rows[i][ja]).collect();
            let b: Vec<f64> = idx.iter().map(|&(_, jb)| reference.rows[k][jb]).collect();
            let (d, n) = group_difference(g.kind, &a, &b);
            // NaN anywhere makes the group's error NaN (never silently skipped).
            let t = run.rows[i][t_run];
            if n.is_nan() {
                if !e.max_norm.is_nan() {
                    e.max_norm = f64::NAN;
                    e.at_time = t;
                }
            } else if !e.max_norm.is_nan() && (n > e.max_norm || e.at_time.is_nan()) {
                e.max_norm = n;
                e.at_time = t;
            }
            for (c, x) in g.columns.iter().zip(&d) {
                if x.is_nan() || x.abs() > e.max_component {
                    e.max_component = x.abs();
                    e.worst_column = c;
                }
            }
        }
        out.groups.push(e);
    }
    Ok(out)
}

/// The comparison as a text table.
pub fn format_comparison(c: &Comparison, reference_name: &str) -> String {
    let mut s = format!(
        "compared with {reference_name}: {} of {} run rows matched a reference row by time ({} reference rows)\n",
        c.matched, c.run_rows, c.reference_rows
    );
    s += &format!(
        "{:<24} {:>6} {:>12} {:>12}  {:<38} {:>10}\n",
        "column group", "unit", "max |Δ|", "max column", "worst column", "at t (s)"
    );
    for g in &c.groups {
        s += &format!(
            "{:<24} {:>6} {:>12.3e} {:>12.3e}  {:<38} {:>10}\n",
            g.group.label,
            g.group.unit,
            g.max_norm,
            g.max_component,
            g.worst_column,
            if g.at_time.is_nan() {
                "-".to_string()
            } else {
                format!("{}", g.at_time)
            }
        );
    }
    if !c.missing.is_empty() {
        s += &format!("not in the reference: {}\n", c.missing.join(", "));
    }
    s
}

/// Per-row difference `a − b` of a 3-vector quantity at the times both series have, with
/// angle wrapping if `angles`. Returns (times, differences).
pub fn vector_differences(
    a: &[(f64, [f64; 3])],
    b: &[(f64, [f64; 3])],
    angles: bool,
) -> (Vec<f64>, Vec<[f64; 3]>) {
    let ta: Vec<f64> = a.iter().map(|x| x.0).collect();
    let tb: Vec<f64> = b.iter().map(|x| x.0).collect();
    let kind = if angles {
        GroupKind::Angles
    } else {
        GroupKind::Vector
    };
    match_times(&ta, &tb)
        .into_iter()
        .map(|(i, k)| {
            let (d, _) = group_difference(kind, &a[i].1, &b[k].1);
            (a[i].0, [d[0], d[1], d[2]])
        })
        .unzip()
}

/// Largest Euclidean norm of a series of 3-vectors (NaN if any is NaN; 0 for none).
pub fn max_norm(d: &[[f64; 3]]) -> f64 {
    let mut m: f64 = 0.0;
    for v in d {
        let n = norm(v);
        if n.is_nan() {
            return f64::NAN;
        }
        m = m.max(n);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn synthetic(n: usize, dt: f64) -> Vec<Outputs> {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                Outputs {
                    time_s: t,
                    r_j2000_m: [7e6 * (t * 1e-3).cos(), 7e6 * (t * 1e-3).sin(), 1e3],
                    v_j2000_m_s: [1.0, 2.0, 3.0],
                    euler_lvlh_rad: [0.1, 3.1, -3.1],
                    q_j2000_to_body: [0.6, 0.8, 0.0, 0.0],
                    ..Default::default()
                }
            })
            .collect()
    }

    #[test]
    fn every_output_column_is_in_exactly_one_group() {
        let mut names: Vec<&str> = GROUPS
            .iter()
            .flat_map(|g| g.columns.iter().copied())
            .collect();
        assert_eq!(names.len(), COLUMNS.len() - 1);
        names.sort();
        names.dedup();
        assert_eq!(names.len(), COLUMNS.len() - 1);
        for c in COLUMNS.iter().skip(1) {
            assert!(names.contains(&c.name), "{} in no group", c.name);
        }
    }

    #[test]
    fn known_differences_are_measured_per_group() {
        let a = synthetic(11, 60.0);
        let mut b = a.clone();
        // Position: (3, 4, 0) m at row 7 only → norm 5, worst column Y (4 m).
        b[7].r_j2000_m[0] -= 3.0;
        b[7].r_j2000_m[1] -= 4.0;
        // Velocity: a ramp 1e-3·i in Z → max 1e-2 at the last row.
        for (i, o) in b.iter_mut().enumerate() {
            o.v_j2000_m_s[2] += 1e-3 * i as f64;
        }
        // Angles across the ±π cut: 3.1 vs −3.1 + 2π·k is a 0 difference; set pitch to
        // −3.1 (a 2π − 6.2 ≈ 0.0832 rad difference, not 6.2).
        b[2].euler_lvlh_rad[1] = -3.1;
        // Quaternion sign flip: the same attitude.
        b[3].q_j2000_to_body = [-0.6, -0.8, 0.0, 0.0];
        let c = compare_tables(&table_from_outputs(&a), &table_from_outputs(&b)).unwrap();
        assert_eq!(c.matched, 11);
        let g = |l: &str| c.groups.iter().find(|g| g.group.label == l).unwrap();
        let p = g("position");
        assert_eq!(p.max_norm, 5.0);
        assert_eq!(p.max_component, 4.0);
        assert_eq!(p.worst_column, "eiPosition_m_Y");
        assert_eq!(p.at_time, 420.0);
        let v = g("velocity");
        assert!((v.max_norm - 1e-2).abs() < 1e-15, "{}", v.max_norm);
        assert_eq!(v.at_time, 600.0);
        let e = g("Euler angles wrt LVLH");
        assert!(
            (e.max_norm - (2.0 * PI - 6.2)).abs() < 1e-12,
            "{}",
            e.max_norm
        );
        assert_eq!(g("quaternion").max_norm, 0.0);
        assert_eq!(g("acceleration").max_norm, 0.0);
        assert!(c.missing.is_empty());
    }

    #[test]
    fn rows_match_on_time_and_missing_columns_are_reported() {
        let a = synthetic(5, 60.0);
        let mut t = table_from_outputs(&synthetic(3, 120.0));
        // Reference with only time and position, in reverse order.
        t.names.truncate(4);
        for r in &mut t.rows {
            r.truncate(4);
        }
        t.rows.reverse();
        let c = compare_tables(&table_from_outputs(&a), &t).unwrap();
        assert_eq!(c.matched, 3, "t = 0, 120, 240");
        assert_eq!(c.groups.len(), 1);
        assert_eq!(c.groups[0].max_norm, 0.0);
        assert!(c.missing.contains(&"velocity"));
        let text = format_comparison(&c, "ref.csv");
        assert!(text.contains("3 of 5 run rows"), "{text}");
    }

    #[test]
    fn nan_is_an_error_not_a_skip() {
        let a = synthetic(3, 60.0);
        let mut b = a.clone();
        b[1].r_j2000_m[2] = f64::NAN;
        let c = compare_tables(&table_from_outputs(&a), &table_from_outputs(&b)).unwrap();
        assert!(c.groups[0].max_norm.is_nan());
        assert!(max_norm(&[[0.0, f64::NAN, 0.0]]).is_nan());
    }

    #[test]
    fn vector_differences_wrap_angles_and_match_times() {
        let a = vec![(0.0, [3.1, 0.0, 1.0]), (60.0, [0.0, 0.0, 0.0])];
        let b = vec![(60.0, [0.0, 0.5, 0.0]), (0.0, [-3.1, 0.0, 0.0])];
        let (t, d) = vector_differences(&a, &b, true);
        assert_eq!(t, vec![0.0, 60.0]);
        assert!((d[0][0] - (6.2 - 2.0 * PI)).abs() < 1e-12);
        assert_eq!(d[1], [0.0, -0.5, 0.0]);
        assert!((max_norm(&d) - ((6.2 - 2.0 * PI).powi(2) + 1.0).sqrt()).abs() < 1e-12);
        assert_eq!(wrap_pi(-PI), PI);
    }
}
