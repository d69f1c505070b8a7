//! Another case whose rotational state this one must equal at every row (9C's force through
//! the centre of mass must not change 9A's rotation).

use super::super::Goal;
use super::{Ctx, Findings};
use crate::sim::outputs::Outputs;
use crate::sim::scenario;

/// Largest quaternion-component and body-rate-component differences of two runs at every
/// row (NaN for both when the runs have different row counts).
pub fn rotation_state_difference(a: &[Outputs], b: &[Outputs]) -> (f64, f64) {
    if a.len() != b.len() {
        return (f64::NAN, f64::NAN);
    }
    let mut dq: f64 = 0.0;
    let mut dw: f64 = 0.0;
    for (x, y) in a.iter().zip(b) {
        for k in 0..4 {
            dq = dq.max((x.q_j2000_to_body[k] - y.q_j2000_to_body[k]).abs());
        }
        for k in 0..3 {
            dw = dw.max((x.w_body_rad_s[k] - y.w_body_rad_s[k]).abs());
        }
    }
    (dq, dw)
}

/// Runs the sibling case over the same duration and compares the rotational states.
pub fn check(cx: &Ctx, sibling: &str, note: &str, goals: (Goal, Goal), out: &mut Findings) {
    cx.step(&format!("{sibling} for the decoupling check"));
    let sib = match scenario::case(sibling) {
        Err(e) => return out.failed(format!("{sibling}: {e}")),
        Ok(s) => s,
    };
    let mut sc = sib.clone();
    sc.run.duration_s = cx.sc.run.duration_s;
    let rows = match cx.opts.run(&sc, (sc == sib).then_some(sibling)) {
        Err(e) => return out.failed(format!("{sibling} run failed: {e:#}")),
        Ok(r) => r,
    };
    let (dq, dw) = rotation_state_difference(&rows, cx.rows);
    out.push(&format!("quaternion vs {sibling} (max component)"), dq, "1")
        .with_goal(Some(goals.0))
        .with_note(Some(note.into()));
    out.push(
        &format!("body rate vs {sibling} (max component)"),
        dw,
        "rad/s",
    )
    .with_goal(Some(goals.1))
    .with_note(Some(note.into()));
}
