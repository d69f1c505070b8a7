//! Verification of runs against independent references: the Kepler solution (case 2), the
//! reference simulation's rows (`tests/data/RUN_*`), the linear libration theory (10A/10C).

use crate::analytic::kepler_propagate;
use crate::math::{rotation_angle_between, Mat3, Quat, Vec3};
use crate::outputs::Outputs;
use crate::refdata::{jeod, RefRows};
use crate::scenario::{self, Scenario};
use crate::simulation::{DataDir, SimError, Simulation};
use std::io::Write;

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
}

impl Check {
    pub fn pass(&self) -> bool {
        self.max_error.is_finite()
            && self.criterion.is_none_or(|c| self.max_error <= c)
            && self.goal.is_none_or(|(g, _)| self.max_error <= g)
    }
}

/// Outcome of verifying one case.
#[derive(Debug)]
pub struct CaseResult {
    pub case: String,
    pub checks: Vec<Check>,
    /// Why the case could not run (model unavailable, data missing), if it could not.
    pub not_run: Option<String>,
    pub rows: Vec<Outputs>,
}

/// Max |Δr| and |Δa| of a run against the two-body solution from the same initial state.
pub fn kepler_errors(rows: &[Outputs], mu: f64) -> (f64, f64) {
    let r0 = Vec3::from(rows[0].r_j2000_m);
    let v0 = Vec3::from(rows[0].v_j2000_m_s);
    let a0 = crate::dynamics::semi_major_axis(&r0, &v0, mu);
    let mut dr: f64 = 0.0;
    let mut da: f64 = 0.0;
    for o in rows {
        let (r, _) = kepler_propagate(&r0, &v0, mu, o.time_s);
        dr = dr.max((Vec3::from(o.r_j2000_m) - r).norm());
        da = da.max((o.semi_major_axis_m - a0).abs());
    }
    (dr, da)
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
) -> Result<RowErrors, crate::refdata::RefDataError> {
    let times = reference.times()?;
    let mut e = RowErrors::default();
    for (i, &t) in times.iter().enumerate() {
        let Some(o) = rows.iter().find(|o| (o.time_s - t).abs() < 1e-6) else {
            continue;
        };
        let r = reference.vec3(i, jeod::POS)?;
        let v = reference.vec3(i, jeod::VEL)?;
        let w = reference.vec3(i, jeod::ANG_VEL)?;
        let t_ref: Mat3 = reference.mat3(i, jeod::T_PARENT)?;
        let q = Quat::new(
            o.q_j2000_to_body[0],
            o.q_j2000_to_body[1],
            o.q_j2000_to_body[2],
            o.q_j2000_to_body[3],
        );
        e.time.push(t);
        e.position_m.push((Vec3::from(o.r_j2000_m) - r).norm());
        e.velocity_m_s.push((Vec3::from(o.v_j2000_m_s) - v).norm());
        e.attitude_rad
            .push(rotation_angle_between(&q.to_transform(), &t_ref));
        e.rate_rad_s.push((Vec3::from(o.w_body_rad_s) - w).norm());
    }
    Ok(e)
}

fn max(v: &[f64]) -> f64 {
    v.iter().cloned().fold(0.0, f64::max)
}

/// Reference file of a case, if the project holds one.
pub fn reference_file(case: &str) -> Option<std::path::PathBuf> {
    let p = crate::refdata::test_data_dir().join(format!("RUN_{case}_state_rows.csv"));
    p.exists().then_some(p)
}

/// Runs one case and checks it against every reference it has.
pub fn verify_case(id: &str, data: &DataDir) -> CaseResult {
    let mut res = CaseResult {
        case: id.to_string(),
        checks: Vec::new(),
        not_run: None,
        rows: Vec::new(),
    };
    let sc = match scenario::case(id) {
        Ok(s) => s,
        Err(e) => {
            res.not_run = Some(e.to_string());
            return res;
        }
    };
    if sc.constants_only {
        return res;
    }
    let rows = match Simulation::new(&sc, data).and_then(|mut s| s.run(|_| {})) {
        Ok(r) => r,
        Err(e @ SimError::ModelUnavailable { .. }) => {
            res.not_run = Some(e.to_string());
            return res;
        }
        Err(e) => {
            res.checks.push(Check {
                case: id.into(),
                quantity: format!("run failed: {e}"),
                max_error: f64::NAN,
                unit: "",
                criterion: None,
                goal: None,
            });
            return res;
        }
    };
    let mut push = |q: &str,
                    e: f64,
                    unit: &'static str,
                    crit: Option<f64>,
                    goal: Option<(f64, &'static str)>| {
        res.checks.push(Check {
            case: id.into(),
            quantity: q.into(),
            max_error: e,
            unit,
            criterion: crit,
            goal,
        })
    };
    if id == "2" {
        let (dr, da) = kepler_errors(&rows, sc.earth.mu_m3_s2);
        push(
            "J2000 position vs Kepler",
            dr,
            "m",
            Some(1e-3),
            Some((1e-5, "issue 2")),
        );
        push(
            "semi-major axis vs Kepler",
            da,
            "m",
            Some(1e-3),
            Some((1e-5, "issue 2")),
        );
    }
    if let Some(path) = reference_file(id) {
        match RefRows::load(&path).and_then(|r| reference_errors(&rows, &r)) {
            Ok(e) => {
                let (pos_goal, att_goal, rate_goal) = goals(id);
                push(
                    "J2000 position vs reference rows",
                    max(&e.position_m),
                    "m",
                    criterion_position(id),
                    pos_goal,
                );
                push(
                    "J2000 velocity vs reference rows",
                    max(&e.velocity_m_s),
                    "m/s",
                    None,
                    None,
                );
                push(
                    "attitude vs reference rows",
                    max(&e.attitude_rad),
                    "rad",
                    criterion_attitude(id),
                    att_goal,
                );
                push(
                    "body rate vs reference rows",
                    max(&e.rate_rad_s),
                    "rad/s",
                    None,
                    rate_goal,
                );
            }
            Err(e) => push(
                &format!("reference rows unreadable: {e}"),
                f64::NAN,
                "",
                None,
                None,
            ),
        }
    }
    res.rows = rows;
    res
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
    match id.trim_end_matches(char::is_alphabetic) {
        "8" | "9" | "10" => Some(0.1f64.to_radians()),
        _ => None,
    }
}

/// Project goals (position, attitude, rate) from the issues.
fn goals(
    id: &str,
) -> (
    Option<(f64, &'static str)>,
    Option<(f64, &'static str)>,
    Option<(f64, &'static str)>,
) {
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

/// Prints the criteria table; returns the number of failed checks.
pub fn print_table(results: &[CaseResult]) -> usize {
    let mut failed = 0;
    println!(
        "{:<11} {:<36} {:>12} {:>10} {:>10} {:>18}  result",
        "case", "quantity", "max error", "unit", "criterion", "goal"
    );
    for r in results {
        if let Some(why) = &r.not_run {
            println!("{:<11} not run: {why}", r.case);
            continue;
        }
        if r.checks.is_empty() {
            println!("{:<11} ran; no reference for this case yet", r.case);
        }
        for c in &r.checks {
            let pass = c.pass();
            failed += usize::from(!pass);
            println!(
                "{:<11} {:<36} {:>12.3e} {:>10} {:>10} {:>18}  {}",
                c.case,
                c.quantity,
                c.max_error,
                c.unit,
                c.criterion.map_or("-".into(), |v| format!("{v:.1e}")),
                c.goal.map_or("-".into(), |(g, i)| format!("{g:.1e} ({i})")),
                if pass { "pass" } else { "FAIL" }
            );
        }
    }
    failed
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
            crate::geodetic_constants::WGS84_A_M,
            crate::geodetic_constants::WGS84_F,
            crate::geodetic_constants::EARTH_ROTATION_RAD_S
        )?;
    }
    Ok(())
}
