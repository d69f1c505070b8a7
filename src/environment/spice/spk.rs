//! SPK (ephemeris) segments of type 2, and the type-2 Chebyshev array that binary PCK segments
//! of type 2 share.
//!
//! A type-2 array is N records of RSIZE = 2 + 3·n doubles `[MID, RADIUS, cx(0..n), cy(0..n),
//! cz(0..n)]` and the trailer `[INIT, INTLEN, RSIZE, N]`; record i covers INIT + i·INTLEN ..
//! INIT + (i+1)·INTLEN TDB seconds past J2000, the argument is x = (t − MID)/RADIUS, and the
//! rate is the series' derivative divided by RADIUS.
//!
//! Evaluation is O(1) per call: the record index is computed from INIT and INTLEN, and the
//! coefficients are decoded once at load time, so there is no record cache to keep.

use super::daf::{Daf, Summary};
use super::SpiceError;

/// Largest number of coefficients per component this reader accepts.
pub const MAX_COEFFICIENTS: usize = 64;

/// A type-2 Chebyshev array (SPK type 2 position, PCK type 2 Euler angles).
#[derive(Debug, Clone)]
pub struct Type2 {
    /// Coverage claimed by the segment summary, TDB s past J2000.
    pub start_tdb_s: f64,
    pub end_tdb_s: f64,
    init: f64,
    intlen: f64,
    rsize: usize,
    n_records: usize,
    n_coef: usize,
    data: Vec<f64>,
}

impl Type2 {
    /// Decodes and checks the array at words `first ..= last` of `daf`; `what` names the
    /// segment in errors.
    pub fn read(
        daf: &Daf,
        start_tdb_s: f64,
        end_tdb_s: f64,
        first: i32,
        last: i32,
        what: &str,
    ) -> Result<Type2, SpiceError> {
        let bad = |m: String| SpiceError::BadFile {
            path: daf.path.clone(),
            what: format!("{what}: {m}"),
        };
        let words = daf.words(first, last, what)?;
        if words.len() < 4 + 5 {
            return Err(bad(format!(
                "{} words, too short for a type-2 array",
                words.len()
            )));
        }
        let tr = &words[words.len() - 4..];
        let (init, intlen, rsize_f, n_f) = (tr[0], tr[1], tr[2], tr[3]);
        let integral = |v: f64| v.is_finite() && v >= 1.0 && v.fract() == 0.0;
        let trailer_ok = init.is_finite()
            && intlen.is_finite()
            && intlen > 0.0
            && integral(rsize_f)
            && integral(n_f);
        if !trailer_ok {
            return Err(bad(format!(
                "trailer (INIT {init}, INTLEN {intlen}, RSIZE {rsize_f}, N {n_f}) invalid"
            )));
        }
        let (rsize, n_records) = (rsize_f as usize, n_f as usize);
        if rsize < 5 || (rsize - 2) % 3 != 0 || (rsize - 2) / 3 > MAX_COEFFICIENTS {
            return Err(bad(format!(
                "record size {rsize} is not 2 + 3·n with 1 ≤ n ≤ {MAX_COEFFICIENTS}"
            )));
        }
        if n_records * rsize + 4 != words.len() {
            return Err(bad(format!(
                "{n_records} records of {rsize} words and the trailer need {} words, the segment has {}",
                n_records * rsize + 4,
                words.len()
            )));
        }
        let covered_end = init + n_records as f64 * intlen;
        if !(start_tdb_s <= end_tdb_s && start_tdb_s >= init && end_tdb_s <= covered_end) {
            return Err(bad(format!(
                "claimed coverage {start_tdb_s} .. {end_tdb_s} s outside its records {init} .. {covered_end} s"
            )));
        }
        let mut data = words;
        data.truncate(n_records * rsize);
        for (i, r) in data.chunks_exact(rsize).enumerate() {
            // A NaN radius fails `> 0` as well.
            let radius_ok = r[1] > 0.0;
            if !radius_ok || r.iter().any(|v| !v.is_finite()) {
                return Err(bad(format!(
                    "record {i}: radius {} or a non-finite value",
                    r[1]
                )));
            }
        }
        Ok(Type2 {
            start_tdb_s,
            end_tdb_s,
            init,
            intlen,
            rsize,
            n_records,
            n_coef: (rsize - 2) / 3,
            data,
        })
    }

    /// Whether the claimed coverage holds `t` (NaN never).
    #[inline]
    pub fn covers(&self, tdb_s: f64) -> bool {
        tdb_s >= self.start_tdb_s && tdb_s <= self.end_tdb_s
    }

    /// Coefficients per component.
    pub fn n_coef(&self) -> usize {
        self.n_coef
    }

    /// The three components at `t` (file units) and, when `RATE`, their rates per second
    /// (zero otherwise). `t` must be covered (see [`Self::covers`]).
    #[inline]
    pub fn evaluate<const RATE: bool>(&self, tdb_s: f64) -> ([f64; 3], [f64; 3]) {
        // t ≥ INIT here, so truncation is the floor; the last record holds its end point.
        let i = (((tdb_s - self.init) / self.intlen) as usize).min(self.n_records - 1);
        let r = &self.data[i * self.rsize..(i + 1) * self.rsize];
        let (mid, radius) = (r[0], r[1]);
        let x = (tdb_s - mid) / radius;
        let n = self.n_coef;
        let (cx, rest) = r[2..].split_at(n);
        let (cy, cz) = rest.split_at(n);
        let value = clenshaw3([cx, cy, cz], x);
        let mut rate = [0.0; 3];
        if RATE {
            for (axis, c) in [cx, cy, cz].into_iter().enumerate() {
                rate[axis] = clenshaw_derivative(c, x) / radius;
            }
        }
        (value, rate)
    }
}

// The Chebyshev sums (shared with the libration reader in frames/, hence in math).
pub use crate::math::{clenshaw, clenshaw3, clenshaw_derivative};

/// One SPK segment: `target` relative to `center` in `frame`, type 2.
#[derive(Debug, Clone)]
pub struct SpkSegment {
    pub file: usize,
    pub target: i32,
    pub center: i32,
    pub frame: i32,
    pub name: String,
    pub data: Type2,
}

/// The SPK data types this reader evaluates.
pub const SUPPORTED_TYPES: &[i32] = &[2];

impl SpkSegment {
    /// Reads one SPK summary of file number `file`.
    pub fn read(daf: &Daf, file: usize, s: &Summary) -> Result<SpkSegment, SpiceError> {
        let [start, end] = [s.doubles[0], s.doubles[1]];
        let [target, center, frame, ty, first, last] =
            <[i32; 6]>::try_from(&s.ints[..6]).expect("NI = 6");
        let what = format!(
            "SPK segment '{}' ({} relative to {})",
            s.name,
            super::body_name(target),
            super::body_name(center)
        );
        if !SUPPORTED_TYPES.contains(&ty) {
            return Err(SpiceError::Unsupported {
                path: daf.path.clone(),
                what: format!(
                    "{what}: SPK data type {ty}; this reader evaluates type 2 (Chebyshev position, every JPL DE kernel)"
                ),
            });
        }
        if frame != super::FRAME_J2000 {
            return Err(SpiceError::Unsupported {
                path: daf.path.clone(),
                what: format!(
                    "{what}: reference frame id {frame}; this reader takes J2000 (1) only"
                ),
            });
        }
        Ok(SpkSegment {
            file,
            target,
            center,
            frame,
            name: s.name.clone(),
            data: Type2::read(daf, start, end, first, last, &what)?,
        })
    }
}
