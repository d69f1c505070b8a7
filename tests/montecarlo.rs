//! Monte Carlo machinery (issue 18) against independent references, with stated confidence.
//!
//! * Linear covariance propagation: on case 2 (point-mass Earth), N = 400 runs with small LVLH
//!   initial-state errors (a full 6 × 6 covariance, correlated, through its Cholesky factor),
//!   the sample mean and covariance of the final J2000 state are tested against the nominal
//!   final state and P_f = Φ P₀ Φᵀ, Φ the state-transition matrix of the analytic Kepler
//!   solution (`reference::analytic::kepler_propagate`, central differences; checked against
//!   the analytic short-arc STM and symplecticity). Tests at α = 0.01: Hotelling's T² (F(6, 394)
//!   critical value) and the likelihood-ratio test of Σ = P_f (Bartlett-corrected, χ²(21)
//!   critical 38.93). Negative controls: the same sample against a mis-specified P₀ (σ × 1.25)
//!   and a mean off by 0.5 σ must be rejected.
//! * Drawn inputs vs the requested laws: one-sample Kolmogorov–Smirnov at α = 0.01 on 2 000
//!   plan rows per input (critical value 1.6276 / (√n + 0.12 + 0.11/√n) = 0.0364), normal,
//!   truncated normal and uniform; negative controls against wrong laws.
//!
//! The seeds are fixed, so each test is deterministic: with a correct machinery a given seed
//! fails a test at α = 0.01 with probability 1 %; the seeds are not tuned (42 and 7, the first
//! tried).

use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};
use sixdof::campaign::dispersion::{self, Plan};
use sixdof::campaign::dist::Dist;
use sixdof::campaign::executor::{Executor, RunOutcome};
use sixdof::campaign::stats::{covariance_lrt, hotelling_t2, ks_critical, ks_statistic};
use sixdof::frames::attitude::t_j2000_to_lvlh;
use sixdof::math::Vec3;
use sixdof::reference::analytic::kepler_propagate;
use sixdof::sim::scenario;
use sixdof::sim::simulation::DataDir;
use std::path::{Path, PathBuf};

const ALPHA: f64 = 0.01;

fn data() -> DataDir {
    DataDir(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data"))
}

fn plan(toml: &str) -> Result<Plan, String> {
    dispersion::plan(toml, Path::new("test.toml"))
}

/// σ (m, m/s) and two correlations of the LVLH initial-state covariance.
fn p0_lvlh(scale: f64) -> Matrix6<f64> {
    let s = Vector6::new(100.0, 60.0, 40.0, 0.08, 0.12, 0.05) * scale;
    let mut c = Matrix6::identity();
    // Radial position with along-track velocity, along-track position with radial velocity.
    c[(2, 3)] = 0.5;
    c[(3, 2)] = 0.5;
    c[(0, 5)] = -0.3;
    c[(5, 0)] = -0.3;
    Matrix6::from_fn(|i, j| s[i] * s[j] * c[(i, j)])
}

fn toml_matrix(m: &Matrix6<f64>) -> String {
    let rows: Vec<String> = (0..6)
        .map(|i| {
            let r: Vec<String> = (0..6).map(|j| format!("{:?}", m[(i, j)])).collect();
            format!("[{}]", r.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

/// Φ of the Kepler solution over `dt` by central differences (steps 1 m and 1 mm/s: the
/// truncation error is ~1e-12 relative, the rounding ~1e-9).
fn kepler_stm(r: &Vec3, v: &Vec3, mu: f64, dt: f64) -> Matrix6<f64> {
    let mut phi = Matrix6::zeros();
    for j in 0..6 {
        let h = if j < 3 { 1.0 } else { 1e-3 };
        let mut e = Vector6::zeros();
        e[j] = h;
        let shift = |sign: f64| {
            let r1 = r + Vec3::new(e[0], e[1], e[2]) * sign;
            let v1 = v + Vec3::new(e[3], e[4], e[5]) * sign;
            let (rf, vf) = kepler_propagate(&r1, &v1, mu, dt);
            Vector6::new(rf.x, rf.y, rf.z, vf.x, vf.y, vf.z)
        };
        let col = (shift(1.0) - shift(-1.0)) / (2.0 * h);
        phi.set_column(j, &col);
    }
    phi
}

/// The finite-difference Kepler STM agrees with the analytic short-arc STM: the Taylor series
/// of Φ̇ = AΦ, A = [[0, I], [G, 0]], G = μ (3 r rᵀ/r⁵ − I/r³), to third order in Δt:
/// Φ = I + AΔt + (A² + Ȧ)Δt²/2 + (A³ + 2ȦA + AȦ)Δt³/6, i.e. Φrr = I + GΔt²/2 + ĠΔt³/6,
/// Φrv = IΔt + GΔt³/6 (+ ĠΔt⁴/12, the fourth-order term, 3e-7 of the block), Φvr = GΔt + ĠΔt²/2 + G²Δt³/6, Φvv = I + GΔt²/2 + ĠΔt³/3, with Ġ
/// analytic. At Δt = 10 s the neglected terms are ~(nΔt)² ≈ 1e-5 of Φvr and below 1e-7 of the
/// other blocks. The long-arc STM is also symplectic (ΦᵀJΦ = J).
#[test]
fn kepler_stm_by_differences_matches_the_analytic_short_arc_stm() {
    use nalgebra::Matrix3;
    let sc = scenario::case("2").unwrap();
    let r = Vec3::from(sc.orbit.position_j2000_m);
    let v = Vec3::from(sc.orbit.velocity_j2000_m_s);
    let mu = sc.earth.mu_m3_s2;
    let dt = 10.0;
    let phi = kepler_stm(&r, &v, mu, dt);
    let rn = r.norm();
    let i3 = Matrix3::identity();
    let rv = r.dot(&v);
    let g = (r * r.transpose() * (3.0 / rn.powi(5)) - i3 / rn.powi(3)) * mu;
    let gdot = ((v * r.transpose() + r * v.transpose()) * (3.0 / rn.powi(5))
        - r * r.transpose() * (15.0 * rv / rn.powi(7))
        + i3 * (3.0 * rv / rn.powi(5)))
        * mu;
    let blocks = [
        (
            0,
            0,
            i3 + g * (dt * dt / 2.0) + gdot * (dt.powi(3) / 6.0),
            1e-7,
        ),
        (
            0,
            3,
            i3 * dt + g * (dt.powi(3) / 6.0) + gdot * (dt.powi(4) / 12.0),
            1e-7,
        ),
        (
            3,
            0,
            g * dt + gdot * (dt * dt / 2.0) + g * g * (dt.powi(3) / 6.0),
            1e-4,
        ),
        (
            3,
            3,
            i3 + g * (dt * dt / 2.0) + gdot * (dt.powi(3) / 3.0),
            1e-7,
        ),
    ];
    for (bi, bj, taylor, rel) in blocks {
        let size = taylor.abs().max();
        let d = (phi.fixed_view::<3, 3>(bi, bj) - taylor).abs().max();
        assert!(
            d < rel * size,
            "block ({bi},{bj}): |Φ − Taylor| = {d:e}, size {size:e}"
        );
    }
    // Without the third-order terms Φvr misses by ~nΔt/2 ≈ 5e-3: the check resolves them.
    let second = g * dt;
    let d = (phi.fixed_view::<3, 3>(3, 0) - second).abs().max();
    assert!(d > 1e-3 * second.abs().max(), "{d:e}");
    let long = kepler_stm(&r, &v, mu, 900.0);
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 3).copy_from(&i3);
    j.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-i3));
    let s = long.transpose() * j * long - j;
    assert!(s.abs().max() < 1e-6, "ΦᵀJΦ − J = {:e}", s.abs().max());
}

fn final_states(plan: &Plan, threads: usize) -> (DMatrix<f64>, DVector<f64>) {
    let dir = std::env::temp_dir();
    let ex = Executor::new(plan, data(), &dir).unwrap();
    let out = ex.run_all(plan, threads, None, &|| {}).unwrap();
    let m = plan.campaign.outputs.len();
    let last = plan.samples_per_run() - 1;
    let rows: Vec<Vec<f64>> = out
        .iter()
        .map(|o| match o {
            RunOutcome::Done(s) => s.values[last * m..last * m + 6].to_vec(),
            RunOutcome::Failed { run_index, error } => panic!("run {run_index}: {error}"),
        })
        .collect();
    let x = DMatrix::from_fn(rows.len(), 6, |i, j| rows[i][j]);
    let nom = ex.nominal().unwrap();
    let mu = DVector::from_iterator(6, nom.values[last * m..last * m + 6].iter().copied());
    (x, mu)
}

#[test]
fn final_state_statistics_match_linear_covariance_propagation() {
    let n_runs = 400;
    let stop = 900.0;
    let p0 = p0_lvlh(1.0);
    let toml = format!(
        "name = \"stm\"\nseed = 42\nruns = {n_runs}\ncase = \"2\"\nstop_time_s = {stop:?}\noutput_interval_s = {stop:?}\noutputs = [\"eiPosition_m_X\", \"eiPosition_m_Y\", \"eiPosition_m_Z\", \"eiVelocity_m_s_X\", \"eiVelocity_m_s_Y\", \"eiVelocity_m_s_Z\"]\n\n[initial_state]\ncovariance_lvlh = {}\n",
        toml_matrix(&p0)
    );
    let plan = plan(&toml).unwrap();
    let (x, mu_f) = final_states(&plan, 2);

    let sc = scenario::case("2").unwrap();
    let r = Vec3::from(sc.orbit.position_j2000_m);
    let v = Vec3::from(sc.orbit.velocity_j2000_m_s);
    let phi = kepler_stm(&r, &v, sc.earth.mu_m3_s2, stop);
    // LVLH → J2000 for position and velocity errors alike (the dispersion's definition).
    let t = t_j2000_to_lvlh(&r, &v).transpose();
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&t);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&t);
    let pf = |p0: &Matrix6<f64>| {
        let p = phi * m * p0 * m.transpose() * phi.transpose();
        DMatrix::from_fn(6, 6, |i, j| p[(i, j)])
    };

    let mean = hotelling_t2(&x, &mu_f, ALPHA);
    let cov = covariance_lrt(&x, &pf(&p0), ALPHA);
    eprintln!("N = {n_runs}: Hotelling F = {:.3} (critical {:.3}, p = {:.3}); covariance LRT = {:.2} (critical {:.2}, p = {:.3})",
        mean.statistic, mean.critical, mean.p_value, cov.statistic, cov.critical, cov.p_value);
    assert!(
        (mean.critical - 2.85).abs() < 0.05,
        "F(6, 394) 0.99 ≈ 2.85, got {}",
        mean.critical
    );
    assert!((cov.critical - 38.932).abs() < 2e-3, "{}", cov.critical);
    assert!(!mean.rejected(), "mean rejected at α = {ALPHA}: {mean:?}");
    assert!(
        !cov.rejected(),
        "covariance rejected at α = {ALPHA}: {cov:?}"
    );

    // Negative controls, same sample: P₀ mis-specified (every σ × 1.25) ...
    let wrong = covariance_lrt(&x, &pf(&p0_lvlh(1.25)), ALPHA);
    assert!(
        wrong.rejected(),
        "a P₀ with σ × 1.25 was not rejected: {wrong:?}"
    );
    let wrong_small = covariance_lrt(&x, &pf(&p0_lvlh(0.8)), ALPHA);
    assert!(
        wrong_small.rejected(),
        "a P₀ with σ × 0.8 was not rejected: {wrong_small:?}"
    );
    // ... and a mean off by half a final σ along the largest axis.
    let p = pf(&p0);
    let k = (0..6)
        .max_by(|a, b| p[(*a, *a)].total_cmp(&p[(*b, *b)]))
        .unwrap();
    let mut off = mu_f.clone();
    off[k] += 0.5 * p[(k, k)].sqrt();
    let wrong_mean = hotelling_t2(&x, &off, ALPHA);
    assert!(
        wrong_mean.rejected(),
        "a mean off by 0.5 σ was not rejected: {wrong_mean:?}"
    );
}

/// The executor's results do not depend on the number of workers, and a run's draws do not
/// depend on the number of runs.
#[test]
fn runs_do_not_depend_on_workers_or_campaign_size() {
    let toml = |runs: u32| {
        format!(
            "name = \"w\"\nseed = 9\nruns = {runs}\ncase = \"2\"\nstop_time_s = 120.0\noutput_interval_s = 60.0\n[initial_state]\nposition_lvlh_m = [{{ dist = \"normal\", sigma = 10.0 }}, {{ dist = \"uniform\", min = -5.0, max = 5.0 }}, {{ dist = \"normal\", sigma = 1.0 }}]\n[attitude]\nerror_body_rad = [{{ dist = \"normal\", sigma = 0.01 }}, {{ dist = \"normal\", sigma = 0.01 }}, {{ dist = \"normal\", sigma = 0.01 }}]\n"
        )
    };
    let small = plan(&toml(5)).unwrap();
    let big = plan(&toml(12)).unwrap();
    assert_eq!(small.rows[..], big.rows[..5]);
    let ex = Executor::new(&big, data(), &std::env::temp_dir()).unwrap();
    let one = ex.run_all(&big, 1, None, &|| {}).unwrap();
    let two = ex.run_all(&big, 2, None, &|| {}).unwrap();
    assert_eq!(one, two);
    let replay = ex.run_all(&big, 2, Some(7), &|| {}).unwrap();
    assert_eq!(replay[..], one[7..8]);
}

/// The drawn inputs follow the requested laws: KS at α = 0.01, and wrong laws are rejected.
#[test]
fn drawn_inputs_follow_the_requested_distributions() {
    let n = 2000;
    let toml = format!(
        "name = \"ks\"\nseed = 7\nruns = {n}\ncase = \"2\"\nstop_time_s = 60.0\noutput_interval_s = 60.0\n
[initial_state]
position_lvlh_m = [{{ dist = \"normal\", mean = 5.0, sigma = 20.0 }}, {{ dist = \"uniform\", min = -30.0, max = 10.0 }}, {{ dist = \"truncated-normal\", mean = 0.0, sigma = 10.0, min = -10.0, max = 25.0 }}]
[mass_properties]
mass_kg = {{ dist = \"truncated-normal\", mean = 100.0, sigma = 500.0, min = -200.0, max = 1500.0 }}
cm_structural_m = [{{ dist = \"uniform\", min = 0.0, max = 0.1 }}, {{ dist = \"normal\", sigma = 0.02 }}, {{ dist = \"truncated-normal\", sigma = 0.02, min = 0.0, max = 1.0 }}]
"
    );
    let plan = plan(&toml).unwrap();
    let f = dispersion::parse(&toml, "ks").unwrap();
    let sc = scenario::case("2").unwrap();
    let col = |name: &str| -> Vec<f64> {
        let j = plan.parameters.iter().position(|p| p.name == name).unwrap();
        plan.rows.iter().map(|r| r.values[j]).collect()
    };
    // The LVLH position errors, recovered from the J2000 initial positions.
    let r0 = Vec3::from(sc.orbit.position_j2000_m);
    let t = t_j2000_to_lvlh(&r0, &Vec3::from(sc.orbit.velocity_j2000_m_s));
    let (px, py, pz) = (
        col("initialPositionEi_m_X"),
        col("initialPositionEi_m_Y"),
        col("initialPositionEi_m_Z"),
    );
    let lvlh: Vec<Vector3<f64>> = (0..n)
        .map(|i| t * (Vec3::new(px[i], py[i], pz[i]) - r0))
        .collect();
    let pos = f
        .initial_state
        .as_ref()
        .unwrap()
        .position_lvlh_m
        .clone()
        .unwrap();
    let m = f.mass_properties.as_ref().unwrap();
    let cm = m.cm_structural_m.clone().unwrap();
    let minus = |v: Vec<f64>, b: f64| v.into_iter().map(|x| x - b).collect::<Vec<_>>();
    let samples: Vec<(String, Vec<f64>, Dist)> = vec![
        (
            "LVLH x (normal)".into(),
            lvlh.iter().map(|d| d.x).collect(),
            pos[0].clone(),
        ),
        (
            "LVLH y (uniform)".into(),
            lvlh.iter().map(|d| d.y).collect(),
            pos[1].clone(),
        ),
        (
            "LVLH z (truncated normal)".into(),
            lvlh.iter().map(|d| d.z).collect(),
            pos[2].clone(),
        ),
        (
            "mass (truncated normal)".into(),
            minus(col("mass_kg"), sc.vehicle.mass_kg),
            m.mass_kg.clone().unwrap(),
        ),
        (
            "CoM X (uniform)".into(),
            minus(col("cmStructural_m_X"), sc.vehicle.cm_structural_m[0]),
            cm[0].clone(),
        ),
        (
            "CoM Y (normal)".into(),
            minus(col("cmStructural_m_Y"), sc.vehicle.cm_structural_m[1]),
            cm[1].clone(),
        ),
        (
            "CoM Z (truncated normal)".into(),
            minus(col("cmStructural_m_Z"), sc.vehicle.cm_structural_m[2]),
            cm[2].clone(),
        ),
    ];
    let crit = ks_critical(n, ALPHA);
    assert!((crit - 1.6276 / ((n as f64).sqrt() + 0.12 + 0.11 / (n as f64).sqrt())).abs() < 1e-4);
    for (name, xs, d) in &samples {
        let dn = ks_statistic(xs, |x| d.cdf(x));
        eprintln!("KS {name}: D = {dn:.4} (critical {crit:.4} at α = {ALPHA})");
        assert!(dn < crit, "{name}: D = {dn} ≥ {crit}");
        for x in xs {
            if let Dist::TruncatedNormal { min, max, .. } | Dist::Uniform { min, max } = d {
                assert!(
                    *x >= min - 1e-6 && *x <= max + 1e-6,
                    "{name}: {x} outside [{min}, {max}]"
                );
            }
        }
    }
    // Negative controls: the same samples against wrong laws.
    let wrong: [(usize, Dist); 4] = [
        (
            0,
            Dist::Normal {
                mean: 5.0,
                sigma: 30.0,
            },
        ),
        (
            1,
            Dist::Uniform {
                min: -30.0,
                max: 14.0,
            },
        ),
        (
            2,
            Dist::Normal {
                mean: 0.0,
                sigma: 10.0,
            },
        ),
        (
            5,
            Dist::Normal {
                mean: 0.004,
                sigma: 0.02,
            },
        ),
    ];
    for (k, d) in wrong {
        let (name, xs, _) = &samples[k];
        let dn = ks_statistic(xs, |x| d.cdf(x));
        assert!(
            dn > crit,
            "{name} against {}: D = {dn} not rejected (critical {crit})",
            d.describe()
        );
    }
}

/// Dispersed inertia tensors are symmetric and physically realisable (positive principal
/// moments obeying the triangle inequality), also for a thin rod near the limit, where draws
/// are rejected and redrawn; a dispersion too wide to realise is an error.
#[test]
fn dispersed_inertia_is_realisable() {
    // Case 6C: a cylinder, principal moments 500, 12 250, 12 250 kg·m² (I1 + I2 − I3 = 500).
    let toml = |sigma: f64| {
        format!(
            "name = \"i\"\nseed = 3\nruns = 500\ncase = \"6C\"\nstop_time_s = 60.0\noutput_interval_s = 60.0\n[mass_properties]\nprincipal_moments_kg_m2 = [{{ dist = \"normal\", sigma = {sigma:?} }}, {{ dist = \"normal\", sigma = {sigma:?} }}, {{ dist = \"normal\", sigma = {sigma:?} }}]\nprincipal_axes_rotation_rad = [{{ dist = \"normal\", sigma = 0.05 }}, {{ dist = \"normal\", sigma = 0.05 }}, {{ dist = \"normal\", sigma = 0.05 }}]\n"
        )
    };
    let p = plan(&toml(400.0)).unwrap();
    let names = ["XX", "YY", "ZZ", "XY", "XZ", "YZ"].map(|c| format!("inertia_kg_m2_{c}"));
    let idx: Vec<usize> = names
        .iter()
        .map(|n| p.parameters.iter().position(|q| &q.name == n).unwrap())
        .collect();
    let mut off_axis = 0.0f64;
    for r in &p.rows {
        let g = |k: usize| r.values[idx[k]];
        let i = nalgebra::Matrix3::new(g(0), g(3), g(4), g(3), g(1), g(5), g(4), g(5), g(2));
        let mut l: Vec<f64> = i.symmetric_eigen().eigenvalues.iter().copied().collect();
        l.sort_by(|a, b| a.total_cmp(b));
        assert!(l[0] > 0.0, "run {}: {l:?}", r.run_index);
        assert!(
            l[2] <= l[0] + l[1] + 1e-9 * l[2],
            "run {}: triangle broken {l:?}",
            r.run_index
        );
        off_axis = off_axis.max(g(3).abs());
    }
    assert!(
        off_axis > 1.0,
        "the principal axes were rotated: {off_axis}"
    );
    // I3 pushed 20 000–30 000 kg·m² above I1 + I2 = 12 750: never realisable.
    let never = "name = \"i\"\nseed = 3\nruns = 5\ncase = \"6C\"\nstop_time_s = 60.0\noutput_interval_s = 60.0\n[mass_properties]\nprincipal_moments_kg_m2 = [{ dist = \"uniform\", min = 0.0, max = 0.0 }, { dist = \"uniform\", min = 0.0, max = 0.0 }, { dist = \"uniform\", min = 20000.0, max = 30000.0 }]\n";
    let err = plan(never).unwrap_err();
    assert!(err.contains("triangle inequality"), "{err}");
}

/// Bad dispersion files are refused with a message naming the problem.
#[test]
fn bad_dispersion_files_are_named() {
    let head = "name = \"b\"\nseed = 1\nruns = 3\ncase = \"2\"\nstop_time_s = 60.0\noutput_interval_s = 60.0\n";
    for (extra, needle) in [
        ("colour = 3\n", "unknown field `colour`"),
        ("[initial_state]\nposition_lvlh_m = [{ dist = \"normal\", sigma = -1.0 }, { dist = \"normal\", sigma = 1.0 }, { dist = \"normal\", sigma = 1.0 }]\n", "initial_state.position_lvlh_m[0]: sigma must be ≥ 0"),
        ("[mass_properties]\nmass_kg = { dist = \"truncated-normal\", sigma = 1.0, min = 2.0, max = 1.0 }\n", "mass_properties.mass_kg: truncation bounds inverted"),
        ("[mass_properties]\nmass_kg = { dist = \"uniform\", min = 2.0, max = 1.0 }\n", "mass_properties.mass_kg: uniform bounds inverted"),
        ("[mass_properties]\nmass_kg = { dist = \"gamma\", sigma = 1.0 }\n", "unknown variant `gamma`"),
        ("outputs = [\"eiPosition_m_W\"]\n", "unknown output name 'eiPosition_m_W'"),
        ("[[loads]]\nindex = 0\nstart_s = { dist = \"normal\", sigma = 1.0 }\n", "has 0 scheduled load(s), so there is no loads[0]"),
        ("[drag]\ncd = { dist = \"normal\", sigma = 0.1 }\n", "has drag disabled"),
        ("[initial_state]\ncovariance_lvlh = [[1.0, 2.0, 0.0, 0.0, 0.0, 0.0], [2.0, 1.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]]\n", "initial_state.covariance_lvlh is not positive definite"),
        ("[mass_properties]\nmass_kg = { dist = \"normal\", sigma = 1e6 }\n", "run "),
    ] {
        let err = plan(&format!("{head}{extra}")).unwrap_err();
        assert!(err.contains(needle), "{extra}: {err}");
    }
    let err =
        plan("name = \"b\"\nseed = 1\nruns = 3\nstop_time_s = 60.0\noutput_interval_s = 60.0\n")
            .unwrap_err();
    assert!(err.contains("exactly one of case or scenario"), "{err}");
    let err =
        plan(&head.replace("output_interval_s = 60.0", "output_interval_s = 7.0")).unwrap_err();
    assert!(err.contains("not a multiple of output_interval_s"), "{err}");
}

/// A campaign end to end through the CLI functions (plan → run → reduce → report): the
/// results directory follows the contract, and report.html has its figures: one percentile
/// band per output (the 0.135 % curve below the median below the 99.865 % one at every
/// sample), the LVLH scatter with its 3σ ellipse, a histogram per figure of merit, the
/// dispersion table.
#[test]
fn campaign_results_and_report() {
    use sixdof::campaign::{report, results};
    let toml = "name = \"report\"\nseed = 5\nruns = 30\ncase = \"2\"\nstop_time_s = 300.0\noutput_interval_s = 60.0\n[initial_state]\nposition_lvlh_m = [{ dist = \"normal\", sigma = 100.0 }, { dist = \"normal\", sigma = 50.0 }, { dist = \"normal\", sigma = 20.0 }]\n[attitude]\nerror_body_rad = [{ dist = \"normal\", sigma = 0.01 }, { dist = \"uniform\", min = -0.01, max = 0.01 }, { dist = \"normal\", sigma = 0.01 }]\n";
    let plan = plan(toml).unwrap();
    let dir = std::env::temp_dir().join(format!("sixdof-mc-report-{}", std::process::id()));
    let ex = Executor::new(&plan, data(), &dir).unwrap();
    let out = ex.run_all(&plan, 2, None, &|| {}).unwrap();
    results::write_raw(&dir, &plan, &out, "rust-rayon").unwrap();
    let runs = results::reduce(&plan, &dir, &ex).unwrap();
    let ts = results::read_parquet(&dir.join("timeseries.parquet")).unwrap();
    // Contract: run_index, time_s, the outputs; 30 runs × 6 samples; the CSV copy.
    assert_eq!(
        ts.names[..2],
        ["run_index".to_string(), "time_s".to_string()]
    );
    assert_eq!(ts.names[2..], plan.campaign.outputs[..]);
    assert_eq!(ts.rows(), 30 * 6);
    assert!(dir.join("timeseries.csv").is_file() && dir.join("runs.csv").is_file());
    let status: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("status.json")).unwrap()).unwrap();
    assert_eq!(
        (status["runs"].as_u64(), status["done"].as_u64()),
        (Some(30), Some(30))
    );
    assert_eq!(status["executor"], "rust-rayon");
    assert_eq!(runs.rows(), 30);
    assert_eq!(
        results::read_parquet(&dir.join("runs.parquet")).unwrap(),
        runs,
        "runs.parquet reads back what was written"
    );
    // The attitude error of a run is its pointing error at t = 0, so the max is at least |δθ|.
    let q = |n: &str| runs.column(n).unwrap().f64s().unwrap().to_vec();
    let worst = q("fom_max_pointing_error_deg");
    assert!(worst.iter().all(|w| *w > 0.0 && *w < 10.0), "{worst:?}");

    let html = report::report_html(&plan, &ts, &runs).unwrap();
    std::fs::write(dir.join("report.html"), &html).unwrap();
    assert_eq!(
        html.matches("<figure class=\"band\"").count(),
        plan.campaign.outputs.len()
    );
    assert_eq!(html.matches("<figure class=\"scatter\"").count(), 2);
    assert!(html.contains("3σ ellipse"));
    let foms = runs.names.iter().filter(|n| n.starts_with("fom_")).count();
    assert_eq!(foms, 5);
    assert_eq!(html.matches("<figure class=\"histogram\"").count(), foms);
    assert!(html.contains("<table id=\"dispersions\">"));
    assert_eq!(
        html.matches("<tr><td>").count(),
        6,
        "one table row per dispersed quantity"
    );
    assert!(html.contains("U[-0.01, 0.01]"));
    assert!(!html.contains("plot failed"));
    for j in 0..plan.campaign.outputs.len() {
        let (t, b) = report::percentile_bands(&plan, &ts, j).unwrap();
        assert_eq!(t.len(), 6);
        for (k, ((lo, med), hi)) in b[0].iter().zip(&b[1]).zip(&b[2]).enumerate() {
            assert!(lo <= med && med <= hi, "output {j} sample {k}");
        }
    }
    // At t = 0 the position band is that of the plan's initial positions (30 values: the
    // median is the mean of the 15th and 16th, the 0.135/99.865 % points ~ the extremes).
    let (_, b) = report::percentile_bands(&plan, &ts, 0).unwrap();
    let j = plan
        .parameters
        .iter()
        .position(|p| p.name == "initialPositionEi_m_X")
        .unwrap();
    let mut x0: Vec<f64> = plan.rows.iter().map(|r| r.values[j]).collect();
    x0.sort_by(|a, b| a.total_cmp(b));
    assert_eq!(b[1][0], 0.5 * (x0[14] + x0[15]));
    assert!(b[0][0] >= x0[0] && b[0][0] < x0[1] && b[2][0] <= x0[29] && b[2][0] > x0[28]);
    // The 3σ ellipse of points drawn from a known covariance encloses ~98.9 % of them.
    let e = report::ellipse_3sigma(&[0.0, 1.0, 0.0, -1.0], &[1.0, 0.0, -1.0, 0.0]);
    assert!(
        (e[0].0 - 3.0 * (2.0f64 / 3.0).sqrt()).abs() < 1e-12,
        "{:?}",
        e[0]
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The streaming writer (issue 18 follow-up): a campaign larger than the buffer (23 runs
/// through a 4-run buffer, 6 row groups, the last partial) writes the same time-series values,
/// the same CSV bytes and the same runs table as one buffer holding the whole campaign, and the
/// most runs held at once is the buffer. Both equal the runs collected in memory by
/// `run_all` (the reference, itself checked against fmpy by tests/montecarlo_dask.rs).
#[test]
fn streamed_results_do_not_depend_on_the_buffer() {
    use sixdof::campaign::results;
    let toml = "name = \"stream\"\nseed = 11\nruns = 23\ncase = \"2\"\nstop_time_s = 180.0\noutput_interval_s = 60.0\n[initial_state]\nposition_lvlh_m = [{ dist = \"normal\", sigma = 100.0 }, { dist = \"normal\", sigma = 50.0 }, { dist = \"normal\", sigma = 20.0 }]\n";
    let plan = plan(toml).unwrap();
    let base = std::env::temp_dir().join(format!("sixdof-mc-stream-{}", std::process::id()));
    let (small, huge) = (base.join("small"), base.join("huge"));
    let ex = Executor::new(&plan, data(), &base).unwrap();
    let s = results::run_streaming(&small, &plan, &ex, 2, None, 4, &|| {}).unwrap();
    let h = results::run_streaming(&huge, &plan, &ex, 2, None, 1_000_000, &|| {}).unwrap();
    assert_eq!((s.done, s.failed, s.peak_buffered_runs), (23, 0, 4));
    assert_eq!((h.done, h.failed, h.peak_buffered_runs), (23, 0, 23));
    let ts_small = results::read_parquet(&small.join("timeseries.parquet")).unwrap();
    let ts_huge = results::read_parquet(&huge.join("timeseries.parquet")).unwrap();
    assert_eq!(ts_small.rows(), 23 * 4);
    assert_eq!(ts_small, ts_huge);
    let mem = results::timeseries_table(&plan, &ex.run_all(&plan, 2, None, &|| {}).unwrap());
    // Bit for bit: compare the f64 bit patterns, not values within a tolerance.
    for (a, b) in ts_small.columns.iter().zip(&mem.columns) {
        match (a.f64s(), b.f64s()) {
            (Some(x), Some(y)) => assert!(x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits())),
            _ => assert_eq!(a, b),
        }
    }
    assert_eq!(
        std::fs::read(small.join("timeseries.csv")).unwrap(),
        std::fs::read(huge.join("timeseries.csv")).unwrap()
    );
    let rs = results::reduce(&plan, &small, &ex).unwrap();
    let rh = results::reduce(&plan, &huge, &ex).unwrap();
    assert_eq!(format!("{rs:?}"), format!("{rh:?}"));
    let _ = std::fs::remove_dir_all(&base);
}

/// `--run-index i`: the replay's directory is complete for its one run (status.json runs = 1,
/// plan_runs = the plan's total; runs.parquet has its row) and that row equals the campaign's
/// row for the same index, value for value (bit patterns).
#[test]
fn replayed_run_row_equals_the_campaign_row() {
    use sixdof::campaign::results::{self, Column};
    let toml = "name = \"replay\"\nseed = 3\nruns = 9\ncase = \"2\"\nstop_time_s = 180.0\noutput_interval_s = 60.0\n[initial_state]\nposition_lvlh_m = [{ dist = \"normal\", sigma = 100.0 }, { dist = \"normal\", sigma = 50.0 }, { dist = \"normal\", sigma = 20.0 }]\n[attitude]\nerror_body_rad = [{ dist = \"normal\", sigma = 0.01 }, { dist = \"normal\", sigma = 0.01 }, { dist = \"normal\", sigma = 0.01 }]\n";
    let plan = plan(toml).unwrap();
    let base = std::env::temp_dir().join(format!("sixdof-mc-replay-{}", std::process::id()));
    let (all, one) = (base.join("all"), base.join("one"));
    let ex = Executor::new(&plan, data(), &base).unwrap();
    results::run_streaming(&all, &plan, &ex, 2, None, 4, &|| {}).unwrap();
    let campaign = results::reduce(&plan, &all, &ex).unwrap();
    let i = 6u64;
    results::run_streaming(&one, &plan, &ex, 2, Some(i), 4, &|| {}).unwrap();
    let mut single = plan.clone();
    single.rows.retain(|r| r.run_index == i);
    let replay = results::reduce(&single, &one, &ex).unwrap();
    let status: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("status.json")).unwrap()).unwrap();
    assert_eq!(
        (
            status["runs"].as_u64(),
            status["done"].as_u64(),
            status["plan_runs"].as_u64()
        ),
        (Some(1), Some(1), Some(9))
    );
    assert_eq!(replay.rows(), 1);
    assert_eq!(replay.names, campaign.names);
    let row = campaign
        .column("run_index")
        .and_then(Column::i64s)
        .unwrap()
        .iter()
        .position(|&r| r == i as i64)
        .unwrap();
    for (n, (a, b)) in campaign
        .names
        .iter()
        .zip(campaign.columns.iter().zip(&replay.columns))
    {
        match (a, b) {
            (Column::F64(x), Column::F64(y)) => {
                assert_eq!(x[row].to_bits(), y[0].to_bits(), "{n}")
            }
            (Column::I64(x), Column::I64(y)) => assert_eq!(x[row], y[0], "{n}"),
            (Column::Str(x), Column::Str(y)) => assert_eq!(x[row], y[0], "{n}"),
            _ => panic!("{n}: column types differ"),
        }
    }
    assert_eq!(
        results::read_parquet(&one.join("runs.parquet")).unwrap(),
        replay
    );
    let _ = std::fs::remove_dir_all(&base);
}
