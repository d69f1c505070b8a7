//! A field evaluated at the reference simulation's logged rows, without a simulation: the
//! reference's position and total acceleration at a row, and its Earth orientation at the same
//! time (the 6B Earth-orientation rows hold T for every case: same epoch and time scales), give
//! a_J2000 = Tᵀ·a_fixed(T·r) (+ any other modelled acceleration) against the logged one.
//! `sixdof verify` and `reference_check.rs` use it; the findings are in the module [`super`].

use super::SphericalHarmonicGravity;
use crate::frames::earth_orientation::{EarthOrientation, PnCache};
use crate::math::Vec3;
use crate::reference::refdata::{jeod, RefDataError, RefRows};

/// Which J2000 → Earth-fixed matrix a row is evaluated with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RowOrientation {
    /// The row's logged T.
    Logged,
    /// The T of the derivative call that produced the row's acceleration: the last RK4 stage
    /// of the step of `step_s` ending at the row, whose precession–nutation is that of the
    /// step start's scheduled refresh (the row's T is already refreshed). Taken as the logged
    /// T times `earth`'s increment between the two; the t = 0 row (the initial derivative)
    /// keeps the logged T.
    LastStage {
        earth: EarthOrientation,
        step_s: f64,
    },
}

/// The residual at one row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowResidual {
    pub t_s: f64,
    /// |a − a_ref|, m/s², J2000.
    pub residual_m_s2: f64,
    /// |a_ref|, m/s².
    pub accel_m_s2: f64,
}

/// Residual at every row of `state` whose time is also in `rnp` (rows without an
/// Earth-orientation row are skipped); `extra(t, r_j2000)` adds the other modelled
/// accelerations (e.g. third bodies), J2000.
pub fn field_residuals(
    state: &RefRows,
    rnp: &RefRows,
    g: &mut SphericalHarmonicGravity,
    orientation: RowOrientation,
    extra: impl Fn(f64, &Vec3) -> Vec3,
) -> Result<Vec<RowResidual>, RefDataError> {
    let times = state.times()?;
    let rnp_times = rnp.times()?;
    let mut out = Vec::new();
    for (i, &t) in times.iter().enumerate() {
        let Some(j) = rnp_times.iter().position(|&x| x == t) else {
            continue;
        };
        let logged = rnp.mat3(j, jeod::T_PFIX)?;
        let tm = match orientation {
            RowOrientation::LastStage { earth, step_s } if t > 0.0 => {
                let mut cache = PnCache::default();
                let at_row = earth.evaluate(t, &mut cache).t_j2000_to_fixed;
                let in_step = earth
                    .evaluate_in_step(t, t - step_s, &mut cache)
                    .t_j2000_to_fixed;
                in_step * at_row.transpose() * logged
            }
            _ => logged,
        };
        let r = state.vec3(i, jeod::POS)?;
        let a_ref = state.vec3(i, jeod::ACCEL)?;
        let a = tm.transpose() * g.acceleration(&(tm * r)) + extra(t, &r);
        out.push(RowResidual {
            t_s: t,
            residual_m_s2: (a - a_ref).norm(),
            accel_m_s2: a_ref.norm(),
        });
    }
    Ok(out)
}

/// The largest residual (0 for no rows).
pub fn max_residual(res: &[RowResidual]) -> f64 {
    res.iter().map(|x| x.residual_m_s2).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::gravity::GravityField;

    /// A state file without the acceleration columns is an error naming the column and the
    /// file, not a silent skip; rows without an Earth-orientation row are skipped.
    #[test]
    fn missing_columns_are_named_and_unmatched_rows_skipped() {
        let rnp = RefRows::test_file("RUN_6B_rnp_rows.csv");
        let mut state = RefRows::test_file("RUN_3B_state_rows.csv");
        let mut g = SphericalHarmonicGravity::new(&GravityField::gemt1(), 2, 0).unwrap();
        let n = state.rows.len();
        // A row at a time the Earth-orientation file does not have.
        let mut extra_row = state.rows[1].clone();
        let it = state.index("sys.exec.out.time").unwrap();
        extra_row[it] = 61.0;
        state.rows.push(extra_row);
        let res = field_residuals(&state, &rnp, &mut g, RowOrientation::Logged, |_, _| {
            Vec3::zeros()
        })
        .unwrap();
        assert_eq!(res.len(), n);
        let ia = state.index(&format!("{}[1]", jeod::ACCEL)).unwrap();
        state.names[ia] = "renamed".into();
        state.source = "3B.csv".into();
        let err = field_residuals(&state, &rnp, &mut g, RowOrientation::Logged, |_, _| {
            Vec3::zeros()
        })
        .unwrap_err()
        .to_string();
        assert_eq!(err, format!("3B.csv: no column named '{}[1]'", jeod::ACCEL));
    }
}
