//! `cargo run --release -p fmu-build [-- OPTIONS]`
//!
//! Builds the cdylibs of the dynamics FMU and of the example controller with the `fmu-release`
//! profile (stripped) — on x86-64 Linux against glibc 2.17 with cargo-zigbuild — checks them
//! and writes `target/fmu/SixDof.fmu`, `target/fmu/GncController.fmu` and the closed loop
//! of the two as the SSP package `target/fmu/ClosedLoop.ssp`. The model
//! descriptions packaged are generated from the variable tables (`sixdof::fmi2::variables`,
//! `gnc_controller`); the checked-in copies `modelDescription/modelDescription.xml` and
//! `gnc-controller/modelDescription.xml` are compared with them (a warning here, a test
//! failure in `cargo test`).

use anyhow::{bail, Context, Result};
use fmu_build::binary::Platform;
use std::path::{Path, PathBuf};

const USAGE: &str = "usage: fmu-build [OPTIONS]

Builds target/fmu/SixDof.fmu and target/fmu/GncController.fmu.

  --binary PLATFORM=FILE             add a SixDof binary built elsewhere (PLATFORM: linux64,
                                     win64, darwin64; e.g. --binary win64=sixdof.dll); one for
                                     this machine's platform replaces the library built here
  --controller-binary PLATFORM=FILE  the same for GncController.fmu
  --host-build                       link the linux64 libraries against this machine's glibc
                                     instead of glibc 2.17 (no cargo-zigbuild/zig needed; the
                                     FMU then does not load on older systems)
  --update-model-description         rewrite the checked-in model descriptions
  --model-description-only           only that: no build, no FMUs
  -h, --help";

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

fn platform_binary(opt: &str, value: Option<&String>) -> Result<(Platform, PathBuf)> {
    let v = value.with_context(|| format!("{opt} needs PLATFORM=FILE"))?;
    let (p, f) = v
        .split_once('=')
        .with_context(|| format!("{opt} {v}: expected PLATFORM=FILE (e.g. win64=sixdof.dll)"))?;
    let platform: Platform = p.parse().with_context(|| format!("{opt} {v}"))?;
    if f.is_empty() {
        bail!("{opt} {v}: no file after '='");
    }
    Ok((platform, PathBuf::from(f)))
}

fn run() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut update = false;
    let mut md_only = false;
    let mut host_build = false;
    let mut binaries = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--update-model-description" => update = true,
            "--host-build" => host_build = true,
            "--model-description-only" => {
                md_only = true;
                update = true;
            }
            "--binary" | "--controller-binary" => {
                let (p, f) = platform_binary(a, it.next())?;
                let id = if a == "--binary" {
                    sixdof::fmi2::variables::MODEL_IDENTIFIER
                } else {
                    gnc_controller::MODEL_IDENTIFIER
                };
                binaries.push((id.to_string(), p, f));
            }
            "-h" | "--help" => {
                println!("{USAGE}");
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

    let target_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let opts = fmu_build::assemble::Options {
        root,
        out_dir: target_dir.join("fmu"),
        target_dir,
        host_build,
        binaries,
    };
    let reports = fmu_build::assemble::build_fmus(&opts, &mut |m| eprintln!("fmu-build: {m}"))?;
    for r in &reports {
        println!("{}", r.path.display());
        eprintln!("fmu-build: {} ({} bytes):", r.path.display(), r.bytes);
        for b in &r.binaries {
            let needs = b.info.link_needs.as_ref().map_or(String::new(), |n| {
                format!(
                    "; newest symbol version {}; libraries {}",
                    n.newest_glibc().unwrap_or_else(|| "none".into()),
                    n.needed.join(" ")
                )
            });
            eprintln!(
                "fmu-build:   {:<8} {} bytes, {}{needs} ({})",
                b.platform.folder(),
                b.bytes,
                b.info.format,
                b.source.display()
            );
        }
    }
    let ssp = opts.out_dir.join("ClosedLoop.ssp");
    fmu_build::ssp::package_ssp(
        &opts.out_dir.join("SixDof.fmu"),
        &opts.out_dir.join("GncController.fmu"),
        &ssp,
    )?;
    println!("{}", ssp.display());
    Ok(())
}
