//! A minimal FMI 2.0 co-simulation master for the packaged FMU (`target/fmu/SixDof.fmu`):
//! used by the integration tests, by `sixdof run --fmu` and by verification.
//!
//! It loads the FMU with the `fmi` crate (unzipping, `libloading`), looks up value references
//! by name in the FMU's own `modelDescription.xml`, selects the case or scenario file through
//! the parameters, and steps it on a fixed communication grid. With
//! `loads_through_inputs`, the scenario's scheduled loads are dropped inside the FMU
//! (`internalLoads = false`) and applied by the master through the inputs instead, with the
//! same schedule as the library (on from the first communication point at or after the start,
//! off from the first at or after the end), so the grid must land on the switch times.
//!
//! The FMU's log messages reach this process through the `log` crate (the `fmi` crate's
//! logger callback); [`install_log_collector`] keeps them per instance name so errors can say
//! why the FMU refused a call.

use crate::sim::outputs::{all_columns, Outputs};
use crate::sim::scenario::{self, LoadFrame, LoadKind, Scenario};
use anyhow::{anyhow, bail, Result};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

/// Which scenario the FMU runs.
#[derive(Debug, Clone, PartialEq)]
pub enum ScenarioSource {
    /// An embedded case id (`case` parameter).
    Case(String),
    /// A scenario TOML file (`scenarioFile` parameter).
    File(PathBuf),
}

impl ScenarioSource {
    /// The scenario as the library reads it (the master needs its schedule and run length).
    pub fn load(&self) -> Result<Scenario> {
        match self {
            ScenarioSource::Case(id) => Ok(scenario::case(id)?),
            ScenarioSource::File(p) => Ok(Scenario::from_file(p)?),
        }
    }
}

/// Options of a run through the FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuRunOptions {
    /// Communication step, s. `None`: the output interval, or with loads through the inputs
    /// the largest divisor of it that lands on every switch time.
    pub comm_step: Option<f64>,
    /// Apply the scenario's scheduled loads through the FMU inputs (`internalLoads = false`).
    pub loads_through_inputs: bool,
    /// Overrides of the integration step (`integrationStep_s`) and of the run length.
    pub integration_step: Option<f64>,
    pub duration: Option<f64>,
    /// The `ephemerisKernels` parameter (SPICE kernel list or meta-kernel), when set.
    pub ephemeris_kernels: Option<String>,
}

impl Default for FmuRunOptions {
    fn default() -> Self {
        Self {
            comm_step: None,
            loads_through_inputs: true,
            integration_step: None,
            duration: None,
            ephemeris_kernels: None,
        }
    }
}

// --- log collection ---------------------------------------------------------------------

/// One message the FMU logged.
#[derive(Debug, Clone, PartialEq)]
pub struct LoggedMessage {
    pub instance: String,
    pub level: log::Level,
    pub message: String,
}

struct Collector {
    messages: Mutex<Vec<LoggedMessage>>,
}

const MAX_KEPT: usize = 10_000;

impl log::Log for Collector {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        // The fmi crate's logger callback logs with module path "logger" and the instance
        // name as target; everything else (the fmi crate's own tracing) is dropped.
        if record.module_path() != Some("logger") {
            return;
        }
        let mut m = self.messages.lock().unwrap_or_else(|e| e.into_inner());
        if m.len() >= MAX_KEPT {
            m.drain(..MAX_KEPT / 2);
        }
        m.push(LoggedMessage {
            instance: record.target().to_string(),
            level: record.level(),
            message: record.args().to_string(),
        });
    }
    fn flush(&self) {}
}

static COLLECTOR: Collector = Collector {
    messages: Mutex::new(Vec::new()),
};

/// Installs the process-wide collector of FMU log messages (once; a no-op if another `log`
/// logger is installed already, in which case the messages go there).
pub fn install_log_collector() {
    if log::set_logger(&COLLECTOR).is_ok() {
        log::set_max_level(log::LevelFilter::Trace);
    }
}

/// Removes and returns the messages logged by the instance `name`.
pub fn take_messages(name: &str) -> Vec<LoggedMessage> {
    let mut m = COLLECTOR.messages.lock().unwrap_or_else(|e| e.into_inner());
    let (mine, rest): (Vec<_>, Vec<_>) = m.drain(..).partition(|x| x.instance == name);
    *m = rest;
    mine
}

/// A unique instance name for this process.
pub fn unique_instance_name(prefix: &str) -> String {
    static N: AtomicU64 = AtomicU64::new(0);
    format!(
        "{prefix}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    )
}

// --- the master -----------------------------------------------------------------------------

/// A loaded FMU (unzipped into a temporary directory that lives as long as this value).
pub struct Fmu {
    pub import: Fmi2Import,
}

impl Fmu {
    pub fn load(path: &Path) -> Result<Self> {
        let import: Fmi2Import = fmi::import::from_path(path)
            .map_err(|e| anyhow!("cannot load FMU {}: {e}", path.display()))?;
        Ok(Self { import })
    }

    /// Value reference of a variable of the FMU's model description.
    pub fn vr(&self, name: &str) -> Result<u32> {
        self.import
            .model_description()
            .model_variable_by_name(name)
            .map(|v| v.value_reference)
            .map_err(|e| anyhow!("the FMU has no variable '{name}': {e}"))
    }

    /// A co-simulation instance named `name` (see [`take_messages`]).
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<InstanceCS> {
        install_log_collector();
        self.import
            .instantiate_cs(name, false, logging_on)
            .map_err(|e| anyhow!("fmi2Instantiate failed: {e}{}", messages_suffix(name)))
    }

    /// Value references of the output columns (`all_columns()` but `time`: the Earth columns,
    /// then the lunar ones).
    pub fn output_vrs(&self) -> Result<Vec<u32>> {
        all_columns().skip(1).map(|c| self.vr(c.name)).collect()
    }

    /// Value references of the 9 inputs, in `ExternalInputs` order.
    pub fn input_vrs(&self) -> Result<Vec<u32>> {
        crate::fmi2::variables::INPUT_NAMES
            .iter()
            .map(|(n, _, _)| self.vr(n))
            .collect()
    }
}

fn messages_suffix(name: &str) -> String {
    let m = take_messages(name);
    if m.is_empty() {
        String::new()
    } else {
        let lines: Vec<String> = m.into_iter().map(|x| x.message).collect();
        format!(" (FMU log: {})", lines.join(" | "))
    }
}

/// Turns an FMI call result into an error carrying the FMU's log messages. `what` is only
/// formatted on failure (per-step callers pass `format_args!`, which allocates nothing).
pub fn check<T: std::fmt::Debug>(
    r: std::result::Result<T, fmi::fmi2::Fmi2Error>,
    what: impl std::fmt::Display,
    name: &str,
) -> Result<T> {
    r.map_err(|e| anyhow!("{what} returned {e}{}", messages_suffix(name)))
}

/// The output row for the values of `all_columns()` but `time` at time `t`.
pub fn outputs_from_values(t: f64, values: &[f64]) -> Outputs {
    let mut o = Outputs {
        time_s: t,
        ..Default::default()
    };
    for (c, v) in all_columns().skip(1).zip(values) {
        (c.set)(&mut o, *v);
    }
    o
}

/// The 9 input values (body force, body torque, J2000 force) of the scenario's scheduled loads
/// at a communication point `t`, with the library's switching rule.
pub fn scheduled_inputs(sc: &Scenario, t: f64) -> Result<[f64; 9]> {
    let mut u = [0.0; 9];
    for l in &sc.loads {
        if l.active_at(t) {
            let base = match (l.kind, l.frame) {
                (LoadKind::Force, LoadFrame::Body | LoadFrame::Structural) => 0,
                (LoadKind::Torque, LoadFrame::Body | LoadFrame::Structural) => 3,
                (LoadKind::Force, LoadFrame::J2000) => 6,
                (LoadKind::Torque, LoadFrame::J2000) => bail!(
                    "scenario '{}': a J2000-frame torque cannot be applied through the body-torque inputs exactly (the simulation converts it to body axes at every integration step; an input is held over a whole communication step); use the internal schedule",
                    sc.name
                ),
            };
            for k in 0..3 {
                u[base + k] += l.value[k];
            }
        }
    }
    Ok(u)
}

/// The communication step: the output interval or, with loads through the inputs, its
/// largest divisor that lands on every switch time and is a multiple of the integration step.
pub fn choose_comm_step(sc: &Scenario, loads_through_inputs: bool) -> Result<f64> {
    let dt = sc.run.output_interval_s;
    let h = sc.integrator.step_s;
    let on_grid = |x: f64, step: f64| {
        let n = x / step;
        (n - n.round()).abs() <= 1e-9 * n.abs().max(1.0)
    };
    let switches: Vec<f64> = if loads_through_inputs {
        sc.loads.iter().flat_map(|l| [l.start_s, l.end_s]).collect()
    } else {
        Vec::new()
    };
    for k in 1..=100_000u32 {
        let c = dt / f64::from(k);
        if c < h * (1.0 - 1e-12) {
            break;
        }
        let fits_integrator = match sc.integrator.kind {
            scenario::IntegratorKind::Rk4 => on_grid(c, h),
            scenario::IntegratorKind::BulirschStoer => true,
        };
        if fits_integrator && switches.iter().all(|s| on_grid(*s, c)) {
            return Ok(c);
        }
    }
    bail!(
        "scenario '{}': no communication step divides the output interval {dt} s, lands on the load switch times {switches:?} and is a multiple of the integration step {h} s",
        sc.name
    )
}

/// Takes an instantiated dynamics FMU through initialization: experiment 0…`stop`, the
/// scenario (case or file), optionally the integration step and `internalLoads = false`.
pub fn initialize_dynamics(
    fmu: &Fmu,
    inst: &mut InstanceCS,
    name: &str,
    source: &ScenarioSource,
    stop: f64,
    integration_step: Option<f64>,
    loads_through_inputs: bool,
) -> Result<()> {
    initialize_dynamics_with_kernels(
        fmu,
        inst,
        name,
        source,
        stop,
        integration_step,
        loads_through_inputs,
        None,
    )
}

/// [`initialize_dynamics`], also setting `ephemerisKernels` when given.
#[allow(clippy::too_many_arguments)]
pub fn initialize_dynamics_with_kernels(
    fmu: &Fmu,
    inst: &mut InstanceCS,
    name: &str,
    source: &ScenarioSource,
    stop: f64,
    integration_step: Option<f64>,
    loads_through_inputs: bool,
    ephemeris_kernels: Option<&str>,
) -> Result<()> {
    check(
        Common::setup_experiment(inst, None, 0.0, Some(stop)),
        "fmi2SetupExperiment",
        name,
    )?;
    check(
        Common::enter_initialization_mode(inst),
        "fmi2EnterInitializationMode",
        name,
    )?;
    match source {
        ScenarioSource::Case(id) => check(
            inst.set_string(&[fmu.vr("case")?], &[CString::new(id.as_str())?]),
            "fmi2SetString(case)",
            name,
        )?,
        ScenarioSource::File(p) => check(
            inst.set_string(
                &[fmu.vr("scenarioFile")?],
                &[CString::new(p.display().to_string())?],
            ),
            "fmi2SetString(scenarioFile)",
            name,
        )?,
    }
    if let Some(k) = ephemeris_kernels {
        check(
            inst.set_string(&[fmu.vr("ephemerisKernels")?], &[CString::new(k)?]),
            "fmi2SetString(ephemerisKernels)",
            name,
        )?;
    }
    if let Some(h) = integration_step {
        check(
            inst.set_real(&[fmu.vr("integrationStep_s")?], &[h]),
            "fmi2SetReal(integrationStep_s)",
            name,
        )?;
    }
    if loads_through_inputs {
        check(
            inst.set_boolean(&[fmu.vr("internalLoads")?], &[0]),
            "fmi2SetBoolean(internalLoads)",
            name,
        )?;
    }
    check(
        Common::exit_initialization_mode(inst),
        "fmi2ExitInitializationMode",
        name,
    )?;
    Ok(())
}

/// Runs a scenario through the FMU at `fmu_path` and returns one row per output interval
/// (t = 0 and the final time included), as [`crate::sim::simulation::Simulation::run`] does.
pub fn run_case_through_fmu(
    fmu_path: &Path,
    source: &ScenarioSource,
    opts: &FmuRunOptions,
) -> Result<Vec<Outputs>> {
    run_case_with_fmu(&Fmu::load(fmu_path)?, source, opts)
}

/// [`run_case_through_fmu`] with an FMU already loaded (unpacked once for many runs).
pub fn run_case_with_fmu(
    fmu: &Fmu,
    source: &ScenarioSource,
    opts: &FmuRunOptions,
) -> Result<Vec<Outputs>> {
    let mut rows = Vec::new();
    run_case_with_fmu_streaming(fmu, source, opts, &mut |o| {
        rows.push(*o);
        Ok(())
    })?;
    Ok(rows)
}

/// [`run_case_with_fmu`] handing each row to `sink` as soon as it is read (rows are not
/// kept); a sink error stops the run and is returned.
pub fn run_case_with_fmu_streaming(
    fmu: &Fmu,
    source: &ScenarioSource,
    opts: &FmuRunOptions,
    sink: &mut dyn FnMut(&Outputs) -> Result<()>,
) -> Result<()> {
    let mut sc = source.load()?;
    if let Some(h) = opts.integration_step {
        sc.integrator.step_s = h;
    }
    if let Some(d) = opts.duration {
        sc.run.duration_s = d;
    }
    sc.validate()?;
    let comm = match opts.comm_step {
        Some(c) => c,
        None => choose_comm_step(&sc, opts.loads_through_inputs)?,
    };
    let dt = sc.run.output_interval_s;
    let ratio = (dt / comm).round();
    if !(ratio >= 1.0 && (dt / comm - ratio).abs() <= 1e-9 * ratio) {
        bail!("the communication step {comm} s does not divide the output interval {dt} s");
    }
    let ratio = ratio as u64;

    let name = unique_instance_name("sixdof-master");
    let mut inst = fmu.instantiate(&name, false)?;
    let out_vrs = fmu.output_vrs()?;
    let in_vrs = fmu.input_vrs()?;

    let dur = sc.run.duration_s;
    initialize_dynamics_with_kernels(
        fmu,
        &mut inst,
        &name,
        source,
        dur,
        opts.integration_step,
        opts.loads_through_inputs,
        opts.ephemeris_kernels.as_deref(),
    )?;

    // Communication points: k·comm up to the duration, then the duration itself.
    let n_points = dur / comm;
    if !(comm.is_finite() && comm > 0.0) || n_points > crate::limits::MAX_STEPS_PER_RUN as f64 {
        bail!(
            "communication step {comm} s: need a finite step > 0 and at most {:.0e} communication points per run, got {n_points:.3e}",
            crate::limits::MAX_STEPS_PER_RUN
        );
    }
    let n_full = (n_points + 1e-9).floor() as u64;
    let mut points: Vec<(f64, bool)> = (0..=n_full)
        .map(|k| {
            // Row times as the library computes them (j·dt).
            if k % ratio == 0 {
                ((k / ratio) as f64 * dt, true)
            } else {
                (k as f64 * comm, false)
            }
        })
        .collect();
    if dur - n_full as f64 * comm > 1e-9 {
        points.push((dur, true));
    }
    // Rows: the output grid, and the final time if it is off the grid (as the library).
    let mut values = vec![0.0; out_vrs.len()];
    for (i, (t, on_grid)) in points.iter().enumerate() {
        if opts.loads_through_inputs {
            let u = scheduled_inputs(&sc, *t)?;
            check(inst.set_real(&in_vrs, &u), "fmi2SetReal(inputs)", &name)?;
        }
        let is_final_extra = i == points.len() - 1 && !on_grid;
        if *on_grid || is_final_extra {
            check(
                inst.get_real(&out_vrs, &mut values),
                "fmi2GetReal(outputs)",
                &name,
            )?;
            sink(&outputs_from_values(*t, &values))?;
        }
        if let Some((t_next, _)) = points.get(i + 1) {
            check(
                inst.do_step(*t, t_next - t, true),
                format_args!("fmi2DoStep(t = {t} s)"),
                &name,
            )?;
        }
    }
    check(Common::terminate(&mut inst), "fmi2Terminate", &name)?;
    drop(inst);
    let _ = take_messages(&name);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comm_step_lands_on_switch_times() {
        // 6C's burn 1000–1048 s: the largest divisor of 60 s that both are multiples of.
        let sc = scenario::case("6C").unwrap();
        assert_eq!(choose_comm_step(&sc, true).unwrap(), 4.0);
        assert_eq!(choose_comm_step(&sc, false).unwrap(), 60.0);
        let sc = scenario::case("9D").unwrap();
        assert_eq!(choose_comm_step(&sc, true).unwrap(), 20.0);
    }

    #[test]
    fn schedule_matches_the_library_rule() {
        let sc = scenario::case("9D").unwrap();
        assert_eq!(scheduled_inputs(&sc, 999.0).unwrap(), [0.0; 9]);
        let on = scheduled_inputs(&sc, 1000.0).unwrap();
        assert_eq!(on[0], 10.0);
        assert_eq!(on[3], 10.0);
        assert_eq!(scheduled_inputs(&sc, 2000.0).unwrap(), [0.0; 9]);
    }
}
