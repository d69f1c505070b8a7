//! SPICE kernels in the simulation (issue 23): cases 4 and 7A on the DE405 SPK excerpt equal
//! the compact-DE405 runs; the kernel path through the CLI and the FMU; the errors a user meets.

mod fmu_common;

use sixdof::fmi2::master::{run_case_through_fmu, FmuRunOptions, ScenarioSource};
use sixdof::sim::outputs::{Outputs, COLUMNS};
use sixdof::sim::scenario::{self, Scenario, ThirdBodyGm};
use sixdof::sim::simulation::{DataDir, Simulation};

const DE405_SPK: &str = "de405_2007_2008.bsp";

fn run(sc: &Scenario) -> Vec<Outputs> {
    Simulation::new(sc, &DataDir::default_for_cli())
        .unwrap()
        .run(|_| {})
        .unwrap()
}

fn with_kernels(case: &str, kernels: &[&str]) -> Scenario {
    let mut sc = scenario::case(case).unwrap();
    sc.third_body.kernels = kernels.iter().map(|s| s.to_string()).collect();
    sc
}

/// Max position (m) and velocity (m/s) differences over all rows.
fn max_diff(a: &[Outputs], b: &[Outputs]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let (mut dr, mut dv) = (0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.time_s, y.time_s);
        for i in 0..3 {
            dr = dr.max((x.r_j2000_m[i] - y.r_j2000_m[i]).abs());
            dv = dv.max((x.v_j2000_m_s[i] - y.v_j2000_m_s[i]).abs());
        }
    }
    (dr, dv)
}

#[test]
fn cases_4_and_7a_on_the_de405_spk_equal_the_compact_file() {
    for case in ["4", "7A"] {
        let compact = run(&scenario::case(case).unwrap());
        let kernel = run(&with_kernels(case, &[DE405_SPK]));
        let (dr, dv) = max_diff(&compact, &kernel);
        eprintln!(
            "case {case}: {} rows to {} s, kernel vs compact DE405: max |Δr| {dr:.3e} m, |Δv| {dv:.3e} m/s",
            kernel.len(),
            kernel.last().unwrap().time_s
        );
        assert!(kernel.last().unwrap().time_s >= 28_800.0);
        assert!(dr <= 1e-9 && dv <= 1e-12, "case {case}: {dr} m, {dv} m/s");
        // And the third bodies are on: without them the run differs by far more.
        let mut off = scenario::case(case).unwrap();
        off.third_body.sun = false;
        off.third_body.moon = false;
        let (d_off, _) = max_diff(&compact, &run(&off));
        assert!(
            d_off > 1.0,
            "case {case}: Sun and Moon move it by {d_off} m only"
        );
    }
}

#[test]
fn kernel_errors_reach_the_user() {
    let data = DataDir::default_for_cli();
    let err = |sc: &Scenario| match Simulation::new(sc, &data) {
        Ok(_) => panic!("scenario '{}' must fail", sc.name),
        Err(e) => e.to_string(),
    };
    // The NESC epoch (2007) is outside the DE440 excerpt: the file and its coverage are named.
    let m = err(&with_kernels("4", &["de440_2024_2031.bsp"]));
    assert!(
        m.contains(
            "de440_2024_2031.bsp: 2024-01-01 00:00:00.000 TDB .. 2031-01-01 00:00:00.000 TDB"
        ) && m.contains("2007-11-20"),
        "{m}"
    );
    // A binary PCK where an SPK is needed.
    let m = err(&with_kernels("4", &["moon_pa_de421_2024_2031.bpc"]));
    assert!(m.contains("Sun (10)") && m.contains("no SPK among"), "{m}");
    // Not a kernel, and a missing file (resolved in the data directory).
    let m = err(&with_kernels("4", &["de405_1990_2060.bin"]));
    assert!(
        m.contains("de405_1990_2060.bin") && m.contains("not a DAF file"),
        "{m}"
    );
    let m = err(&with_kernels("4", &["nope.bsp"]));
    assert!(
        m.contains(&*data.file("nope.bsp").display().to_string()) && m.contains("cannot read"),
        "{m}"
    );
    // The kernels carry no GM constants.
    let mut sc = with_kernels("4", &[DE405_SPK]);
    sc.third_body.gm = ThirdBodyGm::Ephemeris;
    let m = sc.validate().unwrap_err().to_string();
    assert!(m.contains("SPICE kernels carry none"), "{m}");
}

#[test]
fn scenario_file_with_kernels_runs_in_the_cli() {
    let dir = std::env::temp_dir().join(format!("sixdof-kernels-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut sc = with_kernels("7A", &[DE405_SPK]);
    sc.run.duration_s = 1200.0;
    let toml = sc.to_toml();
    assert!(
        toml.contains("kernels = [\"de405_2007_2008.bsp\"]"),
        "{toml}"
    );
    let file = dir.join("7A-kernels.toml");
    std::fs::write(&file, &toml).unwrap();
    let exe = env!("CARGO_BIN_EXE_sixdof");
    let run_cli = |extra: &[&str], out: &str| {
        let out = dir.join(out);
        let st = std::process::Command::new(exe)
            .args(["run", "--quiet", "--out"])
            .arg(&out)
            .args(extra)
            .status()
            .unwrap();
        assert!(st.success(), "{extra:?}");
        std::fs::read_to_string(out).unwrap()
    };
    let from_file = run_cli(&["--scenario", file.to_str().unwrap()], "a.csv");
    let from_flag = run_cli(
        &["--case", "7A", "--duration", "1200", "--kernels", DE405_SPK],
        "b.csv",
    );
    assert_eq!(from_file, from_flag);
    // The same numbers as the library.
    let lib = run(&sc);
    let mut buf = Vec::new();
    sixdof::sim::outputs::write_csv(&mut buf, &lib).unwrap();
    assert_eq!(String::from_utf8(buf).unwrap(), from_file);
    // An error names the kernel.
    let out = std::process::Command::new(exe)
        .args([
            "run",
            "--quiet",
            "--case",
            "7A",
            "--kernels",
            "missing.bsp",
            "--out",
        ])
        .arg(dir.join("c.csv"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("missing.bsp"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

fn bit_identical(a: &[Outputs], b: &[Outputs]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        for c in COLUMNS {
            assert_eq!(
                (c.get)(x).to_bits(),
                (c.get)(y).to_bits(),
                "{} at {}",
                c.name,
                x.time_s
            );
        }
    }
}

#[test]
fn kernels_through_the_fmu() {
    let fmu = fmu_common::fmu_path();
    let opts = |k: Option<&str>| FmuRunOptions {
        duration: Some(1200.0),
        ephemeris_kernels: k.map(String::from),
        ..Default::default()
    };
    let mut sc = with_kernels("7A", &[DE405_SPK]);
    sc.run.duration_s = 1200.0;
    let lib = run(&sc);
    // The parameter (relative name: the FMU's resources), a list form with the lunar BPC too.
    let rows = run_case_through_fmu(
        fmu,
        &ScenarioSource::Case("7A".into()),
        &opts(Some("de405_2007_2008.bsp; moon_pa_de421_2024_2031.bpc")),
    )
    .unwrap();
    bit_identical(&rows, &lib);
    // A scenario file with the key.
    let dir = std::env::temp_dir().join(format!("sixdof-kernels-fmu-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("7A-kernels.toml");
    std::fs::write(&file, sc.to_toml()).unwrap();
    let rows = run_case_through_fmu(fmu, &ScenarioSource::File(file), &opts(None)).unwrap();
    bit_identical(&rows, &lib);
    std::fs::remove_dir_all(&dir).ok();
    // A bad kernel parameter is refused at fmi2SetString, naming the file.
    let e = run_case_through_fmu(
        fmu,
        &ScenarioSource::Case("7A".into()),
        &opts(Some("de440_2024_2031.bin")),
    )
    .unwrap_err();
    let m = format!("{e:#}");
    assert!(
        m.contains("ephemerisKernels") && m.contains("not a DAF file"),
        "{m}"
    );
    // And one whose coverage misses the epoch fails at initialization, naming the coverage.
    let e = run_case_through_fmu(
        fmu,
        &ScenarioSource::Case("7A".into()),
        &opts(Some("de440_2024_2031.bsp")),
    )
    .unwrap_err();
    let m = format!("{e:#}");
    assert!(m.contains("2024-01-01 00:00:00.000 TDB"), "{m}");
}

/// The Moon as central body on SPICE kernels: CC08's 7 days with the Sun and Earth from the
/// DE440 SPK excerpt and the Moon's principal axes from NAIF's DE421 lunar PA BPC, against
/// the same case on the compact DE440 file and the DE421 libration angles (both runs with the
/// reference GM set, since kernels carry no GM constants). The two data paths agree to
/// 2.5e-5 m in the Earth's position and 1 ulp of ψ (9.1e-13 rad) in the PA frame
/// (`tests/data/README.md`); the Earth's tidal acceleration then differs by at most
/// GM·δr/d³ ≈ 4e14 · 2.5e-5 / (4e8)³ ≈ 2e-16 m/s² (measured over 7 days: 1.4e-6 m with the BPC,
/// 2.6e-7 m with the SPK alone). 1e-5 m holds that with margin, while a PA frame 1e-6 rad off
/// (the DE421-vs-DE440 estimate) moves CC08 by millimetres and fails it. Without a BPC in the
/// list the PA frame falls back to the libration angles.
#[test]
fn cc08_on_de440_and_the_lunar_pa_kernel_equals_the_compact_path() {
    let mut compact = scenario::case("CC08").unwrap();
    compact.third_body.gm = ThirdBodyGm::Reference;
    let mut on_kernels = compact.clone();
    on_kernels.third_body.kernels = vec![
        "de440_2024_2031.bsp".into(),
        "moon_pa_de421_2024_2031.bpc".into(),
    ];
    let mut spk_only = compact.clone();
    spk_only.third_body.kernels = vec!["de440_2024_2031.bsp".into()];
    let a = run(&compact);
    let quat_diff = |x: &[Outputs], y: &[Outputs]| {
        x.iter()
            .zip(y)
            .flat_map(|(p, q)| {
                (0..4).map(move |i| (p.q_j2000_to_body[i] - q.q_j2000_to_body[i]).abs())
            })
            .fold(0.0f64, f64::max)
    };
    for (name, sc) in [("SPK + BPC", &on_kernels), ("SPK only", &spk_only)] {
        let b = run(sc);
        let (dr, dv) = max_diff(&a, &b);
        let dq = quat_diff(&a, &b);
        eprintln!("CC08 {name} vs compact: |dr| {dr:.3e} m, |dv| {dv:.3e} m/s, |dq| {dq:.3e}");
        assert!(
            dr > 0.0 || name == "SPK only",
            "{name}: the kernel path was not taken"
        );
        assert!(dr < 1e-5, "{name}: |dr| {dr} m");
        assert!(dv < 1e-9, "{name}: |dv| {dv} m/s");
    }
}
