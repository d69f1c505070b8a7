//! Unit tests of the evaluator: closed forms, self-consistency (potential → acceleration →
//! gradient), symmetry and pole behaviour.

use super::*;
use crate::math::{rot_z, Mat3, Vec3};

const MU: f64 = 3.986004415e14;
const RE: f64 = 6378137.0;

/// A field with only the given coefficients (degree ≤ `n_max`).
fn synthetic(n_max: usize, coeffs: &[(usize, usize, f64, f64)]) -> GravityField {
    let mut f = GravityField::gemt1().truncated(n_max);
    f.gm_m3_s2 = MU;
    f.radius_m = RE;
    for n in 2..=n_max {
        f.c[n].iter_mut().for_each(|v| *v = 0.0);
        f.s[n].iter_mut().for_each(|v| *v = 0.0);
    }
    for &(n, m, c, s) in coeffs {
        f.c[n][m] = c;
        f.s[n][m] = s;
    }
    f
}

/// GEM-T1 zonal terms only, to degree 36.
fn zonal_gemt1() -> GravityField {
    let mut f = GravityField::gemt1();
    for n in 1..=f.max_degree {
        for m in 1..=n {
            f.c[n][m] = 0.0;
            f.s[n][m] = 0.0;
        }
    }
    f
}

/// A spread of test points: LEO-like radii, all octants, near-polar and near-equatorial.
fn points() -> Vec<Vec3> {
    let mut v = Vec::new();
    for (i, &(lat, lon)) in [
        (0.0f64, 0.0f64),
        (51.6, -120.0),
        (-51.6, 33.0),
        (89.0, 10.0),
        (-89.5, 200.0),
        (23.4, 95.0),
        (-5.0, -170.0),
        (70.0, 280.0),
    ]
    .iter()
    .enumerate()
    {
        let r = 6.6e6 + 1.5e5 * i as f64;
        let (la, lo) = (lat.to_radians(), lon.to_radians());
        v.push(r * Vec3::new(la.cos() * lo.cos(), la.cos() * lo.sin(), la.sin()));
    }
    v
}

#[test]
fn only_c20_equals_closed_form_j2() {
    let c20 = -4.84164990600e-4;
    let j2 = -c20 * 5f64.sqrt();
    let f = synthetic(2, &[(2, 0, c20, 0.0)]);
    let mut g = SphericalHarmonicGravity::new(&f, 2, 2).unwrap();
    let mut worst = 0.0f64;
    for p in points()
        .into_iter()
        .chain([Vec3::new(0.0, 0.0, 7e6), Vec3::new(0.0, 0.0, -7e6)])
    {
        let r = p.norm();
        let (s, t, u) = (p.x / r, p.y / r, p.z / r);
        let k = -1.5 * j2 * MU * RE * RE / r.powi(4);
        let a_j2 = k * Vec3::new(
            (1.0 - 5.0 * u * u) * s,
            (1.0 - 5.0 * u * u) * t,
            (3.0 - 5.0 * u * u) * u,
        );
        let smp = g.evaluate(&p);
        let rel = (smp.acceleration_nonspherical - a_j2).norm() / a_j2.norm();
        worst = worst.max(rel);
        // Potential: U_J2 = −(μ/r) J2 (R/r)² (3u² − 1)/2.
        let u_j2 = -(MU / r) * j2 * (RE / r).powi(2) * (3.0 * u * u - 1.0) / 2.0;
        assert!((smp.potential_nonspherical - u_j2).abs() <= 1e-14 * u_j2.abs());
        // Total = central + J2, to the rounding of the central term.
        let a0 = -MU / (r * r * r) * p;
        assert!((smp.acceleration - a0 - a_j2).norm() <= 2e-16 * a0.norm() * 8.0);
    }
    println!("J2 closed form: worst relative difference {worst:.2e}");
    assert!(worst <= 1e-14, "{worst:e}");
}

/// Central differences of the potential reproduce the acceleration.
///
/// Step h = 1 m on the non-spherical part (|U_ns| ≲ 7e4 m²/s² at LEO): rounding contributes
/// ε·|U_ns|/h ≈ 2e-16·7e4/1 ≈ 1.5e-11 m/s², truncation h²·|∂³U_ns|/6 ≈ (n/r)³·|U_ns|/6 ≲ 1e-14
/// even for n = 36. Against |a_ns| ≈ 1e-2 m/s² the expected relative error is ≈ 1e-9; the
/// tolerance is 2e-9 relative to |a_ns| (plus the same on the absolute rounding floor).
#[test]
fn acceleration_is_gradient_of_potential() {
    let f = GravityField::gemt1();
    let mut g = SphericalHarmonicGravity::new(&f, 36, 36).unwrap();
    let h = 1.0;
    let mut worst = 0.0f64;
    for p in points() {
        let smp = g.evaluate(&p);
        let mut num = Vec3::zeros();
        for k in 0..3 {
            let mut dp = Vec3::zeros();
            dp[k] = h;
            let up = g.evaluate(&(p + dp)).potential_nonspherical;
            let um = g.evaluate(&(p - dp)).potential_nonspherical;
            num[k] = (up - um) / (2.0 * h);
        }
        let err = (num - smp.acceleration_nonspherical).norm();
        let floor = 2.0 * f64::EPSILON * smp.potential_nonspherical.abs() / h;
        let rel = err / smp.acceleration_nonspherical.norm();
        worst = worst.max(rel);
        assert!(
            err <= 2e-9 * smp.acceleration_nonspherical.norm() + floor,
            "{p:?}: {err:e}"
        );
    }
    println!("∇U vs a: worst relative {worst:.2e}");
}

/// Gradient tensor vs the central-difference Jacobian of the acceleration, symmetry and trace,
/// on the full 36×36 field and on a truncated order (8 × 4) to exercise the order limit.
///
/// Step h = 10 m on a_ns (|a_ns| ≈ 1e-2 m/s², |∂a_ns/∂r| ≈ 1e-8 … 1e-9 1/s²): rounding
/// ε·|a_ns|/h ≈ 2e-19 1/s², truncation h²·|∂³a_ns|/6 ≈ h²(n/r)²|∂a_ns|/6 ≲ 5e-10 relative for
/// n = 36 (1e-12 for low degree). Tolerance 1e-8 relative to |∂a_ns/∂r|.
#[test]
fn gradient_is_jacobian_of_acceleration() {
    let f = GravityField::gemt1();
    for (deg, ord) in [(36, 36), (8, 4), (8, 8), (2, 0)] {
        let mut g = SphericalHarmonicGravity::new(&f, deg, ord).unwrap();
        let h = 10.0;
        let mut worst = 0.0f64;
        for p in points() {
            let smp = g.evaluate_with_gradient(&p);
            let gt = smp.gradient.unwrap();
            let gns = smp.gradient_nonspherical.unwrap();
            let mut num = Mat3::zeros();
            for k in 0..3 {
                let mut dp = Vec3::zeros();
                dp[k] = h;
                let ap = g.evaluate(&(p + dp)).acceleration_nonspherical;
                let am = g.evaluate(&(p - dp)).acceleration_nonspherical;
                num.set_column(k, &((ap - am) / (2.0 * h)));
            }
            let scale = gns.abs().max();
            let err = (num - gns).abs().max();
            worst = worst.max(err / scale);
            assert!(
                err <= 1e-8 * scale,
                "{deg}x{ord} {p:?}: {err:e} vs {scale:e}"
            );
            // Symmetric and trace-free (Laplace), to rounding of the largest element.
            let gmax = gt.abs().max();
            assert!((gt - gt.transpose()).abs().max() <= 1e-15 * gmax);
            assert!(gt.trace().abs() <= 1e-14 * gmax, "trace {:e}", gt.trace());
            assert!(
                gns.trace().abs() <= 1e-13 * scale,
                "trace ns {:e}",
                gns.trace()
            );
            // Central part: μ(3ŝŝᵀ − I)/r³.
            let r = p.norm();
            let sh = p / r;
            let gc =
                MU.min(f.gm_m3_s2) / r.powi(3) * (3.0 * sh * sh.transpose() - Mat3::identity());
            assert!((gt - gns - gc).abs().max() <= 1e-15 * gmax);
        }
        println!("gradient vs Jacobian {deg}x{ord}: worst relative {worst:.2e}");
    }
}

/// Zonal field: rotating the point about Z rotates the acceleration and the gradient
/// identically; the acceleration has no component out of the meridian plane.
#[test]
fn zonal_field_is_axially_symmetric() {
    let f = zonal_gemt1();
    let mut g = SphericalHarmonicGravity::new(&f, 36, 36).unwrap();
    let mut worst = 0.0f64;
    for p in points() {
        let s0 = g.evaluate_with_gradient(&p);
        assert!(
            s0.acceleration_nonspherical.dot(&Vec3::z().cross(&p)).abs()
                <= 1e-16 * p.norm() * s0.acceleration_nonspherical.norm()
        );
        for ang in [0.3, 1.7, -2.9, std::f64::consts::PI] {
            let rz = rot_z(ang);
            let s1 = g.evaluate_with_gradient(&(rz * p));
            let da = (s1.acceleration_nonspherical - rz * s0.acceleration_nonspherical).norm()
                / s0.acceleration_nonspherical.norm();
            let dg = (s1.gradient.unwrap() - rz * s0.gradient.unwrap() * rz.transpose())
                .abs()
                .max()
                / s0.gradient.unwrap().abs().max();
            worst = worst.max(da);
            assert!(da <= 1e-14, "{da:e}");
            assert!(dg <= 1e-14, "{dg:e}");
            assert!((s1.potential - s0.potential).abs() <= 1e-15 * s0.potential);
        }
    }
    println!("zonal rotation invariance: worst relative {worst:.2e}");
}

/// At and near the poles the evaluation is finite and continuous: moving by δ changes the
/// acceleration by at most |∂a/∂r|·δ (plus rounding).
#[test]
fn poles_are_regular() {
    let f = GravityField::gemt1();
    let mut g = SphericalHarmonicGravity::new(&f, 36, 36).unwrap();
    for z in [7.0e6, -7.0e6, 6.378e6] {
        let pole = Vec3::new(0.0, 0.0, z);
        let s0 = g.evaluate_with_gradient(&pole);
        let gmax = s0.gradient.unwrap().abs().max();
        assert!(s0.acceleration.iter().all(|v| v.is_finite()));
        assert!(s0.gradient.unwrap().iter().all(|v| v.is_finite()));
        assert!(s0.potential.is_finite());
        // The tesseral m = 1 terms give a horizontal acceleration at the pole.
        assert!(s0.acceleration_nonspherical.xy().norm() > 0.0);
        for d in [1e-9, 1e-6, 1e-3, 1.0, 100.0] {
            for dir in [Vec3::x(), Vec3::y(), Vec3::new(-0.6, 0.8, 0.0)] {
                let s1 = g.evaluate_with_gradient(&(pole + d * dir));
                let da = (s1.acceleration - s0.acceleration).norm();
                let bound = 2.0 * gmax * d + 1e-15 * s0.acceleration.norm();
                assert!(da <= bound, "z {z} d {d}: {da:e} > {bound:e}");
                let dg = (s1.gradient.unwrap() - s0.gradient.unwrap()).abs().max();
                assert!(
                    dg <= 1e-6 * gmax * d.max(1e-9) + 1e-14 * gmax,
                    "z {z} d {d}: {dg:e}"
                );
            }
        }
    }
}

#[test]
fn gm_override_scales_everything() {
    let f = GravityField::gemt1();
    let mut a = SphericalHarmonicGravity::new(&f, 8, 8).unwrap();
    let mut b = SphericalHarmonicGravity::new(&f, 8, 8)
        .unwrap()
        .with_gm(2.0 * f.gm_m3_s2);
    assert_eq!(a.gm(), 3.98600436e14);
    let p = Vec3::new(-4.2e6, 0.9e6, 5.1e6);
    let (sa, sb) = (a.evaluate_with_gradient(&p), b.evaluate_with_gradient(&p));
    assert_eq!(sb.acceleration, 2.0 * sa.acceleration);
    assert_eq!(sb.gradient.unwrap(), 2.0 * sa.gradient.unwrap());
    assert_eq!(sb.potential, 2.0 * sa.potential);
    assert_eq!(a.acceleration(&p), sa.acceleration);
}

#[test]
fn degree_order_limits() {
    let f = GravityField::gemt1();
    assert_eq!(
        SphericalHarmonicGravity::new(&f, 37, 8).unwrap_err(),
        GravityError::DegreeTooHigh {
            requested: 37,
            available: 36
        }
    );
    assert_eq!(
        SphericalHarmonicGravity::new(&f, 4, 5).unwrap_err(),
        GravityError::OrderAboveDegree {
            degree: 4,
            order: 5
        }
    );
    // Degree 0 is the point mass.
    let mut g = SphericalHarmonicGravity::new(&f, 0, 0).unwrap();
    let p = Vec3::new(7e6, 0.0, 0.0);
    let s = g.evaluate_with_gradient(&p);
    assert_eq!(s.acceleration, Vec3::new(-f.gm_m3_s2 / 49e12, 0.0, 0.0));
    assert_eq!(s.acceleration_nonspherical, Vec3::zeros());
    // Truncating a 36×36 evaluator's field to 8×8 equals an 8×8 evaluator.
    let mut g8 = SphericalHarmonicGravity::new(&f, 8, 8).unwrap();
    let mut g8t = SphericalHarmonicGravity::new(&f.truncated(8), 8, 8).unwrap();
    let q = Vec3::new(-4.2e6, 0.9e6, 5.1e6);
    assert_eq!(g8.acceleration(&q), g8t.acceleration(&q));
}

/// An independent, deliberately naive evaluation (latitude/longitude form with unnormalised
/// Legendre functions by explicit formulae for degree ≤ 4, acceleration by central differences of
/// the potential) agrees with the evaluator on the 4×4 GEM-T1 potential.
#[test]
fn potential_matches_textbook_formula_degree4() {
    let f = GravityField::gemt1();
    let mut g = SphericalHarmonicGravity::new(&f, 4, 4).unwrap();
    fn fact(n: usize) -> f64 {
        (1..=n).map(|k| k as f64).product()
    }
    // Unnormalised P_nm(x), x = sin φ, c = cos φ, for n ≤ 4 (no Condon–Shortley phase).
    fn p(n: usize, m: usize, x: f64) -> f64 {
        let c = (1.0 - x * x).sqrt();
        match (n, m) {
            (2, 0) => 0.5 * (3.0 * x * x - 1.0),
            (2, 1) => 3.0 * x * c,
            (2, 2) => 3.0 * c * c,
            (3, 0) => 0.5 * (5.0 * x.powi(3) - 3.0 * x),
            (3, 1) => 1.5 * (5.0 * x * x - 1.0) * c,
            (3, 2) => 15.0 * x * c * c,
            (3, 3) => 15.0 * c.powi(3),
            (4, 0) => (35.0 * x.powi(4) - 30.0 * x * x + 3.0) / 8.0,
            (4, 1) => 2.5 * (7.0 * x.powi(3) - 3.0 * x) * c,
            (4, 2) => 7.5 * (7.0 * x * x - 1.0) * c * c,
            (4, 3) => 105.0 * x * c.powi(3),
            (4, 4) => 105.0 * c.powi(4),
            _ => unreachable!(),
        }
    }
    for pt in points() {
        let r = pt.norm();
        let lat = (pt.z / r).asin();
        let lon = pt.y.atan2(pt.x);
        let mut u = 0.0;
        for n in 2..=4 {
            for m in 0..=n {
                let k = if m == 0 { 1.0 } else { 2.0 };
                let nn = (k * (2 * n + 1) as f64 * fact(n - m) / fact(n + m)).sqrt();
                u += (f.radius_m / r).powi(n as i32)
                    * nn
                    * p(n, m, lat.sin())
                    * (f.c[n][m] * (m as f64 * lon).cos() + f.s[n][m] * (m as f64 * lon).sin());
            }
        }
        u *= f.gm_m3_s2 / r;
        let got = g.evaluate(&pt).potential_nonspherical;
        assert!(
            (got - u).abs() <= 1e-13 * u.abs().max(1.0),
            "{pt:?}: {got} vs {u}"
        );
    }
}

/// Every compiled copy of the kernel (general, size-specialised, each with and without AVX2)
/// gives the same bits: the dispatch may pick any of them on any machine, and a run must not
/// depend on which (Monte Carlo replays, the FMU on another host).
#[test]
fn every_kernel_copy_is_bit_identical() {
    let ggm = GravityField::gemt1();
    let mut checked = 0;
    for (d, o) in [(4, 4), (8, 8), (8, 6), (12, 12), (20, 15)] {
        let mut g = SphericalHarmonicGravity::new(&ggm, d, o).unwrap();
        for r in points() {
            for grad in [false, true] {
                let all = if grad {
                    g.every_kernel::<true>(&r)
                } else {
                    g.every_kernel::<false>(&r)
                };
                let (n0, first) = &all[0];
                for (name, x) in &all[1..] {
                    let bits = |s: &GravitySample| {
                        let mut v = vec![s.potential.to_bits(), s.potential_nonspherical.to_bits()];
                        v.extend(s.acceleration.iter().map(|x| x.to_bits()));
                        v.extend(s.acceleration_nonspherical.iter().map(|x| x.to_bits()));
                        for m in [s.gradient, s.gradient_nonspherical].into_iter().flatten() {
                            v.extend(m.iter().map(|x| x.to_bits()));
                        }
                        v
                    };
                    assert_eq!(
                        bits(first),
                        bits(x),
                        "{d}x{o} at {r:?}, gradient {grad}: {n0} vs {name}"
                    );
                    checked += 1;
                }
            }
        }
    }
    // Two copies without AVX2, four with: at least the general/sized pair everywhere.
    assert!(checked >= 5 * points().len() * 2, "{checked} comparisons");
}

/// The row kernel against the general one, with the fields it runs in the cases (GGM05C 4×4
/// and 8×8, GRAIL 8×8): pseudo-random directions over the sphere and close to the poles, the
/// axes and the equator (signed zeros included), at radii from the reference radius out to 20
/// of them. Its copies (portable; AVX2 + FMA where the CPU has both) and what `evaluate` and
/// `acceleration` return are the same bits; against the general kernel, which rounds
/// differently (no fused operations, the orders summed one after another), the non-spherical
/// acceleration agrees to 1e-14 of its size (worst seen 2.5e-15), the non-spherical potential,
/// a sum that can cancel, to 1e-17 of the total potential (worst seen 2.4e-19), and the total
/// acceleration to 2 ulp, 4.5e-16 relative (worst seen 2.0e-16).
#[test]
fn row_kernel_copies_agree_and_match_the_general_kernel() {
    let load = |f: &str| {
        GravityField::from_gfc_file(format!("{}/data/{f}", env!("CARGO_MANIFEST_DIR"))).unwrap()
    };
    let (ggm, grail) = (load("earth_GGM05C.gfc"), load("moon_GRAIL150.gfc"));
    // Directions: the axes and the equator with both zero signs, then xorshift-random ones
    // (half of them with |u| within 1e-6 .. 1e-12 of 1).
    let mut dirs = vec![
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(0.0, 0.0, -1.0),
        Vec3::new(-0.0, 0.0, 1.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(-1.0, -0.0, 0.0),
        Vec3::new(0.0, 1.0, -0.0),
        Vec3::new(0.6, -0.8, 0.0),
        Vec3::new(-0.6, 0.8, -0.0),
    ];
    let mut rng = crate::math::TestRng::new(0x9e37_79b9_7f4a_7c15);
    let mut uniform = move || rng.uniform();
    for i in 0..400 {
        let lon = 2.0 * std::f64::consts::PI * uniform();
        let u = if i % 2 == 0 {
            2.0 * uniform() - 1.0
        } else {
            let eps = 10f64.powf(-6.0 - 6.0 * uniform());
            if uniform() < 0.5 {
                1.0 - eps
            } else {
                eps - 1.0
            }
        };
        let c = (1.0 - u * u).sqrt();
        dirs.push(Vec3::new(c * lon.cos(), c * lon.sin(), u));
    }
    let bits = |s: &GravitySample| {
        let mut v = vec![s.potential.to_bits(), s.potential_nonspherical.to_bits()];
        v.extend(s.acceleration.iter().map(|x| x.to_bits()));
        v.extend(s.acceleration_nonspherical.iter().map(|x| x.to_bits()));
        v
    };
    let (mut checked, mut worst_ns, mut worst_pot, mut worst_total) = (0, 0.0f64, 0.0f64, 0.0f64);
    for (field, d) in [(&ggm, 4), (&ggm, 8), (&grail, 8)] {
        let mut g = SphericalHarmonicGravity::new(field, d, d).unwrap();
        for k in [1.0, 1.0005, 1.05, 1.3, 2.0, 6.6, 20.0] {
            for dir in &dirs {
                let r = (k * field.radius_m) * dir;
                let rows = g.row_kernels(&r);
                let (_, first) = &rows[0];
                for (name, other) in &rows[1..] {
                    assert_eq!(
                        bits(first),
                        bits(other),
                        "{} {d}x{d} at {r:?}: {name}",
                        field.name
                    );
                }
                assert_eq!(
                    bits(first),
                    bits(&g.evaluate(&r)),
                    "{} {d}x{d} at {r:?}",
                    field.name
                );
                assert_eq!(
                    first.acceleration.map(f64::to_bits),
                    g.acceleration(&r).map(f64::to_bits),
                    "{} {d}x{d} at {r:?}: acceleration()",
                    field.name
                );
                let (_, general) = &g.every_kernel::<false>(&r)[0];
                let ns = (first.acceleration_nonspherical - general.acceleration_nonspherical)
                    .norm()
                    / general.acceleration_nonspherical.norm();
                // The non-spherical potential can cancel (a sum of signed terms): measured
                // against the total potential.
                let pot = (first.potential_nonspherical - general.potential_nonspherical).abs()
                    / general.potential.abs();
                let total = (first.acceleration - general.acceleration).norm()
                    / general.acceleration.norm();
                assert!(
                    ns <= 1e-14 && pot <= 1e-17 && total <= 4.5e-16,
                    "{} {d}x{d} at {r:?}: non-spherical {ns:e}, potential {pot:e}, total {total:e}",
                    field.name
                );
                worst_ns = worst_ns.max(ns);
                worst_pot = worst_pot.max(pot);
                worst_total = worst_total.max(total);
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 3 * 7 * 408);
    println!(
        "worst relative difference: non-spherical acceleration {worst_ns:e}, non-spherical \
         potential (of the total) {worst_pot:e}, total acceleration {worst_total:e}"
    );
}
