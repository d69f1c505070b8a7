//! Linear gravity-gradient libration theory of the cylinder cases (10A/10C), shared by
//! `tests/reference_cases.rs` and `sixdof verify`: the long axis' in-plane and out-of-plane
//! angles relative to LVLH, period and amplitude of a sampled signal, and the pitch libration
//! with the eccentricity forcing of a near-circular orbit.

use crate::frames::attitude::t_j2000_to_lvlh;
use crate::math::{Quat, Vec3};
use crate::reference::analytic::{libration_periods, orbital_period};
use crate::sim::outputs::Outputs;
use crate::sim::scenario::Scenario;

/// In-plane and out-of-plane angles of the long (X) body axis relative to LVLH: the in-plane
/// angle from the LVLH X axis toward Z (the pitch of the roll-pitch-yaw sequence when
/// out-of-plane motion is small) and the out-of-plane angle toward LVLH Y.
pub fn long_axis_angles(o: &Outputs) -> (f64, f64) {
    let q = Quat::new(
        o.q_j2000_to_body[0],
        o.q_j2000_to_body[1],
        o.q_j2000_to_body[2],
        o.q_j2000_to_body[3],
    );
    let t_l = t_j2000_to_lvlh(&Vec3::from(o.r_j2000_m), &Vec3::from(o.v_j2000_m_s));
    let x = t_l * q.to_transform().transpose() * Vec3::x();
    ((-x.z).atan2(x.x), x.y.asin())
}

/// Mean period (from linearly interpolated zero crossings) and max amplitude of a signal;
/// `None` with fewer than 4 zero crossings.
pub fn period_and_amplitude(t: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let mut crossings = Vec::new();
    for i in 1..y.len() {
        if y[i - 1] == 0.0 || y[i - 1].signum() != y[i].signum() {
            crossings.push(t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]));
        }
    }
    let n = crossings.len();
    if n < 4 {
        return None;
    }
    let period = 2.0 * (crossings[n - 1] - crossings[0]) / (n - 1) as f64;
    Some((period, y.iter().map(|v| v.abs()).fold(0.0, f64::max)))
}

/// Linear pitch libration on a near-circular orbit, to first order in e: with α the long axis'
/// angle from the radial direction, ν̈ ≈ −2 e n² sin M gives α̈ + 3σ n² α = 2 e n² sin M
/// (σ = (Izz − Ixx)/Iyy), i.e. the book's free libration plus a forced term 2e/(3σ − 1)·sin M.
/// Our in-plane deviation is −α. Returns the predicted deviation at the given times.
pub fn pitch_theory(sc: &Scenario, t: &[f64], dev0: f64) -> Vec<f64> {
    let mu = sc.earth.mu_m3_s2;
    let (r0, v0) = (
        Vec3::from(sc.orbit.position_j2000_m),
        Vec3::from(sc.orbit.velocity_j2000_m_s),
    );
    let a = 1.0 / (2.0 / r0.norm() - v0.norm_squared() / mu);
    let n = (mu / a.powi(3)).sqrt();
    // Eccentricity and mean anomaly at epoch from e cos E = 1 − r/a, e sin E = r·v/√(μa).
    let (ecos, esin) = (1.0 - r0.norm() / a, r0.dot(&v0) / (mu * a).sqrt());
    let e = ecos.hypot(esin);
    let big_e = esin.atan2(ecos);
    let m0 = big_e - esin;
    let i = sc.vehicle.inertia_kg_m2;
    let sigma = (i[2][2] - i[0][0]) / i[1][1];
    let w = n * (3.0 * sigma).sqrt();
    let amp = 2.0 * e / (3.0 * sigma - 1.0);
    let alpha0 = -dev0;
    let c1 = alpha0 - amp * m0.sin();
    let c2 = -amp * n * m0.cos() / w;
    t.iter()
        .map(|&t| -(c1 * (w * t).cos() + c2 * (w * t).sin() + amp * (m0 + n * t).sin()))
        .collect()
}

/// The linear-theory libration periods (pitch, out-of-plane) of a scenario's vehicle on its
/// initial osculating orbit.
pub fn theory_periods(sc: &Scenario) -> (f64, f64) {
    let i = sc.vehicle.inertia_kg_m2;
    let (r0, v0) = (
        Vec3::from(sc.orbit.position_j2000_m),
        Vec3::from(sc.orbit.velocity_j2000_m_s),
    );
    let t_orbit = orbital_period(&r0, &v0, sc.earth.mu_m3_s2);
    libration_periods(t_orbit, i[0][0], i[1][1], i[2][2])
}

/// Measured libration of a run against the theory.
#[derive(Debug, Clone, PartialEq)]
pub struct Libration {
    /// Pitch (in-plane) period: measured and linear theory, s.
    pub pitch_period: (f64, f64),
    /// Pitch amplitude: measured and the theory with eccentricity forcing, rad.
    pub pitch_amplitude: (f64, f64),
    /// Out-of-plane period: measured and theory, s.
    pub oop_period: (f64, f64),
    /// Out-of-plane amplitude measured, rad (theory: the initial 1°).
    pub oop_amplitude: f64,
}

/// Measures the libration of rows of a cylinder case (long axis about the radial direction,
/// in-plane angle 90° at equilibrium). `None` if a signal has fewer than 4 zero crossings.
pub fn measure(sc: &Scenario, rows: &[Outputs]) -> Option<Libration> {
    let (p_pitch, p_oop) = theory_periods(sc);
    let t: Vec<f64> = rows.iter().map(|o| o.time_s).collect();
    let (pitch, oop): (Vec<f64>, Vec<f64>) = rows.iter().map(long_axis_angles).unzip();
    let pitch_dev: Vec<f64> = pitch
        .iter()
        .map(|p| p - std::f64::consts::FRAC_PI_2)
        .collect();
    let theory = pitch_theory(sc, &t, *pitch_dev.first()?);
    let (pp, pa) = period_and_amplitude(&t, &pitch_dev)?;
    let (_, ta) = period_and_amplitude(&t, &theory)?;
    let (op, oa) = period_and_amplitude(&t, &oop)?;
    Some(Libration {
        pitch_period: (pp, p_pitch),
        pitch_amplitude: (pa, ta),
        oop_period: (op, p_oop),
        oop_amplitude: oa,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_and_amplitude_of_a_sampled_sine() {
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * 5.0).collect();
        let w = 2.0 * std::f64::consts::PI / 3000.0;
        // Phase offset so no sample lands exactly on a zero.
        let y: Vec<f64> = t.iter().map(|t| 0.1 * (w * t + 0.3).sin()).collect();
        let (p, a) = period_and_amplitude(&t, &y).unwrap();
        assert!((p / 3000.0 - 1.0).abs() < 1e-4, "{p}");
        assert!((a - 0.1).abs() < 1e-5);
        assert!(period_and_amplitude(&t[..100], &y[..100]).is_none());
    }
}
