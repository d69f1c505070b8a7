//! Gravity-gradient torque.

use crate::math::{div2, Mat3, Vec3};

/// Spherical-Earth gravity-gradient torque about the CoM, body axes:
/// τ = 3μ/r³ · (r̂ × I r̂), with r the CoM position in body axes.
pub fn spherical_earth_torque(r_body_m: &Vec3, mu: f64, inertia_kg_m2: &Mat3) -> Vec3 {
    let r2 = r_body_m.norm_squared();
    let r = r2.sqrt();
    // r̂ = r/|r| and 3μ/r³ as two paired divisions (the same bits as four scalar ones): the
    // torque is on the attitude's chain from one integration stage to the next.
    let [ux, uy] = div2([r_body_m.x, r_body_m.y], [r, r]);
    let [uz, k] = div2([r_body_m.z, 3.0 * mu], [r, r2 * r]);
    let u = Vec3::new(ux, uy, uz);
    k * u.cross(&(inertia_kg_m2 * u))
}

/// Gravity-gradient torque from the gradient tensor G = ∂a/∂r (body axes):
/// τ = Σ m ρ × (G ρ) over the body, which with Σ m ρ ρᵀ = ½ tr(I)·1 − I and G symmetric is
/// τ_i = −ε_ijk (I G)_jk. For the point-mass G = μ/r³ (3 r̂ r̂ᵀ − 1) it equals
/// [`spherical_earth_torque`].
pub fn tensor_torque(g_body: &Mat3, inertia_kg_m2: &Mat3) -> Vec3 {
    let m = inertia_kg_m2 * g_body;
    Vec3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paired divisions give the bits of the scalar form 3μ/(r² r) · (r̂ × I r̂), r̂ = r/r,
    /// over attitudes all round (the station's inertia, products included).
    #[test]
    fn paired_divisions_are_the_scalar_form_bit_for_bit() {
        let i = Mat3::new(
            1.02e8, -6.96e6, -5.48e6, -6.96e6, 0.91e8, 5.90e5, -5.48e6, 5.90e5, 1.64e8,
        );
        let mu = 3.986004415e14;
        for k in 0..20_000 {
            let a = k as f64 * 0.00131;
            let r = 6.6e6 + 4e6 * (0.37 * a).sin().abs();
            let rb = Vec3::new(
                r * a.cos() * (1.3 * a).cos(),
                r * a.sin() * (1.3 * a).cos(),
                r * (1.3 * a).sin(),
            );
            let r2 = rb.norm_squared();
            let rn = r2.sqrt();
            let u = rb / rn;
            let scalar = 3.0 * mu / (r2 * rn) * u.cross(&(i * u));
            let got = spherical_earth_torque(&rb, mu, &i);
            for (g, w) in got.iter().zip(scalar.iter()) {
                assert_eq!(g.to_bits(), w.to_bits(), "{rb}");
            }
        }
    }

    #[test]
    fn torque_vanishes_on_principal_axes_and_matches_small_angle() {
        let i = Mat3::from_diagonal(&Vec3::new(500.0, 12_250.0, 12_250.0));
        let mu = 3.986004415e14;
        let r = 6.8e6;
        // Long axis along the radius: equilibrium.
        assert!(spherical_earth_torque(&Vec3::new(r, 0.0, 0.0), mu, &i).norm() < 1e-20);
        // Pitched by a small θ about Y: τ_y = −3 n² (I_zz − I_xx) θ (restoring, with n² = μ/r³).
        let th: f64 = 1e-4;
        let rb = Vec3::new(r * th.cos(), 0.0, r * th.sin());
        let tq = spherical_earth_torque(&rb, mu, &i);
        let n2 = mu / r.powi(3);
        let expect = -3.0 * n2 * (12_250.0 - 500.0) * th.sin() * th.cos();
        assert!(
            (tq.y - expect).abs() < 1e-12 * expect.abs(),
            "{} vs {expect}",
            tq.y
        );
    }
}
