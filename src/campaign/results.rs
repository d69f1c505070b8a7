//! The results directory of a campaign (the contract of `docs/montecarlo.md`): the raw time
//! series (`timeseries.parquet`, + `timeseries.csv` when small), `status.json`, and the
//! per-run table `runs.parquet`/`runs.csv` that [`reduce`] computes from the plan and the time
//! series, whichever executor wrote them.
//!
//! Parquet is written with the `parquet` crate's column writer (plain REQUIRED INT64/DOUBLE
//! columns, no dictionary, uncompressed) and read with its column reader, which also takes
//! what pyarrow writes (OPTIONAL columns, dictionary pages, Snappy).

use crate::campaign::dispersion::Plan;
use crate::campaign::executor::{Executor, RunOutcome, RunSeries};
use crate::frames::attitude::t_j2000_to_lvlh;
use crate::math::{Quat, Vec3};
use parquet::basic::{ConvertedType, Repetition, Type as PhysicalType};
use parquet::column::reader::ColumnReader;
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// CSV copies are written when a table has at most this many rows.
pub const CSV_MAX_ROWS: usize = 200_000;

/// A column of a table.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    I64(Vec<i64>),
    F64(Vec<f64>),
    Str(Vec<String>),
}

impl Column {
    pub fn len(&self) -> usize {
        match self {
            Column::I64(v) => v.len(),
            Column::F64(v) => v.len(),
            Column::Str(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn f64s(&self) -> Option<&[f64]> {
        match self {
            Column::F64(v) => Some(v),
            _ => None,
        }
    }

    pub fn i64s(&self) -> Option<&[i64]> {
        match self {
            Column::I64(v) => Some(v),
            _ => None,
        }
    }
}

/// A named-column table.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub names: Vec<String>,
    pub columns: Vec<Column>,
}

impl Table {
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    pub fn column(&self, name: &str) -> Option<&Column> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| &self.columns[i])
    }

    pub fn push(&mut self, name: impl Into<String>, c: Column) {
        self.names.push(name.into());
        self.columns.push(c);
    }
}

fn pq_err(path: &Path) -> impl Fn(parquet::errors::ParquetError) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

/// A Parquet file written one row group at a time (REQUIRED columns, plain encoding,
/// uncompressed): memory holds one group, never the whole file. Written to `*.parquet.partial`
/// and renamed on [`ParquetStream::close`], so a crash never leaves a truncated file.
pub struct ParquetStream {
    path: std::path::PathBuf,
    tmp: std::path::PathBuf,
    writer: SerializedFileWriter<std::fs::File>,
}

impl ParquetStream {
    /// A file with the columns (names and types) of `like`; `like`'s rows are not written.
    pub fn create(path: &Path, like: &Table) -> Result<Self, String> {
        let e = pq_err(path);
        let fields = like
            .names
            .iter()
            .zip(&like.columns)
            .map(|(n, c)| {
                let b = match c {
                    Column::I64(_) => Type::primitive_type_builder(n, PhysicalType::INT64),
                    Column::F64(_) => Type::primitive_type_builder(n, PhysicalType::DOUBLE),
                    Column::Str(_) => Type::primitive_type_builder(n, PhysicalType::BYTE_ARRAY)
                        .with_converted_type(ConvertedType::UTF8),
                };
                b.with_repetition(Repetition::REQUIRED)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(&e)?;
        let schema = Arc::new(
            Type::group_type_builder("schema")
                .with_fields(fields)
                .build()
                .map_err(&e)?,
        );
        let props = Arc::new(
            WriterProperties::builder()
                .set_dictionary_enabled(false)
                .build(),
        );
        let tmp = path.with_extension("parquet.partial");
        let file = std::fs::File::create(&tmp).map_err(|x| format!("{}: {x}", tmp.display()))?;
        let writer = SerializedFileWriter::new(file, schema, props).map_err(&e)?;
        Ok(Self {
            path: path.to_path_buf(),
            tmp,
            writer,
        })
    }

    /// Appends `t`'s rows as one row group (columns as in [`ParquetStream::create`]).
    pub fn write_group(&mut self, t: &Table) -> Result<(), String> {
        let path = self.path.clone();
        let e = pq_err(&path);
        let mut rg = self.writer.next_row_group().map_err(&e)?;
        let mut i = 0;
        while let Some(mut col) = rg.next_column().map_err(&e)? {
            match &t.columns[i] {
                Column::I64(v) => {
                    col.typed::<Int64Type>()
                        .write_batch(v, None, None)
                        .map_err(&e)?;
                }
                Column::F64(v) => {
                    col.typed::<DoubleType>()
                        .write_batch(v, None, None)
                        .map_err(&e)?;
                }
                Column::Str(v) => {
                    let b: Vec<ByteArray> = v.iter().map(|s| ByteArray::from(s.as_str())).collect();
                    col.typed::<ByteArrayType>()
                        .write_batch(&b, None, None)
                        .map_err(&e)?;
                }
            }
            col.close().map_err(&e)?;
            i += 1;
        }
        rg.close().map_err(&e)?;
        Ok(())
    }

    /// Writes the footer and moves the file into place.
    pub fn close(self) -> Result<(), String> {
        let e = pq_err(&self.path);
        self.writer.close().map_err(&e)?;
        std::fs::rename(&self.tmp, &self.path).map_err(|x| format!("{}: {x}", self.path.display()))
    }
}

/// Writes `t` as Parquet: one row group, REQUIRED columns, plain encoding, uncompressed.
pub fn write_parquet(path: &Path, t: &Table) -> Result<(), String> {
    let mut w = ParquetStream::create(path, t)?;
    w.write_group(t)?;
    w.close()
}

/// Reads a Parquet file of flat INT64/DOUBLE/UTF8 columns (REQUIRED or OPTIONAL without nulls).
pub fn read_parquet(path: &Path) -> Result<Table, String> {
    let mut all: Option<Table> = None;
    let schema = read_parquet_groups(path, &mut |g: Table| {
        match all.as_mut() {
            None => all = Some(g),
            Some(t) => {
                for (a, b) in t.columns.iter_mut().zip(g.columns) {
                    match (a, b) {
                        (Column::I64(x), Column::I64(y)) => x.extend(y),
                        (Column::F64(x), Column::F64(y)) => x.extend(y),
                        (Column::Str(x), Column::Str(y)) => x.extend(y),
                        _ => unreachable!("every group has the file's schema"),
                    }
                }
            }
        }
        Ok(())
    })?;
    Ok(all.unwrap_or(schema))
}

/// Reads a Parquet file one row group at a time, handing each to `f` as a table (the first
/// call gets an empty table with the file's columns, so a file without rows still has its
/// schema): memory holds one row group.
pub fn read_parquet_groups(
    path: &Path,
    f: &mut dyn FnMut(Table) -> Result<(), String>,
) -> Result<Table, String> {
    let e = pq_err(path);
    let file = std::fs::File::open(path).map_err(|x| format!("{}: {x}", path.display()))?;
    let reader = SerializedFileReader::new(file).map_err(&e)?;
    let md = reader.metadata();
    let sd = md.file_metadata().schema_descr();
    let mut t = Table::default();
    for c in sd.columns() {
        t.names.push(c.name().to_string());
        t.columns.push(match c.physical_type() {
            PhysicalType::INT64 => Column::I64(Vec::new()),
            PhysicalType::DOUBLE => Column::F64(Vec::new()),
            PhysicalType::BYTE_ARRAY => Column::Str(Vec::new()),
            other => {
                return Err(format!(
                    "{}: column {} has type {other}, not INT64/DOUBLE/UTF8",
                    path.display(),
                    c.name()
                ))
            }
        });
    }
    let empty = t.clone();
    f(empty.clone())?;
    for g in 0..md.num_row_groups() {
        let mut t = empty.clone();
        let rg = reader.get_row_group(g).map_err(&e)?;
        let n = rg.metadata().num_rows() as usize;
        for (ci, col) in t.columns.iter_mut().enumerate() {
            let max_def = sd.column(ci).max_def_level();
            let mut def: Vec<i16> = Vec::new();
            let name = &t.names[ci];
            let null_err = || {
                format!(
                    "{}: column {name} has a null in row group {g}",
                    path.display()
                )
            };
            macro_rules! read_all {
                ($r:expr, $buf:expr) => {{
                    let mut got = 0;
                    while got < n {
                        def.clear();
                        let (recs, _, _) = $r
                            .read_records(
                                n - got,
                                if max_def > 0 { Some(&mut def) } else { None },
                                None,
                                $buf,
                            )
                            .map_err(&e)?;
                        if recs == 0 {
                            return Err(format!(
                                "{}: column {name} ends early in row group {g}",
                                path.display()
                            ));
                        }
                        if def.iter().any(|d| *d < max_def) {
                            return Err(null_err());
                        }
                        got += recs;
                    }
                }};
            }
            match (rg.get_column_reader(ci).map_err(&e)?, col) {
                (ColumnReader::Int64ColumnReader(mut r), Column::I64(v)) => read_all!(r, v),
                (ColumnReader::DoubleColumnReader(mut r), Column::F64(v)) => read_all!(r, v),
                (ColumnReader::ByteArrayColumnReader(mut r), Column::Str(v)) => {
                    let mut b: Vec<ByteArray> = Vec::new();
                    read_all!(r, &mut b);
                    for x in b {
                        v.push(
                            x.as_utf8()
                                .map_err(|_| {
                                    format!("{}: column {name} is not UTF-8", path.display())
                                })?
                                .to_string(),
                        );
                    }
                }
                _ => unreachable!("reader type follows the physical type"),
            }
        }
        f(t)?;
    }
    // The caller keeps what it needs from the groups; this is the schema.
    Ok(empty)
}

/// A CSV file written a table at a time (floats in their shortest round-trip form).
pub struct CsvStream {
    path: std::path::PathBuf,
    writer: csv::Writer<std::fs::File>,
}

impl CsvStream {
    /// A file with `like`'s column names as the header.
    pub fn create(path: &Path, like: &Table) -> Result<Self, String> {
        let e = |x: csv::Error| format!("{}: {x}", path.display());
        let mut writer = csv::Writer::from_path(path).map_err(e)?;
        writer.write_record(&like.names).map_err(e)?;
        Ok(Self {
            path: path.to_path_buf(),
            writer,
        })
    }

    /// Appends `t`'s rows.
    pub fn write_rows(&mut self, t: &Table) -> Result<(), String> {
        let path = self.path.clone();
        let e = |x: csv::Error| format!("{}: {x}", path.display());
        for i in 0..t.rows() {
            let rec: Vec<String> = t
                .columns
                .iter()
                .map(|c| match c {
                    Column::I64(v) => v[i].to_string(),
                    Column::F64(v) => format!("{:?}", v[i]),
                    Column::Str(v) => v[i].clone(),
                })
                .collect();
            self.writer.write_record(&rec).map_err(e)?;
        }
        Ok(())
    }

    pub fn close(mut self) -> Result<(), String> {
        self.writer
            .flush()
            .map_err(|x| format!("{}: {x}", self.path.display()))
    }
}

/// Writes `t` as CSV (floats in their shortest round-trip form).
pub fn write_csv(path: &Path, t: &Table) -> Result<(), String> {
    let mut w = CsvStream::create(path, t)?;
    w.write_rows(t)?;
    w.close()
}

/// `status.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Status {
    pub runs: u64,
    pub done: u64,
    pub failed: Vec<FailedRun>,
    pub retried: Vec<RetriedRun>,
    pub executor: String,
    /// A `--run-index` replay: the plan's run count (`runs` is 1, this replay's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan_runs: Option<u64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedRun {
    pub run_index: u64,
    pub error: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RetriedRun {
    pub run_index: u64,
    pub attempts: u64,
}

/// The time-series table of the successful runs (run_index, time_s, every output).
pub fn timeseries_table(plan: &Plan, outcomes: &[RunOutcome]) -> Table {
    let m = plan.campaign.outputs.len();
    let mut run = Vec::new();
    let mut time = Vec::new();
    let mut cols = vec![Vec::new(); m];
    for o in outcomes {
        if let RunOutcome::Done(s) = o {
            for (k, t) in s.times_s.iter().enumerate() {
                run.push(s.run_index as i64);
                time.push(*t);
                for (j, c) in cols.iter_mut().enumerate() {
                    c.push(s.values[k * m + j]);
                }
            }
        }
    }
    let mut t = Table::default();
    t.push("run_index", Column::I64(run));
    t.push("time_s", Column::F64(time));
    for (n, c) in plan.campaign.outputs.iter().zip(cols) {
        t.push(n.clone(), Column::F64(c));
    }
    t
}

/// Writes the raw results of an executor: the time series and `status.json`.
pub fn write_raw(
    dir: &Path,
    plan: &Plan,
    outcomes: &[RunOutcome],
    executor: &str,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let t = timeseries_table(plan, outcomes);
    write_parquet(&dir.join("timeseries.parquet"), &t)?;
    let csv = dir.join("timeseries.csv");
    if t.rows() <= CSV_MAX_ROWS {
        write_csv(&csv, &t)?;
    } else if csv.exists() {
        // A stale copy of another campaign must not sit beside this one's Parquet file.
        std::fs::remove_file(&csv).map_err(|e| format!("{}: {e}", csv.display()))?;
    }
    let failed: Vec<FailedRun> = outcomes
        .iter()
        .filter_map(|o| match o {
            RunOutcome::Failed { run_index, error } => Some(FailedRun {
                run_index: *run_index,
                error: error.clone(),
            }),
            _ => None,
        })
        .collect();
    let st = Status {
        runs: plan.campaign.runs,
        done: (outcomes.len() - failed.len()) as u64,
        failed,
        retried: Vec::new(),
        executor: executor.into(),
        plan_runs: None,
    };
    let p = dir.join("status.json");
    std::fs::write(
        &p,
        serde_json::to_string_pretty(&st).expect("status serialises"),
    )
    .map_err(|e| format!("{}: {e}", p.display()))
}

/// What [`run_streaming`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamSummary {
    pub done: u64,
    pub failed: u64,
    /// The most finished runs' time series held in memory at once (≤ the buffer).
    pub peak_buffered_runs: usize,
}

/// The default bound on runs held in memory by [`run_streaming`]: enough to keep every worker
/// busy between two writes, small against memory (64 runs × 3 601 samples × 15 columns × 8 B
/// ≈ 28 MB, twice that while a batch is transposed into columns).
pub fn default_buffer_runs(threads: usize) -> usize {
    (threads.max(1) * 16).max(64)
}

/// Executes the plan's rows (or only `only`) on `threads` workers and streams the results to
/// `dir`: the rows go in batches of `buffer_runs` runs, in plan order; each batch runs in
/// parallel on the rayon pool, then is written as one Parquet row group (and appended to the CSV
/// when the campaign is small), then dropped. So memory holds at most `buffer_runs` runs' time
/// series (plus their column copy), whatever the run count, and the files are the same values
/// whatever the buffer (one row group per batch; the contract compares values, not bytes).
/// Also writes `status.json` (a replay records `runs = 1` and the plan's total as
/// `plan_runs`).
pub fn run_streaming(
    dir: &Path,
    plan: &Plan,
    executor: &Executor,
    threads: usize,
    only: Option<u64>,
    buffer_runs: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<StreamSummary, String> {
    use rayon::prelude::*;
    let rows = plan.select_rows(only)?;
    let buffer_runs = buffer_runs.max(1);
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| format!("cannot start {threads} worker threads: {e}"))?;
    let header = timeseries_table(plan, &[]);
    let mut pq = ParquetStream::create(&dir.join("timeseries.parquet"), &header)?;
    let csv_path = dir.join("timeseries.csv");
    // The contract's rule: a CSV copy when runs × samples ≤ 200 000 (decided before the runs,
    // from the plan, so the CSV can be streamed too).
    let mut csv = if rows.len() * plan.samples_per_run() <= CSV_MAX_ROWS {
        Some(CsvStream::create(&csv_path, &header)?)
    } else {
        if csv_path.exists() {
            // A stale copy of another campaign must not sit beside this one's Parquet file.
            std::fs::remove_file(&csv_path).map_err(|e| format!("{}: {e}", csv_path.display()))?;
        }
        None
    };
    let mut failed = Vec::new();
    let mut done = 0u64;
    let mut peak = 0usize;
    for batch in rows.chunks(buffer_runs) {
        let outcomes: Vec<RunOutcome> = pool.install(|| {
            batch
                .par_iter()
                .map(|r| {
                    let o = executor.run(r.run_index, &r.values);
                    progress();
                    o
                })
                .collect()
        });
        peak = peak.max(outcomes.len());
        let t = timeseries_table(plan, &outcomes);
        if t.rows() > 0 {
            pq.write_group(&t)?;
        }
        if let Some(c) = csv.as_mut() {
            c.write_rows(&t)?;
        }
        for o in outcomes {
            match o {
                RunOutcome::Done(_) => done += 1,
                RunOutcome::Failed { run_index, error } => {
                    failed.push(FailedRun { run_index, error })
                }
            }
        }
    }
    pq.close()?;
    if let Some(c) = csv {
        c.close()?;
    }
    let n_failed = failed.len() as u64;
    let st = Status {
        runs: rows.len() as u64,
        done,
        failed,
        retried: Vec::new(),
        executor: "rust-rayon".into(),
        plan_runs: only.map(|_| plan.campaign.runs),
    };
    let p = dir.join("status.json");
    std::fs::write(
        &p,
        serde_json::to_string_pretty(&st).expect("status serialises"),
    )
    .map_err(|e| format!("{}: {e}", p.display()))?;
    Ok(StreamSummary {
        done,
        failed: n_failed,
        peak_buffered_runs: peak,
    })
}

/// The runs of a time-series table, by run index (rows ordered by time).
pub fn series_by_run(plan: &Plan, t: &Table) -> Result<BTreeMap<u64, RunSeries>, String> {
    let run = t
        .column("run_index")
        .and_then(Column::i64s)
        .ok_or("timeseries: no INT64 column run_index")?;
    let time = t
        .column("time_s")
        .and_then(Column::f64s)
        .ok_or("timeseries: no DOUBLE column time_s")?;
    let cols: Vec<&[f64]> = plan
        .campaign
        .outputs
        .iter()
        .map(|o| {
            t.column(o)
                .and_then(Column::f64s)
                .ok_or_else(|| format!("timeseries: no DOUBLE column {o} (an output of the plan)"))
        })
        .collect::<Result<_, _>>()?;
    let mut out: BTreeMap<u64, RunSeries> = BTreeMap::new();
    for i in 0..t.rows() {
        let r = run[i] as u64;
        let s = out.entry(r).or_insert_with(|| RunSeries {
            run_index: r,
            times_s: Vec::new(),
            values: Vec::new(),
        });
        s.times_s.push(time[i]);
        s.values.extend(cols.iter().map(|c| c[i]));
    }
    Ok(out)
}

/// Names of the figures of merit [`figures_of_merit`] computes for these outputs.
pub fn fom_names(outputs: &[String]) -> Vec<String> {
    let mut v = Vec::new();
    if has_state(outputs) {
        for n in [
            "final_position_error_lvlh_m_X",
            "final_position_error_lvlh_m_Y",
            "final_position_error_lvlh_m_Z",
            "final_position_error_m",
        ] {
            v.push(n.to_string());
        }
    }
    if has_quaternion(outputs) {
        v.push("max_pointing_error_deg".into());
    }
    v
}

const STATE: [&str; 6] = [
    "eiPosition_m_X",
    "eiPosition_m_Y",
    "eiPosition_m_Z",
    "eiVelocity_m_s_X",
    "eiVelocity_m_s_Y",
    "eiVelocity_m_s_Z",
];
const QUAT: [&str; 4] = [
    "q_eiToBody_s",
    "q_eiToBody_x",
    "q_eiToBody_y",
    "q_eiToBody_z",
];

fn has_state(o: &[String]) -> bool {
    STATE.iter().all(|n| o.iter().any(|x| x == n))
}

fn has_quaternion(o: &[String]) -> bool {
    QUAT.iter().all(|n| o.iter().any(|x| x == n))
}

fn idx(o: &[String], n: &str) -> usize {
    o.iter().position(|x| x == n).expect("checked")
}

/// The figures of merit of one run against the nominal run: the final position error in the
/// nominal final LVLH frame (and its norm), the largest attitude difference over the run (the
/// rotation angle of q_nom* ⊗ q, deg).
pub fn figures_of_merit(outputs: &[String], run: &RunSeries, nominal: &RunSeries) -> Vec<f64> {
    let m = outputs.len();
    let mut v = Vec::new();
    let last = run.times_s.len() - 1;
    if has_state(outputs) {
        let g = |s: &RunSeries, k: usize, n: &str| s.values[k * m + idx(outputs, n)];
        let vec = |s: &RunSeries, k: usize, a: usize| {
            Vec3::new(
                g(s, k, STATE[a]),
                g(s, k, STATE[a + 1]),
                g(s, k, STATE[a + 2]),
            )
        };
        let nl = nominal.times_s.len() - 1;
        let (rn, vn) = (vec(nominal, nl, 0), vec(nominal, nl, 3));
        let d = t_j2000_to_lvlh(&rn, &vn) * (vec(run, last, 0) - rn);
        v.extend_from_slice(&[d.x, d.y, d.z, d.norm()]);
    }
    if has_quaternion(outputs) {
        let q = |s: &RunSeries, k: usize| {
            let c: Vec<f64> = QUAT
                .iter()
                .map(|n| s.values[k * m + idx(outputs, n)])
                .collect();
            Quat::new(c[0], c[1], c[2], c[3])
        };
        let mut worst: f64 = 0.0;
        for k in 0..run.times_s.len().min(nominal.times_s.len()) {
            let d = q(nominal, k).conjugate().mul(&q(run, k));
            worst = worst.max(2.0 * d.v.norm().atan2(d.s.abs()));
        }
        v.push(worst.to_degrees());
    }
    v
}

/// Computes `runs.parquet` (+ `runs.csv`) from the plan and the time series in `dir`: per run
/// its index, status, plan parameters, final outputs and figures of merit (NaN for a failed run).
/// The nominal run (no parameter set) is run in-process through `executor`.
pub fn reduce(plan: &Plan, dir: &Path, executor: &Executor) -> Result<Table, String> {
    let nominal = executor
        .nominal()
        .map_err(|e| format!("the nominal run (no dispersion) failed: {e}"))?;
    let outputs = &plan.campaign.outputs;
    // Stream the time series: one row group and one run in memory at a time (rows are ordered
    // by run_index then time, per the contract); keep per run only its sample count, final
    // outputs and figures of merit.
    let m = outputs.len();
    let mut series: BTreeMap<u64, (usize, Vec<f64>, Vec<f64>)> = BTreeMap::new();
    let mut current: Option<RunSeries> = None;
    let finish = |s: RunSeries,
                  series: &mut BTreeMap<u64, (usize, Vec<f64>, Vec<f64>)>|
     -> Result<(), String> {
        if series.contains_key(&s.run_index) {
            return Err(format!(
                "timeseries: the rows of run {} are not contiguous (rows must be ordered by run_index then time)",
                s.run_index
            ));
        }
        let last = s.times_s.len() - 1;
        let fin = s.values[last * m..(last + 1) * m].to_vec();
        let fom = figures_of_merit(outputs, &s, &nominal);
        series.insert(s.run_index, (s.times_s.len(), fin, fom));
        Ok(())
    };
    read_parquet_groups(&dir.join("timeseries.parquet"), &mut |g: Table| {
        for (r, s) in series_by_run(plan, &g)? {
            match current.take() {
                Some(mut c) if c.run_index == r => {
                    c.times_s.extend(s.times_s);
                    c.values.extend(s.values);
                    current = Some(c);
                }
                Some(c) => {
                    finish(c, &mut series)?;
                    current = Some(s);
                }
                None => current = Some(s),
            }
        }
        Ok(())
    })?;
    if let Some(c) = current.take() {
        finish(c, &mut series)?;
    }
    let foms = fom_names(outputs);
    let n_samples = plan.samples_per_run();
    let mut t = Table::default();
    let mut run_index = Vec::new();
    let mut status = Vec::new();
    let mut params = vec![Vec::new(); plan.parameters.len()];
    let mut finals = vec![Vec::new(); outputs.len()];
    let mut fom = vec![Vec::new(); foms.len()];
    for row in &plan.rows {
        run_index.push(row.run_index as i64);
        for (c, x) in params.iter_mut().zip(&row.values) {
            c.push(*x);
        }
        match series.get(&row.run_index) {
            Some((n, fin, f)) if *n == n_samples => {
                status.push("ok".to_string());
                for (c, x) in finals.iter_mut().zip(fin) {
                    c.push(*x);
                }
                for (c, x) in fom.iter_mut().zip(f) {
                    c.push(*x);
                }
            }
            Some((n, _, _)) => {
                return Err(format!(
                    "timeseries: run {} has {n} samples, the plan {n_samples}",
                    row.run_index
                ))
            }
            None => {
                status.push("failed".to_string());
                finals.iter_mut().for_each(|c| c.push(f64::NAN));
                fom.iter_mut().for_each(|c| c.push(f64::NAN));
            }
        }
    }
    t.push("run_index", Column::I64(run_index));
    t.push("status", Column::Str(status));
    for (p, c) in plan.parameters.iter().zip(params) {
        t.push(p.name.clone(), Column::F64(c));
    }
    for (o, c) in outputs.iter().zip(finals) {
        t.push(format!("final_{o}"), Column::F64(c));
    }
    for (n, c) in foms.iter().zip(fom) {
        t.push(format!("fom_{n}"), Column::F64(c));
    }
    write_parquet(&dir.join("runs.parquet"), &t)?;
    write_csv(&dir.join("runs.csv"), &t)?;
    Ok(t)
}
