//! The simulation: composes the models named by a scenario, integrates the 6-DOF state and
//! produces the output rows.
//!
//! Model scheduling follows the scenario's [`Scheduling`]: in reference mode the quantities the
//! reference held constant over an interval (precession–nutation over 60 s, the atmosphere over
//! one integration step, the applied loads over one step) are computed once into a
//! [`StepContext`] at the start of each step and reused by every derivative call of that step.

use crate::attitude::{initial_attitude, t_j2000_to_lvlh, transform_to_euler};
use crate::dynamics::{
    inertia_matrix, point_mass_gravity, semi_major_axis, state_derivative, BodyState, Loads,
    MassProperties, StateVec, STATE_LEN,
};
use crate::integrator::{rk4_step, BulirschStoer};
use crate::math::{Quat, Vec3};
use crate::outputs::Outputs;
use crate::scenario::{
    AtmosphereModelKind, GravityModelKind, IntegratorKind, LoadFrame, LoadKind, Scenario,
    ScenarioError,
};
use crate::time::TimeModel;
use std::path::{Path, PathBuf};

/// Where the models find their run-time data files (gravity fields, ephemerides).
#[derive(Debug, Clone, PartialEq)]
pub struct DataDir(pub PathBuf);

impl DataDir {
    /// `SIXDOF_DATA_DIR` if set, else the project's `data/` directory.
    pub fn default_for_cli() -> Self {
        match std::env::var_os("SIXDOF_DATA_DIR") {
            Some(p) => DataDir(PathBuf::from(p)),
            None => DataDir(Path::new(env!("CARGO_MANIFEST_DIR")).join("data")),
        }
    }
    pub fn file(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SimError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error("scenario '{scenario}': model '{model}' is not available in this build")]
    ModelUnavailable { scenario: String, model: String },
    #[error("scenario '{scenario}': {message}")]
    Data { scenario: String, message: String },
    #[error("state became non-finite at t = {t} s")]
    NonFinite { t: f64 },
    #[error("cannot advance to t = {target} s: {reason}")]
    BadTarget { target: f64, reason: String },
}

/// Loads from an external controller (FMU inputs), held over each integration step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExternalInputs {
    /// Force through the CoM, body axes, N.
    pub force_body_n: Vec3,
    /// Torque about the CoM, body axes, N·m.
    pub torque_body_nm: Vec3,
    /// Force through the CoM, J2000 axes, N.
    pub force_j2000_n: Vec3,
}

/// Quantities held constant over one integration step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepContext {
    pub force_body_n: Vec3,
    pub torque_body_nm: Vec3,
    pub force_j2000_n: Vec3,
}

/// Everything the models produce at one (t, state): the loads and the diagnostic quantities
/// logged as outputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Evaluation {
    pub loads: Loads,
}

/// Serializable mutable state of a [`Simulation`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Snapshot {
    pub state: Vec<f64>,
    pub t: f64,
    pub step_index: u64,
    pub h_next: Option<f64>,
    pub inputs: Vec<f64>,
}

#[derive(Debug, Clone)]
pub struct Simulation {
    scenario: Scenario,
    mp: MassProperties,
    time: TimeModel,
    mu: f64,
    state: BodyState,
    /// Time of the state, s since epoch. With RK4 this is always `step_index * h` exactly.
    t: f64,
    step_index: u64,
    h: f64,
    adaptive: Option<(BulirschStoer, f64)>,
    pub inputs: ExternalInputs,
}

impl Simulation {
    pub fn new(scenario: &Scenario, data: &DataDir) -> Result<Self, SimError> {
        scenario.validate()?;
        let _ = data;
        let sc = scenario.clone();
        let unavailable = |m: &str| SimError::ModelUnavailable {
            scenario: sc.name.clone(),
            model: m.to_string(),
        };
        if sc.constants_only {
            return Err(SimError::Data {
                scenario: sc.name.clone(),
                message: "a constants-only scenario has no vehicle to simulate (see `sixdof run`)"
                    .into(),
            });
        }
        if sc.gravity.model == GravityModelKind::SphericalHarmonics {
            return Err(unavailable("spherical-harmonic gravity"));
        }
        if sc.third_body.sun || sc.third_body.moon {
            return Err(unavailable("third-body gravity (Sun/Moon ephemeris)"));
        }
        match sc.atmosphere.model {
            AtmosphereModelKind::None => {}
            AtmosphereModelKind::Met => return Err(unavailable("MET atmosphere")),
            AtmosphereModelKind::Constant => {
                return Err(unavailable("constant-density atmosphere"))
            }
        }
        if sc.drag.enabled {
            return Err(unavailable("aerodynamic drag"));
        }
        if sc.earth.polar_motion {
            return Err(unavailable("polar motion"));
        }
        let v = &sc.vehicle;
        let mp = MassProperties::new(
            v.mass_kg,
            Vec3::from(v.cm_structural_m),
            inertia_matrix(&v.inertia_kg_m2),
        );
        let time = TimeModel::new(
            &sc.time.epoch_utc,
            sc.time.tai_minus_utc_s,
            sc.time.tai_minus_ut1_s,
        );
        let r = Vec3::from(sc.orbit.position_j2000_m);
        let vel = Vec3::from(sc.orbit.velocity_j2000_m_s);
        let extra = Vec3::from(sc.attitude.extra_rate_body_deg_s).map(f64::to_radians);
        let (t_body, w) = initial_attitude(
            &r,
            &vel,
            sc.attitude.sequence,
            &sc.attitude.angles_rad(),
            sc.attitude.rate,
            &extra,
        );
        let state = BodyState {
            r_j2000_m: r,
            v_j2000_m_s: vel,
            q_j2000_to_body: Quat::from_transform(&t_body),
            w_body_rad_s: w,
        };
        let adaptive = match sc.integrator.kind {
            IntegratorKind::Rk4 => None,
            IntegratorKind::BulirschStoer => Some((
                BulirschStoer::new(
                    sc.integrator.rel_tol,
                    sc.integrator.abs_tol,
                    sc.run.output_interval_s,
                ),
                10.0,
            )),
        };
        Ok(Self {
            h: sc.integrator.step_s,
            mu: sc.earth.mu_m3_s2,
            scenario: sc,
            mp,
            time,
            state,
            t: 0.0,
            step_index: 0,
            adaptive,
            inputs: ExternalInputs::default(),
        })
    }

    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }
    pub fn time_s(&self) -> f64 {
        self.t
    }
    pub fn state(&self) -> &BodyState {
        &self.state
    }
    pub fn mass_properties(&self) -> &MassProperties {
        &self.mp
    }
    pub fn time_model(&self) -> &TimeModel {
        &self.time
    }
    pub fn step_size(&self) -> f64 {
        self.h
    }
    pub fn is_adaptive(&self) -> bool {
        self.adaptive.is_some()
    }

    /// Loads held over a step starting at `t`: the scenario's schedule (on at the first step at
    /// or after start, off from the first step at or after end) plus the external inputs.
    pub fn step_context(&self, t: f64) -> StepContext {
        let mut ctx = StepContext {
            force_body_n: self.inputs.force_body_n,
            torque_body_nm: self.inputs.torque_body_nm,
            force_j2000_n: self.inputs.force_j2000_n,
        };
        // A step starting within a nanosecond of a switch time counts as at it: step times
        // are exact multiples of h, but schedules may be written in decimal.
        let eps = 1e-9;
        for l in &self.scenario.loads {
            if t + eps >= l.start_s && t + eps < l.end_s {
                let v = Vec3::from(l.value);
                match (l.kind, l.frame) {
                    (LoadKind::Force, LoadFrame::Body | LoadFrame::Structural) => {
                        ctx.force_body_n += v
                    }
                    (LoadKind::Force, LoadFrame::J2000) => ctx.force_j2000_n += v,
                    (LoadKind::Torque, LoadFrame::Body | LoadFrame::Structural) => {
                        ctx.torque_body_nm += v
                    }
                    (LoadKind::Torque, LoadFrame::J2000) => {
                        ctx.torque_body_nm += self.state.t_j2000_to_body() * v;
                    }
                }
            }
        }
        ctx
    }

    /// All models at (t, state) with the step's held quantities.
    pub fn evaluate(&self, t: f64, state: &BodyState, ctx: &StepContext) -> Evaluation {
        let _ = t;
        let r = &state.r_j2000_m;
        let grav = point_mass_gravity(r, self.mu);
        let t_body = state.t_j2000_to_body();
        let force_j2000 = t_body.transpose() * ctx.force_body_n + ctx.force_j2000_n;
        let mut torque = ctx.torque_body_nm;
        if self.scenario.gravity.gravity_gradient_torque {
            torque += crate::gravity_torque::spherical_earth_torque(
                &(t_body * r),
                self.mu,
                &self.mp.inertia_kg_m2,
            );
        }
        Evaluation {
            loads: Loads {
                grav_accel_j2000: grav,
                nongrav_accel_j2000: force_j2000 / self.mp.mass_kg,
                torque_body: torque,
            },
        }
    }

    fn derivative(&self, t: f64, y: &StateVec, ctx: &StepContext) -> StateVec {
        let st = BodyState::from_vec(y);
        let ev = self.evaluate(t, &st, ctx);
        state_derivative(&st, &self.mp, &ev.loads)
    }

    /// Advances one integration step (RK4: exactly h; adaptive: one accepted step, not past
    /// `t_limit`).
    fn step_once(&mut self, t_limit: f64) -> Result<(), SimError> {
        let ctx = self.step_context(self.t);
        let y = self.state.to_vec();
        let t0 = self.t;
        let (t1, mut y1) = if let Some((mut bs, h_try)) = self.adaptive.take() {
            let mut f = |t: f64, y: &StateVec| self.derivative(t, y, &ctx);
            let (t1, y1, h_next) = bs.step(&mut f, t0, &y, h_try, t_limit);
            self.adaptive = Some((bs, h_next));
            (
                if (t_limit - t1).abs() < 1e-9 {
                    t_limit
                } else {
                    t1
                },
                y1,
            )
        } else {
            let h = self.h;
            let mut f = |t: f64, y: &StateVec| self.derivative(t, y, &ctx);
            let y1 = rk4_step(&mut f, t0, &y, h);
            self.step_index += 1;
            (self.step_index as f64 * h, y1)
        };
        // Keep the quaternion on the unit sphere (RK4 drifts off it at O(h⁵) per step).
        let n = (y1[6] * y1[6] + y1[7] * y1[7] + y1[8] * y1[8] + y1[9] * y1[9]).sqrt();
        for k in 6..10 {
            y1[k] /= n;
        }
        let st = BodyState::from_vec(&y1);
        if !st.is_finite() {
            return Err(SimError::NonFinite { t: t1 });
        }
        self.state = st;
        self.t = t1;
        Ok(())
    }

    /// Times at which an adaptive integration must stop so a held quantity can change exactly
    /// there (load switch times).
    fn next_breakpoint(&self, after: f64, limit: f64) -> f64 {
        let mut b = limit;
        for l in &self.scenario.loads {
            for s in [l.start_s, l.end_s] {
                if s > after + 1e-9 && s < b {
                    b = s;
                }
            }
        }
        b
    }

    /// Integrates to `target` (RK4: must lie on the step grid).
    pub fn advance_to(&mut self, target: f64) -> Result<(), SimError> {
        if !target.is_finite() || target < self.t - 1e-12 {
            return Err(SimError::BadTarget {
                target,
                reason: format!("current time is {} s", self.t),
            });
        }
        if self.adaptive.is_some() {
            while self.t < target - 1e-9 {
                let lim = self.next_breakpoint(self.t, target);
                self.step_once(lim)?;
            }
            self.t = target;
        } else {
            let n = target / self.h;
            let n_round = n.round();
            if (n - n_round).abs() > 1e-6 {
                return Err(SimError::BadTarget {
                    target,
                    reason: format!("not a multiple of the integration step {} s", self.h),
                });
            }
            while self.step_index < n_round as u64 {
                self.step_once(target)?;
            }
        }
        Ok(())
    }

    /// The mutable part of the simulation: enough, with the scenario, to continue a run bit for
    /// bit (FMU state get/set/serialize).
    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            state: self.state.to_vec().iter().copied().collect(),
            t: self.t,
            step_index: self.step_index,
            h_next: self.adaptive.as_ref().map(|a| a.1),
            inputs: [
                self.inputs.force_body_n,
                self.inputs.torque_body_nm,
                self.inputs.force_j2000_n,
            ]
            .iter()
            .flat_map(|v| v.iter().copied())
            .collect(),
        }
    }

    /// Restores a [`Snapshot`] taken from a simulation of the same scenario.
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), SimError> {
        let bad = |m: &str| SimError::Data {
            scenario: self.scenario.name.clone(),
            message: m.to_string(),
        };
        if snap.state.len() != STATE_LEN || snap.inputs.len() != 9 {
            return Err(bad(
                "snapshot has the wrong number of state or input values",
            ));
        }
        if snap.h_next.is_some() != self.adaptive.is_some() {
            return Err(bad("snapshot was taken with a different integrator"));
        }
        self.state = BodyState::from_vec(&StateVec::from_column_slice(&snap.state));
        self.t = snap.t;
        self.step_index = snap.step_index;
        if let (Some(a), Some(h)) = (self.adaptive.as_mut(), snap.h_next) {
            a.1 = h;
        }
        let i = &snap.inputs;
        self.inputs = ExternalInputs {
            force_body_n: Vec3::new(i[0], i[1], i[2]),
            torque_body_nm: Vec3::new(i[3], i[4], i[5]),
            force_j2000_n: Vec3::new(i[6], i[7], i[8]),
        };
        Ok(())
    }

    /// The output quantities at the current state.
    pub fn outputs(&self) -> Outputs {
        let st = &self.state;
        let ctx = self.step_context(self.t);
        let ev = self.evaluate(self.t, st, &ctx);
        let r = st.r_j2000_m;
        let v = st.v_j2000_m_s;
        let t_body = st.t_j2000_to_body();
        let seq = self.scenario.output_sequence();
        let e_lvlh = transform_to_euler(seq, &(t_body * t_j2000_to_lvlh(&r, &v).transpose()));
        let e_ei = transform_to_euler(seq, &t_body);
        let a = ev.loads.grav_accel_j2000 + ev.loads.nongrav_accel_j2000;
        let q = st.q_j2000_to_body;
        Outputs {
            time_s: self.t,
            r_j2000_m: r.into(),
            v_j2000_m_s: v.into(),
            accel_j2000_m_s2: a.into(),
            grav_j2000_m_s2: ev.loads.grav_accel_j2000.into(),
            r_fixed_m: [f64::NAN; 3],
            semi_major_axis_m: semi_major_axis(&r, &v, self.mu),
            gast_rad: f64::NAN,
            latitude_rad: f64::NAN,
            longitude_rad: f64::NAN,
            altitude_m: f64::NAN,
            density_kg_m3: 0.0,
            temperature_k: 0.0,
            euler_lvlh_rad: [e_lvlh.roll, e_lvlh.pitch, e_lvlh.yaw],
            euler_j2000_rad: [e_ei.roll, e_ei.pitch, e_ei.yaw],
            w_body_rad_s: st.w_body_rad_s.into(),
            q_j2000_to_body: [q.s, q.v.x, q.v.y, q.v.z],
        }
    }

    /// Runs the whole scenario, returning one row per output interval (t = 0 and the final time
    /// included). `progress` receives the simulation time after each row.
    pub fn run(&mut self, mut progress: impl FnMut(f64)) -> Result<Vec<Outputs>, SimError> {
        let dt = self.scenario.run.output_interval_s;
        let dur = self.scenario.run.duration_s;
        let n = (dur / dt + 1e-9).floor() as usize;
        let mut rows = Vec::with_capacity(n + 2);
        rows.push(self.outputs());
        for k in 1..=n {
            self.advance_to(k as f64 * dt)?;
            rows.push(self.outputs());
            progress(self.t);
        }
        if dur - n as f64 * dt > 1e-9 {
            self.advance_to(dur)?;
            rows.push(self.outputs());
        }
        Ok(rows)
    }
}
