//! Derivative-level cost of each model: one evaluation as `Models::evaluate` performs it inside
//! a derivative call of case FULL (station, elliptical orbit, 2007-11-20), through the public
//! model functions. Run with `cargo bench --bench models`.
//!
//! The inputs are those of case FULL at t = 0 (Earth-fixed position from the case's own Earth
//! orientation), so the numbers are the per-call costs of a FULL run: one RK4 step makes four
//! derivative calls, an 8-hour run at 32 Hz makes 921 600 steps.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use sixdof::environment::atmosphere::met::{
    solar_angles, solar_angles_memo, MetDayMemo, MetModel, SolarPositionModel,
};
use sixdof::environment::atmosphere::Atmosphere;
use sixdof::environment::drag::{drag_acceleration_folded, reference_wind_j2000};
use sixdof::environment::ephemeris::Ephemeris;
use sixdof::environment::gravity::{GravityField, SphericalHarmonicGravity, REFERENCE_GM_M3_S2};
use sixdof::environment::gravity_torque::{spherical_earth_torque, tensor_torque};
use sixdof::environment::third_body::{third_body_accel, JEOD_GM_MOON_M3_S2, JEOD_GM_SUN_M3_S2};
use sixdof::frames::earth_orientation::{EarthOrientation, PnCache, RnpMode};
use sixdof::frames::geodetic::{fixed_to_geodetic, fixed_to_geodetic_trig};
use sixdof::frames::time::TimeModel;
use sixdof::math::{Mat3, Quat, Vec3};
use sixdof::sim::dynamics::{
    point_mass_gravity, state_derivative, BodyState, Loads, MassProperties, StateVec,
};
use sixdof::sim::scenario;
use sixdof::sim::simulation::{DataDir, Simulation};

/// Everything a FULL derivative call sees at t = 0.
struct Fixture {
    time: TimeModel,
    earth: EarthOrientation,
    state: BodyState,
    mp: MassProperties,
    t_fixed: Mat3,
    r_fixed: Vec3,
    ephemeris: Ephemeris,
    f107: f64,
    f107_avg: f64,
    ap: f64,
    cda_over_m: f64,
}

fn fixture() -> Fixture {
    let sc = scenario::case("FULL").expect("case FULL");
    let data = DataDir::default_for_cli();
    // The simulation's own initial state (attitude from the case's LVLH sequence).
    let sim = Simulation::new(&sc, &data).expect("FULL builds");
    let state = *sim.state();
    let mp = sim.mass_properties().clone();
    let time = *sim.time_model();
    let earth = EarthOrientation::new(time, RnpMode::reference());
    let mut pn = PnCache::default();
    let e = earth.evaluate(0.0, &mut pn);
    let ephemeris = Ephemeris::load(data.file(&sc.third_body.ephemeris)).expect("ephemeris loads");
    Fixture {
        time,
        earth,
        r_fixed: e.t_j2000_to_fixed * state.r_j2000_m,
        t_fixed: e.t_j2000_to_fixed,
        state,
        mp,
        ephemeris,
        f107: sc.atmosphere.f107,
        f107_avg: sc.atmosphere.f107_avg,
        ap: sc.atmosphere.ap,
        cda_over_m: sc.drag.cd * sc.drag.area_m2 / sc.vehicle.mass_kg,
    }
}

fn gravity(c: &mut Criterion, f: &Fixture) {
    let field = GravityField::gemt1();
    let sh = |n| {
        SphericalHarmonicGravity::new(&field, n, n)
            .expect("degree within GEM-T1")
            .with_gm(REFERENCE_GM_M3_S2)
    };
    let (mut g8, mut g36) = (sh(8), sh(36));
    let r = f.state.r_j2000_m;
    let rf = f.r_fixed;
    let tf = f.t_fixed;
    let mut g = c.benchmark_group("gravity");
    g.bench_function("point mass", |b| {
        b.iter(|| point_mass_gravity(black_box(&r), REFERENCE_GM_M3_S2))
    });
    // As the derivative uses it: rotate in, evaluate, rotate out.
    g.bench_function("8x8 acceleration (with J2000<->fixed rotations)", |b| {
        b.iter(|| tf.transpose() * g8.acceleration(&(black_box(&tf) * black_box(&r))))
    });
    g.bench_function("36x36 acceleration (with J2000<->fixed rotations)", |b| {
        b.iter(|| tf.transpose() * g36.acceleration(&(black_box(&tf) * black_box(&r))))
    });
    g.bench_function("8x8 acceleration + gradient tensor", |b| {
        b.iter(|| g8.evaluate_with_gradient(black_box(&rf)))
    });
    g.finish();
}

fn gravity_gradient(c: &mut Criterion, f: &Fixture) {
    let field = GravityField::gemt1();
    let mut g8 = SphericalHarmonicGravity::new(&field, 8, 8)
        .expect("8x8")
        .with_gm(REFERENCE_GM_M3_S2);
    let inertia = f.mp.inertia_kg_m2;
    let t_body = f.state.t_j2000_to_body();
    let r = f.state.r_j2000_m;
    let tf = f.t_fixed;
    let grad = g8
        .evaluate_with_gradient(&f.r_fixed)
        .gradient
        .expect("gradient requested");
    let mut g = c.benchmark_group("gravity gradient torque");
    g.bench_function("spherical form (point-mass mu/r^3)", |b| {
        b.iter(|| {
            spherical_earth_torque(
                &(black_box(&t_body) * black_box(&r)),
                REFERENCE_GM_M3_S2,
                &inertia,
            )
        })
    });
    // The tensor form as `Models::evaluate` applies it once the tensor exists: rotate the
    // Earth-fixed tensor to body axes and contract with the inertia.
    g.bench_function(
        "tensor form, given the tensor (rotation + contraction)",
        |b| {
            b.iter(|| {
                let tb_f = black_box(&t_body) * black_box(&tf).transpose();
                tensor_torque(&(tb_f * black_box(&grad) * tb_f.transpose()), &inertia)
            })
        },
    );
    // Its full marginal cost also includes the tensor sums of the harmonics evaluation: the
    // difference between "8x8 acceleration + gradient tensor" and "8x8 acceleration" of the
    // gravity group.
    g.bench_function(
        "tensor form, total (8x8 with gradient + rotation + contraction)",
        |b| {
            b.iter(|| {
                let gs = g8.evaluate_with_gradient(&(black_box(&tf) * black_box(&r)));
                let tb_f = t_body * tf.transpose();
                let gr = gs.gradient.expect("requested");
                (
                    tf.transpose() * gs.acceleration,
                    tensor_torque(&(tb_f * gr * tb_f.transpose()), &inertia),
                )
            })
        },
    );
    g.finish();
}

fn third_body(c: &mut Criterion, f: &Fixture) {
    let r = f.state.r_j2000_m;
    let tdb = f.time.tdb_j2000_s(0.0);
    let eph = &f.ephemeris;
    let sm = eph.geocentric_sun_moon_j2000(tdb).expect("covered");
    let mut g = c.benchmark_group("third body");
    g.bench_function("ephemeris lookup (Sun + EMB + Moon Chebyshev)", |b| {
        b.iter(|| eph.geocentric_sun_moon_j2000(black_box(tdb)))
    });
    g.bench_function("ephemeris positions only (the simulation's lookup)", |b| {
        b.iter(|| eph.geocentric_sun_moon_positions_j2000(black_box(tdb)))
    });
    // The same epoch from the DE405 SPK excerpt (scenario `third_body.kernels`).
    let kernels = sixdof::environment::spice::Kernels::load(&[std::path::Path::new(env!(
        "CARGO_MANIFEST_DIR"
    ))
    .join("data/de405_2007_2008.bsp")])
    .expect("kernels load");
    g.bench_function(
        "SPICE kernels: positions only (the simulation's lookup)",
        |b| b.iter(|| kernels.geocentric_sun_moon_positions_j2000(black_box(tdb))),
    );
    g.bench_function("SPICE kernels: positions and velocities", |b| {
        b.iter(|| kernels.geocentric_sun_moon_j2000(black_box(tdb)))
    });
    g.bench_function("Battin accelerations (Sun + Moon)", |b| {
        b.iter(|| {
            third_body_accel(black_box(&r), &sm.sun_pos_m, JEOD_GM_SUN_M3_S2)
                + third_body_accel(black_box(&r), &sm.moon_pos_m, JEOD_GM_MOON_M3_S2)
        })
    });
    g.bench_function("total (lookup + Sun + Moon)", |b| {
        b.iter(|| {
            let sm = eph
                .geocentric_sun_moon_j2000(black_box(tdb))
                .expect("covered");
            third_body_accel(&r, &sm.sun_pos_m, JEOD_GM_SUN_M3_S2)
                + third_body_accel(&r, &sm.moon_pos_m, JEOD_GM_MOON_M3_S2)
        })
    });
    g.finish();
}

fn atmosphere(c: &mut Criterion, f: &Fixture) {
    let atm = Atmosphere::Met {
        f107: f.f107,
        f107_avg: f.f107_avg,
        ap: f.ap,
    };
    let met = MetModel::new(f.f107, f.f107_avg, f.ap);
    let utc = f.time.utc_j2000_s(0.0);
    let r = f.state.r_j2000_m;
    let rf = f.r_fixed;
    let geo = fixed_to_geodetic(&rf);
    let sun = solar_angles(utc, SolarPositionModel::Reference);
    let mut g = c.benchmark_group("atmosphere");
    g.bench_function("geodetic conversion (WGS-84)", |b| {
        b.iter(|| fixed_to_geodetic(black_box(&rf)))
    });
    g.bench_function("geodetic conversion as sines and cosines (MET's)", |b| {
        b.iter(|| fixed_to_geodetic_trig(black_box(&rf)))
    });
    g.bench_function("MET solar angles (time only, a new date each call)", |b| {
        b.iter(|| solar_angles(black_box(utc), SolarPositionModel::Reference))
    });
    let mut day = MetDayMemo::default();
    g.bench_function(
        "MET solar angles (time only, the date's terms memoised)",
        |b| b.iter(|| solar_angles_memo(black_box(utc), SolarPositionModel::Reference, &mut day)),
    );
    g.bench_function("MET given the solar angles (position part)", |b| {
        b.iter(|| met.evaluate_with_sun(&sun, black_box(geo.lat_rad), geo.lon_rad, geo.alt_m))
    });
    g.bench_function("MET evaluate (solar angles + position part)", |b| {
        b.iter(|| {
            let mut day = MetDayMemo::default();
            atm.evaluate(
                &mut day,
                black_box(utc),
                geo.lat_rad,
                geo.lon_rad,
                geo.alt_m,
            )
        })
    });
    // What the step-start `air_state` of the simulation does: geodetic point as sines and
    // cosines, MET with the date's solar terms memoised (they change once a day), wind.
    let mut day = MetDayMemo::default();
    g.bench_function("step-start air state (geodetic + MET + wind)", |b| {
        b.iter(|| {
            let gg = fixed_to_geodetic_trig(&(black_box(&f.t_fixed) * black_box(&r)));
            let wind = reference_wind_j2000(&r);
            let a = atm.evaluate_trig(&mut day, utc, &gg);
            (a, wind)
        })
    });
    g.finish();
}

fn drag(c: &mut Criterion, f: &Fixture) {
    let v_rel = f.state.v_j2000_m_s - reference_wind_j2000(&f.state.r_j2000_m);
    let k = f.cda_over_m;
    c.bench_function("drag acceleration (held density and wind)", |b| {
        b.iter(|| drag_acceleration_folded(black_box(3.0e-12), black_box(&v_rel), k))
    });
}

fn earth_orientation(c: &mut Criterion, f: &Fixture) {
    let earth = f.earth;
    let mut g = c.benchmark_group("earth orientation");
    // Valid cache: one GMST and a 3x3 product, as every derivative call inside a 60-s window.
    let mut pn = PnCache::default();
    earth.evaluate_in_step(0.0, 0.0, &mut pn);
    g.bench_function("valid PN cache (GMST + rotation)", |b| {
        b.iter(|| earth.evaluate_in_step(black_box(0.015625), 0.0, &mut pn))
    });
    // Refresh: the 106-term nutation series and the precession matrix (once per 60 s in
    // reference scheduling, at every call in continuous scheduling). Alternating between two
    // PN epochs forces a refresh on every call.
    let mut pn = PnCache::default();
    let mut k = 0u64;
    g.bench_function("PN refresh (nutation series + precession + GMST)", |b| {
        b.iter(|| {
            k += 1;
            let t = (k % 2) as f64 * 60.0;
            earth.evaluate_in_step(black_box(t), t, &mut pn)
        })
    });
    let continuous = EarthOrientation::new(f.time, RnpMode::Continuous);
    let mut pn = PnCache::default();
    let mut t = 0.0;
    g.bench_function("continuous scheduling (refresh every call)", |b| {
        b.iter(|| {
            t += 0.015625;
            continuous.evaluate_in_step(black_box(t), t, &mut pn)
        })
    });
    g.finish();
}

fn rigid_body(c: &mut Criterion, f: &Fixture) {
    let st = f.state;
    let mp = f.mp.clone();
    let loads = Loads {
        grav_accel_j2000: point_mass_gravity(&st.r_j2000_m, REFERENCE_GM_M3_S2),
        nongrav_accel_j2000: Vec3::new(1e-7, -2e-7, 3e-8),
        torque_body: Vec3::new(1.0, -2.0, 0.5),
    };
    let y: StateVec = st.to_vec();
    let mut g = c.benchmark_group("rigid body");
    g.bench_function("state derivative (from loads)", |b| {
        b.iter(|| state_derivative(black_box(&st), &mp, black_box(&loads)))
    });
    g.bench_function("state vector <-> BodyState + attitude matrix", |b| {
        b.iter(|| {
            let s = BodyState::from_vec(black_box(&y));
            s.t_j2000_to_body()
        })
    });
    g.bench_function("quaternion from transform", |b| {
        let t = st.t_j2000_to_body();
        b.iter(|| Quat::from_transform(black_box(&t)))
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    let f = fixture();
    gravity(c, &f);
    gravity_gradient(c, &f);
    third_body(c, &f);
    atmosphere(c, &f);
    drag(c, &f);
    earth_orientation(c, &f);
    rigid_body(c, &f);
}

criterion_group!(benches, bench);
criterion_main!(benches);
