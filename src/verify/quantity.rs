//! The plotted quantities of the report and the difference series of a comparison.

use crate::sim::outputs::Outputs;

/// A time series of 3-vectors: (time, vector) per row.
pub type Series = Vec<(f64, [f64; 3])>;

/// Times and per-row 3-vector differences of one quantity (from `vector_differences`).
pub type TimedDiffs = (Vec<f64>, Vec<[f64; 3]>);

/// The plotted quantities (NESC report style), each a 3-vector per row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Position,
    Velocity,
    Acceleration,
    EarthFixedPosition,
    BodyRate,
    EulerLvlh,
}

impl Quantity {
    pub const ALL: [Quantity; 6] = [
        Quantity::Position,
        Quantity::Velocity,
        Quantity::Acceleration,
        Quantity::EarthFixedPosition,
        Quantity::BodyRate,
        Quantity::EulerLvlh,
    ];

    pub fn get(self, o: &Outputs) -> [f64; 3] {
        match self {
            Quantity::Position => o.r_j2000_m,
            Quantity::Velocity => o.v_j2000_m_s,
            Quantity::Acceleration => o.accel_j2000_m_s2,
            Quantity::EarthFixedPosition => o.r_fixed_m,
            Quantity::BodyRate => o.w_body_rad_s,
            Quantity::EulerLvlh => o.euler_lvlh_rad,
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            Quantity::Position => "J2000 position",
            Quantity::Velocity => "J2000 velocity",
            Quantity::Acceleration => "J2000 acceleration",
            Quantity::EarthFixedPosition => "Earth-fixed position",
            Quantity::BodyRate => "body rate wrt J2000",
            Quantity::EulerLvlh => "Euler angles wrt LVLH",
        }
    }

    /// Short id for HTML anchors and file names.
    pub fn id(self) -> &'static str {
        match self {
            Quantity::Position => "position",
            Quantity::Velocity => "velocity",
            Quantity::Acceleration => "acceleration",
            Quantity::EarthFixedPosition => "earth-fixed",
            Quantity::BodyRate => "body-rate",
            Quantity::EulerLvlh => "euler-lvlh",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Position | Quantity::EarthFixedPosition => "m",
            Quantity::Velocity => "m/s",
            Quantity::Acceleration => "m/s²",
            Quantity::BodyRate => "rad/s",
            Quantity::EulerLvlh => "rad",
        }
    }

    pub fn components(self) -> [&'static str; 3] {
        match self {
            Quantity::BodyRate | Quantity::EulerLvlh => ["roll", "pitch", "yaw"],
            _ => ["X", "Y", "Z"],
        }
    }

    pub fn is_angle(self) -> bool {
        self == Quantity::EulerLvlh
    }
}

/// Differences of one quantity (ours − reference) at the reference's times.
#[derive(Debug, Clone)]
pub struct DiffSeries {
    pub quantity: Quantity,
    /// What the run is differenced against.
    pub against: String,
    pub times: Vec<f64>,
    pub diff: Vec<[f64; 3]>,
}

/// The series of one quantity of a run: (time, 3-vector) per row.
pub fn series(rows: &[Outputs], q: Quantity) -> Series {
    rows.iter().map(|o| (o.time_s, q.get(o))).collect()
}
