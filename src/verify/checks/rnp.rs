//! The reference's Earth-orientation rows (`tests/data/RUN_<case>_rnp_rows.csv`): GAST, and
//! the Earth-fixed position with the reference's matrix applied to our J2000 position.

use super::super::compare::{self, max_norm};
use super::super::{Goal, Quantity, TimedDiffs};
use super::{Ctx, Findings};
use crate::math::{wrap_pi, Vec3};
use crate::reference::refdata::{jeod, test_data_dir, RefDataError, RefRows};

/// GAST and the Earth-fixed position against the reference's Earth orientation.
pub fn check(cx: &Ctx, file: &str, gast_goal: Option<Goal>, out: &mut Findings) {
    let path = test_data_dir().join(file);
    let found = RefRows::load(&path).and_then(|r| compare_rows(cx, &r, file, gast_goal, out));
    match found {
        Err(e) => out.failed(format!("Earth-orientation rows unusable: {e}")),
        Ok(Some((t, d))) => out.diff(
            Quantity::EarthFixedPosition,
            "reference Earth orientation × reference position (JEOD)",
            t,
            d,
        ),
        Ok(None) => {}
    }
}

fn compare_rows(
    cx: &Ctx,
    rnp: &RefRows,
    file: &str,
    gast_goal: Option<Goal>,
    out: &mut Findings,
) -> Result<Option<TimedDiffs>, RefDataError> {
    let times = rnp.times()?;
    let gast = rnp.column("earth.rnp.RJ2000.theta_gast")?;
    let mut dg: f64 = 0.0;
    // Earth-fixed position with the reference's matrix applied to our J2000 position: the
    // Earth-orientation error alone (the trajectory difference is in the position check).
    let mut t_out = Vec::new();
    let mut d_out = Vec::new();
    for (i, &t) in times.iter().enumerate() {
        let Some(o) = compare::row_at(cx.rows, t) else {
            continue;
        };
        dg = dg.max(wrap_pi(o.gast_rad - gast[i]).abs());
        let theirs = rnp.mat3(i, jeod::T_PFIX)? * Vec3::from(o.r_j2000_m);
        t_out.push(t);
        d_out.push((Vec3::from(o.r_fixed_m) - theirs).into());
    }
    let n = t_out.len();
    let none_matched = |x: f64| if n == 0 { f64::NAN } else { x };
    let note = Some(format!("{n} of {} rows of {file}", times.len()));
    out.push(
        "GAST vs reference Earth-orientation rows",
        none_matched(dg),
        "rad",
    )
    .with_goal(gast_goal)
    .with_note(note.clone());
    out.push(
        "Earth-fixed position: our T vs reference T (same r)",
        none_matched(max_norm(&d_out)),
        "m",
    )
    .with_note(note);
    Ok((!t_out.is_empty()).then_some((t_out, d_out)))
}
