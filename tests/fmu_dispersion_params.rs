//! The FMU parameters Monte Carlo dispersions set (issue 18), each through the packaged
//! `SixDof.fmu`: a set/get round trip, and an effect on the trajectory checked against what
//! the physics says it must be (linear drag decay, the impulse of a burn, the initial attitude
//! and rate read back from the outputs, a monotone density response).

mod fmu_common;

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmu_common::{assert_logged, fmu};
use std::ffi::CString;

fn vr(name: &str) -> u32 {
    fmu().vr(name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// An instance of `case` with the parameters set before initialization (in Instantiated).
fn instantiated(
    name: &str,
    case: &str,
    reals: &[(&str, f64)],
    bools: &[(&str, bool)],
) -> InstanceCS {
    let mut inst = fmu().instantiate(name, false).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    inst.set_string(&[vr("case")], &[CString::new(case).unwrap()])
        .unwrap();
    for (n, x) in reals {
        inst.set_real(&[vr(n)], &[*x])
            .unwrap_or_else(|e| panic!("set {n}: {e:?}"));
    }
    for (n, b) in bools {
        inst.set_boolean(&[vr(n)], &[i32::from(*b)]).unwrap();
    }
    inst
}

fn initialized(
    name: &str,
    case: &str,
    reals: &[(&str, f64)],
    bools: &[(&str, bool)],
) -> InstanceCS {
    let mut inst = instantiated(name, case, reals, bools);
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    inst
}

fn get(inst: &mut InstanceCS, name: &str) -> f64 {
    let mut v = [0.0];
    inst.get_real(&[vr(name)], &mut v).unwrap();
    v[0]
}

fn get3(inst: &mut InstanceCS, prefix: &str) -> [f64; 3] {
    ["X", "Y", "Z"].map(|a| get(inst, &format!("{prefix}{a}")))
}

/// Steps from 0 to `t_end` by `h`.
fn advance(inst: &mut InstanceCS, h: f64, t_end: f64) {
    let n = (t_end / h).round() as usize;
    for k in 0..n {
        inst.do_step(k as f64 * h, h, true).unwrap();
    }
}

/// Every parameter reads back what was set, before and after initialization.
#[test]
fn new_parameters_round_trip() {
    let cases: [(&str, &[(&str, f64)]); 4] = [
        (
            "2",
            &[
                ("initialQuaternionEiToBody_W", 0.5),
                ("initialQuaternionEiToBody_X", 0.5),
                ("initialQuaternionEiToBody_Y", -0.5),
                ("initialQuaternionEiToBody_Z", 0.5),
                ("initialBodyRateWrtEi_deg_s_X", 0.25),
                ("initialBodyRateWrtEi_deg_s_Y", -0.125),
                ("initialBodyRateWrtEi_deg_s_Z", 0.0625),
            ],
        ),
        ("6B", &[("dragCoefficient", 2.5), ("dragArea_m2", 0.75)]),
        (
            "5B",
            &[("metF107", 150.5), ("metF107Avg", 140.25), ("metAp", 30.5)],
        ),
        (
            "9D",
            &[
                ("load0Value_X", 11.0),
                ("load0Value_Y", -2.0),
                ("load0Value_Z", 3.5),
                ("load0Start_s", 900.0),
                ("load0End_s", 2100.0),
                ("load1Value_X", 12.0),
                ("load1Start_s", 1000.0),
                ("load1End_s", 1500.0),
            ],
        ),
    ];
    for (case, params) in cases {
        let name = format!("disp-roundtrip-{case}");
        let mut inst = instantiated(&name, case, params, &[]);
        Common::enter_initialization_mode(&mut inst).unwrap();
        for (n, x) in params {
            assert_eq!(get(&mut inst, n), *x, "{case} {n} in initialization mode");
        }
        Common::exit_initialization_mode(&mut inst).unwrap();
        for (n, x) in params {
            // After initialization the value comes from the simulation's scenario.
            assert_eq!(get(&mut inst, n), *x, "{case} {n} after initialization");
        }
    }
}

/// Unset, the attitude parameters read the scenario's initial attitude and rate (from its
/// Euler angles and LVLH rate), which are the outputs at t = 0; a set quaternion is the
/// output attitude, and the LVLH rate is kept as the equivalent inertial body rate.
#[test]
fn attitude_parameters_are_the_initial_outputs() {
    let qn = ["s", "x", "y", "z"];
    let pn = ["W", "X", "Y", "Z"];
    let mut nominal = initialized("disp-att-nominal", "2", &[], &[]);
    let q0: Vec<f64> = qn
        .iter()
        .map(|c| get(&mut nominal, &format!("q_eiToBody_{c}")))
        .collect();
    let w0 = ["Roll", "Pitch", "Yaw"]
        .map(|a| get(&mut nominal, &format!("bodyAngularVelocityWrtEi_rad_s_{a}")));
    let mut fresh = instantiated("disp-att-read", "2", &[], &[]);
    Common::enter_initialization_mode(&mut fresh).unwrap();
    for k in 0..4 {
        let p = get(&mut fresh, &format!("initialQuaternionEiToBody_{}", pn[k]));
        assert!(
            (p - q0[k]).abs() < 1e-15,
            "{}: {p} vs output {}",
            pn[k],
            q0[k]
        );
    }
    for (k, a) in ["X", "Y", "Z"].iter().enumerate() {
        let p = get(&mut fresh, &format!("initialBodyRateWrtEi_deg_s_{a}"));
        assert!(
            (p.to_radians() - w0[k]).abs() < 1e-18,
            "{a}: {p} deg/s vs {}",
            w0[k]
        );
    }
    // A quaternion 30° about body X from the nominal: q' = q0 ⊗ (cos 15°, sin 15°, 0, 0).
    let (s, c) = 15f64.to_radians().sin_cos();
    let q = [
        q0[0] * c - q0[1] * s,
        q0[1] * c + q0[0] * s,
        q0[2] * c + q0[3] * s,
        q0[3] * c - q0[2] * s,
    ];
    let params: Vec<(String, f64)> = (0..4)
        .map(|k| (format!("initialQuaternionEiToBody_{}", pn[k]), q[k]))
        .collect();
    let params: Vec<(&str, f64)> = params.iter().map(|(n, x)| (n.as_str(), *x)).collect();
    let mut inst = initialized("disp-att-quat", "2", &params, &[]);
    let out: Vec<f64> = qn
        .iter()
        .map(|c| get(&mut inst, &format!("q_eiToBody_{c}")))
        .collect();
    let sign = if out[0] * q[0] < 0.0 { -1.0 } else { 1.0 };
    for k in 0..4 {
        assert!(
            (sign * out[k] - q[k]).abs() < 1e-15,
            "q[{k}] {} vs {}",
            out[k],
            q[k]
        );
    }
    // The rate vector w.r.t. inertial is unchanged in body axes (the LVLH rate of case 2 as
    // an inertial-body rate): same values.
    for (k, a) in ["Roll", "Pitch", "Yaw"].iter().enumerate() {
        let w = get(&mut inst, &format!("bodyAngularVelocityWrtEi_rad_s_{a}"));
        assert!((w - w0[k]).abs() < 1e-18, "{a}: {w} vs {}", w0[k]);
    }
    // The attitude then evolves from it: after 60 s it differs from the nominal's by 30°.
    advance(&mut inst, 60.0, 60.0);
    advance(&mut nominal, 60.0, 60.0);
    let a: Vec<f64> = qn
        .iter()
        .map(|c| get(&mut inst, &format!("q_eiToBody_{c}")))
        .collect();
    let b: Vec<f64> = qn
        .iter()
        .map(|c| get(&mut nominal, &format!("q_eiToBody_{c}")))
        .collect();
    let dot: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
    let angle = 2.0 * dot.abs().min(1.0).acos();
    assert!(
        (angle.to_degrees() - 30.0).abs() < 1e-6,
        "{}",
        angle.to_degrees()
    );

    // A body rate: the output at t = 0 is the set value (deg/s → rad/s), the others keep theirs.
    let mut inst = initialized(
        "disp-att-rate",
        "2",
        &[("initialBodyRateWrtEi_deg_s_X", 0.5)],
        &[],
    );
    let w = ["Roll", "Pitch", "Yaw"]
        .map(|a| get(&mut inst, &format!("bodyAngularVelocityWrtEi_rad_s_{a}")));
    assert!((w[0] - 0.5f64.to_radians()).abs() < 1e-18, "{w:?}");
    assert!(
        (w[1] - w0[1]).abs() < 1e-18 && (w[2] - w0[2]).abs() < 1e-18,
        "{w:?} {w0:?}"
    );
}

/// Drag decay of the semi-major axis is linear in Cd·A over a short arc: doubling Cd doubles
/// it, halving the area halves it (case 6B: point-mass Earth, MET, drag only).
#[test]
fn drag_parameters_scale_the_decay() {
    let decay = |name: &str, params: &[(&str, f64)]| {
        let mut inst = initialized(name, "6B", params, &[]);
        let a0 = get(&mut inst, "semiMajorAxis_m");
        advance(&mut inst, 60.0, 600.0);
        get(&mut inst, "semiMajorAxis_m") - a0
    };
    let base = decay("disp-drag-base", &[]);
    assert!(base < 0.0, "drag lowers the semi-major axis: {base}");
    let cd = decay("disp-drag-cd", &[("dragCoefficient", 0.04)]) / base;
    let area = decay("disp-drag-area", &[("dragArea_m2", 0.5)]) / base;
    assert!((cd - 2.0).abs() < 2e-3, "Cd × 2: decay ratio {cd}");
    assert!((area - 0.5).abs() < 5e-4, "A × 0.5: decay ratio {area}");
}

/// MET density grows with solar flux and geomagnetic activity (case 5B, t = 0: the same
/// point, only the indices change).
#[test]
fn met_parameters_change_the_density() {
    let rho = |name: &str, p: &[(&str, f64)]| {
        let mut inst = initialized(name, "5B", p, &[]);
        get(&mut inst, "airDensity_kg_m3")
    };
    let base = rho("disp-met-base", &[]);
    assert!(base > 0.0);
    let hi_flux = rho(
        "disp-met-f107",
        &[("metF107", 250.0), ("metF107Avg", 250.0)],
    );
    let hi_ap = rho("disp-met-ap", &[("metAp", 100.0)]);
    let lo_flux = rho(
        "disp-met-f107-lo",
        &[("metF107", 70.0), ("metF107Avg", 70.0)],
    );
    assert!(hi_flux > 1.2 * base, "{hi_flux} vs {base}");
    assert!(hi_ap > 1.05 * base, "{hi_ap} vs {base}");
    assert!(lo_flux < base / 1.2, "{lo_flux} vs {base}");
}

/// A burn's velocity change is its impulse over the mass: moving loads[0] of case 6C to 0–48 s
/// gives |Δv| = F·48 s/m after 60 s (vs the same run without loads), and halving its value
/// halves it. Gravity differs little over a minute between the two trajectories (< 0.5 %).
#[test]
fn load_parameters_move_and_scale_the_burn() {
    let v_after = |name: &str, p: &[(&str, f64)], loads: bool| {
        let mut inst = initialized(name, "6C", p, &[("internalLoads", loads)]);
        advance(&mut inst, 1.0, 60.0);
        get3(&mut inst, "eiVelocity_m_s_")
    };
    let dv = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let free = v_after("disp-load-free", &[], false);
    let unmoved = v_after("disp-load-unmoved", &[], true);
    assert_eq!(dv(free, unmoved), 0.0, "the base burn starts at 1000 s");
    let moved = v_after(
        "disp-load-moved",
        &[("load0Start_s", 0.0), ("load0End_s", 48.0)],
        true,
    );
    let expect = 29_000.0 * 48.0 / 1000.0;
    let got = dv(moved, free);
    assert!(
        (got / expect - 1.0).abs() < 5e-3,
        "|Δv| {got} vs F·t/m {expect}"
    );
    let half = v_after(
        "disp-load-half",
        &[
            ("load0Start_s", 0.0),
            ("load0End_s", 48.0),
            ("load0Value_Y", -14_500.0),
        ],
        true,
    );
    let ratio = dv(half, free) / got;
    assert!(
        (ratio - 0.5).abs() < 5e-3,
        "half the force: Δv ratio {ratio}"
    );
}

/// A load parameter of a load the scenario lacks is refused at fmi2SetReal, naming it.
#[test]
fn a_missing_load_is_named() {
    let n = "disp-load-missing";
    let mut inst = fmu().instantiate(n, false).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    inst.set_string(&[vr("case")], &[CString::new("2").unwrap()])
        .unwrap();
    assert!(inst.set_real(&[vr("load0Value_X")], &[1.0]).is_err());
    assert_logged(n, &["load0Value_X", "loads[0]", "has 0 scheduled load(s)"]);
    let n = "disp-load-missing-9d";
    let mut inst = fmu().instantiate(n, false).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    inst.set_string(&[vr("case")], &[CString::new("9D").unwrap()])
        .unwrap();
    assert!(inst.set_real(&[vr("load2Start_s")], &[1.0]).is_err());
    assert_logged(n, &["load2Start_s", "loads[2]", "has 2 scheduled load(s)"]);
}
