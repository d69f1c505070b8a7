//! Packaging of the FMUs: `SixDof.fmu` (`binaries/linux64/SixDof.so`, `modelDescription.xml`
//! and `resources/`: the run-time data files of `data/` and the case files of `cases/`) and
//! `GncController.fmu` (the example controller: library and model description only).
//!
//! [`package_ssp`] writes `target/fmu/ClosedLoop.ssp`, the closed loop of the two FMUs as an
//! SSP 1.0 package ([`closed_loop_ssd`]).
//!
//! [`package`] is plain file work (also used by the integration tests, which include
//! `package.rs` directly and package the cdylibs that `cargo test` just built); the binary
//! `fmu-build` first builds the cdylibs with cargo.

mod package;
mod ssp;
pub use package::*;
pub use ssp::*;
