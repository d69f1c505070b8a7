//! Analytic references, independent of the integrators: the two-body (Kepler) solution and the
//! linearised gravity-gradient libration of an axisymmetric body.

use crate::math::Vec3;

/// Two-body propagation from (r0, v0) by Δt with Lagrange f and g functions in the
/// eccentric-anomaly difference ΔE (valid for elliptic orbits, robust at e → 0 since it never
/// forms the eccentricity vector or the argument of perigee).
pub fn kepler_propagate(r0: &Vec3, v0: &Vec3, mu: f64, dt: f64) -> (Vec3, Vec3) {
    let r0n = r0.norm();
    let a = 1.0 / (2.0 / r0n - v0.norm_squared() / mu);
    assert!(a > 0.0, "kepler_propagate needs an elliptic orbit");
    let sqrt_a = a.sqrt();
    let sigma0 = r0.dot(v0) / mu.sqrt();
    let n = (mu / (a * a * a)).sqrt();
    let m = n * dt;
    // Kepler's equation in ΔE: M = ΔE + σ0/√a (1 − cos ΔE) − (1 − r0/a) sin ΔE.
    let c1 = sigma0 / sqrt_a;
    let c2 = 1.0 - r0n / a;
    let mut de = m;
    for _ in 0..50 {
        let (s, c) = de.sin_cos();
        let one_minus_cos = 2.0 * (0.5 * de).sin().powi(2);
        let fval = de + c1 * one_minus_cos - c2 * s - m;
        let fder = 1.0 + c1 * s - c2 * c;
        let step = fval / fder;
        de -= step;
        if step.abs() < 1e-15 * de.abs().max(1.0) {
            break;
        }
    }
    let (s, _c) = de.sin_cos();
    let one_minus_cos = 2.0 * (0.5 * de).sin().powi(2);
    let r = a + (r0n - a) * (1.0 - one_minus_cos) + sigma0 * sqrt_a * s;
    let f = 1.0 - a / r0n * one_minus_cos;
    let g = dt - (a * a * a / mu).sqrt() * (de - s);
    let fdot = -(mu * a).sqrt() / (r * r0n) * s;
    let gdot = 1.0 - a / r * one_minus_cos;
    (f * r0 + g * v0, fdot * r0 + gdot * v0)
}

/// Orbital period of the osculating orbit, s.
pub fn orbital_period(r: &Vec3, v: &Vec3, mu: f64) -> f64 {
    let a = 1.0 / (2.0 / r.norm() - v.norm_squared() / mu);
    2.0 * std::f64::consts::PI * (a * a * a / mu).sqrt()
}

/// Linear gravity-gradient libration periods of a body in a circular orbit of period
/// `t_orbit`: in-plane (pitch) T/√(3 (Izz − Ixx)/Iyy) and out-of-plane T/√(4 (Iyy − Ixx)/Izz),
/// for a body whose long (minimum-inertia) axis X points along the radius.
pub fn libration_periods(t_orbit: f64, ixx: f64, iyy: f64, izz: f64) -> (f64, f64) {
    (
        t_orbit / (3.0 * (izz - ixx) / iyy).sqrt(),
        t_orbit / (4.0 * (iyy - ixx) / izz).sqrt(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kepler_closes_after_one_period_and_conserves_energy() {
        let mu = 3.986004415e14;
        let r0 = Vec3::new(-4_315_967.74, 960_356.20, 5_167_269.53);
        let v0 = Vec3::new(129.091037, -7_491.513855, 1_452.515654);
        let p = orbital_period(&r0, &v0, mu);
        let (r, v) = kepler_propagate(&r0, &v0, mu, p);
        assert!((r - r0).norm() < 1e-6, "{}", (r - r0).norm());
        assert!((v - v0).norm() < 1e-9);
        let (r, v) = kepler_propagate(&r0, &v0, mu, 1234.5);
        let e0 = v0.norm_squared() / 2.0 - mu / r0.norm();
        let e1 = v.norm_squared() / 2.0 - mu / r.norm();
        assert!(((e1 - e0) / e0).abs() < 1e-14);
        // Angular momentum conserved.
        assert!((r.cross(&v) - r0.cross(&v0)).norm() / r0.cross(&v0).norm() < 1e-14);
    }

    #[test]
    fn kepler_matches_circular_motion() {
        let mu = 3.986004415e14;
        let a: f64 = 7.0e6;
        let w = (mu / a.powi(3)).sqrt();
        let r0 = Vec3::new(a, 0.0, 0.0);
        let v0 = Vec3::new(0.0, a * w, 0.0);
        let t = 1000.0;
        let (r, _) = kepler_propagate(&r0, &v0, mu, t);
        let expect = Vec3::new(a * (w * t).cos(), a * (w * t).sin(), 0.0);
        assert!((r - expect).norm() < 1e-7);
    }
}
