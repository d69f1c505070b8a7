//! Whole cases against independent references: the reference simulation's rows (3B, 6B, 7A,
//! 9D, 10D; and the GLASS configuration 3B-egm2008 against the 3B rows),
//! the linear gravity-gradient libration theory (10A, 10C), decoupling (9C vs 9A) and an
//! adaptive high-order run (case 4 integration error). The libration theory lives in
//! `sixdof::verify::libration`, shared with `sixdof verify`.

use sixdof::math::Vec3;
use sixdof::reference::refdata::{jeod, test_data_dir, RefRows};
use sixdof::sim::outputs::Outputs;
use sixdof::sim::scenario::{self, IntegratorKind, Scenario};
use sixdof::sim::simulation::{DataDir, Simulation};
use sixdof::verify::cases::reference_row_goals;
use sixdof::verify::libration::{self, long_axis_angles};
use sixdof::verify::{reference_errors, Goal};

fn run(sc: &Scenario) -> Vec<Outputs> {
    Simulation::new(sc, &DataDir::default_for_cli())
        .unwrap()
        .run(|_| {})
        .unwrap()
}

fn rows(id: &str) -> RefRows {
    RefRows::load(&test_data_dir().join(format!("RUN_{id}_state_rows.csv"))).unwrap()
}

fn max(v: &[f64]) -> f64 {
    v.iter().cloned().fold(0.0, f64::max)
}

#[test]
fn case_6b_matches_reference_trajectory_and_drag() {
    let out = run(&scenario::case("6B").unwrap());
    let reference = rows("6B");
    let e = reference_errors(&out, &reference).unwrap();
    assert_eq!(
        e.time.len(),
        reference.rows.len(),
        "every reference row matched"
    );
    let dr = max(&e.position_m);
    eprintln!(
        "6B: {} rows, max |dr| = {dr:.3e} m, max |dv| = {:.3e} m/s",
        e.time.len(),
        max(&e.velocity_m_s)
    );
    assert!(dr < 0.1, "max |dr| {dr}");
    // Drag acceleration (the rows' non-gravitational part) within 1 % at every row.
    let times = reference.times().unwrap();
    let mut worst: f64 = 0.0;
    for (i, t) in times.iter().enumerate() {
        let o = sixdof::verify::compare::row_at(&out, *t).unwrap();
        let ours = Vec3::from(o.accel_j2000_m_s2) - Vec3::from(o.grav_j2000_m_s2);
        let theirs = reference.vec3(i, jeod::NON_GRAV).unwrap();
        let rel = (ours - theirs).norm() / theirs.norm();
        worst = worst.max(rel);
        assert!(rel < 0.01, "t = {t}: drag {ours} vs {theirs} ({rel:.2e})");
    }
    eprintln!("6B: drag acceleration max relative difference {worst:.3e}");
}

#[test]
fn case_3b_matches_reference_rows() {
    let reference = rows("3B");
    let e = reference_errors(&run(&scenario::case("3B").unwrap()), &reference).unwrap();
    assert_eq!(e.time.len(), reference.rows.len(), "every row matched");
    let (dr, dv) = (max(&e.position_m), max(&e.velocity_m_s));
    eprintln!(
        "3B: {} rows, max |dr| = {dr:.3e} m, max |dv| = {dv:.3e} m/s",
        e.time.len()
    );
    // The goals verify reports for the reference's own field (GGM05C): 1e-5 m, 1e-8 m/s.
    let g = reference_row_goals("3B").expect("3B has reference rows");
    let (gr, gv) = (g.position.unwrap().value, g.velocity.unwrap().value);
    assert_eq!((gr, gv), (1e-5, 1e-8));
    assert!(dr < gr, "max |dr| {dr}");
    assert!(dv < gv, "max |dv| {dv}");
}

#[test]
fn case_7a_matches_reference_rows() {
    let reference = rows("7A");
    let e = reference_errors(&run(&scenario::case("7A").unwrap()), &reference).unwrap();
    assert_eq!(e.time.len(), reference.rows.len(), "every row matched");
    let (dr, dv) = (max(&e.position_m), max(&e.velocity_m_s));
    eprintln!(
        "7A: {} rows, max |dr| = {dr:.3e} m, max |dv| = {dv:.3e} m/s",
        e.time.len()
    );
    let gr = reference_row_goals("7A").unwrap().position.unwrap().value;
    assert_eq!(gr, 1e-4);
    assert!(dr < gr, "max |dr| {dr}");
}

/// The GLASS configuration (EGM2008 8×8 for 3B; the seed paper reports ≈10 m against the NESC
/// simulations): against the 3B rows it lands metres away, the field difference alone
/// (measured 2.1 m; the rest of the paper's figure is its simplified Earth orientation). A
/// documented comparison, not a goal: the bounds say "metres, a fifth of 10 m", so that the
/// case keeps showing what the field explains.
#[test]
fn case_3b_egm2008_lands_metres_from_the_3b_rows() {
    let sc = scenario::case("3B-egm2008").unwrap();
    assert_eq!(sc.gravity.field, "earth_EGM2008_120.gfc");
    let e = reference_errors(&run(&sc), &rows("3B")).unwrap();
    let dr = max(&e.position_m);
    eprintln!("3B-egm2008 vs the 3B rows: max |dr| = {dr:.3e} m");
    assert!(dr > 1.0 && dr < 4.0, "max |dr| {dr}");
}

#[test]
fn case_9d_matches_reference_rows() {
    let out = run(&scenario::case("9D").unwrap());
    let e = reference_errors(&out, &rows("9D")).unwrap();
    let (dr, dw, da) = (max(&e.position_m), max(&e.rate_rad_s), max(&e.attitude_rad));
    eprintln!(
        "9D: {} rows, max |dr| = {dr:.3e} m, |dw| = {dw:.3e} rad/s, attitude {da:.3e} rad",
        e.time.len()
    );
    // The goals verify reports: 1e-4 m, 1e-6 rad, 1e-9 rad/s.
    let g = reference_row_goals("9D").expect("9D has reference rows");
    let bound = |g: Option<Goal>| g.expect("9D has the goal").value;
    assert!(dr < bound(g.position), "max |dr| {dr}");
    assert!(dw < bound(g.rate), "max |dw| {dw}");
    assert!(da < bound(g.attitude), "max attitude {da}");
}

#[test]
fn case_10d_matches_reference_rows() {
    let out = run(&scenario::case("10D").unwrap());
    let e = reference_errors(&out, &rows("10D")).unwrap();
    let (dw, da) = (max(&e.rate_rad_s), max(&e.attitude_rad));
    eprintln!(
        "10D: {} rows (to {} s), |dw| = {dw:.3e} rad/s, attitude {da:.3e} rad",
        e.time.len(),
        e.time.last().unwrap()
    );
    assert_eq!(*e.time.last().unwrap(), 28_800.0);
    // The goals verify reports: 0.01°, 1e-7 rad/s.
    let g = reference_row_goals("10D").expect("10D has reference rows");
    let bound = |g: Option<Goal>| g.expect("10D has the goal").value;
    assert!(da < bound(g.attitude), "attitude {da}");
    assert!(dw < bound(g.rate), "rate {dw}");
}

#[test]
fn case_9c_rotation_equals_9a() {
    // A force through the centre of mass must not torque: the rotational state of 9C (torque and
    // force) equals 9A (torque only) at every row.
    let a = run(&scenario::case("9A").unwrap());
    let c = run(&scenario::case("9C").unwrap());
    let (dq, dw) = sixdof::verify::rotation_state_difference(&a, &c);
    eprintln!("9C vs 9A: max |dq| = {dq:.1e}, max |dw| = {dw:.1e}");
    assert!(dq <= 1e-15 && dw <= 1e-18, "dq {dq}, dw {dw}");
    // ...while the force does move the orbit (≈ ½ a t² over the 1000 s burn: ~12 m).
    let dr = (Vec3::from(a[40].r_j2000_m) - Vec3::from(c[40].r_j2000_m)).norm();
    assert!(dr > 5.0, "force had no effect: {dr}");
}

/// Mean period and max amplitude of a signal (the library's, asserting enough crossings).
fn period_and_amplitude(t: &[f64], y: &[f64]) -> (f64, f64) {
    let r = libration::period_and_amplitude(t, y);
    assert!(r.is_some(), "too few crossings");
    r.unwrap()
}

fn check_libration(id: &str) {
    let mut sc = scenario::case(id).unwrap();
    sc.run.output_interval_s = 5.0;
    let out = run(&sc);
    let l = libration::measure(&sc, &out).expect("too few crossings");
    let ((pp, p_pitch), (pa, ta)) = (l.pitch_period, l.pitch_amplitude);
    let ((op, p_oop), oa) = (l.oop_period, l.oop_amplitude);
    eprintln!(
        "{id}: pitch period {pp:.1} s (theory {p_pitch:.1}), amplitude {:.4}° (theory with e-forcing {:.4}°); out-of-plane period {op:.1} s (theory {p_oop:.1}), amplitude {:.4}° (1°)",
        pa.to_degrees(),
        ta.to_degrees(),
        oa.to_degrees()
    );
    assert!(
        (pp / p_pitch - 1.0).abs() < 0.01,
        "{id}: pitch period {pp} vs {p_pitch}"
    );
    assert!(
        (pa / ta - 1.0).abs() < 0.01,
        "{id}: pitch amplitude {} vs {}",
        pa.to_degrees(),
        ta.to_degrees()
    );
    assert!(
        (op / p_oop - 1.0).abs() < 0.01,
        "{id}: out-of-plane period {op} vs {p_oop}"
    );
    // The out-of-plane amplitude of the book's initial state comes out 1.3 % above 1°: the
    // 5° in-plane libration modulates the out-of-plane stiffness, a second-order coupling
    // (α² ≈ 0.8 %) outside the linear theory. The bound here only guards that coupling's size;
    // the linear theory itself is checked to 1 % below with the in-plane libration removed.
    assert!(
        (oa.to_degrees() - 1.0).abs() < 0.02,
        "{id}: out-of-plane amplitude {}",
        oa.to_degrees()
    );
    let mut uncoupled = sc.clone();
    uncoupled.attitude.pitch_deg = 90.0;
    let out = run(&uncoupled);
    let t: Vec<f64> = out.iter().map(|o| o.time_s).collect();
    let oop: Vec<f64> = out.iter().map(|o| long_axis_angles(o).1).collect();
    let (op, oa) = period_and_amplitude(&t, &oop);
    eprintln!("{id} (pitch 90°, no in-plane libration): out-of-plane period {op:.1} s (theory {p_oop:.1}), amplitude {:.5}°", oa.to_degrees());
    assert!(
        (op / p_oop - 1.0).abs() < 0.01,
        "{id}: uncoupled out-of-plane period {op} vs {p_oop}"
    );
    assert!(
        (oa.to_degrees() - 1.0).abs() < 0.01,
        "{id}: uncoupled out-of-plane amplitude {}",
        oa.to_degrees()
    );
}

#[test]
fn case_10a_libration_matches_linear_theory() {
    check_libration("10A");
}

#[test]
fn case_10c_libration_matches_linear_theory() {
    check_libration("10C");
}

#[test]
fn case_4_integration_error_against_adaptive_run() {
    let sc = scenario::case("4").unwrap();
    let rk4 = run(&sc);
    let mut bs = sc.clone();
    bs.integrator.kind = IntegratorKind::BulirschStoer;
    bs.integrator.rel_tol = 1e-14;
    let reference = run(&bs);
    let dr = rk4
        .iter()
        .zip(&reference)
        .map(|(a, b)| (Vec3::from(a.r_j2000_m) - Vec3::from(b.r_j2000_m)).norm())
        .fold(0.0, f64::max);
    eprintln!("4: RK4 (32 Hz) vs Bulirsch-Stoer (rtol 1e-14): max |dr| = {dr:.3e} m");
    assert!(dr < 1e-4, "{dr}");
}

#[test]
fn case_4_third_body_gm_choice_is_a_small_effect() {
    // The reference's Sun/Moon μ against DE405's own: 1.4e-10 and 1.0e-7 relative apart, so the
    // trajectories differ by well under a millimetre over 8 h (the tidal acceleration is
    // ~1e-6 m/s²), yet the option is live.
    let sc = scenario::case("4").unwrap();
    let a = run(&sc);
    let mut eph = sc.clone();
    eph.third_body.gm = sixdof::sim::scenario::ThirdBodyGm::Ephemeris;
    let b = run(&eph);
    let dr = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (Vec3::from(x.r_j2000_m) - Vec3::from(y.r_j2000_m)).norm())
        .fold(0.0, f64::max);
    eprintln!("4: reference vs DE405 Sun/Moon GM: max |dr| = {dr:.3e} m");
    assert!(dr > 0.0 && dr < 1e-3, "{dr}");
}
