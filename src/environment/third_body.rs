//! Third-body gravitational perturbation on a satellite in an Earth-centred frame.
//!
//! A body of gravitational parameter μ at geocentric position **d** accelerates the satellite
//! (geocentric **r**) by μ(**d** − **r**)/|**d** − **r**|³ and the Earth by μ**d**/|**d**|³;
//! the perturbation in the non-rotating Earth-centred frame is the difference (direct minus
//! indirect term):
//!
//! **a** = μ [(**d** − **r**)/|**d** − **r**|³ − **d**/|**d**|³].
//!
//! For a near-Earth satellite the two terms nearly cancel (|r|/|d| ≈ 4.5e-5 for the Sun, 0.018
//! for the Moon), and the naive difference loses about log10(d/r) digits. Battin's form
//! (Battin, *An Introduction to the Mathematics and Methods of Astrodynamics*, §8.4) avoids the
//! cancellation: with q = **r**·(**r** − 2**d**)/|**d**|², so that |**d** − **r**|² = |**d**|²(1 + q),
//!
//! **a** = −μ/|**d** − **r**|³ [**r** + f(q) **d**],  f(q) = (1+q)^{3/2} − 1 = q(3 + 3q + q²)/(1 + (1+q)^{3/2}),
//!
//! where every operation is well conditioned.
//!
//! # Gravitational parameters
//!
//! [`crate::environment::ephemeris::Ephemeris::gm_sun_m3_s2`] and `gm_moon_m3_s2` give the values consistent
//! with the ephemeris (DE405: 1.32712440018e20 and 4.90280058e12 m³/s²). The reference
//! simulation (JEOD) takes μ from its gravity-body data instead; those values are recorded here
//! as [`JEOD_GM_SUN_M3_S2`] and [`JEOD_GM_MOON_M3_S2`]. The difference is 1.4e-10 (Sun) and
//! 1.0e-7 (Moon) relative, i.e. < 2e-13 m/s² on a low Earth orbit.

use crate::math::{div2, sqrt2, Vec3};

/// μ of the Sun in JEOD's gravity data (`sun_spherical`), m³/s².
pub const JEOD_GM_SUN_M3_S2: f64 = 1.327_124_40e20;
/// μ of the Moon in JEOD's gravity data (`moon_spherical`, 4902.801076 km³/s²), m³/s².
pub const JEOD_GM_MOON_M3_S2: f64 = 4.902_801_076e12;

/// Battin's f(q) = (1 + q)^{3/2} − 1, evaluated without cancellation for small q.
#[inline]
pub fn battin_f(q: f64) -> f64 {
    let (num, den) = battin_terms(q, (1.0 + q).sqrt());
    num / den
}

/// Numerator and denominator of [`battin_f`] given √(1 + q): shared with the paired form,
/// which takes the roots and the quotients two at a time.
#[inline(always)]
fn battin_terms(q: f64, sqrt_1_plus_q: f64) -> (f64, f64) {
    (q * (3.0 + q * (3.0 + q)), 1.0 + (1.0 + q) * sqrt_1_plus_q)
}

/// Perturbing acceleration (m/s²) of a body with gravitational parameter `gm_body` (m³/s²) at
/// geocentric position `r_body_m` on a satellite at geocentric position `r_sat_m`, in the
/// non-rotating Earth-centred frame (direct term minus the Earth's acceleration). Full relative
/// precision for any |r_sat| ≪ |r_body| (Battin's f(q)); valid for any geometry with
/// r_sat ≠ r_body.
#[inline]
pub fn third_body_accel(r_sat_m: &Vec3, r_body_m: &Vec3, gm_body: f64) -> Vec3 {
    third_body_accel_at(r_sat_m, &BodyPosition::new(*r_body_m), gm_body)
}

/// A perturbing body's geocentric position with the satellite-independent terms of
/// [`third_body_accel`], for a position that serves several satellite positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyPosition {
    pub r_m: Vec3,
    /// 2 r, m.
    pub two_r_m: Vec3,
    /// |r|², m².
    pub r2_m2: f64,
}

impl BodyPosition {
    #[inline]
    pub fn new(r_m: Vec3) -> Self {
        Self {
            r_m,
            two_r_m: 2.0 * r_m,
            r2_m2: r_m.norm_squared(),
        }
    }
}

/// [`third_body_accel`] with the body's terms held: the same operations.
#[inline]
pub fn third_body_accel_at(r_sat_m: &Vec3, body: &BodyPosition, gm_body: f64) -> Vec3 {
    let r_body_m = &body.r_m;
    let q = r_sat_m.dot(&(r_sat_m - body.two_r_m)) / body.r2_m2;
    let rel = r_body_m - r_sat_m;
    let rel2 = rel.norm_squared();
    let rel3 = rel2 * rel2.sqrt();
    -(gm_body / rel3) * (r_sat_m + battin_f(q) * r_body_m)
}

/// [`third_body_accel_at`] of two bodies at once (the Sun and the Moon): the same operations
/// lane by lane, with each pair of divisions and square roots as one instruction
/// ([`div2`], [`sqrt2`]), so the results have the bits of two single calls.
#[inline]
pub fn third_body_accel_pair_at(
    r_sat_m: &Vec3,
    a: &BodyPosition,
    gm_a: f64,
    b: &BodyPosition,
    gm_b: f64,
) -> (Vec3, Vec3) {
    let [qa, qb] = div2(
        [
            r_sat_m.dot(&(r_sat_m - a.two_r_m)),
            r_sat_m.dot(&(r_sat_m - b.two_r_m)),
        ],
        [a.r2_m2, b.r2_m2],
    );
    let rel_a = a.r_m - r_sat_m;
    let rel_b = b.r_m - r_sat_m;
    let rel2 = [rel_a.norm_squared(), rel_b.norm_squared()];
    let rel = sqrt2(rel2);
    // battin_f of both q.
    let [sa, sb] = sqrt2([1.0 + qa, 1.0 + qb]);
    let ((na, da), (nb, db)) = (battin_terms(qa, sa), battin_terms(qb, sb));
    let [fa, fb] = div2([na, nb], [da, db]);
    let [ka, kb] = div2([gm_a, gm_b], [rel2[0] * rel[0], rel2[1] * rel[1]]);
    (-ka * (r_sat_m + fa * a.r_m), -kb * (r_sat_m + fb * b.r_m))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Naive direct-minus-indirect formula in f64.
    fn naive(r: &Vec3, d: &Vec3, gm: f64) -> Vec3 {
        let rel = d - r;
        gm * (rel / rel.norm().powi(3) - d / d.norm().powi(3))
    }

    /// Minimal double-double arithmetic (≈ 106-bit significand) for reference values.
    #[derive(Clone, Copy, Debug)]
    struct Dd(f64, f64);
    impl Dd {
        fn from(a: f64) -> Dd {
            Dd(a, 0.0)
        }
        fn two_sum(a: f64, b: f64) -> Dd {
            let s = a + b;
            let bb = s - a;
            Dd(s, (a - (s - bb)) + (b - bb))
        }
        fn add(self, o: Dd) -> Dd {
            let s = Dd::two_sum(self.0, o.0);
            let t = Dd::two_sum(self.1, o.1);
            let hi = Dd::two_sum(s.0, s.1 + t.0);
            Dd::two_sum(hi.0, hi.1 + t.1)
        }
        fn neg(self) -> Dd {
            Dd(-self.0, -self.1)
        }
        fn sub(self, o: Dd) -> Dd {
            self.add(o.neg())
        }
        fn mul(self, o: Dd) -> Dd {
            let p = self.0 * o.0;
            let e = self.0.mul_add(o.0, -p);
            Dd::two_sum(p, e + (self.0 * o.1 + self.1 * o.0))
        }
        fn div(self, o: Dd) -> Dd {
            let q1 = self.0 / o.0;
            let r = self.sub(o.mul(Dd::from(q1)));
            let q2 = r.0 / o.0;
            let r = r.sub(o.mul(Dd::from(q2)));
            let q3 = r.0 / o.0;
            Dd::two_sum(q1, q2).add(Dd::from(q3))
        }
        fn sqrt(self) -> Dd {
            // One Newton step on the f64 root doubles the precision.
            let x = self.0.sqrt();
            let xd = Dd::from(x);
            xd.add(self.sub(xd.mul(xd)).div(Dd::from(2.0 * x)))
        }
        fn to_f64(self) -> f64 {
            self.0 + self.1
        }
    }

    /// Direct-minus-indirect in double-double: the reference value.
    fn reference(r: &Vec3, d: &Vec3, gm: f64) -> Vec3 {
        let rv = [Dd::from(r.x), Dd::from(r.y), Dd::from(r.z)];
        let dv = [Dd::from(d.x), Dd::from(d.y), Dd::from(d.z)];
        let rel: Vec<Dd> = (0..3).map(|i| dv[i].sub(rv[i])).collect();
        let norm2 = |v: &[Dd]| v[0].mul(v[0]).add(v[1].mul(v[1])).add(v[2].mul(v[2]));
        let rel2 = norm2(&rel);
        let rel3 = rel2.mul(rel2.sqrt());
        let d2 = norm2(&dv);
        let d3 = d2.mul(d2.sqrt());
        let g = Dd::from(gm);
        let out: Vec<f64> = (0..3)
            .map(|i| g.mul(rel[i].div(rel3).sub(dv[i].div(d3))).to_f64())
            .collect();
        Vec3::new(out[0], out[1], out[2])
    }

    fn rel_err(a: &Vec3, b: &Vec3) -> f64 {
        (a - b).norm() / b.norm()
    }

    const GM_SUN: f64 = 1.327_124_400_18e20;
    const GM_MOON: f64 = 4.902_800_58e12;

    fn sun() -> Vec3 {
        Vec3::new(9.61e10, -1.05e11, -4.55e10)
    }
    fn moon() -> Vec3 {
        Vec3::new(3.676e8, -4.507e7, -7.28e6)
    }
    fn leo() -> Vec3 {
        Vec3::new(-4_292_653.41, 955_168.47, 5_139_356.57)
    }

    /// The held body terms give the one-expression formula's bits.
    #[test]
    fn held_body_terms_are_the_formula() {
        let formula = |r: &Vec3, d: &Vec3, gm: f64| {
            let q = r.dot(&(r - 2.0 * d)) / d.norm_squared();
            let rel = d - r;
            let rel2 = rel.norm_squared();
            -(gm / (rel2 * rel2.sqrt())) * (r + battin_f(q) * d)
        };
        let d = Vec3::new(1.3e11, -6.2e10, -2.7e10);
        let body = BodyPosition::new(d);
        for k in 0..1000 {
            let a = k as f64 * 0.0137;
            let r = Vec3::new(6.8e6 * a.cos(), 6.8e6 * a.sin(), 1e5 * (3.0 * a).sin());
            let (x, y) = (
                third_body_accel_at(&r, &body, 1.3e20),
                formula(&r, &d, 1.3e20),
            );
            assert!(x
                .iter()
                .zip(y.iter())
                .all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }

    /// Both bodies at once give the single calls' bits, Sun and Moon, orbits from LEO to
    /// beyond GEO (and a satellite near the Moon).
    #[test]
    fn pair_is_two_single_calls_bit_for_bit() {
        let (s, m) = (BodyPosition::new(sun()), BodyPosition::new(moon()));
        let bits = |v: &Vec3| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for k in 0..20_000 {
            let a = k as f64 * 0.000_731;
            let rad = 6.6e6 * (1.0 + (k % 97) as f64 * 0.07);
            let r = Vec3::new(
                rad * a.cos(),
                rad * a.sin() * 0.9,
                rad * (2.7 * a).sin() * 0.4,
            );
            let r = if k % 1000 == 0 { moon() * 0.99 } else { r };
            let (ps, pm) = third_body_accel_pair_at(&r, &s, GM_SUN, &m, GM_MOON);
            assert_eq!(bits(&ps), bits(&third_body_accel_at(&r, &s, GM_SUN)), "{r}");
            assert_eq!(
                bits(&pm),
                bits(&third_body_accel_at(&r, &m, GM_MOON)),
                "{r}"
            );
        }
    }

    #[test]
    fn battin_f_matches_closed_form() {
        for q in [-0.5, -1e-3, 1e-9, 0.3, 2.0] {
            let exact = (1.0f64 + q).powf(1.5) - 1.0;
            // The closed form itself is only good to a few ulp of 1 (it cancels for small q).
            assert!(
                (battin_f(q) - exact).abs() <= 1e-15 * (1.0 + exact.abs()),
                "{q}"
            );
        }
        // Small q: f(q) ≈ 1.5 q + 0.375 q²; the closed form would lose all digits at 1e-17.
        let q = 1e-17;
        assert!((battin_f(q) / (1.5 * q) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn agrees_with_naive_where_cancellation_is_mild() {
        // Satellite far from the Earth (comparable to the body distance): naive f64 is accurate.
        let d = Vec3::new(3.8e8, 1.0e8, -2.0e7);
        for r in [
            Vec3::new(1.9e8, -5.0e7, 3.0e7),
            Vec3::new(-2.0e8, 3.0e8, 1.0e8),
            Vec3::new(3.0e8, 1.2e8, -1.0e7),
        ] {
            let a = third_body_accel(&r, &d, GM_MOON);
            let n = naive(&r, &d, GM_MOON);
            let x = reference(&r, &d, GM_MOON);
            assert!(rel_err(&a, &x) < 1e-15, "Battin {}", rel_err(&a, &x));
            assert!(rel_err(&n, &x) < 1e-14, "naive {}", rel_err(&n, &x));
        }
    }

    #[test]
    fn keeps_digits_where_naive_loses_them() {
        let cases = [
            ("Sun on LEO", leo(), sun(), GM_SUN),
            ("Moon on LEO", leo(), moon(), GM_MOON),
            (
                "Sun, 1 km from the geocentre",
                Vec3::new(600.0, -300.0, 700.0),
                sun(),
                GM_SUN,
            ),
        ];
        for (name, r, d, gm) in cases {
            let a = third_body_accel(&r, &d, gm);
            let n = naive(&r, &d, gm);
            let x = reference(&r, &d, gm);
            let (ea, en) = (rel_err(&a, &x), rel_err(&n, &x));
            println!(
                "{name}: |a| = {:.4e} m/s², relative error Battin {ea:.2e}, naive {en:.2e}",
                x.norm()
            );
            assert!(ea < 4e-16 * 10.0, "{name}: Battin relative error {ea}");
        }
        // The naive form loses ~log10(d/r) digits: 8 of them at 1 km from the geocentre.
        let r = Vec3::new(600.0, -300.0, 700.0);
        let x = reference(&r, &sun(), GM_SUN);
        assert!(rel_err(&naive(&r, &sun(), GM_SUN), &x) > 1e-11);
    }

    #[test]
    fn agrees_with_tidal_taylor_expansion() {
        // a ≈ μ/d³ [3 (d̂·r) d̂ − r] + 3μ/(2 d⁴) [(5 (d̂·r)² − r²) d̂ − 2 (d̂·r) r] + O((r/d)³).
        for (r, d, gm) in [
            (leo(), sun(), GM_SUN),
            (leo(), moon(), GM_MOON),
            (leo() * 6.0, moon(), GM_MOON),
        ] {
            let dn = d.norm();
            let u = d / dn;
            let c = u.dot(&r);
            let a1 = gm / dn.powi(3) * (3.0 * c * u - r);
            let a2 = 1.5 * gm / dn.powi(4) * ((5.0 * c * c - r.norm_squared()) * u - 2.0 * c * r);
            let a = third_body_accel(&r, &d, gm);
            let eps = r.norm() / dn;
            let e1 = rel_err(&a1, &a);
            let e2 = rel_err(&(a1 + a2), &a);
            println!("r/d = {eps:.2e}: first-order tidal error {e1:.2e}, second-order {e2:.2e}");
            assert!(e1 < 3.0 * eps, "first order {e1} vs {eps}");
            assert!(e2 < 6.0 * eps * eps, "second order {e2} vs {eps}");
        }
    }

    #[test]
    fn jeod_and_de405_gm_are_close() {
        assert!((JEOD_GM_SUN_M3_S2 / GM_SUN - 1.0).abs() < 2e-10);
        assert!((JEOD_GM_MOON_M3_S2 / GM_MOON - 1.0).abs() < 2e-7);
    }
}
