//! Probability distributions of the dispersions, the standard normal CDF and quantile, and the
//! per-run random stream.
//!
//! Every draw comes from a ChaCha20 stream keyed by (campaign seed, run index): the seed is the
//! key, the run index the stream number (`set_stream`), so run i's draws are the same whatever
//! the number of workers, their order, or whether run i is replayed alone. There is no global
//! RNG. Uniform variates take the top 53 bits of one 64-bit output (exact doubles in [0, 1));
//! normal and truncated-normal variates are the inverse CDF of one uniform, so a truncated
//! normal needs no rejection loop and consumes exactly one output, like the others.

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use serde::{Deserialize, Serialize};

/// The random stream of one run.
pub struct RunRng(ChaCha20Rng);

impl RunRng {
    pub fn new(seed: u64, run_index: u64) -> Self {
        let mut r = ChaCha20Rng::seed_from_u64(seed);
        r.set_stream(run_index);
        Self(r)
    }

    /// Uniform on [0, 1): the top 53 bits of one output.
    pub fn uniform01(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform on (0, 1): never 0, so the normal quantile is finite.
    pub fn uniform_open01(&mut self) -> f64 {
        ((self.0.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }
}

/// A scalar distribution of the dispersion file (`dist = "normal" | "truncated-normal" |
/// "uniform"`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "dist", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Dist {
    /// Normal with `mean` (default 0) and standard deviation `sigma` ≥ 0.
    Normal {
        #[serde(default)]
        mean: f64,
        sigma: f64,
    },
    /// Normal(`mean`, `sigma`) conditioned on `min` ≤ x ≤ `max` (the bounds are values of x,
    /// not multiples of sigma).
    TruncatedNormal {
        #[serde(default)]
        mean: f64,
        sigma: f64,
        min: f64,
        max: f64,
    },
    /// Uniform on [`min`, `max`].
    Uniform { min: f64, max: f64 },
}

impl Dist {
    /// Checks the parameters; `what` names the dispersion in the message.
    pub fn validate(&self, what: &str) -> Result<(), String> {
        let fin = |name: &str, x: f64| {
            if x.is_finite() {
                Ok(())
            } else {
                Err(format!("{what}: {name} must be finite, got {x}"))
            }
        };
        match *self {
            Dist::Normal { mean, sigma } => {
                fin("mean", mean)?;
                fin("sigma", sigma)?;
                if sigma < 0.0 {
                    return Err(format!("{what}: sigma must be ≥ 0, got {sigma}"));
                }
            }
            Dist::TruncatedNormal {
                mean,
                sigma,
                min,
                max,
            } => {
                fin("mean", mean)?;
                fin("sigma", sigma)?;
                fin("min", min)?;
                fin("max", max)?;
                if sigma <= 0.0 {
                    return Err(format!(
                        "{what}: sigma of a truncated normal must be > 0, got {sigma}"
                    ));
                }
                if min >= max {
                    return Err(format!(
                        "{what}: truncation bounds inverted or empty (min {min} ≥ max {max})"
                    ));
                }
                // Both bounds far in one tail: the interval has no probability in f64.
                let (pa, pb) = truncation_cdfs(mean, sigma, min, max);
                if pb - pa < 1e-12 {
                    return Err(format!(
                        "{what}: the truncation interval [{min}, {max}] holds only {:.1e} of the probability of Normal({mean}, {sigma})",
                        pb - pa
                    ));
                }
            }
            Dist::Uniform { min, max } => {
                fin("min", min)?;
                fin("max", max)?;
                if min > max {
                    return Err(format!(
                        "{what}: uniform bounds inverted (min {min} > max {max})"
                    ));
                }
            }
        }
        Ok(())
    }

    /// One draw (exactly one output of the stream).
    pub fn sample(&self, rng: &mut RunRng) -> f64 {
        match *self {
            Dist::Normal { mean, sigma } => mean + sigma * norm_quantile(rng.uniform_open01()),
            Dist::TruncatedNormal {
                mean,
                sigma,
                min,
                max,
            } => {
                let (pa, pb) = truncation_cdfs(mean, sigma, min, max);
                let u = rng.uniform_open01();
                let x = mean + sigma * norm_quantile(pa + u * (pb - pa));
                // The quantile's last-bit rounding must not leave the interval.
                x.clamp(min, max)
            }
            Dist::Uniform { min, max } => min + (max - min) * rng.uniform01(),
        }
    }

    /// The CDF of the distribution at `x` (for the goodness-of-fit tests).
    pub fn cdf(&self, x: f64) -> f64 {
        match *self {
            Dist::Normal { mean, sigma } => {
                if sigma == 0.0 {
                    f64::from(x >= mean)
                } else {
                    norm_cdf((x - mean) / sigma)
                }
            }
            Dist::TruncatedNormal {
                mean,
                sigma,
                min,
                max,
            } => {
                if x <= min {
                    return 0.0;
                }
                if x >= max {
                    return 1.0;
                }
                let (pa, pb) = (
                    norm_cdf((min - mean) / sigma),
                    norm_cdf((max - mean) / sigma),
                );
                (norm_cdf((x - mean) / sigma) - pa) / (pb - pa)
            }
            Dist::Uniform { min, max } => {
                if x < min {
                    0.0
                } else if x >= max {
                    1.0
                } else {
                    (x - min) / (max - min)
                }
            }
        }
    }

    /// Mean and standard deviation (the report's dispersion table).
    pub fn mean_sigma(&self) -> (f64, f64) {
        match *self {
            Dist::Normal { mean, sigma } => (mean, sigma),
            Dist::TruncatedNormal {
                mean,
                sigma,
                min,
                max,
            } => {
                let (a, b) = ((min - mean) / sigma, (max - mean) / sigma);
                let z = norm_cdf(b) - norm_cdf(a);
                let (pa, pb) = (norm_pdf(a), norm_pdf(b));
                let m = mean + sigma * (pa - pb) / z;
                let v = sigma * sigma * (1.0 + (a * pa - b * pb) / z - ((pa - pb) / z).powi(2));
                (m, v.max(0.0).sqrt())
            }
            Dist::Uniform { min, max } => (0.5 * (min + max), (max - min) / 12f64.sqrt()),
        }
    }

    /// A one-line description for the report.
    pub fn describe(&self) -> String {
        match *self {
            Dist::Normal { mean, sigma } => format!("N({mean}, {sigma}²)"),
            Dist::TruncatedNormal {
                mean,
                sigma,
                min,
                max,
            } => format!("N({mean}, {sigma}²) on [{min}, {max}]"),
            Dist::Uniform { min, max } => format!("U[{min}, {max}]"),
        }
    }
}

/// Standard normal density.
pub fn norm_pdf(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// Standard normal CDF Φ(x), to about 1e-15 absolute: with z = x/√2, the Maclaurin series of
/// erf(z) for |z| < 2.5, beyond it the continued fraction of erfc (Lentz), which keeps the
/// relative precision of the far tail.
pub fn norm_cdf(x: f64) -> f64 {
    let z = x / std::f64::consts::SQRT_2;
    if z.abs() < 2.5 {
        0.5 + 0.5 * erf_series(z)
    } else if z > 0.0 {
        1.0 - 0.5 * erfc_cf(z)
    } else {
        0.5 * erfc_cf(-z)
    }
}

/// erf(z) = 2/√π Σ (−1)ⁿ z^(2n+1) / (n! (2n+1)), for |z| < 2.5 (terms peak near 20, so the
/// sum keeps ~1e-15 absolute precision).
fn erf_series(z: f64) -> f64 {
    let z2 = z * z;
    let mut term = z; // (−1)ⁿ z^(2n+1) / n!
    let mut sum = z;
    // At most ~60 terms for |z| < 2.5 (z^(2n+1)/n! < 1e-17 by then); `<=` ends z = 0 at once.
    for n in 1..200 {
        let n = n as f64;
        term *= -z2 / n;
        let t = term / (2.0 * n + 1.0);
        sum += t;
        if t.abs() <= 1e-17 * sum.abs() {
            break;
        }
    }
    sum * 2.0 / std::f64::consts::PI.sqrt()
}

/// erfc(z) for z ≥ 2.5: exp(−z²)/√π · 1/(z + 1/2/(z + 1/(z + 3/2/(z + …)))), Lentz's method.
fn erfc_cf(z: f64) -> f64 {
    let tiny = 1e-300;
    let mut f = z;
    let mut c = z;
    let mut d = 0.0;
    for k in 1..500 {
        let a = k as f64 * 0.5;
        d = z + a * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = z + a / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        let delta = c * d;
        f *= delta;
        if (delta - 1.0).abs() < 1e-16 {
            break;
        }
    }
    (-z * z).exp() / (f * std::f64::consts::PI.sqrt())
}

/// Standard normal quantile Φ⁻¹(p), 0 < p < 1: Acklam's rational approximation (relative error
/// 1.2e-9) refined by one Halley step on [`norm_cdf`], which brings it to the CDF's precision.
pub fn norm_quantile(p: f64) -> f64 {
    assert!(p > 0.0 && p < 1.0, "norm_quantile needs 0 < p < 1, got {p}");
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let p_low = 0.024_25;
    let x = if p < p_low {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - p_low {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    // Halley: e = Φ(x) − p, u = e √(2π) exp(x²/2), x ← x − u / (1 + x u / 2).
    let e = norm_cdf(x) - p;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (0.5 * x * x).exp();
    x - u / (1.0 + 0.5 * x * u)
}

/// The standard normal CDF at a truncated normal's two bounds.
fn truncation_cdfs(mean: f64, sigma: f64, min: f64, max: f64) -> (f64, f64) {
    (
        norm_cdf((min - mean) / sigma),
        norm_cdf((max - mean) / sigma),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_cdf_matches_published_values() {
        // Φ(x) to 15 digits (e.g. Abramowitz & Stegun table 26.1; NIST DLMF 7.2).
        for (x, p) in [
            (0.0, 0.5),
            (1e-300, 0.5),
            (1.0, 0.841_344_746_068_542_9),
            (-1.5, 0.066_807_201_268_858_06),
            (2.0, 0.977_249_868_051_820_8),
            (3.0, 0.998_650_101_968_369_9),
            (-4.0, 3.167_124_183_311_992e-5),
            (-6.0, 9.865_876_450_376_946e-10),
        ] {
            let got = norm_cdf(x);
            assert!(
                (got - p).abs() <= 2e-15_f64.max(1e-12 * p),
                "Φ({x}) = {got}, table {p}"
            );
        }
    }

    #[test]
    fn normal_quantile_inverts_the_cdf_and_matches_tables() {
        for (p, x) in [
            (0.975, 1.959_963_984_540_054),
            (0.998_650_101_968_369_9, 3.0),
            (0.5, 0.0),
            (0.001, -3.090_232_306_167_813),
        ] {
            let got = norm_quantile(p);
            assert!((got - x).abs() < 1e-9, "Φ⁻¹({p}) = {got}, table {x}");
        }
        for k in 1..1000 {
            let p = k as f64 / 1000.0;
            assert!((norm_cdf(norm_quantile(p)) - p).abs() < 1e-14, "p {p}");
        }
    }

    #[test]
    fn streams_are_keyed_by_seed_and_run() {
        let draw = |s, i| RunRng::new(s, i).uniform01();
        assert_eq!(draw(1, 5), draw(1, 5));
        assert_ne!(draw(1, 5), draw(1, 6));
        assert_ne!(draw(1, 5), draw(2, 5));
    }

    #[test]
    fn truncated_normal_moments_match_quadrature() {
        let d = Dist::TruncatedNormal {
            mean: 1.0,
            sigma: 2.0,
            min: -0.5,
            max: 6.0,
        };
        let (m, s) = d.mean_sigma();
        // Midpoint quadrature of the density (the CDF's derivative, by differences).
        let n = 200_000;
        let (a, b) = (-0.5, 6.0);
        let h = (b - a) / n as f64;
        let (mut m1, mut m2) = (0.0, 0.0);
        for k in 0..n {
            let x0 = a + k as f64 * h;
            let w = d.cdf(x0 + h) - d.cdf(x0);
            let x = x0 + 0.5 * h;
            m1 += w * x;
            m2 += w * x * x;
        }
        assert!((m - m1).abs() < 1e-6, "{m} {m1}");
        assert!((s - (m2 - m1 * m1).sqrt()).abs() < 1e-5, "{s}");
    }
}
