//! Scenario description (TOML) and the embedded library of the NESC orbital cases.
//!
//! Every field has the NESC default where the scenario book gives one, so a case file states only
//! what makes the case. Unknown keys are errors (`deny_unknown_fields`): a misspelt model switch
//! must never silently run a different scenario.

use crate::environment::gravity::REFERENCE_GM_M3_S2;
use crate::frames::attitude::{EulerAngles, EulerSequence, InitialRate};
use crate::frames::time::CalendarDate;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Case 1 only: log the Earth constants at 0 and the final time; no vehicle is flown.
    #[serde(default)]
    pub constants_only: bool,
    /// The body the state is integrated about (default the Earth; the lunar cases the Moon).
    #[serde(default, skip_serializing_if = "CentralBody::is_earth")]
    pub central_body: CentralBody,
    /// The Moon's models when it is the central body.
    #[serde(default, skip_serializing_if = "MoonSpec::is_default")]
    pub moon: MoonSpec,
    #[serde(default)]
    pub time: TimeSpec,
    #[serde(default)]
    pub run: RunSpec,
    #[serde(default)]
    pub integrator: IntegratorSpec,
    #[serde(default)]
    pub earth: EarthSpec,
    #[serde(default)]
    pub vehicle: VehicleSpec,
    #[serde(default)]
    pub orbit: OrbitSpec,
    #[serde(default)]
    pub attitude: AttitudeSpec,
    #[serde(default)]
    pub gravity: GravitySpec,
    #[serde(default)]
    pub third_body: ThirdBodySpec,
    #[serde(default)]
    pub atmosphere: AtmosphereSpec,
    #[serde(default)]
    pub drag: DragSpec,
    #[serde(default)]
    pub loads: Vec<LoadSpec>,
    #[serde(default)]
    pub output: OutputSpec,
}

/// The central body of the integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CentralBody {
    /// Earth-centred J2000 ("EI"), the NESC orbital cases.
    #[default]
    Earth,
    /// Moon-centred, J2000 axes ("MI"), the NESC lunar cases.
    Moon,
}

impl CentralBody {
    pub fn is_earth(&self) -> bool {
        *self == CentralBody::Earth
    }
}

/// GM of the Moon of the GRAIL field shipped (`moon_GRAIL150.gfc`'s header), m³/s².
pub const GRAIL_GM_M3_S2: f64 = 4.902_799_806_931_69e12;

/// The Moon as central body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MoonSpec {
    /// μ of the Moon's point mass and of the field's evaluation.
    pub mu_m3_s2: f64,
    /// Libration-angle file (MI → principal axes) in the data directory.
    pub orientation: String,
    /// A small extra rotation (rad, rotation vector in PA axes) applied after the libration
    /// rotation: the lunar-frame sensitivity study (0 for the cases).
    pub orientation_offset_rad: [f64; 3],
}

impl Default for MoonSpec {
    fn default() -> Self {
        Self {
            mu_m3_s2: GRAIL_GM_M3_S2,
            orientation: "de421_librations_2024_2031.bin".into(),
            orientation_offset_rad: [0.0; 3],
        }
    }
}

impl MoonSpec {
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TimeSpec {
    pub epoch_utc: CalendarDate,
    pub tai_minus_utc_s: f64,
    pub tai_minus_ut1_s: f64,
}

impl Default for TimeSpec {
    fn default() -> Self {
        Self {
            epoch_utc: CalendarDate::NESC_EPOCH,
            tai_minus_utc_s: 32.0,
            tai_minus_ut1_s: 32.469,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunSpec {
    pub duration_s: f64,
    pub output_interval_s: f64,
}

impl Default for RunSpec {
    fn default() -> Self {
        Self {
            duration_s: 28_800.0,
            output_interval_s: 60.0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Classical 4th-order Runge–Kutta at a fixed step (the reference's integrator).
    Rk4,
    /// Gragg–Bulirsch–Stoer extrapolation with step-size and order control.
    BulirschStoer,
}

impl IntegratorKind {
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "rk4" => Ok(Self::Rk4),
            "bulirsch-stoer" | "gbs" | "adaptive" => Ok(Self::BulirschStoer),
            _ => Err(format!(
                "unknown integrator '{s}' (expected rk4 or bulirsch-stoer)"
            )),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorSpec {
    pub kind: IntegratorKind,
    /// Fixed step of RK4, seconds. (The adaptive method chooses its own steps, at most one
    /// output interval.)
    pub step_s: f64,
    /// Adaptive only: relative and absolute tolerances on the state.
    pub rel_tol: f64,
    pub abs_tol: f64,
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        Self {
            kind: IntegratorKind::Rk4,
            step_s: 0.03125,
            rel_tol: 1e-13,
            abs_tol: 1e-12,
        }
    }
}

/// When the Earth orientation (precession–nutation) is refreshed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scheduling {
    /// As the reference ran: precession–nutation every 60 s, axial rotation every derivative
    /// call; atmosphere once per integration step.
    Reference,
    /// Every model evaluated at every derivative call.
    Continuous,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EarthSpec {
    /// μ of the point-mass Earth. With spherical harmonics the field's own μ is used (as the
    /// reference does), unless `gravity.gm = "earth"` selects this one.
    pub mu_m3_s2: f64,
    pub scheduling: Scheduling,
    /// Interval of the precession–nutation refresh in reference scheduling, seconds.
    pub rnp_interval_s: f64,
    pub polar_motion: bool,
}

impl Default for EarthSpec {
    fn default() -> Self {
        Self {
            mu_m3_s2: REFERENCE_GM_M3_S2,
            scheduling: Scheduling::Reference,
            rnp_interval_s: 60.0,
            polar_motion: false,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    pub name: String,
    pub mass_kg: f64,
    /// Centre of mass in the structural frame, metres.
    pub cm_structural_m: [f64; 3],
    /// Inertia tensor about the centre of mass, structural axes, kg·m². Alternatively
    /// `moments_kg_m2` and `products_of_inertia_kg_m2` (filled in here when the scenario is
    /// read).
    #[serde(default)]
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// Principal-diagonal moments [Ixx, Iyy, Izz], kg·m² (instead of `inertia_kg_m2`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moments_kg_m2: Option<[f64; 3]>,
    /// Products of inertia [Ixy, Iyz, Izx], kg·m², in `products_convention`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub products_of_inertia_kg_m2: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub products_convention: Option<ProductsConvention>,
}

/// Sign convention of published products of inertia.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProductsConvention {
    /// Ixy = ∫xy dm (positive integrals): the tensor's off-diagonal entries are −Ixy, −Iyz, −Izx.
    Aerospace,
    /// The values are the tensor's off-diagonal entries themselves.
    Tensor,
}

impl VehicleSpec {
    /// Builds `inertia_kg_m2` from `moments_kg_m2` and the products (then clears them, so the
    /// tensor is the one description left); an error names the conflicting keys.
    pub fn resolve_inertia(&mut self) -> Result<(), String> {
        let Some([ixx, iyy, izz]) = self.moments_kg_m2 else {
            if self.products_of_inertia_kg_m2.is_some() || self.products_convention.is_some() {
                return Err(
                    "vehicle.products_of_inertia_kg_m2 / products_convention need vehicle.moments_kg_m2"
                        .into(),
                );
            }
            return Ok(());
        };
        if self.inertia_kg_m2 != [[0.0; 3]; 3] {
            return Err("vehicle: give either inertia_kg_m2 or moments_kg_m2, not both".into());
        }
        let [pxy, pyz, pzx] = self.products_of_inertia_kg_m2.unwrap_or([0.0; 3]);
        let sign = match (self.products_convention, self.products_of_inertia_kg_m2) {
            (Some(ProductsConvention::Aerospace), _) => -1.0,
            (Some(ProductsConvention::Tensor), _) => 1.0,
            (None, Some(p)) if p != [0.0; 3] => {
                return Err(
                    "vehicle.products_convention (\"aerospace\" or \"tensor\") is required with nonzero products_of_inertia_kg_m2"
                        .into(),
                )
            }
            (None, _) => 1.0,
        };
        let (jxy, jyz, jzx) = (sign * pxy, sign * pyz, sign * pzx);
        self.inertia_kg_m2 = [[ixx, jxy, jzx], [jxy, iyy, jyz], [jzx, jyz, izz]];
        self.moments_kg_m2 = None;
        self.products_of_inertia_kg_m2 = None;
        self.products_convention = None;
        Ok(())
    }
}

impl VehicleSpec {
    pub fn station() -> Self {
        Self {
            name: "ISS-like station".into(),
            mass_kg: 400_000.0,
            cm_structural_m: [-3.0, -1.5, 4.0],
            inertia_kg_m2: [
                [1.02e8, -6.96e6, -5.48e6],
                [-6.96e6, 0.91e8, 5.90e5],
                [-5.48e6, 5.90e5, 1.64e8],
            ],
            moments_kg_m2: None,
            products_of_inertia_kg_m2: None,
            products_convention: None,
        }
    }
}

impl Default for VehicleSpec {
    fn default() -> Self {
        Self::station()
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitSpec {
    pub position_j2000_m: [f64; 3],
    pub velocity_j2000_m_s: [f64; 3],
}

impl OrbitSpec {
    pub fn circular() -> Self {
        Self {
            position_j2000_m: [-4_292_653.41, 955_168.47, 5_139_356.57],
            velocity_j2000_m_s: [109.649663, -7_527.726490, 1_484.521489],
        }
    }
    pub fn elliptical() -> Self {
        Self {
            position_j2000_m: [-4_315_967.74, 960_356.20, 5_167_269.53],
            velocity_j2000_m_s: [129.091037, -7_491.513855, 1_452.515654],
        }
    }
}

impl Default for OrbitSpec {
    fn default() -> Self {
        Self::circular()
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AttitudeSpec {
    /// Euler sequence of the initial attitude relative to LVLH (and of the Euler outputs).
    pub sequence: EulerSequence,
    pub roll_deg: f64,
    pub pitch_deg: f64,
    pub yaw_deg: f64,
    pub rate: InitialRate,
    /// For `lvlh-plus-extra`: body rate relative to LVLH in body axes, deg/s.
    #[serde(default)]
    pub extra_rate_body_deg_s: [f64; 3],
    /// For `inertial-body`: body rate with respect to the inertial frame (J2000 / MI), body
    /// axes, deg/s.
    #[serde(skip_serializing_if = "is_zero3")]
    pub rate_wrt_inertial_body_deg_s: [f64; 3],
    /// Initial attitude as a unit quaternion [W, X, Y, Z] (Hamilton, scalar first, inertial →
    /// body, the `q_eiToBody`/`quaternionWrtMi` convention) instead of the Euler angles.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quaternion_inertial_to_body: Option<[f64; 4]>,
}

fn is_zero3(v: &[f64; 3]) -> bool {
    *v == [0.0; 3]
}

fn is_false(b: &bool) -> bool {
    !*b
}

impl AttitudeSpec {
    pub fn angles_rad(&self) -> EulerAngles {
        EulerAngles {
            roll: self.roll_deg.to_radians(),
            pitch: self.pitch_deg.to_radians(),
            yaw: self.yaw_deg.to_radians(),
        }
    }
}

impl Default for AttitudeSpec {
    /// TEA: yaw-pitch-roll, pitch −11.6°, LVLH rate.
    fn default() -> Self {
        Self {
            sequence: EulerSequence::YawPitchRoll,
            roll_deg: 0.0,
            pitch_deg: -11.6,
            yaw_deg: 0.0,
            rate: InitialRate::Lvlh,
            extra_rate_body_deg_s: [0.0; 3],
            rate_wrt_inertial_body_deg_s: [0.0; 3],
            quaternion_inertial_to_body: None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GravityModelKind {
    PointMass,
    SphericalHarmonics,
}

/// Which μ the spherical-harmonics field is evaluated with (central term and harmonics alike).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FieldGm {
    /// The field file's own `earth_gravity_constant` (with its own `radius`), as the reference
    /// evaluates a field: GGM05C's is 3.986004415e14, GEM-T1's 3.98600436e14.
    Field,
    /// The scenario's `earth.mu_m3_s2` (the radius stays the field's).
    Earth,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GravitySpec {
    pub model: GravityModelKind,
    /// ICGEM file for spherical harmonics: a name relative to the data directory (the CLI's
    /// `data/`, the FMU's `resources/`) or an absolute path. The NESC harmonics cases use the
    /// reference's field, `earth_GGM05C.gfc`; `earth_GEMT1.gfc` is the field the originating
    /// paper names. Coefficients are used as the file gives them, whatever its `tide_system`
    /// (the reference applies no permanent-tide conversion; see the gravity module).
    pub field: String,
    /// μ of the field evaluation (default: the field's own).
    pub gm: FieldGm,
    pub degree: usize,
    pub order: usize,
    /// Gravity-gradient torque on the vehicle.
    pub gravity_gradient_torque: bool,
    /// Degree and order of the non-spherical terms in the gradient tensor the torque uses
    /// (JEOD's `gradient_degree`/`gradient_order`). The default 0 is the central field's
    /// gradient alone, which is also the reference's default: none of its NESC runs sets them.
    /// At most `degree` × `order`, and a degree of 1 is meaningless (no degree-1 terms).
    pub gradient_degree: usize,
    pub gradient_order: usize,
}

impl Default for GravitySpec {
    fn default() -> Self {
        Self {
            model: GravityModelKind::PointMass,
            field: "earth_GGM05C.gfc".into(),
            gm: FieldGm::Field,
            degree: 0,
            order: 0,
            gravity_gradient_torque: false,
            gradient_degree: 0,
            gradient_order: 0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThirdBodySpec {
    pub sun: bool,
    pub moon: bool,
    /// The Earth as a third body (Moon-centred scenarios only).
    #[serde(skip_serializing_if = "is_false")]
    pub earth: bool,
    /// Ephemeris file name in the data directory (the compact format).
    pub ephemeris: String,
    /// SPICE kernels (SPK, binary PCK, or a meta-kernel), in load order (later ones win):
    /// when given, the Sun and Moon come from them and `ephemeris` is not read. Relative
    /// names resolve against the data directory. See [`crate::environment::spice`].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub kernels: Vec<String>,
    /// Which Sun/Moon gravitational parameters go with it.
    pub gm: ThirdBodyGm,
}

/// Source of the Sun and Moon gravitational parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ThirdBodyGm {
    /// The reference simulation's own constants (JEOD: Sun 1.32712440e20, Moon 4.902801076e12),
    /// the default for the NESC cases.
    Reference,
    /// The ephemeris file's constants (DE405: GMS, GMB/(1+EMRAT)); they differ from the
    /// reference's by 1.4e-10 (Sun) and 1.0e-7 (Moon) relative.
    Ephemeris,
}

impl Default for ThirdBodySpec {
    fn default() -> Self {
        Self {
            sun: false,
            moon: false,
            earth: false,
            ephemeris: "de405_1990_2060.bin".into(),
            kernels: Vec::new(),
            gm: ThirdBodyGm::Reference,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AtmosphereModelKind {
    None,
    Met,
    Constant,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AtmosphereSpec {
    pub model: AtmosphereModelKind,
    /// Solar flux F10.7 and its 81-day mean, solar flux units; geomagnetic Ap.
    pub f107: f64,
    pub f107_avg: f64,
    pub ap: f64,
    /// Density of the constant model, kg/m³.
    pub density_kg_m3: f64,
}

impl Default for AtmosphereSpec {
    fn default() -> Self {
        Self {
            model: AtmosphereModelKind::None,
            f107: 128.8,
            f107_avg: 128.8,
            ap: 15.7,
            density_kg_m3: 0.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct DragSpec {
    pub enabled: bool,
    pub cd: f64,
    pub area_m2: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadKind {
    Force,
    Torque,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadFrame {
    /// Body axes (= structural axes: the body frame is the structural frame moved to the CoM).
    Body,
    Structural,
    J2000,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    pub kind: LoadKind,
    pub frame: LoadFrame,
    /// N or N·m.
    pub value: [f64; 3],
    pub start_s: f64,
    pub end_s: f64,
}

impl LoadSpec {
    /// Whether the load acts over an integration step starting at `t`: on from the first step
    /// at or after `start_s`, off from the first step at or after `end_s`. A step starting
    /// within a nanosecond of a switch time counts as at it: step times are exact multiples of
    /// the step, but schedules may be written in decimal.
    pub fn active_at(&self, t: f64) -> bool {
        let eps = 1e-9;
        t + eps >= self.start_s && t + eps < self.end_s
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Euler sequence of the `eulerAngle*` outputs; defaults to the attitude's sequence.
    pub euler_sequence: Option<EulerSequence>,
}

/// Smallest distance from the Earth's centre of a vehicle state, m (below it the vehicle is
/// inside the Earth): checked for the initial state and for restored FMU states alike.
pub const MIN_RADIUS_M: f64 = 6.0e6;
/// The same bound for a Moon-centred scenario (the Moon's mean radius is 1 737.4 km).
pub const MIN_RADIUS_MOON_M: f64 = 1.7e6;

/// A scenario error: names the scenario (or file) and what is wrong.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ScenarioError {
    #[error("unknown case '{0}' (run `sixdof cases` for the list)")]
    UnknownCase(String),
    #[error("{source_name}: {message}")]
    Parse {
        source_name: String,
        message: String,
    },
    #[error("scenario '{scenario}': {message}")]
    Invalid { scenario: String, message: String },
    #[error("cannot read scenario file '{path}': {message}")]
    Read { path: String, message: String },
}

impl Scenario {
    /// Read and parse a scenario file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ScenarioError> {
        let name = path.display().to_string();
        // Bounded, regular files only: `/dev/zero` or a FIFO must not read forever or block.
        let text = crate::limits::read_regular_text(path, crate::limits::MAX_SCENARIO_FILE_BYTES)
            .map_err(|e| ScenarioError::Read {
            path: name.clone(),
            message: e.to_string(),
        })?;
        Self::from_toml(&text, &name)
    }

    /// Parse TOML; errors carry the line and column of the problem.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ScenarioError> {
        let mut sc: Scenario = toml::from_str(text).map_err(|e| {
            let msg = e.message().to_string();
            let loc = e
                .span()
                .map(|s| {
                    let before = &text[..s.start.min(text.len())];
                    let line = before.matches('\n').count() + 1;
                    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                    format!("line {line}, column {col}: ")
                })
                .unwrap_or_default();
            ScenarioError::Parse {
                source_name: source_name.to_string(),
                message: format!("{loc}{msg}"),
            }
        })?;
        sc.vehicle
            .resolve_inertia()
            .map_err(|m| ScenarioError::Invalid {
                scenario: sc.name.clone(),
                message: m,
            })?;
        sc.validate()?;
        Ok(sc)
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("scenario serialises")
    }

    /// Checks values (finite, positive where they must be, step divides the output interval).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let bad = |m: String| ScenarioError::Invalid {
            scenario: self.name.clone(),
            message: m,
        };
        self.time
            .epoch_utc
            .validate()
            .map_err(|m| bad(format!("time.epoch_utc: {m}")))?;
        let finite = |name: &str, vals: &[f64]| -> Result<(), ScenarioError> {
            if vals.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(bad(format!("{name} must be finite, got {vals:?}")))
            }
        };
        finite(
            "time offsets",
            &[self.time.tai_minus_utc_s, self.time.tai_minus_ut1_s],
        )?;
        finite("orbit.position_j2000_m", &self.orbit.position_j2000_m)?;
        finite("orbit.velocity_j2000_m_s", &self.orbit.velocity_j2000_m_s)?;
        finite("vehicle.cm_structural_m", &self.vehicle.cm_structural_m)?;
        for row in &self.vehicle.inertia_kg_m2 {
            finite("vehicle.inertia_kg_m2", row)?;
        }
        finite(
            "attitude",
            &[
                self.attitude.roll_deg,
                self.attitude.pitch_deg,
                self.attitude.yaw_deg,
            ],
        )?;
        finite(
            "attitude.extra_rate_body_deg_s",
            &self.attitude.extra_rate_body_deg_s,
        )?;
        if !(self.run.duration_s.is_finite() && self.run.duration_s >= 0.0) {
            return Err(bad(format!(
                "run.duration_s must be ≥ 0, got {}",
                self.run.duration_s
            )));
        }
        let h = self.integrator.step_s;
        let dt = self.run.output_interval_s;
        use crate::limits::{
            MAX_OUTPUT_ROWS, MAX_STEPS_PER_RUN, MIN_OUTPUT_INTERVAL_S, MIN_STEP_S,
        };
        if !(dt.is_finite() && dt >= MIN_OUTPUT_INTERVAL_S) {
            return Err(bad(format!(
                "run.output_interval_s must be ≥ {MIN_OUTPUT_INTERVAL_S} s (the limit of the output interval), got {dt}"
            )));
        }
        if !(h.is_finite() && h >= MIN_STEP_S) {
            return Err(bad(format!(
                "integrator.step_s must be ≥ {MIN_STEP_S} s (the limit of the integration step), got {h}"
            )));
        }
        if self.integrator.kind == IntegratorKind::Rk4 {
            let n = dt / h;
            if n.round() < 1.0 || (n - n.round()).abs() > 1e-9 * n.max(1.0) {
                return Err(bad(format!(
                    "integrator.step_s {h} does not divide run.output_interval_s {dt}"
                )));
            }
            let steps = self.run.duration_s / h;
            if steps > MAX_STEPS_PER_RUN as f64 {
                return Err(bad(format!(
                    "run.duration_s {} s at integrator.step_s {h} s is {steps:.3e} steps, more than the limit of {MAX_STEPS_PER_RUN:.0e} steps per run (shorten the run or lengthen the step)",
                    self.run.duration_s
                )));
            }
        }
        let rows = self.run.duration_s / dt;
        if rows > MAX_OUTPUT_ROWS as f64 {
            return Err(bad(format!(
                "run.duration_s {} s at run.output_interval_s {dt} s is {rows:.3e} rows, more than the limit of {MAX_OUTPUT_ROWS:.0e} output rows per run",
                self.run.duration_s
            )));
        }
        let tol_ok = |x: f64| x.is_finite() && x > 0.0;
        if !(tol_ok(self.integrator.rel_tol) && tol_ok(self.integrator.abs_tol)) {
            return Err(bad("integrator tolerances must be finite and > 0".into()));
        }
        if !self.constants_only {
            if !(self.vehicle.mass_kg.is_finite() && self.vehicle.mass_kg > 0.0) {
                return Err(bad(format!(
                    "vehicle.mass_kg must be > 0, got {}",
                    self.vehicle.mass_kg
                )));
            }
            let i = crate::sim::dynamics::inertia_matrix(&self.vehicle.inertia_kg_m2);
            if (i - i.transpose()).abs().max() > 1e-9 * i.abs().max() {
                return Err(bad("vehicle.inertia_kg_m2 is not symmetric".into()));
            }
            if i.cholesky().is_none() {
                return Err(bad("vehicle.inertia_kg_m2 is not positive definite".into()));
            }
            let r = nalgebra::Vector3::from(self.orbit.position_j2000_m);
            let (r_min, body) = match self.central_body {
                CentralBody::Earth => (MIN_RADIUS_M, "the Earth"),
                CentralBody::Moon => (MIN_RADIUS_MOON_M, "the Moon"),
            };
            if r.norm() < r_min {
                return Err(bad(format!(
                    "orbit.position_j2000_m is inside {body} (|r| = {} m)",
                    r.norm()
                )));
            }
        }
        if !self.third_body.kernels.is_empty() {
            if self.third_body.gm == ThirdBodyGm::Ephemeris {
                return Err(bad(
                    "third_body.gm = \"ephemeris\" takes the compact file's GM constants; SPICE kernels carry none: use gm = \"reference\" with third_body.kernels".into(),
                ));
            }
            if let Some(k) = self.third_body.kernels.iter().find(|k| k.trim().is_empty()) {
                return Err(bad(format!("third_body.kernels has an empty entry {k:?}")));
            }
        }
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(self.earth.mu_m3_s2) || !positive(self.earth.rnp_interval_s) {
            return Err(bad(
                "earth.mu_m3_s2 and earth.rnp_interval_s must be > 0".into()
            ));
        }
        if self.gravity.model == GravityModelKind::SphericalHarmonics
            && self.gravity.order > self.gravity.degree
        {
            return Err(bad(format!(
                "gravity.order {} exceeds gravity.degree {}",
                self.gravity.order, self.gravity.degree
            )));
        }
        let g = &self.gravity;
        if g.gradient_degree > 0 || g.gradient_order > 0 {
            if g.model != GravityModelKind::SphericalHarmonics {
                return Err(bad(format!(
                    "gravity.gradient_degree {} / gradient_order {} need gravity.model = \"spherical-harmonics\"",
                    g.gradient_degree, g.gradient_order
                )));
            }
            if g.gradient_degree == 1 {
                return Err(bad(
                    "gravity.gradient_degree 1 has no terms (the field has none of degree 1): use 0 or ≥ 2".into(),
                ));
            }
            if g.gradient_degree > g.degree || g.gradient_order > g.order {
                return Err(bad(format!(
                    "gravity.gradient_degree/order {}×{} exceed the field's degree/order {}×{}",
                    g.gradient_degree, g.gradient_order, g.degree, g.order
                )));
            }
            if g.gradient_order > g.gradient_degree {
                return Err(bad(format!(
                    "gravity.gradient_order {} exceeds gravity.gradient_degree {}",
                    g.gradient_order, g.gradient_degree
                )));
            }
        }
        if self.atmosphere.model == AtmosphereModelKind::Met {
            let a = &self.atmosphere;
            crate::environment::atmosphere::MetModel::new(a.f107, a.f107_avg, a.ap)
                .check_inputs()
                .map_err(|m| bad(format!("atmosphere (MET): {m}")))?;
        }
        if self.atmosphere.model == AtmosphereModelKind::Constant
            && !(self.atmosphere.density_kg_m3 >= 0.0 && self.atmosphere.density_kg_m3.is_finite())
        {
            return Err(bad("atmosphere.density_kg_m3 must be ≥ 0".into()));
        }
        if self.drag.enabled {
            if self.atmosphere.model == AtmosphereModelKind::None {
                return Err(bad("drag is enabled but atmosphere.model is none".into()));
            }
            if !(self.drag.cd >= 0.0 && self.drag.area_m2 >= 0.0) {
                return Err(bad("drag.cd and drag.area_m2 must be ≥ 0".into()));
            }
        }
        self.validate_central_body().map_err(bad)?;
        for (k, l) in self.loads.iter().enumerate() {
            finite(&format!("loads[{k}].value"), &l.value)?;
            if !(l.start_s.is_finite() && l.end_s.is_finite() && l.end_s >= l.start_s) {
                return Err(bad(format!("loads[{k}]: need finite start_s ≤ end_s")));
            }
        }
        Ok(())
    }

    /// The models that exist for one central body only, and the attitude options.
    fn validate_central_body(&self) -> Result<(), String> {
        let a = &self.attitude;
        if !a.rate_wrt_inertial_body_deg_s.iter().all(|v| v.is_finite()) {
            return Err("attitude.rate_wrt_inertial_body_deg_s must be finite".into());
        }
        if let Some(q) = a.quaternion_inertial_to_body {
            let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(q.iter().all(|v| v.is_finite()) && (n - 1.0).abs() < 1e-9) {
                return Err(format!(
                    "attitude.quaternion_inertial_to_body must be a unit quaternion, got {q:?} (norm {n})"
                ));
            }
            if !matches!(
                a.rate,
                InitialRate::InertialBody | InitialRate::InertialZero
            ) {
                return Err(
                    "attitude.quaternion_inertial_to_body needs rate = \"inertial-body\" or \"inertial-zero\""
                        .into(),
                );
            }
        }
        match self.central_body {
            CentralBody::Earth => {
                if self.third_body.earth {
                    return Err("third_body.earth needs central_body = \"moon\"".into());
                }
                if !self.moon.is_default() {
                    return Err("[moon] settings need central_body = \"moon\"".into());
                }
            }
            CentralBody::Moon => {
                let m = &self.moon;
                if !(m.mu_m3_s2.is_finite() && m.mu_m3_s2 > 0.0) {
                    return Err(format!("moon.mu_m3_s2 must be > 0, got {}", m.mu_m3_s2));
                }
                if !m.orientation_offset_rad.iter().all(|v| v.is_finite()) {
                    return Err("moon.orientation_offset_rad must be finite".into());
                }
                if self.third_body.moon {
                    return Err(
                        "third_body.moon with central_body = \"moon\": the Moon is the central body (use third_body.earth)"
                            .into(),
                    );
                }
                if self.atmosphere.model != AtmosphereModelKind::None || self.drag.enabled {
                    return Err("the Moon has no atmosphere model: atmosphere.model must be \"none\" and drag off".into());
                }
                if self.earth.polar_motion {
                    return Err(
                        "earth.polar_motion has no meaning with central_body = \"moon\"".into(),
                    );
                }
            }
        }
        Ok(())
    }

    /// Euler sequence of the Euler-angle outputs.
    pub fn output_sequence(&self) -> EulerSequence {
        self.output.euler_sequence.unwrap_or(self.attitude.sequence)
    }
}

/// The embedded case library: (id, TOML text).
pub const CASES: &[(&str, &str)] = &[
    ("1", include_str!("../../cases/1.toml")),
    ("2", include_str!("../../cases/2.toml")),
    ("3A", include_str!("../../cases/3A.toml")),
    ("3B", include_str!("../../cases/3B.toml")),
    ("3B-egm2008", include_str!("../../cases/3B-egm2008.toml")),
    ("4", include_str!("../../cases/4.toml")),
    ("5A", include_str!("../../cases/5A.toml")),
    ("5B", include_str!("../../cases/5B.toml")),
    ("5C", include_str!("../../cases/5C.toml")),
    ("6A", include_str!("../../cases/6A.toml")),
    ("6B", include_str!("../../cases/6B.toml")),
    ("6C", include_str!("../../cases/6C.toml")),
    ("6D", include_str!("../../cases/6D.toml")),
    ("7A", include_str!("../../cases/7A.toml")),
    ("7B", include_str!("../../cases/7B.toml")),
    ("7C", include_str!("../../cases/7C.toml")),
    ("7D", include_str!("../../cases/7D.toml")),
    ("8A", include_str!("../../cases/8A.toml")),
    ("8B", include_str!("../../cases/8B.toml")),
    ("8A-station", include_str!("../../cases/8A-station.toml")),
    ("8B-station", include_str!("../../cases/8B-station.toml")),
    ("9A", include_str!("../../cases/9A.toml")),
    ("9B", include_str!("../../cases/9B.toml")),
    ("9C", include_str!("../../cases/9C.toml")),
    ("9D", include_str!("../../cases/9D.toml")),
    ("10A", include_str!("../../cases/10A.toml")),
    ("10B", include_str!("../../cases/10B.toml")),
    ("10C", include_str!("../../cases/10C.toml")),
    ("10D", include_str!("../../cases/10D.toml")),
    ("FULL", include_str!("../../cases/FULL.toml")),
    ("closed-loop", include_str!("../../cases/closed-loop.toml")),
    // The NESC lunar check cases (issue 17), Moon-centred.
    ("CC03", include_str!("../../cases/CC03.toml")),
    ("CC04", include_str!("../../cases/CC04.toml")),
    ("CC05A", include_str!("../../cases/CC05A.toml")),
    ("CC08", include_str!("../../cases/CC08.toml")),
    ("CC08A", include_str!("../../cases/CC08A.toml")),
];

/// Look up an embedded case by id (case-insensitive).
pub fn case(id: &str) -> Result<Scenario, ScenarioError> {
    let (name, text) = CASES
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(id))
        .ok_or_else(|| ScenarioError::UnknownCase(id.to_string()))?;
    Scenario::from_toml(text, &format!("cases/{name}.toml"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_parses_and_is_named_by_its_file() {
        for (id, _) in CASES {
            let sc = case(id).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(sc.name, *id);
        }
        // The book's 27 rows (1 … 10D and FULL), 8A/8B-station, closed-loop (issue 10),
        // 3B-egm2008 (issue 16), the five lunar cases (issue 17).
        assert_eq!(CASES.len(), 36);
    }

    #[test]
    fn unknown_case_is_named() {
        assert_eq!(
            case("99Z").unwrap_err(),
            ScenarioError::UnknownCase("99Z".into())
        );
    }

    #[test]
    fn parse_error_has_line_and_column() {
        let err = Scenario::from_toml("name = \"x\"\n[gravity]\nmodel = \"bogus\"\n", "t.toml")
            .unwrap_err();
        let s = err.to_string();
        assert!(s.starts_with("t.toml: line 3, column"), "{s}");
        let err = Scenario::from_toml(
            "name = \"x\"\n[gravity]\nmodle = \"point-mass\"\n",
            "t.toml",
        )
        .unwrap_err();
        assert!(err.to_string().contains("modle"), "{err}");
    }

    #[test]
    fn invalid_values_are_rejected_with_the_field() {
        let mut sc = case("2").unwrap();
        sc.integrator.step_s = 0.07;
        assert!(sc
            .validate()
            .unwrap_err()
            .to_string()
            .contains("does not divide"));
        let mut sc = case("2").unwrap();
        sc.orbit.position_j2000_m[1] = f64::NAN;
        assert!(sc
            .validate()
            .unwrap_err()
            .to_string()
            .contains("orbit.position_j2000_m"));
        let mut sc = case("2").unwrap();
        sc.vehicle.inertia_kg_m2[0][1] = 1.0;
        assert!(sc.validate().unwrap_err().to_string().contains("symmetric"));
    }

    #[test]
    fn runs_beyond_the_resource_limits_are_refused_before_they_start() {
        let err = |f: &dyn Fn(&mut Scenario)| {
            let mut sc = case("2").unwrap();
            f(&mut sc);
            sc.validate().unwrap_err().to_string()
        };
        // The inputs: a 4.8 TB row allocation, a step of hours' work, a 1e-320 interval.
        let e = err(&|s| s.run.duration_s = 1e12);
        assert!(e.contains("limit of 1e8 steps per run"), "{e}");
        let e = err(&|s| s.integrator.step_s = 1e-9);
        assert!(e.contains("integrator.step_s must be ≥ 0.0001 s"), "{e}");
        let e = err(&|s| s.run.output_interval_s = 1e-320);
        assert!(
            e.contains("run.output_interval_s must be ≥ 0.0001 s"),
            "{e}"
        );
        // An output interval shorter than the RK4 step used to pass the divisibility check.
        let e = err(&|s| s.run.output_interval_s = 0.001);
        assert!(e.contains("does not divide"), "{e}");
        let e = err(&|s| {
            s.integrator.kind = IntegratorKind::BulirschStoer;
            s.run.output_interval_s = 0.001;
            s.run.duration_s = 1e5;
        });
        assert!(e.contains("limit of 1e7 output rows"), "{e}");
        let e = err(&|s| s.integrator.rel_tol = f64::INFINITY);
        assert!(e.contains("tolerances must be finite"), "{e}");
        // The limits leave room: 36 days at the NESC step.
        let mut sc = case("2").unwrap();
        sc.run.duration_s = 36.0 * 86_400.0;
        sc.validate().unwrap();
    }

    #[test]
    fn met_inputs_outside_the_model_ranges_are_refused() {
        let err = |f: &dyn Fn(&mut AtmosphereSpec)| {
            let mut sc = case("6B").unwrap();
            f(&mut sc.atmosphere);
            sc.validate().map_err(|e| e.to_string())
        };
        let e = err(&|a| a.ap = 1e308).unwrap_err();
        assert!(
            e.contains("ap = 1e308 is outside MET's valid range 0–400"),
            "{e}"
        );
        let e = err(&|a| a.ap = -1.0).unwrap_err();
        assert!(e.contains("ap = -1.0"), "{e}");
        let e = err(&|a| a.f107 = -5.0).unwrap_err();
        assert!(e.contains("F10.7 = -5.0"), "{e}");
        let e = err(&|a| a.f107_avg = 251.0).unwrap_err();
        assert!(e.contains("F10.7 mean = 251.0"), "{e}");
        let e = err(&|a| a.f107 = f64::NAN).unwrap_err();
        assert!(e.contains("F10.7 = NaN"), "{e}");
        // The NESC maximum-activity level is inside.
        err(&|a| (a.f107, a.f107_avg, a.ap) = (250.0, 250.0, 25.0)).unwrap();
    }

    #[test]
    fn scenario_files_must_be_regular_files() {
        let e = Scenario::from_file(std::path::Path::new("/dev/zero")).unwrap_err();
        assert!(
            e.to_string()
                .contains("not a regular file (a character device)"),
            "{e}"
        );
    }

    #[test]
    fn gradient_degree_and_order_are_checked_against_the_field() {
        let msg = |f: &dyn Fn(&mut GravitySpec)| {
            let mut sc = case("FULL").unwrap();
            f(&mut sc.gravity);
            sc.validate().map_err(|e| e.to_string())
        };
        assert!(msg(&|g| (g.gradient_degree, g.gradient_order) = (8, 8)).is_ok());
        assert!(msg(&|g| (g.gradient_degree, g.gradient_order) = (4, 2)).is_ok());
        type Edit<'a> = &'a dyn Fn(&mut GravitySpec);
        let cases: [(Edit, &str); 5] = [
            (&|g| g.gradient_degree = 1, "has no terms"),
            (
                &|g| g.gradient_degree = 9,
                "exceed the field's degree/order 8×8",
            ),
            (
                &|g| (g.gradient_degree, g.gradient_order) = (4, 5),
                "exceeds gravity.gradient_degree 4",
            ),
            (
                &|g| (g.order, g.gradient_degree, g.gradient_order) = (2, 4, 3),
                "exceed the field's",
            ),
            (
                &|g| g.model = GravityModelKind::PointMass,
                "need gravity.model",
            ),
        ];
        for (k, (f, want)) in cases.iter().enumerate() {
            let set = |g: &mut GravitySpec| {
                (g.gradient_degree, g.gradient_order) = (2, 2);
                f(g)
            };
            let err = msg(&set).unwrap_err();
            assert!(err.contains(want), "case {k}: {err}");
        }
    }

    #[test]
    fn lunar_cases_round_trip_and_bad_lunar_input_is_named() {
        for id in ["CC03", "CC08"] {
            let sc = case(id).unwrap();
            assert_eq!(sc.central_body, CentralBody::Moon);
            let back = Scenario::from_toml(&sc.to_toml(), "rt").unwrap();
            assert_eq!(sc, back, "{id}");
        }
        // The Apollo tensor from the aerospace products.
        let sc = case("CC08").unwrap();
        assert_eq!(sc.vehicle.inertia_kg_m2[0], [36502.7, 27.1, -233.2]);
        assert_eq!(sc.vehicle.inertia_kg_m2[1], [27.1, 38372.4, -1152.4]);
        let err = |f: &dyn Fn(&mut Scenario)| {
            let mut sc = case("CC08").unwrap();
            f(&mut sc);
            sc.validate().unwrap_err().to_string()
        };
        assert!(err(&|s| s.third_body.moon = true).contains("third_body.moon"));
        assert!(err(&|s| s.atmosphere.model = AtmosphereModelKind::Met).contains("no atmosphere"));
        assert!(
            err(&|s| s.attitude.quaternion_inertial_to_body = Some([1.0, 1.0, 0.0, 0.0]))
                .contains("unit quaternion")
        );
        assert!(err(&|s| s.attitude.rate = InitialRate::Lvlh).contains("inertial-body"));
        assert!(err(&|s| s.orbit.position_j2000_m = [1.0e6, 0.0, 0.0]).contains("inside the Moon"));
        let mut earth = case("2").unwrap();
        earth.third_body.earth = true;
        assert!(earth
            .validate()
            .unwrap_err()
            .to_string()
            .contains("third_body.earth"));
        let text = case_text("CC04").replace("products_convention = \"aerospace\"\n", "");
        let e = Scenario::from_toml(&text, "t").unwrap_err().to_string();
        assert!(e.contains("products_convention"), "{e}");
        let text = case_text("CC04").replace(
            "moments_kg_m2",
            "inertia_kg_m2 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\nmoments_kg_m2",
        );
        let e = Scenario::from_toml(&text, "t").unwrap_err().to_string();
        assert!(e.contains("either inertia_kg_m2 or moments_kg_m2"), "{e}");
    }

    fn case_text(id: &str) -> &'static str {
        CASES.iter().find(|(n, _)| *n == id).unwrap().1
    }

    #[test]
    fn round_trip_toml() {
        let sc = case("9D").unwrap();
        let back = Scenario::from_toml(&sc.to_toml(), "rt").unwrap();
        assert_eq!(sc, back);
    }
}
