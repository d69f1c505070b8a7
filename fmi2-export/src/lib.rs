//! The model-independent part of an FMI 2.0 Co-Simulation FMU written in Rust, shared by the
//! dynamics FMU (`sixdof`, `SixDof.fmu`) and the example flight-software controller
//! (`gnc-controller`, `GncController.fmu`).
//!
//! Three layers, each usable alone:
//!
//! * [`ffi`] and [`export_fmi2!`]: the C boundary. The macro emits every `fmi2*` export of the
//!   standard for a type implementing [`Fmi2Instance`]; each export checks its pointers,
//!   converts the C arguments, runs the instance method under `catch_unwind` (no panic crosses
//!   the C boundary: it is logged and returned as `fmi2Error`, with the instance in the error
//!   state), logs a failure through the master's logger naming the function, the instance and
//!   its state, keeps the strings of `fmi2GetString` alive until the next call, and boxes the
//!   `fmi2FMUstate` values (checked by a magic number on every use).
//! * [`component`]: a generic implementation of [`Fmi2Instance`] for models with a flat table of
//!   scalar variables ([`component::Model`]): the co-simulation state machine, log categories,
//!   `fmi2SetupExperiment` checks, value-reference dispatch with causality/variability rules,
//!   communication-point checks, status queries and FMU state get/set/serialize.
//! * [`xml`]: the `modelDescription.xml` writer (quick-xml + serde) and the content-hash GUID.
//! * [`state`]: the envelope of serialized FMU states (format version, GUID, checksum).
//!
//! Every instance owns all of its state (no mutable globals), so a process may hold many
//! instances and drive them from several threads (each from one thread at a time, as FMI
//! requires).

pub mod component;
pub mod ffi;
pub mod state;
pub mod xml;

pub use ffi::resource_uri_to_path;
/// The FMI 2.0 C types (re-exported for [`export_fmi2!`]).
pub use fmi_sys as sys;

use serde::{Deserialize, Serialize};
use std::ffi::CString;
use std::path::PathBuf;

/// States of the FMI 2.0 co-simulation state machine (stepInProgress and stepCanceled never
/// occur: the FMUs compute synchronously).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

/// FMI status codes, as in `fmi2Status`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// Why a call failed: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub status: Status,
    pub message: String,
}

impl Failure {
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            status: Status::Error,
            message: message.into(),
        }
    }
    pub fn discard(message: impl Into<String>) -> Self {
        Self {
            status: Status::Discard,
            message: message.into(),
        }
    }
}

pub type CallResult<T> = Result<T, Failure>;

/// Logger of the master: a closure over the C callback (or a test sink), called with the
/// status, the log category and the message.
pub type LogSink = Box<dyn Fn(Status, &str, &str) + Send>;

/// Log categories both FMUs declare (and accept in `fmi2SetDebugLogging`).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusError",
        "Calls that return fmi2Error, with the reason",
    ),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    ("logStatusDiscard", "Calls that return fmi2Discard"),
    ("logAll", "Everything, including a trace of the calls"),
];

/// Whether a message of `status` is passed to the master's logger: errors, discards and
/// warnings always (unless `fmi2SetDebugLogging` enabled a category list without their
/// category), the call trace (`Ok`) only with debug logging on and `logAll`. Returns the
/// category.
pub fn log_category(
    status: Status,
    logging_on: bool,
    categories: &[String],
) -> Option<&'static str> {
    let category = match status {
        Status::Ok => "logAll",
        Status::Warning => "logStatusWarning",
        Status::Discard => "logStatusDiscard",
        Status::Error | Status::Fatal => "logStatusError",
    };
    let enabled = if status == Status::Ok {
        logging_on && (categories.is_empty() || categories.iter().any(|c| c == "logAll"))
    } else {
        categories.is_empty() || categories.iter().any(|c| c == category || c == "logAll")
    };
    enabled.then_some(category)
}

/// Checks the categories of `fmi2SetDebugLogging` against [`LOG_CATEGORIES`].
pub fn check_log_categories(categories: &[String]) -> CallResult<()> {
    for c in categories {
        if !LOG_CATEGORIES.iter().any(|(n, _)| n == c) {
            return Err(Failure::error(format!(
                "fmi2SetDebugLogging: unknown log category '{c}' (known: {})",
                LOG_CATEGORIES
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    }
    Ok(())
}

/// fmi2SetupExperiment's argument checks: a finite start, a finite non-negative tolerance and a
/// finite stop time not before the start, when given.
pub fn check_experiment(tolerance: Option<f64>, start: f64, stop: Option<f64>) -> CallResult<()> {
    let f = "fmi2SetupExperiment";
    if !start.is_finite() {
        return Err(Failure::error(format!(
            "{f}: startTime must be finite, got {start}"
        )));
    }
    if let Some(t) = tolerance {
        if !(t.is_finite() && t >= 0.0) {
            return Err(Failure::error(format!(
                "{f}: tolerance must be finite and >= 0, got {t}"
            )));
        }
    }
    if let Some(s) = stop {
        if !(s.is_finite() && s >= start) {
            return Err(Failure::error(format!(
                "{f}: stopTime {s} must be finite and >= startTime {start}"
            )));
        }
    }
    Ok(())
}

/// `Err` naming the function, the current phase and the allowed ones unless `phase` is one of
/// `allowed`.
pub fn require_phase(fname: &str, phase: Phase, allowed: &[Phase]) -> CallResult<()> {
    if allowed.contains(&phase) {
        Ok(())
    } else {
        Err(Failure::error(format!(
            "{fname} not allowed in state {phase:?} (allowed in: {})",
            allowed
                .iter()
                .map(|p| format!("{p:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )))
    }
}

/// `fmi2StatusKind` values.
pub const KIND_DO_STEP_STATUS: u32 = 0;
pub const KIND_PENDING_STATUS: u32 = 1;
pub const KIND_LAST_SUCCESSFUL_TIME: u32 = 2;
pub const KIND_TERMINATED: u32 = 3;

pub fn kind_name(kind: u32) -> String {
    match kind {
        KIND_DO_STEP_STATUS => "fmi2DoStepStatus".into(),
        KIND_PENDING_STATUS => "fmi2PendingStatus".into(),
        KIND_LAST_SUCCESSFUL_TIME => "fmi2LastSuccessfulTime".into(),
        KIND_TERMINATED => "fmi2Terminated".into(),
        k => format!("{k} (unknown)"),
    }
}

/// One FMU instance as the C exports of [`export_fmi2!`] see it: the safe methods behind each
/// `fmi2*` function. Methods return `Ok(status)` or a [`Failure`] that says why; the export
/// logs it (prefixed with the function name unless the message starts with it), sets the
/// phase to `Error`/`Fatal` for those statuses, and returns the status.
pub trait Fmi2Instance: Sized {
    /// What an `fmi2FMUstate` holds (boxed with a magic number by the export layer).
    type State;
    /// Magic number of this FMU's boxed FMU states.
    const STATE_MAGIC: u64;
    /// Whether `fmi2Instantiate` requires `fmuResourceLocation` to be an existing directory.
    const NEEDS_RESOURCES: bool;

    /// The GUID the master must pass to `fmi2Instantiate`.
    fn guid() -> &'static str;
    /// A new instance (after the export layer checked the arguments).
    fn instantiate(name: &str, resources: PathBuf, logging_on: bool, sink: LogSink) -> Self;

    /// False once freed (checked by every export before use).
    fn is_valid(&self) -> bool;
    fn invalidate(&mut self);
    fn name(&self) -> &str;
    fn phase(&self) -> Phase;
    fn set_phase(&mut self, phase: Phase);
    /// Logs through the master's callback, subject to the enabled categories.
    fn log(&self, status: Status, message: &str);
    /// Storage of the strings returned by the last `fmi2GetString` (valid until the next).
    fn string_buf(&mut self) -> &mut Vec<CString>;

    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> CallResult<Status>;
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult<Status>;
    fn enter_initialization_mode(&mut self) -> CallResult<Status>;
    fn exit_initialization_mode(&mut self) -> CallResult<Status>;
    fn terminate(&mut self) -> CallResult<Status>;
    fn reset(&mut self) -> CallResult<Status>;

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult<Status>;
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult<Status>;
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> CallResult<Status>;
    fn get_string(&mut self, vrs: &[u32]) -> CallResult<Vec<String>>;
    fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> CallResult<Status>;
    fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> CallResult<Status>;
    fn set_boolean(&mut self, vrs: &[u32], vals: &[bool]) -> CallResult<Status>;
    fn set_string(&mut self, vrs: &[u32], vals: &[String]) -> CallResult<Status>;

    fn do_step(&mut self, current_communication_point: f64, step: f64) -> CallResult<Status>;
    /// `fmi2GetStatus`, `fmi2GetIntegerStatus`, `fmi2GetStringStatus` (none is available for
    /// a synchronous FMU: a discard saying so).
    fn get_status(&self, fname: &str, kind: u32) -> CallResult<Status>;
    fn get_real_status(&self, kind: u32) -> CallResult<f64>;
    fn get_boolean_status(&self, kind: u32) -> CallResult<bool>;

    fn get_state(&self, fname: &str) -> CallResult<Self::State>;
    fn set_state(&mut self, st: &Self::State) -> CallResult<Status>;
    fn serialize_state(st: &Self::State) -> Vec<u8>;
    fn deserialize_state(&self, bytes: &[u8]) -> CallResult<Self::State>;
}
