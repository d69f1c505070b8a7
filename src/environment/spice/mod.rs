//! SPICE kernels: a small reader of NAIF's SPK (type 2) and binary PCK (type 2) files and of
//! meta-kernels, giving the Sun, Earth and Moon states and the Moon's principal-axis
//! orientation from the kernels a user already has.
//!
//! Why an own reader and not the `anise` crate: `docs/spice-kernels.md` (anise's time argument
//! goes through an integer-nanosecond epoch and loses up to 1.2e-7 s, i.e. 3.5 mm on the Sun;
//! 61 crates and a second nalgebra; its lunar frame constant does not name the DE421 BPC's frame).
//! Here the argument is the caller's f64 TDB, used as is.
//!
//! * [`daf`]: the DAF container (file record, summary chain, words).
//! * [`spk`]: type-2 Chebyshev arrays and SPK segments.
//! * [`pck`]: binary PCK segments and the 3-1-3 orientation.
//!
//! Precedence follows SPICE: a later file, and a later segment within a file, wins where
//! coverages overlap. Times are TDB seconds past J2000 (SPICE's ET), axes J2000/ICRF.

pub mod daf;
pub mod pck;
pub mod spk;

use crate::environment::ephemeris::SunMoon;
use crate::frames::time::SECONDS_PER_DAY;
use crate::math::Vec3;
use daf::{Daf, DafKind};
use pck::{Orientation, PckSegment};
use spk::SpkSegment;
use std::path::{Path, PathBuf};

/// NAIF ids used here.
pub const SSB: i32 = 0;
pub const EARTH_MOON_BARYCENTER: i32 = 3;
pub const SUN: i32 = 10;
pub const MOON: i32 = 301;
pub const EARTH: i32 = 399;
/// NAIF frame id of J2000 (the ICRF axes of the DE ephemerides).
pub const FRAME_J2000: i32 = 1;
/// PCK frame class ids of NAIF's lunar principal-axis frames: MOON_PA_DE403, _DE418, _DE421,
/// _DE440 (NAIF's lunar frame kernels; the DE421 BPC carries 31006).
pub const MOON_PA_CLASS_IDS: [i32; 4] = [31002, 31004, 31006, 31008];
const KM_TO_M: f64 = 1000.0;
/// Longest centre chain followed from a body to the barycentre (a loop guard).
const MAX_CHAIN: usize = 16;

/// Errors of loading kernels and of evaluating them; each names the file(s) and the problem.
#[derive(Debug, thiserror::Error)]
pub enum SpiceError {
    #[error("kernel {path}: cannot read: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("kernel {path}: {what}")]
    BadFile { path: String, what: String },
    #[error("kernel {path}: truncated: {what} needs {need} bytes, the file has {have}")]
    Truncated {
        path: String,
        what: String,
        need: usize,
        have: usize,
    },
    #[error("kernel {path}: not supported: {what}")]
    Unsupported { path: String, what: String },
    #[error("meta-kernel {path}: {what}")]
    MetaKernel { path: String, what: String },
    #[error("no kernels given")]
    Empty,
    #[error("{what}: not in the kernels {files}")]
    MissingBody { what: String, files: String },
    #[error("{what} at TDB {tdb_j2000_s} s past J2000 ({date}): outside the kernels' coverage: {coverage}")]
    OutsideCoverage {
        what: String,
        tdb_j2000_s: f64,
        date: String,
        coverage: String,
    },
}

/// Name of a NAIF body id, for messages.
pub fn body_name(id: i32) -> String {
    let n = match id {
        0 => "solar-system barycentre",
        1 => "Mercury barycentre",
        2 => "Venus barycentre",
        3 => "Earth-Moon barycentre",
        4 => "Mars barycentre",
        5 => "Jupiter barycentre",
        6 => "Saturn barycentre",
        7 => "Uranus barycentre",
        8 => "Neptune barycentre",
        9 => "Pluto barycentre",
        10 => "Sun",
        199 => "Mercury",
        299 => "Venus",
        301 => "Moon",
        399 => "Earth",
        499 => "Mars",
        _ => return format!("body {id}"),
    };
    format!("{n} ({id})")
}

/// A TDB epoch (s past J2000) as a calendar date, `YYYY-MM-DD hh:mm:ss.sss TDB`.
pub fn tdb_calendar(tdb_j2000_s: f64) -> String {
    if !tdb_j2000_s.is_finite() {
        return format!("{tdb_j2000_s}");
    }
    // Seconds from 2000-01-01 00:00:00 (J2000 is 12:00).
    let s = tdb_j2000_s + 43_200.0;
    let days = (s / SECONDS_PER_DAY).floor();
    let mut sod = s - days * SECONDS_PER_DAY;
    // Millisecond rounding may reach the next day.
    let mut days = days as i64;
    if (sod * 1000.0).round() >= SECONDS_PER_DAY * 1000.0 {
        days += 1;
        sod = 0.0;
    }
    // Civil date from days since 2000-01-01 (proleptic Gregorian, 400-year eras from 2000-03-01).
    let z = days - 60; // days since 2000-03-01
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = 2000 + era * 400 + yoe + i64::from(month <= 2);
    let ms = (sod * 1000.0).round() as i64;
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02}.{:03} TDB",
        ms / 3_600_000,
        ms / 60_000 % 60,
        ms / 1000 % 60,
        ms % 1000
    )
}

/// One loaded file.
#[derive(Debug, Clone)]
pub struct KernelFile {
    pub path: String,
    pub kind: DafKind,
    pub internal_name: String,
}

/// A set of loaded kernels (immutable; share it by reference between threads).
#[derive(Debug, Clone, Default)]
pub struct Kernels {
    files: Vec<KernelFile>,
    spk: Vec<SpkSegment>,
    pck: Vec<PckSegment>,
    /// Text kernels a meta-kernel listed that this reader does not use (leap seconds, frame
    /// definitions): the time model and the lunar frame ids are built in.
    skipped: Vec<String>,
}

/// Splits a kernel list given as one string (FMU parameter): entries separated by commas,
/// semicolons or newlines, surrounding blanks trimmed, empty entries dropped.
pub fn split_kernel_list(list: &str) -> Vec<String> {
    list.split([',', ';', '\n'])
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect()
}

impl Kernels {
    /// Loads kernels in order (later ones take precedence). Relative names resolve against
    /// `base_dir` (the data directory); a meta-kernel (`KPL/MK`) loads the files of its
    /// `KERNELS_TO_LOAD`.
    pub fn load_list(names: &[String], base_dir: &Path) -> Result<Kernels, SpiceError> {
        if names.is_empty() {
            return Err(SpiceError::Empty);
        }
        let mut k = Kernels::default();
        for name in names {
            let p = Path::new(name);
            let path = if p.is_absolute() {
                p.to_path_buf()
            } else {
                base_dir.join(p)
            };
            k.add_path(&path, true)?;
        }
        if k.files.is_empty() {
            return Err(SpiceError::Empty);
        }
        Ok(k)
    }

    /// Loads the given files (absolute or relative to the working directory).
    pub fn load(paths: &[impl AsRef<Path>]) -> Result<Kernels, SpiceError> {
        let names: Vec<String> = paths
            .iter()
            .map(|p| p.as_ref().display().to_string())
            .collect();
        Self::load_list(&names, Path::new(""))
    }

    fn add_path(&mut self, path: &Path, allow_meta: bool) -> Result<(), SpiceError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| SpiceError::Io {
            path: name.clone(),
            source,
        })?;
        if bytes.starts_with(b"KPL/MK") {
            if !allow_meta {
                return Err(SpiceError::MetaKernel {
                    path: name,
                    what: "a meta-kernel inside a meta-kernel is not supported".into(),
                });
            }
            let text = String::from_utf8_lossy(&bytes);
            let dir = path.parent().unwrap_or(Path::new(""));
            let list = parse_meta_kernel(&text, &name)?;
            for f in list {
                let p = PathBuf::from(&f);
                let p = if p.is_absolute() { p } else { dir.join(p) };
                let head = std::fs::read(&p).map_err(|source| SpiceError::Io {
                    path: p.display().to_string(),
                    source,
                })?;
                if head.starts_with(b"KPL/") {
                    if head.starts_with(b"KPL/MK") {
                        return Err(SpiceError::MetaKernel {
                            path: name,
                            what: format!(
                                "lists another meta-kernel {}: not supported",
                                p.display()
                            ),
                        });
                    }
                    self.skipped.push(p.display().to_string());
                    continue;
                }
                self.add_bytes(head, &p.display().to_string())?;
            }
            return Ok(());
        }
        self.add_bytes(bytes, &name)
    }

    fn add_bytes(&mut self, bytes: Vec<u8>, name: &str) -> Result<(), SpiceError> {
        let daf = Daf::from_bytes(bytes, name)?;
        let file = self.files.len();
        match daf.kind {
            DafKind::Spk => {
                for s in &daf.summaries {
                    self.spk.push(SpkSegment::read(&daf, file, s)?);
                }
            }
            DafKind::Pck => {
                for s in &daf.summaries {
                    self.pck.push(PckSegment::read(&daf, file, s)?);
                }
            }
        }
        self.files.push(KernelFile {
            path: daf.path.clone(),
            kind: daf.kind,
            internal_name: daf.internal_name.clone(),
        });
        Ok(())
    }

    /// The loaded files, in load order.
    pub fn files(&self) -> &[KernelFile] {
        &self.files
    }

    /// Text kernels listed by meta-kernels and not used.
    pub fn skipped(&self) -> &[String] {
        &self.skipped
    }

    fn file_list(&self, kind: Option<DafKind>) -> String {
        let v: Vec<&str> = self
            .files
            .iter()
            .filter(|f| kind.is_none_or(|k| f.kind == k))
            .map(|f| f.path.as_str())
            .collect();
        if v.is_empty() {
            let all: Vec<&str> = self.files.iter().map(|f| f.path.as_str()).collect();
            format!(
                "(no {} among {})",
                kind.map_or("kernel", DafKind::name),
                all.join(", ")
            )
        } else {
            v.join(", ")
        }
    }

    fn coverage_of<'a>(&self, segs: impl Iterator<Item = (usize, &'a spk::Type2)>) -> String {
        let v: Vec<String> = segs
            .map(|(file, d)| {
                format!(
                    "{}: {} .. {}",
                    self.files[file].path,
                    tdb_calendar(d.start_tdb_s),
                    tdb_calendar(d.end_tdb_s)
                )
            })
            .collect();
        v.join("; ")
    }

    /// The SPK segment of `body` (relative to its centre) covering `t`.
    #[inline]
    fn spk_segment(&self, body: i32, tdb_s: f64) -> Result<&SpkSegment, SpiceError> {
        if let Some(s) = self
            .spk
            .iter()
            .rev()
            .find(|s| s.target == body && s.data.covers(tdb_s))
        {
            return Ok(s);
        }
        Err(self.spk_miss(body, tdb_s))
    }

    #[cold]
    fn spk_miss(&self, body: i32, tdb_s: f64) -> SpiceError {
        let what = format!("ephemeris of the {}", body_name(body));
        if !self.spk.iter().any(|s| s.target == body) {
            return SpiceError::MissingBody {
                what,
                files: self.file_list(Some(DafKind::Spk)),
            };
        }
        SpiceError::OutsideCoverage {
            what,
            tdb_j2000_s: tdb_s,
            date: tdb_calendar(tdb_s),
            coverage: self.coverage_of(
                self.spk
                    .iter()
                    .filter(|s| s.target == body)
                    .map(|s| (s.file, &s.data)),
            ),
        }
    }

    /// The chain from `body` to the barycentre: the segments of body → centre → … → 0, and
    /// its length.
    #[inline]
    fn chain(
        &self,
        body: i32,
        tdb_s: f64,
    ) -> Result<([Option<&SpkSegment>; MAX_CHAIN], usize), SpiceError> {
        let mut out = [None; MAX_CHAIN];
        let mut b = body;
        let mut n = 0;
        while b != SSB {
            if n == MAX_CHAIN {
                return Err(SpiceError::BadFile {
                    path: self.file_list(Some(DafKind::Spk)),
                    what: format!(
                        "the centre chain of the {} does not reach the barycentre",
                        body_name(body)
                    ),
                });
            }
            let s = self.spk_segment(b, tdb_s)?;
            out[n] = Some(s);
            n += 1;
            b = s.center;
        }
        Ok((out, n))
    }

    /// State of `target` relative to `observer` at `tdb_j2000_s`, J2000 axes, km and km/s
    /// (velocity zero unless `VEL`). Segments common to both chains are not evaluated, so
    /// the Moon relative to the Earth is (3→301) − (3→399) exactly as NAIF's readers form it.
    pub fn state_km<const VEL: bool>(
        &self,
        target: i32,
        observer: i32,
        tdb_j2000_s: f64,
    ) -> Result<(Vec3, Vec3), SpiceError> {
        let (ct, nt) = self.chain(target, tdb_j2000_s)?;
        let (co, no) = self.chain(observer, tdb_j2000_s)?;
        // Drop the common tail (the same segments towards the barycentre).
        let (mut it, mut io) = (nt, no);
        while it > 0 && io > 0 {
            match (ct[it - 1], co[io - 1]) {
                (Some(a), Some(b)) if std::ptr::eq(a, b) => {
                    it -= 1;
                    io -= 1;
                }
                _ => break,
            }
        }
        let sum = |c: &[Option<&SpkSegment>]| {
            let (mut p, mut v) = (Vec3::zeros(), Vec3::zeros());
            // From the barycentre end outwards, as the chain is built up.
            for s in c.iter().rev().flatten() {
                let (sp, sv) = s.data.evaluate::<VEL>(tdb_j2000_s);
                p += Vec3::from(sp);
                v += Vec3::from(sv);
            }
            (p, v)
        };
        let (pt, vt) = sum(&ct[..it]);
        let (po, vo) = sum(&co[..io]);
        Ok((pt - po, vt - vo))
    }

    /// Geocentric Sun and Moon, J2000 axes, m and m/s, at TDB `tdb_j2000_s`.
    pub fn geocentric_sun_moon_j2000(&self, tdb_j2000_s: f64) -> Result<SunMoon, SpiceError> {
        let [sp, sv, mp, mv] = self.geocentric::<true>(tdb_j2000_s)?;
        Ok(SunMoon {
            sun_pos_m: sp * KM_TO_M,
            sun_vel_m_s: sv * KM_TO_M,
            moon_pos_m: mp * KM_TO_M,
            moon_vel_m_s: mv * KM_TO_M,
        })
    }

    /// Geocentric Sun and Moon positions only (m): the simulation's per-step call.
    #[inline]
    pub fn geocentric_sun_moon_positions_j2000(
        &self,
        tdb_j2000_s: f64,
    ) -> Result<(Vec3, Vec3), SpiceError> {
        let [sp, _, mp, _] = self.geocentric::<false>(tdb_j2000_s)?;
        Ok((sp * KM_TO_M, mp * KM_TO_M))
    }

    /// Moon-centred Sun and Earth positions (m), the Moon-centred simulation's per-step call:
    /// each relative vector from the segment chain of [`Self::state_km`], so the large
    /// barycentric terms cancel before the lunar ones are added.
    pub fn selenocentric_sun_earth_positions_j2000(
        &self,
        tdb_j2000_s: f64,
    ) -> Result<(Vec3, Vec3), SpiceError> {
        let (sun, _) = self.state_km::<false>(SUN, MOON, tdb_j2000_s)?;
        let (earth, _) = self.state_km::<false>(EARTH, MOON, tdb_j2000_s)?;
        Ok((sun * KM_TO_M, earth * KM_TO_M))
    }

    /// Geocentric Sun and Moon (km, km/s; velocities zero unless `VEL`).
    ///
    /// With the DE layout (Sun and EMB about the barycentre, Earth and Moon about the EMB)
    /// each of the four segments is evaluated once, in the order and with the sums of
    /// [`Self::state_km`] (so the result is the same to the bit); other layouts take the
    /// general chain.
    #[inline]
    fn geocentric<const VEL: bool>(&self, t: f64) -> Result<[Vec3; 4], SpiceError> {
        let sun = self.spk_segment(SUN, t)?;
        let earth = self.spk_segment(EARTH, t)?;
        let moon = self.spk_segment(MOON, t)?;
        if sun.center == SSB && earth.center == moon.center {
            if let Ok(emb) = self.spk_segment(earth.center, t) {
                if emb.center == SSB {
                    let ev = |s: &SpkSegment| {
                        let (p, v) = s.data.evaluate::<VEL>(t);
                        (Vec3::from(p), Vec3::from(v))
                    };
                    let (ep, evel) = ev(earth);
                    let (sp, sv) = ev(sun);
                    let (bp, bv) = ev(emb);
                    let (mp, mv) = ev(moon);
                    return Ok([sp - (bp + ep), sv - (bv + evel), mp - ep, mv - evel]);
                }
            }
        }
        let (sp, sv) = self.state_km::<VEL>(SUN, EARTH, t)?;
        let (mp, mv) = self.state_km::<VEL>(MOON, EARTH, t)?;
        Ok([sp, sv, mp, mv])
    }

    /// Checks that the Sun, Earth and Moon are available at both ends of `[t0, t1]` (TDB s
    /// past J2000): call once at scenario start-up.
    pub fn check_covers(&self, t0_tdb_j2000_s: f64, t1_tdb_j2000_s: f64) -> Result<(), SpiceError> {
        for t in [t0_tdb_j2000_s, t1_tdb_j2000_s] {
            self.geocentric_sun_moon_positions_j2000(t)?;
        }
        Ok(())
    }

    /// Orientation of the frame with PCK class id `class_id` relative to J2000.
    pub fn orientation(&self, class_id: i32, tdb_j2000_s: f64) -> Result<Orientation, SpiceError> {
        self.orientation_of(&[class_id], tdb_j2000_s)
    }

    /// The Moon's principal-axis orientation (J2000 → PA) from whichever lunar PA kernel is
    /// loaded (class ids [`MOON_PA_CLASS_IDS`]; a later file wins).
    pub fn moon_pa(&self, tdb_j2000_s: f64) -> Result<Orientation, SpiceError> {
        self.orientation_of(&MOON_PA_CLASS_IDS, tdb_j2000_s)
    }

    fn orientation_of(&self, ids: &[i32], tdb_s: f64) -> Result<Orientation, SpiceError> {
        if let Some(s) = self
            .pck
            .iter()
            .rev()
            .find(|s| ids.contains(&s.body) && s.data.covers(tdb_s))
        {
            let (a, r) = s.data.evaluate::<true>(tdb_s);
            return Ok(Orientation::from_euler_313(a, r));
        }
        let what = if ids == MOON_PA_CLASS_IDS {
            format!("lunar principal-axis orientation (PCK frame class id {ids:?})")
        } else {
            format!("orientation of PCK frame class id {}", ids[0])
        };
        if !self.pck.iter().any(|s| ids.contains(&s.body)) {
            return Err(SpiceError::MissingBody {
                what,
                files: self.file_list(Some(DafKind::Pck)),
            });
        }
        Err(SpiceError::OutsideCoverage {
            what,
            tdb_j2000_s: tdb_s,
            date: tdb_calendar(tdb_s),
            coverage: self.coverage_of(
                self.pck
                    .iter()
                    .filter(|s| ids.contains(&s.body))
                    .map(|s| (s.file, &s.data)),
            ),
        })
    }
}

/// The file names a meta-kernel loads: the `KERNELS_TO_LOAD` strings of its `\begindata`
/// blocks, with `$SYMBOL` replaced by `PATH_VALUES[i]` of `PATH_SYMBOLS[i] = SYMBOL`. A minimal
/// reading of NAIF's kernel-pool syntax: `NAME = ( 'a' 'b' )`, `+=`, strings in single quotes
/// (`''` for a quote), a trailing `+` continuing a string in the next one.
pub fn parse_meta_kernel(text: &str, path: &str) -> Result<Vec<String>, SpiceError> {
    let err = |what: String| SpiceError::MetaKernel {
        path: path.to_string(),
        what,
    };
    // Data sections only.
    let mut data = String::new();
    let mut in_data = false;
    for line in text.lines() {
        let l = line.trim();
        if l == "\\begindata" {
            in_data = true;
        } else if l == "\\begintext" {
            in_data = false;
        } else if in_data {
            data.push_str(line);
            data.push('\n');
        }
    }
    let mut vars: Vec<(String, Vec<String>)> = Vec::new();
    let mut chars = data.chars().peekable();
    loop {
        while chars.peek().is_some_and(|c| c.is_whitespace() || *c == ',') {
            chars.next();
        }
        let mut name = String::new();
        while let Some(&c) = chars.peek() {
            if c.is_whitespace() || c == '=' || c == '+' {
                break;
            }
            name.push(c);
            chars.next();
        }
        if name.is_empty() {
            if chars.peek().is_none() {
                break;
            }
            return Err(err(format!(
                "expected a variable name near '{}'",
                chars.take(20).collect::<String>()
            )));
        }
        while chars.peek().is_some_and(|c| c.is_whitespace()) {
            chars.next();
        }
        let append = chars.peek() == Some(&'+');
        if append {
            chars.next();
        }
        if chars.next() != Some('=') {
            return Err(err(format!("'{name}': expected '=' or '+='")));
        }
        while chars.peek().is_some_and(|c| c.is_whitespace()) {
            chars.next();
        }
        let mut values = Vec::new();
        let read_value = |chars: &mut std::iter::Peekable<std::str::Chars>| -> Result<Option<String>, SpiceError> {
            while chars.peek().is_some_and(|c| c.is_whitespace() || *c == ',') {
                chars.next();
            }
            match chars.peek() {
                Some('\'') => {
                    chars.next();
                    let mut s = String::new();
                    loop {
                        match chars.next() {
                            Some('\'') if chars.peek() == Some(&'\'') => {
                                chars.next();
                                s.push('\'');
                            }
                            Some('\'') => break,
                            Some(c) => s.push(c),
                            None => return Err(err(format!("'{name}': unterminated string"))),
                        }
                    }
                    Ok(Some(s))
                }
                Some(_) => {
                    // A number or date token: kept as text.
                    let mut s = String::new();
                    while let Some(&c) = chars.peek() {
                        if c.is_whitespace() || c == ',' || c == ')' {
                            break;
                        }
                        s.push(c);
                        chars.next();
                    }
                    Ok(Some(s))
                }
                None => Ok(None),
            }
        };
        if chars.peek() == Some(&'(') {
            chars.next();
            loop {
                while chars.peek().is_some_and(|c| c.is_whitespace() || *c == ',') {
                    chars.next();
                }
                if chars.peek() == Some(&')') {
                    chars.next();
                    break;
                }
                match read_value(&mut chars)? {
                    Some(v) => values.push(v),
                    None => return Err(err(format!("'{name}': missing ')'"))),
                }
            }
        } else {
            match read_value(&mut chars)? {
                Some(v) => values.push(v),
                None => return Err(err(format!("'{name}': missing value"))),
            }
        }
        // String continuation: a value ending in '+' continues in the next.
        let mut joined: Vec<String> = Vec::new();
        let mut cont = false;
        for v in values {
            if cont {
                let last = joined.last_mut().expect("continued value");
                last.pop();
                last.push_str(&v);
            } else {
                joined.push(v);
            }
            cont = joined.last().is_some_and(|s| s.ends_with('+'));
        }
        match vars.iter_mut().find(|(n, _)| *n == name) {
            Some((_, v)) if append => v.extend(joined),
            Some((_, v)) => *v = joined,
            None => vars.push((name, joined)),
        }
    }
    let get = |n: &str| {
        vars.iter()
            .find(|(k, _)| k == n)
            .map(|(_, v)| v.clone())
            .unwrap_or_default()
    };
    let files = get("KERNELS_TO_LOAD");
    if files.is_empty() {
        return Err(err("no KERNELS_TO_LOAD".into()));
    }
    let (symbols, values) = (get("PATH_SYMBOLS"), get("PATH_VALUES"));
    if symbols.len() != values.len() {
        return Err(err(format!(
            "{} PATH_SYMBOLS but {} PATH_VALUES",
            symbols.len(),
            values.len()
        )));
    }
    // Longer symbols first, so that $AB is not taken for $A followed by B.
    let mut pairs: Vec<(&String, &String)> = symbols.iter().zip(&values).collect();
    pairs.sort_by_key(|(s, _)| std::cmp::Reverse(s.len()));
    files
        .into_iter()
        .map(|f| {
            let mut out = f.clone();
            for (s, v) in &pairs {
                out = out.replace(&format!("${s}"), v);
            }
            if out.contains('$') {
                return Err(err(format!("'{f}': undefined path symbol")));
            }
            Ok(out)
        })
        .collect()
}

#[cfg(test)]
mod tests;
