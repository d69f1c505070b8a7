//! The CLI's error behaviour: non-zero exit and a one-line reason.

use std::process::Command;

fn sixdof(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sixdof"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("sixdof-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn cases_lists_the_library() {
    let (code, out, _) = sixdof(&["cases"]);
    assert_eq!(code, 0);
    for id in ["1", "2", "3A", "3B", "9D", "10D", "FULL", "8A-station"] {
        assert!(
            out.lines().any(|l| l.split_whitespace().next() == Some(id)),
            "{id} missing"
        );
    }
}

#[test]
fn unknown_case_is_a_one_line_error() {
    let (code, _, err) = sixdof(&[
        "run",
        "--case",
        "42X",
        "--out",
        tmp("x.csv").to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("unknown case '42X'"), "{err}");
}

#[test]
fn malformed_toml_names_line_and_column() {
    let p = tmp("bad.toml");
    std::fs::write(&p, "name = \"bad\"\n[run]\nduration_s = \"long\"\n").unwrap();
    let (code, _, err) = sixdof(&[
        "run",
        "--scenario",
        p.to_str().unwrap(),
        "--out",
        tmp("y.csv").to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("line 3, column"), "{err}");
}

#[test]
fn unwritable_output_fails_before_running() {
    let (code, _, err) = sixdof(&[
        "run",
        "--case",
        "2",
        "--out",
        "/nonexistent-dir/sub/run.csv",
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("cannot write /nonexistent-dir/sub/run.csv"),
        "{err}"
    );
}

#[test]
fn run_writes_rows_with_nesc_columns_and_overrides() {
    let p = tmp("short.csv");
    let (code, _, err) = sixdof(&[
        "run",
        "--case",
        "9D",
        "--duration",
        "120",
        "--step",
        "0.0625",
        "--quiet",
        "--out",
        p.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    for c in [
        "time",
        "eiPosition_m_X",
        "gePosition_m_Z",
        "eulerAngle_rad_Yaw",
        "q_eiToBody_s",
        "bodyAngularVelocityWrtEi_rad_s_Roll",
    ] {
        assert!(header.split(',').any(|h| h == c), "{c} missing");
    }
    let times: Vec<f64> = lines
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times, vec![0.0, 60.0, 120.0]);
}

#[test]
fn step_that_does_not_divide_the_output_interval_is_rejected() {
    let (code, _, err) = sixdof(&[
        "run",
        "--case",
        "2",
        "--step",
        "0.07",
        "--out",
        tmp("z.csv").to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("does not divide"), "{err}");
}
