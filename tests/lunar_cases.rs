//! The Moon as central body (issue 17): the lunar data paths against independent references
//! (jplephem, CSPICE, ERFA tables in tests/data/), the products-of-inertia convention against
//! Euler's equations, and the five NESC lunar cases' verification without reference rows
//! (integration error against the adaptive integrator, conservation laws, the VO-held attitude,
//! the field-degree and lunar-frame sensitivities). The figures are printed (`--nocapture`).

use sixdof::environment::ephemeris::Ephemeris;
use sixdof::frames::moon_orientation::MoonOrientation;
use sixdof::frames::time::tdb_minus_tt_s;
use sixdof::math::{rotation_angle_between, Mat3, Vec3};
use sixdof::sim::outputs::Outputs;
use sixdof::sim::scenario::{case, IntegratorKind, Scenario};
use sixdof::sim::simulation::{DataDir, Simulation};
use std::path::Path;

fn table(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

fn data(name: &str) -> std::path::PathBuf {
    DataDir::default_for_cli().file(name)
}

#[test]
fn libration_angles_match_the_extended_precision_sums_and_jplephem() {
    let o = MoonOrientation::load(data("de421_librations_2024_2031.bin")).unwrap();
    let (h, rows) = table("librations_jplephem_de421.csv");
    assert!(rows.len() >= 20);
    let (mut worst, mut worst_rate, mut worst_jpl) = ([0.0f64; 3], 0.0f64, 0.0f64);
    for r in &rows {
        let a = o.angles(r[col(&h, "tdb_j2000_s")]).unwrap();
        let ours = [a.phi_rad, a.theta_rad, a.psi_rad];
        let rates = [a.phi_dot_rad_s, a.theta_dot_rad_s, a.psi_dot_rad_s];
        for (k, n) in ["phi", "theta", "psi"].iter().enumerate() {
            worst[k] = worst[k].max((ours[k] - r[col(&h, &format!("{n}_rad"))]).abs());
            worst_jpl = worst_jpl.max((ours[k] - r[col(&h, &format!("jplephem_{n}_rad"))]).abs());
            worst_rate = worst_rate.max((rates[k] - r[col(&h, &format!("{n}_dot_rad_s"))]).abs());
        }
    }
    println!(
        "librations vs extended precision ({} epochs): phi {:.2e}, theta {:.2e}, psi {:.2e} rad, rates {:.2e} rad/s; vs jplephem {:.2e} rad",
        rows.len(), worst[0], worst[1], worst[2], worst_rate, worst_jpl
    );
    // One ulp of ψ (≈ 5 000 rad) is 9.1e-13 rad: the 1e-12 rad.
    for w in worst {
        assert!(w <= 1e-12, "{worst:?}");
    }
    assert!(worst_rate <= 1e-20, "{worst_rate}");
}

#[test]
fn pa_matrix_matches_cspice_and_the_exact_angles() {
    let o = MoonOrientation::load(data("de421_librations_2024_2031.bin")).unwrap();
    let (h, rows) = table("moon_pa_cspice_de421.csv");
    let (hl, lib) = table("librations_jplephem_de421.csv");
    let (mut vs_cspice, mut vs_exact) = (0.0f64, 0.0f64);
    for (r, l) in rows.iter().zip(&lib) {
        let t = r[col(&h, "tdb_j2000_s")];
        assert_eq!(t, l[col(&hl, "tdb_j2000_s")]);
        let m = o.t_mi_to_pa(t).unwrap();
        let cs = Mat3::from_fn(|i, j| r[col(&h, &format!("m{i}{j}"))]);
        vs_cspice = vs_cspice.max(rotation_angle_between(&m, &cs));
        let exact = sixdof::frames::moon_orientation::LibrationAngles {
            phi_rad: l[col(&hl, "phi_rad")],
            theta_rad: l[col(&hl, "theta_rad")],
            psi_rad: l[col(&hl, "psi_rad")],
            phi_dot_rad_s: 0.0,
            theta_dot_rad_s: 0.0,
            psi_dot_rad_s: 0.0,
        }
        .t_mi_to_pa();
        vs_exact = vs_exact.max(rotation_angle_between(&m, &exact));
        // Angular velocity of the PA frame, ICRF axes, from the 3-1-3 kinematics.
        let a = o.angles(t).unwrap();
        let w = m.transpose() * a.omega_pa_rad_s();
        let wc = Vec3::new(
            r[col(&h, "omega_icrf_x_rad_s")],
            r[col(&h, "omega_icrf_y_rad_s")],
            r[col(&h, "omega_icrf_z_rad_s")],
        );
        assert!((w - wc).norm() < 1e-18, "{w} vs {wc}");
    }
    println!(
        "MI->PA matrix ({} epochs): vs R3(psi)R1(theta)R3(phi) of the exact angles {vs_exact:.2e} rad, vs CSPICE {vs_cspice:.2e} rad",
        rows.len()
    );
    assert!(vs_exact <= 1e-12, "{vs_exact}");
    // CSPICE's own matrix is 1.39e-12 rad from the exact angles' (tests/data/README.md).
    assert!(vs_cspice <= 1.39e-12 + 1e-12, "{vs_cspice}");
}

#[test]
fn moon_centred_sun_and_earth_match_jplephem_on_de440() {
    let e = Ephemeris::load(data("de440_2024_2031.bin")).unwrap();
    let (h, rows) = table("ephemeris_jplephem_de440.csv");
    assert!(rows.len() >= 20);
    let v = |r: &[f64], p: &str| {
        Vec3::new(
            r[col(&h, &format!("{p}_x_m"))],
            r[col(&h, &format!("{p}_y_m"))],
            r[col(&h, &format!("{p}_z_m"))],
        )
    };
    let (mut ws, mut we) = (0.0f64, 0.0f64);
    for r in &rows {
        let t = r[col(&h, "tdb_j2000_s")];
        let (sun, earth) = e.selenocentric_sun_earth_positions_j2000(t).unwrap();
        ws = ws.max((sun - (v(r, "sun_ssb") - v(r, "moon_ssb"))).norm());
        we = we.max((earth - (v(r, "earth_ssb") - v(r, "moon_ssb"))).norm());
    }
    println!(
        "DE440 Moon-centred Sun {ws:.2e} m, Earth {we:.2e} m vs jplephem ({} epochs)",
        rows.len()
    );
    assert!(ws < 1e-3 && we < 1e-3, "{ws} {we}");
}

#[test]
fn tdb_series_matches_erfa_dtdb() {
    let (h, rows) = table("tdb_erfa.csv");
    let mut worst = 0.0f64;
    let mut largest = 0.0f64;
    for r in &rows {
        let d = tdb_minus_tt_s(r[col(&h, "tt_j2000_s")]) - r[col(&h, "tdb_minus_tt_s")];
        worst = worst.max(d.abs());
        largest = largest.max(r[col(&h, "tdb_minus_tt_s")].abs());
    }
    // ψ̇ = 2.66e-6 rad/s: the series' error turns the lunar frame by ψ̇·δt.
    println!(
        "TDB - TT: series vs ERFA dtdb {worst:.2e} s over {} epochs (|TDB - TT| up to {largest:.2e} s; frame effect {:.1e} rad)",
        rows.len(),
        worst * 2.66e-6
    );
    assert!(worst < 1e-5, "{worst}");
    assert!(largest > 1.5e-3);
}

#[test]
fn apollo_products_of_inertia_couple_a_spin_about_x_as_eulers_equations_say() {
    // Spin about body X only, no torque (point-mass Moon: no gravity-gradient torque).
    let mut sc = case("CC04").unwrap();
    sc.attitude.rate_wrt_inertial_body_deg_s = [1.0, 0.0, 0.0];
    sc.gravity.model = sixdof::sim::scenario::GravityModelKind::PointMass;
    sc.gravity.degree = 0;
    sc.gravity.order = 0;
    sc.run.duration_s = 1.0;
    sc.integrator.step_s = 0.001;
    sc.run.output_interval_s = 0.001;
    let mut sim = Simulation::new(&sc, &DataDir::default_for_cli()).unwrap();
    let wx = 1f64.to_radians();
    // Aerospace products Ixy = −27.1, Iyz = 1152.4, Izx = 233.2 → J_xy = 27.1, J_zx = −233.2.
    // J ω̇ = −ω × Jω with ω = (ωx, 0, 0): J ω̇ = ωx² (0, J_zx, −J_xy) = ωx² (0, −233.2, −27.1).
    let j = sim.mass_properties().inertia_kg_m2;
    assert_eq!(j[(0, 1)], 27.1);
    assert_eq!(j[(0, 2)], -233.2);
    assert_eq!(j[(1, 2)], -1152.4);
    let wdot = j.try_inverse().unwrap() * Vec3::new(0.0, -233.2, -27.1) * (wx * wx);
    let dt = 0.01;
    sim.advance_to(dt).unwrap();
    let w = sim.state().w_body_rad_s;
    let growth = (w - Vec3::new(wx, 0.0, 0.0)) / dt;
    println!("Apollo spin about X: dω/dt analytic {wdot:?}, simulated {growth:?}");
    // Both ω_y and ω_z grow negative from zero (signs of the aerospace convention).
    assert!(growth.y < 0.0 && growth.z < 0.0);
    assert!(
        (growth - wdot).norm() < 1e-3 * wdot.norm(),
        "{growth} vs {wdot}"
    );
}

fn run(sc: &Scenario) -> Vec<Outputs> {
    Simulation::new(sc, &DataDir::default_for_cli())
        .unwrap()
        .run(|_| {})
        .unwrap()
}

fn max_pos_diff(a: &[Outputs], b: &[Outputs]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (Vec3::from(x.r_j2000_m) - Vec3::from(y.r_j2000_m)).norm())
        .fold(0.0, f64::max)
}

fn adaptive(sc: &Scenario) -> Scenario {
    let mut s = sc.clone();
    s.integrator.kind = IntegratorKind::BulirschStoer;
    s.integrator.rel_tol = 1e-14;
    s.integrator.abs_tol = 1e-12;
    s
}

/// Rotational kinetic energy and inertial angular momentum of every row (torque-free body).
fn rotational_drift(sc: &Scenario, rows: &[Outputs]) -> (f64, f64) {
    let sim = Simulation::new(sc, &DataDir::default_for_cli()).unwrap();
    let j = sim.mass_properties().inertia_kg_m2;
    let inv = |o: &Outputs| {
        let w = Vec3::from(o.w_body_rad_s);
        let q = o.q_j2000_to_body;
        let t = sixdof::math::Quat::new(q[0], q[1], q[2], q[3]).to_transform();
        (0.5 * w.dot(&(j * w)), t.transpose() * (j * w))
    };
    let (e0, h0) = inv(&rows[0]);
    rows.iter().fold((0.0, 0.0), |(de, dh), o| {
        let (e, h) = inv(o);
        (
            de.max((e - e0).abs() / e0),
            dh.max((h - h0).norm() / h0.norm()),
        )
    })
}

/// Integration error (RK4 at the case's step vs Bulirsch–Stoer at 1e-14) and the torque-free
/// invariants of one case.
fn check_case(id: &str, goal_m: Option<f64>) -> Vec<Outputs> {
    let sc = case(id).unwrap();
    let t0 = std::time::Instant::now();
    let rk4 = run(&sc);
    let t_rk4 = t0.elapsed().as_secs_f64();
    let bs = run(&adaptive(&sc));
    let err = max_pos_diff(&rk4, &bs);
    let (de, dh) = rotational_drift(&sc, &rk4);
    println!(
        "{id}: RK4 h = {} s, {} rows, {t_rk4:.2} s wall; integration error vs adaptive {err:.3e} m; rotational energy {de:.2e}, inertial angular momentum {dh:.2e} relative",
        sc.integrator.step_s,
        rk4.len()
    );
    if let Some(g) = goal_m {
        assert!(err < g, "{id}: {err} m");
    }
    assert!(de < 1e-12 && dh < 1e-12, "{id}: {de} {dh}");
    rk4
}

/// The lunar-frame sensitivity: the PA frame turned by 1e-6 rad (the book's DE421-vs-DE440
/// estimate) about PA axis `axis`; the largest position difference over the case.
fn frame_sensitivity(id: &str, rows: &[Outputs], axis: usize) -> f64 {
    let mut sc = case(id).unwrap();
    sc.moon.orientation_offset_rad[axis] = 1e-6;
    let d = max_pos_diff(rows, &run(&sc));
    println!(
        "{id}: PA frame turned by 1e-6 rad about PA axis {}: max position difference {d:.3e} m",
        ["x", "y", "z"][axis]
    );
    assert!(d > 0.0);
    d
}

#[test]
fn cc03_integration_error_invariants_and_field_degree() {
    let rows = check_case("CC03", Some(1e-2));
    let mut sc = case("CC03").unwrap();
    (sc.gravity.degree, sc.gravity.order) = (8, 8);
    let low = run(&sc);
    let d = max_pos_diff(&rows, &low);
    println!("CC03: 150x150 vs 8x8 field, max position difference over 8 h {d:.3e} m");
    assert!(d > 1.0, "{d}");
    frame_sensitivity("CC03", &rows, 2);
}

#[test]
fn cc04_integration_error_energy_and_vo_attitude() {
    let rows = check_case("CC04", Some(1e-2));
    // Point mass: orbital energy and angular momentum conserved.
    let mut sc = case("CC04").unwrap();
    sc.gravity.model = sixdof::sim::scenario::GravityModelKind::PointMass;
    (sc.gravity.degree, sc.gravity.order) = (0, 0);
    let pm = run(&sc);
    let mu = sc.moon.mu_m3_s2;
    let orbit = |o: &Outputs| {
        let (r, v) = (Vec3::from(o.r_j2000_m), Vec3::from(o.v_j2000_m_s));
        (0.5 * v.norm_squared() - mu / r.norm(), r.cross(&v))
    };
    let (e0, h0) = orbit(&pm[0]);
    let (de, dh) = pm.iter().fold((0.0f64, 0.0f64), |(de, dh), o| {
        let (e, h) = orbit(o);
        (
            de.max(((e - e0) / e0).abs()),
            dh.max((h - h0).norm() / h0.norm()),
        )
    });
    println!(
        "CC04 point mass: orbital energy {de:.2e}, angular momentum {dh:.2e} relative over 8 h"
    );
    assert!(de < 1e-11 && dh < 1e-11, "{de} {dh}");
    // VO-held attitude against the orbit's own rate. The book's pitch rate is 0.03788°/s, the
    // orbit's h/r² ≈ 0.03792°/s. With the Apollo products of inertia the torque-free body does
    // not keep its pitch rate (Euler's equations couple it into roll and yaw), so the check of
    // the rate bookkeeping is made on the same vehicle with its products removed: then body Y
    // keeps 0.03788°/s about the initial orbit normal, and the body falls behind VO in pitch
    // by ∫(h/r² − 0.03788°/s) dt (the orbit normal's own slow precession under the 8×8 field
    // enters the pitch angle only at second order).
    let mut sc = case("CC04").unwrap();
    let j = sc.vehicle.inertia_kg_m2;
    sc.vehicle.inertia_kg_m2 = [
        [j[0][0], 0.0, 0.0],
        [0.0, j[1][1], 0.0],
        [0.0, 0.0, j[2][2]],
    ];
    let principal = run(&sc);
    let omega_y = -sc.attitude.rate_wrt_inertial_body_deg_s[1].to_radians();
    let orbit_rate = |o: &Outputs| {
        let (r, v) = (Vec3::from(o.r_j2000_m), Vec3::from(o.v_j2000_m_s));
        r.cross(&v).norm() / r.norm_squared()
    };
    let mut lag = 0.0;
    let mut worst = 0.0f64;
    for k in 1..principal.len() {
        let (a, b) = (&principal[k - 1], &principal[k]);
        lag += 0.5 * (b.time_s - a.time_s) * (orbit_rate(a) + orbit_rate(b) - 2.0 * omega_y);
        worst = worst.max((b.euler_lvlh_rad[1] - lag).abs());
    }
    let coupled = rows.last().unwrap().euler_lvlh_rad;
    println!(
        "CC04 VO attitude (principal axes): pitch wrt VO after 8 h {:.5} deg, integrated lag of the body rate behind h/r² {:.5} deg, largest difference {:.2e} deg; with the book's products the body leaves VO by roll {:.3}, pitch {:.3}, yaw {:.3} deg",
        principal.last().unwrap().euler_lvlh_rad[1].to_degrees(),
        lag.to_degrees(),
        worst.to_degrees(),
        coupled[0].to_degrees(),
        coupled[1].to_degrees(),
        coupled[2].to_degrees()
    );
    assert!(lag > 1e-3, "{lag}");
    assert!(worst < 1e-2 * lag, "{worst} vs {lag}");
    frame_sensitivity("CC04", &rows, 2);
}

#[test]
fn cc05a_integration_error_and_invariants() {
    let rows = check_case("CC05A", Some(1e-2));
    frame_sensitivity("CC05A", &rows, 2);
}

#[test]
fn cc08_integration_error_invariants_and_lunar_frame_sensitivity() {
    let rows = check_case("CC08", Some(1e-2));
    for axis in 0..3 {
        frame_sensitivity("CC08", &rows, axis);
    }
}

#[test]
fn cc08a_integration_error_and_invariants() {
    let rows = check_case("CC08A", Some(1e-2));
    frame_sensitivity("CC08A", &rows, 2);
}
