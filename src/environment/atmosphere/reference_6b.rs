//! Validation of MET + co-rotating drag against the reference simulation's NESC case 6B rows.
//!
//! Case 6B: sphere, m = 1 kg, Cd = 0.02, A = 1 m², elliptical orbit, MET mean activity
//! (128.8 / 128.8 / Ap 15.7), epoch 2007-11-20 00:00:00 UTC. Each row logs the J2000 state and
//! the non-gravitational (= drag) acceleration; the RNP rows at the same times give the
//! J2000 → Earth-fixed matrix. From these the reference density is recovered,
//! ρ = 2 m |a| / (Cd A |v − ω × r|²), and compared with MET evaluated at the row's geodetic
//! position and UTC.

use super::{Atmosphere, MetModel, SolarActivityLevel, SolarPositionModel};
use crate::environment::drag::{density_from_drag, relative_velocity, EARTH_ROTATION_RATE};
use crate::frames::geodetic::fixed_to_geodetic;
use crate::frames::time::CalendarDate;
use crate::math::{Mat3, Vec3};

const MASS: f64 = 1.0;
const CD: f64 = 0.02;
const AREA: f64 = 1.0;
/// Reference integration step, s (the atmosphere is refreshed once per step).
const DT: f64 = 0.03125;

use crate::reference::refdata::RefRows as Rows;

/// One reference row compared with MET.
struct Comparison {
    time: f64,
    altitude_km: f64,
    /// Reference density recovered with the reference's wind (ω ẑ_J2000 × r).
    rho_ref: f64,
    /// Relative difference of MET at the state one step earlier (r − v Δt, t − Δt): the
    /// reference refreshes the atmosphere once per step, at its start.
    rel_step_start: f64,
    /// Relative difference of MET at the row's own state and time.
    rel_now: f64,
    /// As `rel_step_start` with the report's (MET-V2) solar-position routine.
    rel_v2: f64,
    /// As `rel_step_start`, recovering ρ with the Earth-fixed pole as the wind axis.
    rel_true_pole: f64,
    /// Angle between the logged acceleration and −v_rel (J2000-Z wind from the step start), rad.
    direction_error: f64,
    /// The same with the wind at the row's own position, rad.
    direction_error_now: f64,
    /// The same with the Earth-fixed pole as the wind axis, rad.
    direction_error_true_pole: f64,
}

fn compare_rows() -> Vec<Comparison> {
    let state = Rows::test_file("RUN_6B_state_rows.csv");
    let rnp = Rows::test_file("RUN_6B_rnp_rows.csv");
    let epoch = CalendarDate::NESC_EPOCH.seconds_since_j2000();
    let Atmosphere::Met { f107, f107_avg, ap } = Atmosphere::met_level(SolarActivityLevel::Mean)
    else {
        unreachable!()
    };
    let met = MetModel::new(f107, f107_avg, ap);
    let met_v2 = MetModel {
        solar_position: SolarPositionModel::MetV2,
        ..met
    };
    let mut out = Vec::new();
    for i in 0..state.rows.len() {
        let t = state.get(i, "sys.exec.out.time");
        let j = (0..rnp.rows.len())
            .find(|&j| rnp.get(j, "sys.exec.out.time") == t)
            .expect("RNP row at the same time");
        let t_fix = rnp.mat(j, "earth.planet.pfix.state.rot.T_parent_this");
        let r = state.vec(i, "vehicle.dyn_body.composite_body.state.trans.position");
        let v = state.vec(i, "vehicle.dyn_body.composite_body.state.trans.velocity");
        let a = state.vec(i, "vehicle.dyn_body.derivs.non_grav_accel");
        // The reference's wind turns about the J2000 Z axis (JEOD WindVelocity: inertial z × r).
        let omega_ref = Vec3::new(0.0, 0.0, EARTH_ROTATION_RATE);
        let omega_pole = t_fix.transpose() * omega_ref;
        // The state at the start of the step that ends at the row (r − v Δt: ½ g Δt² = 5 mm
        // off, i.e. < 1e-7 in density). At t = 0 there is no earlier step: the first row's
        // acceleration is from the initial state itself.
        let step = if t == 0.0 { 0.0 } else { DT };
        let r0 = r - v * step;
        // The Earth-fixed matrix one step earlier: rotate back by ω Δt about the pole (the
        // precession-nutation part changes by < 1e-10 rad in Δt).
        let tf0 = crate::math::rot_z(-EARTH_ROTATION_RATE * step) * t_fix;
        // The reference holds the atmosphere state (density and wind) from the step start and
        // applies it with the current velocity: v_rel = v − ω × r0.
        let v_rel = v - omega_ref.cross(&r0);
        let v_rel_pole = v - omega_pole.cross(&r0);
        let rho_ref = density_from_drag(&a, &v_rel, CD, AREA, MASS);
        let rho_ref_pole = density_from_drag(&a, &v_rel_pole, CD, AREA, MASS);
        let v_rel_now = relative_velocity(&r, &v, &omega_ref);
        let eval = |m: &MetModel, r: &Vec3, t: f64, tf: &Mat3| {
            m.evaluate_geodetic(epoch + t, &fixed_to_geodetic(&(tf * r)))
                .expect("MET in range")
                .density
        };
        let t0 = t - step;
        let rho_start = eval(&met, &r0, t0, &tf0);
        let h = fixed_to_geodetic(&(t_fix * r)).alt_m;
        out.push(Comparison {
            time: t,
            altitude_km: h / 1e3,
            rho_ref,
            rel_step_start: rho_start / rho_ref - 1.0,
            rel_now: eval(&met, &r, t, &t_fix) / rho_ref - 1.0,
            rel_v2: eval(&met_v2, &r0, t0, &tf0) / rho_ref - 1.0,
            rel_true_pole: rho_start / rho_ref_pole - 1.0,
            direction_error: (-a).angle(&v_rel),
            direction_error_now: (-a).angle(&v_rel_now),
            direction_error_true_pole: (-a).angle(&v_rel_pole),
        });
    }
    out
}

#[test]
fn met_density_matches_reference_case_6b() {
    let rows = compare_rows();
    assert_eq!(rows.len(), 36);
    println!("   t (s)  alt (km)  rho_ref (kg/m3)  step start      at t    MET-V2 sun  true pole   dir (rad)  dir at t  dir pole");
    for c in &rows {
        println!(
            "{:8.0} {:9.3} {:15.6e} {:+11.3e} {:+11.3e} {:+11.3e} {:+11.3e} {:10.2e} {:9.2e} {:9.2e}",
            c.time,
            c.altitude_km,
            c.rho_ref,
            c.rel_step_start,
            c.rel_now,
            c.rel_v2,
            c.rel_true_pole,
            c.direction_error,
            c.direction_error_now,
            c.direction_error_true_pole
        );
    }
    let max = |f: fn(&Comparison) -> f64| rows.iter().map(f).fold(0.0f64, |m, x| m.max(x.abs()));
    println!(
        "max |rel|: step start {:.3e}, at t {:.3e}, MET-V2 sun {:.3e}, true-pole wind {:.3e}; max direction {:.2e} rad (true pole {:.2e})",
        max(|c| c.rel_step_start),
        max(|c| c.rel_now),
        max(|c| c.rel_v2),
        max(|c| c.rel_true_pole),
        max(|c| c.direction_error),
        max(|c| c.direction_error_true_pole)
    );
    // The goal is drag within 1 % at every row; the model reproduces the reference
    // far closer, so the test guards that. Error budget of the step-start comparison:
    // * 0: the lower-boundary factor ρ90·T90/M90 is the reference's rounded 2.1926e-5 (with
    //   the report's 3.46e-6·183/28.878 = 2.1926033e-5 a constant 1.50e-6 offset appears);
    // * < 1e-7 each: the step-start state rebuilt as r − vΔt (5 mm), the reference's 7-digit
    //   Gauss nodes and weights, its 9-digit angle constants, the logged digits.
    // Hence |rel| ≤ 5e-7 at every row, and the acceleration is along −v_rel to round-off.
    for c in &rows {
        assert!(
            c.rel_step_start.abs() <= 5e-7,
            "t = {} s: MET density differs from the reference by {:.3e}",
            c.time,
            c.rel_step_start
        );
        assert!(
            c.direction_error < 1e-7,
            "t = {} s: drag direction off by {:.2e} rad",
            c.time,
            c.direction_error
        );
    }
    // Evaluated at the row's own state (no step-start hold), the difference stays < 1e-4:
    // a once-per-step atmosphere refresh matters only at that level.
    assert!(max(|c| c.rel_now) < 1e-4);
}
