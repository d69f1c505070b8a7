//! `sixdof run --out`: nothing lost, nothing destroyed (issue 19). Rows stream to
//! `OUT.partial`, renamed to `OUT` on success; a failure or SIGINT/SIGTERM keeps the rows done
//! in `OUT.partial` and leaves an existing `OUT` untouched; write errors are errors; `--out`
//! may not name an input; unbounded runs and non-regular inputs are refused.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn sixdof(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sixdof"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sixdof-out-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_write_error_on_the_final_flush_fails_the_run() {
    // 11 rows fit the write buffer: the error only shows at the final flush.
    let (code, err) = sixdof(&[
        "run",
        "--case",
        "2",
        "--duration",
        "600",
        "--out",
        "/dev/full",
        "--quiet",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("No space left on device"), "{err}");
}

#[test]
fn a_successful_run_replaces_the_file_and_leaves_no_partial() {
    let d = dir("ok");
    let out = d.join("run.csv");
    std::fs::write(&out, "old\n").unwrap();
    let (code, err) = sixdof(&["run", "--case", "2", "--duration", "600", "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), 12, "header + 11 rows");
    assert!(!d.join("run.csv.partial").exists());
}

#[test]
fn a_failing_run_keeps_the_existing_file_and_the_rows_done() {
    let d = dir("fail");
    let out = d.join("run.csv");
    std::fs::write(&out, "precious\n").unwrap();
    // Case 6B's atmosphere on an orbit that descends below MET's 90 km floor: the run fails
    // part-way (at the first step start below it).
    let sc = d.join("decay.toml");
    let mut text = sixdof::sim::scenario::case("6B").unwrap();
    text.orbit.velocity_j2000_m_s = [100.0, -7_300.0, 1_440.0];
    text.run.duration_s = 3_600.0;
    std::fs::write(&sc, text.to_toml()).unwrap();
    let (code, err) = sixdof(&["run", "--scenario", s(&sc), "--out", s(&out), "--quiet"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious\n");
    let partial = std::fs::read_to_string(d.join("run.csv.partial")).unwrap();
    let rows = partial.lines().count() - 1;
    assert!(rows >= 1, "{partial}");
    assert!(
        err.contains(&format!("{rows} row(s) done kept in")) && err.contains("run.csv.partial"),
        "{err}"
    );
}

fn interrupted_by(signal: i32, name: &str) {
    let d = dir(name);
    let out = d.join("run.csv");
    std::fs::write(&out, "precious\n").unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_sixdof"))
        .args(["run", "--case", "FULL", "--quiet", "--out", s(&out)])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until rows are being written, then signal.
    let partial = d.join("run.csv.partial");
    let t0 = std::time::Instant::now();
    while std::fs::metadata(&partial).map_or(true, |m| m.len() < 20_000) {
        assert!(t0.elapsed().as_secs() < 60, "no rows written");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    unsafe { libc::kill(child.id() as i32, signal) };
    let res = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(128 + signal), "{err}");
    assert!(err.contains(&format!("interrupted by {name}")), "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious\n");
    let kept = std::fs::read_to_string(&partial).unwrap();
    let rows = kept.lines().count() - 1;
    assert!(err.contains(&format!("{rows} row(s) done kept")), "{err}");
    // Every kept row is complete (the buffer was flushed at a row boundary).
    let width = kept.lines().next().unwrap().split(',').count();
    assert!(kept.ends_with('\n'));
    assert!(kept.lines().all(|l| l.split(',').count() == width));
}

#[test]
fn sigint_keeps_the_rows_done_as_partial() {
    interrupted_by(libc::SIGINT, "SIGINT");
}

#[test]
fn sigterm_keeps_the_rows_done_as_partial() {
    interrupted_by(libc::SIGTERM, "SIGTERM");
}

#[test]
fn out_may_not_name_an_input() {
    let d = dir("inputs");
    let sc = d.join("s.toml");
    let text = sixdof::sim::scenario::CASES[1].1;
    std::fs::write(&sc, text).unwrap();
    let (code, err) = sixdof(&["run", "--scenario", s(&sc), "--out", s(&sc)]);
    assert_eq!(code, 1);
    assert!(err.contains("is the scenario file"), "{err}");
    assert_eq!(std::fs::read_to_string(&sc).unwrap(), text);
    // Through a hard link too, and for the gravity file the scenario reads.
    let data = d.join("data");
    std::fs::create_dir_all(&data).unwrap();
    // 3B's field is the reference's, GGM05C.
    let gfc = data.join("earth_GGM05C.gfc");
    let field =
        std::fs::read(sixdof::sim::simulation::DataDir::default_for_cli().file("earth_GGM05C.gfc"))
            .unwrap();
    std::fs::write(&gfc, &field).unwrap();
    let link = d.join("link.gfc");
    std::fs::hard_link(&gfc, &link).unwrap();
    let (code, err) = sixdof(&[
        "run",
        "--case",
        "3B",
        "--data-dir",
        s(&data),
        "--out",
        s(&link),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("is the gravity field"), "{err}");
    assert_eq!(std::fs::read(&gfc).unwrap(), field);
    let cmp = d.join("cmp.csv");
    std::fs::write(&cmp, "time\n0\n").unwrap();
    let (code, err) = sixdof(&["run", "--case", "2", "--compare", s(&cmp), "--out", s(&cmp)]);
    assert_eq!(code, 1);
    assert!(err.contains("is the comparison file"), "{err}");
}

#[test]
fn unbounded_runs_and_inputs_are_refused_at_once() {
    let d = dir("bounds");
    let out = d.join("o.csv");
    let t0 = std::time::Instant::now();
    for (args, want) in [
        (vec!["--duration", "1e12"], "limit of 1e8 steps per run"),
        (vec!["--step", "1e-9"], "integrator.step_s must be"),
    ] {
        let mut a = vec!["run", "--case", "2", "--out", s(&out)];
        a.extend(args);
        let (code, err) = sixdof(&a);
        assert_eq!(code, 1);
        assert!(err.contains(want), "{err}");
    }
    let sc = d.join("tiny.toml");
    std::fs::write(&sc, "name = \"t\"\n[run]\noutput_interval_s = 1e-320\n").unwrap();
    let (code, err) = sixdof(&["run", "--scenario", s(&sc), "--out", s(&out)]);
    assert_eq!(code, 1);
    assert!(err.contains("run.output_interval_s must be"), "{err}");
    // /dev/zero and a FIFO as the scenario: refused, not read forever or waited on.
    let (code, err) = sixdof(&["run", "--scenario", "/dev/zero", "--out", s(&out)]);
    assert_eq!(code, 1);
    assert!(err.contains("not a regular file"), "{err}");
    let fifo = d.join("fifo.toml");
    let c = std::ffi::CString::new(s(&fifo)).unwrap();
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let (code, err) = sixdof(&["run", "--scenario", s(&fifo), "--out", s(&out)]);
    assert_eq!(code, 1);
    assert!(err.contains("a FIFO"), "{err}");
    assert!(t0.elapsed().as_secs() < 20);
    assert!(!out.exists() && !d.join("o.csv.partial").exists());
}
