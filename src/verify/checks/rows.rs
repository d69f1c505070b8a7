//! The reference simulation's state rows (`tests/data/RUN_<case>_state_rows.csv`): position,
//! velocity, attitude, body rate, acceleration and, with drag, the drag acceleration at every
//! reference row.

use super::super::cases::Rows;
use super::super::compare::{self, max_norm, vector_differences};
use super::super::quantity::{series, Series};
use super::super::Quantity;
use super::{max, quat, Ctx, Findings};
use crate::frames::attitude::{t_j2000_to_lvlh, transform_to_euler};
use crate::math::{rotation_angle_between, Mat3, Vec3};
use crate::reference::refdata::{jeod, test_data_dir, RefDataError, RefRows};
use crate::sim::outputs::Outputs;

/// Per-row differences against reference rows at matching times.
#[derive(Debug, Clone, Default)]
pub struct RowErrors {
    pub time: Vec<f64>,
    pub position_m: Vec<f64>,
    pub velocity_m_s: Vec<f64>,
    pub attitude_rad: Vec<f64>,
    pub rate_rad_s: Vec<f64>,
}

/// Compares rows with reference rows (body state columns) at every reference time.
pub fn reference_errors(rows: &[Outputs], reference: &RefRows) -> Result<RowErrors, RefDataError> {
    let times = reference.times()?;
    let mut e = RowErrors::default();
    for (i, &t) in times.iter().enumerate() {
        let Some(o) = compare::row_at(rows, t) else {
            continue;
        };
        let r = reference.vec3(i, jeod::POS)?;
        let v = reference.vec3(i, jeod::VEL)?;
        let w = reference.vec3(i, jeod::ANG_VEL)?;
        let t_ref: Mat3 = reference.mat3(i, jeod::T_PARENT)?;
        e.time.push(t);
        e.position_m.push((Vec3::from(o.r_j2000_m) - r).norm());
        e.velocity_m_s.push((Vec3::from(o.v_j2000_m_s) - v).norm());
        e.attitude_rad
            .push(rotation_angle_between(&quat(o).to_transform(), &t_ref));
        e.rate_rad_s.push((Vec3::from(o.w_body_rad_s) - w).norm());
    }
    Ok(e)
}

/// Every check against the case's reference rows; their difference series for the report.
pub fn check(cx: &Ctx, spec: &Rows, out: &mut Findings) {
    cx.step("reference rows");
    if let Some(k) = spec.known {
        out.notes.push(k.explanation.into());
    }
    if let Some(n) = spec.note {
        out.notes.push(n.into());
    }
    let reference = match RefRows::load(&test_data_dir().join(spec.file)) {
        Err(e) => return out.failed(format!("reference rows unreadable: {e}")),
        Ok(r) => r,
    };
    let found = state_checks(cx, spec, &reference, out)
        .and_then(|()| series_checks(cx, spec, &reference, out));
    if let Err(e) = found {
        out.failed(format!("reference rows unusable: {e}"));
    }
}

/// Position, velocity, attitude and body rate at every reference row.
fn state_checks(
    cx: &Ctx,
    spec: &Rows,
    reference: &RefRows,
    out: &mut Findings,
) -> Result<(), RefDataError> {
    let e = reference_errors(cx.rows, reference)?;
    let known = spec.known.map(|k| k.note);
    let (book, goals) = (cx.case.book, spec.goals);
    let note = Some(format!(
        "{} of {} reference rows matched",
        e.time.len(),
        reference.rows.len()
    ));
    out.push("J2000 position vs reference rows", max(&e.position_m), "m")
        .with_criterion(book.position_m)
        .with_goal(goals.position)
        .with_known(known)
        .with_note(note.clone());
    out.push(
        "J2000 velocity vs reference rows",
        max(&e.velocity_m_s),
        "m/s",
    )
    .with_goal(goals.velocity)
    .with_known(known)
    .with_note(note.clone());
    out.push("attitude vs reference rows", max(&e.attitude_rad), "rad")
        .with_criterion(book.attitude_rad)
        .with_goal(goals.attitude)
        .with_note(note.clone());
    out.push("body rate vs reference rows", max(&e.rate_rad_s), "rad/s")
        .with_goal(goals.rate)
        .with_note(note);
    Ok(())
}

/// The reference's vector series at its times (Euler angles wrt LVLH from its matrix).
fn reference_series(
    cx: &Ctx,
    reference: &RefRows,
) -> Result<Vec<(Quantity, Series)>, RefDataError> {
    let seq = cx.sc.output_sequence();
    let mut s: [Series; 5] = Default::default();
    for (i, &t) in reference.times()?.iter().enumerate() {
        let r = reference.vec3(i, jeod::POS)?;
        let v = reference.vec3(i, jeod::VEL)?;
        let tm = reference.mat3(i, jeod::T_PARENT)?;
        let eu = transform_to_euler(seq, &(tm * t_j2000_to_lvlh(&r, &v).transpose()));
        s[0].push((t, r.into()));
        s[1].push((t, v.into()));
        s[2].push((t, reference.vec3(i, jeod::ACCEL)?.into()));
        s[3].push((t, reference.vec3(i, jeod::ANG_VEL)?.into()));
        s[4].push((t, [eu.roll, eu.pitch, eu.yaw]));
    }
    let quantities = [
        Quantity::Position,
        Quantity::Velocity,
        Quantity::Acceleration,
        Quantity::BodyRate,
        Quantity::EulerLvlh,
    ];
    Ok(quantities.into_iter().zip(s).collect())
}

/// Max relative difference of the non-gravitational (drag) acceleration at every row.
fn drag_difference(rows: &[Outputs], reference: &RefRows) -> Result<f64, RefDataError> {
    let mut worst: f64 = 0.0;
    for (i, &t) in reference.times()?.iter().enumerate() {
        if let Some(o) = compare::row_at(rows, t) {
            let ours = Vec3::from(o.accel_j2000_m_s2) - Vec3::from(o.grav_j2000_m_s2);
            let theirs = reference.vec3(i, jeod::NON_GRAV)?;
            worst = worst.max((ours - theirs).norm() / theirs.norm());
        }
    }
    Ok(worst)
}

/// Acceleration and (with drag) drag checks; the difference series of the report.
fn series_checks(
    cx: &Ctx,
    spec: &Rows,
    reference: &RefRows,
    out: &mut Findings,
) -> Result<(), RefDataError> {
    let drag = if cx.sc.drag.enabled {
        Some(drag_difference(cx.rows, reference)?)
    } else {
        None
    };
    for (q, theirs) in reference_series(cx, reference)? {
        let (t, d) = vector_differences(&series(cx.rows, q), &theirs, q.is_angle());
        if q == Quantity::Acceleration {
            out.push("J2000 acceleration vs reference rows", max_norm(&d), "m/s2")
                .with_known(spec.known.map(|k| k.note))
                .with_note(Some("total CoM acceleration (derivs.trans_accel)".into()));
        }
        out.diff(q, "reference rows (JEOD)", t, d);
    }
    if let Some(rel) = drag {
        out.push("drag acceleration vs reference rows (relative)", rel, "1")
            .with_goal(spec.goals.drag)
            .with_note(Some(
                "non-gravitational acceleration (derivs.non_grav_accel), every row".into(),
            ));
    }
    Ok(())
}
