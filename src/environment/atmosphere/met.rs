//! NASA Marshall Engineering Thermosphere, version 2.0 (Owens, NASA/TM-2002-211786), a
//! Jacchia-1970 static-diffusion model with the Jacchia-1971 seasonal-latitudinal variations.
//!
//! Written from the report's equations (its numbering is quoted as "eq. N" below). Where the
//! report leaves a detail open, or the reference simulation (JEOD) is known to differ from the
//! report, the choice made here is stated at the point of use. Summary:
//!
//! * **Inputs.** Daily F10.7 (the *previous day's* value, solar flux units), the centred mean
//!   F10.7 over six solar rotations (162 days, ±81 days — the NESC cases call it the "81-day
//!   mean"; they set it equal to the daily value), a geomagnetic index — 3-hourly `ap` (linear)
//!   or `Kp` (logarithmic), from ≈6.7 h before the time of interest — UTC, geodetic latitude,
//!   longitude (east positive) and altitude. Valid altitudes: 90–2 500 km (typed error outside).
//! * **Sun.** Computed inside from UTC, as MET does. Two routines are provided
//!   ([`SolarPositionModel`]). `Reference` is what the reference simulation (JEOD's MET) uses —
//!   the older MET/MSFC-J70 routine: celestial longitude from a one-term equation of centre,
//!   obliquity 23.4523° − 0.013° T (T in Julian centuries from J1900 to 0h UTC of the date),
//!   and the hour angle from Newcomb's Greenwich mean sidereal time at the UTC instant. `MetV2`
//!   is the low-precision Astronomical-Almanac routine of the report (§3.4, eqs. 32–40), which
//!   reproduces the report's sample calculation. They differ by ≲ 0.01° in declination and
//!   ≲ 0.05° in hour angle, ≲ 2e-4 in density. Both count `d` (eqs. 24, 28) as the whole day
//!   number of the year, 1 on 1 January (see [`SolarAngles::day_of_year`]). Either routine is
//!   fitted once per UTC day by a Chebyshev series in the time of day, which [`solar_angles`]
//!   evaluates (within the direct evaluation's own rounding; 6B's density moves ≤ 6e-14).
//! * **Typographical fixes.** Eq. 11 prints `Tx = a + b T∞ + c exp(k T∞)`; Jacchia (1970) and
//!   the reference have `Tx = a + b T∞ − c exp(−k T∞)` (the printed form gives Tx > T∞). Eq. 7's
//!   sixth coefficient is printed 1.0544e-6; 1.5044e-6 (Jacchia, reference) reproduces the
//!   report's sample output.
//! * **Integration.** Barometric (90–105 km) and diffusion (above 105 km) integrals by composite
//!   Gauss–Legendre quadrature on the MET cells 90/105/125/160/200/300/500/1 500/2 500 km with
//!   4, 5, 6, 6, 6, 6, 6, 6 points (the last cell used is truncated at the altitude). A whole
//!   cell's integral depends on T∞ alone, so it comes from a piecewise Chebyshev series in T∞
//!   fitted to the quadrature at start-up (`cell_table`: within 2.4e-15 of it, the quadrature's
//!   own rounding level). The truncated cell's integral, a function of T∞ and the altitude, is
//!   likewise a tensor-product series per patch of (T∞, z) from 160 km up (`truncated_table`:
//!   within 3.3e-15 of its quadrature); below 160 km it is integrated at each evaluation.
//! * **Against the reference.** Density agrees with the NESC 6B reference rows to 1.6e-6
//!   (with the reference's lower-boundary factor, rounded to 2.1926e-5), provided the
//!   caller does as the reference: the atmosphere (density *and* wind ω ẑ_J2000 × r) evaluated
//!   once per integration step from the step-start state and held over the RK4 stages.
//! * **Outputs.** [`MetState`]: exospheric and local temperature, number densities, mean
//!   molecular weight, total mass density, pressure; [`MetState::thermodynamics`] for the
//!   report's auxiliary quantities.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

use super::AtmosphereError;
use crate::frames::geodetic::{Geodetic, GeodeticTrig};
use crate::frames::time::{CalendarDate, JD_J2000, SECONDS_PER_DAY};
use crate::math::{self, floor_f64, rem_euclid_exact, wrap_pi};

mod cell_table;
mod truncated_table;

/// Lowest altitude of the model, m.
pub const MET_MIN_ALTITUDE_M: f64 = 90_000.0;
/// Highest altitude of the model, m.
pub const MET_MAX_ALTITUDE_M: f64 = 2_500_000.0;

/// Universal gas constant used by MET, J/(K·mol).
const R_GAS: f64 = 8.31432;
/// Avogadro's number as used by Jacchia (and by the reference), 1/mol.
const AVOGADRO: f64 = 6.02257e23;
/// Gravity at the MET "sea level", m/s², and the matching effective Earth radius, km (§3.1.3).
const G0: f64 = 9.80665;
const RE_KM: f64 = 6356.766;
/// Lower boundary: density (kg/m³), temperature (K), mean molecular mass (g/mol).
#[cfg(test)]
const RHO_90: f64 = 3.46e-6;
const T_90: f64 = 183.0;
#[cfg(test)]
const M_90: f64 = 28.878;
/// The barometric equation's lower-boundary factor ρ90·T90/M90, kg·K/(m³·g/mol), as the
/// reference (JEOD's MET) carries it: rounded to 2.1926e-5. The report's ρ90, T90 and M90 give
/// 2.1926033e-5; the rounded value removes a constant 1.5e-6 density offset against the NESC 6B
/// rows and is invisible in the report's 4-digit sample output.
const RHO90_T90_OVER_M90: f64 = 2.1926e-5;
/// Sea-level mean molecular mass used by the partition equations 2–4, g/mol.
const M_SEA_LEVEL: f64 = 28.96;
/// Altitude of the temperature inflection point, km.
const Z_X: f64 = 125.0;
/// Top of the mixed (barometric) region, km.
const Z_BARO: f64 = 105.0;
/// Tropical year, days.
const TROPICAL_YEAR_D: f64 = 365.2422;
/// Obliquity used in the helium seasonal-latitudinal variation (eq. 29), rad (23.44°).
const OBLIQUITY_HE: f64 = 0.4091;
/// Smallest number density reported, m⁻³ (1 cm⁻³, the floor of the MET program: the report's
/// sample prints H = 0.1000E+07 m⁻³ below 500 km, where H is not computed).
const MIN_NUMBER_DENSITY: f64 = 1.0e6;

/// Mean molecular mass polynomial in (z − 100 km), 90 ≤ z ≤ 105 km (eq. 7). The report prints
/// the sixth coefficient as 1.0544e-6; Jacchia (1970) and the reference use 1.5044e-6, which is
/// the value that reproduces the report's own sample output (see the tests).
const MOL_WT_COEFFS: [f64; 7] = [
    28.15204, -0.085586, 1.284e-4, -1.0056e-5, -1.021e-5, 1.5044e-6, 9.9826e-8,
];

/// Species, in the report's output order.
const N_SPECIES: usize = 6;
const I_N2: usize = 0;
const I_O2: usize = 1;
const I_O: usize = 2;
const I_AR: usize = 3;
const I_HE: usize = 4;
const I_H: usize = 5;
/// Molecular masses, g/mol.
const SPECIES_MASS: [f64; N_SPECIES] = [28.0134, 31.9988, 15.9994, 39.948, 4.0026, 1.00797];
/// Sea-level volume fractions of N2, O2, Ar, He (§3.1.1).
const Q_N2: f64 = 0.78110;
const Q_O2: f64 = 0.20955;
const Q_AR: f64 = 0.009343;
const Q_HE: f64 = 1.289e-5;
/// Thermal diffusion factor of helium (eq. 5).
const ALPHA_HE: f64 = -0.38;

/// Geomagnetic activity index and its type (the MET "geomagnetic index type" 1 = Kp, 2 = ap).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GeomagneticIndex {
    /// Linear 3-hourly planetary index ap (0–400); NESC gives "Ap" and uses it here.
    Ap(f64),
    /// Logarithmic planetary index Kp (0–9).
    Kp(f64),
}

/// Which solar-position routine turns UTC into solar declination and hour angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolarPositionModel {
    /// The routine of the reference simulation (JEOD's MET, inherited from MET-1988 / MSFC-J70).
    /// Use this to reproduce the NESC reference runs.
    #[default]
    Reference,
    /// The MET-V2.0 report's low-precision Astronomical-Almanac routine (§3.4), evaluated at
    /// the full UTC instant (`n` = JD − 2451545.0 including the fraction of the day). This is
    /// the routine that reproduces the report's sample calculation (§4.3).
    MetV2,
}

/// Solar and geomagnetic activity plus the solar-position routine: everything MET needs besides
/// time and place.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetModel {
    /// Daily 10.7 cm solar radio flux of the previous day, 1e-22 W m⁻² Hz⁻¹.
    pub f107: f64,
    /// Centred mean F10.7 over six solar rotations (162 days).
    pub f107_avg: f64,
    /// Geomagnetic index from ≈6.7 h before the time of interest.
    pub geomagnetic: GeomagneticIndex,
    /// Solar-position routine.
    pub solar_position: SolarPositionModel,
}

/// Number densities of the six MET species, m⁻³.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpeciesDensities {
    pub n2: f64,
    pub o2: f64,
    pub o: f64,
    pub ar: f64,
    pub he: f64,
    pub h: f64,
}

/// MET output at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetState {
    /// Exospheric temperature T∞, K.
    pub exospheric_temperature: f64,
    /// Local temperature, K.
    pub temperature: f64,
    /// Species number densities, m⁻³.
    pub number_density: SpeciesDensities,
    /// Mean molecular weight, kg/kmol.
    pub mean_molecular_weight: f64,
    /// Total mass density, kg/m³.
    pub density: f64,
    /// Total pressure p = ρ R T / M, Pa.
    pub pressure: f64,
    /// Geodetic altitude of the evaluation, m.
    pub altitude_m: f64,
}

/// The report's optional thermodynamic quantities (§3.5, eqs. 41–45).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetThermodynamics {
    /// Local gravity of the model (eq. 10), m/s².
    pub gravity: f64,
    /// Ratio of specific heats (eq. 43).
    pub gamma: f64,
    /// Pressure scale height (eq. 42), m.
    pub scale_height: f64,
    /// Specific heat at constant pressure, m² s⁻² K⁻¹.
    pub cp: f64,
    /// Specific heat at constant volume, m² s⁻² K⁻¹.
    pub cv: f64,
}

/// Solar declination and Greenwich hour angle (local hour angle = Greenwich + east longitude),
/// plus the day count of the year the semiannual and seasonal terms use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolarAngles {
    /// Solar declination, rad.
    pub declination: f64,
    /// Hour angle of the Sun at the Greenwich meridian, rad.
    pub greenwich_hour_angle: f64,
    /// `d` of eqs. 24 and 28: the whole-day number of the date in its year, 1 on 1 January.
    /// The report's text calls `d` "days since January 1, not the day number", but its sample
    /// output is reproduced only with the day number (20 for 20 January; 19.8 gives T∞ 0.06 K
    /// lower), which is also what the reference does.
    pub day_of_year: f64,
    /// The date's two factors of the semiannual temperature variation (eqs. 23–25):
    /// ΔT_S = 2.41 + F̄10.7 · f₀ · f₁, the amplitude and the phase term. Functions of
    /// `day_of_year` alone.
    pub semiannual_factors: [f64; 2],
}

/// The quantities of [`solar_angles`] that change only from one UTC day to the next, and the
/// activity terms of the exospheric temperature (functions of the model's inputs alone), kept
/// between calls by a caller that evaluates MET repeatedly ([`solar_angles_memo`],
/// [`MetModel::evaluate_memo`]): a step-by-step run recomputes them once a day, or once, instead
/// of once a step, with the same values.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MetDayMemo {
    day: Option<DayTerms>,
    activity: Option<(MetModel, ActivityTerms)>,
}

/// The terms of the exospheric temperature that depend on the activity inputs alone.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ActivityTerms {
    /// Night-time minimum global exospheric temperature (eq. 19), K.
    tc: f64,
    /// Geomagnetic activity term (eqs. 21, 22), K.
    dtg: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct DayTerms {
    /// Whole UTC days since 1970-01-01 of the date these terms belong to.
    day_index: f64,
    /// Reference solar routine: sin and cos of the obliquity of the date, the days from
    /// 1956-12-31 0h UTC to its 0h UTC, and the date's part of the sidereal angle,
    /// 99.6909833 + 36000.76892 T + 0.00038708 T² degrees (T in Julian centuries from J1900.0
    /// to 0h UTC).
    sin_eps: f64,
    cos_eps: f64,
    days_since_1956: f64,
    gmst_0h_deg: f64,
    day_of_year: f64,
    semiannual_factors: [f64; 2],
    /// The solar routine these terms' fit belongs to.
    model: SolarPositionModel,
    /// The routine's angles over this day as Chebyshev series in `2 f − 1` (`f` the fraction
    /// of the day): the declination, and the Greenwich hour angle less `2π f` (the mean solar
    /// day's turn), unwrapped over the day; see [`solar_angles`].
    sun_fit: [[f64; SUN_FIT_POINTS]; 2],
}

/// Points (degree + 1) of the per-day fit of the solar angles. The angles' k-th derivative per
/// day is of order (2π · 2 / 365.25)^k rad (the annual and semiannual terms), so the series'
/// terms fall below 1e-19 rad past degree 7; the tests measure the fit against the routine.
const SUN_FIT_POINTS: usize = 9;

/// Valid input ranges of MET-V2.0 (NASA/TM-2002-211786, Table 1 "INDATA array definition"):
/// daily F10.7 0–400, its six-rotation mean 0–250 (1e-22 W m⁻² Hz⁻¹), ap 0–400, Kp 0–9.
/// Outside them the exospheric temperature leaves the model's fit (Ap = 1e308 gives a NaN
/// temperature column, a negative flux a temperature below the model's floor).
pub const MET_F107_RANGE: (f64, f64) = (0.0, 400.0);
pub const MET_F107_AVG_RANGE: (f64, f64) = (0.0, 250.0);
pub const MET_AP_RANGE: (f64, f64) = (0.0, 400.0);
pub const MET_KP_RANGE: (f64, f64) = (0.0, 9.0);

impl MetModel {
    /// Checks the activity inputs against the model's valid ranges ([`MET_F107_RANGE`] …);
    /// the error names the input, its value and the range.
    pub fn check_inputs(&self) -> Result<(), String> {
        let (name, x, (lo, hi)) = match self.geomagnetic {
            GeomagneticIndex::Ap(ap) => ("ap", ap, MET_AP_RANGE),
            GeomagneticIndex::Kp(kp) => ("Kp", kp, MET_KP_RANGE),
        };
        for (what, v, (a, b)) in [
            ("F10.7", self.f107, MET_F107_RANGE),
            ("F10.7 mean", self.f107_avg, MET_F107_AVG_RANGE),
            (name, x, (lo, hi)),
        ] {
            // NaN fails both comparisons.
            if !(v >= a && v <= b) {
                return Err(format!(
                    "{what} = {v:?} is outside MET's valid range {a}–{b} (MET-V2.0 Table 1)"
                ));
            }
        }
        Ok(())
    }

    /// MET with the reference solar-position routine and a linear `ap` index.
    pub fn new(f107: f64, f107_avg: f64, ap: f64) -> Self {
        Self {
            f107,
            f107_avg,
            geomagnetic: GeomagneticIndex::Ap(ap),
            solar_position: SolarPositionModel::Reference,
        }
    }

    /// Evaluate MET at UTC `utc_j2000_s` (seconds since J2000 in the UTC scale, as
    /// [`crate::frames::time::TimeModel::utc_j2000_s`]) and geodetic latitude/longitude (rad, east
    /// positive) and altitude (m). Allocation-free.
    pub fn evaluate(
        &self,
        utc_j2000_s: f64,
        latitude_rad: f64,
        longitude_rad: f64,
        altitude_m: f64,
    ) -> Result<MetState, AtmosphereError> {
        let sun = solar_angles(utc_j2000_s, self.solar_position);
        self.evaluate_with_sun(&sun, latitude_rad, longitude_rad, altitude_m)
    }

    /// [`MetModel::evaluate`] at WGS-84 geodetic coordinates.
    pub fn evaluate_geodetic(
        &self,
        utc_j2000_s: f64,
        g: &Geodetic,
    ) -> Result<MetState, AtmosphereError> {
        self.evaluate(utc_j2000_s, g.lat_rad, g.lon_rad, g.alt_m)
    }

    /// [`MetModel::evaluate`] with the date's and the activity's terms taken from `memo` when
    /// it holds them (and stored there otherwise), at geodetic coordinates given as sines and
    /// cosines (what the model uses: no arctangent needs to precede it).
    pub fn evaluate_memo(
        &self,
        memo: &mut MetDayMemo,
        utc_j2000_s: f64,
        at: &GeodeticTrig,
    ) -> Result<MetState, AtmosphereError> {
        let sun = solar_angles_memo(utc_j2000_s, self.solar_position, memo);
        let activity = match memo.activity {
            Some((m, a)) if m == *self => a,
            _ => {
                let a = self.activity_terms();
                memo.activity = Some((*self, a));
                a
            }
        };
        self.evaluate_with_terms(&sun, activity, at)
    }

    /// Evaluate MET with solar angles supplied by the caller.
    pub fn evaluate_with_sun(
        &self,
        sun: &SolarAngles,
        latitude_rad: f64,
        longitude_rad: f64,
        altitude_m: f64,
    ) -> Result<MetState, AtmosphereError> {
        // Non-finite angles give non-finite sines, which `evaluate_with_terms` reports after
        // its altitude check (the order the angle form always had).
        let at = GeodeticTrig::from_angles(&Geodetic {
            lat_rad: latitude_rad,
            lon_rad: longitude_rad,
            alt_m: altitude_m,
        });
        self.evaluate_with_terms(sun, self.activity_terms(), &at)
    }

    /// The exospheric temperature's terms of the activity inputs (eqs. 19, 21, 22).
    fn activity_terms(&self) -> ActivityTerms {
        // Eq. 19: night-time minimum global exospheric temperature.
        let tc = 383.0 + 3.32 * self.f107_avg + 1.8 * (self.f107 - self.f107_avg);
        // Eqs. 21, 22: geomagnetic activity.
        let dtg = match self.geomagnetic {
            GeomagneticIndex::Kp(kp) => 28.0 * kp + 0.03 * kp.exp(),
            GeomagneticIndex::Ap(ap) => ap + 100.0 * (1.0 - (-0.08 * ap).exp()),
        };
        ActivityTerms { tc, dtg }
    }

    fn evaluate_with_terms(
        &self,
        sun: &SolarAngles,
        activity: ActivityTerms,
        at: &GeodeticTrig,
    ) -> Result<MetState, AtmosphereError> {
        check_altitude(at.alt_m)?;
        let lat = (at.sin_lat, at.cos_lat);
        let lon = (at.sin_lon, at.cos_lon);
        if ![lat.0, lat.1, lon.0, lon.1].iter().all(|v| v.is_finite()) {
            return Err(AtmosphereError::NonFiniteInput);
        }
        let t_inf = exospheric_temperature(
            activity,
            self.f107_avg,
            lat,
            sun.declination,
            sun.greenwich_hour_angle,
            lon,
            sun.semiannual_factors,
        );
        if !t_inf.is_finite() {
            return Err(AtmosphereError::NonFiniteInput);
        }
        Ok(jacchia(
            t_inf,
            at.alt_m / 1000.0,
            lat,
            sun.declination,
            sun.day_of_year,
        ))
    }
}

impl MetState {
    /// The report's thermodynamic quantities at this point (eqs. 10, 41–45).
    pub fn thermodynamics(&self) -> MetThermodynamics {
        let z = self.altitude_m / 1000.0;
        let gravity = gravity(z);
        let n = &self.number_density;
        let mono = n.o + n.ar + n.he + n.h;
        let di = n.o2 + n.n2;
        let gamma = (1.67 * mono + 1.4 * di) / (mono + di);
        let scale_height = self.pressure / (self.density * gravity);
        let cv = scale_height * gravity / ((gamma - 1.0) * self.temperature);
        MetThermodynamics {
            gravity,
            gamma,
            scale_height,
            cp: gamma * cv,
            cv,
        }
    }
}

/// The altitude check of [`MetModel::evaluate_with_sun`] (non-finite, or outside 90–2 500 km).
pub(super) fn check_altitude(altitude_m: f64) -> Result<(), AtmosphereError> {
    if !altitude_m.is_finite() {
        return Err(AtmosphereError::NonFiniteInput);
    }
    if !(MET_MIN_ALTITUDE_M..=MET_MAX_ALTITUDE_M).contains(&altitude_m) {
        return Err(AtmosphereError::AltitudeOutOfRange {
            altitude_m,
            min_m: MET_MIN_ALTITUDE_M,
            max_m: MET_MAX_ALTITUDE_M,
        });
    }
    Ok(())
}

/// Proleptic-Gregorian civil year of a day count since 1970-01-01 (Hinnant's algorithm), and
/// the day count of 1 January of that year.
fn year_start_days(days_since_1970: i64) -> i64 {
    let z = days_since_1970 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy_from_march = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy_from_march + 2) / 153;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    let jan1 = CalendarDate {
        year: year as i32,
        month: 1,
        day: 1,
        hour: 0,
        minute: 0,
        second: 0.0,
    };
    (jan1.jd_at_midnight() - JD_1970) as i64 // exact: both half-integers
}

/// Julian date of 1970-01-01 0h.
const JD_1970: f64 = 2_440_587.5;

/// Solar declination, Greenwich hour angle and day-of-year count at UTC `utc_j2000_s`.
///
/// The angles are the solar routine's ([`solar_angles_direct`]) interpolated over each UTC
/// day by a degree-8 Chebyshev series fitted to the routine at the start of the day (why: MET
/// needs them at every integration step, and the routine's sine, sine-cosine, arcsine and
/// arctangent are a fifth of MET's work; the series is eight multiply-adds). The fit differs
/// from the directly evaluated routine only by that evaluation's own rounding of its large
/// arguments, which the smooth series does not follow: in the Reference routine the Sun's
/// unreduced longitude (≈ 300–900 rad) and the sidereal angle (≈ 4e4°), ≤ 1.2e-13 rad in
/// declination and 5.4e-13 rad in hour angle over 1950–2100; in MetV2 the Julian date
/// (ulp 4.7e-10 d), ≤ 3.5e-12 rad (the tests). Every path, memo or not, takes these values.
pub fn solar_angles(utc_j2000_s: f64, model: SolarPositionModel) -> SolarAngles {
    solar_angles_memo(utc_j2000_s, model, &mut MetDayMemo::default())
}

/// [`solar_angles`] with the date's terms and fit taken from `memo` when it holds the same UTC
/// day and routine (and stored there otherwise).
pub fn solar_angles_memo(
    utc_j2000_s: f64,
    model: SolarPositionModel,
    memo: &mut MetDayMemo,
) -> SolarAngles {
    let (day_index, fraction_of_day) = split_utc_day(utc_j2000_s);
    let day = match memo.day {
        Some(d) if d.day_index == day_index && d.model == model => d,
        _ => {
            let d = day_terms(day_index, model);
            memo.day = Some(d);
            d
        }
    };
    let x = 2.0 * fraction_of_day - 1.0;
    let declination = math::clenshaw(&day.sun_fit[0], x);
    let hour_angle_less_day = math::clenshaw(&day.sun_fit[1], x);
    SolarAngles {
        declination,
        greenwich_hour_angle: wrap_pi(hour_angle_less_day + TAU * fraction_of_day),
        day_of_year: day.day_of_year,
        semiannual_factors: day.semiannual_factors,
    }
}

/// The solar routine itself at UTC `utc_j2000_s`, evaluated directly (what [`solar_angles`]
/// interpolates).
pub fn solar_angles_direct(utc_j2000_s: f64, model: SolarPositionModel) -> SolarAngles {
    let (day_index, fraction_of_day) = split_utc_day(utc_j2000_s);
    let day = date_terms(day_index, model);
    let (declination, greenwich_hour_angle) = direct_angles(&day, fraction_of_day);
    SolarAngles {
        declination,
        greenwich_hour_angle,
        day_of_year: day.day_of_year,
        semiannual_factors: day.semiannual_factors,
    }
}

/// Whole UTC days since 1970-01-01 and the fraction of the day, the fraction exact from the
/// seconds count rather than from a Julian date.
fn split_utc_day(utc_j2000_s: f64) -> (f64, f64) {
    let secs_since_1970 = utc_j2000_s + (JD_J2000 - JD_1970) * SECONDS_PER_DAY;
    let day_index = floor_f64(secs_since_1970 / SECONDS_PER_DAY);
    let fraction_of_day = (secs_since_1970 - day_index * SECONDS_PER_DAY) / SECONDS_PER_DAY;
    (day_index, fraction_of_day)
}

/// The routine's declination and Greenwich hour angle at `fraction_of_day` of `day`'s date.
fn direct_angles(day: &DayTerms, fraction_of_day: f64) -> (f64, f64) {
    let deg = PI / 180.0;
    match day.model {
        SolarPositionModel::Reference => {
            let fmjd = day.days_since_1956 + fraction_of_day;
            let lambda = 0.017_202_8 * fmjd + 0.0335 * (0.017_202 * (fmjd - 3.0)).sin() - 1.407;
            // Exactly `rem_euclid` (the argument is a few hundred radians), without `fmod`.
            let lambda = rem_euclid_exact(lambda, TAU);
            let (sin_lambda, cos_lambda) = lambda.sin_cos();
            let declination = (sin_lambda * day.sin_eps).asin();
            let right_ascension = (day.cos_eps * sin_lambda).atan2(cos_lambda);
            let minutes = fraction_of_day * 1440.0;
            let gmst_deg = day.gmst_0h_deg + 0.250_684_477 * minutes;
            (
                declination,
                wrap_pi(rem_euclid_exact(gmst_deg, 360.0) * deg - right_ascension),
            )
        }
        SolarPositionModel::MetV2 => {
            let n = JD_1970 + day.day_index + fraction_of_day - JD_J2000;
            let l = rem_euclid_exact(280.460 + 0.985_647_4 * n, 360.0);
            let g = rem_euclid_exact(357.528 + 0.985_600_3 * n, 360.0) * deg;
            let lambda = (l + 1.915 * g.sin() + 0.020 * (2.0 * g).sin()) * deg;
            let eps = (23.439 - 0.000_000_4 * n) * deg;
            let declination = (eps.sin() * lambda.sin()).asin();
            let alpha = (eps.cos() * lambda.sin()).atan2(lambda.cos());
            let e = wrap_pi(l * deg - alpha);
            let minutes = fraction_of_day * 1440.0;
            (declination, wrap_pi((minutes / 4.0 - 180.0) * deg + e))
        }
    }
}

/// [`date_terms`] with the day's fit of the routine's angles.
fn day_terms(day_index: f64, model: SolarPositionModel) -> DayTerms {
    let mut day = date_terms(day_index, model);
    let mut first_hour_angle = None;
    day.sun_fit = math::chebyshev_interpolate(|x| {
        let f = 0.5 * (x + 1.0);
        let (declination, hour_angle) = direct_angles(&day, f);
        // Less the day's turn and unwrapped onto the first sample's branch: a smooth function
        // (the equation of time plus π) for the series.
        let y = hour_angle - TAU * f;
        let y0 = *first_hour_angle.get_or_insert(y);
        [declination, y0 + wrap_pi(y - y0)]
    });
    day
}

/// The terms of one UTC date (`day_index` whole days since 1970-01-01) for `model`'s routine,
/// without the fit.
fn date_terms(day_index: f64, model: SolarPositionModel) -> DayTerms {
    let day_index_i = day_index as i64;
    let jd_midnight = JD_1970 + day_index;
    let day_of_year = (day_index_i - year_start_days(day_index_i)) as f64 + 1.0; // 1 on 1 January
                                                                                 // Reference solar routine: Julian centuries from J1900.0 (JD 2415020.0) to 0h UTC.
    let t_centuries = (jd_midnight - 2_415_020.0) / 36_525.0;
    let eps = (23.4523 - 0.013 * t_centuries) * (PI / 180.0);
    // Eqs. 23, 24: semiannual variation, without its F̄10.7 factor.
    let year_frac = day_of_year / TROPICAL_YEAR_D;
    let tau_s = year_frac
        + 0.1145
            * ((0.5 * (1.0 + (TAU * year_frac + 342.3_f64.to_radians()).sin())).powf(2.16) - 0.5);
    let semiannual_factors = [
        0.349 + 0.206 * (TAU * tau_s + 226.5_f64.to_radians()).sin(),
        (2.0 * TAU * tau_s + 247.6_f64.to_radians()).sin(),
    ];
    DayTerms {
        day_index,
        sin_eps: eps.sin(),
        cos_eps: eps.cos(),
        days_since_1956: jd_midnight - 2_435_838.5,
        gmst_0h_deg: 99.690_983_3
            + 36_000.768_92 * t_centuries
            + 0.000_387_08 * t_centuries * t_centuries,
        day_of_year,
        semiannual_factors,
        model,
        sun_fit: [[0.0; SUN_FIT_POINTS]; 2],
    }
}

/// Eq. 20's diurnal constants: amplitude R and the phase terms β = −0.6457718 rad,
/// p = 0.1047198 rad, γ = 0.7504916 rad (β and γ enter through their sines and cosines).
const DIURNAL_R: f64 = 0.31;
const DIURNAL_P: f64 = 0.104_719_8;
/// sin and cos of γ and β, correctly rounded (mpmath; the test checks them against `sin_cos`).
const DIURNAL_GAMMA_SIN_COS: (f64, f64) = (0.681_998_375_890_775_7, 0.731_353_686_859_062_9);
const DIURNAL_BETA_SIN_COS: (f64, f64) = (-0.601_815_004_593_434_4, 0.798_635_524_032_211_2);

/// Exospheric temperature (eqs. 19–25), K, at the latitude φ and east longitude λ given as
/// (sin, cos), for the Sun's declination δ and Greenwich hour angle.
///
/// Eq. 20 is written in angles — θ = ½|φ + δ|, η = ½|φ − δ|, the local hour angle
/// H = H_G + λ, τ = H + β + p sin(H + γ) wrapped to (−π, π] — but needs only
/// sin^2.5 θ, cos^2.5 η and cos³(τ/2), which are powers of half-angle forms:
/// sin²θ = (1 − cos(φ + δ))/2, cos²η = (1 + cos(φ − δ))/2 and cos²(τ/2) = (1 + cos τ)/2 (θ, η
/// and τ/2 lie where sine and cosine are ≥ 0). Those cosines follow from sines and cosines of
/// φ, δ, λ and H_G by the addition theorems, and sin and cos of p sin(H + γ) (|·| ≤ 0.105) from
/// their Taylor series; so the geodetic point needs no arctangent, and the chain from the
/// position to T∞ has two sine-cosines (δ and H_G, which depend on time only) and square roots
/// in place of two arctangents and four trigonometric calls. Agrees with the angle form within
/// 4.6e-13 K (the test against the angle form, `exospheric_temperature_from_angles`).
fn exospheric_temperature(
    activity: ActivityTerms,
    f107_avg: f64,
    (s_lat, c_lat): (f64, f64),
    declination: f64,
    greenwich_hour_angle: f64,
    (s_lon, c_lon): (f64, f64),
    semiannual_factors: [f64; 2],
) -> f64 {
    let ActivityTerms { tc, dtg } = activity;
    let (s_dec, c_dec) = declination.sin_cos();
    let (s_g, c_g) = greenwich_hour_angle.sin_cos();
    // sin²θ and cos²η; rounding can take a half-angle form a hair below 0.
    let cc = c_lat * c_dec;
    let ss = s_lat * s_dec;
    let sin2_theta = (0.5 * (1.0 - (cc - ss))).max(0.0);
    let cos2_eta = (0.5 * (1.0 + (cc + ss))).max(0.0);
    let pow125 = |x: f64| x * x.sqrt().sqrt();
    let s_theta = pow125(sin2_theta);
    let c_eta = pow125(cos2_eta);
    // The local hour angle H, then H + γ and H + β.
    let (s_h, c_h) = (s_g * c_lon + c_g * s_lon, c_g * c_lon - s_g * s_lon);
    let (s_gamma, c_gamma) = DIURNAL_GAMMA_SIN_COS;
    let (s_beta, c_beta) = DIURNAL_BETA_SIN_COS;
    let x = DIURNAL_P * (s_h * c_gamma + c_h * s_gamma);
    let (s_hb, c_hb) = (s_h * c_beta + c_h * s_beta, c_h * c_beta - s_h * s_beta);
    let (s_x, c_x) = small_sin_cos(x);
    let cos_tau = c_hb * c_x - s_hb * s_x;
    let cos2_half_tau = (0.5 * (1.0 + cos_tau)).max(0.0);
    let c_tau = cos2_half_tau * cos2_half_tau.sqrt();
    let tl = tc * (1.0 + DIURNAL_R * (s_theta + c_tau * (c_eta - s_theta)));
    // Eqs. 23–25: semiannual variation (its date factor from the solar angles).
    let [f0, f1] = semiannual_factors;
    let dts = 2.41 + f107_avg * f0 * f1;
    tl + dtg + dts
}

/// sin x and cos x for |x| ≤ [`DIURNAL_P`] from their Taylor series (to x⁹ and x¹⁰: the first
/// omitted terms are below 5e-18 relative there).
#[inline]
fn small_sin_cos(x: f64) -> (f64, f64) {
    let x2 = x * x;
    let s = x
        * (1.0
            + x2 * (-1.0 / 6.0
                + x2 * (1.0 / 120.0 + x2 * (-1.0 / 5040.0 + x2 * (1.0 / 362_880.0)))));
    let c = 1.0
        + x2 * (-0.5
            + x2 * (1.0 / 24.0
                + x2 * (-1.0 / 720.0 + x2 * (1.0 / 40_320.0 + x2 * (-1.0 / 3_628_800.0)))));
    (s, c)
}

/// Temperature profile for one exospheric temperature (eqs. 11–18).
#[derive(Debug, Clone, Copy)]
struct Profile {
    t_inf: f64,
    tx: f64,
    /// Tx − T90.
    dt: f64,
    /// 2 (T∞ − Tx) / π.
    a: f64,
    /// Gradient at the inflection point, K/km.
    gx: f64,
    /// gx / a, 1/km (eq. 18's arctangent scale).
    q: f64,
}

impl Profile {
    /// Cubic and quartic coefficients of eqs. 14–17 (below Z_X), per km³ and km⁴.
    const K3: f64 = -1.7 / (35.0 * 35.0 * 35.0);
    const K4: f64 = -0.8 / (35.0 * 35.0 * 35.0 * 35.0);

    fn new(t_inf: f64) -> Self {
        // Eq. 11 with Jacchia's signs (see the module documentation).
        let tx = 444.3807 + 0.02385 * t_inf - 392.8292 * (-0.002_135_7 * t_inf).exp();
        let dt = tx - T_90;
        let a = 2.0 * (t_inf - tx) / PI;
        let gx = 1.9 * dt / (Z_X - 90.0);
        Self {
            t_inf,
            tx,
            dt,
            a,
            gx,
            q: gx / a,
        }
    }

    fn temperature(&self, z: f64) -> f64 {
        let d = z - Z_X;
        match self.atan_argument_at(d) {
            Some(x) => self.above_from_atan(math::atan_n([x])[0]),
            None => self.below_from_shape(d, shape(d)),
        }
    }

    /// Eq. 18's arctangent argument at `d = z − Z_X` if above Z_X (or NaN), else `None`.
    #[inline(always)]
    fn atan_argument_at(&self, d: f64) -> Option<f64> {
        // The operations of `atan_argument` on a node at `d` (a NaN `d` takes this branch).
        if d <= 0.0 {
            None
        } else {
            Some(self.q * d * shape(d))
        }
    }

    /// Eq. 18's temperature from its arctangent.
    #[inline(always)]
    fn above_from_atan(&self, atan: f64) -> f64 {
        self.tx + self.a * atan
    }

    /// Eqs. 12, 14–17: the temperature at `d = z − Z_X` ≤ 0 from its [`shape`].
    #[inline(always)]
    fn below_from_shape(&self, d: f64, shape: f64) -> f64 {
        self.tx + self.gx * d + self.dt * shape
    }

    /// `numerator / T` at each node, [`Profile::temperature`]'s operations on the node's
    /// precomputed factors (so the same values). In a cell wholly above Z_X the arctangents are
    /// taken first, all together (four to a vector where the CPU allows, the same values).
    #[inline(always)]
    fn integrand<const N: usize>(&self, nodes: &[Node; N], side: Side) -> [f64; N] {
        let below = |n: &Node| n.numerator / self.below_from_shape(n.d, n.shape);
        match side {
            Side::Below => nodes.map(|n| below(&n)),
            Side::Above => {
                let at = math::atan_n(nodes.map(|n| self.atan_argument(&n)));
                std::array::from_fn(|j| self.above(&nodes[j], at[j]))
            }
            Side::Mixed => nodes.map(|n| {
                if n.d <= 0.0 {
                    below(&n)
                } else {
                    self.above(&n, math::atan_n([self.atan_argument(&n)])[0])
                }
            }),
        }
    }

    /// The arctangent's argument of eq. 18 at a node above Z_X.
    #[inline(always)]
    fn atan_argument(&self, n: &Node) -> f64 {
        self.q * n.d * n.shape
    }

    /// `numerator / T` at a node above Z_X from its arctangent.
    #[inline(always)]
    fn above(&self, n: &Node, atan: f64) -> f64 {
        n.numerator / self.above_from_atan(atan)
    }
}

impl Profile {
    /// [`CellNodes::integrate`] of each cell, bit for bit, with the arctangents of all the
    /// cells wholly above Z_X taken in one pass (independent lanes, so the vector unit runs
    /// them back to back instead of one cell's latency at a time), and with them the
    /// arctangent of `extra` if given (the local temperature's: [`Profile::temperature`]'s).
    fn integrate_cells(
        &self,
        cells: &[Option<&CellNodes>; 8],
        extra: Option<f64>,
    ) -> ([Option<f64>; 8], Option<f64>) {
        let mut args = [0.0; 8 * MAX_NODES + 1];
        let mut len = 0;
        for c in cells.iter().flatten().filter(|c| c.side == Side::Above) {
            for n in &c.nodes[..c.order] {
                args[len] = self.atan_argument(n);
                len += 1;
            }
        }
        if let Some(x) = extra {
            args[len] = x;
            len += 1;
        }
        math::atan_slice(&mut args[..len]);
        let extra_atan = extra.map(|_| args[len - 1]);
        let mut next = 0;
        let integrals = cells.map(|c| {
            c.map(|c| {
                if c.side != Side::Above {
                    return c.integrate(self);
                }
                let mut f = [0.0; MAX_NODES];
                for (j, n) in c.nodes[..c.order].iter().enumerate() {
                    f[j] = self.above(n, args[next + j]);
                }
                next += c.order;
                c.rule_sum(&f)
            })
        });
        (integrals, extra_atan)
    }
}

/// Where a cell's nodes lie with respect to Z_X, i.e. which branch of the temperature profile
/// each takes: all the polynomial one (`d ≤ 0`), all the arctangent one, or some of each (a
/// truncated cell starting at Z_X whose node rounds to it).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Side {
    Below,
    Above,
    Mixed,
}

/// Most nodes of a cell (the 6-point rule).
const MAX_NODES: usize = 6;

/// The altitude-only factor of the temperature profile at `d = z − Z_X`: `K3 d³ + K4 d⁴` below
/// Z_X (eqs. 14–17), `1 + 4.5e-6 d^2.5` above (eq. 18).
#[inline(always)]
fn shape(d: f64) -> f64 {
    if d <= 0.0 {
        let d2 = d * d;
        Profile::K3 * d2 * d + Profile::K4 * d2 * d2
    } else {
        1.0 + 4.5e-6 * (d * d * d.sqrt())
    }
}

/// A quadrature node: `d = z − Z_X`, its [`shape`] and the numerator of the integrand
/// (gravity, or mean molecular mass × gravity in the barometric cell).
#[derive(Debug, Clone, Copy, Default)]
struct Node {
    d: f64,
    shape: f64,
    numerator: f64,
}

/// The nodes of a cell's Gauss–Legendre rule in the order the rule sums them (per weight the
/// centre, or `c − h x` then `c + h x`), the weights and the half-width `h`. Built once for the
/// whole cells, and at each evaluation for the cell the altitude truncates.
#[derive(Debug, Clone, Copy)]
struct CellNodes {
    nodes: [Node; MAX_NODES],
    weights: [f64; 3],
    order: usize,
    side: Side,
    h: f64,
}

impl CellNodes {
    #[inline]
    fn new(order: usize, lo: f64, hi: f64, numerator: impl Fn(f64) -> f64) -> Self {
        let c = 0.5 * (lo + hi);
        let h = 0.5 * (hi - lo);
        let node = |z: f64| {
            let d = z - Z_X;
            Node {
                d,
                shape: shape(d),
                numerator: numerator(z),
            }
        };
        let (xs, ws): (&[f64], &[f64]) = match order {
            4 => (&GL4.0, &GL4.1),
            5 => (&GL5.0, &GL5.1),
            _ => (&GL6.0, &GL6.1),
        };
        let mut nodes = [Node::default(); MAX_NODES];
        let mut weights = [0.0; 3];
        let mut j = 0;
        for (k, (&x, &w)) in xs.iter().zip(ws).enumerate() {
            weights[k] = w;
            if x == 0.0 {
                nodes[j] = node(c);
                j += 1;
            } else {
                nodes[j] = node(c - h * x);
                nodes[j + 1] = node(c + h * x);
                j += 2;
            }
        }
        let nodes_used = &nodes[..order];
        let side = if nodes_used.iter().all(|n| n.d <= 0.0) {
            Side::Below
        } else if nodes_used.iter().all(|n| n.d > 0.0 || n.d.is_nan()) {
            Side::Above
        } else {
            Side::Mixed
        };
        Self {
            nodes,
            weights,
            order,
            side,
            h,
        }
    }

    /// ∫ numerator / T over the cell: the rule's terms summed in its order, times h.
    #[inline]
    fn integrate(&self, profile: &Profile) -> f64 {
        let n = &self.nodes;
        let mut f = [0.0; MAX_NODES];
        match self.order {
            4 => f[..4]
                .copy_from_slice(&profile.integrand::<4>(n[..4].try_into().unwrap(), self.side)),
            5 => f[..5]
                .copy_from_slice(&profile.integrand::<5>(n[..5].try_into().unwrap(), self.side)),
            _ => f = profile.integrand(n, self.side),
        }
        self.rule_sum(&f)
    }

    /// The rule's weighted sum of the integrand values `f` at the nodes, times h.
    #[inline(always)]
    fn rule_sum(&self, f: &[f64; MAX_NODES]) -> f64 {
        let w = &self.weights;
        let s = match self.order {
            4 => w[0] * (f[0] + f[1]) + w[1] * (f[2] + f[3]),
            5 => w[0] * f[0] + w[1] * (f[1] + f[2]) + w[2] * (f[3] + f[4]),
            _ => w[0] * (f[0] + f[1]) + w[1] * (f[2] + f[3]) + w[2] * (f[4] + f[5]),
        };
        s * self.h
    }
}

/// Whole-cell nodes: the barometric cell (90–105 km, numerator M·g) and the diffusion cells
/// (numerator g), built once.
fn cell_nodes() -> &'static [CellNodes; 8] {
    static CELLS: std::sync::OnceLock<[CellNodes; 8]> = std::sync::OnceLock::new();
    CELLS.get_or_init(|| {
        std::array::from_fn(|i| {
            let (lo, hi) = (CELL_EDGES[i], CELL_EDGES[i + 1]);
            if i == 0 {
                CellNodes::new(4, lo, hi, |x| mol_weight(x) * gravity(x))
            } else {
                CellNodes::new(CELL_ORDER[i], lo, hi, gravity)
            }
        })
    })
}

/// Mean molecular mass, 90–105 km (eq. 7), g/mol.
fn mol_weight(z: f64) -> f64 {
    let x = z - 100.0;
    MOL_WT_COEFFS.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

/// Model gravity (eq. 10), m/s²; `z` in km.
fn gravity(z: f64) -> f64 {
    let r = 1.0 + z / RE_KM;
    G0 / (r * r)
}

/// Gauss–Legendre abscissae and weights on [−1, 1] (positive half; the rule is symmetric).
const GL4: ([f64; 2], [f64; 2]) = (
    [0.339_981_043_584_856_3, 0.861_136_311_594_052_6],
    [0.652_145_154_862_546_4, 0.347_854_845_137_453_6],
);
const GL5: ([f64; 3], [f64; 3]) = (
    [0.0, 0.538_469_310_105_683_1, 0.906_179_845_938_664],
    [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_3,
        0.236_926_885_056_189_1,
    ],
);
const GL6: ([f64; 3], [f64; 3]) = (
    [
        0.238_619_186_083_196_9,
        0.661_209_386_466_264_5,
        0.932_469_514_203_151_9,
    ],
    [
        0.467_913_934_572_691,
        0.360_761_573_048_138_6,
        0.171_324_492_379_170_3,
    ],
);

/// ∫ f over [lo, hi] with an n-point Gauss–Legendre rule, n ∈ {4, 5, 6}: the rule as written
/// (the tests check [`CellNodes::integrate`] against it).
#[cfg(test)]
fn gauss<F: Fn(f64) -> f64>(n: usize, lo: f64, hi: f64, f: &F) -> f64 {
    let c = 0.5 * (lo + hi);
    let h = 0.5 * (hi - lo);
    let sym = |xs: &[f64], ws: &[f64]| {
        xs.iter()
            .zip(ws)
            .map(|(&x, &w)| {
                if x == 0.0 {
                    w * f(c)
                } else {
                    w * (f(c - h * x) + f(c + h * x))
                }
            })
            .sum::<f64>()
    };
    let s = match n {
        4 => sym(&GL4.0, &GL4.1),
        5 => sym(&GL5.0, &GL5.1),
        _ => sym(&GL6.0, &GL6.1),
    };
    s * h
}

/// MET integration cells (km) and Gauss orders.
const CELL_EDGES: [f64; 9] = [
    90.0, 105.0, 125.0, 160.0, 200.0, 300.0, 500.0, 1500.0, 2500.0,
];
const CELL_ORDER: [usize; 8] = [4, 5, 6, 6, 6, 6, 6, 6];

/// ∫ g/T dz over each MET diffusion cell (index 1..8) below `z`, (m/s²)·km/K: whole cells
/// from `whole` ([`cell_table::whole_cells`]) or, without it, by their precomputed nodes, the
/// cell containing `z` up to `z`, `None` above `z`. The diffusion integral from 105 km and the
/// hydrogen one from 500 km are sums of these, so no cell is integrated twice. Also the
/// temperature at `z`, [`Profile::temperature`]'s value, its arctangent taken with the cells'.
fn cell_integrals_g_over_t(
    profile: &Profile,
    z: f64,
    whole: Option<&[f64; 8]>,
) -> ([Option<f64>; 8], f64) {
    let cells = cell_nodes();
    let (lo, hi) = (&CELL_EDGES[..8], &CELL_EDGES[1..]);
    // With the whole cells tabulated, the cell containing `z` from its own table where it has
    // one: no quadrature left.
    if let Some(w) = whole {
        if let Some(i) = (1..8).find(|&i| lo[i] < z && z < hi[i]) {
            if let Some(f) = truncated_table::truncated_cell(i, profile.t_inf, z) {
                let out = std::array::from_fn(|k| match k {
                    0 => None,
                    k if k < i => Some(w[k]),
                    k if k == i => Some(f),
                    _ => None,
                });
                return (out, profile.temperature(z));
            }
        }
    }
    let truncated = (1..8)
        .find(|&i| lo[i] < z && z < hi[i])
        .map(|i| CellNodes::new(CELL_ORDER[i], lo[i], z, gravity));
    let used: [Option<&CellNodes>; 8] = std::array::from_fn(|i| {
        if i == 0 || lo[i] >= z || (z >= hi[i] && whole.is_some()) {
            None
        } else if z >= hi[i] {
            Some(&cells[i])
        } else {
            truncated.as_ref()
        }
    });
    let d = z - Z_X;
    let (mut out, atan_z) = profile.integrate_cells(&used, profile.atan_argument_at(d));
    if let Some(w) = whole {
        for i in (1..8).filter(|&i| z >= hi[i]) {
            out[i] = Some(w[i]);
        }
    }
    let temperature = match atan_z {
        Some(a) => profile.above_from_atan(a),
        None => profile.below_from_shape(d, shape(d)),
    };
    (out, temperature)
}

/// ∫ g/T dz from `CELL_EDGES[first]` to `z`: the cells' integrals summed in altitude order.
fn sum_from(cells: &[Option<f64>; 8], first: usize) -> f64 {
    cells[first..].iter().flatten().fold(0.0, |sum, c| sum + c)
}

/// Densities, temperature and composition at altitude `z` km for exospheric temperature
/// `t_inf`, then the seasonal-latitudinal variations.
fn jacchia(
    t_inf: f64,
    z: f64,
    (s_lat, c_lat): (f64, f64),
    declination: f64,
    day_of_year: f64,
) -> MetState {
    let profile = Profile::new(t_inf);

    // Barometric equation (eq. 1) from 90 km to min(z, 105 km).
    let z1 = z.min(Z_BARO);
    let m1 = mol_weight(z1);
    let t1 = profile.temperature(z1);
    // Above 105 km the barometric cell is whole, and the whole cells' integrals come from the
    // table where it has them.
    let (whole, baro) = if z1 == Z_BARO {
        let whole = cell_table::whole_cells(t_inf);
        let baro = whole.map_or_else(|| cell_nodes()[0].integrate(&profile), |w| w[0]);
        (whole, baro)
    } else {
        let cell = CellNodes::new(4, 90.0, z1, |x| mol_weight(x) * gravity(x));
        (None, cell.integrate(&profile))
    };
    let rho1 = RHO90_T90_OVER_M90 * (m1 / t1) * (-baro / R_GAS).exp();

    // Partition of the mixed atmosphere (eqs. 2–4); number densities in m⁻³.
    let n_mean = rho1 * 1000.0 * AVOGADRO / m1;
    let n_nominal = rho1 * 1000.0 * AVOGADRO / M_SEA_LEVEL;
    let mut n = [0.0; N_SPECIES];
    n[I_N2] = Q_N2 * n_nominal;
    n[I_O2] = n_mean * (m1 / M_SEA_LEVEL * (1.0 + Q_O2) - 1.0);
    n[I_O] = 2.0 * n_mean * (1.0 - m1 / M_SEA_LEVEL);
    n[I_AR] = Q_AR * n_nominal;
    n[I_HE] = Q_HE * n_nominal;
    n[I_H] = 0.0;

    // Above 105 km the diffusion cells' integrals, and with them the local temperature.
    let (cells, temperature) = if z > Z_BARO {
        let (c, t) = cell_integrals_g_over_t(&profile, z, whole.as_ref());
        (Some(c), t)
    } else {
        (None, profile.temperature(z))
    };
    let mut density = rho1;
    let mut mean_mol = m1;
    if let Some(cells) = cells {
        // Diffusion equation (eq. 5) from 105 km.
        let i1 = sum_from(&cells, 1) / R_GAS;
        let ratio = t1 / temperature;
        for k in [I_N2, I_O2, I_O, I_AR, I_HE] {
            n[k] *= ratio * (-SPECIES_MASS[k] * i1).exp();
        }
        n[I_HE] *= ratio.powf(ALPHA_HE);
        // Hydrogen in diffusive equilibrium above 500 km (eq. 6). Jacchia's and the
        // reference's boundary value uses the temperature at 500 km (the report's text says
        // T∞; at 500 km the two differ by < 0.1 %).
        if z > 500.0 {
            let t500 = profile.temperature(500.0);
            let lt = t500.log10();
            let n500 = 10f64.powf(73.13 - 39.40 * lt + 5.5 * lt * lt + 6.0);
            let i500 = sum_from(&cells, 6) / R_GAS;
            n[I_H] = n500 * (t500 / temperature) * (-SPECIES_MASS[I_H] * i500).exp();
        }
    }
    for v in n.iter_mut() {
        *v = v.max(MIN_NUMBER_DENSITY);
    }
    if z > Z_BARO {
        let mass: f64 = n.iter().zip(SPECIES_MASS).map(|(a, m)| a * m).sum();
        let count: f64 = n.iter().sum();
        mean_mol = mass / count;
        density = mass / (1000.0 * AVOGADRO);
    }

    // Seasonal-latitudinal variations (§3.2.5, 3.3). The mean molecular weight is left as
    // computed above, as the reference does.
    let year_frac = day_of_year / TROPICAL_YEAR_D;
    if z <= 170.0 {
        // Lower thermosphere, eqs. 26–28: total density only.
        let dz = z - 90.0;
        let s = 0.014 * dz * (-0.0013 * dz * dz).exp();
        let p = (TAU * year_frac + TAU * 100.0 / TROPICAL_YEAR_D).sin();
        density *= 10f64.powf(s * p * s_lat * s_lat * s_lat.signum());
    } else if z > 440.0 {
        // Helium, eq. 29, faired (eqs. 30, 31, on the logarithms) between 440 and 500 km.
        let a = 0.65 * (declination / OBLIQUITY_HE).abs();
        let b = 0.5 * s_lat.atan2(c_lat) * declination.signum();
        let d_log_he = a * ((FRAC_PI_4 - b).sin().powi(3) - FRAC_PI_4.sin().powi(3));
        let he_before = n[I_HE];
        let rho_before = density;
        let he_after = he_before * 10f64.powf(d_log_he);
        let rho_after =
            rho_before + (he_after - he_before) * SPECIES_MASS[I_HE] / (1000.0 * AVOGADRO);
        if z >= 500.0 {
            n[I_HE] = he_after;
            density = rho_after;
        } else {
            let c = (FRAC_PI_2 * (z - 440.0) / 60.0).cos().powi(2);
            n[I_HE] = he_after * (he_before / he_after).powf(c);
            density = rho_after * (rho_before / rho_after).powf(c);
        }
    }

    let pressure = density * R_GAS * 1000.0 * temperature / mean_mol;
    MetState {
        exospheric_temperature: profile.t_inf,
        temperature,
        number_density: SpeciesDensities {
            n2: n[I_N2],
            o2: n[I_O2],
            o: n[I_O],
            ar: n[I_AR],
            he: n[I_HE],
            h: n[I_H],
        },
        mean_molecular_weight: mean_mol,
        density,
        pressure,
        altitude_m: z * 1000.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::time::CalendarDate;

    /// The report's sample input (§4.3): 1969-01-20 19:11 UTC, 45° N, 120° W, 350 km,
    /// F10.7 136, mean 155, ap 9.
    fn sample(model: SolarPositionModel) -> MetState {
        let t = CalendarDate {
            year: 1969,
            month: 1,
            day: 20,
            hour: 19,
            minute: 11,
            second: 0.0,
        }
        .seconds_since_j2000();
        let met = MetModel {
            f107: 136.0,
            f107_avg: 155.0,
            geomagnetic: GeomagneticIndex::Ap(9.0),
            solar_position: model,
        };
        met.evaluate(t, 45f64.to_radians(), (-120f64).to_radians(), 350e3)
            .unwrap()
    }

    /// `value` printed with the report's number of significant digits equals `published`.
    fn assert_digits(name: &str, value: f64, published: f64, digits: i32) {
        let scale = 10f64.powi(published.abs().log10().floor() as i32 - (digits - 1));
        let err = (value - published).abs() / scale;
        assert!(
            err <= 0.5,
            "{name}: {value:.7e} vs published {published:.4e} ({err:.2} units of the last digit)"
        );
    }

    #[test]
    fn report_sample_calculation() {
        let s = sample(SolarPositionModel::MetV2);
        let th = s.thermodynamics();
        println!("{s:#?}\n{th:#?}");
        // Temperatures. T∞ agrees to 1e-4 K. T is 1019.8499 against the printed 1019.849: the
        // program works in REAL*4 (ulp of L ≈ 1e4° is 1e-3°, worth ~5e-4 K of T∞ here), and
        // T follows T∞ with slope 0.99, so T inherits the ±0.0005 K rounding of the printed T∞
        // on top of its own ±0.0005 K: ≤ 1e-3 K is the published information.
        assert!(
            (s.exospheric_temperature - 1031.207).abs() <= 5e-4,
            "T∞ {}",
            s.exospheric_temperature
        );
        assert!(
            (s.temperature - 1019.849).abs() <= 1e-3,
            "T {}",
            s.temperature
        );
        // Everything else to the printed digits.
        let n = &s.number_density;
        assert_digits("N2", n.n2, 0.3289e14, 4);
        assert_digits("O2", n.o2, 0.1660e13, 4);
        assert_digits("O", n.o, 0.2811e15, 4);
        assert_digits("Ar", n.ar, 0.5398e10, 4);
        assert_digits("He", n.he, 0.5449e13, 4);
        assert_digits("H", n.h, 0.1000e7, 4);
        assert_digits("mean molecular weight", s.mean_molecular_weight, 17.110, 5);
        assert_digits("density", s.density, 0.9123e-11, 4);
        assert!((s.density.log10() - -11.040).abs() <= 5e-4);
        assert_digits("pressure", s.pressure, 0.4521e-5, 4);
        assert_digits("gravity", th.gravity, 8.80982, 6);
        assert_digits("gamma", th.gamma, 1.64095, 6);
        assert_digits("scale height", th.scale_height, 56254.6, 6);
        assert_digits("cp", th.cp, 1244.11, 6);
        assert_digits("cv", th.cv, 758.168, 6);
    }

    #[test]
    fn reference_solar_routine_is_close_to_report_routine() {
        // Same sample with the reference simulation's (older) solar-position routine: the Sun
        // differs by 0.004° in declination and 0.02° in hour angle, T∞ by 0.024 K.
        let a = sample(SolarPositionModel::MetV2);
        let b = sample(SolarPositionModel::Reference);
        assert!((a.exospheric_temperature - b.exospheric_temperature).abs() < 0.05);
        assert!(((a.density - b.density) / a.density).abs() < 2e-4);
        let t = CalendarDate {
            year: 1969,
            month: 1,
            day: 20,
            hour: 19,
            minute: 11,
            second: 0.0,
        }
        .seconds_since_j2000();
        let (sa, sb) = (
            solar_angles(t, SolarPositionModel::MetV2),
            solar_angles(t, SolarPositionModel::Reference),
        );
        assert!((sa.declination - sb.declination).abs().to_degrees() < 0.01);
        assert!(
            wrap_pi(sa.greenwich_hour_angle - sb.greenwich_hour_angle)
                .abs()
                .to_degrees()
                < 0.05
        );
        assert_eq!(sa.day_of_year, 20.0);
        assert_eq!(sb.day_of_year, 20.0);
    }

    #[test]
    fn solar_angles_sanity() {
        // 2007-11-20 0h UTC (NESC epoch): declination −19.6° (almanac), day 324; the Sun is near
        // the anti-meridian of Greenwich, shifted by the equation of time (+14 min ≈ +3.5°).
        let t = CalendarDate::NESC_EPOCH.seconds_since_j2000();
        for m in [SolarPositionModel::Reference, SolarPositionModel::MetV2] {
            let s = solar_angles(t, m);
            assert!(
                (s.declination.to_degrees() + 19.6).abs() < 0.1,
                "{m:?} {s:?}"
            );
            assert_eq!(s.day_of_year, 324.0);
            let gha = s.greenwich_hour_angle.to_degrees();
            assert!((gha.abs() - (180.0 - 3.5)).abs() < 0.5, "{m:?} {gha}");
        }
        // Day count at a leap year's end and the following 1 January.
        let dec31 = CalendarDate {
            year: 2008,
            month: 12,
            day: 31,
            hour: 23,
            minute: 59,
            second: 59.0,
        };
        assert_eq!(
            solar_angles(dec31.seconds_since_j2000(), SolarPositionModel::Reference).day_of_year,
            366.0
        );
        let jan1 = CalendarDate {
            year: 2009,
            month: 1,
            day: 1,
            hour: 0,
            minute: 0,
            second: 0.0,
        };
        assert_eq!(
            solar_angles(jan1.seconds_since_j2000(), SolarPositionModel::Reference).day_of_year,
            1.0
        );
    }

    #[test]
    fn gauss_rules_are_exact_for_polynomials() {
        for (n, deg) in [(4usize, 7i32), (5, 9), (6, 11)] {
            let f = |x: f64| x.powi(deg) + x.powi(deg - 1);
            let exact =
                (3f64.powi(deg + 1) - 1.0) / (deg + 1) as f64 + (3f64.powi(deg) - 1.0) / deg as f64;
            let got = gauss(n, 1.0, 3.0, &f);
            assert!(
                ((got - exact) / exact).abs() < 1e-14,
                "n={n}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn cell_nodes_integrate_as_gauss_bit_for_bit() {
        // Whole and truncated cells of every order, both sides of Z_X and cells ending a hair
        // above it (their nodes round onto Z_X: the mixed case), over a range of T∞.
        let mut tops: Vec<(usize, f64)> = Vec::new();
        for i in 0..8 {
            let (lo, hi) = (CELL_EDGES[i], CELL_EDGES[i + 1]);
            for k in 1..=40 {
                tops.push((i, lo + (hi - lo) * k as f64 / 40.0));
            }
        }
        for ulps in 1..64u64 {
            tops.push((2, f64::from_bits(Z_X.to_bits() + ulps)));
        }
        for t_inf in [500.0, 731.3, 1000.0, 1466.6, 2000.0] {
            let p = Profile::new(t_inf);
            for &(i, top) in &tops {
                let lo = CELL_EDGES[i];
                let (got, want) = if i == 0 {
                    (
                        CellNodes::new(4, lo, top, |x| mol_weight(x) * gravity(x)).integrate(&p),
                        gauss(4, lo, top, &|x: f64| {
                            mol_weight(x) * gravity(x) / p.temperature(x)
                        }),
                    )
                } else {
                    (
                        CellNodes::new(CELL_ORDER[i], lo, top, gravity).integrate(&p),
                        gauss(CELL_ORDER[i], lo, top, &|x: f64| {
                            gravity(x) / p.temperature(x)
                        }),
                    )
                };
                assert_eq!(
                    got.to_bits(),
                    want.to_bits(),
                    "T∞ {t_inf}, cell {i} to {top}"
                );
            }
            for (i, cell) in cell_nodes().iter().enumerate() {
                let g = CellNodes::new(CELL_ORDER[i], CELL_EDGES[i], CELL_EDGES[i + 1], |x| {
                    if i == 0 {
                        mol_weight(x) * gravity(x)
                    } else {
                        gravity(x)
                    }
                });
                assert_eq!(cell.integrate(&p).to_bits(), g.integrate(&p).to_bits());
            }
        }
        let mixed = (1..64u64).any(|u| {
            let top = f64::from_bits(Z_X.to_bits() + u);
            CellNodes::new(6, Z_X, top, gravity).side == Side::Mixed
        });
        assert!(mixed, "no cell with nodes on both sides of Z_X was tried");
    }

    #[test]
    fn batched_cell_integrals_are_each_cells_integral_bit_for_bit() {
        // `cell_integrals_g_over_t` takes the arctangents of every cell above Z_X in one pass;
        // each result must be that cell's own `integrate`, whole or truncated, at any altitude.
        for t_inf in [500.0, 731.3, 1000.0, 1466.6, 2000.0] {
            let p = Profile::new(t_inf);
            for k in 0..=600 {
                let z = 90.0 + 2410.0 * k as f64 / 600.0;
                let (got, temperature) = cell_integrals_g_over_t(&p, z, None);
                assert_eq!(
                    temperature.to_bits(),
                    p.temperature(z).to_bits(),
                    "T∞ {t_inf}, z {z}"
                );
                for i in 0..8 {
                    let (lo, hi) = (CELL_EDGES[i], CELL_EDGES[i + 1]);
                    let want = if i == 0 || lo >= z {
                        None
                    } else {
                        let cell = CellNodes::new(CELL_ORDER[i], lo, z.min(hi), gravity);
                        Some(cell.integrate(&p))
                    };
                    assert_eq!(
                        got[i].map(f64::to_bits),
                        want.map(f64::to_bits),
                        "T∞ {t_inf}, z {z}, cell {i}"
                    );
                }
            }
        }
    }

    #[test]
    fn tabulated_cells_agree_with_the_quadrature() {
        // With the tables, the whole cells are the whole-cell table's values and the truncated
        // one the truncated table's (from 160 km) or still its own quadrature bit for bit
        // (below); without them, everything is the quadrature's. The two differ by the tables'
        // accuracy only, so the diffusion integrals (sums) too; the local temperature is the
        // same value either way.
        for t_inf in [590.0, 731.3, 1000.0, 1466.6, 2000.0, 2999.0] {
            let p = Profile::new(t_inf);
            let w = cell_table::whole_cells(t_inf).expect("in the table");
            for k in 0..=600 {
                let z = 105.5 + 2394.0 * k as f64 / 600.0;
                let (with, t_with) = cell_integrals_g_over_t(&p, z, Some(&w));
                let (without, t_without) = cell_integrals_g_over_t(&p, z, None);
                assert_eq!(t_with.to_bits(), t_without.to_bits(), "T∞ {t_inf}, z {z}");
                for i in 1..8 {
                    let whole = z >= CELL_EDGES[i + 1];
                    let at = format!("T∞ {t_inf}, z {z}, cell {i}");
                    match (with[i], without[i]) {
                        (Some(a), Some(b)) if whole => {
                            assert_eq!(a.to_bits(), w[i].to_bits(), "{at}");
                            assert!(((a - b) / b).abs() <= 1e-14, "{at}");
                        }
                        (Some(a), Some(b)) => match truncated_table::truncated_cell(i, t_inf, z) {
                            Some(f) => {
                                assert_eq!(a.to_bits(), f.to_bits(), "{at}");
                                assert!(((a - b) / b).abs() <= 1e-14, "{at}");
                            }
                            None => assert_eq!(a.to_bits(), b.to_bits(), "{at}"),
                        },
                        (None, None) => assert!(CELL_EDGES[i] >= z),
                        other => panic!("{at}: {other:?}"),
                    }
                }
                let (a, b) = (sum_from(&with, 1), sum_from(&without, 1));
                assert!(
                    ((a - b) / b).abs() <= 1e-14,
                    "T∞ {t_inf}, z {z}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn temperature_profile_boundaries() {
        let p = Profile::new(1000.0);
        assert!((p.temperature(90.0) - T_90).abs() < 1e-10);
        // Zero gradient at 90 km, continuous value and slope at 125 km, asymptote T∞.
        let h = 1e-4;
        assert!(((p.temperature(90.0 + h) - p.temperature(90.0)) / h).abs() < 1e-2);
        let below = (p.temperature(125.0) - p.temperature(125.0 - h)) / h;
        let above = (p.temperature(125.0 + h) - p.temperature(125.0)) / h;
        assert!((below - above).abs() < 1e-3 && (below - p.gx).abs() < 1e-3);
        assert!((p.temperature(2500.0) - 1000.0).abs() < 0.1);
        // The mean molecular weight at 105 km is the value the diffusion region starts from.
        assert!((mol_weight(105.0) - 27.725_942_781_25).abs() < 1e-9);
        assert!((mol_weight(90.0) - 28.82).abs() < 0.3);
    }

    #[test]
    fn density_is_continuous_and_decreasing() {
        let met = MetModel::new(128.8, 128.8, 15.7);
        let t = CalendarDate {
            year: 2007,
            month: 11,
            day: 20,
            hour: 6,
            minute: 0,
            second: 0.0,
        }
        .seconds_since_j2000();
        let (lat, lon) = (0.6, -1.2);
        let mut prev = f64::INFINITY;
        let mut z = 90.0;
        while z <= 2500.0 {
            let s = met.evaluate(t, lat, lon, z * 1e3).unwrap();
            assert!(s.density > 0.0 && s.density < prev, "z={z}");
            prev = s.density;
            z += 0.5;
        }
        // Across the region boundaries the density is continuous (relative jump over ±1 mm
        // below 1e-6), except for jumps that belong to the model: at 105 km the partition of
        // eqs. 2–4 with the species' own masses conserves mass only to ~4e-6; at 170 km the
        // lower-thermosphere variation (eq. 26) stops, a step of at most S(170 km)·ln 10; at
        // 500 km hydrogen appears (~1.5e-4 of the density).
        let s170 = 0.014 * 80.0 * (-0.0013f64 * 80.0 * 80.0).exp() * std::f64::consts::LN_10;
        // At 500 km hydrogen starts (eq. 6) with its boundary density, below it is "negligible".
        let above = met.evaluate(t, lat, lon, 500e3 + 1e-3).unwrap();
        let h500 = above.number_density.h * SPECIES_MASS[I_H] / (1000.0 * AVOGADRO) / above.density;
        for (zb, tol) in [
            (105.0, 1e-5),
            (125.0, 1e-6),
            (160.0, 1e-6),
            (170.0, s170 + 1e-6),
            (200.0, 1e-6),
            (300.0, 1e-6),
            (440.0, 1e-6),
            (500.0, h500 + 1e-6),
            (1500.0, 1e-6),
        ] {
            let lo = met.evaluate(t, lat, lon, zb * 1e3 - 1e-3).unwrap().density;
            let hi = met.evaluate(t, lat, lon, zb * 1e3 + 1e-3).unwrap().density;
            let jump = ((hi - lo) / lo).abs();
            assert!(jump < tol, "jump {jump:e} at {zb} km");
        }
    }

    #[test]
    fn altitude_range_is_enforced() {
        let met = MetModel::new(128.8, 128.8, 15.7);
        for z in [89_999.0, 2_500_001.0, -1.0] {
            assert!(matches!(
                met.evaluate(0.0, 0.0, 0.0, z),
                Err(AtmosphereError::AltitudeOutOfRange { .. })
            ));
        }
        assert!(matches!(
            met.evaluate(0.0, 0.0, 0.0, f64::NAN),
            Err(AtmosphereError::NonFiniteInput)
        ));
        assert!(met.evaluate(0.0, 0.0, 0.0, 90_000.0).is_ok());
        assert!(met.evaluate(0.0, 0.0, 0.0, 2_500_000.0).is_ok());
    }

    #[test]
    fn kp_and_ap_indices() {
        // ap 9 and Kp 2 are near-equivalent levels (ΔTg 59.3 K vs 56.2 K).
        let t = 2.5e8;
        let a = MetModel {
            geomagnetic: GeomagneticIndex::Ap(9.0),
            ..MetModel::new(150.0, 150.0, 0.0)
        };
        let k = MetModel {
            geomagnetic: GeomagneticIndex::Kp(2.0),
            ..a
        };
        let (sa, sk) = (
            a.evaluate(t, 0.3, 0.1, 400e3).unwrap(),
            k.evaluate(t, 0.3, 0.1, 400e3).unwrap(),
        );
        let dtg_ap = 9.0 + 100.0 * (1.0 - (-0.72f64).exp());
        let dtg_kp = 56.0 + 0.03 * 2f64.exp();
        assert!(
            (sa.exospheric_temperature - sk.exospheric_temperature - (dtg_ap - dtg_kp)).abs()
                < 1e-9
        );
    }

    /// One unit of the solar routine's own rounding at `t`, rad: the ulps of its large
    /// arguments (the Sun's longitude before reduction, ≈ 300–900 rad, and the sidereal angle,
    /// ≈ 4e4°, in the Reference routine; the Julian date, ≈ 2.4e6 d, and the mean longitude and
    /// anomaly, ≈ 1e4°, in MetV2's), which the direct evaluation carries into both angles.
    fn routine_rounding(t: f64, model: SolarPositionModel) -> f64 {
        let ulp = |x: f64| f64::from_bits(x.abs().to_bits() + 1) - x.abs();
        let (day_index, f) = split_utc_day(t);
        let day = date_terms(day_index, model);
        match model {
            SolarPositionModel::Reference => {
                let fmjd = day.days_since_1956 + f;
                ulp(0.017_202_8 * fmjd) + ulp(day.gmst_0h_deg + 360.0) * (PI / 180.0)
            }
            SolarPositionModel::MetV2 => {
                // The Julian date's ulp (≈ 4.7e-10 d) moves the Sun by 8e-12 rad.
                let jd = JD_1970 + day_index + f;
                let n = jd - JD_J2000;
                (ulp(jd) * 0.985_647_4
                    + ulp(280.460 + 0.985_647_4 * n)
                    + ulp(357.528 + 0.985_600_3 * n))
                    * (PI / 180.0)
            }
        }
    }

    #[test]
    fn daily_fit_reproduces_the_solar_routine() {
        // 200 000 random instants of 1950–2100 plus the ulps around midnights, both routines:
        // the fitted angles against the routine evaluated directly, in units of the routine's
        // own rounding (its large arguments' ulps, up to 1.3e-13 rad), which the smooth series
        // does not follow. Measured maxima: declination 0.46 units, 1.2e-13 rad (Reference) and
        // 0.44, 3.5e-12 rad (MetV2); hour angle 1.75, 5.4e-13 rad and 0.14, 1.1e-12 rad. Bound:
        // interpolation at degree 8 amplifies the samples' noise by its Lebesgue constant,
        // ≈ 2.2, plus the direct value's own unit: 4 units (a truncation error of the series
        // would show as many more).
        let span = 150.0 * 365.25 * SECONDS_PER_DAY;
        let t0 = -50.0 * 365.25 * SECONDS_PER_DAY;
        let mut rng = math::TestRng::new(0x5eed_501a);
        let mut times: Vec<f64> = (0..200_000).map(|_| t0 + span * rng.uniform()).collect();
        for k in 0..2_000 {
            let midnight = (floor_f64((t0 + span * rng.uniform()) / SECONDS_PER_DAY) - 0.5)
                * SECONDS_PER_DAY
                + (k % 3) as f64 * 1e-6;
            times.extend([midnight - 1e-6, midnight, midnight + 1e-6]);
        }
        for model in [SolarPositionModel::Reference, SolarPositionModel::MetV2] {
            let (mut dec, mut gha, mut dec_abs, mut gha_abs) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for &t in &times {
                let (a, b) = (solar_angles(t, model), solar_angles_direct(t, model));
                assert_eq!(
                    (a.day_of_year, a.semiannual_factors),
                    (b.day_of_year, b.semiannual_factors)
                );
                let unit = routine_rounding(t, model);
                let (dd, dh) = (
                    (a.declination - b.declination).abs(),
                    wrap_pi(a.greenwich_hour_angle - b.greenwich_hour_angle).abs(),
                );
                (dec_abs, gha_abs) = (dec_abs.max(dd), gha_abs.max(dh));
                dec = dec.max(dd / unit);
                gha = gha.max(dh / unit);
            }
            println!("{model:?}: declination {dec:.3} units ({dec_abs:e} rad), hour angle {gha:.3} units ({gha_abs:e} rad)");
            assert!(dec <= 4.0, "{model:?}: declination off by {dec} units");
            assert!(gha <= 4.0, "{model:?}: hour angle off by {gha} units");
        }
    }

    #[test]
    fn date_memo_gives_the_values_computed_afresh() {
        // A memo carried across steps of 7 s through several midnights and a new year (the
        // 2007→2008 boundary), both solar routines: every value equals a fresh evaluation.
        let start = CalendarDate {
            year: 2007,
            month: 12,
            day: 30,
            hour: 22,
            minute: 0,
            second: 0.0,
        }
        .seconds_since_j2000();
        for model in [SolarPositionModel::Reference, SolarPositionModel::MetV2] {
            let mut memo = MetDayMemo::default();
            let mut days = std::collections::BTreeSet::new();
            for k in 0..40_000 {
                let t = start + 7.0 * k as f64;
                let kept = solar_angles_memo(t, model, &mut memo);
                assert_eq!(kept, solar_angles(t, model), "{model:?} t = {t}");
                days.insert(kept.day_of_year as i64);
            }
            assert_eq!(
                days.into_iter().collect::<Vec<_>>(),
                [1, 2, 3, 364, 365],
                "{model:?}"
            );
        }
    }

    #[test]
    fn evaluation_memo_gives_the_values_computed_afresh() {
        // One memo through models changing between calls (ap, Kp, activity levels) and across
        // midnights: every state equals a fresh evaluation.
        let models = [
            MetModel::new(128.8, 128.8, 15.7),
            MetModel::new(70.0, 70.0, 0.0),
            MetModel {
                geomagnetic: GeomagneticIndex::Kp(3.0),
                ..MetModel::new(250.0, 250.0, 25.0)
            },
        ];
        let start = CalendarDate::NESC_EPOCH.seconds_since_j2000();
        let mut memo = MetDayMemo::default();
        for k in 0..3_000 {
            let met = models[(k / 7) % models.len()];
            let t = start + 97.0 * k as f64;
            let at = Geodetic {
                lat_rad: 0.9 * (k as f64 * 0.01).sin(),
                lon_rad: k as f64 * 0.03,
                alt_m: 120e3 + 400.0 * k as f64,
            };
            let kept = met
                .evaluate_memo(&mut memo, t, &GeodeticTrig::from_angles(&at))
                .unwrap();
            assert_eq!(kept, met.evaluate_geodetic(t, &at).unwrap(), "k = {k}");
        }
    }

    /// Eq. 20 as the report writes it, in angles: the reference for the half-angle form.
    fn exospheric_temperature_from_angles(
        activity: ActivityTerms,
        f107_avg: f64,
        latitude: f64,
        declination: f64,
        hour_angle: f64,
        semiannual_factors: [f64; 2],
    ) -> f64 {
        const BETA: f64 = -0.645_771_8;
        const GAMMA: f64 = 0.750_491_6;
        let theta = 0.5 * (latitude + declination).abs();
        let eta = 0.5 * (latitude - declination).abs();
        let tau = wrap_pi(hour_angle + BETA + DIURNAL_P * (hour_angle + GAMMA).sin());
        let pow25 = |x: f64| x * x * x.sqrt();
        let s_theta = pow25(theta.sin());
        let c_eta = pow25(eta.cos());
        let c_tau = (0.5 * tau).cos().powi(3);
        let tl = activity.tc * (1.0 + DIURNAL_R * (s_theta + c_tau * (c_eta - s_theta)));
        let [f0, f1] = semiannual_factors;
        tl + activity.dtg + 2.41 + f107_avg * f0 * f1
    }

    /// The half-angle form of eq. 20 against the angle form over latitudes pole to pole
    /// (both poles and the equator exactly), the declination's range, hour angles and
    /// longitudes all round, including the points where θ, η or τ/2 reach the ends of
    /// their ranges: the two agree to the angle form's own rounding (T∞ ≈ 1 000 K, whose
    /// last place is 1.1e-13 K).
    #[test]
    fn half_angle_exospheric_temperature_is_the_report_formula() {
        assert_eq!(
            DIURNAL_GAMMA_SIN_COS,
            0.750_491_6_f64.sin_cos(),
            "γ's sine and cosine"
        );
        assert_eq!(
            DIURNAL_BETA_SIN_COS,
            (-0.645_771_8_f64).sin_cos(),
            "β's sine and cosine"
        );
        for k in 0..=2000 {
            let x = DIURNAL_P * (k as f64 / 1000.0 - 1.0);
            let (s, c) = small_sin_cos(x);
            let (s_ref, c_ref) = x.sin_cos();
            assert!((s - s_ref).abs() <= 1.5 * f64::EPSILON * x.abs(), "sin {x}");
            assert!((c - c_ref).abs() <= f64::EPSILON, "cos {x}");
        }
        let activity = MetModel::new(250.0, 200.0, 40.0).activity_terms();
        let semiannual = [0.3, -0.8];
        let mut rng = math::TestRng::new(0x7e_c0de);
        let mut worst: f64 = 0.0;
        let declinations = [0.0, 0.409, -0.409, 0.2];
        for i in 0..40_000 {
            let (lat, dec, gha, lon) = match i {
                // Ends of the ranges: θ = 0 (φ = −δ), η = 0 (φ = δ), the poles, τ near ±π.
                0..=3 => (-declinations[i], declinations[i], 0.3, 0.0),
                4..=7 => (declinations[i - 4], declinations[i - 4], 0.3, 0.0),
                8 => (FRAC_PI_2, 0.409, 1.0, 2.0),
                9 => (-FRAC_PI_2, -0.409, -1.0, -2.0),
                10 => (0.0, 0.0, PI - 0.645_771_8 + 0.1, 0.0),
                _ => (
                    FRAC_PI_2 * (2.0 * rng.uniform() - 1.0),
                    0.41 * (2.0 * rng.uniform() - 1.0),
                    PI * (2.0 * rng.uniform() - 1.0),
                    PI * (2.0 * rng.uniform() - 1.0),
                ),
            };
            let half_angle = exospheric_temperature(
                activity,
                200.0,
                lat.sin_cos(),
                dec,
                gha,
                lon.sin_cos(),
                semiannual,
            );
            let angles = exospheric_temperature_from_angles(
                activity,
                200.0,
                lat,
                dec,
                wrap_pi(gha + lon),
                semiannual,
            );
            worst = worst.max((half_angle - angles).abs());
        }
        println!("half-angle vs angle form of T∞: worst {worst:.2e} K");
        assert!(worst < 1e-12, "{worst}");
    }

    #[test]
    fn lower_boundary_factor_is_the_rounded_report_value() {
        let exact = RHO_90 * T_90 / M_90;
        assert!(
            (exact / RHO90_T90_OVER_M90 - 1.0 - 1.535e-6).abs() < 1e-9,
            "{exact}"
        );
    }
}
