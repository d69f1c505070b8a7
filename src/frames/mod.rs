//! Frames and time: how coordinates and instants are expressed.
//!
//! * [`time`]: time scales (UTC, TAI, TT, TDB, UT1) and calendar dates.
//! * [`earth_orientation`]: J2000 ↔ Earth-fixed (precession, nutation, sidereal rotation,
//!   polar motion) with the reference's scheduling.
//! * [`geodetic`]: Earth-fixed Cartesian ↔ geodetic coordinates on an ellipsoid.
//! * [`attitude`]: LVLH frame, Euler sequences, attitude initialisation.
//! * [`moon_orientation`]: MI → the Moon's principal axes from the DE421 libration angles.
//! * [`chebyshev_file`]: the compact Chebyshev record container of the libration angles and of
//!   the ephemeris (`environment::ephemeris` reads it from here, the lower of the two layers).
//!
//! May import [`crate::math`], [`crate::limits`] (bounded reads) and [`crate::reference`]
//! (the latter in tests); never the environment models, the simulation, FMI or `verify`.

pub mod attitude;
pub mod chebyshev_file;
pub mod earth_orientation;
pub mod geodetic;
pub mod moon_orientation;
pub mod time;
