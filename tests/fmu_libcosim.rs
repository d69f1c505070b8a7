//! A second, independent FMI 2.0 master: DNV's libcosim (PyPI `libcosimpy`, installed by
//! `.ci/run`) runs `SixDof.fmu` on a set of cases and the closed loop with
//! `GncController.fmu`, directly and from the SSP package `ClosedLoop.ssp`
//! (`scripts/libcosim_check.py`). Its results must equal the Rust master's bit for bit.
//!
//! libcosim's fixed-step algorithm steps every FMU with the inputs transferred at the end of
//! the previous step (Jacobi), so the torque over `[t_k, t_k+1]` is the command of `t_k−1`;
//! the Rust master's closed loop in that coupling (`Coupling::Jacobi`) is the comparison.

mod fmu_common;

// fmu-build's SSP writer, through fmu_common's include of fmu-build.
use fmu_common::fmu_build::ssp;

use sixdof::fmi2::closed_loop::{read_csv, run_closed_loop, ClosedLoopOptions, Coupling};
use sixdof::fmi2::master::{run_case_with_fmu, FmuRunOptions, ScenarioSource};
use sixdof::sim::outputs::{all_columns, n_all_columns};
use sixdof::sim::simulation::{DataDir, Simulation};
use std::path::{Path, PathBuf};
use std::process::Command;

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/libcosim_check.py")
}

fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sixdof-libcosim-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// One libcosim run at a time: concurrent runs unpacking the same FMU into libcosim's cache
/// were seen to fail.
static LIBCOSIM: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn python(args: &[&str]) {
    let _one = LIBCOSIM.lock().unwrap_or_else(|e| e.into_inner());
    let out = Command::new("python3")
        .arg(script())
        .args(args)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "libcosim_check.py {args:?} failed (is libcosimpy installed? .ci/run installs it): {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The CSV `libcosim_check.py case` wrote: (time, [(column, value)]) per row.
fn read_rows(path: &Path) -> Vec<(f64, Vec<(String, f64)>)> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (
                v[0],
                header[1..]
                    .iter()
                    .cloned()
                    .zip(v[1..].iter().copied())
                    .collect(),
            )
        })
        .collect()
}

#[test]
fn cases_through_libcosim_equal_the_library_and_the_rust_master() {
    let d = dir("cases");
    let fmu = fmu_common::fmu_path().to_str().unwrap().to_string();
    let loaded = fmu_common::fmu();
    // Point mass, harmonics, third body, drag, scheduled loads, torque-free and gravity-gradient
    // attitude.
    for case in ["2", "3B", "4", "6B", "9D", "10D"] {
        let sc = sixdof::sim::scenario::case(case).unwrap();
        let dt = sc.run.output_interval_s;
        let out = d.join(format!("libcosim-{case}.csv"));
        python(&[
            "case",
            "--dynamics",
            &fmu,
            "--case",
            case,
            "--step",
            &dt.to_string(),
            "--duration",
            &sc.run.duration_s.to_string(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let lib = Simulation::new(&sc, &DataDir::default_for_cli())
            .unwrap()
            .run(|_| {})
            .unwrap();
        let master = run_case_with_fmu(
            loaded,
            &ScenarioSource::Case(case.into()),
            &FmuRunOptions {
                comm_step: Some(dt),
                loads_through_inputs: false,
                ..Default::default()
            },
        )
        .unwrap();
        let rows = read_rows(&out);
        assert_eq!(rows.len(), lib.len() - 1, "{case}: rows after t = 0");
        let (mut values, mut differ) = (0, 0);
        for (k, (t, cols)) in rows.iter().enumerate() {
            let (l, m) = (&lib[k + 1], &master[k + 1]);
            assert_eq!(*t, l.time_s, "{case}");
            // Every FMU output but the time: the Earth columns, then the lunar ones.
            assert_eq!(cols.len(), n_all_columns() - 1, "{case}: every output");
            for (name, v) in cols {
                let c = all_columns().find(|c| c.name == name).unwrap();
                values += 1;
                if *v != (c.get)(l) || *v != (c.get)(m) {
                    differ += 1;
                    eprintln!(
                        "{case} t = {t}: {name} libcosim {v:e}, library {:e}, Rust master {:e}",
                        (c.get)(l),
                        (c.get)(m)
                    );
                }
            }
        }
        eprintln!(
            "case {case}: {} rows, {values} values through libcosim, {differ} differ",
            rows.len()
        );
        assert_eq!(differ, 0, "{case}");
    }
    std::fs::remove_dir_all(&d).ok();
}

/// The Rust master's closed loop over `duration` in `coupling`, rows from t = 1 s on (the
/// libcosim rows start there: its first communication point is after the first step).
fn rust_closed_loop(
    duration: f64,
    coupling: Coupling,
) -> Vec<sixdof::fmi2::closed_loop::ClosedLoopRow> {
    let rows = run_closed_loop(
        fmu_common::fmu_path(),
        fmu_common::controller_fmu_path(),
        &ScenarioSource::Case("closed-loop".into()),
        &ClosedLoopOptions {
            duration: Some(duration),
            coupling,
            ..Default::default()
        },
    )
    .unwrap();
    rows[1..rows.len() - 1].to_vec()
}

fn assert_same(
    what: &str,
    a: &[sixdof::fmi2::closed_loop::ClosedLoopRow],
    b: &[sixdof::fmi2::closed_loop::ClosedLoopRow],
) {
    assert_eq!(a.len(), b.len(), "{what}: rows");
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.t, y.t, "{what}");
        assert_eq!(x.measurements, y.measurements, "{what}: t = {}", x.t);
        assert_eq!(x.torque_nm, y.torque_nm, "{what}: t = {}", x.t);
        assert_eq!(
            x.pointing_error_deg.to_bits(),
            y.pointing_error_deg.to_bits(),
            "{what}: t = {}",
            x.t
        );
        assert_eq!(x.saturated, y.saturated, "{what}: t = {}", x.t);
    }
}

#[test]
fn the_closed_loop_through_libcosim_and_its_ssp_package_equals_the_rust_master() {
    let d = dir("closed-loop");
    let duration = 1200.0;
    let dur = duration.to_string();
    // Directly: both FMUs added and connected by the script.
    let direct = d.join("closed-loop.csv");
    python(&[
        "closed-loop",
        "--dynamics",
        fmu_common::fmu_path().to_str().unwrap(),
        "--controller",
        fmu_common::controller_fmu_path().to_str().unwrap(),
        "--duration",
        &dur,
        "--out",
        direct.to_str().unwrap(),
    ]);
    // From the SSP package, loaded by libcosim's SSP loader.
    let ssp_path = d.join("ClosedLoop.ssp");
    ssp::package_ssp(
        fmu_common::fmu_path(),
        fmu_common::controller_fmu_path(),
        &ssp_path,
    )
    .unwrap();
    let from_ssp = d.join("closed-loop-ssp.csv");
    python(&[
        "ssp",
        "--ssp",
        ssp_path.to_str().unwrap(),
        "--duration",
        &dur,
        "--out",
        from_ssp.to_str().unwrap(),
    ]);
    let jacobi = rust_closed_loop(duration, Coupling::Jacobi);
    let lc = read_csv(&direct).unwrap();
    assert_same("libcosim vs Rust master (Jacobi)", &lc, &jacobi);
    assert_same(
        "libcosim SSP vs Rust master (Jacobi)",
        &read_csv(&from_ssp).unwrap(),
        &jacobi,
    );
    // The coupling matters (the comparison would see a wrong one), and both settle: the one-step
    // command delay of the Jacobi master changes the trajectory, not the control.
    let sequential = rust_closed_loop(duration, Coupling::Sequential);
    let dq = jacobi
        .iter()
        .zip(&sequential)
        .map(|(a, b)| (a.measurements[1] - b.measurements[1]).abs())
        .fold(0.0, f64::max);
    let last =
        |r: &[sixdof::fmi2::closed_loop::ClosedLoopRow]| r.last().unwrap().pointing_error_deg;
    eprintln!(
        "closed loop {} rows through libcosim and its SSP = Rust master (Jacobi) bit for bit; vs sequential coupling max |Δq_x| {dq:.3e}; pointing error at {duration} s: Jacobi {:.3e} deg, sequential {:.3e} deg",
        lc.len(),
        last(&jacobi),
        last(&sequential)
    );
    assert!(dq > 0.0);
    assert!(last(&jacobi) < 0.1 && last(&sequential) < 0.1);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_ssp_connects_every_port_name_to_name() {
    let ssd = ssp::closed_loop_ssd();
    assert_eq!(ssd.matches("<ssd:Connection ").count(), 13 + 3);
    for n in gnc_controller::INPUT_NAMES
        .iter()
        .chain(&gnc_controller::TORQUE_NAMES)
    {
        assert!(
            ssd.contains(&format!("startConnector=\"{n}\" endElement")),
            "{n}"
        );
    }
    // Every connector names a variable of the FMU it belongs to.
    let dynamics = sixdof::fmi2::variables::variables();
    for n in sixdof::fmi2::closed_loop::MEASUREMENT_NAMES
        .iter()
        .chain(&sixdof::fmi2::closed_loop::TORQUE_NAMES)
    {
        assert!(dynamics.iter().any(|v| v.name == *n), "{n}");
    }
}
