// Building both FMUs: the libraries of this machine's platform (toolchain.rs), any binaries
// built elsewhere for other FMI platforms, every binary checked (binary.rs), then packaged
// (package.rs) as `<target>/fmu/<modelIdentifier>.fmu`. Kept free of crate-local paths so the
// integration tests can `#[path]`-include it with the rest of the crate.

use super::binary::{check_binary, promised_functions, BinaryInfo, Platform, ALLOWED_LIBRARIES};
use super::package::{package, PackageInputs};
use super::toolchain::{build_cdylibs, PROFILE};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// What to build.
#[derive(Debug, Clone)]
pub struct Options {
    /// The workspace root.
    pub root: PathBuf,
    /// Cargo's target directory.
    pub target_dir: PathBuf,
    /// Where the FMUs go (`<target_dir>/fmu/` for fmu-build).
    pub out_dir: PathBuf,
    /// Link the linux64 libraries against this machine's glibc instead of the 2.17 baseline
    /// (a warning, and the baseline audit only warns).
    pub host_build: bool,
    /// Binaries built elsewhere: (modelIdentifier, platform, file). One for this machine's
    /// platform replaces the library built here.
    pub binaries: Vec<(String, Platform, PathBuf)>,
}

/// One binary of a packaged FMU.
#[derive(Debug, Clone)]
pub struct BinaryReport {
    pub platform: Platform,
    pub source: PathBuf,
    pub bytes: u64,
    pub info: BinaryInfo,
}

/// One packaged FMU.
#[derive(Debug, Clone)]
pub struct FmuReport {
    pub model_identifier: &'static str,
    pub path: PathBuf,
    pub bytes: u64,
    pub binaries: Vec<BinaryReport>,
}

/// The dynamics FMU and the example controller FMU: (package whose cdylib it is, inputs
/// without binaries).
fn models(root: &Path) -> Vec<(&'static str, PackageInputs)> {
    vec![
        ("sixdof", PackageInputs::sixdof(Vec::new(), root)),
        (
            "gnc-controller-fmu",
            PackageInputs {
                model_identifier: gnc_controller::MODEL_IDENTIFIER,
                binaries: Vec::new(),
                resources: Vec::new(),
                model_description: gnc_controller::model_description_xml(),
            },
        ),
    ]
}

/// The model identifiers `--binary` options may name.
pub fn model_identifiers() -> [&'static str; 2] {
    [
        sixdof::fmi2::variables::MODEL_IDENTIFIER,
        gnc_controller::MODEL_IDENTIFIER,
    ]
}

/// Builds this machine's libraries, checks every binary and writes both FMUs. Errors name the
/// FMU, the platform and the file. `log` receives one-line notes and warnings.
pub fn build_fmus(opts: &Options, log: &mut dyn FnMut(&str)) -> Result<Vec<FmuReport>> {
    let ids = model_identifiers();
    for (id, platform, path) in &opts.binaries {
        if !ids.contains(&id.as_str()) {
            bail!(
                "no FMU '{id}' for the {platform} binary {} (FMUs: {ids:?})",
                path.display()
            );
        }
        if !path.is_file() {
            bail!(
                "the {id} {platform} binary {} does not exist",
                path.display()
            );
        }
    }
    let built = build_cdylibs(&opts.root, &opts.target_dir, opts.host_build, log)?;
    let host = Platform::host();
    let mut reports = Vec::new();
    for (package_name, mut inputs) in models(&opts.root) {
        let id = inputs.model_identifier;
        let promised = promised_functions(&inputs.model_description)
            .with_context(|| format!("{id}'s model description"))?;
        if promised.model_identifier != id {
            bail!(
                "{id}'s model description names modelIdentifier '{}'",
                promised.model_identifier
            );
        }
        let explicit: Vec<(Platform, PathBuf)> = opts
            .binaries
            .iter()
            .filter(|(m, _, _)| m == id)
            .map(|(_, p, f)| (*p, f.clone()))
            .collect();
        if let Some(h) = host {
            if explicit.iter().any(|(p, _)| *p == h) {
                log(&format!(
                    "{id}: the {h} binary given replaces the one built here"
                ));
            } else {
                inputs.binaries.push((h, built.cdylib(package_name)));
            }
        }
        inputs.binaries.extend(explicit.iter().cloned());
        let mut binaries = Vec::new();
        for (platform, path) in &inputs.binaries {
            let what = format!("{id} {platform} binary {}", path.display());
            let bytes = std::fs::read(path).with_context(|| format!("cannot read the {what}"))?;
            let info = check_binary(&bytes, *platform, &promised)
                .with_context(|| format!("the {what}"))?;
            let local = Some(*platform) == host && !explicit.iter().any(|(p, _)| p == platform);
            if let Some(needs) = &info.link_needs {
                let violations = needs.violations();
                if !violations.is_empty() {
                    let text = format!(
                        "the {what} does not meet the linux64 baseline (symbol versions up to GLIBC_2.17 and GCC_4.8.0; libraries {}): {}",
                        ALLOWED_LIBRARIES.join(", "),
                        violations.join("; ")
                    );
                    if !opts.host_build {
                        bail!("{text}");
                    }
                    log(&format!("warning: {text}"));
                }
            }
            if info.has_symtab_or_debug {
                // The fmu-release profile strips; a symbol table here means it did not.
                if local {
                    bail!("the {what} still has a symbol table or debug information (the {PROFILE} profile should strip it)");
                }
                log(&format!(
                    "warning: the {what} has a symbol table or debug information (not stripped)"
                ));
            }
            binaries.push(BinaryReport {
                platform: *platform,
                source: path.clone(),
                bytes: bytes.len() as u64,
                info,
            });
        }
        let out = opts.out_dir.join(format!("{id}.fmu"));
        package(&inputs, &out).with_context(|| format!("packaging {}", out.display()))?;
        let size = std::fs::metadata(&out)?.len();
        reports.push(FmuReport {
            model_identifier: id,
            path: out,
            bytes: size,
            binaries,
        });
    }
    Ok(reports)
}
