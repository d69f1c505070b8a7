//! A generic [`Fmi2Instance`] for models with a flat table of scalar variables: the FMI 2.0
//! co-simulation state machine, log categories, experiment setup, value-reference dispatch
//! with the causality rules (parameters before the end of initialization, inputs until
//! `fmi2Terminate`, outputs never), the communication-point check of `fmi2DoStep`, the status
//! queries and FMU state get/set/serialize (the model is `Clone + Serialize`). A model
//! implements [`Model`]; the model description comes from [`model_variables`].

use crate::{
    check_log_categories, kind_name, log_category, require_phase, xml, CallResult, Failure,
    Fmi2Instance, LogSink, Phase, Status, KIND_LAST_SUCCESSFUL_TIME, KIND_TERMINATED,
};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::ffi::CString;
use std::path::PathBuf;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }

    /// The `initial` attribute of a variable of this causality (parameters exact, outputs
    /// calculated, inputs none).
    pub fn initial(self) -> Option<&'static str> {
        match self {
            Causality::Parameter => Some("exact"),
            Causality::Output => Some("calculated"),
            Causality::Input => None,
        }
    }

    /// 1-based indices of the outputs in a list of variables' causalities (`<ModelStructure>`).
    pub fn output_indices(causalities: impl IntoIterator<Item = Causality>) -> Vec<usize> {
        causalities
            .into_iter()
            .enumerate()
            .filter(|(_, c)| *c == Causality::Output)
            .map(|(i, _)| i + 1)
            .collect()
    }
}

/// Start value (and type) of a variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    Real(f64),
    Boolean(bool),
}

/// One scalar variable of a [`Model`]. Parameters are `fixed`, real inputs and outputs
/// `continuous`, boolean ones `discrete`; outputs have no start value (`initial =
/// calculated`).
#[derive(Debug, Clone)]
pub struct VarSpec {
    pub vr: u32,
    pub name: &'static str,
    pub causality: Causality,
    pub unit: Option<&'static str>,
    pub description: &'static str,
    pub start: Start,
}

impl VarSpec {
    fn type_name(&self) -> &'static str {
        match self.start {
            Start::Real(_) => "Real",
            Start::Boolean(_) => "Boolean",
        }
    }
}

/// A co-simulation model: its variables, values by value reference, and its step.
pub trait Model: Clone + Serialize + DeserializeOwned + Send + 'static {
    /// Magic numbers of live instances and FMU states.
    const INSTANCE_MAGIC: u64;
    const STATE_MAGIC: u64;
    fn guid() -> &'static str;
    fn variables() -> &'static [VarSpec];
    /// The model with every variable at its start value.
    fn new() -> Self;
    fn get_real(&self, vr: u32) -> f64;
    fn set_real(&mut self, vr: u32, x: f64);
    fn get_boolean(&self, vr: u32) -> bool;
    fn set_boolean(&mut self, vr: u32, x: bool);
    /// Called once after an `fmi2SetReal`/`fmi2SetBoolean` call has written all its values:
    /// where a model derives outputs from its inputs, it does so here, from the complete set.
    fn inputs_changed(&mut self) {}
    /// Checks the parameters at the end of initialization (the error names the parameter).
    fn check_parameters(&self) -> Result<(), String>;
    /// Advances from `t` by `h` with the inputs held. `Ok(Some(message))`: done, with a
    /// warning (logged, the call returns fmi2Warning).
    fn do_step(&mut self, t: f64, h: f64) -> Result<Option<String>, String>;
    /// Format version of the model's serialized state (bump when its layout changes).
    const STATE_VERSION: u32 = 1;
    /// Checks a deserialized model for values the model could never have reached (the error
    /// names the value); derived quantities are recomputed from the inputs afterwards.
    fn check_restored(&self) -> Result<(), String> {
        Ok(())
    }
}

/// The `<ModelVariables>` of a model and the 1-based indices of its outputs.
pub fn model_variables<M: Model>() -> (xml::ModelVariables, Vec<usize>) {
    let vars = M::variables();
    let sv = vars
        .iter()
        .map(|v| xml::ScalarVariable {
            name: v.name,
            vr: v.vr,
            description: v.description,
            causality: v.causality.name(),
            variability: match (v.causality, v.start) {
                (Causality::Parameter, _) => "fixed",
                (_, Start::Boolean(_)) => "discrete",
                _ => "continuous",
            },
            initial: v.causality.initial(),
            ty: match (v.start, v.causality) {
                (Start::Real(_), Causality::Output) => xml::TypeXml::Real {
                    unit: v.unit,
                    start: None,
                },
                (Start::Real(x), _) => xml::TypeXml::Real {
                    unit: v.unit,
                    start: Some(x),
                },
                (Start::Boolean(_), Causality::Output) => xml::TypeXml::Boolean { start: None },
                (Start::Boolean(b), _) => xml::TypeXml::Boolean { start: Some(b) },
            },
        })
        .collect();
    let outs = Causality::output_indices(vars.iter().map(|v| v.causality));
    (xml::ModelVariables { vars: sv }, outs)
}

#[derive(Clone, Serialize, Deserialize)]
pub struct ComponentState<M> {
    pub guid: String,
    pub phase: Phase,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub time: f64,
    pub model: M,
}

/// An FMU instance of a [`Model`].
pub struct Component<M: Model> {
    magic: u64,
    pub name: String,
    sink: LogSink,
    pub logging_on: bool,
    pub categories: Vec<String>,
    pub phase: Phase,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// FMI time of the current communication point.
    pub time: f64,
    pub model: M,
    string_buf: Vec<CString>,
}

const GET_PHASES: [Phase; 5] = [
    Phase::InitializationMode,
    Phase::StepComplete,
    Phase::StepFailed,
    Phase::Terminated,
    Phase::Error,
];

const STATE_PHASES: [Phase; 6] = [
    Phase::Instantiated,
    Phase::InitializationMode,
    Phase::StepComplete,
    Phase::StepFailed,
    Phase::Terminated,
    Phase::Error,
];

impl<M: Model> Component<M> {
    pub fn new(name: &str, logging_on: bool, sink: LogSink) -> Self {
        Self {
            magic: M::INSTANCE_MAGIC,
            name: name.to_string(),
            sink,
            logging_on,
            categories: Vec::new(),
            phase: Phase::Instantiated,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            model: M::new(),
            string_buf: Vec::new(),
        }
    }

    fn lookup(&self, fname: &str, vr: u32, ty: &str) -> CallResult<&'static VarSpec> {
        let v = M::variables().iter().find(|v| v.vr == vr);
        match v {
            Some(v) if v.type_name() == ty => Ok(v),
            Some(v) => Err(Failure::error(format!(
                "{fname}: unknown value reference {vr} for type {ty} ({} is of type {})",
                v.name,
                v.type_name()
            ))),
            None => Err(Failure::error(format!(
                "{fname}: unknown value reference {vr} for type {ty}"
            ))),
        }
    }

    fn check_settable(&self, fname: &str, v: &VarSpec) -> CallResult<()> {
        let ok = match v.causality {
            Causality::Output => {
                return Err(Failure::error(format!(
                    "{fname}: {} (vr {}) is an output and cannot be set",
                    v.name, v.vr
                )))
            }
            Causality::Parameter => {
                matches!(self.phase, Phase::Instantiated | Phase::InitializationMode)
            }
            Causality::Input => matches!(
                self.phase,
                Phase::Instantiated | Phase::InitializationMode | Phase::StepComplete
            ),
        };
        if ok {
            Ok(())
        } else {
            Err(Failure::error(format!(
                "{fname}: {} (vr {}) is a{} and cannot be set in state {:?}",
                v.name,
                v.vr,
                match v.causality {
                    Causality::Parameter =>
                        " fixed parameter: it can only be set before fmi2ExitInitializationMode",
                    _ => "n input",
                },
                self.phase
            )))
        }
    }

    fn no_type(&self, fname: &str, vrs: &[u32], ty: &str) -> CallResult<Status> {
        match vrs.first() {
            None => Ok(Status::Ok),
            Some(vr) => self.lookup(fname, *vr, ty).map(|_| Status::Ok),
        }
    }
}

impl<M: Model> Fmi2Instance for Component<M> {
    type State = ComponentState<M>;
    const STATE_MAGIC: u64 = M::STATE_MAGIC;
    const NEEDS_RESOURCES: bool = false;

    fn guid() -> &'static str {
        M::guid()
    }
    fn instantiate(name: &str, _resources: PathBuf, logging_on: bool, sink: LogSink) -> Self {
        Self::new(name, logging_on, sink)
    }
    fn is_valid(&self) -> bool {
        self.magic == M::INSTANCE_MAGIC
    }
    fn invalidate(&mut self) {
        self.magic = 0;
    }
    fn name(&self) -> &str {
        &self.name
    }
    fn phase(&self) -> Phase {
        self.phase
    }
    fn set_phase(&mut self, phase: Phase) {
        self.phase = phase;
    }
    fn log(&self, status: Status, message: &str) {
        if let Some(cat) = log_category(status, self.logging_on, &self.categories) {
            (self.sink)(status, cat, message);
        }
    }
    fn string_buf(&mut self) -> &mut Vec<CString> {
        &mut self.string_buf
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> CallResult<Status> {
        if self.phase == Phase::Fatal {
            return Err(Failure::error(
                "fmi2SetDebugLogging not allowed in state Fatal",
            ));
        }
        check_log_categories(categories)?;
        self.logging_on = on;
        self.categories = categories.to_vec();
        Ok(Status::Ok)
    }

    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult<Status> {
        let f = "fmi2SetupExperiment";
        require_phase(f, self.phase, &[Phase::Instantiated])?;
        crate::check_experiment(tolerance, start, stop)?;
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        Ok(Status::Ok)
    }

    fn enter_initialization_mode(&mut self) -> CallResult<Status> {
        require_phase(
            "fmi2EnterInitializationMode",
            self.phase,
            &[Phase::Instantiated],
        )?;
        self.phase = Phase::InitializationMode;
        Ok(Status::Ok)
    }

    fn exit_initialization_mode(&mut self) -> CallResult<Status> {
        let f = "fmi2ExitInitializationMode";
        require_phase(f, self.phase, &[Phase::InitializationMode])?;
        self.model
            .check_parameters()
            .map_err(|e| Failure::error(format!("{f}: {e}")))?;
        self.time = self.start_time;
        self.phase = Phase::StepComplete;
        Ok(Status::Ok)
    }

    fn terminate(&mut self) -> CallResult<Status> {
        require_phase(
            "fmi2Terminate",
            self.phase,
            &[Phase::StepComplete, Phase::StepFailed],
        )?;
        self.phase = Phase::Terminated;
        Ok(Status::Ok)
    }

    fn reset(&mut self) -> CallResult<Status> {
        if self.phase == Phase::Fatal {
            return Err(Failure::error("fmi2Reset not allowed in state Fatal"));
        }
        self.phase = Phase::Instantiated;
        self.start_time = 0.0;
        self.stop_time = None;
        self.time = 0.0;
        self.model = M::new();
        Ok(Status::Ok)
    }

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult<Status> {
        let f = "fmi2GetReal";
        require_phase(f, self.phase, &GET_PHASES)?;
        for (k, vr) in vrs.iter().enumerate() {
            self.lookup(f, *vr, "Real")?;
            out[k] = self.model.get_real(*vr);
        }
        Ok(Status::Ok)
    }

    fn get_integer(&mut self, vrs: &[u32], _out: &mut [i32]) -> CallResult<Status> {
        require_phase("fmi2GetInteger", self.phase, &GET_PHASES)?;
        self.no_type("fmi2GetInteger", vrs, "Integer")
    }

    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> CallResult<Status> {
        let f = "fmi2GetBoolean";
        require_phase(f, self.phase, &GET_PHASES)?;
        for (k, vr) in vrs.iter().enumerate() {
            self.lookup(f, *vr, "Boolean")?;
            out[k] = self.model.get_boolean(*vr);
        }
        Ok(Status::Ok)
    }

    fn get_string(&mut self, vrs: &[u32]) -> CallResult<Vec<String>> {
        require_phase("fmi2GetString", self.phase, &GET_PHASES)?;
        self.no_type("fmi2GetString", vrs, "String")?;
        Ok(Vec::new())
    }

    fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> CallResult<Status> {
        let f = "fmi2SetReal";
        // Check everything first: a failing call changes nothing.
        for (vr, x) in vrs.iter().zip(vals) {
            let v = self.lookup(f, *vr, "Real")?;
            self.check_settable(f, v)?;
            if !x.is_finite() {
                return Err(Failure::error(format!(
                    "{f}: {} (vr {vr}): value {x} is not finite",
                    v.name
                )));
            }
        }
        for (vr, x) in vrs.iter().zip(vals) {
            self.model.set_real(*vr, *x);
        }
        if !vrs.is_empty() {
            self.model.inputs_changed();
        }
        Ok(Status::Ok)
    }

    fn set_integer(&mut self, vrs: &[u32], _vals: &[i32]) -> CallResult<Status> {
        self.no_type("fmi2SetInteger", vrs, "Integer")
    }

    fn set_boolean(&mut self, vrs: &[u32], vals: &[bool]) -> CallResult<Status> {
        let f = "fmi2SetBoolean";
        for vr in vrs {
            let v = self.lookup(f, *vr, "Boolean")?;
            self.check_settable(f, v)?;
        }
        for (vr, x) in vrs.iter().zip(vals) {
            self.model.set_boolean(*vr, *x);
        }
        if !vrs.is_empty() {
            self.model.inputs_changed();
        }
        Ok(Status::Ok)
    }

    fn set_string(&mut self, vrs: &[u32], _vals: &[String]) -> CallResult<Status> {
        self.no_type("fmi2SetString", vrs, "String")
    }

    fn do_step(&mut self, ccp: f64, h: f64) -> CallResult<Status> {
        let f = "fmi2DoStep";
        require_phase(f, self.phase, &[Phase::StepComplete])?;
        if !(ccp.is_finite() && h.is_finite()) {
            return Err(Failure::error(format!(
                "{f}: currentCommunicationPoint {ccp} and communicationStepSize {h} must be finite"
            )));
        }
        if h <= 0.0 {
            return Err(Failure::error(format!(
                "{f}: communicationStepSize must be > 0, got {h}"
            )));
        }
        let now = self.time;
        if (ccp - now).abs() > 1e-9 * now.abs().max(1.0) {
            return Err(Failure::error(format!(
                "{f}: currentCommunicationPoint {ccp} s is not the current time {now} s of the FMU"
            )));
        }
        let warning = self
            .model
            .do_step(ccp, h)
            .map_err(|e| Failure::error(format!("{f}: step from {ccp} s failed: {e}")))?;
        self.time = ccp + h;
        match warning {
            Some(w) => {
                Fmi2Instance::log(self, Status::Warning, &format!("{f}: {w}"));
                Ok(Status::Warning)
            }
            None => Ok(Status::Ok),
        }
    }

    fn get_status(&self, fname: &str, kind: u32) -> CallResult<Status> {
        require_phase(fname, self.phase, &[Phase::StepComplete, Phase::StepFailed])?;
        Err(Failure::discard(format!(
            "{fname}: status kind {} is not available: fmi2DoStep runs synchronously and never returns fmi2Pending",
            kind_name(kind)
        )))
    }

    fn get_real_status(&self, kind: u32) -> CallResult<f64> {
        let f = "fmi2GetRealStatus";
        require_phase(f, self.phase, &[Phase::StepComplete, Phase::StepFailed])?;
        if kind == KIND_LAST_SUCCESSFUL_TIME {
            Ok(self.time)
        } else {
            Err(Failure::discard(format!(
                "{f}: status kind {} is not a real status (only fmi2LastSuccessfulTime is)",
                kind_name(kind)
            )))
        }
    }

    fn get_boolean_status(&self, kind: u32) -> CallResult<bool> {
        let f = "fmi2GetBooleanStatus";
        require_phase(f, self.phase, &[Phase::StepComplete, Phase::StepFailed])?;
        if kind == KIND_TERMINATED {
            Ok(false)
        } else {
            Err(Failure::discard(format!(
                "{f}: status kind {} is not a boolean status (only fmi2Terminated is)",
                kind_name(kind)
            )))
        }
    }

    fn get_state(&self, fname: &str) -> CallResult<Self::State> {
        require_phase(fname, self.phase, &STATE_PHASES)?;
        Ok(ComponentState {
            guid: M::guid().to_string(),
            phase: self.phase,
            start_time: self.start_time,
            stop_time: self.stop_time,
            time: self.time,
            model: self.model.clone(),
        })
    }

    fn set_state(&mut self, st: &Self::State) -> CallResult<Status> {
        require_phase("fmi2SetFMUstate", self.phase, &STATE_PHASES)?;
        self.phase = st.phase;
        self.start_time = st.start_time;
        self.stop_time = st.stop_time;
        self.time = st.time;
        self.model = st.model.clone();
        Ok(Status::Ok)
    }

    fn serialize_state(st: &Self::State) -> Vec<u8> {
        let json = serde_json::to_vec(st).expect("FMU state serialises");
        crate::state::seal(M::guid(), M::STATE_VERSION, &json)
    }

    fn deserialize_state(&self, bytes: &[u8]) -> CallResult<Self::State> {
        let f = "fmi2DeSerializeFMUstate";
        require_phase(f, self.phase, &STATE_PHASES)?;
        let bad =
            |e: String| Failure::error(format!("{f}: not a serialized state of this FMU: {e}"));
        let payload = crate::state::open(bytes, M::guid(), M::STATE_VERSION).map_err(bad)?;
        let mut st: Self::State =
            serde_json::from_slice(payload).map_err(|e| bad(e.to_string()))?;
        if st.guid != M::guid() {
            return Err(bad(format!("its payload names the GUID {}", st.guid)));
        }
        // Only states this FMU could have been in.
        let times_ok = st.start_time.is_finite()
            && st.time.is_finite()
            && st.time >= st.start_time
            && st
                .stop_time
                .is_none_or(|s| s.is_finite() && s >= st.start_time);
        if !times_ok {
            return Err(bad(format!(
                "inconsistent times (start {}, stop {:?}, current {})",
                st.start_time, st.stop_time, st.time
            )));
        }
        if st.phase == Phase::Fatal {
            return Err(bad("a state in phase Fatal cannot be restored".into()));
        }
        if matches!(st.phase, Phase::Instantiated | Phase::InitializationMode)
            && st.time != st.start_time
        {
            return Err(bad(format!(
                "phase {:?} at time {} after the start {}",
                st.phase, st.time, st.start_time
            )));
        }
        st.model.check_restored().map_err(bad)?;
        if !matches!(st.phase, Phase::Instantiated | Phase::InitializationMode) {
            st.model.check_parameters().map_err(bad)?;
        }
        // Derived outputs follow from the restored inputs, never from the bytes.
        st.model.inputs_changed();
        Ok(st)
    }
}
