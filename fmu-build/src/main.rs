//! `cargo run --release -p fmu-build [-- --update-model-description] [--model-description-only] [--keep-debug]`
//!
//! Builds the cdylibs of the dynamics FMU and of the example controller
//! (`cargo build --release --lib -p sixdof -p gnc-controller-fmu`) and writes
//! `target/fmu/SixDof.fmu`, `target/fmu/GncController.fmu` and the closed loop of the two as the
//! SSP package `target/fmu/ClosedLoop.ssp`. The model descriptions packaged
//! are generated from the variable tables (`sixdof::fmi2::variables`, `gnc_controller`); the
//! checked-in copies `modelDescription/modelDescription.xml` and
//! `gnc-controller/modelDescription.xml` are compared with them (a warning here, a test
//! failure in `cargo test`) and rewritten with `--update-model-description`.
//! `--model-description-only` skips the build and the FMUs. The packaged libraries have their
//! debug information stripped (`objcopy --strip-debug`, when binutils is installed) unless
//! `--keep-debug` is given.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-build is a workspace member")
        .to_path_buf()
}

fn main() {
    if let Err(e) = run() {
        let msg: Vec<String> = e.chain().map(|c| c.to_string()).collect();
        eprintln!("fmu-build: error: {}", msg.join(": "));
        std::process::exit(1);
    }
}

fn run() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut update = false;
    let mut md_only = false;
    let mut keep_debug = false;
    for a in &args {
        match a.as_str() {
            "--update-model-description" => update = true,
            "--keep-debug" => keep_debug = true,
            "--model-description-only" => {
                md_only = true;
                update = true;
            }
            "-h" | "--help" => {
                println!(
                    "usage: fmu-build [--update-model-description] [--model-description-only]"
                );
                return Ok(());
            }
            _ => bail!("unknown argument '{a}' (see --help)"),
        }
    }
    let root = workspace_root();
    let descriptions = [
        (
            root.join("modelDescription/modelDescription.xml"),
            sixdof::fmi2::variables::model_description_xml(),
        ),
        (
            root.join("gnc-controller/modelDescription.xml"),
            gnc_controller::model_description_xml(),
        ),
    ];
    for (checked_in, xml) in &descriptions {
        let current = std::fs::read_to_string(checked_in).unwrap_or_default();
        if current != *xml {
            if update {
                std::fs::create_dir_all(checked_in.parent().unwrap())?;
                std::fs::write(checked_in, xml)
                    .with_context(|| format!("cannot write {}", checked_in.display()))?;
                eprintln!("fmu-build: updated {}", checked_in.display());
            } else {
                eprintln!(
                    "fmu-build: warning: {} differs from the generated model description; rerun with --update-model-description",
                    checked_in.display()
                );
            }
        }
    }
    if md_only {
        return Ok(());
    }

    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let args = [
        "build",
        "--release",
        "--lib",
        "-p",
        "sixdof",
        "-p",
        "gnc-controller-fmu",
    ];
    let status = Command::new(&cargo)
        .current_dir(&root)
        .args(args)
        .status()
        .context("cannot run cargo")?;
    if !status.success() {
        bail!("cargo {} failed ({status})", args.join(" "));
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let release = target.join("release");
    let fmu_dir = target.join("fmu");
    let controller = fmu_build::PackageInputs {
        model_identifier: gnc_controller::MODEL_IDENTIFIER,
        shared_library: release.join(fmu_build::cdylib_name("gnc-controller-fmu")),
        resources: Vec::new(),
        model_description: gnc_controller::model_description_xml(),
    };
    let dynamics =
        fmu_build::PackageInputs::sixdof(release.join(fmu_build::cdylib_name("sixdof")), &root);
    for mut inputs in [dynamics, controller] {
        let out = fmu_dir.join(format!("{}.fmu", inputs.model_identifier));
        let lib = inputs.shared_library.clone();
        if !keep_debug {
            inputs.shared_library = strip_debug(&lib, &fmu_dir, inputs.model_identifier);
        }
        let packaged = fmu_build::package(&inputs, &out);
        if inputs.shared_library.starts_with(&fmu_dir) {
            let _ = std::fs::remove_file(&inputs.shared_library);
        }
        packaged?;
        println!("{}", out.display());
    }
    let ssp = fmu_dir.join("ClosedLoop.ssp");
    fmu_build::package_ssp(
        &fmu_dir.join("SixDof.fmu"),
        &fmu_dir.join("GncController.fmu"),
        &ssp,
    )?;
    println!("{}", ssp.display());
    Ok(())
}

/// A copy of the library without debug information, or the library itself when objcopy is
/// not available.
fn strip_debug(lib: &Path, dir: &Path, model_identifier: &str) -> PathBuf {
    let _ = std::fs::create_dir_all(dir);
    let stripped = dir.join(format!(
        "{model_identifier}-stripped-{}.so",
        std::process::id()
    ));
    match Command::new("objcopy")
        .arg("--strip-debug")
        .arg(lib)
        .arg(&stripped)
        .status()
    {
        Ok(s) if s.success() => stripped,
        _ => {
            eprintln!("fmu-build: objcopy not available: packaging the library with its debug information");
            lib.to_path_buf()
        }
    }
}
