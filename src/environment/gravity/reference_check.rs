//! Validation of the whole field evaluation against the reference rows, without a simulation.
//!
//! Case 3B (station, 8×8 harmonics, no other force) logs the J2000 position and the total J2000
//! acceleration at every row; the 6B Earth-orientation rows give T (v_fixed = T·v_J2000) at the
//! same times. So a_J2000 = Tᵀ·a_fixed(T·r) can be compared row by row. The t = 0 row carries a
//! real (non-zero) acceleration: the derivative at the initial state; it is compared like the
//! others.
//!
//! Findings (measured, printed by the tests):
//! * GEM-T1 8×8 (the shipped field, `data/earth_GEMT1.gfc`): residual 0.404e-6 … 3.264e-6 m/s²
//!   (GM 3.98600436e14), 0.387e-6 … 3.145e-6 (GM 3.986004415e14), ≤ 3.8e-7 relative, smoothly
//!   varying along the orbit. That is far above the evaluation's own error (≤ 1e-14 relative, see
//!   `tests.rs`) and above the GM difference (1.38e-8 · 8.7 m/s² = 1.2e-7 m/s²): the reference
//!   did not run GEM-T1.
//! * The GRACE field GGM02C (200×200, μ = 3.986004415e14, R = 6378136.3 m; coefficients taken
//!   from the JEOD repository's data, not shipped here) truncated to 8×8: residual
//!   8.1e-9 … 1.29e-8 m/s² (1.5e-9 relative) with GM 3.986004415e14 and 1.28e-7 … 1.33e-7 with
//!   3.98600436e14 — the latter is exactly the GM-difference signature. The reference's
//!   `SIM_dyncomp/S_define` defines `JEOD_OVERRIDE_GGM02C_WITH_GEMT1` but includes
//!   `earth_GGM05C_MET_RNP.sm`, whose switch is `JEOD_OVERRIDE_GGM05C_WITH_GEMT1`: the override
//!   is inert and the reference ran **GGM05C** (μ = 3.986004415e14, R = 6378136.3 m). The
//!   remaining 1e-8 is the GGM02C − GGM05C coefficient difference (≈1e-11 … 1e-10 normalised
//!   at degree ≤ 8).
//! * Therefore the reference's GM with harmonics on is 3.986004415e14 (the GGM05C header value,
//!   the same as its point-mass cases), and C̄00 = 1.
//! * RK4 stage question: the last derivative of a step is evaluated at y_n + h·k3, whose position
//!   differs from y_{n+1} by ≈ h³·ȧ/12 ≈ 3e-8 m → ≈ 4e-14 m/s²; neither that nor the 60 s
//!   precession/nutation refresh (≈1e-9 rad × |a_ns| ≈ 1e-11 m/s²) is visible under the 1e-8
//!   field-difference floor. The t = 0 residual is no different from the others.
//! * 7A (4×4 + Sun + Moon): residual 0.46e-6 … 1.11e-6 m/s² with GEM-T1 (similar with GGM02C) — the third-body
//!   acceleration, as expected; not informative about gravity.

use super::*;

const GM_HEADER_GEMT1: f64 = 3.98600436e14;

use crate::reference::refdata::RefRows as Table;

/// Per row of `state` whose time is also in the Earth-orientation file: (time, |a − a_ref|,
/// |a_ref|), J2000, where a = Tᵀ·a_fixed(T·r) from the evaluator.
fn residuals(state: &str, g: &mut SphericalHarmonicGravity) -> Vec<(f64, f64, f64)> {
    let st = Table::test_file(state);
    let rnp = Table::test_file("RUN_6B_rnp_rows.csv");
    let mut out = Vec::new();
    for i in 0..st.rows.len() {
        let t = st.get(i, "sys.exec.out.time");
        let Some(j) = rnp.find_time(t) else { continue };
        let tm = rnp.mat(j, "earth.planet.pfix.state.rot.T_parent_this");
        let r = st.vec(i, "vehicle.dyn_body.composite_body.state.trans.position");
        let a_ref = st.vec(i, "vehicle.dyn_body.derivs.trans_accel");
        let a = tm.transpose() * g.acceleration(&(tm * r));
        out.push((t, (a - a_ref).norm(), a_ref.norm()));
    }
    out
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

/// GEM-T1 8×8 against 3B, with both GMs. The residual is the coefficient-set difference between
/// GEM-T1 and the reference's GGM05C (see the module documentation), not an evaluation error.
/// Bounds: the measured maxima (3.264e-6, 3.145e-6 m/s²) rounded up to 3.5e-6 — a regression
/// guard that would catch any change of the evaluation larger than ≈10 % of that difference —
/// and the structural evidence: degrees 5–8 are really in the reference (the rms residual of
/// 4×4 is 50× that of 8×8; bound 20×), and every row including t = 0 carries a logged
/// acceleration.
#[test]
fn case_3b_rows_with_gemt1() {
    let field = GravityField::gemt1();
    let st = Table::test_file("RUN_3B_state_rows.csv");
    assert!(
        st.vec(0, "vehicle.dyn_body.composite_body.state.trans.position")
            .norm()
            > 6.7e6
    );
    assert!(
        st.vec(0, "vehicle.dyn_body.derivs.trans_accel").norm() > 8.0,
        "t = 0 accel logged"
    );
    for gm in [REFERENCE_GM_M3_S2, GM_HEADER_GEMT1] {
        let mut g8 = SphericalHarmonicGravity::new(&field, 8, 8)
            .unwrap()
            .with_gm(gm);
        let res = residuals("RUN_3B_state_rows.csv", &mut g8);
        assert_eq!(res.len(), 36, "every 3B row has an Earth-orientation row");
        for (t, d, a) in &res {
            println!(
                "  3B GEM-T1 8x8 GM {gm:e} t {t:7.0} |Δa| {d:.3e} m/s² (rel {:.2e})",
                d / a
            );
        }
        let (_, max8) = summary(&format!("3B GEM-T1 8x8 GM {gm:e}"), &res);
        assert!(max8 < 3.5e-6, "{max8:e}");
        let mut g4 = SphericalHarmonicGravity::new(&field, 4, 4)
            .unwrap()
            .with_gm(gm);
        let res4 = residuals("RUN_3B_state_rows.csv", &mut g4);
        summary(&format!("3B GEM-T1 4x4 GM {gm:e}"), &res4);
        let rms = |v: &[(f64, f64, f64)]| {
            (v.iter().map(|x| x.1 * x.1).sum::<f64>() / v.len() as f64).sqrt()
        };
        let ratio = rms(&res4) / rms(&res);
        println!("3B GEM-T1 GM {gm:e}: rms residual 4x4 / 8x8 = {ratio:.1}");
        assert!(ratio > 20.0, "degrees 5..8 are in the reference: {ratio}");
    }
    // 7A: 4×4 plus Sun and Moon; the residual is the third-body acceleration (≈1e-6 m/s²).
    let mut g = SphericalHarmonicGravity::new(&field, 4, 4)
        .unwrap()
        .with_gm(REFERENCE_GM_M3_S2);
    let (min7, max7) = summary(
        "7A GEM-T1 4x4 (residual = Sun + Moon)",
        &residuals("RUN_7A_state_rows.csv", &mut g),
    );
    assert!(
        min7 > 3e-7 && max7 < 3e-6,
        "third-body sized: {min7:e} … {max7:e}"
    );
}

/// The tight check, with the reference's own kind of field: set `SIXDOF_REFERENCE_GRAVITY_GFC`
/// to a GRACE-era `.gfc` (GGM05C, or GGM02C as a proxy) to run it; skipped otherwise, because
/// no such field is shipped. Measured with GGM02C (degree ≤ 36 extract): max 1.288e-8 m/s² with
/// GM 3.986004415e14, 1.329e-7 with 3.98600436e14. Bounds: 2e-8 (the GGM02C measurement; GGM05C
/// itself, being the reference's field, can only do better), and the wrong GM must be worse by
/// ≥ 5× at every row (it is 10×: the residual then is the 1.2e-7 m/s² GM difference).
#[test]
fn case_3b_rows_with_reference_field() {
    let Ok(path) = std::env::var("SIXDOF_REFERENCE_GRAVITY_GFC") else {
        println!("SIXDOF_REFERENCE_GRAVITY_GFC not set: tight 3B check skipped");
        return;
    };
    let field = GravityField::from_gfc_file(&path).unwrap();
    let mut right = SphericalHarmonicGravity::new(&field, 8, 8)
        .unwrap()
        .with_gm(REFERENCE_GM_M3_S2);
    let mut wrong = SphericalHarmonicGravity::new(&field, 8, 8)
        .unwrap()
        .with_gm(GM_HEADER_GEMT1);
    let (r1, r2) = (
        residuals("RUN_3B_state_rows.csv", &mut right),
        residuals("RUN_3B_state_rows.csv", &mut wrong),
    );
    for (a, b) in r1.iter().zip(&r2) {
        println!(
            "  3B {} 8x8 t {:7.0} |Δa| GM .415: {:.3e}  GM .436: {:.3e} m/s²",
            field.name, a.0, a.1, b.1
        );
        assert!(b.1 > 5.0 * a.1, "t {}: GM discrimination", a.0);
    }
    let (_, max) = summary(
        &format!("3B {} 8x8 GM {REFERENCE_GM_M3_S2:e}", field.name),
        &r1,
    );
    summary(
        &format!("3B {} 8x8 GM {GM_HEADER_GEMT1:e}", field.name),
        &r2,
    );
    assert!(max < 2e-8, "{max:e}");
}
