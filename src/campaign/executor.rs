//! The in-process executor: every run drives an [`Instance`], the object the FMU's C exports
//! wrap, through the same calls a master makes on `SixDof.fmu` (set `case` or `scenarioFile`,
//! set the plan's parameters by name through the variable table, enter and exit
//! initialization at t = 0, `doStep(t, output_interval)` up to the stop time, read the outputs
//! at t = 0 and after every step). So a run here is bit-identical to the same run stepped
//! through the FMU by fmpy: same code path, same arithmetic.
//!
//! Runs execute on a rayon pool (`threads` workers); each run's result depends on its plan
//! row alone.

use crate::campaign::dispersion::{output_vr, parameter_vr, Base, Plan};
use crate::fmi2::instance::{Instance, LogSink};
use crate::fmi2::variables::{VR_CASE, VR_SCENARIO_FILE};
use crate::sim::simulation::DataDir;
use rayon::prelude::*;
use std::path::Path;

/// One run's samples: `samples × outputs` values, row-major (time-major).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSeries {
    pub run_index: u64,
    pub times_s: Vec<f64>,
    /// `values[k * n_outputs + j]`: output j at `times_s[k]`.
    pub values: Vec<f64>,
}

/// How a run went.
#[derive(Debug, Clone, PartialEq)]
pub enum RunOutcome {
    Done(RunSeries),
    Failed { run_index: u64, error: String },
}

impl RunOutcome {
    pub fn run_index(&self) -> u64 {
        match self {
            RunOutcome::Done(s) => s.run_index,
            RunOutcome::Failed { run_index, .. } => *run_index,
        }
    }
}

/// What every run of a plan shares: the data directory, the base selection, the value
/// references (looked up once, by name, in the FMU's variable table).
pub struct Executor {
    data_dir: DataDir,
    /// `case` id, or the path of the base scenario written out for `scenarioFile`.
    base_case: Option<String>,
    base_file: Option<String>,
    param_vrs: Vec<u32>,
    output_vrs: Vec<u32>,
    stop_time_s: f64,
    output_interval_s: f64,
    samples: usize,
}

/// The time of sample k: k × the output interval (exact multiples, never an accumulated sum;
/// the Dask executor computes the same).
pub fn sample_time(k: usize, output_interval_s: f64) -> f64 {
    k as f64 * output_interval_s
}

impl Executor {
    /// `work_dir` receives the base scenario file when the plan's base is a scenario.
    pub fn new(plan: &Plan, data_dir: DataDir, work_dir: &Path) -> Result<Self, String> {
        let (base_case, base_file) = match &plan.campaign.base {
            Base::Case(c) => (Some(c.clone()), None),
            Base::ScenarioToml(t) => {
                std::fs::create_dir_all(work_dir)
                    .map_err(|e| format!("cannot create {}: {e}", work_dir.display()))?;
                let p = work_dir.join("base_scenario.toml");
                std::fs::write(&p, t).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
                let p = std::fs::canonicalize(&p).unwrap_or(p);
                (None, Some(p.display().to_string()))
            }
        };
        let param_vrs = plan
            .parameters
            .iter()
            .map(|p| {
                if p.ty != "Real" {
                    return Err(format!(
                        "plan parameter {} has type {}; the plans of this version set Real parameters only",
                        p.name, p.ty
                    ));
                }
                parameter_vr(&p.name)
                    .ok_or_else(|| format!("plan parameter {} is not a Real parameter of the FMU", p.name))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let output_vrs = plan
            .campaign
            .outputs
            .iter()
            .map(|o| output_vr(o).ok_or_else(|| format!("plan output {o} is not an FMU output")))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            data_dir,
            base_case,
            base_file,
            param_vrs,
            output_vrs,
            stop_time_s: plan.campaign.stop_time_s,
            output_interval_s: plan.campaign.output_interval_s,
            samples: plan.samples_per_run(),
        })
    }

    /// One run with these parameter values (plan column order); `values` empty = the nominal.
    pub fn run(&self, run_index: u64, values: &[f64]) -> RunOutcome {
        match self.run_inner(run_index, values, true) {
            Ok(s) => RunOutcome::Done(s),
            Err(error) => RunOutcome::Failed { run_index, error },
        }
    }

    /// The base scenario without any parameter set (the figures of merit's reference).
    pub fn nominal(&self) -> Result<RunSeries, String> {
        self.run_inner(u64::MAX, &[], false)
    }

    fn run_inner(&self, run_index: u64, values: &[f64], set: bool) -> Result<RunSeries, String> {
        let sink: LogSink = Box::new(|_, _, _| {});
        let mut inst = Instance::new("montecarlo", self.data_dir.clone(), false, sink);
        let e = |f: fmi2_export::Failure| f.message;
        match (&self.base_case, &self.base_file) {
            (Some(c), _) => inst
                .set_string(&[VR_CASE], std::slice::from_ref(c))
                .map_err(e)?,
            (_, Some(p)) => inst
                .set_string(&[VR_SCENARIO_FILE], std::slice::from_ref(p))
                .map_err(e)?,
            _ => unreachable!("a base is set"),
        };
        inst.setup_experiment(None, 0.0, Some(self.stop_time_s))
            .map_err(e)?;
        if set && !values.is_empty() {
            inst.set_real(&self.param_vrs, values).map_err(e)?;
        }
        inst.enter_initialization_mode().map_err(e)?;
        inst.exit_initialization_mode().map_err(e)?;
        let m = self.output_vrs.len();
        let mut out = vec![0.0; self.samples * m];
        let mut times = Vec::with_capacity(self.samples);
        inst.get_real(&self.output_vrs, &mut out[0..m]).map_err(e)?;
        times.push(0.0);
        for k in 1..self.samples {
            let t = sample_time(k - 1, self.output_interval_s);
            inst.do_step(t, self.output_interval_s).map_err(e)?;
            inst.get_real(&self.output_vrs, &mut out[k * m..(k + 1) * m])
                .map_err(e)?;
            times.push(sample_time(k, self.output_interval_s));
        }
        Ok(RunSeries {
            run_index,
            times_s: times,
            values: out,
        })
    }

    /// Every row of the plan (or only `only`), on `threads` workers, calling `progress` after
    /// each run. Results are in plan order.
    pub fn run_all(
        &self,
        plan: &Plan,
        threads: usize,
        only: Option<u64>,
        progress: &(dyn Fn() + Sync),
    ) -> Result<Vec<RunOutcome>, String> {
        let rows = plan.select_rows(only)?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build()
            .map_err(|e| format!("cannot start {threads} worker threads: {e}"))?;
        Ok(pool.install(|| {
            rows.par_iter()
                .map(|r| {
                    let o = self.run(r.run_index, &r.values);
                    progress();
                    o
                })
                .collect()
        }))
    }
}
