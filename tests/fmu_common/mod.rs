//! Shared by the tests/fmu_*.rs and closed_loop.rs integration tests: the FMUs exactly as
//! `fmu-build` ships them, built once per process (and under a file lock across processes)
//! by the fmu-build crate's own code (included below): the cdylibs with the `fmu-release`
//! profile against glibc 2.17 (cargo-zigbuild; cargo only rebuilds what changed), every binary
//! checked, packaged at `<target>/fmu/SixDof.fmu` and `<target>/fmu/GncController.fmu`; and
//! helpers for value references, an instance initialized for a case and the FMU's log
//! messages.
#![allow(dead_code)]

#[path = "../../fmu-build/src/lib.rs"]
pub mod fmu_build;

use fmi::fmi2::instance::{Common, InstanceCS};
use sixdof::fmi2::master::{self, Fmu, LoggedMessage};
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// `<target>`: the test executable is `<target>/<profile>/deps/<name>-<hash>`.
pub fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .and_then(Path::parent)
        .and_then(Path::parent)
        .expect("test executable lies in <target>/<profile>/deps")
        .to_path_buf()
}

pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Both FMUs as `cargo run --release -p fmu-build` writes them (built and checked once per
/// test process, serialised with other test processes doing the same).
pub fn packaged() -> &'static [fmu_build::assemble::FmuReport] {
    static R: OnceLock<Vec<fmu_build::assemble::FmuReport>> = OnceLock::new();
    R.get_or_init(|| {
        let target = target_dir();
        let out_dir = target.join("fmu");
        std::fs::create_dir_all(&out_dir).unwrap();
        let lock = std::fs::File::create(out_dir.join(".package.lock")).unwrap();
        lock.lock().unwrap();
        let opts = fmu_build::assemble::Options {
            root: workspace_root(),
            target_dir: target,
            out_dir,
            host_build: false,
            binaries: Vec::new(),
        };
        let reports = fmu_build::assemble::build_fmus(&opts, &mut |m| eprintln!("fmu-build: {m}"))
            .unwrap_or_else(|e| panic!("building the FMUs as fmu-build does: {e:#}"));
        lock.unlock().unwrap();
        reports
    })
}

fn packaged_path(model_identifier: &str) -> &'static Path {
    &packaged()
        .iter()
        .find(|r| r.model_identifier == model_identifier)
        .unwrap_or_else(|| panic!("fmu-build wrote no {model_identifier}.fmu"))
        .path
}

/// The packaged dynamics FMU (`SixDof.fmu`).
pub fn fmu_path() -> &'static Path {
    packaged_path(sixdof::fmi2::variables::MODEL_IDENTIFIER)
}

/// The packaged controller FMU (`GncController.fmu`).
pub fn controller_fmu_path() -> &'static Path {
    packaged_path(gnc_controller::MODEL_IDENTIFIER)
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

/// The value reference of the dynamics FMU's variable `name`.
pub fn vr(name: &str) -> u32 {
    fmu().vr(name).unwrap()
}

/// A dynamics FMU instance `name` set up at t = 0 and initialized for `case` (the `case`
/// string set in initialization mode).
pub fn initialized(name: &str, case: &str) -> InstanceCS {
    let mut inst = fmu().instantiate(name, false).unwrap();
    Common::setup_experiment(&mut inst, None, 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    inst.set_string(&[vr("case")], &[CString::new(case).unwrap()])
        .unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    inst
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
