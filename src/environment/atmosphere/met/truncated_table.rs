//! The truncated MET cell's integral as a two-dimensional Chebyshev series in (T∞, z).
//!
//! Why: with the whole cells from [`super::cell_table`], the cell containing the altitude is
//! the only quadrature left at each evaluation: six nodes, each an arctangent of the profile
//! and a division, plus the nodes' own square roots and divisions. Its integral
//! F(T∞, z) = ∫ g/T dz from the cell's base to `z` (the cell's Gauss–Legendre rule on that
//! interval, the model's definition) is smooth in both, so here it is one tensor-product
//! Chebyshev series per patch: a piece of the whole-cell table's T∞ grid times a sub-piece of
//! the cell in z. The series represents F / (z − base), the rule's mean of g/T, which stays
//! regular as z reaches the base.
//!
//! Accuracy: the series interpolate the quadrature at the Chebyshev points of each patch; the
//! tests check ≤ 1e-14 relative against the quadrature at 50 000 random points and the
//! sub-piece edges (measured maximum 3.3e-15 in every cell), the quadrature's own rounding
//! level. The cells below 160 km keep the
//! quadrature: there the profile's d^2.5 term at Z_X = 125 km slows the series' convergence.
//! Patches are fitted when first used (120 quadratures, ≈ 40 µs each); a run touches a few.

use std::sync::OnceLock;

use super::cell_table::{DEGREE, PIECES, PIECE_K, T_LO};
use super::{gravity, CellNodes, Profile, CELL_EDGES, CELL_ORDER};
use crate::math;

/// Sub-pieces of equal width per cell in z (0: the cell keeps the quadrature). Widths 10,
/// 12.5, 25, 50 and 200 km from 160 km up: each sub-piece's series in z then falls to the
/// quadrature's rounding (≈ 2e-15) by degree [`Z_DEGREE`].
const SUB_PIECES: [usize; 8] = [0, 0, 0, 4, 8, 8, 20, 5];

/// Degree of the series in z.
const Z_DEGREE: usize = 11;
const Z_POINTS: usize = Z_DEGREE + 1;
/// Lane vectors holding the z-series' coefficients ([`math::clenshaw_lanes`] layout).
const Z_VECTORS: usize = Z_POINTS / 4;

/// One patch: vector `v`, row `k`, lane `l` holds the coefficient of T_k(x_T) T_{4v+l}(x_z).
type Patch = [[[f64; 4]; DEGREE + 1]; Z_VECTORS];

/// First patch-row index of each cell (cells without sub-pieces take none).
const fn first_rows() -> [usize; 9] {
    let mut rows = [0; 9];
    let mut i = 0;
    while i < 8 {
        rows[i + 1] = rows[i] + SUB_PIECES[i];
        i += 1;
    }
    rows
}
const FIRST_ROW: [usize; 9] = first_rows();

fn patches() -> &'static [OnceLock<Patch>] {
    static PATCHES: OnceLock<Vec<OnceLock<Patch>>> = OnceLock::new();
    PATCHES.get_or_init(|| {
        (0..FIRST_ROW[8] * PIECES)
            .map(|_| OnceLock::new())
            .collect()
    })
}

/// The quadrature ∫ g/T dz of cell `cell` from its base to `z` (what the table represents).
fn quadrature(cell: usize, t_inf: f64, z: f64) -> f64 {
    CellNodes::new(CELL_ORDER[cell], CELL_EDGES[cell], z, gravity).integrate(&Profile::new(t_inf))
}

fn fit(cell: usize, sub: usize, piece: usize) -> Patch {
    let t_centre = T_LO + (piece as f64 + 0.5) * PIECE_K;
    let width = (CELL_EDGES[cell + 1] - CELL_EDGES[cell]) / SUB_PIECES[cell] as f64;
    let z_centre = CELL_EDGES[cell] + (sub as f64 + 0.5) * width;
    // Tensor-product interpolation as nested one-dimensional ones: at each T∞ point the
    // z-series' coefficients, then each coefficient as a series in T∞.
    let c: [[f64; DEGREE + 1]; Z_POINTS] = math::chebyshev_interpolate(|x_t| {
        let t_inf = t_centre + 0.5 * PIECE_K * x_t;
        let cz: [[f64; Z_POINTS]; 1] = math::chebyshev_interpolate(|x_z| {
            let z = z_centre + 0.5 * width * x_z;
            [quadrature(cell, t_inf, z) / (z - CELL_EDGES[cell])]
        });
        cz[0]
    });
    std::array::from_fn(|v| std::array::from_fn(|k| std::array::from_fn(|l| c[4 * v + l][k])))
}

/// ∫ g/T dz of cell `cell` from its base to `z` (base < z < top) at `t_inf`, or `None` where
/// the table has no value (the cell keeps the quadrature, or T∞ is outside the T∞ grid).
#[inline]
pub(super) fn truncated_cell(cell: usize, t_inf: f64, z: f64) -> Option<f64> {
    if SUB_PIECES[cell] == 0 {
        return None;
    }
    let u = (t_inf - T_LO) / PIECE_K;
    // Also false for NaN.
    if !(0.0..=PIECES as f64).contains(&u) {
        return None;
    }
    let piece = (u as usize).min(PIECES - 1);
    let x_t = 2.0 * (u - piece as f64) - 1.0;
    let lo = CELL_EDGES[cell];
    let subs = SUB_PIECES[cell];
    let w = (z - lo) / ((CELL_EDGES[cell + 1] - lo) / subs as f64);
    let sub = (w as usize).min(subs - 1);
    let x_z = 2.0 * (w - sub as f64) - 1.0;
    // The z-series' polynomials depend on the altitude alone, so they are ready before T∞ is
    // (a Clenshaw sum in z would start only when the T∞ series have given its coefficients).
    let t_z = z_basis(x_z);
    let patch =
        patches()[(FIRST_ROW[cell] + sub) * PIECES + piece].get_or_init(|| fit(cell, sub, piece));
    let rows: [&[[f64; 4]]; Z_VECTORS] = std::array::from_fn(|v| &patch[v][..]);
    let b = math::clenshaw_lanes_best(rows, [x_t; Z_VECTORS]);
    Some((z - lo) * z_sum(&b, &t_z))
}

/// T_0(x) … T_{Z_DEGREE}(x) by the three-term recurrence, in the coefficients' lane layout.
#[inline]
fn z_basis(x: f64) -> [[f64; 4]; Z_VECTORS] {
    let two_x = 2.0 * x;
    let mut t = [0.0; Z_POINTS];
    (t[0], t[1]) = (1.0, x);
    for k in 2..Z_POINTS {
        t[k] = two_x * t[k - 1] - t[k - 2];
    }
    std::array::from_fn(|v| std::array::from_fn(|l| t[4 * v + l]))
}

/// Σ_j c_j T_j(x_z) with the coefficients `c` (from the T∞ series) and the polynomials `t`:
/// per lane, then the lanes pairwise (the degree-0 term in lane 0, summed with the smaller
/// terms of degrees 4 and 8 first).
#[inline]
fn z_sum(c: &[[f64; 4]; Z_VECTORS], t: &[[f64; 4]; Z_VECTORS]) -> f64 {
    let lane = |l: usize| c[0][l] * t[0][l] + (c[1][l] * t[1][l] + c[2][l] * t[2][l]);
    (lane(0) + lane(1)) + (lane(2) + lane(3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_reproduces_the_quadrature_to_its_rounding() {
        // Random (T∞, z) over the whole T∞ grid in every tabulated cell, plus z at the
        // sub-piece edges and a hair above each cell's base.
        let t_hi = T_LO + PIECES as f64 * PIECE_K;
        let mut rng = math::TestRng::new(0x7a61_e0c5);
        let mut worst = [(0.0f64, 0.0, 0.0); 8];
        for cell in (0..8).filter(|&c| SUB_PIECES[c] > 0) {
            let (lo, hi) = (CELL_EDGES[cell], CELL_EDGES[cell + 1]);
            let width = (hi - lo) / SUB_PIECES[cell] as f64;
            let mut zs: Vec<f64> = (0..10_000)
                .map(|_| lo + (hi - lo) * rng.uniform())
                .collect();
            for s in 1..SUB_PIECES[cell] {
                let e = lo + s as f64 * width;
                zs.extend([
                    f64::from_bits(e.to_bits() - 1),
                    e,
                    f64::from_bits(e.to_bits() + 1),
                ]);
            }
            zs.extend([lo + 1e-9, lo + 1e-3, f64::from_bits(hi.to_bits() - 1)]);
            for z in zs.into_iter().filter(|&z| lo < z && z < hi) {
                let t_inf = T_LO + (t_hi - T_LO) * rng.uniform();
                let got = truncated_cell(cell, t_inf, z).expect("inside the table");
                let want = quadrature(cell, t_inf, z);
                let rel = ((got - want) / want).abs();
                if rel > worst[cell].0 {
                    worst[cell] = (rel, t_inf, z);
                }
            }
        }
        for (cell, (rel, t, z)) in worst.iter().enumerate() {
            println!("cell {cell}: {rel:e} relative at T∞ {t} K, z {z} km");
            assert!(
                *rel <= 1e-14,
                "cell {cell}: {rel:e} relative at T∞ {t} K, z {z} km"
            );
        }
    }

    #[test]
    fn outside_the_table_there_is_no_value() {
        let t_hi = T_LO + PIECES as f64 * PIECE_K;
        for t in [f64::NAN, f64::INFINITY, T_LO - 1e-9, t_hi + 1e-9, 0.0] {
            assert!(truncated_cell(5, t, 400.0).is_none(), "T∞ {t}");
        }
        for (cell, lo) in CELL_EDGES[..3].iter().enumerate() {
            assert!(truncated_cell(cell, 1000.0, lo + 1.0).is_none());
        }
        assert!(
            truncated_cell(5, T_LO, 400.0).is_some() && truncated_cell(5, t_hi, 400.0).is_some()
        );
    }

    #[test]
    fn vector_and_portable_evaluations_agree_bit_for_bit() {
        for k in 0..=499 {
            let t_inf = T_LO + PIECES as f64 * PIECE_K * k as f64 / 499.0;
            let z = 300.0 + 200.0 * ((k as f64 * 0.618_033_988_749_895).fract());
            let got = truncated_cell(5, t_inf, z).unwrap();
            let u = (t_inf - T_LO) / PIECE_K;
            let piece = (u as usize).min(PIECES - 1);
            let x_t = 2.0 * (u - piece as f64) - 1.0;
            let w = (z - 300.0) / 25.0;
            let sub = (w as usize).min(7);
            let x_z = 2.0 * (w - sub as f64) - 1.0;
            let patch = patches()[(FIRST_ROW[5] + sub) * PIECES + piece]
                .get()
                .unwrap();
            let rows: [&[[f64; 4]]; Z_VECTORS] = std::array::from_fn(|v| &patch[v][..]);
            let b = math::clenshaw_lanes(rows, [x_t; Z_VECTORS]);
            let portable = (z - 300.0) * z_sum(&b, &z_basis(x_z));
            assert_eq!(got.to_bits(), portable.to_bits(), "T∞ {t_inf}, z {z}");
        }
    }
}
