//! Sampling statistics of a campaign and the reference distributions of its tests: χ², F and
//! Kolmogorov distribution functions and quantiles, Hotelling's T² for a mean, the likelihood-ratio
//! test of a covariance, the Kolmogorov–Smirnov statistic, percentiles.
//!
//! The special functions are the textbook ones (Lanczos ln Γ; the series and continued fraction of
//! the regularized incomplete gamma; the continued fraction of the regularized incomplete beta);
//! the unit tests pin them to published table values.

use nalgebra::{DMatrix, DVector};

/// ln Γ(x), x > 0 (Lanczos, g = 7, 9 terms; ~1e-15 relative).
pub fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection.
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Regularized lower incomplete gamma P(a, x).
pub fn gamma_p(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let lead = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        let (mut ap, mut sum, mut del) = (a, 1.0 / a, 1.0 / a);
        for _ in 0..10_000 {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        sum * lead.exp()
    } else {
        // Q(a, x) = e^(lead) / (x+1−a − 1(1−a)/(x+3−a − 2(2−a)/(x+5−a − …))) (DLMF 8.9.2's
        // even contraction).
        let h = 1.0
            / continued_fraction(x + 1.0 - a, |n| {
                let n = n as f64;
                (-n * (n - a), x + 1.0 - a + 2.0 * n)
            });
        1.0 - lead.exp() * h
    }
}

/// Regularized incomplete beta I_x(a, b).
pub fn beta_i(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    // The continued fraction converges fast for x < (a+1)/(a+b+2); use the symmetry otherwise.
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, 1.0 - x) / b
    }
}

/// The continued fraction of the regularised incomplete beta function (DLMF 8.17.22):
/// I_x(a, b) = front / a · 1 / (1 + d₁/(1 + d₂/(1 + …))), with
/// d₂ₘ₊₁ = −(a+m)(a+b+m)x / ((a+2m)(a+2m+1)) and d₂ₘ = m(b−m)x / ((a+2m−1)(a+2m)).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    let d = |n: u32| {
        let m = (n / 2) as f64;
        if n % 2 == 1 {
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0))
        } else {
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m))
        }
    };
    1.0 / continued_fraction(1.0, |n| (d(n), 1.0))
}

/// b₀ + a₁/(b₁ + a₂/(b₂ + …)), `terms(n)` = (aₙ, bₙ), by the modified Lentz method: the running
/// convergent is multiplied by the ratio C·D of successive ones, C and D kept away from zero
/// (Lentz 1976; Thompson & Barnett 1986).
fn continued_fraction(b0: f64, terms: impl Fn(u32) -> (f64, f64)) -> f64 {
    const TINY: f64 = 1e-300;
    let away_from_zero = |v: f64| if v.abs() < TINY { TINY } else { v };
    let mut f = away_from_zero(b0);
    let (mut c, mut d) = (f, 0.0);
    for n in 1..20_000 {
        let (an, bn) = terms(n);
        d = 1.0 / away_from_zero(bn + an * d);
        c = away_from_zero(bn + an / c);
        let ratio = c * d;
        f *= ratio;
        if (ratio - 1.0).abs() < 1e-16 {
            break;
        }
    }
    f
}

/// χ² CDF with k degrees of freedom.
pub fn chi2_cdf(x: f64, k: f64) -> f64 {
    gamma_p(0.5 * k, 0.5 * x)
}

/// F(d1, d2) CDF.
pub fn f_cdf(x: f64, d1: f64, d2: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else {
        beta_i(0.5 * d1, 0.5 * d2, d1 * x / (d1 * x + d2))
    }
}

/// The x with `cdf(x) = p` for an increasing CDF on [0, ∞) (bracketing, then bisection to
/// the last bit).
fn invert_cdf(p: f64, cdf: impl Fn(f64) -> f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    while cdf(hi) < p && hi < 1e300 {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if cdf(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

pub fn chi2_quantile(p: f64, k: f64) -> f64 {
    invert_cdf(p, |x| chi2_cdf(x, k))
}

pub fn f_quantile(p: f64, d1: f64, d2: f64) -> f64 {
    invert_cdf(p, |x| f_cdf(x, d1, d2))
}

/// Kolmogorov's limiting distribution: P(√n D_n ≤ λ) = 1 − 2 Σ (−1)^(k−1) exp(−2k²λ²).
pub fn kolmogorov_cdf(lambda: f64) -> f64 {
    if lambda <= 0.0 {
        return 0.0;
    }
    if lambda < 0.2 {
        return 0.0; // below 1e-20
    }
    let mut s = 0.0;
    for k in 1..200 {
        let k = k as f64;
        let t = (-2.0 * k * k * lambda * lambda).exp();
        s += if k as i64 % 2 == 1 { t } else { -t };
        if t < 1e-18 {
            break;
        }
    }
    1.0 - 2.0 * s
}

/// Critical value of the one-sample KS statistic D_n at level `alpha` (two-sided): Stephens'
/// finite-n form λ_α / (√n + 0.12 + 0.11/√n), λ_α the Kolmogorov quantile (1.6276 at α = 0.01).
pub fn ks_critical(n: usize, alpha: f64) -> f64 {
    let lambda = invert_cdf(1.0 - alpha, kolmogorov_cdf);
    let sn = (n as f64).sqrt();
    lambda / (sn + 0.12 + 0.11 / sn)
}

/// One-sample Kolmogorov–Smirnov statistic D_n = sup |F_n − F| of `xs` against `cdf`.
pub fn ks_statistic(xs: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len() as f64;
    let mut d: f64 = 0.0;
    for (i, x) in v.iter().enumerate() {
        let f = cdf(*x);
        d = d.max((i as f64 + 1.0) / n - f).max(f - i as f64 / n);
    }
    d
}

/// Sample mean and unbiased covariance of the rows of `x` (N × p).
pub fn mean_cov(x: &DMatrix<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let n = x.nrows() as f64;
    let mean = x.row_mean().transpose();
    let mut c = DMatrix::zeros(x.ncols(), x.ncols());
    for r in x.row_iter() {
        let d = r.transpose() - &mean;
        c += &d * d.transpose();
    }
    (mean, c / (n - 1.0))
}

/// Result of a test: the statistic, its critical value at the stated level, and whether the null
/// hypothesis is rejected.
#[derive(Debug, Clone, Copy)]
pub struct TestResult {
    pub statistic: f64,
    pub critical: f64,
    pub p_value: f64,
}

impl TestResult {
    pub fn rejected(&self) -> bool {
        self.statistic > self.critical
    }
}

/// Hotelling's one-sample T² test of H0: E[x] = `mu0`, at level `alpha`: T² = N (x̄ − μ0)ᵀ S⁻¹
/// (x̄ − μ0), and (N − p)/(p (N − 1)) T² ~ F(p, N − p) under H0 (normal x). Returned in F units.
pub fn hotelling_t2(x: &DMatrix<f64>, mu0: &DVector<f64>, alpha: f64) -> TestResult {
    let (n, p) = (x.nrows() as f64, x.ncols() as f64);
    let (mean, s) = mean_cov(x);
    let d = mean - mu0;
    let sinv_d = s
        .cholesky()
        .expect("sample covariance is positive definite")
        .solve(&d);
    let t2 = n * d.dot(&sinv_d);
    let f = (n - p) / (p * (n - 1.0)) * t2;
    TestResult {
        statistic: f,
        critical: f_quantile(1.0 - alpha, p, n - p),
        p_value: 1.0 - f_cdf(f, p, n - p),
    }
}

/// Likelihood-ratio test of H0: Cov[x] = `sigma0` (mean unknown), at level `alpha` (Anderson,
/// *An Introduction to Multivariate Statistical Analysis*, §10.8): with S the unbiased sample
/// covariance on n = N − 1 degrees of freedom and A = Σ0⁻¹ S, λ = n (tr A − ln det A − p); with
/// Bartlett's correction ρ = 1 − (2p² + 3p − 1)/(6 n (p + 1)), ρ λ ~ χ²(p (p + 1)/2).
pub fn covariance_lrt(x: &DMatrix<f64>, sigma0: &DMatrix<f64>, alpha: f64) -> TestResult {
    let (nn, p) = (x.nrows() as f64, x.ncols() as f64);
    let n = nn - 1.0;
    let (_, s) = mean_cov(x);
    // A = L⁻¹ S L⁻ᵀ (same trace and determinant as Σ0⁻¹ S, and symmetric).
    let l = sigma0
        .clone()
        .cholesky()
        .expect("reference covariance is positive definite")
        .l();
    let li = l.try_inverse().expect("triangular factor inverts");
    let a = &li * s * li.transpose();
    let ln_det = a
        .clone()
        .cholesky()
        .expect("sample covariance is positive definite")
        .l()
        .diagonal()
        .iter()
        .map(|d| 2.0 * d.ln())
        .sum::<f64>();
    let lambda = n * (a.trace() - ln_det - p);
    let rho = 1.0 - (2.0 * p * p + 3.0 * p - 1.0) / (6.0 * n * (p + 1.0));
    let dof = p * (p + 1.0) / 2.0;
    TestResult {
        statistic: rho * lambda,
        critical: chi2_quantile(1.0 - alpha, dof),
        p_value: 1.0 - chi2_cdf(rho * lambda, dof),
    }
}

/// The `q`-quantile (0 ≤ q ≤ 1) of sorted values, linear between order statistics (Hyndman &
/// Fan type 7, numpy's default).
pub fn percentile_sorted(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    assert!(n > 0, "percentile of no values");
    let h = (n - 1) as f64 * q;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chi2_and_f_quantiles_match_tables() {
        // Upper 1 % points (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.4 and 1.3.6.7.3).
        for (k, x) in [
            (1.0, 6.635),
            (6.0, 16.812),
            (21.0, 38.932),
            (100.0, 135.807),
        ] {
            let q = chi2_quantile(0.99, k);
            assert!((q - x).abs() < 1.5e-3, "χ²({k}) 0.99 = {q}, table {x}");
        }
        // F tables give 3–4 digits; F(1, n) = t²(n) at 0.995 (2.845² = 8.096) and F(6, ∞) =
        // χ²(6)/6 = 2.802.
        for (d1, d2, x, tol) in [
            (5.0, 10.0, 5.636, 1.5e-3),
            (6.0, 120.0, 2.96, 6e-3),
            (1.0, 20.0, 8.096, 1.5e-3),
            (6.0, 1e6, 16.812 / 6.0, 1e-3),
        ] {
            let q = f_quantile(0.99, d1, d2);
            assert!((q - x).abs() < tol, "F({d1},{d2}) 0.99 = {q}, table {x}");
        }
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-14);
        assert!((ln_gamma(10.0) - 362_880f64.ln()).abs() < 1e-12);
    }

    #[test]
    fn kolmogorov_quantile_is_the_tabulated_one() {
        // λ at α = 0.01 and 0.05: 1.6276 and 1.3581 (Smirnov's table).
        let l01 = ks_critical(1_000_000, 0.01) * (1000.0 + 0.12 + 0.11 / 1000.0);
        let l05 = ks_critical(1_000_000, 0.05) * (1000.0 + 0.12 + 0.11 / 1000.0);
        assert!((l01 - 1.6276).abs() < 1e-4, "{l01}");
        assert!((l05 - 1.3581).abs() < 1e-4, "{l05}");
    }

    #[test]
    fn percentiles_interpolate_like_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(percentile_sorted(&v, 0.5), 2.5);
        assert_eq!(percentile_sorted(&v, 0.0), 1.0);
        assert_eq!(percentile_sorted(&v, 1.0), 4.0);
        assert!((percentile_sorted(&v, 0.25) - 1.75).abs() < 1e-15);
    }
}
