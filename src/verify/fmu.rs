//! Finding (or building) the packaged FMU that `sixdof verify` runs the cases through.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

/// The workspace this binary was built from.
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

/// Where `cargo run --release -p fmu-build` writes the FMU.
pub fn default_fmu_path() -> PathBuf {
    target_dir().join("fmu").join("SixDof.fmu")
}

fn mtime(p: &Path) -> Option<SystemTime> {
    std::fs::metadata(p).and_then(|m| m.modified()).ok()
}

/// Newest modification time of what goes into the FMU: the release cdylib (uplifted or in
/// `deps/`, whichever cargo refreshed last) and the packaged data and case files.
fn newest_input() -> Option<SystemTime> {
    let name = format!(
        "{}sixdof{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    let rel = target_dir().join("release");
    let mut newest = [rel.join(&name), rel.join("deps").join(&name)]
        .iter()
        .filter_map(|p| mtime(p))
        .max();
    let root = workspace_root();
    for dir in [root.join("data"), root.join("cases")] {
        if let Ok(rd) = std::fs::read_dir(&dir) {
            for e in rd.flatten() {
                if let Some(t) = mtime(&e.path()) {
                    newest = Some(newest.map_or(t, |n| n.max(t)));
                }
            }
        }
    }
    newest
}

/// Why the default FMU needs (re)building, if it does.
pub fn stale_reason(fmu: &Path) -> Option<String> {
    let Some(t_fmu) = mtime(fmu) else {
        return Some(format!("{} does not exist", fmu.display()));
    };
    match newest_input() {
        None => Some("no release build of the sixdof cdylib found".into()),
        Some(t) if t > t_fmu => Some(format!(
            "{} is older than the cdylib or the data/case files",
            fmu.display()
        )),
        _ => None,
    }
}

/// The FMU to verify: `explicit` if given (it must exist), else the default one, rebuilt with
/// `cargo run --release -p fmu-build` when missing or older than its inputs. `log` receives
/// one-line progress messages.
pub fn find_or_build(explicit: Option<&Path>, log: &mut dyn FnMut(&str)) -> Result<PathBuf> {
    if let Some(p) = explicit {
        if !p.is_file() {
            bail!("the FMU {} does not exist", p.display());
        }
        return Ok(p.to_path_buf());
    }
    let fmu = default_fmu_path();
    let Some(why) = stale_reason(&fmu) else {
        return Ok(fmu);
    };
    log(&format!(
        "building the FMU ({why}): cargo run --release -p fmu-build"
    ));
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let root = workspace_root();
    if !root.join("fmu-build").join("Cargo.toml").is_file() {
        bail!(
            "no FMU at {} and no fmu-build crate in {} to build one; pass --fmu PATH",
            fmu.display(),
            root.display()
        );
    }
    let out = Command::new(&cargo)
        .current_dir(&root)
        .args(["run", "--release", "-q", "-p", "fmu-build"])
        .output()
        .with_context(|| {
            format!(
                "cannot run {} to build the FMU; pass --fmu PATH",
                Path::new(&cargo).display()
            )
        })?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = err.lines().rev().take(15).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        bail!(
            "cargo run --release -p fmu-build failed ({}); pass --fmu PATH to use a packaged FMU:\n{}",
            out.status,
            tail.join("\n")
        );
    }
    if !fmu.is_file() {
        bail!("fmu-build succeeded but {} does not exist", fmu.display());
    }
    Ok(fmu)
}
