//! The FMUs under hostile or careless use (issue 19): bounded work per fmi2DoStep, bounded and
//! non-blocking scenario files, serialized states that are versioned, checksummed, bound to
//! the instance's GUID and scenario and checked for consistency, and a controller that never
//! calls degenerate inputs "on target".

mod fmu_common;

use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::Fmi2Res;
use fmi::traits::FmiStatus;
use fmu_common::{assert_logged, fmu, initialized, messages, vr};
use sixdof::fmi2::instance::STATE_FORMAT_VERSION;
use sixdof::fmi2::variables::guid;
use std::ffi::CString;
use std::time::Instant;

#[test]
fn a_huge_communication_step_is_refused_at_once() {
    let inst = initialized("rel-dostep", "2");
    let t0 = Instant::now();
    assert!(inst.do_step(0.0, 1e9, true).is_err());
    assert!(t0.elapsed().as_secs_f64() < 1.0);
    assert_logged(
        "rel-dostep",
        &[
            "3.200e10 integration steps",
            "limit of 1e7 steps per fmi2DoStep",
        ],
    );
}

#[test]
fn an_integration_step_below_the_limit_is_refused() {
    let name = "rel-tiny-step";
    let mut inst = fmu().instantiate(name, false).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    inst.set_real(&[vr("integrationStep_s")], &[1e-9]).unwrap();
    assert!(Common::exit_initialization_mode(&mut inst).is_err());
    assert_logged(name, &["integrator.step_s must be ≥ 0.0001 s"]);
}

#[test]
fn a_device_or_fifo_as_scenario_file_is_refused_without_blocking() {
    let dir = std::env::temp_dir().join(format!("sixdof-rel-fifo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("scenario.toml");
    let _ = std::fs::remove_file(&fifo);
    let c = CString::new(fifo.to_str().unwrap()).unwrap();
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    for (name, path, want) in [
        ("rel-dev-zero", "/dev/zero", "a character device"),
        ("rel-fifo", fifo.to_str().unwrap(), "a FIFO"),
    ] {
        let mut inst = fmu().instantiate(name, false).unwrap();
        Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
        let t0 = Instant::now();
        let r = inst.set_string(&[vr("scenarioFile")], &[CString::new(path).unwrap()]);
        assert!(r.is_err());
        assert!(t0.elapsed().as_secs_f64() < 1.0);
        assert_logged(name, &["not a regular file", want]);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A serialized state of case `case` after `steps` steps of 60 s.
fn state_bytes(name: &str, case: &str, steps: u32) -> Vec<u8> {
    let mut inst = initialized(name, case);
    for k in 0..steps {
        inst.do_step(f64::from(k) * 60.0, 60.0, true).unwrap();
    }
    let st = inst.get_fmu_state().unwrap();
    inst.serialize_fmu_state(&st).unwrap()
}

#[test]
fn every_bit_flip_of_a_serialized_state_is_refused() {
    let bytes = state_bytes("rel-flip-src", "9D", 15);
    let mut inst = fmu().instantiate("rel-flip", false).unwrap();
    // The intact state is accepted.
    let st = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&st).ok().unwrap();
    // 300 flips spread over the whole state (the issue found 12 of 300 accepted).
    let mut accepted = 0;
    for k in 0..300usize {
        let mut b = bytes.clone();
        let i = k * (b.len() - 1) / 299;
        b[i] ^= 1 << (k % 8);
        if inst.deserialize_fmu_state(&b).is_ok() {
            accepted += 1;
        }
    }
    assert_eq!(accepted, 0);
    let m = messages("rel-flip");
    assert!(
        m.iter().any(|x| x.message.contains("checksum mismatch")),
        "{m:?}"
    );
}

/// The state re-sealed after `edit` of its JSON payload (a crafted state: the checksum is
/// right, so only the consistency checks can refuse it).
fn crafted(bytes: &[u8], edit: impl Fn(&mut serde_json::Value)) -> Vec<u8> {
    let payload = fmi2_export::state::open(bytes, guid(), STATE_FORMAT_VERSION).unwrap();
    let mut v: serde_json::Value = serde_json::from_slice(payload).unwrap();
    edit(&mut v);
    fmi2_export::state::seal(
        guid(),
        STATE_FORMAT_VERSION,
        &serde_json::to_vec(&v).unwrap(),
    )
}

#[test]
fn crafted_states_are_refused_by_their_consistency() {
    let bytes = state_bytes("rel-craft-src", "9D", 15);
    let name = "rel-craft";
    let mut inst = fmu().instantiate(name, false).unwrap();
    // The untouched payload re-sealed is fine (the test's sealing is the FMU's).
    assert!(inst.deserialize_fmu_state(&crafted(&bytes, |_| {})).is_ok());
    type Edit = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(Edit, &str)> = vec![
        (
            // step_index behind t: doStep used to return OK without advancing.
            Box::new(|v| v["sim"][1]["step_index"] = 100.into()),
            "step index 100 does not match its time 900 s",
        ),
        (
            Box::new(|v| {
                v["sim"][1]["state"][0] = 1.0.into();
                v["sim"][1]["state"][1] = 0.0.into();
                v["sim"][1]["state"][2] = 0.0.into();
            }),
            "|r| = 1 m is inside the Earth",
        ),
        (
            Box::new(|v| v["sim"][1]["state"][6] = 2.0.into()),
            "quaternion has norm",
        ),
        (
            Box::new(|v| v["params"]["case"] = "3B".into()),
            "not the one its parameters select",
        ),
        (Box::new(|v| v["inputs"][0] = 5.0.into()), "inputs differ"),
        (
            Box::new(|v| v["phase"] = "Instantiated".into()),
            "an instantiated state has no simulation",
        ),
        (
            Box::new(|v| v["start_time"] = serde_json::Value::Null),
            "invalid type",
        ),
    ];
    for (k, (edit, want)) in cases.iter().enumerate() {
        let b = crafted(&bytes, edit);
        assert!(inst.deserialize_fmu_state(&b).is_err(), "case {k} accepted");
        assert_logged(name, &[want]);
    }
}

#[test]
fn a_state_of_another_case_is_refused_and_the_case_stays() {
    let donor = state_bytes("rel-donor", "3B", 2);
    let name = "rel-bound";
    let mut inst = initialized(name, "9D");
    let st = inst.deserialize_fmu_state(&donor).unwrap();
    assert!(inst.set_fmu_state(&st).ok().is_err());
    assert_logged(
        name,
        &["the state belongs to case '3B', this instance runs case '9D'"],
    );
    // A fresh state (taken before anything was chosen) is every instance's start.
    let mut start = fmu().instantiate("rel-start", false).unwrap();
    let st0 = start.get_fmu_state().unwrap();
    let fresh_bytes = start.serialize_fmu_state(&st0).unwrap();
    let st = inst.deserialize_fmu_state(&fresh_bytes).unwrap();
    inst.set_fmu_state(&st).ok().unwrap();
    // A fresh instance takes it (restoring a run in a new process).
    let mut fresh = fmu().instantiate("rel-fresh", false).unwrap();
    let st = fresh.deserialize_fmu_state(&donor).unwrap();
    fresh.set_fmu_state(&st).ok().unwrap();
    let mut s = [CString::default()];
    fresh.get_string(&[vr("case")], &mut s).unwrap();
    assert_eq!(s[0].to_str().unwrap(), "3B");
}

#[test]
fn the_controller_reports_degenerate_inputs_and_never_zero_error() {
    let f = sixdof::fmi2::master::Fmu::load(fmu_common::controller_fmu_path()).unwrap();
    let name = "rel-controller";
    let mut c = f.instantiate(name, false).unwrap();
    Common::setup_experiment(&mut c, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut c).unwrap();
    Common::exit_initialization_mode(&mut c).unwrap();
    let ins: Vec<u32> = gnc_controller::INPUT_NAMES
        .iter()
        .map(|n| f.vr(n).unwrap())
        .collect();
    let (valid, err, tq) = (
        f.vr("measurementsValid").unwrap(),
        f.vr("pointingError_deg").unwrap(),
        f.vr("torqueBody_Nm_X").unwrap(),
    );
    let sc = sixdof::sim::scenario::case("2").unwrap();
    let (r, v) = (sc.orbit.position_j2000_m, sc.orbit.velocity_j2000_m_s);
    let good = [
        1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, r[0], r[1], r[2], v[0], v[1], v[2],
    ];
    let mut zero_q = good;
    zero_q[..4].copy_from_slice(&[0.0; 4]);
    let mut zero_r = good;
    zero_r[7..10].copy_from_slice(&[0.0; 3]);
    let mut parallel = good;
    parallel[10..13].copy_from_slice(&[r[0] * 1e-3, r[1] * 1e-3, r[2] * 1e-3]);
    let mut t = 0.0;
    for (inputs, ok, why) in [
        (good, true, ""),
        (zero_q, false, "norm 0"),
        (zero_r, false, "eiPosition_m_* is zero"),
        (parallel, false, "parallel"),
        (good, true, ""),
    ] {
        c.set_real(&ins, &inputs).unwrap();
        let status = c.do_step(t, 1.0, true).unwrap();
        t += 1.0;
        let mut b = [0];
        c.get_boolean(&[valid], &mut b).unwrap();
        let mut x = [0.0; 2];
        c.get_real(&[err, tq], &mut x).unwrap();
        assert_eq!(b[0] != 0, ok, "{why}");
        if ok {
            assert!(matches!(status, Fmi2Res::OK));
            assert!(x[0].is_finite() && x[0] > 0.0, "{x:?}");
        } else {
            assert!(matches!(status, Fmi2Res::Warning), "{why}");
            assert!(x[0].is_nan() && x[1] == 0.0, "{why}: {x:?}");
            let m = messages(name);
            assert!(
                m.iter().any(|w| w.level == log::Level::Warn
                    && w.message.contains(why)
                    && w.message.contains("measurementsValid = false")),
                "{why}: {m:?}"
            );
        }
    }
}
