//! Issue 2 acceptance tests: case 2 against the Kepler solution, attitude initialisation against
//! the reference rows' t = 0 state.

use sixdof::frames::attitude::initial_attitude;
use sixdof::math::{Quat, Vec3};
use sixdof::reference::analytic::kepler_propagate;
use sixdof::reference::refdata::{jeod, test_data_dir, RefRows};
use sixdof::sim::scenario::{self, IntegratorKind};
use sixdof::sim::simulation::{DataDir, Simulation};
use sixdof::verify::kepler_errors;

fn run_case2(kind: IntegratorKind) -> (f64, f64) {
    let mut sc = scenario::case("2").unwrap();
    sc.integrator.kind = kind;
    let mut sim = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap();
    let rows = sim.run(|_| {}).unwrap();
    assert_eq!(rows.len(), 481);
    assert_eq!(rows.last().unwrap().time_s, 28_800.0);
    kepler_errors(&rows, sc.earth.mu_m3_s2)
}

#[test]
fn case2_rk4_matches_kepler() {
    let (dr, da) = run_case2(IntegratorKind::Rk4);
    eprintln!("case 2, RK4 h = 0.03125 s, 481 rows: max |dr| = {dr:.3e} m, max |da| = {da:.3e} m");
    assert!(dr < 1e-5, "max |dr| {dr}");
    assert!(da < 1e-5, "max |da| {da}");
}

#[test]
fn case2_adaptive_matches_kepler() {
    let (dr, da) = run_case2(IntegratorKind::BulirschStoer);
    eprintln!("case 2, Bulirsch-Stoer rtol 1e-13: max |dr| = {dr:.3e} m, max |da| = {da:.3e} m");
    assert!(dr < 1e-5, "max |dr| {dr}");
    assert!(da < 1e-5, "max |da| {da}");
}

#[test]
fn kepler_reference_is_independent_of_step_count() {
    // Propagating in one go or in 480 hops of 60 s must agree: checks the f/g solution itself.
    let sc = scenario::case("2").unwrap();
    let (r0, v0) = (
        Vec3::from(sc.orbit.position_j2000_m),
        Vec3::from(sc.orbit.velocity_j2000_m_s),
    );
    let mu = sc.earth.mu_m3_s2;
    let (r1, _) = kepler_propagate(&r0, &v0, mu, 28_800.0);
    let (mut r, mut v) = (r0, v0);
    for _ in 0..480 {
        (r, v) = kepler_propagate(&r, &v, mu, 60.0);
    }
    assert!((r - r1).norm() < 2e-6, "{}", (r - r1).norm());
}

#[test]
fn attitude_initialisation_reproduces_reference_t0_rows() {
    for id in ["3B", "9D", "10D"] {
        let sc = scenario::case(id).unwrap();
        let rows =
            RefRows::load(&test_data_dir().join(format!("RUN_{id}_state_rows.csv"))).unwrap();
        assert_eq!(rows.times().unwrap()[0], 0.0);
        let t_ref = rows.mat3(0, jeod::T_PARENT).unwrap();
        let w_ref = rows.vec3(0, jeod::ANG_VEL).unwrap();
        let r = Vec3::from(sc.orbit.position_j2000_m);
        let v = Vec3::from(sc.orbit.velocity_j2000_m_s);
        let extra = Vec3::from(sc.attitude.extra_rate_body_deg_s).map(f64::to_radians);
        let (t, w) = initial_attitude(
            &r,
            &v,
            sc.attitude.sequence,
            &sc.attitude.angles_rad(),
            sc.attitude.rate,
            &extra,
        );
        let dt = (t - t_ref).abs().max();
        let dw = (w - w_ref).abs().max();
        // Through the quaternion as the simulation stores it.
        let tq = Quat::from_transform(&t).to_transform();
        let dtq = (tq - t_ref).abs().max();
        eprintln!("{id}: max |dT| = {dt:.2e}, via quaternion {dtq:.2e}, max |dw| = {dw:.2e} rad/s");
        assert!(dt < 1e-12 && dtq < 1e-12, "{id}: dT {dt}, {dtq}");
        assert!(dw < 1e-12, "{id}: dw {dw}");
        // The reference logs the conjugate quaternion: (s, v)_ref ~ ±(s, −v)_ours.
        let q = Quat::from_transform(&t);
        let qs = rows
            .column("vehicle.dyn_body.composite_body.state.rot.Q_parent_this.scalar")
            .unwrap()[0];
        let qv = rows
            .vec3(
                0,
                "vehicle.dyn_body.composite_body.state.rot.Q_parent_this.vector",
            )
            .unwrap();
        let sign = if qs * q.s < 0.0 { -1.0 } else { 1.0 };
        assert!(
            (sign * qs - q.s).abs() < 1e-12 && (sign * qv + q.v).norm() < 1e-12,
            "{id}: quaternion convention"
        );
    }
}
