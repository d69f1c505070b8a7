//! The Moon's orientation: the DE421 lunar libration angles (the project's "SXLIBR" file, see
//! `data/README.md`) and the MI (J2000/ICRF axes) → principal-axis (PA) rotation built from them.
//!
//! The angles are 3-1-3 Euler angles of the PA frame with respect to the ICRF, functions of TDB:
//! `M_mi_to_pa = R3(ψ)·R1(θ)·R3(φ)` (frame rotations, `v_pa = M·v_mi`). Each angle's Chebyshev
//! series is summed with Clenshaw's recurrence and the degree-0 coefficient added last: ψ is
//! ≈ 5 000 rad (not reduced modulo 2π), and a forward sum accumulates 3 ulp of rounding there,
//! Clenshaw at most one (9.1e-13 rad; `docs/spice-kernels.md`).

use crate::frames::time::{JD_J2000, SECONDS_PER_DAY};
use crate::math::{rot_x, rot_z, Mat3, Vec3};
use std::path::Path;

const MAGIC: [u8; 8] = *b"SXLIBR\x00\x01";
const HEADER_LEN: usize = 512;
const MAX_COEFFICIENTS: usize = 32;

#[derive(Debug, thiserror::Error)]
pub enum LibrationError {
    #[error("libration file {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("libration file {path}: {what}")]
    Bad { path: String, what: String },
    #[error("libration file {path}: epoch TDB {tdb_j2000_s} s since J2000 (JD {jd:.6}) is outside the window JD {start_jd} .. {end_jd}")]
    OutsideWindow {
        path: String,
        tdb_j2000_s: f64,
        jd: f64,
        start_jd: f64,
        end_jd: f64,
    },
}

/// The three angles (rad) and their rates (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LibrationAngles {
    pub phi_rad: f64,
    pub theta_rad: f64,
    pub psi_rad: f64,
    pub phi_dot_rad_s: f64,
    pub theta_dot_rad_s: f64,
    pub psi_dot_rad_s: f64,
}

impl LibrationAngles {
    /// `M_mi_to_pa = R3(ψ)·R1(θ)·R3(φ)`.
    pub fn t_mi_to_pa(&self) -> Mat3 {
        rot_z(self.psi_rad) * rot_x(self.theta_rad) * rot_z(self.phi_rad)
    }

    /// Angular velocity of the PA frame with respect to MI, in PA axes, rad/s.
    pub fn omega_pa_rad_s(&self) -> Vec3 {
        let (st, ct) = self.theta_rad.sin_cos();
        let (sp, cp) = self.psi_rad.sin_cos();
        let (fd, td, pd) = (self.phi_dot_rad_s, self.theta_dot_rad_s, self.psi_dot_rad_s);
        Vec3::new(fd * st * sp + td * cp, fd * st * cp - td * sp, fd * ct + pd)
    }
}

/// A loaded libration file (immutable).
#[derive(Debug, Clone)]
pub struct MoonOrientation {
    path: String,
    source: String,
    start_jd: f64,
    end_jd: f64,
    start_s: f64,
    end_s: f64,
    record_s: f64,
    n_records: usize,
    record_len: usize,
    n_coef: usize,
    n_sub: usize,
    coeffs: Vec<f64>,
}

fn rd_u32(b: &[u8], off: usize) -> u32 {
    u32::from_le_bytes(b[off..off + 4].try_into().expect("4 bytes"))
}
fn rd_f64(b: &[u8], off: usize) -> f64 {
    f64::from_le_bytes(b[off..off + 8].try_into().expect("8 bytes"))
}

fn fnv1a64(data: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in data {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Clenshaw sum of `Σ c_j T_j(x)` and of its derivative in x, the degree-0 coefficient added
/// last (it carries ψ's magnitude; the small terms keep their own precision until then).
#[inline]
fn clenshaw(c: &[f64], x: f64) -> (f64, f64) {
    let n = c.len();
    let two_x = 2.0 * x;
    // Value: b_k = c_k + 2x b_{k+1} − b_{k+2}; f = c_0 + x b_1 − b_2.
    let (mut b1, mut b2) = (0.0, 0.0);
    for &ck in c[1..].iter().rev() {
        let b0 = ck + two_x * b1 - b2;
        (b2, b1) = (b1, b0);
    }
    let value = c[0] + (x * b1 - b2);
    // Derivative: T_j' = j U_{j−1}; Σ j c_j U_{j−1}(x) by the U recurrence (same form).
    let (mut d1, mut d2) = (0.0, 0.0);
    for j in (1..n).rev() {
        let d0 = j as f64 * c[j] + two_x * d1 - d2;
        (d2, d1) = (d1, d0);
    }
    // Σ_{k≥0} a_k U_k with a_k = (k+1) c_{k+1}: the recurrence ran from a_{n−2} down to a_0
    // (shifted by one), so the sum is d1 (U_0 = 1, U_1 = 2x: the same Clenshaw closure).
    (value, d1)
}

impl MoonOrientation {
    pub fn load(path: impl AsRef<Path>) -> Result<Self, LibrationError> {
        let p = path.as_ref();
        let name = p.display().to_string();
        let bytes = std::fs::read(p).map_err(|source| LibrationError::Io {
            path: name.clone(),
            source,
        })?;
        Self::from_bytes(&bytes, &name)
    }

    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Self, LibrationError> {
        let bad = |what: String| LibrationError::Bad {
            path: name.to_string(),
            what,
        };
        if bytes.len() < HEADER_LEN || bytes[..8] != MAGIC {
            return Err(bad(
                "not an SXLIBR libration file (magic or header missing)".into(),
            ));
        }
        if rd_u32(bytes, 8) != 1 || rd_u32(bytes, 12) as usize != HEADER_LEN {
            return Err(bad("unsupported version or header length".into()));
        }
        let end0 = bytes[16..32].iter().position(|&c| c == 0).unwrap_or(16);
        let source = String::from_utf8_lossy(&bytes[16..16 + end0]).into_owned();
        let start_jd = rd_f64(bytes, 192);
        let end_jd = rd_f64(bytes, 200);
        let record_days = rd_f64(bytes, 208);
        let n_records = rd_u32(bytes, 216) as usize;
        let record_len = rd_u32(bytes, 220) as usize;
        let (n_coef, n_sub, offset) = (
            rd_u32(bytes, 224) as usize,
            rd_u32(bytes, 228) as usize,
            rd_u32(bytes, 232) as usize,
        );
        let checksum = u64::from_le_bytes(bytes[312..320].try_into().expect("8 bytes"));
        if !(record_days > 0.0 && record_days.is_finite()) || n_records == 0 {
            return Err(bad(format!(
                "record length {record_days} days, {n_records} records"
            )));
        }
        if !(2..=MAX_COEFFICIENTS).contains(&n_coef)
            || n_sub == 0
            || offset != 2
            || record_len != 2 + 3 * n_coef * n_sub
        {
            return Err(bad(format!(
                "descriptor (n_coef {n_coef}, n_sub {n_sub}, offset {offset}) does not match record length {record_len}"
            )));
        }
        if (end_jd - start_jd - n_records as f64 * record_days).abs() > 1e-9 {
            return Err(bad(format!(
                "window JD {start_jd} .. {end_jd} does not hold {n_records} records"
            )));
        }
        let start_s = (start_jd - JD_J2000) * SECONDS_PER_DAY;
        let record_s = record_days * SECONDS_PER_DAY;
        if (start_s / 43_200.0).fract() != 0.0
            || (record_s / n_sub as f64 / 43_200.0).fract() != 0.0
        {
            return Err(bad("record grid not on half days".into()));
        }
        let expected = HEADER_LEN + n_records * record_len * 8;
        if bytes.len() != expected {
            return Err(bad(format!(
                "{} bytes, the header implies {expected}",
                bytes.len()
            )));
        }
        let body = &bytes[HEADER_LEN..];
        if fnv1a64(body) != checksum {
            return Err(bad("checksum mismatch (file damaged)".into()));
        }
        let coeffs: Vec<f64> = body
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect();
        for i in 0..n_records {
            let r = &coeffs[i * record_len..(i + 1) * record_len];
            let s = start_jd + i as f64 * record_days;
            if r[0] != s || r[1] != s + record_days || r.iter().any(|v| !v.is_finite()) {
                return Err(bad(format!("record {i} malformed (span or values)")));
            }
        }
        Ok(Self {
            path: name.to_string(),
            source,
            start_jd,
            end_jd,
            start_s,
            end_s: start_s + n_records as f64 * record_s,
            record_s,
            n_records,
            record_len,
            n_coef,
            n_sub,
            coeffs,
        })
    }

    /// Name of the source ephemeris (`"DE421"`).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Window, TDB seconds since J2000.
    pub fn window_tdb_j2000_s(&self) -> (f64, f64) {
        (self.start_s, self.end_s)
    }

    pub fn check_covers(&self, t0: f64, t1: f64) -> Result<(), LibrationError> {
        for t in [t0, t1] {
            self.angles(t)?;
        }
        Ok(())
    }

    /// The angles and rates at `tdb_j2000_s` (TDB seconds since J2000).
    pub fn angles(&self, tdb_j2000_s: f64) -> Result<LibrationAngles, LibrationError> {
        let t = tdb_j2000_s;
        if !(t >= self.start_s && t <= self.end_s) {
            return Err(LibrationError::OutsideWindow {
                path: self.path.clone(),
                tdb_j2000_s: t,
                jd: JD_J2000 + t / SECONDS_PER_DAY,
                start_jd: self.start_jd,
                end_jd: self.end_jd,
            });
        }
        let i = (((t - self.start_s) / self.record_s) as usize).min(self.n_records - 1);
        // Record start and subinterval length are exact multiples of 43 200 s, so the offset
        // into the subinterval is exact.
        let tau = t - (self.start_s + i as f64 * self.record_s);
        let sub_s = self.record_s / self.n_sub as f64;
        let k = ((tau / sub_s) as usize).min(self.n_sub - 1);
        let x = 2.0 * (tau - k as f64 * sub_s) / sub_s - 1.0;
        let n = self.n_coef;
        let base = i * self.record_len + 2 + k * 3 * n;
        let c = &self.coeffs[base..base + 3 * n];
        let dxdt = 2.0 / sub_s;
        let (phi, dphi) = clenshaw(&c[..n], x);
        let (theta, dtheta) = clenshaw(&c[n..2 * n], x);
        let (psi, dpsi) = clenshaw(&c[2 * n..], x);
        Ok(LibrationAngles {
            phi_rad: phi,
            theta_rad: theta,
            psi_rad: psi,
            phi_dot_rad_s: dphi * dxdt,
            theta_dot_rad_s: dtheta * dxdt,
            psi_dot_rad_s: dpsi * dxdt,
        })
    }

    /// MI → PA rotation at `tdb_j2000_s`.
    pub fn t_mi_to_pa(&self, tdb_j2000_s: f64) -> Result<Mat3, LibrationError> {
        Ok(self.angles(tdb_j2000_s)?.t_mi_to_pa())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clenshaw_matches_direct_chebyshev_sum_and_derivative() {
        let c = [0.3, -1.2, 0.7, 0.05, -0.02, 0.011];
        for &x in &[-1.0, -0.4, 0.0, 0.37, 1.0] {
            let acos = f64::acos(x);
            let direct: f64 = c
                .iter()
                .enumerate()
                .map(|(j, cj)| cj * (j as f64 * acos).cos())
                .sum();
            // T_j'(x) = j U_{j-1}(x), U by its recurrence.
            let mut u = vec![1.0, 2.0 * x];
            for k in 2..c.len() {
                u.push(2.0 * x * u[k - 1] - u[k - 2]);
            }
            let deriv: f64 = (1..c.len()).map(|j| c[j] * j as f64 * u[j - 1]).sum();
            let (v, d) = clenshaw(&c, x);
            assert!((v - direct).abs() < 1e-15, "{x}: {v} vs {direct}");
            assert!((d - deriv).abs() < 1e-14, "{x}: {d} vs {deriv}");
        }
    }

    #[test]
    fn bad_files_are_named() {
        let err = MoonOrientation::from_bytes(&[0u8; 600], "x.bin").unwrap_err();
        assert!(err.to_string().contains("x.bin"), "{err}");
    }
}
