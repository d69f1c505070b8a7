// Building the FMUs' shared libraries. On x86-64 Linux the libraries are linked against the
// glibc 2.17 baseline with cargo-zigbuild (zig as the linker, its glibc 2.17 stubs), so they
// load on RHEL/CentOS 7 and everything newer; elsewhere, or with an explicit host build, plain
// cargo. Either way with the `fmu-release` profile (release code, stripped). Kept free of
// crate-local paths so the integration tests can `#[path]`-include it.

use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The profile of the FMUs' libraries (workspace Cargo.toml: release, `strip = "symbols"`).
pub const PROFILE: &str = "fmu-release";

/// The Rust target and cargo-zigbuild's glibc suffix of the linux64 build.
pub const LINUX_TARGET: &str = "x86_64-unknown-linux-gnu";
pub const GLIBC_SUFFIX: &str = "2.17";

/// How to install the baseline toolchain (the versions .ci/run installs).
pub const INSTALL_HINT: &str =
    "pip install cargo-zigbuild==0.24.1 ziglang==0.17.1   (or: cargo install cargo-zigbuild; pip install ziglang)";

/// The workspace packages whose cdylibs go into the FMUs.
pub const PACKAGES: [&str; 2] = ["sixdof", "gnc-controller-fmu"];

/// How the libraries were built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Toolchain {
    /// cargo-zigbuild against glibc 2.17 (x86-64 Linux).
    Glibc217,
    /// Plain cargo for this machine (its own libc; on Linux the FMU then needs this
    /// machine's glibc or newer).
    Host,
}

/// The built cdylibs.
#[derive(Debug, Clone)]
pub struct Built {
    pub toolchain: Toolchain,
    /// `<target>/<dir>/`: where cargo put the libraries.
    pub dir: PathBuf,
}

impl Built {
    /// The cdylib of workspace package `crate_name` (`libsixdof.so` for `sixdof`).
    pub fn cdylib(&self, crate_name: &str) -> PathBuf {
        self.dir.join(format!(
            "{}{}{}",
            std::env::consts::DLL_PREFIX,
            crate_name.replace('-', "_"),
            std::env::consts::DLL_SUFFIX
        ))
    }
}

fn runs(cmd: &mut Command) -> Option<String> {
    let out = cmd.output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The zig that cargo-zigbuild will use, in its own order of lookup: `$CARGO_ZIGBUILD_ZIG_PATH`,
/// `zig` on the PATH, the `ziglang` Python package. The command (program and leading
/// arguments, e.g. `["python3", "-m", "ziglang"]`) and its version.
pub fn zig_command() -> Option<(Vec<String>, String)> {
    let mut candidates: Vec<Vec<String>> = Vec::new();
    if let Some(p) = std::env::var_os("CARGO_ZIGBUILD_ZIG_PATH") {
        candidates.push(vec![p.to_string_lossy().into_owned()]);
    } else {
        candidates.push(vec!["zig".into()]);
        for py in ["python3", "python"] {
            candidates.push(vec![py.into(), "-m".into(), "ziglang".into()]);
        }
    }
    candidates.into_iter().find_map(|c| {
        let v = runs(Command::new(&c[0]).args(&c[1..]).arg("version"))?;
        Some((c, v))
    })
}

/// `Some("zig 0.17.1 (python3 -m ziglang)")`: the zig of [`zig_command`].
pub fn find_zig() -> Option<String> {
    zig_command().map(|(c, v)| format!("zig {v} ({})", c.join(" ")))
}

/// The cargo-zigbuild executable and its version: on the PATH, else where `cargo install`
/// and `pip install` put it (`~/.cargo/bin`, the Python scripts directory, which a
/// `python3 -m pip install` does not always put on the PATH).
pub fn find_cargo_zigbuild() -> Option<(PathBuf, String)> {
    let mut candidates = vec![PathBuf::from("cargo-zigbuild")];
    if let Some(home) = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| Path::new(&h).join(".cargo")))
    {
        candidates.push(home.join("bin").join("cargo-zigbuild"));
    }
    for py in ["python3", "python"] {
        let scripts = runs(Command::new(py).args([
            "-c",
            "import sysconfig; print(sysconfig.get_path('scripts'))",
        ]));
        if let Some(dir) = scripts {
            candidates.push(Path::new(&dir).join("cargo-zigbuild"));
        }
    }
    candidates.into_iter().find_map(|c| {
        let v = runs(Command::new(&c).arg("--version"))?;
        Some((c, v))
    })
}

/// `Ok((cargo-zigbuild, "cargo-zigbuild 0.24.1, zig 0.17.1 (...)"))` when the glibc 2.17
/// toolchain is there, else what is missing.
pub fn find_glibc_toolchain() -> std::result::Result<(PathBuf, String), String> {
    let czb = find_cargo_zigbuild();
    let zig = find_zig();
    match (czb, zig) {
        (Some((path, c)), Some(z)) => Ok((path, format!("{c}, {z}"))),
        (None, Some(_)) => Err("cargo-zigbuild is not installed".into()),
        (Some(_), None) => Err(
            "zig is not installed (neither zig on the PATH nor the ziglang Python package)".into(),
        ),
        (None, None) => Err("cargo-zigbuild and zig are not installed".into()),
    }
}

/// Builds the [`PACKAGES`]' cdylibs with the `fmu-release` profile: on x86-64 Linux against
/// glibc 2.17 with cargo-zigbuild, unless `host_build` (plain cargo, this machine's glibc);
/// on other systems with plain cargo. A missing cargo-zigbuild or zig is an error saying how
/// to install them (or to ask for the host build). `log` receives one-line notes.
pub fn build_cdylibs(
    root: &Path,
    target_dir: &Path,
    host_build: bool,
    log: &mut dyn FnMut(&str),
) -> Result<Built> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let linux_x86_64 = std::env::consts::OS == "linux" && std::env::consts::ARCH == "x86_64";
    let (mut cmd, toolchain, dir) = if linux_x86_64 && !host_build {
        let czb = match find_glibc_toolchain() {
            Ok((czb, found)) => {
                log(&format!(
                    "building the linux64 libraries against glibc {GLIBC_SUFFIX} ({found})"
                ));
                czb
            }
            Err(why) => bail!(
                "the linux64 FMU binaries are built against glibc {GLIBC_SUFFIX} with cargo-zigbuild, but {why}.\n\
                 Install them with:\n    {INSTALL_HINT}\n\
                 or rerun with --host-build to package libraries linked against this machine's glibc \
                 (they will not load on older Linux systems)."
            ),
        };
        // cargo-zigbuild runs the cargo of $CARGO, so the same toolchain as this build.
        let mut cmd = Command::new(czb);
        cmd.env("CARGO", &cargo)
            .args(["zigbuild", "--target"])
            .arg(format!("{LINUX_TARGET}.{GLIBC_SUFFIX}"));
        (
            cmd,
            Toolchain::Glibc217,
            target_dir.join(LINUX_TARGET).join(PROFILE),
        )
    } else {
        if linux_x86_64 {
            log(&format!(
                "warning: --host-build: the linux64 libraries are linked against this machine's glibc, \
                 not the glibc {GLIBC_SUFFIX} baseline; the FMU will not load on systems with an older glibc"
            ));
        }
        let mut cmd = Command::new(&cargo);
        cmd.arg("build");
        (cmd, Toolchain::Host, target_dir.join(PROFILE))
    };
    cmd.current_dir(root);
    cmd.args(["--profile", PROFILE, "--lib", "--target-dir"])
        .arg(target_dir);
    for p in PACKAGES {
        cmd.args(["-p", p]);
    }
    let shown = format!(
        "{} {}",
        Path::new(cmd.get_program()).display(),
        cmd.get_args()
            .map(|a| a.to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join(" ")
    );
    let status = cmd
        .status()
        .with_context(|| format!("cannot run {shown}"))?;
    if !status.success() {
        bail!("{shown} failed ({status})");
    }
    Ok(Built { toolchain, dir })
}
