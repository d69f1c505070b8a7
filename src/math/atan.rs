//! The arctangent, ours rather than the platform's: the MET's temperature profile takes ~25 per
//! step (a quarter of FULL's library time), and one four-lane evaluation costs about what one
//! libm call does. Being ours also makes the MET's values the same on every platform.
//!
//! Method (textbook argument reduction): for |x| ≤ 1 take the nearest c = k/8 (k = 0…8) and
//! `atan x = atan c + atan u`, `u = (x − c)/(1 + c x)`; for |x| > 1 take c = k/8 nearest to 1/x
//! and `atan x = (π/2 − atan c) − atan u`, `u = (1 − c x)/(x + c)`. Either way |u| ≤ 1/16 (a
//! hair over when 1/x rounds across a half-point), where the Taylor series through u¹³ is exact
//! to 2⁻⁵⁹ relative. The numerator and denominator are formed as double-doubles and u carries
//! the division's correction δ; the table's constants are double-double too; `hi + u` is an
//! exact sum s + e, and everything small is added to e before the one rounding that matters,
//! the last. Against mpmath at 120 bits over 300 000 arguments (log-uniform over 2⁻⁴⁰…2⁶⁰ and
//! uniform over [0, 20]) the worst error is 0.503 ulp, and 10 of them are not correctly rounded.
//! It differs from this machine's glibc 2.35 `atan` in 1 503 of 4·10⁶ arguments, and in 1 418 of
//! those glibc is the one that is not correctly rounded (worst 0.516 ulp). The tests check an
//! ulp bound against the platform's `atan`, and 24 correctly rounded values from mpmath.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// `[atan(k/8), π/2 − atan(k/8)]` as hi/lo pairs, k = 0…8 (computed with mpmath at 200 bits,
/// each hi the nearest double, each lo the nearest double to the remainder).
const ATAN_HI: [f64; 18] = [
    0.0,
    0.124_354_994_546_761_44,
    0.244_978_663_126_864_14,
    0.358_770_670_270_572_25,
    0.463_647_609_000_806_1,
    0.558_599_315_343_562_4,
    0.643_501_108_793_284_4,
    0.718_829_999_621_624_5,
    FRAC_PI_4,
    FRAC_PI_2,
    1.446_441_332_248_135,
    1.325_817_663_668_032_6,
    1.212_025_656_524_324_4,
    1.107_148_717_794_090_4,
    1.012_197_011_451_334_1,
    0.927_295_218_001_612_2,
    0.851_966_327_173_272_1,
    FRAC_PI_4,
];
const ATAN_LO: [f64; 18] = [
    0.0,
    -3.125_324_142_453_938_3e-18,
    1.069_875_561_873_445_1e-17,
    -2.462_381_558_263_863_5e-17,
    2.269_877_745_296_168_7e-17,
    -5.455_630_548_591_626_4e-18,
    1.583_478_505_144_428_6e-17,
    -2.147_838_844_445_698_3e-17,
    3.061_616_997_868_383e-17,
    6.123_233_995_736_766e-17,
    9.211_323_971_545_052e-17,
    -8.824_429_373_951_136e-17,
    3.034_500_430_874_847e-17,
    9.404_471_373_566_38e-17,
    6.668_797_050_595_929e-17,
    4.539_755_490_592_337_4e-17,
    -2.831_157_406_069_101e-17,
    3.061_616_997_868_383e-17,
];

/// Taylor coefficients of `(atan u − u)/u³` in z = u²: −1/3, 1/5, …, 1/13 (highest last).
const TAYLOR: [f64; 6] = [
    -1.0 / 3.0,
    1.0 / 5.0,
    -1.0 / 7.0,
    1.0 / 9.0,
    -1.0 / 11.0,
    1.0 / 13.0,
];

/// Arguments are clamped here (atan is π/2 to the last bit beyond it), which keeps `c·x`
/// finite for x = ±∞.
const CLAMP: f64 = 1.267_650_600_228_229_4e30; // 2^100

/// For x > 1, k = #{j : x ≤ 8/(j − ½)} (j = 1…8) is round(8/x) without the division: it
/// puts 1/x within 1/16 of k/8 (any k that does so gives the same exact reduction).
const BIG_THRESHOLDS: [f64; 8] = [
    16.0,
    16.0 / 3.0,
    16.0 / 5.0,
    16.0 / 7.0,
    16.0 / 9.0,
    16.0 / 11.0,
    16.0 / 13.0,
    16.0 / 15.0,
];

/// `(atan u − u)/u³` in z = u², Estrin's scheme (z ≤ 2⁻⁸: its rounding only touches the
/// tail, three orders below the result's last bit).
#[inline(always)]
fn taylor_tail(z: f64) -> f64 {
    let z2 = z * z;
    let z4 = z2 * z2;
    let a01 = TAYLOR[1].mul_add(z, TAYLOR[0]);
    let a23 = TAYLOR[3].mul_add(z, TAYLOR[2]);
    let a45 = TAYLOR[5].mul_add(z, TAYLOR[4]);
    z4.mul_add(a45, z2.mul_add(a23, a01))
}

/// The arctangent of `x` in (−π/2, π/2); ±0 → ±0, ±∞ → ±π/2 (rounded), NaN → NaN.
#[inline]
pub fn atan(x: f64) -> f64 {
    let ax = x.abs();
    // The comparisons are written as the vector min/max instructions evaluate them (a NaN
    // takes the second operand), so the lanes of `atan_n` agree bit for bit.
    let ax = if CLAMP < ax { CLAMP } else { ax };
    let big = ax > 1.0;
    let kf = if big {
        let mut k = 0.0;
        for t in BIG_THRESHOLDS {
            if ax <= t {
                k += 1.0;
            }
        }
        k
    } else {
        let fk = 8.0 * ax + 0.5;
        (if fk < 8.0 { fk } else { 8.0 }) as usize as f64
    };
    let c = kf * 0.125;
    // c·x exactly, as p_hi + p_lo.
    let p_hi = c * ax;
    let p_lo = c.mul_add(ax, -p_hi);
    // The reduced argument's numerator and denominator as double-doubles: for |x| > 1,
    // 1 − p_hi is exact (p_hi ∈ [2/3, 2]) and x + c, 1 + p_hi are Fast2Sums.
    let (n_hi, n_lo, d_hi, d_lo) = if big {
        let d1 = 1.0 - p_hi;
        let n_hi = d1 - p_lo;
        let d_hi = ax + c;
        (n_hi, (d1 - n_hi) - p_lo, d_hi, (ax - d_hi) + c)
    } else {
        let d_hi = 1.0 + p_hi;
        (ax - c, 0.0, d_hi, ((1.0 - d_hi) + p_hi) + p_lo)
    };
    // u + δ = num/den to ~2⁻¹⁰⁰ with one division: u = n·(1/d) is within two ulps, its
    // residual n − u d one FMA (exact, or off by a rounding of a number 2⁻⁵² below u).
    let inv = 1.0 / d_hi;
    let u = n_hi * inv;
    let delta = ((-u).mul_add(d_hi, n_hi) + n_lo - u * d_lo) * inv;
    let z = u * u;
    let tail = (u * z) * taylor_tail(z);
    let i = kf as usize + if big { 9 } else { 0 };
    let (us, ds, ts) = if big {
        (-u, -delta, -tail)
    } else {
        (u, delta, tail)
    };
    // hi + u as s + e (Fast2Sum: |hi| ≥ 1/8 > |u|, or hi = 0), the small terms added to e:
    // one rounding of consequence, the last.
    let hi = ATAN_HI[i];
    let s = hi + us;
    let e = (hi - s) + us;
    (s + (e + (ATAN_LO[i] + (ds + ts)))).copysign(x)
}

/// [`atan`] of each element, bit for bit: [`atan_slice`] on a copy, and for fewer than four
/// values one padded vector group without the slice's loop (the MET's single arctangents).
#[inline]
pub fn atan_n<const N: usize>(x: [f64; N]) -> [f64; N] {
    #[cfg(target_arch = "x86_64")]
    if N < 4 && super::cpu_has(super::Simd::Avx2Fma) {
        // One padded group: the fused multiply-adds as instructions rather than calls.
        let mut lanes = [0.0; 4];
        lanes[..N].copy_from_slice(&x);
        // SAFETY: AVX2 and FMA are present (checked above); four lanes in and out.
        unsafe { atan4_avx2(lanes.as_ptr(), lanes.as_mut_ptr()) };
        return std::array::from_fn(|j| lanes[j]);
    }
    let mut y = x;
    atan_slice(&mut y);
    y
}

/// [`atan`] of each element in place, bit for bit, four to a vector where the CPU has AVX2 and
/// FMA (the groups are independent, so they overlap in the pipeline).
#[inline]
pub fn atan_slice(x: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if super::cpu_has(super::Simd::Avx2Fma) {
        // SAFETY: AVX2 and FMA are present (checked above).
        unsafe { atan_groups_avx2(x) };
        return;
    }
    for v in x {
        *v = atan(*v);
    }
}

/// `x` in place, four at a time; the last group padded.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn atan_groups_avx2(x: &mut [f64]) {
    let mut groups = x.chunks_exact_mut(4);
    for g in &mut groups {
        atan4_avx2(g.as_ptr(), g.as_mut_ptr());
    }
    let rest = groups.into_remainder();
    if !rest.is_empty() {
        let mut lanes = [0.0; 4];
        lanes[..rest.len()].copy_from_slice(rest);
        atan4_avx2(lanes.as_ptr(), lanes.as_mut_ptr());
        rest.copy_from_slice(&lanes[..rest.len()]);
    }
}

/// Four lanes of [`atan`]: the same IEEE operations in the same order (selections as blends,
/// the threshold count as masked adds of 1, the table reads as gathers, `fk as usize` as a
/// rounding toward zero of a value in [0.5, 8]; a NaN lane reads entry 8 and stays NaN).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn atan4_avx2(x: *const f64, out: *mut f64) {
    use std::arch::x86_64::*;
    let xv = _mm256_loadu_pd(x);
    let sign_bit = _mm256_set1_pd(-0.0);
    let ax = _mm256_andnot_pd(sign_bit, xv);
    let ax = _mm256_min_pd(_mm256_set1_pd(CLAMP), ax);
    let one = _mm256_set1_pd(1.0);
    let big = _mm256_cmp_pd::<_CMP_GT_OQ>(ax, one);
    let mut kb = _mm256_setzero_pd();
    for t in BIG_THRESHOLDS {
        let le = _mm256_cmp_pd::<_CMP_LE_OQ>(ax, _mm256_set1_pd(t));
        kb = _mm256_add_pd(kb, _mm256_and_pd(le, one));
    }
    let fk = _mm256_add_pd(_mm256_mul_pd(_mm256_set1_pd(8.0), ax), _mm256_set1_pd(0.5));
    let fk = _mm256_min_pd(fk, _mm256_set1_pd(8.0));
    let ks = _mm256_round_pd::<{ _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC }>(fk);
    let kf = _mm256_blendv_pd(ks, kb, big);
    let c = _mm256_mul_pd(kf, _mm256_set1_pd(0.125));
    let p_hi = _mm256_mul_pd(c, ax);
    let p_lo = _mm256_fmsub_pd(c, ax, p_hi);
    // |x| > 1.
    let d1 = _mm256_sub_pd(one, p_hi);
    let bn_hi = _mm256_sub_pd(d1, p_lo);
    let bn_lo = _mm256_sub_pd(_mm256_sub_pd(d1, bn_hi), p_lo);
    let bd_hi = _mm256_add_pd(ax, c);
    let bd_lo = _mm256_add_pd(_mm256_sub_pd(ax, bd_hi), c);
    // |x| ≤ 1.
    let sd_hi = _mm256_add_pd(one, p_hi);
    let sd_lo = _mm256_add_pd(_mm256_add_pd(_mm256_sub_pd(one, sd_hi), p_hi), p_lo);
    let n_hi = _mm256_blendv_pd(_mm256_sub_pd(ax, c), bn_hi, big);
    let n_lo = _mm256_blendv_pd(_mm256_setzero_pd(), bn_lo, big);
    let d_hi = _mm256_blendv_pd(sd_hi, bd_hi, big);
    let d_lo = _mm256_blendv_pd(sd_lo, bd_lo, big);
    let inv = _mm256_div_pd(one, d_hi);
    let u = _mm256_mul_pd(n_hi, inv);
    let resid = _mm256_fnmadd_pd(u, d_hi, n_hi);
    let delta = _mm256_mul_pd(
        _mm256_sub_pd(_mm256_add_pd(resid, n_lo), _mm256_mul_pd(u, d_lo)),
        inv,
    );
    let z = _mm256_mul_pd(u, u);
    let z2 = _mm256_mul_pd(z, z);
    let z4 = _mm256_mul_pd(z2, z2);
    let term = |a: f64, b: f64| _mm256_fmadd_pd(_mm256_set1_pd(b), z, _mm256_set1_pd(a));
    let (a01, a23, a45) = (
        term(TAYLOR[0], TAYLOR[1]),
        term(TAYLOR[2], TAYLOR[3]),
        term(TAYLOR[4], TAYLOR[5]),
    );
    let poly = _mm256_fmadd_pd(z4, a45, _mm256_fmadd_pd(z2, a23, a01));
    let tail = _mm256_mul_pd(_mm256_mul_pd(u, z), poly);
    // Index k + 9 in the lanes with |x| > 1 (k ≤ 8 and 9 are exact in the conversion).
    let i = _mm256_cvttpd_epi32(_mm256_add_pd(kf, _mm256_and_pd(big, _mm256_set1_pd(9.0))));
    let hi = _mm256_i32gather_pd::<8>(ATAN_HI.as_ptr(), i);
    let lo = _mm256_i32gather_pd::<8>(ATAN_LO.as_ptr(), i);
    let neg = _mm256_and_pd(big, sign_bit);
    let (us, ds, ts) = (
        _mm256_xor_pd(u, neg),
        _mm256_xor_pd(delta, neg),
        _mm256_xor_pd(tail, neg),
    );
    let s = _mm256_add_pd(hi, us);
    let e = _mm256_add_pd(_mm256_sub_pd(hi, s), us);
    let r = _mm256_add_pd(
        s,
        _mm256_add_pd(e, _mm256_add_pd(lo, _mm256_add_pd(ds, ts))),
    );
    let r = _mm256_or_pd(_mm256_andnot_pd(sign_bit, r), _mm256_and_pd(sign_bit, xv));
    _mm256_storeu_pd(out, r);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place between two finite doubles of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// Arguments over every branch and k: a log-uniform sweep over 2^-40 … 2^60, the half-point
    /// boundaries k/8 ± 1/16 and 8/(k ± 1/2) and their neighbours, of both signs.
    fn arguments() -> Vec<f64> {
        let mut v = Vec::new();
        let mut rng = crate::math::TestRng::new(0x9E37_79B9_7F4A_7C15);
        for _ in 0..400_000 {
            let e = rng.uniform() * 100.0 - 40.0;
            v.push(2f64.powf(e));
        }
        for k in 0..=17 {
            let h = k as f64 / 16.0;
            for b in [h, if h > 0.0 { 1.0 / h } else { 1e300 }] {
                let mut y = b;
                for _ in 0..4 {
                    v.push(y);
                    y = f64::from_bits(y.to_bits() + 1);
                }
                let mut y = b;
                for _ in 0..4 {
                    y = f64::from_bits(y.to_bits().saturating_sub(1));
                    v.push(y);
                }
            }
        }
        v.extend([
            0.0,
            1.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            CLAMP,
            2.0 * CLAMP,
        ]);
        let neg: Vec<f64> = v.iter().map(|x| -x).collect();
        v.extend(neg);
        v
    }

    #[test]
    fn within_one_ulp_of_the_platform_and_mostly_equal() {
        let args = arguments();
        let (mut max, mut differ) = (0, 0);
        for &x in &args {
            let (ours, lib) = (atan(x), x.atan());
            let d = ulps(ours, lib);
            assert!(d <= 1, "atan({x:e}) = {ours:e}, platform {lib:e}: {d} ulp");
            max = max.max(d);
            differ += (d != 0) as usize;
        }
        eprintln!(
            "{differ} of {} arguments differ from the platform's atan",
            args.len()
        );
        // Both are within a hair of correct rounding (see the module documentation), so
        // they differ only where the exact value sits near a half-ulp point.
        assert!(
            (differ as f64) < 1e-3 * args.len() as f64,
            "{differ} of {} arguments differ (max {max} ulp)",
            args.len()
        );
    }

    /// Correctly rounded values from mpmath at 200 bits (an independent reference): the first
    /// twelve are arguments where this machine's glibc 2.35 `atan` is off by one ulp.
    #[test]
    fn correctly_rounded_reference_values() {
        let table: [(f64, f64); 24] = [
            (11.486084544387449, 1.483953431364368),
            (0.1845147982598259, 0.1824625803035632),
            (0.21585948026396684, 0.21259752090589537),
            (3.594082784147705, 1.2994249593683591),
            (6.3670304227908385, 1.415009875547708),
            (13.682538260195944, 1.4978401872461913),
            (3.803168095490903, 1.3136776394900682),
            (0.10338534156923408, 0.10301934019194436),
            (4.874119033304027, 1.3684391200900097),
            (0.1819461786355966, 0.17997739791999418),
            (0.16044778696374687, 0.1590918414143454),
            (0.0887193062497249, 0.08848762612169905),
            (1.2329153389047482e-09, 1.2329153389047482e-09),
            (0.035964036685140685, 0.035948543268896835),
            (0.14592337014764, 0.14490065894975704),
            (0.2681090716668857, 0.26194855119374644),
            (0.7679410021533446, 0.6548848212758804),
            (1.3656889169125854, 0.9387645901835058),
            (1.4962364283925425, 0.9816336867119086),
            (4.263672116564617, 1.340420705653515),
            (8.299965267535878, 1.4508918444688284),
            (32.43969871156791, 1.5399796588236478),
            (136.94149421755122, 1.5634940680359806),
            (1199251640738.1792, 1.5707963267940628),
        ];
        for (x, want) in table {
            assert_eq!(atan(x).to_bits(), want.to_bits(), "atan({x:e})");
            assert_eq!(atan(-x).to_bits(), (-want).to_bits(), "atan({:e})", -x);
        }
    }

    #[test]
    fn exact_values_and_special_cases() {
        assert_eq!(atan(0.0).to_bits(), 0f64.to_bits());
        assert_eq!(atan(-0.0).to_bits(), (-0f64).to_bits());
        assert_eq!(atan(1.0), std::f64::consts::FRAC_PI_4);
        assert_eq!(atan(-1.0), -std::f64::consts::FRAC_PI_4);
        assert_eq!(atan(f64::INFINITY), std::f64::consts::FRAC_PI_2);
        assert_eq!(atan(f64::NEG_INFINITY), -std::f64::consts::FRAC_PI_2);
        assert!(atan(f64::NAN).is_nan());
        // Tiny arguments: atan x = x to the last bit.
        for x in [1e-300, 5e-324, 1e-9, -3e-12] {
            assert_eq!(atan(x), x);
        }
        // tan(atan x) = x to a few ulps where tan is well-conditioned.
        for x in [0.3, 0.7, 1.5, 3.0] {
            let r = atan(x).tan();
            assert!((r - x).abs() <= 4.0 * f64::EPSILON * x, "{x}: {r}");
        }
    }

    #[test]
    fn vector_lanes_are_the_scalar_bit_for_bit() {
        let args = arguments();
        for w in args.chunks_exact(6) {
            let x: [f64; 6] = w.try_into().unwrap();
            let v = atan_n(x);
            for j in 0..6 {
                assert_eq!(v[j].to_bits(), atan(x[j]).to_bits(), "{:e}", x[j]);
            }
            let x1 = [w[0]];
            assert_eq!(atan_n(x1)[0].to_bits(), atan(w[0]).to_bits());
            let x3: [f64; 3] = w[..3].try_into().unwrap();
            let v3 = atan_n(x3);
            for j in 0..3 {
                assert_eq!(v3[j].to_bits(), atan(x3[j]).to_bits());
            }
            let x5: [f64; 5] = w[..5].try_into().unwrap();
            let v5 = atan_n(x5);
            for j in 0..5 {
                assert_eq!(v5[j].to_bits(), atan(x5[j]).to_bits());
            }
        }
        for len in 0..12 {
            for w in args.chunks_exact(len.max(1)).take(2000) {
                let mut v = w[..len].to_vec();
                atan_slice(&mut v);
                for (a, &x) in v.iter().zip(&w[..len]) {
                    assert_eq!(a.to_bits(), atan(x).to_bits(), "{x:e}");
                }
            }
        }
        let nan = atan_n([f64::NAN, 1.0, f64::INFINITY, -0.0]);
        assert!(nan[0].is_nan());
        assert_eq!(nan[1], std::f64::consts::FRAC_PI_4);
        assert_eq!(nan[2], std::f64::consts::FRAC_PI_2);
        assert_eq!(nan[3].to_bits(), (-0f64).to_bits());
    }
}
