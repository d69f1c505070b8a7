//! The integration-error estimate: an independent adaptive high-order run (Bulirsch–Stoer at
//! rel_tol 1e-14, in-process) of the same model, differenced with the run at every row.

use super::super::compare::{max_norm, vector_differences};
use super::super::quantity::series;
use super::super::{Goal, Quantity, TimedDiffs};
use super::{max, quat, Ctx, Findings};
use crate::math::rotation_angle_between;
use crate::sim::outputs::Outputs;
use crate::sim::scenario::{AtmosphereModelKind, IntegratorKind, Scenario, Scheduling};
use crate::sim::simulation::Simulation;

/// The adaptive reference scenario of a case: Bulirsch–Stoer at rel_tol 1e-14; with a
/// step-held atmosphere, both runs continuous (see [`check`]).
pub fn adaptive_scenario(sc: &Scenario) -> Scenario {
    let mut bs = sc.clone();
    bs.integrator.kind = IntegratorKind::BulirschStoer;
    bs.integrator.rel_tol = 1e-14;
    if holds_atmosphere(sc) {
        bs.earth.scheduling = Scheduling::Continuous;
    }
    bs
}

/// Whether the scenario holds the atmosphere per integration step (reference scheduling):
/// then the adaptive run's long steps would hold it for seconds, a different model.
pub fn holds_atmosphere(sc: &Scenario) -> bool {
    sc.atmosphere.model != AtmosphereModelKind::None && sc.earth.scheduling == Scheduling::Reference
}

/// Runs the adaptive reference (and, with a held atmosphere, the case again with continuous
/// scheduling) and compares.
pub fn check(cx: &Ctx, goal: Option<Goal>, out: &mut Findings) {
    cx.step("adaptive run");
    let bs_rows =
        Simulation::new(&adaptive_scenario(cx.sc), &cx.opts.data).and_then(|mut s| s.run(|_| {}));
    let held = holds_atmosphere(cx.sc);
    let pair_rows = if held {
        cx.step("continuous-scheduling run");
        let mut c = cx.sc.clone();
        c.earth.scheduling = Scheduling::Continuous;
        out.notes.push(
            "integration error: the reference holds the atmosphere over each 1/32 s step, which an adaptive run (steps of many seconds) cannot reproduce; both runs of this comparison therefore use earth.scheduling = continuous (the held-atmosphere run is the one compared with the reference rows and plotted)".into(),
        );
        cx.opts.run(&c, None).map(Some)
    } else {
        Ok(None)
    };
    match (bs_rows, pair_rows) {
        (Err(e), _) => out.failed(format!("adaptive run failed: {e}")),
        (_, Err(e)) => out.failed(format!("continuous-scheduling run failed: {e:#}")),
        (Ok(bs_rows), Ok(pair)) => {
            let against = if held {
                "Bulirsch–Stoer rel_tol 1e-14 (both runs continuous scheduling)"
            } else {
                "Bulirsch–Stoer rel_tol 1e-14"
            };
            let ours = pair.as_deref().unwrap_or(cx.rows);
            compare(cx, goal, ours, &bs_rows, against, out);
        }
    }
}

/// Position, velocity, attitude and body rate of `ours` against the adaptive run; every
/// quantity's differences for the report.
fn compare(
    cx: &Ctx,
    goal: Option<Goal>,
    ours: &[Outputs],
    bs_rows: &[Outputs],
    against: &str,
    out: &mut Findings,
) {
    // The book's criteria apply here when this is the case's only comparison of the quantity.
    let book = cx.case.book;
    let pos_c = book.position_m.filter(|_| !cx.case.position_referenced());
    let att_c = book.attitude_rad.filter(|_| !cx.case.attitude_referenced());
    // Every quantity's differences once: the checks take their maxima, the report plots them.
    let all = differences(ours, bs_rows);
    let of = |q: Quantity| &all.iter().find(|(k, _)| *k == q).expect("every quantity").1;
    let worst = |q: Quantity| max_norm(&of(q).1);
    let h = cx.sc.integrator.step_s;
    let rk4 = if h == 0.03125 {
        "RK4 32 Hz".to_string()
    } else {
        format!("RK4 h = {h} s")
    };
    let note = Some(format!("{rk4} vs {against}: integration-error estimate"));
    if of(Quantity::Position).0.len() != ours.len() {
        out.failed(format!(
            "adaptive run has {} rows, the run {}",
            bs_rows.len(),
            ours.len()
        ));
    }
    out.push(
        "J2000 position vs adaptive run",
        worst(Quantity::Position),
        "m",
    )
    .with_criterion(pos_c)
    .with_goal(goal)
    .with_note(note.clone());
    out.push(
        "J2000 velocity vs adaptive run",
        worst(Quantity::Velocity),
        "m/s",
    )
    .with_note(note.clone());
    out.push(
        "attitude vs adaptive run",
        max_rotation_angle(ours, bs_rows),
        "rad",
    )
    .with_criterion(att_c)
    .with_note(note.clone());
    out.push(
        "body rate vs adaptive run",
        worst(Quantity::BodyRate),
        "rad/s",
    )
    .with_note(note);
    for (q, (t, d)) in all {
        out.diff(q, against, t, d);
    }
}

/// Every quantity's differences of `ours` against the adaptive run at the common times.
fn differences(ours: &[Outputs], bs_rows: &[Outputs]) -> Vec<(Quantity, TimedDiffs)> {
    Quantity::ALL
        .iter()
        .map(|&q| {
            let d = vector_differences(&series(ours, q), &series(bs_rows, q), q.is_angle());
            (q, d)
        })
        .collect()
}

/// Largest rotation angle between the two runs' attitudes, row by row.
fn max_rotation_angle(a: &[Outputs], b: &[Outputs]) -> f64 {
    let angles: Vec<f64> = a
        .iter()
        .zip(b)
        .map(|(x, y)| rotation_angle_between(&quat(x).to_transform(), &quat(y).to_transform()))
        .collect();
    max(&angles)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenario;

    #[test]
    fn the_adaptive_run_is_continuous_where_the_case_holds_the_atmosphere() {
        let sc = scenario::case("6B").unwrap();
        assert!(holds_atmosphere(&sc));
        let bs = adaptive_scenario(&sc);
        assert_eq!(bs.earth.scheduling, Scheduling::Continuous);
        assert_eq!(bs.integrator.kind, IntegratorKind::BulirschStoer);
        assert_eq!(bs.integrator.rel_tol, 1e-14);
        assert!(!holds_atmosphere(&scenario::case("3B").unwrap()));
    }
}
