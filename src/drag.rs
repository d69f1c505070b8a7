//! Aerodynamic drag. Work in progress.
