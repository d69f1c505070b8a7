//! FMU state: get → continue → set → continue reproduces the outputs bit for bit; serialize →
//! free the instance → deserialize into a new instance likewise.

mod fmu_common;

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiStatus;
use fmu_common::{fmu, initialized, vr};
use std::ffi::CString;

fn outputs(inst: &mut InstanceCS) -> Vec<u64> {
    let vrs = fmu().output_vrs().unwrap();
    let mut v = vec![0.0; vrs.len()];
    inst.get_real(&vrs, &mut v).unwrap();
    v.into_iter().map(f64::to_bits).collect()
}

/// Steps `n` times by `h` from `t0`, returning the output bits after each step.
fn run(inst: &mut InstanceCS, t0: f64, h: f64, n: u32) -> Vec<Vec<u64>> {
    (0..n)
        .map(|k| {
            let t = t0 + f64::from(k) * h;
            inst.do_step(t, h, true).unwrap();
            outputs(inst)
        })
        .collect()
}

#[test]
fn get_continue_set_continue_is_bit_identical() {
    let mut inst = initialized("state-get-set", "9D");
    run(&mut inst, 0.0, 60.0, 15);
    let at_900 = outputs(&mut inst);
    let st = inst.get_fmu_state().unwrap();
    // Continue across the 9D load window (1000–2000 s).
    let first = run(&mut inst, 900.0, 60.0, 30);
    inst.set_fmu_state(&st).ok().unwrap();
    assert_eq!(outputs(&mut inst), at_900);
    let second = run(&mut inst, 900.0, 60.0, 30);
    assert_eq!(first, second);
    // The state can be set again after further steps, and overwritten in place.
    inst.set_fmu_state(&st).ok().unwrap();
    run(&mut inst, 900.0, 60.0, 2);
    inst.update_fmu_state(&st).ok().unwrap();
    let from_1020 = run(&mut inst, 1020.0, 60.0, 5);
    inst.set_fmu_state(&st).ok().unwrap();
    assert_eq!(run(&mut inst, 1020.0, 60.0, 5), from_1020);
}

#[test]
fn serialize_free_deserialize_into_a_new_instance_is_bit_identical() {
    let mut a = initialized("state-serialize-a", "6C");
    run(&mut a, 0.0, 1.0, 990);
    // Inputs are part of the state.
    let inputs = fmu().input_vrs().unwrap();
    a.set_real(&inputs, &[1.0, -2.0, 3.0, 0.1, 0.2, -0.3, 4.0, 5.0, -6.0])
        .unwrap();
    let st = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&st).unwrap();
    let first = run(&mut a, 990.0, 1.0, 120);
    drop(a); // frees the state and the instance

    // A new instance, merely instantiated: the state carries the scenario and the phase.
    let mut b = fmu().instantiate("state-serialize-b", false).unwrap();
    let st_b = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&st_b).ok().unwrap();
    let mut u = [0.0; 9];
    b.get_real(&inputs, &mut u).unwrap();
    assert_eq!(u, [1.0, -2.0, 3.0, 0.1, 0.2, -0.3, 4.0, 5.0, -6.0]);
    let second = run(&mut b, 990.0, 1.0, 120);
    assert_eq!(first, second);
}

#[test]
fn state_before_initialization_restores_the_parameters() {
    let mut inst = fmu().instantiate("state-params", false).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    inst.set_string(&[vr("case")], &[CString::new("9D").unwrap()])
        .unwrap();
    inst.set_real(&[vr("mass_kg")], &[123_456.0]).unwrap();
    let st = inst.get_fmu_state().unwrap();
    let bytes = inst.serialize_fmu_state(&st).unwrap();
    Common::reset(&mut inst).unwrap();
    let st2 = inst.deserialize_fmu_state(&bytes).unwrap();
    inst.set_fmu_state(&st2).ok().unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    let mut m = [0.0];
    inst.get_real(&[vr("mass_kg")], &mut m).unwrap();
    assert_eq!(m[0], 123_456.0);
    let mut s = [CString::default()];
    inst.get_string(&[vr("case")], &mut s).unwrap();
    assert_eq!(s[0].to_str().unwrap(), "9D");
}

#[test]
fn state_round_trips_with_every_model_on() {
    // FULL: harmonics, Sun/Moon, atmosphere, drag, Earth orientation with its 60 s cache.
    // Get/set and serialize/deserialize at a point that is not on the 60 s grid.
    let mut a = initialized("state-full-a", "FULL");
    run(&mut a, 0.0, 15.0, 5);
    let st = a.get_fmu_state().unwrap();
    let bytes = a.serialize_fmu_state(&st).unwrap();
    let first = run(&mut a, 75.0, 15.0, 20);
    a.set_fmu_state(&st).ok().unwrap();
    assert_eq!(run(&mut a, 75.0, 15.0, 20), first, "get/set");
    drop(a);
    let mut b = fmu().instantiate("state-full-b", false).unwrap();
    let st_b = b.deserialize_fmu_state(&bytes).unwrap();
    b.set_fmu_state(&st_b).ok().unwrap();
    assert_eq!(run(&mut b, 75.0, 15.0, 20), first, "serialize/deserialize");
}
