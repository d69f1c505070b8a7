//! The simulation core: a scenario in, output rows out.
//!
//! * [`scenario`]: the scenario description (TOML) and the embedded NESC case library.
//! * [`simulation`]: composes the models a scenario names and integrates the 6-DOF state.
//! * [`dynamics`]: rigid-body state and equations of motion.
//! * [`integrator`]: RK4 and Gragg–Bulirsch–Stoer.
//! * [`outputs`]: the output quantities of a row and their column table (CSV).
//!
//! May import everything below: [`crate::math`], [`crate::reference`], [`crate::frames`],
//! [`crate::environment`]; never FMI ([`crate::fmi2`]) or [`crate::verify`].

pub mod dynamics;
pub mod integrator;
pub mod outputs;
pub mod scenario;
pub mod simulation;
