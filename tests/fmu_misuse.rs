//! Misuse of the FMI API, one test per family: the status returned and the message logged
//! through the master's logger (function, value reference, state). Calls the `fmi` crate
//! can't make (NULL pointers, the unsupported functions) go through the raw bindings of
//! `fmi-sys` (libloading).

mod fmu_common;

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiImport;
use fmi_sys::fmi2::*;
use fmu_common::{assert_logged, fmu, messages, vr};
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

fn instantiated(name: &str) -> InstanceCS {
    let mut inst = fmu().instantiate(name, false).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    inst
}

fn initialized(name: &str) -> InstanceCS {
    let mut inst = instantiated(name);
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    inst
}

/// The FMU's shared library through the raw bindings, and what fmi2Instantiate needs.
struct Raw {
    b: Fmi2Binding,
    guid: CString,
    resources: CString,
    callbacks: Box<fmi2CallbackFunctions>,
}

impl Raw {
    fn new() -> Self {
        let f = fmu();
        let so = f.import.archive_path().join("binaries/linux64/SixDof.so");
        sixdof::fmi2::master::install_log_collector();
        Raw {
            b: unsafe { Fmi2Binding::new(so) }.unwrap(),
            guid: CString::new(f.import.model_description().guid.clone()).unwrap(),
            resources: CString::new(f.import.canonical_resource_path_string()).unwrap(),
            callbacks: Box::new(fmi2CallbackFunctions {
                logger: Some(fmi_sys::fmi2::logger::callback_logger_handler as _),
                allocateMemory: None,
                freeMemory: None,
                stepFinished: None,
                componentEnvironment: null_mut(),
            }),
        }
    }

    fn instantiate(&self, name: &str, ty: fmi2Type, guid: Option<&CStr>) -> fmi2Component {
        let n = CString::new(name).unwrap();
        unsafe {
            self.b.fmi2Instantiate(
                n.as_ptr(),
                ty,
                guid.map_or(null(), CStr::as_ptr),
                self.resources.as_ptr(),
                &*self.callbacks,
                0,
                0,
            )
        }
    }

    fn initialized(&self, name: &str) -> fmi2Component {
        let c = self.instantiate(name, fmi2Type_fmi2CoSimulation, Some(&self.guid));
        assert!(!c.is_null());
        unsafe {
            assert_eq!(
                self.b.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                fmi2Status_fmi2OK
            );
            assert_eq!(self.b.fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
            assert_eq!(self.b.fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
        }
        c
    }
}

#[test]
fn wrong_state() {
    // fmi2DoStep before initialization.
    let n = "misuse-state-dostep";
    let inst = instantiated(n);
    assert!(matches!(
        inst.do_step(0.0, 60.0, true),
        Err(Fmi2Error::Error)
    ));
    assert_logged(n, &["fmi2DoStep not allowed in state Instantiated"]);

    // A fixed parameter after initialization.
    let n = "misuse-state-param";
    let mut inst = initialized(n);
    assert!(matches!(
        inst.set_real(&[vr("mass_kg")], &[1.0]),
        Err(Fmi2Error::Error)
    ));
    assert_logged(
        n,
        &[
            "fmi2SetReal: mass_kg (vr 20) is a fixed parameter",
            "StepComplete",
        ],
    );
    // After an error the instance is in the error state until reset.
    assert!(inst.do_step(0.0, 60.0, true).is_err());
    assert_logged(n, &["fmi2DoStep not allowed in state Error"]);
    Common::reset(&mut inst).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    inst.do_step(0.0, 60.0, true).unwrap();

    // Initialization twice, terminate before initialization.
    let n = "misuse-state-init";
    let mut inst = initialized(n);
    assert!(Common::enter_initialization_mode(&mut inst).is_err());
    assert_logged(
        n,
        &["fmi2EnterInitializationMode not allowed in state StepComplete"],
    );
    let n = "misuse-state-terminate";
    let mut inst = instantiated(n);
    assert!(Common::terminate(&mut inst).is_err());
    assert_logged(n, &["fmi2Terminate not allowed in state Instantiated"]);
}

#[test]
fn null_pointers() {
    let raw = Raw::new();
    let n = "misuse-null";
    let c = raw.initialized(n);
    let out_vr = [vr("eiPosition_m_X")];
    unsafe {
        assert_eq!(
            raw.b.fmi2GetReal(c, out_vr.as_ptr(), 1, null_mut()),
            fmi2Status_fmi2Error
        );
        assert_logged(
            n,
            &["fmi2GetReal: value is NULL (with n = 1)", "StepComplete"],
        );
        raw.b.fmi2Reset(c);
        assert_eq!(
            raw.b.fmi2SetReal(c, null(), 1, [1.0].as_ptr()),
            fmi2Status_fmi2Error
        );
        assert_logged(n, &["fmi2SetReal: vr is NULL (with n = 1)", "Instantiated"]);
        raw.b.fmi2Reset(c);
        assert_eq!(raw.b.fmi2SetFMUstate(c, null_mut()), fmi2Status_fmi2Error);
        assert_logged(n, &["fmi2SetFMUstate: FMUstate is NULL"]);
        raw.b.fmi2Reset(c);
        let sv = [null::<c_char_t>()];
        assert_eq!(
            raw.b
                .fmi2SetString(c, [vr("case")].as_ptr(), 1, sv.as_ptr() as _),
            fmi2Status_fmi2Error
        );
        assert_logged(n, &["fmi2SetString: value[0] (vr 1) is NULL"]);
        // Zero-length arrays may be NULL.
        raw.b.fmi2Reset(c);
        assert_eq!(
            raw.b.fmi2GetReal(c, null(), 0, null_mut()),
            fmi2Status_fmi2Error
        ); // wrong state (Instantiated), not NULL
        raw.b.fmi2Reset(c);
        assert_eq!(raw.b.fmi2SetReal(c, null(), 0, null()), fmi2Status_fmi2OK);
        // A NULL instance: an error, and nothing to log to.
        assert_eq!(
            raw.b.fmi2DoStep(null_mut(), 0.0, 60.0, 1),
            fmi2Status_fmi2Error
        );
        raw.b.fmi2FreeInstance(null_mut()); // a no-op
        raw.b.fmi2FreeInstance(c);
    }
    // fmi2Instantiate without a GUID or without callbacks.
    let n = "misuse-null-instantiate";
    assert!(raw
        .instantiate(n, fmi2Type_fmi2CoSimulation, None)
        .is_null());
    assert_logged(n, &["fmi2Instantiate: fmuGUID is NULL"]);
    let c = unsafe {
        raw.b.fmi2Instantiate(
            c"x".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            raw.guid.as_ptr(),
            raw.resources.as_ptr(),
            null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
}

// c_char without pulling in libc.
#[allow(non_camel_case_types)]
type c_char_t = std::ffi::c_char;

#[test]
fn unknown_value_reference() {
    let n = "misuse-vr";
    let mut inst = initialized(n);
    let mut v = [0.0];
    assert!(matches!(
        inst.get_real(&[4242], &mut v),
        Err(Fmi2Error::Error)
    ));
    assert_logged(
        n,
        &[
            "fmi2GetReal: unknown value reference 4242 for type Real",
            "StepComplete",
        ],
    );
    // A value reference of another type.
    let n = "misuse-vr-type";
    let mut inst = initialized(n);
    assert!(inst.get_real(&[vr("case")], &mut v).is_err());
    assert_logged(
        n,
        &["unknown value reference 1 for type Real (case is of type String)"],
    );
    // An output cannot be set.
    let n = "misuse-vr-output";
    let mut inst = initialized(n);
    assert!(inst.set_real(&[vr("eiPosition_m_X")], &[0.0]).is_err());
    assert_logged(
        n,
        &["fmi2SetReal: eiPosition_m_X (vr 1001) is an output and cannot be set"],
    );
}

#[test]
fn non_finite_input() {
    for (k, bad) in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY]
        .into_iter()
        .enumerate()
    {
        let n = format!("misuse-nonfinite-{k}");
        let mut inst = initialized(&n);
        let u = vr("forceBody_N_X");
        assert!(matches!(inst.set_real(&[u], &[bad]), Err(Fmi2Error::Error)));
        assert_logged(
            &n,
            &[&format!(
                "fmi2SetReal: forceBody_N_X (vr {u}): value {bad} is not finite"
            )],
        );
    }
    // A parameter likewise, and nothing of a failing call is applied.
    let n = "misuse-nonfinite-param";
    let mut inst = instantiated(n);
    assert!(inst
        .set_real(&[vr("mass_kg"), vr("cmStructural_m_X")], &[5.0, f64::NAN])
        .is_err());
    assert_logged(n, &["cmStructural_m_X (vr 21): value NaN is not finite"]);
}

#[test]
fn bad_communication_step() {
    let n = "misuse-step-multiple";
    let inst = initialized(n);
    assert!(matches!(
        inst.do_step(0.0, 0.01, true),
        Err(Fmi2Error::Error)
    ));
    assert_logged(
        n,
        &["fmi2DoStep: communicationStepSize 0.01 s is not a multiple of the integration step 0.03125 s"],
    );
    let n = "misuse-step-time";
    let inst = initialized(n);
    assert!(inst.do_step(5.0, 60.0, true).is_err());
    assert_logged(
        n,
        &["fmi2DoStep: currentCommunicationPoint 5 s is not the current time 0 s"],
    );
    let n = "misuse-step-negative";
    let inst = initialized(n);
    assert!(inst.do_step(0.0, -1.0, true).is_err());
    assert_logged(n, &["communicationStepSize must be > 0, got -1"]);
}

#[test]
fn unknown_case_and_invalid_scenario() {
    let n = "misuse-case";
    let mut inst = instantiated(n);
    assert!(matches!(
        inst.set_string(&[vr("case")], &[CString::new("99Z").unwrap()]),
        Err(Fmi2Error::Error)
    ));
    assert_logged(
        n,
        &["fmi2SetString: case (vr 1) = '99Z': unknown case '99Z'"],
    );

    let n = "misuse-scenario-file";
    let mut inst = instantiated(n);
    assert!(inst
        .set_string(
            &[vr("scenarioFile")],
            &[CString::new("/nonexistent/x.toml").unwrap()]
        )
        .is_err());
    assert_logged(n, &["cannot read scenario file '/nonexistent/x.toml'"]);

    // A gravity field that is not there: refused when set, naming the resolved path.
    for (k, field) in ["earth_JGM3.gfc", "/nonexistent/f.gfc", ""]
        .iter()
        .enumerate()
    {
        let n = format!("misuse-gravity-field-{k}");
        let mut inst = instantiated(&n);
        assert!(matches!(
            inst.set_string(&[vr("gravityField")], &[CString::new(*field).unwrap()]),
            Err(Fmi2Error::Error)
        ));
        let shown = if field.starts_with('/') {
            field.to_string()
        } else {
            format!("resources/{field}")
        };
        assert_logged(
            &n,
            &[
                &format!("fmi2SetString: gravityField (vr 3) = '{field}': no gravity-field file"),
                &shown,
                "an absolute path is taken as is",
            ],
        );
    }

    // Simulation::new / scenario validation errors surface at fmi2ExitInitializationMode.
    let n = "misuse-scenario-invalid";
    let mut inst = instantiated(n);
    Common::enter_initialization_mode(&mut inst).unwrap();
    inst.set_real(&[vr("mass_kg")], &[-5.0]).unwrap();
    assert!(Common::exit_initialization_mode(&mut inst).is_err());
    assert_logged(
        n,
        &[
            "fmi2ExitInitializationMode: cannot build the scenario",
            "vehicle.mass_kg must be > 0",
        ],
    );
}

#[test]
fn unsupported_functions() {
    let n = "misuse-unsupported-dd";
    let inst = initialized(n);
    let mut dv = [0.0];
    assert!(matches!(
        inst.get_directional_derivative(
            &[vr("eiPosition_m_X")],
            &[vr("forceBody_N_X")],
            &[1.0],
            &mut dv
        ),
        Err(Fmi2Error::Error)
    ));
    assert_logged(
        n,
        &["fmi2GetDirectionalDerivative: not supported by this FMU (providesDirectionalDerivative = false)"],
    );

    let raw = Raw::new();
    let cases: [(&str, &str); 3] = [
        (
            "fmi2SetRealInputDerivatives",
            "canInterpolateInputs = false",
        ),
        (
            "fmi2GetRealOutputDerivatives",
            "maxOutputDerivativeOrder = 0",
        ),
        ("fmi2CancelStep", "no fmi2DoStep is in progress"),
    ];
    for (f, why) in cases {
        let n = format!("misuse-unsupported-{f}");
        let c = raw.initialized(&n);
        let vrs = [vr("forceBody_N_X")];
        let order = [1];
        let mut val = [0.0];
        let s = unsafe {
            match f {
                "fmi2SetRealInputDerivatives" => raw.b.fmi2SetRealInputDerivatives(
                    c,
                    vrs.as_ptr(),
                    1,
                    order.as_ptr(),
                    val.as_ptr(),
                ),
                "fmi2GetRealOutputDerivatives" => raw.b.fmi2GetRealOutputDerivatives(
                    c,
                    vrs.as_ptr(),
                    1,
                    order.as_ptr(),
                    val.as_mut_ptr(),
                ),
                _ => raw.b.fmi2CancelStep(c),
            }
        };
        assert_eq!(s, fmi2Status_fmi2Error, "{f}");
        assert_logged(&n, &[f, why]);
        unsafe { raw.b.fmi2FreeInstance(c) };
    }

    // Status inquiries the FMU can't answer are fmi2Discard (and do not break the instance).
    let n = "misuse-status";
    let c = raw.initialized(n);
    unsafe {
        let mut st = 0;
        assert_eq!(
            raw.b
                .fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut st),
            fmi2Status_fmi2Discard
        );
        let m = messages(n);
        assert!(
            m.iter().any(|x| x
                .message
                .contains("fmi2GetStatus: status kind fmi2DoStepStatus is not available")),
            "{m:?}"
        );
        let mut t = -1.0;
        assert_eq!(
            raw.b
                .fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t),
            fmi2Status_fmi2OK
        );
        assert_eq!(t, 0.0);
        assert_eq!(raw.b.fmi2DoStep(c, 0.0, 60.0, 1), fmi2Status_fmi2OK);
        assert_eq!(
            raw.b
                .fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t),
            fmi2Status_fmi2OK
        );
        assert_eq!(t, 60.0);
        let mut b = 1;
        assert_eq!(
            raw.b
                .fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut b),
            fmi2Status_fmi2OK
        );
        assert_eq!(b, 0);
        raw.b.fmi2FreeInstance(c);
    }
}

#[test]
fn instantiation_checks() {
    let raw = Raw::new();
    let n = "misuse-guid";
    assert!(raw
        .instantiate(n, fmi2Type_fmi2CoSimulation, Some(c"{not-the-guid}"))
        .is_null());
    assert_logged(
        n,
        &["fmi2Instantiate: fmuGUID '{not-the-guid}' does not match"],
    );
    let n = "misuse-me";
    assert!(raw
        .instantiate(n, fmi2Type_fmi2ModelExchange, Some(&raw.guid))
        .is_null());
    assert_logged(
        n,
        &["fmi2Instantiate: fmuType 0 is not supported: this FMU implements Co-Simulation"],
    );
}

#[test]
fn inquiry_strings_and_state_functions() {
    let raw = Raw::new();
    unsafe {
        assert_eq!(CStr::from_ptr(raw.b.fmi2GetTypesPlatform()), c"default");
        assert_eq!(CStr::from_ptr(raw.b.fmi2GetVersion()), c"2.0");
    }
    let n = "misuse-strings";
    let c = raw.initialized(n);
    unsafe {
        let vrs = [vr("case"), vr("scenarioFile")];
        let mut p = [null(); 2];
        assert_eq!(
            raw.b.fmi2GetString(c, vrs.as_ptr(), 2, p.as_mut_ptr()),
            fmi2Status_fmi2OK
        );
        // Still valid after other calls on the instance.
        assert_eq!(raw.b.fmi2DoStep(c, 0.0, 60.0, 1), fmi2Status_fmi2OK);
        assert_eq!(CStr::from_ptr(p[0]), c"2");
        assert_eq!(CStr::from_ptr(p[1]), c"");

        // FMU state: free sets the pointer to NULL; a freed state is refused.
        let mut st: fmi2FMUstate = null_mut();
        assert_eq!(raw.b.fmi2GetFMUstate(c, &mut st), fmi2Status_fmi2OK);
        let mut size = 0;
        assert_eq!(
            raw.b.fmi2SerializedFMUstateSize(c, st, &mut size),
            fmi2Status_fmi2OK
        );
        let mut small = vec![0 as c_char_t; size - 1];
        assert_eq!(
            raw.b
                .fmi2SerializeFMUstate(c, st, small.as_mut_ptr(), size - 1),
            fmi2Status_fmi2Error
        );
        assert_logged(n, &["fmi2SerializeFMUstate: the buffer has"]);
        raw.b.fmi2Reset(c);
        assert_eq!(raw.b.fmi2FreeFMUstate(c, &mut st), fmi2Status_fmi2OK);
        assert!(st.is_null());
        assert_eq!(
            raw.b.fmi2DeSerializeFMUstate(c, c"{}".as_ptr(), 2, &mut st),
            fmi2Status_fmi2Error
        );
        assert_logged(
            n,
            &["fmi2DeSerializeFMUstate: not a serialized state of this FMU"],
        );
        raw.b.fmi2FreeInstance(c);
    }
}

#[test]
fn debug_logging_categories() {
    let n = "misuse-logging";
    let mut inst = instantiated(n);
    inst.set_debug_logging(true, &["logAll"]).unwrap();
    assert!(inst.set_debug_logging(true, &["logNoSuch"]).is_err());
    assert_logged(
        n,
        &["fmi2SetDebugLogging: unknown log category 'logNoSuch'"],
    );
}
