//! The Dask executor (`scripts/montecarlo_dask.py`) against the in-process one (`sixdof
//! montecarlo run`): on a 2-worker LocalCluster stepping the packaged SixDof.fmu through fmpy,
//! every value of `timeseries.parquet` and `runs.parquet` equals the in-process results bit for
//! bit (`scripts/montecarlo_compare.py` compares the 64-bit patterns), and the small campaigns'
//! `timeseries.csv` byte for byte. Also: a worker that dies on its first attempt at a run has the
//! run retried, and every run is in the results exactly once; a run whose FMU returns an error
//! is recorded as failed with the FMU's message, once, not retried.
//!
//! Needs python3 with dask, distributed, pyarrow and fmpy (`.ci/run` installs them): a missing
//! one fails the test, it is never skipped.

mod fmu_common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Mutex;

/// One LocalCluster at a time: each has two worker processes, the machine has two cores, and
/// the worker-death test's timing should not depend on the other tests.
static CLUSTER: Mutex<()> = Mutex::new(());

const SIXDOF: &str = env!("CARGO_BIN_EXE_sixdof");
const DASK_SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/montecarlo_dask.py");
const COMPARE_SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/montecarlo_compare.py");

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sixdof-mc-dask-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn python_has_the_modules() {
    let probe = Command::new("python3")
        .args(["-c", "import dask, distributed, pyarrow, fmpy"])
        .output();
    assert!(
        probe.as_ref().is_ok_and(|o| o.status.success()),
        "python3 with dask, distributed, pyarrow and fmpy is required \
         (pip install dask distributed pyarrow fmpy, as .ci/run does): {}",
        probe.map_or_else(|e| e.to_string(), |o| text(&o))
    );
}

/// `sixdof montecarlo plan DISPERSION --out DIR/plan.json`.
fn plan(dir: &Path, dispersion: &str) -> PathBuf {
    let d = dir.join("dispersion.toml");
    std::fs::write(&d, dispersion).unwrap();
    let p = dir.join("plan.json");
    let o = Command::new(SIXDOF)
        .args(["montecarlo", "plan"])
        .arg(&d)
        .arg("--out")
        .arg(&p)
        .output()
        .unwrap();
    assert!(o.status.success(), "montecarlo plan: {}", text(&o));
    p
}

/// `sixdof montecarlo run PLAN --out-dir OUT --threads 2`; its exit status says whether every
/// run was done.
fn run_in_process(plan: &Path, out: &Path) -> Output {
    let o = Command::new(SIXDOF)
        .args(["montecarlo", "run"])
        .arg(plan)
        .arg("--out-dir")
        .arg(out)
        .args(["--threads", "2", "--quiet"])
        .output()
        .unwrap();
    eprintln!("sixdof montecarlo run:\n{}", text(&o));
    o
}

/// The Dask script on a 2-worker LocalCluster, with `env` added to its (and so its workers')
/// environment.
fn run_dask(plan: &Path, out: &Path, env: &[(&str, String)]) -> Output {
    let mut c = Command::new("python3");
    c.arg(DASK_SCRIPT)
        .arg(plan)
        .arg("--out-dir")
        .arg(out)
        .args(["--workers", "2"])
        .arg("--fmu")
        .arg(fmu_common::fmu_path())
        .arg("--sixdof")
        .arg(SIXDOF);
    for (k, v) in env {
        c.env(k, v);
    }
    let o = c.output().unwrap();
    eprintln!("montecarlo_dask.py:\n{}", text(&o));
    o
}

/// Both results directories compared value for value; returns the checker's report.
fn assert_bit_identical(a: &Path, b: &Path) -> String {
    let o = Command::new("python3")
        .arg(COMPARE_SCRIPT)
        .arg(a)
        .arg(b)
        .output()
        .unwrap();
    let t = text(&o);
    eprintln!("montecarlo_compare.py:\n{t}");
    assert!(
        o.status.success(),
        "the two executors' results differ:\n{t}"
    );
    for f in ["timeseries.parquet", "runs.parquet"] {
        assert!(
            t.lines()
                .any(|l| l.starts_with(&format!("{f}:")) && l.ends_with("all bit-identical")),
            "{f} not compared:\n{t}"
        );
    }
    t
}

fn status(dir: &Path) -> serde_json::Value {
    let p = dir.join("status.json");
    serde_json::from_str(&std::fs::read_to_string(&p).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn run_indices(v: &serde_json::Value) -> Vec<u64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| r["run_index"].as_u64().unwrap())
        .collect()
}

/// Rows of the time series of each run (from the CSV the small campaigns also write).
fn rows_per_run(dir: &Path) -> std::collections::BTreeMap<u64, usize> {
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut m = std::collections::BTreeMap::new();
    for line in csv.lines().skip(1) {
        let i: u64 = line.split(',').next().unwrap().parse().unwrap();
        *m.entry(i).or_insert(0) += 1;
    }
    m
}

/// Case 7C (GGM05C 4×4, Sun and Moon, MET, drag), 5 min: initial state (three distributions),
/// attitude and rate, mass, drag coefficient and area, solar and geomagnetic indices.
const DISPERSION_7C: &str = r#"
name = "dask-bit-identity-7C"
seed = 20261217
runs = 24
case = "7C"
stop_time_s = 300.0
output_interval_s = 30.0
outputs = ["eiPosition_m_X", "eiPosition_m_Y", "eiPosition_m_Z", "eiVelocity_m_s_X", "eiVelocity_m_s_Y", "eiVelocity_m_s_Z", "q_eiToBody_s", "q_eiToBody_x", "q_eiToBody_y", "q_eiToBody_z", "bodyAngularVelocityWrtEi_rad_s_Roll", "airDensity_kg_m3"]

[initial_state]
position_lvlh_m = [{ dist = "normal", sigma = 100.0 }, { dist = "uniform", min = -50.0, max = 50.0 }, { dist = "truncated-normal", sigma = 100.0, min = -150.0, max = 150.0 }]
velocity_lvlh_m_s = [{ dist = "normal", sigma = 0.1 }, { dist = "normal", sigma = 0.1 }, { dist = "normal", sigma = 0.1 }]

[attitude]
error_body_rad = [{ dist = "normal", sigma = 0.01 }, { dist = "normal", sigma = 0.01 }, { dist = "normal", sigma = 0.01 }]
rate_error_body_deg_s = [{ dist = "normal", sigma = 0.01 }, { dist = "normal", sigma = 0.01 }, { dist = "normal", sigma = 0.01 }]

[mass_properties]
mass_kg = { dist = "truncated-normal", sigma = 0.05, min = -0.1, max = 0.1 }

[drag]
cd = { dist = "uniform", min = -0.002, max = 0.002 }
area_m2 = { dist = "truncated-normal", sigma = 0.1, min = -0.2, max = 0.2 }

[atmosphere]
f107 = { dist = "normal", sigma = 10.0 }
f107_avg = { dist = "uniform", min = -5.0, max = 5.0 }
ap = { dist = "uniform", min = -2.0, max = 2.0 }
"#;

#[test]
fn dask_results_equal_the_in_process_results_bit_for_bit() {
    python_has_the_modules();
    let _one = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch("identity");
    let plan = plan(&dir, DISPERSION_7C);
    let plan_json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    let names: Vec<&str> = plan_json["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    // Every kind of dispersion of the file reached the plan as FMU parameters.
    for want in [
        "initialPositionEi_m_X",
        "initialVelocityEi_m_s_Z",
        "initialQuaternionEiToBody_W",
        "initialBodyRateWrtEi_deg_s_X",
        "mass_kg",
        "dragCoefficient",
        "dragArea_m2",
        "metF107",
        "metAp",
    ] {
        assert!(
            names.contains(&want),
            "plan parameters {names:?} lack {want}"
        );
    }

    let rust = dir.join("rust");
    let dask = dir.join("dask");
    assert!(run_in_process(&plan, &rust).status.success());
    let o = run_dask(&plan, &dask, &[]);
    assert!(
        o.status.success(),
        "montecarlo_dask.py failed:\n{}",
        text(&o)
    );

    assert_bit_identical(&rust, &dask);
    // The CSV too, byte for byte (both print f64 as Rust's `{:?}`).
    let (a, b) = (
        std::fs::read(rust.join("timeseries.csv")).unwrap(),
        std::fs::read(dask.join("timeseries.csv")).unwrap(),
    );
    assert!(a == b, "timeseries.csv differs between the executors");
    let st = status(&dask);
    assert_eq!(st["executor"], "dask");
    assert_eq!(st["runs"], 24);
    assert_eq!(st["done"], 24);
    assert_eq!(run_indices(&st["failed"]), Vec::<u64>::new());
    assert_eq!(run_indices(&st["retried"]), Vec::<u64>::new());
    let rows = rows_per_run(&dask);
    assert_eq!(
        rows.keys().copied().collect::<Vec<_>>(),
        (0..24).collect::<Vec<_>>()
    );
    assert!(rows.values().all(|&n| n == 11), "{rows:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Case 2, 10 min, initial-state dispersions: cheap runs for the reliability tests.
const DISPERSION_2: &str = r#"
name = "dask-reliability-2"
seed = 5
runs = 16
case = "2"
stop_time_s = 600.0
output_interval_s = 60.0
outputs = ["eiPosition_m_X", "eiPosition_m_Y", "eiPosition_m_Z", "q_eiToBody_s"]

[initial_state]
position_lvlh_m = [{ dist = "normal", sigma = 100.0 }, { dist = "normal", sigma = 100.0 }, { dist = "normal", sigma = 100.0 }]
velocity_lvlh_m_s = [{ dist = "normal", sigma = 0.1 }, { dist = "normal", sigma = 0.1 }, { dist = "normal", sigma = 0.1 }]

[mass_properties]
mass_kg = { dist = "normal", sigma = 100.0 }
"#;

#[test]
fn a_run_whose_worker_dies_is_retried_and_kept_exactly_once() {
    python_has_the_modules();
    let _one = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch("worker-death");
    let plan = plan(&dir, DISPERSION_2);
    let rust = dir.join("rust");
    let dask = dir.join("dask");
    assert!(run_in_process(&plan, &rust).status.success());
    // The worker exits 2 s into its first attempt at run 9: long enough for the client to have
    // fetched the results that worker computed before (which would otherwise be lost with it,
    // recomputed, and rightly listed as retried too).
    let marker = dir.join("worker-died-at-run-9");
    let o = run_dask(
        &plan,
        &dask,
        &[("SIXDOF_MC_DIE_AT_RUN", format!("9:{}:2", marker.display()))],
    );
    assert!(
        o.status.success(),
        "montecarlo_dask.py failed:\n{}",
        text(&o)
    );
    assert!(
        marker.exists(),
        "the worker-death hook never fired (no {})",
        marker.display()
    );
    let st = status(&dask);
    assert_eq!(st["done"], 16, "{st}");
    assert_eq!(run_indices(&st["failed"]), Vec::<u64>::new(), "{st}");
    assert_eq!(
        st["retried"],
        serde_json::json!([{"run_index": 9, "attempts": 2}]),
        "{st}"
    );
    assert!(
        text(&o).contains("16 done, 0 failed, 1 retried (runs [9])"),
        "the script's summary line: {}",
        text(&o)
    );
    // Every run exactly once, and the retried run's values are the in-process ones.
    let rows = rows_per_run(&dask);
    assert_eq!(
        rows.keys().copied().collect::<Vec<_>>(),
        (0..16).collect::<Vec<_>>()
    );
    assert!(rows.values().all(|&n| n == 11), "{rows:?}");
    assert_bit_identical(&rust, &dask);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_run_whose_fmu_fails_is_recorded_once_with_the_fmu_message() {
    python_has_the_modules();
    let _one = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch("fmu-error");
    let plan = plan(&dir, DISPERSION_2);
    // Run 4 gets a negative mass: the FMU refuses it at fmi2ExitInitializationMode.
    let mut p: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    let j = p["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .position(|q| q["name"] == "mass_kg")
        .expect("the plan sets mass_kg");
    let row = p["rows"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|r| r["run_index"] == 4)
        .unwrap();
    row["values"][j] = serde_json::json!(-1.0);
    std::fs::write(&plan, serde_json::to_string(&p).unwrap()).unwrap();

    let rust = dir.join("rust");
    let dask = dir.join("dask");
    // Both executors write every result and exit non-zero for the failed run.
    assert!(!run_in_process(&plan, &rust).status.success());
    let o = run_dask(&plan, &dask, &[]);
    assert!(
        !o.status.success(),
        "a failed run must make the script exit non-zero"
    );
    assert!(text(&o).contains("1 run(s) failed"), "{}", text(&o));

    let st = status(&dask);
    assert_eq!(st["done"], 15, "{st}");
    assert_eq!(run_indices(&st["failed"]), vec![4], "{st}");
    assert_eq!(run_indices(&st["retried"]), Vec::<u64>::new(), "{st}");
    let err = st["failed"][0]["error"].as_str().unwrap();
    assert!(
        err.starts_with("fmi2ExitInitializationMode returned fmi2Error: ")
            && err.contains("vehicle.mass_kg must be > 0, got -1"),
        "the failed run's error should carry the FMU's log message: {err}"
    );
    let rows = rows_per_run(&dask);
    assert!(
        !rows.contains_key(&4),
        "a failed run has no time-series rows"
    );
    assert_eq!(rows.len(), 15);
    assert_bit_identical(&rust, &dask);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_scenario_base_with_load_dispersions_is_bit_identical_too() {
    python_has_the_modules();
    let _one = CLUSTER.lock().unwrap_or_else(|e| e.into_inner());
    let dir = scratch("scenario-loads");
    // Case 9D's torque and force, moved to 60–240 s so that 5 min cover them; the plan then
    // carries the whole scenario (`scenario_toml`), which each executor writes to a file.
    let o = Command::new(SIXDOF).args(["show", "9D"]).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let scenario = String::from_utf8(o.stdout)
        .unwrap()
        .replace("start_s = 1000.0", "start_s = 60.0")
        .replace("end_s = 2000.0", "end_s = 240.0");
    assert_eq!(scenario.matches("start_s = 60.0").count(), 2, "{scenario}");
    std::fs::write(dir.join("9d-early.toml"), scenario).unwrap();
    let plan = plan(
        &dir,
        r#"
name = "dask-scenario-loads"
seed = 3
runs = 8
scenario = "9d-early.toml"
stop_time_s = 300.0
output_interval_s = 30.0
outputs = ["eiPosition_m_X", "eiVelocity_m_s_Y", "bodyAngularVelocityWrtEi_rad_s_Roll", "q_eiToBody_z"]

[[loads]]
index = 0
magnitude = { dist = "normal", sigma = 1.0 }
direction_rad = [{ dist = "normal", sigma = 0.05 }, { dist = "normal", sigma = 0.05 }, { dist = "normal", sigma = 0.05 }]
start_s = { dist = "uniform", min = -10.0, max = 10.0 }

[[loads]]
index = 1
magnitude = { dist = "normal", sigma = 1.0 }
"#,
    );
    let p: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&plan).unwrap()).unwrap();
    assert!(
        p["campaign"]["base"]["scenario_toml"].is_string(),
        "{}",
        p["campaign"]["base"]
    );
    assert_eq!(p["parameters"].as_array().unwrap().len(), 8);
    let rust = dir.join("rust");
    let dask = dir.join("dask");
    assert!(run_in_process(&plan, &rust).status.success());
    let o = run_dask(&plan, &dask, &[]);
    assert!(
        o.status.success(),
        "montecarlo_dask.py failed:\n{}",
        text(&o)
    );
    assert_bit_identical(&rust, &dask);
    assert!(
        std::fs::read(rust.join("timeseries.csv")).unwrap()
            == std::fs::read(dask.join("timeseries.csv")).unwrap(),
        "timeseries.csv differs between the executors"
    );
    // The loads act: the dispersed torque changes the body rate from run to run.
    let csv = std::fs::read_to_string(dask.join("timeseries.csv")).unwrap();
    let last_rates: std::collections::BTreeSet<&str> = csv
        .lines()
        .filter(|l| l.split(',').nth(1) == Some("300.0"))
        .map(|l| l.split(',').nth(4).unwrap())
        .collect();
    assert_eq!(
        last_rates.len(),
        8,
        "final body rates per run: {last_rates:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
