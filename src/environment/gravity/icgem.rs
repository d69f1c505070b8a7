//! Loader for ICGEM `.gfc` gravity-field files (International Centre for Global Earth Models,
//! format description "ICGEM-Format", Barthelmes & Förste).
//!
//! A file is a header (free text, then `keyword value` lines, closed by a line starting with
//! `end_of_head`) followed by coefficient lines `key L M C S [sigma_C sigma_S] [epoch ...]`.
//!
//! Supported: any degree/order, fully normalised coefficients (`norm fully_normalized`, the
//! default when the keyword is absent), Fortran `D` exponents, `gfc` and `gfct` lines (columns
//! after `S` — error estimates, reference epochs — are ignored; for `gfct` the value at the
//! reference epoch is taken), and `trnd`/`dot`/`acos`/`asin` time-variable correction lines, which
//! are skipped and counted in [`GravityField::ignored_lines`]. Unnormalised fields are rejected.
//!
//! Completeness and plausibility: a field must give every coefficient of degrees 2 to its
//! `max_degree` (degree 0 and 1 lines are optional), each finite with |C̄|, |S̄| ≤ 1 (beyond
//! C̄00) and S̄n0 = 0, with the error columns its `errors` keyword declares, and the file must
//! end its last line with a line break; anything else is an error naming the line (a truncated
//! or edited file never runs as a different field). Memory follows the lines actually present,
//! not the header's `max_degree`.
//!
//! Degree-0/1 convention: the evaluator ([`super::harmonics`]) takes C̄00 = 1 exactly and no
//! degree-1 terms (origin at the centre of mass), as the reference simulation does. So that a
//! file can never be silently mis-evaluated, the loader *rejects* files whose C̄00 differs from
//! 1 by more than 1e-12 or whose degree-1 coefficients are non-zero. A missing C̄00 line means 1.

use crate::limits::ParsedOnce;
use std::path::Path;
use std::sync::Arc;

use thiserror::Error;

/// Error while reading a `.gfc` file: names the source and the 1-based line (0 = whole file).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{source_name}:{line}: {message}")]
pub struct GfcError {
    pub source_name: String,
    pub line: usize,
    pub message: String,
}

/// Permanent-tide convention of the C̄20 coefficient (`tide_system` keyword).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TideSystem {
    TideFree,
    ZeroTide,
    MeanTide,
    Unknown,
}

/// The `errors` keyword: which error estimates the coefficient lines carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoefficientErrors {
    No,
    Formal,
    Calibrated,
    CalibratedAndFormal,
}

/// A static spherical-harmonic gravity field with fully normalised coefficients.
///
/// `c[n][m]`, `s[n][m]` for `0 ≤ m ≤ n ≤ max_degree` (`c[n].len() == n + 1`); C̄00 is 1 and
/// the degree-1 terms are zero.
#[derive(Debug, Clone, PartialEq)]
pub struct GravityField {
    /// `modelname` from the header (or the source name when absent).
    pub name: String,
    /// Where it was read from (file path or the name given to [`GravityField::from_gfc_str`]).
    pub source: String,
    /// `earth_gravity_constant`, m³/s².
    pub gm_m3_s2: f64,
    /// `radius` (normalisation radius), m.
    pub radius_m: f64,
    pub max_degree: usize,
    pub tide_system: TideSystem,
    pub errors: CoefficientErrors,
    pub c: Vec<Vec<f64>>,
    pub s: Vec<Vec<f64>>,
    /// Lines that were read but deliberately not used (time-variable terms, repeated `gfct`
    /// epochs). Zero for a plain static field.
    pub ignored_lines: usize,
}

/// The GEM-T1 field shipped in `data/earth_GEMT1.gfc` (36×36), embedded at compile time.
pub const GEMT1_GFC: &str = include_str!("../../../data/earth_GEMT1.gfc");

/// One coefficient line.
struct Entry {
    n: usize,
    m: usize,
    c: f64,
    s: f64,
    line: usize,
    /// A `gfct` line (may repeat per validity interval).
    repeatable: bool,
}

fn parse_f64(tok: &str) -> Option<f64> {
    let v: f64 = if tok.contains(['D', 'd']) {
        tok.replace(['D', 'd'], "E").parse().ok()?
    } else {
        tok.parse().ok()?
    };
    v.is_finite().then_some(v)
}

/// The lines of `text` exactly as [`str::lines`] gives them (split at `\n`, one `\r` before
/// it dropped), the breaks found by `memchr`'s vector search: the std splitter cost 16 M of
/// the 39 M instructions of an 8×8 read of the 4 MB GGM05C file, which every 3B and FULL run
/// makes (with the plain degree/order reading below, 39.4 → 18.6 M). `memchr_iter` and the
/// portable searcher measured 1.2 and 5.4 M more.
fn text_lines(text: &str) -> impl Iterator<Item = &str> {
    let mut rest = text;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        Some(match memchr::memchr(b'\n', rest.as_bytes()) {
            Some(i) => {
                // Splitting at an ASCII byte keeps both parts valid UTF-8.
                let line = &rest[..i];
                rest = &rest[i + 1..];
                line.strip_suffix('\r').unwrap_or(line)
            }
            None => std::mem::take(&mut rest),
        })
    })
}

/// The degree and order of a `gfc`/`gfct` line written plainly — the key at the line start,
/// spaces or tabs, two unsigned decimal integers of at most 18 digits, each ended by ASCII
/// whitespace or the line end — read from its bytes; `None` for any other form, which
/// [`fields_degree_order`] reads. Where this gives a value it is that function's.
fn plain_degree_order(line: &[u8]) -> Option<(usize, usize)> {
    let rest = line
        .strip_prefix(b"gfct")
        .or_else(|| line.strip_prefix(b"gfc"))?;
    let mut i = 0;
    let mut int = || {
        let gap_start = i;
        while i < rest.len() && matches!(rest[i], b' ' | b'\t') {
            i += 1;
        }
        let digits_start = i;
        let mut v = 0usize;
        while i < rest.len() && rest[i].is_ascii_digit() {
            v = v * 10 + usize::from(rest[i] - b'0');
            i += 1;
        }
        let ends = rest.get(i).is_none_or(u8::is_ascii_whitespace);
        let digits = i - digits_start;
        (digits_start > gap_start && digits > 0 && digits <= 18 && ends).then_some(v)
    };
    Some((int()?, int()?))
}

/// The degree and order of a `gfc`/`gfct` line from its first three whitespace-separated
/// fields, as the full reader takes them.
fn fields_degree_order(line: &str) -> Option<(usize, usize)> {
    let mut fields = line.split_ascii_whitespace();
    if !matches!(fields.next(), Some("gfc" | "gfct")) {
        return None;
    }
    let mut int = || fields.next().and_then(|t| t.parse::<usize>().ok());
    Some((int()?, int()?))
}

/// Whether `line` is a `gfc`/`gfct` line of a degree in `(degree_used, max_degree]` with a
/// valid order, read from its first three fields only.
fn coefficient_above(line: &str, degree_used: usize, max_degree: usize) -> bool {
    match plain_degree_order(line.as_bytes()).or_else(|| fields_degree_order(line)) {
        Some((n, m)) => n > degree_used && n <= max_degree && m <= n,
        None => false,
    }
}

impl GravityField {
    /// The embedded GEM-T1 field (see [`GEMT1_GFC`]).
    pub fn gemt1() -> GravityField {
        Self::from_gfc_str(GEMT1_GFC, "data/earth_GEMT1.gfc")
            .expect("embedded GEM-T1 file is valid")
    }

    /// Read a `.gfc` file.
    pub fn from_gfc_file(path: impl AsRef<Path>) -> Result<GravityField, GfcError> {
        let path = path.as_ref();
        let text = Self::read_gfc(path)?;
        Self::from_gfc_str(&text, &path.display().to_string())
    }

    /// The field of a `.gfc` file up to degree `degree_used` (the file's own `max_degree` if
    /// that is lower), parsed once per process for the same path, degree and bytes
    /// ([`crate::limits::ParsedOnce`]): the file is read on every call and parsed again when
    /// it changed. Lines of higher degree are checked for their key, degree and order, but
    /// their numbers are not read: an 8×8 run of a 360×360 file parses 42 of its
    /// 65 000 coefficient lines' numbers (the start-up of a case was 195 M instructions, mostly
    /// this). The result is what [`Self::from_gfc_file`] followed by [`Self::truncated`] gives.
    pub fn from_gfc_file_shared(
        path: impl AsRef<Path>,
        degree_used: usize,
    ) -> Result<Arc<GravityField>, GfcError> {
        static PARSED: ParsedOnce<String, GravityField> = ParsedOnce::new();
        let path = path.as_ref();
        let name = path.display().to_string();
        let text = Self::read_gfc(path)?;
        PARSED.get_or_parse(&format!("{name} to degree {degree_used}"), text, |t| {
            Self::parse_gfc(t, &name, degree_used)
        })
    }

    fn read_gfc(path: &Path) -> Result<String, GfcError> {
        crate::limits::read_regular_text(path, crate::limits::MAX_DATA_FILE_BYTES).map_err(|e| {
            GfcError {
                source_name: path.display().to_string(),
                line: 0,
                message: format!("cannot read file: {e}"),
            }
        })
    }

    /// Parse `.gfc` text; `source_name` is used in error messages and [`GravityField::source`].
    pub fn from_gfc_str(text: &str, source_name: &str) -> Result<GravityField, GfcError> {
        Self::parse_gfc(text, source_name, usize::MAX)
    }

    /// [`Self::from_gfc_str`] keeping degrees up to `degree_used` (see
    /// [`Self::from_gfc_file_shared`]).
    fn parse_gfc(
        text: &str,
        source_name: &str,
        degree_used: usize,
    ) -> Result<GravityField, GfcError> {
        let err = |line: usize, message: String| GfcError {
            source_name: source_name.to_string(),
            line,
            message,
        };

        let mut lines = text_lines(text).enumerate().map(|(i, l)| (i + 1, l));
        let mut modelname: Option<String> = None;
        let mut gm: Option<f64> = None;
        let mut radius: Option<f64> = None;
        let mut max_degree: Option<usize> = None;
        let mut tide_system = TideSystem::Unknown;
        let mut errors = CoefficientErrors::No;
        let mut end_of_head = None;
        let mut last_line = 0;

        for (ln, raw) in lines.by_ref() {
            last_line = ln;
            let mut toks = raw.split_whitespace();
            let Some(key) = toks.next() else { continue };
            let value = toks.next();
            let need = |what: &str| {
                value.ok_or_else(|| err(ln, format!("header keyword `{what}` has no value")))
            };
            match key {
                k if k.starts_with("end_of_head") => {
                    end_of_head = Some(ln);
                    break;
                }
                "product_type" => {
                    let v = need(key)?;
                    if v != "gravity_field" {
                        return Err(err(
                            ln,
                            format!("product_type `{v}` is not a gravity_field"),
                        ));
                    }
                }
                "modelname" => modelname = value.map(str::to_string),
                "earth_gravity_constant" | "radius" => {
                    let v = need(key)?;
                    let x = parse_f64(v)
                        .filter(|x| *x > 0.0)
                        .ok_or_else(|| err(ln, format!("bad number `{v}` for `{key}`")))?;
                    if key == "radius" {
                        radius = Some(x);
                    } else {
                        gm = Some(x);
                    }
                }
                "max_degree" => {
                    let v = need(key)?;
                    max_degree = Some(
                        v.parse()
                            .map_err(|_| err(ln, format!("bad integer `{v}` for `max_degree`")))?,
                    );
                }
                "norm" => {
                    match need(key)? {
                        "fully_normalized" => {}
                        "unnormalized" => return Err(err(
                            ln,
                            "unnormalized coefficients are not supported (need fully_normalized)"
                                .into(),
                        )),
                        v => return Err(err(ln, format!("unknown norm `{v}`"))),
                    }
                }
                "tide_system" => {
                    tide_system = match need(key)? {
                        "tide_free" => TideSystem::TideFree,
                        "zero_tide" => TideSystem::ZeroTide,
                        "mean_tide" => TideSystem::MeanTide,
                        _ => TideSystem::Unknown,
                    }
                }
                "errors" => {
                    errors = match need(key)? {
                        "no" => CoefficientErrors::No,
                        "formal" => CoefficientErrors::Formal,
                        "calibrated" => CoefficientErrors::Calibrated,
                        "calibrated_and_formal" => CoefficientErrors::CalibratedAndFormal,
                        v => return Err(err(ln, format!("unknown errors kind `{v}`"))),
                    }
                }
                // `format`, `key`, `comment`, `generating_institute`, free text: not needed.
                _ => {}
            }
        }

        let Some(head_line) = end_of_head else {
            return Err(err(last_line, "missing `end_of_head` line".into()));
        };
        let gm =
            gm.ok_or_else(|| err(head_line, "header lacks `earth_gravity_constant`".into()))?;
        let radius = radius.ok_or_else(|| err(head_line, "header lacks `radius`".into()))?;
        let max_degree =
            max_degree.ok_or_else(|| err(head_line, "header lacks `max_degree`".into()))?;

        // Coefficient lines first, validated one by one; the triangle of coefficients is only
        // allocated once the lines hold all of it (a header's max_degree alone, e.g. 1e6,
        // allocates nothing).
        let mut entries: Vec<Entry> = Vec::new();
        let mut ignored_lines = 0;
        // Columns a `gfc` line has after L M C S: the error estimates the header declares.
        let sigma_columns = match errors {
            CoefficientErrors::No => 0,
            CoefficientErrors::Formal | CoefficientErrors::Calibrated => 2,
            CoefficientErrors::CalibratedAndFormal => 4,
        };
        let mut last_data_line = head_line;
        // One token buffer for all lines (a 360×360 file has 65 000 of them). ASCII lines
        // without a vertical tab, where ASCII and Unicode whitespace are the same characters,
        // take the cheaper ASCII splitter; the tokens are the same.
        let mut toks: Vec<&str> = Vec::with_capacity(8);
        for (ln, raw) in lines {
            // A coefficient line above the degree used is skipped after its first three fields
            // (any line this does not recognise takes the full path below, which checks it).
            if degree_used < max_degree && coefficient_above(raw, degree_used, max_degree) {
                last_data_line = ln;
                continue;
            }
            toks.clear();
            if raw.bytes().all(|b| b.is_ascii() && b != 0x0B) {
                toks.extend(raw.split_ascii_whitespace());
            } else {
                toks.extend(raw.split_whitespace());
            }
            let Some(&key) = toks.first() else { continue };
            last_data_line = ln;
            match key {
                "gfc" | "gfct" => {}
                "trnd" | "dot" | "acos" | "asin" => {
                    ignored_lines += 1;
                    continue;
                }
                _ => return Err(err(ln, format!("unknown data line key `{key}`"))),
            }
            if toks.len() < 5 {
                return Err(err(
                    ln,
                    format!(
                        "`{key}` line needs L M C S, found {} fields",
                        toks.len() - 1
                    ),
                ));
            }
            if toks.len() < 5 + sigma_columns {
                return Err(err(
                    ln,
                    format!(
                        "`{key}` line has {} fields, the header's `errors` needs L M C S and {sigma_columns} error columns (truncated line?)",
                        toks.len() - 1
                    ),
                ));
            }
            let n: usize = toks[1]
                .parse()
                .map_err(|_| err(ln, format!("bad degree `{}`", toks[1])))?;
            let m: usize = toks[2]
                .parse()
                .map_err(|_| err(ln, format!("bad order `{}`", toks[2])))?;
            if n > max_degree {
                return Err(err(
                    ln,
                    format!("degree {n} exceeds max_degree {max_degree}"),
                ));
            }
            if m > n {
                return Err(err(ln, format!("order {m} exceeds degree {n}")));
            }
            let cv = parse_f64(toks[3])
                .ok_or_else(|| err(ln, format!("bad number `{}` for C", toks[3])))?;
            let sv = parse_f64(toks[4])
                .ok_or_else(|| err(ln, format!("bad number `{}` for S", toks[4])))?;
            for t in &toks[5..5 + sigma_columns] {
                if !parse_f64(t).is_some_and(|x| x >= 0.0) {
                    return Err(err(ln, format!("bad error estimate `{t}`")));
                }
            }
            if n == 0 && (cv - 1.0).abs() > 1e-12 {
                return Err(err(
                    ln,
                    format!("C00 = {cv} not supported: the evaluator assumes C00 = 1"),
                ));
            }
            if n == 1 && (cv != 0.0 || sv != 0.0) {
                return Err(err(
                    ln,
                    format!("non-zero degree-1 coefficient ({n},{m}) not supported: the evaluator assumes a centre-of-mass origin"),
                ));
            }
            // Fully normalised coefficients of a gravity field are far below 1 beyond C̄00
            // (Earth: |C̄20| = 4.8e-4); 1e300 is an edit or a corruption, not a field.
            if n > 0 && (cv.abs() > 1.0 || sv.abs() > 1.0) {
                return Err(err(
                    ln,
                    format!("coefficient ({n},{m}) C = {cv}, S = {sv}: a fully normalised coefficient beyond C00 must have |C|, |S| ≤ 1"),
                ));
            }
            if m == 0 && sv != 0.0 {
                return Err(err(
                    ln,
                    format!("S({n},0) = {sv}: a zonal term has no sine coefficient (must be 0)"),
                ));
            }
            entries.push(Entry {
                n,
                m,
                c: cv,
                s: sv,
                line: ln,
                repeatable: key == "gfct",
            });
        }
        // A file cut inside its last line still parses (a number cut short is a number):
        // a complete file ends its last line with a line break.
        if !text.ends_with('\n') && last_data_line > head_line {
            return Err(err(
                last_data_line,
                "the file ends inside this line, without a line break: truncated?".into(),
            ));
        }
        // Duplicates (ICGEM 2.0 repeats `gfct` per validity interval: the first is kept).
        entries.sort_by_key(|e| (e.n, e.m, e.line));
        let mut unique: Vec<Entry> = Vec::with_capacity(entries.len());
        for e in entries {
            match unique.last() {
                Some(p) if (p.n, p.m) == (e.n, e.m) => {
                    if e.repeatable {
                        ignored_lines += 1;
                    } else {
                        return Err(err(
                            e.line,
                            format!(
                                "duplicate coefficient ({},{}), first given on line {}",
                                e.n, e.m, p.line
                            ),
                        ));
                    }
                }
                _ => unique.push(e),
            }
        }
        // Every coefficient of degrees 2..=max_degree must be there: a missing C̄20 or a file
        // cut after its header would otherwise be a different field, silently.
        let max_degree = max_degree.min(degree_used);
        let present = unique.iter().filter(|e| e.n >= 2).count();
        // (N+1)(N+2)/2 − 3 terms of degrees 2..=N, in u128: any header value is representable.
        let big_n = max_degree as u128;
        let expected = if max_degree >= 2 {
            (big_n + 1) * (big_n + 2) / 2 - 3
        } else {
            0
        };
        if present as u128 != expected {
            let mut next = unique.iter().filter(|e| e.n >= 2).map(|e| (e.n, e.m));
            let mut first_missing = None;
            'scan: for n in 2..=max_degree {
                for m in 0..=n {
                    if next.next() != Some((n, m)) {
                        first_missing = Some((n, m));
                        break 'scan;
                    }
                }
            }
            let (n, m) = first_missing.unwrap_or((max_degree, max_degree));
            return Err(err(
                last_data_line.max(head_line),
                format!(
                    "incomplete field: {present} of the {expected} coefficients of degrees 2..{max_degree} are given, the first missing is ({n},{m}) (truncated file?)"
                ),
            ));
        }
        let mut c: Vec<Vec<f64>> = (0..=max_degree).map(|n| vec![0.0; n + 1]).collect();
        let mut s: Vec<Vec<f64>> = (0..=max_degree).map(|n| vec![0.0; n + 1]).collect();
        c[0][0] = 1.0;
        for e in &unique {
            if e.n >= 2 {
                c[e.n][e.m] = e.c;
                s[e.n][e.m] = e.s;
            }
        }

        Ok(GravityField {
            name: modelname.unwrap_or_else(|| source_name.to_string()),
            source: source_name.to_string(),
            gm_m3_s2: gm,
            radius_m: radius,
            max_degree,
            tide_system,
            errors,
            c,
            s,
            ignored_lines,
        })
    }

    /// A copy truncated to degree `degree` (coefficients of higher degree dropped).
    pub fn truncated(&self, degree: usize) -> GravityField {
        let d = degree.min(self.max_degree);
        GravityField {
            max_degree: d,
            c: self.c[..=d].to_vec(),
            s: self.s[..=d].to_vec(),
            ..self.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "product_type gravity_field\nmodelname T\nearth_gravity_constant 3.986004415E+14\nradius 6378136.3\nmax_degree 3\nnorm fully_normalized\n";

    fn load(body: &str) -> Result<GravityField, GfcError> {
        GravityField::from_gfc_str(body, "test.gfc")
    }

    #[test]
    fn text_lines_are_the_std_lines() {
        // Every string of up to 8 characters over these, the line-break edge cases included.
        let alphabet = ['a', '\r', '\n', ' ', 'é'];
        let mut strings = vec![String::new()];
        let mut checked = 0;
        for _ in 0..8 {
            strings = strings
                .iter()
                .flat_map(|s| alphabet.iter().map(move |c| format!("{s}{c}")))
                .collect();
            for s in &strings {
                assert_eq!(
                    text_lines(s).collect::<Vec<_>>(),
                    s.lines().collect::<Vec<_>>(),
                    "{s:?}"
                );
                checked += 1;
            }
        }
        assert_eq!(text_lines("").count(), 0);
        assert!(checked > 480_000);
    }

    #[test]
    fn plain_degree_order_is_the_fields_reading() {
        let keys = ["gfc", "gfct", "gfcx", "gfctt", " gfc", "GFC", "trnd", "gf"];
        let gaps = ["", " ", "  ", "\t", " \t", "\u{a0}", "\r", "\x0c"];
        let ints = [
            "0",
            "8",
            "360",
            "007",
            "+3",
            "-1",
            "3a",
            "",
            "999999999999999999",
            "9999999999999999999",
            "99999999999999999999999",
        ];
        let tails = ["", " ", " 1.0D-06 2.5E-07", "\t0.1", "x", "\r", "é"];
        let (mut plain, mut total) = (0, 0);
        for k in keys {
            for g1 in gaps {
                for n in ints {
                    for g2 in gaps {
                        for m in ints {
                            for t in tails {
                                let line = format!("{k}{g1}{n}{g2}{m}{t}");
                                let fields = fields_degree_order(&line);
                                total += 1;
                                if let Some(v) = plain_degree_order(line.as_bytes()) {
                                    assert_eq!(Some(v), fields, "{line:?}");
                                    plain += 1;
                                }
                            }
                        }
                    }
                }
            }
        }
        // The plain form is read by bytes; the rest fall back to the fields.
        assert_eq!(
            plain_degree_order(b"gfc    2    1 -0.2D-09 0.1"),
            Some((2, 1))
        );
        assert_eq!(plain_degree_order(b"gfct 36 36"), Some((36, 36)));
        assert!(plain > 1000 && plain < total / 4, "{plain} of {total}");
        assert!(coefficient_above("gfc  9 3 1 1", 8, 360));
        assert!(!coefficient_above("gfc  8 3 1 1", 8, 360));
        assert!(!coefficient_above("gfc  9 10 1 1", 8, 360));
        assert!(!coefficient_above("gfc 361 0 1 1", 8, 360));
        assert!(
            coefficient_above(" gfc +9 3", 8, 360),
            "the fields' reading"
        );
    }

    #[test]
    fn gemt1_loads() {
        let f = GravityField::from_gfc_file(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/data/earth_GEMT1.gfc"
        ))
        .unwrap();
        assert_eq!(f.name, "GEM-T1");
        assert_eq!(f.max_degree, 36);
        assert_eq!(f.gm_m3_s2, 3.98600436e14);
        assert_eq!(f.radius_m, 6378137.0);
        assert_eq!(f.tide_system, TideSystem::TideFree);
        assert_eq!(f.errors, CoefficientErrors::No);
        assert_eq!(f.c[0][0], 1.0);
        assert_eq!(f.c[2][0], -4.84164990600e-4);
        assert_eq!(f.c[2][1], -1.7e-10);
        assert_eq!(f.s[2][1], 1.19e-9);
        assert_eq!(f.s[2][2], -1.39983970000e-6);
        assert_eq!(f.c[36][36], 1.48368460000e-10);
        assert_eq!(f.s[36][36], 4.19666900000e-10);
        assert_eq!(f.ignored_lines, 0);
        assert_eq!(f, GravityField::gemt1().with_source(&f.source));
    }

    impl GravityField {
        fn with_source(mut self, s: &str) -> Self {
            self.source = s.to_string();
            self
        }
    }

    /// A second field in the style of the EGM2008 distribution file: free text before the
    /// keywords, error columns, Fortran `D` exponents, a `gfct` line with an epoch and a trend
    /// line (both tolerated), unsorted lines and a missing C00.
    #[test]
    fn egm2008_style_field_loads() {
        let text = "\
This file is part of a synthetic test: EGM2008-like header.
   Some free text: radius of the Earth is not a keyword here.
product_type             gravity_field
modelname                EGM2008
earth_gravity_constant   0.3986004415E+15
radius                   0.63781363E+07
max_degree               4
errors                   calibrated
norm                     fully_normalized
tide_system              tide_free
format                   icgem1.0
key     L    M    C                   S                   sigma C    sigma S
end_of_head =======================================================================
gfc     2    0   -0.484165143790815D-03  0.000000000000000D+00  0.7481239490D-11  0.0000000000D+00
gfc     2    1   -0.206615509074176D-09  0.138441389137979D-08  0.7063781502D-11  0.7348347201D-11
gfc     2    2    0.243938357328313D-05 -0.140027370385934D-05  0.7230231722D-11  0.7425816951D-11
gfct    3    0    0.957161207093473D-06  0.000000000000000D+00  0.5731430751D-11  0.0000000000D+00 20000101.0000
trnd    3    0    1.0D-12 0.0 0.0 0.0
gfc     3    1    0.203046201047D-05  0.248200415856D-06  1.0D-12 1.0D-12
gfc     3    2    0.904787894809D-06 -0.619005221805D-06  1.0D-12 1.0D-12
gfc     3    3    0.721321757121D-06  0.141434926192D-05  1.0D-12 1.0D-12
gfc     4    4   -0.188560802735D-06  0.308853169333D-06  1.0D-12 1.0D-12
gfc     1    0    0.0 0.0 0.0 0.0
gfc     4    0    0.540003243939D-06  0.0 1.0D-12 0.0
gfc     4    1   -0.536157389388D-06 -0.473567346518D-06  1.0D-12 1.0D-12
gfc     4    2    0.350501623962D-06  0.662480026275D-06  1.0D-12 1.0D-12
gfc     4    3    0.990856766672D-06 -0.200956723567D-06  1.0D-12 1.0D-12
";
        let f = load(text).unwrap();
        assert_eq!(f.name, "EGM2008");
        assert_eq!(f.gm_m3_s2, 3.986004415e14);
        assert_eq!(f.radius_m, 6378136.3);
        assert_eq!(f.max_degree, 4);
        assert_eq!(f.errors, CoefficientErrors::Calibrated);
        assert_eq!(f.c[0][0], 1.0);
        assert_eq!(f.c[2][0], -0.484165143790815e-3);
        assert_eq!(f.s[2][2], -0.140027370385934e-5);
        assert_eq!(f.c[3][0], 0.957161207093473e-6);
        assert_eq!(f.c[4][4], -0.188560802735e-6);
        assert_eq!(f.c[3][3], 0.721321757121e-6);
        assert_eq!(f.ignored_lines, 1);
        // The evaluator accepts it at full and truncated size.
        let mut g = super::super::SphericalHarmonicGravity::new(&f, 4, 4).unwrap();
        let a = g.acceleration(&crate::math::Vec3::new(7.0e6, 1.0e5, 2.0e5));
        assert!(a.norm() > 7.9 && a.norm() < 8.2);
    }

    fn line_of(r: Result<GravityField, GfcError>) -> (usize, String) {
        let e = r.unwrap_err();
        assert_eq!(e.source_name, "test.gfc");
        let shown = e.to_string();
        assert!(
            shown.starts_with(&format!("test.gfc:{}: ", e.line)),
            "{shown}"
        );
        (e.line, e.message)
    }

    #[test]
    fn missing_end_of_head() {
        let (l, m) = line_of(load(&format!("{HEAD}gfc 2 0 1e-3 0\n")));
        assert_eq!(l, 7);
        assert!(m.contains("end_of_head"), "{m}");
    }

    #[test]
    fn bad_numbers() {
        let (l, m) = line_of(load(&format!("{HEAD}end_of_head\ngfc 2 0 -4.8x-4 0\n")));
        assert_eq!(l, 8);
        assert!(m.contains("bad number `-4.8x-4`"), "{m}");
        let (l, m) = line_of(load(&format!("{HEAD}end_of_head\n\ngfc 2 0 nan 0\n")));
        assert_eq!(l, 9);
        assert!(m.contains("bad number"), "{m}");
        let (l, m) = line_of(load(&format!("{HEAD}end_of_head\ngfc 2 a 0 0\n")));
        assert_eq!((l, m.contains("bad order")), (8, true), "{m}");
        let (l, m) = line_of(load(&HEAD.replace("6378136.3", "6378x")));
        assert_eq!((l, m.contains("radius")), (4, true), "{m}");
        let (l, m) = line_of(load(&format!("{HEAD}end_of_head\ngfc 2 0 1e-3\n")));
        assert_eq!((l, m.contains("needs L M C S")), (8, true), "{m}");
    }

    #[test]
    fn degree_and_order_limits() {
        let (l, m) = line_of(load(&format!(
            "{HEAD}end_of_head\ngfc 2 0 1e-3 0\ngfc 4 0 1e-7 0\n"
        )));
        assert_eq!(l, 9);
        assert!(m.contains("degree 4 exceeds max_degree 3"), "{m}");
        let (l, m) = line_of(load(&format!("{HEAD}end_of_head\ngfc 2 3 1e-3 0\n")));
        assert_eq!(
            (l, m.contains("order 3 exceeds degree 2")),
            (8, true),
            "{m}"
        );
        let (l, m) = line_of(load(&format!(
            "{HEAD}end_of_head\ngfc 2 0 1e-3 0\ngfc 2 0 1e-3 0\n"
        )));
        assert_eq!(
            (l, m.contains("duplicate") && m.contains("line 8")),
            (9, true),
            "{m}"
        );
    }

    /// A complete degree-3 body after `HEAD`, `edit` applied to the line of (n, m).
    fn body3(edit: &dyn Fn(usize, usize, String) -> String) -> String {
        let mut b = format!("{HEAD}end_of_head\n");
        for n in 2..=3 {
            for m in 0..=n {
                let s = if m == 0 { "0.0" } else { "1.0e-7" };
                b.push_str(&edit(n, m, format!("gfc {n} {m} -2.0e-6 {s}\n")));
            }
        }
        b
    }

    #[test]
    fn truncated_or_edited_fields_are_refused() {
        let keep = |_: usize, _: usize, l: String| l;
        assert!(load(&body3(&keep)).is_ok());
        // The header alone.
        let (l, m) = line_of(load(&format!("{HEAD}end_of_head\n")));
        assert_eq!(l, 7);
        assert!(
            m.contains("0 of the 7 coefficients") && m.contains("(2,0)"),
            "{m}"
        );
        // C20 missing.
        let (_, m) = line_of(load(&body3(&|n, m, l| {
            if (n, m) == (2, 0) {
                String::new()
            } else {
                l
            }
        })));
        assert!(
            m.contains("6 of the 7") && m.contains("first missing is (2,0)"),
            "{m}"
        );
        // Cut mid-number: the last line ends without a line break.
        let full = body3(&keep);
        let cut = &full[..full.len() - 4];
        let (l, m) = line_of(load(cut));
        assert_eq!(l, 14);
        assert!(m.contains("without a line break"), "{m}");
        // Cut after a whole line: the rest of the field is missing.
        let cut = &full[..full.rfind("gfc 3 3").unwrap()];
        let (_, m) = line_of(load(cut));
        assert!(m.contains("first missing is (3,3)"), "{m}");
        // Implausible and non-finite values.
        let (l, m) = line_of(load(&body3(&|n, m, l| {
            if (n, m) == (3, 1) {
                "gfc 3 1 1e300 0.0\n".into()
            } else {
                l
            }
        })));
        assert!(l == 12 && m.contains("|C|, |S| ≤ 1"), "{l}: {m}");
        let (_, m) = line_of(load(&body3(&|n, m, l| {
            if (n, m) == (2, 0) {
                "gfc 2 0 -4.8e-4 1e-9\n".into()
            } else {
                l
            }
        })));
        assert!(m.contains("zonal term has no sine"), "{m}");
        let (_, m) = line_of(load(&body3(&|n, m, l| {
            if (n, m) == (2, 2) {
                "gfc 2 2 inf 0.0\n".into()
            } else {
                l
            }
        })));
        assert!(m.contains("bad number `inf`"), "{m}");
        // Declared error columns must be there.
        let with_errors = body3(&keep).replace("norm fully", "errors formal\nnorm fully");
        let (_, m) = line_of(load(&with_errors));
        assert!(m.contains("2 error columns"), "{m}");
    }

    #[test]
    fn a_huge_max_degree_allocates_nothing_and_is_refused() {
        let t = std::time::Instant::now();
        let text = HEAD.replace("max_degree 3", "max_degree 100000000") + "end_of_head\n";
        let (_, m) = line_of(load(&text));
        assert!(m.contains("0 of the 5000000149999998 coefficients"), "{m}");
        assert!(t.elapsed().as_secs_f64() < 1.0);
    }

    #[test]
    fn unsupported_fields() {
        let (l, m) = line_of(load(&HEAD.replace("fully_normalized", "unnormalized")));
        assert_eq!(l, 6);
        assert!(m.contains("unnormalized"), "{m}");
        let (l, m) = line_of(load(&format!("{HEAD}end_of_head\ngfc 0 0 0.99 0\n")));
        assert_eq!((l, m.contains("C00")), (8, true), "{m}");
        let (l, m) = line_of(load(&format!("{HEAD}end_of_head\ngfc 1 1 1e-9 0\n")));
        assert_eq!((l, m.contains("degree-1")), (8, true), "{m}");
        let (l, m) = line_of(load(&HEAD.replace("radius 6378136.3\n", "")));
        assert_eq!((l, m.contains("end_of_head")), (5, true), "{m}");
        let (l, m) = line_of(load(&format!(
            "{}end_of_head\n",
            HEAD.replace("radius 6378136.3\n", "")
        )));
        assert_eq!((l, m.contains("radius")), (6, true), "{m}");
        let (l, m) = line_of(load(&format!("{HEAD}end_of_head\nxyz 2 0 1 0\n")));
        assert_eq!((l, m.contains("unknown data line key")), (8, true), "{m}");
        let e = GravityField::from_gfc_file("/nonexistent/x.gfc").unwrap_err();
        assert_eq!((e.line, e.source_name.as_str()), (0, "/nonexistent/x.gfc"));
    }

    /// The shared loader parses a file once for the same path and bytes, and again when the
    /// bytes change (an edit between runs is never served stale); failures are not kept.
    #[test]
    fn shared_loader_reuses_only_identical_files() {
        let dir = std::env::temp_dir().join(format!("sixdof-gfc-shared-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("f.gfc");
        let body = |c20: &str| {
            let mut t = format!("{HEAD}end_of_head\ngfc 0 0 1.0 0.0\ngfc 2 0 {c20} 0.0\n");
            for (n, m) in [(2, 1), (2, 2), (3, 0), (3, 1), (3, 2), (3, 3)] {
                let s = if m == 0 { 0.0 } else { 3.0e-7 };
                t += &format!("gfc {n} {m} 2.0e-6 {s:e}\n");
            }
            t
        };
        std::fs::write(&path, body("-4.84e-4")).unwrap();
        let a = GravityField::from_gfc_file_shared(&path, 3).unwrap();
        let b = GravityField::from_gfc_file_shared(&path, 3).unwrap();
        assert!(Arc::ptr_eq(&a, &b), "same bytes: one parse");
        assert_eq!(*a, GravityField::from_gfc_file(&path).unwrap());
        // Same length, one digit changed: parsed again, the new value.
        std::fs::write(&path, body("-4.85e-4")).unwrap();
        let c = GravityField::from_gfc_file_shared(&path, 3).unwrap();
        assert!(!Arc::ptr_eq(&a, &c));
        assert_eq!(c.c[2][0], -4.85e-4);
        // A broken file is refused every time, and the fixed file loads again afterwards.
        std::fs::write(&path, body("x")).unwrap();
        for _ in 0..2 {
            let e = GravityField::from_gfc_file_shared(&path, 3).unwrap_err();
            assert!(e.to_string().contains("bad number `x`"), "{e}");
        }
        std::fs::write(&path, body("-4.85e-4")).unwrap();
        assert_eq!(
            GravityField::from_gfc_file_shared(&path, 3).unwrap().c[2][0],
            -4.85e-4
        );
        // The same bytes under another path are that path's own field (its `source`).
        let other = dir.join("g.gfc");
        std::fs::write(&other, body("-4.85e-4")).unwrap();
        let d = GravityField::from_gfc_file_shared(&other, 3).unwrap();
        assert_eq!(d.source, other.display().to_string());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Reading to a degree gives the full field truncated there, for the shipped GGM05C at the
    /// degrees the cases use, and above the file's own degree the whole field; lines above the
    /// degree are still checked for their structure, and what is read is checked as before.
    #[test]
    fn shared_loader_to_a_degree_is_the_truncated_field() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/earth_GGM05C.gfc");
        let full = GravityField::from_gfc_file(path).unwrap();
        for degree in [0, 2, 4, 8, 70] {
            let part = GravityField::from_gfc_file_shared(path, degree).unwrap();
            assert_eq!(*part, full.truncated(degree), "degree {degree}");
        }
        assert_eq!(
            *GravityField::from_gfc_file_shared(path, 400).unwrap(),
            full
        );

        let dir = std::env::temp_dir().join(format!("sixdof-gfc-degree-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("f.gfc");
        let mut t = format!("{HEAD}end_of_head\ngfc 0 0 1.0 0.0\n");
        for (n, m) in [(2, 0), (2, 1), (2, 2), (3, 0), (3, 1), (3, 2), (3, 3)] {
            let s = if m == 0 { 0.0 } else { 3.0e-7 };
            t += &format!("gfc {n} {m} 2.0e-6 {s:e}\n");
        }
        // A bad number above the degree read is not looked at; a bad order or degree is.
        std::fs::write(&file, t.replace("gfc 3 1 2.0e-6", "gfc 3 1 x")).unwrap();
        assert_eq!(
            GravityField::from_gfc_file_shared(&file, 2)
                .unwrap()
                .max_degree,
            2
        );
        let e = GravityField::from_gfc_file_shared(&file, 3).unwrap_err();
        assert!(e.to_string().contains("bad number `x`"), "{e}");
        std::fs::write(&file, t.replace("gfc 3 1 2.0e-6", "gfc 3 4 2.0e-6")).unwrap();
        let e = GravityField::from_gfc_file_shared(&file, 2).unwrap_err();
        assert!(e.to_string().contains("order 4 exceeds degree 3"), "{e}");
        std::fs::write(&file, t.replace("gfc 3 1 2.0e-6", "gfc 4 1 2.0e-6")).unwrap();
        let e = GravityField::from_gfc_file_shared(&file, 2).unwrap_err();
        assert!(
            e.to_string().contains("degree 4 exceeds max_degree 3"),
            "{e}"
        );
        // A missing coefficient of a degree read is refused.
        std::fs::write(&file, t.replace("gfc 2 1 2.0e-6 3e-7\n", "")).unwrap();
        let e = GravityField::from_gfc_file_shared(&file, 2).unwrap_err();
        assert!(e.to_string().contains("the first missing is (2,1)"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
