//! The Moon's orientation: the DE421 lunar libration angles (the project's "SXLIBR" file, see
//! `data/README.md`; the container, format version 2, is [`crate::frames::chebyshev_file`]) and the MI (J2000/ICRF axes) → principal-axis (PA) rotation built from them.
//!
//! The angles are 3-1-3 Euler angles of the PA frame with respect to the ICRF, functions of TDB:
//! `M_mi_to_pa = R3(ψ)·R1(θ)·R3(φ)` (frame rotations, `v_pa = M·v_mi`). Each angle's Chebyshev
//! series is summed with Clenshaw's recurrence and the degree-0 coefficient added last: ψ is
//! ≈ 5 000 rad (not reduced modulo 2π), and a forward sum accumulates 3 ulp of rounding there,
//! Clenshaw at most one (9.1e-13 rad; `docs/spice-kernels.md`).

use crate::frames::chebyshev_file::{self, ContainerError};
use crate::frames::time::{JD_J2000, SECONDS_PER_DAY};
use crate::math::{clenshaw, clenshaw_derivative, rot_x, rot_z, Mat3, Vec3};
use std::path::Path;

const MAGIC: [u8; 8] = *b"SXLIBR\x00\x01";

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

/// The series' value and its derivative in x, each by Clenshaw's recurrence (the value's
/// degree-0 coefficient added last: it carries ψ's magnitude).
#[inline]
fn clenshaw_with_derivative(c: &[f64], x: f64) -> (f64, f64) {
    (clenshaw(c, x), clenshaw_derivative(c, x))
}

impl MoonOrientation {
    /// Reads (bounded: regular files only, see [`chebyshev_file::read`]) and validates a file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, LibrationError> {
        let p = path.as_ref();
        let name = p.display().to_string();
        let bytes = chebyshev_file::read(p).map_err(|source| LibrationError::Io {
            path: name.clone(),
            source,
        })?;
        Self::from_bytes(&bytes, &name)
    }

    /// Parses and validates the bytes of a libration file; `name` is used in error messages.
    pub fn from_bytes(bytes: &[u8], name: &str) -> Result<Self, LibrationError> {
        let f = chebyshev_file::parse(bytes, &MAGIC, &["angles"]).map_err(|e| {
            let what = match e {
                ContainerError::BadMagic { found } => format!(
                    "not an SXLIBR libration file (magic {found:02x?}, expected {MAGIC:02x?})"
                ),
                ContainerError::UnsupportedVersion { found } => {
                    ContainerError::version_message(found)
                }
                ContainerError::Truncated {
                    what,
                    expected,
                    found,
                } => format!("truncated: {what}: need {expected} bytes, file has {found}"),
                ContainerError::BadHeader(what) => format!("invalid header: {what}"),
                ContainerError::BadRecord { index, what } => format!("record {index}: {what}"),
                ContainerError::Checksum { expected, found } => format!(
                    "checksum mismatch (header says {expected:#018x}, the file hashes to \
                     {found:#018x}): file is corrupt or edited"
                ),
            };
            LibrationError::Bad {
                path: name.to_string(),
                what,
            }
        })?;
        let angles = f.blocks[0];
        Ok(Self {
            path: name.to_string(),
            source: f.source,
            start_jd: f.start_jd,
            end_jd: f.end_jd,
            start_s: f.start_s,
            end_s: f.end_s,
            record_s: f.record_s,
            n_records: f.n_records,
            record_len: f.record_len,
            n_coef: angles.n_coef,
            n_sub: angles.n_sub,
            coeffs: chebyshev_file::record_values(bytes).collect(),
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
        let (phi, dphi) = clenshaw_with_derivative(&c[..n], x);
        let (theta, dtheta) = clenshaw_with_derivative(&c[n..2 * n], x);
        let (psi, dpsi) = clenshaw_with_derivative(&c[2 * n..], x);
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
            let (v, d) = clenshaw_with_derivative(&c, x);
            assert!((v - direct).abs() < 1e-15, "{x}: {v} vs {direct}");
            assert!((d - deriv).abs() < 1e-14, "{x}: {d} vs {deriv}");
        }
    }

    #[test]
    fn bad_files_are_named() {
        let err = MoonOrientation::from_bytes(&[0u8; 600], "x.bin").unwrap_err();
        assert!(err.to_string().contains("x.bin"), "{err}");
        let dev = MoonOrientation::load("/dev/zero").unwrap_err().to_string();
        assert!(
            dev.contains("/dev/zero") && dev.contains("not a regular file"),
            "{dev}"
        );
    }

    const DE421_LIBRATIONS: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/de421_librations_2024_2031.bin"
    );

    /// The SXLIBR header is inside the checksum as the ephemeris header is (issue 19): DENUM,
    /// the window, the angles' descriptor and the free text, each edited consistently with the
    /// old checksum kept, are refused naming the file and the mismatch; re-sealed, the
    /// consistent edits are accepted (so the checksum is what refused them).
    #[test]
    fn every_header_field_class_is_inside_the_checksum() {
        let orig = std::fs::read(DE421_LIBRATIONS).unwrap();
        assert!(MoonOrientation::from_bytes(&orig, "ok.bin").is_ok());
        type Edit = Box<dyn Fn(&mut Vec<u8>)>;
        let edits: Vec<(&str, Edit, bool)> = vec![
            ("source name", Box::new(|b| b[20] = b'0'), true),
            ("provenance", Box::new(|b| b[40] ^= 0x20), true),
            (
                "DENUM",
                Box::new(|b| b[264..272].copy_from_slice(&440.0f64.to_le_bytes())),
                true,
            ),
            (
                "window (moved by one record)",
                Box::new(|b| {
                    for off in [192, 200] {
                        let v = f64::from_le_bytes(b[off..off + 8].try_into().unwrap());
                        b[off..off + 8].copy_from_slice(&(v + 32.0).to_le_bytes());
                    }
                }),
                false,
            ),
            (
                // 10 coefficients × 4 subintervals → 20 × 2: same record length.
                "layout",
                Box::new(|b| {
                    b[224..228].copy_from_slice(&20u32.to_le_bytes());
                    b[228..232].copy_from_slice(&2u32.to_le_bytes());
                }),
                true,
            ),
            ("padding", Box::new(|b| b[300] = 7), true),
        ];
        for (what, edit, valid_when_sealed) in &edits {
            let mut b = orig.clone();
            edit(&mut b);
            assert_ne!(b, orig, "{what}");
            let msg = MoonOrientation::from_bytes(&b, "edited.bin")
                .unwrap_err()
                .to_string();
            assert!(
                msg.contains("edited.bin") && msg.contains("checksum mismatch"),
                "{what}: {msg}"
            );
            chebyshev_file::seal(&mut b);
            let r = MoonOrientation::from_bytes(&b, "resealed.bin");
            assert_eq!(r.is_ok(), *valid_when_sealed, "{what}: {:?}", r.err());
        }
        let mut b = orig.clone();
        b[8..12].copy_from_slice(&1u32.to_le_bytes());
        let msg = MoonOrientation::from_bytes(&b, "old.bin")
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("old.bin") && msg.contains("scripts/extract_ephemeris.py"),
            "{msg}"
        );
    }
}
