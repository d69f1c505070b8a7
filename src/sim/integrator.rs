//! Numerical integrators: classical RK4 at a fixed step (the reference's integrator) and a
//! Gragg–Bulirsch–Stoer extrapolation method with error control for reference-grade runs and
//! integration-error estimates.

use crate::sim::dynamics::StateVec;

/// One classical RK4 step of size `h` from (t, y). Inlined into its caller: the derivative
/// closure is then a direct call (out of line it cost ~45 instructions per step).
#[inline]
pub fn rk4_step<F: FnMut(f64, &StateVec) -> StateVec>(
    f: &mut F,
    t: f64,
    y: &StateVec,
    h: f64,
) -> StateVec {
    let h2 = 0.5 * h;
    let k1 = f(t, y);
    let k2 = f(t + h2, &(y + k1 * h2));
    let k3 = f(t + h2, &(y + k2 * h2));
    let k4 = f(t + h, &(y + k3 * h));
    y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0)
}

/// Gragg–Bulirsch–Stoer extrapolation integrator.
///
/// Each macro-step H runs the modified midpoint rule with n = 2, 4, 6, … sub-steps and
/// extrapolates the results to h → 0 (Aitken–Neville in h², since the midpoint rule's error
/// expansion is even). Column j of the tableau is of order 2(j+1); the difference between the
/// last two entries of a row is the error estimate. The step is accepted at the first column
/// whose scaled error is ≤ 1, and the next H follows from that column's error and order.
#[derive(Debug, Clone)]
pub struct BulirschStoer {
    pub rel_tol: f64,
    pub abs_tol: f64,
    /// Largest macro-step allowed, s.
    pub h_max: f64,
    /// Accepted and rejected macro-steps, derivative evaluations (for reports).
    pub accepted: u64,
    pub rejected: u64,
    pub evaluations: u64,
}

const SEQ: [usize; 9] = [2, 4, 6, 8, 10, 12, 14, 16, 18];

impl BulirschStoer {
    pub fn new(rel_tol: f64, abs_tol: f64, h_max: f64) -> Self {
        Self {
            rel_tol,
            abs_tol,
            h_max,
            accepted: 0,
            rejected: 0,
            evaluations: 0,
        }
    }

    /// Modified midpoint rule over `big_h` with `n` sub-steps, returning the *increment*
    /// z_n − y. Working with increments (small numbers) instead of states keeps the rounding
    /// of every sub-step and of the extrapolation far below one ulp of the state; the state
    /// itself is rounded once per macro-step.
    fn midpoint<F: FnMut(f64, &StateVec) -> StateVec>(
        &mut self,
        f: &mut F,
        t: f64,
        y: &StateVec,
        f0: &StateVec,
        big_h: f64,
        n: usize,
    ) -> StateVec {
        let h = big_h / n as f64;
        let mut d0 = StateVec::zeros();
        let mut d1 = f0 * h;
        for m in 1..n {
            let d2 = d0 + f(t + m as f64 * h, &(y + d1)) * (2.0 * h);
            d0 = d1;
            d1 = d2;
        }
        let fend = f(t + big_h, &(y + d1));
        self.evaluations += n as u64;
        (d0 + d1 + fend * h) * 0.5
    }

    /// Attempts macro-steps from (t, y) until one of size ≤ `h_try` (and not past `t_end`) is
    /// accepted. Returns (t_new, y_new, suggested next step), or an error when the step size
    /// underflows (a non-finite derivative, an unreachable tolerance).
    pub fn step<F: FnMut(f64, &StateVec) -> StateVec>(
        &mut self,
        f: &mut F,
        t: f64,
        y: &StateVec,
        h_try: f64,
        t_end: f64,
    ) -> Result<(f64, StateVec, f64), String> {
        let mut big_h = h_try.min(self.h_max).min(t_end - t);
        let f0 = f(t, y);
        self.evaluations += 1;
        loop {
            let mut table: [StateVec; SEQ.len()] = [StateVec::zeros(); SEQ.len()];
            let mut accepted: Option<(StateVec, f64, usize)> = None;
            let mut last_err = f64::INFINITY;
            for j in 0..SEQ.len() {
                // Row j of the Aitken–Neville tableau, computed in place.
                let mut row = [StateVec::zeros(); SEQ.len()];
                row[0] = self.midpoint(f, t, y, &f0, big_h, SEQ[j]);
                for k in 1..=j {
                    let ratio = (SEQ[j] as f64 / SEQ[j - k] as f64).powi(2) - 1.0;
                    row[k] = row[k - 1] + (row[k - 1] - table[k - 1]) / ratio;
                }
                if j >= 2 {
                    let err = self.scaled_error(y, &(y + row[j]), &(y + row[j - 1]));
                    last_err = err;
                    if err <= 1.0 {
                        accepted = Some((y + row[j], err, j));
                        break;
                    }
                }
                table[..=j].copy_from_slice(&row[..=j]);
            }
            if let Some((y_new, err, j)) = accepted {
                self.accepted += 1;
                let order = (2 * j + 1) as f64;
                let fac = if err == 0.0 {
                    4.0
                } else {
                    (0.94 * (0.65 / err).powf(1.0 / order)).clamp(0.2, 4.0)
                };
                // Converging early means H can grow; converging late means it should shrink.
                let fac = if j + 1 >= SEQ.len() - 1 {
                    fac.min(0.7)
                } else {
                    fac
                };
                return Ok((t + big_h, y_new, (big_h * fac).min(self.h_max)));
            }
            self.rejected += 1;
            let order = (2 * SEQ.len() - 1) as f64;
            big_h *= (0.94 * (0.65 / last_err).powf(1.0 / order)).clamp(0.05, 0.5);
            // NaN fails the comparison too.
            if big_h.is_nan() || big_h <= 1e-12 {
                return Err(format!("Bulirsch–Stoer step size underflow at t = {t} s"));
            }
        }
    }

    fn scaled_error(&self, y: &StateVec, a: &StateVec, b: &StateVec) -> f64 {
        let mut s = 0.0;
        for i in 0..y.len() {
            let sc = self.abs_tol + self.rel_tol * y[i].abs().max(a[i].abs());
            s += ((a[i] - b[i]) / sc).powi(2);
        }
        (s / y.len() as f64).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillators in each pair of components: exact solution known.
    fn osc(_t: f64, y: &StateVec) -> StateVec {
        let mut d = StateVec::zeros();
        for i in 0..6 {
            d[2 * i] = y[2 * i + 1];
            d[2 * i + 1] = -(i as f64 + 1.0) * y[2 * i];
        }
        d
    }

    fn exact(t: f64) -> StateVec {
        let mut y = StateVec::zeros();
        for i in 0..6 {
            let w = (i as f64 + 1.0).sqrt();
            y[2 * i] = (w * t).cos();
            y[2 * i + 1] = -w * (w * t).sin();
        }
        y
    }

    #[test]
    fn rk4_is_fourth_order() {
        let mut f = osc;
        let mut err = |h: f64| {
            let mut y = exact(0.0);
            let n = (2.0 / h).round() as usize;
            for k in 0..n {
                y = rk4_step(&mut f, k as f64 * h, &y, h);
            }
            (y - exact(2.0)).norm()
        };
        let ratio = err(0.02) / err(0.01);
        assert!((ratio - 16.0).abs() < 0.5, "ratio {ratio}");
    }

    #[test]
    fn bulirsch_stoer_meets_tolerance() {
        let mut f = osc;
        let mut bs = BulirschStoer::new(1e-13, 1e-13, 10.0);
        let (mut t, mut y, mut h) = (0.0, exact(0.0), 0.5);
        while t < 20.0 {
            let (t2, y2, h2) = bs.step(&mut f, t, &y, h, 20.0).unwrap();
            t = t2;
            y = y2;
            h = h2;
        }
        assert_eq!(t, 20.0);
        let e = (y - exact(20.0)).amax();
        assert!(e < 1e-11, "error {e}");
        assert!(
            bs.accepted > 5 && bs.accepted < 400,
            "accepted {}",
            bs.accepted
        );
    }
}
