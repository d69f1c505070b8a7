//! The C side of the export layer: generic implementations of every FMI 2.0 Co-Simulation
//! function for a type implementing [`Fmi2Instance`], and the [`export_fmi2!`](crate::export_fmi2)
//! macro that emits the `#[no_mangle]` symbols calling them.
//!
//! # Safety
//! All functions are `unsafe`: the caller (an FMI master) must pass the pointers the FMI 2.0
//! standard prescribes: a component returned by `fmi2Instantiate` of the same FMU and not yet
//! freed, arrays of at least the stated length. NULL pointers are detected and reported;
//! dangling ones cannot be.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use crate::{CallResult, Failure, Fmi2Instance, LogSink, Phase, Status};
use fmi_sys::fmi2::*;
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

pub const ERROR: fmi2Status = fmi2Status_fmi2Error;

pub fn code(s: Status) -> fmi2Status {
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
pub unsafe fn call<M: Fmi2Instance>(
    c: fmi2Component,
    fname: &'static str,
    body: impl FnOnce(&mut M) -> CallResult<Status>,
) -> fmi2Status {
    if c.is_null() {
        return ERROR; // no instance, so no logger to say why
    }
    let ptr = c as *mut M;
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
                        inst.name(),
                        inst.phase()
                    ),
                );
                match status {
                    Status::Error if inst.phase() != Phase::Fatal => inst.set_phase(Phase::Error),
                    Status::Fatal => inst.set_phase(Phase::Fatal),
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
                    inst.name(),
                    inst.phase()
                );
                inst.set_phase(Phase::Error);
                inst.log(Status::Error, &msg);
            }));
            ERROR
        }
    }
}

/// A slice from a C array, or a failure naming the NULL argument.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(Failure::error(format!("{what} is NULL (with n = {n})")))
    } else {
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(Failure::error(format!("{what} is NULL (with n = {n})")))
    } else {
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

pub fn non_null<T>(p: *const T, what: &str) -> CallResult<()> {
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

// --- inquiry -----------------------------------------------------------------------------------

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

// --- life cycle --------------------------------------------------------------------------------

pub unsafe fn instantiate<M: Fmi2Instance>(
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
        if guid != M::guid() {
            return fail(format!(
                "fmuGUID '{guid}' does not match this FMU's GUID '{}' (modelDescription.xml and binary from different builds?)",
                M::guid()
            ));
        }
        let dir = if fmuResourceLocation.is_null() {
            if M::NEEDS_RESOURCES {
                return fail(
                    "fmuResourceLocation is NULL: the FMU needs its resources/ folder".into(),
                );
            }
            PathBuf::new()
        } else {
            let uri = CStr::from_ptr(fmuResourceLocation).to_string_lossy();
            match resource_uri_to_path(&uri) {
                Ok(d) if M::NEEDS_RESOURCES && !d.is_dir() => {
                    return fail(format!(
                        "fmuResourceLocation '{uri}' is not a directory ({})",
                        d.display()
                    ));
                }
                Ok(d) => d,
                Err(e) if M::NEEDS_RESOURCES => return fail(e),
                Err(_) => PathBuf::new(),
            }
        };
        let sink: LogSink = Box::new(move |s, cat, msg| clog.log(s, cat, msg));
        let inst = M::instantiate(&name, dir, loggingOn != 0, sink);
        inst.log(
            Status::Ok,
            &format!("fmi2Instantiate: instance '{name}' created"),
        );
        Box::into_raw(Box::new(inst)) as fmi2Component
    }))
    .unwrap_or(std::ptr::null_mut())
}

pub unsafe fn free_instance<M: Fmi2Instance>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| unsafe {
        let ptr = c as *mut M;
        if (*ptr).is_valid() {
            (*ptr).invalidate();
            drop(Box::from_raw(ptr));
        }
    }));
}

pub unsafe fn set_debug_logging<M: Fmi2Instance>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetDebugLogging", |inst: &mut M| {
        let cats = unsafe { slice(categories, nCategories, "categories")? };
        let mut names = Vec::with_capacity(cats.len());
        for (k, p) in cats.iter().enumerate() {
            non_null(*p, &format!("categories[{k}]"))?;
            names.push(unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned());
        }
        inst.set_debug_logging(loggingOn != 0, &names)
    })
}

pub unsafe fn setup_experiment<M: Fmi2Instance>(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetupExperiment", |inst: &mut M| {
        inst.setup_experiment(
            (toleranceDefined != 0).then_some(tolerance),
            startTime,
            (stopTimeDefined != 0).then_some(stopTime),
        )
    })
}

pub unsafe fn enter_initialization_mode<M: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2EnterInitializationMode", |inst: &mut M| {
        inst.enter_initialization_mode()
    })
}

pub unsafe fn exit_initialization_mode<M: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2ExitInitializationMode", |inst: &mut M| {
        inst.exit_initialization_mode()
    })
}

pub unsafe fn terminate<M: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Terminate", |inst: &mut M| inst.terminate())
}

pub unsafe fn reset<M: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2Reset", |inst: &mut M| inst.reset())
}

// --- variables ---------------------------------------------------------------------------------

pub unsafe fn get_real<M: Fmi2Instance>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetReal", |inst: &mut M| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let out = unsafe { slice_mut(value, nvr, "value")? };
        inst.get_real(vrs, out)
    })
}

pub unsafe fn get_integer<M: Fmi2Instance>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2GetInteger", |inst: &mut M| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let out = unsafe { slice_mut(value, nvr, "value")? };
        inst.get_integer(vrs, out)
    })
}

pub unsafe fn get_boolean<M: Fmi2Instance>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2GetBoolean", |inst: &mut M| {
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

pub unsafe fn get_string<M: Fmi2Instance>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    call(c, "fmi2GetString", |inst: &mut M| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let out = unsafe { slice_mut(value, nvr, "value")? };
        let strings = inst.get_string(vrs)?;
        // The previous call's strings are released only now: they stay valid until this call.
        let buf = inst.string_buf();
        *buf = strings
            .into_iter()
            .map(|s| CString::new(s.replace('\0', "")).unwrap_or_default())
            .collect();
        for (o, s) in out.iter_mut().zip(buf.iter()) {
            *o = s.as_ptr();
        }
        Ok(Status::Ok)
    })
}

pub unsafe fn set_real<M: Fmi2Instance>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    call(c, "fmi2SetReal", |inst: &mut M| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let vals = unsafe { slice(value, nvr, "value")? };
        inst.set_real(vrs, vals)
    })
}

pub unsafe fn set_integer<M: Fmi2Instance>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2SetInteger", |inst: &mut M| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let vals = unsafe { slice(value, nvr, "value")? };
        inst.set_integer(vrs, vals)
    })
}

pub unsafe fn set_boolean<M: Fmi2Instance>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2SetBoolean", |inst: &mut M| {
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let vals = unsafe { slice(value, nvr, "value")? };
        let b: Vec<bool> = vals.iter().map(|v| *v != 0).collect();
        inst.set_boolean(vrs, &b)
    })
}

pub unsafe fn set_string<M: Fmi2Instance>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    call(c, "fmi2SetString", |inst: &mut M| {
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

// --- FMU state ---------------------------------------------------------------------------------

/// What an `fmi2FMUstate` points to: the model's state and a magic number that marks it live.
pub struct StateBox<S> {
    magic: u64,
    pub state: S,
}

unsafe fn state_ref<'a, M: Fmi2Instance>(
    st: fmi2FMUstate,
    what: &str,
) -> CallResult<&'a mut StateBox<M::State>> {
    if st.is_null() {
        return Err(Failure::error(format!("{what} is NULL")));
    }
    let s = unsafe { &mut *(st as *mut StateBox<M::State>) };
    if s.magic != M::STATE_MAGIC {
        return Err(Failure::error(format!(
            "{what} is not a live FMU state of this FMU (freed already?)"
        )));
    }
    Ok(s)
}

/// Stores `new` into `*slot`: overwrites the state it points to, or allocates one.
unsafe fn store_state<M: Fmi2Instance>(slot: *mut fmi2FMUstate, new: M::State) -> CallResult<()> {
    unsafe {
        if (*slot).is_null() {
            *slot = Box::into_raw(Box::new(StateBox {
                magic: M::STATE_MAGIC,
                state: new,
            })) as fmi2FMUstate;
        } else {
            let old = state_ref::<M>(*slot, "*FMUstate")?;
            old.state = new;
        }
    }
    Ok(())
}

pub unsafe fn get_fmu_state<M: Fmi2Instance>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2GetFMUstate", |inst: &mut M| {
        non_null(FMUstate, "FMUstate")?;
        let st = inst.get_state("fmi2GetFMUstate")?;
        unsafe { store_state::<M>(FMUstate, st)? };
        Ok(Status::Ok)
    })
}

pub unsafe fn set_fmu_state<M: Fmi2Instance>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2SetFMUstate", |inst: &mut M| {
        let st = unsafe { state_ref::<M>(FMUstate, "FMUstate")? };
        inst.set_state(&st.state)
    })
}

pub unsafe fn free_fmu_state<M: Fmi2Instance>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2FreeFMUstate", |_inst: &mut M| {
        non_null(FMUstate, "FMUstate")?;
        unsafe {
            if (*FMUstate).is_null() {
                return Ok(Status::Ok);
            }
            let st = state_ref::<M>(*FMUstate, "*FMUstate")?;
            st.magic = 0;
            drop(Box::from_raw(st as *mut StateBox<M::State>));
            *FMUstate = std::ptr::null_mut();
        }
        Ok(Status::Ok)
    })
}

pub unsafe fn serialized_fmu_state_size<M: Fmi2Instance>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call(c, "fmi2SerializedFMUstateSize", |_inst: &mut M| {
        let st = unsafe { state_ref::<M>(FMUstate, "FMUstate")? };
        non_null(size, "size")?;
        unsafe { *size = M::serialize_state(&st.state).len() };
        Ok(Status::Ok)
    })
}

pub unsafe fn serialize_fmu_state<M: Fmi2Instance>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    call(c, "fmi2SerializeFMUstate", |_inst: &mut M| {
        let st = unsafe { state_ref::<M>(FMUstate, "FMUstate")? };
        let bytes = M::serialize_state(&st.state);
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

pub unsafe fn de_serialize_fmu_state<M: Fmi2Instance>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, "fmi2DeSerializeFMUstate", |inst: &mut M| {
        non_null(FMUstate, "FMUstate")?;
        non_null(serializedState, "serializedState")?;
        let bytes = unsafe { slice(serializedState as *const u8, size, "serializedState")? };
        let st = inst.deserialize_state(bytes)?;
        unsafe { store_state::<M>(FMUstate, st)? };
        Ok(Status::Ok)
    })
}

// --- unsupported capabilities ------------------------------------------------------------------

pub unsafe fn get_directional_derivative<M: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2GetDirectionalDerivative", |_: &mut M| {
        Err(Failure::error(
            "not supported by this FMU (providesDirectionalDerivative = false)",
        ))
    })
}

pub unsafe fn set_real_input_derivatives<M: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2SetRealInputDerivatives", |_: &mut M| {
        Err(Failure::error(
            "not supported by this FMU (canInterpolateInputs = false): inputs are held constant over each fmi2DoStep",
        ))
    })
}

pub unsafe fn get_real_output_derivatives<M: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2GetRealOutputDerivatives", |_: &mut M| {
        Err(Failure::error(
            "not supported by this FMU (maxOutputDerivativeOrder = 0)",
        ))
    })
}

// --- co-simulation stepping --------------------------------------------------------------------

pub unsafe fn do_step<M: Fmi2Instance>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
) -> fmi2Status {
    call(c, "fmi2DoStep", |inst: &mut M| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

pub unsafe fn cancel_step<M: Fmi2Instance>(c: fmi2Component) -> fmi2Status {
    call(c, "fmi2CancelStep", |_: &mut M| {
        Err(Failure::error(
            "no fmi2DoStep is in progress: the FMU computes synchronously (canRunAsynchronuously = false)",
        ))
    })
}

pub unsafe fn get_status<M: Fmi2Instance>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    call(c, "fmi2GetStatus", |inst: &mut M| {
        non_null(value, "value")?;
        inst.get_status("fmi2GetStatus", s)
    })
}

pub unsafe fn get_real_status<M: Fmi2Instance>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    call(c, "fmi2GetRealStatus", |inst: &mut M| {
        non_null(value, "value")?;
        let t = inst.get_real_status(s)?;
        unsafe { *value = t };
        Ok(Status::Ok)
    })
}

pub unsafe fn get_integer_status<M: Fmi2Instance>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call(c, "fmi2GetIntegerStatus", |inst: &mut M| {
        non_null(value, "value")?;
        inst.get_status("fmi2GetIntegerStatus", s)
    })
}

pub unsafe fn get_boolean_status<M: Fmi2Instance>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call(c, "fmi2GetBooleanStatus", |inst: &mut M| {
        non_null(value, "value")?;
        let b = inst.get_boolean_status(s)?;
        unsafe { *value = b as fmi2Boolean };
        Ok(Status::Ok)
    })
}

pub unsafe fn get_string_status<M: Fmi2Instance>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    call(c, "fmi2GetStringStatus", |inst: &mut M| {
        non_null(value, "value")?;
        inst.get_status("fmi2GetStringStatus", s)
    })
}

/// Emits the `#[no_mangle]` FMI 2.0 Co-Simulation exports of a cdylib for the instance type
/// `$ty` (which implements [`Fmi2Instance`]), each a one-line call of the generic function of
/// [`ffi`](crate::ffi) of the same name, and a compile-time check that every export has
/// exactly the signature of the standard's header (`fmi2FunctionTypes.h`).
///
/// Invoke it once per cdylib (the symbols are global). A crate that is also linked as an rlib
/// into a program that links another FMU's exports must keep the invocation out of that
/// program (see `gnc-controller-fmu`, the controller's export-only crate).
#[macro_export]
macro_rules! export_fmi2 {
    ($ty:ty) => {
        mod __fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use $crate::ffi as f;
            use $crate::sys::fmi2::*;
            type M = $ty;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                f::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                f::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: fmi2Type,
                fmuGUID: fmi2String,
                fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                unsafe {
                    f::instantiate::<M>(
                        instanceName,
                        fmuType,
                        fmuGUID,
                        fmuResourceLocation,
                        functions,
                        visible,
                        loggingOn,
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { f::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                loggingOn: fmi2Boolean,
                nCategories: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                unsafe { f::set_debug_logging::<M>(c, loggingOn, nCategories, categories) }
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
                unsafe {
                    f::setup_experiment::<M>(
                        c,
                        toleranceDefined,
                        tolerance,
                        startTime,
                        stopTimeDefined,
                        stopTime,
                    )
                }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { f::enter_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { f::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { f::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { f::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { f::get_real::<M>(c, vr, nvr, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { f::get_integer::<M>(c, vr, nvr, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::get_boolean::<M>(c, vr, nvr, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { f::get_string::<M>(c, vr, nvr, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { f::set_real::<M>(c, vr, nvr, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { f::set_integer::<M>(c, vr, nvr, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::set_boolean::<M>(c, vr, nvr, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                unsafe { f::set_string::<M>(c, vr, nvr, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::get_fmu_state::<M>(c, FMUstate) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::set_fmu_state::<M>(c, FMUstate) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::free_fmu_state::<M>(c, FMUstate) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { f::serialized_fmu_state_size::<M>(c, FMUstate, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                serializedState: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { f::serialize_fmu_state::<M>(c, FMUstate, serializedState, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                serializedState: *const fmi2Byte,
                size: usize,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::de_serialize_fmu_state::<M>(c, serializedState, size, FMUstate) }
            }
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
                unsafe { f::get_directional_derivative::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { f::set_real_input_derivatives::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { f::get_real_output_derivatives::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                currentCommunicationPoint: fmi2Real,
                communicationStepSize: fmi2Real,
                _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::do_step::<M>(c, currentCommunicationPoint, communicationStepSize) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { f::cancel_step::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                unsafe { f::get_status::<M>(c, s, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { f::get_real_status::<M>(c, s, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { f::get_integer_status::<M>(c, s, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::get_boolean_status::<M>(c, s, value) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { f::get_string_status::<M>(c, s, value) }
            }

            // The exports have exactly the signatures of the standard's header.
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
        }
        pub use __fmi2_exports::*;
    };
}

#[cfg(test)]
mod tests {
    use super::*;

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
