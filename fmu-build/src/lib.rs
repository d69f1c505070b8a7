//! Building and packaging the FMUs: `SixDof.fmu` (`binaries/<platform>/SixDof.<so|dll|dylib>`,
//! `modelDescription.xml` and `resources/`: the run-time data files of `data/` and the case
//! files of `cases/`) and `GncController.fmu` (the example controller: library and model
//! description only).
//!
//! [`toolchain`] builds this machine's libraries (linux64: against glibc 2.17 with
//! cargo-zigbuild), [`binary`] checks each binary against its FMI platform and the model
//! description (and the linux64 ones against the glibc 2.17 baseline), [`package`] writes the
//! archive, [`assemble`] does all of it for both FMUs; [`ssp`] writes
//! `target/fmu/ClosedLoop.ssp`, the closed loop of the two FMUs as an SSP 1.0 package. The integration tests include this file
//! with `#[path]` (the modules name each other through `super::`), so they build, check and
//! run exactly the FMUs `fmu-build` ships.

#[path = "assemble.rs"]
pub mod assemble;
#[path = "binary.rs"]
pub mod binary;
#[path = "package.rs"]
pub mod package;
#[path = "ssp.rs"]
pub mod ssp;
#[path = "toolchain.rs"]
pub mod toolchain;
