//! `sixdof` command-line interface.

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use sixdof::sim::scenario::{self, IntegratorKind, Scenario};
use sixdof::sim::simulation::{DataDir, Simulation};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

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
    /// Cost of one spherical-harmonics evaluation against the degree (CPU time per call; square
    /// fields of the given file, with and without the gradient tensor).
    Bench {
        /// Gravity field file in the data directory.
        #[arg(long, default_value = "earth_GGM05C.gfc")]
        field: String,
        /// Degrees, comma-separated.
        #[arg(long, default_value = "2,4,8,16,36,70,120,360", value_delimiter = ',')]
        degrees: Vec<usize>,
        /// Evaluations per degree and kind: the largest degree's count, scaled up by the
        /// ratio of terms for the smaller ones (capped at 2 000 000).
        #[arg(long, default_value_t = 200)]
        iterations: u64,
    },
    /// Monte Carlo dispersion campaigns: plan, run (in-process, all cores), reduce, report,
    /// bench (see docs/montecarlo.md).
    #[command(subcommand)]
    Montecarlo(McCommand),
}

#[derive(Subcommand)]
enum McCommand {
    /// Draw every run's dispersed inputs from a dispersion file (TOML) and write PLAN.json.
    Plan {
        dispersion: PathBuf,
        #[arg(long, short)]
        out: PathBuf,
    },
    /// Execute a plan in-process (rayon) and write the results directory (then reduce it).
    Run {
        plan: PathBuf,
        #[arg(long)]
        out_dir: PathBuf,
        /// Worker threads (default: the available cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Replay this run alone (its rows are bit-identical to the campaign's).
        #[arg(long)]
        run_index: Option<u64>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Finished runs held in memory before they are written (the memory bound; default
        /// max(64, 16 × threads)).
        #[arg(long)]
        buffer_runs: Option<usize>,
    },
    /// Compute runs.parquet/runs.csv (final values, figures of merit) from a plan and the
    /// time series of either executor in DIR.
    Reduce { plan: PathBuf, dir: PathBuf },
    /// Write DIR/report.html (percentile bands, LVLH scatter with the 3σ ellipse,
    /// figure-of-merit histograms, the dispersion table).
    Report { plan: PathBuf, dir: PathBuf },
    /// Throughput of the in-process executor: runs/s of a campaign of case 2 (small LVLH
    /// initial-state errors) on each thread count.
    Bench {
        #[arg(long, default_value_t = 1000)]
        runs: u64,
        #[arg(long, default_value_t = 3600.0)]
        stop_time: f64,
        #[arg(long, default_value_t = 60.0)]
        output_interval: f64,
        /// Thread counts to time, comma-separated.
        #[arg(long, default_value = "1,2", value_delimiter = ',')]
        threads: Vec<usize>,
        /// Passes over the thread counts, interleaved (1, 2, 1, 2, …): a virtual machine's core
        /// speed drifts by ±15 % over a minute, so one pass can mislead; the summary is the
        /// median of each thread count's rates.
        #[arg(long, default_value_t = 1)]
        repeat: usize,
    },
}

/// `sixdof bench`: the harmonics cost curve (the README's table).
fn bench(data: &DataDir, field: &str, degrees: &[usize], iterations: u64) -> Result<()> {
    use sixdof::environment::gravity::{GravityField, SphericalHarmonicGravity};
    let path = data.file(field);
    let f = GravityField::from_gfc_file(&path)
        .with_context(|| format!("reading {}", path.display()))?;
    // Station-like Earth-fixed point (≈ 350 km altitude, 51° latitude).
    let r = sixdof::math::Vec3::new(-4_292_653.41, 955_168.47, 5_139_356.57)
        * (f.radius_m / 6_378_136.3);
    let top = degrees.iter().copied().max().unwrap_or(2) as f64;
    println!(
        "{}: CPU time per evaluation (best of 3 batches)",
        path.display()
    );
    println!(
        "{:>7} {:>10} {:>16} {:>22}",
        "degree", "calls", "acceleration", "acceleration + tensor"
    );
    for &n in degrees {
        let mut sh = SphericalHarmonicGravity::new(&f, n, n)
            .with_context(|| format!("degree {n} of {}", path.display()))?;
        let calls = ((iterations as f64 * (top / n as f64).powi(2)) as u64).clamp(1, 2_000_000);
        let mut time = |grad: bool| {
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                let c0 = cpu_seconds();
                for _ in 0..calls {
                    let x = std::hint::black_box(&r);
                    if grad {
                        std::hint::black_box(sh.evaluate_with_gradient(x));
                    } else {
                        std::hint::black_box(sh.acceleration(x));
                    }
                }
                best = best.min((cpu_seconds() - c0) / calls as f64);
            }
            best
        };
        let (a, g) = (time(false), time(true));
        let fmt = |s: f64| {
            if s < 1e-6 {
                format!("{:.1} ns", s * 1e9)
            } else if s < 1e-3 {
                format!("{:.2} µs", s * 1e6)
            } else {
                format!("{:.3} ms", s * 1e3)
            }
        };
        println!("{n:>7} {calls:>10} {:>16} {:>22}", fmt(a), fmt(g));
    }
    Ok(())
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

/// What SIGINT/SIGTERM set: `stop` (checked before every integration step and at every
/// row) and the number of the signal; a second signal ends the process at once.
struct Signals {
    stop: Arc<AtomicBool>,
    which: Arc<AtomicUsize>,
}

fn install_signal_handlers() -> Result<Signals> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let stop = Arc::new(AtomicBool::new(false));
    let which = Arc::new(AtomicUsize::new(0));
    for sig in [SIGINT, SIGTERM] {
        // Registered first, so it sees the flag as the previous signal left it.
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(&stop))?;
        signal_hook::flag::register(sig, Arc::clone(&stop))?;
        signal_hook::flag::register_usize(sig, Arc::clone(&which), sig as usize)?;
    }
    Ok(Signals { stop, which })
}

/// The `--out` file of a run: rows stream into `OUT.partial` beside it, renamed to `OUT` only
/// when the run has succeeded (an existing `OUT` is never truncated before that); on a failure
/// or an interrupt the rows done stay in `OUT.partial`. A character device or FIFO
/// (`/dev/stdout`, `/dev/full`) is written directly, every write checked.
struct OutFile {
    out: PathBuf,
    partial: Option<PathBuf>,
    w: std::io::BufWriter<std::fs::File>,
    line: String,
    rows: u64,
    /// The CSV columns (the central body's set), chosen with the header.
    columns: &'static [sixdof::sim::outputs::Column],
}

fn partial_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".partial");
    PathBuf::from(p)
}

/// (device, inode) of an existing file.
fn file_id(p: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(p).ok().map(|m| (m.dev(), m.ino()))
}

impl OutFile {
    /// Refuses an `--out` (or its `.partial`) that is one of the run's input files, by file
    /// identity (so links and `./` spellings count), before anything is written.
    fn create(out: &Path, inputs: &[(&str, PathBuf)]) -> Result<Self> {
        // A symbolic link is followed, so the partial file lies beside the file it names
        // (`/dev/stdout` redirected to a file must not become `/dev/stdout.partial`); a link
        // that resolves to no path (a pipe) is written directly below.
        let is_link = std::fs::symlink_metadata(out).is_ok_and(|m| m.file_type().is_symlink());
        let resolved;
        let out = match (is_link, is_link.then(|| std::fs::canonicalize(out))) {
            (true, Some(Ok(p))) => {
                resolved = p;
                resolved.as_path()
            }
            _ => out,
        };
        let partial = partial_path(out);
        for candidate in [out, partial.as_path()] {
            let Some(id) = file_id(candidate) else {
                continue;
            };
            for (what, input) in inputs {
                if file_id(input) == Some(id) {
                    bail!(
                        "--out {}: {} is the {what} {} of this run: refusing to overwrite an input",
                        out.display(),
                        candidate.display(),
                        input.display()
                    );
                }
            }
        }
        let meta = std::fs::metadata(out).ok();
        let direct = match &meta {
            Some(m) if m.is_dir() => bail!("--out {} is a directory", out.display()),
            Some(m) => !m.file_type().is_file(),
            None => false,
        };
        let (path, partial) = if direct {
            (out.to_path_buf(), None)
        } else {
            (partial.clone(), Some(partial))
        };
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create(!direct)
            .truncate(!direct)
            .open(&path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Self {
            out: out.to_path_buf(),
            partial,
            w: std::io::BufWriter::new(file),
            line: String::new(),
            rows: 0,
            columns: sixdof::sim::outputs::COLUMNS,
        })
    }

    fn writing(&self) -> &Path {
        self.partial.as_deref().unwrap_or(&self.out)
    }

    fn write(&mut self, bytes: &[u8]) -> Result<()> {
        use std::io::Write as _;
        let path = self.writing().display().to_string();
        self.w
            .write_all(bytes)
            .with_context(|| format!("writing {path}"))
    }

    fn header(&mut self, columns: &'static [sixdof::sim::outputs::Column]) -> Result<()> {
        self.columns = columns;
        let h = sixdof::sim::outputs::csv_header_of(columns);
        self.write(h.as_bytes())
    }

    fn row(&mut self, o: &sixdof::sim::outputs::Outputs) -> Result<()> {
        let mut line = std::mem::take(&mut self.line);
        sixdof::sim::outputs::csv_line_of(o, self.columns, &mut line);
        let r = self.write(line.as_bytes());
        self.line = line;
        self.rows += 1;
        r
    }

    /// Flushes, syncs and renames `OUT.partial` to `OUT`: the rows written.
    fn commit(self) -> Result<u64> {
        let path = self.writing().to_path_buf();
        let file = self
            .w
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("writing {}", path.display()))?;
        if let Some(partial) = &self.partial {
            file.sync_all()
                .with_context(|| format!("writing {}", path.display()))?;
            std::fs::rename(partial, &self.out).with_context(|| {
                format!(
                    "cannot rename {} to {}",
                    partial.display(),
                    self.out.display()
                )
            })?;
        }
        Ok(self.rows)
    }

    /// After a failure: flushes what was written (best effort) and says where it is.
    fn abandon(mut self) -> String {
        use std::io::Write as _;
        let flushed = self.w.flush().is_ok();
        let rows = self.rows;
        match (&self.partial, flushed) {
            (Some(p), true) => format!(
                "{rows} row(s) done kept in {} ({} not written)",
                p.display(),
                self.out.display()
            ),
            (Some(p), false) => format!(
                "the {rows} row(s) done could not all be written to {} ({} not written)",
                p.display(),
                self.out.display()
            ),
            (None, _) => format!("{rows} row(s) written to {}", self.out.display()),
        }
    }
}

/// Keeps the rows of a run that a `--compare` file has a time for (the comparison needs no
/// others, so memory follows the reference, not the run).
struct CompareRows {
    times: Option<Vec<f64>>,
    rows: Vec<sixdof::sim::outputs::Outputs>,
}

impl CompareRows {
    fn new(reference: Option<&sixdof::reference::refdata::RefRows>) -> Self {
        let times = reference.and_then(|r| {
            let j = r.names.iter().position(|n| n == "time")?;
            let mut t: Vec<f64> = r.rows.iter().map(|row| row[j]).collect();
            t.sort_by(f64::total_cmp);
            Some(t)
        });
        Self {
            times: reference.map(|_| times.unwrap_or_default()),
            rows: Vec::new(),
        }
    }

    fn offer(&mut self, o: &sixdof::sim::outputs::Outputs) {
        let Some(times) = &self.times else { return };
        let tol = 1e-6 * o.time_s.abs().max(1.0);
        let i = times.partition_point(|t| *t < o.time_s - tol);
        if times.get(i).is_some_and(|t| (t - o.time_s).abs() <= tol) {
            self.rows.push(*o);
        }
    }
}

fn run(args: RunArgs, data: &DataDir, signals: Signals) -> Result<()> {
    let stop = signals.stop;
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
    // Every file the run reads: --out may be none of them.
    let mut inputs: Vec<(&str, PathBuf)> = Vec::new();
    if let Some(p) = &args.scenario {
        inputs.push(("scenario file", p.clone()));
    }
    if let Some(p) = &args.compare {
        inputs.push(("comparison file", p.clone()));
    }
    if let Some(p) = &args.fmu {
        inputs.push(("FMU", p.clone()));
    }
    if sc.gravity.model == scenario::GravityModelKind::SphericalHarmonics {
        inputs.push(("gravity field", data.file(&sc.gravity.field)));
    }
    if sc.third_body.sun || sc.third_body.moon {
        inputs.push(("ephemeris", data.file(&sc.third_body.ephemeris)));
    }
    // Read the comparison file before the run.
    let reference = match &args.compare {
        Some(p) => Some(
            // The error names the file already (and its cause once).
            sixdof::reference::refdata::RefRows::load(p)
                .map_err(|e| anyhow::anyhow!("cannot read the comparison file: {e}"))?,
        ),
        None => None,
    };
    if sc.constants_only && reference.is_some() {
        bail!(
            "--compare: case '{}' logs constants only; it has no output rows to compare",
            sc.name
        );
    }
    if sc.constants_only && args.fmu.is_none() {
        let mut out = OutFile::create(&args.out, &inputs)?;
        let mut buf = Vec::new();
        sixdof::verify::write_constants_csv(&mut buf, &sc)
            .with_context(|| format!("writing {}", args.out.display()))?;
        out.write(&buf)?;
        out.commit()?;
        return Ok(());
    }
    if args.fmu.is_some() && args.integrator.is_some() {
        bail!("--integrator cannot be combined with --fmu (the FMU has no integrator parameter)");
    }
    // The simulation is built before the output is opened: a scenario that cannot run leaves
    // no file behind. The output is opened before the run: an unwritable path fails at once.
    let mut sim = match &args.fmu {
        None => {
            let mut sim = Simulation::new(&sc, data)?;
            sim.set_interrupt(Arc::clone(&stop));
            Some(sim)
        }
        Some(_) => None,
    };
    let mut out = OutFile::create(&args.out, &inputs)?;
    // The column set (names) follows the central body.
    out.header(sixdof::sim::outputs::columns_for(sc.central_body))?;
    let mut kept = CompareRows::new(reference.as_ref());
    let pb = progress_bar(sc.run.duration_s, args.quiet || args.fmu.is_some());
    pb.set_prefix(format!("case {}", sc.name));
    let mut sink = |o: &sixdof::sim::outputs::Outputs| -> Result<()> {
        out.row(o)?;
        kept.offer(o);
        pb.set_position(o.time_s as u64);
        if stop.load(Ordering::Relaxed) {
            bail!("interrupted");
        }
        Ok(())
    };
    let result = match (&mut sim, &args.fmu) {
        (Some(sim), _) => sim.run_streaming(|o| sink(o)),
        (None, Some(fmu)) => run_through_fmu(&args, fmu, &mut sink),
        (None, None) => unreachable!("a simulation or an FMU"),
    };
    pb.finish_and_clear();
    if let Some(sim) = &sim {
        for w in sim.warnings() {
            eprintln!("sixdof: warning: case {}: {w}", sc.name);
        }
    }
    if let Err(e) = result {
        let kept_msg = out.abandon();
        if stop.load(Ordering::Relaxed) {
            let signal = signals.which.load(Ordering::Relaxed);
            let name = match signal {
                2 => "SIGINT",
                15 => "SIGTERM",
                _ => "a signal",
            };
            eprintln!("sixdof: interrupted by {name}: {kept_msg}");
            std::process::exit(128 + if signal == 0 { 2 } else { signal as i32 });
        }
        return Err(e.context(kept_msg));
    }
    let rows = out.commit()?;
    if !args.quiet {
        match &args.fmu {
            Some(f) => eprintln!(
                "wrote {rows} rows to {} (through {})",
                args.out.display(),
                f.display()
            ),
            None => eprintln!("wrote {rows} rows to {}", args.out.display()),
        }
    }
    compare_with(&args, reference.as_ref(), &kept.rows)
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

/// `run --fmu`: the case or scenario file through the packaged FMU with the Rust master, each
/// row handed to `sink` as it is read.
fn run_through_fmu(
    args: &RunArgs,
    fmu: &std::path::Path,
    sink: &mut dyn FnMut(&sixdof::sim::outputs::Outputs) -> Result<()>,
) -> Result<()> {
    use sixdof::fmi2::master::{run_case_with_fmu_streaming, Fmu, FmuRunOptions, ScenarioSource};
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
    let loaded = Fmu::load(fmu)?;
    run_case_with_fmu_streaming(&loaded, &source, &opts, sink)
        .with_context(|| format!("running through the FMU {}", fmu.display()))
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
        Command::Run(args) => install_signal_handlers().and_then(|sig| run(args, &data, sig)),
        Command::Verify(args) => verify(args, &data),
        Command::Bench {
            field,
            degrees,
            iterations,
        } => bench(&data, &field, &degrees, iterations),
        Command::Montecarlo(c) => montecarlo(c, &data),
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

fn read_plan(path: &Path) -> Result<sixdof::campaign::dispersion::Plan> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read the plan {}", path.display()))?;
    sixdof::campaign::dispersion::Plan::from_json(&text, &path.display().to_string())
        .map_err(anyhow::Error::msg)
}

fn montecarlo(c: McCommand, data: &DataDir) -> Result<()> {
    use sixdof::campaign::{dispersion, executor::Executor, report, results};
    let threads_or_all = |t: Option<usize>| {
        t.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    };
    match c {
        McCommand::Plan { dispersion: d, out } => {
            let text = std::fs::read_to_string(&d)
                .with_context(|| format!("cannot read the dispersion file {}", d.display()))?;
            let plan = dispersion::plan(&text, &d).map_err(anyhow::Error::msg)?;
            std::fs::write(&out, plan.to_json())
                .with_context(|| format!("cannot write {}", out.display()))?;
            println!(
                "plan: {} ({} runs × {} parameters)",
                out.display(),
                plan.rows.len(),
                plan.parameters.len()
            );
            Ok(())
        }
        McCommand::Run {
            plan,
            out_dir,
            threads,
            run_index,
            quiet,
            buffer_runs,
        } => {
            let p = read_plan(&plan)?;
            let ex = Executor::new(&p, data.clone(), &out_dir).map_err(anyhow::Error::msg)?;
            let n = run_index.map_or(p.rows.len() as u64, |_| 1);
            let pb = if quiet {
                ProgressBar::hidden()
            } else {
                ProgressBar::new(n)
            };
            pb.set_style(
                ProgressStyle::with_template(
                    "montecarlo [{bar:30}] {pos}/{len} runs  {elapsed_precise} (eta {eta})",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            let threads = threads_or_all(threads);
            let start = std::time::Instant::now();
            let buffer = buffer_runs.unwrap_or_else(|| results::default_buffer_runs(threads));
            let sum =
                results::run_streaming(&out_dir, &p, &ex, threads, run_index, buffer, &|| {
                    pb.inc(1)
                })
                .map_err(anyhow::Error::msg)?;
            pb.finish_and_clear();
            let secs = start.elapsed().as_secs_f64();
            let runs = sum.done + sum.failed;
            let failed = sum.failed;
            println!(
                "{runs} run(s) in {secs:.1} s on {threads} thread(s) ({:.2} runs/s), {failed} failed: {}",
                runs as f64 / secs,
                out_dir.display()
            );
            // A replay's directory is complete for its one run: reduce over that row alone.
            let reduced_plan = p.restricted(run_index).map_err(anyhow::Error::msg)?;
            results::reduce(&reduced_plan, &out_dir, &ex).map_err(anyhow::Error::msg)?;
            println!("per-run table: {}", out_dir.join("runs.parquet").display());
            if failed > 0 {
                bail!(
                    "{failed} run(s) failed (see {})",
                    out_dir.join("status.json").display()
                );
            }
            Ok(())
        }
        McCommand::Reduce { plan, dir } => {
            let p = read_plan(&plan)?;
            let ex = Executor::new(&p, data.clone(), &dir).map_err(anyhow::Error::msg)?;
            let t = results::reduce(&p, &dir, &ex).map_err(anyhow::Error::msg)?;
            println!(
                "per-run table: {} ({} runs)",
                dir.join("runs.parquet").display(),
                t.rows()
            );
            Ok(())
        }
        McCommand::Report { plan, dir } => {
            let p = read_plan(&plan)?;
            let ts = results::read_parquet(&dir.join("timeseries.parquet"))
                .map_err(anyhow::Error::msg)?;
            let runs =
                results::read_parquet(&dir.join("runs.parquet")).map_err(anyhow::Error::msg)?;
            let html = report::report_html(&p, &ts, &runs).map_err(anyhow::Error::msg)?;
            let out = dir.join("report.html");
            std::fs::write(&out, html)
                .with_context(|| format!("cannot write {}", out.display()))?;
            println!("report: {}", out.display());
            Ok(())
        }
        McCommand::Bench {
            runs,
            stop_time,
            output_interval,
            threads,
            repeat,
        } => {
            let toml = format!(
                "name = \"bench-case2\"\nseed = 1\nruns = {runs}\ncase = \"2\"\nstop_time_s = {stop_time:?}\noutput_interval_s = {output_interval:?}\n\n[initial_state]\nposition_lvlh_m = [{{ dist = \"normal\", sigma = 10.0 }}, {{ dist = \"normal\", sigma = 10.0 }}, {{ dist = \"normal\", sigma = 10.0 }}]\nvelocity_lvlh_m_s = [{{ dist = \"normal\", sigma = 0.01 }}, {{ dist = \"normal\", sigma = 0.01 }}, {{ dist = \"normal\", sigma = 0.01 }}]\n"
            );
            let p = dispersion::plan(&toml, Path::new("bench.toml")).map_err(anyhow::Error::msg)?;
            let dir = std::env::temp_dir();
            let ex = Executor::new(&p, data.clone(), &dir).map_err(anyhow::Error::msg)?;
            let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
            println!(
                "case 2 at 32 Hz, {stop_time} s, outputs every {output_interval} s, {runs} runs; load average before: {}",
                load.trim()
            );
            let mut rates: Vec<Vec<f64>> = vec![Vec::new(); threads.len()];
            for pass in 0..repeat.max(1) {
                for (i, &t) in threads.iter().enumerate() {
                    let cpu0 = cpu_seconds();
                    let start = std::time::Instant::now();
                    let out = ex
                        .run_all(&p, t, None, &|| {})
                        .map_err(anyhow::Error::msg)?;
                    let secs = start.elapsed().as_secs_f64();
                    let cpu = cpu_seconds() - cpu0;
                    let rate = out.len() as f64 / secs;
                    rates[i].push(rate);
                    println!(
                        "pass {}: {t} thread(s): {rate:.2} runs/s ({secs:.1} s wall, {cpu:.1} s CPU, {:.1} ms CPU per run)",
                        pass + 1,
                        1e3 * cpu / out.len() as f64
                    );
                }
            }
            let median = |v: &[f64]| {
                let mut v = v.to_vec();
                v.sort_by(f64::total_cmp);
                sixdof::campaign::stats::percentile_sorted(&v, 0.5)
            };
            let first = median(&rates[0]);
            for (t, r) in threads.iter().zip(&rates) {
                let m = median(r);
                println!(
                    "{t} thread(s): median {m:.2} runs/s over {} pass(es), ×{:.2} vs {} thread(s)",
                    r.len(),
                    m / first,
                    threads[0]
                );
            }
            Ok(())
        }
    }
}

/// User + system CPU time of this process, s (getrusage).
fn cpu_seconds() -> f64 {
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: getrusage writes the struct it is given.
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(u.ru_utime) + tv(u.ru_stime)
}
