//! The closed loop with external GN&C flight software: the Rust master co-simulating the
//! dynamics FMU (`SixDof.fmu`) and a controller FMU (`GncController.fmu`, the example
//! LVLH-hold attitude controller of the `gnc-controller` crate).
//!
//! At each communication point `t_k = k·h` the master
//! 1. reads the dynamics outputs the controller needs (`q_eiToBody_*`,
//!    `bodyAngularVelocityWrtEi_rad_s_*`, `eiPosition_m_*`, `eiVelocity_m_s_*`),
//! 2. sets them as the controller's inputs (same names), steps the controller over
//!    `[t_k, t_k+1]` and reads its torque command `torqueBody_Nm_*`,
//! 3. sets the torque as the dynamics inputs (same names) and steps the dynamics over
//!    `[t_k, t_k+1]`: FMI 2.0 holds the inputs constant over the step, so the torque is a
//!    zero-order hold of the command computed from the state at `t_k`.
//!
//! The controller's outputs are a function of its inputs at the same point (no internal
//! state), so stepping it before reading the command gives the command of `t_k`. The
//! communication grid is `k·h` (computed as `k as f64 * h`, the same in
//! `scripts/closed_loop_fmpy.py`); a step that is not a multiple of the dynamics'
//! integration step is integrated by the FMU with full steps and one final partial step.
//!
//! [`ClosedLoopRow`] is one logged communication point; [`write_csv`]/[`read_csv`] use the
//! column names of the FMUs; [`Summary`] has the settling time, steady error and torque peak.

use crate::fmi2::master::{
    check, initialize_dynamics, take_messages, unique_instance_name, Fmu, ScenarioSource,
};
use anyhow::{bail, Context, Result};
use fmi::fmi2::instance::{CoSimulation, Common};
use std::path::Path;

/// The dynamics outputs the controller reads (controller input names, in order).
pub const MEASUREMENT_NAMES: [&str; 13] = [
    "q_eiToBody_s",
    "q_eiToBody_x",
    "q_eiToBody_y",
    "q_eiToBody_z",
    "bodyAngularVelocityWrtEi_rad_s_Roll",
    "bodyAngularVelocityWrtEi_rad_s_Pitch",
    "bodyAngularVelocityWrtEi_rad_s_Yaw",
    "eiPosition_m_X",
    "eiPosition_m_Y",
    "eiPosition_m_Z",
    "eiVelocity_m_s_X",
    "eiVelocity_m_s_Y",
    "eiVelocity_m_s_Z",
];
/// The controller's commands = the dynamics' torque inputs (its variable table's names).
pub const TORQUE_NAMES: [&str; 3] = [
    crate::fmi2::variables::INPUT_NAMES[3].0,
    crate::fmi2::variables::INPUT_NAMES[4].0,
    crate::fmi2::variables::INPUT_NAMES[5].0,
];

/// A controller parameter value set by the master.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    Real(f64),
    Boolean(bool),
}

/// Options of a closed-loop run.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoopOptions {
    /// Communication step, s.
    pub comm_step: f64,
    /// Override of the dynamics' integration step (`integrationStep_s`).
    pub integration_step: Option<f64>,
    /// Override of the run length (default: the scenario's).
    pub duration: Option<f64>,
    /// A row every this many seconds (at the communication points that are multiples of it),
    /// and at the final time.
    pub log_interval: f64,
    /// Controller parameters by name (`kp_Nm_rad`, `saturate`, ...).
    pub controller_params: Vec<(String, ParamValue)>,
    /// How the command reaches the dynamics.
    pub coupling: Coupling,
}

/// The coupling of the two FMUs at a communication point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coupling {
    /// The command computed from the state at `t_k` acts over `[t_k, t_k+1]` (the controller
    /// is stepped before the dynamics: this module's loop).
    #[default]
    Sequential,
    /// Every FMU steps over `[t_k, t_k+1]` with the inputs transferred at the end of the
    /// previous step, as a parallel (Jacobi) fixed-step master such as libcosim does: the
    /// command of `t_k−1` acts over `[t_k, t_k+1]`; over the first step, the command of `t_0`
    /// (transferred during initialization).
    Jacobi,
}

impl Default for ClosedLoopOptions {
    fn default() -> Self {
        Self {
            comm_step: 1.0,
            integration_step: None,
            duration: None,
            log_interval: 1.0,
            controller_params: Vec::new(),
            coupling: Coupling::Sequential,
        }
    }
}

/// One logged communication point: the dynamics outputs the controller read at `t`, and the
/// command it applied over the following step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClosedLoopRow {
    pub t: f64,
    /// `MEASUREMENT_NAMES` values.
    pub measurements: [f64; 13],
    pub torque_nm: [f64; 3],
    pub pointing_error_deg: f64,
    pub saturated: bool,
}

/// CSV header: `time`, the measurement names, the torque names, `pointingError_deg`,
/// `saturated` (0/1).
pub fn csv_header() -> Vec<&'static str> {
    let mut h = vec!["time"];
    h.extend(MEASUREMENT_NAMES);
    h.extend(TORQUE_NAMES);
    h.push("pointingError_deg");
    h.push("saturated");
    h
}

/// Writes rows with shortest round-trip decimals (as Python's `repr`).
pub fn write_csv(path: &Path, rows: &[ClosedLoopRow]) -> Result<()> {
    let mut s = csv_header().join(",");
    s.push('\n');
    for r in rows {
        let mut f: Vec<String> = vec![format!("{:?}", r.t)];
        f.extend(r.measurements.iter().map(|x| format!("{x:?}")));
        f.extend(r.torque_nm.iter().map(|x| format!("{x:?}")));
        f.push(format!("{:?}", r.pointing_error_deg));
        f.push(if r.saturated { "1" } else { "0" }.into());
        s.push_str(&f.join(","));
        s.push('\n');
    }
    std::fs::write(path, s).with_context(|| format!("cannot write {}", path.display()))
}

/// Reads a CSV of [`write_csv`]'s layout (also what `scripts/closed_loop_fmpy.py` writes).
pub fn read_csv(path: &Path) -> Result<Vec<ClosedLoopRow>> {
    let text = crate::limits::read_regular_text(path, crate::limits::MAX_DATA_FILE_BYTES)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    if header != csv_header() {
        bail!("{}: unexpected header {header:?}", path.display());
    }
    let mut rows = Vec::new();
    for (k, line) in lines.enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .with_context(|| format!("{}: row {k}", path.display()))?;
        if v.len() != 19 {
            bail!("{}: row {k} has {} values", path.display(), v.len());
        }
        let mut r = ClosedLoopRow {
            t: v[0],
            pointing_error_deg: v[17],
            saturated: v[18] != 0.0,
            ..Default::default()
        };
        r.measurements.copy_from_slice(&v[1..14]);
        r.torque_nm.copy_from_slice(&v[14..17]);
        rows.push(r);
    }
    Ok(rows)
}

/// The communication points `k·h`, k = 0..=n, of a run of `duration` (which must be a
/// multiple of `h`) and the logging stride.
fn grid(duration: f64, h: f64, log_interval: f64) -> Result<(u64, u64)> {
    let n = (duration / h).round();
    if !(h > 0.0 && n >= 1.0 && (n * h - duration).abs() <= 1e-9 * duration) {
        bail!(
            "the duration {duration} s is not a positive multiple of the communication step {h} s"
        );
    }
    let stride = (log_interval / h).round();
    if !(stride >= 1.0 && (stride * h - log_interval).abs() <= 1e-9 * log_interval) {
        bail!(
            "the log interval {log_interval} s is not a multiple of the communication step {h} s"
        );
    }
    Ok((n as u64, stride as u64))
}

/// Runs the closed loop of the dynamics FMU (on the scenario of `source`) and the controller
/// FMU, returning one row per log interval (and the final point).
pub fn run_closed_loop(
    dynamics_fmu: &Path,
    controller_fmu: &Path,
    source: &ScenarioSource,
    opts: &ClosedLoopOptions,
) -> Result<Vec<ClosedLoopRow>> {
    let sc = source.load()?;
    let duration = opts.duration.unwrap_or(sc.run.duration_s);
    let h = opts.comm_step;
    let (n, stride) = grid(duration, h, opts.log_interval)?;

    // The dynamics.
    let dynf = Fmu::load(dynamics_fmu)?;
    let dname = unique_instance_name("closed-loop-dynamics");
    let mut dynamics = dynf.instantiate(&dname, false)?;
    let meas_vrs: Vec<u32> = MEASUREMENT_NAMES
        .iter()
        .map(|n| dynf.vr(n))
        .collect::<Result<_>>()?;
    let torque_in_vrs: Vec<u32> = TORQUE_NAMES
        .iter()
        .map(|n| dynf.vr(n))
        .collect::<Result<_>>()?;
    initialize_dynamics(
        &dynf,
        &mut dynamics,
        &dname,
        source,
        duration,
        opts.integration_step,
        false,
    )?;

    // The controller.
    let ctlf = Fmu::load(controller_fmu)?;
    let cname = unique_instance_name("closed-loop-controller");
    let mut controller = ctlf.instantiate(&cname, false)?;
    let in_vrs: Vec<u32> = MEASUREMENT_NAMES
        .iter()
        .map(|n| ctlf.vr(n))
        .collect::<Result<_>>()?;
    let cmd_vrs: Vec<u32> = TORQUE_NAMES
        .iter()
        .chain(&["pointingError_deg"])
        .map(|n| ctlf.vr(n))
        .collect::<Result<_>>()?;
    let saturated_vr = ctlf.vr("saturated")?;
    check(
        Common::setup_experiment(&mut controller, None, 0.0, Some(duration)),
        "controller fmi2SetupExperiment",
        &cname,
    )?;
    check(
        Common::enter_initialization_mode(&mut controller),
        "controller fmi2EnterInitializationMode",
        &cname,
    )?;
    for (name, value) in &opts.controller_params {
        let vr = ctlf.vr(name)?;
        match value {
            ParamValue::Real(x) => check(
                controller.set_real(&[vr], &[*x]),
                format_args!("controller fmi2SetReal({name})"),
                &cname,
            )?,
            ParamValue::Boolean(b) => check(
                controller.set_boolean(&[vr], &[i32::from(*b)]),
                format_args!("controller fmi2SetBoolean({name})"),
                &cname,
            )?,
        };
    }
    check(
        Common::exit_initialization_mode(&mut controller),
        "controller fmi2ExitInitializationMode",
        &cname,
    )?;

    let mut rows = Vec::with_capacity((n / stride) as usize + 2);
    let mut meas = [0.0; 13];
    let mut cmd = [0.0; 4];
    let mut sat = [0];
    // Jacobi: the torque the dynamics hold over the current step (None before the first).
    let mut held: Option<[f64; 3]> = None;
    for k in 0..=n {
        let t = k as f64 * h;
        check(
            dynamics.get_real(&meas_vrs, &mut meas),
            "dynamics fmi2GetReal(outputs)",
            &dname,
        )?;
        check(
            controller.set_real(&in_vrs, &meas),
            "controller fmi2SetReal(inputs)",
            &cname,
        )?;
        let last = k == n;
        let t_next = (k + 1) as f64 * h;
        if !last {
            check(
                controller.do_step(t, t_next - t, true),
                format_args!("controller fmi2DoStep(t = {t} s)"),
                &cname,
            )?;
        }
        check(
            controller.get_real(&cmd_vrs, &mut cmd),
            "controller fmi2GetReal(torque)",
            &cname,
        )?;
        check(
            controller.get_boolean(&[saturated_vr], &mut sat),
            "controller fmi2GetBoolean(saturated)",
            &cname,
        )?;
        let command = [cmd[0], cmd[1], cmd[2]];
        let applied = match opts.coupling {
            Coupling::Sequential => command,
            Coupling::Jacobi => held.unwrap_or(command),
        };
        held = Some(command);
        if k % stride == 0 || last {
            rows.push(ClosedLoopRow {
                t,
                measurements: meas,
                torque_nm: applied,
                pointing_error_deg: cmd[3],
                saturated: sat[0] != 0,
            });
        }
        if !last {
            check(
                dynamics.set_real(&torque_in_vrs, &applied),
                "dynamics fmi2SetReal(torque)",
                &dname,
            )?;
            check(
                dynamics.do_step(t, t_next - t, true),
                format_args!("dynamics fmi2DoStep(t = {t} s)"),
                &dname,
            )?;
        }
    }
    check(
        Common::terminate(&mut dynamics),
        "dynamics fmi2Terminate",
        &dname,
    )?;
    check(
        Common::terminate(&mut controller),
        "controller fmi2Terminate",
        &cname,
    )?;
    drop(dynamics);
    drop(controller);
    let _ = take_messages(&dname);
    let _ = take_messages(&cname);
    Ok(rows)
}

/// Figures of merit of a closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// First logged time after which the pointing error stays below the threshold (None: it
    /// never settles).
    pub settling_time_s: Option<f64>,
    /// Largest pointing error at or after `steady_from_s`, deg.
    pub steady_error_deg: f64,
    /// Largest |torque| of any axis, N·m.
    pub peak_torque_nm: f64,
    /// Time spent with an axis saturated, s (logged points × log interval).
    pub saturated_s: f64,
}

pub fn summarize(rows: &[ClosedLoopRow], threshold_deg: f64, steady_from_s: f64) -> Summary {
    let mut settling = None;
    for r in rows.iter().rev() {
        if r.pointing_error_deg >= threshold_deg {
            break;
        }
        settling = Some(r.t);
    }
    let steady = rows
        .iter()
        .filter(|r| r.t >= steady_from_s)
        .map(|r| r.pointing_error_deg)
        .fold(0.0, f64::max);
    let peak = rows
        .iter()
        .flat_map(|r| r.torque_nm.iter().map(|x| x.abs()))
        .fold(0.0, f64::max);
    let dt = if rows.len() > 1 {
        rows[1].t - rows[0].t
    } else {
        0.0
    };
    let saturated = rows.iter().filter(|r| r.saturated).count() as f64 * dt;
    Summary {
        settling_time_s: settling,
        steady_error_deg: steady,
        peak_torque_nm: peak,
        saturated_s: saturated,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measurements_are_dynamics_output_columns() {
        let names: Vec<&str> = crate::sim::outputs::COLUMNS
            .iter()
            .map(|c| c.name)
            .collect();
        for m in MEASUREMENT_NAMES {
            assert!(names.contains(&m), "{m} is not an output column");
        }
    }

    #[test]
    fn csv_round_trip_is_exact() {
        let r = ClosedLoopRow {
            t: 0.1,
            measurements: [
                0.1 + 0.2,
                1e-300,
                -3.5,
                1.0 / 3.0,
                0.0,
                -0.0,
                7.0,
                8.0,
                9.0,
                1e22,
                11.0,
                12.0,
                13.0,
            ],
            torque_nm: [-2000.0, 1.0e-17, 3.0],
            pointing_error_deg: 20.000075,
            saturated: true,
        };
        let p = std::env::temp_dir().join(format!("sixdof-cl-csv-{}.csv", std::process::id()));
        write_csv(&p, &[r, r]).unwrap();
        let back = read_csv(&p).unwrap();
        assert_eq!(back, vec![r, r]);
        std::fs::remove_file(&p).ok();
    }

    #[test]
    fn settling_is_the_last_crossing() {
        let row = |t: f64, e: f64| ClosedLoopRow {
            t,
            pointing_error_deg: e,
            ..Default::default()
        };
        let rows = [
            row(0.0, 20.0),
            row(1.0, 0.05),
            row(2.0, 0.2),
            row(3.0, 0.05),
            row(4.0, 0.01),
        ];
        let s = summarize(&rows, 0.1, 3.5);
        assert_eq!(s.settling_time_s, Some(3.0));
        assert_eq!(s.steady_error_deg, 0.01);
        assert_eq!(grid(7200.0, 0.1, 1.0).unwrap(), (72000, 10));
        assert!(grid(7200.0, 0.7, 1.0).is_err());
    }
}
