//! Atmosphere models: the Marshall Engineering Thermosphere ([`met`]) and a constant density.
//!
//! Pure functions of time (UTC, seconds since J2000 in the UTC scale) and geodetic position.
//! Outside a model's altitude range the functions return [`AtmosphereError::AltitudeOutOfRange`]
//! and never clamp: the caller decides (and reports once).

pub mod met;
#[cfg(test)]
mod reference_6b;

pub use met::{
    GeomagneticIndex, MetDayMemo, MetModel, MetState, MetThermodynamics, SolarAngles,
    SolarPositionModel, SpeciesDensities, MET_AP_RANGE, MET_F107_AVG_RANGE, MET_F107_RANGE,
    MET_KP_RANGE, MET_MAX_ALTITUDE_M, MET_MIN_ALTITUDE_M,
};

use crate::frames::geodetic::{Geodetic, GeodeticTrig};
use thiserror::Error;

/// Why an atmosphere could not be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum AtmosphereError {
    #[error("altitude {altitude_m} m outside the model range {min_m}–{max_m} m")]
    AltitudeOutOfRange {
        altitude_m: f64,
        min_m: f64,
        max_m: f64,
    },
    #[error("non-finite atmosphere input")]
    NonFiniteInput,
}

/// The three solar/geomagnetic activity levels of the NESC cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolarActivityLevel {
    /// F10.7 = 70, mean 70, Ap = 0.
    Minimum,
    /// F10.7 = 128.8, mean 128.8, Ap = 15.7 (the NESC default).
    Mean,
    /// F10.7 = 250, mean 250, Ap = 25.
    Maximum,
}

/// Atmosphere selection of a scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Atmosphere {
    /// MET with daily F10.7, its centred six-rotation mean, and the linear index ap, using the
    /// reference simulation's solar-position routine.
    Met { f107: f64, f107_avg: f64, ap: f64 },
    /// Uniform density, kg/m³, at every altitude (NESC case 6A: 1.4e-12).
    Constant { density: f64 },
}

/// Density of NESC case 6A, kg/m³.
pub const NESC_CONSTANT_DENSITY: f64 = 1.4e-12;

/// Atmosphere state at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmosphereSample {
    /// Total mass density, kg/m³.
    pub density: f64,
    /// Local temperature, K (`None` for the constant-density model).
    pub temperature: Option<f64>,
}

impl Atmosphere {
    /// MET at one of the NESC activity levels.
    pub fn met_level(level: SolarActivityLevel) -> Self {
        let (f107, f107_avg, ap) = match level {
            SolarActivityLevel::Minimum => (70.0, 70.0, 0.0),
            SolarActivityLevel::Mean => (128.8, 128.8, 15.7),
            SolarActivityLevel::Maximum => (250.0, 250.0, 25.0),
        };
        Atmosphere::Met { f107, f107_avg, ap }
    }

    /// The constant-density atmosphere of NESC case 6A.
    pub fn nesc_constant() -> Self {
        Atmosphere::Constant {
            density: NESC_CONSTANT_DENSITY,
        }
    }

    /// Whether [`Atmosphere::evaluate`] depends on the place (the constant density does not).
    pub fn depends_on_position(&self) -> bool {
        matches!(self, Atmosphere::Met { .. })
    }

    /// The altitude check [`Atmosphere::evaluate`] makes first, alone: the same error for the
    /// same altitude, without evaluating the model (for a caller that needs only the check).
    pub fn check_altitude(&self, altitude_m: f64) -> Result<(), AtmosphereError> {
        match self {
            Atmosphere::Met { .. } => met::check_altitude(altitude_m),
            Atmosphere::Constant { .. } => Ok(()),
        }
    }

    /// Evaluate at UTC `utc_j2000_s` and geodetic latitude/longitude (rad) and altitude (m).
    /// `memo` keeps MET's date terms between calls (a fresh one for a single evaluation).
    pub fn evaluate(
        &self,
        memo: &mut MetDayMemo,
        utc_j2000_s: f64,
        latitude_rad: f64,
        longitude_rad: f64,
        altitude_m: f64,
    ) -> Result<AtmosphereSample, AtmosphereError> {
        let at = GeodeticTrig::from_angles(&Geodetic {
            lat_rad: latitude_rad,
            lon_rad: longitude_rad,
            alt_m: altitude_m,
        });
        self.evaluate_trig(memo, utc_j2000_s, &at)
    }

    /// [`Atmosphere::evaluate`] at geodetic coordinates given as sines and cosines (which is
    /// what MET uses; [`crate::frames::geodetic::fixed_to_geodetic_trig`] gives them without
    /// arctangents).
    pub fn evaluate_trig(
        &self,
        memo: &mut MetDayMemo,
        utc_j2000_s: f64,
        at: &GeodeticTrig,
    ) -> Result<AtmosphereSample, AtmosphereError> {
        match *self {
            Atmosphere::Met { f107, f107_avg, ap } => {
                let s = MetModel::new(f107, f107_avg, ap).evaluate_memo(memo, utc_j2000_s, at)?;
                Ok(AtmosphereSample {
                    density: s.density,
                    temperature: Some(s.temperature),
                })
            }
            Atmosphere::Constant { density } => Ok(AtmosphereSample {
                density,
                temperature: None,
            }),
        }
    }

    /// Total mass density, kg/m³.
    pub fn density(
        &self,
        utc_j2000_s: f64,
        latitude_rad: f64,
        longitude_rad: f64,
        altitude_m: f64,
    ) -> Result<f64, AtmosphereError> {
        let mut memo = MetDayMemo::default();
        self.evaluate(
            &mut memo,
            utc_j2000_s,
            latitude_rad,
            longitude_rad,
            altitude_m,
        )
        .map(|s| s.density)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesc_levels_and_constant_density() {
        assert_eq!(
            Atmosphere::met_level(SolarActivityLevel::Minimum),
            Atmosphere::Met {
                f107: 70.0,
                f107_avg: 70.0,
                ap: 0.0
            }
        );
        assert_eq!(
            Atmosphere::met_level(SolarActivityLevel::Mean),
            Atmosphere::Met {
                f107: 128.8,
                f107_avg: 128.8,
                ap: 15.7
            }
        );
        assert_eq!(
            Atmosphere::met_level(SolarActivityLevel::Maximum),
            Atmosphere::Met {
                f107: 250.0,
                f107_avg: 250.0,
                ap: 25.0
            }
        );
        let c = Atmosphere::nesc_constant();
        let s = c
            .evaluate(&mut MetDayMemo::default(), 2.5e8, 0.3, -1.0, 400e3)
            .unwrap();
        assert_eq!(
            s,
            AtmosphereSample {
                density: 1.4e-12,
                temperature: None
            }
        );
        // The constant model has no altitude range.
        assert_eq!(c.density(0.0, 0.0, 0.0, 5e6).unwrap(), 1.4e-12);
    }

    #[test]
    fn met_levels_order_and_range() {
        let t = 2.5e8;
        let rho = |l| {
            Atmosphere::met_level(l)
                .density(t, 0.5, 1.0, 400e3)
                .unwrap()
        };
        let (lo, mid, hi) = (
            rho(SolarActivityLevel::Minimum),
            rho(SolarActivityLevel::Mean),
            rho(SolarActivityLevel::Maximum),
        );
        assert!(lo < mid && mid < hi, "{lo:e} {mid:e} {hi:e}");
        assert!((1e-13..1e-11).contains(&mid));
        let mean = Atmosphere::met_level(SolarActivityLevel::Mean);
        let mut memo = MetDayMemo::default();
        let s = mean.evaluate(&mut memo, t, 0.5, 1.0, 400e3).unwrap();
        assert!(s.temperature.unwrap() > 500.0);
        let e = mean.evaluate(&mut memo, t, 0.5, 1.0, 80e3).unwrap_err();
        assert!(matches!(e, AtmosphereError::AltitudeOutOfRange { .. }));
        assert!(e.to_string().contains("80000"));
    }
}
