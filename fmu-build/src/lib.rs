//! Packaging of the FMU: `binaries/linux64/SixDof.so`, `modelDescription.xml` and
//! `resources/` (the run-time data files of `data/` and the case files of `cases/`).
//!
//! [`package`] is plain file work (also used by the integration tests, which include
//! `package.rs` directly and package the cdylib that `cargo test` just built); the binary
//! `fmu-build` first builds the cdylib with cargo.

mod package;
pub use package::*;
