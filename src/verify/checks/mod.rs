//! One small function per kind of reference ([`Ref`]): each takes the case context
//! ([`Ctx`]: the table entry, the scenario as run, the rows, the options) and adds its checks,
//! difference series and notes to the case's [`Findings`].

pub mod adaptive;
pub mod conservation;
pub mod constants;
pub mod field;
pub mod kepler;
pub mod libration;
pub mod lunar;
pub mod rnp;
pub mod rows;
pub mod sibling;

use super::cases::{Case, Ref};
use super::{CaseResult, Check, DiffSeries, Quantity, VerifyOptions};
use crate::math::Quat;
use crate::sim::outputs::Outputs;
use crate::sim::scenario::Scenario;

/// What a check sees of the case.
pub struct Ctx<'a> {
    pub case: &'static Case,
    /// The scenario as run (shortened, with what the references need).
    pub sc: &'a Scenario,
    /// The run's rows (none for a case that is not run).
    pub rows: &'a [Outputs],
    pub opts: &'a VerifyOptions,
    pub progress: &'a dyn Fn(&str),
}

impl<'a> Ctx<'a> {
    pub fn new(
        case: &'static Case,
        sc: &'a Scenario,
        rows: &'a [Outputs],
        opts: &'a VerifyOptions,
        progress: &'a dyn Fn(&str),
    ) -> Self {
        Ctx {
            case,
            sc,
            rows,
            opts,
            progress,
        }
    }

    /// Reports "<case>: <what>" as progress.
    pub fn step(&self, what: &str) {
        (self.progress)(&format!("{}: {what}", self.case.id));
    }
}

/// What the checks of one case found.
#[derive(Debug, Default)]
pub struct Findings {
    case: String,
    pub checks: Vec<Check>,
    pub diffs: Vec<DiffSeries>,
    pub notes: Vec<String>,
    pub constants: Vec<(String, f64, &'static str)>,
}

impl Findings {
    pub fn new(case: &str) -> Self {
        Findings {
            case: case.into(),
            ..Default::default()
        }
    }

    /// Adds a check (refine it with the returned check's `with_*` methods).
    pub fn push(&mut self, quantity: &str, max_error: f64, unit: &'static str) -> &mut Check {
        self.checks
            .push(Check::new(&self.case, quantity, max_error, unit));
        self.checks.last_mut().expect("just pushed")
    }

    /// A check that could not be made: NaN, so it fails.
    pub fn failed(&mut self, what: String) {
        self.push(&what, f64::NAN, "");
    }

    /// A difference series for the report: the first one of each quantity is kept.
    pub fn diff(
        &mut self,
        quantity: Quantity,
        against: &str,
        times: Vec<f64>,
        diff: Vec<[f64; 3]>,
    ) {
        if !self.diffs.iter().any(|d| d.quantity == quantity) && !times.is_empty() {
            self.diffs.push(DiffSeries {
                quantity,
                against: against.into(),
                times,
                diff,
            });
        }
    }

    /// Moves the findings into the case's result (difference series in plot order).
    pub fn finish(mut self, res: &mut CaseResult) {
        self.diffs
            .sort_by_key(|d| Quantity::ALL.iter().position(|q| *q == d.quantity));
        res.checks.extend(self.checks);
        res.diffs.extend(self.diffs);
        res.notes.extend(self.notes);
        res.constants.extend(self.constants);
    }
}

/// Adapts the scenario to what a reference needs of the run.
pub fn prepare(r: &Ref, sc: &mut Scenario) {
    if let Ref::Libration(_) = r {
        libration::prepare(sc);
    }
}

/// Checks the case against every reference of its table entry, in the table's order.
pub fn run_all(cx: &Ctx, out: &mut Findings) {
    for r in cx.case.refs {
        match r {
            Ref::Constants => constants::check(cx, out),
            Ref::Kepler(goal) => kepler::check(cx, *goal, out),
            Ref::Rows(rows) => rows::check(cx, rows, out),
            Ref::Rnp { file, gast } => rnp::check(cx, file, *gast, out),
            Ref::FieldAtRows { state, rnp, goal } => field::check(cx, state, rnp, *goal, out),
            Ref::Libration(goal) => libration::check(cx, *goal, out),
            Ref::Sibling {
                case,
                note,
                quaternion,
                rate,
            } => sibling::check(cx, case, note, (*quaternion, *rate), out),
            Ref::Conservation { rotational } => conservation::check(cx, *rotational, out),
            Ref::Adaptive(goal) => adaptive::check(cx, *goal, out),
            Ref::TorqueFree(goal) => lunar::torque_free(cx, *goal, out),
            Ref::PointMassOrbit => lunar::point_mass_orbit(cx, out),
            Ref::VoAttitude(goal) => lunar::vo_attitude(cx, *goal, out),
            Ref::FieldDegree(degree) => lunar::field_degree(cx, *degree, out),
            Ref::FrameSensitivity => lunar::frame_sensitivity(cx, out),
        }
    }
}

/// The attitude quaternion of a row (J2000 → body).
pub(crate) fn quat(o: &Outputs) -> Quat {
    Quat::new(
        o.q_j2000_to_body[0],
        o.q_j2000_to_body[1],
        o.q_j2000_to_body[2],
        o.q_j2000_to_body[3],
    )
}

/// Largest value (NaN if any is NaN; 0 for none).
pub(crate) fn max(v: &[f64]) -> f64 {
    v.iter().cloned().fold(0.0, |m, x| {
        if x.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(x)
        }
    })
}
