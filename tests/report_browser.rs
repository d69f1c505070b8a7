//! The verification report in a real browser: `sixdof verify --case 6B` writes the report,
//! headless Chromium (Debian package `chromium`, installed by `.ci/run`) loads it; the page
//! must render every plot it claims with no console message, and a screenshot of the
//! scorecard is saved as `target/verify-browser/scorecard.png`. A control page with a script
//! error shows that console errors are caught.

mod fmu_common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The browser: `$SIXDOF_CHROMIUM`, else `chromium` on the PATH.
fn chromium() -> String {
    std::env::var("SIXDOF_CHROMIUM").unwrap_or_else(|_| "chromium".into())
}

/// Output of one headless browser run: (stdout, stderr).
struct Browser {
    stdout: String,
    stderr: String,
}

/// Runs headless Chromium on `page` with `args` and a fresh profile; kills it after 120 s.
fn run_browser(page: &Path, args: &[&str], profile: &Path) -> Browser {
    let _ = std::fs::remove_dir_all(profile);
    std::fs::create_dir_all(profile).unwrap();
    let mut cmd = Command::new(chromium());
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--enable-logging=stderr",
        "--v=0",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .args(args)
    .arg(format!("file://{}", page.display()))
    .stdout(Stdio::piped())
    .stderr(Stdio::piped());
    let mut child = cmd.spawn().unwrap_or_else(|e| {
        panic!(
            "cannot start {}: {e} (install the Debian package chromium, as .ci/run does, or set SIXDOF_CHROMIUM)",
            chromium()
        )
    });
    // Drain both pipes on threads so a chatty browser cannot block on a full pipe.
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let t_out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = out.read_to_string(&mut s);
        s
    });
    let t_err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "{} did not finish within 120 s on {}",
                chromium(),
                page.display()
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let b = Browser {
        stdout: t_out.join().unwrap(),
        stderr: t_err.join().unwrap(),
    };
    assert!(status.success(), "{status}: {}", b.stderr);
    b
}

/// The console messages the browser logged (`...:CONSOLE...] "message", source: ...`).
fn console_lines(stderr: &str) -> Vec<&str> {
    stderr.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

/// An attribute of the dumped `<body>` element.
fn body_attr(dom: &str, name: &str) -> Option<usize> {
    let body = &dom[dom.find("<body")?..];
    let body = &body[..body.find('>')?];
    let at = body.find(&format!("{name}=\""))? + name.len() + 2;
    body[at..].split('"').next()?.parse().ok()
}

fn target_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("target")
}

#[test]
fn the_report_renders_in_chromium_with_every_plot_and_no_console_message() {
    let dir = target_dir().join("verify-browser");
    let _ = std::fs::remove_dir_all(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_sixdof"))
        .args(["verify", "--case", "6B", "--quiet", "--fmu"])
        .arg(fmu_common::fmu_path())
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    // Beside the report: the JSON summary and the JUnit XML, one testcase per check.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["exit_ok"], true);
    assert_eq!(json["cases"][0]["case"], "6B");
    assert_eq!(json["cases"][0]["verdict"], "pass");
    let checks = json["cases"][0]["checks"].as_array().unwrap().len();
    assert!(checks > 3, "{json}");
    let xml = std::fs::read_to_string(dir.join("junit.xml")).unwrap();
    let mut rd = quick_xml::Reader::from_str(&xml);
    rd.config_mut().check_end_names = true;
    let mut testcases = 0;
    loop {
        match rd.read_event() {
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e)) => {
                testcases += usize::from(e.name().as_ref() == b"testcase");
            }
            Ok(_) => {}
            Err(e) => panic!("junit.xml is not well-formed: {e}"),
        }
    }
    assert_eq!(testcases, checks, "one testcase per check");

    let page = dir.join("report.html");
    let html = std::fs::read_to_string(&page).unwrap();
    // What the report holds: 6 absolute histories, a difference per compared quantity, the
    // three MET atmosphere histories and the margin picture — every one an SVG.
    let differences = html.matches("data-kind=\"difference\"><svg").count();
    let atmosphere = html.matches("data-kind=\"atmosphere\"><svg").count();
    assert_eq!(atmosphere, 3, "6B flies the MET atmosphere");
    assert!(
        differences >= 4,
        "6B compares position, velocity, acceleration, Earth-fixed"
    );
    let expected = 6 + differences + atmosphere + 1;
    assert_eq!(html.matches("<svg").count(), expected);
    assert_eq!(body_attr(&html, "data-plots"), Some(expected));
    assert!(!html.contains("plot failed"));

    // The DOM after the page's script ran: every plot laid out with a non-empty box.
    let b = run_browser(&page, &["--dump-dom"], &dir.join("profile-dom"));
    assert!(
        console_lines(&b.stderr).is_empty(),
        "console messages: {:#?}",
        console_lines(&b.stderr)
    );
    assert_eq!(body_attr(&b.stdout, "data-plots"), Some(expected));
    assert_eq!(
        body_attr(&b.stdout, "data-rendered-plots"),
        Some(expected),
        "plots the browser laid out"
    );

    // The scorecard opens the page: a screenshot of the first screen.
    let shot = target_dir().join("verify-browser").join("scorecard.png");
    let b = run_browser(
        &page,
        &[
            "--window-size=1280,1000",
            "--hide-scrollbars",
            &format!("--screenshot={}", shot.display()),
        ],
        &dir.join("profile-shot"),
    );
    assert!(console_lines(&b.stderr).is_empty(), "{}", b.stderr);
    let png = std::fs::read(&shot).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(
        png.len() > 20_000,
        "a screenshot with content: {} bytes",
        png.len()
    );
    for p in ["profile-dom", "profile-shot"] {
        let _ = std::fs::remove_dir_all(dir.join(p));
    }
}

/// The console capture works: a page that logs an error and throws is caught.
#[test]
fn a_page_with_a_script_error_shows_in_the_console_capture() {
    let dir = target_dir().join("verify-browser-control");
    std::fs::create_dir_all(&dir).unwrap();
    let page = dir.join("bad.html");
    std::fs::write(
        &page,
        "<!DOCTYPE html><html><head><link rel=\"icon\" href=\"data:,\"></head><body><script>console.error('control error'); noSuchFunction();</script></body></html>",
    )
    .unwrap();
    let b = run_browser(&page, &["--dump-dom"], &dir.join("profile"));
    let lines = console_lines(&b.stderr);
    assert!(
        lines.iter().any(|l| l.contains("control error")),
        "{}",
        b.stderr
    );
    assert!(
        lines
            .iter()
            .any(|l| l.contains("noSuchFunction is not defined")),
        "{}",
        b.stderr
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
