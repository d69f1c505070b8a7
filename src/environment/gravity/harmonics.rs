//! Evaluation of a fully normalised spherical-harmonic field: potential, acceleration and
//! gravity-gradient tensor at an Earth-fixed position, with Pines' non-singular formulation.
//!
//! # Formulation
//!
//! With `r = |r|`, the direction cosines `ŝ = (s, t, u) = r / r`, `ρ = R / r` and
//! `r_m + i·i_m = (s + i t)^m`, the potential is a polynomial in `(s, t, u)`:
//!
//! ```text
//! U = (μ / r) Σ_n ρ^n F_n(ŝ),   F_n = Σ_m Ā_nm(u) · (C̄_nm r_m + S̄_nm i_m)
//! ```
//!
//! where `Ā_nm(u) = N_nm dᵐP_n/duᵐ` are the fully normalised *derived* Legendre functions
//! (`P̄_nm(sin φ) = cosᵐφ · Ā_nm(sin φ)`, `N_nm = √((2 − δ_m0)(2n + 1)(n − m)!/(n + m)!)`).
//! No term contains `1/cos φ`, so the evaluation is regular at the poles. `Ā_nm` is built by
//! the standard normalised column recursion in `n`; its `u`-derivatives are
//! `Ā'_nm = α_nm Ā_{n,m+1}` with `α_n0 = √(n(n+1)/2)`, `α_nm = √((n − m)(n + m + 1))`.
//!
//! Differentiating `U_n = g_n(r) F_n(ŝ)` by the chain rule, with `∂ŝ/∂r = P / r`,
//! `P = I − ŝŝᵀ`, `G_n = ∇F_n` and `H_n = ∇²F_n` (gradients in `(s, t, u)`, which are
//! simple sums of the same `Ā`, `r_m`, `i_m`) gives
//!
//! ```text
//! a_n = (μ / r²) ρⁿ [ −(n+1) F_n ŝ + P G_n ]
//! ∂a_n/∂r = (μ / r³) ρⁿ [ (n+1)(n+2) F_n ŝŝᵀ − ((n+1) F_n + ŝ·G_n) P
//!                        − (n+2) (ŝ (P G_n)ᵀ + (P G_n) ŝᵀ) + P H_n P ]
//! ```
//!
//! which is symmetric by construction; its trace vanishes because every term is harmonic
//! (checked numerically by the tests, not imposed). The `n = 0` term is the central field
//! `−μ ŝ / r²` with gradient `μ (3ŝŝᵀ − I) / r³`; it is accumulated separately from the
//! degree ≥ 2 sum so that the small non-spherical part keeps its own relative precision.
//! This is the same class of algorithm as Gottlieb's (used by the reference), written
//! independently.
//!
//! # Conventions
//!
//! * Positions are Earth-fixed (the frame of the coefficients), metres; the outputs are in the
//!   same frame. Rotate to inertial with `a_J2000 = Tᵀ a_fixed`.
//! * C̄00 is taken as exactly 1 and degree-1 terms as zero (see [`super::icgem`]); the sum of
//!   harmonics starts at degree 2. The GM used defaults to the file's and can be overridden with
//!   [`SphericalHarmonicGravity::with_gm`] (see the module [`super`] for which GM the reference
//!   used).
//! * The evaluator owns fixed scratch buffers sized at construction: no allocation per call.
//!   `r = 0` is not a valid input (the field is singular there).

use thiserror::Error;

use super::icgem::GravityField;
use crate::math::{Mat3, Vec3};

/// Invalid evaluator request.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum GravityError {
    #[error("degree {requested} exceeds the field's max_degree {available}")]
    DegreeTooHigh { requested: usize, available: usize },
    #[error("order {order} exceeds degree {degree}")]
    OrderAboveDegree { degree: usize, order: usize },
}

/// One evaluation of the field at an Earth-fixed position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GravitySample {
    /// Total potential `U` (positive convention, `a = ∇U`), m²/s².
    pub potential: f64,
    /// Total acceleration, m/s², Earth-fixed.
    pub acceleration: Vec3,
    /// Degree ≥ 2 part of the potential.
    pub potential_nonspherical: f64,
    /// Degree ≥ 2 part of the acceleration.
    pub acceleration_nonspherical: Vec3,
    /// Gravity-gradient tensor `∂a/∂r` (1/s², symmetric), when requested.
    pub gradient: Option<Mat3>,
    /// Degree ≥ 2 part of the gradient tensor, when requested.
    pub gradient_nonspherical: Option<Mat3>,
}

/// Coefficient products of one `(n, m)` term (`m ≤ order`, `n ≥ 2`), each as a
/// `(C̄ ×, S̄ ×)` pair: the weights of the degree sums are folded into the coefficients once at
/// construction. Pairs, in order (the first three are all the acceleration needs):
/// `(C̄, S̄)`, `(n + 1)(C̄, S̄)`, `α_nm (C̄, S̄)` (`Ā'_nm = α_nm Ā_{n,m+1}`),
/// `(n + 1)(n + 2)(C̄, S̄)`, `(n + 2) α_nm (C̄, S̄)`, `α_nm α_{n,m+1} (C̄, S̄)`
/// (`Ā''_nm = α_nm α_{n,m+1} Ā_{n,m+2}`).
type Coef = [f64; N_LANES];
/// Lanes of [`Coef`]; the acceleration uses the first [`N_LANES_ACC`].
const N_LANES: usize = 12;
const N_LANES_ACC: usize = 6;

/// A spherical-harmonic gravity evaluator for a chosen degree and order.
///
/// Evaluation order: the scaled derived Legendre functions `ρⁿ Ā_nm` are built column by
/// column (fixed `m`, recursion in `n`) into a column-major table; then, for each order `m`,
/// the degree sums `Σ_n ρⁿ Ā_{n,m+k} × (weighted C̄_nm, S̄_nm)` are accumulated and combined
/// once with `r_m + i·i_m = (s + i t)^m` (and `m − 1`, `m − 2` for the derivatives).
///
/// The potential and acceleration of a square 4×4 or 8×8 field (what the cases' derivatives
/// ask for) have their own kernel, [`Self::rows`]: row by row in `n`, four orders `m` to a
/// register, each row's recursion feeding the degree sums directly (no table), with fused
/// multiply-adds and the per-order terms summed four at a time. Its values differ from the
/// general kernel's by a few ulp of the non-spherical part (a different rounding, tested); it
/// runs the same operations on every machine (AVX2 + FMA registers, or plain arrays with
/// `mul_add`), so a run does not depend on the host.
#[derive(Debug, Clone)]
pub struct SphericalHarmonicGravity {
    name: String,
    gm: f64,
    radius: f64,
    degree: usize,
    order: usize,
    /// Column length of the column-major tables: `degree + 1`.
    nn: usize,
    /// Columns of the recursion table (`mmax + 1`) and orders of the sums (`order + 1`).
    n_cols: usize,
    n_orders: usize,
    /// Column recursion `Ā_nm = a·u·Ā_{n−1,m} − b·Ā_{n−2,m}` (for m < n) as `[a, b]`, at
    /// `m·nn + n` for `m ≤ mmax = min(order + 2, degree)`, the highest order of `Ā` needed
    /// (entries with `n ≤ m` unused).
    rec: Vec<[f64; 2]>,
    /// Coefficient products at `m·nn + n` for `m ≤ order` (zero for `n < max(m, 2)`).
    coef: Vec<Coef>,
    /// Sectoral factors `Ā_nn / Ā_{n−1,n−1}`.
    diag: Vec<f64>,
    /// Scratch: `ρⁿ Ā_nm` at `m·nn + n` for `m ≤ mmax + 2` (zero for `m > n` and for the two
    /// columns beyond `mmax`, which are never written).
    p: Vec<f64>,
    /// Run the copy of the kernel compiled for AVX2 (detected once, at construction).
    avx2: bool,
    /// Run the row kernel's AVX2 + FMA copy (detected once, at construction).
    avx2_fma: bool,
    /// Tables of the row-major kernel ([`RowChunk`] at `c·nn + n` for the orders
    /// `4c ≤ m < 4c + 4`, `c ≤ degree / 4`): square fields of degree 4 or 8 only (empty
    /// otherwise).
    rows: Vec<RowChunk>,
}

/// One row `n` of the row-major kernel's tables for four consecutive orders
/// `m = 4c .. 4c + 3` (lane `l` is order `4c + l`), copied from the column-major `rec` and
/// `coef` so that every value is the same.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(32))]
struct RowChunk {
    /// Recursion factors `a`, `b` of `Ā_nm` (zero for `m ≥ n`).
    a: [f64; 4],
    b: [f64; 4],
    /// `C̄`, `S̄`, `(n + 1) C̄`, `(n + 1) S̄` of order `m`, then `α_nm C̄`, `α_nm S̄` moved one
    /// lane up (lane `l` holds order `4c + l − 1`): they multiply `ρⁿ Ā_{n,m+1}`, which is
    /// then the same lane. Zero for `n < max(m, 2)`.
    k: [[f64; 4]; 6],
}

impl SphericalHarmonicGravity {
    /// Evaluator for `field` truncated to `degree` × `order` (`order ≤ degree ≤ max_degree`),
    /// using the field's GM and radius.
    pub fn new(field: &GravityField, degree: usize, order: usize) -> Result<Self, GravityError> {
        if degree > field.max_degree {
            return Err(GravityError::DegreeTooHigh {
                requested: degree,
                available: field.max_degree,
            });
        }
        if order > degree {
            return Err(GravityError::OrderAboveDegree { degree, order });
        }
        let mmax = (order + 2).min(degree);
        let nn = degree + 1;
        let mut rec = vec![[0.0; 2]; (mmax + 1) * nn];
        let mut coef = vec![[0.0; N_LANES]; (order + 1) * nn];
        let mut diag = vec![0.0; nn];
        for n in 0..=degree {
            let nf = n as f64;
            diag[n] = match n {
                0 => 1.0,
                1 => 3f64.sqrt(),
                _ => ((2.0 * nf + 1.0) / (2.0 * nf)).sqrt(),
            };
            let alpha = |m: usize| -> f64 {
                if m >= n {
                    0.0
                } else if m == 0 {
                    (nf * (nf + 1.0) / 2.0).sqrt()
                } else {
                    let mf = m as f64;
                    ((nf - mf) * (nf + mf + 1.0)).sqrt()
                }
            };
            for m in 0..=mmax.min(n) {
                let mf = m as f64;
                let ab = &mut rec[m * nn + n];
                if m + 1 == n {
                    ab[0] = (2.0 * nf + 1.0).sqrt();
                } else if m + 2 <= n {
                    let (nm, np) = (nf - mf, nf + mf);
                    ab[0] = ((2.0 * nf + 1.0) * (2.0 * nf - 1.0) / (nm * np)).sqrt();
                    ab[1] = ((2.0 * nf + 1.0) * (np - 1.0) * (nm - 1.0)
                        / (nm * np * (2.0 * nf - 3.0)))
                        .sqrt();
                }
                if m <= order && n >= 2 {
                    let cs = [field.c[n][m], field.s[n][m]];
                    let scaled = |k: f64| [k * cs[0], k * cs[1]];
                    let (a1, a2) = (alpha(m), alpha(m) * alpha(m + 1));
                    let pairs = [
                        cs,
                        scaled(nf + 1.0),
                        scaled(a1),
                        scaled((nf + 1.0) * (nf + 2.0)),
                        scaled((nf + 2.0) * a1),
                        scaled(a2),
                    ];
                    coef[m * nn + n] = std::array::from_fn(|j| pairs[j / 2][j % 2]);
                }
            }
        }
        let rows = if degree == order && (degree == 4 || degree == 8) {
            let mut rows = vec![RowChunk::default(); (degree / 4 + 1) * nn];
            for (i, row) in rows.iter_mut().enumerate() {
                let (c, n) = (i / nn, i % nn);
                for l in 0..4 {
                    let m = 4 * c + l;
                    if m < n {
                        [row.a[l], row.b[l]] = rec[m * nn + n];
                    }
                    if m <= degree {
                        (0..4).for_each(|j| row.k[j][l] = coef[m * nn + n][j]);
                    }
                    if (1..=degree + 1).contains(&m) {
                        (4..6).for_each(|j| row.k[j][l] = coef[(m - 1) * nn + n][j]);
                    }
                }
            }
            rows
        } else {
            Vec::new()
        };
        Ok(Self {
            name: field.name.clone(),
            gm: field.gm_m3_s2,
            radius: field.radius_m,
            degree,
            order,
            nn,
            n_cols: mmax + 1,
            n_orders: order + 1,
            rec,
            coef,
            diag,
            p: vec![0.0; (mmax + 3) * nn],
            avx2: crate::math::cpu_has(crate::math::Simd::Avx2),
            avx2_fma: crate::math::cpu_has(crate::math::Simd::Avx2Fma),
            rows,
        })
    }

    /// Override the gravitational parameter used for the whole evaluation (central term and
    /// harmonics), m³/s².
    pub fn with_gm(mut self, gm_m3_s2: f64) -> Self {
        self.gm = gm_m3_s2;
        self
    }

    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn gm(&self) -> f64 {
        self.gm
    }
    pub fn radius(&self) -> f64 {
        self.radius
    }
    pub fn degree(&self) -> usize {
        self.degree
    }
    pub fn order(&self) -> usize {
        self.order
    }

    /// Total acceleration (m/s², Earth-fixed) at the Earth-fixed position `r_m`.
    pub fn acceleration(&mut self, r_m: &Vec3) -> Vec3 {
        // The row-major kernel has a copy that returns the acceleration alone (nothing else
        // computed or stored).
        // SAFETY: `rows_avx2_degree` is non-zero only with AVX2 and FMA detected.
        #[cfg(target_arch = "x86_64")]
        match self.rows_avx2_degree() {
            4 => return unsafe { self.rows_acceleration_avx2::<4>(r_m) },
            8 => return unsafe { self.rows_acceleration_avx2::<8>(r_m) },
            _ => {}
        }
        self.dispatch::<false>(r_m).acceleration
    }

    /// Potential and acceleration.
    pub fn evaluate(&mut self, r_m: &Vec3) -> GravitySample {
        self.dispatch::<false>(r_m)
    }

    /// Potential, acceleration and gravity-gradient tensor.
    pub fn evaluate_with_gradient(&mut self, r_m: &Vec3) -> GravitySample {
        self.dispatch::<true>(r_m)
    }

    /// The kernel for this CPU and this evaluator's size. The potential and acceleration of a
    /// square 4×4 or 8×8 field run the row kernel ([`Self::rows`]: with AVX2 and FMA, or its
    /// portable copy, the same operations). Otherwise square fields of the small degrees the
    /// cases use get a copy of the column kernel compiled for their degree (every loop bound a
    /// constant, so the loops unroll and the table indexing needs no checks); any other size
    /// runs the general one. On x86-64 with AVX2 the same source is compiled a second time with
    /// AVX2 enabled, so the coefficient lanes go four to a register instead of two. Each
    /// kernel's copies are the same IEEE operations in the same order (the column kernel has no
    /// FMA, as Rust never fuses a multiply and an add on its own; the row kernel's are explicit
    /// in all its copies), so a result is bit-identical whichever copy runs (tested): a run
    /// does not depend on the host.
    #[inline]
    fn dispatch<const GRAD: bool>(&mut self, r_m: &Vec3) -> GravitySample {
        if !GRAD {
            // SAFETY: `rows_avx2_degree` is non-zero only with AVX2 and FMA detected.
            #[cfg(target_arch = "x86_64")]
            match self.rows_avx2_degree() {
                4 => return unsafe { self.rows_avx2::<4>(r_m) },
                8 => return unsafe { self.rows_avx2::<8>(r_m) },
                _ => {}
            }
            match self.rows_degree() {
                4 => return self.rows_portable::<4>(r_m),
                8 => return self.rows_portable::<8>(r_m),
                _ => {}
            }
        }
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: AVX2 was detected on this CPU when the evaluator was built.
            return unsafe { self.sized_avx2::<GRAD>(r_m) };
        }
        self.sized::<GRAD>(r_m)
    }

    /// [`Self::rows_degree`] where the row kernel's AVX2 + FMA copy runs (detected at
    /// construction), else 0.
    #[cfg(target_arch = "x86_64")]
    fn rows_avx2_degree(&self) -> usize {
        if self.avx2_fma {
            self.rows_degree()
        } else {
            0
        }
    }

    /// The degree of the row-major kernel when it serves this evaluator's potential and
    /// acceleration (square 4×4 or 8×8), else 0.
    fn rows_degree(&self) -> usize {
        if self.rows.is_empty() {
            0
        } else {
            self.degree
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn sized_avx2<const GRAD: bool>(&mut self, r_m: &Vec3) -> GravitySample {
        self.sized::<GRAD>(r_m)
    }

    #[inline(always)]
    fn sized<const GRAD: bool>(&mut self, r_m: &Vec3) -> GravitySample {
        if self.degree == self.order {
            match self.degree {
                4 => return self.eval::<GRAD, 4>(r_m),
                8 => return self.eval::<GRAD, 8>(r_m),
                _ => {}
            }
        }
        self.eval::<GRAD, 0>(r_m)
    }

    /// Every compiled copy of the kernel that can run here, at `r_m` (tests: they must agree
    /// bit for bit): the general one, the size-specialised one, and each again with AVX2.
    #[cfg(test)]
    pub(crate) fn every_kernel<const GRAD: bool>(
        &mut self,
        r_m: &Vec3,
    ) -> Vec<(&'static str, GravitySample)> {
        let mut out = vec![
            ("general", self.eval::<GRAD, 0>(r_m)),
            ("sized", self.sized::<GRAD>(r_m)),
        ];
        #[cfg(target_arch = "x86_64")]
        if crate::math::cpu_has(crate::math::Simd::Avx2) {
            // SAFETY: AVX2 is present.
            unsafe {
                out.push(("general avx2", self.general_avx2::<GRAD>(r_m)));
                out.push(("sized avx2", self.sized_avx2::<GRAD>(r_m)));
            }
        }
        out
    }

    /// Every copy of the row kernel that can run here, at `r_m` (square 4×4 or 8×8 only; tests:
    /// they must agree bit for bit): the portable one and, with AVX2 and FMA, the vector one.
    #[cfg(test)]
    pub(crate) fn row_kernels(&self, r_m: &Vec3) -> Vec<(&'static str, GravitySample)> {
        assert!(
            self.rows_degree() != 0,
            "the row kernel serves square 4×4 and 8×8 fields"
        );
        let eight = self.degree == 8;
        let mut out = vec![(
            "rows portable",
            if eight {
                self.rows_portable::<8>(r_m)
            } else {
                self.rows_portable::<4>(r_m)
            },
        )];
        #[cfg(target_arch = "x86_64")]
        if crate::math::cpu_has(crate::math::Simd::Avx2Fma) {
            // SAFETY: AVX2 and FMA are present.
            out.push(("rows avx2", unsafe {
                if eight {
                    self.rows_avx2::<8>(r_m)
                } else {
                    self.rows_avx2::<4>(r_m)
                }
            }));
        }
        out
    }

    #[cfg(all(test, target_arch = "x86_64"))]
    #[target_feature(enable = "avx2")]
    unsafe fn general_avx2<const GRAD: bool>(&mut self, r_m: &Vec3) -> GravitySample {
        self.eval::<GRAD, 0>(r_m)
    }

    /// The potential and acceleration of a square field of degree `D` = 4 or 8, row by row with
    /// the orders in the lanes of `L` (the caller checked `D` and built `rows`).
    ///
    /// The recursion of `ρⁿ Ā_nm` is the column recursion's formula for each `(n, m)`, four
    /// orders at a time, as one fused multiply-subtract (the lanes `m ≥ n` are replaced: the
    /// sectoral value at `m = n`, zero above; at `m = n − 1` the `b` term is `0 · ρ² · 0`); each
    /// degree sum runs over `n` ascending from zero, one lane of a vector, each term fused into
    /// it. A term of an `(n, m)` outside the field (`n < m`, or rows before a group's first
    /// order) is `0 · 0 = +0`. The per-order products with `(s + i t)^m` are formed four orders
    /// at a time; the four of a group are summed pairwise, and the groups' sums added last
    /// group first (they finish in that order), so the sums wait on fewer additions. Against
    /// the column kernel, which adds the orders one after another without fused operations, the
    /// values differ by a rounding: a few ulp of the non-spherical part (tested).
    #[inline(always)]
    fn rows<const D: usize, L: lanes::Lane4>(&self, r_m: &Vec3) -> GravitySample {
        const {
            assert!(
                D == 4 || D == 8,
                "groups of four orders: 0..=D in two or three"
            )
        };
        let (r2, r, sh, rho) = self.geometry::<L>(r_m);
        let (s, t, u) = (sh.x, sh.y, sh.z);
        let (urho, rho2) = (u * rho, rho * rho);

        // (s + i t)^m at index m + 1 (index 0 is m = −1: zero), zero past m = D. By squares
        // (z^(4k + j) = (z⁴)^k z^j), so the chain is four products deep rather than D.
        let (mut re, mut im) = ([0.0f64; 13], [0.0f64; 13]);
        let mul = |(a, b): (f64, f64), (c, d): (f64, f64)| (a * c - b * d, a * d + b * c);
        let z1 = (s, t);
        let z2 = mul(z1, z1);
        let low = [(1.0, 0.0), z1, z2, mul(z2, z1)];
        let z4 = mul(z2, z2);
        let z8 = mul(z4, z4);
        let quads = [(1.0, 0.0), z4, z8];
        // Exclusive ranges here: an inclusive one's iterator keeps LLVM from unrolling.
        for m in 0..D + 1 {
            let z = match (m / 4, m % 4) {
                (0, j) => low[j],
                (k, 0) => quads[k],
                (k, j) => mul(quads[k], low[j]),
            };
            (re[m + 1], im[m + 1]) = z;
        }

        // The degree ≥ 2 sums: [sg[2], s0p, sg[0], sg[1]] in one register, and the terms of
        // s0 per order (unused, so not computed, in the acceleration-only copy).
        let mut pot_terms = [0.0f64; 12];
        let rows = lanes::Rows::<L> {
            tab: &self.rows[..(D / 4 + 1) * (D + 1)],
            diag: &self.diag[..D + 1],
            rho,
            urho: L::splat(urho),
            rho2: L::splat(rho2),
        };
        let mut sect = 1.0f64;
        let g0 = lanes::group::<D, 0, L>(&rows, &mut sect, &re, &im, &mut pot_terms);
        let g1 = lanes::group::<D, 1, L>(&rows, &mut sect, &re, &im, &mut pot_terms);
        let sums = if D >= 8 {
            let g2 = lanes::group::<D, 2, L>(&rows, &mut sect, &re, &im, &mut pot_terms);
            g0.add(g1.add(g2))
        } else {
            g0.add(g1)
        };

        let s = sums.to_array();
        let mut s0 = 0.0;
        for t in &pot_terms[..D + 1] {
            s0 += t;
        }
        self.sample(r, r2, &sh, s0, s[1], [s[2], s[3], s[0]], None)
    }

    /// [`Self::rows`] in plain arrays (`mul_add` fused in software where the CPU has no FMA).
    fn rows_portable<const D: usize>(&self, r_m: &Vec3) -> GravitySample {
        self.rows::<D, [f64; 4]>(r_m)
    }

    /// # Safety
    /// AVX2 and FMA present.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn rows_avx2<const D: usize>(&self, r_m: &Vec3) -> GravitySample {
        self.rows::<D, lanes::Avx2Fma>(r_m)
    }

    /// # Safety
    /// AVX2 and FMA present.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn rows_acceleration_avx2<const D: usize>(&self, r_m: &Vec3) -> Vec3 {
        self.rows::<D, lanes::Avx2Fma>(r_m).acceleration
    }

    /// Every kernel's start: |r|², |r|, the unit vector and ρ = R/|r|, the four divisions by
    /// |r| as one vector division where `L` has one (IEEE lane by lane: the bits of four
    /// scalar divisions, one division's latency at the head of the field's chain).
    #[inline(always)]
    fn geometry<L: lanes::Lane4>(&self, r_m: &Vec3) -> (f64, f64, Vec3, f64) {
        let r2 = r_m.norm_squared();
        let r = r2.sqrt();
        let [x, y, z, rho] = L::from_array([r_m.x, r_m.y, r_m.z, self.radius])
            .div(L::splat(r))
            .to_array();
        (r2, r, Vec3::new(x, y, z), rho)
    }

    /// `D > 0`: the kernel for degree = order = `D` (the caller checked); `D = 0`: any size.
    #[inline(always)]
    fn eval<const GRAD: bool, const D: usize>(&mut self, r_m: &Vec3) -> GravitySample {
        let (r2, r, sh, rho) = self.geometry::<[f64; 4]>(r_m);
        let (s, t, u) = (sh.x, sh.y, sh.z);

        // Degree ≥ 2 sums: Σ ρⁿ F_n, Σ (n+1) ρⁿ F_n, Σ (n+1)(n+2) ρⁿ F_n, Σ ρⁿ G_n,
        // Σ (n+2) ρⁿ G_n, Σ ρⁿ H_n.
        let (mut s0, mut s0p, mut s0pp) = (0.0, 0.0, 0.0);
        let mut sg = [0.0f64; 3];
        let mut sg2 = [0.0f64; 3];
        let mut shh = [0.0f64; 5]; // ss, st, su, tu, uu (tt = −ss)

        if self.degree >= 2 {
            // Column length, columns of the recursion (m ≤ mmax), orders of the sums; for a
            // square degree-D field mmax = min(D + 2, D) = D.
            let (nn, n_cols, n_orders) = if D > 0 {
                (D + 1, D + 1, D + 1)
            } else {
                (self.nn, self.n_cols, self.n_orders)
            };
            let (urho, rho2) = (u * rho, rho * rho);
            // Tables cut to their used lengths (constants when D > 0).
            let p = &mut self.p[..(n_cols + 2) * nn];
            let rec = &self.rec[..n_cols * nn];
            let coef = &self.coef[..n_orders * nn];
            // Columns of ρⁿ Ā_nm: sectoral start, then the recursion in n.
            let mut sect = 1.0;
            let cols = p.chunks_exact_mut(nn).zip(rec.chunks_exact(nn));
            for (m, (col, rec)) in cols.enumerate() {
                if m > 0 {
                    sect *= self.diag[m] * rho;
                }
                col[m] = sect;
                let (mut p1, mut p2) = (sect, 0.0);
                let (out, rec) = (&mut col[m + 1..], &rec[m + 1..]);
                let rec = &rec[..out.len()];
                for i in 0..out.len() {
                    let v = rec[i][0] * urho * p1 - rec[i][1] * rho2 * p2;
                    out[i] = v;
                    p2 = p1;
                    p1 = v;
                }
            }

            // Per order m: degree sums, then the combination with (s + i t)^m.
            let (mut rm, mut im) = (1.0, 0.0); // m
            let (mut rm1, mut im1) = (0.0, 0.0); // m − 1
            let (mut rm2, mut im2) = (0.0, 0.0); // m − 2
            let mut mf = 0.0f64;
            let p = &*p;
            for (m, kcol) in coef.chunks_exact(nn).enumerate() {
                let lo = m.max(2);
                let c0 = &p[m * nn + lo..(m + 1) * nn];
                let c1 = &p[(m + 1) * nn + lo..(m + 2) * nn];
                let c2 = &p[(m + 2) * nn + lo..(m + 3) * nn];
                // Lane j accumulates Σ_n ρⁿ Ā_{n,m+k} · coef[j], k = 0, 1, 2 by lane group.
                let mut acc = [0.0f64; N_LANES];
                let lanes = if GRAD { N_LANES } else { N_LANES_ACC };
                // Slices of one exact length: the indexing below needs no bounds checks.
                let len = nn - lo;
                let (kcol, c0, c1, c2) = (&kcol[lo..], &c0[..len], &c1[..len], &c2[..len]);
                for i in 0..len {
                    let (k, p0, p1, p2) = (&kcol[i], c0[i], c1[i], c2[i]);
                    let w = [p0, p0, p0, p0, p1, p1, p0, p0, p1, p1, p2, p2];
                    for j in 0..lanes {
                        acc[j] += w[j] * k[j];
                    }
                }
                let pair = |j: usize| [acc[2 * j], acc[2 * j + 1]];
                let (a0, a1, b0) = (pair(0), pair(1), pair(2));
                let (a2, b1, d0) = (pair(3), pair(4), pair(5));
                // C-type (C r + S i) and S-type (S r − C i) combinations.
                let cr = |x: &[f64; 2], r: f64, i: f64| x[0] * r + x[1] * i;
                let si = |x: &[f64; 2], r: f64, i: f64| x[1] * r - x[0] * i;
                s0 += cr(&a0, rm, im);
                s0p += cr(&a1, rm, im);
                sg[0] += mf * cr(&a0, rm1, im1);
                sg[1] += mf * si(&a0, rm1, im1);
                sg[2] += cr(&b0, rm, im);
                if GRAD {
                    let a01 = [a0[0] + a1[0], a0[1] + a1[1]];
                    let mm = mf * (mf - 1.0);
                    s0pp += cr(&a2, rm, im);
                    sg2[0] += mf * cr(&a01, rm1, im1);
                    sg2[1] += mf * si(&a01, rm1, im1);
                    sg2[2] += cr(&b1, rm, im);
                    shh[0] += mm * cr(&a0, rm2, im2);
                    shh[1] += mm * si(&a0, rm2, im2);
                    shh[2] += mf * cr(&b0, rm1, im1);
                    shh[3] += mf * si(&b0, rm1, im1);
                    shh[4] += cr(&d0, rm, im);
                }
                (rm2, im2) = (rm1, im1);
                (rm1, im1) = (rm, im);
                (rm, im) = (s * rm1 - t * im1, s * im1 + t * rm1);
                mf += 1.0;
            }
        }

        let grad = GRAD.then_some((s0pp, sg2, shh));
        self.sample(r, r2, &sh, s0, s0p, sg, grad)
    }

    /// The sample from the degree sums (every kernel ends here): `grad` carries
    /// `Σ (n+1)(n+2) ρⁿ F_n`, `Σ (n+2) ρⁿ G_n` and `Σ ρⁿ H_n` when the gradient is wanted.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn sample(
        &self,
        r: f64,
        r2: f64,
        sh: &Vec3,
        s0: f64,
        s0p: f64,
        sg: [f64; 3],
        grad: Option<(f64, [f64; 3], [f64; 5])>,
    ) -> GravitySample {
        let gm = self.gm;
        let k_pot = gm / r;
        let k_acc = gm / r2;
        let sgv = Vec3::new(sg[0], sg[1], sg[2]);
        let sg_tan = sgv - sh * sh.dot(&sgv);
        let acc_ns = k_acc * (sg_tan - s0p * sh);
        let acc_c = -k_acc * sh;
        let pot_ns = k_pot * s0;

        let (gradient, gradient_nonspherical) = match grad {
            Some((s0pp, sg2, shh)) => {
                let k_grad = k_acc / r;
                let ss = sh * sh.transpose();
                let p = Mat3::identity() - ss;
                let sg2v = Vec3::new(sg2[0], sg2[1], sg2[2]);
                let t2 = sg2v - sh * sh.dot(&sg2v);
                let hm = Mat3::new(
                    shh[0], shh[1], shh[2], //
                    shh[1], -shh[0], shh[3], //
                    shh[2], shh[3], shh[4],
                );
                let st2 = sh * t2.transpose();
                let g_ns = k_grad
                    * (s0pp * ss - (s0p + sh.dot(&sgv)) * p - (st2 + st2.transpose()) + p * hm * p);
                let g_c = k_grad * (3.0 * ss - Mat3::identity());
                (Some(g_c + g_ns), Some(g_ns))
            }
            None => (None, None),
        };

        GravitySample {
            potential: k_pot + pot_ns,
            acceleration: acc_c + acc_ns,
            potential_nonspherical: pot_ns,
            acceleration_nonspherical: acc_ns,
            gradient,
            gradient_nonspherical,
        }
    }
}

/// The row-major kernel's steps ([`SphericalHarmonicGravity::rows`]), generic over the four
/// lanes that carry four orders: always inlined, so every row and lane index is a constant and
/// the loops unroll.
mod lanes {
    #[cfg(target_arch = "x86_64")]
    use std::arch::x86_64::*;

    use super::RowChunk;

    /// Four `f64` lanes and the row kernel's operations on them, each the same IEEE operation
    /// per lane in every implementation (the fused ones rounded once), so that every copy of
    /// the kernel gives the same bits.
    pub(super) trait Lane4: Copy {
        fn splat(x: f64) -> Self;
        fn from_array(a: [f64; 4]) -> Self;
        /// The four values from `a[0..4]`.
        fn load(a: &[f64]) -> Self;
        fn to_array(self) -> [f64; 4];
        fn add(self, b: Self) -> Self;
        fn mul(self, b: Self) -> Self;
        fn div(self, b: Self) -> Self;
        /// `self · b + c`, rounded once.
        fn mul_add(self, b: Self, c: Self) -> Self;
        /// `self · b − c`, rounded once.
        fn mul_sub(self, b: Self, c: Self) -> Self;
        /// Lanes below `J` kept, lane `J` set to `x`, lanes above it zero (`J` = 1, 2, 3).
        fn sectoral<const J: usize>(self, x: f64) -> Self;
        /// The 4 × 4 transpose: lane `l` of result `k` is lane `k` of `m[l]`.
        fn transpose(m: [Self; 4]) -> [Self; 4];
    }

    impl Lane4 for [f64; 4] {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            [x; 4]
        }
        #[inline(always)]
        fn from_array(a: [f64; 4]) -> Self {
            a
        }
        #[inline(always)]
        fn load(a: &[f64]) -> Self {
            [a[0], a[1], a[2], a[3]]
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            self
        }
        #[inline(always)]
        fn add(self, b: Self) -> Self {
            std::array::from_fn(|l| self[l] + b[l])
        }
        #[inline(always)]
        fn mul(self, b: Self) -> Self {
            std::array::from_fn(|l| self[l] * b[l])
        }
        #[inline(always)]
        fn div(self, b: Self) -> Self {
            std::array::from_fn(|l| self[l] / b[l])
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            std::array::from_fn(|l| self[l].mul_add(b[l], c[l]))
        }
        #[inline(always)]
        fn mul_sub(self, b: Self, c: Self) -> Self {
            std::array::from_fn(|l| self[l].mul_add(b[l], -c[l]))
        }
        #[inline(always)]
        fn sectoral<const J: usize>(self, x: f64) -> Self {
            std::array::from_fn(|l| match l.cmp(&J) {
                std::cmp::Ordering::Less => self[l],
                std::cmp::Ordering::Equal => x,
                std::cmp::Ordering::Greater => 0.0,
            })
        }
        #[inline(always)]
        fn transpose(m: [Self; 4]) -> [Self; 4] {
            std::array::from_fn(|k| std::array::from_fn(|l| m[l][k]))
        }
    }

    /// AVX2 registers with FMA. Only the AVX2 + FMA copies of the kernel use it (its methods
    /// are inlined into them, where the instructions are enabled).
    #[cfg(target_arch = "x86_64")]
    #[derive(Clone, Copy)]
    pub(super) struct Avx2Fma(std::arch::x86_64::__m256d);

    #[cfg(target_arch = "x86_64")]
    impl Lane4 for Avx2Fma {
        // SAFETY (every method): reached only from the `avx2,fma` functions of the kernel,
        // which run only where the CPU has both.
        #[inline(always)]
        fn splat(x: f64) -> Self {
            Self(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn from_array(a: [f64; 4]) -> Self {
            Self(unsafe { _mm256_loadu_pd(a.as_ptr()) })
        }
        #[inline(always)]
        fn load(a: &[f64]) -> Self {
            assert!(a.len() >= 4);
            Self(unsafe { _mm256_loadu_pd(a.as_ptr()) })
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut a = [0.0; 4];
            unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
            a
        }
        #[inline(always)]
        fn add(self, b: Self) -> Self {
            Self(unsafe { _mm256_add_pd(self.0, b.0) })
        }
        #[inline(always)]
        fn mul(self, b: Self) -> Self {
            Self(unsafe { _mm256_mul_pd(self.0, b.0) })
        }
        #[inline(always)]
        fn div(self, b: Self) -> Self {
            Self(unsafe { _mm256_div_pd(self.0, b.0) })
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            Self(unsafe { _mm256_fmadd_pd(self.0, b.0, c.0) })
        }
        #[inline(always)]
        fn mul_sub(self, b: Self, c: Self) -> Self {
            Self(unsafe { _mm256_fmsub_pd(self.0, b.0, c.0) })
        }
        #[inline(always)]
        fn sectoral<const J: usize>(self, x: f64) -> Self {
            Self(unsafe {
                match J {
                    1 => _mm256_blend_pd::<0b1110>(self.0, _mm256_set_pd(0.0, 0.0, x, 0.0)),
                    2 => _mm256_blend_pd::<0b1100>(self.0, _mm256_set_pd(0.0, x, 0.0, 0.0)),
                    _ => _mm256_blend_pd::<0b1000>(self.0, _mm256_set1_pd(x)),
                }
            })
        }
        #[inline(always)]
        fn transpose(m: [Self; 4]) -> [Self; 4] {
            let [w, x, y, z] = m.map(|v| v.0);
            unsafe {
                let (a, b) = (_mm256_unpacklo_pd(w, x), _mm256_unpackhi_pd(w, x));
                let (c, d) = (_mm256_unpacklo_pd(y, z), _mm256_unpackhi_pd(y, z));
                [
                    Self(_mm256_permute2f128_pd::<0x20>(a, c)),
                    Self(_mm256_permute2f128_pd::<0x20>(b, d)),
                    Self(_mm256_permute2f128_pd::<0x31>(a, c)),
                    Self(_mm256_permute2f128_pd::<0x31>(b, d)),
                ]
            }
        }
    }

    /// What every row reads: the tables, the sectoral factors, `ρ`, `uρ` and `ρ²`.
    pub(super) struct Rows<'a, L> {
        pub tab: &'a [RowChunk],
        pub diag: &'a [f64],
        pub rho: f64,
        pub urho: L,
        pub rho2: L,
    }

    /// One group of four orders going down the rows: `ρⁿ Ā_nm` of rows `n − 1`, `n − 2` and
    /// the six degree sums.
    struct Group<L> {
        p1: L,
        p2: L,
        acc: [L; 6],
    }

    /// Orders `4C .. 4C + 3` of a degree-`D` field: rows `4C ..= D` (the lanes are zero
    /// before), continuing the sectoral chain `sect` through rows `4C .. 4C + 3`; then the
    /// per-order terms (`re`, `im`: `(s + i t)^m` at `m + 1`), returned summed pairwise as
    /// `[sg[2], s0p, sg[0], sg[1]]` and, for `s0`, stored into `pot_terms[4C .. 4C + 4]`.
    #[inline(always)]
    pub(super) fn group<const D: usize, const C: usize, L: Lane4>(
        rows: &Rows<L>,
        sect: &mut f64,
        re: &[f64; 13],
        im: &[f64; 13],
        pot_terms: &mut [f64; 12],
    ) -> L {
        let base = 4 * C;
        let tab = &rows.tab[C * (D + 1)..(C + 1) * (D + 1)];
        let zero = L::splat(0.0);
        let mut g = Group {
            p1: zero,
            p2: zero,
            acc: [zero; 6],
        };
        row::<0, L>(rows, &tab[base], base, sect, &mut g);
        if base < D {
            row::<1, L>(rows, &tab[base + 1], base + 1, sect, &mut g);
        }
        if base + 1 < D {
            row::<2, L>(rows, &tab[base + 2], base + 2, sect, &mut g);
        }
        if base + 2 < D {
            row::<3, L>(rows, &tab[base + 3], base + 3, sect, &mut g);
        }
        for (n, t) in tab.iter().enumerate().skip(base + 4) {
            row::<4, L>(rows, t, n, sect, &mut g);
        }

        let at = |a: &[f64; 13], i: usize| L::load(&a[i..i + 4]);
        let (rm, imm) = (at(re, base + 1), at(im, base + 1));
        let (rm1, im1) = (at(re, base), at(im, base));
        let mf = L::from_array(std::array::from_fn(|l| (base + l) as f64));
        // C-type (C r + S i) and S-type (S r − C i) combinations.
        let cr = |xc: L, xs: L, r: L, i: L| xc.mul_add(r, xs.mul(i));
        let si = |xc: L, xs: L, r: L, i: L| xs.mul_sub(r, xc.mul(i));
        let acc = &g.acc;
        let t0 = cr(acc[0], acc[1], rm, imm);
        let t1 = cr(acc[2], acc[3], rm, imm);
        let t2 = mf.mul(cr(acc[0], acc[1], rm1, im1));
        let t3 = mf.mul(si(acc[0], acc[1], rm1, im1));
        // Lane l is order base + l − 1, whose (s + i t)^m is at index base + l.
        let t4 = cr(acc[4], acc[5], rm1, im1);
        // [sg2, s0p, sg0, sg1] take the columns of the 4 × 4 transpose of (t4, t1, t2, t3): the
        // terms of orders base, base + 1, … (sg2: one order lower). A column past order D + 1
        // holds terms of zero sums (±0); lane 0 of t4, order −1, is +0 too.
        let [c0, c1, c2, c3] = L::transpose([t4, t1, t2, t3]);
        pot_terms[base..base + 4].copy_from_slice(&t0.to_array());
        c0.add(c1).add(c2.add(c3))
    }

    /// Row `n` of a group, the `J`-th of it (`J = 4`: any later row): the recursion, with the
    /// sectoral value in lane `J` and zeros above it for `J < 4`, then the degree sums from
    /// `n = 2`.
    #[inline(always)]
    fn row<const J: usize, L: Lane4>(
        rows: &Rows<L>,
        t: &RowChunk,
        n: usize,
        sect: &mut f64,
        g: &mut Group<L>,
    ) {
        if J < 4 && n > 0 {
            *sect *= rows.diag[n] * rows.rho;
        }
        let p = if J == 0 {
            L::from_array([*sect, 0.0, 0.0, 0.0])
        } else {
            let v = L::load(&t.a)
                .mul(rows.urho)
                .mul_sub(g.p1, L::load(&t.b).mul(rows.rho2).mul(g.p2));
            if J < 4 {
                v.sectoral::<J>(*sect)
            } else {
                v
            }
        };
        if n >= 2 {
            for (a, k) in g.acc.iter_mut().zip(&t.k) {
                *a = p.mul_add(L::load(k), *a);
            }
        }
        (g.p2, g.p1) = (g.p1, p);
    }
}
