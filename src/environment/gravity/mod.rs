//! Spherical-harmonic gravity as pure functions of the Earth-fixed position.
//!
//! * [`icgem`]: loader for ICGEM `.gfc` files into a [`GravityField`] (fully normalised
//!   coefficients, header constants, line-numbered errors). The shipped GEM-T1 36×36 field is
//!   embedded: [`GravityField::gemt1`].
//! * [`harmonics`]: [`SphericalHarmonicGravity`], a precomputed, allocation-free evaluator of the
//!   potential, acceleration and gravity-gradient tensor (Pines' non-singular formulation).
//!
//! # Which field, GM and C̄00 the reference used (measured, see `reference_check.rs`)
//!
//! * C̄00 = 1 exactly; harmonics are summed from degree 2 (the reference does the same, and
//!   the loader refuses fields whose C̄00 ≠ 1 or whose degree-1 terms are non-zero). The file's
//!   `gfc 0 0 1.0` line is therefore checked, not used.
//! * GM with harmonics on: **3.986004415e14 m³/s²** ([`REFERENCE_GM_M3_S2`]), not the GEM-T1
//!   header's 3.98600436e14. Evidence: against the case 3B rows (8×8), a GRACE field evaluated
//!   with 3.986004415e14 matches to ≤ 1.29e-8 m/s², with 3.98600436e14 only to 1.1e-7 … 1.3e-7 —
//!   the GM difference itself (1.38e-8 relative × 8.7 m/s²).
//! * Field: the 3B rows are **not** GEM-T1. GEM-T1 8×8 leaves 0.4e-6 … 3.3e-6 m/s² (with either
//!   GM), 250× more than GGM02C 8×8. The reference's `S_define` sets the GEM-T1 override macro
//!   of the GGM02C module but includes the GGM05C module, so it ran GGM05C (μ = 3.986004415e14,
//!   R = 6378136.3 m). Matching the reference below ~1e-6 m/s² needs the GGM05C coefficients
//!   (degree ≤ 8 suffices for the cases), which are not shipped; `reference_check` runs the tight
//!   check when `SIXDOF_REFERENCE_GRAVITY_GFC` names such a file.

pub mod harmonics;
pub mod icgem;

#[cfg(test)]
mod reference_check;
#[cfg(test)]
mod tests;

pub use harmonics::{GravityError, GravitySample, SphericalHarmonicGravity};
pub use icgem::{CoefficientErrors, GfcError, GravityField, TideSystem, GEMT1_GFC};

/// GM the reference used for the Earth, point mass and harmonics alike (see the module docs):
/// |a|·r² of the point-mass rows is constant to 11 digits at this value. The scenario's default
/// `earth.mu_m3_s2`.
pub const REFERENCE_GM_M3_S2: f64 = 3.986004415e14;
