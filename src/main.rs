//! `sixdof` command-line interface.

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use sixdof::sim::scenario::{self, IntegratorKind, Scenario};
use sixdof::sim::simulation::{DataDir, Simulation};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "sixdof",
    version,
    about = "Verified 6-DOF spacecraft dynamics: the NESC orbital check cases"
)]
struct Cli {
    /// Directory of run-time data files (gravity fields, ephemerides). Default: $SIXDOF_DATA_DIR
    /// or the project's data/ directory.
    #[arg(long, global = true)]
    data_dir: Option<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the embedded cases.
    Cases,
    /// Print an embedded case's scenario file (TOML).
    Show { case: String },
    /// Run one case or scenario file and write its output rows as CSV.
    Run(RunArgs),
    /// Run every case and compare with every reference the project has.
    Verify(VerifyArgs),
}

#[derive(clap::Args)]
struct RunArgs {
    /// Embedded case id (see `sixdof cases`).
    #[arg(
        long,
        conflicts_with = "scenario",
        required_unless_present = "scenario"
    )]
    case: Option<String>,
    /// Scenario file (TOML).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Output CSV file.
    #[arg(long, short)]
    out: PathBuf,
    /// Integration step (RK4) or maximum step (adaptive), s.
    #[arg(long)]
    step: Option<f64>,
    /// Integrator: rk4 or bulirsch-stoer.
    #[arg(long)]
    integrator: Option<String>,
    /// Duration, s.
    #[arg(long)]
    duration: Option<f64>,
    /// SPICE kernels for the Sun and Moon (SPK, binary PCK, or a meta-kernel), separated by
    /// commas or semicolons; relative names in the data directory (with --fmu: the FMU's
    /// resources). Replaces the scenario's third_body.kernels.
    #[arg(long)]
    kernels: Option<String>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Run through this FMU (FMI 2.0 co-simulation, e.g. target/fmu/SixDof.fmu) with the Rust
    /// master instead of the in-process library.
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// With --fmu: let the FMU apply the scenario's scheduled loads itself (default: the
    /// master applies them through the FMU inputs).
    #[arg(long, requires = "fmu")]
    fmu_internal_loads: bool,
    /// With --fmu: communication step, s (default: the output interval, or its largest
    /// divisor that lands on the load switch times).
    #[arg(long, requires = "fmu")]
    comm_step: Option<f64>,
    /// Compare the run with this CSV (same column names as the output, rows matched on time)
    /// and print the max error per column group.
    #[arg(long)]
    compare: Option<PathBuf>,
}

#[derive(clap::Args)]
struct VerifyArgs {
    /// Verify one case only.
    #[arg(long)]
    case: Option<String>,
    /// Output folder for the report (report.html, junit.xml, summary.json).
    #[arg(long, default_value = "target/verify")]
    out: PathBuf,
    /// The packaged FMU to run the cases through. Default: target/fmu/SixDof.fmu, built with
    /// `cargo run --release -p fmu-build` when missing or older than the cdylib.
    #[arg(long)]
    fmu: Option<PathBuf>,
    /// Worker threads (default: the available cores).
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

fn load_scenario(case: &Option<String>, file: &Option<PathBuf>) -> Result<Scenario> {
    if let Some(id) = case {
        return Ok(scenario::case(id)?);
    }
    let path = file.as_ref().expect("clap requires --case or --scenario");
    Ok(Scenario::from_file(path)?)
}

fn progress_bar(total: f64, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(total.max(1.0) as u64);
    pb.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} s  {elapsed_precise} (eta {eta})",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    pb
}

fn run(args: RunArgs, data: &DataDir) -> Result<()> {
    let mut sc = load_scenario(&args.case, &args.scenario)?;
    if let Some(h) = args.step {
        sc.integrator.step_s = h;
    }
    if let Some(k) = &args.integrator {
        sc.integrator.kind = IntegratorKind::parse(k).map_err(anyhow::Error::msg)?;
    }
    if let Some(d) = args.duration {
        sc.run.duration_s = d;
    }
    if let Some(k) = &args.kernels {
        sc.third_body.kernels = sixdof::environment::spice::split_kernel_list(k);
        if sc.third_body.kernels.is_empty() {
            bail!("--kernels '{k}' names no kernel");
        }
    }
    sc.validate()?;
    // Open the output first: an unwritable path fails before an 8-hour run, not after it.
    let file = std::fs::File::create(&args.out)
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    let w = std::io::BufWriter::new(file);
    // Read the comparison file before the run, too.
    let reference = match &args.compare {
        Some(p) => Some(
            // The error names the file already (and its cause once).
            sixdof::reference::refdata::RefRows::load(p)
                .map_err(|e| anyhow::anyhow!("cannot read the comparison file: {e}"))?,
        ),
        None => None,
    };
    if let Some(fmu) = &args.fmu {
        let rows = run_through_fmu(&args, fmu, w)?;
        return compare_with(&args, reference.as_ref(), &rows);
    }
    if sc.constants_only && reference.is_some() {
        bail!(
            "--compare: case '{}' logs constants only; it has no output rows to compare",
            sc.name
        );
    }
    if sc.constants_only {
        sixdof::verify::write_constants_csv(w, &sc)
            .with_context(|| format!("writing {}", args.out.display()))?;
        return Ok(());
    }
    let mut sim = Simulation::new(&sc, data)?;
    let pb = progress_bar(sc.run.duration_s, args.quiet);
    pb.set_prefix(format!("case {}", sc.name));
    let rows = sim.run(|t| pb.set_position(t as u64))?;
    pb.finish_and_clear();
    for w in sim.warnings() {
        eprintln!("sixdof: warning: case {}: {w}", sc.name);
    }
    // The column set (names) follows the central body.
    sixdof::sim::outputs::write_csv_columns(
        w,
        &rows,
        sixdof::sim::outputs::columns_for(sc.central_body),
    )
    .with_context(|| format!("writing {}", args.out.display()))?;
    if !args.quiet {
        eprintln!("wrote {} rows to {}", rows.len(), args.out.display());
    }
    compare_with(&args, reference.as_ref(), &rows)
}

/// `run --compare FILE`: max errors per column group against the reference CSV.
fn compare_with(
    args: &RunArgs,
    reference: Option<&sixdof::reference::refdata::RefRows>,
    rows: &[sixdof::sim::outputs::Outputs],
) -> Result<()> {
    use sixdof::verify::compare::{compare_tables, format_comparison, table_from_outputs};
    let (Some(reference), Some(path)) = (reference, &args.compare) else {
        return Ok(());
    };
    let c = compare_tables(&table_from_outputs(rows), reference).map_err(anyhow::Error::msg)?;
    print!("{}", format_comparison(&c, &path.display().to_string()));
    if c.matched == 0 {
        bail!(
            "--compare: no row of {} has a time of the run",
            path.display()
        );
    }
    Ok(())
}

/// `run --fmu`: the case or scenario file through the packaged FMU with the Rust master.
fn run_through_fmu(
    args: &RunArgs,
    fmu: &std::path::Path,
    w: impl std::io::Write,
) -> Result<Vec<sixdof::sim::outputs::Outputs>> {
    use sixdof::fmi2::master::{run_case_through_fmu, FmuRunOptions, ScenarioSource};
    if args.integrator.is_some() {
        bail!("--integrator cannot be combined with --fmu (the FMU has no integrator parameter)");
    }
    let source = match (&args.case, &args.scenario) {
        (Some(c), _) => ScenarioSource::Case(c.clone()),
        (None, Some(p)) => ScenarioSource::File(p.clone()),
        (None, None) => bail!("--case or --scenario is required"),
    };
    let opts = FmuRunOptions {
        comm_step: args.comm_step,
        loads_through_inputs: !args.fmu_internal_loads,
        integration_step: args.step,
        duration: args.duration,
        ephemeris_kernels: args.kernels.clone(),
    };
    let central = source.load()?.central_body;
    let rows = run_case_through_fmu(fmu, &source, &opts)
        .with_context(|| format!("running through the FMU {}", fmu.display()))?;
    sixdof::sim::outputs::write_csv_columns(w, &rows, sixdof::sim::outputs::columns_for(central))
        .with_context(|| format!("writing {}", args.out.display()))?;
    if !args.quiet {
        eprintln!(
            "wrote {} rows to {} (through {})",
            rows.len(),
            args.out.display(),
            fmu.display()
        );
    }
    Ok(rows)
}

fn main() {
    let cli = Cli::parse();
    let data = cli
        .data_dir
        .clone()
        .map(DataDir)
        .unwrap_or_else(DataDir::default_for_cli);
    let result = match cli.command {
        Command::Cases => {
            for (id, _) in scenario::CASES {
                match scenario::case(id) {
                    Ok(sc) => println!("{id:<11} {}", sc.description),
                    Err(e) => println!("{id:<11} (invalid: {e})"),
                }
            }
            Ok(())
        }
        Command::Show { case } => scenario::case(&case)
            .map(|_| {
                let (_, text) = scenario::CASES
                    .iter()
                    .find(|(n, _)| n.eq_ignore_ascii_case(&case))
                    .expect("found");
                print!("{text}");
            })
            .map_err(anyhow::Error::from),
        Command::Run(args) => run(args, &data),
        Command::Verify(args) => verify(args, &data),
    };
    if let Err(e) = result {
        // One line: the chain of causes joined (anyhow's alternate form).
        eprintln!("sixdof: error: {e:#}");
        std::process::exit(1);
    }
}

fn verify(args: VerifyArgs, data: &DataDir) -> Result<()> {
    use sixdof::verify::{self, Runner, VerifyOptions};
    let ids: Vec<String> = match &args.case {
        Some(c) => {
            let sc = scenario::case(c)?;
            vec![sc.name]
        }
        None => scenario::CASES.iter().map(|(n, _)| n.to_string()).collect(),
    };
    let start = std::time::Instant::now();
    let fmu = verify::fmu::find_or_build(args.fmu.as_deref(), &mut |m| {
        if !args.quiet {
            eprintln!("verify: {m}")
        }
    })
    .context("no FMU to verify")?;
    // The report folder before the runs: an unwritable folder fails now, not after them.
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let opts = VerifyOptions {
        runner: Runner::Fmu {
            fmu: std::sync::Arc::new(sixdof::fmi2::master::Fmu::load(&fmu)?),
            path: fmu.clone(),
        },
        data: data.clone(),
        max_duration_s: None,
    };
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pb = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(ids.len() as u64)
    };
    pb.set_style(
        ProgressStyle::with_template(
            "verify [{bar:30}] {pos}/{len} cases  {elapsed_precise}  {msg}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    pb.enable_steady_tick(std::time::Duration::from_millis(250));
    let results = verify::verify_all(&ids, &opts, threads, &|m, done| {
        if done {
            pb.inc(1);
        } else {
            pb.set_message(m.to_string());
        }
    });
    pb.finish_and_clear();
    let summary = verify::print_table(&results);
    let secs = start.elapsed().as_secs_f64();
    let header = format!(
        "sixdof {} — {} case(s) run through {} with the Rust master; adaptive references in-process; {secs:.1} s on {threads} thread(s)",
        env!("CARGO_PKG_VERSION"),
        ids.len(),
        fmu.display()
    );
    let report = verify::report::write_report(&results, &header, &args.out)
        .with_context(|| format!("cannot write the report in {}", args.out.display()))?;
    let junit = verify::junit::write(&results, &args.out)
        .with_context(|| format!("cannot write junit.xml in {}", args.out.display()))?;
    let json = verify::json::write(&results, &header, &args.out)
        .with_context(|| format!("cannot write summary.json in {}", args.out.display()))?;
    println!("report: {} ({secs:.1} s)", report.display());
    println!("junit: {}; summary: {}", junit.display(), json.display());
    if !summary.ok() {
        bail!(
            "{} check(s) failed, {} case(s) not run (known reference-data discrepancies excluded)",
            summary.fail,
            summary.not_run
        );
    }
    Ok(())
}
