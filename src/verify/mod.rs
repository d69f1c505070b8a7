//! Verification of runs against independent references: the Kepler solution (case 2), the
//! reference simulation's rows (`tests/data/RUN_*`), the linear libration theory (10A/10C), a
//! sibling case (9C = 9A), an independent high-order adaptive run (integration error) and
//! conservation laws.
//!
//! Driven by data: [`cases::CASES`] declares every case's references, book criteria and goals
//! (with their grounds); [`checks`] has one small function per kind of reference. [`verify_case`]
//! runs one case (through the packaged FMU with the Rust master, or in-process) and loops over
//! its references, collecting [`Check`]s and the difference series the report plots;
//! [`print_table`] prints the criteria table; [`report::write_report`] writes the HTML report.
//!
//! The top layer of the library: may import every layer below it, [`crate::fmi2`] included (it
//! runs cases through the packaged FMU with the Rust master); nothing imports it but the CLI and
//! the tests.

pub mod cases;
pub mod checks;
pub mod compare;
pub mod fmu;
pub mod json;
pub mod junit;
pub mod libration;
pub mod plots;
mod quantity;
pub mod report;
mod runner;
pub mod scorecard;
mod table;

pub use cases::Goal;
pub use checks::constants::write_constants_csv;
pub use checks::kepler::kepler_errors;
pub use checks::rows::{reference_errors, RowErrors};
pub use checks::sibling::rotation_state_difference;
pub use quantity::{DiffSeries, Quantity, TimedDiffs};
pub use runner::{Runner, VerifyOptions};
pub use table::{footer, format_table, print_table, Summary};

use crate::sim::outputs::Outputs;
use crate::sim::scenario::{self, Scenario};
use crate::sim::simulation::{SimError, Simulation};
use checks::{Ctx, Findings};

/// One verified quantity of one case.
#[derive(Debug, Clone)]
pub struct Check {
    pub case: String,
    pub quantity: String,
    pub max_error: f64,
    pub unit: &'static str,
    /// Criterion of the originating comparison process (scenario book), if any.
    pub criterion: Option<f64>,
    /// Project goal, with its grounds.
    pub goal: Option<Goal>,
    /// A known, documented discrepancy of the reference data: the check is shown (and fails
    /// if it fails) but does not fail the exit status.
    pub known_issue: Option<&'static str>,
    /// What the comparison is against, or how to read it.
    pub note: Option<String>,
}

/// Outcome of a check.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Pass,
    Fail,
    /// Failed, and marked as a known reference-data discrepancy.
    KnownFail,
    /// No criterion or goal: the value is information (e.g. a conservation drift).
    Info,
}

impl Outcome {
    pub fn label(self) -> &'static str {
        match self {
            Outcome::Pass => "pass",
            Outcome::Fail => "FAIL",
            Outcome::KnownFail => "FAIL*",
            Outcome::Info => "info",
        }
    }
}

impl Check {
    /// A check with neither criterion, goal, known discrepancy nor note (add them with the
    /// `with_*` methods).
    pub fn new(case: &str, quantity: &str, max_error: f64, unit: &'static str) -> Check {
        Check {
            case: case.into(),
            quantity: quantity.into(),
            max_error,
            unit,
            criterion: None,
            goal: None,
            known_issue: None,
            note: None,
        }
    }

    pub fn with_criterion(&mut self, criterion: Option<f64>) -> &mut Self {
        self.criterion = criterion;
        self
    }

    pub fn with_goal(&mut self, goal: Option<Goal>) -> &mut Self {
        self.goal = goal;
        self
    }

    pub fn with_known(&mut self, known: Option<&'static str>) -> &mut Self {
        self.known_issue = known;
        self
    }

    pub fn with_note(&mut self, note: Option<String>) -> &mut Self {
        self.note = note;
        self
    }

    pub fn pass(&self) -> bool {
        self.max_error.is_finite()
            && self.criterion.is_none_or(|c| self.max_error <= c)
            && self.goal.is_none_or(|g| self.max_error <= g.value)
    }

    pub fn outcome(&self) -> Outcome {
        let pass = self.pass();
        if !pass && self.known_issue.is_some() {
            Outcome::KnownFail
        } else if !pass {
            Outcome::Fail
        } else if self.criterion.is_none() && self.goal.is_none() {
            Outcome::Info
        } else {
            Outcome::Pass
        }
    }
}

/// Outcome of verifying one case.
#[derive(Debug, Default)]
pub struct CaseResult {
    pub case: String,
    pub description: String,
    pub checks: Vec<Check>,
    /// Why the case could not run (model unavailable, data missing), if it could not.
    pub not_run: Option<String>,
    /// The run's rows (through the FMU unless verifying in-process).
    pub rows: Vec<Outputs>,
    /// Difference series for the report, one per quantity that has a comparison.
    pub diffs: Vec<DiffSeries>,
    /// Case 1: the constants (name, value, unit).
    pub constants: Vec<(String, f64, &'static str)>,
    /// How the case was run and compared.
    pub notes: Vec<String>,
    /// Wall-clock time of the case, s.
    pub seconds: f64,
}

/// Runs one case and checks it against every reference its entry in [`cases::CASES`] names.
/// `progress` receives short messages ("3B: adaptive run").
pub fn verify_case(id: &str, opts: &VerifyOptions, progress: &dyn Fn(&str)) -> CaseResult {
    let start = std::time::Instant::now();
    let mut res = CaseResult {
        case: id.to_string(),
        ..Default::default()
    };
    if let Err(why) = verify_case_into(&mut res, opts, progress) {
        res.not_run = Some(why);
    }
    res.seconds = start.elapsed().as_secs_f64();
    res
}

/// Runs the case of `res.case` and fills `res`; `Err` says why the case could not run.
fn verify_case_into(
    res: &mut CaseResult,
    opts: &VerifyOptions,
    progress: &dyn Fn(&str),
) -> Result<(), String> {
    let id = res.case.clone();
    let sc0 = scenario::case(&id).map_err(|e| e.to_string())?;
    let case = cases::case_entry(&id).ok_or_else(|| {
        format!("case {id} has no entry in the verification table (src/verify/cases.rs)")
    })?;
    res.description = sc0.description.clone();
    let mut out = Findings::new(&id);
    if !case.needs_run() {
        checks::run_all(&Ctx::new(case, &sc0, &[], opts, progress), &mut out);
        out.finish(res);
        return Ok(());
    }
    let sc = scenario_as_run(case, &sc0, opts);
    // A model this build lacks: a clear line, not a vanished case.
    if let Err(e) = Simulation::new(&sc, &opts.data) {
        return Err(match e {
            SimError::ModelUnavailable { .. } => e.to_string(),
            e => format!("cannot set up the case: {e}"),
        });
    }
    res.notes.push(format!("run {}", opts.runner_label()));
    progress(&format!("{id}: run"));
    match opts.run(&sc, (sc == sc0).then_some(id.as_str())) {
        Err(e) => out.failed(format!("run failed: {e:#}")),
        Ok(rows) => {
            res.rows = rows;
            checks::run_all(&Ctx::new(case, &sc, &res.rows, opts, progress), &mut out);
        }
    }
    out.finish(res);
    Ok(())
}

/// The case's scenario as verified: shortened to the options' duration, with what its
/// references need of the run (e.g. the libration theory's 5 s rows).
fn scenario_as_run(case: &cases::Case, sc0: &Scenario, opts: &VerifyOptions) -> Scenario {
    let mut sc = sc0.clone();
    if let Some(d) = opts.max_duration_s {
        sc.run.duration_s = sc.run.duration_s.min(d);
    }
    for r in case.refs {
        checks::prepare(r, &mut sc);
    }
    sc
}

/// Verifies `ids` on up to `threads` worker threads; results in the order of `ids`.
/// `on_event(id, message, done)` reports progress (`done` once per finished case).
pub fn verify_all(
    ids: &[String],
    opts: &VerifyOptions,
    threads: usize,
    on_event: &(dyn Fn(&str, bool) + Sync),
) -> Vec<CaseResult> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<CaseResult>>> =
        Mutex::new((0..ids.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..threads.clamp(1, ids.len().max(1)) {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(id) = ids.get(i) else { break };
                let r = verify_case(id, opts, &|m| on_event(m, false));
                on_event(id, true);
                results.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(r);
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| r.expect("every case verified"))
        .collect()
}
