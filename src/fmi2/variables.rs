//! The FMI variable table: the single source of the FMU's value references, names, causality,
//! variability, types, units, descriptions and start values, and the generator of
//! `modelDescription.xml`.
//!
//! * Outputs are the columns of [`crate::sim::outputs::COLUMNS`] (all but `time`, which FMI has
//!   natively) followed by the lunar ones ([`crate::sim::outputs::LUNAR_COLUMNS`]), with the
//!   same names, units and descriptions; value reference `OUTPUT_VR_BASE + column index` in
//!   [`crate::sim::outputs::all_columns`].
//! * Inputs are the external loads of [`crate::sim::simulation::ExternalInputs`] (body force, body
//!   torque, J2000 force; through the CoM, held constant over each `fmi2DoStep`).
//! * Parameters select the scenario (`case` or `scenarioFile`) and override its main values
//!   (including the gravity-field file, `gravityField`)
//!   when set before the end of initialization. A scenario-value parameter that was never set
//!   keeps the value of the selected scenario; its declared start value is that of the default
//!   case [`DEFAULT_CASE`].
//!
//! Value references are unique across all types (FMI 2.0 only requires uniqueness per type).
//!
//! Regenerate the checked-in `modelDescription/modelDescription.xml` with
//! `cargo run --release -p fmu-build` (or `cargo run -p fmu-build -- --model-description-only`).

use crate::frames::attitude::InitialRate;
use crate::math::Quat;
use crate::sim::outputs::all_columns;
use crate::sim::scenario::{self, GravityModelKind, Scenario};
use crate::sim::simulation::initial_attitude_state;
use fmi2_export::xml;
use std::collections::BTreeMap;
use std::sync::OnceLock;

/// `modelIdentifier` of the FMU: the shared library is `binaries/<platform>/SixDof.so`.
pub const MODEL_IDENTIFIER: &str = "SixDof";
/// Case the FMU runs when no `case`/`scenarioFile` parameter is set.
pub const DEFAULT_CASE: &str = "2";
/// Value reference of the first output column (`COLUMNS[i]` has `OUTPUT_VR_BASE + i`).
pub const OUTPUT_VR_BASE: u32 = 1000;
/// Value reference of the first input (`INPUT_VR_BASE + k`, k = 0..9).
pub const INPUT_VR_BASE: u32 = 100;
/// Value references of the special parameters.
pub const VR_CASE: u32 = 1;
pub const VR_SCENARIO_FILE: u32 = 2;
pub const VR_GRAVITY_FIELD: u32 = 3;
pub const VR_EPHEMERIS_KERNELS: u32 = 4;
pub const VR_INTERNAL_LOADS: u32 = 59;
/// Value reference of the first parameter of the scheduled loads: `loads[k]` field j
/// (0..3 value X/Y/Z, 3 start, 4 end) is `LOAD_VR_BASE + 10 k + j`, k < [`MAX_LOAD_PARAMETERS`].
pub const LOAD_VR_BASE: u32 = 200;
/// Number of scheduled loads (`loads[0..]`) that have parameters.
pub const MAX_LOAD_PARAMETERS: usize = 4;
const LOAD_FIELDS: [&str; 5] = ["Value_X", "Value_Y", "Value_Z", "Start_s", "End_s"];
/// DefaultExperiment of the generated model description.
pub const DEFAULT_STOP_TIME: f64 = 28_800.0;
pub const DEFAULT_STEP: f64 = 60.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// Causality of a variable: the shared FMI layer's (one definition for both FMUs).
pub use fmi2_export::component::Causality;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Set before the end of initialization only.
    Fixed,
    Continuous,
}

impl Variability {
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Continuous => "continuous",
        }
    }
}

/// A value of any FMI type.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// How a variable reads and writes its value.
#[derive(Clone, Copy)]
pub enum Access {
    /// Output column `all_columns()[i]`.
    Output(usize),
    /// External input k: 0..3 body force, 3..6 body torque, 6..9 J2000 force.
    Input(usize),
    /// A real scenario value.
    Real {
        get: fn(&Scenario) -> f64,
        set: fn(&mut Scenario, f64),
    },
    /// An integer scenario value; `set` rejects out-of-range values.
    Integer {
        get: fn(&Scenario) -> i32,
        set: fn(&mut Scenario, i32) -> Result<(), String>,
    },
    /// A boolean scenario switch.
    Boolean {
        get: fn(&Scenario) -> bool,
        set: fn(&mut Scenario, bool),
    },
    /// The `case` string parameter.
    Case,
    /// The `scenarioFile` string parameter.
    ScenarioFile,
    /// The `gravityField` string parameter: the scenario's `gravity.field`.
    GravityField,
    /// The `ephemerisKernels` string parameter (SPICE kernel list or meta-kernel).
    EphemerisKernels,
    /// The `internalLoads` boolean parameter.
    InternalLoads,
    /// A real parameter of the scenario's scheduled load `loads[k]`: field 0..3 value X/Y/Z,
    /// 3 start time, 4 end time. Setting it on a scenario without `loads[k]` is an error naming
    /// the parameter; reading it there gives 0 (its start value: masters read every parameter).
    Load { k: usize, field: usize },
}

/// One FMI scalar variable.
#[derive(Clone)]
pub struct Variable {
    pub vr: u32,
    pub name: &'static str,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub unit: Option<&'static str>,
    pub description: &'static str,
    pub access: Access,
}

impl Variable {
    /// The declared start value (none for outputs).
    pub fn start(&self) -> Option<Value> {
        let sc = default_scenario();
        match self.access {
            Access::Output(_) => None,
            Access::Input(_) => Some(Value::Real(0.0)),
            Access::Real { get, .. } => Some(Value::Real(get(sc))),
            Access::Integer { get, .. } => Some(Value::Integer(get(sc))),
            Access::Boolean { get, .. } => Some(Value::Boolean(get(sc))),
            Access::Case => Some(Value::String(DEFAULT_CASE.into())),
            Access::ScenarioFile => Some(Value::String(String::new())),
            Access::GravityField => Some(Value::String(sc.gravity.field.clone())),
            Access::EphemerisKernels => Some(Value::String(String::new())),
            Access::InternalLoads => Some(Value::Boolean(true)),
            // The default case has no loads: 0 stands for "the selected scenario's value".
            Access::Load { k, field } => Some(Value::Real(load_get(sc, k, field).unwrap_or(0.0))),
        }
    }
}

fn default_scenario() -> &'static Scenario {
    static SC: OnceLock<Scenario> = OnceLock::new();
    SC.get_or_init(|| scenario::case(DEFAULT_CASE).expect("the default case is valid"))
}

/// Names of the external inputs, in `ExternalInputs` order.
pub const INPUT_NAMES: [(&str, &str, &str); 9] = [
    (
        "forceBody_N_X",
        "N",
        "External force through the CoM, body X",
    ),
    (
        "forceBody_N_Y",
        "N",
        "External force through the CoM, body Y",
    ),
    (
        "forceBody_N_Z",
        "N",
        "External force through the CoM, body Z",
    ),
    (
        "torqueBody_Nm_X",
        "N.m",
        "External torque about the CoM, body X",
    ),
    (
        "torqueBody_Nm_Y",
        "N.m",
        "External torque about the CoM, body Y",
    ),
    (
        "torqueBody_Nm_Z",
        "N.m",
        "External torque about the CoM, body Z",
    ),
    (
        "forceEi_N_X",
        "N",
        "External force through the CoM, J2000 X",
    ),
    (
        "forceEi_N_Y",
        "N",
        "External force through the CoM, J2000 Y",
    ),
    (
        "forceEi_N_Z",
        "N",
        "External force through the CoM, J2000 Z",
    ),
];

macro_rules! real_param {
    ($vr:expr, $name:literal, $unit:literal, $desc:literal, |$s:ident| $place:expr) => {
        Variable {
            vr: $vr,
            name: $name,
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some($unit),
            description: $desc,
            access: Access::Real {
                get: |$s: &Scenario| $place,
                set: |$s: &mut Scenario, v: f64| $place = v,
            },
        }
    };
}

macro_rules! bool_param {
    ($vr:expr, $name:literal, $desc:literal, |$s:ident| $place:expr) => {
        Variable {
            vr: $vr,
            name: $name,
            ty: VarType::Boolean,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: None,
            description: $desc,
            access: Access::Boolean {
                get: |$s: &Scenario| $place,
                set: |$s: &mut Scenario, v: bool| $place = v,
            },
        }
    };
}

/// A non-negative integer parameter stored as a `usize` scenario field.
macro_rules! count_param {
    ($vr:expr, $name:literal, $desc:literal, |$s:ident| $place:expr) => {
        Variable {
            vr: $vr,
            name: $name,
            ty: VarType::Integer,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: None,
            description: $desc,
            access: Access::Integer {
                get: |$s: &Scenario| $place as i32,
                set: |$s: &mut Scenario, v: i32| {
                    if v < 0 {
                        return Err(format!(concat!($name, " must be >= 0, got {}"), v));
                    }
                    $place = v as usize;
                    Ok(())
                },
            },
        }
    };
}

fn inertia_set(s: &mut Scenario, i: usize, j: usize, v: f64) {
    s.vehicle.inertia_kg_m2[i][j] = v;
    s.vehicle.inertia_kg_m2[j][i] = v;
}

/// Component i (W, X, Y, Z) of the initial attitude quaternion J2000 → body: the scenario's
/// quaternion, or the one its Euler angles give at the initial state.
fn quaternion_get(s: &Scenario, i: usize) -> f64 {
    let q = match s.attitude.quaternion_inertial_to_body {
        Some(q) => q,
        None => {
            let q = Quat::from_transform(&initial_attitude_state(s).0);
            [q.s, q.v.x, q.v.y, q.v.z]
        }
    };
    q[i]
}

/// Sets component i of the initial quaternion. The first component set replaces the Euler
/// attitude by its quaternion; a quaternion admits only rates w.r.t. the inertial frame, so a
/// rate relative to LVLH becomes the body rate w.r.t. inertial it gives at the initial state
/// (the same initial motion).
fn quaternion_set(s: &mut Scenario, i: usize, v: f64) {
    if s.attitude.quaternion_inertial_to_body.is_none() {
        let (t, w) = initial_attitude_state(s);
        let q = Quat::from_transform(&t);
        if !matches!(
            s.attitude.rate,
            InitialRate::InertialBody | InitialRate::InertialZero
        ) {
            s.attitude.rate_wrt_inertial_body_deg_s = [w.x, w.y, w.z].map(f64::to_degrees);
            s.attitude.rate = InitialRate::InertialBody;
        }
        s.attitude.quaternion_inertial_to_body = Some([q.s, q.v.x, q.v.y, q.v.z]);
    }
    if let Some(q) = s.attitude.quaternion_inertial_to_body.as_mut() {
        q[i] = v;
    }
}

/// Component i of the initial body rate w.r.t. the inertial frame, body axes, deg/s (whatever
/// the scenario's rate mode: the rate it gives at the initial state).
fn body_rate_get(s: &Scenario, i: usize) -> f64 {
    if s.attitude.rate == InitialRate::InertialBody {
        s.attitude.rate_wrt_inertial_body_deg_s[i]
    } else {
        initial_attitude_state(s).1[i].to_degrees()
    }
}

/// Sets component i of the initial body rate w.r.t. inertial (deg/s): the rate mode becomes
/// `inertial-body`, the other components keep the rate the scenario gave.
fn body_rate_set(s: &mut Scenario, i: usize, v: f64) {
    if s.attitude.rate != InitialRate::InertialBody {
        let w = initial_attitude_state(s).1;
        s.attitude.rate_wrt_inertial_body_deg_s = [w.x, w.y, w.z].map(f64::to_degrees);
        s.attitude.rate = InitialRate::InertialBody;
    }
    s.attitude.rate_wrt_inertial_body_deg_s[i] = v;
}

fn load_missing(s: &Scenario, k: usize, field: usize) -> String {
    format!(
        "{} sets loads[{k}], but scenario '{}' has {} scheduled load(s)",
        load_name(k, field),
        s.name,
        s.loads.len()
    )
}

/// The name of the parameter of `loads[k]` field `field`.
pub fn load_name(k: usize, field: usize) -> String {
    format!("load{k}{}", LOAD_FIELDS[field])
}

/// Field `field` of `loads[k]` (value X/Y/Z, start, end).
pub fn load_get(s: &Scenario, k: usize, field: usize) -> Result<f64, String> {
    let l = s.loads.get(k).ok_or_else(|| load_missing(s, k, field))?;
    Ok(match field {
        0..=2 => l.value[field],
        3 => l.start_s,
        _ => l.end_s,
    })
}

/// Sets field `field` of `loads[k]`; an error when the scenario has no `loads[k]`.
pub fn load_set(s: &mut Scenario, k: usize, field: usize, v: f64) -> Result<(), String> {
    if k >= s.loads.len() {
        return Err(load_missing(s, k, field));
    }
    let l = &mut s.loads[k];
    match field {
        0..=2 => l.value[field] = v,
        3 => l.start_s = v,
        _ => l.end_s = v,
    }
    Ok(())
}

fn build_table() -> Vec<Variable> {
    let mut t = vec![
        Variable {
            vr: VR_CASE,
            name: "case",
            ty: VarType::String,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: None,
            description: "Embedded NESC case id (e.g. 2, 3B, 9D); ignored when scenarioFile is set",
            access: Access::Case,
        },
        Variable {
            vr: VR_SCENARIO_FILE,
            name: "scenarioFile",
            ty: VarType::String,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: None,
            description: "Path of a scenario TOML file; overrides case when non-empty",
            access: Access::ScenarioFile,
        },
        Variable {
            vr: VR_GRAVITY_FIELD,
            name: "gravityField",
            ty: VarType::String,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: None,
            description: "ICGEM gravity-field file of the spherical harmonics: a name in the FMU's resources (earth_GGM05C.gfc, the reference's; earth_GEMT1.gfc, the originating paper's; earth_EGM2008_120.gfc) or an absolute path (overrides the scenario when set)",
            access: Access::GravityField,
        },
        Variable {
            vr: VR_EPHEMERIS_KERNELS,
            name: "ephemerisKernels",
            ty: VarType::String,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: None,
            description: "SPICE kernels for the Sun and Moon (SPK, binary PCK, or a meta-kernel), separated by commas or semicolons, relative names in the FMU resources; replaces the scenario's third_body.kernels when non-empty",
            access: Access::EphemerisKernels,
        },
        real_param!(10, "initialPositionEi_m_X", "m", "Initial CoM position, J2000, X (overrides the scenario when set)", |s| s.orbit.position_j2000_m[0]),
        real_param!(11, "initialPositionEi_m_Y", "m", "Initial CoM position, J2000, Y (overrides the scenario when set)", |s| s.orbit.position_j2000_m[1]),
        real_param!(12, "initialPositionEi_m_Z", "m", "Initial CoM position, J2000, Z (overrides the scenario when set)", |s| s.orbit.position_j2000_m[2]),
        real_param!(13, "initialVelocityEi_m_s_X", "m/s", "Initial CoM velocity, J2000, X (overrides the scenario when set)", |s| s.orbit.velocity_j2000_m_s[0]),
        real_param!(14, "initialVelocityEi_m_s_Y", "m/s", "Initial CoM velocity, J2000, Y (overrides the scenario when set)", |s| s.orbit.velocity_j2000_m_s[1]),
        real_param!(15, "initialVelocityEi_m_s_Z", "m/s", "Initial CoM velocity, J2000, Z (overrides the scenario when set)", |s| s.orbit.velocity_j2000_m_s[2]),
        real_param!(16, "initialEulerLvlh_deg_Roll", "deg", "Initial roll relative to LVLH (overrides the scenario when set)", |s| s.attitude.roll_deg),
        real_param!(17, "initialEulerLvlh_deg_Pitch", "deg", "Initial pitch relative to LVLH (overrides the scenario when set)", |s| s.attitude.pitch_deg),
        real_param!(18, "initialEulerLvlh_deg_Yaw", "deg", "Initial yaw relative to LVLH (overrides the scenario when set)", |s| s.attitude.yaw_deg),
        real_param!(20, "mass_kg", "kg", "Vehicle mass (overrides the scenario when set)", |s| s.vehicle.mass_kg),
        real_param!(21, "cmStructural_m_X", "m", "Centre of mass in the structural frame, X (overrides the scenario when set)", |s| s.vehicle.cm_structural_m[0]),
        real_param!(22, "cmStructural_m_Y", "m", "Centre of mass in the structural frame, Y (overrides the scenario when set)", |s| s.vehicle.cm_structural_m[1]),
        real_param!(23, "cmStructural_m_Z", "m", "Centre of mass in the structural frame, Z (overrides the scenario when set)", |s| s.vehicle.cm_structural_m[2]),
        real_param!(24, "inertia_kg_m2_XX", "kg.m2", "Inertia about the CoM, structural axes, XX (overrides the scenario when set)", |s| s.vehicle.inertia_kg_m2[0][0]),
        real_param!(25, "inertia_kg_m2_YY", "kg.m2", "Inertia about the CoM, structural axes, YY (overrides the scenario when set)", |s| s.vehicle.inertia_kg_m2[1][1]),
        real_param!(26, "inertia_kg_m2_ZZ", "kg.m2", "Inertia about the CoM, structural axes, ZZ (overrides the scenario when set)", |s| s.vehicle.inertia_kg_m2[2][2]),
        Variable {
            vr: 27,
            name: "inertia_kg_m2_XY",
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some("kg.m2"),
            description: "Inertia about the CoM, structural axes, XY = YX (overrides the scenario when set)",
            access: Access::Real {
                get: |s| s.vehicle.inertia_kg_m2[0][1],
                set: |s, v| inertia_set(s, 0, 1, v),
            },
        },
        Variable {
            vr: 28,
            name: "inertia_kg_m2_XZ",
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some("kg.m2"),
            description: "Inertia about the CoM, structural axes, XZ = ZX (overrides the scenario when set)",
            access: Access::Real {
                get: |s| s.vehicle.inertia_kg_m2[0][2],
                set: |s, v| inertia_set(s, 0, 2, v),
            },
        },
        Variable {
            vr: 29,
            name: "inertia_kg_m2_YZ",
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some("kg.m2"),
            description: "Inertia about the CoM, structural axes, YZ = ZY (overrides the scenario when set)",
            access: Access::Real {
                get: |s| s.vehicle.inertia_kg_m2[1][2],
                set: |s, v| inertia_set(s, 1, 2, v),
            },
        },
        real_param!(30, "integrationStep_s", "s", "Integration step (RK4) or maximum step (adaptive). RK4: a doStep that is a multiple of it takes that many steps; any other doStep of at least one step takes full steps and a final partial step landing on the communication point (overrides the scenario when set)", |s| s.integrator.step_s),
        Variable {
            vr: 40,
            name: "gravityDegree",
            ty: VarType::Integer,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: None,
            description: "Spherical-harmonic degree of the Earth's gravity field; 0 = point mass (overrides the scenario when set)",
            access: Access::Integer {
                get: |s| match s.gravity.model {
                    GravityModelKind::PointMass => 0,
                    GravityModelKind::SphericalHarmonics => s.gravity.degree as i32,
                },
                set: |s, v| {
                    if v < 0 {
                        return Err(format!("gravityDegree must be >= 0, got {v}"));
                    }
                    s.gravity.degree = v as usize;
                    s.gravity.model = if v == 0 {
                        GravityModelKind::PointMass
                    } else {
                        GravityModelKind::SphericalHarmonics
                    };
                    Ok(())
                },
            },
        },
        Variable {
            vr: 41,
            name: "gravityOrder",
            ty: VarType::Integer,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: None,
            description: "Spherical-harmonic order of the Earth's gravity field (<= degree) (overrides the scenario when set)",
            access: Access::Integer {
                get: |s| match s.gravity.model {
                    GravityModelKind::PointMass => 0,
                    GravityModelKind::SphericalHarmonics => s.gravity.order as i32,
                },
                set: |s, v| {
                    if v < 0 {
                        return Err(format!("gravityOrder must be >= 0, got {v}"));
                    }
                    s.gravity.order = v as usize;
                    Ok(())
                },
            },
        },
        count_param!(42, "gravityGradientDegree", "Degree of the non-spherical terms in the gravity-gradient torque's tensor (<= gravityDegree; 0 = central field only, the reference's default) (overrides the scenario when set)", |s| s.gravity.gradient_degree),
        count_param!(43, "gravityGradientOrder", "Order of the non-spherical terms in the gravity-gradient torque's tensor (<= gravityGradientDegree, <= gravityOrder) (overrides the scenario when set)", |s| s.gravity.gradient_order),
        bool_param!(50, "gravityGradientTorque", "Gravity-gradient torque on the vehicle (overrides the scenario when set)", |s| s.gravity.gravity_gradient_torque),
        bool_param!(51, "sunGravity", "Third-body gravity of the Sun (overrides the scenario when set)", |s| s.third_body.sun),
        bool_param!(52, "moonGravity", "Third-body gravity of the Moon (overrides the scenario when set)", |s| s.third_body.moon),
        bool_param!(53, "drag", "Aerodynamic drag (needs the scenario's atmosphere) (overrides the scenario when set)", |s| s.drag.enabled),
        real_param!(31, "dragCoefficient", "1", "Drag coefficient Cd (needs drag on) (overrides the scenario when set)", |s| s.drag.cd),
        real_param!(32, "dragArea_m2", "m2", "Drag reference area (needs drag on) (overrides the scenario when set)", |s| s.drag.area_m2),
        real_param!(33, "metF107", "1", "MET atmosphere: solar flux F10.7, solar flux units (overrides the scenario when set)", |s| s.atmosphere.f107),
        real_param!(34, "metF107Avg", "1", "MET atmosphere: 81-day mean of F10.7, solar flux units (overrides the scenario when set)", |s| s.atmosphere.f107_avg),
        real_param!(35, "metAp", "1", "MET atmosphere: geomagnetic index Ap (overrides the scenario when set)", |s| s.atmosphere.ap),
        Variable {
            vr: 60,
            name: "initialQuaternionEiToBody_W",
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some("1"),
            description: "Initial attitude quaternion J2000 to body (Hamilton, scalar first), W; replaces the Euler attitude when set (set all four: a unit quaternion) and makes the initial rate the body rate w.r.t. inertial (overrides the scenario when set)",
            access: Access::Real {
                get: |s| quaternion_get(s, 0),
                set: |s, v| quaternion_set(s, 0, v),
            },
        },
        Variable {
            vr: 61,
            name: "initialQuaternionEiToBody_X",
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some("1"),
            description: "Initial attitude quaternion J2000 to body (Hamilton, scalar first), X; replaces the Euler attitude when set (set all four: a unit quaternion) and makes the initial rate the body rate w.r.t. inertial (overrides the scenario when set)",
            access: Access::Real {
                get: |s| quaternion_get(s, 1),
                set: |s, v| quaternion_set(s, 1, v),
            },
        },
        Variable {
            vr: 62,
            name: "initialQuaternionEiToBody_Y",
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some("1"),
            description: "Initial attitude quaternion J2000 to body (Hamilton, scalar first), Y; replaces the Euler attitude when set (set all four: a unit quaternion) and makes the initial rate the body rate w.r.t. inertial (overrides the scenario when set)",
            access: Access::Real {
                get: |s| quaternion_get(s, 2),
                set: |s, v| quaternion_set(s, 2, v),
            },
        },
        Variable {
            vr: 63,
            name: "initialQuaternionEiToBody_Z",
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some("1"),
            description: "Initial attitude quaternion J2000 to body (Hamilton, scalar first), Z; replaces the Euler attitude when set (set all four: a unit quaternion) and makes the initial rate the body rate w.r.t. inertial (overrides the scenario when set)",
            access: Access::Real {
                get: |s| quaternion_get(s, 3),
                set: |s, v| quaternion_set(s, 3, v),
            },
        },
        Variable {
            vr: 64,
            name: "initialBodyRateWrtEi_deg_s_X",
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some("deg/s"),
            description: "Initial body angular velocity w.r.t. J2000, body axes, X, deg/s (rate mode inertial-body; the other components keep the scenario's initial rate) (overrides the scenario when set)",
            access: Access::Real {
                get: |s| body_rate_get(s, 0),
                set: |s, v| body_rate_set(s, 0, v),
            },
        },
        Variable {
            vr: 65,
            name: "initialBodyRateWrtEi_deg_s_Y",
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some("deg/s"),
            description: "Initial body angular velocity w.r.t. J2000, body axes, Y, deg/s (rate mode inertial-body; the other components keep the scenario's initial rate) (overrides the scenario when set)",
            access: Access::Real {
                get: |s| body_rate_get(s, 1),
                set: |s, v| body_rate_set(s, 1, v),
            },
        },
        Variable {
            vr: 66,
            name: "initialBodyRateWrtEi_deg_s_Z",
            ty: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: Some("deg/s"),
            description: "Initial body angular velocity w.r.t. J2000, body axes, Z, deg/s (rate mode inertial-body; the other components keep the scenario's initial rate) (overrides the scenario when set)",
            access: Access::Real {
                get: |s| body_rate_get(s, 2),
                set: |s, v| body_rate_set(s, 2, v),
            },
        },
        Variable {
            vr: VR_INTERNAL_LOADS,
            name: "internalLoads",
            ty: VarType::Boolean,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            unit: None,
            description: "Apply the scenario's scheduled loads internally; false drops them so a master applies them through the inputs",
            access: Access::InternalLoads,
        },
    ];
    for k in 0..MAX_LOAD_PARAMETERS {
        for field in 0..LOAD_FIELDS.len() {
            let what = match field {
                0..=2 => format!(
                    "value {} (N or N.m in the load's frame)",
                    ["X", "Y", "Z"][field]
                ),
                3 => "start time, s".into(),
                _ => "end time, s".into(),
            };
            t.push(Variable {
                vr: LOAD_VR_BASE + 10 * k as u32 + field as u32,
                // The table is built once (OnceLock): the names live as long as the process.
                name: Box::leak(load_name(k, field).into_boxed_str()),
                ty: VarType::Real,
                causality: Causality::Parameter,
                variability: Variability::Fixed,
                unit: match field {
                    0..=2 => None,
                    _ => Some("s"),
                },
                description: Box::leak(
                    format!(
                        "Scheduled load loads[{k}] of the scenario: {what}; setting it on a scenario with fewer loads is an error (overrides the scenario when set)"
                    )
                    .into_boxed_str(),
                ),
                access: Access::Load { k, field },
            });
        }
    }
    for (k, (name, unit, desc)) in INPUT_NAMES.iter().enumerate() {
        t.push(Variable {
            vr: INPUT_VR_BASE + k as u32,
            name,
            ty: VarType::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            unit: Some(unit),
            description: desc,
            access: Access::Input(k),
        });
    }
    // The Earth columns, then the lunar ones (value references after the Earth ones, so the
    // Earth outputs keep theirs).
    for (i, c) in all_columns().enumerate() {
        if c.name == "time" {
            continue;
        }
        t.push(Variable {
            vr: OUTPUT_VR_BASE + i as u32,
            name: c.name,
            ty: VarType::Real,
            causality: Causality::Output,
            variability: Variability::Continuous,
            unit: Some(c.unit),
            description: c.description,
            access: Access::Output(i),
        });
    }
    t
}

/// The variable table, in modelDescription order.
pub fn variables() -> &'static [Variable] {
    static T: OnceLock<Vec<Variable>> = OnceLock::new();
    T.get_or_init(build_table)
}

/// The variable of a value reference and type.
pub fn by_vr(vr: u32, ty: VarType) -> Option<&'static Variable> {
    by_vr_any(vr).filter(|v| v.ty == ty)
}

/// The variable of a value reference, any type. Every fmi2Get/Set of every value reference
/// comes through here, so it is a table lookup, not a search (value references are unique
/// and below ~1 100).
pub fn by_vr_any(vr: u32) -> Option<&'static Variable> {
    static INDEX: OnceLock<Vec<Option<u16>>> = OnceLock::new();
    let index = INDEX.get_or_init(|| {
        let vars = variables();
        let n = vars.iter().map(|v| v.vr as usize + 1).max().unwrap_or(0);
        let mut index = vec![None; n];
        for (i, v) in vars.iter().enumerate() {
            index[v.vr as usize] = Some(i as u16);
        }
        index
    });
    let i = (*index.get(vr as usize)?)?;
    Some(&variables()[i as usize])
}

/// Applies parameter overrides (value references of scenario-value parameters, in value-reference
/// order) and the `internalLoads` switch to a base scenario, then validates it.
pub fn apply_overrides(
    mut sc: Scenario,
    overrides: &BTreeMap<u32, Value>,
    internal_loads: bool,
) -> Result<Scenario, String> {
    for (vr, val) in overrides {
        let v = by_vr_any(*vr).ok_or_else(|| format!("unknown value reference {vr}"))?;
        match (v.access, val) {
            (Access::Real { set, .. }, Value::Real(x)) => set(&mut sc, *x),
            (Access::Integer { set, .. }, Value::Integer(x)) => {
                set(&mut sc, *x).map_err(|e| format!("{}: {e}", v.name))?
            }
            (Access::Boolean { set, .. }, Value::Boolean(x)) => set(&mut sc, *x),
            (Access::GravityField, Value::String(x)) => sc.gravity.field = x.clone(),
            (Access::Load { k, field }, Value::Real(x)) => load_set(&mut sc, k, field, *x)?,
            _ => return Err(format!("{} cannot take the value {val:?}", v.name)),
        }
    }
    if !internal_loads {
        sc.loads.clear();
    }
    sc.validate().map_err(|e| e.to_string())?;
    Ok(sc)
}

// ---------------------------------------------------------------------------------------------
// modelDescription.xml (the shared writer of fmi2-export)

/// Log categories the FMU declares (and accepts in `fmi2SetDebugLogging`).
pub use fmi2_export::LOG_CATEGORIES;

fn unit_definitions() -> Vec<xml::Unit> {
    let u = |name, kg, m, s, k, rad, factor| xml::unit(name, [kg, m, s, k, rad], factor);
    vec![
        u("1", 0, 0, 0, 0, 0, None),
        u("s", 0, 0, 1, 0, 0, None),
        u("m", 0, 1, 0, 0, 0, None),
        u("m/s", 0, 1, -1, 0, 0, None),
        u("m2", 0, 2, 0, 0, 0, None),
        u("m/s2", 0, 1, -2, 0, 0, None),
        u("kg", 1, 0, 0, 0, 0, None),
        u("kg/m3", 1, -3, 0, 0, 0, None),
        u("kg.m2", 1, 2, 0, 0, 0, None),
        u("N", 1, 1, -2, 0, 0, None),
        u("N.m", 1, 2, -2, 0, 0, None),
        u("K", 0, 0, 0, 1, 0, None),
        u("rad", 0, 0, 0, 0, 1, None),
        u("rad/s", 0, 0, -1, 0, 1, None),
        u("deg", 0, 0, 0, 0, 1, Some(std::f64::consts::PI / 180.0)),
        u("deg/s", 0, 0, -1, 0, 1, Some(std::f64::consts::PI / 180.0)),
    ]
}

fn xml_with_guid(guid: &str) -> String {
    let vars = variables();
    let md = xml::ModelDescription {
        fmi_version: "2.0",
        model_name: "SixDof",
        guid: guid.to_string(),
        description: "Verified 6-DOF spacecraft dynamics of the NESC orbital check cases",
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: format!("sixdof {}", env!("CARGO_PKG_VERSION")),
        naming: "flat",
        event_indicators: 0,
        co_simulation: xml::CoSimulation::standard(MODEL_IDENTIFIER),
        units: xml::UnitDefinitions {
            units: unit_definitions(),
        },
        log_categories: xml::LogCategories::standard(),
        default_experiment: xml::DefaultExperiment {
            start: 0.0,
            stop: DEFAULT_STOP_TIME,
            step: DEFAULT_STEP,
        },
        model_variables: xml::ModelVariables {
            vars: vars
                .iter()
                .map(|v| {
                    let start = v.start();
                    xml::ScalarVariable {
                        name: v.name,
                        vr: v.vr,
                        description: v.description,
                        causality: v.causality.name(),
                        variability: v.variability.name(),
                        initial: v.causality.initial(),
                        ty: match (v.ty, start) {
                            (VarType::Real, Some(Value::Real(x))) => xml::TypeXml::Real {
                                unit: v.unit,
                                start: Some(x),
                            },
                            (VarType::Real, _) => xml::TypeXml::Real {
                                unit: v.unit,
                                start: None,
                            },
                            (VarType::Integer, Some(Value::Integer(x))) => {
                                xml::TypeXml::Integer { start: Some(x) }
                            }
                            (VarType::Boolean, Some(Value::Boolean(x))) => {
                                xml::TypeXml::Boolean { start: Some(x) }
                            }
                            (VarType::String, Some(Value::String(x))) => {
                                xml::TypeXml::String { start: Some(x) }
                            }
                            (ty, s) => unreachable!("{}: start {s:?} for {ty:?}", v.name),
                        },
                    }
                })
                .collect(),
        },
        model_structure: xml::ModelStructure::outputs(&Causality::output_indices(
            vars.iter().map(|v| v.causality),
        )),
    };
    xml::write(&md)
}

static DESCRIPTION: xml::GuidedDescription = xml::GuidedDescription::new(xml_with_guid);

/// The GUID: a hash of the model description (variable table, capabilities, units) with a
/// placeholder GUID, so any change to the interface changes it, and nothing else does.
pub fn guid() -> &'static str {
    DESCRIPTION.guid()
}

/// The complete `modelDescription.xml`.
pub fn model_description_xml() -> String {
    DESCRIPTION.xml()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_and_names_are_unique() {
        let vars = variables();
        let mut vrs: Vec<u32> = vars.iter().map(|v| v.vr).collect();
        vrs.sort();
        vrs.dedup();
        assert_eq!(vrs.len(), vars.len());
        let mut names: Vec<&str> = vars.iter().map(|v| v.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), vars.len());
    }

    #[test]
    fn every_output_column_but_time_is_an_output() {
        let outs: Vec<&str> = variables()
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.name)
            .collect();
        let cols: Vec<&str> = crate::sim::outputs::all_columns()
            .skip(1)
            .map(|c| c.name)
            .collect();
        assert_eq!(outs, cols);
    }

    #[test]
    fn guid_is_deterministic_and_in_the_xml() {
        let x = model_description_xml();
        assert!(x.contains(guid()));
        assert_eq!(x, model_description_xml());
    }

    #[test]
    fn overrides_apply_in_order() {
        let mut o = BTreeMap::new();
        o.insert(20, Value::Real(1234.0));
        o.insert(27, Value::Real(-1.0));
        let sc = apply_overrides(scenario::case("9D").unwrap(), &o, false).unwrap();
        assert_eq!(sc.vehicle.mass_kg, 1234.0);
        assert_eq!(sc.vehicle.inertia_kg_m2[1][0], -1.0);
        assert!(sc.loads.is_empty());
    }

    #[test]
    fn gradient_degree_parameters_reach_the_scenario_and_are_validated() {
        let set = |deg: i32, ord: i32| {
            let o = BTreeMap::from([(42, Value::Integer(deg)), (43, Value::Integer(ord))]);
            apply_overrides(scenario::case("FULL").unwrap(), &o, true)
        };
        let sc = set(8, 8).unwrap();
        assert_eq!(
            (sc.gravity.gradient_degree, sc.gravity.gradient_order),
            (8, 8)
        );
        let err = set(-1, 0).unwrap_err();
        assert!(err.contains("gravityGradientDegree must be >= 0"), "{err}");
        let err = set(9, 2).unwrap_err();
        assert!(err.contains("exceed the field's degree/order 8×8"), "{err}");
    }

    #[test]
    fn value_reference_index_agrees_with_the_table() {
        for v in variables() {
            assert!(std::ptr::eq(by_vr_any(v.vr).unwrap(), v), "{}", v.name);
            assert!(std::ptr::eq(by_vr(v.vr, v.ty).unwrap(), v), "{}", v.name);
        }
        let used: Vec<u32> = variables().iter().map(|v| v.vr).collect();
        for vr in (0..2_000).filter(|vr| !used.contains(vr)) {
            assert!(by_vr_any(vr).is_none(), "vr {vr}");
        }
        assert!(by_vr_any(u32::MAX).is_none());
    }
}
