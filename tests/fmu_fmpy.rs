//! fmpy as an outside master: `scripts/fmpy_check.py` validates the packaged FMU, simulates
//! its DefaultExperiment, and compares fmpy's case 2 rows with the Rust master's and the
//! library's (1e-12 relative). Needs `python3` with fmpy (`pip install fmpy`); set
//! `SIXDOF_SKIP_FMPY=1` to skip where it is not installed.

mod fmu_common;

use sixdof::fmi2::master::{run_case_through_fmu, FmuRunOptions, ScenarioSource};
use sixdof::sim::simulation::{DataDir, Simulation};
use std::process::Command;

#[test]
fn fmpy_validates_simulates_and_agrees_with_the_rust_master() {
    if std::env::var_os("SIXDOF_SKIP_FMPY").is_some() {
        eprintln!("SIXDOF_SKIP_FMPY set: fmpy check skipped");
        return;
    }
    let probe = Command::new("python3").args(["-c", "import fmpy"]).output();
    assert!(
        probe.as_ref().is_ok_and(|o| o.status.success()),
        "python3 with fmpy is required (pip install fmpy), or set SIXDOF_SKIP_FMPY=1: {probe:?}"
    );
    let fmu = fmu_common::fmu_path();
    let dir = std::env::temp_dir().join(format!("sixdof-fmpy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rust_csv = dir.join("case2_rust_master.csv");
    let lib_csv = dir.join("case2_library.csv");
    let rows = run_case_through_fmu(
        fmu,
        &ScenarioSource::Case("2".into()),
        &FmuRunOptions::default(),
    )
    .unwrap();
    sixdof::sim::outputs::write_csv(std::fs::File::create(&rust_csv).unwrap(), &rows).unwrap();
    let sc = sixdof::sim::scenario::case("2").unwrap();
    let lib = Simulation::new(&sc, &DataDir::default_for_cli())
        .unwrap()
        .run(|_| {})
        .unwrap();
    sixdof::sim::outputs::write_csv(std::fs::File::create(&lib_csv).unwrap(), &lib).unwrap();

    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/fmpy_check.py");
    let out = Command::new("python3")
        .arg(script)
        .arg(fmu)
        .arg("--rust-csv")
        .arg(&rust_csv)
        .arg("--library-csv")
        .arg(&lib_csv)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    eprintln!("{text}");
    assert!(out.status.success(), "fmpy_check.py failed:\n{text}");
    assert!(text.contains("fmpy.validate: no problems"), "{text}");
    std::fs::remove_dir_all(&dir).ok();
}
