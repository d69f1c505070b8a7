//! LVLH frame, Euler sequences and attitude initialisation.
//!
//! Conventions (confirmed on the reference t = 0 rows of 3B, 9D, 10D; tests below):
//! * LVLH: Z = −r̂ (toward the Earth centre), Y = −(r × v)/|r × v| (opposite the orbit
//!   normal), X = Y × Z (roughly along the velocity). `t_j2000_to_lvlh` has these axes as rows.
//! * An Euler sequence names the order in which elementary *frame* rotations are applied:
//!   yaw-pitch-roll (yaw first) gives `t_lvlh_to_body = rot_x(roll)·rot_y(pitch)·rot_z(yaw)`;
//!   roll-pitch-yaw gives `rot_z(yaw)·rot_y(pitch)·rot_x(roll)`.
//! * Roll, pitch and yaw are always the angles about body X, Y and Z respectively.

use crate::math::{rot_x, rot_y, rot_z, Mat3, Vec3};
use serde::{Deserialize, Serialize};

/// Axes of elementary rotations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Axis {
    X = 0,
    Y = 1,
    Z = 2,
}

fn rot(axis: Axis, a: f64) -> Mat3 {
    match axis {
        Axis::X => rot_x(a),
        Axis::Y => rot_y(a),
        Axis::Z => rot_z(a),
    }
}

/// The six Tait–Bryan sequences, named in the order the rotations are applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EulerSequence {
    YawPitchRoll,
    RollPitchYaw,
    PitchYawRoll,
    RollYawPitch,
    YawRollPitch,
    PitchRollYaw,
}

impl EulerSequence {
    /// Axes in application order (first, second, third).
    fn axes(self) -> [Axis; 3] {
        use Axis::*;
        match self {
            EulerSequence::YawPitchRoll => [Z, Y, X],
            EulerSequence::RollPitchYaw => [X, Y, Z],
            EulerSequence::PitchYawRoll => [Y, Z, X],
            EulerSequence::RollYawPitch => [X, Z, Y],
            EulerSequence::YawRollPitch => [Z, X, Y],
            EulerSequence::PitchRollYaw => [Y, X, Z],
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            EulerSequence::YawPitchRoll => "yaw-pitch-roll",
            EulerSequence::RollPitchYaw => "roll-pitch-yaw",
            EulerSequence::PitchYawRoll => "pitch-yaw-roll",
            EulerSequence::RollYawPitch => "roll-yaw-pitch",
            EulerSequence::YawRollPitch => "yaw-roll-pitch",
            EulerSequence::PitchRollYaw => "pitch-roll-yaw",
        }
    }
}

/// Roll (about X), pitch (about Y), yaw (about Z), radians.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EulerAngles {
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
}

impl EulerAngles {
    fn about(&self, axis: Axis) -> f64 {
        match axis {
            Axis::X => self.roll,
            Axis::Y => self.pitch,
            Axis::Z => self.yaw,
        }
    }
    fn set(&mut self, axis: Axis, v: f64) {
        match axis {
            Axis::X => self.roll = v,
            Axis::Y => self.pitch = v,
            Axis::Z => self.yaw = v,
        }
    }
}

/// Frame transformation (from reference to body) for an Euler sequence.
pub fn euler_to_transform(seq: EulerSequence, angles: &EulerAngles) -> Mat3 {
    let [i, j, k] = seq.axes();
    rot(k, angles.about(k)) * rot(j, angles.about(j)) * rot(i, angles.about(i))
}

/// Euler angles of a frame transformation for a sequence; the middle angle lies in [−π/2, π/2].
/// For `M = R_k(c)·R_j(b)·R_i(a)` with parity σ (+1 for cyclic X→Y→Z order):
/// b = σ·asin(M[k][i]), a = atan2(−σ M[k][j], M[k][k]), c = atan2(−σ M[j][i], M[i][i]).
pub fn transform_to_euler(seq: EulerSequence, m: &Mat3) -> EulerAngles {
    let [i, j, k] = seq.axes();
    let (i, j, k) = (i as usize, j as usize, k as usize);
    let sigma = if (j + 3 - i) % 3 == 1 { 1.0 } else { -1.0 };
    let b = (sigma * m[(k, i)]).clamp(-1.0, 1.0).asin();
    let a = (-sigma * m[(k, j)]).atan2(m[(k, k)]);
    let c = (-sigma * m[(j, i)]).atan2(m[(i, i)]);
    let axes = seq.axes();
    let mut e = EulerAngles::default();
    e.set(axes[0], a);
    e.set(axes[1], b);
    e.set(axes[2], c);
    e
}

/// J2000 → LVLH transformation for a position and velocity (J2000).
pub fn t_j2000_to_lvlh(r: &Vec3, v: &Vec3) -> Mat3 {
    let z = -r.normalize();
    let y = -r.cross(v).normalize();
    let x = y.cross(&z);
    Mat3::from_rows(&[x.transpose(), y.transpose(), z.transpose()])
}

/// Angular velocity of the LVLH frame wrt J2000, in LVLH axes: (0, −|r × v|/r², 0).
pub fn lvlh_rate_in_lvlh(r: &Vec3, v: &Vec3) -> Vec3 {
    Vec3::new(0.0, -r.cross(v).norm() / r.norm_squared(), 0.0)
}

/// How the initial body rate is specified.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialRate {
    /// At rest relative to LVLH.
    Lvlh,
    /// No rotation relative to J2000.
    InertialZero,
    /// LVLH rate plus the scenario's extra rate relative to LVLH, in body axes.
    LvlhPlusExtra,
    /// The given body rate with respect to the inertial frame, body axes (the lunar cases).
    InertialBody,
}

/// Initial attitude and rate relative to LVLH (`InertialBody`: `extra_rate_body` is the rate
/// with respect to the inertial frame). Returns (`t_j2000_to_body`, ω body wrt J2000 in
/// body axes).
pub fn initial_attitude(
    r: &Vec3,
    v: &Vec3,
    seq: EulerSequence,
    angles: &EulerAngles,
    rate: InitialRate,
    extra_rate_body: &Vec3,
) -> (Mat3, Vec3) {
    let t_lvlh_to_body = euler_to_transform(seq, angles);
    let t_j2000_to_body = t_lvlh_to_body * t_j2000_to_lvlh(r, v);
    let w_lvlh_body = t_lvlh_to_body * lvlh_rate_in_lvlh(r, v);
    let w = match rate {
        InitialRate::Lvlh => w_lvlh_body,
        InitialRate::InertialZero => Vec3::zeros(),
        InitialRate::LvlhPlusExtra => w_lvlh_body + extra_rate_body,
        InitialRate::InertialBody => *extra_rate_body,
    };
    (t_j2000_to_body, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: [EulerSequence; 6] = [
        EulerSequence::YawPitchRoll,
        EulerSequence::RollPitchYaw,
        EulerSequence::PitchYawRoll,
        EulerSequence::RollYawPitch,
        EulerSequence::YawRollPitch,
        EulerSequence::PitchRollYaw,
    ];

    #[test]
    fn euler_round_trip_all_sequences() {
        // Middle angles within (−π/2, π/2): the angles themselves come back.
        let e = EulerAngles {
            roll: 0.3,
            pitch: -0.7,
            yaw: 1.2,
        };
        // Any angles: the same rotation comes back (the triple may be the equivalent one).
        let big = EulerAngles {
            roll: 2.9,
            pitch: -2.2,
            yaw: 2.5,
        };
        for seq in ALL {
            let m = euler_to_transform(seq, &e);
            let back = transform_to_euler(seq, &m);
            assert!(
                (back.roll - e.roll).abs() < 1e-14
                    && (back.pitch - e.pitch).abs() < 1e-14
                    && (back.yaw - e.yaw).abs() < 1e-14,
                "{}: {back:?}",
                seq.name()
            );
            let m = euler_to_transform(seq, &big);
            let m2 = euler_to_transform(seq, &transform_to_euler(seq, &m));
            assert!((m - m2).abs().max() < 1e-14, "{}", seq.name());
        }
    }

    #[test]
    fn yaw_pitch_roll_matches_book_product() {
        let e = EulerAngles {
            roll: 0.1,
            pitch: -0.2,
            yaw: 0.3,
        };
        let m = euler_to_transform(EulerSequence::YawPitchRoll, &e);
        let expect = rot_x(0.1) * rot_y(-0.2) * rot_z(0.3);
        assert!((m - expect).abs().max() < 1e-16);
        let m = euler_to_transform(EulerSequence::RollPitchYaw, &e);
        let expect = rot_z(0.3) * rot_y(-0.2) * rot_x(0.1);
        assert!((m - expect).abs().max() < 1e-16);
    }

    #[test]
    fn lvlh_axes() {
        let r = Vec3::new(7.0e6, 0.0, 0.0);
        let v = Vec3::new(0.0, 7.5e3, 0.0);
        let t = t_j2000_to_lvlh(&r, &v);
        // Z toward Earth, Y opposite orbit normal (+Z_J2000 here), X along velocity.
        assert!((t * r.normalize() - Vec3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
        assert!((t * Vec3::z() - Vec3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
        assert!((t * v.normalize() - Vec3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
    }
}
