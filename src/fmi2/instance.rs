//! One FMU instance: the FMI 2.0 co-simulation state machine around a [`Simulation`], in safe
//! Rust. The C exports in [`super`] only translate pointers and call these methods.
//!
//! Every method returns `Ok(status)` or a [`Failure`] that says why; the export logs it
//! through the master's logger callback, naming the function and the instance state.

use crate::environment::spice::{split_kernel_list, Kernels};
use crate::fmi2::variables::{self, Access, Causality, Value, VarType, Variable};
use crate::sim::outputs::Outputs;
use crate::sim::scenario::{self, Scenario};
use crate::sim::simulation::{DataDir, ExternalInputs, Simulation, Snapshot};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

use fmi2_export::{kind_name, Fmi2Instance};
pub use fmi2_export::{
    CallResult, Failure, LogSink, Phase, Status, KIND_LAST_SUCCESSFUL_TIME, KIND_TERMINATED,
};

/// The parameter values set by the master (everything else keeps the scenario's value).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Params {
    pub case: String,
    pub scenario_file: String,
    /// `ephemerisKernels`: a kernel list (commas/semicolons) or a meta-kernel; empty: the
    /// scenario's own `third_body.kernels`.
    #[serde(default)]
    pub ephemeris_kernels: String,
    pub internal_loads: bool,
    /// Scenario-value parameters set by the master, by value reference.
    pub overrides: BTreeMap<u32, Value>,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            case: variables::DEFAULT_CASE.into(),
            scenario_file: String::new(),
            ephemeris_kernels: String::new(),
            internal_loads: true,
            overrides: BTreeMap::new(),
        }
    }
}

impl Params {
    /// The selected scenario before the overrides.
    pub fn base_scenario(&self) -> Result<Scenario, String> {
        if self.scenario_file.is_empty() {
            scenario::case(&self.case).map_err(|e| e.to_string())
        } else {
            load_scenario_file(&self.scenario_file)
        }
    }

    /// The scenario the simulation runs: the selected one with the overrides, validated.
    pub fn scenario(&self) -> Result<Scenario, String> {
        let mut base = self.base_scenario()?;
        if !self.ephemeris_kernels.is_empty() {
            base.third_body.kernels = split_kernel_list(&self.ephemeris_kernels);
        }
        variables::apply_overrides(base, &self.overrides, self.internal_loads)
    }
}

fn load_scenario_file(path: &str) -> Result<Scenario, String> {
    Scenario::from_file(std::path::Path::new(path)).map_err(|e| e.to_string())
}

/// The serialisable part of an FMU state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavedState {
    /// GUID of the FMU that wrote it (a state is only read back by the same interface).
    pub guid: String,
    pub phase: Phase,
    pub params: Params,
    pub inputs: [f64; 9],
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// The simulation (after initialization): its scenario as TOML and its mutable state.
    /// Filled only in serialized states; an in-memory state keeps the simulation itself.
    pub sim: Option<(String, Snapshot)>,
}

/// An FMU state as handed to the master (`fmi2FMUstate` points to one, boxed with a magic
/// number by the export layer).
pub struct FmuState {
    pub saved: SavedState,
    /// In-memory copy of the simulation (absent after deserialization: rebuilt on set).
    pub sim: Option<Simulation>,
}

const STATE_MAGIC: u64 = 0x5349_5844_4f46_5354; // "SIXDOFST"
/// Format version of serialized states (2: the checksummed envelope of `fmi2_export::state`).
pub const STATE_FORMAT_VERSION: u32 = 2;
const INSTANCE_MAGIC: u64 = 0x5349_5844_4f46_494e; // "SIXDOFIN"

pub struct Instance {
    magic: u64,
    pub name: String,
    log_sink: LogSink,
    pub logging_on: bool,
    /// Categories enabled by fmi2SetDebugLogging (empty: all).
    pub categories: Vec<String>,
    pub phase: Phase,
    pub data_dir: DataDir,
    pub params: Params,
    pub inputs: [f64; 9],
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// Built in initialization mode on demand (for outputs) and at its exit.
    pub sim: Option<Simulation>,
    outputs_cache: Option<Outputs>,
    /// Strings returned by the last fmi2GetString (valid until the next one).
    pub string_buf: Vec<std::ffi::CString>,
}

impl Instance {
    pub fn new(name: &str, data_dir: DataDir, logging_on: bool, log_sink: LogSink) -> Self {
        Self {
            magic: INSTANCE_MAGIC,
            name: name.to_string(),
            log_sink,
            logging_on,
            categories: Vec::new(),
            phase: Phase::Instantiated,
            data_dir,
            params: Params::default(),
            inputs: [0.0; 9],
            start_time: 0.0,
            stop_time: None,
            sim: None,
            outputs_cache: None,
            string_buf: Vec::new(),
        }
    }

    pub fn is_valid(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    /// Logs through the master's callback. Errors, discards and warnings are always logged
    /// (unless fmi2SetDebugLogging enabled a category list without their category); the call
    /// trace only with debug logging on and `logAll`.
    pub fn log(&self, status: Status, message: &str) {
        if let Some(category) = fmi2_export::log_category(status, self.logging_on, &self.categories)
        {
            (self.log_sink)(status, category, message);
        }
    }

    fn require(&self, fname: &str, allowed: &[Phase]) -> CallResult<()> {
        fmi2_export::require_phase(fname, self.phase, allowed)
    }

    /// FMI time of the simulation time `t`.
    fn fmi_time(&self, t: f64) -> f64 {
        self.start_time + t
    }

    pub fn current_time(&self) -> f64 {
        self.fmi_time(self.sim.as_ref().map_or(0.0, |s| s.time_s()))
    }

    fn external_inputs(&self) -> ExternalInputs {
        let i = &self.inputs;
        ExternalInputs {
            force_body_n: [i[0], i[1], i[2]].into(),
            torque_body_nm: [i[3], i[4], i[5]].into(),
            force_j2000_n: [i[6], i[7], i[8]].into(),
        }
    }

    fn invalidate_sim_for_parameters(&mut self) {
        if self.phase == Phase::InitializationMode {
            self.sim = None;
        }
        self.outputs_cache = None;
    }

    /// The simulation; in initialization mode built from the current parameters on demand.
    fn ensure_sim(&mut self) -> CallResult<&mut Simulation> {
        if self.sim.is_none() {
            let sc = self
                .params
                .scenario()
                .map_err(|e| Failure::error(format!("cannot build the scenario: {e}")))?;
            let mut sim = Simulation::new(&sc, &self.data_dir).map_err(|e| {
                Failure::error(format!(
                    "cannot create the simulation of scenario '{}': {e}",
                    sc.name
                ))
            })?;
            sim.inputs = self.external_inputs();
            self.sim = Some(sim);
            self.outputs_cache = None;
        }
        Ok(self.sim.as_mut().expect("just built"))
    }

    fn outputs(&mut self) -> CallResult<Outputs> {
        if let Some(o) = self.outputs_cache {
            return Ok(o);
        }
        let inputs = self.external_inputs();
        let sim = self.ensure_sim()?;
        sim.inputs = inputs;
        let o = sim.outputs();
        self.outputs_cache = Some(o);
        Ok(o)
    }

    // --- life cycle -----------------------------------------------------------------------

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> CallResult<Status> {
        if self.phase == Phase::Fatal {
            return Err(Failure::error(
                "fmi2SetDebugLogging not allowed in state Fatal",
            ));
        }
        fmi2_export::check_log_categories(categories)?;
        self.logging_on = on;
        self.categories = categories.to_vec();
        Ok(Status::Ok)
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult<Status> {
        self.require("fmi2SetupExperiment", &[Phase::Instantiated])?;
        fmi2_export::check_experiment(tolerance, start, stop)?;
        self.start_time = start;
        self.stop_time = stop;
        Ok(Status::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult<Status> {
        self.require("fmi2EnterInitializationMode", &[Phase::Instantiated])?;
        self.phase = Phase::InitializationMode;
        self.sim = None;
        self.outputs_cache = None;
        Ok(Status::Ok)
    }

    pub fn exit_initialization_mode(&mut self) -> CallResult<Status> {
        self.require("fmi2ExitInitializationMode", &[Phase::InitializationMode])?;
        self.ensure_sim()
            .map_err(|f| Failure::error(format!("fmi2ExitInitializationMode: {}", f.message)))?;
        self.phase = Phase::StepComplete;
        self.outputs_cache = None;
        Ok(Status::Ok)
    }

    pub fn terminate(&mut self) -> CallResult<Status> {
        self.require("fmi2Terminate", &[Phase::StepComplete, Phase::StepFailed])?;
        self.phase = Phase::Terminated;
        Ok(Status::Ok)
    }

    pub fn reset(&mut self) -> CallResult<Status> {
        if self.phase == Phase::Fatal {
            return Err(Failure::error("fmi2Reset not allowed in state Fatal"));
        }
        self.phase = Phase::Instantiated;
        self.params = Params::default();
        self.inputs = [0.0; 9];
        self.start_time = 0.0;
        self.stop_time = None;
        self.sim = None;
        self.outputs_cache = None;
        Ok(Status::Ok)
    }

    // --- variables ------------------------------------------------------------------------

    fn lookup(&self, fname: &str, vr: u32, ty: VarType) -> CallResult<&'static Variable> {
        variables::by_vr(vr, ty).ok_or_else(|| {
            let hint = match variables::by_vr_any(vr) {
                Some(v) => format!(" ({} is of type {})", v.name, v.ty.name()),
                None => String::new(),
            };
            Failure::error(format!(
                "{fname}: unknown value reference {vr} for type {}{hint}",
                ty.name()
            ))
        })
    }

    const GET_PHASES: [Phase; 5] = [
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepFailed,
        Phase::Terminated,
        Phase::Error,
    ];

    /// Whether parameter values are read from the built simulation (after initialization)
    /// rather than from the parameters set so far.
    fn params_from_sim(&self) -> bool {
        self.sim.is_some() && self.phase != Phase::InitializationMode
    }

    /// The scenario a parameter value is read from: the running simulation's (borrowed, not
    /// copied per value reference), or before it exists the base scenario of the parameters.
    fn scenario_value(
        &self,
        fname: &str,
        v: &Variable,
    ) -> CallResult<std::borrow::Cow<'_, Scenario>> {
        if let (true, Some(sim)) = (self.params_from_sim(), &self.sim) {
            return Ok(std::borrow::Cow::Borrowed(sim.scenario()));
        }
        self.params
            .base_scenario()
            .map(std::borrow::Cow::Owned)
            .map_err(|e| {
                Failure::error(format!(
                    "{fname}: cannot read {} (vr {}): {e}",
                    v.name, v.vr
                ))
            })
    }

    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult<Status> {
        let f = "fmi2GetReal";
        self.require(f, &Self::GET_PHASES)?;
        for (k, vr) in vrs.iter().enumerate() {
            let v = self.lookup(f, *vr, VarType::Real)?;
            out[k] = match v.access {
                Access::Output(i) => {
                    (crate::sim::outputs::column(i).get)(&self.outputs().map_err(|e| Failure {
                        message: format!("{f}: {} (vr {vr}): {}", v.name, e.message),
                        ..e
                    })?)
                }
                Access::Input(i) => self.inputs[i],
                Access::Real { get, .. } => match self.params.overrides.get(vr) {
                    Some(Value::Real(x)) if !self.params_from_sim() => *x,
                    _ => get(&*self.scenario_value(f, v)?),
                },
                // A scenario without loads[k] reads 0, the declared start value: masters read
                // every parameter (libcosim does at initialization), and that is no error;
                // setting it is.
                Access::Load { k, field } => match self.params.overrides.get(vr) {
                    Some(Value::Real(x)) if !self.params_from_sim() => *x,
                    _ => variables::load_get(&*self.scenario_value(f, v)?, k, field).unwrap_or(0.0),
                },
                _ => unreachable!("real variable with non-real access"),
            };
        }
        Ok(Status::Ok)
    }

    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult<Status> {
        let f = "fmi2GetInteger";
        self.require(f, &Self::GET_PHASES)?;
        for (k, vr) in vrs.iter().enumerate() {
            let v = self.lookup(f, *vr, VarType::Integer)?;
            out[k] = match v.access {
                Access::Integer { get, .. } => match self.params.overrides.get(vr) {
                    Some(Value::Integer(x)) if !self.params_from_sim() => *x,
                    _ => get(&*self.scenario_value(f, v)?),
                },
                _ => unreachable!("integer variable with non-integer access"),
            };
        }
        Ok(Status::Ok)
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> CallResult<Status> {
        let f = "fmi2GetBoolean";
        self.require(f, &Self::GET_PHASES)?;
        for (k, vr) in vrs.iter().enumerate() {
            let v = self.lookup(f, *vr, VarType::Boolean)?;
            out[k] = match v.access {
                Access::InternalLoads => self.params.internal_loads,
                Access::Boolean { get, .. } => match self.params.overrides.get(vr) {
                    Some(Value::Boolean(x)) if !self.params_from_sim() => *x,
                    _ => get(&*self.scenario_value(f, v)?),
                },
                _ => unreachable!("boolean variable with non-boolean access"),
            };
        }
        Ok(Status::Ok)
    }

    pub fn get_string(&mut self, vrs: &[u32]) -> CallResult<Vec<String>> {
        let f = "fmi2GetString";
        self.require(f, &Self::GET_PHASES)?;
        let mut out = Vec::with_capacity(vrs.len());
        for vr in vrs {
            let v = self.lookup(f, *vr, VarType::String)?;
            out.push(match v.access {
                Access::Case => self.params.case.clone(),
                Access::ScenarioFile => self.params.scenario_file.clone(),
                Access::GravityField => match self.params.overrides.get(vr) {
                    Some(Value::String(x)) if !self.params_from_sim() => x.clone(),
                    _ => self.scenario_value(f, v)?.gravity.field.clone(),
                },
                Access::EphemerisKernels => self.params.ephemeris_kernels.clone(),
                _ => unreachable!("string variable with non-string access"),
            });
        }
        Ok(out)
    }

    /// Checks that `v` may be set now.
    fn check_settable(&self, fname: &str, v: &Variable) -> CallResult<()> {
        let what = |why: &str| {
            Failure::error(format!(
                "{fname}: {} (vr {}) {why} in state {:?}",
                v.name, v.vr, self.phase
            ))
        };
        match v.causality {
            Causality::Output => Err(Failure::error(format!(
                "{fname}: {} (vr {}) is an output and cannot be set",
                v.name, v.vr
            ))),
            Causality::Parameter => match self.phase {
                Phase::Instantiated | Phase::InitializationMode => Ok(()),
                _ => Err(what(
                    "is a fixed parameter: it can only be set before fmi2ExitInitializationMode, not",
                )),
            },
            Causality::Input => match self.phase {
                Phase::Instantiated | Phase::InitializationMode | Phase::StepComplete => Ok(()),
                _ => Err(what("is an input and cannot be set")),
            },
        }
    }

    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> CallResult<Status> {
        let f = "fmi2SetReal";
        // Check everything first: a failing call changes nothing.
        let mut vars = Vec::with_capacity(vrs.len());
        for (vr, x) in vrs.iter().zip(vals) {
            let v = self.lookup(f, *vr, VarType::Real)?;
            self.check_settable(f, v)?;
            if !x.is_finite() {
                return Err(Failure::error(format!(
                    "{f}: {} (vr {vr}): value {x} is not finite",
                    v.name
                )));
            }
            // A load the selected scenario lacks is named at this call (set `case` or
            // `scenarioFile` first); the scenario's build checks it again.
            if let Access::Load { k, field } = v.access {
                if let Ok(sc) = self.params.base_scenario() {
                    variables::load_get(&sc, k, field)
                        .map_err(|e| Failure::error(format!("{f}: {} (vr {vr}): {e}", v.name)))?;
                }
            }
            vars.push(v);
        }
        let mut params_changed = false;
        for (v, x) in vars.iter().zip(vals) {
            match v.access {
                Access::Input(i) => self.inputs[i] = *x,
                Access::Real { .. } | Access::Load { .. } => {
                    self.params.overrides.insert(v.vr, Value::Real(*x));
                    params_changed = true;
                }
                _ => unreachable!("checked"),
            }
        }
        if params_changed {
            self.invalidate_sim_for_parameters();
        }
        self.outputs_cache = None;
        let inputs = self.external_inputs();
        if let Some(sim) = self.sim.as_mut() {
            sim.inputs = inputs;
        }
        Ok(Status::Ok)
    }

    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> CallResult<Status> {
        let f = "fmi2SetInteger";
        let mut vars = Vec::with_capacity(vrs.len());
        for (vr, x) in vrs.iter().zip(vals) {
            let v = self.lookup(f, *vr, VarType::Integer)?;
            self.check_settable(f, v)?;
            if *x < 0 {
                return Err(Failure::error(format!(
                    "{f}: {} (vr {vr}): value {x} must be >= 0",
                    v.name
                )));
            }
            vars.push(v);
        }
        for (v, x) in vars.iter().zip(vals) {
            self.params.overrides.insert(v.vr, Value::Integer(*x));
        }
        if !vars.is_empty() {
            self.invalidate_sim_for_parameters();
        }
        Ok(Status::Ok)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[bool]) -> CallResult<Status> {
        let f = "fmi2SetBoolean";
        let mut vars = Vec::with_capacity(vrs.len());
        for vr in vrs {
            let v = self.lookup(f, *vr, VarType::Boolean)?;
            self.check_settable(f, v)?;
            vars.push(v);
        }
        for (v, x) in vars.iter().zip(vals) {
            match v.access {
                Access::InternalLoads => self.params.internal_loads = *x,
                _ => {
                    self.params.overrides.insert(v.vr, Value::Boolean(*x));
                }
            }
        }
        if !vars.is_empty() {
            self.invalidate_sim_for_parameters();
        }
        Ok(Status::Ok)
    }

    pub fn set_string(&mut self, vrs: &[u32], vals: &[String]) -> CallResult<Status> {
        let f = "fmi2SetString";
        let mut vars = Vec::with_capacity(vrs.len());
        for (vr, s) in vrs.iter().zip(vals) {
            let v = self.lookup(f, *vr, VarType::String)?;
            self.check_settable(f, v)?;
            // Check the selection now, so the error names the call that made it.
            match v.access {
                Access::Case => {
                    scenario::case(s).map_err(|e| {
                        Failure::error(format!("{f}: {} (vr {vr}) = '{s}': {e}", v.name))
                    })?;
                }
                Access::ScenarioFile if !s.is_empty() => {
                    load_scenario_file(s)
                        .map_err(|e| Failure::error(format!("{f}: {} (vr {vr}): {e}", v.name)))?;
                }
                Access::GravityField => {
                    // Resolved as the simulation will: against the resources, unless absolute.
                    let path = self.data_dir.file(s);
                    if s.is_empty() || !path.is_file() {
                        return Err(Failure::error(format!(
                            "{f}: {} (vr {vr}) = '{s}': no gravity-field file {} (a name is looked up in the FMU's resources/ folder {}, an absolute path is taken as is)",
                            v.name,
                            path.display(),
                            self.data_dir.0.display()
                        )));
                    }
                }
                // Load the kernels once now, so a missing or wrong file is named at this call.
                Access::EphemerisKernels if !s.is_empty() => {
                    Kernels::load_list(&split_kernel_list(s), &self.data_dir.0).map_err(|e| {
                        Failure::error(format!("{f}: {} (vr {vr}) = '{s}': {e}", v.name))
                    })?;
                }
                _ => {}
            }
            vars.push(v);
        }
        for (v, s) in vars.iter().zip(vals) {
            match v.access {
                Access::Case => self.params.case = s.clone(),
                Access::ScenarioFile => self.params.scenario_file = s.clone(),
                Access::GravityField => {
                    self.params.overrides.insert(v.vr, Value::String(s.clone()));
                }
                Access::EphemerisKernels => self.params.ephemeris_kernels = s.clone(),
                _ => unreachable!("string variable with non-string access"),
            }
        }
        if !vars.is_empty() {
            self.invalidate_sim_for_parameters();
        }
        Ok(Status::Ok)
    }

    // --- stepping ---------------------------------------------------------------------------

    /// fmi2DoStep; the simulation's new warnings (e.g. an altitude above the atmosphere
    /// model's range, reported once per run) go to the logger with status fmi2Warning, and the
    /// step still returns fmi2OK: the run continues as documented in the warning.
    pub fn do_step(&mut self, ccp: f64, h: f64) -> CallResult<Status> {
        let before = self.sim.as_ref().map_or(0, |s| s.warnings().len());
        let result = self.do_step_inner(ccp, h);
        if let Some(sim) = &self.sim {
            for w in &sim.warnings()[before.min(sim.warnings().len())..] {
                self.log(Status::Warning, &format!("fmi2DoStep: {w}"));
            }
        }
        result
    }

    fn do_step_inner(&mut self, ccp: f64, h: f64) -> CallResult<Status> {
        let f = "fmi2DoStep";
        self.require(f, &[Phase::StepComplete])?;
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
        let now = self.current_time();
        if (ccp - now).abs() > 1e-9 * now.abs().max(1.0) {
            return Err(Failure::error(format!(
                "{f}: currentCommunicationPoint {ccp} s is not the current time {now} s of the FMU"
            )));
        }
        let inputs = self.external_inputs();
        let target_fmi = ccp - self.start_time + h;
        let sim = self.sim.as_mut().expect("StepComplete has a simulation");
        sim.inputs = inputs;
        self.outputs_cache = None;
        let failed = |e: crate::sim::simulation::SimError| {
            Failure::error(format!("{f}: step from {ccp} s failed: {e}"))
        };
        use crate::limits::MAX_STEPS_PER_DO_STEP;
        if sim.is_adaptive() {
            let target = sim.time_s() + h;
            return sim
                .advance_to_within(target, MAX_STEPS_PER_DO_STEP)
                .map(|_| Status::Ok)
                .map_err(failed);
        }
        // RK4. A communication step that is a multiple of the integration step, from a time
        // on the step grid, takes exactly that many steps (bit-identical to the library run).
        // Any other step of at least one integration step takes full steps from the current
        // time and one final partial step landing exactly on the communication point; the
        // inputs are held over all of them.
        let step = sim.step_size();
        let n = h / step;
        // Bounded work per call: fmi2DoStep(0, 1e9) would be 3.2e10 steps at 1/32 s.
        if n > MAX_STEPS_PER_DO_STEP as f64 {
            return Err(Failure::error(format!(
                "{f}: communicationStepSize {h} s is {n:.3e} integration steps of {step} s, more than the limit of {MAX_STEPS_PER_DO_STEP:.0e} steps per fmi2DoStep (split it into shorter communication steps)"
            )));
        }
        let multiple = (n - n.round()).abs() <= 1e-9 * n.max(1.0) && n.round() >= 1.0;
        let t0 = sim.time_s();
        let on_grid = t0 == (t0 / step).round() * step;
        if multiple && on_grid {
            let target = t0 + h;
            return sim.advance_to(target).map(|_| Status::Ok).map_err(failed);
        }
        if n < 1.0 - 1e-9 {
            return Err(Failure::error(format!(
                "{f}: communicationStepSize {h} s is not a multiple of the integration step {step} s and is shorter than it: a communication step must contain at least one integration step (lower the parameter integrationStep_s)"
            )));
        }
        let target = target_fmi;
        let mut k = 1.0;
        while t0 + k * step < target - 1e-9 * step {
            sim.advance_partial_to(t0 + k * step).map_err(failed)?;
            k += 1.0;
        }
        sim.advance_partial_to(target).map_err(failed)?;
        Ok(Status::Ok)
    }

    const STATUS_PHASES: [Phase; 2] = [Phase::StepComplete, Phase::StepFailed];

    pub fn get_status(&self, fname: &str, kind: u32) -> CallResult<Status> {
        self.require(fname, &Self::STATUS_PHASES)?;
        Err(Failure::discard(format!(
            "{fname}: status kind {} is not available: fmi2DoStep runs synchronously and never returns fmi2Pending",
            kind_name(kind)
        )))
    }

    pub fn get_real_status(&self, kind: u32) -> CallResult<f64> {
        let f = "fmi2GetRealStatus";
        self.require(f, &Self::STATUS_PHASES)?;
        if kind == KIND_LAST_SUCCESSFUL_TIME {
            Ok(self.current_time())
        } else {
            Err(Failure::discard(format!(
                "{f}: status kind {} is not a real status (only fmi2LastSuccessfulTime is)",
                kind_name(kind)
            )))
        }
    }

    pub fn get_boolean_status(&self, kind: u32) -> CallResult<bool> {
        let f = "fmi2GetBooleanStatus";
        self.require(f, &Self::STATUS_PHASES)?;
        if kind == KIND_TERMINATED {
            Ok(false)
        } else {
            Err(Failure::discard(format!(
                "{f}: status kind {} is not a boolean status (only fmi2Terminated is)",
                kind_name(kind)
            )))
        }
    }

    // --- FMU state ------------------------------------------------------------------------

    const STATE_PHASES: [Phase; 6] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepFailed,
        Phase::Terminated,
        Phase::Error,
    ];

    pub fn get_state(&self, fname: &str) -> CallResult<FmuState> {
        self.require(fname, &Self::STATE_PHASES)?;
        let sim = self.sim.clone();
        Ok(FmuState {
            saved: SavedState {
                guid: variables::guid().to_string(),
                phase: self.phase,
                params: self.params.clone(),
                inputs: self.inputs,
                start_time: self.start_time,
                stop_time: self.stop_time,
                sim: None,
            },
            sim,
        })
    }

    /// The scenario an instance is bound to once it has one (its parameters were set or it
    /// left the instantiated state): a state of another scenario is refused there. A fresh or
    /// reset instance takes any state of this FMU (restoring a run in a new process), and any
    /// instance takes a fresh state (its own start).
    fn bound_selection(&self) -> Option<(&str, &str)> {
        let fresh = self.phase == Phase::Instantiated && self.params == Params::default();
        (!fresh).then_some((
            self.params.case.as_str(),
            self.params.scenario_file.as_str(),
        ))
    }

    pub fn set_state(&mut self, st: &FmuState) -> CallResult<Status> {
        let f = "fmi2SetFMUstate";
        self.require(f, &Self::STATE_PHASES)?;
        let s = &st.saved;
        // A fresh state (nothing chosen yet) returns any instance to its start.
        let fresh_state = s.phase == Phase::Instantiated && s.params == Params::default();
        if let (Some((case, file)), false) = (self.bound_selection(), fresh_state) {
            let (sc, sf) = (s.params.case.as_str(), s.params.scenario_file.as_str());
            if (case, file) != (sc, sf) {
                let name = |c: &str, f: &str| {
                    if f.is_empty() {
                        format!("case '{c}'")
                    } else {
                        format!("scenarioFile '{f}'")
                    }
                };
                return Err(Failure::error(format!(
                    "{f}: the state belongs to {}, this instance runs {}: a state is set only into an instance of its own scenario (or a fresh one)",
                    name(sc, sf),
                    name(case, file)
                )));
            }
        }
        let sim = match (&st.sim, &s.sim) {
            (Some(sim), _) => Some(sim.clone()),
            (None, Some((toml, snap))) => {
                let sc = Scenario::from_toml(toml, "FMU state").map_err(|e| {
                    Failure::error(format!("{f}: the state's scenario is invalid: {e}"))
                })?;
                let mut sim = Simulation::new(&sc, &self.data_dir).map_err(|e| {
                    Failure::error(format!("{f}: cannot rebuild the simulation: {e}"))
                })?;
                sim.restore(snap).map_err(|e| {
                    Failure::error(format!("{f}: cannot restore the simulation: {e}"))
                })?;
                Some(sim)
            }
            (None, None) => None,
        };
        self.phase = s.phase;
        self.params = s.params.clone();
        self.inputs = s.inputs;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.sim = sim;
        self.outputs_cache = None;
        Ok(Status::Ok)
    }

    pub fn serialize_state(st: &FmuState) -> Vec<u8> {
        // The simulation goes in as its scenario and snapshot only here, when it is needed.
        let sim = match (&st.sim, &st.saved.sim) {
            (Some(s), _) => Some((s.scenario().to_toml(), s.snapshot())),
            (None, saved) => saved.clone(),
        };
        let saved = SavedState {
            sim,
            ..st.saved.clone()
        };
        let json = serde_json::to_vec(&saved).expect("FMU state serialises");
        fmi2_export::state::seal(variables::guid(), STATE_FORMAT_VERSION, &json)
    }

    /// Reads a serialized state: the envelope (format version, this FMU's GUID, checksum),
    /// then the payload's consistency, rebuilding the simulation now so that a state which
    /// could not be set fails here, naming what is wrong.
    pub fn deserialize_state(&self, bytes: &[u8]) -> CallResult<FmuState> {
        let f = "fmi2DeSerializeFMUstate";
        self.require(f, &Self::STATE_PHASES)?;
        let bad =
            |e: String| Failure::error(format!("{f}: not a serialized state of this FMU: {e}"));
        let payload = fmi2_export::state::open(bytes, variables::guid(), STATE_FORMAT_VERSION)
            .map_err(bad)?;
        let saved: SavedState = serde_json::from_slice(payload).map_err(|e| bad(e.to_string()))?;
        if saved.guid != variables::guid() {
            return Err(bad(format!("its payload names the GUID {}", saved.guid)));
        }
        let sim = self.check_saved(&saved).map_err(bad)?;
        Ok(FmuState {
            saved: SavedState { sim: None, ..saved },
            sim,
        })
    }

    /// The consistency of a deserialized state: times, phase, parameters and inputs as the
    /// setters would have accepted them, and a simulation rebuilt from its scenario whose
    /// snapshot passes [`Simulation::restore`]'s checks, with the same inputs, and (for an
    /// embedded case) exactly the scenario the parameters select.
    fn check_saved(&self, s: &SavedState) -> Result<Option<Simulation>, String> {
        let times_ok = s.start_time.is_finite()
            && s.stop_time
                .is_none_or(|t| t.is_finite() && t >= s.start_time);
        if !times_ok {
            return Err(format!(
                "inconsistent experiment times (start {}, stop {:?})",
                s.start_time, s.stop_time
            ));
        }
        if !s.inputs.iter().all(|x| x.is_finite()) {
            return Err("an input is not finite".into());
        }
        let p = &s.params;
        if p.scenario_file.is_empty() {
            scenario::case(&p.case).map_err(|e| format!("case: {e}"))?;
        }
        for (vr, val) in &p.overrides {
            let v = variables::by_vr_any(*vr)
                .filter(|v| v.causality == Causality::Parameter)
                .ok_or_else(|| format!("override of value reference {vr}, not a parameter"))?;
            let ok = match (v.access, val) {
                (Access::Real { .. } | Access::Load { .. }, Value::Real(x)) => x.is_finite(),
                (Access::Integer { .. }, Value::Integer(x)) => *x >= 0,
                (Access::Boolean { .. }, Value::Boolean(_)) => true,
                _ => false,
            };
            if !ok {
                return Err(format!(
                    "override {} = {val:?} is not a value it takes",
                    v.name
                ));
            }
        }
        let stepping = matches!(
            s.phase,
            Phase::StepComplete | Phase::StepFailed | Phase::Terminated
        );
        match (s.phase, &s.sim) {
            (Phase::Fatal, _) => return Err("a state in phase Fatal cannot be restored".into()),
            (Phase::Instantiated, Some(_)) => {
                return Err("an instantiated state has no simulation".into())
            }
            (_, None) if stepping => {
                return Err(format!("phase {:?} without a simulation", s.phase))
            }
            _ => {}
        }
        let Some((toml, snap)) = &s.sim else {
            return Ok(None);
        };
        let sc =
            Scenario::from_toml(toml, "FMU state").map_err(|e| format!("its scenario: {e}"))?;
        if p.scenario_file.is_empty() {
            let selected = p.scenario().map_err(|e| format!("its parameters: {e}"))?;
            if selected != sc {
                return Err(format!(
                    "its scenario is not the one its parameters select (case '{}' with its overrides)",
                    p.case
                ));
            }
        }
        let mut sim = Simulation::new(&sc, &self.data_dir)
            .map_err(|e| format!("cannot rebuild the simulation: {e}"))?;
        sim.restore(snap)
            .map_err(|e| format!("cannot restore the simulation: {e}"))?;
        if snap.inputs[..] != s.inputs[..] {
            return Err("the simulation's inputs differ from the instance's".into());
        }
        Ok(Some(sim))
    }
}

impl Fmi2Instance for Instance {
    type State = FmuState;
    const STATE_MAGIC: u64 = STATE_MAGIC;
    const NEEDS_RESOURCES: bool = true;

    fn guid() -> &'static str {
        variables::guid()
    }
    fn instantiate(
        name: &str,
        resources: std::path::PathBuf,
        logging_on: bool,
        sink: LogSink,
    ) -> Self {
        Instance::new(name, DataDir(resources), logging_on, sink)
    }
    fn is_valid(&self) -> bool {
        Instance::is_valid(self)
    }
    fn invalidate(&mut self) {
        Instance::invalidate(self)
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
        Instance::log(self, status, message)
    }
    fn string_buf(&mut self) -> &mut Vec<std::ffi::CString> {
        &mut self.string_buf
    }
    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> CallResult<Status> {
        Instance::set_debug_logging(self, on, categories)
    }
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult<Status> {
        Instance::setup_experiment(self, tolerance, start, stop)
    }
    fn enter_initialization_mode(&mut self) -> CallResult<Status> {
        Instance::enter_initialization_mode(self)
    }
    fn exit_initialization_mode(&mut self) -> CallResult<Status> {
        Instance::exit_initialization_mode(self)
    }
    fn terminate(&mut self) -> CallResult<Status> {
        Instance::terminate(self)
    }
    fn reset(&mut self) -> CallResult<Status> {
        Instance::reset(self)
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult<Status> {
        Instance::get_real(self, vrs, out)
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult<Status> {
        Instance::get_integer(self, vrs, out)
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> CallResult<Status> {
        Instance::get_boolean(self, vrs, out)
    }
    fn get_string(&mut self, vrs: &[u32]) -> CallResult<Vec<String>> {
        Instance::get_string(self, vrs)
    }
    fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> CallResult<Status> {
        Instance::set_real(self, vrs, vals)
    }
    fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> CallResult<Status> {
        Instance::set_integer(self, vrs, vals)
    }
    fn set_boolean(&mut self, vrs: &[u32], vals: &[bool]) -> CallResult<Status> {
        Instance::set_boolean(self, vrs, vals)
    }
    fn set_string(&mut self, vrs: &[u32], vals: &[String]) -> CallResult<Status> {
        Instance::set_string(self, vrs, vals)
    }
    fn do_step(&mut self, ccp: f64, h: f64) -> CallResult<Status> {
        Instance::do_step(self, ccp, h)
    }
    fn get_status(&self, fname: &str, kind: u32) -> CallResult<Status> {
        Instance::get_status(self, fname, kind)
    }
    fn get_real_status(&self, kind: u32) -> CallResult<f64> {
        Instance::get_real_status(self, kind)
    }
    fn get_boolean_status(&self, kind: u32) -> CallResult<bool> {
        Instance::get_boolean_status(self, kind)
    }
    fn get_state(&self, fname: &str) -> CallResult<FmuState> {
        Instance::get_state(self, fname)
    }
    fn set_state(&mut self, st: &FmuState) -> CallResult<Status> {
        Instance::set_state(self, st)
    }
    fn serialize_state(st: &FmuState) -> Vec<u8> {
        Instance::serialize_state(st)
    }
    fn deserialize_state(&self, bytes: &[u8]) -> CallResult<FmuState> {
        Instance::deserialize_state(self, bytes)
    }
}
