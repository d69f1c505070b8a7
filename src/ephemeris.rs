//! JPL DE405/DE421 ephemeris reader. Work in progress.
