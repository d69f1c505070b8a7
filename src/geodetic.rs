//! WGS-84 geodetic conversions. Work in progress.
