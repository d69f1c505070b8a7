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

/// `case = "CC08"` (Moon-centred, 7 days) through fmpy: its lunar outputs at the end equal the
/// library's (1e-12 relative: the same binary, fmpy only steps it).
#[test]
fn fmpy_runs_the_lunar_case_cc08() {
    if std::env::var_os("SIXDOF_SKIP_FMPY").is_some() {
        eprintln!("SIXDOF_SKIP_FMPY set: fmpy check skipped");
        return;
    }
    let fmu = fmu_common::fmu_path();
    let names = [
        "miPosition_m_X",
        "miPosition_m_Y",
        "miPosition_m_Z",
        "miVelocity_m_s_X",
        "quaternionWrtMi_W",
        "quaternionWrtMi_X",
        "bodyAngularRateWrtMi_deg_s_Roll",
        "j2000TdbTime_s",
    ];
    let code = format!(
        "import fmpy, sys\nr = fmpy.simulate_fmu(sys.argv[1], start_values={{'case': 'CC08'}}, stop_time=604800.0, output_interval=60.0, output={names:?})\nprint(len(r)); print(' '.join(repr(float(r[n][-1])) for n in {names:?}))\n"
    );
    let out = Command::new("python3")
        .args(["-c", &code])
        .arg(fmu)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "fmpy on CC08 failed: {text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap().trim(), "10081");
    let got: Vec<f64> = lines
        .next()
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let sc = sixdof::sim::scenario::case("CC08").unwrap();
    let lib = Simulation::new(&sc, &DataDir::default_for_cli())
        .unwrap()
        .run(|_| {})
        .unwrap();
    let last = lib.last().unwrap();
    for (n, g) in names.iter().zip(&got) {
        let c = sixdof::sim::outputs::LUNAR_COLUMNS
            .iter()
            .find(|c| c.name == *n)
            .unwrap();
        let want = (c.get)(last);
        assert!(
            (g - want).abs() <= 1e-12 * want.abs().max(1e-3),
            "{n}: fmpy {g} vs library {want}"
        );
    }
}
