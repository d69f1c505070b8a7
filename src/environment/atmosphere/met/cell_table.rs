//! The whole MET cells' integrals as Chebyshev series in T∞.
//!
//! Why: a whole cell's ∫ g/T dz (and the barometric cell's ∫ M g/T dz) depends on the
//! evaluation only through the exospheric temperature, yet the quadrature takes an arctangent
//! and a division at each of its nodes: at the station's altitudes 27 of the 33 nodes of a step
//! lie in whole cells. Here each whole cell is one piecewise Chebyshev series in T∞, fitted at
//! start-up to the quadrature itself, so the model stays the cells' Gauss–Legendre rules and only
//! the cell containing the altitude is left (to `super::truncated_table`, or integrated).
//!
//! Accuracy: interpolation at the Chebyshev points of [`PIECES`] pieces of [`PIECE_K`] K each,
//! degree [`DEGREE`], reproduces the quadrature to its own rounding level — the tests check ≤
//! 1e-14 relative for every cell at 40 000 temperatures; the measured maximum is 2.4e-15.
//! Outside [`T_LO`, `T_LO` + `PIECES`·`PIECE_K`] (or for a non-finite T∞) there is no table value
//! and the caller integrates every cell.

use std::sync::OnceLock;

use super::{cell_nodes, Profile};
use crate::math;

/// Lowest tabulated exospheric temperature, K (T∞ stays above ≈ 590 K for any F10.7 ≥ 65; a
/// lower one, which MET's input ranges allow, takes the quadrature).
pub(super) const T_LO: f64 = 500.0;
/// Width of one piece of the table, K.
pub(super) const PIECE_K: f64 = 62.5;
/// Number of pieces: T∞ up to 3 000 K (a strong storm's).
pub(super) const PIECES: usize = 40;
/// Degree of each piece's series (from the accuracy test: degree 8 only reaches 3.4e-14, at the
/// cool end, where T∞'s effect on the profile is steepest). Narrow pieces keep the degree, and
/// so the evaluation, small; one piece (960 bytes) is all a run touches for a while.
pub(super) const DEGREE: usize = 9;

/// The eight cells' series of one piece in [`math::clenshaw_lanes`]'s lane layout: vector
/// `i / 4`, lane `i % 4` holds cell `i`.
type Piece = [[[f64; 4]; DEGREE + 1]; 2];

struct Table {
    pieces: Vec<Piece>,
}

/// The quadrature of all eight whole cells at `t_inf` (the values the table is fitted to).
pub(super) fn quadrature(t_inf: f64) -> [f64; 8] {
    let p = Profile::new(t_inf);
    cell_nodes().map(|c| c.integrate(&p))
}

fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        let pieces = (0..PIECES)
            .map(|p| {
                let centre = T_LO + (p as f64 + 0.5) * PIECE_K;
                let c: [[f64; DEGREE + 1]; 8] =
                    math::chebyshev_interpolate(|x| quadrature(centre + 0.5 * PIECE_K * x));
                let piece: Piece = std::array::from_fn(|v| {
                    std::array::from_fn(|k| std::array::from_fn(|l| c[4 * v + l][k]))
                });
                piece
            })
            .collect();
        Table { pieces }
    })
}

/// The eight whole cells' integrals at `t_inf` from the table (cell 0 the barometric
/// ∫ M g/T dz, cells 1–7 ∫ g/T dz), or `None` where it has no value.
#[inline]
pub(super) fn whole_cells(t_inf: f64) -> Option<[f64; 8]> {
    let u = (t_inf - T_LO) / PIECE_K;
    // Also false for NaN.
    if !(0.0..=PIECES as f64).contains(&u) {
        return None;
    }
    let p = (u as usize).min(PIECES - 1);
    let x = 2.0 * (u - p as f64) - 1.0;
    let t = table();
    let piece = &t.pieces[p];
    let c = [&piece[0][..], &piece[1][..]];
    let v = math::clenshaw_lanes_best(c, [x; 2]);
    Some(std::array::from_fn(|i| v[i / 4][i % 4]))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Worst relative difference of the table from the quadrature per cell over `n` temperatures
    /// spread over the table (with the piece edges), and where.
    fn worst(n: usize) -> [(f64, f64); 8] {
        let t_hi = T_LO + PIECES as f64 * PIECE_K;
        let mut temps: Vec<f64> = (0..=n)
            .map(|k| T_LO + (t_hi - T_LO) * k as f64 / n as f64)
            .collect();
        // Irregular points too (a golden-ratio sequence), and the ulps around each piece edge.
        temps.extend(
            (0..n).map(|k| T_LO + (t_hi - T_LO) * (k as f64 * 0.618_033_988_749_895).fract()),
        );
        for p in 0..=PIECES {
            let e = T_LO + p as f64 * PIECE_K;
            temps.extend([
                f64::from_bits(e.to_bits() - 1),
                e,
                f64::from_bits(e.to_bits() + 1),
            ]);
        }
        let mut w = [(0.0, 0.0); 8];
        for t in temps.into_iter().filter(|t| (T_LO..=t_hi).contains(t)) {
            let got = whole_cells(t).expect("inside the table");
            let want = quadrature(t);
            for i in 0..8 {
                let rel = ((got[i] - want[i]) / want[i]).abs();
                if rel > w[i].0 {
                    w[i] = (rel, t);
                }
            }
        }
        w
    }

    #[test]
    fn table_reproduces_the_quadrature_to_its_rounding() {
        // Measured: ≤ 2.4e-15 relative in every cell; the quadrature's own rounding noise as
        // T∞ varies is of that size.
        let w = worst(20_000);
        for (i, (rel, t)) in w.iter().enumerate() {
            assert!(*rel <= 1e-14, "cell {i}: {rel:e} relative at T∞ {t} K");
        }
    }

    #[test]
    fn outside_the_table_there_is_no_value() {
        let t_hi = T_LO + PIECES as f64 * PIECE_K;
        for t in [
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            T_LO - 1e-9,
            t_hi + 1e-9,
            0.0,
            -1000.0,
        ] {
            assert!(whole_cells(t).is_none(), "T∞ {t}");
        }
        assert!(whole_cells(T_LO).is_some() && whole_cells(t_hi).is_some());
    }

    #[test]
    fn vector_and_portable_evaluations_agree_bit_for_bit() {
        // The table's AVX evaluation must be the portable one's operations (runs give the same
        // bits on every host).
        let t = table();
        for k in 0..=997 {
            let t_inf = T_LO + PIECES as f64 * PIECE_K * k as f64 / 997.0;
            let u = (t_inf - T_LO) / PIECE_K;
            let p = (u as usize).min(PIECES - 1);
            let x = 2.0 * (u - p as f64) - 1.0;
            let piece = &t.pieces[p];
            let c = [&piece[0][..], &piece[1][..]];
            let portable = math::clenshaw_lanes(c, [x; 2]);
            let got = whole_cells(t_inf).unwrap();
            for i in 0..8 {
                assert_eq!(
                    got[i].to_bits(),
                    portable[i / 4][i % 4].to_bits(),
                    "u {u}, cell {i}"
                );
            }
        }
    }
}
