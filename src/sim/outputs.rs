//! The output quantities of a run and their single column table.
//!
//! [`COLUMNS`] is the one list of output names (NESC check-case variable names, AIAA S-119 style,
//! SI units), units and descriptions: the CSV writer, the FMI variable table and the generated
//! `modelDescription.xml` all read it, so they cannot drift apart.

use std::io::Write;

/// Every output quantity at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Outputs {
    pub time_s: f64,
    pub r_j2000_m: [f64; 3],
    pub v_j2000_m_s: [f64; 3],
    /// Total acceleration of the CoM, J2000.
    pub accel_j2000_m_s2: [f64; 3],
    /// Gravitational part of the acceleration (Earth + third bodies), J2000.
    pub grav_j2000_m_s2: [f64; 3],
    pub r_fixed_m: [f64; 3],
    pub semi_major_axis_m: f64,
    pub gast_rad: f64,
    pub latitude_rad: f64,
    pub longitude_rad: f64,
    pub altitude_m: f64,
    pub density_kg_m3: f64,
    pub temperature_k: f64,
    /// Roll, pitch, yaw of the body relative to LVLH.
    pub euler_lvlh_rad: [f64; 3],
    /// Roll, pitch, yaw of the body relative to J2000.
    pub euler_j2000_rad: [f64; 3],
    pub w_body_rad_s: [f64; 3],
    /// q_eiToBody (s, x, y, z).
    pub q_j2000_to_body: [f64; 4],
    /// UTC, TT and TDB of the row, seconds since J2000 (of each scale).
    pub t_utc_j2000_s: f64,
    pub t_tt_j2000_s: f64,
    pub t_tdb_j2000_s: f64,
    /// `q_j2000_to_body` with the sign that makes W ≥ 0 (the lunar files' convention).
    pub q_inertial_to_body_w_nonneg: [f64; 4],
    /// Body rate wrt the inertial frame, body axes, deg/s.
    pub w_body_deg_s: [f64; 3],
}

/// One output column: name, unit (FMI unit name), description, accessor and its inverse.
pub struct Column {
    pub name: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
    pub get: fn(&Outputs) -> f64,
    /// Writes the column's field (a master rebuilding rows from FMU output values).
    pub set: fn(&mut Outputs, f64),
}

macro_rules! col {
    ($name:literal, $unit:literal, $desc:literal, |$o:ident| $e:expr) => {
        Column {
            name: $name,
            unit: $unit,
            description: $desc,
            get: |$o: &Outputs| $e,
            set: |$o: &mut Outputs, v: f64| $e = v,
        }
    };
}

/// All output columns, in CSV order (`time` first).
pub static COLUMNS: &[Column] = &[
    col!(
        "time",
        "s",
        "Simulation time since the scenario epoch",
        |o| o.time_s
    ),
    col!("eiPosition_m_X", "m", "CoM position, J2000, X", |o| o
        .r_j2000_m[0]),
    col!("eiPosition_m_Y", "m", "CoM position, J2000, Y", |o| o
        .r_j2000_m[1]),
    col!("eiPosition_m_Z", "m", "CoM position, J2000, Z", |o| o
        .r_j2000_m[2]),
    col!("eiVelocity_m_s_X", "m/s", "CoM velocity, J2000, X", |o| o
        .v_j2000_m_s[0]),
    col!("eiVelocity_m_s_Y", "m/s", "CoM velocity, J2000, Y", |o| o
        .v_j2000_m_s[1]),
    col!("eiVelocity_m_s_Z", "m/s", "CoM velocity, J2000, Z", |o| o
        .v_j2000_m_s[2]),
    col!(
        "eiAccel_m_s2_X",
        "m/s2",
        "Total CoM acceleration, J2000, X",
        |o| o.accel_j2000_m_s2[0]
    ),
    col!(
        "eiAccel_m_s2_Y",
        "m/s2",
        "Total CoM acceleration, J2000, Y",
        |o| o.accel_j2000_m_s2[1]
    ),
    col!(
        "eiAccel_m_s2_Z",
        "m/s2",
        "Total CoM acceleration, J2000, Z",
        |o| o.accel_j2000_m_s2[2]
    ),
    col!(
        "eiGravitation_m_s2_X",
        "m/s2",
        "Gravitational acceleration, J2000, X",
        |o| o.grav_j2000_m_s2[0]
    ),
    col!(
        "eiGravitation_m_s2_Y",
        "m/s2",
        "Gravitational acceleration, J2000, Y",
        |o| o.grav_j2000_m_s2[1]
    ),
    col!(
        "eiGravitation_m_s2_Z",
        "m/s2",
        "Gravitational acceleration, J2000, Z",
        |o| o.grav_j2000_m_s2[2]
    ),
    col!("gePosition_m_X", "m", "CoM position, Earth-fixed, X", |o| o
        .r_fixed_m[0]),
    col!("gePosition_m_Y", "m", "CoM position, Earth-fixed, Y", |o| o
        .r_fixed_m[1]),
    col!("gePosition_m_Z", "m", "CoM position, Earth-fixed, Z", |o| o
        .r_fixed_m[2]),
    col!(
        "semiMajorAxis_m",
        "m",
        "Osculating semi-major axis (vis-viva, point-mass mu)",
        |o| o.semi_major_axis_m
    ),
    col!(
        "gast_rad",
        "rad",
        "Greenwich apparent sidereal angle",
        |o| o.gast_rad
    ),
    col!("latitude_rad", "rad", "Geodetic latitude (WGS-84)", |o| o
        .latitude_rad),
    col!("longitude_rad", "rad", "Longitude, east positive", |o| o
        .longitude_rad),
    col!(
        "altitudeMsl_m",
        "m",
        "Geodetic altitude above the WGS-84 ellipsoid",
        |o| o.altitude_m
    ),
    col!(
        "airDensity_kg_m3",
        "kg/m3",
        "Atmospheric density at the CoM",
        |o| o.density_kg_m3
    ),
    col!(
        "ambientTemperature_dgK",
        "K",
        "Atmospheric temperature at the CoM",
        |o| o.temperature_k
    ),
    col!(
        "eulerAngle_rad_Roll",
        "rad",
        "Roll of the body relative to LVLH",
        |o| o.euler_lvlh_rad[0]
    ),
    col!(
        "eulerAngle_rad_Pitch",
        "rad",
        "Pitch of the body relative to LVLH",
        |o| o.euler_lvlh_rad[1]
    ),
    col!(
        "eulerAngle_rad_Yaw",
        "rad",
        "Yaw of the body relative to LVLH",
        |o| o.euler_lvlh_rad[2]
    ),
    col!(
        "eulerAngleWrtEi_rad_Roll",
        "rad",
        "Roll of the body relative to J2000",
        |o| o.euler_j2000_rad[0]
    ),
    col!(
        "eulerAngleWrtEi_rad_Pitch",
        "rad",
        "Pitch of the body relative to J2000",
        |o| o.euler_j2000_rad[1]
    ),
    col!(
        "eulerAngleWrtEi_rad_Yaw",
        "rad",
        "Yaw of the body relative to J2000",
        |o| o.euler_j2000_rad[2]
    ),
    col!(
        "bodyAngularVelocityWrtEi_rad_s_Roll",
        "rad/s",
        "Body rate wrt J2000, body X",
        |o| o.w_body_rad_s[0]
    ),
    col!(
        "bodyAngularVelocityWrtEi_rad_s_Pitch",
        "rad/s",
        "Body rate wrt J2000, body Y",
        |o| o.w_body_rad_s[1]
    ),
    col!(
        "bodyAngularVelocityWrtEi_rad_s_Yaw",
        "rad/s",
        "Body rate wrt J2000, body Z",
        |o| o.w_body_rad_s[2]
    ),
    col!(
        "q_eiToBody_s",
        "1",
        "Attitude quaternion J2000 to body (Hamilton, scalar)",
        |o| o.q_j2000_to_body[0]
    ),
    col!(
        "q_eiToBody_x",
        "1",
        "Attitude quaternion J2000 to body, x",
        |o| o.q_j2000_to_body[1]
    ),
    col!(
        "q_eiToBody_y",
        "1",
        "Attitude quaternion J2000 to body, y",
        |o| o.q_j2000_to_body[2]
    ),
    col!(
        "q_eiToBody_z",
        "1",
        "Attitude quaternion J2000 to body, z",
        |o| o.q_j2000_to_body[3]
    ),
];

/// Writes rows as CSV with the column table's header. Values use Rust's shortest round-trip
/// formatting, so a CSV read back gives the same f64 bit for bit. Every write is checked and
/// the writer is flushed at the end (a full disk is an error, not a truncated file).
pub fn write_csv<W: Write>(w: W, rows: &[Outputs]) -> std::io::Result<()> {
    write_csv_columns(w, rows, COLUMNS)
}

/// The columns of a Moon-centred run, with the NESC lunar check cases' names (MI: Moon-centred,
/// J2000 axes). The position, velocity and acceleration are the same quantities as the `ei*`
/// columns: the state's own inertial frame, whichever the central body.
pub static LUNAR_COLUMNS: &[Column] = &[
    col!(
        "elapsedTime_s",
        "s",
        "Simulation time since the scenario epoch",
        |o| o.time_s
    ),
    col!(
        "j2000UtcTime_s",
        "s",
        "UTC seconds since J2000 (2000-01-01 12:00 UTC)",
        |o| o.t_utc_j2000_s
    ),
    col!("j2000TtTime_s", "s", "TT seconds since J2000", |o| o
        .t_tt_j2000_s),
    col!(
        "j2000TdbTime_s",
        "s",
        "TDB seconds since J2000 (periodic series from TT)",
        |o| o.t_tdb_j2000_s
    ),
    col!(
        "miPosition_m_X",
        "m",
        "CoM position, central-body inertial (MI), X",
        |o| o.r_j2000_m[0]
    ),
    col!(
        "miPosition_m_Y",
        "m",
        "CoM position, central-body inertial (MI), Y",
        |o| o.r_j2000_m[1]
    ),
    col!(
        "miPosition_m_Z",
        "m",
        "CoM position, central-body inertial (MI), Z",
        |o| o.r_j2000_m[2]
    ),
    col!("miVelocity_m_s_X", "m/s", "CoM velocity, MI, X", |o| o
        .v_j2000_m_s[0]),
    col!("miVelocity_m_s_Y", "m/s", "CoM velocity, MI, Y", |o| o
        .v_j2000_m_s[1]),
    col!("miVelocity_m_s_Z", "m/s", "CoM velocity, MI, Z", |o| o
        .v_j2000_m_s[2]),
    col!(
        "miAccel_m_s2_X",
        "m/s2",
        "Total CoM acceleration, MI, X",
        |o| o.accel_j2000_m_s2[0]
    ),
    col!(
        "miAccel_m_s2_Y",
        "m/s2",
        "Total CoM acceleration, MI, Y",
        |o| o.accel_j2000_m_s2[1]
    ),
    col!(
        "miAccel_m_s2_Z",
        "m/s2",
        "Total CoM acceleration, MI, Z",
        |o| o.accel_j2000_m_s2[2]
    ),
    col!(
        "quaternionWrtMi_W",
        "1",
        "Attitude quaternion MI to body (Hamilton), scalar, W >= 0",
        |o| o.q_inertial_to_body_w_nonneg[0]
    ),
    col!(
        "quaternionWrtMi_X",
        "1",
        "Attitude quaternion MI to body, X",
        |o| o.q_inertial_to_body_w_nonneg[1]
    ),
    col!(
        "quaternionWrtMi_Y",
        "1",
        "Attitude quaternion MI to body, Y",
        |o| o.q_inertial_to_body_w_nonneg[2]
    ),
    col!(
        "quaternionWrtMi_Z",
        "1",
        "Attitude quaternion MI to body, Z",
        |o| o.q_inertial_to_body_w_nonneg[3]
    ),
    col!(
        "bodyAngularRateWrtMi_deg_s_Roll",
        "deg/s",
        "Body rate wrt MI, body X",
        |o| o.w_body_deg_s[0]
    ),
    col!(
        "bodyAngularRateWrtMi_deg_s_Pitch",
        "deg/s",
        "Body rate wrt MI, body Y",
        |o| o.w_body_deg_s[1]
    ),
    col!(
        "bodyAngularRateWrtMi_deg_s_Yaw",
        "deg/s",
        "Body rate wrt MI, body Z",
        |o| o.w_body_deg_s[2]
    ),
];

/// The CSV columns of a run about `central`.
pub fn columns_for(central: crate::sim::scenario::CentralBody) -> &'static [Column] {
    match central {
        crate::sim::scenario::CentralBody::Earth => COLUMNS,
        crate::sim::scenario::CentralBody::Moon => LUNAR_COLUMNS,
    }
}

/// Every output column of the FMU, in value-reference order: [`COLUMNS`] then
/// [`LUNAR_COLUMNS`] (index `i` ≥ `COLUMNS.len()` is `LUNAR_COLUMNS[i − COLUMNS.len()]`).
pub fn all_columns() -> impl Iterator<Item = &'static Column> {
    COLUMNS.iter().chain(LUNAR_COLUMNS.iter())
}

/// Column `i` of [`all_columns`].
pub fn column(i: usize) -> &'static Column {
    if i < COLUMNS.len() {
        &COLUMNS[i]
    } else {
        &LUNAR_COLUMNS[i - COLUMNS.len()]
    }
}

/// Number of [`all_columns`].
pub fn n_all_columns() -> usize {
    COLUMNS.len() + LUNAR_COLUMNS.len()
}

/// CSV of `rows` with the given columns (checked writes, flushed).
pub fn write_csv_columns<W: Write>(
    mut w: W,
    rows: &[Outputs],
    columns: &[Column],
) -> std::io::Result<()> {
    w.write_all(csv_header_of(columns).as_bytes())?;
    let mut line = String::with_capacity(1024);
    for o in rows {
        csv_line_of(o, columns, &mut line);
        w.write_all(line.as_bytes())?;
    }
    w.flush()
}

/// The Earth columns' CSV header line (with its line break).
pub fn csv_header() -> String {
    csv_header_of(COLUMNS)
}

/// The CSV header line of `columns` (with its line break).
pub fn csv_header_of(columns: &[Column]) -> String {
    let header: Vec<&str> = columns.iter().map(|c| c.name).collect();
    format!("{}\n", header.join(","))
}

/// One CSV row of the Earth columns (with its line break) into `line` (cleared first).
pub fn csv_line(o: &Outputs, line: &mut String) {
    csv_line_of(o, COLUMNS, line)
}

/// One CSV row of `columns` (with its line break) into `line` (cleared first).
pub fn csv_line_of(o: &Outputs, columns: &[Column], line: &mut String) {
    use std::fmt::Write as _;
    line.clear();
    for (i, c) in columns.iter().enumerate() {
        if i > 0 {
            line.push(',');
        }
        write!(line, "{:?}", (c.get)(o)).expect("writing to a String");
    }
    line.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_setter_inverts_every_column_accessor() {
        for (i, c) in COLUMNS.iter().enumerate() {
            let mut o = Outputs::default();
            (c.set)(&mut o, 1000.0 + i as f64);
            for (j, d) in COLUMNS.iter().enumerate() {
                let expect = if i == j { 1000.0 + i as f64 } else { 0.0 };
                assert_eq!((d.get)(&o), expect, "setting {} changed {}", c.name, d.name);
            }
        }
    }

    #[test]
    fn names_are_unique() {
        let mut names: Vec<_> = all_columns().map(|c| c.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), n_all_columns());
    }

    #[test]
    fn lunar_column_setters_invert_their_accessors() {
        for (i, c) in LUNAR_COLUMNS.iter().enumerate() {
            let mut o = Outputs::default();
            (c.set)(&mut o, 1000.0 + i as f64);
            for (j, d) in LUNAR_COLUMNS.iter().enumerate() {
                let expect = if i == j { 1000.0 + i as f64 } else { 0.0 };
                assert_eq!((d.get)(&o), expect, "setting {} changed {}", c.name, d.name);
            }
        }
    }

    #[test]
    fn a_write_error_is_reported_not_dropped() {
        // /dev/full fails every write with ENOSPC; the buffered rows fail at the flush.
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let e = write_csv(std::io::BufWriter::new(f), &[Outputs::default(); 3]).unwrap_err();
        assert_eq!(e.raw_os_error(), Some(28), "{e}");
    }

    #[test]
    fn csv_round_trips_values() {
        let o = Outputs {
            time_s: 60.0,
            r_j2000_m: [0.1 + 0.2, -1e-300, 5.0],
            ..Default::default()
        };
        let mut buf = Vec::new();
        write_csv(&mut buf, &[o]).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let line = text.lines().nth(1).unwrap();
        let vals: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
        assert_eq!(vals[1], 0.1 + 0.2);
        assert_eq!(vals[2], -1e-300);
        assert_eq!(vals.len(), COLUMNS.len());
    }
}
