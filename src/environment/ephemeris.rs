//! JPL DE405/DE421 Sun and Moon ephemeris: reader of the project's compact Chebyshev file and
//! allocation-free evaluation of geocentric positions and velocities.
//!
//! # Data file
//!
//! `data/de405_1990_2060.bin` (2.9 MB, JPL DE405, JD 2447888.5–2473488.5 TDB, i.e.
//! 1989-12-28 to 2060-01-29) and `data/de421_1990_2050.bin` (2.5 MB, DE421 1990–2050, for comparison) are
//! written by `scripts/extract_ephemeris.py` from the `de405`/`de421` PyPI packages (JPL's
//! coefficients, unchanged). The library reads them at run time from a path: the CLI passes
//! `data/…`, the FMU its resources directory.
//!
//! Format, version 2 (integers u32, reals f64, all little-endian; the container is
//! [`crate::frames::chebyshev_file`], shared with the libration angles). Header of 512 bytes:
//!
//! | offset | size | field |
//! |---:|---:|---|
//! | 0 | 8 | magic `b"SXDEPH\0\x01"` |
//! | 8 | 4 | format version (2; version 1 is refused, see below) |
//! | 12 | 4 | header length in bytes (512): records start here |
//! | 16 | 16 | source name, ASCII, NUL-padded (`DE405`) |
//! | 32 | 160 | provenance, ASCII, NUL-padded (JPL reference, PyPI package and version) |
//! | 192 | 8 | window start, TDB Julian date (start of the first record) |
//! | 200 | 8 | window end, TDB Julian date (end of the last record) |
//! | 208 | 8 | record length, days (32) |
//! | 216 | 4 | number of records N |
//! | 220 | 4 | f64 values per record L |
//! | 224 | 36 | Sun, EMB, Moon descriptors: (n_coef, n_sub, offset in the record in f64) each |
//! | 264 | 48 | AU (km), EMRAT, GMS and GMB (au³/day²), CLIGHT (km/s), DENUM |
//! | 312 | 8 | u64 FNV-1a 64 hash of the whole file, this field taken as zero |
//! | 320 | 192 | zero padding |
//!
//! followed by N records of L f64: `[jd_start, jd_end, Sun, EMB, Moon]`, each body block being
//! n_sub equal subintervals × 3 axes × n_coef Chebyshev coefficients (km, degree 0 first). Sun
//! and EMB are barycentric, the Moon geocentric, all in ICRF axes (the DE405 frame; JEOD and the
//! NESC cases take it as J2000 — the two differ by tens of milliarcseconds, which a
//! third-body acceleration does not resolve).
//!
//! Version 1 hashed the records only: an edited EMRAT (which splits the EMB into Earth and
//! Moon), AU or GM, window or layout was read as valid (issue 19). Version 2's hash covers every
//! byte of the header and the records; a version-1 file is refused with the advice to
//! regenerate it with `scripts/extract_ephemeris.py`.
//!
//! # Time argument: TT passed as TDB
//!
//! The ephemeris argument is TDB; the simulation passes TT ([`crate::frames::time::TimeModel::tdb_j2000_s`]).
//! TDB − TT ≈ 1.657 ms·sin g + 0.014 ms·sin 2g (g the Earth's mean anomaly). Evaluating at TT
//! instead of TDB shifts the returned positions by the body's geocentric velocity times that
//! offset. Measured with this reader (test `tt_as_tdb_effect`, 2 000 epochs 1990–2060): at
//! most 49.4 m for the Sun (3e-10 of its distance) and 1.82 m for the Moon (5e-9); 35.4 m and
//! 1.24 m at the NESC epoch (2007-11-20). The resulting change of the third-body acceleration
//! on the NESC circular orbit is at most 2.1e-16 m/s² (Sun) and 9.2e-15 m/s² (Moon), i.e.
//! ½·a·t² < 4e-6 m of position over the 8-hour cases — far below every success criterion.
//!
//! # Precision and speed
//!
//! Times are seconds since J2000 in f64; the offset into a record is formed by exact
//! subtraction of record boundaries (multiples of 43 200 s), so the Chebyshev argument keeps
//! full precision. Against jplephem the reader agrees to 3.1e-5 m (Sun, one ulp of its
//! 1.5e11 m coordinates; DE421 6.1e-5 m) and 1.2e-7 m (Moon), velocities to 1e-11 m/s (see
//! `tests/data/ephemeris_jplephem_de405.csv`, `scripts/check_ephemeris_jplephem.py`).
//! [`Ephemeris::geocentric_sun_moon_j2000`] takes ≈ 0.3 µs and does not allocate.

use crate::frames::chebyshev_file::{self, rd_f64, ContainerError};
use crate::frames::time::{JD_J2000, SECONDS_PER_DAY};
use crate::limits::ParsedOnce;
use crate::math::Vec3;
use std::path::Path;
use std::sync::Arc;

const MAGIC: [u8; 8] = *b"SXDEPH\x00\x01";
/// Largest number of Chebyshev coefficients per component the evaluator handles.
pub use crate::frames::chebyshev_file::MAX_COEFFICIENTS;
const KM_TO_M: f64 = 1000.0;

/// Errors of loading or evaluating the ephemeris. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum EphemerisError {
    #[error("ephemeris file {path}: cannot read: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("ephemeris file {path}: bad magic {found:02x?} (expected {MAGIC:02x?}): not a sixdof ephemeris file")]
    BadMagic { path: String, found: Vec<u8> },
    #[error("ephemeris file {path}: {}", ContainerError::version_message(*.found))]
    UnsupportedVersion { path: String, found: u32 },
    #[error("ephemeris file {path}: truncated: {what}: need {expected} bytes, file has {found}")]
    Truncated {
        path: String,
        what: &'static str,
        expected: usize,
        found: usize,
    },
    #[error("ephemeris file {path}: invalid header: {what}")]
    BadHeader { path: String, what: String },
    #[error("ephemeris file {path}: record {index} is corrupt: {what}")]
    BadRecord {
        path: String,
        index: usize,
        what: String,
    },
    #[error("ephemeris file {path}: checksum mismatch (header says {expected:#018x}, the file hashes to {found:#018x}): file is corrupt or edited")]
    Checksum {
        path: String,
        expected: u64,
        found: u64,
    },
    #[error("ephemeris file {path}: epoch TDB {tdb_j2000_s} s since J2000 (JD {jd:.6}) is outside the window JD {start_jd} .. {end_jd}")]
    OutsideWindow {
        path: String,
        tdb_j2000_s: f64,
        jd: f64,
        start_jd: f64,
        end_jd: f64,
    },
}

/// Bodies carried by the file. Sun and EMB are relative to the solar-system barycentre, the
/// Moon to the Earth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    Sun = 0,
    EarthMoonBarycenter = 1,
    Moon = 2,
}

/// Layout of one body's coefficients within a record.
pub use crate::frames::chebyshev_file::BlockLayout as BodyLayout;

/// Geocentric Sun and Moon, ICRF/J2000 axes, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunMoon {
    pub sun_pos_m: Vec3,
    pub sun_vel_m_s: Vec3,
    pub moon_pos_m: Vec3,
    pub moon_vel_m_s: Vec3,
}

/// A loaded ephemeris (immutable; share it by reference between threads).
#[derive(Debug, Clone)]
pub struct Ephemeris {
    path: String,
    source: String,
    provenance: String,
    start_jd: f64,
    end_jd: f64,
    /// Window start, TDB seconds since J2000 (an exact multiple of 43 200 s).
    start_s: f64,
    end_s: f64,
    record_s: f64,
    n_records: usize,
    bodies: [BodyLayout; 3],
    au_km: f64,
    emrat: f64,
    gms_au3_day2: f64,
    gmb_au3_day2: f64,
    clight_km_s: f64,
    denum: f64,
    /// Subinterval length of each body, s: `record_s / n_sub`.
    sub_s: [f64; 3],
    /// The coefficients in [`crate::math::clenshaw_lanes`]'s layout, the only copy kept: per
    /// record, per body, per subinterval, `n_lanes` degrees of `[x, y, z, 0]`, each body's
    /// series padded with zero high-degree terms to the longest one's length.
    lanes: Vec<[f64; 4]>,
    n_lanes: usize,
    /// Index of each body's first subinterval within a record's lanes, and their total.
    sub_base: [usize; 3],
    subs_per_record: usize,
}

impl Ephemeris {
    /// Read and validate an ephemeris file.
    pub fn load(path: impl AsRef<Path>) -> Result<Ephemeris, EphemerisError> {
        let (name, bytes) = Self::read(path.as_ref())?;
        Self::from_bytes(&bytes, &name)
    }

    /// The file's name (for messages) and bytes: regular files only, bounded (see
    /// `chebyshev_file::read`).
    fn read(p: &Path) -> Result<(String, Vec<u8>), EphemerisError> {
        let name = p.display().to_string();
        let bytes = chebyshev_file::read(p).map_err(|source| EphemerisError::Io {
            path: name.clone(),
            source,
        })?;
        Ok((name, bytes))
    }

    /// [`Self::load`], parsed and checked once per process for the same path and the same
    /// bytes ([`crate::limits::ParsedOnce`]): the file is read on every call and parsed again
    /// when it changed.
    pub fn load_shared(path: impl AsRef<Path>) -> Result<Arc<Ephemeris>, EphemerisError> {
        static PARSED: ParsedOnce<Vec<u8>, Ephemeris> = ParsedOnce::new();
        let (name, bytes) = Self::read(path.as_ref())?;
        PARSED.get_or_parse(&name, bytes, |b| Self::from_bytes(b, &name))
    }

    /// Parse and validate the bytes of an ephemeris file; `name` is used in error messages.
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Ephemeris, EphemerisError> {
        let path = name.to_string();
        let f = chebyshev_file::parse(bytes, &MAGIC, &["Sun", "EMB", "Moon"]).map_err(|e| {
            let path = path.clone();
            match e {
                ContainerError::BadMagic { found } => EphemerisError::BadMagic { path, found },
                ContainerError::UnsupportedVersion { found } => {
                    EphemerisError::UnsupportedVersion { path, found }
                }
                ContainerError::Truncated {
                    what,
                    expected,
                    found,
                } => EphemerisError::Truncated {
                    path,
                    what,
                    expected,
                    found,
                },
                ContainerError::BadHeader(what) => EphemerisError::BadHeader { path, what },
                ContainerError::BadRecord { index, what } => {
                    EphemerisError::BadRecord { path, index, what }
                }
                ContainerError::Checksum { expected, found } => EphemerisError::Checksum {
                    path,
                    expected,
                    found,
                },
            }
        })?;
        // The constants: inside the checksum since format version 2.
        let au_km = rd_f64(bytes, 264);
        let emrat = rd_f64(bytes, 272);
        let gms_au3_day2 = rd_f64(bytes, 280);
        let gmb_au3_day2 = rd_f64(bytes, 288);
        let clight_km_s = rd_f64(bytes, 296);
        let denum = rd_f64(bytes, 304);
        for (what, v) in [
            ("AU", au_km),
            ("EMRAT", emrat),
            ("GMS", gms_au3_day2),
            ("GMB", gmb_au3_day2),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(EphemerisError::BadHeader {
                    path,
                    what: format!("constant {what} = {v}"),
                });
            }
        }
        let bodies = [f.blocks[0], f.blocks[1], f.blocks[2]];
        let n_lanes = bodies.iter().map(|b| b.n_coef).max().unwrap_or(0);
        let sub_base = [0, bodies[0].n_sub, bodies[0].n_sub + bodies[1].n_sub];
        let subs_per_record = sub_base[2] + bodies[2].n_sub;
        let mut lanes = Vec::with_capacity(f.n_records * subs_per_record * n_lanes);
        // One record decoded at a time into a reused buffer.
        let mut values = Vec::with_capacity(f.record_len);
        for rec in bytes[chebyshev_file::HEADER_LEN..].chunks_exact(8 * f.record_len) {
            values.clear();
            values.extend(chebyshev_file::f64s(rec));
            for b in &bodies {
                let n = b.n_coef;
                for block in values[b.offset..b.offset + b.n_sub * 3 * n].chunks_exact(3 * n) {
                    lanes.extend((0..n_lanes).map(|j| {
                        if j < n {
                            [block[j], block[n + j], block[2 * n + j], 0.0]
                        } else {
                            [0.0; 4]
                        }
                    }));
                }
            }
        }
        Ok(Ephemeris {
            path,
            source: f.source,
            provenance: f.provenance,
            start_jd: f.start_jd,
            end_jd: f.end_jd,
            start_s: f.start_s,
            end_s: f.end_s,
            record_s: f.record_s,
            n_records: f.n_records,
            bodies,
            au_km,
            emrat,
            gms_au3_day2,
            gmb_au3_day2,
            clight_km_s,
            denum,
            sub_s: bodies.map(|b| f.record_s / b.n_sub as f64),
            lanes,
            n_lanes,
            sub_base,
            subs_per_record,
        })
    }

    /// Name of the source ephemeris (`"DE405"`).
    pub fn source(&self) -> &str {
        &self.source
    }
    /// Provenance string from the file header.
    pub fn provenance(&self) -> &str {
        &self.provenance
    }
    /// Path (or name) the ephemeris was loaded from.
    pub fn path(&self) -> &str {
        &self.path
    }
    /// Ephemeris number (405, 421).
    pub fn denum(&self) -> f64 {
        self.denum
    }
    /// Window covered, TDB seconds since J2000 (start inclusive, end inclusive).
    pub fn window_tdb_j2000_s(&self) -> (f64, f64) {
        (self.start_s, self.end_s)
    }
    /// Window covered, TDB Julian dates.
    pub fn window_jd(&self) -> (f64, f64) {
        (self.start_jd, self.end_jd)
    }
    /// Layout of a body's coefficients.
    pub fn layout(&self, body: Body) -> BodyLayout {
        self.bodies[body as usize]
    }
    /// Astronomical unit of the ephemeris, km.
    pub fn au_km(&self) -> f64 {
        self.au_km
    }
    /// Earth/Moon mass ratio of the ephemeris.
    pub fn emrat(&self) -> f64 {
        self.emrat
    }
    /// Speed of light of the ephemeris, km/s.
    pub fn clight_km_s(&self) -> f64 {
        self.clight_km_s
    }
    fn au3_day2_to_m3_s2(&self) -> f64 {
        let au_m = self.au_km * KM_TO_M;
        au_m * au_m * au_m / (SECONDS_PER_DAY * SECONDS_PER_DAY)
    }
    /// GM of the Sun consistent with the ephemeris (its GMS), m³/s².
    /// DE405: 1.32712440017987e20; DE421: 1.32712440040945e20.
    pub fn gm_sun_m3_s2(&self) -> f64 {
        self.gms_au3_day2 * self.au3_day2_to_m3_s2()
    }
    /// GM of the Moon consistent with the ephemeris, GMB/(1+EMRAT), m³/s².
    /// DE405: 4.90280058215e12; DE421: 4.90280007623e12.
    pub fn gm_moon_m3_s2(&self) -> f64 {
        self.gmb_au3_day2 / (1.0 + self.emrat) * self.au3_day2_to_m3_s2()
    }
    /// GM of the Earth consistent with the ephemeris, GMB·EMRAT/(1+EMRAT), m³/s².
    /// DE405: 3.98600432897e14 (the NESC cases use their own μ for the Earth field).
    pub fn gm_earth_m3_s2(&self) -> f64 {
        self.gmb_au3_day2 * self.emrat / (1.0 + self.emrat) * self.au3_day2_to_m3_s2()
    }

    /// Checks that the whole interval `[t0, t1]` (TDB s since J2000) is inside the window:
    /// call once at scenario start-up.
    pub fn check_covers(
        &self,
        t0_tdb_j2000_s: f64,
        t1_tdb_j2000_s: f64,
    ) -> Result<(), EphemerisError> {
        for t in [t0_tdb_j2000_s, t1_tdb_j2000_s] {
            self.record_index(t)?;
        }
        Ok(())
    }

    fn outside(&self, t: f64) -> EphemerisError {
        EphemerisError::OutsideWindow {
            path: self.path.clone(),
            tdb_j2000_s: t,
            jd: JD_J2000 + t / SECONDS_PER_DAY,
            start_jd: self.start_jd,
            end_jd: self.end_jd,
        }
    }

    #[inline]
    fn record_index(&self, t: f64) -> Result<usize, EphemerisError> {
        // NaN fails both comparisons.
        if !(t >= self.start_s && t <= self.end_s) {
            return Err(self.outside(t));
        }
        // t ≥ start here, so truncation is the floor.
        let i = ((t - self.start_s) / self.record_s) as usize;
        Ok(i.min(self.n_records - 1))
    }

    /// Raw Chebyshev state of `body` at `t` (TDB s since J2000): position in km and velocity in
    /// km/day, in the ephemeris' native centre (Sun, EMB: barycentre; Moon: Earth).
    #[inline]
    pub fn state_km(&self, body: Body, tdb_j2000_s: f64) -> Result<(Vec3, Vec3), EphemerisError> {
        let i = self.record_index(tdb_j2000_s)?;
        Ok(self.eval_record(i, body, tdb_j2000_s))
    }

    /// Positions (km) of the Sun, the EMB and the Moon at `t` from record `i`: the values of
    /// [`Self::eval_record`]'s positions, from the lane copy of the coefficients.
    #[inline]
    fn positions_in_record(&self, i: usize, t: f64) -> [Vec3; 3] {
        let (c, x) = self.lane_segments(i, t);
        let p = crate::math::clenshaw_lanes_best(c, x);
        p.map(|p| Vec3::new(p[0], p[1], p[2]))
    }

    /// The lane coefficients of the Sun's, the EMB's and the Moon's subintervals at `t` in
    /// record `i`, and their Chebyshev arguments ([`Self::segment`]'s).
    #[inline(always)]
    fn lane_segments(&self, i: usize, t: f64) -> ([&[[f64; 4]]; 3], [f64; 3]) {
        let tau = self.record_offset(i, t);
        let n = self.n_lanes;
        let rec = i * self.subs_per_record;
        let mut x = [0.0; 3];
        let c = std::array::from_fn(|b| {
            let (k, xb) = sub_argument(tau, self.bodies[b].n_sub, self.sub_s[b]);
            x[b] = xb;
            let base = (rec + self.sub_base[b] + k) * n;
            &self.lanes[base..base + n]
        });
        (c, x)
    }

    /// `t − start of record i`, exact: both on the same binade grid, |tau| < 2^22 s.
    #[inline(always)]
    fn record_offset(&self, i: usize, t: f64) -> f64 {
        let rec_start = self.start_s + i as f64 * self.record_s; // exact
        t - rec_start
    }

    /// The Chebyshev segment of a body at `t` in record `i`: the X, Y and Z coefficients of its
    /// subinterval (the first `n_coef` of each array, copied from the lanes), their number, the
    /// argument x ∈ [−1, 1] there and the subinterval length (s).
    #[inline]
    fn segment(
        &self,
        i: usize,
        body: Body,
        t: f64,
    ) -> ([[f64; MAX_COEFFICIENTS]; 3], usize, f64, f64) {
        let b = body as usize;
        let sub_s = self.sub_s[b];
        let (k, x) = sub_argument(self.record_offset(i, t), self.bodies[b].n_sub, sub_s);
        let n = self.bodies[b].n_coef;
        let base = (i * self.subs_per_record + self.sub_base[b] + k) * self.n_lanes;
        let lanes = &self.lanes[base..base + n];
        let c = std::array::from_fn(|axis| {
            let mut c = [0.0; MAX_COEFFICIENTS];
            for (c, l) in c.iter_mut().zip(lanes) {
                *c = l[axis];
            }
            c
        });
        (c, n, x, sub_s)
    }

    /// Position (km) and velocity (km/day) of `body` at `t` from record `i`. The derivative
    /// recurrence costs as much as the position's, so callers that need positions only take
    /// [`Self::positions_in_record`].
    ///
    /// The sums are Clenshaw's, degree 0 last ([`crate::math::clenshaw3`], shared with the SPK
    /// and libration readers). Until issue 19's review this reader had its own forward
    /// recurrence (T_j and T_j' by their three-term recurrences, accumulated from degree 0).
    /// Measured on the change (200 000 epochs over each file): the two differ by at most
    /// 7.0e-7 m (Sun), 1.2e-4 m (EMB, 4 ulp of its 1.5e8 km coordinates) and 2.9e-7 m (Moon);
    /// against jplephem Clenshaw is the closer (DE405 Sun 3.1e-5 m against 6.1e-5 m, DE421 Sun
    /// 6.1e-5 against 9.2e-5 m, Moon 1.2e-7 against 1.8e-7 m); every Earth case CSV is
    /// bit-identical, the lunar CC08/CC08A positions move by at most 1.1e-7/8.7e-7 m after 7
    /// days; case 7B costs 0.8 % more instructions (callgrind, 1 800 s).
    #[inline]
    fn eval_record(&self, i: usize, body: Body, t: f64) -> (Vec3, Vec3) {
        let (c, n, x, sub_s) = self.segment(i, body, t);
        let [cx, cy, cz] = [&c[0][..n], &c[1][..n], &c[2][..n]];
        let pos = crate::math::clenshaw3([cx, cy, cz], x);
        let vel = [cx, cy, cz].map(|c| crate::math::clenshaw_derivative(c, x));
        let dxdt_per_day = 2.0 * SECONDS_PER_DAY / sub_s;
        (Vec3::from(pos), Vec3::from(vel) * dxdt_per_day)
    }

    /// Geocentric Sun and Moon positions only (m), as [`Self::geocentric_sun_moon_j2000`].
    #[inline]
    pub fn geocentric_sun_moon_positions_j2000(
        &self,
        tdb_j2000_s: f64,
    ) -> Result<(Vec3, Vec3), EphemerisError> {
        let i = self.record_index(tdb_j2000_s)?;
        let [sun_p, emb_p, moon_p] = self.positions_in_record(i, tdb_j2000_s);
        let earth_share = 1.0 / (1.0 + self.emrat);
        let earth_p = emb_p - moon_p * earth_share;
        Ok(((sun_p - earth_p) * KM_TO_M, moon_p * KM_TO_M))
    }

    /// Moon-centred Sun and Earth positions (m, ICRF/J2000 axes) at `tdb_j2000_s`, for a
    /// Moon-centred integration. With the file's geocentric Moon `m`: Earth = −m, and
    /// Sun − Moon = (Sun − EMB) − m·EMRAT/(1 + EMRAT) (the Moon sits at EMB + m·EMRAT/(1 + EMRAT)):
    /// the two barycentric vectors are differenced first, in km, so nothing of size 1e11 m
    /// meets the small lunar vector until the last addition.
    #[inline]
    pub fn selenocentric_sun_earth_positions_j2000(
        &self,
        tdb_j2000_s: f64,
    ) -> Result<(Vec3, Vec3), EphemerisError> {
        let i = self.record_index(tdb_j2000_s)?;
        let [sun_p, emb_p, moon_p] = self.positions_in_record(i, tdb_j2000_s);
        let moon_share = self.emrat / (1.0 + self.emrat);
        let sun = (sun_p - emb_p) - moon_p * moon_share;
        Ok((sun * KM_TO_M, -moon_p * KM_TO_M))
    }

    /// Geocentric Sun and Moon at `tdb_j2000_s` (TDB seconds since J2000), ICRF/J2000 axes,
    /// metres and metres per second. Earth = EMB − Moon_geo/(1 + EMRAT); Sun_geo = Sun − Earth.
    /// Allocation-free (except when building an error).
    #[inline]
    pub fn geocentric_sun_moon_j2000(&self, tdb_j2000_s: f64) -> Result<SunMoon, EphemerisError> {
        let i = self.record_index(tdb_j2000_s)?;
        let (sun_p, sun_v) = self.eval_record(i, Body::Sun, tdb_j2000_s);
        let (emb_p, emb_v) = self.eval_record(i, Body::EarthMoonBarycenter, tdb_j2000_s);
        let (moon_p, moon_v) = self.eval_record(i, Body::Moon, tdb_j2000_s);
        let earth_share = 1.0 / (1.0 + self.emrat);
        let earth_p = emb_p - moon_p * earth_share;
        let earth_v = emb_v - moon_v * earth_share;
        let v_scale = KM_TO_M / SECONDS_PER_DAY;
        Ok(SunMoon {
            sun_pos_m: (sun_p - earth_p) * KM_TO_M,
            sun_vel_m_s: (sun_v - earth_v) * v_scale,
            moon_pos_m: moon_p * KM_TO_M,
            moon_vel_m_s: moon_v * v_scale,
        })
    }
}

/// Subinterval index and Chebyshev argument x ∈ [−1, 1] at offset `tau` (s) into a record of
/// `n_sub` subintervals of `sub_s` s (an exact multiple of 43 200 s). Truncation is the floor:
/// tau ≥ 0, and a negative rounding residue (or NaN) goes to 0 — the `as usize` conversion's
/// result, through the cheaper signed one.
#[inline(always)]
fn sub_argument(tau: f64, n_sub: usize, sub_s: f64) -> (usize, f64) {
    let k = ((tau / sub_s).max(0.0) as i64 as usize).min(n_sub - 1);
    (k, 2.0 * (tau - k as f64 * sub_s) / sub_s - 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::time::CalendarDate;

    const DE405: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/de405_1990_2060.bin");
    const DE421: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/de421_1990_2050.bin");

    fn de405() -> Ephemeris {
        Ephemeris::load(DE405).expect("load DE405")
    }

    /// TT of the NESC epoch, UTC 2007-11-20 00:00:00 with TAI − UTC = 32 s.
    fn nesc_epoch_tt() -> f64 {
        CalendarDate::NESC_EPOCH.seconds_since_j2000() + 32.0 + 32.184
    }

    #[test]
    fn header_and_constants() {
        let e = de405();
        assert_eq!(e.source(), "DE405");
        assert_eq!(e.denum(), 405.0);
        assert!(
            e.provenance().contains("de405 1997.1"),
            "{}",
            e.provenance()
        );
        assert_eq!(e.window_jd(), (2447888.5, 2473488.5));
        assert_eq!(
            e.layout(Body::Sun),
            BodyLayout {
                n_coef: 11,
                n_sub: 2,
                offset: 2
            }
        );
        assert_eq!(e.layout(Body::Moon).n_sub, 8);
        assert_eq!(e.au_km(), 149_597_870.691);
        assert_eq!(e.emrat(), 81.30056);
        // GM values from the DE405 constants (GMS, GMB, EMRAT, AU).
        assert!((e.gm_sun_m3_s2() / 1.327_124_400_179_87e20 - 1.0).abs() < 1e-14);
        assert!((e.gm_moon_m3_s2() / 4.902_800_582_147_76e12 - 1.0).abs() < 1e-13);
        assert!((e.gm_earth_m3_s2() / 3.986_004_328_969_39e14 - 1.0).abs() < 1e-13);
        let e421 = Ephemeris::load(DE421).expect("load DE421");
        assert_eq!(e421.source(), "DE421");
        assert!((e421.gm_moon_m3_s2() / 4.902_800_076_227_7e12 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn plausible_geometry_at_nesc_epoch() {
        let e = de405();
        let sm = e.geocentric_sun_moon_j2000(nesc_epoch_tt()).unwrap();
        let au_m = e.au_km() * 1e3;
        let rs = sm.sun_pos_m.norm() / au_m;
        assert!(
            (0.98..0.995).contains(&rs),
            "Sun at {rs} au in late November"
        );
        let rm = sm.moon_pos_m.norm();
        assert!((3.56e8..4.07e8).contains(&rm), "Moon at {rm} m");
        // Sun's geocentric speed ≈ 30 km/s, Moon's ≈ 1 km/s.
        assert!((2.9e4..3.1e4).contains(&sm.sun_vel_m_s.norm()));
        assert!((0.9e3..1.1e3).contains(&sm.moon_vel_m_s.norm()));
    }

    #[test]
    fn velocity_is_derivative_of_position_and_continuous_across_records() {
        let e = de405();
        let t0 = nesc_epoch_tt();
        let h = 1.0;
        for t in [t0, t0 + 28_800.0, 1.0e8, -3.0e8, 1.5e9] {
            let a = e.geocentric_sun_moon_j2000(t - h).unwrap();
            let b = e.geocentric_sun_moon_j2000(t + h).unwrap();
            let c = e.geocentric_sun_moon_j2000(t).unwrap();
            let fd_sun = (b.sun_pos_m - a.sun_pos_m) / (2.0 * h);
            let fd_moon = (b.moon_pos_m - a.moon_pos_m) / (2.0 * h);
            assert!(
                (fd_sun - c.sun_vel_m_s).norm() < 1e-4,
                "{}",
                (fd_sun - c.sun_vel_m_s).norm()
            );
            assert!(
                (fd_moon - c.moon_vel_m_s).norm() < 1e-5,
                "{}",
                (fd_moon - c.moon_vel_m_s).norm()
            );
        }
        // At record and subinterval boundaries the two polynomials agree to JPL's fit level.
        let (s, _) = e.window_tdb_j2000_s();
        let mut worst = [0.0f64; 2];
        for i in 1..e.n_records {
            for k in 0..8 {
                let tb = s + i as f64 * e.record_s + k as f64 * e.record_s / 8.0;
                let left = e.eval_record(if k == 0 { i - 1 } else { i }, Body::Moon, tb);
                let right = e.eval_record(i, Body::Moon, tb);
                worst[0] = worst[0].max((left.0 - right.0).norm() * 1e3);
                let ls = e.eval_record(if k == 0 { i - 1 } else { i }, Body::Sun, tb);
                let rs = e.eval_record(i, Body::Sun, tb);
                worst[1] = worst[1].max((ls.0 - rs.0).norm() * 1e3);
            }
        }
        println!(
            "boundary jumps: Moon {:.3e} m, Sun {:.3e} m",
            worst[0], worst[1]
        );
        assert!(worst[0] < 1e-3 && worst[1] < 1e-3, "{worst:?}");
    }

    #[test]
    fn errors_name_the_file_and_the_problem() {
        let e = de405();
        let (s, end) = e.window_tdb_j2000_s();
        assert!(e.geocentric_sun_moon_j2000(s).is_ok());
        assert!(e.geocentric_sun_moon_j2000(end).is_ok());
        let err = e.geocentric_sun_moon_j2000(end + 1.0).unwrap_err();
        let msg = err.to_string();
        assert!(matches!(err, EphemerisError::OutsideWindow { .. }));
        assert!(
            msg.contains("de405_1990_2060.bin") && msg.contains("outside the window"),
            "{msg}"
        );
        assert!(e.geocentric_sun_moon_j2000(f64::NAN).is_err());
        assert!(e.check_covers(s - 1.0, s + 10.0).is_err());
        assert!(e
            .check_covers(nesc_epoch_tt(), nesc_epoch_tt() + 28_800.0)
            .is_ok());

        let bytes = std::fs::read(DE405).unwrap();
        let m = Ephemeris::from_bytes(b"GARBAGE!and more", "x.bin").unwrap_err();
        assert!(matches!(m, EphemerisError::BadMagic { .. }) && m.to_string().contains("x.bin"));
        let t = Ephemeris::from_bytes(&bytes[..bytes.len() - 8], "cut.bin").unwrap_err();
        assert!(matches!(t, EphemerisError::Truncated { .. }), "{t}");
        assert!(t.to_string().contains("cut.bin") && t.to_string().contains("truncated"));
        let t = Ephemeris::from_bytes(&bytes[..100], "short.bin").unwrap_err();
        assert!(
            matches!(t, EphemerisError::Truncated { what: "header", .. }),
            "{t}"
        );
        let mut flipped = bytes.clone();
        flipped[200_000] ^= 1;
        let c = Ephemeris::from_bytes(&flipped, "flip.bin").unwrap_err();
        assert!(matches!(c, EphemerisError::Checksum { .. }), "{c}");
        let mut v3 = bytes.clone();
        v3[8] = 3;
        assert!(matches!(
            Ephemeris::from_bytes(&v3, "v3.bin").unwrap_err(),
            EphemerisError::UnsupportedVersion { found: 3, .. }
        ));
        let io = Ephemeris::load("/nonexistent/de405.bin").unwrap_err();
        assert!(io.to_string().contains("/nonexistent/de405.bin"));
        // A device is refused at once (it used to be read without limit).
        let dev = Ephemeris::load("/dev/zero").unwrap_err().to_string();
        assert!(dev.contains("not a regular file"), "{dev}");
        // Descriptor and record counts that overflow the length arithmetic are errors.
        let mut huge = bytes.clone();
        huge[216..220].copy_from_slice(&u32::MAX.to_le_bytes());
        huge[228..232].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(Ephemeris::from_bytes(&huge, "huge.bin").is_err());
    }

    /// Issue 19's defect: EMRAT edited in a copy of the shipped file, the checksum left as it
    /// was. The reader must refuse it, naming the file and the checksum mismatch (format
    /// version 1 accepted it: its checksum covered the records only).
    #[test]
    fn edited_emrat_with_the_old_checksum_is_refused() {
        let mut b = std::fs::read(DE405).unwrap();
        let emrat = rd_f64(&b, 272);
        assert_eq!(emrat, 81.30056);
        b[272..280].copy_from_slice(&81.3006f64.to_le_bytes());
        let err = refused(&b, "emrat_edited.bin");
        let msg = err.to_string();
        assert!(matches!(err, EphemerisError::Checksum { .. }), "{msg}");
        assert!(
            msg.contains("emrat_edited.bin") && msg.contains("checksum mismatch"),
            "{msg}"
        );
    }

    /// The error of a file that must be refused (without printing the accepted file's records).
    fn refused(b: &[u8], name: &str) -> EphemerisError {
        match Ephemeris::from_bytes(b, name) {
            Ok(_) => panic!("{name} accepted"),
            Err(e) => e,
        }
    }

    /// A sealed file with a non-finite coefficient is refused by the record check, naming the
    /// record and the value's position in it (the first such one).
    #[test]
    fn a_non_finite_coefficient_is_refused_by_record_and_position() {
        use crate::frames::chebyshev_file::{seal, HEADER_LEN};
        let orig = std::fs::read(DE405).unwrap();
        let record_len = crate::frames::chebyshev_file::rd_u32(&orig, 220) as usize;
        for (record, positions, bad) in [
            (0, vec![2], f64::NAN),
            (3, vec![record_len - 1], f64::INFINITY),
            (7, vec![40, 9], f64::NEG_INFINITY),
        ] {
            let mut b = orig.clone();
            for &k in &positions {
                let off = HEADER_LEN + 8 * (record * record_len + k);
                b[off..off + 8].copy_from_slice(&bad.to_le_bytes());
            }
            seal(&mut b);
            let first = positions.iter().min().unwrap();
            match refused(&b, "nan.bin") {
                EphemerisError::BadRecord { index, what, .. } => {
                    assert_eq!(index, record);
                    assert_eq!(what, format!("non-finite value at position {first}"));
                }
                e => panic!("{e}"),
            }
        }
    }

    /// One edit per class of header field, each consistent with the rest of the header (so no
    /// structural check objects), the checksum left as it was: the checksum refuses every one.
    /// Re-sealed (checksum recomputed), the same edit is accepted — so it is the checksum, not
    /// another check, that refuses it — except the moved window, which the record spans catch.
    #[test]
    fn every_header_field_class_is_inside_the_checksum() {
        use crate::frames::chebyshev_file::seal;
        let orig = std::fs::read(DE405).unwrap();
        let put_f64 =
            |b: &mut Vec<u8>, off: usize, v: f64| b[off..off + 8].copy_from_slice(&v.to_le_bytes());
        let put_u32 =
            |b: &mut Vec<u8>, off: usize, v: u32| b[off..off + 4].copy_from_slice(&v.to_le_bytes());
        type Edit = Box<dyn Fn(&mut Vec<u8>)>;
        let scaled = |off: usize| -> Edit {
            Box::new(move |b: &mut Vec<u8>| {
                let v = rd_f64(b, off);
                b[off..off + 8].copy_from_slice(&(v * (1.0 + 1e-12)).to_le_bytes())
            })
        };
        let edits: Vec<(&str, Edit, bool)> = vec![
            ("source name", Box::new(|b| b[20] = b'6'), true),
            ("provenance", Box::new(|b| b[40] ^= 0x20), true),
            (
                "window (moved by one record)",
                Box::new(move |b| {
                    let (s, e) = (rd_f64(b, 192), rd_f64(b, 200));
                    put_f64(b, 192, s + 32.0);
                    put_f64(b, 200, e + 32.0);
                }),
                false,
            ),
            (
                "layout (Sun as 22 coefficients × 1 subinterval)",
                Box::new(move |b| {
                    put_u32(b, 224, 22);
                    put_u32(b, 228, 1);
                }),
                true,
            ),
            ("AU", scaled(264), true),
            ("EMRAT", scaled(272), true),
            ("GMS", scaled(280), true),
            ("GMB", scaled(288), true),
            ("CLIGHT", scaled(296), true),
            ("DENUM", Box::new(move |b| put_f64(b, 304, 406.0)), true),
            (
                "padding after the descriptors",
                Box::new(|b| b[261] = 1),
                true,
            ),
            ("padding after the checksum", Box::new(|b| b[500] = 1), true),
            ("the checksum itself", Box::new(|b| b[315] ^= 0x10), true),
        ];
        for (what, edit, valid_when_sealed) in &edits {
            let mut b = orig.clone();
            edit(&mut b);
            assert_ne!(b, orig, "{what}: no edit");
            let err = refused(&b, "edited.bin");
            let msg = err.to_string();
            assert!(
                matches!(err, EphemerisError::Checksum { .. })
                    && msg.contains("edited.bin")
                    && msg.contains("checksum mismatch"),
                "{what}: {msg}"
            );
            seal(&mut b);
            let resealed = Ephemeris::from_bytes(&b, "resealed.bin");
            if *valid_when_sealed {
                assert!(resealed.is_ok(), "{what}: {:?}", resealed.err());
            } else {
                let err = refused(&b, "resealed.bin");
                assert!(
                    matches!(err, EphemerisError::BadRecord { index: 0, .. }),
                    "{what}: {err}"
                );
            }
        }
        // The fields checked before the checksum: magic, version, header length.
        let mut b = orig.clone();
        b[3] = b'X';
        let err = refused(&b, "magic.bin");
        assert!(matches!(err, EphemerisError::BadMagic { .. }), "{err}");
        let mut b = orig.clone();
        b[13] = 1; // 256 instead of 512
        let err = refused(&b, "hlen.bin");
        assert!(err.to_string().contains("header length"), "{err}");
        // A version-1 file (the old format) is refused with the way out.
        let mut b = orig.clone();
        b[8..12].copy_from_slice(&1u32.to_le_bytes());
        let msg = Ephemeris::from_bytes(&b, "old.bin")
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("old.bin")
                && msg.contains("version 1")
                && msg.contains("regenerate")
                && msg.contains("scripts/extract_ephemeris.py"),
            "{msg}"
        );
    }

    /// CSV rows: t_tdb_j2000_s, sun x y z (m), moon x y z (m), sun vx vy vz, moon vx vy vz (m/s).
    fn compare_csv(
        e: &Ephemeris,
        csv_path: &str,
        pos_tol_m: f64,
        vel_tol_m_s: f64,
    ) -> (f64, f64, f64, f64, usize) {
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_path(csv_path)
            .expect("open csv");
        let (mut ds, mut dm, mut dvs, mut dvm) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut n = 0;
        for rec in rdr.records() {
            let rec = rec.expect("csv row");
            let v: Vec<f64> = rec
                .iter()
                .map(|s| s.trim().parse::<f64>().expect("number"))
                .collect();
            assert_eq!(v.len(), 13, "row {n} of {csv_path}");
            let sm = e.geocentric_sun_moon_j2000(v[0]).unwrap();
            ds = ds.max((sm.sun_pos_m - Vec3::new(v[1], v[2], v[3])).amax());
            dm = dm.max((sm.moon_pos_m - Vec3::new(v[4], v[5], v[6])).amax());
            dvs = dvs.max((sm.sun_vel_m_s - Vec3::new(v[7], v[8], v[9])).amax());
            dvm = dvm.max((sm.moon_vel_m_s - Vec3::new(v[10], v[11], v[12])).amax());
            n += 1;
        }
        println!(
            "{csv_path}: {n} epochs, max |Δ| Sun {ds:.3e} m, Moon {dm:.3e} m, Sun vel {dvs:.3e} m/s, Moon vel {dvm:.3e} m/s"
        );
        assert!(n >= 20);
        assert!(
            ds < pos_tol_m && dm < pos_tol_m,
            "position differences {ds} {dm}"
        );
        assert!(
            dvs < vel_tol_m_s && dvm < vel_tol_m_s,
            "velocity differences {dvs} {dvm}"
        );
        (ds, dm, dvs, dvm, n)
    }

    #[test]
    fn agrees_with_jplephem_de405() {
        let csv = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/ephemeris_jplephem_de405.csv"
        );
        compare_csv(&de405(), csv, 1e-3, 1e-9);
    }

    #[test]
    fn agrees_with_jpl_spk_de421() {
        let csv = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/ephemeris_jplephem_de421.csv"
        );
        let e = Ephemeris::load(DE421).expect("load DE421");
        compare_csv(&e, csv, 1e-3, 1e-9);
    }

    /// TDB − TT, seconds, from the two leading periodic terms (Fairhead & Bretagnon).
    fn tdb_minus_tt_s(tt_j2000_s: f64) -> f64 {
        let d = tt_j2000_s / SECONDS_PER_DAY;
        let g = (357.53 + 0.985_600_28 * d).to_radians();
        0.001_657 * g.sin() + 0.000_014 * (2.0 * g).sin()
    }

    #[test]
    fn tt_as_tdb_effect() {
        // Position error of evaluating the ephemeris at TT instead of TDB, and its effect on the
        // tidal acceleration on a 6 800 km orbit.
        let e = de405();
        let t_nesc = nesc_epoch_tt();
        let (s, end) = e.window_tdb_j2000_s();
        let mut worst = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut at_nesc = (0.0, 0.0);
        let r_sat = Vec3::new(-4_292_653.41, 955_168.47, 5_139_356.57);
        let n = 2000;
        for i in 0..=n {
            let t = if i == n {
                t_nesc
            } else {
                s + 86_400.0 + (end - s - 2.0 * 86_400.0) * i as f64 / n as f64
            };
            let tt = e.geocentric_sun_moon_j2000(t).unwrap();
            let tdb = e.geocentric_sun_moon_j2000(t + tdb_minus_tt_s(t)).unwrap();
            let ds = (tt.sun_pos_m - tdb.sun_pos_m).norm();
            let dm = (tt.moon_pos_m - tdb.moon_pos_m).norm();
            let das = (crate::environment::third_body::third_body_accel(
                &r_sat,
                &tt.sun_pos_m,
                e.gm_sun_m3_s2(),
            ) - crate::environment::third_body::third_body_accel(
                &r_sat,
                &tdb.sun_pos_m,
                e.gm_sun_m3_s2(),
            ))
            .norm();
            let dam = (crate::environment::third_body::third_body_accel(
                &r_sat,
                &tt.moon_pos_m,
                e.gm_moon_m3_s2(),
            ) - crate::environment::third_body::third_body_accel(
                &r_sat,
                &tdb.moon_pos_m,
                e.gm_moon_m3_s2(),
            ))
            .norm();
            worst = (
                worst.0.max(ds),
                worst.1.max(dm),
                worst.2.max(das),
                worst.3.max(dam),
            );
            if i == n {
                at_nesc = (ds, dm);
            }
        }
        println!(
            "TT-as-TDB: max Sun {:.2} m, Moon {:.3} m; at NESC epoch Sun {:.2} m, Moon {:.3} m; max Δa Sun {:.2e}, Moon {:.2e} m/s²",
            worst.0, worst.1, at_nesc.0, at_nesc.1, worst.2, worst.3
        );
        assert!(worst.0 < 55.0 && worst.1 < 2.0);
        assert!(worst.2 < 1e-15 && worst.3 < 1e-14);
    }

    #[test]
    fn subinterval_index_is_the_unsigned_conversion() {
        // The signed conversion after max(0) gives `as usize`'s index for every quotient:
        // negative residues, NaN, the edges, beyond 2^63 and infinity.
        let sub_s = 1_382_400.0;
        let mut taus = vec![
            -0.0,
            0.0,
            -1e-9,
            -sub_s,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        taus.extend([1e19, 1e25, 9.3e18].map(|q| q * sub_s));
        for k in 0..=8 {
            let t = k as f64 * sub_s;
            taus.extend([
                t,
                f64::from_bits(t.to_bits() + 1),
                t - 1e-6,
                t + 0.5 * sub_s,
            ]);
        }
        for n_sub in [1, 2, 8] {
            for &tau in &taus {
                let (k, _) = sub_argument(tau, n_sub, sub_s);
                assert_eq!(k, ((tau / sub_s) as usize).min(n_sub - 1), "tau {tau}");
            }
        }
    }

    #[test]
    fn positions_only_path_equals_the_full_evaluation() {
        // The positions-only evaluation must give the per-body evaluation's values
        // exactly, in every subinterval (Moon: 8 per record) and at their edges.
        let e = de405();
        let (s, _) = e.window_tdb_j2000_s();
        let mut n = 0;
        for i in (0..e.n_records).step_by(7) {
            for f in 0..=64 {
                let t = s + i as f64 * e.record_s + f as f64 * e.record_s / 64.0;
                let Ok(sm) = e.geocentric_sun_moon_j2000(t) else {
                    continue; // past the window's end
                };
                let (sun, moon) = e.geocentric_sun_moon_positions_j2000(t).unwrap();
                assert_eq!((sun, moon), (sm.sun_pos_m, sm.moon_pos_m), "t = {t}");
                n += 1;
            }
        }
        assert!(n > 5_000, "{n} epochs");
    }

    /// The shared loader checks a file once for the same path and bytes; a corrupted copy
    /// under the same path is read, refused by its checksum, and not kept.
    #[test]
    fn shared_loader_reuses_only_identical_files() {
        let dir = std::env::temp_dir().join(format!("sixdof-eph-shared-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("de405.bin");
        let good = std::fs::read(DE405).unwrap();
        std::fs::write(&path, &good).unwrap();
        let a = Ephemeris::load_shared(&path).unwrap();
        let b = Ephemeris::load_shared(&path).unwrap();
        assert!(Arc::ptr_eq(&a, &b), "same bytes: one parse");
        let t = 3.0e8;
        assert_eq!(
            a.geocentric_sun_moon_positions_j2000(t).unwrap(),
            Ephemeris::load(DE405)
                .unwrap()
                .geocentric_sun_moon_positions_j2000(t)
                .unwrap()
        );
        let mut bad = good.clone();
        let k = bad.len() / 2;
        bad[k] ^= 1;
        std::fs::write(&path, &bad).unwrap();
        let e = Ephemeris::load_shared(&path).unwrap_err().to_string();
        assert!(e.contains("checksum"), "{e}");
        std::fs::write(&path, &good).unwrap();
        assert!(Arc::ptr_eq(&a, &Ephemeris::load_shared(&path).unwrap()));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
