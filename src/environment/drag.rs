//! Ballistic aerodynamic drag in a co-rotating atmosphere.
//!
//! The atmosphere rotates rigidly with the Earth at every altitude: its wind at position `r`
//! is `ω × r`. The rotation axis is an input (a vector in the frame of `r` and `v`), so the
//! caller chooses. The reference simulation (JEOD `WindVelocity`) uses the J2000 Z axis,
//! `ω = (0, 0, ω_E)` in J2000; the physically better Earth-fixed pole (`T_J2000→ECEFᵀ ẑ`,
//! ~0.1° away in 2007) tilts the ~500 m/s wind by ~1 m/s, which changes the 6B drag by ~8e-5
//! and its direction by ~3e-5 rad relative to the reference. The reference also evaluates the
//! wind (with the density) once per integration step at the step-start position and applies it
//! with the current velocity.

use crate::math::Vec3;

/// Earth rotation rate used for the co-rotating atmosphere, rad/s (the Earth-orientation
/// model's constant).
pub use crate::frames::earth_orientation::EARTH_ROTATION_RATE_RAD_S as EARTH_ROTATION_RATE;

/// Ballistic properties of a vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallisticDrag {
    /// Drag coefficient.
    pub cd: f64,
    /// Reference area, m².
    pub area_m2: f64,
    /// Mass, kg.
    pub mass_kg: f64,
}

impl BallisticDrag {
    /// Ballistic coefficient m / (Cd A), kg/m².
    pub fn ballistic_coefficient(&self) -> f64 {
        self.mass_kg / (self.cd * self.area_m2)
    }

    /// Drag acceleration for `density` (kg/m³) and velocity relative to the air `v_rel` (m/s).
    pub fn acceleration(&self, density: f64, v_rel: &Vec3) -> Vec3 {
        drag_acceleration(density, v_rel, self.cd, self.area_m2, self.mass_kg)
    }
}

/// Angular-velocity vector of the Earth: `rate` about the unit-normalised `pole`.
pub fn earth_angular_velocity(pole: &Vec3, rate: f64) -> Vec3 {
    pole.normalize() * rate
}

/// Velocity of the co-rotating atmosphere at `r`: `ω × r`.
pub fn atmosphere_wind(omega: &Vec3, r: &Vec3) -> Vec3 {
    omega.cross(r)
}

/// The reference's wind (JEOD `WindVelocity`): the atmosphere co-rotating about the J2000 Z
/// axis at [`EARTH_ROTATION_RATE`], `ω ẑ_J2000 × r`, J2000, m/s.
pub fn reference_wind_j2000(r_j2000_m: &Vec3) -> Vec3 {
    atmosphere_wind(&Vec3::new(0.0, 0.0, EARTH_ROTATION_RATE), r_j2000_m)
}

/// Velocity relative to the co-rotating atmosphere: `v − ω × r`.
pub fn relative_velocity(r: &Vec3, v: &Vec3, omega: &Vec3) -> Vec3 {
    v - omega.cross(r)
}

/// Ballistic drag acceleration `a = −½ ρ |v_rel| v_rel Cd A / m`, m/s².
pub fn drag_acceleration(density: f64, v_rel: &Vec3, cd: f64, area_m2: f64, mass_kg: f64) -> Vec3 {
    v_rel * (-0.5 * density * v_rel.norm() * cd * area_m2 / mass_kg)
}

/// [`drag_acceleration`] with Cd·A/m folded into `cd_area_per_mass` (m²/kg): the same value
/// as `drag_acceleration(density, v_rel, cd_area_per_mass, 1.0, 1.0)`, bit for bit (× 1 and
/// ÷ 1 are exact), without the division on the derivative's dependency chain.
#[inline]
pub fn drag_acceleration_folded(density: f64, v_rel: &Vec3, cd_area_per_mass: f64) -> Vec3 {
    v_rel * (-0.5 * density * v_rel.norm() * cd_area_per_mass)
}

/// Density recovered from a drag acceleration: `ρ = 2 m |a| / (Cd A |v_rel|²)` (the inverse of
/// [`drag_acceleration`]; used to check against reference logs).
pub fn density_from_drag(accel: &Vec3, v_rel: &Vec3, cd: f64, area_m2: f64, mass_kg: f64) -> f64 {
    2.0 * mass_kg * accel.norm() / (cd * area_m2 * v_rel.norm_squared())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folded_drag_is_the_general_formula_with_unit_area_and_mass() {
        let mut rng = crate::math::TestRng::new(0x2545_F491_4F6C_DD1D);
        let mut next = || rng.uniform();
        for _ in 0..10_000 {
            let v = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5) * 2e4;
            let (rho, k) = (next() * 1e-9, next() * 0.1);
            let a = drag_acceleration(rho, &v, k, 1.0, 1.0);
            let b = drag_acceleration_folded(rho, &v, k);
            for i in 0..3 {
                assert_eq!(a[i].to_bits(), b[i].to_bits());
            }
        }
    }

    #[test]
    fn drag_opposes_relative_velocity_with_analytic_magnitude() {
        let v_rel = Vec3::new(120.0, -7400.0, 1500.0);
        let (rho, cd, area, mass) = (3.2e-12, 2.2, 4.0, 500.0);
        let a = drag_acceleration(rho, &v_rel, cd, area, mass);
        // Direction: exactly anti-parallel.
        let cos = a.dot(&v_rel) / (a.norm() * v_rel.norm());
        assert!((cos + 1.0).abs() < 1e-15);
        assert!(a.cross(&v_rel).norm() <= 1e-12 * a.norm() * v_rel.norm());
        // Magnitude: ½ ρ v² Cd A / m.
        let v2 = v_rel.norm_squared();
        let expected = 0.5 * rho * v2 * cd * area / mass;
        assert!(((a.norm() - expected) / expected).abs() < 1e-15);
        // Sphere of NESC 6B/6C: m/(Cd A) = 50 kg/m²; at 7.5 km/s and 1e-11 kg/m³, 5.6e-6 m/s².
        let sphere = BallisticDrag {
            cd: 0.02,
            area_m2: 1.0,
            mass_kg: 1.0,
        };
        assert_eq!(sphere.ballistic_coefficient(), 50.0);
        let a_s = sphere.acceleration(1e-11, &Vec3::new(7500.0, 0.0, 0.0));
        assert!((a_s.x + 0.5 * 1e-11 * 7500.0f64.powi(2) / 50.0).abs() < 1e-20 && a_s.y == 0.0);
        // Inverse.
        let rho_back = density_from_drag(&a, &v_rel, cd, area, mass);
        assert!(((rho_back - rho) / rho).abs() < 1e-14);
        // Zero relative velocity and zero density give zero.
        assert_eq!(
            drag_acceleration(rho, &Vec3::zeros(), cd, area, mass),
            Vec3::zeros()
        );
        assert_eq!(
            drag_acceleration(0.0, &v_rel, cd, area, mass),
            Vec3::zeros()
        );
    }

    #[test]
    fn co_rotating_wind() {
        let omega = earth_angular_velocity(&Vec3::new(0.0, 0.0, 2.0), EARTH_ROTATION_RATE);
        assert_eq!(omega, Vec3::new(0.0, 0.0, EARTH_ROTATION_RATE));
        // On the equator at 6778 km the air moves east at ω r ≈ 494 m/s.
        let r = Vec3::new(6_778_137.0, 0.0, 0.0);
        let w = atmosphere_wind(&omega, &r);
        assert!((w - Vec3::new(0.0, EARTH_ROTATION_RATE * 6_778_137.0, 0.0)).norm() < 1e-9);
        // Over the pole there is no wind; the wind is always perpendicular to r and ω.
        assert!(atmosphere_wind(&omega, &Vec3::new(0.0, 0.0, 7e6)).norm() < 1e-12);
        let r2 = Vec3::new(-4_315_967.74, 960_356.20, 5_167_269.53);
        let w2 = atmosphere_wind(&omega, &r2);
        assert!(w2.dot(&r2).abs() < 1e-6 && w2.dot(&omega).abs() < 1e-15);
        let v = Vec3::new(129.091037, -7491.513855, 1452.515654);
        assert!((relative_velocity(&r2, &v, &omega) - (v - w2)).norm() < 1e-12);
        // A tilted pole: the wind follows the axis given.
        let tilted = earth_angular_velocity(&Vec3::new(0.0, 1e-3, 1.0), EARTH_ROTATION_RATE);
        assert!((tilted.norm() - EARTH_ROTATION_RATE).abs() < 1e-20);
        assert!(atmosphere_wind(&tilted, &r2).dot(&tilted).abs() < 1e-12);
    }
}
