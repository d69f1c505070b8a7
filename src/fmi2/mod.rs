//! FMI 2.0 Co-Simulation C API of the cdylib (`SixDof.so` in the FMU).
//!
//! A thin layer that owns no physics: each export checks its pointers, converts the C
//! arguments, calls the safe [`instance::Instance`] method, and logs any failure through the
//! master's logger callback (naming the function, the value reference and the instance state).
//! Every export runs under `catch_unwind`, so no panic crosses the C boundary: a panic is
//! logged and returned as `fmi2Error`, with the instance in the error state.
//!
//! Each instance owns all of its state (no mutable globals), so a process may hold many
//! instances and drive them from several threads (each instance from one thread at a time, as
//! FMI requires).
//!
//! # Safety
//! All exports are `unsafe extern "C"`: the caller (an FMI master) must pass the pointers the
//! FMI 2.0 standard prescribes: a component returned by `fmi2Instantiate` and not yet freed,
//! arrays of at least the stated length. NULL pointers are detected and reported; dangling ones
//! cannot be.
#![allow(non_snake_case, clippy::missing_safety_doc)]

pub mod instance;

use crate::simulation::DataDir;
use crate::variables;
use fmi_sys::fmi2::*;
use instance::{CallResult, Failure, FmuState, Instance, Phase, Status};
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

const ERROR: fmi2Status = fmi2Status_fmi2Error;

fn code(s: Status) -> fmi2Status {
    match s {
        Status::Ok => fmi2Status_fmi2OK,
        Status::Warning => fmi2Status_fmi2Warning,
        Status::Discard => fmi2Status_fmi2Discard,
        Status::Error => fmi2Status_fmi2Error,
        Status::Fatal => fmi2Status_fmi2Fatal,
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "non-string panic payload".into()
    }
}

/// The master's logger, callable from Rust (the message is passed through a `"%s"` format,
/// so a `%` in it is printed as is).
struct CLogger {
    logger: unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
    env: fmi2ComponentEnvironment,
    name: CString,
}

// The environment pointer is the master's; FMI lets an instance call its logger from
// whichever thread drives it.
unsafe impl Send for CLogger {}

impl CLogger {
    fn log(&self, status: Status, category: &str, message: &str) {
        let cat = CString::new(category).unwrap_or_default();
        let msg = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
        unsafe {
            (self.logger)(
                self.env,
                self.name.as_ptr(),
                code(status),
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            );
        }
    }
}

/// Runs `body` on the instance behind `c`, logging a failure and turning a panic into
/// `fmi2Error`.
unsafe fn call(
    c: fmi2Component,
    fname: &'static str,
    body: impl FnOnce(&mut Instance) -> CallResult<Status>,
) -> fmi2Status {
    if c.is_null() {
        return ERROR; // no instance, so no logger to say why
    }
    let ptr = c as *mut Instance;
    let result = catch_unwind(AssertUnwindSafe(|| {
        let inst = unsafe { &mut *ptr };
        if !inst.is_valid() {
            return ERROR;
        }
        match body(inst) {
            Ok(s) => code(s),
            Err(Failure { status, message }) => {
                let message = if message.starts_with(fname) {
                    message
                } else {
                    format!("{fname}: {message}")
                };
                inst.log(
                    status,
                    &format!(
                        "{message} [instance '{}', state {:?}]",
                        inst.name, inst.phase
                    ),
                );
                match status {
                    Status::Error if inst.phase != Phase::Fatal => inst.phase = Phase::Error,
                    Status::Fatal => inst.phase = Phase::Fatal,
                    _ => {}
                }
                code(status)
            }
        }
    }));
    match result {
        Ok(s) => s,
        Err(p) => {
            let _ = catch_unwind(AssertUnwindSafe(|| {
                let inst = unsafe { &mut *ptr };
                let msg = format!(
                    "{fname}: internal error (panic: {}) [instance '{}', state {:?}]; the instance is now in the error state",
                    panic_message(&*p),
                    inst.name,
                    inst.phase
                );
                inst.phase = Phase::Error;
                inst.log(Status::Error, &msg);
            }));
            ERROR
        }
    }
}

/// A slice from a C array, or a failure naming the NULL argument.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(Failure::error(format!("{what} is NULL (with n = {n})")))
    } else {
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(Failure::error(format!("{what} is NULL (with n = {n})")))
    } else {
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

fn non_null<T>(p: *const T, what: &str) -> CallResult<()> {
    if p.is_null() {
        Err(Failure::error(format!("{what} is NULL")))
    } else {
        Ok(())
    }
}

/// `fmuResourceLocation` (a `file:` URI) as a directory path.
pub fn resource_uri_to_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| format!("fmuResourceLocation '{uri}' is not a file: URI"))?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        // file://host/path: only an empty host or localhost is local.
        let slash = r.find('/').unwrap_or(r.len());
        let host = &r[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "fmuResourceLocation '{uri}' names the remote host '{host}'"
            ));
        }
        &r[slash..]
    } else {
        rest
    };
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).unwrap_or("");
            match u8::from_str_radix(hex, 16) {
                Ok(b) => {
                    out.push(b);
                    i += 3;
                    continue;
                }
                Err(_) => return Err(format!("fmuResourceLocation '{uri}': bad escape")),
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    let s = String::from_utf8(out)
        .map_err(|_| format!("fmuResourceLocation '{uri}' is not UTF-8 after decoding"))?;
    if s.is_empty() {
        return Err(format!("fmuResourceLocation '{uri}' has no path"));
    }
    Ok(PathBuf::from(s))
}

// --- exports: inquiry --------------------------------------------------------------------

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

// --- exports: life cycle -------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    catch_unwind(AssertUnwindSafe(|| unsafe {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let f = *functions;
        let Some(logger) = f.logger else {
            return std::ptr::null_mut(); // FMI requires a logger; without one we cannot say why
        };
        let name = if instanceName.is_null() {
            None
        } else {
            Some(CStr::from_ptr(instanceName).to_string_lossy().into_owned())
        };
        let clog = CLogger {
            logger,
            env: f.componentEnvironment,
            name: CString::new(name.clone().unwrap_or_else(|| "?".into())).unwrap_or_default(),
        };
        let fail = |msg: String| {
            clog.log(Status::Error, "logStatusError", &format!("fmi2Instantiate: {msg}"));
            std::ptr::null_mut()
        };
        let Some(name) = name else {
            return fail("instanceName is NULL".into());
        };
        if fmuType != fmi2Type_fmi2CoSimulation {
            return fail(format!(
                "fmuType {fmuType} is not supported: this FMU implements Co-Simulation (fmi2CoSimulation = {}) only",
                fmi2Type_fmi2CoSimulation
            ));
        }
        if fmuGUID.is_null() {
            return fail("fmuGUID is NULL".into());
        }
        let guid = CStr::from_ptr(fmuGUID).to_string_lossy();
        if guid != variables::guid() {
            return fail(format!(
                "fmuGUID '{guid}' does not match this FMU's GUID '{}' (modelDescription.xml and binary from different builds?)",
                variables::guid()
            ));
        }
        if fmuResourceLocation.is_null() {
            return fail("fmuResourceLocation is NULL: the FMU needs its resources/ folder".into());
        }
        let uri = CStr::from_ptr(fmuResourceLocation).to_string_lossy();
        let dir = match resource_uri_to_path(&uri) {
            Ok(d) => d,
            Err(e) => return fail(e),
        };
        if !dir.is_dir() {
            return fail(format!(
                "fmuResourceLocation '{uri}' is not a directory ({})",
                dir.display()
            ));
        }
        let sink: instance::LogSink = Box::new(move |s, cat, msg| clog.log(s, cat, msg));
        let inst = Instance::new(&name, DataDir(dir), loggingOn != 0, sink);
        inst.log(
            Status::Ok,
            &format!("fmi2Instantiate: instance '{name}' created"),
        );
        Box::into_raw(Box::new(inst)) as fmi2Component
    }))
    .unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| unsafe {
        let ptr = c as *mut Instance;
        if (*ptr).is_valid() {
            (*ptr).invalidate();
            drop(Box::from_raw(ptr));
        }
    }));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetDebugLogging", |inst| {
        let cats = unsafe { slice(categories, nCategories, "categories")? };
        let mut names = Vec::with_capacity(cats.len());
        for (k, p) in cats.iter().enumerate() {
            non_null(*p, &format!("categories[{k}]"))?;
            names.push(unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned());
        }
        inst.set_debug_logging(loggingOn != 0, &names)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetupExperiment", |inst| {
        inst.setup_experiment(
            (toleranceDefined != 0).then_some(tolerance),
            startTime,
            (stopTimeDefined != 0).then_some(stopTime),
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2EnterInitializationMode", |inst| {
        inst.enter_initialization_mode()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2ExitInitializationMode", |inst| {
        inst.exit_initialization_mode()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Terminate", |inst| inst.terminate())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Reset", |inst| inst.reset())
}

// --- exports: variables --------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetReal", |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let out = unsafe { slice_mut(value, nvr, "value")? };
        inst.get_real(vrs, out)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2GetInteger", |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let out = unsafe { slice_mut(value, nvr, "value")? };
        inst.get_integer(vrs, out)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2GetBoolean", |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let out = unsafe { slice_mut(value, nvr, "value")? };
        let mut b = vec![false; nvr];
        let s = inst.get_boolean(vrs, &mut b)?;
        for (o, x) in out.iter_mut().zip(b) {
            *o = x as fmi2Boolean;
        }
        Ok(s)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    call(c, "fmi2GetString", |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let out = unsafe { slice_mut(value, nvr, "value")? };
        let strings = inst.get_string(vrs)?;
        // The previous call's strings are released only now: they stay valid until this call.
        inst.string_buf = strings
            .into_iter()
            .map(|s| CString::new(s.replace('\0', "")).unwrap_or_default())
            .collect();
        for (o, s) in out.iter_mut().zip(&inst.string_buf) {
            *o = s.as_ptr();
        }
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetReal", |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let vals = unsafe { slice(value, nvr, "value")? };
        inst.set_real(vrs, vals)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2SetInteger", |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let vals = unsafe { slice(value, nvr, "value")? };
        inst.set_integer(vrs, vals)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2SetBoolean", |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let vals = unsafe { slice(value, nvr, "value")? };
        let b: Vec<bool> = vals.iter().map(|v| *v != 0).collect();
        inst.set_boolean(vrs, &b)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetString", |inst| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let vals = unsafe { slice(value, nvr, "value")? };
        let mut s = Vec::with_capacity(nvr);
        for (k, p) in vals.iter().enumerate() {
            non_null(*p, &format!("value[{k}] (vr {})", vrs[k]))?;
            s.push(unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned());
        }
        inst.set_string(vrs, &s)
    })
}

// --- exports: FMU state ----------------------------------------------------------------------

unsafe fn state_ref<'a>(st: fmi2FMUstate, what: &str) -> CallResult<&'a mut FmuState> {
    if st.is_null() {
        return Err(Failure::error(format!("{what} is NULL")));
    }
    let s = unsafe { &mut *(st as *mut FmuState) };
    if !s.is_valid() {
        return Err(Failure::error(format!(
            "{what} is not a live FMU state of this FMU (freed already?)"
        )));
    }
    Ok(s)
}

/// Stores `new` into `*slot`: overwrites the state it points to, or allocates one.
unsafe fn store_state(slot: *mut fmi2FMUstate, new: FmuState) -> CallResult<()> {
    unsafe {
        if (*slot).is_null() {
            *slot = Box::into_raw(Box::new(new)) as fmi2FMUstate;
        } else {
            let old = state_ref(*slot, "*FMUstate")?;
            *old = new;
        }
    }
    Ok(())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2GetFMUstate", |inst| {
        non_null(FMUstate, "FMUstate")?;
        let st = inst.get_state("fmi2GetFMUstate")?;
        unsafe { store_state(FMUstate, st)? };
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    call(c, "fmi2SetFMUstate", |inst| {
        let st = unsafe { state_ref(FMUstate, "FMUstate")? };
        inst.set_state(st)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2FreeFMUstate", |_inst| {
        non_null(FMUstate, "FMUstate")?;
        unsafe {
            if (*FMUstate).is_null() {
                return Ok(Status::Ok);
            }
            let st = state_ref(*FMUstate, "*FMUstate")?;
            st.invalidate();
            drop(Box::from_raw(st as *mut FmuState));
            *FMUstate = std::ptr::null_mut();
        }
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call(c, "fmi2SerializedFMUstateSize", |_inst| {
        let st = unsafe { state_ref(FMUstate, "FMUstate")? };
        non_null(size, "size")?;
        unsafe { *size = Instance::serialize_state(st).len() };
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call(c, "fmi2SerializeFMUstate", |_inst| {
        let st = unsafe { state_ref(FMUstate, "FMUstate")? };
        let bytes = Instance::serialize_state(st);
        if size < bytes.len() {
            return Err(Failure::error(format!(
                "the buffer has {size} bytes, the serialized state needs {} (see fmi2SerializedFMUstateSize)",
                bytes.len()
            )));
        }
        let buf = unsafe { slice_mut(serializedState as *mut u8, size, "serializedState")? };
        buf[..bytes.len()].copy_from_slice(&bytes);
        // Pad with JSON whitespace so a larger buffer still deserializes.
        buf[bytes.len()..].fill(b' ');
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2DeSerializeFMUstate", |inst| {
        non_null(FMUstate, "FMUstate")?;
        non_null(serializedState, "serializedState")?;
        let bytes = unsafe { slice(serializedState as *const u8, size, "serializedState")? };
        let st = inst.deserialize_state(bytes)?;
        unsafe { store_state(FMUstate, st)? };
        Ok(Status::Ok)
    })
}

// --- exports: unsupported capabilities ---------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetDirectionalDerivative", |_| {
        Err(Failure::error(
            "not supported by this FMU (providesDirectionalDerivative = false)",
        ))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetRealInputDerivatives", |_| {
        Err(Failure::error(
            "not supported by this FMU (canInterpolateInputs = false): inputs are held constant over each fmi2DoStep",
        ))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetRealOutputDerivatives", |_| {
        Err(Failure::error(
            "not supported by this FMU (maxOutputDerivativeOrder = 0)",
        ))
    })
}

// --- exports: co-simulation stepping -----------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2DoStep", |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2CancelStep", |_| {
        Err(Failure::error(
            "no fmi2DoStep is in progress: the FMU computes synchronously (canRunAsynchronuously = false)",
        ))
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    call(c, "fmi2GetStatus", |inst| {
        non_null(value, "value")?;
        inst.get_status("fmi2GetStatus", s)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetRealStatus", |inst| {
        non_null(value, "value")?;
        let t = inst.get_real_status(s)?;
        unsafe { *value = t };
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2GetIntegerStatus", |inst| {
        non_null(value, "value")?;
        inst.get_status("fmi2GetIntegerStatus", s)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2GetBooleanStatus", |inst| {
        non_null(value, "value")?;
        let b = inst.get_boolean_status(s)?;
        unsafe { *value = b as fmi2Boolean };
        Ok(Status::Ok)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    call(c, "fmi2GetStringStatus", |inst| {
        non_null(value, "value")?;
        inst.get_status("fmi2GetStringStatus", s)
    })
}

// The exports have exactly the signatures of the standard's header (fmi2FunctionTypes.h).
const _: [(); 0] = {
    let _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    let _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
    let _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    let _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
    let _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    let _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    let _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    let _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    let _: fmi2TerminateTYPE = Some(fmi2Terminate);
    let _: fmi2ResetTYPE = Some(fmi2Reset);
    let _: fmi2GetRealTYPE = Some(fmi2GetReal);
    let _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    let _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    let _: fmi2GetStringTYPE = Some(fmi2GetString);
    let _: fmi2SetRealTYPE = Some(fmi2SetReal);
    let _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    let _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    let _: fmi2SetStringTYPE = Some(fmi2SetString);
    let _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    let _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    let _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    let _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    let _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    let _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    let _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    let _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    let _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    let _: fmi2DoStepTYPE = Some(fmi2DoStep);
    let _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
    let _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
    let _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    let _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    let _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    let _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
    []
};

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    #[test]
    fn a_panic_is_caught_logged_and_returned_as_error() {
        let log = Arc::new(Mutex::new(Vec::<String>::new()));
        let log2 = Arc::clone(&log);
        let sink: instance::LogSink =
            Box::new(move |_, _, m: &str| log2.lock().unwrap().push(m.to_string()));
        let inst = Box::into_raw(Box::new(Instance::new(
            "p",
            DataDir(".".into()),
            false,
            sink,
        )));
        let s = unsafe { call(inst as fmi2Component, "fmi2DoStep", |_| panic!("boom")) };
        assert_eq!(s, ERROR);
        let m = log.lock().unwrap().clone();
        assert!(
            m.iter()
                .any(|x| x.starts_with("fmi2DoStep: internal error (panic: boom)")),
            "{m:?}"
        );
        assert_eq!(unsafe { (*inst).phase }, Phase::Error);
        unsafe { fmi2FreeInstance(inst as fmi2Component) };
    }

    #[test]
    fn resource_uris() {
        assert_eq!(
            resource_uri_to_path("file:///tmp/a%20b/resources").unwrap(),
            PathBuf::from("/tmp/a b/resources")
        );
        assert_eq!(
            resource_uri_to_path("file://localhost/x").unwrap(),
            PathBuf::from("/x")
        );
        assert_eq!(
            resource_uri_to_path("file:/x/y").unwrap(),
            PathBuf::from("/x/y")
        );
        assert!(resource_uri_to_path("http://h/x").is_err());
        assert!(resource_uri_to_path("file://remote/x").is_err());
    }
}
