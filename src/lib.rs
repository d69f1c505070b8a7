//! `sixdof`: a verified 6-DOF spacecraft dynamics simulation of the NESC orbital check cases.
//!
//! One module per physical model, each a plain function of state and time; [`simulation`]
//! composes them from a [`scenario`]; [`fmi2`] is a thin FMI 2.0 co-simulation layer that owns
//! no physics.

pub mod atmosphere;
pub mod drag;
pub mod ephemeris;
pub mod geodetic;
pub mod gravity;
pub mod math;
pub mod rnp;
pub mod third_body;
pub mod time;
