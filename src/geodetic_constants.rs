//! Earth shape and rotation constants of the NESC cases.

/// WGS-84 semi-major axis, m.
pub const WGS84_A_M: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// Earth rotation rate used by the reference for the co-rotating atmosphere, rad/s.
pub const EARTH_ROTATION_RAD_S: f64 = 7.292_115_146_706_388e-5;
