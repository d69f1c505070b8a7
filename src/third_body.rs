//! Third-body gravitational perturbation. Work in progress.
