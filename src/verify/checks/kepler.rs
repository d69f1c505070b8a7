//! The two-body (Kepler) solution from the run's first state: position and semi-major axis
//! (case 2, point-mass gravity and no loads).

use super::super::compare::vector_differences;
use super::super::quantity::{series, Series};
use super::super::{Goal, Quantity};
use super::{Ctx, Findings};
use crate::math::Vec3;
use crate::reference::analytic::kepler_propagate;
use crate::sim::outputs::Outputs;

/// Max |Δr| and |Δa| of a run against the two-body solution from the same initial state.
pub fn kepler_errors(rows: &[Outputs], mu: f64) -> (f64, f64) {
    let r0 = Vec3::from(rows[0].r_j2000_m);
    let v0 = Vec3::from(rows[0].v_j2000_m_s);
    let a0 = crate::sim::dynamics::semi_major_axis(&r0, &v0, mu);
    let [position, ..] = kepler_series(rows, mu);
    let mut dr: f64 = 0.0;
    let mut da: f64 = 0.0;
    for (o, (_, r)) in rows.iter().zip(&position) {
        dr = dr.max((Vec3::from(o.r_j2000_m) - Vec3::from(*r)).norm());
        da = da.max((o.semi_major_axis_m - a0).abs());
    }
    (dr, da)
}

/// The Kepler solution from the first row's state at every row time: position, velocity and
/// acceleration series.
fn kepler_series(rows: &[Outputs], mu: f64) -> [Series; 3] {
    let r0 = Vec3::from(rows[0].r_j2000_m);
    let v0 = Vec3::from(rows[0].v_j2000_m_s);
    let mut out: [Series; 3] = Default::default();
    for o in rows {
        let (r, v) = kepler_propagate(&r0, &v0, mu, o.time_s);
        let a = -mu / r.norm().powi(3) * r;
        for (series, x) in out.iter_mut().zip([r, v, a]) {
            series.push((o.time_s, x.into()));
        }
    }
    out
}

/// Position and semi-major axis against Kepler (the book's criteria, the goal); position,
/// velocity and acceleration differences for the report.
pub fn check(cx: &Ctx, goal: Option<Goal>, out: &mut Findings) {
    let (rows, mu) = (cx.rows, cx.sc.earth.mu_m3_s2);
    let (dr, da) = kepler_errors(rows, mu);
    let book = cx.case.book;
    out.push("J2000 position vs Kepler", dr, "m")
        .with_criterion(book.position_m)
        .with_goal(goal);
    out.push("semi-major axis vs Kepler", da, "m")
        .with_criterion(book.semi_major_axis_m)
        .with_goal(goal);
    let quantities = [
        Quantity::Position,
        Quantity::Velocity,
        Quantity::Acceleration,
    ];
    for (q, theirs) in quantities.into_iter().zip(kepler_series(rows, mu)) {
        let (t, d) = vector_differences(&series(rows, q), &theirs, false);
        out.diff(q, "Kepler solution", t, d);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kepler_errors_measure_a_known_offset() {
        let mu = 3.986004415e14;
        let r0 = Vec3::new(7.0e6, 0.0, 0.0);
        let v0 = Vec3::new(0.0, (mu / 7.0e6f64).sqrt(), 0.0);
        let mut rows: Vec<Outputs> = (0..20)
            .map(|i| {
                let t = i as f64 * 60.0;
                let (r, v) = kepler_propagate(&r0, &v0, mu, t);
                Outputs {
                    time_s: t,
                    r_j2000_m: r.into(),
                    v_j2000_m_s: v.into(),
                    semi_major_axis_m: 7.0e6,
                    ..Default::default()
                }
            })
            .collect();
        rows[10].r_j2000_m[2] += 2.5e-3;
        rows[12].semi_major_axis_m += 0.25;
        let (dr, da) = kepler_errors(&rows, mu);
        assert!((dr - 2.5e-3).abs() < 1e-8, "{dr}");
        assert!((da - 0.25).abs() < 1e-6, "{da}");
    }
}
