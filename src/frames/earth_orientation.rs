//! Earth orientation: IAU-1976 precession, IAU-1980 nutation, apparent sidereal rotation and
//! optional polar motion, as pure functions, plus a cached evaluator with the reference's
//! scheduling.
//!
//! # Frames and composition
//!
//! `t_j2000_to_fixed = t_pef_to_fixed · t_tod_to_fixed · t_mod_to_tod · t_j2000_to_mod`, where
//! (passive rotations of [`crate::math`]):
//! * precession `t_j2000_to_mod = R3(−z) R2(θ) R3(−ζ)` (IAU-1976 angles, TT centuries);
//! * nutation `t_mod_to_tod = R1(−ε_true) R3(−Δψ) R1(ε_mean)`, `ε_true = ε_mean + Δε`;
//! * rotation `t_tod_to_fixed = R3(GAST)`;
//! * polar motion (off by default) `t_pef_to_fixed = R1(−y_p) R2(−x_p)`.
//!
//! The reference (JEOD `RNPJ2000`) stores each factor as the transpose of these
//! (`PJ2000 = t_j2000_to_modᵀ`, `NJ2000 = t_mod_to_todᵀ`, `RJ2000 = t_tod_to_fixedᵀ`), so that its
//! logged J2000→fixed matrix is `Rᵀ·Nᵀ·Pᵀ`.
//!
//! # Formulation, and what the reference rows showed
//!
//! Established against every row of `tests/data/RUN_6B_rnp_rows.csv` (see the tests, which also
//! print the residual of each rejected alternative):
//! * Nutation: the 106-term IAU-1980 series (`data/iau1980_nutation.csv`), Delaunay arguments from
//!   the IAU-1980 polynomials, time argument Julian centuries of **TT** since J2000 (TT and TDB
//!   differ by < 1.7 ms, i.e. < 1e-13 rad here — not separable, and the reference's interface
//!   passes TT). Δψ and Δε agree to ~2e-18 rad.
//! * Mean obliquity: IAU-1976, `84381.448″ − 46.8150″T − 0.00059″T² + 0.001813″T³`.
//! * Equation of the equinoxes: `Δψ·cos(ε_true)` — **true** obliquity and **no** 1994 Ω terms.
//!   With `cos ε_mean` the residual is 4.8e-10 rad; the Ω terms (0.00264″ sin Ω + …) would add
//!   ~1e-8 rad. With `ε_true` it agrees to ~1e-18 rad.
//! * GMST: IAU-1982 polynomial in **UT1 alone** (no TT/UT1 split; a split would shift GMST by
//!   ~0.18 s ≈ 1.3e-5 rad), in the day form of the Astronomical Almanac used by the reference,
//!   `GMST(days) = 0.7790572733 + 1.002737909350795 d + 8.0775e-16 d² − 1.5e-24 d³`, d = UT1 days
//!   since JD 2451545.0 UT1. The constant matters at our tolerance: the exact IAU-1982 value
//!   24110.54841 s + 12 h = 0.779057273264 d gives a 2.45e-10 rad GAST residual and the
//!   Almanac's 18.697374558 h gives 3.3e-10; 0.7790572733 d gives 1.8e-11.
//!   That last residual is the reference's own time arithmetic: it carries UT1 as a single-f64
//!   truncated Julian date (ulp ≈ 1.6e-7 s). Replaying that arithmetic reproduces its GAST to
//!   6e-12; we keep exact seconds since J2000 instead (see [`crate::frames::time`]).
//! * GAST = GMST + equation of the equinoxes, reduced to [0, 2π).
//!
//! # Scheduling
//!
//! The reference refreshes precession/nutation every 60 s of simulation time (at step starts
//! that are multiples of 60 s) and recomputes the sidereal angle at every derivative call, using
//! the equation of the equinoxes of the last nutation refresh. [`EarthOrientation`] with
//! [`RnpMode::ReferenceCompatible`] reproduces that; [`RnpMode::Continuous`] evaluates everything
//! at the requested time.

use crate::frames::time::{julian_centuries, TimeModel, SECONDS_PER_DAY};
use crate::math::{floor_f64, rot_x, rot_y, rot_z, Mat3, Vec3};
use std::f64::consts::TAU;
use std::sync::OnceLock;

/// Earth rotation rate (rad/s) used by the reference for the planet-fixed frame and the
/// co-rotating atmosphere.
pub const EARTH_ROTATION_RATE_RAD_S: f64 = 7.292115146706388e-5;

/// Angular velocity of the Earth-fixed frame with respect to inertial, in fixed axes (rad/s).
pub const W_EARTH_FIXED_RAD_S: Vec3 = Vec3::new(0.0, 0.0, EARTH_ROTATION_RATE_RAD_S);

/// Arcseconds to radians.
pub const ARCSEC_TO_RAD: f64 = std::f64::consts::PI / 648_000.0;

/// Arcseconds in a full revolution.
const ARCSEC_PER_REV: f64 = 1_296_000.0;

/// Default precession/nutation refresh interval of the reference runs (s of simulation time).
pub const REFERENCE_PN_INTERVAL_S: f64 = 60.0;

// ---------------------------------------------------------------------------------------------
// Nutation table
// ---------------------------------------------------------------------------------------------

/// One term of the IAU-1980 nutation series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NutationTerm {
    /// Multipliers of the Delaunay arguments (l, l', F, D, Ω).
    pub multipliers: [f64; 5],
    /// Longitude amplitude and its rate: Δψ term = (a + b·T)·sin(arg), units of 1e-4″ (per century).
    pub dpsi: [f64; 2],
    /// Obliquity amplitude and its rate: Δε term = (c + d·T)·cos(arg), units of 1e-4″.
    pub deps: [f64; 2],
}

/// Number of terms of the IAU-1980 series.
pub const IAU1980_TERM_COUNT: usize = 106;

/// A malformed line of the nutation table.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NutationTableError {
    #[error(
        "nutation table line {line}: expected 9 comma-separated fields, found {found}: '{text}'"
    )]
    FieldCount {
        line: usize,
        found: usize,
        text: String,
    },
    #[error("nutation table line {line}: field {field} '{value}' is not a number")]
    Number {
        line: usize,
        field: usize,
        value: String,
    },
    #[error("nutation table: expected {expected} terms, found {found}")]
    TermCount { expected: usize, found: usize },
}

/// Parse the nutation table text: `#` comment lines, one header line, then one line per term
/// `l,lp,F,D,Om,dpsi,dpsi_t,deps,deps_t`. Line numbers in errors are 1-based.
pub fn parse_nutation_table(text: &str) -> Result<Vec<NutationTerm>, NutationTableError> {
    let mut terms = Vec::with_capacity(IAU1980_TERM_COUNT);
    let mut header_seen = false;
    for (idx, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if !header_seen {
            header_seen = true;
            // The header names the columns; anything numeric here would be a lost term.
            if line
                .split(',')
                .next()
                .is_some_and(|f| f.trim().parse::<f64>().is_err())
            {
                continue;
            }
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != 9 {
            return Err(NutationTableError::FieldCount {
                line: idx + 1,
                found: fields.len(),
                text: line.to_string(),
            });
        }
        let mut v = [0.0; 9];
        for (k, f) in fields.iter().enumerate() {
            v[k] = f.parse::<f64>().map_err(|_| NutationTableError::Number {
                line: idx + 1,
                field: k + 1,
                value: f.to_string(),
            })?;
        }
        terms.push(NutationTerm {
            multipliers: [v[0], v[1], v[2], v[3], v[4]],
            dpsi: [v[5], v[6]],
            deps: [v[7], v[8]],
        });
    }
    if terms.len() != IAU1980_TERM_COUNT {
        return Err(NutationTableError::TermCount {
            expected: IAU1980_TERM_COUNT,
            found: terms.len(),
        });
    }
    Ok(terms)
}

/// The embedded IAU-1980 table, parsed once. The file is part of the build, so a parse failure is
/// a defect of the shipped data (the unit tests parse it).
pub fn iau1980_terms() -> &'static [NutationTerm] {
    static TERMS: OnceLock<Vec<NutationTerm>> = OnceLock::new();
    TERMS.get_or_init(|| {
        parse_nutation_table(include_str!("../../data/iau1980_nutation.csv"))
            .unwrap_or_else(|e| panic!("embedded data/iau1980_nutation.csv: {e}"))
    })
}

// ---------------------------------------------------------------------------------------------
// Precession, nutation, sidereal time
// ---------------------------------------------------------------------------------------------

/// IAU-1976 precession angles (ζ, θ, z) in radians at `t` TT centuries since J2000.
pub fn precession_angles_rad(t: f64) -> (f64, f64, f64) {
    let zeta = ((0.017998 * t + 0.30188) * t + 2306.2181) * t;
    let theta = ((-0.041833 * t - 0.42665) * t + 2004.3109) * t;
    let z = ((0.018203 * t + 1.09468) * t + 2306.2181) * t;
    (
        zeta * ARCSEC_TO_RAD,
        theta * ARCSEC_TO_RAD,
        z * ARCSEC_TO_RAD,
    )
}

/// IAU-1976 precession matrix J2000 → mean of date.
pub fn precession_t_j2000_to_mod(t: f64) -> Mat3 {
    let (zeta, theta, z) = precession_angles_rad(t);
    rot_z(-z) * rot_y(theta) * rot_z(-zeta)
}

/// IAU-1976 mean obliquity of the ecliptic (rad) at `t` TT centuries since J2000.
pub fn mean_obliquity_rad(t: f64) -> f64 {
    (((0.001813 * t - 0.00059) * t - 46.8150) * t + 84381.448) * ARCSEC_TO_RAD
}

/// IAU-1980 Delaunay arguments (l, l', F, D, Ω) in radians, reduced to [0, 2π), at `t` TT
/// centuries. Polynomials in arcseconds; the whole revolutions per century are kept apart so the
/// reduction loses nothing.
pub fn delaunay_arguments_rad(t: f64) -> [f64; 5] {
    // (constant ″, revolutions per century, ″ per century, ″ T², ″ T³)
    const POLY: [[f64; 5]; 5] = [
        [485_866.733, 1325.0, 715_922.633, 31.310, 0.064], // l, Moon mean anomaly
        [1_287_099.804, 99.0, 1_292_581.224, -0.577, -0.012], // l', Sun mean anomaly
        [335_778.877, 1342.0, 295_263.137, -13.257, 0.011], // F = L − Ω
        [1_072_261.307, 1236.0, 1_105_601.328, -6.891, 0.019], // D, elongation
        [450_160.280, -5.0, -482_890.539, 7.455, 0.008],   // Ω, Moon's node
    ];
    let mut out = [0.0; 5];
    for (o, c) in out.iter_mut().zip(POLY.iter()) {
        let revs = (c[1] * t).rem_euclid(1.0) * ARCSEC_PER_REV;
        let arcsec = c[0] + revs + ((c[4] * t + c[3]) * t + c[2]) * t;
        *o = arcsec.rem_euclid(ARCSEC_PER_REV) * ARCSEC_TO_RAD;
    }
    out
}

/// IAU-1980 nutation (Δψ, Δε) in radians at `t` TT centuries since J2000.
pub fn nutation_angles_rad(t: f64) -> (f64, f64) {
    let a = delaunay_arguments_rad(t);
    let (mut dpsi, mut deps) = (0.0, 0.0);
    for term in iau1980_terms() {
        let m = &term.multipliers;
        let arg = m[0] * a[0] + m[1] * a[1] + m[2] * a[2] + m[3] * a[3] + m[4] * a[4];
        let (s, c) = arg.sin_cos();
        dpsi += (term.dpsi[0] + term.dpsi[1] * t) * s;
        deps += (term.deps[0] + term.deps[1] * t) * c;
    }
    (dpsi * 1e-4 * ARCSEC_TO_RAD, deps * 1e-4 * ARCSEC_TO_RAD)
}

/// Precession and nutation state at one TT instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrecessionNutation {
    /// TT seconds since J2000 at which this state was evaluated.
    pub tt_j2000_s: f64,
    /// Precession: J2000 → mean equator and equinox of date.
    pub t_j2000_to_mod: Mat3,
    /// Nutation: mean of date → true equator and equinox of date.
    pub t_mod_to_tod: Mat3,
    /// Nutation in longitude Δψ (rad).
    pub dpsi_rad: f64,
    /// Nutation in obliquity Δε (rad).
    pub deps_rad: f64,
    /// Mean obliquity ε_mean (rad).
    pub eps_mean_rad: f64,
    /// Equation of the equinoxes Δψ·cos(ε_mean + Δε) (rad of rotation; the reference logs it in
    /// seconds of time: divide by [`RAD_PER_SECOND_OF_TIME`]).
    pub eq_equinox_rad: f64,
}

/// Radians of Earth rotation angle per second of sidereal time (15″).
pub const RAD_PER_SECOND_OF_TIME: f64 = 15.0 * ARCSEC_TO_RAD;

impl PrecessionNutation {
    /// True obliquity ε_mean + Δε (rad).
    pub fn eps_true_rad(&self) -> f64 {
        self.eps_mean_rad + self.deps_rad
    }
    /// J2000 → true of date (`t_mod_to_tod · t_j2000_to_mod`).
    pub fn t_j2000_to_tod(&self) -> Mat3 {
        self.t_mod_to_tod * self.t_j2000_to_mod
    }
}

/// Precession, nutation, obliquity and equation of the equinoxes at `tt_j2000_s` (TT seconds since
/// J2000). Evaluates the 106-term series: ~2 µs; cache it (see [`EarthOrientation`]).
pub fn precession_nutation(tt_j2000_s: f64) -> PrecessionNutation {
    let t = julian_centuries(tt_j2000_s);
    let (dpsi, deps) = nutation_angles_rad(t);
    let eps_mean = mean_obliquity_rad(t);
    let eps_true = eps_mean + deps;
    PrecessionNutation {
        tt_j2000_s,
        t_j2000_to_mod: precession_t_j2000_to_mod(t),
        t_mod_to_tod: rot_x(-eps_true) * rot_z(-dpsi) * rot_x(eps_mean),
        dpsi_rad: dpsi,
        deps_rad: deps,
        eps_mean_rad: eps_mean,
        eq_equinox_rad: dpsi * eps_true.cos(),
    }
}

/// GMST day fraction at 0 of the UT1 count (Astronomical Almanac day form of IAU-1982, as the
/// reference; see the module documentation for why this constant and not 24110.54841 s + 12 h).
const GMST_DAYS_AT_J2000: f64 = 0.7790572733;
/// Sidereal days per UT1 day, minus one.
const GMST_EXTRA_RATE: f64 = 0.002737909350795;
const GMST_D2: f64 = 8.0775e-16;
const GMST_D3: f64 = -1.5e-24;

/// Greenwich mean sidereal angle (rad, in [0, 2π)), IAU-1982 in UT1 only.
pub fn gmst_rad(ut1_j2000_s: f64) -> f64 {
    // Whole UT1 days are whole turns of the "1 ×" term: drop them exactly before the polynomial.
    let whole_days = floor_f64(ut1_j2000_s / SECONDS_PER_DAY);
    let day_fraction = (ut1_j2000_s - whole_days * SECONDS_PER_DAY) / SECONDS_PER_DAY;
    let d = whole_days + day_fraction;
    let turns =
        GMST_DAYS_AT_J2000 + day_fraction + ((GMST_D3 * d + GMST_D2) * d + GMST_EXTRA_RATE) * d;
    (turns - floor_f64(turns)) * TAU
}

/// Sidereal rotation: GAST = GMST(UT1) + equation of the equinoxes of `pn`, and the matrix
/// true of date → Earth-fixed (pseudo-Earth-fixed when polar motion is on). The reference's
/// IAU-1982 GMST is a function of UT1 alone (no TT part).
pub fn earth_rotation(pn: &PrecessionNutation, ut1_j2000_s: f64) -> (f64, Mat3) {
    let gast = gast_rad(pn, ut1_j2000_s);
    (gast, rot_z(gast))
}

/// GAST = GMST(UT1) + the equation of the equinoxes of `pn`, reduced to [0, 2π) (rad).
fn gast_rad(pn: &PrecessionNutation, ut1_j2000_s: f64) -> f64 {
    let g = gmst_rad(ut1_j2000_s) + pn.eq_equinox_rad;
    if g < 0.0 {
        g + TAU
    } else if g >= TAU {
        g - TAU
    } else {
        g
    }
}

/// Pole coordinates for the optional polar-motion rotation (rad).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PolarMotion {
    pub x_p_rad: f64,
    pub y_p_rad: f64,
}

impl PolarMotion {
    /// Pseudo-Earth-fixed (TIRS) → Earth-fixed (ITRS): `R1(−y_p)·R2(−x_p)` (IERS convention, the
    /// transpose of W = R2(x_p)·R1(y_p); s′ neglected).
    pub fn t_pef_to_fixed(&self) -> Mat3 {
        rot_x(-self.y_p_rad) * rot_y(-self.x_p_rad)
    }
}

/// Full J2000 → Earth-fixed matrix at one instant, without polar motion (the reference's setting).
pub fn t_j2000_to_fixed(tt_j2000_s: f64, ut1_j2000_s: f64) -> Mat3 {
    let pn = precession_nutation(tt_j2000_s);
    let (_, t_tod_to_fixed) = earth_rotation(&pn, ut1_j2000_s);
    t_tod_to_fixed * pn.t_j2000_to_tod()
}

// ---------------------------------------------------------------------------------------------
// Scheduled evaluator
// ---------------------------------------------------------------------------------------------

/// When precession/nutation are re-evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RnpMode {
    /// As the reference: precession/nutation (and the equation of the equinoxes) refreshed at
    /// simulation times that are multiples of `pn_interval_s`; GAST recomputed at every call.
    ReferenceCompatible { pn_interval_s: f64 },
    /// Everything evaluated at the requested time (a nutation series per call).
    Continuous,
}

impl RnpMode {
    /// The reference's schedule: 60 s precession/nutation refresh.
    pub const fn reference() -> Self {
        RnpMode::ReferenceCompatible {
            pn_interval_s: REFERENCE_PN_INTERVAL_S,
        }
    }
}

impl Default for RnpMode {
    fn default() -> Self {
        Self::reference()
    }
}

/// Cached precession/nutation state, owned by the caller (e.g. the Simulation) and passed to
/// [`EarthOrientation::evaluate`]. Start with `PnCache::default()` (empty).
#[derive(Debug, Clone, Default)]
pub struct PnCache {
    entry: Option<PnEntry>,
    refreshes: u64,
}

#[derive(Debug, Clone, Copy)]
struct PnEntry {
    pn_t_sim: f64,
    pn: PrecessionNutation,
    t_j2000_to_tod: Mat3,
    /// The angle-free terms of `rot_z(gast) · t_j2000_to_tod` (row j of the product is
    /// `(R_j0·A_0k + R_j1·A_1k) + R_j2·A_2k` with `R_02 = R_12 = R_20 = R_21 = 0`, `R_22 = 1`):
    /// `0·A_2k`, the last term of rows 0 and 1, and the whole of row 2,
    /// `(0·A_0k + 0·A_1k) + A_2k`. The same operations as the full product, done once per
    /// refresh instead of at every call.
    zero_a2: [f64; 3],
    row2: [f64; 3],
}

impl PnEntry {
    fn new(pn_t_sim: f64, pn: PrecessionNutation) -> Self {
        let a = pn.t_j2000_to_tod();
        Self {
            pn_t_sim,
            pn,
            t_j2000_to_tod: a,
            zero_a2: std::array::from_fn(|k| 0.0 * a[(2, k)]),
            row2: std::array::from_fn(|k| (0.0 * a[(0, k)] + 0.0 * a[(1, k)]) + a[(2, k)]),
        }
    }

    /// `rot_z(gast) · t_j2000_to_tod` from `(sin gast, cos gast)`, bit for bit the product.
    fn t_j2000_to_pef(&self, (s, c): (f64, f64)) -> Mat3 {
        let a = &self.t_j2000_to_tod;
        let z = &self.zero_a2;
        Mat3::new(
            (c * a[(0, 0)] + s * a[(1, 0)]) + z[0],
            (c * a[(0, 1)] + s * a[(1, 1)]) + z[1],
            (c * a[(0, 2)] + s * a[(1, 2)]) + z[2],
            (-s * a[(0, 0)] + c * a[(1, 0)]) + z[0],
            (-s * a[(0, 1)] + c * a[(1, 1)]) + z[1],
            (-s * a[(0, 2)] + c * a[(1, 2)]) + z[2],
            self.row2[0],
            self.row2[1],
            self.row2[2],
        )
    }
}

impl PnCache {
    /// The cached state and the simulation time it was evaluated at, if any.
    pub fn current(&self) -> Option<(f64, &PrecessionNutation)> {
        self.entry.as_ref().map(|e| (e.pn_t_sim, &e.pn))
    }
    /// Number of nutation-series evaluations performed through this cache.
    pub fn refreshes(&self) -> u64 {
        self.refreshes
    }
    /// Forget the cached state (e.g. after a time reset).
    pub fn clear(&mut self) {
        self.entry = None;
    }
}

/// Earth orientation at one call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthAttitude {
    /// J2000 → Earth-fixed (`v_fixed = T · v_J2000`).
    pub t_j2000_to_fixed: Mat3,
    /// Greenwich apparent sidereal angle (rad, [0, 2π)).
    pub gast_rad: f64,
}

/// Earth orientation evaluator: time model, schedule and optional polar motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarthOrientation {
    pub time: TimeModel,
    pub mode: RnpMode,
    /// `None` (default, as the reference runs): fixed = pseudo-Earth-fixed.
    pub polar_motion: Option<PolarMotion>,
}

impl EarthOrientation {
    pub fn new(time: TimeModel, mode: RnpMode) -> Self {
        Self {
            time,
            mode,
            polar_motion: None,
        }
    }

    pub fn with_polar_motion(mut self, pm: PolarMotion) -> Self {
        self.polar_motion = Some(pm);
        self
    }

    /// Simulation time at which precession/nutation apply for a call whose scheduling time is
    /// `t_sim`: the last multiple of the interval (ReferenceCompatible) or `t_sim` itself.
    /// A relative 1e-9 slack absorbs round-off in accumulated simulation times.
    pub fn pn_epoch_t_sim(&self, t_sim: f64) -> f64 {
        match self.mode {
            RnpMode::ReferenceCompatible { pn_interval_s } => {
                floor_f64((t_sim / pn_interval_s) + 1e-9) * pn_interval_s
            }
            RnpMode::Continuous => t_sim,
        }
    }

    /// Orientation at `t_sim`, refreshing `cache` only when the precession/nutation epoch changes.
    /// With a valid cache this costs one GMST and a 3×3 product (no nutation series).
    pub fn evaluate(&self, t_sim: f64, cache: &mut PnCache) -> EarthAttitude {
        self.evaluate_in_step(t_sim, t_sim, cache)
    }

    /// Brings `cache` to the precession–nutation of a step starting at `t_sim_step_start`
    /// (the reference's scheduled refresh) without computing the sidereal rotation.
    pub fn refresh_pn(&self, t_sim_step_start: f64, cache: &mut PnCache) {
        self.refresh_pn_at_epoch(self.pn_epoch_t_sim(t_sim_step_start), cache);
    }

    /// [`Self::refresh_pn`] for a step whose [`Self::pn_epoch_t_sim`] the caller holds.
    pub fn refresh_pn_at_epoch(&self, step_pn_epoch: f64, cache: &mut PnCache) {
        Self::refresh(self, step_pn_epoch, cache);
    }

    /// The check inlined (every derivative call makes it), the refresh not (once per 60 s).
    #[inline]
    fn refresh<'c>(&self, pn_t_sim: f64, cache: &'c mut PnCache) -> &'c PnEntry {
        let valid = matches!(&cache.entry, Some(e) if e.pn_t_sim == pn_t_sim);
        if !valid {
            self.refill(pn_t_sim, cache);
        }
        cache.entry.as_ref().expect("cache filled above")
    }

    #[inline(never)]
    fn refill(&self, pn_t_sim: f64, cache: &mut PnCache) {
        let pn = precession_nutation(self.time.tt_j2000_s(pn_t_sim));
        cache.entry = Some(PnEntry::new(pn_t_sim, pn));
        cache.refreshes += 1;
    }

    /// As [`Self::evaluate`] for a derivative call at `t_sim` inside the integration step that
    /// starts at `t_sim_step_start`. The reference refreshes precession/nutation as a scheduled
    /// job at step starts, so its last RK stage of the step *ending* on a 60-s boundary still
    /// uses the previous state; passing the step start reproduces that exactly. (The difference
    /// is ≤ ~1e-10 rad for one stage.) In Continuous mode the step start is ignored.
    pub fn evaluate_in_step(
        &self,
        t_sim: f64,
        t_sim_step_start: f64,
        cache: &mut PnCache,
    ) -> EarthAttitude {
        self.evaluate_at_epoch(t_sim, self.pn_epoch_t_sim(t_sim_step_start), cache)
    }

    /// [`Self::evaluate_in_step`] with the step's [`Self::pn_epoch_t_sim`] held by the caller
    /// (it is the same for every call of a step).
    #[inline(always)]
    pub fn evaluate_at_epoch(
        &self,
        t_sim: f64,
        step_pn_epoch: f64,
        cache: &mut PnCache,
    ) -> EarthAttitude {
        let pn_t_sim = match self.mode {
            RnpMode::Continuous => t_sim,
            RnpMode::ReferenceCompatible { .. } => step_pn_epoch,
        };
        let entry = Self::refresh(self, pn_t_sim, cache);
        let gast_rad = gast_rad(&entry.pn, self.time.ut1_j2000_s(t_sim));
        let t_j2000_to_pef = entry.t_j2000_to_pef(gast_rad.sin_cos());
        let t_j2000_to_fixed = match &self.polar_motion {
            Some(pm) => pm.t_pef_to_fixed() * t_j2000_to_pef,
            None => t_j2000_to_pef,
        };
        EarthAttitude {
            t_j2000_to_fixed,
            gast_rad,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::max_abs_diff;
    use std::collections::HashMap;

    const TOL: f64 = 1e-10;

    use crate::reference::refdata::RefRows as Rows;

    fn nesc_time() -> TimeModel {
        TimeModel::nesc()
    }

    /// Signed angle difference wrapped to (−π, π].
    fn angle_diff(a: f64, b: f64) -> f64 {
        let d = (a - b).rem_euclid(TAU);
        if d > std::f64::consts::PI {
            d - TAU
        } else {
            d
        }
    }

    #[derive(Default)]
    struct Max(HashMap<&'static str, f64>);
    impl Max {
        fn put(&mut self, k: &'static str, v: f64) {
            let e = self.0.entry(k).or_insert(0.0);
            *e = e.max(v.abs());
        }
        fn get(&self, k: &str) -> f64 {
            self.0[k]
        }
    }

    /// The per-call product with its angle-free terms done at the refresh is the full
    /// `rot_z(gast) · t_j2000_to_tod`, bit for bit, in both schedulings.
    #[test]
    fn hoisted_rotation_product_is_the_full_product() {
        for mode in [RnpMode::reference(), RnpMode::Continuous] {
            let eo = EarthOrientation::new(nesc_time(), mode);
            let mut cache = PnCache::default();
            for k in 0..3000 {
                let t = k as f64 * 9.71;
                let e = eo.evaluate_in_step(t, t - 0.03125, &mut cache);
                let (_, pn) = cache.current().unwrap();
                let (gast, r) = earth_rotation(pn, nesc_time().ut1_j2000_s(t));
                let full = r * pn.t_j2000_to_tod();
                assert_eq!(e.gast_rad.to_bits(), gast.to_bits());
                for (a, b) in e.t_j2000_to_fixed.iter().zip(full.iter()) {
                    assert_eq!(a.to_bits(), b.to_bits(), "t = {t} s");
                }
            }
        }
    }

    #[test]
    fn nutation_table_parses_with_106_terms() {
        let t = iau1980_terms();
        assert_eq!(t.len(), 106);
        // The leading term: −17.1996″ sin Ω, +9.2025″ cos Ω.
        assert_eq!(t[0].multipliers, [0.0, 0.0, 0.0, 0.0, 1.0]);
        assert_eq!(t[0].dpsi, [-171996.0, -174.2]);
        assert_eq!(t[0].deps, [92025.0, 8.9]);
    }

    #[test]
    fn nutation_table_errors_name_the_line() {
        let hdr = "# c\nl,lp,F,D,Om,a,b,c,d\n";
        let e =
            parse_nutation_table(&format!("{hdr}0,0,0,0,1,-171996,-174.2,92025\n")).unwrap_err();
        assert!(
            matches!(
                e,
                NutationTableError::FieldCount {
                    line: 3,
                    found: 8,
                    ..
                }
            ),
            "{e}"
        );
        let e = parse_nutation_table(&format!("{hdr}0,0,0,0,x,1,2,3,4\n")).unwrap_err();
        assert!(
            matches!(
                e,
                NutationTableError::Number {
                    line: 3,
                    field: 5,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("line 3"));
        let e = parse_nutation_table(&format!("{hdr}0,0,0,0,1,1,2,3,4\n")).unwrap_err();
        assert_eq!(
            e,
            NutationTableError::TermCount {
                expected: 106,
                found: 1
            }
        );
    }

    #[test]
    fn matches_reference_rows() {
        let rows = Rows::test_file("RUN_6B_rnp_rows.csv");
        let tm = nesc_time();
        let mut m = Max::default();
        for row in &rows.rows {
            let t_sim = rows.get_in(row, "sys.exec.out.time");
            let tt = tm.tt_j2000_s(t_sim);
            let ut1 = tm.ut1_j2000_s(t_sim);
            let pn = precession_nutation(tt);
            let (gast, t_tod_to_fixed) = earth_rotation(&pn, ut1);
            let full = t_tod_to_fixed * pn.t_mod_to_tod * pn.t_j2000_to_mod;

            m.put(
                "T_j2000_to_fixed",
                max_abs_diff(
                    &full,
                    &rows.mat_in(row, "earth.planet.pfix.state.rot.T_parent_this"),
                ),
            );
            m.put(
                "precession",
                max_abs_diff(
                    &pn.t_j2000_to_mod.transpose(),
                    &rows.mat_in(row, "earth.rnp.PJ2000.rotation"),
                ),
            );
            m.put(
                "nutation",
                max_abs_diff(
                    &pn.t_mod_to_tod.transpose(),
                    &rows.mat_in(row, "earth.rnp.NJ2000.rotation"),
                ),
            );
            m.put(
                "rotation",
                max_abs_diff(
                    &t_tod_to_fixed.transpose(),
                    &rows.mat_in(row, "earth.rnp.RJ2000.rotation"),
                ),
            );
            m.put(
                "dpsi_rad",
                pn.dpsi_rad - rows.get_in(row, "earth.rnp.NJ2000.nutation_in_longitude"),
            );
            m.put(
                "deps_rad",
                pn.deps_rad - rows.get_in(row, "earth.rnp.NJ2000.nutation_in_obliquity"),
            );
            let eq_ref_s = rows.get_in(row, "earth.rnp.NJ2000.equa_of_equi");
            m.put(
                "eq_equinox_rad",
                pn.eq_equinox_rad - eq_ref_s * RAD_PER_SECOND_OF_TIME,
            );
            m.put(
                "eq_equinox_s",
                pn.eq_equinox_rad / RAD_PER_SECOND_OF_TIME - eq_ref_s,
            );
            m.put(
                "gast_rad",
                angle_diff(gast, rows.get_in(row, "earth.rnp.RJ2000.theta_gast")),
            );

            // The one-call convenience gives the same matrix.
            m.put(
                "t_j2000_to_fixed()",
                max_abs_diff(&t_j2000_to_fixed(tt, ut1), &full),
            );
        }
        let mut keys: Vec<_> = m.0.keys().copied().collect();
        keys.sort();
        eprintln!(
            "RUN_6B_rnp_rows.csv: {} rows, max |ours − reference|:",
            rows.rows.len()
        );
        for k in &keys {
            eprintln!("  {k:<20} {:.3e}", m.get(k));
        }
        for k in keys {
            // eq_equinox_s is in seconds of time: 1e-10 rad ≈ 6.9e-6 s; hold it to the rad bound.
            let tol = if k == "eq_equinox_s" {
                TOL / RAD_PER_SECOND_OF_TIME
            } else {
                TOL
            };
            assert!(m.get(k) < tol, "{k}: {:e} exceeds {tol:e}", m.get(k));
        }
        assert_eq!(rows.rows.len(), 46);
    }

    /// The evidence for the formulation: each rejected alternative misses the rows by more than
    /// the tolerance, the chosen one does not.
    #[test]
    fn reference_formulation_evidence() {
        let rows = Rows::test_file("RUN_6B_rnp_rows.csv");
        let tm = nesc_time();
        let mut m = Max::default();
        for row in &rows.rows {
            let t_sim = rows.get_in(row, "sys.exec.out.time");
            let (tt, ut1) = (tm.tt_j2000_s(t_sim), tm.ut1_j2000_s(t_sim));
            let pn = precession_nutation(tt);
            let eq_ref = rows.get_in(row, "earth.rnp.NJ2000.equa_of_equi") * RAD_PER_SECOND_OF_TIME;
            let gast_ref = rows.get_in(row, "earth.rnp.RJ2000.theta_gast");
            let t = julian_centuries(tt);
            let om = delaunay_arguments_rad(t)[4];
            m.put("eqeq: dpsi cos eps_true", pn.eq_equinox_rad - eq_ref);
            m.put(
                "eqeq: dpsi cos eps_mean",
                pn.dpsi_rad * pn.eps_mean_rad.cos() - eq_ref,
            );
            let om_terms = (0.00264 * om.sin() + 0.000063 * (2.0 * om).sin()) * ARCSEC_TO_RAD;
            m.put(
                "eqeq: + 1994 Omega terms",
                pn.eq_equinox_rad + om_terms - eq_ref,
            );
            // GMST constant variants (seconds of the same polynomial), all with eps_true.
            let gmst = gmst_rad(ut1);
            let shift = |s: f64| s / SECONDS_PER_DAY * TAU;
            let iau82 = shift(24110.54841 + 43200.0 - GMST_DAYS_AT_J2000 * SECONDS_PER_DAY);
            let almanac = shift(18.697374558 * 3600.0 - GMST_DAYS_AT_J2000 * SECONDS_PER_DAY);
            let g = |extra: f64| angle_diff(gmst + extra + pn.eq_equinox_rad, gast_ref);
            m.put("gmst: 0.7790572733 d", g(0.0));
            m.put("gmst: 24110.54841 s+12h", g(iau82));
            m.put("gmst: 18.697374558 h", g(almanac));
            // TT/UT1 split of the century argument: the T-proportional part evaluated in TT.
            let split = (tt - ut1) / SECONDS_PER_DAY * GMST_EXTRA_RATE * TAU;
            m.put("gmst: TT/UT1 split", g(split));
        }
        let mut keys: Vec<_> = m.0.keys().copied().collect();
        keys.sort();
        eprintln!("formulation evidence, max |variant − reference| (rad):");
        for k in &keys {
            eprintln!("  {k:<26} {:.3e}", m.get(k));
        }
        assert!(m.get("eqeq: dpsi cos eps_true") < 1e-15);
        assert!(m.get("eqeq: dpsi cos eps_mean") > 3.0 * TOL);
        assert!(m.get("eqeq: + 1994 Omega terms") > 10.0 * TOL);
        assert!(m.get("gmst: 0.7790572733 d") < 0.3 * TOL);
        assert!(m.get("gmst: 24110.54841 s+12h") > 2.0 * TOL);
        assert!(m.get("gmst: 18.697374558 h") > 2.0 * TOL);
        assert!(m.get("gmst: TT/UT1 split") > 1e-6);
    }

    #[test]
    fn reference_schedule_uses_cache_and_matches_rows() {
        let rows = Rows::test_file("RUN_6B_rnp_rows.csv");
        let eo = EarthOrientation::new(nesc_time(), RnpMode::reference());
        let mut cache = PnCache::default();
        let mut worst: f64 = 0.0;
        for row in &rows.rows {
            let t_sim = rows.get_in(row, "sys.exec.out.time");
            let a = eo.evaluate(t_sim, &mut cache);
            let r = rows.mat_in(row, "earth.planet.pfix.state.rot.T_parent_this");
            worst = worst.max(max_abs_diff(&a.t_j2000_to_fixed, &r));
            worst = worst
                .max(angle_diff(a.gast_rad, rows.get_in(row, "earth.rnp.RJ2000.theta_gast")).abs());
        }
        eprintln!("EarthOrientation (ReferenceCompatible) vs rows: max {worst:.3e}");
        assert!(worst < TOL);

        // One RK4 step pattern inside a 60-s interval: a single nutation evaluation.
        let mut cache = PnCache::default();
        let h = 0.03125;
        let mut t = 120.0;
        while t < 180.0 {
            for stage in [0.0, 0.5 * h, 0.5 * h, h] {
                eo.evaluate_in_step(t + stage, t, &mut cache);
            }
            t += h;
        }
        assert_eq!(cache.refreshes(), 1);
        assert_eq!(cache.current().unwrap().0, 120.0);
        // Plain `evaluate` at the boundary moves on to the next interval.
        eo.evaluate(180.0, &mut cache);
        assert_eq!(cache.current().unwrap().0, 180.0);
        assert_eq!(cache.refreshes(), 2);

        // Between refreshes GAST still advances at every call; Continuous mode agrees to the
        // size of 60 s of precession-nutation drift.
        let cont = EarthOrientation::new(nesc_time(), RnpMode::Continuous);
        let mut c2 = PnCache::default();
        let a = eo.evaluate(210.0, &mut cache);
        let b = cont.evaluate(210.0, &mut c2);
        let d = crate::math::rotation_angle_between(&a.t_j2000_to_fixed, &b.t_j2000_to_fixed);
        assert!(d > 0.0 && d < 1e-9, "{d:e}");
        let e = EarthOrientation::new(nesc_time(), RnpMode::Continuous).evaluate(180.0, &mut c2);
        let f = eo.evaluate(180.0, &mut cache);
        assert!(max_abs_diff(&e.t_j2000_to_fixed, &f.t_j2000_to_fixed) < 1e-15);
    }

    #[test]
    fn rotation_rate_and_polar_motion() {
        // GMST advances at 1.00273790935 turns per UT1 day; the constant ω is the rotation rate
        // without the ~1e-7 relative share of general precession in right ascension.
        let tm = nesc_time();
        let dt = 100.0;
        let dg = angle_diff(gmst_rad(tm.ut1_j2000_s(dt)), gmst_rad(tm.ut1_j2000_s(0.0)));
        assert!((dg / dt / EARTH_ROTATION_RATE_RAD_S - 1.0).abs() < 2e-7);
        assert_eq!(
            W_EARTH_FIXED_RAD_S,
            Vec3::new(0.0, 0.0, 7.292115146706388e-5)
        );

        // Pole coordinates by definition: the rotation pole (PEF Z) sits at x_p along the prime
        // meridian and y_p along 90° W, i.e. at (x_p, −y_p, 1) in Earth-fixed axes.
        let pm = PolarMotion {
            x_p_rad: 1e-6,
            y_p_rad: 2e-6,
        };
        let pole_fixed = pm.t_pef_to_fixed() * Vec3::z();
        assert!((pole_fixed - Vec3::new(1e-6, -2e-6, 1.0)).norm() < 1e-11);
        let eo = EarthOrientation::new(tm, RnpMode::Continuous);
        let mut c = PnCache::default();
        let a = eo.evaluate(0.0, &mut c);
        let b = eo.with_polar_motion(pm).evaluate(0.0, &mut c);
        assert!(
            max_abs_diff(
                &(pm.t_pef_to_fixed() * a.t_j2000_to_fixed),
                &b.t_j2000_to_fixed
            ) < 1e-16
        );
        assert!(max_abs_diff(&PolarMotion::default().t_pef_to_fixed(), &Mat3::identity()) == 0.0);
    }
}
