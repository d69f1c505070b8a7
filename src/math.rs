//! Linear-algebra aliases and the project's rotation conventions, stated once.
//!
//! * Matrices named `t_a_to_b` are *frame transformations*: `v_b = t_a_to_b * v_a`.
//! * Elementary frame rotations (`rot_x`, `rot_y`, `rot_z`) follow the same passive sense:
//!   `rot_y(θ) = [[cos θ, 0, −sin θ], [0, 1, 0], [sin θ, 0, cos θ]]`.
//! * [`Quat`] is a Hamilton unit quaternion, scalar first, `q = (s, v)`, whose transformation
//!   matrix is `T(q) = (s² − |v|²) I + 2 v vᵀ − 2 s [v×]`. For the attitude quaternion
//!   `q_eiToBody`, `v_body = T(q) v_J2000`. Its kinematics with the body rate ω (body axes,
//!   wrt J2000) are `q̇ = ½ q ⊗ (0, ω)`. The reference (JEOD) logs the conjugate quaternion.

use nalgebra::{Matrix3, Vector3};

mod atan;
pub use atan::{atan, atan_n, atan_slice};

pub type Vec3 = Vector3<f64>;
pub type Mat3 = Matrix3<f64>;

/// `x.floor()`, bit for bit, without the library call the x86-64 base instruction set needs
/// for it (no rounding instruction before SSE4.1): integer truncation, corrected below zero.
/// Values beyond 2^52 in magnitude (already integers), infinities and NaN take `floor`.
#[inline]
pub fn floor_f64(x: f64) -> f64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        let t = x as i64 as f64;
        if t > x {
            t - 1.0
        } else if t == 0.0 {
            // ±0 and (−1, 0) handled above; keep the sign of a zero input as floor does.
            t.copysign(x)
        } else {
            t
        }
    } else {
        x.floor()
    }
}

/// `x.rem_euclid(m)` for `m > 0`, bit for bit, without the `fmod` call when `−m < x < 256m`
/// (wrapped angles; the MET's solar longitude and sidereal angle: a few hundred radians, tens
/// of thousands of degrees).
///
/// * In `(−m, 2m)` the remainder is `x + m`, `x` or `x − m`, the last one exact (Sterbenz),
///   the first rounded exactly as `rem_euclid` rounds it.
/// * In `[2m, 256m)`: `fmod` is exact, and so is this. `m = m_hi + m_lo`, `m_hi` with the low
///   8 mantissa bits cleared. With `n < 256`, `n·m_hi` (≤ 53 bits) and `n·m_lo` (≤ 16 bits)
///   are exact; `x − n·m_hi` is a multiple of ulp(x) below 2m in magnitude, so exact (x ≥ 2m
///   makes ulp(x) ≥ 2 ulp(m)); the last subtraction's exact value `x − n·m` is the remainder
///   `fmod` returns, representable, so rounding leaves it. The quotient `n = ⌊x/m⌋` from the
///   rounded division can be one too large, never too small: then the result is negative and
///   `n − 1` is used.
/// * Elsewhere (and for NaN) it takes `rem_euclid`.
#[inline]
pub fn rem_euclid_exact(x: f64, m: f64) -> f64 {
    if (0.0..m).contains(&x) {
        x
    } else if (m..2.0 * m).contains(&x) {
        x - m
    } else if x > -m && x < 0.0 {
        x + m
    } else if x >= 2.0 * m && x < 256.0 * m {
        let m_hi = f64::from_bits(m.to_bits() & !0xFF);
        let m_lo = m - m_hi;
        let reduce = |n: f64| (x - n * m_hi) - n * m_lo;
        let n = floor_f64(x / m);
        let r = reduce(n);
        if r < 0.0 {
            reduce(n - 1.0)
        } else {
            r
        }
    } else {
        x.rem_euclid(m)
    }
}

/// An angle wrapped to (−π, π].
#[inline]
pub fn wrap_pi(a: f64) -> f64 {
    let w =
        rem_euclid_exact(a + std::f64::consts::PI, std::f64::consts::TAU) - std::f64::consts::PI;
    // rem_euclid ≥ 0, so only −π itself needs moving (−π + 2π is π exactly).
    if w <= -std::f64::consts::PI {
        w + std::f64::consts::TAU
    } else {
        w
    }
}

/// Cross-product matrix: `skew(a) * b == a × b`.
pub fn skew(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Elementary frame rotation about X by `a` (passive).
pub fn rot_x(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Elementary frame rotation about Y by `a` (passive).
pub fn rot_y(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// Elementary frame rotation about Z by `a` (passive).
pub fn rot_z(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Hamilton quaternion, scalar first. See the module documentation for the convention.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quat {
    pub s: f64,
    pub v: Vec3,
}

impl Quat {
    pub const IDENTITY: Quat = Quat {
        s: 1.0,
        v: Vec3::new(0.0, 0.0, 0.0),
    };

    pub fn new(s: f64, x: f64, y: f64, z: f64) -> Self {
        Self {
            s,
            v: Vec3::new(x, y, z),
        }
    }

    pub fn norm(&self) -> f64 {
        (self.s * self.s + self.v.norm_squared()).sqrt()
    }

    pub fn normalized(&self) -> Self {
        let n = self.norm();
        Self {
            s: self.s / n,
            v: self.v / n,
        }
    }

    pub fn conjugate(&self) -> Self {
        Self {
            s: self.s,
            v: -self.v,
        }
    }

    /// Hamilton product `self ⊗ o`.
    pub fn mul(&self, o: &Quat) -> Quat {
        Quat {
            s: self.s * o.s - self.v.dot(&o.v),
            v: self.s * o.v + o.s * self.v + self.v.cross(&o.v),
        }
    }

    /// Transformation matrix `T(q) = (s² − |v|²) I + 2 v vᵀ − 2 s [v×]`, element by element:
    /// the sum of the three matrices rounds each element exactly so (their zero entries add
    /// nothing), without the 27 multiplications and 18 additions of the zeros.
    #[inline]
    pub fn to_transform(&self) -> Mat3 {
        let v = &self.v;
        let c = self.s * self.s - v.norm_squared();
        let w = 2.0 * v;
        let s2 = 2.0 * self.s;
        // (2 v_i) v_j − 2 s [v×]_ij, with [v×] as `skew` has it.
        let (k01, k02, k12) = (s2 * -v.z, s2 * v.y, s2 * -v.x);
        let (k10, k20, k21) = (s2 * v.z, s2 * -v.y, s2 * v.x);
        Mat3::new(
            c + w.x * v.x,
            w.x * v.y - k01,
            w.x * v.z - k02,
            w.y * v.x - k10,
            c + w.y * v.y,
            w.y * v.z - k12,
            w.z * v.x - k20,
            w.z * v.y - k21,
            c + w.z * v.z,
        )
    }

    /// The unit quaternion whose [`Quat::to_transform`] is the orthonormal matrix `t`, with a
    /// non-negative scalar part (Shepperd's method: pivot on the largest diagonal term, which
    /// keeps full precision for every attitude).
    pub fn from_transform(t: &Mat3) -> Quat {
        // T = Rᵀ where R is the active rotation of q; build q from R.
        let r = t.transpose();
        let tr = r.trace();
        let (s, x, y, z);
        if tr >= r[(0, 0)] && tr >= r[(1, 1)] && tr >= r[(2, 2)] {
            let w4 = 2.0 * (1.0 + tr).sqrt();
            s = w4 / 4.0;
            x = (r[(2, 1)] - r[(1, 2)]) / w4;
            y = (r[(0, 2)] - r[(2, 0)]) / w4;
            z = (r[(1, 0)] - r[(0, 1)]) / w4;
        } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
            let x4 = 2.0 * (1.0 + r[(0, 0)] - r[(1, 1)] - r[(2, 2)]).sqrt();
            x = x4 / 4.0;
            s = (r[(2, 1)] - r[(1, 2)]) / x4;
            y = (r[(0, 1)] + r[(1, 0)]) / x4;
            z = (r[(0, 2)] + r[(2, 0)]) / x4;
        } else if r[(1, 1)] >= r[(2, 2)] {
            let y4 = 2.0 * (1.0 - r[(0, 0)] + r[(1, 1)] - r[(2, 2)]).sqrt();
            y = y4 / 4.0;
            s = (r[(0, 2)] - r[(2, 0)]) / y4;
            x = (r[(0, 1)] + r[(1, 0)]) / y4;
            z = (r[(1, 2)] + r[(2, 1)]) / y4;
        } else {
            let z4 = 2.0 * (1.0 - r[(0, 0)] - r[(1, 1)] + r[(2, 2)]).sqrt();
            z = z4 / 4.0;
            s = (r[(1, 0)] - r[(0, 1)]) / z4;
            x = (r[(0, 2)] + r[(2, 0)]) / z4;
            y = (r[(1, 2)] + r[(2, 1)]) / z4;
        }
        let q = Quat::new(s, x, y, z).normalized();
        if q.s < 0.0 {
            Quat { s: -q.s, v: -q.v }
        } else {
            q
        }
    }

    /// Quaternion rate `q̇ = ½ q ⊗ (0, ω)` for body rate ω in body axes.
    pub fn derivative(&self, omega_body: &Vec3) -> Quat {
        let w = Quat {
            s: 0.0,
            v: *omega_body,
        };
        let d = self.mul(&w);
        Quat {
            s: 0.5 * d.s,
            v: 0.5 * d.v,
        }
    }
}

/// Angle (rad) of the rotation `a · bᵀ` between two frame transformations: 0 when equal.
/// Uses the antisymmetric part for small angles (acos loses half the digits near 1).
pub fn rotation_angle_between(a: &Mat3, b: &Mat3) -> f64 {
    let d = a * b.transpose();
    let sin_vec = Vec3::new(
        d[(1, 2)] - d[(2, 1)],
        d[(2, 0)] - d[(0, 2)],
        d[(0, 1)] - d[(1, 0)],
    ) * 0.5;
    let cos = (d.trace() - 1.0) * 0.5;
    sin_vec.norm().atan2(cos)
}

/// Largest absolute element-wise difference between two matrices.
pub fn max_abs_diff(a: &Mat3, b: &Mat3) -> f64 {
    (a - b).abs().max()
}

/// Two IEEE divisions as one instruction where the target has one (x86-64: SSE2's `divpd`,
/// always present). Every lane is correctly rounded, so the result has the bits of the two
/// scalar divisions; only the latency changes (one division's instead of two in a row).
#[inline(always)]
pub fn div2(n: [f64; 2], d: [f64; 2]) -> [f64; 2] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::_mm_div_pd;
        // SAFETY: SSE2 is part of the x86-64 baseline.
        sse2_pair::unpack(unsafe { _mm_div_pd(sse2_pair::pack(n), sse2_pair::pack(d)) })
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        [n[0] / d[0], n[1] / d[1]]
    }
}

/// Two IEEE square roots as one instruction where the target has one (see [`div2`]).
#[inline(always)]
pub fn sqrt2(x: [f64; 2]) -> [f64; 2] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::_mm_sqrt_pd;
        // SAFETY: as in `div2`.
        sse2_pair::unpack(unsafe { _mm_sqrt_pd(sse2_pair::pack(x)) })
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        [x[0].sqrt(), x[1].sqrt()]
    }
}

/// [`div2`]'s and [`sqrt2`]'s pairs built and taken apart in registers (an array through
/// memory stalls the load on two stores). SSE2 is part of the x86-64 baseline, so the
/// intrinsics are safe to call here.
#[cfg(target_arch = "x86_64")]
mod sse2_pair {
    use std::arch::x86_64::{__m128d, _mm_cvtsd_f64, _mm_set_pd, _mm_unpackhi_pd};

    #[inline(always)]
    pub fn pack(x: [f64; 2]) -> __m128d {
        // SAFETY: SSE2 (baseline).
        unsafe { _mm_set_pd(x[1], x[0]) }
    }

    #[inline(always)]
    pub fn unpack(v: __m128d) -> [f64; 2] {
        // SAFETY: SSE2 (baseline).
        unsafe { [_mm_cvtsd_f64(v), _mm_cvtsd_f64(_mm_unpackhi_pd(v, v))] }
    }
}

/// Σ c_k T_k(x) by Clenshaw's recurrence, the degree-0 coefficient added last: for a large
/// c_0 (the lunar ψ ≈ 5 000 rad) the small terms are summed first, at full precision. The one
/// Chebyshev evaluator of the crate: the SPK reader (`environment::spice::spk`), the libration
/// angles (`frames::moon_orientation`) and the compact ephemeris (`environment::ephemeris`).
#[inline]
pub fn clenshaw(c: &[f64], x: f64) -> f64 {
    let two_x = 2.0 * x;
    let (mut b1, mut b2) = (0.0, 0.0);
    for &ck in c[1..].iter().rev() {
        let b0 = ck + two_x * b1 - b2;
        (b1, b2) = (b0, b1);
    }
    (x * b1 - b2) + c[0]
}

/// The Chebyshev series of degree N − 1 through `f` at the N Chebyshev points of the first kind
/// of [−1, 1] (θ_j = π (j + ½) / N, x_j = cos θ_j), for each of the M values `f` returns:
/// c_k = (2 / N) Σ_j f(x_j) cos(k θ_j), c_0 halved, each sum compensated so the coefficients
/// carry the samples' precision. For [`clenshaw`] (per value) or, regrouped, [`clenshaw_lanes`].
pub fn chebyshev_interpolate<const N: usize, const M: usize>(
    mut f: impl FnMut(f64) -> [f64; M],
) -> [[f64; N]; M] {
    let theta: [f64; N] =
        std::array::from_fn(|j| std::f64::consts::PI * (j as f64 + 0.5) / N as f64);
    let samples = theta.map(|t| f(t.cos()));
    std::array::from_fn(|value| {
        std::array::from_fn(|k| {
            let (mut s, mut comp) = (0.0f64, 0.0f64);
            for (fj, tj) in samples.iter().zip(&theta) {
                let term = fj[value] * (k as f64 * tj).cos();
                let t = s + term;
                comp += if s.abs() >= term.abs() {
                    (s - t) + term
                } else {
                    (term - t) + s
                };
                s = t;
            }
            let scale = if k == 0 { 1.0 } else { 2.0 };
            (s + comp) * (scale / N as f64)
        })
    })
}

/// [`clenshaw`] of three series at once (the same operations per series, so the same
/// result; interleaved, the three recurrences run in parallel in the CPU).
#[inline]
pub fn clenshaw3(c: [&[f64]; 3], x: f64) -> [f64; 3] {
    let two_x = 2.0 * x;
    let (mut b1, mut b2) = ([0.0; 3], [0.0; 3]);
    // Zipped iterators: no index bounds checks in the loop.
    let it = c[0][1..].iter().zip(&c[1][1..]).zip(&c[2][1..]).rev();
    for ((&kx, &ky), &kz) in it {
        let b0 = [
            kx + two_x * b1[0] - b2[0],
            ky + two_x * b1[1] - b2[1],
            kz + two_x * b1[2] - b2[2],
        ];
        (b1, b2) = (b0, b1);
    }
    [
        (x * b1[0] - b2[0]) + c[0][0],
        (x * b1[1] - b2[1]) + c[1][0],
        (x * b1[2] - b2[2]) + c[2][0],
    ]
}

/// The x86-64 vector extensions the run-time-dispatched kernels are compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Simd {
    Avx,
    Avx2,
    /// AVX2 with the fused multiply-add (the arctangent's lanes).
    Avx2Fma,
}

/// Whether this CPU runs `level` (always false off x86-64; std caches the detection).
pub fn cpu_has(level: Simd) -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        match level {
            Simd::Avx => std::arch::is_x86_feature_detected!("avx"),
            Simd::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            Simd::Avx2Fma => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = level;
        false
    }
}

/// [`clenshaw3`] of `V` vectors of four series each, each vector with its own argument
/// `x[v]`, from a lane layout: `c[v][k]` holds degree k's coefficients of the vector's four
/// series (the ephemeris: `[x, y, z, 0]` of a body, V = 3). Every lane is [`clenshaw`]'s
/// operations in its order, so each lane is that series' result bit for bit; four lanes to a
/// vector, the recurrences run as V vector chains.
///
/// The series must have the same length; a shorter one may be padded with zero high-degree
/// coefficients without changing a bit: through the padding b₁ = b₂ = +0, the state
/// [`clenshaw`] starts from (0 + 2x·0 − 0 = +0 for either sign of 2x·0).
#[inline(always)]
pub fn clenshaw_lanes<const V: usize>(c: [&[[f64; 4]]; V], x: [f64; V]) -> [[f64; 4]; V] {
    let n = c[0].len();
    // One length, known to the compiler: the indexing below needs no checks.
    let c = c.map(|s| &s[..n]);
    let two_x = x.map(|x| 2.0 * x);
    let (mut b1, mut b2) = ([[0.0; 4]; V], [[0.0; 4]; V]);
    for k in (1..n).rev() {
        let b0: [[f64; 4]; V] = std::array::from_fn(|v| {
            std::array::from_fn(|l| c[v][k][l] + two_x[v] * b1[v][l] - b2[v][l])
        });
        (b1, b2) = (b0, b1);
    }
    std::array::from_fn(|v| std::array::from_fn(|l| (x[v] * b1[v][l] - b2[v][l]) + c[v][0][l]))
}

/// [`clenshaw_lanes`] by the fastest copy this CPU runs: [`clenshaw_lanes_avx`] where AVX is
/// present (std caches the detection), else the portable one; the same values either way.
#[inline(always)]
pub fn clenshaw_lanes_best<const V: usize>(c: [&[[f64; 4]]; V], x: [f64; V]) -> [[f64; 4]; V] {
    #[cfg(target_arch = "x86_64")]
    if cpu_has(Simd::Avx) {
        // SAFETY: AVX is present (checked above).
        return unsafe { clenshaw_lanes_avx(c, x) };
    }
    clenshaw_lanes(c, x)
}

/// [`clenshaw_lanes`] with each vector's four lanes in one AVX register (the compiler's own
/// vectorisation of the arrays drops an unused fourth lane and shuffles the others across
/// registers at every degree). The same IEEE operations per lane, separate multiply and add.
///
/// # Safety
/// The CPU must support AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
pub unsafe fn clenshaw_lanes_avx<const V: usize>(
    c: [&[[f64; 4]]; V],
    x: [f64; V],
) -> [[f64; 4]; V] {
    use std::arch::x86_64::*;
    /// One degree: `k + 2x b₁ − b₂`.
    #[inline(always)]
    fn step(k: &[f64; 4], two_x: __m256d, b1: __m256d, b2: __m256d) -> __m256d {
        // SAFETY: `k` is four consecutive f64, read unaligned; the caller has AVX.
        unsafe {
            _mm256_sub_pd(
                _mm256_add_pd(_mm256_loadu_pd(k.as_ptr()), _mm256_mul_pd(two_x, b1)),
                b2,
            )
        }
    }
    let n = c[0].len();
    // Plain loops rather than array maps here: those are not inlined into this function.
    let (mut xv, mut two_x) = ([_mm256_setzero_pd(); V], [_mm256_setzero_pd(); V]);
    for v in 0..V {
        assert_eq!(c[v].len(), n, "series of one length");
        xv[v] = _mm256_set1_pd(x[v]);
        two_x[v] = _mm256_set1_pd(2.0 * x[v]);
    }
    let (mut b1, mut b2) = ([_mm256_setzero_pd(); V], [_mm256_setzero_pd(); V]);
    // Two degrees a pass, b1 and b2 trading roles instead of being copied.
    let mut k = n - 1;
    while k >= 2 {
        for v in 0..V {
            b2[v] = step(&c[v][k], two_x[v], b1[v], b2[v]);
            b1[v] = step(&c[v][k - 1], two_x[v], b2[v], b1[v]);
        }
        k -= 2;
    }
    if k == 1 {
        for v in 0..V {
            let b0 = step(&c[v][1], two_x[v], b1[v], b2[v]);
            (b1[v], b2[v]) = (b0, b1[v]);
        }
    }
    let mut out = [[0.0; 4]; V];
    for v in 0..V {
        let s = _mm256_add_pd(
            _mm256_sub_pd(_mm256_mul_pd(xv[v], b1[v]), b2[v]),
            _mm256_loadu_pd(c[v][0].as_ptr()),
        );
        // SAFETY: `out[v]` is four f64.
        unsafe { _mm256_storeu_pd(out[v].as_mut_ptr(), s) };
    }
    out
}

/// d/dx Σ c_k T_k(x) = Σ_{k≥1} k c_k U_{k−1}(x), by Clenshaw's recurrence for the U series.
#[inline]
pub fn clenshaw_derivative(c: &[f64], x: f64) -> f64 {
    let two_x = 2.0 * x;
    let (mut b1, mut b2) = (0.0, 0.0);
    for k in (1..c.len()).rev() {
        let b0 = k as f64 * c[k] + two_x * b1 - b2;
        (b1, b2) = (b0, b1);
    }
    b1
}

/// The tests' deterministic sweep of arguments: xorshift64, uniform numbers in [0, 1) with 53
/// random bits. One generator for every test that sweeps.
#[cfg(test)]
pub(crate) struct TestRng(u64);

#[cfg(test)]
impl TestRng {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The state after one step.
    pub(crate) fn next_u64(&mut self) -> u64 {
        let mut s = self.0;
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        self.0 = s;
        s
    }

    pub(crate) fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paired division and square root are the scalar operations lane by lane, bit for
    /// bit: signed zeros, subnormals, infinities, NaN, negative square roots, huge quotients.
    #[test]
    fn paired_division_and_root_are_scalar_bits() {
        let mut xs = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 3.0,
            -5e-324,
            f64::MAX,
            -f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            6.8e6,
            3.986004415e14,
        ];
        let mut z: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..2000 {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            xs.push(f64::from_bits(z));
        }
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        for w in xs.windows(4) {
            let q = div2([w[0], w[1]], [w[2], w[3]]);
            assert!(same(q[0], w[0] / w[2]) && same(q[1], w[1] / w[3]), "{w:?}");
            let r = sqrt2([w[0], w[3]]);
            assert!(same(r[0], w[0].sqrt()) && same(r[1], w[3].sqrt()), "{w:?}");
        }
    }

    /// The element-by-element transform is the matrix sum of its definition, bit for bit
    /// (zero parts, negative s² − |v|² and the identity included).
    #[test]
    fn transform_elements_are_the_matrix_sum() {
        let sum = |q: &Quat| {
            let v = &q.v;
            Mat3::identity() * (q.s * q.s - v.norm_squared()) + 2.0 * v * v.transpose()
                - 2.0 * q.s * skew(v)
        };
        let mut rng = TestRng::new(0x51de_7a11);
        let mut quats = vec![
            Quat::IDENTITY,
            Quat::new(0.0, 1.0, 0.0, 0.0),
            Quat::new(-0.5, 0.5, -0.5, 0.5),
            Quat::new(0.0, 0.0, -0.0, 1.0),
        ];
        for _ in 0..20_000 {
            let c: [f64; 4] = std::array::from_fn(|_| 2.0 * rng.uniform() - 1.0);
            let n = c.iter().map(|x| x * x).sum::<f64>().sqrt();
            quats.push(Quat::new(c[0] / n, c[1] / n, c[2] / n, c[3] / n));
        }
        for q in &quats {
            let (a, b) = (q.to_transform(), sum(q));
            assert!(
                a.iter()
                    .zip(b.iter())
                    .all(|(x, y)| x.to_bits() == y.to_bits()),
                "{q:?}"
            );
        }
    }

    #[test]
    fn fast_floor_and_remainder_are_bit_identical_to_std() {
        let tau = std::f64::consts::TAU;
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            0.999_999_999_999_999_9,
            -1e-300,
            1e-300,
            4_503_599_627_370_495.5,
            -4_503_599_627_370_495.5,
            4_503_599_627_370_496.0,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            tau,
            -tau,
            2.0 * tau,
            -2.0 * tau,
            tau - 1e-15,
            2.0 * tau - 1e-15,
            -tau + 1e-15,
            4.0 * std::f64::consts::PI,
        ];
        // A deterministic spread over many binades and both signs (xorshift).
        let mut rng = TestRng::new(0x9E37_79B9_7F4A_7C15);
        for _ in 0..200_000 {
            let u = rng.next_u64();
            let mag = (u >> 11) as f64 / (1u64 << 53) as f64 * 40.0 - 20.0;
            let sign = if u & 1 == 0 { 1.0 } else { -1.0 };
            xs.push(sign * 2f64.powf(mag));
        }
        for &x in &xs {
            assert_eq!(floor_f64(x).to_bits(), x.floor().to_bits(), "floor {x:e}");
            for m in [tau, 360.0, 1.0] {
                assert_eq!(
                    rem_euclid_exact(x, m).to_bits(),
                    x.rem_euclid(m).to_bits(),
                    "rem_euclid {x:e} mod {m}"
                );
            }
        }
        assert!(floor_f64(f64::NAN).is_nan() && rem_euclid_exact(f64::NAN, tau).is_nan());
    }

    #[test]
    fn exact_reduction_is_rem_euclid_bit_for_bit() {
        let tau = std::f64::consts::TAU;
        // Edges of the fast range, multiples of m and their neighbours, then a spread over it
        // and beyond (xorshift), for the moduli MET uses and an awkward one.
        for m in [tau, 360.0, 1.0, 0.1, 1e-3 * std::f64::consts::E] {
            let mut xs = vec![0.0, m, 2.0 * m, 256.0 * m, -3.0 * m, 1e300, f64::INFINITY];
            for k in 2..256 {
                let x = k as f64 * m;
                xs.extend([
                    x,
                    f64::from_bits(x.to_bits() - 1),
                    f64::from_bits(x.to_bits() + 1),
                ]);
            }
            let mut rng = TestRng::new(0x2545_F491_4F6C_DD1D);
            for _ in 0..100_000 {
                xs.push(m * 300.0 * rng.uniform());
            }
            for &x in &xs {
                assert_eq!(
                    rem_euclid_exact(x, m).to_bits(),
                    x.rem_euclid(m).to_bits(),
                    "rem_euclid {x:e} mod {m}"
                );
            }
            assert!(rem_euclid_exact(f64::NAN, m).is_nan());
        }
    }

    #[test]
    fn lane_kernels_are_clenshaw3_bit_for_bit() {
        // Three vectors with different lengths (the shorter padded with zero high degrees),
        // arguments over [−1, 1] including its ends and ±0.
        let mut rng = TestRng::new(0x0123_4567_89AB_CDEF);
        let mut rnd = || rng.uniform() * 2.0 - 1.0;
        for trial in 0..2_000 {
            let lens = [2 + trial % 12, 2 + (trial / 3) % 14, 13];
            let n = *lens.iter().max().unwrap();
            let series: Vec<[Vec<f64>; 3]> = lens
                .iter()
                .map(|&len| {
                    std::array::from_fn(|_| {
                        (0..len).map(|k| rnd() * 1e8 / (1 + k * k) as f64).collect()
                    })
                })
                .collect();
            let lanes: Vec<Vec<[f64; 4]>> = series
                .iter()
                .map(|s| {
                    (0..n)
                        .map(|k| {
                            std::array::from_fn(|l| {
                                if l < 3 && k < s[l].len() {
                                    s[l][k]
                                } else {
                                    0.0
                                }
                            })
                        })
                        .collect()
                })
                .collect();
            let x = match trial {
                0 => [1.0, -1.0, 0.0],
                1 => [-0.0, 1.0, -1.0],
                _ => [rnd(), rnd(), rnd()],
            };
            let c = [&lanes[0][..], &lanes[1][..], &lanes[2][..]];
            let mut kernels = vec![clenshaw_lanes(c, x)];
            #[cfg(target_arch = "x86_64")]
            if cpu_has(Simd::Avx) {
                // SAFETY: AVX is present.
                kernels.push(unsafe { clenshaw_lanes_avx(c, x) });
            }
            for got in kernels {
                for v in 0..3 {
                    let s = &series[v];
                    let want = clenshaw3([&s[0], &s[1], &s[2]], x[v]);
                    for l in 0..3 {
                        assert_eq!(
                            got[v][l].to_bits(),
                            want[l].to_bits(),
                            "trial {trial} v {v} l {l}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn elementary_rotations_are_passive() {
        // Rotating the frame by +90° about Z makes the old X axis appear along −Y.
        let v = rot_z(std::f64::consts::FRAC_PI_2) * Vec3::x();
        assert!((v - Vec3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
        let m = rot_y(0.3);
        assert_eq!(m[(0, 2)], -(0.3f64).sin());
    }

    #[test]
    fn quaternion_matrix_round_trip_and_kinematics() {
        let q = Quat::new(0.3, -0.5, 0.6, 0.2).normalized();
        let t = q.to_transform();
        assert!((t * t.transpose() - Mat3::identity()).abs().max() < 1e-15);
        let q2 = Quat::from_transform(&t);
        assert!((q2.s - q.s).abs() < 1e-15 && (q2.v - q.v).norm() < 1e-15);
        // A rotation about body Z by a small angle changes T by −[δθ×]·T.
        let w = Vec3::new(0.0, 0.0, 1e-6);
        let qd = q.derivative(&w);
        let q_next = Quat {
            s: q.s + qd.s,
            v: q.v + qd.v,
        };
        let t_next = q_next.to_transform();
        let expected = (Mat3::identity() - skew(&w)) * t;
        assert!((t_next - expected).abs().max() < 1e-11);
    }

    #[test]
    fn rotation_angle_small() {
        let a = rot_x(0.2) * rot_z(1.0);
        let b = rot_x(1e-9) * a;
        assert!((rotation_angle_between(&a, &b) - 1e-9).abs() < 1e-15);
    }
}
