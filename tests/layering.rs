//! The source layers point downward only (issue 15; the map is in `src/lib.rs`).
//!
//! Every `crate::<module>` path in `src/**/*.rs` (also inside `use crate::{...}` groups) and every
//! `super::` chain that climbs to the crate root must name a module of the file's own layer or a
//! lower one. Comments and string literals are not code and are skipped; an unknown top-level
//! module is an error, so a new module must be given a layer here.

use std::collections::BTreeSet;
use std::fmt;
use std::path::{Path, PathBuf};

/// The layers, bottom to top: a module may import from its own layer or below.
const LAYERS: &[(&str, u8)] = &[
    ("math", 0),
    ("limits", 0),
    ("reference", 1),
    ("frames", 2),
    ("environment", 3),
    ("sim", 4),
    ("fmi2", 5),
    ("verify", 6),
    ("campaign", 6),
];

fn layer_of(module: &str) -> Option<u8> {
    LAYERS.iter().find(|(m, _)| *m == module).map(|(_, l)| *l)
}

/// An import that points up (or at a module with no layer).
#[derive(Debug, Clone, PartialEq)]
struct Violation {
    file: String,
    line: usize,
    path: String,
    why: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: `{}`: {}",
            self.file, self.line, self.path, self.why
        )
    }
}

/// The source with comments, string and char literals replaced by spaces (newlines kept, so
/// byte offsets map to the same lines): braces and paths left in it are code.
fn code_only(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = b.to_vec();
    let blank = |out: &mut Vec<u8>, from: usize, to: usize| {
        for c in &mut out[from..to] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    let ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let mut i = 0;
    while i < b.len() {
        let start = i;
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            blank(&mut out, start, i);
        } else if b[i..].starts_with(b"/*") {
            let mut depth = 0;
            while i < b.len() {
                if b[i..].starts_with(b"/*") {
                    depth += 1;
                    i += 2;
                } else if b[i..].starts_with(b"*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            blank(&mut out, start, i);
        } else if b[i] == b'r'
            && (i == 0 || !ident(b[i - 1]) || (b[i - 1] == b'b' && (i < 2 || !ident(b[i - 2]))))
            && matches!(b.get(i + 1), Some(b'"') | Some(b'#'))
            && {
                let hashes = b[i + 1..].iter().take_while(|&&c| c == b'#').count();
                b.get(i + 1 + hashes) == Some(&b'"')
            }
        {
            // Raw string r#"..."#: ends at a quote followed by as many hashes.
            let hashes = b[i + 1..].iter().take_while(|&&c| c == b'#').count();
            i += 2 + hashes;
            let close: Vec<u8> = std::iter::once(b'"')
                .chain(std::iter::repeat_n(b'#', hashes))
                .collect();
            while i < b.len() && !b[i..].starts_with(&close) {
                i += 1;
            }
            i = (i + close.len()).min(b.len());
            blank(&mut out, start, i);
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i = (i + 1).min(b.len());
            blank(&mut out, start, i);
        } else if b[i] == b'\'' {
            // A char literal ('x', '\n', '\u{7f}', '"') or a lifetime ('a): only the former closes.
            let end = if b.get(i + 1) == Some(&b'\\') {
                b[i + 3..]
                    .iter()
                    .position(|&c| c == b'\'')
                    .map(|p| i + 4 + p)
            } else {
                let ch = src[i + 1..].chars().next().map_or(1, char::len_utf8);
                (b.get(i + 1 + ch) == Some(&b'\'')).then_some(i + 2 + ch)
            };
            i = end.unwrap_or(i + 1);
            if end.is_some() {
                blank(&mut out, start, i);
            }
        } else {
            i += 1;
        }
    }
    String::from_utf8(out).expect("only ASCII bytes were replaced")
}

/// The module path of a file under `src/`: `environment/gravity/mod.rs` → [environment, gravity].
fn module_path(rel: &str) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .trim_end_matches(".rs")
        .split('/')
        .map(str::to_string)
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

fn ident_at(code: &[u8], at: usize) -> String {
    let n = code[at..].iter().take_while(|&&c| is_ident(c)).count();
    String::from_utf8_lossy(&code[at..at + n]).into_owned()
}

fn skip_ws(code: &[u8], mut at: usize) -> usize {
    while at < code.len() && code[at].is_ascii_whitespace() {
        at += 1;
    }
    at
}

/// The first module of each item of the `{...}` group opening at `at` (`{a::b, c, self}`).
fn group_heads(code: &[u8], at: usize) -> Vec<String> {
    let mut heads = Vec::new();
    let mut depth = 0;
    let mut expect_head = true;
    let mut i = at;
    while i < code.len() {
        match code[i] {
            b'{' => {
                depth += 1;
                expect_head = depth == 1;
            }
            b'}' => {
                depth -= 1;
                if depth == 0 {
                    break;
                }
            }
            b',' if depth == 1 => expect_head = true,
            c if expect_head && depth == 1 && is_ident(c) => {
                heads.push(ident_at(code, i));
                expect_head = false;
                i += heads.last().unwrap().len();
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    heads
}

/// The layer violations of one file (`rel`: its path under `src/`) and the number of
/// crate-level paths checked.
fn check_source(rel: &str, src: &str) -> (Vec<Violation>, usize) {
    let file_path = module_path(rel);
    let own = &file_path[0];
    let Some(own_layer) = layer_of(own) else {
        let v = Violation {
            file: rel.to_string(),
            line: 1,
            path: own.clone(),
            why: "module has no layer in tests/layering.rs (add it to LAYERS and to src/lib.rs)"
                .into(),
        };
        return (vec![v], 0);
    };
    let code = code_only(src);
    let code = code.as_bytes();
    let line_of = |at: usize| 1 + code[..at].iter().filter(|&&c| c == b'\n').count();
    let mut violations = Vec::new();
    let mut checked = 0;
    let mut check = |target: &str, at: usize, path: String, v: &mut Vec<Violation>| {
        checked += 1;
        let why = match layer_of(target) {
            Some(l) if l <= own_layer => return,
            Some(l) => format!("{own} (layer {own_layer}) may not import {target} (layer {l})"),
            None => format!("`{target}` is not a layer of the crate"),
        };
        v.push(Violation {
            file: rel.to_string(),
            line: line_of(at),
            path,
            why,
        });
    };
    // Inline modules (`mod tests {`) open at a brace depth; `super::` climbs them first.
    let mut inline: Vec<(String, i32)> = Vec::new();
    let mut depth = 0i32;
    let mut i = 0;
    while i < code.len() {
        let c = code[i];
        let word_start = i == 0 || !(is_ident(code[i - 1]) || code[i - 1] == b':');
        if c == b'{' {
            depth += 1;
        } else if c == b'}' {
            depth -= 1;
            if inline.last().is_some_and(|(_, d)| *d == depth) {
                inline.pop();
            }
        } else if word_start && code[i..].starts_with(b"mod ") {
            let name_at = skip_ws(code, i + 4);
            let name = ident_at(code, name_at);
            let after = skip_ws(code, name_at + name.len());
            if !name.is_empty() && code.get(after) == Some(&b'{') {
                inline.push((name, depth));
            }
        } else if word_start && code[i..].starts_with(b"crate::") {
            let at = skip_ws(code, i + 7);
            if code.get(at) == Some(&b'{') {
                for head in group_heads(code, at) {
                    check(&head, i, format!("crate::{{{head}, ..}}"), &mut violations);
                }
            } else {
                let head = ident_at(code, at);
                if !head.is_empty() {
                    check(&head, i, format!("crate::{head}"), &mut violations);
                }
            }
            i = at;
            continue;
        } else if word_start && code[i..].starts_with(b"super::") {
            let mut at = i;
            let mut supers = 0;
            while code[at..].starts_with(b"super::") {
                supers += 1;
                at = skip_ws(code, at + 7);
            }
            let mut here: Vec<String> = file_path.clone();
            here.extend(inline.iter().map(|(n, _)| n.clone()));
            if supers >= here.len() {
                // Climbed to the crate root: what follows names a top-level module.
                let head = ident_at(code, at);
                let text = format!("{}{head}", "super::".repeat(supers));
                if code.get(at) == Some(&b'{') {
                    for head in group_heads(code, at) {
                        check(&head, i, text.clone(), &mut violations);
                    }
                } else if supers > here.len() {
                    let v = Violation {
                        file: rel.to_string(),
                        line: line_of(i),
                        path: text,
                        why: "climbs above the crate root".into(),
                    };
                    violations.push(v);
                } else {
                    check(&head, i, text, &mut violations);
                }
            }
            i = at;
            continue;
        }
        i += 1;
    }
    (violations, checked)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn every_crate_path_points_to_the_same_layer_or_below() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    let mut violations = Vec::new();
    let mut checked = 0;
    for f in &files {
        let rel = f
            .strip_prefix(&src)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        // The crate root declares the layers; the CLI is a separate crate on top of them.
        if rel == "lib.rs" || rel == "main.rs" {
            continue;
        }
        let (v, n) = check_source(&rel, &std::fs::read_to_string(f).unwrap());
        violations.extend(v);
        checked += n;
    }
    let report: Vec<String> = violations.iter().map(|v| format!("src/{v}")).collect();
    assert!(
        report.is_empty(),
        "{} upward import(s):\n{}",
        report.len(),
        report.join("\n")
    );
    // The scan must see the imports it is meant to check (a lexer that blanked the code
    // would find no violation).
    eprintln!(
        "{checked} crate-level paths checked in {} files",
        files.len()
    );
    assert!(checked > 80, "only {checked} crate-level paths found");
}

#[test]
fn lib_rs_declares_exactly_the_layers() {
    let lib =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    let declared: BTreeSet<&str> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod ")?.strip_suffix(';'))
        .collect();
    let layers: BTreeSet<&str> = LAYERS.iter().map(|(m, _)| *m).collect();
    assert_eq!(declared, layers);
}

#[test]
fn the_scan_finds_upward_imports() {
    let v = |rel: &str, src: &str| check_source(rel, src).0;
    // Plain paths, groups, nested groups, paths in expressions, a climb out of a test module.
    assert_eq!(
        v("environment/gravity/mod.rs", "use crate::sim::scenario::X;").len(),
        1
    );
    let group = v(
        "frames/time.rs",
        "use crate::{math::Vec3, environment::drag, fmi2::{a, b}};",
    );
    assert_eq!(group.len(), 2, "{group:?}");
    assert!(
        group[0].why.contains("environment (layer 3)"),
        "{:?}",
        group[0]
    );
    assert_eq!(
        v(
            "math.rs",
            "fn f() { let x = crate::reference::refdata::X; }"
        )
        .len(),
        1
    );
    let climb = "mod tests {\n    use super::super::super::super::verify::Goal;\n}\n";
    let found = v("environment/gravity/icgem.rs", climb);
    assert_eq!((found.len(), found[0].line), (1, 2), "{found:?}");
    assert_eq!(v("reference/refdata.rs", "use crate::nowhere::X;").len(), 1);
    assert_eq!(v("newlayer/x.rs", "").len(), 1);
    // Same layer, lower layers, within-layer climbs, comments and strings are fine.
    let fine = "use crate::math::Vec3;\nuse crate::frames::time;\nuse crate::environment::drag;\n\
                mod tests { use super::super::harmonics; use super::*; }\n\
                // crate::verify in a comment\n/* crate::fmi2 */ const S: &str = \"crate::sim\";\n\
                const C: char = '\"'; fn g<'a>(x: &'a str) -> &'a str { x }\n\
                const R: &str = r#\"crate::verify \"quoted\"\"#;\n";
    assert_eq!(v("environment/gravity/icgem.rs", fine), vec![]);
}
