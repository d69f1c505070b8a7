//! IAU-1976/1980 Earth orientation (precession, nutation, sidereal rotation). Work in progress.
