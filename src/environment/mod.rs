//! The environment: physical models as pure functions of state and time.
//!
//! * [`gravity`]: spherical-harmonic fields (ICGEM loader, evaluator, gradient tensor).
//! * [`atmosphere`]: MET and constant-density atmospheres.
//! * [`ephemeris`]: JPL DE405/DE421/DE440 Sun and Moon positions (the compact format).
//! * [`spice`]: SPICE kernels (SPK, binary PCK, meta-kernels): Sun, Earth, Moon, lunar PA frame.
//! * [`third_body`]: third-body perturbing acceleration.
//! * [`drag`]: ballistic drag in a co-rotating atmosphere.
//! * [`gravity_torque`]: gravity-gradient torque.
//!
//! A model takes what it needs as arguments (positions, times, parameters), not a scenario.
//! May import [`crate::math`], [`crate::reference`] and [`crate::frames`], and each other; never
//! the simulation core ([`crate::sim`]), FMI or `verify`.

pub mod atmosphere;
pub mod drag;
pub mod ephemeris;
pub mod gravity;
pub mod gravity_torque;
pub mod spice;
pub mod third_body;
