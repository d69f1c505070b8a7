//! Independent references: what the models and the whole runs are checked against.
//!
//! * [`refdata`]: reader of the reference simulation's logged rows (`tests/data/RUN_*`).
//! * [`analytic`]: closed-form solutions (two-body Kepler orbit, linear libration periods).
//!
//! Both the model tests (in `frames`, `environment`) and `verify` use them, so they sit below
//! every model. May import only [`crate::math`]; never a model, the simulation, FMI or `verify`
//! (a reference that used the code it checks would not be independent).

pub mod analytic;
pub mod refdata;
