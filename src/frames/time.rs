//! Time scales of the simulation.
//!
//! Simulation time `t_sim` is seconds elapsed since the scenario epoch (a UTC calendar instant).
//! Every other scale is represented as seconds since the J2000 epoch JD 2451545.0 *in that scale*
//! (`t_tt_j2000_s`, `t_ut1_j2000_s`, ...). A single f64 of seconds (≈2.5e8 s in 2007) keeps
//! ~3e-8 s resolution, i.e. ~2e-12 rad of Earth rotation; a single-f64 Julian date would only keep
//! ~4e-5 s, too coarse to match the reference Earth orientation to 1e-10 rad.
//!
//! Offsets come from the scenario, never from a leap-second table: the NESC reference runs
//! override TAI−UTC with 32 s (not the historical 33 s) and use TAI−UT1 = 32.469 s.

use serde::{Deserialize, Serialize};

/// Seconds per day.
pub const SECONDS_PER_DAY: f64 = 86_400.0;
/// Julian date of the J2000 epoch (2000-01-01 12:00:00 in the scale at hand).
pub const JD_J2000: f64 = 2_451_545.0;
/// Days per Julian century.
pub const DAYS_PER_JULIAN_CENTURY: f64 = 36_525.0;
/// TT − TAI, seconds (exact by definition).
pub const TT_MINUS_TAI_S: f64 = 32.184;

/// A calendar instant (proleptic Gregorian), interpreted in the scale the caller states.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CalendarDate {
    pub year: i32,
    pub month: u32,
    pub day: u32,
    #[serde(default)]
    pub hour: u32,
    #[serde(default)]
    pub minute: u32,
    #[serde(default)]
    pub second: f64,
}

impl CalendarDate {
    /// Epoch of every NESC orbital case: UTC 2007-11-20 00:00:00.
    pub const NESC_EPOCH: CalendarDate = CalendarDate {
        year: 2007,
        month: 11,
        day: 20,
        hour: 0,
        minute: 0,
        second: 0.0,
    };

    /// Whole-day Julian day number at 0h of the date, as a Julian date (ends in .5).
    /// Fliegel–Van Flandern algorithm, exact in integer arithmetic.
    pub fn jd_at_midnight(&self) -> f64 {
        let (y, m, d) = (self.year as i64, self.month as i64, self.day as i64);
        let a = (14 - m) / 12;
        let yy = y + 4800 - a;
        let mm = m + 12 * a - 3;
        let jdn = d + (153 * mm + 2) / 5 + 365 * yy + yy / 4 - yy / 100 + yy / 400 - 32045;
        jdn as f64 - 0.5
    }

    /// Seconds since J2000 (JD 2451545.0) in the same scale as the calendar reading.
    pub fn seconds_since_j2000(&self) -> f64 {
        let days = self.jd_at_midnight() - JD_J2000; // exact: both are half-integers
        days * SECONDS_PER_DAY + self.hour as f64 * 3600.0 + self.minute as f64 * 60.0 + self.second
    }

    /// Validate field ranges; returns a message naming the bad field.
    pub fn validate(&self) -> Result<(), String> {
        if !(1..=12).contains(&self.month) {
            return Err(format!("month {} outside 1..=12", self.month));
        }
        if !(1..=31).contains(&self.day) {
            return Err(format!("day {} outside 1..=31", self.day));
        }
        if self.hour > 23 || self.minute > 59 || !(0.0..61.0).contains(&self.second) {
            return Err(format!(
                "time of day {:02}:{:02}:{} out of range",
                self.hour, self.minute, self.second
            ));
        }
        Ok(())
    }
}

/// The scenario's time model: UTC epoch plus fixed scale offsets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeModel {
    /// UTC of t_sim = 0, seconds since J2000 in the UTC scale (a pseudo-count: UTC has no
    /// uniform count across leap seconds, but with fixed offsets this is all the models need).
    pub epoch_utc_j2000_s: f64,
    /// TAI − UTC, seconds.
    pub tai_minus_utc_s: f64,
    /// TAI − UT1, seconds.
    pub tai_minus_ut1_s: f64,
}

impl TimeModel {
    /// The NESC cases' time model: epoch [`CalendarDate::NESC_EPOCH`], TAI − UTC = 32 s,
    /// TAI − UT1 = 32.469 s.
    pub fn nesc() -> Self {
        Self::new(&CalendarDate::NESC_EPOCH, 32.0, 32.469)
    }

    pub fn new(epoch_utc: &CalendarDate, tai_minus_utc_s: f64, tai_minus_ut1_s: f64) -> Self {
        Self {
            epoch_utc_j2000_s: epoch_utc.seconds_since_j2000(),
            tai_minus_utc_s,
            tai_minus_ut1_s,
        }
    }

    /// UTC seconds since J2000 (UTC scale) at simulation time `t_sim`.
    pub fn utc_j2000_s(&self, t_sim: f64) -> f64 {
        self.epoch_utc_j2000_s + t_sim
    }
    /// TAI seconds since J2000 (TAI scale).
    pub fn tai_j2000_s(&self, t_sim: f64) -> f64 {
        self.epoch_utc_j2000_s + self.tai_minus_utc_s + t_sim
    }
    /// TT seconds since J2000 (TT scale).
    pub fn tt_j2000_s(&self, t_sim: f64) -> f64 {
        self.epoch_utc_j2000_s + (self.tai_minus_utc_s + TT_MINUS_TAI_S) + t_sim
    }
    /// UT1 seconds since J2000 (UT1 scale).
    pub fn ut1_j2000_s(&self, t_sim: f64) -> f64 {
        self.epoch_utc_j2000_s + (self.tai_minus_utc_s - self.tai_minus_ut1_s) + t_sim
    }
    /// TDB seconds since J2000, approximated by TT: |TDB − TT| < 1.7 ms, which moves the Moon by
    /// < 2 m and the geocentric Sun by < 60 m along track — both negligible for third-body
    /// accelerations on a near-Earth orbit (relative effect < 1e-9).
    pub fn tdb_j2000_s(&self, t_sim: f64) -> f64 {
        self.tt_j2000_s(t_sim)
    }
    /// TDB from TT by the periodic series [`tdb_minus_tt_s`] (the Moon-centred cases).
    pub fn tdb_series_j2000_s(&self, t_sim: f64) -> f64 {
        let tt = self.tt_j2000_s(t_sim);
        tt + tdb_minus_tt_s(tt)
    }
}

/// Julian centuries since J2000 for a seconds-since-J2000 count.
/// TDB − TT, seconds, at `tt_j2000_s` (TT seconds since J2000): the 7-term periodic series of
/// USNO Circular 179 (Kaplan 2005, eq. 2.6; after Fairhead & Bretagnon 1990), good to ~10 µs
/// over 1600–2200 (checked against ERFA's full `dtdb` in `tests/lunar_cases.rs`). The Earth
/// cases keep TDB = TT ([`TimeModel::tdb_j2000_s`]); the Moon-centred cases use this.
pub fn tdb_minus_tt_s(tt_j2000_s: f64) -> f64 {
    let t = julian_centuries(tt_j2000_s);
    0.001_657 * (628.307_6 * t + 6.240_1).sin()
        + 0.000_022 * (575.338_5 * t + 4.297_0).sin()
        + 0.000_014 * (1_256.615_2 * t + 6.196_9).sin()
        + 0.000_005 * (606.977_7 * t + 4.021_2).sin()
        + 0.000_005 * (52.969_1 * t + 0.444_4).sin()
        + 0.000_002 * (21.329_9 * t + 5.543_1).sin()
        + 0.000_010 * t * (628.307_6 * t + 4.249_0).sin()
}

pub fn julian_centuries(t_j2000_s: f64) -> f64 {
    t_j2000_s / (SECONDS_PER_DAY * DAYS_PER_JULIAN_CENTURY)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesc_epoch_julian_date() {
        // 2007-11-20 00:00 is JD 2454424.5 (USNO calendar converter).
        let d = CalendarDate::NESC_EPOCH;
        assert_eq!(d.jd_at_midnight(), 2_454_424.5);
        assert_eq!(d.seconds_since_j2000(), 2879.5 * 86_400.0);
        // J2000 itself.
        let j = CalendarDate {
            year: 2000,
            month: 1,
            day: 1,
            hour: 12,
            minute: 0,
            second: 0.0,
        };
        assert_eq!(j.seconds_since_j2000(), 0.0);
        // A date before 1900-03 and a leap day exercise the Gregorian rules.
        let l = CalendarDate {
            year: 2000,
            month: 2,
            day: 29,
            hour: 0,
            minute: 0,
            second: 0.0,
        };
        assert_eq!(l.jd_at_midnight(), 2_451_603.5);
        let o = CalendarDate {
            year: 1858,
            month: 11,
            day: 17,
            hour: 0,
            minute: 0,
            second: 0.0,
        };
        assert_eq!(o.jd_at_midnight(), 2_400_000.5); // MJD 0
    }

    #[test]
    fn scale_offsets() {
        let d = CalendarDate::NESC_EPOCH;
        let tm = TimeModel::new(&d, 32.0, 32.469);
        let utc = tm.utc_j2000_s(10.0);
        assert_eq!(tm.tai_j2000_s(10.0) - utc, 32.0);
        assert!((tm.tt_j2000_s(10.0) - utc - 64.184).abs() < 1e-7);
        assert!((tm.ut1_j2000_s(10.0) - utc + 0.469).abs() < 1e-7);
    }

    #[test]
    fn calendar_validation_names_field() {
        let d = CalendarDate {
            year: 2007,
            month: 13,
            day: 20,
            hour: 0,
            minute: 0,
            second: 0.0,
        };
        assert!(d.validate().unwrap_err().contains("month"));
    }
}
