//! The simulation: composes the models named by a scenario, integrates the 6-DOF state and
//! produces the output rows.
//!
//! Model scheduling follows the scenario's [`Scheduling`]: in reference mode the quantities the
//! reference held constant over an interval (precession–nutation over 60 s, the atmosphere over
//! one integration step, the applied loads over one step) are computed once into a
//! [`StepContext`] at the start of each step and reused by every derivative call of that step.

use crate::environment::atmosphere::{Atmosphere, AtmosphereError, MetDayMemo};
use crate::environment::drag::{drag_acceleration_folded, reference_wind_j2000};
use crate::environment::ephemeris::Ephemeris;
use crate::environment::gravity::{GravityField, SphericalHarmonicGravity};
use crate::environment::spice::{Kernels, SpiceError};
use crate::environment::third_body::{
    third_body_accel, third_body_accel_at, third_body_accel_pair_at, BodyPosition,
    JEOD_GM_MOON_M3_S2, JEOD_GM_SUN_M3_S2,
};
use crate::frames::attitude::{initial_attitude, t_j2000_to_lvlh, transform_to_euler, InitialRate};
use crate::frames::earth_orientation::{EarthAttitude, EarthOrientation, PnCache, RnpMode};
use crate::frames::geodetic::{
    altitude_m, fixed_to_geodetic, fixed_to_geodetic_trig, Geodetic, GeodeticTrig,
};
use crate::frames::moon_orientation::MoonOrientation;
use crate::frames::time::TimeModel;
use crate::math::{Mat3, Quat, Vec3};
use crate::sim::dynamics::{
    inertia_matrix, point_mass_gravity, semi_major_axis, state_derivative, BodyState, Loads,
    MassProperties, StateVec, STATE_LEN,
};
use crate::sim::integrator::{rk4_step, BulirschStoer};
use crate::sim::outputs::Outputs;
use crate::sim::scenario::{
    AtmosphereModelKind, CentralBody, FieldGm, GravityModelKind, IntegratorKind, LoadFrame,
    LoadKind, Scenario, ScenarioError, Scheduling, ThirdBodyGm,
};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The initial attitude of a scenario: `t_j2000_to_body` and the body rate w.r.t. the inertial
/// frame in body axes (rad/s), from the quaternion when the scenario gives one, else from the
/// Euler angles relative to the initial LVLH frame and the rate mode. The one definition the
/// simulation starts from and the FMU's attitude parameters read.
pub fn initial_attitude_state(sc: &Scenario) -> (Mat3, Vec3) {
    let r = Vec3::from(sc.orbit.position_j2000_m);
    let vel = Vec3::from(sc.orbit.velocity_j2000_m_s);
    let extra = match sc.attitude.rate {
        InitialRate::InertialBody => sc.attitude.rate_wrt_inertial_body_deg_s,
        _ => sc.attitude.extra_rate_body_deg_s,
    };
    let extra = Vec3::from(extra).map(f64::to_radians);
    match sc.attitude.quaternion_inertial_to_body {
        // Validation allowed only the rates that need no LVLH frame here.
        Some([qw, qx, qy, qz]) => (
            Quat::new(qw, qx, qy, qz).normalized().to_transform(),
            if sc.attitude.rate == InitialRate::InertialBody {
                extra
            } else {
                Vec3::zeros()
            },
        ),
        None => initial_attitude(
            &r,
            &vel,
            sc.attitude.sequence,
            &sc.attitude.angles_rad(),
            sc.attitude.rate,
            &extra,
        ),
    }
}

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
    #[error("advancing to t = {target} s takes more than {limit} integration steps (the limit of one call; stopped at t = {t} s)")]
    StepLimit { target: f64, limit: u64, t: f64 },
    #[error("interrupted at t = {t} s")]
    Interrupted { t: f64 },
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
#[derive(Debug, Clone, Default)]
pub struct StepContext {
    /// Start time of the step, s.
    pub t_step: f64,
    pub force_body_n: Vec3,
    pub torque_body_nm: Vec3,
    pub force_j2000_n: Vec3,
    /// Atmosphere at the step-start position (reference scheduling): density, temperature and
    /// the co-rotating wind, J2000.
    pub air: Option<AirState>,
}

/// Atmosphere state at one point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AirState {
    pub density_kg_m3: f64,
    pub temperature_k: f64,
    pub wind_j2000_m_s: Vec3,
}

/// Everything the models produce at one (t, state): the loads and the diagnostic quantities
/// logged as outputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Evaluation {
    pub loads: Loads,
    pub t_j2000_to_fixed: Option<Mat3>,
    pub gast_rad: f64,
    pub air: Option<AirState>,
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

/// Immutable models of a run, shared by every derivative call.
#[derive(Debug, Clone)]
struct Models {
    mu: f64,
    mp: MassProperties,
    time: TimeModel,
    earth: EarthOrientation,
    /// Earth orientation is needed inside the derivative (harmonics); otherwise only for
    /// outputs and the step-start atmosphere.
    earth_in_derivative: bool,
    continuous: bool,
    ephemeris: Option<Arc<SunMoonSource>>,
    sun: bool,
    moon: bool,
    gm_sun: f64,
    gm_moon: f64,
    atmosphere: Option<Atmosphere>,
    /// Cd·A/m, m²/kg, when drag is on.
    drag_cda_over_m: Option<f64>,
    /// Gravity-gradient torque on, and where its tensor comes from.
    gg_torque: Option<GradientSource>,
    /// The Moon as central body (then the state is Moon-centred, MI axes = J2000 axes, and
    /// the harmonics are evaluated in the Moon's principal-axis frame).
    moon_central: Option<MoonCentral>,
    /// The Earth's field is the only model besides the applied loads (3B and the other
    /// harmonics-only cases; [`Models::only_the_field`]): the RK4 steps' derivative calls take
    /// [`Models::field_only_loads`].
    field_only: bool,
}

/// The Moon-centred models.
#[derive(Debug, Clone)]
struct MoonCentral {
    orientation: MoonPa,
    /// Extra PA rotation of the sensitivity study (`moon.orientation_offset_rad`), if any.
    offset: Option<Mat3>,
    earth: bool,
    gm_earth: f64,
}

/// Where the Moon's principal-axis frame comes from.
#[derive(Debug, Clone)]
enum MoonPa {
    /// The DE421 libration angles (`moon.orientation`, the compact SXLIBR file).
    Librations(Arc<MoonOrientation>),
    /// A lunar PA binary PCK among the scenario's SPICE kernels (`third_body.kernels`).
    Kernels,
}

/// Mean radius of the Moon (IAU), m: the altitude output of Moon-centred runs.
pub const MOON_MEAN_RADIUS_M: f64 = 1_737_400.0;

/// Frame rotation (v' = R v) by the rotation vector `w` (rad): Rodrigues' formula.
fn frame_rotation(w: &Vec3) -> Mat3 {
    let a = w.norm();
    if a == 0.0 {
        return Mat3::identity();
    }
    let k = crate::math::skew(&(w / a));
    Mat3::identity() - a.sin() * k + (1.0 - a.cos()) * k * k
}

/// Where the Sun and Moon come from: the compact file (`third_body.ephemeris`) or SPICE
/// kernels (`third_body.kernels`).
#[derive(Debug, Clone)]
pub enum SunMoonSource {
    /// Shared by the runs of a process (parsed once per file contents).
    Compact(std::sync::Arc<Ephemeris>),
    Kernels(Kernels),
}

impl SunMoonSource {
    /// Loads the scenario's source; relative kernel names resolve against the data directory.
    pub fn load(
        spec: &crate::sim::scenario::ThirdBodySpec,
        data: &DataDir,
    ) -> Result<Self, String> {
        if spec.kernels.is_empty() {
            Ephemeris::load_shared(data.file(&spec.ephemeris))
                .map(SunMoonSource::Compact)
                .map_err(|e| e.to_string())
        } else {
            Kernels::load_list(&spec.kernels, &data.0)
                .map(SunMoonSource::Kernels)
                .map_err(|e| e.to_string())
        }
    }

    /// Checks that `[t0, t1]` (TDB s past J2000) is covered.
    pub fn check_covers(&self, t0: f64, t1: f64) -> Result<(), String> {
        match self {
            SunMoonSource::Compact(e) => e.check_covers(t0, t1).map_err(|e| e.to_string()),
            SunMoonSource::Kernels(k) => k.check_covers(t0, t1).map_err(|e| e.to_string()),
        }
    }

    /// Geocentric Sun and Moon positions, J2000, m; `None` outside the coverage.
    #[inline]
    pub fn positions_j2000(&self, tdb_j2000_s: f64) -> Option<(Vec3, Vec3)> {
        match self {
            SunMoonSource::Compact(e) => e.geocentric_sun_moon_positions_j2000(tdb_j2000_s).ok(),
            SunMoonSource::Kernels(k) => k.geocentric_sun_moon_positions_j2000(tdb_j2000_s).ok(),
        }
    }

    /// Moon-centred Sun and Earth positions, J2000, m (Moon-centred scenarios).
    #[inline]
    pub fn selenocentric_sun_earth_positions_j2000(
        &self,
        tdb_j2000_s: f64,
    ) -> Option<(Vec3, Vec3)> {
        match self {
            SunMoonSource::Compact(e) => {
                e.selenocentric_sun_earth_positions_j2000(tdb_j2000_s).ok()
            }
            SunMoonSource::Kernels(k) => {
                k.selenocentric_sun_earth_positions_j2000(tdb_j2000_s).ok()
            }
        }
    }
}

/// The gradient tensor of the gravity-gradient torque (scenario `gravity.gradient_degree` and
/// `gradient_order`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum GradientSource {
    /// μ/r³ (3 r̂r̂ᵀ − 1), the central field alone (gradient degree 0, the reference's default).
    Central,
    /// The harmonics evaluation itself (gradient degree and order = the field's).
    Field,
    /// A second evaluator truncated to the gradient degree and order.
    Truncated,
}

/// Mutable evaluation scratch (the harmonics evaluator keeps fixed work arrays).
#[derive(Debug, Clone)]
struct Scratch {
    /// Precession–nutation memo: refreshed at step starts (reference scheduling), valid for
    /// every derivative call of the step; it survives across steps, so the nutation series
    /// runs once per refresh interval.
    pn: PnCache,
    harmonics: Option<SphericalHarmonicGravity>,
    /// The field truncated to the gradient degree and order ([`GradientSource::Truncated`]).
    gradient_harmonics: Option<SphericalHarmonicGravity>,
    /// Time-only quantities of the last three distinct derivative times. RK4 evaluates at
    /// three distinct times per step (t, t + h/2 twice, t + h = the next step's t), so this
    /// halves the Earth-rotation and ephemeris work without changing a bit of the result; the
    /// third slot lets a step fill its two new times before its first stage (see
    /// [`Models::prefill`]). Filled round-robin, in time order.
    time_memo: [TimeMemo; MEMO_SLOTS],
    memo_next: usize,
    /// MET's solar terms of the current UTC date.
    met_day: MetDayMemo,
    /// The precession–nutation epoch of the last step start asked for: every derivative call
    /// of a step needs it.
    step_epoch: StepEpoch,
}

/// [`EarthOrientation::pn_epoch_t_sim`] of one step start (`t_step` NaN: none yet).
#[derive(Debug, Clone, Copy)]
struct StepEpoch {
    t_step: f64,
    epoch: f64,
}

impl Scratch {
    /// The precession–nutation epoch of the step starting at `t_step`.
    fn pn_epoch(&mut self, earth: &EarthOrientation, t_step: f64) -> f64 {
        if self.step_epoch.t_step != t_step {
            self.step_epoch = StepEpoch {
                t_step,
                epoch: earth.pn_epoch_t_sim(t_step),
            };
        }
        self.step_epoch.epoch
    }

    /// The memo's Earth attitude at `t` for the precession–nutation epoch `pn_epoch`, if held.
    fn earth_at(&self, t: f64, pn_epoch: f64) -> Option<EarthAttitude> {
        self.held(t, pn_epoch, true)
            .and_then(|i| self.time_memo[i].earth)
    }

    /// The memo slot for `t` and `pn_epoch` (holding the Earth's attitude if `need_earth`).
    #[inline(always)]
    fn held(&self, t: f64, pn_epoch: f64, need_earth: bool) -> Option<usize> {
        self.time_memo
            .iter()
            .position(|m| m.t == t && m.pn_epoch == pn_epoch && (m.earth.is_some() || !need_earth))
    }

    /// The next slot to fill (round-robin, so the entries stay in time order).
    #[inline(always)]
    fn take_slot(&mut self) -> usize {
        let i = self.memo_next;
        self.memo_next = (i + 1) % MEMO_SLOTS;
        i
    }
}

const MEMO_SLOTS: usize = 3;

/// A memo entry; `t` NaN: empty.
#[derive(Debug, Clone, Copy)]
struct TimeMemo {
    t: f64,
    pn_epoch: f64,
    earth: Option<EarthAttitude>,
    /// Geocentric Sun and Moon positions, J2000, m.
    sun_moon: Option<(BodyPosition, BodyPosition)>,
    /// Moon-centred runs: MI → PA rotation and the Moon-centred Sun and Earth (m).
    moon: Option<(Mat3, Vec3, Vec3)>,
}

impl TimeMemo {
    const EMPTY: TimeMemo = TimeMemo {
        t: f64::NAN,
        pn_epoch: f64::NAN,
        earth: None,
        sun_moon: None,
        moon: None,
    };
}

#[derive(Debug, Clone)]
pub struct Simulation {
    scenario: Scenario,
    models: Models,
    scratch: Scratch,
    state: BodyState,
    /// Time of the state, s since epoch. With RK4 this is always `step_index * h` exactly.
    t: f64,
    step_index: u64,
    h: f64,
    adaptive: Option<(BulirschStoer, f64)>,
    warnings: Vec<String>,
    warned: Vec<WarningKind>,
    pub inputs: ExternalInputs,
    /// The held quantities of the current step (of the last output row between steps), kept
    /// in place for the step's derivative calls.
    ctx: StepContext,
    /// Checked before every integration step: set (e.g. by a SIGINT handler) to stop a run.
    interrupt: Option<Arc<std::sync::atomic::AtomicBool>>,
}

#[derive(Debug, Clone, Copy)]
enum StepKind {
    Rk4 { dt: f64 },
    Adaptive { t_limit: f64 },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum WarningKind {
    AboveAtmosphere,
}

impl Simulation {
    pub fn new(scenario: &Scenario, data: &DataDir) -> Result<Self, SimError> {
        scenario.validate()?;
        let sc = scenario.clone();
        let data_err = |m: String| SimError::Data {
            scenario: sc.name.clone(),
            message: m,
        };
        if sc.constants_only {
            return Err(data_err(
                "a constants-only scenario has no vehicle to simulate (see `sixdof run`)".into(),
            ));
        }
        if sc.earth.polar_motion {
            return Err(SimError::ModelUnavailable {
                scenario: sc.name.clone(),
                model: "polar motion (needs x_p, y_p inputs the scenario schema lacks)".into(),
            });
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
        let continuous = sc.earth.scheduling == Scheduling::Continuous;
        let mode = if continuous {
            RnpMode::Continuous
        } else {
            RnpMode::ReferenceCompatible {
                pn_interval_s: sc.earth.rnp_interval_s,
            }
        };
        let g = &sc.gravity;
        let moon_is_central = sc.central_body == CentralBody::Moon;
        // The central body's μ: the field is evaluated with it, too.
        let mu = if moon_is_central {
            sc.moon.mu_m3_s2
        } else {
            sc.earth.mu_m3_s2
        };
        let (harmonics, gradient_harmonics) = match g.model {
            GravityModelKind::PointMass => (None, None),
            GravityModelKind::SphericalHarmonics => {
                let path = data.file(&g.field);
                // Only the degrees evaluated are read (the tensor's are validated ≤ the field's).
                let field = GravityField::from_gfc_file_shared(&path, g.degree)
                    .map_err(|e| data_err(e.to_string()))?;
                // A field of the wrong body would run silently with the wrong radius.
                let lunar_field = field.radius_m < 3.0e6;
                if lunar_field != moon_is_central {
                    return Err(data_err(format!(
                        "gravity.field {}: reference radius {} m is not a field of the central body ({:?})",
                        path.display(),
                        field.radius_m,
                        sc.central_body
                    )));
                }
                // The reference evaluates a field with its own μ and R (see the gravity module);
                // `gravity.gm = "earth"` takes the central body's point-mass μ instead.
                let gm = match g.gm {
                    FieldGm::Field => field.gm_m3_s2,
                    FieldGm::Earth => mu,
                };
                let evaluator = |degree, order| {
                    SphericalHarmonicGravity::new(&field, degree, order)
                        .map(|sh| sh.with_gm(gm))
                        .map_err(|e| data_err(format!("{}: {e}", path.display())))
                };
                let truncated = g.gravity_gradient_torque
                    && g.gradient_degree > 0
                    && (g.gradient_degree, g.gradient_order) != (g.degree, g.order);
                let gradient = if truncated {
                    Some(evaluator(g.gradient_degree, g.gradient_order)?)
                } else {
                    None
                };
                (Some(evaluator(g.degree, g.order)?), gradient)
            }
        };
        let gg_torque = g.gravity_gradient_torque.then(|| {
            if gradient_harmonics.is_some() {
                GradientSource::Truncated
            } else if harmonics.is_some() && g.gradient_degree > 0 {
                GradientSource::Field
            } else {
                GradientSource::Central
            }
        });
        let ephemeris = if sc.third_body.sun || sc.third_body.moon || sc.third_body.earth {
            let e = SunMoonSource::load(&sc.third_body, data).map_err(data_err)?;
            let (t0, t1) = if moon_is_central {
                (
                    time.tdb_series_j2000_s(0.0),
                    time.tdb_series_j2000_s(sc.run.duration_s),
                )
            } else {
                (time.tdb_j2000_s(0.0), time.tdb_j2000_s(sc.run.duration_s))
            };
            e.check_covers(t0, t1).map_err(data_err)?;
            Some(Arc::new(e))
        } else {
            None
        };
        let (gm_sun, gm_moon) = match (ephemeris.as_deref(), sc.third_body.gm) {
            (Some(SunMoonSource::Compact(e)), ThirdBodyGm::Ephemeris) => {
                (e.gm_sun_m3_s2(), e.gm_moon_m3_s2())
            }
            _ => (JEOD_GM_SUN_M3_S2, JEOD_GM_MOON_M3_S2),
        };
        let moon_central = if moon_is_central {
            let (t0, t1) = (
                time.tdb_series_j2000_s(0.0),
                time.tdb_series_j2000_s(sc.run.duration_s),
            );
            // A lunar PA kernel among the scenario's kernels is the orientation; without one,
            // the libration-angle file (kernels that carry only positions are common).
            let kernel_pa = match ephemeris.as_deref() {
                Some(SunMoonSource::Kernels(k)) => match k.moon_pa(t0) {
                    Ok(_) => {
                        k.moon_pa(t1).map_err(|e| data_err(e.to_string()))?;
                        true
                    }
                    Err(SpiceError::MissingBody { .. }) => false,
                    Err(e) => return Err(data_err(e.to_string())),
                },
                _ => false,
            };
            let orientation = if kernel_pa {
                MoonPa::Kernels
            } else {
                let path = data.file(&sc.moon.orientation);
                let o = MoonOrientation::load(&path).map_err(|e| data_err(e.to_string()))?;
                o.check_covers(t0, t1)
                    .map_err(|e| data_err(e.to_string()))?;
                MoonPa::Librations(Arc::new(o))
            };
            let w = Vec3::from(sc.moon.orientation_offset_rad);
            Some(MoonCentral {
                orientation,
                offset: (w != Vec3::zeros()).then(|| frame_rotation(&w)),
                earth: sc.third_body.earth,
                gm_earth: match (ephemeris.as_deref(), sc.third_body.gm) {
                    (Some(SunMoonSource::Compact(e)), ThirdBodyGm::Ephemeris) => e.gm_earth_m3_s2(),
                    _ => sc.earth.mu_m3_s2,
                },
            })
        } else {
            None
        };
        let atmosphere = match sc.atmosphere.model {
            AtmosphereModelKind::None => None,
            AtmosphereModelKind::Met => Some(Atmosphere::Met {
                f107: sc.atmosphere.f107,
                f107_avg: sc.atmosphere.f107_avg,
                ap: sc.atmosphere.ap,
            }),
            AtmosphereModelKind::Constant => Some(Atmosphere::Constant {
                density: sc.atmosphere.density_kg_m3,
            }),
        };
        let drag_cda_over_m = sc
            .drag
            .enabled
            .then(|| sc.drag.cd * sc.drag.area_m2 / sc.vehicle.mass_kg);
        let mut models = Models {
            // The central μ: the field's when harmonics are on (outputs and the central-field
            // torque use the same μ as the gravity).
            mu: harmonics.as_ref().map_or(mu, |h| h.gm()),
            mp,
            time,
            earth: EarthOrientation::new(time, mode),
            earth_in_derivative: harmonics.is_some(),
            continuous,
            ephemeris,
            sun: sc.third_body.sun,
            moon: sc.third_body.moon,
            gm_sun,
            gm_moon,
            atmosphere,
            drag_cda_over_m,
            gg_torque,
            moon_central,
            field_only: false,
        };
        models.field_only = models.only_the_field();
        let r = Vec3::from(sc.orbit.position_j2000_m);
        let vel = Vec3::from(sc.orbit.velocity_j2000_m_s);
        let (t_body, w) = initial_attitude_state(&sc);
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
        let mut sim = Self {
            h: sc.integrator.step_s,
            scenario: sc,
            models,
            scratch: Scratch {
                pn: PnCache::default(),
                harmonics,
                gradient_harmonics,
                time_memo: [TimeMemo::EMPTY; MEMO_SLOTS],
                memo_next: 0,
                met_day: MetDayMemo::default(),
                step_epoch: StepEpoch {
                    t_step: f64::NAN,
                    epoch: f64::NAN,
                },
            },
            state,
            t: 0.0,
            step_index: 0,
            adaptive,
            warnings: Vec::new(),
            warned: Vec::new(),
            inputs: ExternalInputs::default(),
            ctx: StepContext::default(),
            interrupt: None,
        };
        // Evaluate once at t = 0 so a model that cannot run here fails now, not mid-run.
        sim.step_context(0.0)?;
        Ok(sim)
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
        &self.models.mp
    }
    pub fn time_model(&self) -> &TimeModel {
        &self.models.time
    }
    pub fn step_size(&self) -> f64 {
        self.h
    }
    pub fn is_adaptive(&self) -> bool {
        self.adaptive.is_some()
    }

    /// A flag checked before every integration step: once it is set, advancing fails with
    /// [`SimError::Interrupted`] (the state stays that of the last completed step).
    pub fn set_interrupt(&mut self, flag: Arc<std::sync::atomic::AtomicBool>) {
        self.interrupt = Some(flag);
    }

    fn check_interrupt(&self) -> Result<(), SimError> {
        match &self.interrupt {
            Some(f) if f.load(std::sync::atomic::Ordering::Relaxed) => {
                Err(SimError::Interrupted { t: self.t })
            }
            _ => Ok(()),
        }
    }

    /// Warnings raised during the run (each once), e.g. an altitude outside a model's range.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Records a warning the first time its kind occurs (later occurrences are dropped, so a
    /// long excursion costs one message, not one per step).
    fn warn_once(&mut self, kind: WarningKind, w: String) {
        if !self.warned.contains(&kind) {
            self.warned.push(kind);
            self.warnings.push(w);
        }
    }

    /// Quantities held over a step starting at `t` from the current state: the scheduled loads
    /// (on at the first step at or after start, off from the first step at or after end) plus
    /// the external inputs, precession–nutation, and the step-start atmosphere.
    pub fn step_context(&mut self, t: f64) -> Result<StepContext, SimError> {
        self.prepare_step(t)?;
        Ok(self.ctx.clone())
    }

    /// [`Self::step_context`] into `self.ctx`, the warning recorded.
    fn prepare_step(&mut self, t: f64) -> Result<(), SimError> {
        let warning = self.context_with(t, true, false)?;
        if let Some(AirError::AboveModel {
            t,
            altitude_m,
            min_m,
            max_m,
        }) = warning
        {
            if !self.warned.contains(&WarningKind::AboveAtmosphere) {
                self.warn_once(
                    WarningKind::AboveAtmosphere,
                    format!(
                        "t = {t} s: altitude {altitude_m:.0} m above the atmosphere model's range ({min_m:.0}–{max_m:.0} m): density 0 used above it (reported once)"
                    ),
                );
            }
        }
        Ok(())
    }

    /// [`Self::step_context`] into `self.ctx`, with the warning returned rather than recorded
    /// (the memos are updated: they hold pure functions of time). `earth_from_memo`: take the
    /// Earth attitude at `t` from the derivative memo when it holds it (the previous step's
    /// last derivative call was at `t`).
    fn context_with(
        &mut self,
        t: f64,
        earth_from_memo: bool,
        for_output: bool,
    ) -> Result<Option<AirError>, SimError> {
        let ctx = &mut self.ctx;
        fill_loads_context(ctx, &self.scenario, &self.inputs, &self.state, t);
        let models = &self.models;
        let scratch = &mut self.scratch;
        // The memo survives across steps, so the nutation series runs once per 60 s; the
        // sidereal rotation is left to the derivative calls unless the step-start atmosphere
        // needs it.
        let epoch = scratch.pn_epoch(&models.earth, t);
        models.earth.refresh_pn_at_epoch(epoch, &mut scratch.pn);
        let mut warning = None;
        // Continuous scheduling re-evaluates the atmosphere at every derivative call; the
        // step-start evaluation still checks its range, so a violation is reported or fails here.
        if let Some(atm) = &models.atmosphere {
            let held_earth = if earth_from_memo {
                scratch.earth_at(t, epoch)
            } else {
                None
            };
            let earth = match held_earth {
                Some(e) => e,
                None => models.earth.evaluate_at_epoch(t, epoch, &mut scratch.pn),
            };
            // The held air is used by the step only through drag; without drag (cases 5A–5C)
            // only its range check is made here, and `outputs` evaluates the air of its rows
            // itself (`for_output`), from the same state with the same function: same values.
            let held = !models.continuous;
            let need_air = for_output || (held && models.drag_cda_over_m.is_some());
            let air = if need_air {
                air_state(
                    atm,
                    &models.time,
                    t,
                    &self.state.r_j2000_m,
                    &earth.t_j2000_to_fixed,
                    &mut scratch.met_day,
                )
            } else {
                air_range_check(atm, t, &self.state.r_j2000_m, &earth.t_j2000_to_fixed)
                    .map(|()| AirState::default())
            };
            let air = match air {
                Ok(a) => a,
                Err(e @ AirError::AboveModel { .. }) => {
                    let a = e.fallback();
                    warning = Some(e);
                    a
                }
                Err(AirError::Fatal(m)) => {
                    return Err(SimError::Data {
                        scenario: self.scenario.name.clone(),
                        message: m,
                    })
                }
            };
            if held && need_air {
                ctx.air = Some(air);
            }
        }
        Ok(warning)
    }

    fn derivative(
        models: &Models,
        scratch: &mut Scratch,
        t: f64,
        y: &StateVec,
        ctx: &StepContext,
    ) -> StateVec {
        let st = BodyState::from_vec(y);
        let ev = models.evaluate(t, &st, ctx, scratch, false);
        state_derivative(&st, &models.mp, &ev.loads)
    }

    /// Advances one integration step (RK4: exactly h; adaptive: one accepted step, not past
    /// `t_limit`).
    fn step_once(&mut self, t_limit: f64) -> Result<(), SimError> {
        if self.adaptive.is_some() {
            return self.integrate_step(StepKind::Adaptive { t_limit });
        }
        let t1 = (self.step_index + 1) as f64 * self.h;
        self.integrate_step(StepKind::Rk4 { dt: self.h })?;
        self.step_index += 1;
        self.t = t1;
        Ok(())
    }

    /// One integration step from the current state with the quantities held at its start,
    /// followed by the quaternion renormalisation and the finiteness check; sets `self.t` to
    /// the step's end (RK4 callers may snap it to the grid afterwards).
    fn integrate_step(&mut self, kind: StepKind) -> Result<(), SimError> {
        let t0 = self.t;
        self.prepare_step(t0)?;
        let y = self.state.to_vec();
        let models = &self.models;
        if let StepKind::Rk4 { dt } = kind {
            // The stage times as `rk4_step` forms them.
            models.prefill(&mut self.scratch, self.ctx.t_step, [t0 + 0.5 * dt, t0 + dt]);
        }
        let scratch = &mut self.scratch;
        let ctx = &self.ctx;
        let mut f = |t: f64, y: &StateVec| Self::derivative(models, scratch, t, y, ctx);
        let (t1, mut y1) = match (kind, self.adaptive.take()) {
            (StepKind::Adaptive { t_limit }, Some((mut bs, h_try))) => {
                let stepped = bs.step(&mut f, t0, &y, h_try, t_limit);
                let (t1, y1, h_next) = match stepped {
                    Ok(x) => x,
                    Err(reason) => {
                        self.adaptive = Some((bs, h_try));
                        return Err(SimError::BadTarget {
                            target: t_limit,
                            reason,
                        });
                    }
                };
                self.adaptive = Some((bs, h_next));
                (
                    if (t_limit - t1).abs() < 1e-9 {
                        t_limit
                    } else {
                        t1
                    },
                    y1,
                )
            }
            (StepKind::Rk4 { dt }, None) if models.field_only => {
                // The derivative by `Models::field_only_loads` (in place of the general `f`).
                let mut field_only = |t: f64, y: &StateVec| {
                    let st = BodyState::from_vec(y);
                    let loads = models
                        .field_only_loads(t, &st, ctx, scratch)
                        .unwrap_or_else(|| models.evaluate(t, &st, ctx, scratch, false).loads);
                    state_derivative(&st, &models.mp, &loads)
                };
                (t0 + dt, rk4_step(&mut field_only, t0, &y, dt))
            }
            (StepKind::Rk4 { dt }, None) => (t0 + dt, rk4_step(&mut f, t0, &y, dt)),
            (_, a) => {
                self.adaptive = a;
                unreachable!("step kind matches the integrator by construction")
            }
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

    /// Integrates to `target` (RK4: must lie on the step grid), in at most
    /// [`MAX_STEPS_PER_RUN`](crate::limits::MAX_STEPS_PER_RUN) steps.
    pub fn advance_to(&mut self, target: f64) -> Result<(), SimError> {
        self.advance_to_within(target, crate::limits::MAX_STEPS_PER_RUN)
    }

    /// [`Self::advance_to`] in at most `max_steps` integration steps: RK4 checks the count
    /// before the first step; an adaptive integration stops with [`SimError::StepLimit`] when
    /// it has taken that many (a step size collapsing towards zero cannot run forever).
    pub fn advance_to_within(&mut self, target: f64, max_steps: u64) -> Result<(), SimError> {
        if !target.is_finite() || target < self.t - 1e-12 {
            return Err(SimError::BadTarget {
                target,
                reason: format!("current time is {} s", self.t),
            });
        }
        let limit = |t| SimError::StepLimit {
            target,
            limit: max_steps,
            t,
        };
        if self.adaptive.is_some() {
            let mut taken = 0u64;
            while self.t < target - 1e-9 {
                if taken >= max_steps {
                    return Err(limit(self.t));
                }
                self.check_interrupt()?;
                let lim = self.next_breakpoint(self.t, target);
                self.step_once(lim)?;
                taken += 1;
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
            if n_round - self.step_index as f64 > max_steps as f64 {
                return Err(limit(self.t));
            }
            while self.step_index < n_round as u64 {
                self.check_interrupt()?;
                self.step_once(target)?;
            }
        }
        Ok(())
    }

    /// RK4 only: one integration step from the current time to `target`, of any length in
    /// (0, h] — a full step or a partial one, e.g. the last step landing on a communication
    /// point that is not on the h grid. It evaluates exactly as [`Self::advance_to`]'s steps
    /// do (held quantities at the step start, quaternion renormalised). Afterwards the time is
    /// `target`, snapped to the grid time `k·h` when within 1e-9·h of it (then `advance_to`
    /// continues on the grid); off the grid only this method may advance the simulation.
    pub fn advance_partial_to(&mut self, target: f64) -> Result<(), SimError> {
        let (t0, h) = (self.t, self.h);
        let dt = target - t0;
        if self.adaptive.is_some() || !(dt > 0.0 && dt <= h * (1.0 + 1e-12)) {
            return Err(SimError::BadTarget {
                target,
                reason: format!(
                    "a partial RK4 step must end within (0, {h}] s after the current time {t0} s"
                ),
            });
        }
        self.integrate_step(StepKind::Rk4 { dt })?;
        let k = (target / h).round();
        if (target - k * h).abs() <= 1e-9 * h {
            self.step_index = k as u64;
            self.t = k * h;
        } else {
            self.step_index = (target / h).floor() as u64;
            self.t = target;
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
        // A snapshot is only ever one this simulation could have reached: finite values, a
        // unit quaternion, a position the scenario would accept, and RK4 time and step index
        // on the same grid (a step index behind `t` made doStep return without advancing).
        if !(snap.state.iter().chain(&snap.inputs).all(|x| x.is_finite())
            && snap.t.is_finite()
            && snap.t >= 0.0)
        {
            return Err(bad("snapshot has a non-finite or negative value"));
        }
        let st = BodyState::from_vec(&StateVec::from_column_slice(&snap.state));
        let r = st.r_j2000_m.norm();
        let (r_min, body) = if self.models.moon_central.is_some() {
            (crate::sim::scenario::MIN_RADIUS_MOON_M, "the Moon")
        } else {
            (crate::sim::scenario::MIN_RADIUS_M, "the Earth")
        };
        if r < r_min {
            return Err(bad(&format!(
                "snapshot position |r| = {r} m is inside {body} (< {r_min} m)"
            )));
        }
        let qn = st.q_j2000_to_body.norm();
        if (qn - 1.0).abs() > 1e-9 {
            return Err(bad(&format!("snapshot quaternion has norm {qn}, not 1")));
        }
        match snap.h_next {
            None => {
                let k = snap.step_index as f64;
                let on_grid = snap.t == k * self.h;
                let inside = snap.t > k * self.h && snap.t < (k + 1.0) * self.h;
                if !(on_grid || inside) {
                    return Err(bad(&format!(
                        "snapshot step index {} does not match its time {} s at the step {} s",
                        snap.step_index, snap.t, self.h
                    )));
                }
            }
            Some(h) => {
                let max = self.scenario.run.output_interval_s;
                if snap.step_index != 0 || !(h > 0.0 && h <= max.max(10.0)) {
                    return Err(bad(&format!(
                        "snapshot of an adaptive run has step index {} and next step {h} s (need 0 and (0, {}] s)",
                        snap.step_index,
                        max.max(10.0)
                    )));
                }
            }
        }
        self.state = st;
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

    /// The output quantities at the current state (the models evaluated as at the start of a
    /// step from it, so the accelerations are the derivative at this state). It uses the run's
    /// own memos and work buffers: what it leaves in them is what the next step would compute
    /// itself (the memos hold pure functions of time), so the run does not change.
    pub fn outputs(&mut self) -> Outputs {
        if self.context_with(self.t, false, true).is_err() {
            fill_loads_context(
                &mut self.ctx,
                &self.scenario,
                &self.inputs,
                &self.state,
                self.t,
            );
        }
        let st = &self.state;
        let ev = self
            .models
            .evaluate(self.t, st, &self.ctx, &mut self.scratch, true);
        let r = st.r_j2000_m;
        let v = st.v_j2000_m_s;
        let t_body = st.t_j2000_to_body();
        let seq = self.scenario.output_sequence();
        let e_lvlh = transform_to_euler(seq, &(t_body * t_j2000_to_lvlh(&r, &v).transpose()));
        let e_ei = transform_to_euler(seq, &t_body);
        let a = ev.loads.grav_accel_j2000 + ev.loads.nongrav_accel_j2000;
        let q = st.q_j2000_to_body;
        let t_fixed = ev.t_j2000_to_fixed.unwrap_or_else(Mat3::identity);
        let r_fixed = t_fixed * r;
        let moon_central = self.models.moon_central.is_some();
        let geo = if moon_central {
            // Selenocentric spherical latitude, longitude (PA frame) and height above the mean
            // radius: the Moon has no reference ellipsoid here.
            Geodetic {
                lat_rad: (r_fixed.z / r_fixed.norm()).asin(),
                lon_rad: r_fixed.y.atan2(r_fixed.x),
                alt_m: r_fixed.norm() - MOON_MEAN_RADIUS_M,
            }
        } else {
            fixed_to_geodetic(&r_fixed)
        };
        let air = ev.air.unwrap_or_default();
        let time = &self.models.time;
        let t_tdb = if moon_central {
            time.tdb_series_j2000_s(self.t)
        } else {
            time.tdb_j2000_s(self.t)
        };
        // The lunar files publish W ≥ 0 (q and −q are the same attitude).
        let sign = if q.s < 0.0 { -1.0 } else { 1.0 };
        Outputs {
            time_s: self.t,
            r_j2000_m: r.into(),
            v_j2000_m_s: v.into(),
            accel_j2000_m_s2: a.into(),
            grav_j2000_m_s2: ev.loads.grav_accel_j2000.into(),
            r_fixed_m: r_fixed.into(),
            semi_major_axis_m: semi_major_axis(&r, &v, self.models.mu),
            gast_rad: ev.gast_rad,
            latitude_rad: geo.lat_rad,
            longitude_rad: geo.lon_rad,
            altitude_m: geo.alt_m,
            density_kg_m3: air.density_kg_m3,
            temperature_k: air.temperature_k,
            euler_lvlh_rad: [e_lvlh.roll, e_lvlh.pitch, e_lvlh.yaw],
            euler_j2000_rad: [e_ei.roll, e_ei.pitch, e_ei.yaw],
            w_body_rad_s: st.w_body_rad_s.into(),
            q_j2000_to_body: [q.s, q.v.x, q.v.y, q.v.z],
            t_utc_j2000_s: time.utc_j2000_s(self.t),
            t_tt_j2000_s: time.tt_j2000_s(self.t),
            t_tdb_j2000_s: t_tdb,
            q_inertial_to_body_w_nonneg: [q.s, q.v.x, q.v.y, q.v.z].map(|c| sign * c),
            w_body_deg_s: st.w_body_rad_s.map(f64::to_degrees).into(),
        }
    }

    /// Runs the whole scenario, returning one row per output interval (t = 0 and the final time
    /// included). `progress` receives the simulation time after each row.
    pub fn run(&mut self, mut progress: impl FnMut(f64)) -> Result<Vec<Outputs>, SimError> {
        let mut rows = Vec::new();
        self.run_streaming(|o| {
            rows.push(*o);
            progress(o.time_s);
            Ok::<(), SimError>(())
        })?;
        Ok(rows)
    }

    /// Runs the whole scenario, handing each output row to `sink` as soon as it exists (rows
    /// are not kept): t = 0, every output interval, and the final time when off that grid.
    /// A sink error stops the run and is returned.
    pub fn run_streaming<E: From<SimError>>(
        &mut self,
        mut sink: impl FnMut(&Outputs) -> Result<(), E>,
    ) -> Result<(), E> {
        let dt = self.scenario.run.output_interval_s;
        let dur = self.scenario.run.duration_s;
        // Bounded by the scenario's row limit (validated).
        let n = (dur / dt + 1e-9).floor() as u64;
        sink(&self.outputs())?;
        for k in 1..=n {
            self.advance_to(k as f64 * dt)?;
            sink(&self.outputs())?;
        }
        if dur - n as f64 * dt > 1e-9 {
            self.advance_to(dur)?;
            sink(&self.outputs())?;
        }
        Ok(())
    }
}

/// `ctx` := the scheduled loads of a step starting at `t` (on at the first step at or after
/// start, off from the first step at or after end) plus the external inputs, no air.
fn fill_loads_context(
    ctx: &mut StepContext,
    scenario: &Scenario,
    inputs: &ExternalInputs,
    state: &BodyState,
    t: f64,
) {
    *ctx = StepContext {
        t_step: t,
        force_body_n: inputs.force_body_n,
        torque_body_nm: inputs.torque_body_nm,
        force_j2000_n: inputs.force_j2000_n,
        air: None,
    };
    for l in &scenario.loads {
        if l.active_at(t) {
            let v = Vec3::from(l.value);
            match (l.kind, l.frame) {
                (LoadKind::Force, LoadFrame::Body | LoadFrame::Structural) => ctx.force_body_n += v,
                (LoadKind::Force, LoadFrame::J2000) => ctx.force_j2000_n += v,
                (LoadKind::Torque, LoadFrame::Body | LoadFrame::Structural) => {
                    ctx.torque_body_nm += v
                }
                (LoadKind::Torque, LoadFrame::J2000) => {
                    ctx.torque_body_nm += state.t_j2000_to_body() * v;
                }
            }
        }
    }
}

enum AirError {
    /// Above the model's range: no air there (reported once per run).
    AboveModel {
        t: f64,
        altitude_m: f64,
        min_m: f64,
        max_m: f64,
    },
    Fatal(String),
}

impl AirError {
    /// The air used where the model cannot be evaluated: none above its range; NaN below it
    /// (only reached inside a continuous-scheduling step, whose start was checked: the state
    /// turns non-finite and the step fails rather than fly on without drag).
    fn fallback(&self) -> AirState {
        match self {
            AirError::AboveModel { .. } => AirState::default(),
            AirError::Fatal(_) => AirState {
                density_kg_m3: f64::NAN,
                ..AirState::default()
            },
        }
    }
}

/// Atmosphere at a J2000 position: density and temperature from the model at the geodetic
/// point, and the co-rotating wind ω × r with ω along J2000 Z (as the reference's wind model).
fn air_state(
    atm: &Atmosphere,
    time: &TimeModel,
    t: f64,
    r_j2000: &Vec3,
    t_j2000_to_fixed: &Mat3,
    met_day: &mut MetDayMemo,
) -> Result<AirState, AirError> {
    // The constant density ignores the place: no geodetic point for it (latitude, longitude
    // and height 0 are passed). MET takes the point as sines and cosines: no arctangent
    // precedes it.
    let g = if atm.depends_on_position() {
        fixed_to_geodetic_trig(&(t_j2000_to_fixed * r_j2000))
    } else {
        GeodeticTrig {
            sin_lat: 0.0,
            cos_lat: 1.0,
            sin_lon: 0.0,
            cos_lon: 1.0,
            alt_m: 0.0,
        }
    };
    let wind = reference_wind_j2000(r_j2000);
    let utc = time.utc_j2000_s(t);
    match atm.evaluate_trig(met_day, utc, &g) {
        Ok(a) => Ok(AirState {
            density_kg_m3: a.density,
            temperature_k: a.temperature.unwrap_or(0.0),
            wind_j2000_m_s: wind,
        }),
        Err(e) => Err(air_error(t, e)),
    }
}

/// [`air_state`]'s range check alone (the geodetic altitude against the model's range, the
/// same error as [`air_state`] for the same state), for a step that does not use the air.
fn air_range_check(
    atm: &Atmosphere,
    t: f64,
    r_j2000: &Vec3,
    t_j2000_to_fixed: &Mat3,
) -> Result<(), AirError> {
    if !atm.depends_on_position() {
        return Ok(());
    }
    atm.check_altitude(altitude_m(&(t_j2000_to_fixed * r_j2000)))
        .map_err(|e| air_error(t, e))
}

fn air_error(t: f64, e: AtmosphereError) -> AirError {
    match e {
        AtmosphereError::AltitudeOutOfRange {
            altitude_m,
            min_m,
            max_m,
        } if altitude_m > max_m => AirError::AboveModel {
            t,
            altitude_m,
            min_m,
            max_m,
        },
        e => AirError::Fatal(format!("atmosphere at t = {t} s: {e}")),
    }
}

impl Models {
    /// Whether an evaluation needs the Earth's attitude.
    #[inline]
    fn need_earth(&self, for_output: bool) -> bool {
        self.earth_in_derivative || for_output || (self.continuous && self.atmosphere.is_some())
    }

    /// The memo slot holding the time-only quantities at `t`, filled if absent (the search
    /// inlined into every derivative call, the fill not: two per step).
    #[inline(always)]
    fn memo_slot(&self, scratch: &mut Scratch, t: f64, pn_epoch: f64, need_earth: bool) -> usize {
        // The memo entry is used and filled in place (it is ~300 bytes).
        if let Some(i) = scratch.held(t, pn_epoch, need_earth) {
            return i;
        }
        let i = scratch.take_slot();
        if need_earth || self.ephemeris.is_some() {
            self.memo_fill(scratch, i, t, pn_epoch, need_earth);
        } else {
            // Nothing but the time to hold (point-mass runs): no call, and only the fields
            // written (a whole-entry write is ~300 bytes).
            let m = &mut scratch.time_memo[i];
            (m.t, m.pn_epoch, m.earth, m.sun_moon, m.moon) = (t, pn_epoch, None, None, None);
        }
        i
    }

    /// Fills memo slot `i` for `t`.
    #[inline(never)]
    fn memo_fill(&self, scratch: &mut Scratch, i: usize, t: f64, pn_epoch: f64, need_earth: bool) {
        let m = &mut scratch.time_memo[i];
        m.t = t;
        m.pn_epoch = pn_epoch;
        m.earth = if need_earth {
            Some(self.earth.evaluate_at_epoch(t, pn_epoch, &mut scratch.pn))
        } else {
            None
        };
        // NaN (→ a non-finite-state error) if the run leaves the ephemeris window.
        m.sun_moon = self.ephemeris.as_ref().map(|eph| {
            let (sun, moon) = eph
                .positions_j2000(self.time.tdb_j2000_s(t))
                .unwrap_or((Vec3::repeat(f64::NAN), Vec3::repeat(f64::NAN)));
            (BodyPosition::new(sun), BodyPosition::new(moon))
        });
        m.moon = None;
    }

    /// Fills the memo for an RK4 step's two new derivative times before its first stage. They
    /// depend on time only, so their work (sidereal angle, sines, ephemeris) can run alongside
    /// the first stage's state-dependent chains instead of between stages; the values are those
    /// the stages would compute, so no bit changes.
    fn prefill(&self, scratch: &mut Scratch, t_step: f64, times: [f64; 2]) {
        let need_earth = self.need_earth(false);
        // Nothing to compute ahead without the Earth's attitude or the ephemeris (and the
        // Moon-centred memo is filled by its own evaluation).
        if self.moon_central.is_some() || !(need_earth || self.ephemeris.is_some()) {
            return;
        }
        let pn_epoch = scratch.pn_epoch(&self.earth, t_step);
        for t in times {
            self.memo_slot(scratch, t, pn_epoch, need_earth);
        }
    }

    /// Whether the Earth's field is the only model besides the applied loads (what
    /// [`Self::field_only`] records), read from the models themselves. Every field is named, so
    /// a model added to `Models` does not compile until it is classified here.
    fn only_the_field(&self) -> bool {
        let Models {
            mu: _,
            mp: _,
            time: _,
            earth: _,
            earth_in_derivative,
            continuous: _,
            ephemeris: _,
            sun,
            moon,
            gm_sun: _,
            gm_moon: _,
            atmosphere,
            drag_cda_over_m,
            gg_torque,
            moon_central,
            field_only: _,
        } = self;
        *earth_in_derivative
            && !(*sun || *moon)
            && atmosphere.is_none()
            && drag_cda_over_m.is_none()
            && gg_torque.is_none()
            && moon_central.is_none()
    }

    /// The applied forces' acceleration (J2000, m/s²), and the J2000-to-body matrix when a
    /// body-axes force or a torque model needs it.
    #[inline(always)]
    fn applied_accel(&self, state: &BodyState, ctx: &StepContext) -> (Option<Mat3>, Vec3) {
        // The body-to-J2000 rotation only where a body-axes force or a torque model needs it:
        // a zero body force rotates to zero, and adding that zero to the J2000 force leaves it
        // unchanged, so skipping the rotation gives the same bits.
        let t_body = (self.gg_torque.is_some() || ctx.force_body_n != Vec3::zeros())
            .then(|| state.t_j2000_to_body());
        let force_j2000 = match &t_body {
            Some(tb) if ctx.force_body_n != Vec3::zeros() => {
                tb.transpose() * ctx.force_body_n + ctx.force_j2000_n
            }
            _ => ctx.force_j2000_n,
        };
        // Zero force (the orbital cases without applied loads): ±0/m is the same ±0, without
        // three divisions per derivative call.
        let nongrav = if force_j2000 == Vec3::zeros() {
            force_j2000
        } else {
            force_j2000 / self.mp.mass_kg
        };
        (t_body, nongrav)
    }

    /// [`Self::evaluate`]'s loads for a derivative call when the field is the only model
    /// besides the applied loads (`field_only`): the same operations in the same order (so
    /// the same bits), without the general path's branches over absent models and its
    /// evaluation record (~5 % of 3B's instructions). `None` (the caller takes the general
    /// path) if the memo has no Earth attitude or there is no field.
    #[inline(always)]
    fn field_only_loads(
        &self,
        t: f64,
        state: &BodyState,
        ctx: &StepContext,
        scratch: &mut Scratch,
    ) -> Option<Loads> {
        let pn_epoch = scratch.pn_epoch(&self.earth, ctx.t_step);
        let slot = self.memo_slot(scratch, t, pn_epoch, true);
        let (Some(e), Some(sh)) = (&scratch.time_memo[slot].earth, &mut scratch.harmonics) else {
            return None;
        };
        let tf = &e.t_j2000_to_fixed;
        let grav = tf.transpose() * sh.acceleration(&(tf * state.r_j2000_m));
        let (_, nongrav) = self.applied_accel(state, ctx);
        Some(Loads {
            grav_accel_j2000: grav,
            nongrav_accel_j2000: nongrav,
            torque_body: ctx.torque_body_nm,
        })
    }

    /// All models at (t, state) with the step's held quantities. `for_output` also fills the
    /// Earth orientation and atmosphere of the evaluation when the derivative would not need
    /// them.
    fn evaluate(
        &self,
        t: f64,
        state: &BodyState,
        ctx: &StepContext,
        scratch: &mut Scratch,
        for_output: bool,
    ) -> Evaluation {
        if let Some(mc) = &self.moon_central {
            return self.evaluate_moon(mc, t, state, ctx, scratch);
        }
        let r = &state.r_j2000_m;
        let need_earth = self.need_earth(for_output);
        // Precession–nutation epoch of this call: the memo is valid across steps within it.
        let pn_epoch = scratch.pn_epoch(&self.earth, ctx.t_step);
        let slot = self.memo_slot(scratch, t, pn_epoch, need_earth);
        let memo = &scratch.time_memo[slot];
        let earth = if need_earth {
            memo.earth.as_ref()
        } else {
            None
        };
        // The third bodies first: they do not wait on the field's long dependency chains, so
        // they run in its shadow (and are added after it, in the same order as always).
        // TT stands in for TDB (see the ephemeris module for the size of that approximation).
        let third = memo.sun_moon.as_ref().map(|(sun_m, moon_m)| {
            if self.sun && self.moon {
                let (s, m) = third_body_accel_pair_at(r, sun_m, self.gm_sun, moon_m, self.gm_moon);
                (Some(s), Some(m))
            } else {
                (
                    self.sun.then(|| third_body_accel_at(r, sun_m, self.gm_sun)),
                    self.moon
                        .then(|| third_body_accel_at(r, moon_m, self.gm_moon)),
                )
            }
        });
        let mut gradient_fixed = None;
        let mut grav = match (&mut scratch.harmonics, &earth) {
            (Some(sh), Some(e)) => {
                let tf = &e.t_j2000_to_fixed;
                let rf = tf * r;
                let a = match (self.gg_torque, &mut scratch.gradient_harmonics) {
                    (Some(GradientSource::Field), _) => {
                        let g = sh.evaluate_with_gradient(&rf);
                        gradient_fixed = g.gradient;
                        g.acceleration
                    }
                    (Some(GradientSource::Truncated), Some(shg)) => {
                        gradient_fixed = shg.evaluate_with_gradient(&rf).gradient;
                        sh.acceleration(&rf)
                    }
                    _ => sh.acceleration(&rf),
                };
                tf.transpose() * a
            }
            _ => point_mass_gravity(r, self.mu),
        };
        if let Some((sun_a, moon_a)) = third {
            if let Some(a) = sun_a {
                grav += a;
            }
            if let Some(a) = moon_a {
                grav += a;
            }
        }
        let (t_body, mut nongrav) = self.applied_accel(state, ctx);
        let air = match (&self.atmosphere, self.continuous, earth) {
            (Some(atm), true, Some(e)) => Some(
                air_state(
                    atm,
                    &self.time,
                    t,
                    r,
                    &e.t_j2000_to_fixed,
                    &mut scratch.met_day,
                )
                .unwrap_or_else(|err| err.fallback()),
            ),
            (Some(_), false, _) => ctx.air,
            _ => None,
        };
        if let (Some(a), Some(k)) = (&air, self.drag_cda_over_m) {
            // Held density and wind of the step, current velocity (reference scheduling).
            let v_rel = state.v_j2000_m_s - a.wind_j2000_m_s;
            // Cd·A/m is folded into `k`.
            nongrav += drag_acceleration_folded(a.density_kg_m3, &v_rel, k);
        }
        let mut torque = ctx.torque_body_nm;
        if let Some(t_body) = t_body.filter(|_| self.gg_torque.is_some()) {
            // The central-field tensor has the closed form of the spherical torque.
            torque += match (gradient_fixed, earth) {
                (Some(g), Some(e)) => {
                    let tb_f = t_body * e.t_j2000_to_fixed.transpose();
                    crate::environment::gravity_torque::tensor_torque(
                        &(tb_f * g * tb_f.transpose()),
                        &self.mp.inertia_kg_m2,
                    )
                }
                _ => crate::environment::gravity_torque::spherical_earth_torque(
                    &(t_body * r),
                    self.mu,
                    &self.mp.inertia_kg_m2,
                ),
            };
        }
        let loads = Loads {
            grav_accel_j2000: grav,
            nongrav_accel_j2000: nongrav,
            torque_body: torque,
        };
        // What only the outputs read is left out of the derivative's evaluations.
        match (for_output, earth) {
            (true, Some(e)) => Evaluation {
                loads,
                t_j2000_to_fixed: Some(e.t_j2000_to_fixed),
                gast_rad: e.gast_rad,
                air,
            },
            (true, None) => Evaluation {
                loads,
                air,
                ..Default::default()
            },
            (false, _) => Evaluation {
                loads,
                ..Default::default()
            },
        }
    }
}

impl Models {
    /// The Moon-centred evaluation: the field in the principal-axis frame of the libration
    /// angles, Sun and Earth third bodies (with the indirect term, Battin's form) at TDB from
    /// the periodic series, applied loads. Every model at every derivative call (no held
    /// quantities: the Moon's models are pure functions of time and state).
    fn evaluate_moon(
        &self,
        mc: &MoonCentral,
        t: f64,
        state: &BodyState,
        ctx: &StepContext,
        scratch: &mut Scratch,
    ) -> Evaluation {
        let r = &state.r_j2000_m;
        let memo = scratch
            .time_memo
            .iter()
            .find(|m| m.t == t && m.moon.is_some())
            .and_then(|m| m.moon);
        let (t_mi_to_pa, sun_m, earth_m) = match memo {
            Some(m) => m,
            None => {
                let tdb = self.time.tdb_series_j2000_s(t);
                // NaN (→ a non-finite-state error) outside the data windows.
                let nan = Vec3::repeat(f64::NAN);
                let pa = match (&mc.orientation, self.ephemeris.as_deref()) {
                    (MoonPa::Librations(o), _) => o.t_mi_to_pa(tdb).ok(),
                    (MoonPa::Kernels, Some(SunMoonSource::Kernels(k))) => {
                        k.moon_pa(tdb).ok().map(|o| o.m_j2000_to_body)
                    }
                    (MoonPa::Kernels, _) => None,
                };
                let mut m = pa.unwrap_or_else(|| Mat3::repeat(f64::NAN));
                if let Some(off) = &mc.offset {
                    m = off * m;
                }
                let (sun, earth) = match &self.ephemeris {
                    Some(eph) => eph
                        .selenocentric_sun_earth_positions_j2000(tdb)
                        .unwrap_or((nan, nan)),
                    None => (nan, nan),
                };
                let v = (m, sun, earth);
                let i = scratch.take_slot();
                scratch.time_memo[i] = TimeMemo {
                    moon: Some(v),
                    t,
                    ..TimeMemo::EMPTY
                };
                v
            }
        };
        let mut ev = Evaluation {
            t_j2000_to_fixed: Some(t_mi_to_pa),
            ..Default::default()
        };
        let mut gradient_pa = None;
        let mut grav = match &mut scratch.harmonics {
            Some(sh) => {
                let rp = t_mi_to_pa * r;
                let a = match (self.gg_torque, &mut scratch.gradient_harmonics) {
                    (Some(GradientSource::Field), _) => {
                        let g = sh.evaluate_with_gradient(&rp);
                        gradient_pa = g.gradient;
                        g.acceleration
                    }
                    (Some(GradientSource::Truncated), Some(shg)) => {
                        gradient_pa = shg.evaluate_with_gradient(&rp).gradient;
                        sh.acceleration(&rp)
                    }
                    _ => sh.acceleration(&rp),
                };
                t_mi_to_pa.transpose() * a
            }
            None => point_mass_gravity(r, self.mu),
        };
        if self.sun {
            grav += third_body_accel(r, &sun_m, self.gm_sun);
        }
        if mc.earth {
            grav += third_body_accel(r, &earth_m, mc.gm_earth);
        }
        let t_body = state.t_j2000_to_body();
        let force_mi = t_body.transpose() * ctx.force_body_n + ctx.force_j2000_n;
        let mut torque = ctx.torque_body_nm;
        if self.gg_torque.is_some() {
            torque += match gradient_pa {
                Some(g) => {
                    let tb_p = t_body * t_mi_to_pa.transpose();
                    crate::environment::gravity_torque::tensor_torque(
                        &(tb_p * g * tb_p.transpose()),
                        &self.mp.inertia_kg_m2,
                    )
                }
                None => crate::environment::gravity_torque::spherical_earth_torque(
                    &(t_body * r),
                    self.mu,
                    &self.mp.inertia_kg_m2,
                ),
            };
        }
        ev.loads = Loads {
            grav_accel_j2000: grav,
            nongrav_accel_j2000: force_mi / self.mp.mass_kg,
            torque_body: torque,
        };
        ev
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn altitude_above_the_atmosphere_model_is_reported_once() {
        // 6B's vehicle and atmosphere on an orbit reaching ~3 000 km, above MET's 2 500 km;
        // and 5B's (MET without drag: the steps check the range without evaluating the air).
        for id in ["6B", "5B"] {
            let mut sc = crate::sim::scenario::case(id).unwrap();
            sc.orbit.position_j2000_m = crate::sim::scenario::case("6B")
                .unwrap()
                .orbit
                .position_j2000_m;
            sc.orbit.velocity_j2000_m_s = [140.0, -8_100.0, 1_570.0];
            sc.run.duration_s = 3_600.0;
            let mut sim = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap();
            let rows = sim.run(|_| {}).unwrap();
            let high = rows.iter().filter(|o| o.altitude_m > 2.5e6).count();
            assert!(high > 0, "{id}: orbit never leaves the model range");
            assert_eq!(sim.warnings().len(), 1, "{id}: {:?}", sim.warnings());
            assert!(sim.warnings()[0].contains("above the atmosphere model's range"));
            assert!(rows
                .iter()
                .filter(|o| o.altitude_m > 2.5e6)
                .all(|o| o.density_kg_m3 == 0.0));
            assert!(rows
                .iter()
                .filter(|o| o.altitude_m < 2.4e6)
                .all(|o| o.density_kg_m3 > 0.0));
        }
    }

    #[test]
    fn below_the_atmosphere_model_is_an_error_in_both_schedulings() {
        // 80 km altitude, under MET's 90 km floor: never flown without drag.
        // With drag (6B) and without (5B: the range check alone).
        for (id, scheduling) in [
            ("6B", Scheduling::Reference),
            ("6B", Scheduling::Continuous),
            ("5B", Scheduling::Reference),
            ("5B", Scheduling::Continuous),
        ] {
            let mut sc = crate::sim::scenario::case(id).unwrap();
            sc.earth.scheduling = scheduling;
            sc.orbit.position_j2000_m = [6_458_137.0, 0.0, 0.0];
            sc.orbit.velocity_j2000_m_s = [0.0, 7_850.0, 0.0];
            let err = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap_err();
            assert!(
                err.to_string().contains("atmosphere at t = 0 s: altitude"),
                "{id} {scheduling:?}: {err}"
            );
        }
    }

    #[test]
    fn work_per_call_is_bounded_and_a_run_can_be_interrupted() {
        let mut sc = crate::sim::scenario::case("2").unwrap();
        let data = DataDir::default_for_cli();
        let mut sim = Simulation::new(&sc, &data).unwrap();
        let e = sim.advance_to_within(60.0, 100).unwrap_err();
        assert!(matches!(e, SimError::StepLimit { limit: 100, .. }), "{e}");
        assert_eq!(sim.time_s(), 0.0, "refused before the first step");
        sc.integrator.kind = IntegratorKind::BulirschStoer;
        let mut bs = Simulation::new(&sc, &data).unwrap();
        let e = bs.advance_to_within(28_800.0, 3).unwrap_err();
        assert!(
            e.to_string().contains("more than 3 integration steps"),
            "{e}"
        );
        let flag = Arc::new(std::sync::atomic::AtomicBool::new(false));
        sim.set_interrupt(Arc::clone(&flag));
        sim.advance_to(1.0).unwrap();
        flag.store(true, std::sync::atomic::Ordering::Relaxed);
        let e = sim.advance_to(2.0).unwrap_err();
        assert!(matches!(e, SimError::Interrupted { t } if t == 1.0), "{e}");
    }

    #[test]
    fn unavailable_model_is_named() {
        let mut sc = crate::sim::scenario::case("2").unwrap();
        sc.earth.polar_motion = true;
        let err = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap_err();
        assert!(err.to_string().contains("model 'polar motion"), "{err}");
    }

    #[test]
    fn missing_data_file_names_the_file() {
        let sc = crate::sim::scenario::case("3B").unwrap();
        let err = Simulation::new(&sc, &DataDir(PathBuf::from("/nonexistent"))).unwrap_err();
        assert!(
            err.to_string().contains("/nonexistent/earth_GGM05C.gfc"),
            "{err}"
        );
    }

    /// The field is evaluated with its own μ (the reference's rule) unless `gravity.gm =
    /// "earth"` picks the scenario's; the radius is always the field's. The Earth μ of the
    /// outputs and the central torque is the same μ.
    #[test]
    fn field_gm_selects_the_mu_of_the_harmonics() {
        let data = DataDir::default_for_cli();
        let mu_of = |field: &str, gm: FieldGm| {
            let mut sc = crate::sim::scenario::case("3B").unwrap();
            sc.gravity.field = field.into();
            sc.gravity.gm = gm;
            let sim = Simulation::new(&sc, &data).unwrap();
            let h = sim.scratch.harmonics.as_ref().unwrap();
            assert_eq!(sim.models.mu, h.gm());
            (h.gm(), h.radius())
        };
        let earth = crate::environment::gravity::REFERENCE_GM_M3_S2;
        assert_eq!(
            mu_of("earth_GEMT1.gfc", FieldGm::Field),
            (3.98600436e14, 6378137.0)
        );
        assert_eq!(mu_of("earth_GEMT1.gfc", FieldGm::Earth), (earth, 6378137.0));
        assert_eq!(
            mu_of("earth_GGM05C.gfc", FieldGm::Field),
            (earth, 6378136.3)
        );
        // Point mass: the scenario's μ.
        let sim = Simulation::new(&crate::sim::scenario::case("2").unwrap(), &data).unwrap();
        assert_eq!(sim.models.mu, earth);
    }

    /// Gravity-gradient torque of FULL at t = 0 with the given gradient degree and order.
    fn full_torque(gradient: (usize, usize)) -> Vec3 {
        let mut sc = crate::sim::scenario::case("FULL").unwrap();
        (sc.gravity.gradient_degree, sc.gravity.gradient_order) = gradient;
        let mut sim = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap();
        let ctx = sim.step_context(0.0).unwrap();
        let st = sim.state;
        sim.models
            .evaluate(0.0, &st, &ctx, &mut sim.scratch, false)
            .loads
            .torque_body
    }

    #[test]
    fn gravity_gradient_tensor_follows_the_gradient_degree() {
        // Degree 0 (FULL's setting, the reference's default): the central field's torque.
        let sc = crate::sim::scenario::case("FULL").unwrap();
        let sim = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap();
        let st = sim.state();
        let central = crate::environment::gravity_torque::spherical_earth_torque(
            &(st.t_j2000_to_body() * st.r_j2000_m),
            sc.earth.mu_m3_s2,
            &sim.mass_properties().inertia_kg_m2,
        );
        assert_eq!(full_torque((0, 0)), central);
        // The non-spherical part of the torque is mostly J2's: the field's own 8×8 tensor and
        // the J2-only truncated evaluator add nearly the same correction (~1e-3..1e-2 of the
        // central torque) and differ by the degree ≥ 3 and tesseral terms, each a few 1e-3 of
        // J2 (J3/J2 ≈ 2.3e-3, C̄22/C̄20 ≈ 5e-3).
        let d8 = full_torque((8, 8)) - central;
        let d2 = full_torque((2, 0)) - central;
        let rel = d8.norm() / central.norm();
        println!(
            "non-spherical torque {rel:.3e} of the central; J2-only vs 8×8 {:.3e}",
            (d8 - d2).norm() / d8.norm()
        );
        assert!((1e-4..1e-2).contains(&rel), "{rel}");
        assert!((d8 - d2).norm() < 3e-2 * d8.norm(), "{d8} vs {d2}");
        assert!((d8 - d2).norm() > 1e-4 * d8.norm(), "{d8} vs {d2}");
        // 4×4 truncated differs from both.
        let d4 = full_torque((4, 4)) - central;
        assert!(d4 != d8 && d4 != d2);
        assert!((d8 - d4).norm() < (d8 - d2).norm());
    }

    #[test]
    fn outputs_do_not_change_the_run() {
        let sc = crate::sim::scenario::case("FULL").unwrap();
        let mut a = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap();
        let mut b = a.clone();
        for k in 1..=64 {
            a.advance_to(k as f64 * 0.03125).unwrap();
            let _ = a.outputs();
        }
        b.advance_to(2.0).unwrap();
        assert_eq!(a.outputs(), b.outputs());
    }

    #[test]
    fn field_only_path_gives_the_general_paths_bits() {
        // 3B as it is, and with body and J2000 forces and a torque switching on and off:
        // the field-only derivative against the general one, bit for bit.
        use crate::sim::scenario::{LoadFrame, LoadKind, LoadSpec};
        let plain = crate::sim::scenario::case("3B").unwrap();
        let mut loaded = plain.clone();
        for (kind, frame, value) in [
            (LoadKind::Force, LoadFrame::Body, [0.3, -0.2, 0.1]),
            (LoadKind::Force, LoadFrame::J2000, [-0.1, 0.05, 0.2]),
            (LoadKind::Torque, LoadFrame::Body, [1e-3, 2e-3, -1e-3]),
        ] {
            loaded.loads.push(LoadSpec {
                kind,
                frame,
                value,
                start_s: 0.5,
                end_s: 1.5,
            });
        }
        let mut ends = Vec::new();
        for sc in [plain, loaded] {
            let mut fast = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap();
            assert!(fast.models.field_only);
            let mut general = fast.clone();
            general.models.field_only = false;
            fast.advance_to(2.0).unwrap();
            general.advance_to(2.0).unwrap();
            assert_eq!(fast.state, general.state);
            ends.push(fast.state);
        }
        // The loads acted (on the orbit and on the attitude).
        assert_ne!(ends[0].v_j2000_m_s, ends[1].v_j2000_m_s);
        assert_ne!(ends[0].w_body_rad_s, ends[1].w_body_rad_s);
        // Any other model takes the general path.
        for case in ["2", "FULL", "7A"] {
            let sc = crate::sim::scenario::case(case).unwrap();
            let sim = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap();
            assert!(!sim.models.field_only, "{case}");
        }
    }
}
