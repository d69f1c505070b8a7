// Packaging of the workspace's FMUs (SixDof.fmu, GncController.fmu). Kept free of crate-local
// paths so the integration tests can `#[path]`-include it (they need only `anyhow`, `zip` and
// `sixdof`).

use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The FMU's platform folder for this build.
pub fn platform_folder() -> &'static str {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") | ("linux", "aarch64") => "linux64",
        ("linux", "x86") => "linux32",
        ("macos", _) => "darwin64",
        ("windows", "x86_64") => "win64",
        _ => "unknown",
    }
}

/// A folder whose regular files (those with extension `ext`, if given) go to
/// `resources/<into>/` (`into` empty: `resources/`).
pub struct ResourceDir {
    pub dir: PathBuf,
    pub into: &'static str,
    pub ext: Option<&'static str>,
}

/// What goes into an FMU.
pub struct PackageInputs {
    /// `modelIdentifier`: the library is `binaries/<platform>/<modelIdentifier>` plus the
    /// platform's library suffix (`.so`, `.dylib`, `.dll`), as FMI 2.0 names them.
    pub model_identifier: &'static str,
    /// The cdylib (`libsixdof.so`, `libgnc_controller_fmu.so`).
    pub shared_library: PathBuf,
    pub resources: Vec<ResourceDir>,
    /// The `modelDescription.xml` text.
    pub model_description: String,
}

impl PackageInputs {
    /// SixDof.fmu: `data/` into `resources/`, the case files `cases/*.toml` into
    /// `resources/cases/`.
    pub fn sixdof(shared_library: PathBuf, root: &Path) -> Self {
        Self {
            model_identifier: sixdof::fmi2::variables::MODEL_IDENTIFIER,
            shared_library,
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

/// File name of a workspace cdylib (`libsixdof.so` for crate `sixdof`).
pub fn cdylib_name(crate_name: &str) -> String {
    format!(
        "{}{}{}",
        std::env::consts::DLL_PREFIX,
        crate_name.replace('-', "_"),
        std::env::consts::DLL_SUFFIX
    )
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
    let lib = std::fs::read(&inputs.shared_library)
        .with_context(|| format!("cannot read {}", inputs.shared_library.display()))?;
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
        add(
            &format!(
                "binaries/{}/{}{}",
                platform_folder(),
                inputs.model_identifier,
                std::env::consts::DLL_SUFFIX
            ),
            &lib,
        )?;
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
