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

/// Per-(n, m) precomputed data.
#[derive(Debug, Clone, Copy, Default)]
struct Term {
    c: f64,
    s: f64,
    /// Column recursion `Ā_nm = a·u·Ā_{n−1,m} − b·Ā_{n−2,m}` (for m < n).
    a: f64,
    b: f64,
    /// `Ā'_nm = alpha·Ā_{n,m+1}`.
    alpha: f64,
    /// `Ā''_nm = alpha2·Ā_{n,m+2}`.
    alpha2: f64,
}

/// A spherical-harmonic gravity evaluator for a chosen degree and order.
#[derive(Debug, Clone)]
pub struct SphericalHarmonicGravity {
    name: String,
    gm: f64,
    radius: f64,
    degree: usize,
    order: usize,
    /// Highest order of `Ā` computed: `min(order + 2, degree)`.
    mmax: usize,
    /// Row stride of `terms`: `mmax + 1`.
    stride: usize,
    /// Terms for `n ≤ degree`, `m ≤ mmax` (entries with `m > n` unused).
    terms: Vec<Term>,
    /// Sectoral factors `Ā_nn / Ā_{n−1,n−1}`.
    diag: Vec<f64>,
    scratch: Scratch,
}

#[derive(Debug, Clone)]
struct Scratch {
    /// Rows n, n − 1, n − 2 of `Ā`, length `mmax + 3` (zero beyond `n`).
    p0: Vec<f64>,
    p1: Vec<f64>,
    p2: Vec<f64>,
    /// `r_m`, `i_m` for `m ≤ order`, shifted by 2 (two leading zeros for `m − 1`, `m − 2`).
    re: Vec<f64>,
    im: Vec<f64>,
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
        let stride = mmax + 1;
        let mut terms = vec![Term::default(); (degree + 1) * stride];
        let mut diag = vec![0.0; degree + 1];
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
                let t = &mut terms[n * stride + m];
                if m <= order && n >= 2 {
                    t.c = field.c[n][m];
                    t.s = field.s[n][m];
                }
                if m + 1 == n {
                    t.a = (2.0 * nf + 1.0).sqrt();
                } else if m + 2 <= n {
                    let (nm, np) = (nf - mf, nf + mf);
                    t.a = ((2.0 * nf + 1.0) * (2.0 * nf - 1.0) / (nm * np)).sqrt();
                    t.b = ((2.0 * nf + 1.0) * (np - 1.0) * (nm - 1.0)
                        / (nm * np * (2.0 * nf - 3.0)))
                        .sqrt();
                }
                t.alpha = alpha(m);
                t.alpha2 = alpha(m) * alpha(m + 1);
            }
        }
        let buf = mmax + 3;
        Ok(Self {
            name: field.name.clone(),
            gm: field.gm_m3_s2,
            radius: field.radius_m,
            degree,
            order,
            mmax,
            stride,
            terms,
            diag,
            scratch: Scratch {
                p0: vec![0.0; buf],
                p1: vec![0.0; buf],
                p2: vec![0.0; buf],
                re: vec![0.0; order + 3],
                im: vec![0.0; order + 3],
            },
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
        self.eval::<false>(r_m).acceleration
    }

    /// Potential and acceleration.
    pub fn evaluate(&mut self, r_m: &Vec3) -> GravitySample {
        self.eval::<false>(r_m)
    }

    /// Potential, acceleration and gravity-gradient tensor.
    pub fn evaluate_with_gradient(&mut self, r_m: &Vec3) -> GravitySample {
        self.eval::<true>(r_m)
    }

    fn eval<const GRAD: bool>(&mut self, r_m: &Vec3) -> GravitySample {
        let r2 = r_m.norm_squared();
        let r = r2.sqrt();
        let sh = r_m / r;
        let (s, t, u) = (sh.x, sh.y, sh.z);
        let rho = self.radius / r;

        // Degree ≥ 2 sums: Σ ρⁿ F_n, Σ (n+1) ρⁿ F_n, Σ (n+1)(n+2) ρⁿ F_n, Σ ρⁿ G_n,
        // Σ (n+2) ρⁿ G_n, Σ ρⁿ H_n.
        let (mut s0, mut s0p, mut s0pp) = (0.0, 0.0, 0.0);
        let mut sg = [0.0f64; 3];
        let mut sg2 = [0.0f64; 3];
        let mut shh = [0.0f64; 5]; // ss, st, su, tu, uu (tt = −ss)

        if self.degree >= 2 {
            let sc = &mut self.scratch;
            // (s + i t)^m, stored from index 2.
            sc.re[2] = 1.0;
            sc.im[2] = 0.0;
            for m in 1..=self.order {
                let (pr, pi) = (sc.re[m + 1], sc.im[m + 1]);
                sc.re[m + 2] = s * pr - t * pi;
                sc.im[m + 2] = s * pi + t * pr;
            }
            // Rows −1 and 0 of Ā.
            sc.p2.fill(0.0);
            sc.p1.fill(0.0);
            sc.p1[0] = 1.0;
            let mut rhon = 1.0;
            for n in 1..=self.degree {
                rhon *= rho;
                let row = &self.terms[n * self.stride..(n + 1) * self.stride];
                let top = n.min(self.mmax);
                // Non-sectoral terms from the column recursion, then the sectoral one.
                let ncol = (n - 1).min(self.mmax) + 1;
                let rec = row[..ncol].iter().zip(sc.p1.iter().zip(sc.p2.iter()));
                for (out, (tm, (a1, a2))) in sc.p0.iter_mut().zip(rec) {
                    *out = tm.a * u * a1 - tm.b * a2;
                }
                if n <= self.mmax {
                    sc.p0[n] = self.diag[n] * sc.p1[n - 1];
                }
                // Zero beyond the row so that Ā_{n,m+1}, Ā_{n,m+2} read as 0.
                for v in sc.p0.iter_mut().skip(top + 1).take(2) {
                    *v = 0.0;
                }

                if n >= 2 {
                    let (mut f, mut gs, mut gt, mut gu) = (0.0, 0.0, 0.0, 0.0);
                    let (mut hss, mut hst, mut hsu, mut htu, mut huu) = (0.0, 0.0, 0.0, 0.0, 0.0);
                    let mtop = n.min(self.order);
                    // Windows give (m − 2, m − 1, m) of r/i and (m, m + 1, m + 2) of Ā.
                    let it = row[..=mtop]
                        .iter()
                        .zip(sc.p0.windows(3))
                        .zip(sc.re.windows(3).zip(sc.im.windows(3)));
                    let mut mf = 0.0f64;
                    for ((tm, pa), (rw, iw)) in it {
                        let (c, sn) = (tm.c, tm.s);
                        let am = pa[0];
                        let ap = tm.alpha * pa[1];
                        let d = c * rw[2] + sn * iw[2];
                        let e = c * rw[1] + sn * iw[1];
                        let g = sn * rw[1] - c * iw[1];
                        f += am * d;
                        gs += mf * am * e;
                        gt += mf * am * g;
                        gu += ap * d;
                        if GRAD {
                            let app = tm.alpha2 * pa[2];
                            let e2 = c * rw[0] + sn * iw[0];
                            let g2 = sn * rw[0] - c * iw[0];
                            let mm = mf * (mf - 1.0);
                            hss += mm * am * e2;
                            hst += mm * am * g2;
                            hsu += mf * ap * e;
                            htu += mf * ap * g;
                            huu += app * d;
                        }
                        mf += 1.0;
                    }
                    let nf = n as f64;
                    let w = rhon * f;
                    s0 += w;
                    s0p += (nf + 1.0) * w;
                    s0pp += (nf + 1.0) * (nf + 2.0) * w;
                    let gv = [gs, gt, gu];
                    for k in 0..3 {
                        sg[k] += rhon * gv[k];
                        sg2[k] += (nf + 2.0) * rhon * gv[k];
                    }
                    if GRAD {
                        let hv = [hss, hst, hsu, htu, huu];
                        for k in 0..5 {
                            shh[k] += rhon * hv[k];
                        }
                    }
                }
                std::mem::swap(&mut sc.p2, &mut sc.p1);
                std::mem::swap(&mut sc.p1, &mut sc.p0);
            }
        }

        let gm = self.gm;
        let k_pot = gm / r;
        let k_acc = gm / r2;
        let sgv = Vec3::new(sg[0], sg[1], sg[2]);
        let sg_tan = sgv - sh * sh.dot(&sgv);
        let acc_ns = k_acc * (sg_tan - s0p * sh);
        let acc_c = -k_acc * sh;
        let pot_ns = k_pot * s0;

        let (gradient, gradient_nonspherical) = if GRAD {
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
        } else {
            (None, None)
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
