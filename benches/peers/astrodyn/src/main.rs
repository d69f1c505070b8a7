//! Peer benchmark: case 3B's work done with astrodyn 0.2.0's models (a Rust port of JEOD).
//!
//! The same work as `sixdof run --case 3B`: a 6-DOF rigid body (translation + attitude,
//! 13-component state) integrated with classical RK4 at h = 1/32 s for 8 h (921 600 steps),
//! gravity = astrodyn's point mass + Gottlieb spherical harmonics from its embedded GGM05C
//! fixture truncated to 8×8 (the fixture's μ and R), Earth orientation = astrodyn's
//! IAU-1976 precession, IAU-1980 nutation and GAST rotation with JEOD's schedule
//! (precession–nutation refreshed at step starts that are multiples of 60 s, the sidereal
//! angle at every derivative call with the equation of the equinoxes of the last refresh),
//! time offsets TAI−UTC = 32 s, TAI−UT1 = 32.469 s, TT = TAI + 32.184 s, epoch
//! 2007-11-20 00:00:00 UTC. No torque (3B has none). The integrator loop and the
//! attitude kinematics are written here (q̇ = ½ q ⊗ (0, ω), Euler's equations with the case's
//! inertia), since astrodyn's own host is not published; every model call is astrodyn's.
//!
//! Usage: `astrodyn-peer [DURATION_S] [qs qx qy qz wx wy wz]`: the initial attitude
//! (quaternion J2000→body, scalar first) and body rate (rad/s), as `sixdof run --case 3B`
//! writes them in its t = 0 row (the case defines them from the LVLH frame). Prints one CSV
//! row `t,x,y,z` (J2000, m) every 60 s, then the CPU time of the integration on stderr.

use astrodyn_frames::nutation_j2000::nutation;
use astrodyn_frames::precession_j2000::precession_matrix;
use astrodyn_frames::rotation_j2000::gast_rotation_matrix;
use astrodyn_gravity::compute::calc_spherical;
use astrodyn_gravity::fixtures::load_ggm05c;
use astrodyn_gravity::spherical_harmonics_calc_nonspherical::{
    calc_nonspherical_with_scratch, GottliebScratch,
};
use astrodyn_gravity::SphericalHarmonicsData;
use astrodyn_math::{
    matrix3x3_product_transpose_transpose, vector3_transform, vector3_transform_transpose,
};
use astrodyn_time::time_converter_ut1_gmst::ut1_to_gmst_seconds;
use glam::{DMat3, DVec3};

const STEP_S: f64 = 0.03125;
const DEGREE: usize = 8;
const PN_INTERVAL_S: f64 = 60.0;
/// 2007-11-20 00:00:00 UTC as a truncated Julian date (JD − 2 440 000.5).
const EPOCH_UTC_TJT: f64 = 14_424.0;
const TAI_MINUS_UTC_S: f64 = 32.0;
const TAI_MINUS_UT1_S: f64 = 32.469;
const TT_MINUS_TAI_S: f64 = 32.184;
/// J2000 (JD 2451545.0) as a truncated Julian date.
const J2000_TJT: f64 = 11_544.5;

type State = [f64; 13];

struct Model {
    field: SphericalHarmonicsData,
    scratch: GottliebScratch,
    inertia: DMat3,
    inertia_inv: DMat3,
    /// Nutation × precession and the equation of the equinoxes of the last refresh.
    np: DMat3,
    equa_of_equi: f64,
}

impl Model {
    /// JEOD's truncated Julian dates of the scales at simulation time `t` (s since epoch),
    /// as single f64 values the way JEOD carries them.
    fn tt_centuries(t: f64) -> f64 {
        let tt_tjt = EPOCH_UTC_TJT + (t + TAI_MINUS_UTC_S + TT_MINUS_TAI_S) / 86_400.0;
        (tt_tjt - J2000_TJT) / 36_525.0
    }
    fn ut1_days(t: f64) -> f64 {
        let ut1_tjt = EPOCH_UTC_TJT + (t + TAI_MINUS_UTC_S - TAI_MINUS_UT1_S) / 86_400.0;
        ut1_tjt - J2000_TJT
    }

    fn refresh_pn(&mut self, t: f64) {
        let tc = Self::tt_centuries(t);
        let prec = precession_matrix(tc);
        let nut = nutation(tc);
        self.np = matrix3x3_product_transpose_transpose(&nut.rotation, &prec);
        self.equa_of_equi = nut.equa_of_equi;
    }

    fn t_inertial_pfix(&self, t: f64) -> DMat3 {
        let rot = gast_rotation_matrix(ut1_to_gmst_seconds(Self::ut1_days(t)), self.equa_of_equi);
        rot.transpose() * self.np
    }

    fn derivative(&mut self, t: f64, y: &State) -> State {
        let r = DVec3::new(y[0], y[1], y[2]);
        let tpf = self.t_inertial_pfix(t);
        let r_pf = vector3_transform(&tpf, r);
        let sh = calc_nonspherical_with_scratch(
            &self.field,
            r_pf,
            DEGREE,
            DEGREE,
            false,
            0,
            0,
            &mut self.scratch,
            0.0,
            false,
        );
        let a = calc_spherical(self.field.mu, r).grav_accel
            + vector3_transform_transpose(&tpf, sh.grav_accel);
        let (qs, qv) = (y[6], DVec3::new(y[7], y[8], y[9]));
        let w = DVec3::new(y[10], y[11], y[12]);
        // q̇ = ½ q ⊗ (0, ω)
        let qd_s = -0.5 * qv.dot(w);
        let qd_v = 0.5 * (qs * w + qv.cross(w));
        let w_dot = self.inertia_inv * (-w.cross(self.inertia * w));
        [
            y[3], y[4], y[5], a.x, a.y, a.z, qd_s, qd_v.x, qd_v.y, qd_v.z, w_dot.x, w_dot.y,
            w_dot.z,
        ]
    }
}

fn axpy(y: &State, k: &State, h: f64) -> State {
    std::array::from_fn(|i| y[i] + k[i] * h)
}

fn cpu_seconds() -> f64 {
    let mut ts = libc_timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // CLOCK_PROCESS_CPUTIME_ID = 2 on Linux.
    unsafe { clock_gettime(2, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

#[repr(C)]
struct libc_timespec {
    tv_sec: i64,
    tv_nsec: i64,
}
extern "C" {
    fn clock_gettime(clk: i32, ts: *mut libc_timespec) -> i32;
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("numeric arguments"))
        .collect();
    let duration = args.first().copied().unwrap_or(28_800.0);
    let att: [f64; 7] = match args.len() {
        1 | 0 => [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        8 => std::array::from_fn(|i| args[i + 1]),
        _ => panic!("usage: astrodyn-peer [DURATION_S] [qs qx qy qz wx wy wz]"),
    };
    let c0 = cpu_seconds();
    let inertia = DMat3::from_cols(
        DVec3::new(1.02e8, -6.96e6, -5.48e6),
        DVec3::new(-6.96e6, 0.91e8, 5.90e5),
        DVec3::new(-5.48e6, 5.90e5, 1.64e8),
    );
    let mut m = Model {
        field: load_ggm05c(),
        scratch: GottliebScratch::new(DEGREE),
        inertia,
        inertia_inv: inertia.inverse(),
        np: DMat3::IDENTITY,
        equa_of_equi: 0.0,
    };
    let mut y: State = [
        -4292653.41,
        955168.47,
        5139356.57,
        109.649663,
        -7527.726490,
        1484.521489,
        att[0],
        att[1],
        att[2],
        att[3],
        att[4],
        att[5],
        att[6],
    ];
    let n_steps = (duration / STEP_S).round() as u64;
    let steps_per_row = (60.0 / STEP_S).round() as u64;
    let mut out = String::new();
    let row = |out: &mut String, t: f64, y: &State| {
        out.push_str(&format!("{t},{:.17e},{:.17e},{:.17e}\n", y[0], y[1], y[2]))
    };
    row(&mut out, 0.0, &y);
    let steps_per_pn = (PN_INTERVAL_S / STEP_S).round() as u64;
    for k in 0..n_steps {
        let t = k as f64 * STEP_S;
        if k % steps_per_pn == 0 {
            m.refresh_pn(t);
        }
        let h2 = 0.5 * STEP_S;
        let k1 = m.derivative(t, &y);
        let k2 = m.derivative(t + h2, &axpy(&y, &k1, h2));
        let k3 = m.derivative(t + h2, &axpy(&y, &k2, h2));
        let k4 = m.derivative(t + STEP_S, &axpy(&y, &k3, STEP_S));
        y = std::array::from_fn(|i| {
            y[i] + (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]) * (STEP_S / 6.0)
        });
        let n = (y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]).sqrt();
        for q in &mut y[6..10] {
            *q /= n;
        }
        if (k + 1) % steps_per_row == 0 {
            row(&mut out, (k + 1) as f64 * STEP_S, &y);
        }
    }
    let cpu = cpu_seconds() - c0;
    print!("{out}");
    eprintln!("astrodyn 0.2.0 3B: {n_steps} RK4 steps, {cpu:.3} s CPU (model setup included)");
}
