// What a binary in an FMU's `binaries/<platform>/` folder must be: the file format of that FMI
// platform, the FMI 2.0 functions the model description promises, and for linux64 the glibc
// 2.17 baseline (the manylinux2014 policy's libraries and symbol versions). Kept free of
// crate-local paths so the integration tests can `#[path]`-include it with the rest of the
// crate (they need `anyhow`, `object` and `quick-xml`).

use anyhow::{anyhow, bail, Context, Result};
use object::read::elf::{ElfFile64, FileHeader as _, SectionHeader as _};
use object::{Architecture, Endianness, FileKind, Object, ObjectKind};
use std::collections::BTreeSet;
use std::fmt;

/// An FMI 2.0 platform folder (`binaries/<folder>/`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
}

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    /// The folder name FMI 2.0 gives the platform.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    /// The shared-library suffix of the platform (`binaries/<folder>/<modelIdentifier><suffix>`).
    pub fn suffix(self) -> &'static str {
        match self {
            Platform::Linux64 => ".so",
            Platform::Win64 => ".dll",
            Platform::Darwin64 => ".dylib",
        }
    }

    /// What the platform's binaries are, for messages.
    fn expected_format(self) -> &'static str {
        match self {
            Platform::Linux64 => "an ELF 64-bit x86-64 shared object (.so)",
            Platform::Win64 => "a PE32+ x86-64 DLL (.dll)",
            Platform::Darwin64 => {
                "a Mach-O 64-bit dynamic library (.dylib; x86-64, arm64 or universal)"
            }
        }
    }

    /// The platform this program runs on, if FMI 2.0 has a folder for it.
    pub fn host() -> Option<Platform> {
        match (std::env::consts::OS, std::env::consts::ARCH) {
            ("linux", "x86_64") => Some(Platform::Linux64),
            ("windows", "x86_64") => Some(Platform::Win64),
            ("macos", "x86_64" | "aarch64") => Some(Platform::Darwin64),
            _ => None,
        }
    }
}

impl std::str::FromStr for Platform {
    type Err = anyhow::Error;
    fn from_str(s: &str) -> Result<Self> {
        Platform::ALL
            .into_iter()
            .find(|p| p.folder() == s)
            .ok_or_else(|| anyhow!("unknown FMI platform '{s}' (linux64, win64 or darwin64)"))
    }
}

impl fmt::Display for Platform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.folder())
    }
}

// The FMI 2.0 C functions (fmi2Functions.h), by interface and capability flag.
const COMMON: [&str; 18] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
];
const GET_SET_STATE: [&str; 3] = ["fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate"];
const SERIALIZE_STATE: [&str; 3] = [
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
];
const DIRECTIONAL_DERIVATIVE: &str = "fmi2GetDirectionalDerivative";
const CO_SIMULATION: [&str; 7] = [
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
const MODEL_EXCHANGE: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// What a model description promises a binary exports.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Promised {
    /// The `modelIdentifier` of the `<CoSimulation>` / `<ModelExchange>` element(s).
    pub model_identifier: String,
    /// The FMI 2.0 functions: the common ones, those of each interface declared, and the
    /// optional ones whose capability flag is set (`canGetAndSetFMUstate`,
    /// `canSerializeFMUstate`, `providesDirectionalDerivative`, `canInterpolateInputs`,
    /// `maxOutputDerivativeOrder` > 0).
    pub functions: BTreeSet<&'static str>,
}

/// Reads what an FMI 2.0 model description promises (its interface elements and capability
/// flags).
pub fn promised_functions(model_description: &str) -> Result<Promised> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(model_description);
    let mut functions: BTreeSet<&'static str> = BTreeSet::new();
    let mut identifiers: Vec<String> = Vec::new();
    let mut fmi_version = None;
    loop {
        let ev = reader
            .read_event()
            .context("the model description is not well-formed XML")?;
        let e = match ev {
            Event::Start(e) | Event::Empty(e) => e,
            Event::Eof => break,
            _ => continue,
        };
        let name = e.name().as_ref().to_vec();
        let attr = |key: &str| -> Result<Option<String>> {
            for a in e.attributes() {
                let a = a.context("bad attribute in the model description")?;
                if a.key.as_ref() == key.as_bytes() {
                    return Ok(Some(String::from_utf8_lossy(&a.value).into_owned()));
                }
            }
            Ok(None)
        };
        match name.as_slice() {
            b"fmiModelDescription" => fmi_version = attr("fmiVersion")?,
            b"CoSimulation" | b"ModelExchange" => {
                let cs = name == b"CoSimulation";
                let element = if cs { "CoSimulation" } else { "ModelExchange" };
                let id = attr("modelIdentifier")?
                    .ok_or_else(|| anyhow!("<{element}> has no modelIdentifier"))?;
                let flag = |v: Option<String>| v.is_some_and(|v| v == "true" || v == "1");
                functions.extend(COMMON);
                if flag(attr("canGetAndSetFMUstate")?) {
                    functions.extend(GET_SET_STATE);
                }
                if flag(attr("canSerializeFMUstate")?) {
                    functions.extend(SERIALIZE_STATE);
                }
                if flag(attr("providesDirectionalDerivative")?) {
                    functions.insert(DIRECTIONAL_DERIVATIVE);
                }
                if cs {
                    functions.extend(CO_SIMULATION);
                    if flag(attr("canInterpolateInputs")?) {
                        functions.insert("fmi2SetRealInputDerivatives");
                    }
                    let order: u32 = match attr("maxOutputDerivativeOrder")? {
                        None => 0,
                        Some(v) => v.parse().with_context(|| {
                            format!(
                                "<CoSimulation maxOutputDerivativeOrder=\"{v}\"> is not a count"
                            )
                        })?,
                    };
                    if order > 0 {
                        functions.insert("fmi2GetRealOutputDerivatives");
                    }
                } else {
                    functions.extend(MODEL_EXCHANGE);
                }
                identifiers.push(id);
            }
            _ => {}
        }
    }
    match fmi_version.as_deref() {
        Some("2.0") => {}
        Some(v) => bail!("the model description is FMI {v}, not FMI 2.0"),
        None => bail!("the model description has no <fmiModelDescription fmiVersion=...>"),
    }
    identifiers.dedup();
    match identifiers.as_slice() {
        [] => bail!("the model description declares neither <CoSimulation> nor <ModelExchange>"),
        [id] => Ok(Promised {
            model_identifier: id.clone(),
            functions,
        }),
        // FMI 2.0 allows two identifiers (two libraries); our FMUs have one.
        _ => bail!(
            "the model description's interfaces have different modelIdentifiers {identifiers:?}"
        ),
    }
}

/// The dynamic-linking needs of an ELF shared object (`readelf -d` / `readelf -V`).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct LinkNeeds {
    /// `DT_NEEDED` entries, in file order.
    pub needed: Vec<String>,
    /// Symbol versions required (`.gnu.version_r`): (library file, version name), in file order.
    pub versions: Vec<(String, String)>,
}

/// glibc 2.17 (RHEL/CentOS 7, manylinux2014): the oldest glibc the linux64 binaries load on.
pub const GLIBC_BASELINE: [u32; 2] = [2, 17];

/// The libraries a manylinux2014 binary may need beyond itself (the policy's list, less the
/// X11/GL ones no FMU needs).
pub const ALLOWED_LIBRARIES: [&str; 6] = [
    "libc.so.6",
    "libm.so.6",
    "libdl.so.2",
    "libpthread.so.0",
    "libgcc_s.so.1",
    "ld-linux-x86-64.so.2",
];

/// libgcc_s of GCC 4.8 (the compiler of the glibc 2.17 systems) defines versions up to
/// GCC_4.8.0.
const GCC_BASELINE: [u32; 3] = [4, 8, 0];

fn numeric_version(s: &str) -> Option<Vec<u32>> {
    s.split('.').map(|p| p.parse().ok()).collect()
}

fn at_most(v: &[u32], limit: &[u32]) -> bool {
    // Compared as version numbers: 2.2.5 < 2.17; missing parts are 0.
    let n = v.len().max(limit.len());
    let get = |x: &[u32], i: usize| x.get(i).copied().unwrap_or(0);
    for i in 0..n {
        match get(v, i).cmp(&get(limit, i)) {
            std::cmp::Ordering::Less => return true,
            std::cmp::Ordering::Greater => return false,
            std::cmp::Ordering::Equal => {}
        }
    }
    true
}

impl LinkNeeds {
    /// Every way the binary breaks the baseline: a library outside [`ALLOWED_LIBRARIES`], a
    /// GLIBC_ version above 2.17 (or not numbered, like GLIBC_PRIVATE), a GCC_ version above
    /// 4.8.0, any other version namespace.
    pub fn violations(&self) -> Vec<String> {
        let mut v = Vec::new();
        for lib in &self.needed {
            if !ALLOWED_LIBRARIES.contains(&lib.as_str()) {
                v.push(format!("needs {lib} (not a baseline library)"));
            }
        }
        for (file, version) in &self.versions {
            let ok = if let Some(n) = version.strip_prefix("GLIBC_") {
                numeric_version(n).is_some_and(|n| at_most(&n, &GLIBC_BASELINE))
            } else if let Some(n) = version.strip_prefix("GCC_") {
                numeric_version(n).is_some_and(|n| at_most(&n, &GCC_BASELINE))
            } else {
                false
            };
            if !ok {
                v.push(format!("needs {version} from {file}"));
            }
        }
        v
    }

    /// The newest GLIBC_ version required (by version number), if any.
    pub fn newest_glibc(&self) -> Option<String> {
        self.versions
            .iter()
            .filter_map(|(_, v)| {
                let n = numeric_version(v.strip_prefix("GLIBC_")?)?;
                Some((n, v.clone()))
            })
            .max()
            .map(|(_, v)| v)
    }
}

/// Reads `DT_NEEDED` and the required symbol versions of a 64-bit ELF file.
pub fn elf_link_needs(bytes: &[u8]) -> Result<LinkNeeds> {
    let elf = ElfFile64::<Endianness>::parse(bytes).context("not a readable 64-bit ELF file")?;
    let endian = elf.endian();
    let mut needs = LinkNeeds::default();
    let dynamic = elf
        .elf_dynamic_table()
        .context("unreadable ELF dynamic section")?;
    for d in dynamic.iter() {
        if d.tag == object::elf::DT_NEEDED {
            let name = d
                .string(dynamic.strings())
                .context("bad DT_NEEDED string")?;
            needs
                .needed
                .push(String::from_utf8_lossy(name).into_owned());
        }
    }
    let sections = elf.elf_section_table();
    if let Some((mut verneed, link)) = sections
        .gnu_verneed(endian, bytes)
        .context("unreadable ELF .gnu.version_r")?
    {
        let strings = sections
            .strings(endian, bytes, link)
            .context("unreadable string table of .gnu.version_r")?;
        while let Some((need, mut aux)) = verneed.next().context("bad ELF verneed entry")? {
            let file = String::from_utf8_lossy(need.file(endian, strings)?).into_owned();
            while let Some(a) = aux.next().context("bad ELF vernaux entry")? {
                let v = String::from_utf8_lossy(a.name(endian, strings)?).into_owned();
                needs.versions.push((file.clone(), v));
            }
        }
    }
    Ok(needs)
}

/// What [`check_binary`] found.
#[derive(Debug, Clone)]
pub struct BinaryInfo {
    /// E.g. "ELF 64-bit x86-64 shared object", "PE32+ x86-64 DLL", "Mach-O universal (x86-64, arm64) dylib".
    pub format: String,
    /// linux64 only: what the dynamic linker must provide.
    pub link_needs: Option<LinkNeeds>,
    /// linux64 only: whether a symbol table (`.symtab`) or debug information is left.
    pub has_symtab_or_debug: bool,
}

fn arch_name(a: Architecture) -> String {
    match a {
        Architecture::X86_64 => "x86-64".into(),
        Architecture::Aarch64 => "arm64".into(),
        Architecture::I386 => "i386".into(),
        other => format!("{other:?}"),
    }
}

fn kind_name(k: FileKind) -> &'static str {
    match k {
        FileKind::Elf32 => "an ELF 32-bit file",
        FileKind::Elf64 => "an ELF 64-bit file",
        FileKind::Pe32 => "a PE32 (32-bit Windows) file",
        FileKind::Pe64 => "a PE32+ (64-bit Windows) file",
        FileKind::MachO32 => "a Mach-O 32-bit file",
        FileKind::MachO64 => "a Mach-O 64-bit file",
        FileKind::MachOFat32 | FileKind::MachOFat64 => "a Mach-O universal file",
        FileKind::Coff | FileKind::CoffBig | FileKind::CoffImport => {
            "a COFF object or import library (not a DLL)"
        }
        _ => "an object file of another format",
    }
}

/// Exported names (Mach-O's leading underscore removed) of a parsed file.
fn exported_names(file: &object::File, strip_underscore: bool) -> Result<BTreeSet<String>> {
    let mut names = BTreeSet::new();
    for e in file.exports().context("unreadable export table")? {
        let e = e.context("bad export entry")?;
        if let Some(n) = e.name().name() {
            let n = String::from_utf8_lossy(n);
            let n = if strip_underscore {
                n.strip_prefix('_').unwrap_or(&n).to_string()
            } else {
                n.into_owned()
            };
            names.insert(n);
        }
    }
    Ok(names)
}

fn missing(exports: &BTreeSet<String>, promised: &Promised) -> Vec<&'static str> {
    promised
        .functions
        .iter()
        .copied()
        .filter(|f| !exports.contains(*f))
        .collect()
}

/// Checks that `bytes` is a shared library of `platform` that exports every function
/// `promised`. The error names what is wrong (the format found, the functions missing).
pub fn check_binary(bytes: &[u8], platform: Platform, promised: &Promised) -> Result<BinaryInfo> {
    let kind = FileKind::parse(bytes).map_err(|e| {
        anyhow!(
            "not an object file ({e}): expected {}",
            platform.expected_format()
        )
    })?;
    let wrong = || {
        anyhow!(
            "{} is {}, not {}",
            platform,
            kind_name(kind),
            platform.expected_format()
        )
    };
    let check_exports = |file: &object::File, what: &str| -> Result<()> {
        let exports = exported_names(file, platform == Platform::Darwin64)?;
        let m = missing(&exports, promised);
        if !m.is_empty() {
            bail!(
                "the {what} does not export {} of the FMI 2.0 functions the model description promises: {}",
                m.len(),
                m.join(", ")
            );
        }
        Ok(())
    };
    // `label`: "ELF shared object", ...; `article`: "an"/"a" before it.
    let single = |file: &object::File,
                  want: &[Architecture],
                  article: &str,
                  label: &str|
     -> Result<String> {
        if file.kind() != ObjectKind::Dynamic {
            bail!(
                "{platform} is {} of kind {:?}, not a shared library: expected {}",
                kind_name(kind),
                file.kind(),
                platform.expected_format()
            );
        }
        let arch = file.architecture();
        if !want.contains(&arch) {
            bail!(
                "{platform} is {article} {label} for {}, not {}",
                arch_name(arch),
                platform.expected_format()
            );
        }
        check_exports(file, &format!("{} {label}", arch_name(arch)))?;
        Ok(arch_name(arch))
    };
    match (platform, kind) {
        (Platform::Linux64, FileKind::Elf64) => {
            let file = object::File::parse(bytes).context("unreadable ELF file")?;
            let arch = single(&file, &[Architecture::X86_64], "an", "ELF shared object")?;
            let elf = ElfFile64::<Endianness>::parse(bytes)?;
            let endian = elf.endian();
            let header = elf.elf_header();
            if header.e_ident().os_abi != object::elf::ELFOSABI_NONE
                && header.e_ident().os_abi != object::elf::ELFOSABI_GNU
            {
                bail!(
                    "linux64 ELF file has OS ABI {} (not System V / GNU)",
                    header.e_ident().os_abi
                );
            }
            let mut has = false;
            for s in elf.elf_section_table().iter() {
                let name = elf
                    .elf_section_table()
                    .section_name(endian, s)
                    .unwrap_or(b"");
                if s.sh_type(endian) == object::elf::SHT_SYMTAB || name.starts_with(b".debug_") {
                    has = true;
                }
            }
            Ok(BinaryInfo {
                format: format!("ELF 64-bit {arch} shared object"),
                link_needs: Some(elf_link_needs(bytes)?),
                has_symtab_or_debug: has,
            })
        }
        (Platform::Win64, FileKind::Pe64) => {
            let file = object::File::parse(bytes).context("unreadable PE file")?;
            let arch = single(&file, &[Architecture::X86_64], "a", "PE32+ DLL")?;
            Ok(BinaryInfo {
                format: format!("PE32+ {arch} DLL"),
                link_needs: None,
                has_symtab_or_debug: false,
            })
        }
        (Platform::Darwin64, FileKind::MachO64) => {
            let file = object::File::parse(bytes).context("unreadable Mach-O file")?;
            let arch = single(
                &file,
                &[Architecture::X86_64, Architecture::Aarch64],
                "a",
                "Mach-O dylib",
            )?;
            Ok(BinaryInfo {
                format: format!("Mach-O 64-bit {arch} dylib"),
                link_needs: None,
                has_symtab_or_debug: false,
            })
        }
        (Platform::Darwin64, FileKind::MachOFat32 | FileKind::MachOFat64) => {
            // A universal binary: every slice must be a 64-bit dylib exporting the functions
            // (the loader picks the slice of the machine).
            let slices: Vec<(Architecture, &[u8])> = if kind == FileKind::MachOFat32 {
                let fat = object::read::macho::MachOFatFile32::parse(bytes)
                    .context("unreadable Mach-O universal header")?;
                fat.arches()
                    .iter()
                    .map(|a| {
                        use object::read::macho::FatArch;
                        Ok((a.architecture(), a.data(bytes)?))
                    })
                    .collect::<Result<_>>()?
            } else {
                let fat = object::read::macho::MachOFatFile64::parse(bytes)
                    .context("unreadable Mach-O universal header")?;
                fat.arches()
                    .iter()
                    .map(|a| {
                        use object::read::macho::FatArch;
                        Ok((a.architecture(), a.data(bytes)?))
                    })
                    .collect::<Result<_>>()?
            };
            if slices.is_empty() {
                bail!("darwin64 universal file has no slices");
            }
            let mut archs = Vec::new();
            for (k, (declared, data)) in slices.into_iter().enumerate() {
                let n = k + 1;
                if FileKind::parse(data).ok() != Some(FileKind::MachO64) {
                    bail!(
                        "darwin64 universal file: slice {n} ({}) is not a Mach-O 64-bit file",
                        arch_name(declared)
                    );
                }
                let file = object::File::parse(data).with_context(|| {
                    format!(
                        "unreadable {} slice of the universal file",
                        arch_name(declared)
                    )
                })?;
                if file.architecture() != declared {
                    bail!(
                        "darwin64 universal file: slice {n} is declared {} but holds {}",
                        arch_name(declared),
                        arch_name(file.architecture())
                    );
                }
                archs.push(single(
                    &file,
                    &[Architecture::X86_64, Architecture::Aarch64],
                    "a",
                    "Mach-O dylib slice",
                )?);
            }
            Ok(BinaryInfo {
                format: format!("Mach-O universal ({}) dylib", archs.join(", ")),
                link_needs: None,
                has_symtab_or_debug: false,
            })
        }
        _ => Err(wrong()),
    }
}
