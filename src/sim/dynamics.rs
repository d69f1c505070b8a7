//! Rigid-body state and equations of motion.
//!
//! State: centre-of-mass position and velocity in J2000, attitude quaternion J2000→body
//! (see [`crate::math::Quat`]), body angular velocity wrt J2000 in body axes. The body frame is
//! the structural frame translated to the centre of mass (no rotation), so body and structural
//! axes coincide and the inertia tensor given about the CoM in structural axes is the body one.

use crate::math::{Mat3, Quat, Vec3};
use nalgebra::SVector;

/// Number of scalar state components: r (3), v (3), q (4), ω (3).
pub const STATE_LEN: usize = 13;
pub type StateVec = SVector<f64, STATE_LEN>;

pub fn inertia_matrix(rows: &[[f64; 3]; 3]) -> Mat3 {
    Mat3::from_fn(|i, j| rows[i][j])
}

#[derive(Debug, Clone, PartialEq)]
pub struct MassProperties {
    pub mass_kg: f64,
    /// Centre of mass in the structural frame, m.
    pub cm_structural_m: Vec3,
    /// Inertia tensor about the CoM, body axes, kg·m².
    pub inertia_kg_m2: Mat3,
    pub inertia_inv: Mat3,
}

impl MassProperties {
    pub fn new(mass_kg: f64, cm_structural_m: Vec3, inertia_kg_m2: Mat3) -> Self {
        let inertia_inv = inertia_kg_m2
            .try_inverse()
            .expect("inertia validated positive definite");
        Self {
            mass_kg,
            cm_structural_m,
            inertia_kg_m2,
            inertia_inv,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    pub r_j2000_m: Vec3,
    pub v_j2000_m_s: Vec3,
    pub q_j2000_to_body: Quat,
    pub w_body_rad_s: Vec3,
}

impl BodyState {
    pub fn to_vec(&self) -> StateVec {
        let mut y = StateVec::zeros();
        y.fixed_rows_mut::<3>(0).copy_from(&self.r_j2000_m);
        y.fixed_rows_mut::<3>(3).copy_from(&self.v_j2000_m_s);
        y[6] = self.q_j2000_to_body.s;
        y.fixed_rows_mut::<3>(7).copy_from(&self.q_j2000_to_body.v);
        y.fixed_rows_mut::<3>(10).copy_from(&self.w_body_rad_s);
        y
    }

    pub fn from_vec(y: &StateVec) -> Self {
        Self {
            r_j2000_m: y.fixed_rows::<3>(0).into(),
            v_j2000_m_s: y.fixed_rows::<3>(3).into(),
            q_j2000_to_body: Quat {
                s: y[6],
                v: y.fixed_rows::<3>(7).into(),
            },
            w_body_rad_s: y.fixed_rows::<3>(10).into(),
        }
    }

    pub fn t_j2000_to_body(&self) -> Mat3 {
        self.q_j2000_to_body.to_transform()
    }

    pub fn is_finite(&self) -> bool {
        self.to_vec().iter().all(|x| x.is_finite())
    }
}

/// Translational acceleration (J2000) and torque (body axes) acting on the body.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Gravitational acceleration of the CoM, J2000, m/s².
    pub grav_accel_j2000: Vec3,
    /// Non-gravitational acceleration (forces / mass), J2000, m/s².
    pub nongrav_accel_j2000: Vec3,
    /// Total torque about the CoM, body axes, N·m.
    pub torque_body: Vec3,
}

/// State derivative from the loads: ṙ = v, v̇ = a, q̇ = ½ q ⊗ ω, I ω̇ = τ − ω × I ω.
pub fn state_derivative(state: &BodyState, mp: &MassProperties, loads: &Loads) -> StateVec {
    let w = &state.w_body_rad_s;
    let w_dot = mp.inertia_inv * (loads.torque_body - w.cross(&(mp.inertia_kg_m2 * w)));
    let q_dot = state.q_j2000_to_body.derivative(w);
    let mut d = StateVec::zeros();
    d.fixed_rows_mut::<3>(0).copy_from(&state.v_j2000_m_s);
    d.fixed_rows_mut::<3>(3)
        .copy_from(&(loads.grav_accel_j2000 + loads.nongrav_accel_j2000));
    d[6] = q_dot.s;
    d.fixed_rows_mut::<3>(7).copy_from(&q_dot.v);
    d.fixed_rows_mut::<3>(10).copy_from(&w_dot);
    d
}

/// Point-mass gravity: a = −μ r / |r|³.
pub fn point_mass_gravity(r: &Vec3, mu: f64) -> Vec3 {
    let r2 = r.norm_squared();
    -mu * r / (r2 * r2.sqrt())
}

/// Semi-major axis from the vis-viva equation, m.
pub fn semi_major_axis(r: &Vec3, v: &Vec3, mu: f64) -> f64 {
    1.0 / (2.0 / r.norm() - v.norm_squared() / mu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_free_symmetric_top_precesses_analytically() {
        // Axisymmetric body (I1 = I2): ω3 constant, transverse rate rotates at λ = (I3−I1)/I1·ω3.
        let i = Mat3::from_diagonal(&Vec3::new(2.0, 2.0, 5.0));
        let mp = MassProperties::new(1.0, Vec3::zeros(), i);
        let st = BodyState {
            r_j2000_m: Vec3::new(7e6, 0.0, 0.0),
            v_j2000_m_s: Vec3::zeros(),
            q_j2000_to_body: Quat::IDENTITY,
            w_body_rad_s: Vec3::new(0.1, 0.0, 0.3),
        };
        let d = state_derivative(&st, &mp, &Loads::default());
        let lambda = (5.0 - 2.0) / 2.0 * 0.3;
        // ω̇1 = −λ ω2 = 0, ω̇2 = λ ω1
        assert!((d[11] - lambda * 0.1).abs() < 1e-15 && d[10].abs() < 1e-15 && d[12].abs() < 1e-15);
    }

    #[test]
    fn state_vector_round_trip() {
        let st = BodyState {
            r_j2000_m: Vec3::new(1.0, 2.0, 3.0),
            v_j2000_m_s: Vec3::new(4.0, 5.0, 6.0),
            q_j2000_to_body: Quat::new(0.5, 0.5, 0.5, 0.5),
            w_body_rad_s: Vec3::new(7.0, 8.0, 9.0),
        };
        assert_eq!(BodyState::from_vec(&st.to_vec()), st);
    }

    #[test]
    fn circular_orbit_semi_major_axis() {
        let mu = 3.986004415e14;
        let r = Vec3::new(7.0e6, 0.0, 0.0);
        let v = Vec3::new(0.0, (mu / 7.0e6f64).sqrt(), 0.0);
        assert!((semi_major_axis(&r, &v, mu) - 7.0e6).abs() < 1e-6);
    }
}
