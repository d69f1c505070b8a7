// Packaging of the workspace's FMUs (SixDof.fmu, GncController.fmu). Kept free of crate-local
// paths so the integration tests can `#[path]`-include it with the rest of the crate.

use super::binary::Platform;
use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// A folder whose regular files (those with extension `ext`, if given) go to
/// `resources/<into>/` (`into` empty: `resources/`).
pub struct ResourceDir {
    pub dir: PathBuf,
    pub into: &'static str,
    pub ext: Option<&'static str>,
}

/// What goes into an FMU.
pub struct PackageInputs {
    /// `modelIdentifier`: each library is `binaries/<platform>/<modelIdentifier>` plus the
    /// platform's library suffix (`.so`, `.dylib`, `.dll`), as FMI 2.0 names them.
    pub model_identifier: &'static str,
    /// The shared libraries, one per platform (`libsixdof.so` for linux64, ...).
    pub binaries: Vec<(Platform, PathBuf)>,
    pub resources: Vec<ResourceDir>,
    /// The `modelDescription.xml` text.
    pub model_description: String,
}

impl PackageInputs {
    /// SixDof.fmu: `data/` into `resources/`, the case files `cases/*.toml` into
    /// `resources/cases/`.
    pub fn sixdof(binaries: Vec<(Platform, PathBuf)>, root: &Path) -> Self {
        Self {
            model_identifier: sixdof::fmi2::variables::MODEL_IDENTIFIER,
            binaries,
            resources: vec![
                ResourceDir {
                    dir: root.join("data"),
                    into: "",
                    ext: None,
                },
                ResourceDir {
                    dir: root.join("cases"),
                    into: "cases",
                    ext: Some("toml"),
                },
            ],
            model_description: sixdof::fmi2::variables::model_description_xml(),
        }
    }
}

fn sorted_files(dir: &Path, ext: Option<&str>) -> Result<Vec<PathBuf>> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))? {
        let p = e?.path();
        if p.is_file() && ext.is_none_or(|x| p.extension().is_some_and(|e| e == x)) {
            v.push(p);
        }
    }
    v.sort();
    Ok(v)
}

/// Writes the FMU to `out` (atomically: a temporary file renamed into place, so a concurrent
/// reader never sees half an archive). Entries have a fixed timestamp, so the archive depends
/// only on its contents.
pub fn package(inputs: &PackageInputs, out: &Path) -> Result<()> {
    if inputs.binaries.is_empty() {
        bail!("no binary for {}", inputs.model_identifier);
    }
    let mut libs = Vec::new();
    for (platform, path) in &inputs.binaries {
        if libs.iter().any(|(p, _)| p == platform) {
            bail!("two {platform} binaries for {}", inputs.model_identifier);
        }
        let bytes =
            std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
        libs.push((*platform, bytes));
    }
    libs.sort_by_key(|(p, _)| *p);
    if !inputs.model_description.contains("fmiModelDescription") {
        bail!("the model description text is not an FMI model description");
    }
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let tmp = out.with_extension(format!("fmu.tmp{}", std::process::id()));
    {
        let file = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        let mut zip = zip::ZipWriter::new(std::io::BufWriter::new(file));
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .last_modified_time(zip::DateTime::default())
            .unix_permissions(0o644);
        let mut add = |name: &str, bytes: &[u8]| -> Result<()> {
            zip.start_file(name, opts)?;
            zip.write_all(bytes)?;
            Ok(())
        };
        add("modelDescription.xml", inputs.model_description.as_bytes())?;
        for (platform, lib) in &libs {
            add(
                &format!(
                    "binaries/{}/{}{}",
                    platform.folder(),
                    inputs.model_identifier,
                    platform.suffix()
                ),
                lib,
            )?;
        }
        for r in &inputs.resources {
            for p in sorted_files(&r.dir, r.ext)? {
                let name = p.file_name().unwrap().to_string_lossy().into_owned();
                let entry = if r.into.is_empty() {
                    format!("resources/{name}")
                } else {
                    format!("resources/{}/{name}", r.into)
                };
                add(&entry, &std::fs::read(&p)?)?;
            }
        }
        zip.finish()?.flush()?;
    }
    std::fs::rename(&tmp, out)
        .with_context(|| format!("cannot move {} to {}", tmp.display(), out.display()))?;
    Ok(())
}
