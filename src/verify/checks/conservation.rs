//! Conservation laws where they hold: orbital energy and angular momentum (point-mass gravity,
//! no loads) and, torque-free, rotational kinetic energy and inertial angular momentum (or, at
//! rest, a body rate that stays 0). Information: the drift is an integration-error measure.

use super::{quat, Ctx, Findings};
use crate::math::Vec3;
use crate::sim::outputs::Outputs;

/// Max relative drifts from t = 0: orbital energy, orbital angular momentum, rotational kinetic
/// energy and inertial angular momentum (the last two 0 unless the body spins at t = 0).
struct Drifts {
    energy: f64,
    momentum: f64,
    kinetic: f64,
    angular: f64,
    spinning: bool,
}

fn drifts(cx: &Ctx) -> Drifts {
    // The central body's μ.
    let mu = match cx.sc.central_body {
        crate::sim::scenario::CentralBody::Earth => cx.sc.earth.mu_m3_s2,
        crate::sim::scenario::CentralBody::Moon => cx.sc.moon.mu_m3_s2,
    };
    let orbit = |o: &Outputs| {
        let r = Vec3::from(o.r_j2000_m);
        let v = Vec3::from(o.v_j2000_m_s);
        (v.norm_squared() / 2.0 - mu / r.norm(), r.cross(&v))
    };
    let inertia = crate::sim::dynamics::inertia_matrix(&cx.sc.vehicle.inertia_kg_m2);
    let rot = |o: &Outputs| {
        let w = Vec3::from(o.w_body_rad_s);
        let h_body = inertia * w;
        (
            0.5 * w.dot(&h_body),
            quat(o).to_transform().transpose() * h_body,
        )
    };
    let (e0, h0) = orbit(&cx.rows[0]);
    let (k0, l0) = rot(&cx.rows[0]);
    let mut d = Drifts {
        energy: 0.0,
        momentum: 0.0,
        kinetic: 0.0,
        angular: 0.0,
        spinning: k0 > 0.0,
    };
    for o in cx.rows {
        let (e, h) = orbit(o);
        d.energy = d.energy.max(((e - e0) / e0).abs());
        d.momentum = d.momentum.max((h - h0).norm() / h0.norm());
        let (k, l) = rot(o);
        if d.spinning {
            d.kinetic = d.kinetic.max(((k - k0) / k0).abs());
            d.angular = d.angular.max((l - l0).norm() / l0.norm());
        }
    }
    d
}

/// The orbital drifts; with `rotational`, the torque-free rotation's too.
pub fn check(cx: &Ctx, rotational: bool, out: &mut Findings) {
    if cx.rows.is_empty() {
        return;
    }
    let d = drifts(cx);
    let note = Some("max relative drift from t = 0 (point-mass gravity, no loads)".to_string());
    out.push("orbital energy drift (relative)", d.energy, "1")
        .with_note(note.clone());
    out.push("orbital angular momentum drift (relative)", d.momentum, "1")
        .with_note(note);
    if !rotational {
        return;
    }
    if !d.spinning {
        let w_max = cx
            .rows
            .iter()
            .map(|o| Vec3::from(o.w_body_rad_s).norm())
            .fold(0.0, f64::max);
        out.push("body rate (at rest, torque-free: stays 0)", w_max, "rad/s");
    } else {
        let note = Some("torque-free: max relative drift from t = 0".to_string());
        out.push("rotational kinetic energy drift (relative)", d.kinetic, "1")
            .with_note(note.clone());
        out.push("inertial angular momentum drift (relative)", d.angular, "1")
            .with_note(note);
    }
}
