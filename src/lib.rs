//! `sixdof`: a verified 6-DOF spacecraft dynamics simulation of the NESC orbital check cases.
//!
//! The source is layered, bottom to top in this list: a module imports only from its own layer
//! or one listed before it (`tests/layering.rs` fails on any upward import).
//!
//! * [`math`]: vectors, matrices, quaternions, small numerics (imports nothing of the crate).
//! * [`limits`]: resource limits of a run and bounded reads of regular input files (same
//!   layer as `math`; imports nothing of the crate).
//! * [`reference`](mod@reference): independent references (reference rows, analytic solutions).
//! * [`frames`]: time scales, Earth orientation, geodesy, attitude conventions.
//! * [`environment`]: the physical models (gravity, atmosphere, ephemeris, third body, drag,
//!   gravity torque), plain functions of state and time.
//! * [`sim`]: scenario, simulation, dynamics, integrators, outputs.
//! * [`fmi2`]: the FMI 2.0 face (C API instance, variable table, Rust master, closed loop); it
//!   owns no physics.
//! * [`verify`]: the verification harness (checks, report, plots).
//! * [`campaign`]: Monte Carlo dispersion campaigns (dispersion file, plan, in-process
//!   executor, results, statistics, report); same layer as `verify`.
//!
//! The CLI (`src/main.rs`) sits on top.

pub mod campaign;
pub mod environment;
pub mod fmi2;
pub mod frames;
pub mod limits;
pub mod math;
pub mod reference;
pub mod sim;
pub mod verify;
