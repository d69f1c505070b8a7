//! How the verification runs a case: through the packaged FMU with the Rust master, or
//! in-process with the library.

use crate::sim::outputs::Outputs;
use crate::sim::scenario::Scenario;
use crate::sim::simulation::{DataDir, Simulation};
use std::path::PathBuf;

/// How the cases are run.
#[derive(Clone)]
pub enum Runner {
    /// Through this packaged FMU with the Rust master ([`crate::fmi2::master`]), unpacked once
    /// for every run of the verification.
    Fmu {
        path: PathBuf,
        fmu: std::sync::Arc<crate::fmi2::master::Fmu>,
    },
    /// In-process with the library (tests of the verification machinery itself).
    Library,
}

impl std::fmt::Debug for Runner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Runner::Fmu { path, .. } => f.debug_tuple("Fmu").field(path).finish(),
            Runner::Library => f.write_str("Library"),
        }
    }
}

/// Options of a verification.
#[derive(Debug, Clone)]
pub struct VerifyOptions {
    pub runner: Runner,
    /// Data files of the in-process runs (the adaptive reference runs).
    pub data: DataDir,
    /// Shortens every run to at most this many seconds (tests of the report).
    pub max_duration_s: Option<f64>,
}

fn temp_scenario_path() -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    std::env::temp_dir().join(format!(
        "sixdof-verify-{}-{}.toml",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ))
}

impl VerifyOptions {
    /// Runs a scenario with the runner. `case_id` names the embedded case when `sc` is it
    /// unmodified (the FMU then selects it by its `case` parameter); otherwise the scenario
    /// goes to the FMU as a scenario file.
    pub fn run(&self, sc: &Scenario, case_id: Option<&str>) -> anyhow::Result<Vec<Outputs>> {
        match &self.runner {
            Runner::Library => Ok(Simulation::new(sc, &self.data)?.run(|_| {})?),
            Runner::Fmu { fmu, .. } => {
                use crate::fmi2::master::{run_case_with_fmu, FmuRunOptions, ScenarioSource};
                let opts = FmuRunOptions::default();
                match case_id {
                    Some(id) => run_case_with_fmu(fmu, &ScenarioSource::Case(id.into()), &opts),
                    None => {
                        let file = temp_scenario_path();
                        std::fs::write(&file, sc.to_toml())?;
                        let r = run_case_with_fmu(fmu, &ScenarioSource::File(file.clone()), &opts);
                        let _ = std::fs::remove_file(&file);
                        r
                    }
                }
            }
        }
    }

    pub(super) fn runner_label(&self) -> String {
        match &self.runner {
            Runner::Fmu { path, .. } => {
                format!("through the FMU {} (Rust master)", path.display())
            }
            Runner::Library => "in-process (library)".into(),
        }
    }
}
