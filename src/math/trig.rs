//! Sine, cosine and the two-argument arctangent, ours rather than the platform's: FULL makes
//! three `sincos`, two `sin`, two `cos` and three `atan2` calls per step (the sidereal angle of
//! the two new stage times, the MET's solar angles and exospheric temperature, the geodetic
//! point), about 1 100 of its instructions per step in glibc, and every case with an Earth
//! field makes the two `sincos`. These take a third of that, and give the same values on every
//! platform.
//!
//! **sin, cos** (textbook Cody–Waite reduction and minimax kernels): `k` = the nearest integer
//! to x·2/π, and x − k·π/2 as a double-double `y0 + y1` from π/2 in three parts (two of 33
//! bits, so that k·P1 and k·P2 are exact for |k| < 2²⁰, and the remainder): x − k·P1 is exact
//! (Sterbenz), and a two-sum keeps what the next subtraction rounds off. On |y0| ≤ π/4 + ε,
//! `sin y = y + y³ S(y²)` and `cos y = 1 − y²/2 + y⁴ C(y²)` with the degree-6 minimax
//! polynomials S and C of Sun Microsystems' fdlibm (its published coefficients, good to 2⁻⁵⁸
//! on that interval); y1 enters to first order (`+ y1 cos y0`, `− y1 sin y0`). The large part
//! is added last: `y0 + small` for the sine, and for the cosine `1 − y²/2` with its rounding
//! error and y²'s own (an FMA) carried into the small part, so one rounding dominates. Beyond
//! |x| = 2¹⁹·π/2 (and for ±∞, NaN) the platform's `sin_cos` is used. Against mpmath at 120 bits
//! over 400 000 arguments (uniform over ±2π, log-uniform over 2⁻³⁰…2¹⁹) the worst error is
//! 0.550 ulp for the sine and 0.556 ulp for the cosine; 0.7 % of them are not correctly rounded
//! (this machine's glibc 2.35: 0.514 and 0.515 ulp).
//!
//! **atan2** (the arctangent's reduction, [`super::atan`], on the pair): with a = |y|, b = |x|
//! and c = k/8 nearest to min(a, b)/max(a, b), `atan(a/b) = atan c + atan u`,
//! `u = (a − c·b)/(b + c·a)` when a ≤ b, and `π/2 − atan c − atan u`, `u = (b − c·a)/(a + c·b)`
//! otherwise; |u| ≤ 1/16 + ε. The products are exact (FMA), the numerator and denominator
//! double-doubles, u carries its division's correction, and the quadrant's constant
//! (atan c, π/2 ∓ atan c or π − atan c, from a double-double table) is added last. Zeros,
//! infinities, NaN and arguments beyond 2^±900 go to the platform's `atan2`. Against mpmath
//! over 300 000 pairs (a third uniform in the unit square, the rest log-uniform over
//! 2⁻⁴⁰…2⁴⁰ in all four quadrants) the worst error is 0.501 ulp and 6 are not correctly rounded
//! (glibc: 0.516 ulp, 132 differ from ours).

use std::f64::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4, PI};

/// π/2 = P1 + P2 + P3 (+ 1e-37): P1 and P2 have 33 significant bits.
const P1: f64 = 1.570_796_326_734_125_6;
const P2: f64 = 6.077_100_506_303_966e-11;
const P3: f64 = 2.022_266_248_795_950_6e-21;

/// Below this, sin x = x and cos x = 1 to the last bit (x² < 2⁻⁵⁴).
const TINY: f64 = 7.450_580_596_923_828e-9; // 2^-27
/// Above this, the reduction's k·P1 and k·P2 would no longer be exact.
const REDUCE_MAX: f64 = 823_549.665_245_527_3; // 2¹⁹·π/2: k ≤ 2¹⁹

/// fdlibm's minimax coefficients: sin y = y + y³ (S1 + z S2 + … + z⁵ S6), z = y².
const S: [f64; 6] = [
    -0.16666666666666632,
    0.00833333333332249,
    -0.0001984126982985795,
    2.7557313707070068e-06,
    -2.5050760253406863e-08,
    1.58969099521155e-10,
];
/// cos y = 1 − z/2 + z² (C1 + z C2 + … + z⁵ C6), z = y².
const C: [f64; 6] = [
    0.0416666666666666,
    -0.001388888888887411,
    2.480158728947673e-05,
    -2.7557314351390663e-07,
    2.087572321298175e-09,
    -1.1359647557788195e-11,
];

/// Exact sum: `a + b = s + e`.
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// x − k·π/2 as `(y0, y1)` (|y1| ≤ ulp(y0)/2) and k mod 4, for |x| ≤ [`REDUCE_MAX`].
#[inline(always)]
fn reduce(x: f64) -> (f64, f64, u32) {
    // Nearest integer by the 1.5·2⁵² shift (ties to even; |x·2/π| < 2²⁰).
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let kf = (x * FRAC_2_PI + SHIFT) - SHIFT;
    let t = x - kf * P1; // exact
    let (r, e) = two_sum(t, -(kf * P2)); // kf·P2 exact
    let r_lo = e - kf * P3;
    let y0 = r + r_lo;
    let y1 = (r - y0) + r_lo;
    (y0, y1, (kf as i64 & 3) as u32)
}

/// sin(y0 + y1) for |y0| ≤ π/4 + ε: `y0 + S1 y0³` with y0³ and the product as
/// double-doubles (the tail is up to 8 % of the result, so its roundings would show), the
/// higher terms and y1's first-order term in plain arithmetic.
#[inline(always)]
fn kernel_sin(y0: f64, y1: f64) -> f64 {
    let z = y0 * y0;
    let z_lo = y0.mul_add(y0, -z);
    let v = y0 * z;
    let v_lo = y0.mul_add(z, -v) + y0 * z_lo;
    let t = S[0] * v;
    let t_lo = S[0].mul_add(v, -t) + S[0] * v_lo;
    let z2 = z * z;
    let r = S[1] + z * S[2] + z2 * (S[3] + z * S[4]) + (z2 * z2) * S[5];
    let rest = (v * z) * r;
    // y0 + t as s + e (Fast2Sum: |t| < |y0| / 12).
    let s = y0 + t;
    let e = (y0 - s) + t;
    s + (e + (t_lo + (y1 * (1.0 - 0.5 * z) + rest)))
}

/// cos(y0 + y1) for |y0| ≤ π/4 + ε.
#[inline(always)]
fn kernel_cos(y0: f64, y1: f64) -> f64 {
    let z = y0 * y0;
    let z_lo = y0.mul_add(y0, -z);
    let z2 = z * z;
    let c = C[0] + z * C[1] + z2 * (C[2] + z * C[3]) + z2 * z2 * (C[4] + z * C[5]);
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    // 1 − hz = w + ((1 − w) − hz) exactly (|hz| ≤ 0.31).
    let w_err = (1.0 - w) - hz;
    // − y1 sin y0 to third order.
    let y1_term = (y0 * y1) * (1.0 - z * (1.0 / 6.0));
    w + (w_err + (z2 * c - (0.5 * z_lo + y1_term)))
}

/// `(sin x, cos x)`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if super::cpu_has(super::Simd::Avx2Fma) {
        // SAFETY: the CPU has FMA.
        return unsafe { sin_cos_fma(x) };
    }
    sin_cos_body(x)
}

/// [`sin_cos`] compiled with the FMA instruction (the same operations: `mul_add` is exact
/// either way).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn sin_cos_fma(x: f64) -> (f64, f64) {
    sin_cos_body(x)
}

#[inline(always)]
fn sin_cos_body(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax < TINY {
        return (x, 1.0);
    }
    if ax.is_nan() || ax > REDUCE_MAX {
        return x.sin_cos();
    }
    if ax <= FRAC_PI_4 {
        // k = 0: the reduction would return (x, 0) (the same bits, without its work).
        return (kernel_sin(x, 0.0), kernel_cos(x, 0.0));
    }
    let (y0, y1, q) = reduce(x);
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match q {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// sin x.
#[inline]
pub fn sin(x: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if super::cpu_has(super::Simd::Avx2Fma) {
        // SAFETY: the CPU has FMA.
        return unsafe { sin_fma(x) };
    }
    sin_body(x)
}

/// [`sin`] compiled with the FMA instruction (the same operations: `mul_add` is exact
/// either way).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn sin_fma(x: f64) -> f64 {
    sin_body(x)
}

#[inline(always)]
fn sin_body(x: f64) -> f64 {
    let ax = x.abs();
    if ax < TINY {
        return x;
    }
    if ax.is_nan() || ax > REDUCE_MAX {
        return x.sin();
    }
    if ax <= FRAC_PI_4 {
        return kernel_sin(x, 0.0);
    }
    let (y0, y1, q) = reduce(x);
    match q {
        0 => kernel_sin(y0, y1),
        1 => kernel_cos(y0, y1),
        2 => -kernel_sin(y0, y1),
        _ => -kernel_cos(y0, y1),
    }
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if super::cpu_has(super::Simd::Avx2Fma) {
        // SAFETY: the CPU has FMA.
        return unsafe { cos_fma(x) };
    }
    cos_body(x)
}

/// [`cos`] compiled with the FMA instruction (the same operations: `mul_add` is exact
/// either way).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn cos_fma(x: f64) -> f64 {
    cos_body(x)
}

#[inline(always)]
fn cos_body(x: f64) -> f64 {
    let ax = x.abs();
    if ax < TINY {
        return 1.0;
    }
    if ax.is_nan() || ax > REDUCE_MAX {
        return x.cos();
    }
    if ax <= FRAC_PI_4 {
        return kernel_cos(x, 0.0);
    }
    let (y0, y1, q) = reduce(x);
    match q {
        0 => kernel_cos(y0, y1),
        1 => -kernel_sin(y0, y1),
        2 => -kernel_cos(y0, y1),
        _ => kernel_sin(y0, y1),
    }
}

/// Arguments of [`atan2`] outside [2⁻⁹⁰⁰, 2¹⁰⁰⁰] in magnitude (zeros, subnormals, infinities,
/// NaN) go to the platform: inside, every product below is exact and nothing overflows.
const ATAN2_MIN: f64 = 1.181_069_484_378_844_5e-271; // 2^-900
const ATAN2_MAX: f64 = 1.071_508_607_186_267_3e301; // 2^1000

/// The constants of the left half-plane, hi/lo (mpmath at 200 bits, as the arctangent's
/// table, which serves the right half-plane): rows `π − atan c` and `π/2 + atan c` for
/// c = k/8, k = 0…8.
const Q_HI: [[f64; 9]; 2] = [
    [
        PI,
        3.017_237_659_043_032,
        2.896_613_990_462_929,
        2.782_821_983_319_221,
        2.677_945_044_588_987,
        2.582_993_338_246_230_7,
        2.498_091_544_796_509,
        2.422_762_653_968_168_6,
        2.356_194_490_192_345,
    ],
    [
        FRAC_PI_2,
        1.695_151_321_341_658,
        1.815_774_989_921_760_8,
        1.929_566_997_065_468_7,
        2.034_443_935_795_702_7,
        2.129_395_642_138_459,
        2.214_297_435_588_181,
        2.289_626_326_416_521,
        2.356_194_490_192_345,
    ],
];
const Q_LO: [[f64; 9]; 2] = [
    [
        1.224_646_799_147_353_2e-16,
        -6.869_902_525_221_314e-17,
        1.950_326_511_428_876e-16,
        9.157_734_426_611_613e-17,
        1.552_770_536_930_314_7e-16,
        1.279_203_104_633_269_4e-16,
        -4.392_407_599_224_622e-18,
        1.439_430_683_591_923e-16,
        9.184_850_993_605_148e-17,
    ],
    [
        6.123_233_995_736_766e-17,
        3.035_144_019_928_480_5e-17,
        -1.133_563_127_078_463e-17,
        9.211_967_560_598_685e-17,
        2.841_996_617_907_152e-17,
        5.577_670_940_877_603e-17,
        1.880_894_274_713_276e-16,
        3.975_395_151_291_068e-17,
        9.184_850_993_605_148e-17,
    ],
];

/// The angle of (x, y) in (−π, π] (IEEE conventions for zeros and infinities, through the
/// platform).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if super::cpu_has(super::Simd::Avx2Fma) {
        // SAFETY: the CPU has FMA.
        return unsafe { atan2_fma(y, x) };
    }
    atan2_body(y, x)
}

/// [`atan2`] compiled with the FMA instruction (the same operations: `mul_add` is exact
/// either way).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn atan2_fma(y: f64, x: f64) -> f64 {
    atan2_body(y, x)
}

#[inline(always)]
fn atan2_body(y: f64, x: f64) -> f64 {
    let (a, b) = (y.abs(), x.abs());
    let inside = ATAN2_MIN..=ATAN2_MAX;
    if !(inside.contains(&a) && inside.contains(&b)) {
        return y.atan2(x);
    }
    // The ratio ≤ 1 is num0/den0.
    let swap = a > b;
    let (num0, den0) = if swap { (b, a) } else { (a, b) };
    let fk = 8.0 * (num0 / den0) + 0.5;
    let k = (if fk < 8.0 { fk } else { 8.0 }) as usize;
    let c = k as f64 * 0.125;
    // num0 − c·den0 and den0 + c·num0 as double-doubles: the products exact by FMA, the first
    // difference exact (Sterbenz: num0 is within a factor 1 ± 1/2 of c·den0, or c = 0), the
    // sum a Fast2Sum (c·num0 ≤ den0).
    let p_hi = c * den0;
    let p_lo = c.mul_add(den0, -p_hi);
    let (n_hi, n_lo) = two_sum(num0 - p_hi, -p_lo);
    let q_hi = c * num0;
    let q_lo = c.mul_add(num0, -q_hi);
    let d_hi = den0 + q_hi;
    let d_lo = ((den0 - d_hi) + q_hi) + q_lo;
    // u + δ = n/d (see the arctangent).
    let inv = 1.0 / d_hi;
    let u = n_hi * inv;
    let delta = ((-u).mul_add(d_hi, n_hi) + n_lo - u * d_lo) * inv;
    let z = u * u;
    let tail = (u * z) * super::atan::taylor_tail(z);
    // θ = hi ± (u + δ + tail): atan c + u, π/2 − atan c − u, π − atan c − u, π/2 + atan c + u.
    let (hi, lo, plus) = match (swap, x < 0.0) {
        (false, false) => (super::atan::ATAN_HI[k], super::atan::ATAN_LO[k], true),
        (true, false) => (
            super::atan::ATAN_HI[k + 9],
            super::atan::ATAN_LO[k + 9],
            false,
        ),
        (false, true) => (Q_HI[0][k], Q_LO[0][k], false),
        (true, true) => (Q_HI[1][k], Q_LO[1][k], true),
    };
    let (us, ds, ts) = if plus {
        (u, delta, tail)
    } else {
        (-u, -delta, -tail)
    };
    let s = hi + us;
    let e = (hi - s) + us;
    (s + (e + (lo + (ds + ts)))).copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{a:e} vs {b:e}");
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// Uniform over ±2π (the sidereal and solar angles' range), log-uniform over 2⁻³⁰…2²⁰ of
    /// both signs (past the reduction's range, where the platform takes over), the multiples
    /// of π/4 and their neighbours.
    fn angles() -> Vec<f64> {
        let mut rng = crate::math::TestRng::new(0x2545_F491_4F6C_DD1D);
        let mut v = Vec::new();
        for _ in 0..200_000 {
            v.push((rng.uniform() * 2.0 - 1.0) * 2.0 * PI);
            let x = 2f64.powf(rng.uniform() * 50.0 - 30.0);
            v.push(if rng.uniform() < 0.5 { -x } else { x });
        }
        for k in -40..=40 {
            let mut y = k as f64 * FRAC_PI_4;
            for _ in 0..3 {
                v.push(y);
                y = y.next_up();
            }
        }
        v.extend([
            TINY,
            TINY.next_down(),
            REDUCE_MAX,
            REDUCE_MAX.next_up(),
            5e-324,
        ]);
        v
    }

    #[test]
    fn sine_and_cosine_within_one_ulp_of_the_platform() {
        let args = angles();
        let (mut differ, mut worst) = (0usize, 0u64);
        for &x in &args {
            let (s, c) = sin_cos(x);
            assert_eq!(s.to_bits(), sin(x).to_bits(), "sin({x:e})");
            assert_eq!(c.to_bits(), cos(x).to_bits(), "cos({x:e})");
            let (ls, lc) = x.sin_cos();
            for (ours, lib, f) in [(s, ls, "sin"), (c, lc, "cos")] {
                // Near a zero of the function the ulp is tiny; compare there in absolute terms.
                let d = if lib.abs() < 1e-8 {
                    assert!((ours - lib).abs() <= 1e-16 * x.abs().max(1.0), "{f}({x:e})");
                    0
                } else {
                    ulps(ours, lib)
                };
                assert!(d <= 1, "{f}({x:e}) = {ours:e}, platform {lib:e}: {d} ulp");
                worst = worst.max(d);
                differ += (d != 0) as usize;
            }
        }
        // Both are within ~0.05 ulp of correct rounding: they differ only near half-ulp points.
        assert!(
            (differ as f64) < 0.02 * (2 * args.len()) as f64,
            "{differ} of {} values differ (worst {worst} ulp)",
            2 * args.len()
        );
    }

    /// Correctly rounded values from mpmath at 200 bits (an independent reference), each at an
    /// argument where this machine's glibc 2.35 is off by one ulp.
    #[test]
    fn sine_and_cosine_correctly_rounded_reference_values() {
        let sines: [(f64, f64); 8] = [
            (-0.4477607315242081, -0.43294810245746046),
            (-0.2356162829181829, -0.23344228523330787),
            (4.824829552186578, -0.9936852162032191),
            (60607.42322937152, -0.1812365540917573),
            (-4.4811249717293204, 0.9733774516971302),
            (-3.244296551066218, 0.10252343767618444),
            (-6.085126337912522, 0.19676661838849255),
            (-6.4591529229159805, -0.17506089283300244),
        ];
        let cosines: [(f64, f64); 8] = [
            (5.48911277278002, 0.7009465486932892),
            (3179.5229153312134, 0.9734036003636578),
            (1.3779490458901378, 0.1916541675658002),
            (-69.56460002906555, 0.9006376829385171),
            (30.1603554588322, 0.310030629992985),
            (-49885.4011370989, -0.998679786179583),
            (-2.816304249668037, -0.9475585970987123),
            (4.9259906908460644, 0.21198112430458074),
        ];
        for (x, want) in sines {
            assert_eq!(sin(x).to_bits(), want.to_bits(), "sin({x:e})");
        }
        for (x, want) in cosines {
            assert_eq!(cos(x).to_bits(), want.to_bits(), "cos({x:e})");
        }
    }

    #[test]
    fn sine_and_cosine_special_values() {
        assert_eq!(sin(0.0).to_bits(), 0f64.to_bits());
        assert_eq!(sin(-0.0).to_bits(), (-0f64).to_bits());
        assert_eq!(cos(-0.0), 1.0);
        assert_eq!(sin_cos(FRAC_PI_2), (1.0, FRAC_PI_2.cos()));
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan() && sin(x).is_nan() && cos(x).is_nan());
        }
        // Past the reduction's range: the platform's values.
        for x in [1e6, -3.7e9, 1e300] {
            assert_eq!(sin_cos(x), x.sin_cos());
        }
    }

    #[test]
    fn atan2_within_one_ulp_of_the_platform_in_every_quadrant() {
        let mut rng = crate::math::TestRng::new(0x5851_F42D_4C95_7F2D);
        let (mut n, mut differ) = (0usize, 0usize);
        let mut check = |y: f64, x: f64| {
            let (ours, lib) = (atan2(y, x), y.atan2(x));
            let d = ulps(ours, lib);
            assert!(d <= 1, "atan2({y:e}, {x:e}) = {ours:e}, platform {lib:e}");
            n += 1;
            differ += (d != 0) as usize;
        };
        for _ in 0..200_000 {
            let (y, x) = (rng.uniform() * 2.0 - 1.0, rng.uniform() * 2.0 - 1.0);
            check(y, x);
            let e = |r: &mut crate::math::TestRng| 2f64.powf(r.uniform() * 200.0 - 100.0);
            let (y, x) = (e(&mut rng), e(&mut rng));
            for (sy, sx) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                check(sy * y, sx * x);
            }
        }
        // The reduction's half-points: ratios k/8 ± 1/16 and their neighbours.
        for k in 0..=17 {
            let mut y = k as f64 / 16.0;
            for _ in 0..3 {
                check(y, 1.0);
                check(1.0, y);
                check(-y, -1.0);
                y = y.next_up();
            }
        }
        assert!((differ as f64) < 1e-3 * n as f64, "{differ} of {n} differ");
    }

    /// mpmath at 200 bits, at pairs where glibc 2.35 is off by one ulp.
    #[test]
    fn atan2_correctly_rounded_reference_values() {
        let table: [(f64, f64, f64); 12] = [
            (-0.6864756272181993, 0.5825637967602757, -0.86709816854253),
            (-0.5555315063920121, 0.8908313486107831, -0.5575992769466201),
            (
                -2.3259450288155455e-05,
                9.100100945150645e-05,
                -0.2502380614012079,
            ),
            (0.09699274856860907, 0.2149053147311799, 0.4239575987666047),
            (
                3.224765340559345e-11,
                6.606345670635622e-11,
                0.45410779786189315,
            ),
            (0.2015247009097203, 0.9109445962493892, 0.21771947965820945),
            (
                -0.03837188211167253,
                0.44431354849870197,
                -0.08614841695426342,
            ),
            (0.8399340323046609, -0.8778605775333954, 2.3782695300038053),
            (
                -0.16125603904262076,
                0.8792291311353466,
                -0.18139023234531307,
            ),
            (
                -0.05896694009075287,
                0.8079225568053263,
                -0.07285669715494607,
            ),
            (
                1.7423059666154376e-12,
                9.039653886340616e-11,
                0.019271647872628844,
            ),
            (0.642118388326256, 0.3294533054562385, 1.0967454705296016),
        ];
        for (y, x, want) in table {
            assert_eq!(atan2(y, x).to_bits(), want.to_bits(), "atan2({y:e}, {x:e})");
        }
    }

    #[test]
    fn atan2_exact_values_and_special_cases() {
        assert_eq!(atan2(1.0, 1.0), FRAC_PI_4);
        assert_eq!(atan2(1.0, -1.0), 3.0 * FRAC_PI_4);
        assert_eq!(atan2(-1.0, -1.0), -3.0 * FRAC_PI_4);
        assert_eq!(atan2(2.0, 0.0), FRAC_PI_2);
        for (y, x) in [
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (0.0, 0.0),
            (-0.0, -0.0),
            (1.0, f64::INFINITY),
            (f64::INFINITY, -1.0),
            (f64::INFINITY, f64::NEG_INFINITY),
            (f64::NAN, 1.0),
            (1e-300, 1.0),
            (1.0, 1e305),
            (5e-324, -2.0),
        ] {
            let (ours, lib) = (atan2(y, x), y.atan2(x));
            assert!(
                ours.to_bits() == lib.to_bits() || (ours.is_nan() && lib.is_nan()),
                "atan2({y:e}, {x:e})"
            );
        }
        assert_eq!(atan2(1e-200, -1.0), PI);
    }
}
