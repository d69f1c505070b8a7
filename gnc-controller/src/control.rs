//! The example flight-software attitude controller: quaternion-feedback PD with rate damping
//! toward LVLH hold, optional gyroscopic feed-forward and per-axis actuator saturation.
//!
//! Plain `f64` arithmetic on arrays, no dependencies, and every operation in a fixed, written
//! order: `scripts/closed_loop_fmpy.py` implements the same law in the same order, so the
//! Rust-master and fmpy closed loops give the same trajectory (to rounding, in practice bit
//! for bit).
//!
//! Conventions are those of the dynamics FMU (see its README):
//! * `q = (s, x, y, z)` is `q_eiToBody`, Hamilton, scalar first, with the frame transformation
//!   `T(q) = (s² − |v|²) I + 2 v vᵀ − 2 s [v×]`, `v_body = T(q) v_J2000`.
//! * LVLH: Z toward the Earth centre (−r̂), Y opposite the orbit normal (−(r × v)/|r × v|),
//!   X = Y × Z; its angular velocity wrt J2000, in LVLH axes, is `(0, −|r × v|/r², 0)`.
//!
//! The law, with `q_e = q_lvlh* ⊗ q` (so `T(q_e)` is the LVLH → body transformation), made
//! the short way round (`s_e ≥ 0`):
//!
//! ```text
//! e      = 2 v_e                                   (≈ rotation vector of body wrt LVLH, rad)
//! ω_ref  = T(q_e) (0, −|r × v|/r², 0)              (LVLH rate, body axes)
//! ω_e    = ω − ω_ref
//! τ      = −kp e − kd ω_e [+ ω × (J ω) + J (T(q_e) ω̇_lvlh − ω_e × ω_ref)]
//!                                                  then each axis clamped to ±τ_max
//! ```
//!
//! Near the target `J ω̇ ≈ −kp θ − kd θ̇` about each axis: natural frequency `√(kp/J)` and
//! damping ratio `kd / (2 √(kp J))`. The feed-forward cancels the gyroscopic torque, which is
//! not zero at LVLH hold for a vehicle whose pitch axis is not principal (the station's
//! products of inertia), and supplies the angular acceleration of the reference (the LVLH
//! rate varies with the orbit's small eccentricity): without it the PD holds a steady offset
//! (≈ 0.05° without the gyroscopic term, ≈ 1e-3° without the acceleration term on the case 2
//! orbit).

pub type V3 = [f64; 3];
/// `(s, x, y, z)`.
pub type Q = [f64; 4];

/// Gains, limits and vehicle inertia of the controller (its FMU parameters).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gains {
    /// Attitude gain, N·m per rad of `e = 2 v_e`.
    pub kp: f64,
    /// Rate gain, N·m per rad/s.
    pub kd: f64,
    /// Per-axis torque limit, N·m (used when `saturate`).
    pub torque_limit: f64,
    pub saturate: bool,
    /// Add the feed-forward `ω × (J ω) + J ω̇_ref`.
    pub feed_forward: bool,
    /// Inertia about the CoM, body axes, kg·m² (symmetric; rows).
    pub inertia: [V3; 3],
}

impl Gains {
    /// The defaults of the FMU: for the station (J ≈ 0.9–1.6e8 kg·m²) a natural frequency of
    /// 0.008–0.0105 rad/s, damping 0.78–1.05, limit 2000 N·m per axis.
    pub fn station() -> Self {
        Self {
            kp: 1.0e4,
            kd: 2.0e6,
            torque_limit: 2000.0,
            saturate: true,
            feed_forward: true,
            inertia: [
                [1.02e8, -6.96e6, -5.48e6],
                [-6.96e6, 0.91e8, 5.90e5],
                [-5.48e6, 5.90e5, 1.64e8],
            ],
        }
    }
}

/// What the controller reads from the dynamics FMU at a communication point.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Measurements {
    /// `q_eiToBody_s/x/y/z`.
    pub q: Q,
    /// `bodyAngularVelocityWrtEi_rad_s_Roll/Y/Z`.
    pub w: V3,
    /// `eiPosition_m_X/Y/Z`, `eiVelocity_m_s_X/Y/Z`.
    pub r: V3,
    pub v: V3,
}

/// The controller's command and diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Command {
    /// Body torque, N·m (`torqueBody_Nm_X/Y/Z` of the dynamics FMU).
    pub torque: V3,
    /// Angle between body and LVLH axes, deg.
    pub pointing_error_deg: f64,
    /// Body rate relative to LVLH, body axes, rad/s.
    pub rate_error: V3,
    /// Whether an axis was clamped.
    pub saturated: bool,
    /// Whether the measurements define a command ([`check_measurements`]); when false the
    /// torque is zero and the pointing and rate errors are NaN (undefined, never "on target").
    pub valid: bool,
}

/// Tolerance on the quaternion norm: the dynamics' output is unit to rounding.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;
/// Smallest sine of the angle between position and velocity that defines the LVLH frame.
pub const MIN_ORBIT_PLANE_SINE: f64 = 1e-9;

/// Checks that the measurements define an attitude and an LVLH frame: a finite unit
/// quaternion (within [`QUATERNION_NORM_TOLERANCE`]) and finite, non-zero, non-parallel
/// position and velocity. The error says which input is degenerate.
pub fn check_measurements(m: &Measurements) -> Result<(), String> {
    let qn = (m.q[0] * m.q[0] + m.q[1] * m.q[1] + m.q[2] * m.q[2] + m.q[3] * m.q[3]).sqrt();
    // NaN is refused too (the comparison is false).
    if (qn - 1.0).abs() > QUATERNION_NORM_TOLERANCE || qn.is_nan() {
        return Err(format!(
            "q_eiToBody_s/x/y/z has norm {qn}, not 1: no attitude"
        ));
    }
    if !m.w.iter().all(|x| x.is_finite()) {
        return Err("bodyAngularVelocityWrtEi_rad_s_* is not finite".into());
    }
    let (rn, vn) = (norm(&m.r), norm(&m.v));
    if !(rn.is_finite() && vn.is_finite()) {
        return Err("eiPosition_m_* or eiVelocity_m_s_* is not finite".into());
    }
    if rn == 0.0 {
        return Err("eiPosition_m_* is zero: no LVLH frame".into());
    }
    let hn = norm(&cross(&m.r, &m.v));
    if hn <= MIN_ORBIT_PLANE_SINE * rn * vn || hn.is_nan() {
        return Err(format!(
            "eiPosition_m_* and eiVelocity_m_s_* are parallel or the velocity is zero (|r × v| = {hn} m²/s): no orbit plane, no LVLH frame"
        ));
    }
    Ok(())
}

/// [`control`] when [`check_measurements`] accepts the measurements; otherwise the reason and
/// the safe command: zero torque, NaN errors, `valid = false`.
pub fn control_checked(g: &Gains, m: &Measurements) -> (Command, Option<String>) {
    match check_measurements(m) {
        Ok(()) => (control(g, m), None),
        Err(reason) => (
            Command {
                torque: [0.0; 3],
                pointing_error_deg: f64::NAN,
                rate_error: [f64::NAN; 3],
                saturated: false,
                valid: false,
            },
            Some(reason),
        ),
    }
}

fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: &V3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// J2000 → LVLH transformation (rows: the LVLH axes in J2000).
pub fn lvlh_axes(r: &V3, v: &V3) -> [V3; 3] {
    let rn = norm(r);
    let z = [-r[0] / rn, -r[1] / rn, -r[2] / rn];
    let h = cross(r, v);
    let hn = norm(&h);
    let y = [-h[0] / hn, -h[1] / hn, -h[2] / hn];
    let x = cross(&y, &z);
    [x, y, z]
}

/// The unit quaternion (scalar ≥ 0) whose `T(q)` is the orthonormal `t` (Shepperd: pivot on
/// the largest of the trace and the diagonal).
pub fn quat_from_transform(t: &[V3; 3]) -> Q {
    // T = Rᵀ with R the active rotation of q: r[i][j] = t[j][i].
    let r = |i: usize, j: usize| t[j][i];
    let tr = r(0, 0) + r(1, 1) + r(2, 2);
    let q = if tr >= r(0, 0) && tr >= r(1, 1) && tr >= r(2, 2) {
        let w4 = 2.0 * (1.0 + tr).sqrt();
        [
            w4 / 4.0,
            (r(2, 1) - r(1, 2)) / w4,
            (r(0, 2) - r(2, 0)) / w4,
            (r(1, 0) - r(0, 1)) / w4,
        ]
    } else if r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2) {
        let x4 = 2.0 * (1.0 + r(0, 0) - r(1, 1) - r(2, 2)).sqrt();
        [
            (r(2, 1) - r(1, 2)) / x4,
            x4 / 4.0,
            (r(0, 1) + r(1, 0)) / x4,
            (r(0, 2) + r(2, 0)) / x4,
        ]
    } else if r(1, 1) >= r(2, 2) {
        let y4 = 2.0 * (1.0 - r(0, 0) + r(1, 1) - r(2, 2)).sqrt();
        [
            (r(0, 2) - r(2, 0)) / y4,
            (r(0, 1) + r(1, 0)) / y4,
            y4 / 4.0,
            (r(1, 2) + r(2, 1)) / y4,
        ]
    } else {
        let z4 = 2.0 * (1.0 - r(0, 0) - r(1, 1) + r(2, 2)).sqrt();
        [
            (r(1, 0) - r(0, 1)) / z4,
            (r(0, 2) + r(2, 0)) / z4,
            (r(1, 2) + r(2, 1)) / z4,
            z4 / 4.0,
        ]
    };
    if q[0] < 0.0 {
        [-q[0], -q[1], -q[2], -q[3]]
    } else {
        q
    }
}

/// Hamilton product `a ⊗ b`.
pub fn quat_mul(a: &Q, b: &Q) -> Q {
    [
        a[0] * b[0] - (a[1] * b[1] + a[2] * b[2] + a[3] * b[3]),
        a[0] * b[1] + b[0] * a[1] + (a[2] * b[3] - a[3] * b[2]),
        a[0] * b[2] + b[0] * a[2] + (a[3] * b[1] - a[1] * b[3]),
        a[0] * b[3] + b[0] * a[3] + (a[1] * b[2] - a[2] * b[1]),
    ]
}

/// Attitude error `q_e = q_lvlh* ⊗ q` (LVLH → body), with `s_e ≥ 0`.
pub fn attitude_error(m: &Measurements) -> Q {
    let ql = quat_from_transform(&lvlh_axes(&m.r, &m.v));
    let qe = quat_mul(&[ql[0], -ql[1], -ql[2], -ql[3]], &m.q);
    if qe[0] < 0.0 {
        [-qe[0], -qe[1], -qe[2], -qe[3]]
    } else {
        qe
    }
}

/// Angle of an error quaternion, deg.
pub fn error_angle_deg(qe: &Q) -> f64 {
    let vn = norm(&[qe[1], qe[2], qe[3]]);
    // Not to_degrees(): the same constant as Python's math.degrees-free `* (180 / pi)`.
    (2.0 * vn.atan2(qe[0])) * (180.0 / std::f64::consts::PI)
}

/// The control law (module documentation).
pub fn control(g: &Gains, m: &Measurements) -> Command {
    let qe = attitude_error(m);
    let (s, x, y, z) = (qe[0], qe[1], qe[2], qe[3]);
    // LVLH rate, LVLH axes: (0, wy, 0); in body axes T(q_e) (0, wy, 0) = wy · column 1 of T.
    // LVLH rate (0, wy, 0) and its derivative (|r × v| constant: no torque-free change of
    // the orbit's angular momentum is modelled here), LVLH axes.
    let h = cross(&m.r, &m.v);
    let hn = norm(&h);
    let rn2 = m.r[0] * m.r[0] + m.r[1] * m.r[1] + m.r[2] * m.r[2];
    let rv = m.r[0] * m.v[0] + m.r[1] * m.v[1] + m.r[2] * m.v[2];
    let wy = -hn / rn2;
    let wy_dot = 2.0 * hn * rv / (rn2 * rn2);
    let vv = x * x + y * y + z * z;
    let col = [
        2.0 * x * y + 2.0 * s * z,
        s * s - vv + 2.0 * y * y,
        2.0 * y * z - 2.0 * s * x,
    ];
    let w_ref = [wy * col[0], wy * col[1], wy * col[2]];
    let w = m.w;
    let we = [w[0] - w_ref[0], w[1] - w_ref[1], w[2] - w_ref[2]];
    let e = [2.0 * x, 2.0 * y, 2.0 * z];
    let mut tau = [
        -g.kp * e[0] - g.kd * we[0],
        -g.kp * e[1] - g.kd * we[1],
        -g.kp * e[2] - g.kd * we[2],
    ];
    if g.feed_forward {
        let j = &g.inertia;
        let jm = |a: &V3| {
            [
                j[0][0] * a[0] + j[0][1] * a[1] + j[0][2] * a[2],
                j[1][0] * a[0] + j[1][1] * a[1] + j[1][2] * a[2],
                j[2][0] * a[0] + j[2][1] * a[1] + j[2][2] * a[2],
            ]
        };
        let gyro = cross(&w, &jm(&w));
        // Reference acceleration in body axes: T(q_e) ω̇_lvlh − ω_e × ω_ref.
        let wxr = cross(&we, &w_ref);
        let a_ref = [
            wy_dot * col[0] - wxr[0],
            wy_dot * col[1] - wxr[1],
            wy_dot * col[2] - wxr[2],
        ];
        let ja = jm(&a_ref);
        tau = [
            tau[0] + gyro[0] + ja[0],
            tau[1] + gyro[1] + ja[1],
            tau[2] + gyro[2] + ja[2],
        ];
    }
    let mut saturated = false;
    if g.saturate {
        for t in tau.iter_mut() {
            if *t > g.torque_limit {
                *t = g.torque_limit;
                saturated = true;
            } else if *t < -g.torque_limit {
                *t = -g.torque_limit;
                saturated = true;
            }
        }
    }
    Command {
        torque: tau,
        pointing_error_deg: error_angle_deg(&qe),
        rate_error: we,
        saturated,
        valid: true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_measurements_are_never_on_target() {
        let good = at_target();
        assert!(control_checked(&Gains::station(), &good).1.is_none());
        let cases: [(&str, Measurements); 4] = [
            (
                "norm 0",
                Measurements {
                    q: [0.0; 4],
                    ..good
                },
            ),
            (
                "is zero",
                Measurements {
                    r: [0.0; 3],
                    ..good
                },
            ),
            (
                "parallel",
                Measurements {
                    v: [good.r[0] * 1e-3, good.r[1] * 1e-3, good.r[2] * 1e-3],
                    ..good
                },
            ),
            (
                "norm 2",
                Measurements {
                    q: [2.0, 0.0, 0.0, 0.0],
                    ..good
                },
            ),
        ];
        for (want, m) in cases {
            // The unchecked law called "zero error" on these.
            let (c, why) = control_checked(&Gains::station(), &m);
            let why = why.unwrap_or_else(|| panic!("{want}: accepted"));
            assert!(why.contains(want), "{why}");
            assert!(!c.valid && c.pointing_error_deg.is_nan() && c.torque == [0.0; 3]);
        }
    }

    /// A circular-orbit state: r along J2000 X, v along Y.
    fn orbit() -> (V3, V3) {
        ([7.0e6, 0.0, 0.0], [0.0, 7.546e3, 0.0])
    }

    /// LVLH-hold measurements: q = q_lvlh, ω = LVLH rate in body (= LVLH) axes.
    fn at_target() -> Measurements {
        let (r, v) = orbit();
        let q = quat_from_transform(&lvlh_axes(&r, &v));
        let wy = -norm(&cross(&r, &v)) / (r[0] * r[0]);
        Measurements {
            q,
            w: [0.0, wy, 0.0],
            r,
            v,
        }
    }

    /// `q` rotated (actively, about body axis `axis`) by `angle`.
    fn rotated(q: &Q, axis: usize, angle: f64) -> Q {
        let mut d = [(angle / 2.0).cos(), 0.0, 0.0, 0.0];
        d[axis + 1] = (angle / 2.0).sin();
        quat_mul(q, &d)
    }

    #[test]
    fn lvlh_quaternion_transforms_r_to_minus_z() {
        let (r, v) = orbit();
        let q = quat_from_transform(&lvlh_axes(&r, &v));
        // T(q) r̂ = (0, 0, −1)
        let (s, x, y, z) = (q[0], q[1], q[2], q[3]);
        let vv = x * x + y * y + z * z;
        // first column of T times 1 (r̂ = X): T[.,0]
        let t0 = [
            s * s - vv + 2.0 * x * x,
            2.0 * y * x - 2.0 * s * z,
            2.0 * z * x + 2.0 * s * y,
        ];
        assert!(
            (t0[0]).abs() < 1e-15 && t0[1].abs() < 1e-15 && (t0[2] + 1.0).abs() < 1e-15,
            "{t0:?}"
        );
    }

    #[test]
    fn zero_torque_at_the_target_without_feed_forward() {
        let g = Gains {
            feed_forward: false,
            ..Gains::station()
        };
        let c = control(&g, &at_target());
        for t in c.torque {
            assert!(t.abs() < 1e-9, "{:?}", c.torque);
        }
        assert!(c.pointing_error_deg < 1e-12);
        assert!(!c.saturated);
    }

    #[test]
    fn feed_forward_at_the_target_is_the_gyroscopic_torque() {
        let g = Gains::station();
        let m = at_target();
        let c = control(&g, &m);
        let j = &g.inertia;
        let wy = m.w[1];
        // ω = (0, wy, 0): ω × Jω = wy² (J_yz, 0, −J_xy)... = (wy·(J_zy wy), 0, −wy·(J_xy wy))
        let expect = [wy * j[2][1] * wy, 0.0, -wy * j[0][1] * wy];
        for k in 0..3 {
            assert!(
                (c.torque[k] - expect[k]).abs() < 1e-9,
                "{:?} vs {expect:?}",
                c.torque
            );
        }
        assert!(
            expect[2].abs() > 1.0,
            "the station needs a holding torque: {expect:?}"
        );
    }

    #[test]
    fn restoring_torque_opposes_the_error_about_each_axis() {
        let g = Gains {
            feed_forward: false,
            saturate: false,
            ..Gains::station()
        };
        let base = at_target();
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let angle = sign * 0.01;
                let m = Measurements {
                    q: rotated(&base.q, axis, angle),
                    ..base
                };
                let c = control(&g, &m);
                // Small angle: τ ≈ −kp·θ about the axis (plus the small rate term of the
                // reference rate rotated into the displaced axes).
                assert!(
                    c.torque[axis] * sign < 0.0,
                    "axis {axis}, angle {angle}: {:?}",
                    c.torque
                );
                assert!(
                    (c.torque[axis] + g.kp * angle).abs() < 0.02 * g.kp * 0.01,
                    "axis {axis}: {:?}",
                    c.torque
                );
                assert!((c.pointing_error_deg - 0.01f64.to_degrees()).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn rate_damping_opposes_the_relative_rate() {
        let g = Gains {
            feed_forward: false,
            saturate: false,
            ..Gains::station()
        };
        let mut m = at_target();
        m.w[0] += 1e-4;
        let c = control(&g, &m);
        assert!((c.torque[0] + g.kd * 1e-4).abs() < 1e-6, "{:?}", c.torque);
        assert!((c.rate_error[0] - 1e-4).abs() < 1e-15);
    }

    #[test]
    fn saturation_clamps_each_axis_and_is_reported() {
        let g = Gains::station();
        let base = at_target();
        let m = Measurements {
            q: rotated(&base.q, 1, 0.5),
            ..base
        };
        let c = control(&g, &m);
        assert!(c.saturated);
        assert_eq!(c.torque[1], -g.torque_limit);
        let free = control(
            &Gains {
                saturate: false,
                ..g
            },
            &m,
        );
        assert!(free.torque[1] < -g.torque_limit);
        assert!(!free.saturated);
    }

    #[test]
    fn the_short_way_round() {
        // q and −q are the same attitude: the same command.
        let g = Gains::station();
        let base = at_target();
        let q = rotated(&base.q, 2, 0.3);
        let a = control(&g, &Measurements { q, ..base });
        let b = control(
            &g,
            &Measurements {
                q: [-q[0], -q[1], -q[2], -q[3]],
                ..base
            },
        );
        assert_eq!(a, b);
    }
}
