//! Shared by the tests/fmu_*.rs and closed_loop.rs integration tests: packages the FMUs once
//! per process (and under a file lock across processes) from the cdylibs that this
//! `cargo test` run built, at `<target>/fmu/SixDof.fmu` and `<target>/fmu/GncController.fmu`
//! (the controller's cdylib is built because `gnc-controller-fmu` is a dev-dependency), and
//! helpers for the FMU's log messages.
#![allow(dead_code)]

#[path = "../../fmu-build/src/package.rs"]
mod package;

use sixdof::fmi2::master::{self, Fmu, LoggedMessage};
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

/// The cdylib `crate_name` of this test run's profile (dependencies' and the package's own
/// lie in deps/; the package's is uplifted to <profile>/ only when the library itself is the
/// build's target).
fn cdylib(crate_name: &str) -> PathBuf {
    let dir = profile_dir();
    let name = package::cdylib_name(crate_name);
    [dir.join("deps").join(&name), dir.join(&name)]
        .into_iter()
        .find(|p| p.is_file())
        .unwrap_or_else(|| {
            panic!(
                "{name} missing in {}: the {crate_name} cdylib should be built with the tests",
                dir.display()
            )
        })
}

/// Packages `inputs` to `<target>/fmu/<modelIdentifier>.fmu`, serialised with other test
/// processes packaging at the same time.
fn package_locked(inputs: package::PackageInputs) -> PathBuf {
    let out_dir = profile_dir().parent().unwrap().join("fmu");
    std::fs::create_dir_all(&out_dir).unwrap();
    let out = out_dir.join(format!("{}.fmu", inputs.model_identifier));
    let lock = std::fs::File::create(out_dir.join(".package.lock")).unwrap();
    lock.lock().unwrap();
    package::package(&inputs, &out).expect("packaging the FMU");
    lock.unlock().unwrap();
    out
}

/// The packaged dynamics FMU, built from the cdylib `cargo test` just compiled along with the
/// rlib (the lib target is both), so it is never stale.
pub fn fmu_path() -> &'static Path {
    static P: OnceLock<PathBuf> = OnceLock::new();
    P.get_or_init(|| {
        package_locked(package::PackageInputs::sixdof(
            cdylib("sixdof"),
            &workspace_root(),
        ))
    })
}

/// The packaged controller FMU (`GncController.fmu`), from the `gnc-controller-fmu` cdylib of
/// this test run.
pub fn controller_fmu_path() -> &'static Path {
    static P: OnceLock<PathBuf> = OnceLock::new();
    P.get_or_init(|| {
        package_locked(package::PackageInputs {
            model_identifier: gnc_controller::MODEL_IDENTIFIER,
            shared_library: cdylib("gnc-controller-fmu"),
            resources: Vec::new(),
            model_description: gnc_controller::model_description_xml(),
        })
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
    master::take_messages(name)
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
