//! `cargo run --release -p fmu-build [-- --update-model-description] [--model-description-only] [--keep-debug]`
//!
//! Builds the `sixdof` cdylib (`cargo build --release --lib -p sixdof`) and writes
//! `target/fmu/SixDof.fmu`. The model description packaged is generated from the variable
//! table (`sixdof::variables`); the checked-in copy `modelDescription/modelDescription.xml`
//! is compared with it (a warning here, a test failure in `cargo test`) and rewritten with
//! `--update-model-description`. `--model-description-only` skips the build and the FMU.
//! The packaged library has its debug information stripped (`objcopy --strip-debug`, when
//! binutils is installed) unless `--keep-debug` is given.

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
    let xml = sixdof::variables::model_description_xml();
    let checked_in = root.join("modelDescription/modelDescription.xml");
    let current = std::fs::read_to_string(&checked_in).unwrap_or_default();
    if current != xml {
        if update {
            std::fs::create_dir_all(checked_in.parent().unwrap())?;
            std::fs::write(&checked_in, &xml)
                .with_context(|| format!("cannot write {}", checked_in.display()))?;
            eprintln!("fmu-build: updated {}", checked_in.display());
        } else {
            eprintln!(
                "fmu-build: warning: {} differs from the generated model description; rerun with --update-model-description",
                checked_in.display()
            );
        }
    }
    if md_only {
        return Ok(());
    }

    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(&cargo)
        .current_dir(&root)
        .args(["build", "--release", "--lib", "-p", "sixdof"])
        .status()
        .context("cannot run cargo")?;
    if !status.success() {
        bail!("cargo build --release --lib -p sixdof failed ({status})");
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let lib = target.join("release").join(format!(
        "{}sixdof{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ));
    let out = target.join("fmu").join("SixDof.fmu");
    let lib = if keep_debug {
        lib
    } else {
        strip_debug(&lib, &target.join("fmu"))
    };
    let packaged = fmu_build::package(
        &fmu_build::PackageInputs {
            shared_library: lib.clone(),
            data_dir: root.join("data"),
            cases_dir: root.join("cases"),
            model_description: xml,
        },
        &out,
    );
    if lib.starts_with(target.join("fmu")) {
        let _ = std::fs::remove_file(&lib);
    }
    packaged?;
    println!("{}", out.display());
    Ok(())
}

/// A copy of the library without debug information, or the library itself when objcopy is
/// not available.
fn strip_debug(lib: &Path, dir: &Path) -> PathBuf {
    let _ = std::fs::create_dir_all(dir);
    let stripped = dir.join(format!("SixDof-stripped-{}.so", std::process::id()));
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
