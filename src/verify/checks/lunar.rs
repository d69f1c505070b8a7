//! The lunar cases' checks without reference rows (Moon-centred): the torque-free body's
//! invariants, the point-mass orbit's (CC04 run again with a point-mass Moon), CC04's VO-held
//! attitude against the orbit's own rate, the field-degree difference (CC03 at 8×8) and the
//! lunar-frame sensitivity (the PA frame turned by 1e-6 rad, the book's DE421-vs-DE440
//! estimate).

use super::super::Goal;
use super::{quat, Ctx, Findings};
use crate::math::Vec3;
use crate::sim::outputs::Outputs;
use crate::sim::scenario::{GravityModelKind, Scenario};
use crate::sim::simulation::Simulation;

/// The scenario run in-process (the variants of a study).
fn run(cx: &Ctx, sc: &Scenario) -> Result<Vec<Outputs>, String> {
    Simulation::new(sc, &cx.opts.data)
        .and_then(|mut s| s.run(|_| {}))
        .map_err(|e| e.to_string())
}

/// Largest position difference between two runs' rows (NaN if they do not pair up).
fn max_position_difference(a: &[Outputs], b: &[Outputs]) -> f64 {
    if a.len() != b.len() {
        return f64::NAN;
    }
    a.iter()
        .zip(b)
        .map(|(x, y)| (Vec3::from(x.r_j2000_m) - Vec3::from(y.r_j2000_m)).norm())
        .fold(0.0, f64::max)
}

/// Rotational kinetic energy and inertial angular momentum drifts (relative, max from t = 0)
/// of the torque-free body, with the goal.
pub fn torque_free(cx: &Ctx, goal: Goal, out: &mut Findings) {
    if cx.rows.is_empty() {
        return;
    }
    let j = crate::sim::dynamics::inertia_matrix(&cx.sc.vehicle.inertia_kg_m2);
    let inv = |o: &Outputs| {
        let w = Vec3::from(o.w_body_rad_s);
        let h = j * w;
        (0.5 * w.dot(&h), quat(o).to_transform().transpose() * h)
    };
    let (k0, l0) = inv(&cx.rows[0]);
    let (mut dk, mut dl) = (0.0f64, 0.0f64);
    for o in cx.rows {
        let (k, l) = inv(o);
        dk = dk.max(((k - k0) / k0).abs());
        dl = dl.max((l - l0).norm() / l0.norm());
    }
    let note = Some("torque-free body: max relative drift from t = 0".to_string());
    out.push("rotational kinetic energy drift (relative)", dk, "1")
        .with_goal(Some(goal))
        .with_note(note.clone());
    out.push("inertial angular momentum drift (relative)", dl, "1")
        .with_goal(Some(goal))
        .with_note(note);
}

/// The case again with a point-mass Moon: orbital energy and angular momentum drifts.
pub fn point_mass_orbit(cx: &Ctx, out: &mut Findings) {
    cx.step("point-mass run");
    let mut sc = cx.sc.clone();
    sc.gravity.model = GravityModelKind::PointMass;
    (sc.gravity.degree, sc.gravity.order) = (0, 0);
    let rows = match run(cx, &sc) {
        Ok(r) => r,
        Err(e) => return out.failed(format!("point-mass run failed: {e}")),
    };
    let mu = sc.moon.mu_m3_s2;
    let orbit = |o: &Outputs| {
        let (r, v) = (Vec3::from(o.r_j2000_m), Vec3::from(o.v_j2000_m_s));
        (0.5 * v.norm_squared() - mu / r.norm(), r.cross(&v))
    };
    let (e0, h0) = orbit(&rows[0]);
    let (mut de, mut dh) = (0.0f64, 0.0f64);
    for o in &rows {
        let (e, h) = orbit(o);
        de = de.max(((e - e0) / e0).abs());
        dh = dh.max((h - h0).norm() / h0.norm());
    }
    let note = Some("the case with a point-mass Moon: max relative drift from t = 0".to_string());
    out.push("orbital energy drift, point-mass Moon", de, "1")
        .with_note(note.clone());
    out.push("orbital ang. momentum drift, point-mass Moon", dh, "1")
        .with_note(note);
}

/// The VO-held attitude against the orbit's own rate: on principal axes (the Apollo products
/// removed, so the pitch rate stays the book's), the pitch angle relative to VO against
/// ∫(h/r² − ω_y) dt from the trajectory; the goal is relative to that integral.
pub fn vo_attitude(cx: &Ctx, goal: Goal, out: &mut Findings) {
    cx.step("principal-axes run");
    let mut sc = cx.sc.clone();
    let j = sc.vehicle.inertia_kg_m2;
    sc.vehicle.inertia_kg_m2 = [
        [j[0][0], 0.0, 0.0],
        [0.0, j[1][1], 0.0],
        [0.0, 0.0, j[2][2]],
    ];
    let rows = match run(cx, &sc) {
        Ok(r) => r,
        Err(e) => return out.failed(format!("principal-axes run failed: {e}")),
    };
    let omega_y = -sc.attitude.rate_wrt_inertial_body_deg_s[1].to_radians();
    let orbit_rate = |o: &Outputs| {
        let (r, v) = (Vec3::from(o.r_j2000_m), Vec3::from(o.v_j2000_m_s));
        r.cross(&v).norm() / r.norm_squared()
    };
    let (mut lag, mut worst) = (0.0f64, 0.0f64);
    for k in 1..rows.len() {
        let (a, b) = (&rows[k - 1], &rows[k]);
        lag += 0.5 * (b.time_s - a.time_s) * (orbit_rate(a) + orbit_rate(b) - 2.0 * omega_y);
        worst = worst.max((b.euler_lvlh_rad[1] - lag).abs());
    }
    out.push(
        "pitch wrt VO vs ∫(h/r² − ω_y) dt (relative)",
        worst / lag.abs(),
        "1",
    )
    .with_goal(Some(goal))
    .with_note(Some(format!(
        "products of inertia removed (the book's make Euler's equations turn the rate); lag of the body behind VO at the end {:.4}°",
        lag.to_degrees()
    )));
}

/// The field-degree difference: the case at `degree` × `degree` against the case's field.
pub fn field_degree(cx: &Ctx, degree: usize, out: &mut Findings) {
    cx.step("low-degree run");
    let mut sc = cx.sc.clone();
    (sc.gravity.degree, sc.gravity.order) = (degree, degree);
    match run(cx, &sc) {
        Err(e) => out.failed(format!("{degree}×{degree} run failed: {e}")),
        Ok(rows) => {
            out.push(
                &format!(
                    "position, {}×{} vs {degree}×{degree} field",
                    cx.sc.gravity.degree, cx.sc.gravity.order
                ),
                max_position_difference(cx.rows, &rows),
                "m",
            )
            .with_note(Some(
                "what the field's degrees above the low one move the orbit".into(),
            ));
        }
    }
}

/// The lunar-frame sensitivity: the PA frame turned by 1e-6 rad about PA z (the largest
/// effect of the three axes on CC08: x 5.1e-3 m, y 3.9e-3 m, z 2.9e-2 m).
pub fn frame_sensitivity(cx: &Ctx, out: &mut Findings) {
    cx.step("turned-frame run");
    let mut sc = cx.sc.clone();
    sc.moon.orientation_offset_rad = [0.0, 0.0, 1e-6];
    match run(cx, &sc) {
        Err(e) => out.failed(format!("turned-frame run failed: {e}")),
        Ok(rows) => {
            out.push(
                "position, PA frame turned 1e-6 rad about z",
                max_position_difference(cx.rows, &rows),
                "m",
            )
            .with_note(Some(
                "the book's DE421-vs-DE440 lunar-frame difference (≈1e-6 rad) on this orbit".into(),
            ));
        }
    }
}
