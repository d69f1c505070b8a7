//! Closed loop with external GN&C flight software (issue 10): the dynamics FMU and the example
//! controller FMU (`GncController.fmu`) co-simulated by the Rust master
//! (`sixdof::fmi2::closed_loop`), on the `closed-loop` case (station on the case 2 orbit, 20° off
//! LVLH hold, 0.05°/s per axis relative rates, 2 h).
//!
//! * The controller slews to LVLH and holds it: pointing error below 0.1° from 1200 s on and
//!   below 1e-3° after 1 h; the torque never exceeds the 2000 N·m limit, which is active at
//!   the start — at communication steps 1 s, 0.5 s and 0.1 s (with 0.03125 s internal steps;
//!   0.1 s is not a multiple of it: the FMU takes a final partial step).
//! * The FMU sub-steps exactly as the library does with the input held over the step: the
//!   closed loop through the FMUs equals, bit for bit, the library driven the same way (the
//!   controller law called in-process, the torque held over each communication step: 32
//!   RK4 steps per 1 s; 3 full steps and a 0.00625 s one per 0.1 s).
//! * fmpy with the Python controller (`scripts/closed_loop_fmpy.py`) gives the same trajectory
//!   as the Rust master to 1e-12 relative (set `SIXDOF_SKIP_FMPY=1` where fmpy is missing).
//! * The controller law's unit checks (also in the `gnc-controller` crate) and its checked-in
//!   model description.

mod fmu_common;

use gnc_controller::control::{control, Gains, Measurements};
use sixdof::fmi2::closed_loop::{
    read_csv, run_closed_loop, summarize, write_csv, ClosedLoopOptions, ClosedLoopRow, ParamValue,
    Summary,
};
use sixdof::fmi2::master::ScenarioSource;
use sixdof::sim::scenario;
use sixdof::sim::simulation::{DataDir, Simulation};
use std::process::Command;

const CASE: &str = "closed-loop";
/// Settling: pointing error below SETTLE_DEG from SETTLE_BY_S on.
const SETTLE_DEG: f64 = 0.1;
const SETTLE_BY_S: f64 = 1200.0;
/// Steady error bound after STEADY_FROM_S.
const STEADY_DEG: f64 = 1e-3;
const STEADY_FROM_S: f64 = 3600.0;

fn closed_loop(comm: f64, duration: Option<f64>) -> Vec<ClosedLoopRow> {
    run_closed_loop(
        fmu_common::fmu_path(),
        fmu_common::controller_fmu_path(),
        &ScenarioSource::Case(CASE.into()),
        &ClosedLoopOptions {
            comm_step: comm,
            duration,
            ..Default::default()
        },
    )
    .unwrap_or_else(|e| panic!("closed loop at {comm} s: {e:#}"))
}

fn check_figures(comm: f64, rows: &[ClosedLoopRow]) -> Summary {
    let s = summarize(rows, SETTLE_DEG, STEADY_FROM_S);
    let limit = Gains::station().torque_limit;
    eprintln!(
        "comm step {comm} s: settling (< {SETTLE_DEG} deg) at {:?} s, steady error (t >= {STEADY_FROM_S} s) {:.3e} deg, torque peak {:.1} N.m, saturated {:.0} s",
        s.settling_time_s, s.steady_error_deg, s.peak_torque_nm, s.saturated_s
    );
    assert!(
        (rows[0].pointing_error_deg - 20.0).abs() < 1e-3,
        "starts 20 deg off LVLH: {}",
        rows[0].pointing_error_deg
    );
    let t = s.settling_time_s.expect("settles");
    assert!(t <= SETTLE_BY_S, "comm {comm} s: settles at {t} s");
    assert!(
        s.steady_error_deg < STEADY_DEG,
        "comm {comm} s: steady error {} deg",
        s.steady_error_deg
    );
    assert!(
        s.peak_torque_nm <= limit,
        "comm {comm} s: torque peak {} N.m above the limit",
        s.peak_torque_nm
    );
    assert_eq!(
        s.peak_torque_nm, limit,
        "the saturation is active at the start"
    );
    assert!(rows[0].saturated);
    s
}

#[test]
fn the_controller_slews_to_and_holds_lvlh_at_each_communication_step() {
    let mut figures = Vec::new();
    for comm in [1.0, 0.5, 0.1] {
        let rows = closed_loop(comm, None);
        assert_eq!(rows.len(), 7201, "a row per second");
        figures.push((comm, check_figures(comm, &rows)));
    }
    // The communication step changes the loop only slightly: settling within 10 s of the
    // 1 s loop's.
    let t1 = figures[0].1.settling_time_s.unwrap();
    for (comm, s) in &figures {
        assert!(
            (s.settling_time_s.unwrap() - t1).abs() <= 10.0,
            "comm {comm} s settles at {:?}, the 1 s loop at {t1}",
            s.settling_time_s
        );
    }
}

/// The closed loop driven in-process: the controller law on the library's outputs, the
/// torque held over each communication step, the library integrating it with full RK4 steps
/// and (when the step is not a multiple of h) a final partial step — what the FMU does.
fn library_closed_loop(comm: f64, duration: f64) -> Vec<ClosedLoopRow> {
    let sc = scenario::case(CASE).unwrap();
    let mut sim = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap();
    let h = sim.step_size();
    let g = Gains::station();
    let n = (duration / comm).round() as u64;
    let stride = (1.0 / comm).round() as u64;
    let mut rows = Vec::new();
    for k in 0..=n {
        let t = k as f64 * comm;
        let o = sim.outputs();
        let m = Measurements {
            q: o.q_j2000_to_body,
            w: o.w_body_rad_s,
            r: o.r_j2000_m,
            v: o.v_j2000_m_s,
        };
        let c = control(&g, &m);
        if k % stride == 0 || k == n {
            let mut meas = [0.0; 13];
            meas[..4].copy_from_slice(&m.q);
            meas[4..7].copy_from_slice(&m.w);
            meas[7..10].copy_from_slice(&m.r);
            meas[10..].copy_from_slice(&m.v);
            rows.push(ClosedLoopRow {
                t,
                measurements: meas,
                torque_nm: c.torque,
                pointing_error_deg: c.pointing_error_deg,
                saturated: c.saturated,
            });
        }
        if k == n {
            break;
        }
        sim.inputs.torque_body_nm = c.torque.into();
        let t_next = (k + 1) as f64 * comm;
        let ratio = comm / h;
        if (ratio - ratio.round()).abs() < 1e-9 {
            sim.advance_to(t_next).unwrap();
        } else {
            let t0 = sim.time_s();
            let mut j = 1.0;
            while t0 + j * h < t_next - 1e-9 * h {
                sim.advance_partial_to(t0 + j * h).unwrap();
                j += 1.0;
            }
            sim.advance_partial_to(t_next).unwrap();
        }
    }
    rows
}

fn assert_rows_bit_identical(what: &str, a: &[ClosedLoopRow], b: &[ClosedLoopRow]) {
    assert_eq!(a.len(), b.len(), "{what}: row count");
    for (x, y) in a.iter().zip(b) {
        let fx: Vec<u64> = std::iter::once(x.t)
            .chain(x.measurements)
            .chain(x.torque_nm)
            .chain([x.pointing_error_deg])
            .map(f64::to_bits)
            .collect();
        let fy: Vec<u64> = std::iter::once(y.t)
            .chain(y.measurements)
            .chain(y.torque_nm)
            .chain([y.pointing_error_deg])
            .map(f64::to_bits)
            .collect();
        assert!(
            fx == fy,
            "{what}: t = {} s: FMU {x:?}\nvs library {y:?}",
            x.t
        );
        assert_eq!(x.saturated, y.saturated);
    }
}

#[test]
fn the_fmu_substeps_as_the_library_with_the_input_held() {
    // 1 s = 32 internal steps; 0.1 s = 3 × 0.03125 s + 0.00625 s. 600 s covers the slew
    // with the saturation active.
    for comm in [1.0, 0.1] {
        let fmu = closed_loop(comm, Some(600.0));
        let lib = library_closed_loop(comm, 600.0);
        assert_rows_bit_identical(&format!("comm step {comm} s"), &fmu, &lib);
    }
}

#[test]
fn controller_parameters_reach_the_controller() {
    // No saturation: the first command is the unclamped PD + feed-forward.
    let rows = run_closed_loop(
        fmu_common::fmu_path(),
        fmu_common::controller_fmu_path(),
        &ScenarioSource::Case(CASE.into()),
        &ClosedLoopOptions {
            comm_step: 1.0,
            duration: Some(10.0),
            controller_params: vec![
                ("saturate".into(), ParamValue::Boolean(false)),
                ("kp_Nm_rad".into(), ParamValue::Real(2.0e4)),
            ],
            ..Default::default()
        },
    )
    .unwrap();
    let r = &rows[0];
    let m = Measurements {
        q: r.measurements[..4].try_into().unwrap(),
        w: r.measurements[4..7].try_into().unwrap(),
        r: r.measurements[7..10].try_into().unwrap(),
        v: r.measurements[10..].try_into().unwrap(),
    };
    let expect = control(
        &Gains {
            saturate: false,
            kp: 2.0e4,
            ..Gains::station()
        },
        &m,
    );
    assert_eq!(r.torque_nm, expect.torque);
    assert!(!r.saturated);
    assert!(r.torque_nm.iter().any(|x| x.abs() > 2000.0));
}

#[test]
fn fmpy_with_the_python_controller_gives_the_rust_masters_trajectory() {
    if std::env::var_os("SIXDOF_SKIP_FMPY").is_some() {
        eprintln!("SIXDOF_SKIP_FMPY set: fmpy closed loop skipped");
        return;
    }
    let dir = std::env::temp_dir().join(format!("sixdof-closed-loop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rust_csv = dir.join("closed_loop_rust.csv");
    let py_csv = dir.join("closed_loop_fmpy.csv");
    // fmpy validates the controller FMU (the dynamics FMU: tests/fmu_fmpy.rs).
    let v = Command::new("python3")
        .args([
            "-c",
            "import sys; from fmpy.validation import validate_fmu; p = validate_fmu(sys.argv[1]); print(p or 'fmpy.validate: no problems'); sys.exit(1 if p else 0)",
        ])
        .arg(fmu_common::controller_fmu_path())
        .output()
        .expect("python3");
    assert!(
        v.status.success(),
        "fmpy.validate GncController.fmu: {}{}",
        String::from_utf8_lossy(&v.stdout),
        String::from_utf8_lossy(&v.stderr)
    );
    let rows = closed_loop(1.0, None);
    write_csv(&rust_csv, &rows).unwrap();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/closed_loop_fmpy.py");
    let mut cmd = Command::new("python3");
    cmd.arg(script)
        .arg(fmu_common::fmu_path())
        .args(["--comm-step", "1"])
        .arg("--csv")
        .arg(&py_csv)
        .arg("--compare")
        .arg(&rust_csv);
    let has_mpl = Command::new("python3")
        .args(["-c", "import matplotlib"])
        .output()
        .is_ok_and(|o| o.status.success());
    let png = dir.join("closed_loop.png");
    if has_mpl {
        cmd.arg("--plot").arg(&png);
    }
    let out = cmd.output().expect("python3");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{text}");
    assert!(out.status.success(), "closed_loop_fmpy.py failed:\n{text}");
    assert!(
        text.contains("fmpy loop == Rust master within 1e-12 relative"),
        "{text}"
    );
    // And independently of the script's own comparison:
    let py = read_csv(&py_csv).unwrap();
    assert_eq!(py.len(), rows.len());
    let mut worst = 0.0f64;
    for (a, b) in py.iter().zip(&rows) {
        let fa = std::iter::once(a.t)
            .chain(a.measurements)
            .chain(a.torque_nm);
        let fb = std::iter::once(b.t)
            .chain(b.measurements)
            .chain(b.torque_nm);
        for (x, y) in fa.zip(fb) {
            if x != y {
                worst = worst.max((x - y).abs() / x.abs().max(y.abs()));
            }
        }
    }
    eprintln!("fmpy vs Rust master: largest relative difference {worst:e}");
    assert!(worst <= 1e-12, "{worst}");
    if has_mpl {
        assert!(std::fs::metadata(&png).is_ok_and(|m| m.len() > 10_000));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn controller_model_description_is_checked_in_and_packaged() {
    let generated = gnc_controller::model_description_xml();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/gnc-controller/modelDescription.xml"
    );
    assert!(
        std::fs::read_to_string(path).unwrap_or_default() == generated,
        "{path} differs from the generated one; regenerate it with `cargo run --release -p fmu-build -- --model-description-only`"
    );
    let fmu = sixdof::fmi2::master::Fmu::load(fmu_common::controller_fmu_path()).unwrap();
    let md = fmi::traits::FmiImport::model_description(&fmu.import);
    assert_eq!(md.guid, gnc_controller::guid());
    assert_eq!(
        md.model_variables.variables.len(),
        gnc_controller::variables().len()
    );
}

#[test]
fn controller_ports_are_named_as_the_master_wires_them() {
    // The controller crate is the "external" flight software: it names its ports itself, and
    // the master wires them by name to the dynamics FMU's.
    assert_eq!(
        gnc_controller::INPUT_NAMES,
        sixdof::fmi2::closed_loop::MEASUREMENT_NAMES
    );
    assert_eq!(
        gnc_controller::TORQUE_NAMES,
        sixdof::fmi2::closed_loop::TORQUE_NAMES
    );
}
