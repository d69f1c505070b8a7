//! The portable FMU (issue 21): the packaged linux64 binaries need nothing newer than glibc 2.17
//! and nothing outside the manylinux2014 libraries (read by fmu-build's reader and, as the
//! independent reference, by binutils' `readelf`), carry no symbol table or debug
//! information; the audit fails on binaries that break the baseline; fmu-build's format and
//! export checks accept real PE, Mach-O (thin and universal) and ELF shared libraries and
//! reject every mismatch (the libraries are synthetic: C stubs linked by zig, the linker the
//! linux64 build already needs); and a multi-platform FMU carries each binary at its
//! platform's path. That the results through this FMU equal the library's bit for bit is
//! tests/fmu_run.rs and fmu_state.rs, which run the same packaged FMU.

mod fmu_common;

use fmu_common::fmu_build::binary::{
    check_binary, elf_link_needs, promised_functions, LinkNeeds, Platform, Promised,
};
use fmu_common::fmu_build::{assemble, toolchain};
use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

fn zip_entry(fmu: &Path, name: &str) -> Vec<u8> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut e = zip
        .by_name(name)
        .unwrap_or_else(|_| panic!("{name} missing in {}", fmu.display()));
    let mut v = Vec::new();
    e.read_to_end(&mut v).unwrap();
    v
}

/// Each packaged FMU's linux64 binary: (modelIdentifier, bytes).
fn packaged_linux64() -> Vec<(&'static str, Vec<u8>)> {
    fmu_common::packaged()
        .iter()
        .map(|r| {
            let name = format!("binaries/linux64/{}.so", r.model_identifier);
            (r.model_identifier, zip_entry(&r.path, &name))
        })
        .collect()
}

/// A fresh directory of this test process for test `test` (removed by the test when it passes).
fn tmpdir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sixdof-portable-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn readelf(args: &[&str], file: &Path) -> String {
    let out = Command::new("readelf")
        .args(args)
        .arg(file)
        .output()
        .expect("readelf (binutils) is needed as the independent ELF reader");
    assert!(out.status.success(), "readelf {args:?}: {out:?}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// `readelf -d` NEEDED entries and `readelf -V` version needs of `file`.
fn readelf_link_needs(file: &Path) -> LinkNeeds {
    let mut needs = LinkNeeds::default();
    for l in readelf(&["-d", "-W"], file).lines() {
        if l.contains("(NEEDED)") {
            let lib = l.split('[').nth(1).and_then(|x| x.split(']').next());
            needs.needed.push(lib.expect("NEEDED [name]").to_string());
        }
    }
    // Version needs section: "  000000: Version: 1  File: libm.so.6  Cnt: 1" followed by
    // "  0x0010:   Name: GLIBC_2.2.5  Flags: none  Version: 3" lines.
    let text = readelf(&["-V", "-W"], file);
    let mut in_needs = false;
    let mut file_name = String::new();
    for l in text.lines() {
        if l.starts_with("Version needs section") {
            in_needs = true;
            continue;
        }
        if in_needs && !l.starts_with(' ') && !l.trim().is_empty() {
            in_needs = false;
        }
        if !in_needs {
            continue;
        }
        let field = |key: &str| {
            l.split(key)
                .nth(1)
                .map(|r| r.split_whitespace().next().unwrap_or("").to_string())
        };
        if let Some(f) = field("File: ") {
            file_name = f;
        } else if let Some(v) = field("Name: ") {
            needs.versions.push((file_name.clone(), v));
        }
    }
    needs
}

fn sorted(n: &LinkNeeds) -> (BTreeSet<String>, BTreeSet<(String, String)>) {
    (
        n.needed.iter().cloned().collect(),
        n.versions.iter().cloned().collect(),
    )
}

#[test]
fn packaged_linux64_binaries_meet_the_glibc_2_17_baseline() {
    let dir = tmpdir("baseline");
    for (id, bytes) in packaged_linux64() {
        let ours = elf_link_needs(&bytes).unwrap();
        let file = dir.join(format!("{id}.so"));
        std::fs::write(&file, &bytes).unwrap();
        let reference = readelf_link_needs(&file);
        assert_eq!(
            sorted(&ours),
            sorted(&reference),
            "{id}: fmu-build's ELF reader and readelf disagree"
        );
        assert!(
            !reference.versions.is_empty(),
            "{id}: no version needs read"
        );
        assert!(
            reference.needed.iter().any(|l| l == "libc.so.6"),
            "{id}: {reference:?}"
        );
        let v = reference.violations();
        assert!(v.is_empty(), "{id}: {v:#?}");
        eprintln!(
            "{id}.so: {} bytes, newest {}, libraries {:?}",
            bytes.len(),
            reference.newest_glibc().unwrap(),
            reference.needed
        );
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn packaged_linux64_binaries_are_stripped() {
    let dir = tmpdir("stripped");
    for (id, bytes) in packaged_linux64() {
        let file = dir.join(format!("{id}.so"));
        std::fs::write(&file, &bytes).unwrap();
        let sections = readelf(&["-S", "-W"], &file);
        assert!(sections.contains(".dynsym"), "{sections}");
        for l in sections.lines() {
            assert!(
                !l.contains(".symtab") && !l.contains(".debug_"),
                "{id}: not stripped: {l}"
            );
        }
        // The FMI functions stay exported (dynamic symbol table).
        let promised = promised_functions(&model_description(id)).unwrap();
        check_binary(&bytes, Platform::Linux64, &promised).unwrap();
    }
    // The section checks above are the proof of stripping; the size catches debug information
    // coming back by another route (SixDof's library was 35 MB with it, 2.2 MB with objcopy
    // --strip-debug, 2.1 MB stripped after the Moon, SPICE and reliability code), not code growth.
    let (_, sixdof) = &packaged_linux64()[0];
    assert!(sixdof.len() < 5_000_000, "{} bytes", sixdof.len());
    std::fs::remove_dir_all(dir).unwrap();
}

fn model_description(id: &str) -> String {
    if id == sixdof::fmi2::variables::MODEL_IDENTIFIER {
        sixdof::fmi2::variables::model_description_xml()
    } else {
        gnc_controller::model_description_xml()
    }
}

/// Replaces the only occurrence of `from` (a NUL-terminated string of the dynamic string
/// table) by `to`, of the same length.
fn patched(bytes: &[u8], from: &str, to: &str) -> Vec<u8> {
    assert_eq!(from.len(), to.len());
    let pat = [from.as_bytes(), b"\0"].concat();
    let hits: Vec<usize> = bytes
        .windows(pat.len())
        .enumerate()
        .filter(|(i, w)| *w == pat.as_slice() && (*i == 0 || bytes[i - 1] == 0))
        .map(|(i, _)| i)
        .collect();
    assert_eq!(hits.len(), 1, "{from} occurs {} times", hits.len());
    let mut v = bytes.to_vec();
    v[hits[0]..hits[0] + from.len()].copy_from_slice(to.as_bytes());
    v
}

#[test]
fn the_audit_fails_on_a_newer_glibc_version_or_another_library() {
    let dir = tmpdir("audit");
    let (_, bytes) = &packaged_linux64()[0];
    let newest = elf_link_needs(bytes).unwrap().newest_glibc().unwrap();
    assert_eq!(newest, "GLIBC_2.14", "the version this test patches");

    // What a host build on glibc 2.34 needs (readelf sees the same patched name).
    let newer = patched(bytes, "GLIBC_2.14", "GLIBC_2.34");
    let file = dir.join("patched-glibc.so");
    std::fs::write(&file, &newer).unwrap();
    let reference = readelf_link_needs(&file);
    assert_eq!(sorted(&elf_link_needs(&newer).unwrap()), sorted(&reference));
    let v = reference.violations();
    assert_eq!(v.len(), 1, "{v:?}");
    assert!(v[0].contains("GLIBC_2.34 from libc.so.6"), "{v:?}");

    let other = patched(bytes, "libdl.so.2", "libzz.so.2");
    let file = dir.join("patched-lib.so");
    std::fs::write(&file, &other).unwrap();
    let reference = readelf_link_needs(&file);
    assert!(reference.needed.contains(&"libzz.so.2".to_string()));
    let v = elf_link_needs(&other).unwrap().violations();
    assert!(v.iter().any(|m| m.contains("needs libzz.so.2")), "{v:?}");

    // The version policy itself.
    let needs = |v: &[(&str, &str)]| LinkNeeds {
        needed: vec!["libc.so.6".into()],
        versions: v
            .iter()
            .map(|(f, v)| (f.to_string(), v.to_string()))
            .collect(),
    };
    for ok in ["GLIBC_2.2.5", "GLIBC_2.3", "GLIBC_2.3.4", "GLIBC_2.17"] {
        assert!(needs(&[("libc.so.6", ok)]).violations().is_empty(), "{ok}");
    }
    assert!(needs(&[("libgcc_s.so.1", "GCC_4.8.0")])
        .violations()
        .is_empty());
    for bad in [
        ("libc.so.6", "GLIBC_2.18"),
        ("libc.so.6", "GLIBC_2.17.1"),
        ("libc.so.6", "GLIBC_PRIVATE"),
        ("libc.so.6", "GLIBC_ABI_DT_RELR"),
        ("libgcc_s.so.1", "GCC_7.0.0"),
        ("libstdc++.so.6", "GLIBCXX_3.4"),
    ] {
        assert_eq!(needs(&[bad]).violations().len(), 1, "{bad:?}");
    }
    let many = needs(&[("libc.so.6", "GLIBC_2.2.5"), ("libm.so.6", "GLIBC_2.29")]);
    assert_eq!(many.newest_glibc().as_deref(), Some("GLIBC_2.29"));
    std::fs::remove_dir_all(dir).unwrap();
}

// ---- format and export checks on synthetic libraries ----

/// zig, as cargo-zigbuild finds it (the linux64 build needs it anyway).
fn zig() -> Vec<String> {
    toolchain::zig_command()
        .unwrap_or_else(|| panic!("zig is needed: {}", toolchain::INSTALL_HINT))
        .0
}

/// A shared library (or, with `shared = false`, an executable) for zig target `target` that
/// exports `functions` as C functions doing nothing.
fn stub(dir: &Path, target: &str, functions: &[&str], shared: bool, name: &str) -> Vec<u8> {
    let windows = target.contains("windows");
    let export = if windows {
        "__declspec(dllexport)"
    } else {
        "__attribute__((visibility(\"default\")))"
    };
    let mut c = String::new();
    for f in functions {
        c += &format!("{export} int {f}(void) {{ return 0; }}\n");
    }
    // -nostdlib: no C runtime, so the DLL's entry point is ours.
    if windows {
        c += "int DllMainCRTStartup(void *h, unsigned r, void *p) { (void)h; (void)r; (void)p; return 1; }\n";
    }
    if !shared {
        c += "int main(void) { return 0; }\n";
    }
    let src = dir.join(format!("{name}.c"));
    let out = dir.join(name);
    std::fs::write(&src, c).unwrap();
    let z = zig();
    let mut cmd = Command::new(&z[0]);
    cmd.args(&z[1..])
        .args(["cc", "-target", target, "-nostdlib", "-o"])
        .arg(&out)
        .arg(&src);
    if shared {
        cmd.arg("-shared");
    } else if target.contains("macos") {
        cmd.args(["-Wl,-e,_main"]);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "zig cc {target}: {o:?}");
    std::fs::read(&out).unwrap()
}

fn sixdof_promised() -> Promised {
    promised_functions(&sixdof::fmi2::variables::model_description_xml()).unwrap()
}

fn all_functions(p: &Promised) -> Vec<&'static str> {
    p.functions.iter().copied().collect()
}

/// A Mach-O universal file of `slices` (the `lipo` layout: big-endian header, 16 KiB aligned
/// slices), each slice's CPU type copied from its own header.
fn universal(slices: &[&[u8]]) -> Vec<u8> {
    const ALIGN: usize = 1 << 14;
    let mut header = Vec::new();
    header.extend(0xcafe_babe_u32.to_be_bytes());
    header.extend((slices.len() as u32).to_be_bytes());
    let mut body = Vec::new();
    let mut offset = ALIGN;
    for s in slices {
        let cputype = u32::from_le_bytes(s[4..8].try_into().unwrap());
        let subtype = u32::from_le_bytes(s[8..12].try_into().unwrap());
        for w in [cputype, subtype, offset as u32, s.len() as u32, 14] {
            header.extend(w.to_be_bytes());
        }
        body.push((offset, *s));
        offset += s.len().div_ceil(ALIGN) * ALIGN;
    }
    let mut out = vec![0u8; offset];
    out[..header.len()].copy_from_slice(&header);
    for (o, s) in body {
        out[o..o + s.len()].copy_from_slice(s);
    }
    out
}

fn err(bytes: &[u8], platform: Platform, promised: &Promised) -> String {
    match check_binary(bytes, platform, promised) {
        Ok(info) => panic!("{platform}: accepted as {}", info.format),
        Err(e) => format!("{e:#}"),
    }
}

#[test]
fn format_checks_accept_each_platforms_libraries_and_reject_mismatches() {
    let dir = tmpdir("formats");
    let p = sixdof_promised();
    assert_eq!(p.model_identifier, "SixDof");
    // Common + state + serialization + co-simulation (SixDof's flags).
    assert_eq!(p.functions.len(), 31, "{:?}", p.functions);
    let f = all_functions(&p);
    let dll = stub(&dir, "x86_64-windows-gnu", &f, true, "stub.dll");
    let mac_x64 = stub(&dir, "x86_64-macos", &f, true, "stub-x64.dylib");
    let mac_arm = stub(&dir, "aarch64-macos", &f, true, "stub-arm64.dylib");
    let fat = universal(&[&mac_x64, &mac_arm]);
    let elf = stub(&dir, "x86_64-linux-gnu", &f, true, "stub.so");

    let ok = |b: &[u8], pl: Platform| check_binary(b, pl, &p).unwrap().format;
    assert_eq!(ok(&dll, Platform::Win64), "PE32+ x86-64 DLL");
    assert_eq!(
        ok(&mac_x64, Platform::Darwin64),
        "Mach-O 64-bit x86-64 dylib"
    );
    assert_eq!(
        ok(&mac_arm, Platform::Darwin64),
        "Mach-O 64-bit arm64 dylib"
    );
    assert_eq!(
        ok(&fat, Platform::Darwin64),
        "Mach-O universal (x86-64, arm64) dylib"
    );
    assert_eq!(
        ok(&elf, Platform::Linux64),
        "ELF 64-bit x86-64 shared object"
    );

    // A file of another platform's format.
    let e = err(&elf, Platform::Win64, &p);
    assert!(
        e.contains("win64 is an ELF 64-bit file, not a PE32+ x86-64 DLL"),
        "{e}"
    );
    let e = err(&dll, Platform::Darwin64, &p);
    assert!(
        e.contains("darwin64 is a PE32+ (64-bit Windows) file, not a Mach-O"),
        "{e}"
    );
    let e = err(&mac_x64, Platform::Linux64, &p);
    assert!(
        e.contains("linux64 is a Mach-O 64-bit file, not an ELF"),
        "{e}"
    );
    let e = err(&fat, Platform::Win64, &p);
    assert!(e.contains("win64 is a Mach-O universal file"), "{e}");
    // The right format for another architecture or bitness.
    let dll32 = stub(&dir, "x86-windows-gnu", &f, true, "stub32.dll");
    let e = err(&dll32, Platform::Win64, &p);
    assert!(e.contains("win64 is a PE32 (32-bit Windows) file"), "{e}");
    let arm_so = stub(&dir, "aarch64-linux-gnu", &f, true, "stub-arm64.so");
    let e = err(&arm_so, Platform::Linux64, &p);
    assert!(
        e.contains("linux64 is an ELF shared object for arm64, not an ELF 64-bit x86-64"),
        "{e}"
    );
    // Not a library.
    let exe = stub(&dir, "x86_64-macos", &f, false, "stub-exe");
    let e = err(&exe, Platform::Darwin64, &p);
    assert!(e.contains("not a shared library"), "{e}");
    let e = err(
        b"MZ this is not a DLL at all, only text",
        Platform::Win64,
        &p,
    );
    assert!(e.contains("not an object file") || e.contains("PE"), "{e}");
    let e = err(&dll[..200], Platform::Win64, &p);
    assert!(e.contains("PE"), "truncated: {e}");
    let e = err(b"#!/bin/sh\n", Platform::Linux64, &p);
    assert!(e.contains("not an object file"), "{e}");
    // A universal file whose header lies about a slice.
    let mut lying = fat.clone();
    lying[8..12].copy_from_slice(&0x0100_000c_u32.to_be_bytes()); // first slice "arm64"
    let e = err(&lying, Platform::Darwin64, &p);
    assert!(
        e.contains("slice 1 is declared arm64 but holds x86-64"),
        "{e}"
    );

    // A library missing functions the model description promises.
    let without: Vec<&str> = f
        .iter()
        .copied()
        .filter(|n| *n != "fmi2DoStep" && *n != "fmi2SerializeFMUstate")
        .collect();
    for (target, platform, name) in [
        ("x86_64-windows-gnu", Platform::Win64, "short.dll"),
        ("aarch64-macos", Platform::Darwin64, "short.dylib"),
        ("x86_64-linux-gnu", Platform::Linux64, "short.so"),
    ] {
        let b = stub(&dir, target, &without, true, name);
        let e = err(&b, platform, &p);
        assert!(
            e.contains("does not export 2 of the FMI 2.0 functions")
                && e.contains("fmi2DoStep")
                && e.contains("fmi2SerializeFMUstate"),
            "{platform}: {e}"
        );
    }
    // Without the state capabilities they are not promised.
    let xml = sixdof::fmi2::variables::model_description_xml()
        .replace(
            "canGetAndSetFMUstate=\"true\"",
            "canGetAndSetFMUstate=\"false\"",
        )
        .replace(
            "canSerializeFMUstate=\"true\"",
            "canSerializeFMUstate=\"false\"",
        );
    let fewer = promised_functions(&xml).unwrap();
    assert_eq!(fewer.functions.len(), 25);
    let no_state: Vec<&str> = all_functions(&fewer);
    let b = stub(&dir, "x86_64-windows-gnu", &no_state, true, "nostate.dll");
    check_binary(&b, Platform::Win64, &fewer).unwrap();
    assert!(err(&b, Platform::Win64, &p).contains("fmi2GetFMUstate"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_multi_platform_fmu_carries_every_binary_at_its_platform_path() {
    // Build (or find fresh) the shipped FMUs first, then assemble into a separate directory.
    fmu_common::packaged();
    let dir = tmpdir("multi");
    let f = all_functions(&sixdof_promised());
    let dll = dir.join("SixDof.dll");
    std::fs::write(
        &dll,
        stub(&dir, "x86_64-windows-gnu", &f, true, "multi.dll"),
    )
    .unwrap();
    let x = stub(&dir, "x86_64-macos", &f, true, "multi-x64.dylib");
    let a = stub(&dir, "aarch64-macos", &f, true, "multi-arm64.dylib");
    let dylib = dir.join("SixDof.dylib");
    std::fs::write(&dylib, universal(&[&x, &a])).unwrap();
    let out_dir = dir.join("out");
    let opts = assemble::Options {
        root: fmu_common::workspace_root(),
        target_dir: fmu_common::target_dir(),
        out_dir: out_dir.clone(),
        host_build: false,
        binaries: vec![
            ("SixDof".into(), Platform::Win64, dll.clone()),
            ("SixDof".into(), Platform::Darwin64, dylib.clone()),
        ],
    };
    let reports = assemble::build_fmus(&opts, &mut |m| eprintln!("{m}")).unwrap();
    let sixdof = reports
        .iter()
        .find(|r| r.model_identifier == "SixDof")
        .unwrap();
    let platforms: Vec<Platform> = sixdof.binaries.iter().map(|b| b.platform).collect();
    assert_eq!(
        platforms,
        [Platform::Linux64, Platform::Win64, Platform::Darwin64]
    );
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&sixdof.path).unwrap()).unwrap();
    let names: Vec<String> = zip.file_names().map(str::to_string).collect();
    drop(zip.by_name("modelDescription.xml").unwrap());
    for (entry, source) in [
        ("binaries/win64/SixDof.dll", dll.as_path()),
        ("binaries/darwin64/SixDof.dylib", dylib.as_path()),
    ] {
        assert_eq!(
            zip_entry(&sixdof.path, entry),
            std::fs::read(source).unwrap(),
            "{entry}: {names:?}"
        );
    }
    // The linux64 binary is the shipped one.
    assert_eq!(
        zip_entry(&sixdof.path, "binaries/linux64/SixDof.so"),
        zip_entry(fmu_common::fmu_path(), "binaries/linux64/SixDof.so")
    );
    // The controller got no extra binary.
    let ctl = reports
        .iter()
        .find(|r| r.model_identifier == "GncController")
        .unwrap();
    assert_eq!(ctl.binaries.len(), 1);

    // A wrong file is refused with the FMU, platform and file named, and nothing written.
    std::fs::remove_dir_all(&out_dir).unwrap();
    let bad = assemble::Options {
        binaries: vec![("SixDof".into(), Platform::Win64, dylib.clone())],
        ..opts.clone()
    };
    let e = format!("{:#}", assemble::build_fmus(&bad, &mut |_| {}).unwrap_err());
    assert!(
        e.contains(&format!("SixDof win64 binary {}", dylib.display()))
            && e.contains("is a Mach-O universal file"),
        "{e}"
    );
    assert!(!out_dir.join("SixDof.fmu").exists());
    let missing = assemble::Options {
        binaries: vec![(
            "SixDof".into(),
            Platform::Win64,
            dir.join("nonexistent.dll"),
        )],
        ..opts.clone()
    };
    let e = format!(
        "{:#}",
        assemble::build_fmus(&missing, &mut |_| {}).unwrap_err()
    );
    assert!(e.contains("nonexistent.dll does not exist"), "{e}");
    let unknown = assemble::Options {
        binaries: vec![("Other".into(), Platform::Win64, dll.clone())],
        ..opts.clone()
    };
    let e = format!(
        "{:#}",
        assemble::build_fmus(&unknown, &mut |_| {}).unwrap_err()
    );
    assert!(e.contains("no FMU 'Other'"), "{e}");

    // A linux64 binary given replaces the one built here (with a note); it is audited too.
    let so = dir.join("SixDof.so");
    std::fs::write(&so, stub(&dir, "x86_64-linux-gnu", &f, true, "multi.so")).unwrap();
    let mut notes = Vec::new();
    let replaced = assemble::Options {
        binaries: vec![("SixDof".into(), Platform::Linux64, so.clone())],
        ..opts.clone()
    };
    let reports = assemble::build_fmus(&replaced, &mut |m| notes.push(m.to_string())).unwrap();
    assert_eq!(
        zip_entry(&reports[0].path, "binaries/linux64/SixDof.so"),
        std::fs::read(&so).unwrap()
    );
    assert!(
        notes
            .iter()
            .any(|n| n.contains("the linux64 binary given replaces the one built here")),
        "{notes:?}"
    );
    let patched_so = dir.join("patched.so");
    let shipped = zip_entry(fmu_common::fmu_path(), "binaries/linux64/SixDof.so");
    std::fs::write(&patched_so, patched(&shipped, "GLIBC_2.14", "GLIBC_2.34")).unwrap();
    let newer = assemble::Options {
        binaries: vec![("SixDof".into(), Platform::Linux64, patched_so)],
        ..opts
    };
    let e = format!(
        "{:#}",
        assemble::build_fmus(&newer, &mut |_| {}).unwrap_err()
    );
    assert!(
        e.contains("does not meet the linux64 baseline") && e.contains("GLIBC_2.34"),
        "{e}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}
