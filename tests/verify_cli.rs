//! `sixdof verify` and `sixdof run --compare` end to end (the binary, the packaged FMU).

mod fmu_common;

use std::process::Command;

fn sixdof(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sixdof"))
        .args(args)
        .output()
        .expect("running sixdof");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn tmp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("sixdof-verify-cli-{}-{name}", std::process::id()))
}

/// 3B through the FMU on the reference's field (GGM05C): the position check passes, no check
/// fails (FAIL or FAIL*), the exit status is 0 and the report is written.
#[test]
fn verify_3b_through_the_fmu_passes() {
    let fmu = fmu_common::fmu_path().display().to_string();
    let out = tmp("3b");
    let (ok, stdout, stderr) = sixdof(&[
        "verify",
        "--case",
        "3B",
        "--quiet",
        "--fmu",
        &fmu,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    let line = stdout
        .lines()
        .find(|l| l.starts_with("3B") && l.contains("J2000 position vs reference rows"))
        .unwrap_or_else(|| panic!("{stdout}"));
    assert!(line.contains(" pass ") && !line.contains("FAIL"), "{line}");
    assert!(
        stdout.contains("0 FAIL,") && stdout.contains("exit status 0"),
        "{stdout}"
    );
    let failing: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("3B") && l.contains("FAIL"))
        .collect();
    assert!(failing.is_empty(), "{failing:?}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("id=\"case-3B\"") && html.contains("<svg"));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn verify_with_a_missing_fmu_is_a_clear_error() {
    let (ok, _, stderr) = sixdof(&["verify", "--case", "2", "--fmu", "/nonexistent/SixDof.fmu"]);
    assert!(!ok);
    assert!(
        stderr.contains("the FMU /nonexistent/SixDof.fmu does not exist"),
        "{stderr}"
    );
}

#[test]
fn run_compare_prints_max_errors_per_column_group() {
    let a = tmp("a.csv");
    let b = tmp("b.csv");
    let (ok, _, e) = sixdof(&[
        "run",
        "--case",
        "9D",
        "--duration",
        "600",
        "--quiet",
        "-o",
        a.to_str().unwrap(),
    ]);
    assert!(ok, "{e}");
    // Shift the reference's position X by 2 m and yaw by 2π (the same angle) at every row.
    let text = std::fs::read_to_string(&a).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let names: Vec<&str> = header.split(',').collect();
    let ix = names.iter().position(|n| *n == "eiPosition_m_X").unwrap();
    let iy = names
        .iter()
        .position(|n| *n == "eulerAngle_rad_Yaw")
        .unwrap();
    let mut shifted = vec![header.to_string()];
    for l in lines {
        let mut v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        v[ix] += 2.0;
        v[iy] += 2.0 * std::f64::consts::PI;
        shifted.push(
            v.iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(","),
        );
    }
    std::fs::write(&b, shifted.join("\n") + "\n").unwrap();
    let (ok, stdout, e) = sixdof(&[
        "run",
        "--case",
        "9D",
        "--duration",
        "600",
        "--quiet",
        "-o",
        a.to_str().unwrap(),
        "--compare",
        b.to_str().unwrap(),
    ]);
    assert!(ok, "{e}");
    assert!(stdout.contains("11 of 11 run rows matched"), "{stdout}");
    let row = |label: &str| {
        stdout
            .lines()
            .find(|l| l.starts_with(label))
            .unwrap_or_else(|| panic!("{label}: {stdout}"))
            .to_string()
    };
    assert!(row("position ").contains("2.000e0"), "{stdout}");
    assert!(row("velocity ").contains("0.000e0"), "{stdout}");
    let yaw = row("Euler angles wrt LVLH");
    let max: f64 = yaw.split_whitespace().nth(5).unwrap().parse().unwrap();
    assert!(max < 1e-14, "2π is no difference: {yaw}");
    for f in [a, b] {
        std::fs::remove_file(f).unwrap();
    }
}
