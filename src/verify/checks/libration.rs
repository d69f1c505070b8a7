//! The linear gravity-gradient libration theory of the cylinder cases
//! ([`crate::verify::libration`]): pitch and out-of-plane periods and amplitudes, and the
//! out-of-plane theory alone in a run without the in-plane libration (pitch 90°).

use super::super::libration::{self, Libration};
use super::super::Goal;
use super::{Ctx, Findings};
use crate::sim::scenario::Scenario;

/// Rows every 5 s (as tests/reference_cases.rs): they resolve the zero crossings and peaks.
pub fn prepare(sc: &mut Scenario) {
    sc.run.output_interval_s = 5.0;
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// The libration of the run and of the uncoupled run against the theory.
pub fn check(cx: &Ctx, goal: Goal, out: &mut Findings) {
    cx.step("libration theory");
    match libration::measure(cx.sc, cx.rows) {
        None => out.failed("libration: too few zero crossings to measure".into()),
        Some(l) => coupled_checks(&l, goal, out),
    }
    uncoupled_checks(cx, goal, out);
    out.notes.push("libration rows every 5 s (the case's 60 s output interval changed, as in tests/reference_cases.rs); the uncoupled run sets pitch = 90°".into());
}

fn coupled_checks(l: &Libration, goal: Goal, out: &mut Findings) {
    let note =
        |what: &str, m: f64, th: f64| Some(format!("{what}: measured {m:.5}, theory {th:.5}"));
    let (pp, pa, op) = (l.pitch_period, l.pitch_amplitude, l.oop_period);
    out.push(
        "pitch period vs linear theory (relative)",
        rel(pp.0, pp.1),
        "1",
    )
    .with_goal(Some(goal))
    .with_note(note("s", pp.0, pp.1));
    out.push(
        "pitch amplitude vs theory with e-forcing (rel.)",
        rel(pa.0, pa.1),
        "1",
    )
    .with_goal(Some(goal))
    .with_note(note("deg", pa.0.to_degrees(), pa.1.to_degrees()));
    out.push(
        "out-of-plane period vs linear theory (rel.)",
        rel(op.0, op.1),
        "1",
    )
    .with_goal(Some(goal))
    .with_note(note("s", op.0, op.1));
    let oa = l.oop_amplitude.to_degrees();
    out.push("out-of-plane amplitude vs 1° (coupled, rel.)", rel(oa, 1.0), "1")
        .with_note(Some(format!("{oa:.4}°: the 5° pitch libration modulates the out-of-plane stiffness (α² ≈ 0.8 %), outside the linear theory; the uncoupled run checks the theory")));
}

/// Without the in-plane libration (pitch 90°): the out-of-plane theory alone.
fn uncoupled_checks(cx: &Ctx, goal: Goal, out: &mut Findings) {
    let mut uncoupled = cx.sc.clone();
    uncoupled.attitude.pitch_deg = 90.0;
    let u = match cx.opts.run(&uncoupled, None) {
        Err(e) => return out.failed(format!("uncoupled libration run failed: {e:#}")),
        Ok(u) => u,
    };
    let t: Vec<f64> = u.iter().map(|o| o.time_s).collect();
    let oop: Vec<f64> = u.iter().map(|o| libration::long_axis_angles(o).1).collect();
    let (_, p_oop) = libration::theory_periods(cx.sc);
    let Some((op, oa)) = libration::period_and_amplitude(&t, &oop) else {
        return out.failed("uncoupled libration: too few zero crossings".into());
    };
    out.push(
        "uncoupled out-of-plane period vs theory (rel.)",
        rel(op, p_oop),
        "1",
    )
    .with_goal(Some(goal))
    .with_note(Some(format!("pitch 90° run: {op:.1} s vs {p_oop:.1} s")));
    out.push(
        "uncoupled out-of-plane amplitude vs 1° (rel.)",
        rel(oa.to_degrees(), 1.0),
        "1",
    )
    .with_goal(Some(goal))
    .with_note(Some(format!("pitch 90° run: {:.5}°", oa.to_degrees())));
}
