//! Verification of runs against independent references: the Kepler solution (case 2), the
//! reference simulation's rows (`tests/data/RUN_*`), the linear libration theory (10A/10C), an
//! independent high-order adaptive run (integration error) and conservation laws.
//!
//! [`verify_case`] runs one case (through the packaged FMU with the Rust master, or in-process)
//! and collects [`Check`]s and the difference series the report plots; [`print_table`] prints
//! the criteria table; [`report::write_report`] writes the HTML report.
//!
//! The top layer of the library: may import every layer below it, [`crate::fmi2`] included (it
//! runs cases through the packaged FMU with the Rust master); nothing imports it but the CLI and
//! the tests.

pub mod compare;
pub mod fmu;
pub mod libration;
pub mod plots;
pub mod report;

use crate::frames::attitude::{t_j2000_to_lvlh, transform_to_euler};
use crate::math::{rotation_angle_between, Mat3, Quat, Vec3};
use crate::reference::analytic::kepler_propagate;
use crate::reference::refdata::{jeod, RefRows};
use crate::sim::outputs::Outputs;
use crate::sim::scenario::{self, AtmosphereModelKind, IntegratorKind, Scenario, Scheduling};
use crate::sim::simulation::{DataDir, SimError, Simulation};
use compare::{max_norm, vector_differences};
use std::io::Write;
use std::path::PathBuf;

/// The note of checks against reference rows that ran a different gravity field.
pub const GGM05C_NOTE: &str = "reference used GGM05C; GEM-T1 shipped";

/// One verified quantity of one case.
#[derive(Debug, Clone)]
pub struct Check {
    pub case: String,
    pub quantity: String,
    pub max_error: f64,
    pub unit: &'static str,
    /// Criterion of the originating comparison process (scenario book), if any.
    pub criterion: Option<f64>,
    /// Project goal and the issue that set it.
    pub goal: Option<(f64, &'static str)>,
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
    pub fn pass(&self) -> bool {
        self.max_error.is_finite()
            && self.criterion.is_none_or(|c| self.max_error <= c)
            && self.goal.is_none_or(|(g, _)| self.max_error <= g)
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

/// Times and per-row 3-vector differences of one quantity (from `vector_differences`).
type TimedDiffs = (Vec<f64>, Vec<[f64; 3]>);

/// The plotted quantities (NESC report style), each a 3-vector per row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Position,
    Velocity,
    Acceleration,
    EarthFixedPosition,
    BodyRate,
    EulerLvlh,
}

impl Quantity {
    pub const ALL: [Quantity; 6] = [
        Quantity::Position,
        Quantity::Velocity,
        Quantity::Acceleration,
        Quantity::EarthFixedPosition,
        Quantity::BodyRate,
        Quantity::EulerLvlh,
    ];

    pub fn get(self, o: &Outputs) -> [f64; 3] {
        match self {
            Quantity::Position => o.r_j2000_m,
            Quantity::Velocity => o.v_j2000_m_s,
            Quantity::Acceleration => o.accel_j2000_m_s2,
            Quantity::EarthFixedPosition => o.r_fixed_m,
            Quantity::BodyRate => o.w_body_rad_s,
            Quantity::EulerLvlh => o.euler_lvlh_rad,
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            Quantity::Position => "J2000 position",
            Quantity::Velocity => "J2000 velocity",
            Quantity::Acceleration => "J2000 acceleration",
            Quantity::EarthFixedPosition => "Earth-fixed position",
            Quantity::BodyRate => "body rate wrt J2000",
            Quantity::EulerLvlh => "Euler angles wrt LVLH",
        }
    }

    /// Short id for HTML anchors and file names.
    pub fn id(self) -> &'static str {
        match self {
            Quantity::Position => "position",
            Quantity::Velocity => "velocity",
            Quantity::Acceleration => "acceleration",
            Quantity::EarthFixedPosition => "earth-fixed",
            Quantity::BodyRate => "body-rate",
            Quantity::EulerLvlh => "euler-lvlh",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Position | Quantity::EarthFixedPosition => "m",
            Quantity::Velocity => "m/s",
            Quantity::Acceleration => "m/s²",
            Quantity::BodyRate => "rad/s",
            Quantity::EulerLvlh => "rad",
        }
    }

    pub fn components(self) -> [&'static str; 3] {
        match self {
            Quantity::BodyRate | Quantity::EulerLvlh => ["roll", "pitch", "yaw"],
            _ => ["X", "Y", "Z"],
        }
    }

    pub fn is_angle(self) -> bool {
        self == Quantity::EulerLvlh
    }
}

/// Differences of one quantity (ours − reference) at the reference's times.
#[derive(Debug, Clone)]
pub struct DiffSeries {
    pub quantity: Quantity,
    /// What the run is differenced against.
    pub against: String,
    pub times: Vec<f64>,
    pub diff: Vec<[f64; 3]>,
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

/// How the cases are run.
#[derive(Clone)]
pub enum Runner {
    /// Through this packaged FMU with the Rust master ([`crate::fmi2::master`]), unpacked once
    /// for every run of the verification.
    Fmu {
        path: PathBuf,
        fmu: std::sync::Arc<crate::fmi2::master::Fmu>,
    },
    /// In-process with the library (tests of the verification machinery itself).
    Library,
}

impl std::fmt::Debug for Runner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Runner::Fmu { path, .. } => f.debug_tuple("Fmu").field(path).finish(),
            Runner::Library => f.write_str("Library"),
        }
    }
}

/// Options of a verification.
#[derive(Debug, Clone)]
pub struct VerifyOptions {
    pub runner: Runner,
    /// Data files of the in-process runs (the adaptive reference runs).
    pub data: DataDir,
    /// Shortens every run to at most this many seconds (tests of the report).
    pub max_duration_s: Option<f64>,
}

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

/// Max |Δr| and |Δa| of a run against the two-body solution from the same initial state.
pub fn kepler_errors(rows: &[Outputs], mu: f64) -> (f64, f64) {
    let r0 = Vec3::from(rows[0].r_j2000_m);
    let v0 = Vec3::from(rows[0].v_j2000_m_s);
    let a0 = crate::sim::dynamics::semi_major_axis(&r0, &v0, mu);
    let [position, ..] = kepler_series(rows, mu);
    let mut dr: f64 = 0.0;
    let mut da: f64 = 0.0;
    for (o, (_, r)) in rows.iter().zip(&position) {
        dr = dr.max((Vec3::from(o.r_j2000_m) - Vec3::from(*r)).norm());
        da = da.max((o.semi_major_axis_m - a0).abs());
    }
    (dr, da)
}

/// The Kepler solution from the first row's state at every row time: position, velocity and
/// acceleration series.
fn kepler_series(rows: &[Outputs], mu: f64) -> [Vec<(f64, [f64; 3])>; 3] {
    let r0 = Vec3::from(rows[0].r_j2000_m);
    let v0 = Vec3::from(rows[0].v_j2000_m_s);
    let mut out: [Vec<(f64, [f64; 3])>; 3] = Default::default();
    for o in rows {
        let (r, v) = kepler_propagate(&r0, &v0, mu, o.time_s);
        let a = -mu / r.norm().powi(3) * r;
        for (series, x) in out.iter_mut().zip([r, v, a]) {
            series.push((o.time_s, x.into()));
        }
    }
    out
}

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
pub fn reference_errors(
    rows: &[Outputs],
    reference: &RefRows,
) -> Result<RowErrors, crate::reference::refdata::RefDataError> {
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

fn quat(o: &Outputs) -> Quat {
    Quat::new(
        o.q_j2000_to_body[0],
        o.q_j2000_to_body[1],
        o.q_j2000_to_body[2],
        o.q_j2000_to_body[3],
    )
}

fn max(v: &[f64]) -> f64 {
    v.iter().cloned().fold(0.0, |m, x| {
        if x.is_nan() || m.is_nan() {
            f64::NAN
        } else {
            m.max(x)
        }
    })
}

/// Reference file of a case, if the project holds one.
pub fn reference_file(case: &str) -> Option<std::path::PathBuf> {
    let p = crate::reference::refdata::test_data_dir().join(format!("RUN_{case}_state_rows.csv"));
    p.exists().then_some(p)
}

/// Earth-orientation reference rows of a case, if the project holds them.
pub fn rnp_reference_file(case: &str) -> Option<std::path::PathBuf> {
    let p = crate::reference::refdata::test_data_dir().join(format!("RUN_{case}_rnp_rows.csv"));
    p.exists().then_some(p)
}

fn is_harmonics_case(sc: &Scenario) -> bool {
    sc.gravity.model == scenario::GravityModelKind::SphericalHarmonics
}

fn criterion_position(id: &str) -> Option<f64> {
    match id.trim_end_matches(char::is_alphabetic) {
        "2" | "4" | "5" => Some(1e-3),
        "3" | "6" => Some(1e-1),
        "7" => Some(10.0),
        _ => None,
    }
}

fn criterion_attitude(id: &str) -> Option<f64> {
    let base = id.split('-').next().unwrap_or(id);
    match base.trim_end_matches(char::is_alphabetic) {
        "8" | "9" | "10" => Some(0.1f64.to_radians()),
        _ => None,
    }
}

/// A project goal: the bound and the issue that set it.
pub type Goal = Option<(f64, &'static str)>;
/// Project goals (position, attitude, rate) against the reference rows, from the issues (the
/// bounds `tests/reference_cases.rs` asserts too).
pub fn goals(id: &str) -> (Goal, Goal, Goal) {
    match id {
        "3B" => (Some((1e-2, "issue 5")), None, None),
        "6B" => (Some((1e-1, "issue 7")), None, None),
        "7A" => (Some((1e-2, "issue 6")), None, None),
        "9D" => (
            Some((1e-4, "issue 8")),
            Some((1e-6, "issue 8")),
            Some((1e-9, "issue 8")),
        ),
        "10D" => (
            None,
            Some((0.01f64.to_radians(), "issue 8")),
            Some((1e-7, "issue 8")),
        ),
        _ => (None, None, None),
    }
}

/// Scenario-book values of the Earth constants (case 1).
const BOOK_CONSTANTS: [(&str, f64, &str); 4] = [
    ("Earth μ", 3.986004415e14, "m3/s2"),
    ("equatorial radius", 6_378_137.0, "m"),
    ("flattening", 1.0 / 298.257223563, "1"),
    ("rotation rate", 7.292115146706388e-5, "rad/s"),
];

fn temp_scenario_path() -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    std::env::temp_dir().join(format!(
        "sixdof-verify-{}-{}.toml",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ))
}

impl VerifyOptions {
    /// Runs a scenario with the runner. `case_id` names the embedded case when `sc` is it
    /// unmodified (the FMU then selects it by its `case` parameter); otherwise the scenario
    /// goes to the FMU as a scenario file.
    pub fn run(&self, sc: &Scenario, case_id: Option<&str>) -> anyhow::Result<Vec<Outputs>> {
        match &self.runner {
            Runner::Library => Ok(Simulation::new(sc, &self.data)?.run(|_| {})?),
            Runner::Fmu { fmu, .. } => {
                use crate::fmi2::master::{run_case_with_fmu, FmuRunOptions, ScenarioSource};
                let opts = FmuRunOptions::default();
                match case_id {
                    Some(id) => run_case_with_fmu(fmu, &ScenarioSource::Case(id.into()), &opts),
                    None => {
                        let file = temp_scenario_path();
                        std::fs::write(&file, sc.to_toml())?;
                        let r = run_case_with_fmu(fmu, &ScenarioSource::File(file.clone()), &opts);
                        let _ = std::fs::remove_file(&file);
                        r
                    }
                }
            }
        }
    }

    fn runner_label(&self) -> String {
        match &self.runner {
            Runner::Fmu { path, .. } => {
                format!("through the FMU {} (Rust master)", path.display())
            }
            Runner::Library => "in-process (library)".into(),
        }
    }
}

/// The adaptive reference scenario of a case: Bulirsch–Stoer at rel_tol 1e-14; with a
/// step-held atmosphere, both runs continuous (see [`verify_case`]).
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

struct Pusher<'a> {
    id: &'a str,
    checks: &'a mut Vec<Check>,
}

impl Pusher<'_> {
    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        quantity: &str,
        max_error: f64,
        unit: &'static str,
        criterion: Option<f64>,
        goal: Goal,
        known_issue: Option<&'static str>,
        note: Option<String>,
    ) {
        self.checks.push(Check {
            case: self.id.into(),
            quantity: quantity.into(),
            max_error,
            unit,
            criterion,
            goal,
            known_issue,
            note,
        });
    }

    fn failed(&mut self, what: String) {
        self.push(&what, f64::NAN, "", None, None, None, None);
    }
}

fn series(rows: &[Outputs], q: Quantity) -> Vec<(f64, [f64; 3])> {
    rows.iter().map(|o| (o.time_s, q.get(o))).collect()
}

/// Runs one case and checks it against every reference it has. `progress` receives short
/// messages ("3B: adaptive run").
pub fn verify_case(id: &str, opts: &VerifyOptions, progress: &dyn Fn(&str)) -> CaseResult {
    let start = std::time::Instant::now();
    let mut res = verify_case_inner(id, opts, progress);
    res.seconds = start.elapsed().as_secs_f64();
    res
}

fn verify_case_inner(id: &str, opts: &VerifyOptions, progress: &dyn Fn(&str)) -> CaseResult {
    let mut res = CaseResult {
        case: id.to_string(),
        ..Default::default()
    };
    let sc0 = match scenario::case(id) {
        Ok(s) => s,
        Err(e) => {
            res.not_run = Some(e.to_string());
            return res;
        }
    };
    res.description = sc0.description.clone();
    if sc0.constants_only {
        constants_checks(&mut res, &sc0);
        return res;
    }
    let mut sc = sc0.clone();
    if let Some(d) = opts.max_duration_s {
        sc.run.duration_s = sc.run.duration_s.min(d);
    }
    let libration_case = matches!(id, "10A" | "10C");
    if libration_case {
        // As tests/reference_cases.rs: 5 s rows resolve the zero crossings and peaks.
        sc.run.output_interval_s = 5.0;
    }
    let case_id = (sc == sc0).then_some(id);
    // A model this build lacks: a clear line, not a vanished case.
    if let Err(e) = Simulation::new(&sc, &opts.data) {
        match e {
            SimError::ModelUnavailable { .. } => res.not_run = Some(e.to_string()),
            e => res.not_run = Some(format!("cannot set up the case: {e}")),
        }
        return res;
    }
    res.notes.push(format!("run {}", opts.runner_label()));
    progress(&format!("{id}: run"));
    let rows = match opts.run(&sc, case_id) {
        Ok(r) => r,
        Err(e) => {
            Pusher {
                id,
                checks: &mut res.checks,
            }
            .failed(format!("run failed: {e:#}"));
            return res;
        }
    };
    res.rows = rows;
    let rows = &res.rows;
    let mut p = Pusher {
        id,
        checks: &mut res.checks,
    };
    let mut diffs: Vec<DiffSeries> = Vec::new();
    let mut notes: Vec<String> = Vec::new();
    let mut add_diff = |q: Quantity, against: &str, times: Vec<f64>, diff: Vec<[f64; 3]>| {
        if !diffs.iter().any(|d| d.quantity == q) && !times.is_empty() {
            diffs.push(DiffSeries {
                quantity: q,
                against: against.into(),
                times,
                diff,
            });
        }
    };

    // 1. Reference rows.
    let has_rows = reference_file(id).is_some();
    if let Some(path) = reference_file(id) {
        progress(&format!("{id}: reference rows"));
        match RefRows::load(&path) {
            Err(e) => p.failed(format!("reference rows unreadable: {e}")),
            Ok(reference) => match rows_checks(id, &sc, rows, &reference, &mut p) {
                Err(e) => p.failed(format!("reference rows unusable: {e}")),
                Ok(ds) => {
                    for (q, t, d) in ds {
                        add_diff(q, "reference rows (JEOD)", t, d);
                    }
                }
            },
        }
    }
    if let Some(path) = rnp_reference_file(id) {
        match RefRows::load(&path).and_then(|r| rnp_checks(rows, &r, &path, &mut p)) {
            Err(e) => p.failed(format!("Earth-orientation rows unusable: {e}")),
            Ok(Some((t, d))) => add_diff(
                Quantity::EarthFixedPosition,
                "reference Earth orientation × reference position (JEOD)",
                t,
                d,
            ),
            Ok(None) => {}
        }
    }

    // 2. Analytic: Kepler (case 2).
    if id == "2" {
        let (dr, da) = kepler_errors(rows, sc.earth.mu_m3_s2);
        let book = criterion_position(id);
        p.push(
            "J2000 position vs Kepler",
            dr,
            "m",
            book,
            Some((1e-5, "issue 2")),
            None,
            None,
        );
        p.push(
            "semi-major axis vs Kepler",
            da,
            "m",
            book,
            Some((1e-5, "issue 2")),
            None,
            None,
        );
        let quantities = [
            Quantity::Position,
            Quantity::Velocity,
            Quantity::Acceleration,
        ];
        for (q, theirs) in quantities
            .into_iter()
            .zip(kepler_series(rows, sc.earth.mu_m3_s2))
        {
            let (t, d) = vector_differences(&series(rows, q), &theirs, false);
            add_diff(q, "Kepler solution", t, d);
        }
    }

    // 3. Linear libration theory (10A, 10C).
    if libration_case {
        progress(&format!("{id}: libration theory"));
        libration_checks(&sc, rows, opts, &mut p, &mut notes);
    }

    // 4. 9C's rotation equals 9A's (a force through the CoM does not torque).
    if id == "9C" {
        progress(&format!("{id}: 9A for the decoupling check"));
        let mut a = scenario::case("9A").expect("9A exists");
        a.run.duration_s = sc.run.duration_s;
        let a_id = (a == scenario::case("9A").expect("9A")).then_some("9A");
        match opts.run(&a, a_id) {
            Err(e) => p.failed(format!("9A run failed: {e:#}")),
            Ok(a_rows) => {
                let (dq, dw) = rotation_state_difference(&a_rows, rows);
                let note = Some("9C (torque and force) vs 9A (torque only), every row".to_string());
                p.push(
                    "quaternion vs 9A (max component)",
                    dq,
                    "1",
                    None,
                    Some((1e-15, "issue 8")),
                    None,
                    note.clone(),
                );
                p.push(
                    "body rate vs 9A (max component)",
                    dw,
                    "rad/s",
                    None,
                    Some((1e-18, "issue 8")),
                    None,
                    note,
                );
            }
        }
    }

    // 5. Integration error: an independent adaptive high-order run of the same model.
    progress(&format!("{id}: adaptive run"));
    let bs = adaptive_scenario(&sc);
    let held = holds_atmosphere(&sc);
    let bs_rows = Simulation::new(&bs, &opts.data).and_then(|mut s| s.run(|_| {}));
    let pair_rows = if held {
        progress(&format!("{id}: continuous-scheduling run"));
        let mut c = sc.clone();
        c.earth.scheduling = Scheduling::Continuous;
        notes.push(
            "integration error: the reference holds the atmosphere over each 1/32 s step, which an adaptive run (steps of many seconds) cannot reproduce; both runs of this comparison therefore use earth.scheduling = continuous (the held-atmosphere run is the one compared with the reference rows and plotted)".into(),
        );
        opts.run(&c, None).map(Some)
    } else {
        Ok(None)
    };
    match (bs_rows, pair_rows) {
        (Err(e), _) => p.failed(format!("adaptive run failed: {e}")),
        (_, Err(e)) => p.failed(format!("continuous-scheduling run failed: {e:#}")),
        (Ok(bs_rows), Ok(pair)) => {
            let ours = pair.as_deref().unwrap_or(rows);
            let against = if held {
                "Bulirsch–Stoer rel_tol 1e-14 (both runs continuous scheduling)"
            } else {
                "Bulirsch–Stoer rel_tol 1e-14"
            };
            // The book's criteria apply here when this is the case's only comparison of the
            // quantity (no reference rows; case 2's position has the Kepler check).
            let pos_c = (!has_rows && id != "2")
                .then(|| criterion_position(id))
                .flatten();
            let att_c = (!has_rows).then(|| criterion_attitude(id)).flatten();
            let pos_goal = if id == "4" {
                Some((1e-4, "issue 6"))
            } else {
                None
            };
            // Every quantity's differences once: the checks take their maxima, the report
            // plots them.
            let all: Vec<(Quantity, TimedDiffs)> = Quantity::ALL
                .iter()
                .map(|&q| {
                    let d =
                        vector_differences(&series(ours, q), &series(&bs_rows, q), q.is_angle());
                    (q, d)
                })
                .collect();
            let diff = |q: Quantity| &all.iter().find(|(k, _)| *k == q).expect("every quantity").1;
            let (t, dr) = diff(Quantity::Position);
            let note = Some(format!(
                "RK4 32 Hz vs {against}: integration-error estimate"
            ));
            if t.len() != ours.len() {
                p.failed(format!(
                    "adaptive run has {} rows, the run {}",
                    bs_rows.len(),
                    ours.len()
                ));
            }
            p.push(
                "J2000 position vs adaptive run",
                max_norm(dr),
                "m",
                pos_c,
                pos_goal,
                None,
                note.clone(),
            );
            let (_, dv) = diff(Quantity::Velocity);
            p.push(
                "J2000 velocity vs adaptive run",
                max_norm(dv),
                "m/s",
                None,
                None,
                None,
                note.clone(),
            );
            let att = ours
                .iter()
                .zip(&bs_rows)
                .map(|(a, b)| {
                    rotation_angle_between(&quat(a).to_transform(), &quat(b).to_transform())
                })
                .collect::<Vec<f64>>();
            p.push(
                "attitude vs adaptive run",
                max(&att),
                "rad",
                att_c,
                None,
                None,
                note.clone(),
            );
            let (_, dw) = diff(Quantity::BodyRate);
            p.push(
                "body rate vs adaptive run",
                max_norm(dw),
                "rad/s",
                None,
                None,
                None,
                note,
            );
            for (q, (t, d)) in all.iter().cloned() {
                add_diff(q, against, t, d);
            }
        }
    }

    // 6. Conservation laws where they hold.
    conservation_checks(id, &sc, rows, &mut p);

    diffs.sort_by_key(|d| Quantity::ALL.iter().position(|q| *q == d.quantity));
    res.diffs = diffs;
    res.notes.extend(notes);
    if is_harmonics_case(&sc) && has_rows {
        res.notes.push(format!(
            "{GGM05C_NOTE}: the reference rows were produced with GGM05C (JEOD's GEM-T1 override is inert), the scenario book names GEM-T1; see README \"What we learned\" and src/environment/gravity/reference_check.rs"
        ));
    }
    res
}

fn constants_checks(res: &mut CaseResult, sc: &Scenario) {
    let ours = [
        sc.earth.mu_m3_s2,
        crate::frames::geodetic::WGS84.a_m,
        crate::frames::geodetic::WGS84.f,
        crate::frames::earth_orientation::EARTH_ROTATION_RATE_RAD_S,
    ];
    for ((name, book, unit), v) in BOOK_CONSTANTS.iter().zip(ours) {
        res.constants.push((name.to_string(), v, unit));
        res.checks.push(Check {
            case: res.case.clone(),
            quantity: format!("{name} = {v:e} vs scenario book"),
            max_error: (v - book).abs(),
            unit,
            criterion: Some(0.0),
            goal: None,
            known_issue: None,
            note: Some(format!("logged at t = 0 and {} s", sc.run.duration_s)),
        });
    }
    res.notes.push(
        "case 1 flies no vehicle: it logs the Earth constants (`sixdof run --case 1`)".into(),
    );
}

type QuantityDiff = (Quantity, Vec<f64>, Vec<[f64; 3]>);

/// Checks against the reference simulation's state rows; returns the difference series.
fn rows_checks(
    id: &str,
    sc: &Scenario,
    rows: &[Outputs],
    reference: &RefRows,
    p: &mut Pusher,
) -> Result<Vec<QuantityDiff>, crate::reference::refdata::RefDataError> {
    let e = reference_errors(rows, reference)?;
    let known = is_harmonics_case(sc).then_some(GGM05C_NOTE);
    let n_ref = reference.rows.len();
    let note = Some(format!(
        "{} of {n_ref} reference rows matched",
        e.time.len()
    ));
    let (pos_goal, att_goal, rate_goal) = goals(id);
    let vel_goal = (id == "3B").then_some((1e-5, "issue 5"));
    p.push(
        "J2000 position vs reference rows",
        max(&e.position_m),
        "m",
        criterion_position(id),
        pos_goal,
        known,
        note.clone(),
    );
    p.push(
        "J2000 velocity vs reference rows",
        max(&e.velocity_m_s),
        "m/s",
        None,
        vel_goal,
        known,
        note.clone(),
    );
    p.push(
        "attitude vs reference rows",
        max(&e.attitude_rad),
        "rad",
        criterion_attitude(id),
        att_goal,
        None,
        note.clone(),
    );
    p.push(
        "body rate vs reference rows",
        max(&e.rate_rad_s),
        "rad/s",
        None,
        rate_goal,
        None,
        note,
    );

    // Vector series: ours at the reference times.
    let times = reference.times()?;
    let seq = sc.output_sequence();
    let mut r_pos = Vec::new();
    let mut r_vel = Vec::new();
    let mut r_acc = Vec::new();
    let mut r_rate = Vec::new();
    let mut r_euler = Vec::new();
    let mut drag_rel: f64 = 0.0;
    let drag = sc.drag.enabled;
    for (i, &t) in times.iter().enumerate() {
        let r = reference.vec3(i, jeod::POS)?;
        let v = reference.vec3(i, jeod::VEL)?;
        let tm = reference.mat3(i, jeod::T_PARENT)?;
        let eu = transform_to_euler(seq, &(tm * t_j2000_to_lvlh(&r, &v).transpose()));
        r_pos.push((t, r.into()));
        r_vel.push((t, v.into()));
        r_acc.push((t, reference.vec3(i, jeod::ACCEL)?.into()));
        r_rate.push((t, reference.vec3(i, jeod::ANG_VEL)?.into()));
        r_euler.push((t, [eu.roll, eu.pitch, eu.yaw]));
        if drag {
            if let Some(o) = compare::row_at(rows, t) {
                let ours = Vec3::from(o.accel_j2000_m_s2) - Vec3::from(o.grav_j2000_m_s2);
                let theirs = reference.vec3(i, jeod::NON_GRAV)?;
                drag_rel = drag_rel.max((ours - theirs).norm() / theirs.norm());
            }
        }
    }
    let mut out = Vec::new();
    for (q, theirs) in [
        (Quantity::Position, r_pos),
        (Quantity::Velocity, r_vel),
        (Quantity::Acceleration, r_acc),
        (Quantity::BodyRate, r_rate),
        (Quantity::EulerLvlh, r_euler),
    ] {
        let (t, d) = vector_differences(&series(rows, q), &theirs, q.is_angle());
        if q == Quantity::Acceleration {
            p.push(
                "J2000 acceleration vs reference rows",
                max_norm(&d),
                "m/s2",
                None,
                None,
                known,
                Some("total CoM acceleration (derivs.trans_accel)".into()),
            );
        }
        out.push((q, t, d));
    }
    if drag {
        p.push(
            "drag acceleration vs reference rows (relative)",
            drag_rel,
            "1",
            None,
            (id == "6B").then_some((1e-2, "issue 7")),
            None,
            Some("non-gravitational acceleration (derivs.non_grav_accel), every row".into()),
        );
    }
    Ok(out)
}

/// Checks against the reference's Earth-orientation rows (GAST and Earth-fixed position).
fn rnp_checks(
    rows: &[Outputs],
    rnp: &RefRows,
    path: &std::path::Path,
    p: &mut Pusher,
) -> Result<Option<TimedDiffs>, crate::reference::refdata::RefDataError> {
    let times = rnp.times()?;
    let gast = rnp.column("earth.rnp.RJ2000.theta_gast")?;
    let mut dg: f64 = 0.0;
    let mut n = 0;
    // Earth-fixed position with the reference's matrix applied to our J2000 position: the
    // Earth-orientation error alone (the trajectory difference is in the position check).
    let mut t_out = Vec::new();
    let mut d_out = Vec::new();
    for (i, &t) in times.iter().enumerate() {
        let Some(o) = compare::row_at(rows, t) else {
            continue;
        };
        n += 1;
        dg = dg.max(crate::math::wrap_pi(o.gast_rad - gast[i]).abs());
        let tf = rnp.mat3(i, jeod::T_PFIX)?;
        let theirs = tf * Vec3::from(o.r_j2000_m);
        let d = Vec3::from(o.r_fixed_m) - theirs;
        t_out.push(t);
        d_out.push(d.into());
    }
    let note = Some(format!(
        "{n} of {} rows of {}",
        times.len(),
        path.file_name()
            .map_or(String::new(), |f| f.to_string_lossy().into_owned())
    ));
    p.push(
        "GAST vs reference Earth-orientation rows",
        if n == 0 { f64::NAN } else { dg },
        "rad",
        None,
        Some((1e-10, "issue 4")),
        None,
        note.clone(),
    );
    p.push(
        "Earth-fixed position: our T vs reference T (same r)",
        if n == 0 { f64::NAN } else { max_norm(&d_out) },
        "m",
        None,
        None,
        None,
        note,
    );
    Ok((!t_out.is_empty()).then_some((t_out, d_out)))
}

fn libration_checks(
    sc: &Scenario,
    rows: &[Outputs],
    opts: &VerifyOptions,
    p: &mut Pusher,
    notes: &mut Vec<String>,
) {
    let goal = Some((1e-2, "issue 8"));
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    match libration::measure(sc, rows) {
        None => p.failed("libration: too few zero crossings to measure".into()),
        Some(l) => {
            let note = |what: &str, m: f64, th: f64| {
                Some(format!("{what}: measured {m:.5}, theory {th:.5}"))
            };
            p.push(
                "pitch period vs linear theory (relative)",
                rel(l.pitch_period.0, l.pitch_period.1),
                "1",
                None,
                goal,
                None,
                note("s", l.pitch_period.0, l.pitch_period.1),
            );
            p.push(
                "pitch amplitude vs theory with e-forcing (rel.)",
                rel(l.pitch_amplitude.0, l.pitch_amplitude.1),
                "1",
                None,
                goal,
                None,
                note(
                    "deg",
                    l.pitch_amplitude.0.to_degrees(),
                    l.pitch_amplitude.1.to_degrees(),
                ),
            );
            p.push(
                "out-of-plane period vs linear theory (rel.)",
                rel(l.oop_period.0, l.oop_period.1),
                "1",
                None,
                goal,
                None,
                note("s", l.oop_period.0, l.oop_period.1),
            );
            p.push(
                "out-of-plane amplitude vs 1° (coupled, rel.)",
                rel(l.oop_amplitude.to_degrees(), 1.0),
                "1",
                None,
                None,
                None,
                Some(format!("{:.4}°: the 5° pitch libration modulates the out-of-plane stiffness (α² ≈ 0.8 %), outside the linear theory; the uncoupled run checks the theory", l.oop_amplitude.to_degrees())),
            );
        }
    }
    // Without the in-plane libration (pitch 90°): the out-of-plane theory alone.
    let mut uncoupled = sc.clone();
    uncoupled.attitude.pitch_deg = 90.0;
    match opts.run(&uncoupled, None) {
        Err(e) => p.failed(format!("uncoupled libration run failed: {e:#}")),
        Ok(u) => {
            let t: Vec<f64> = u.iter().map(|o| o.time_s).collect();
            let oop: Vec<f64> = u.iter().map(|o| libration::long_axis_angles(o).1).collect();
            let (_, p_oop) = libration::theory_periods(sc);
            match libration::period_and_amplitude(&t, &oop) {
                None => p.failed("uncoupled libration: too few zero crossings".into()),
                Some((op, oa)) => {
                    p.push(
                        "uncoupled out-of-plane period vs theory (rel.)",
                        rel(op, p_oop),
                        "1",
                        None,
                        goal,
                        None,
                        Some(format!("pitch 90° run: {op:.1} s vs {p_oop:.1} s")),
                    );
                    p.push(
                        "uncoupled out-of-plane amplitude vs 1° (rel.)",
                        rel(oa.to_degrees(), 1.0),
                        "1",
                        None,
                        goal,
                        None,
                        Some(format!("pitch 90° run: {:.5}°", oa.to_degrees())),
                    );
                }
            }
        }
    }
    notes.push("libration rows every 5 s (the case's 60 s output interval changed, as in tests/reference_cases.rs); the uncoupled run sets pitch = 90°".into());
}

/// Orbital energy and angular momentum (point-mass gravity, no loads) and, torque-free,
/// rotational kinetic energy and inertial angular momentum: max relative drift from t = 0.
fn conservation_checks(id: &str, sc: &Scenario, rows: &[Outputs], p: &mut Pusher) {
    let base = id.split('-').next().unwrap_or(id);
    if !matches!(base, "2" | "8A" | "8B") || rows.is_empty() {
        return;
    }
    let mu = sc.earth.mu_m3_s2;
    let orbit = |o: &Outputs| {
        let r = Vec3::from(o.r_j2000_m);
        let v = Vec3::from(o.v_j2000_m_s);
        (v.norm_squared() / 2.0 - mu / r.norm(), r.cross(&v))
    };
    let inertia = crate::sim::dynamics::inertia_matrix(&sc.vehicle.inertia_kg_m2);
    let rot = |o: &Outputs| {
        let w = Vec3::from(o.w_body_rad_s);
        let h_body = inertia * w;
        (
            0.5 * w.dot(&h_body),
            quat(o).to_transform().transpose() * h_body,
        )
    };
    let (e0, h0) = orbit(&rows[0]);
    let (k0, l0) = rot(&rows[0]);
    let mut de: f64 = 0.0;
    let mut dh: f64 = 0.0;
    let mut dk: f64 = 0.0;
    let mut dl: f64 = 0.0;
    for o in rows {
        let (e, h) = orbit(o);
        de = de.max(((e - e0) / e0).abs());
        dh = dh.max((h - h0).norm() / h0.norm());
        let (k, l) = rot(o);
        if k0 > 0.0 {
            dk = dk.max(((k - k0) / k0).abs());
            dl = dl.max((l - l0).norm() / l0.norm());
        }
    }
    let note = Some("max relative drift from t = 0 (point-mass gravity, no loads)".to_string());
    p.push(
        "orbital energy drift (relative)",
        de,
        "1",
        None,
        None,
        None,
        note.clone(),
    );
    p.push(
        "orbital angular momentum drift (relative)",
        dh,
        "1",
        None,
        None,
        None,
        note,
    );
    if base != "2" {
        if k0 > 0.0 {
            let note = Some("torque-free: max relative drift from t = 0".to_string());
            p.push(
                "rotational kinetic energy drift (relative)",
                dk,
                "1",
                None,
                None,
                None,
                note.clone(),
            );
            p.push(
                "inertial angular momentum drift (relative)",
                dl,
                "1",
                None,
                None,
                None,
                note,
            );
        } else {
            p.push(
                "body rate (at rest, torque-free: stays 0)",
                rows.iter()
                    .map(|o| Vec3::from(o.w_body_rad_s).norm())
                    .fold(0.0, f64::max),
                "rad/s",
                None,
                None,
                None,
                None,
            );
        }
    }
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

/// Counts of a verification.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Summary {
    pub pass: usize,
    pub fail: usize,
    /// Failed checks marked as known reference-data discrepancies (not in `fail`).
    pub known_fail: usize,
    pub info: usize,
    pub not_run: usize,
}

impl Summary {
    pub fn of(results: &[CaseResult]) -> Self {
        let mut s = Summary::default();
        for r in results {
            s.not_run += usize::from(r.not_run.is_some());
            for c in &r.checks {
                match c.outcome() {
                    Outcome::Pass => s.pass += 1,
                    Outcome::Fail => s.fail += 1,
                    Outcome::KnownFail => s.known_fail += 1,
                    Outcome::Info => s.info += 1,
                }
            }
        }
        s
    }

    /// Whether the exit status is success: no failed check except known reference-data
    /// discrepancies, and every case ran.
    pub fn ok(&self) -> bool {
        self.fail == 0 && self.not_run == 0
    }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.1e}"))
}

/// The criteria table as text (one line per check; not-run cases one line each) with a
/// footer explaining the exit status.
pub fn format_table(results: &[CaseResult]) -> String {
    let w = results
        .iter()
        .map(|r| r.case.len())
        .max()
        .unwrap_or(0)
        .max(10);
    let mut s = format!(
        "{:<w$} {:<50} {:>11} {:<6} {:>9} {:>17}  {:<6} note\n",
        "case", "quantity", "max error", "unit", "criterion", "goal (issue)", "result"
    );
    for r in results {
        if let Some(why) = &r.not_run {
            s += &format!("{:<w$} NOT RUN: {why}\n", r.case);
            continue;
        }
        if r.checks.is_empty() {
            s += &format!("{:<w$} ran; no reference for this case\n", r.case);
        }
        for c in &r.checks {
            let o = c.outcome();
            let note = match (c.known_issue, &c.note) {
                (Some(k), _) if o == Outcome::KnownFail => format!("known: {k}"),
                (Some(k), Some(n)) => format!("{n}; {k}"),
                (Some(k), None) => k.to_string(),
                (None, Some(n)) => n.clone(),
                (None, None) => String::new(),
            };
            s += &format!(
                "{:<w$} {:<50} {:>11.3e} {:<6} {:>9} {:>17}  {:<6} {}\n",
                c.case,
                c.quantity,
                c.max_error,
                c.unit,
                fmt_opt(c.criterion),
                c.goal.map_or("-".into(), |(g, i)| format!("{g:.1e} ({i})")),
                o.label(),
                note
            );
        }
    }
    s += &footer(&Summary::of(results));
    s
}

/// The table footer: counts and how they set the exit status.
pub fn footer(sm: &Summary) -> String {
    let mut s = format!(
        "\n{} pass, {} FAIL, {} FAIL* (known reference-data discrepancy), {} info (no criterion), {} case(s) not run.\n",
        sm.pass, sm.fail, sm.known_fail, sm.info, sm.not_run
    );
    s += "FAIL*: the criterion or goal is not met because the reference data differ from the scenario (e.g. the harmonics reference rows were produced with GGM05C, not the GEM-T1 the book names and we ship); shown, never relaxed, but not counted in the exit status.\n";
    s += if sm.ok() {
        "exit status 0: every criterion and goal met except the known discrepancies above.\n"
    } else {
        "exit status 1: a criterion or goal failed (FAIL) or a case did not run.\n"
    };
    s
}

/// Prints the criteria table; returns the summary.
pub fn print_table(results: &[CaseResult]) -> Summary {
    print!("{}", format_table(results));
    Summary::of(results)
}

/// Case 1: the Earth constants at t = 0 and at the final time.
pub fn write_constants_csv<W: Write>(mut w: W, sc: &Scenario) -> std::io::Result<()> {
    writeln!(
        w,
        "time,mu_m3_s2,equatorialRadius_m,flattening,rotationRate_rad_s"
    )?;
    for t in [0.0, sc.run.duration_s] {
        writeln!(
            w,
            "{t:?},{:?},{:?},{:?},{:?}",
            sc.earth.mu_m3_s2,
            crate::frames::geodetic::WGS84.a_m,
            crate::frames::geodetic::WGS84.f,
            crate::frames::earth_orientation::EARTH_ROTATION_RATE_RAD_S
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(
        max_error: f64,
        criterion: Option<f64>,
        goal: Goal,
        known: Option<&'static str>,
    ) -> Check {
        Check {
            case: "x".into(),
            quantity: "q".into(),
            max_error,
            unit: "m",
            criterion,
            goal,
            known_issue: known,
            note: None,
        }
    }

    #[test]
    fn outcomes_and_exit_status() {
        assert_eq!(
            check(1e-4, Some(1e-3), Some((1e-5, "i")), None).outcome(),
            Outcome::Fail
        );
        assert_eq!(
            check(1e-6, Some(1e-3), Some((1e-5, "i")), None).outcome(),
            Outcome::Pass
        );
        assert_eq!(
            check(5.2, Some(0.1), Some((1e-2, "i")), Some(GGM05C_NOTE)).outcome(),
            Outcome::KnownFail
        );
        assert_eq!(
            check(1e-3, Some(0.1), None, Some(GGM05C_NOTE)).outcome(),
            Outcome::Pass
        );
        assert_eq!(check(1e-3, None, None, None).outcome(), Outcome::Info);
        assert_eq!(
            check(f64::NAN, None, None, None).outcome(),
            Outcome::Fail,
            "NaN never passes"
        );
        let mk = |checks: Vec<Check>, not_run: Option<String>| CaseResult {
            case: "x".into(),
            checks,
            not_run,
            ..Default::default()
        };
        let known_only = vec![mk(
            vec![
                check(5.2, Some(0.1), None, Some(GGM05C_NOTE)),
                check(0.0, Some(1.0), None, None),
            ],
            None,
        )];
        let s = Summary::of(&known_only);
        assert_eq!((s.pass, s.fail, s.known_fail), (1, 0, 1));
        assert!(s.ok());
        let table = format_table(&known_only);
        assert!(
            table.contains("FAIL*") && table.contains("known: reference used GGM05C"),
            "{table}"
        );
        assert!(table.contains("exit status 0"));
        let real = vec![mk(vec![check(2.0, Some(1.0), None, None)], None)];
        assert!(!Summary::of(&real).ok());
        assert!(format_table(&real).contains("exit status 1"));
        let not_run = vec![mk(vec![], Some("model X unavailable".into()))];
        assert!(!Summary::of(&not_run).ok());
        assert!(format_table(&not_run).contains("NOT RUN: model X unavailable"));
    }

    #[test]
    fn kepler_errors_measure_a_known_offset() {
        let mu = 3.986004415e14;
        let r0 = Vec3::new(7.0e6, 0.0, 0.0);
        let v0 = Vec3::new(0.0, (mu / 7.0e6f64).sqrt(), 0.0);
        let mut rows: Vec<Outputs> = (0..20)
            .map(|i| {
                let t = i as f64 * 60.0;
                let (r, v) = kepler_propagate(&r0, &v0, mu, t);
                Outputs {
                    time_s: t,
                    r_j2000_m: r.into(),
                    v_j2000_m_s: v.into(),
                    semi_major_axis_m: 7.0e6,
                    ..Default::default()
                }
            })
            .collect();
        rows[10].r_j2000_m[2] += 2.5e-3;
        rows[12].semi_major_axis_m += 0.25;
        let (dr, da) = kepler_errors(&rows, mu);
        assert!((dr - 2.5e-3).abs() < 1e-8, "{dr}");
        assert!((da - 0.25).abs() < 1e-6, "{da}");
    }

    #[test]
    fn every_case_is_listed_and_criteria_follow_the_book() {
        assert_eq!(criterion_position("3B"), Some(0.1));
        assert_eq!(criterion_position("7D"), Some(10.0));
        assert_eq!(criterion_attitude("8A-station"), Some(0.1f64.to_radians()));
        assert_eq!(criterion_attitude("10C"), Some(0.1f64.to_radians()));
        assert_eq!(criterion_position("FULL"), None);
        let sc = scenario::case("6B").unwrap();
        assert!(holds_atmosphere(&sc));
        let bs = adaptive_scenario(&sc);
        assert_eq!(bs.earth.scheduling, Scheduling::Continuous);
        assert_eq!(bs.integrator.kind, IntegratorKind::BulirschStoer);
        assert!(!holds_atmosphere(&scenario::case("3B").unwrap()));
    }
}
