//! Spherical-harmonic gravity. Work in progress.
