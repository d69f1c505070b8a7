//! Example GN&C flight software for the closed loop with the dynamics FMU: an LVLH-hold
//! attitude controller ([`control`]) packaged as an FMI 2.0 co-simulation model on the
//! workspace's shared export layer (`fmi2-export`). `gnc-controller-fmu` is its cdylib and
//! `cargo run --release -p fmu-build` packages it as `target/fmu/GncController.fmu`.
//!
//! Interface (names chosen so the connections are name-to-name with `SixDof.fmu`):
//! * inputs: `q_eiToBody_s/x/y/z`, `bodyAngularVelocityWrtEi_rad_s_Roll/Y/Z`,
//!   `eiPosition_m_X/Y/Z`, `eiVelocity_m_s_X/Y/Z` (the dynamics outputs);
//! * outputs: `torqueBody_Nm_X/Y/Z` (the dynamics inputs), `pointingError_deg`,
//!   `rateErrorBody_rad_s_X/Y/Z`, `saturated`;
//! * parameters: `kp_Nm_rad`, `kd_Nms_rad`, `torqueLimit_Nm`, `saturate`,
//!   `feedForward`, `inertia_kg_m2_XX/YY/ZZ/XY/XZ/YZ`.
//!
//! The outputs are a function of the inputs at the same communication point (direct
//! feedthrough, no internal state): a master sets the inputs from the dynamics outputs at
//! `t_k`, reads the torque and applies it to the dynamics over `[t_k, t_k+1]` (a zero-order
//! hold, as FMI 2.0 holds inputs over a step). `fmi2DoStep` only advances the clock.

pub mod control;

use control::{control_checked, Command, Gains, Measurements};
use fmi2_export::component::{model_variables, Causality, Model, Start, VarSpec};
use fmi2_export::xml;
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// `modelIdentifier`: the library is `binaries/<platform>/GncController.so`.
pub const MODEL_IDENTIFIER: &str = "GncController";
/// DefaultExperiment (the closed-loop scenario `cases/closed-loop.toml` runs 2 h at 1 s).
pub const DEFAULT_STOP_TIME: f64 = 7200.0;
pub const DEFAULT_STEP: f64 = 1.0;

/// Value references: parameters 1.., inputs 100.., outputs 1000...
pub const VR_KP: u32 = 1;
pub const VR_KD: u32 = 2;
pub const VR_TORQUE_LIMIT: u32 = 3;
pub const VR_SATURATE: u32 = 4;
pub const VR_FEED_FORWARD: u32 = 5;
pub const VR_INERTIA_BASE: u32 = 10;
pub const VR_INPUT_BASE: u32 = 100;
pub const VR_OUTPUT_BASE: u32 = 1000;
pub const VR_POINTING_ERROR: u32 = 1003;
pub const VR_RATE_ERROR_BASE: u32 = 1004;
pub const VR_SATURATED: u32 = 1007;
pub const VR_MEASUREMENTS_VALID: u32 = 1008;

/// Input names in order: q (4), ω (3), r (3), v (3).
pub const INPUT_NAMES: [&str; 13] = [
    "q_eiToBody_s",
    "q_eiToBody_x",
    "q_eiToBody_y",
    "q_eiToBody_z",
    "bodyAngularVelocityWrtEi_rad_s_Roll",
    "bodyAngularVelocityWrtEi_rad_s_Pitch",
    "bodyAngularVelocityWrtEi_rad_s_Yaw",
    "eiPosition_m_X",
    "eiPosition_m_Y",
    "eiPosition_m_Z",
    "eiVelocity_m_s_X",
    "eiVelocity_m_s_Y",
    "eiVelocity_m_s_Z",
];
pub const TORQUE_NAMES: [&str; 3] = ["torqueBody_Nm_X", "torqueBody_Nm_Y", "torqueBody_Nm_Z"];
/// Inertia parameter names and their (row, column) in the tensor.
pub const INERTIA: [(&str, usize, usize); 6] = [
    ("inertia_kg_m2_XX", 0, 0),
    ("inertia_kg_m2_YY", 1, 1),
    ("inertia_kg_m2_ZZ", 2, 2),
    ("inertia_kg_m2_XY", 0, 1),
    ("inertia_kg_m2_XZ", 0, 2),
    ("inertia_kg_m2_YZ", 1, 2),
];

fn build_table() -> Vec<VarSpec> {
    let g = Gains::station();
    let p = |vr, name, unit, description, start| VarSpec {
        vr,
        name,
        causality: Causality::Parameter,
        unit,
        description,
        start,
    };
    let mut t = vec![
        p(
            VR_KP,
            "kp_Nm_rad",
            Some("N.m/rad"),
            "Attitude gain: torque per rad of 2·(vector part of the LVLH-to-body error quaternion)",
            Start::Real(g.kp),
        ),
        p(
            VR_KD,
            "kd_Nms_rad",
            Some("N.m.s/rad"),
            "Rate gain: torque per rad/s of body rate relative to LVLH",
            Start::Real(g.kd),
        ),
        p(
            VR_TORQUE_LIMIT,
            "torqueLimit_Nm",
            Some("N.m"),
            "Actuator limit: each torque axis is clamped to +-torqueLimit_Nm when saturate is true",
            Start::Real(g.torque_limit),
        ),
        p(
            VR_SATURATE,
            "saturate",
            None,
            "Clamp each torque axis to +-torqueLimit_Nm",
            Start::Boolean(g.saturate),
        ),
        p(
            VR_FEED_FORWARD,
            "feedForward",
            None,
            "Add the feed-forward w x (J w) + J dw_ref/dt: gyroscopic torque and LVLH-rate change (needs the vehicle inertia parameters)",
            Start::Boolean(g.feed_forward),
        ),
    ];
    for (k, (name, i, j)) in INERTIA.iter().enumerate() {
        t.push(p(
            VR_INERTIA_BASE + k as u32,
            name,
            Some("kg.m2"),
            "Vehicle inertia about the CoM, body axes, for the feed-forward (default: the NESC station)",
            Start::Real(g.inertia[*i][*j]),
        ));
    }
    let input_desc = [
        "Attitude quaternion J2000 to body, scalar (the dynamics output of the same name)",
        "Attitude quaternion J2000 to body, x (the dynamics output of the same name)",
        "Attitude quaternion J2000 to body, y (the dynamics output of the same name)",
        "Attitude quaternion J2000 to body, z (the dynamics output of the same name)",
        "Body angular velocity wrt J2000, body X (the dynamics output of the same name)",
        "Body angular velocity wrt J2000, body Y (the dynamics output of the same name)",
        "Body angular velocity wrt J2000, body Z (the dynamics output of the same name)",
        "CoM position, J2000, X (for the LVLH target)",
        "CoM position, J2000, Y (for the LVLH target)",
        "CoM position, J2000, Z (for the LVLH target)",
        "CoM velocity, J2000, X (for the LVLH target)",
        "CoM velocity, J2000, Y (for the LVLH target)",
        "CoM velocity, J2000, Z (for the LVLH target)",
    ];
    let units = [
        "1", "1", "1", "1", "rad/s", "rad/s", "rad/s", "m", "m", "m", "m/s", "m/s", "m/s",
    ];
    let lvlh = Measurements {
        q: [1.0, 0.0, 0.0, 0.0],
        ..Default::default()
    };
    let starts = [
        lvlh.q[0], lvlh.q[1], lvlh.q[2], lvlh.q[3], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ];
    for k in 0..13 {
        t.push(VarSpec {
            vr: VR_INPUT_BASE + k as u32,
            name: INPUT_NAMES[k],
            causality: Causality::Input,
            unit: Some(units[k]),
            description: input_desc[k],
            start: Start::Real(starts[k]),
        });
    }
    let o = |vr, name, unit, description, start| VarSpec {
        vr,
        name,
        causality: Causality::Output,
        unit,
        description,
        start,
    };
    for (k, axis) in ["X", "Y", "Z"].iter().enumerate() {
        t.push(o(
            VR_OUTPUT_BASE + k as u32,
            TORQUE_NAMES[k],
            Some("N.m"),
            match *axis {
                "X" => "Commanded body torque, X (connect to the dynamics input of the same name)",
                "Y" => "Commanded body torque, Y (connect to the dynamics input of the same name)",
                _ => "Commanded body torque, Z (connect to the dynamics input of the same name)",
            },
            Start::Real(0.0),
        ));
    }
    t.push(o(
        VR_POINTING_ERROR,
        "pointingError_deg",
        Some("deg"),
        "Angle between the body axes and LVLH",
        Start::Real(0.0),
    ));
    for (k, name) in [
        "rateErrorBody_rad_s_X",
        "rateErrorBody_rad_s_Y",
        "rateErrorBody_rad_s_Z",
    ]
    .iter()
    .enumerate()
    {
        t.push(o(
            VR_RATE_ERROR_BASE + k as u32,
            name,
            Some("rad/s"),
            "Body angular velocity relative to LVLH, body axes",
            Start::Real(0.0),
        ));
    }
    t.push(o(
        VR_SATURATED,
        "saturated",
        None,
        "Whether a torque axis is clamped at the limit",
        Start::Boolean(false),
    ));
    t.push(o(
        VR_MEASUREMENTS_VALID,
        "measurementsValid",
        None,
        "Whether the inputs define a command (unit quaternion; position and velocity finite, non-zero, not parallel). When false the torque is 0, pointingError_deg and rateErrorBody_* are NaN and fmi2DoStep returns fmi2Warning saying why",
        Start::Boolean(false),
    ));
    t
}

/// The variable table, in modelDescription order.
pub fn variables() -> &'static [VarSpec] {
    static T: OnceLock<Vec<VarSpec>> = OnceLock::new();
    T.get_or_init(build_table)
}

/// The controller model: parameters, the inputs held at the current communication point,
/// and the command computed from them.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Controller {
    pub gains: Gains,
    pub inputs: Measurements,
    pub command: Command,
    /// Why the inputs define no command (recomputed from the inputs, not serialized).
    #[serde(skip)]
    pub invalid: Option<String>,
}

impl Controller {
    fn update(&mut self) {
        (self.command, self.invalid) = control_checked(&self.gains, &self.inputs);
    }
}

impl Model for Controller {
    const INSTANCE_MAGIC: u64 = 0x474e_4343_5452_4c49; // "GNCCTRLI"
    const STATE_MAGIC: u64 = 0x474e_4343_5452_4c53; // "GNCCTRLS"

    fn guid() -> &'static str {
        guid()
    }
    fn variables() -> &'static [VarSpec] {
        variables()
    }
    fn new() -> Self {
        // Position and velocity zero: no LVLH frame, no command until the inputs are set.
        let mut c = Self {
            gains: Gains::station(),
            inputs: Measurements {
                q: [1.0, 0.0, 0.0, 0.0],
                ..Default::default()
            },
            command: Command::default(),
            invalid: None,
        };
        c.update();
        c
    }
    fn get_real(&self, vr: u32) -> f64 {
        let g = &self.gains;
        let i = &self.inputs;
        match vr {
            VR_KP => g.kp,
            VR_KD => g.kd,
            VR_TORQUE_LIMIT => g.torque_limit,
            v if (VR_INERTIA_BASE..VR_INERTIA_BASE + 6).contains(&v) => {
                let (_, r, c) = INERTIA[(v - VR_INERTIA_BASE) as usize];
                g.inertia[r][c]
            }
            v if (VR_INPUT_BASE..VR_INPUT_BASE + 13).contains(&v) => {
                let k = (v - VR_INPUT_BASE) as usize;
                match k {
                    0..=3 => i.q[k],
                    4..=6 => i.w[k - 4],
                    7..=9 => i.r[k - 7],
                    _ => i.v[k - 10],
                }
            }
            v if (VR_OUTPUT_BASE..VR_OUTPUT_BASE + 3).contains(&v) => {
                self.command.torque[(v - VR_OUTPUT_BASE) as usize]
            }
            VR_POINTING_ERROR => self.command.pointing_error_deg,
            v if (VR_RATE_ERROR_BASE..VR_RATE_ERROR_BASE + 3).contains(&v) => {
                self.command.rate_error[(v - VR_RATE_ERROR_BASE) as usize]
            }
            _ => unreachable!("real vr {vr} checked by the component"),
        }
    }
    fn set_real(&mut self, vr: u32, x: f64) {
        let g = &mut self.gains;
        let i = &mut self.inputs;
        match vr {
            VR_KP => g.kp = x,
            VR_KD => g.kd = x,
            VR_TORQUE_LIMIT => g.torque_limit = x,
            v if (VR_INERTIA_BASE..VR_INERTIA_BASE + 6).contains(&v) => {
                let (_, r, c) = INERTIA[(v - VR_INERTIA_BASE) as usize];
                g.inertia[r][c] = x;
                g.inertia[c][r] = x;
            }
            v if (VR_INPUT_BASE..VR_INPUT_BASE + 13).contains(&v) => {
                let k = (v - VR_INPUT_BASE) as usize;
                match k {
                    0..=3 => i.q[k] = x,
                    4..=6 => i.w[k - 4] = x,
                    7..=9 => i.r[k - 7] = x,
                    _ => i.v[k - 10] = x,
                }
            }
            _ => unreachable!("settable real vr {vr} checked by the component"),
        }
    }
    fn get_boolean(&self, vr: u32) -> bool {
        match vr {
            VR_SATURATE => self.gains.saturate,
            VR_FEED_FORWARD => self.gains.feed_forward,
            VR_SATURATED => self.command.saturated,
            VR_MEASUREMENTS_VALID => self.command.valid,
            _ => unreachable!("boolean vr {vr} checked by the component"),
        }
    }
    fn set_boolean(&mut self, vr: u32, x: bool) {
        match vr {
            VR_SATURATE => self.gains.saturate = x,
            VR_FEED_FORWARD => self.gains.feed_forward = x,
            _ => unreachable!("settable boolean vr {vr} checked by the component"),
        }
    }
    /// The command follows the inputs (and gains), computed from the complete set a master
    /// wrote in one call; inputs that define no command give the safe command (zero torque,
    /// NaN errors, `measurementsValid` false).
    fn inputs_changed(&mut self) {
        self.update();
    }
    const STATE_VERSION: u32 = 2;
    fn check_restored(&self) -> Result<(), String> {
        let g = &self.gains;
        let i = &self.inputs;
        let finite = [g.kp, g.kd, g.torque_limit]
            .iter()
            .chain(g.inertia.iter().flatten())
            .chain(i.q.iter().chain(&i.w).chain(&i.r).chain(&i.v))
            .all(|x| x.is_finite());
        if !finite {
            return Err("a gain, inertia or input is not finite".into());
        }
        if (0..3).any(|r| (0..3).any(|c| g.inertia[r][c] != g.inertia[c][r])) {
            return Err("the inertia is not symmetric".into());
        }
        Ok(())
    }
    fn check_parameters(&self) -> Result<(), String> {
        let g = &self.gains;
        if !(g.kp >= 0.0 && g.kd >= 0.0) {
            return Err(format!(
                "kp_Nm_rad ({}) and kd_Nms_rad ({}) must be >= 0",
                g.kp, g.kd
            ));
        }
        if g.saturate && g.torque_limit <= 0.0 {
            return Err(format!(
                "torqueLimit_Nm must be > 0 when saturate is true, got {}",
                g.torque_limit
            ));
        }
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64) -> Result<Option<String>, String> {
        // The command is a function of the inputs, computed when they are set. Inputs that
        // define no command (e.g. zero before they are connected) hold the safe command and
        // say so: fmi2Warning with the reason, measurementsValid = false.
        Ok(self.invalid.as_ref().map(|why| {
            format!("the inputs define no command: {why}; torque 0 held, measurementsValid = false")
        }))
    }
}

fn xml_with_guid(guid: &str) -> String {
    let (model_variables, outs) = model_variables::<Controller>();
    let md = xml::ModelDescription {
        fmi_version: "2.0",
        model_name: "GncController",
        guid: guid.to_string(),
        description: "Example GN&C flight software: LVLH-hold attitude controller (quaternion-feedback PD with rate damping, gyroscopic feed-forward, actuator saturation) for SixDof.fmu",
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: format!("gnc-controller {}", env!("CARGO_PKG_VERSION")),
        naming: "flat",
        event_indicators: 0,
        co_simulation: xml::CoSimulation::standard(MODEL_IDENTIFIER),
        units: xml::UnitDefinitions {
            units: vec![
                xml::unit("1", [0, 0, 0, 0, 0], None),
                xml::unit("m", [0, 1, 0, 0, 0], None),
                xml::unit("m/s", [0, 1, -1, 0, 0], None),
                xml::unit("rad/s", [0, 0, -1, 0, 1], None),
                xml::unit("deg", [0, 0, 0, 0, 1], Some(std::f64::consts::PI / 180.0)),
                xml::unit("kg.m2", [1, 2, 0, 0, 0], None),
                xml::unit("N.m", [1, 2, -2, 0, 0], None),
                xml::unit("N.m/rad", [1, 2, -2, 0, -1], None),
                xml::unit("N.m.s/rad", [1, 2, -1, 0, -1], None),
            ],
        },
        log_categories: xml::LogCategories::standard(),
        default_experiment: xml::DefaultExperiment {
            start: 0.0,
            stop: DEFAULT_STOP_TIME,
            step: DEFAULT_STEP,
        },
        model_variables,
        model_structure: xml::ModelStructure::outputs(&outs),
    };
    xml::write(&md)
}

static DESCRIPTION: xml::GuidedDescription = xml::GuidedDescription::new(xml_with_guid);

/// The GUID (a hash of the model description, as for `SixDof.fmu`).
pub fn guid() -> &'static str {
    DESCRIPTION.guid()
}

/// The complete `modelDescription.xml` of `GncController.fmu`.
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
    fn every_real_variable_reads_back_what_was_set() {
        let mut c = Controller::new();
        for v in variables() {
            if let (Start::Real(_), Causality::Parameter | Causality::Input) =
                (v.start, v.causality)
            {
                c.set_real(v.vr, 1234.5 + v.vr as f64);
                assert_eq!(c.get_real(v.vr), 1234.5 + v.vr as f64, "{}", v.name);
            }
        }
    }

    #[test]
    fn model_description_has_the_guid() {
        let x = model_description_xml();
        assert!(x.contains(guid()));
        assert!(x.contains("modelIdentifier=\"GncController\""));
    }
}
