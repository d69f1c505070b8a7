//! Spherical-harmonic gravity as pure functions of the Earth-fixed position.
//!
//! * [`icgem`]: loader for ICGEM `.gfc` files into a [`GravityField`] (fully normalised
//!   coefficients, header constants, line-numbered errors). The fields ship in `data/`
//!   (GGM05C, GEM-T1, EGM2008 to degree 120); the small GEM-T1 36×36 is also embedded, for
//!   tests: [`GravityField::gemt1`].
//! * [`harmonics`]: [`SphericalHarmonicGravity`], a precomputed, allocation-free evaluator of the
//!   potential, acceleration and gravity-gradient tensor (Pines' non-singular formulation).
//! * [`row_check`]: a field evaluated at the reference simulation's logged rows (the residual
//!   `sixdof verify` and the tests report).
//!
//! # Which field, GM, radius and tide system the reference used (measured, `reference_check.rs`)
//!
//! * Field: **GGM05C** (`data/earth_GGM05C.gfc`, 360×360), not the GEM-T1 the originating paper
//!   names: the reference's `S_define` sets the GEM-T1 override macro of the GGM02C module but
//!   includes the GGM05C module. GGM05C 8×8 matches every 3B row to 3.4e-12 m/s² (3.9e-14 with
//!   the Earth orientation of the derivative call that produced the row); GEM-T1 8×8 leaves
//!   0.4e-6 … 3.3e-6 m/s².
//! * GM and radius: the field's own (GGM05C: 3.986004415e14 m³/s², 6378136.3 m), as the
//!   reference evaluates any field; GEM-T1's μ would leave 1.2e-7 m/s², WGS-84's radius 2.4e-9.
//!   The simulation takes them from the file (scenario `gravity.gm = "field"`, the default);
//!   [`REFERENCE_GM_M3_S2`] is the same value for the point-mass cases.
//! * Tide system: C̄20 as the file gives it (GGM05C: zero-tide). The reference removes the
//!   permanent tide only together with time-varying coefficient corrections, which the NESC
//!   runs do not have; converting to tide-free would leave ≥ 9.7e-8 m/s². The loader records
//!   the file's `tide_system` ([`GravityField::tide_system`]); nothing converts it.
//! * C̄00 = 1 exactly; harmonics are summed from degree 2 (the reference does the same, and
//!   the loader refuses fields whose C̄00 ≠ 1 or whose degree-1 terms are non-zero). The file's
//!   `gfc 0 0 1.0` line is therefore checked, not used.

pub mod harmonics;
pub mod icgem;
pub mod row_check;

#[cfg(test)]
mod reference_check;
#[cfg(test)]
mod tests;

pub use harmonics::{GravityError, GravitySample, SphericalHarmonicGravity};
pub use icgem::{CoefficientErrors, GfcError, GravityField, TideSystem, GEMT1_GFC};

/// GM the reference used for the Earth, point mass and harmonics alike (see the module docs):
/// |a|·r² of the point-mass rows is constant to 11 digits at this value, and it is GGM05C's
/// header value. The scenario's default `earth.mu_m3_s2`.
pub const REFERENCE_GM_M3_S2: f64 = 3.986004415e14;
