//! Validation of the whole field evaluation against the reference rows, without a simulation
//! ([`super::row_check`]).
//!
//! Case 3B (station, 8×8 harmonics, no other force) logs the J2000 position and the total J2000
//! acceleration at every row; the 6B Earth-orientation rows give T (v_fixed = T·v_J2000) at the
//! same times. So a_J2000 = Tᵀ·a_fixed(T·r) can be compared row by row. The t = 0 row carries a
//! real (non-zero) acceleration: the derivative at the initial state; it is compared like the
//! others.
//!
//! Findings (measured, printed by the tests; 36 rows of 3B, 36 of 7A):
//! * **GGM05C** (`data/earth_GGM05C.gfc`, the reference's field) truncated to 8×8, with the
//!   file's own μ = 3.986004415e14 and R = 6378136.3 m and its C̄20 as given (zero-tide):
//!   residual ≤ 3.38e-12 m/s² (3.9e-13 relative) at every row, 5.8e-15 at t = 0.
//! * That 3e-12 is the Earth-orientation scheduling of the logged derivative, not the field:
//!   a row's acceleration is the last derivative call of the step ending there (RK4 stage 4 at
//!   t), which still uses the precession–nutation of the previous 60 s refresh, while the row's
//!   logged T is already refreshed (≈1.7e-10 rad × the 1.5e-2 m/s² non-central part). With the
//!   stage's T (our Earth orientation for the 60 s increment, the logged T otherwise) the
//!   residual is ≤ 3.9e-14 m/s² (4.5e-15 relative): the stage-4 position y_n + h·k3 differs
//!   from the logged y_{n+1} by ≈ h³·ȧ/12 ≈ 3e-8 m, ≈ 4e-14 m/s² through the gradient.
//! * Tide system: the reference uses C̄20 as the file gives it. JEOD's GGM05C data carry
//!   `tide_free = false` and `tide_free_delta = 4.173e-9`, but it adds the delta to C̄20 only
//!   together with time-varying coefficient corrections (solid-body tides), which the NESC
//!   runs do not have. Converting to tide-free (C̄20 + 4.173e-9) leaves ≥ 9.7e-8 m/s² at every
//!   row, 3e4 × the as-given residual.
//! * μ and R: the field's own. GEM-T1's μ (3.98600436e14) leaves 1.2e-7 m/s² (the 1.38e-8
//!   relative μ difference); R = 6378137 m (WGS-84, GEM-T1's) leaves ≥ 2.4e-9 m/s².
//! * Degree and order 8 exactly: 7×7 leaves ≥ 1.1e-5, 8×7 ≥ 7e-7, 10×10 ≥ 7.8e-6 m/s².
//! * 7A (GGM05C 4×4 + Sun + Moon from DE405 with JEOD's μ, TT for TDB): ≤ 3.6e-12 m/s² with the
//!   logged T, ≤ 3.9e-14 with the stage's T: the third-body model matches too.
//! * **GEM-T1** (`data/earth_GEMT1.gfc`, the field the originating paper names) 8×8: residual
//!   0.39e-6 … 3.26e-6 m/s², smoothly varying along the orbit, with either μ: the reference did
//!   not run GEM-T1 (see README, "What we learned about the reference").

use super::row_check::{field_residuals, RowOrientation};
use super::*;
use crate::environment::ephemeris::Ephemeris;
use crate::environment::third_body::{third_body_accel, JEOD_GM_MOON_M3_S2, JEOD_GM_SUN_M3_S2};
use crate::frames::earth_orientation::{EarthOrientation, RnpMode};
use crate::frames::time::TimeModel;
use crate::math::Vec3;
use crate::reference::refdata::RefRows as Table;

const GM_HEADER_GEMT1: f64 = 3.98600436e14;
/// JEOD's `tide_free_delta` of GGM05C (the permanent tide in its C̄20).
const GGM05C_TIDE_FREE_DELTA: f64 = 4.173e-9;

fn ggm05c() -> GravityField {
    let f = GravityField::from_gfc_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/earth_GGM05C.gfc"
    ))
    .unwrap();
    assert_eq!(
        (f.name.as_str(), f.max_degree, f.tide_system),
        ("GGM05C", 360, TideSystem::ZeroTide)
    );
    assert_eq!((f.gm_m3_s2, f.radius_m), (REFERENCE_GM_M3_S2, 6378136.3));
    f
}

const LOGGED: RowOrientation = RowOrientation::Logged;

/// The last RK stage's T with the reference's schedule (60 s precession–nutation refresh) and
/// RK4 step.
fn last_stage() -> RowOrientation {
    RowOrientation::LastStage {
        earth: EarthOrientation::new(TimeModel::nesc(), RnpMode::reference()),
        step_s: 0.03125,
    }
}

/// Per row of `state` with an Earth-orientation row: (time, |a − a_ref|, |a_ref|), J2000, with
/// a = Tᵀ·a_fixed(T·r) + `extra(t, r)`.
fn residuals_with(
    state: &str,
    orientation: RowOrientation,
    g: &mut SphericalHarmonicGravity,
    extra: impl Fn(f64, &Vec3) -> Vec3,
) -> Vec<(f64, f64, f64)> {
    let rnp = Table::test_file("RUN_6B_rnp_rows.csv");
    field_residuals(&Table::test_file(state), &rnp, g, orientation, extra)
        .unwrap()
        .iter()
        .map(|x| (x.t_s, x.residual_m_s2, x.accel_m_s2))
        .collect()
}

fn residuals(
    state: &str,
    orientation: RowOrientation,
    g: &mut SphericalHarmonicGravity,
) -> Vec<(f64, f64, f64)> {
    residuals_with(state, orientation, g, |_, _| Vec3::zeros())
}

fn summary(label: &str, res: &[(f64, f64, f64)]) -> (f64, f64) {
    let max = res.iter().map(|x| x.1).fold(0.0, f64::max);
    let min = res.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
    let rel = res.iter().map(|x| x.1 / x.2).fold(0.0, f64::max);
    println!(
        "{label}: {} rows, |Δa| min {min:.3e} max {max:.3e} m/s², max relative {rel:.2e}",
        res.len()
    );
    (min, max)
}

fn evaluator(field: &GravityField, degree: usize, order: usize) -> SphericalHarmonicGravity {
    SphericalHarmonicGravity::new(field, degree, order).unwrap()
}

/// The reference's field, as the simulation evaluates it (the file's μ, R and C̄20), at every
/// 3B row. Bounds: the goal 1e-11 m/s² with the logged T (measured 3.38e-12); with
/// the last stage's T, 1e-13 (measured 3.9e-14), which also shows what the 3e-12 is: every
/// row but t = 0 improves by ≥ 20× (≥ 40× measured), while t = 0, where both matrices are the
/// same, is at round-off (≤ 1e-14; 5.8e-15 measured).
#[test]
fn case_3b_rows_with_ggm05c() {
    let field = ggm05c();
    let mut g = evaluator(&field, 8, 8);
    let logged = residuals("RUN_3B_state_rows.csv", LOGGED, &mut g);
    let stage = residuals("RUN_3B_state_rows.csv", last_stage(), &mut g);
    assert_eq!(
        logged.len(),
        36,
        "every 3B row has an Earth-orientation row"
    );
    for (a, b) in logged.iter().zip(&stage) {
        println!(
            "  3B GGM05C 8x8 t {:7.0} |Δa| logged T {:.3e}, last stage's T {:.3e} m/s² (rel {:.1e})",
            a.0,
            a.1,
            b.1,
            b.1 / b.2
        );
        if a.0 == 0.0 {
            assert!(a.1 < 1e-14 && b.1 == a.1, "t = 0: {} {}", a.1, b.1);
        } else {
            assert!(a.1 > 20.0 * b.1, "t {}: {} vs {}", a.0, a.1, b.1);
        }
    }
    let (_, max_logged) = summary("3B GGM05C 8x8, logged T", &logged);
    let (_, max_stage) = summary("3B GGM05C 8x8, last stage's T", &stage);
    assert!(max_logged < 1e-11, "{max_logged:e}");
    assert!(max_stage < 1e-13, "{max_stage:e}");
}

/// What the reference does with the file's tide system, μ, R and truncation, decided by the
/// 3B rows: each alternative is worse than the as-given evaluation at *every* row, by ≥ 100×
/// its largest residual (measured: tide-free C̄20 ≥ 9.7e-8, GEM-T1's μ ≥ 1.2e-7, R = 6378137 m
/// ≥ 2.4e-9, 7×7 / 8×7 / 10×10 ≥ 7e-7 m/s², against ≤ 3.9e-14).
#[test]
fn case_3b_rows_decide_tide_system_gm_radius_and_degree() {
    let field = ggm05c();
    let rows = "RUN_3B_state_rows.csv";
    let (_, best) = summary(
        "3B GGM05C 8x8 as given",
        &residuals(rows, last_stage(), &mut evaluator(&field, 8, 8)),
    );
    let with = |f: &dyn Fn(&mut GravityField)| {
        let mut x = field.clone();
        f(&mut x);
        x
    };
    let alternatives: [(&str, GravityField, usize, usize); 6] = [
        (
            "C20 converted to tide-free (+ JEOD's tide_free_delta 4.173e-9)",
            with(&|f| f.c[2][0] += GGM05C_TIDE_FREE_DELTA),
            8,
            8,
        ),
        (
            "GEM-T1's μ 3.98600436e14",
            with(&|f| f.gm_m3_s2 = GM_HEADER_GEMT1),
            8,
            8,
        ),
        ("R = 6378137 m", with(&|f| f.radius_m = 6378137.0), 8, 8),
        ("7x7", field.clone(), 7, 7),
        ("8x7", field.clone(), 8, 7),
        ("10x10", field.clone(), 10, 10),
    ];
    for (label, f, n, m) in &alternatives {
        let res = residuals(rows, last_stage(), &mut evaluator(f, *n, *m));
        let (min, _) = summary(&format!("3B GGM05C, {label}"), &res);
        assert!(min > 100.0 * best, "{label}: {min:e} vs {best:e}");
    }
}

/// 7A: GGM05C 4×4 plus the Sun and the Moon (DE405 positions, JEOD's μ, TT for TDB) at every
/// row. Bounds as for 3B: 1e-11 with the logged T (measured 3.6e-12), 1e-13 with the last
/// stage's (measured 3.9e-14); without the third bodies the residual is their ≈1e-6 m/s².
#[test]
fn case_7a_rows_with_ggm05c_sun_and_moon() {
    let field = ggm05c();
    let eph = Ephemeris::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/de405_1990_2060.bin"
    ))
    .unwrap();
    let time = TimeModel::nesc();
    let sun_moon = |t: f64, r: &Vec3| {
        let (sun, moon) = eph
            .geocentric_sun_moon_positions_j2000(time.tdb_j2000_s(t))
            .unwrap();
        third_body_accel(r, &sun, JEOD_GM_SUN_M3_S2)
            + third_body_accel(r, &moon, JEOD_GM_MOON_M3_S2)
    };
    let mut g = evaluator(&field, 4, 4);
    for (orientation, label, bound) in [
        (LOGGED, "logged T", 1e-11),
        (last_stage(), "last stage's T", 1e-13),
    ] {
        let rows = "RUN_7A_state_rows.csv";
        let res = residuals_with(rows, orientation, &mut g, sun_moon);
        assert_eq!(res.len(), 36);
        let (_, max) = summary(&format!("7A GGM05C 4x4 + Sun + Moon, {label}"), &res);
        assert!(max < bound, "{label}: {max:e}");
        let (min, _) = summary(
            &format!("7A GGM05C 4x4 alone, {label}"),
            &residuals(rows, orientation, &mut g),
        );
        assert!(min > 3e-7, "the third bodies are in the rows: {min:e}");
    }
}

/// GEM-T1 8×8 against 3B, with both GMs. The residual is the coefficient-set difference between
/// GEM-T1 and the reference's GGM05C, not an evaluation error. Bounds: the measured maxima
/// (3.264e-6, 3.145e-6 m/s²) rounded up to 3.5e-6 — a regression guard that would catch any
/// change of the evaluation larger than ≈10 % of that difference — and a minimum above 3e-7
/// at every row (0.39e-6 measured), 1e4 × GGM05C's: GEM-T1 is not the reference's field.
#[test]
fn case_3b_rows_with_gemt1() {
    let field = GravityField::gemt1();
    assert_eq!(field.tide_system, TideSystem::TideFree);
    for gm in [REFERENCE_GM_M3_S2, GM_HEADER_GEMT1] {
        let mut g8 = evaluator(&field, 8, 8).with_gm(gm);
        let res = residuals("RUN_3B_state_rows.csv", LOGGED, &mut g8);
        for (t, d, a) in &res {
            println!(
                "  3B GEM-T1 8x8 GM {gm:e} t {t:7.0} |Δa| {d:.3e} m/s² (rel {:.2e})",
                d / a
            );
        }
        let (min8, max8) = summary(&format!("3B GEM-T1 8x8 GM {gm:e}"), &res);
        assert!(max8 < 3.5e-6 && min8 > 3e-7, "{min8:e} … {max8:e}");
    }
}
