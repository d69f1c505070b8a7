//! Binary PCK (orientation) segments of type 2: Chebyshev series of the 3-1-3 Euler angles
//! (φ, θ, ψ) of a body-fixed frame with respect to a base frame (J2000 here), with
//! M_base→body = R3(ψ)·R1(θ)·R3(φ) (NAIF's PCK Required Reading; for the DE421 lunar PA kernel
//! confirmed against CSPICE, `tests/data/README.md`).

use super::daf::{Daf, Summary};
use super::spk::Type2;
use super::SpiceError;
use crate::math::{rot_x, rot_z, Mat3, Vec3};

/// One PCK segment: the frame with class id `body` relative to `frame`, type 2.
#[derive(Debug, Clone)]
pub struct PckSegment {
    pub file: usize,
    /// Frame class id (31006 for NAIF's MOON_PA_DE421).
    pub body: i32,
    pub frame: i32,
    pub name: String,
    pub data: Type2,
}

impl PckSegment {
    /// Reads one PCK summary of file number `file`.
    pub fn read(daf: &Daf, file: usize, s: &Summary) -> Result<PckSegment, SpiceError> {
        let [start, end] = [s.doubles[0], s.doubles[1]];
        let [body, frame, ty, first, last] = <[i32; 5]>::try_from(&s.ints[..5]).expect("NI = 5");
        let what = format!("PCK segment '{}' (frame class id {body})", s.name);
        if ty != 2 {
            return Err(SpiceError::Unsupported {
                path: daf.path.clone(),
                what: format!("{what}: PCK data type {ty}; this reader evaluates type 2 (Chebyshev Euler angles)"),
            });
        }
        if frame != super::FRAME_J2000 {
            return Err(SpiceError::Unsupported {
                path: daf.path.clone(),
                what: format!("{what}: base frame id {frame}; this reader takes J2000 (1) only"),
            });
        }
        Ok(PckSegment {
            file,
            body,
            frame,
            name: s.name.clone(),
            data: Type2::read(daf, start, end, first, last, &what)?,
        })
    }
}

/// Orientation of a body-fixed frame relative to J2000 at one epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    /// Euler angles φ, θ, ψ (rad) and their rates (rad/s).
    pub angles_rad: [f64; 3],
    pub rates_rad_s: [f64; 3],
    /// v_body = M · v_j2000.
    pub m_j2000_to_body: Mat3,
    /// dM/dt (1/s).
    pub m_dot_j2000_to_body: Mat3,
    /// Angular velocity of the body frame relative to J2000, in J2000 axes (rad/s).
    pub omega_j2000_rad_s: Vec3,
    /// The same in body axes.
    pub omega_body_rad_s: Vec3,
}

impl Orientation {
    /// From the 3-1-3 angles and rates.
    pub fn from_euler_313(angles_rad: [f64; 3], rates_rad_s: [f64; 3]) -> Orientation {
        let [phi, theta, psi] = angles_rad;
        let [dphi, dtheta, dpsi] = rates_rad_s;
        let (r3psi, r1theta, r3phi) = (rot_z(psi), rot_x(theta), rot_z(phi));
        let m = r3psi * r1theta * r3phi;
        // dR3(a)/da = −[e3×]·R3(a), dR1(a)/da = −[e1×]·R1(a) (passive rotations).
        let d3 = |a: f64| {
            let (s, c) = a.sin_cos();
            Mat3::new(-s, c, 0.0, -c, -s, 0.0, 0.0, 0.0, 0.0)
        };
        let d1 = |a: f64| {
            let (s, c) = a.sin_cos();
            Mat3::new(0.0, 0.0, 0.0, 0.0, -s, c, 0.0, -c, -s)
        };
        let m_dot = d3(psi) * r1theta * r3phi * dpsi
            + r3psi * d1(theta) * r3phi * dtheta
            + r3psi * r1theta * d3(phi) * dphi;
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let omega_body = Vec3::new(
            dphi * st * sp + dtheta * cp,
            dphi * st * cp - dtheta * sp,
            dphi * ct + dpsi,
        );
        Orientation {
            angles_rad,
            rates_rad_s,
            m_j2000_to_body: m,
            m_dot_j2000_to_body: m_dot,
            omega_j2000_rad_s: m.transpose() * omega_body,
            omega_body_rad_s: omega_body,
        }
    }
}
