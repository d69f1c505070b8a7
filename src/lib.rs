//! `sixdof`: a verified 6-DOF spacecraft dynamics simulation of the NESC orbital check cases.
//!
//! One module per physical model, each a plain function of state and time; [`simulation`]
//! composes them from a [`scenario`]; [`fmi2`] is a thin FMI 2.0 co-simulation layer that owns
//! no physics.

pub mod analytic;
pub mod atmosphere;
pub mod attitude;
pub mod closed_loop;
pub mod drag;
pub mod dynamics;
pub mod ephemeris;
pub mod fmi2;
pub mod fmu_master;
pub mod geodetic;
pub mod gravity;
pub mod gravity_torque;
pub mod integrator;
pub mod math;
pub mod outputs;
pub mod refdata;
pub mod rnp;
pub mod scenario;
pub mod simulation;
pub mod third_body;
pub mod time;
pub mod variables;
pub mod verify;
