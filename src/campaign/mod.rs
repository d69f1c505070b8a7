//! Monte Carlo dispersion campaigns (issue 18): one plan, executed in-process or by the Dask
//! script through `SixDof.fmu`, identical per run.
//!
//! * [`dist`]: the distributions of the dispersion file and the per-run random stream
//!   (ChaCha20 keyed by (seed, run index)).
//! * [`dispersion`]: the dispersion file (TOML schema, documented there) and the plan
//!   (`PLAN.json`) of absolute FMU parameter values per run.
//! * [`executor`]: the in-process executor: every run drives the FMU's
//!   [`crate::fmi2::instance::Instance`] through the calls a master makes, on a rayon pool.
//! * [`results`]: the results directory (Parquet/CSV time series, `status.json`, the per-run
//!   table of [`results::reduce`]).
//! * [`stats`]: sampling statistics and the reference distributions of the tests.
//! * [`report`]: the `report.html` page.
//!
//! Layer: on top of [`crate::fmi2`] (same layer as [`crate::verify`], whose plots it uses).

pub mod dispersion;
pub mod dist;
pub mod executor;
pub mod report;
pub mod results;
pub mod stats;
