//! The dispersion file (TOML) and the campaign plan it produces.
//!
//! A dispersion file names a base (an embedded case or a scenario file), the run (stop time,
//! output interval, the FMU outputs recorded), the seed and the number of runs, and the
//! dispersions. Every dispersion is an additive error on the base scenario's value, drawn from
//! a [`Dist`] (`{ dist = "normal", sigma = … }`, `{ dist = "truncated-normal", sigma = …, min =
//! …, max = … }`, `{ dist = "uniform", min = …, max = … }`; `mean` defaults to 0):
//!
//! ```toml
//! name = "case2-demo"
//! seed = 42
//! runs = 1000
//! case = "2"                       # or: scenario = "my.toml" (relative to this file)
//! stop_time_s = 3600.0
//! output_interval_s = 60.0
//! outputs = ["eiPosition_m_X", "eiPosition_m_Y", "eiPosition_m_Z"]   # FMU output names
//!
//! [initial_state]                  # errors in LVLH axes at t = 0
//! position_lvlh_m = [{ dist = "normal", sigma = 100.0 }, { dist = "normal", sigma = 100.0 }, { dist = "normal", sigma = 100.0 }]
//! velocity_lvlh_m_s = [{ dist = "normal", sigma = 0.1 }, { dist = "normal", sigma = 0.1 }, { dist = "normal", sigma = 0.1 }]
//! # or a full zero-mean normal: covariance_lvlh = [[6 × 6]] over (x, y, z [m], vx, vy, vz [m/s])
//!
//! [attitude]
//! error_body_rad = [ … 3 … ]       # small-angle rotation vector of the body, body axes
//! rate_error_body_deg_s = [ … 3 … ]
//!
//! [mass_properties]
//! mass_kg = { dist = "normal", sigma = 10.0 }
//! cm_structural_m = [ … 3 … ]
//! principal_moments_kg_m2 = [ … 3 … ]      # on the principal moments, ascending order
//! principal_axes_rotation_rad = [ … 3 … ]  # small rotation of the principal axes, structural axes
//!
//! [drag]
//! cd = { … }
//! area_m2 = { … }
//!
//! [atmosphere]                     # MET inputs
//! f107 = { … }
//! f107_avg = { … }
//! ap = { … }
//!
//! [[loads]]                        # the base scenario's loads[index]
//! index = 0
//! magnitude = { … }                # N or N·m, added to |value|
//! direction_rad = [ … 3 … ]        # small-angle rotation of the direction, the load's axes
//! start_s = { … }                  # moves start and end together (the duration is kept)
//! ```
//!
//! Unknown keys are errors; every message names the key.
//!
//! # What a run's values mean
//! The plan holds ABSOLUTE FMU parameter values (the contract of `docs/montecarlo.md`):
//! * initial state: `r = r₀ + T_lvlhᵀ δr`, `v = v₀ + T_lvlhᵀ δv`, with T_lvlh the LVLH frame of
//!   the base state (δv is the inertial velocity error in LVLH axes, not a rate relative to the
//!   rotating frame);
//! * attitude: `T_j2000→body = T(δθ) · T₀` with T(δθ) the frame rotation by the vector δθ (body
//!   axes) and T₀ the base attitude; the body rate is the base rate vector expressed in the
//!   dispersed body axes plus the rate error; both go to the FMU as the quaternion and the body
//!   rate w.r.t. inertial (`initialQuaternionEiToBody_*`, `initialBodyRateWrtEi_deg_s_*`);
//! * inertia: the base tensor's eigen-decomposition I₀ = E diag(λ) Eᵀ (eigenvalues ascending);
//!   the dispersed tensor is I = (R E) diag(λ + δλ) (R E)ᵀ with R the rotation by the vector δφ.
//!   It is symmetric by construction (the plan carries its upper triangle) and a draw is
//!   redrawn (from the same stream, so still a function of (seed, run)) until every principal
//!   moment is > 0 and the triangle inequalities λᵢ ≤ λⱼ + λₖ hold: together these are the
//!   conditions for a real mass distribution to have the tensor (positive definite alone is not
//!   enough). The accepted draws follow the requested law conditioned on realisability;
//!   more than 1 000 rejections in a row is an error (the dispersion is too wide);
//! * loads: the value keeps its frame; `v = R(δψ) v₀ (|v₀| + δm)/|v₀|`, start and end move by δt.
//!
//! The draws of run i come from its own stream (seed, i) in a fixed order (the order of the
//! sections above), so run i does not depend on the number of runs, the workers or their order.

use crate::campaign::dist::{Dist, RunRng};
use crate::fmi2::variables::{self, Causality, Value, VarType};
use crate::frames::attitude::t_j2000_to_lvlh;
use crate::math::{Mat3, Quat, Vec3};
use crate::sim::scenario::{self, Scenario};
use crate::sim::simulation::initial_attitude_state;
use nalgebra::{Matrix6, Vector6};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Format tag of the plan file.
pub const PLAN_FORMAT: &str = "sixdof-montecarlo-plan/1";

/// The dispersion file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DispersionFile {
    pub name: String,
    pub seed: u64,
    pub runs: u64,
    /// Embedded case id (exclusive with `scenario`).
    #[serde(default)]
    pub case: Option<String>,
    /// Scenario file, relative to the dispersion file (exclusive with `case`).
    #[serde(default)]
    pub scenario: Option<String>,
    pub stop_time_s: f64,
    pub output_interval_s: f64,
    /// FMU output names recorded at t = 0 and after every output interval.
    #[serde(default = "default_outputs")]
    pub outputs: Vec<String>,
    #[serde(default)]
    pub initial_state: Option<InitialStateDisp>,
    #[serde(default)]
    pub attitude: Option<AttitudeDisp>,
    #[serde(default)]
    pub mass_properties: Option<MassDisp>,
    #[serde(default)]
    pub drag: Option<DragDisp>,
    #[serde(default)]
    pub atmosphere: Option<AtmosphereDisp>,
    #[serde(default)]
    pub loads: Vec<LoadDisp>,
}

/// J2000 position, velocity and the attitude quaternion: what the figures of merit need.
pub fn default_outputs() -> Vec<String> {
    [
        "eiPosition_m_X",
        "eiPosition_m_Y",
        "eiPosition_m_Z",
        "eiVelocity_m_s_X",
        "eiVelocity_m_s_Y",
        "eiVelocity_m_s_Z",
        "q_eiToBody_s",
        "q_eiToBody_x",
        "q_eiToBody_y",
        "q_eiToBody_z",
    ]
    .map(String::from)
    .to_vec()
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialStateDisp {
    #[serde(default)]
    pub position_lvlh_m: Option<[Dist; 3]>,
    #[serde(default)]
    pub velocity_lvlh_m_s: Option<[Dist; 3]>,
    /// Zero-mean normal over (x, y, z, vx, vy, vz) in LVLH, m and m/s.
    #[serde(default)]
    pub covariance_lvlh: Option<[[f64; 6]; 6]>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeDisp {
    #[serde(default)]
    pub error_body_rad: Option<[Dist; 3]>,
    #[serde(default)]
    pub rate_error_body_deg_s: Option<[Dist; 3]>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassDisp {
    #[serde(default)]
    pub mass_kg: Option<Dist>,
    #[serde(default)]
    pub cm_structural_m: Option<[Dist; 3]>,
    #[serde(default)]
    pub principal_moments_kg_m2: Option<[Dist; 3]>,
    #[serde(default)]
    pub principal_axes_rotation_rad: Option<[Dist; 3]>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragDisp {
    #[serde(default)]
    pub cd: Option<Dist>,
    #[serde(default)]
    pub area_m2: Option<Dist>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereDisp {
    #[serde(default)]
    pub f107: Option<Dist>,
    #[serde(default)]
    pub f107_avg: Option<Dist>,
    #[serde(default)]
    pub ap: Option<Dist>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadDisp {
    pub index: usize,
    #[serde(default)]
    pub magnitude: Option<Dist>,
    #[serde(default)]
    pub direction_rad: Option<[Dist; 3]>,
    #[serde(default)]
    pub start_s: Option<Dist>,
}

/// The base of a campaign, as the plan records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Base {
    Case(String),
    ScenarioToml(String),
}

impl Base {
    pub fn scenario(&self) -> Result<Scenario, String> {
        match self {
            Base::Case(id) => scenario::case(id).map_err(|e| e.to_string()),
            Base::ScenarioToml(t) => {
                Scenario::from_toml(t, "the plan's base scenario").map_err(|e| e.to_string())
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Campaign {
    pub name: String,
    pub seed: u64,
    pub runs: u64,
    pub base: Base,
    pub stop_time_s: f64,
    pub output_interval_s: f64,
    pub outputs: Vec<String>,
    pub dispersion_toml: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamColumn {
    pub name: String,
    #[serde(rename = "type")]
    pub ty: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Row {
    pub run_index: u64,
    pub values: Vec<f64>,
}

/// The campaign plan (`PLAN.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    pub format: String,
    pub campaign: Campaign,
    pub parameters: Vec<ParamColumn>,
    pub rows: Vec<Row>,
}

impl Plan {
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a plan serialises")
    }

    pub fn from_json(text: &str, source: &str) -> Result<Self, String> {
        let p: Plan = serde_json::from_str(text).map_err(|e| format!("{source}: {e}"))?;
        if p.format != PLAN_FORMAT {
            return Err(format!(
                "{source}: format '{}' is not {PLAN_FORMAT}",
                p.format
            ));
        }
        for r in &p.rows {
            if r.values.len() != p.parameters.len() {
                return Err(format!(
                    "{source}: run {} has {} values for {} parameters",
                    r.run_index,
                    r.values.len(),
                    p.parameters.len()
                ));
            }
        }
        Ok(p)
    }

    /// The rows to execute: every row, or with `only = Some(i)` run i alone (`--run-index i`;
    /// an error naming the plan's range when it has no such run).
    pub fn select_rows(&self, only: Option<u64>) -> Result<Vec<&Row>, String> {
        let rows: Vec<_> = self
            .rows
            .iter()
            .filter(|r| only.is_none_or(|i| r.run_index == i))
            .collect();
        if let Some(i) = only {
            if rows.is_empty() {
                return Err(format!(
                    "--run-index {i}: the plan has runs 0..{}",
                    self.rows.len()
                ));
            }
        }
        Ok(rows)
    }

    /// This plan with only the rows [`Self::select_rows`] picks (a replay's own plan).
    pub fn restricted(&self, only: Option<u64>) -> Result<Plan, String> {
        Ok(Plan {
            format: self.format.clone(),
            campaign: self.campaign.clone(),
            parameters: self.parameters.clone(),
            rows: self.select_rows(only)?.into_iter().cloned().collect(),
        })
    }

    /// Number of samples per run (t = 0 and every output interval up to the stop time).
    pub fn samples_per_run(&self) -> usize {
        samples(self.campaign.stop_time_s, self.campaign.output_interval_s)
    }
}

fn samples(stop: f64, dt: f64) -> usize {
    (stop / dt).round() as usize + 1
}

/// An FMU output variable by name.
pub fn output_vr(name: &str) -> Option<u32> {
    variables::variables()
        .iter()
        .find(|v| v.name == name && v.causality == Causality::Output)
        .map(|v| v.vr)
}

/// A Real FMU parameter by name.
pub fn parameter_vr(name: &str) -> Option<u32> {
    variables::variables()
        .iter()
        .find(|v| v.name == name && v.causality == Causality::Parameter && v.ty == VarType::Real)
        .map(|v| v.vr)
}

/// Parses a dispersion file (`source` names it in messages).
pub fn parse(text: &str, source: &str) -> Result<DispersionFile, String> {
    toml::from_str(text).map_err(|e| {
        let loc = e
            .span()
            .map(|s| {
                let before = &text[..s.start.min(text.len())];
                format!("line {}: ", before.matches('\n').count() + 1)
            })
            .unwrap_or_default();
        format!("{source}: {loc}{}", e.message())
    })
}

/// The symmetric 6 × 6 covariance's Cholesky factor, or an error naming the matrix.
fn covariance_factor(c: &[[f64; 6]; 6]) -> Result<Matrix6<f64>, String> {
    let m = Matrix6::from_fn(|i, j| c[i][j]);
    if !m.iter().all(|x| x.is_finite()) {
        return Err("initial_state.covariance_lvlh has a non-finite entry".into());
    }
    if (m - m.transpose()).abs().max() > 1e-12 * m.abs().max() {
        return Err("initial_state.covariance_lvlh is not symmetric".into());
    }
    m.cholesky().map(|c| c.l()).ok_or_else(|| {
        "initial_state.covariance_lvlh is not positive definite (no Cholesky factor): a zero-variance or perfectly correlated component has no density; give a small positive variance".into()
    })
}

/// The frame rotation by the rotation vector `a` (T(a) transforms vectors of the old frame into
/// the new one: the quaternion [cos(|a|/2), â sin(|a|/2)] of the README's convention).
pub fn frame_rotation(a: &Vec3) -> Mat3 {
    let th = a.norm();
    if th == 0.0 {
        return Mat3::identity();
    }
    let (s, c) = (0.5 * th).sin_cos();
    Quat {
        s: c,
        v: a * (s / th),
    }
    .to_transform()
}

struct Spec<'a> {
    file: &'a DispersionFile,
    base: Scenario,
    chol: Option<Matrix6<f64>>,
    /// Base inertia's eigenvalues (ascending) and eigenvectors (columns).
    eig: Option<(Vec3, Mat3)>,
}

fn check3(d: &Option<[Dist; 3]>, what: &str) -> Result<(), String> {
    if let Some(d) = d {
        for (k, x) in d.iter().enumerate() {
            x.validate(&format!("{what}[{k}]"))?;
        }
    }
    Ok(())
}

fn check1(d: &Option<Dist>, what: &str) -> Result<(), String> {
    d.as_ref().map_or(Ok(()), |d| d.validate(what))
}

impl<'a> Spec<'a> {
    fn new(file: &'a DispersionFile, base: Scenario) -> Result<Self, String> {
        if file.runs == 0 {
            return Err("runs must be ≥ 1".into());
        }
        let (stop, dt) = (file.stop_time_s, file.output_interval_s);
        if !(stop.is_finite() && stop > 0.0) {
            return Err(format!("stop_time_s must be > 0, got {stop}"));
        }
        if !(dt.is_finite() && dt > 0.0 && dt <= stop) {
            return Err(format!(
                "output_interval_s must be > 0 and ≤ stop_time_s, got {dt}"
            ));
        }
        let n = stop / dt;
        if (n - n.round()).abs() > 1e-9 * n {
            return Err(format!(
                "stop_time_s {stop} is not a multiple of output_interval_s {dt}"
            ));
        }
        if file.outputs.is_empty() {
            return Err("outputs is empty: name at least one FMU output".into());
        }
        for o in &file.outputs {
            if output_vr(o).is_none() {
                return Err(format!(
                    "outputs: unknown output name '{o}' (not an output variable of SixDof.fmu; see modelDescription/modelDescription.xml)"
                ));
            }
        }
        let mut chol = None;
        if let Some(s) = &file.initial_state {
            check3(&s.position_lvlh_m, "initial_state.position_lvlh_m")?;
            check3(&s.velocity_lvlh_m_s, "initial_state.velocity_lvlh_m_s")?;
            if let Some(c) = &s.covariance_lvlh {
                if s.position_lvlh_m.is_some() || s.velocity_lvlh_m_s.is_some() {
                    return Err("initial_state: give covariance_lvlh or the per-axis position_lvlh_m/velocity_lvlh_m_s, not both".into());
                }
                chol = Some(covariance_factor(c)?);
            }
        }
        if let Some(a) = &file.attitude {
            check3(&a.error_body_rad, "attitude.error_body_rad")?;
            check3(&a.rate_error_body_deg_s, "attitude.rate_error_body_deg_s")?;
        }
        let mut eig = None;
        if let Some(m) = &file.mass_properties {
            check1(&m.mass_kg, "mass_properties.mass_kg")?;
            check3(&m.cm_structural_m, "mass_properties.cm_structural_m")?;
            check3(
                &m.principal_moments_kg_m2,
                "mass_properties.principal_moments_kg_m2",
            )?;
            check3(
                &m.principal_axes_rotation_rad,
                "mass_properties.principal_axes_rotation_rad",
            )?;
            if m.principal_moments_kg_m2.is_some() || m.principal_axes_rotation_rad.is_some() {
                let i = crate::sim::dynamics::inertia_matrix(&base.vehicle.inertia_kg_m2);
                let se = i.symmetric_eigen();
                let mut idx = [0usize, 1, 2];
                idx.sort_by(|a, b| se.eigenvalues[*a].total_cmp(&se.eigenvalues[*b]));
                let lam = Vec3::new(
                    se.eigenvalues[idx[0]],
                    se.eigenvalues[idx[1]],
                    se.eigenvalues[idx[2]],
                );
                let mut e = Mat3::from_columns(&[
                    se.eigenvectors.column(idx[0]).into_owned(),
                    se.eigenvectors.column(idx[1]).into_owned(),
                    se.eigenvectors.column(idx[2]).into_owned(),
                ]);
                if e.determinant() < 0.0 {
                    e.set_column(2, &(-e.column(2)));
                }
                eig = Some((lam, e));
            }
        }
        if let Some(d) = &file.drag {
            check1(&d.cd, "drag.cd")?;
            check1(&d.area_m2, "drag.area_m2")?;
            if !base.drag.enabled {
                return Err(format!(
                    "drag: the base scenario '{}' has drag disabled, so a drag dispersion has no effect",
                    base.name
                ));
            }
        }
        if let Some(a) = &file.atmosphere {
            check1(&a.f107, "atmosphere.f107")?;
            check1(&a.f107_avg, "atmosphere.f107_avg")?;
            check1(&a.ap, "atmosphere.ap")?;
            if base.atmosphere.model != scenario::AtmosphereModelKind::Met {
                return Err(format!(
                    "atmosphere: the base scenario '{}' does not use the MET model, so F10.7/Ap dispersions have no effect",
                    base.name
                ));
            }
        }
        let mut seen = Vec::new();
        for l in &file.loads {
            let what = format!("loads (index {})", l.index);
            if l.index >= base.loads.len() {
                return Err(format!(
                    "{what}: the base scenario '{}' has {} scheduled load(s), so there is no loads[{}] to disperse",
                    base.name,
                    base.loads.len(),
                    l.index
                ));
            }
            if l.index >= variables::MAX_LOAD_PARAMETERS {
                return Err(format!(
                    "{what}: the FMU has parameters for loads[0..{}] only",
                    variables::MAX_LOAD_PARAMETERS
                ));
            }
            if seen.contains(&l.index) {
                return Err(format!("{what}: dispersed twice"));
            }
            seen.push(l.index);
            check1(&l.magnitude, &format!("{what}.magnitude"))?;
            check3(&l.direction_rad, &format!("{what}.direction_rad"))?;
            check1(&l.start_s, &format!("{what}.start_s"))?;
            let v = Vec3::from(base.loads[l.index].value);
            if (l.magnitude.is_some() || l.direction_rad.is_some()) && v.norm() == 0.0 {
                return Err(format!(
                    "{what}: the base load's value is zero, it has no direction to disperse"
                ));
            }
        }
        Ok(Self {
            file,
            base,
            chol,
            eig,
        })
    }

    /// The parameter columns, in the order every row fills them.
    fn columns(&self) -> Vec<String> {
        let f = self.file;
        let mut c: Vec<String> = Vec::new();
        let mut push = |names: &[&str]| c.extend(names.iter().map(|s| s.to_string()));
        if f.initial_state.is_some() {
            push(&[
                "initialPositionEi_m_X",
                "initialPositionEi_m_Y",
                "initialPositionEi_m_Z",
                "initialVelocityEi_m_s_X",
                "initialVelocityEi_m_s_Y",
                "initialVelocityEi_m_s_Z",
            ]);
        }
        if let Some(a) = &f.attitude {
            if a.error_body_rad.is_some() {
                push(&[
                    "initialQuaternionEiToBody_W",
                    "initialQuaternionEiToBody_X",
                    "initialQuaternionEiToBody_Y",
                    "initialQuaternionEiToBody_Z",
                ]);
            }
            if a.error_body_rad.is_some() || a.rate_error_body_deg_s.is_some() {
                push(&[
                    "initialBodyRateWrtEi_deg_s_X",
                    "initialBodyRateWrtEi_deg_s_Y",
                    "initialBodyRateWrtEi_deg_s_Z",
                ]);
            }
        }
        if let Some(m) = &f.mass_properties {
            if m.mass_kg.is_some() {
                push(&["mass_kg"]);
            }
            if m.cm_structural_m.is_some() {
                push(&["cmStructural_m_X", "cmStructural_m_Y", "cmStructural_m_Z"]);
            }
            if self.eig.is_some() {
                push(&[
                    "inertia_kg_m2_XX",
                    "inertia_kg_m2_YY",
                    "inertia_kg_m2_ZZ",
                    "inertia_kg_m2_XY",
                    "inertia_kg_m2_XZ",
                    "inertia_kg_m2_YZ",
                ]);
            }
        }
        if let Some(d) = &f.drag {
            if d.cd.is_some() {
                push(&["dragCoefficient"]);
            }
            if d.area_m2.is_some() {
                push(&["dragArea_m2"]);
            }
        }
        if let Some(a) = &f.atmosphere {
            if a.f107.is_some() {
                push(&["metF107"]);
            }
            if a.f107_avg.is_some() {
                push(&["metF107Avg"]);
            }
            if a.ap.is_some() {
                push(&["metAp"]);
            }
        }
        for l in &f.loads {
            let k = l.index;
            if l.magnitude.is_some() || l.direction_rad.is_some() {
                for ax in ["X", "Y", "Z"] {
                    c.push(format!("load{k}Value_{ax}"));
                }
            }
            if l.start_s.is_some() {
                c.push(format!("load{k}Start_s"));
                c.push(format!("load{k}End_s"));
            }
        }
        c
    }

    /// Run i's parameter values (in [`Self::columns`] order).
    fn row(&self, run_index: u64) -> Result<Vec<f64>, String> {
        let f = self.file;
        let b = &self.base;
        let mut rng = RunRng::new(f.seed, run_index);
        let mut out = Vec::new();
        let draw3 = |d: &Option<[Dist; 3]>, rng: &mut RunRng| -> Vec3 {
            match d {
                Some(d) => Vec3::new(d[0].sample(rng), d[1].sample(rng), d[2].sample(rng)),
                None => Vec3::zeros(),
            }
        };
        let draw1 = |d: &Option<Dist>, rng: &mut RunRng| d.as_ref().map_or(0.0, |d| d.sample(rng));
        let r0 = Vec3::from(b.orbit.position_j2000_m);
        let v0 = Vec3::from(b.orbit.velocity_j2000_m_s);
        if let Some(s) = &f.initial_state {
            let (dr, dv) = match &self.chol {
                Some(l) => {
                    let z = Vector6::from_fn(|_, _| {
                        crate::campaign::dist::norm_quantile(rng.uniform_open01())
                    });
                    let x = l * z;
                    (Vec3::new(x[0], x[1], x[2]), Vec3::new(x[3], x[4], x[5]))
                }
                None => (
                    draw3(&s.position_lvlh_m, &mut rng),
                    draw3(&s.velocity_lvlh_m_s, &mut rng),
                ),
            };
            let t = t_j2000_to_lvlh(&r0, &v0).transpose();
            let r = r0 + t * dr;
            let v = v0 + t * dv;
            out.extend_from_slice(&[r.x, r.y, r.z, v.x, v.y, v.z]);
        }
        if let Some(a) = &f.attitude {
            let dth = draw3(&a.error_body_rad, &mut rng);
            let dw = draw3(&a.rate_error_body_deg_s, &mut rng);
            let (t0, w0) = initial_attitude_state(b);
            let te = frame_rotation(&dth);
            if a.error_body_rad.is_some() {
                let q = Quat::from_transform(&(te * t0)).normalized();
                out.extend_from_slice(&[q.s, q.v.x, q.v.y, q.v.z]);
            }
            if a.error_body_rad.is_some() || a.rate_error_body_deg_s.is_some() {
                let w = (te * w0).map(f64::to_degrees) + dw;
                out.extend_from_slice(&[w.x, w.y, w.z]);
            }
        }
        if let Some(m) = &f.mass_properties {
            if m.mass_kg.is_some() {
                out.push(b.vehicle.mass_kg + draw1(&m.mass_kg, &mut rng));
            }
            if m.cm_structural_m.is_some() {
                let c = Vec3::from(b.vehicle.cm_structural_m) + draw3(&m.cm_structural_m, &mut rng);
                out.extend_from_slice(&[c.x, c.y, c.z]);
            }
            if let Some((lam, e)) = &self.eig {
                let i = draw_inertia(lam, e, m, &mut rng)
                    .map_err(|e| format!("run {run_index}: mass_properties: {e}"))?;
                out.extend_from_slice(&[
                    i[(0, 0)],
                    i[(1, 1)],
                    i[(2, 2)],
                    i[(0, 1)],
                    i[(0, 2)],
                    i[(1, 2)],
                ]);
            }
        }
        if let Some(d) = &f.drag {
            if d.cd.is_some() {
                out.push(b.drag.cd + draw1(&d.cd, &mut rng));
            }
            if d.area_m2.is_some() {
                out.push(b.drag.area_m2 + draw1(&d.area_m2, &mut rng));
            }
        }
        if let Some(a) = &f.atmosphere {
            if a.f107.is_some() {
                out.push(b.atmosphere.f107 + draw1(&a.f107, &mut rng));
            }
            if a.f107_avg.is_some() {
                out.push(b.atmosphere.f107_avg + draw1(&a.f107_avg, &mut rng));
            }
            if a.ap.is_some() {
                out.push(b.atmosphere.ap + draw1(&a.ap, &mut rng));
            }
        }
        for l in &f.loads {
            let base = &b.loads[l.index];
            if l.magnitude.is_some() || l.direction_rad.is_some() {
                let dm = draw1(&l.magnitude, &mut rng);
                let dpsi = draw3(&l.direction_rad, &mut rng);
                let v = Vec3::from(base.value);
                let n = v.norm();
                // An active rotation of the vector by δψ: the transpose of the frame rotation.
                let v = frame_rotation(&dpsi).transpose() * v * ((n + dm) / n);
                out.extend_from_slice(&[v.x, v.y, v.z]);
            }
            if l.start_s.is_some() {
                let dt = draw1(&l.start_s, &mut rng);
                out.push(base.start_s + dt);
                out.push(base.end_s + dt);
            }
        }
        Ok(out)
    }
}

/// One realisable inertia draw (see the module documentation), redrawing rejected ones.
fn draw_inertia(lam: &Vec3, e: &Mat3, m: &MassDisp, rng: &mut RunRng) -> Result<Mat3, String> {
    for _ in 0..1000 {
        let dl = match &m.principal_moments_kg_m2 {
            Some(d) => Vec3::new(d[0].sample(rng), d[1].sample(rng), d[2].sample(rng)),
            None => Vec3::zeros(),
        };
        let dphi = match &m.principal_axes_rotation_rad {
            Some(d) => Vec3::new(d[0].sample(rng), d[1].sample(rng), d[2].sample(rng)),
            None => Vec3::zeros(),
        };
        let l = lam + dl;
        if !realisable(&l) {
            continue;
        }
        let r = frame_rotation(&dphi).transpose() * e;
        let i = r * Mat3::from_diagonal(&l) * r.transpose();
        // Exactly symmetric: the upper triangle is what the FMU parameters carry.
        let i = Mat3::from_fn(|a, b| if a <= b { i[(a, b)] } else { i[(b, a)] });
        return Ok(i);
    }
    Err("1000 successive inertia draws broke positivity or the triangle inequality (I1 ≤ I2 + I3 …): the principal-moment dispersion is too wide for this vehicle".into())
}

/// Principal moments of a real body: all > 0 and each ≤ the sum of the other two.
pub fn realisable(l: &Vec3) -> bool {
    l.iter().all(|x| *x > 0.0) && l.x <= l.y + l.z && l.y <= l.x + l.z && l.z <= l.x + l.y
}

/// Builds the plan of a dispersion file (`path` locates a relative `scenario`).
pub fn plan(text: &str, path: &Path) -> Result<Plan, String> {
    let src = path.display().to_string();
    let file = parse(text, &src)?;
    let base = match (&file.case, &file.scenario) {
        (Some(c), None) => Base::Case(c.clone()),
        (None, Some(s)) => {
            let p = path.parent().unwrap_or(Path::new(".")).join(s);
            let t = crate::limits::read_regular_text(&p, crate::limits::MAX_SCENARIO_FILE_BYTES)
                .map_err(|e| format!("{src}: scenario '{}': {e}", p.display()))?;
            Base::ScenarioToml(t)
        }
        _ => return Err(format!("{src}: give exactly one of case or scenario")),
    };
    let sc = base.scenario().map_err(|e| format!("{src}: {e}"))?;
    let spec = Spec::new(&file, sc).map_err(|e| format!("{src}: {e}"))?;
    let cols = spec.columns();
    let vrs: Vec<u32> = cols
        .iter()
        .map(|c| parameter_vr(c).unwrap_or_else(|| panic!("{c} is a parameter of the table")))
        .collect();
    let mut rows = Vec::with_capacity(file.runs as usize);
    for i in 0..file.runs {
        let values = spec.row(i).map_err(|e| format!("{src}: {e}"))?;
        // The values must make a valid scenario: a clear error now, not a failed run later.
        let o: BTreeMap<u32, Value> = vrs
            .iter()
            .zip(&values)
            .map(|(v, x)| (*v, Value::Real(*x)))
            .collect();
        variables::apply_overrides(spec.base.clone(), &o, true).map_err(|e| {
            format!("{src}: run {i}: the drawn values make an invalid scenario: {e} (narrow the dispersion or truncate it)")
        })?;
        rows.push(Row {
            run_index: i,
            values,
        });
    }
    Ok(Plan {
        format: PLAN_FORMAT.into(),
        campaign: Campaign {
            name: file.name.clone(),
            seed: file.seed,
            runs: file.runs,
            base,
            stop_time_s: file.stop_time_s,
            output_interval_s: file.output_interval_s,
            outputs: file.outputs.clone(),
            dispersion_toml: text.to_string(),
        },
        parameters: cols
            .into_iter()
            .map(|name| ParamColumn {
                name,
                ty: "Real".into(),
            })
            .collect(),
        rows,
    })
}
