//! The gravity field alone at the reference's logged rows: the case's field (its file, degree,
//! order and the μ the simulation uses) evaluated at each logged position with the reference's
//! own Earth orientation, against the logged total acceleration. No trajectory enters, so this
//! isolates the field model from the integration (`environment::gravity::row_check`).

use super::super::Goal;
use super::{Ctx, Findings};
use crate::environment::gravity::row_check::{field_residuals, max_residual, RowOrientation};
use crate::environment::gravity::{GravityField, SphericalHarmonicGravity};
use crate::reference::refdata::{test_data_dir, RefRows};
use crate::sim::scenario::FieldGm;

/// The field residual at every row of `state` that has an Earth-orientation row in `rnp`.
pub fn check(cx: &Ctx, state: &str, rnp: &str, goal: Goal, out: &mut Findings) {
    match residual(cx, state, rnp) {
        Ok((max, n)) => {
            out.push("field acceleration at reference rows", max, "m/s2")
                .with_goal(Some(goal))
                .with_note(Some(format!(
                    "{n} rows of {state} with the reference's Earth orientation ({rnp})"
                )));
        }
        Err(e) => out.failed(format!("field at reference rows unusable: {e}")),
    }
}

fn residual(cx: &Ctx, state: &str, rnp: &str) -> Result<(f64, usize), String> {
    let g = &cx.sc.gravity;
    let path = cx.opts.data.file(&g.field);
    let field =
        GravityField::from_gfc_file(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let gm = match g.gm {
        FieldGm::Field => field.gm_m3_s2,
        FieldGm::Earth => cx.sc.earth.mu_m3_s2,
    };
    let mut sh = SphericalHarmonicGravity::new(&field, g.degree, g.order)
        .map_err(|e| e.to_string())?
        .with_gm(gm);
    let rows = RefRows::load(&test_data_dir().join(state)).map_err(|e| e.to_string())?;
    let t = RefRows::load(&test_data_dir().join(rnp)).map_err(|e| e.to_string())?;
    let res = field_residuals(&rows, &t, &mut sh, RowOrientation::Logged, |_, _| {
        Default::default()
    })
    .map_err(|e| e.to_string())?;
    if res.is_empty() {
        return Err(format!(
            "no row of {state} has an Earth-orientation row in {rnp}"
        ));
    }
    Ok((max_residual(&res), res.len()))
}
