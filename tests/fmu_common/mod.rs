//! Shared by the tests/fmu_*.rs integration tests: packages the FMU once per process (and
//! under a file lock across processes) from the cdylib that this `cargo test` run built, at
//! `<target>/fmu/SixDof.fmu`, and helpers for the FMU's log messages.
#![allow(dead_code)]

#[path = "../../fmu-build/src/package.rs"]
mod package;

use sixdof::fmu_master::{self, Fmu, LoggedMessage};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// `<target>/<profile>`: the directory of the artifacts of this test run (the test executable
/// is `<target>/<profile>/deps/<name>-<hash>`).
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .and_then(Path::parent)
        .expect("test executable lies in <target>/<profile>/deps")
        .to_path_buf()
}

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The packaged FMU, built from the cdylib `cargo test` just compiled along with the rlib
/// (the lib target is both), so it is never stale.
pub fn fmu_path() -> &'static Path {
    static P: OnceLock<PathBuf> = OnceLock::new();
    P.get_or_init(|| {
        let dir = profile_dir();
        let name = format!(
            "{}sixdof{}",
            std::env::consts::DLL_PREFIX,
            std::env::consts::DLL_SUFFIX
        );
        // The cdylib compiled with the rlib this test links lies in deps/ (it is uplifted to
        // <profile>/ only when the library itself is the build's target).
        let lib = [dir.join("deps").join(&name), dir.join(&name)]
            .into_iter()
            .find(|p| p.is_file())
            .unwrap_or_else(|| {
                panic!(
                    "{name} missing in {}: the sixdof cdylib should be built with the tests",
                    dir.display()
                )
            });
        let out_dir = dir.parent().unwrap().join("fmu");
        std::fs::create_dir_all(&out_dir).unwrap();
        let out = out_dir.join("SixDof.fmu");
        // Serialise with other test processes packaging at the same time.
        let lock = std::fs::File::create(out_dir.join(".package.lock")).unwrap();
        lock.lock().unwrap();
        let root = workspace_root();
        package::package(
            &package::PackageInputs {
                shared_library: lib,
                data_dir: root.join("data"),
                cases_dir: root.join("cases"),
                model_description: sixdof::variables::model_description_xml(),
            },
            &out,
        )
        .expect("packaging the FMU");
        lock.unlock().unwrap();
        out
    })
}

/// The FMU loaded (unzipped) once per test process.
pub fn fmu() -> &'static Fmu {
    struct Shared(Fmu);
    // The import is only read after loading (instantiate, model description).
    unsafe impl Sync for Shared {}
    unsafe impl Send for Shared {}
    static F: OnceLock<Shared> = OnceLock::new();
    &F.get_or_init(|| Shared(Fmu::load(fmu_path()).expect("loading the FMU")))
        .0
}

/// Messages the FMU logged for the instance `name` so far.
pub fn messages(name: &str) -> Vec<LoggedMessage> {
    fmu_master::take_messages(name)
}

/// Asserts that exactly one error-level message containing all `parts` was logged.
pub fn assert_logged(name: &str, parts: &[&str]) -> String {
    let m = messages(name);
    let hit: Vec<&LoggedMessage> = m
        .iter()
        .filter(|x| parts.iter().all(|p| x.message.contains(p)))
        .collect();
    assert!(
        !hit.is_empty(),
        "no message of instance '{name}' contains {parts:?}; logged: {:#?}",
        m
    );
    assert_eq!(hit[0].level, log::Level::Error, "{:?}", hit[0]);
    hit[0].message.clone()
}
