#!/usr/bin/env python3
"""Executes a sixdof Monte Carlo plan on a Dask distributed cluster, FMU runs as tasks.

Usage:
    python3 scripts/montecarlo_dask.py PLAN.json --out-dir DIR [--scheduler ADDRESS]
        [--fmu PATH] [--workers N] [--sixdof PATH] [--shared-fmu] [--runs-per-task N]

PLAN.json is written by `sixdof montecarlo plan` (format "sixdof-montecarlo-plan/1"; plan and
results directory as docs/montecarlo.md describes them). Without --scheduler a LocalCluster of --workers single-threaded
worker processes runs on this machine; with it, the plan runs on the existing cluster at
ADDRESS (tcp://host:8786, or a dask-jobqueue cluster's `scheduler_address`).

Every worker extracts SixDof.fmu once (a worker plugin: the client ships the FMU's bytes, or
with --shared-fmu each worker reads --fmu itself from a shared file system) and loads its
library once; each run instantiates the FMU, sets `case` (or `scenarioFile`) and the plan
row's parameters, initializes at t = 0 and steps `doStep(t, output_interval_s)` to
`stop_time_s`, reading the plan's outputs at t = 0 and after every step: the same calls, in
the same order, as the in-process executor (`sixdof montecarlo run`), so every value equals
its values bit for bit.

Results stream to disk: completed runs are spooled in batches (DIR/.spool/), then merged in
run order into DIR/timeseries.parquet (+ timeseries.csv when runs x samples <= 200 000) and
DIR/status.json; at the end `sixdof montecarlo reduce PLAN.json DIR` writes runs.parquet.

Reliability:
- a run whose worker dies (process exit, OOM kill, lost node) is rescheduled by Dask up to
  `distributed.scheduler.allowed-failures` times (--allowed-failures on a LocalCluster; an
  existing cluster's own setting otherwise), and a run whose task raises a Python exception
  (not an FMU error) is retried --retries times; every attempt of a task announces its runs
  to the client (one synchronous scheduler event per task) before the first starts, and runs
  with more than one attempt are listed in status.json "retried" with their count (a task
  rerun after its worker died counts all its --runs-per-task runs: they all run again);
- a run whose FMU returns fmi2Error/fmi2Fatal is recorded as failed with the FMU's log
  messages and not retried (the same inputs fail the same way);
- results are deduplicated by run_index when gathered, and the set of run indices written
  (done + failed) must equal the plan's, or the script fails.

Exit status: 0 when every run is done; 1 when some failed (every result and status.json are
written all the same, as `sixdof montecarlo run` does) or on a usage, plan, cluster or I/O
error. Needs `pip install dask distributed pyarrow fmpy`.

Test hook: SIXDOF_MC_DIE_AT_RUN="I:MARKER[:DELAY_S]" makes a worker process exit (os._exit)
DELAY_S seconds into its first attempt at run I; that attempt creates the file MARKER (so the
retry runs normally). A worker that dies also loses the results it computed and the client had
not yet fetched: Dask recomputes them, and they are listed as retried too (they ran twice).
"""

import argparse
import ctypes
import hashlib
import json
import logging
import math
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import uuid

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

import dask
import distributed
from distributed import Client, LocalCluster, as_completed
from distributed.diagnostics.plugin import WorkerPlugin

import fmpy
# Worker code reaches fmpy's names through its modules: the functions and classes of this
# script are pickled by value (it is __main__), the modules by reference, and a ctypes type
# (CFUNCTYPE) cannot be pickled by value.
import fmpy.fmi1 as fmi1
import fmpy.fmi2 as fmi2
import fmpy.logging as fmpy_logging

PLAN_FORMAT = "sixdof-montecarlo-plan/1"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# timeseries.csv is written beside the Parquet file up to this many rows (the contract's bound).
CSV_MAX_ROWS = 200_000
# Parquet row groups of the merged time series: whole runs, at least this many rows.
ROW_GROUP_MIN_ROWS = 65_536
PLUGIN_NAME = "sixdof-montecarlo"
ATTEMPT_TOPIC = "sixdof-montecarlo-attempt"
KEY_PREFIX = "sixdof-run-"
DIE_ENV = "SIXDOF_MC_DIE_AT_RUN"


class PlanError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# The plan


def load_plan(path):
    try:
        with open(path, "rb") as f:
            plan = json.loads(f.read())
    except OSError as e:
        raise PlanError(f"plan {path}: cannot read: {e}") from e
    except ValueError as e:
        raise PlanError(f"plan {path}: not JSON: {e}") from e
    where = f"plan {path}"
    if not isinstance(plan, dict) or plan.get("format") != PLAN_FORMAT:
        got = plan.get("format") if isinstance(plan, dict) else type(plan).__name__
        raise PlanError(f"{where}: format must be {PLAN_FORMAT!r}, got {got!r}")
    c = plan.get("campaign")
    if not isinstance(c, dict):
        raise PlanError(f"{where}: 'campaign' must be an object")
    base = c.get("base")
    if not (isinstance(base, dict) and len(base) == 1 and isinstance(next(iter(base.values())), str)
            and next(iter(base)) in ("case", "scenario_toml")):
        raise PlanError(f"{where}: campaign.base must be {{\"case\": ID}} or {{\"scenario_toml\": TEXT}}, got {base!r}")
    for k in ("stop_time_s", "output_interval_s"):
        v = c.get(k)
        if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0):
            raise PlanError(f"{where}: campaign.{k} must be a finite number > 0, got {v!r}")
    runs = c.get("runs")
    if not (isinstance(runs, int) and not isinstance(runs, bool) and runs >= 0):
        raise PlanError(f"{where}: campaign.runs must be an integer >= 0, got {runs!r}")
    outputs = c.get("outputs")
    if not (isinstance(outputs, list) and outputs and all(isinstance(o, str) for o in outputs)):
        raise PlanError(f"{where}: campaign.outputs must be a non-empty list of FMU output names")
    if len(set(outputs)) != len(outputs):
        raise PlanError(f"{where}: campaign.outputs names a variable twice")
    params = plan.get("parameters")
    if not isinstance(params, list):
        raise PlanError(f"{where}: 'parameters' must be a list")
    for j, p in enumerate(params):
        if not (isinstance(p, dict) and isinstance(p.get("name"), str)
                and p.get("type") in ("Real", "Integer", "Boolean")):
            raise PlanError(f"{where}: parameters[{j}] must be {{\"name\": NAME, \"type\": Real|Integer|Boolean}}, got {p!r}")
    rows = plan.get("rows")
    if not isinstance(rows, list):
        raise PlanError(f"{where}: 'rows' must be a list")
    if len(rows) != runs:
        raise PlanError(f"{where}: campaign.runs is {runs} but there are {len(rows)} rows")
    seen = set()
    for k, r in enumerate(rows):
        if not (isinstance(r, dict) and isinstance(r.get("run_index"), int) and isinstance(r.get("values"), list)):
            raise PlanError(f"{where}: rows[{k}] must be {{\"run_index\": I, \"values\": [...]}}")
        i = r["run_index"]
        if i in seen:
            raise PlanError(f"{where}: rows[{k}]: run_index {i} appears twice")
        seen.add(i)
        if len(r["values"]) != len(params):
            raise PlanError(f"{where}: rows[{k}] (run {i}): {len(r['values'])} values for {len(params)} parameters")
        for j, (v, p) in enumerate(zip(r["values"], params)):
            try:
                convert_value(v, p["type"])
            except ValueError as e:
                raise PlanError(f"{where}: rows[{k}] (run {i}) value {j} ({p['name']}): {e}") from None
    return plan


def convert_value(v, ty):
    """A plan value as the FMI call takes it: Real f64, Integer i32, Boolean 0/1."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        if ty == "Boolean" and isinstance(v, bool):
            return int(v)
        raise ValueError(f"must be a number, got {v!r}")
    if ty == "Real":
        x = float(v)
        if not math.isfinite(x):
            raise ValueError(f"must be finite, got {v!r}")
        return x
    if v != int(v):
        raise ValueError(f"{ty} value must be integral, got {v!r}")
    n = int(v)
    if ty == "Integer":
        if not -(2**31) <= n < 2**31:
            raise ValueError(f"Integer value {n} does not fit fmi2Integer (32 bits)")
        return n
    if n not in (0, 1):
        raise ValueError(f"Boolean value must be 0 or 1, got {v!r}")
    return n


def sample_times(stop_time_s, output_interval_s, where="plan"):
    """Sample times k * output_interval_s, k = 0 .. stop / interval (exact multiples, never an
    accumulated sum; the in-process executor's `sample_time`). The stop time must be a multiple
    of the interval, as `sixdof montecarlo plan` requires."""
    n = stop_time_s / output_interval_s
    if abs(n - round(n)) > 1e-9 * n or round(n) < 1:
        raise PlanError(f"{where}: campaign.stop_time_s {stop_time_s!r} is not a positive multiple of "
                        f"campaign.output_interval_s {output_interval_s!r}")
    return [k * output_interval_s for k in range(round(n) + 1)]


# ---------------------------------------------------------------------------------------------
# The worker side


class _Logger:
    """fmi2CallbackLogger collecting the FMU's messages of the current run (per thread)."""

    def __init__(self):
        self.local = threading.local()

    def messages(self):
        m = getattr(self.local, "messages", None)
        if m is None:
            m = self.local.messages = []
        return m

    def __call__(self, env, instance, status, category, message):
        label = ["ok", "warning", "discard", "error", "fatal", "pending"][status] if 0 <= status <= 5 else str(status)
        text = message.decode("utf-8", "replace") if message else ""
        self.messages().append(f"[{label}] {text}")


class SixDofFmuPlugin(WorkerPlugin):
    """Extracts the FMU once per worker process and holds the campaign's fixed inputs."""

    def __init__(self, campaign_id, fmu_bytes, fmu_path, ctx):
        self.campaign_id = campaign_id
        self.fmu_bytes = fmu_bytes  # None: read fmu_path on the worker (shared file system)
        self.fmu_path = fmu_path
        self.ctx = ctx
        self.dir = None

    def setup(self, worker):
        self.dir = tempfile.mkdtemp(prefix="sixdof-fmu-", dir=worker.local_directory)
        fmu_file = self.fmu_path
        if self.fmu_bytes is not None:
            fmu_file = os.path.join(self.dir, "SixDof.fmu")
            with open(fmu_file, "wb") as f:
                f.write(self.fmu_bytes)
            self.fmu_bytes = None  # the extracted copy is what runs use
        unzip = os.path.join(self.dir, "unzipped")
        fmpy.extract(fmu_file, unzipdir=unzip)
        md = fmpy.read_model_description(unzip)
        variables = {v.name: v for v in md.modelVariables}
        ctx = self.ctx

        def vr_of(name, want_type, what):
            v = variables.get(name)
            if v is None:
                raise ValueError(f"the FMU has no variable {name!r} ({what})")
            if want_type is not None and v.type != want_type:
                raise ValueError(f"FMU variable {name!r} ({what}) is {v.type}, the plan says {want_type}")
            return v.valueReference

        self.guid = md.guid
        self.model_identifier = md.coSimulation.modelIdentifier
        self.unzip = unzip
        self.base_vr = vr_of("scenarioFile" if ctx["scenario_toml"] is not None else "case", "String", "scenario")
        self.param_vrs = [vr_of(n, t, "plan parameter") for n, t in zip(ctx["param_names"], ctx["param_types"])]
        self.out_vrs = [vr_of(n, "Real", "plan output") for n in ctx["outputs"]]
        if ctx["scenario_toml"] is not None:
            self.scenario_path = os.path.join(self.dir, "scenario.toml")
            with open(self.scenario_path, "w") as f:
                f.write(ctx["scenario_toml"])
            self.base_value = self.scenario_path
        else:
            self.base_value = ctx["case"]
        self.logger = _Logger()
        self.callbacks = fmi2.fmi2CallbackFunctions()
        self.callbacks.logger = fmi2.fmi2CallbackLoggerTYPE(self.logger)
        self.callbacks.allocateMemory = fmi2.fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
        self.callbacks.freeMemory = fmi2.fmi2CallbackFreeMemoryTYPE(fmpy.free)
        # The FMU passes its messages through a "%s" format: fmpy's C proxy formats the
        # variadic arguments before calling the Python logger.
        fmpy_logging.addLoggerProxy(ctypes.byref(self.callbacks))
        self.local = threading.local()

    def teardown(self, worker):
        if self.dir:
            shutil.rmtree(self.dir, ignore_errors=True)

    def slave(self):
        """This thread's FMU2Slave: the library is loaded once per process (dlopen returns the
        same handle), one slave object per thread so instances never share a component."""
        s = getattr(self.local, "slave", None)
        if s is None:
            s = self.local.slave = fmi2.FMU2Slave(
                guid=self.guid,
                unzipDirectory=self.unzip,
                modelIdentifier=self.model_identifier,
                instanceName="sixdof-mc",
            )
        return s


class FmuRunError(Exception):
    pass


def _die_if_asked(run_index):
    """Test hook: the worker process exits on its first attempt at the chosen run, DELAY_S
    seconds into it (so the client has fetched the results the worker already holds)."""
    spec = os.environ.get(DIE_ENV)
    if not spec:
        return
    target, marker, delay = (spec.split(":") + ["", ""])[:3]
    if int(target) != run_index or not marker:
        return
    try:
        fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return
    os.write(fd, f"worker pid {os.getpid()} exits at run {run_index}\n".encode())
    os.close(fd)
    time.sleep(float(delay or 0))
    os._exit(17)


def run_one(campaign_id, run_index, values):
    """One plan row through the FMU. Returns a dict: run_index, status "done" with the
    samples (float64 array, rows = sample times, columns = time_s then the outputs), or
    status "failed" with the FMU's error and log messages."""
    _die_if_asked(run_index)
    worker = distributed.get_worker()
    plug = worker.plugins[f"{PLUGIN_NAME}-{campaign_id}"]
    ctx = plug.ctx
    times = ctx["times"]
    n_out = len(plug.out_vrs)
    samples = np.empty((len(times), 1 + n_out), dtype=np.float64)
    samples[:, 0] = times
    msgs = plug.logger.messages()
    msgs.clear()
    s = plug.slave()
    instantiated = False
    step_name = "fmi2Instantiate"
    try:
        # The in-process executor's calls in its order (src/campaign/executor.rs): the base,
        # the experiment, the parameters, then initialization.
        s.instanceName = f"sixdof-mc-{run_index}"
        s.instantiate(callbacks=plug.callbacks, loggingOn=False)
        instantiated = True
        step_name = "fmi2SetString(base)"
        s.setString([plug.base_vr], [plug.base_value])
        step_name = "fmi2SetupExperiment"
        s.setupExperiment(startTime=0.0, stopTime=ctx["stop_time_s"])
        by_type = {"Real": ([], []), "Integer": ([], []), "Boolean": ([], [])}
        for vr, ty, v in zip(plug.param_vrs, ctx["param_types"], values):
            by_type[ty][0].append(vr)
            by_type[ty][1].append(convert_value(v, ty))
        # One call per type, the parameters in plan column order within it.
        step_name = "fmi2SetReal(parameters)"
        if by_type["Real"][0]:
            s.setReal(*by_type["Real"])
        step_name = "fmi2SetInteger(parameters)"
        if by_type["Integer"][0]:
            s.setInteger(*by_type["Integer"])
        step_name = "fmi2SetBoolean(parameters)"
        if by_type["Boolean"][0]:
            s.setBoolean(*by_type["Boolean"])
        step_name = "fmi2EnterInitializationMode"
        s.enterInitializationMode()
        step_name = "fmi2ExitInitializationMode"
        s.exitInitializationMode()

        # The stepping loop calls the C functions directly with prebuilt arguments: fmpy's
        # list wrappers cost more than a point-mass doStep.
        comp = s.component
        n = len(times)
        vr_arr = (ctypes.c_uint * n_out)(*plug.out_vrs)
        val_arr = (ctypes.c_double * n_out)()
        get_real = s.dll.fmi2GetReal
        do_step = s.dll.fmi2DoStep
        do_step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        do_step.restype = ctypes.c_int
        get_real.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p]
        get_real.restype = ctypes.c_int
        view = np.frombuffer(val_arr, dtype=np.float64)
        dt = ctx["output_interval_s"]
        for k in range(n):
            st = get_real(comp, vr_arr, n_out, val_arr)
            if st > 1:
                step_name = f"fmi2GetReal(outputs) at t = {times[k]!r} s"
                raise FmuRunError(st)
            samples[k, 1:] = view
            if k + 1 < n:
                # The contract's step: doStep(k * dt, dt).
                st = do_step(comp, times[k], dt, 1)
                if st > 1:
                    step_name = f"fmi2DoStep(t = {times[k]!r} s, h = {dt!r} s)"
                    raise FmuRunError(st)
        step_name = "fmi2Terminate"
        s.terminate()
        # fmi2FreeInstance itself: fmpy's freeInstance() also unloads the library, which the
        # next run on this worker needs loaded.
        s.fmi2FreeInstance(s.component)
        instantiated = False
        return {"run_index": run_index, "status": "done", "samples": samples}
    except (FmuRunError, fmi1.FMICallException) as e:
        # An FMU error is a result of the run (its inputs), not a worker fault: recorded, not
        # retried.
        status = e.args[0] if isinstance(e, FmuRunError) else e.status
        label = {2: "Discard", 3: "Error", 4: "Fatal"}.get(status, f" status {status}")
        if instantiated:
            _free_quietly(s)
        text = f"{step_name} returned fmi2{label}" + (": " + " | ".join(msgs) if msgs else " (the FMU logged no message)")
        return {"run_index": run_index, "status": "failed", "error": text}
    except BaseException:
        # A Python-side fault (bug, I/O, memory) propagates so that Dask retries the task.
        if instantiated:
            _free_quietly(s)
        raise


def run_many(campaign_id, rows):
    """Several plan rows, [(run_index, values), ...], one after the other on one worker (one task:
    the scheduling cost is paid once for all of them).

    Every attempt of the task announces itself before its first run starts, naming every run
    it holds: a synchronous message to the scheduler, which forwards it to the client's
    subscription, so an attempt whose worker then dies is still counted (a batched worker
    event could die with the process). One round trip per task, not per run: it costs the
    worker about as much CPU as the scheduling of a task, and blocks its thread meanwhile. A
    task retried after its worker died reruns all its runs, and each is counted as attempted
    again (with one run per task, the default, the count is exact per run)."""
    distributed.get_client().log_event(f"{ATTEMPT_TOPIC}-{campaign_id}", [i for i, _ in rows])
    return [run_one(campaign_id, i, v) for i, v in rows]


def _free_quietly(s):
    try:
        s.fmi2FreeInstance(s.component)
    except Exception:
        pass


# ---------------------------------------------------------------------------------------------
# The client side: spool, merge, status


class Spool:
    """Completed runs on disk in arrival order: one Parquet file per batch, one row group per
    run; `where[run_index] = (file, row group)` lets the merge read them back in run order."""

    def __init__(self, directory, schema):
        self.dir = directory
        self.schema = schema
        self.where = {}
        self.files = []
        self.pending = []

    def add(self, run_index, samples):
        self.pending.append((run_index, samples))

    def flush(self):
        if not self.pending:
            return
        path = os.path.join(self.dir, f"batch-{len(self.files):06d}.parquet")
        with pq.ParquetWriter(path, self.schema, use_dictionary=False, compression="none") as w:
            for g, (i, samples) in enumerate(self.pending):
                w.write_table(run_table(self.schema, i, samples), row_group_size=max(1, len(samples)))
                self.where[i] = (len(self.files), g)
        self.files.append(path)
        self.pending = []

    def read(self, run_index, cache):
        f, g = self.where[run_index]
        pf = cache.get(f)
        if pf is None:
            if len(cache) > 64:
                cache.clear()
            pf = cache[f] = pq.ParquetFile(self.files[f])
        return pf.read_row_group(g)


def run_table(schema, run_index, samples):
    n = samples.shape[0]
    cols = [pa.array(np.full(n, run_index, dtype=np.int64))]
    cols += [pa.array(np.ascontiguousarray(samples[:, j])) for j in range(samples.shape[1])]
    return pa.Table.from_arrays(cols, schema=schema)


def format_f64_like_rust(x):
    """f64 as Rust's `{:?}` prints it (the project's CSV): the shortest digits that round-trip,
    in decimal for 1e-4 <= |x| < 1e16 and in exponent form otherwise, the same rule as
    Python's repr; only the exponent's spelling ("1e-7", "1e16") and NaN differ."""
    r = repr(x)
    if "e" in r:
        mant, exp = r.split("e")
        return f"{mant}e{int(exp)}"
    if r == "nan":
        return "NaN"
    return r


def write_outputs(out_dir, spool, schema, run_indices, done_set, n_samples, write_csv):
    """Merges the spool into timeseries.parquet (+ .csv) in run order, each written to
    NAME.partial and renamed when complete."""
    pq_path = os.path.join(out_dir, "timeseries.parquet")
    csv_path = os.path.join(out_dir, "timeseries.csv")
    cache = {}
    csv_f = open(csv_path + ".partial", "w", newline="") if write_csv else None
    try:
        if csv_f:
            csv_f.write(",".join(schema.names) + "\n")
        with pq.ParquetWriter(pq_path + ".partial", schema, use_dictionary=False) as w:
            group = []
            rows = 0
            for i in sorted(run_indices):
                if i not in done_set:
                    continue
                t = spool.read(i, cache)
                group.append(t)
                rows += t.num_rows
                if csv_f:
                    cols = [c.to_pylist() for c in t.columns]
                    for r in range(t.num_rows):
                        csv_f.write(str(cols[0][r]) + "," + ",".join(format_f64_like_rust(c[r]) for c in cols[1:]) + "\n")
                if rows >= ROW_GROUP_MIN_ROWS:
                    w.write_table(pa.concat_tables(group), row_group_size=rows)
                    group, rows = [], 0
            if group:
                w.write_table(pa.concat_tables(group), row_group_size=rows)
            if not done_set:
                w.write_table(schema.empty_table())
    finally:
        if csv_f:
            csv_f.close()
    os.replace(pq_path + ".partial", pq_path)
    if write_csv:
        os.replace(csv_path + ".partial", csv_path)
    elif os.path.exists(csv_path):
        os.remove(csv_path)  # a stale one from an earlier, larger-or-smaller campaign


def _cpu_self():
    import resource
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("plan", help="PLAN.json written by `sixdof montecarlo plan`")
    ap.add_argument("--out-dir", required=True, help="results directory (created)")
    ap.add_argument("--scheduler", help="address of an existing Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--fmu", default=os.path.join(ROOT, "target", "fmu", "SixDof.fmu"),
                    help="SixDof.fmu (default target/fmu/SixDof.fmu: cargo run --release -p fmu-build)")
    ap.add_argument("--shared-fmu", action="store_true",
                    help="workers read --fmu from this path (a shared file system) instead of receiving its bytes")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--sixdof", default=os.path.join(ROOT, "target", "release", "sixdof"),
                    help="the sixdof binary that reduces the results (default target/release/sixdof)")
    ap.add_argument("--retries", type=int, default=2, help="retries of a task that raised a Python exception (default 2)")
    ap.add_argument("--allowed-failures", type=int, default=3,
                    help="LocalCluster: times a run may lose its worker before it is failed (default 3)")
    ap.add_argument("--runs-per-task", type=int, default=1,
                    help="plan rows per Dask task (default 1; more amortise the per-task cost of short runs, "
                         "and a worker lost mid-task reruns the task's runs)")
    ap.add_argument("--batch", type=int, default=64, help="runs per spool batch written to disk (default 64)")
    ap.add_argument("--max-in-flight", type=int, default=0,
                    help="runs submitted but not yet gathered (default max(64, 8 x worker threads))")
    ap.add_argument("--no-reduce", action="store_true", help="skip `sixdof montecarlo reduce` (timing the runs alone)")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    ap.add_argument("--verbose", action="store_true", help="the LocalCluster's scheduler and worker logs")
    a = ap.parse_args(argv)

    try:
        plan = load_plan(a.plan)
        c = plan["campaign"]
        times = sample_times(float(c["stop_time_s"]), float(c["output_interval_s"]), f"plan {a.plan}")
    except PlanError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    if not os.path.isfile(a.fmu):
        print(f"error: --fmu {a.fmu}: no such file (build it with `cargo run --release -p fmu-build`)", file=sys.stderr)
        return 1
    if not a.no_reduce and not os.access(a.sixdof, os.X_OK):
        print(f"error: --sixdof {a.sixdof}: not an executable (cargo build --release)", file=sys.stderr)
        return 1
    if a.workers < 1 or a.batch < 1 or a.runs_per_task < 1 or a.retries < 0 or a.allowed_failures < 0:
        print("error: --workers, --batch and --runs-per-task must be >= 1, --retries and --allowed-failures >= 0",
              file=sys.stderr)
        return 1

    c = plan["campaign"]
    base = c["base"]
    ctx = {
        "case": base.get("case"),
        "scenario_toml": base.get("scenario_toml"),
        "stop_time_s": float(c["stop_time_s"]),
        "output_interval_s": float(c["output_interval_s"]),
        "times": times,
        "outputs": list(c["outputs"]),
        "param_names": [p["name"] for p in plan["parameters"]],
        "param_types": [p["type"] for p in plan["parameters"]],
    }
    rows = plan["rows"]
    run_indices = [r["run_index"] for r in rows]
    n_runs = len(rows)
    schema = pa.schema([("run_index", pa.int64()), ("time_s", pa.float64())]
                       + [(o, pa.float64()) for o in ctx["outputs"]])

    out_dir = a.out_dir
    os.makedirs(out_dir, exist_ok=True)
    spool_dir = os.path.join(out_dir, ".spool")
    shutil.rmtree(spool_dir, ignore_errors=True)
    os.makedirs(spool_dir)
    spool = Spool(spool_dir, schema)

    campaign_id = uuid.uuid4().hex[:12]
    with open(a.fmu, "rb") as f:
        fmu_bytes = f.read()
    fmu_sha = hashlib.sha256(fmu_bytes).hexdigest()

    cluster = None
    t_start = time.perf_counter()
    try:
        if a.scheduler:
            client = Client(a.scheduler)
        else:
            # The scheduler runs in this process: its config is ours.
            # The workers' statistical profiler (a thread sampling every stack 100 times a
            # second) costs each run a few ms of worker CPU and nothing here reads it.
            dask.config.set({"distributed.scheduler.allowed-failures": a.allowed_failures,
                             "distributed.worker.profile.enabled": False})
            cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None,
                                   silence_logs=logging.INFO if a.verbose else logging.ERROR)
            client = Client(cluster)
    except Exception as e:
        print(f"error: cannot start or reach the Dask cluster ({a.scheduler or 'LocalCluster'}): {e}", file=sys.stderr)
        return 1

    attempt_topic = f"{ATTEMPT_TOPIC}-{campaign_id}"
    worker_plugin_name = f"{PLUGIN_NAME}-{campaign_id}"
    done = set()
    failed = {}
    duplicates = 0
    attempts = {}  # run_index -> attempts started (updated on the client's event loop)
    attempts_lock = threading.Lock()

    def on_attempt(event):
        _, idx = event
        with attempts_lock:
            for i in idx:
                attempts[i] = attempts.get(i, 0) + 1

    try:
        client.subscribe_topic(attempt_topic, on_attempt)
        # The worker code by reference: this file as the module `montecarlo_dask` (uploaded to
        # the workers; a LocalCluster's find it on their sys.path already). Pickled by value,
        # as __main__'s functions are, every task would rebuild the function and its classes
        # on the worker (about as much CPU as a 1 h case-2 run).
        if a.scheduler:
            client.upload_file(os.path.abspath(__file__))
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import montecarlo_dask as worker_code
        plugin = worker_code.SixDofFmuPlugin(campaign_id, None if a.shared_fmu else fmu_bytes,
                                 os.path.abspath(a.fmu), ctx)
        # Every current worker runs setup now (a plan error surfaces here); later ones on joining.
        client.register_plugin(plugin, name=worker_plugin_name)
        del fmu_bytes
        threads = sum(client.nthreads().values())
        in_flight = a.max_in_flight or max(64, 8 * max(threads, 1))
        t_cluster = time.perf_counter()
        if not a.quiet:
            print(f"montecarlo_dask: {n_runs} runs, {len(times)} samples each, {threads} worker thread(s) at "
                  f"{client.scheduler.address}, FMU sha256 {fmu_sha[:16]} ({'shared path' if a.shared_fmu else 'shipped'})",
                  flush=True)

        # Tasks of --runs-per-task consecutive plan rows; task_runs[key] = their run indices.
        task_runs = {}
        chunks = [rows[k:k + a.runs_per_task] for k in range(0, n_runs, a.runs_per_task)]

        def submit(c):
            idx = [r["run_index"] for r in chunks[c]]
            key = f"{KEY_PREFIX}{idx[0]}-{campaign_id}"
            task_runs[key] = idx
            return client.submit(worker_code.run_many, campaign_id, [(r["run_index"], r["values"]) for r in chunks[c]],
                                 key=key, retries=a.retries, pure=False)

        next_chunk = 0
        ac = as_completed()
        while next_chunk < len(chunks) and next_chunk * a.runs_per_task < in_flight:
            ac.add(submit(next_chunk))
            next_chunk += 1
        gathered = 0
        last_print = time.perf_counter()
        for fut in ac:
            key = fut.key
            idx = task_runs.pop(key)
            try:
                results = fut.result()
            except distributed.KilledWorker as e:
                results = [{"run_index": i, "status": "failed",
                            "error": f"the run's worker died {a.allowed_failures + 1} time(s) (Dask KilledWorker): {e}"}
                           for i in idx]
            except Exception as e:
                results = [{"run_index": i, "status": "failed",
                            "error": f"the task raised after {a.retries} retries: {type(e).__name__}: {e}"}
                           for i in idx]
            fut.release()
            if [r["run_index"] for r in results] != idx:
                raise RuntimeError(f"task {key} of runs {idx} returned runs {[r['run_index'] for r in results]}")
            for res in results:
                i = res["run_index"]
                if i in done or i in failed:
                    duplicates += 1
                elif res["status"] == "done":
                    done.add(i)
                    spool.add(i, res["samples"])
                else:
                    failed[i] = res["error"]
                gathered += 1
            if len(spool.pending) >= a.batch:
                spool.flush()
            if next_chunk < len(chunks):
                ac.add(submit(next_chunk))
                next_chunk += 1
            now = time.perf_counter()
            if not a.quiet and (now - last_print > 5 or gathered == n_runs):
                last_print = now
                print(f"  {gathered}/{n_runs} runs: {len(done)} done, {len(failed)} failed, "
                      f"{sum(1 for v in list(attempts.values()) if v > 1)} retried so far, "
                      f"{gathered / (now - t_cluster):.2f} runs/s", flush=True)
        spool.flush()
        t_runs = time.perf_counter()
        # Every gathered run announced its attempt before its result existed; the last
        # announcements may still be on their way to this client.
        deadline = time.monotonic() + 60
        while True:
            with attempts_lock:
                unannounced = [i for i in done | set(failed) if attempts.get(i, 0) < 1]
            if not unannounced or time.monotonic() > deadline:
                break
            time.sleep(0.05)
        if unannounced and not all(i in failed for i in unannounced):
            raise RuntimeError(f"runs {sorted(unannounced)[:10]} returned results but never announced an attempt")
    finally:
        try:
            if cluster is None:
                # A shared cluster keeps no trace of this campaign (nor the FMU's bytes).
                try:
                    client.unregister_worker_plugin(worker_plugin_name)
                except Exception:
                    pass
            client.close()
        finally:
            if cluster is not None:
                cluster.close()

    t_closed = time.perf_counter()
    accounted = done | set(failed)
    if accounted != set(run_indices) or len(done) + len(failed) != n_runs:
        missing = sorted(set(run_indices) - accounted)[:10]
        extra = sorted(accounted - set(run_indices))[:10]
        print(f"error: the gathered runs are not the plan's: missing {missing}, unexpected {extra}", file=sys.stderr)
        return 1

    with attempts_lock:
        retried = [{"run_index": i, "attempts": attempts[i]} for i in sorted(attempts) if attempts[i] > 1]
    n_samples = len(times)
    write_outputs(out_dir, spool, schema, run_indices, done, n_samples,
                  write_csv=len(done) * n_samples <= CSV_MAX_ROWS)
    shutil.rmtree(spool_dir, ignore_errors=True)
    status = {
        "runs": n_runs,
        "done": len(done),
        "failed": [{"run_index": i, "error": failed[i]} for i in sorted(failed)],
        "retried": retried,
        "executor": "dask",
    }
    tmp = os.path.join(out_dir, "status.json.partial")
    with open(tmp, "w") as f:
        json.dump(status, f, indent=2)
        f.write("\n")
    os.replace(tmp, os.path.join(out_dir, "status.json"))
    t_written = time.perf_counter()
    elapsed_runs = t_runs - t_cluster
    print(f"montecarlo_dask: {n_runs} runs: {len(done)} done, {len(failed)} failed, {len(retried)} retried"
          + (f" (runs {[r['run_index'] for r in retried]})" if retried else "")
          + (f", {duplicates} duplicate result(s) dropped" if duplicates else "")
          + f"; {elapsed_runs:.2f} s running ({n_runs / elapsed_runs if elapsed_runs > 0 else float('nan'):.3f} runs/s), "
          f"{t_cluster - t_start:.2f} s cluster start, {t_closed - t_runs:.2f} s cluster close, "
          f"{t_written - t_closed:.2f} s writing; client and scheduler {_cpu_self():.1f} s CPU", flush=True)
    for r in status["failed"][:10]:
        print(f"  failed run {r['run_index']}: {r['error']}", flush=True)

    if not a.no_reduce:
        cmd = [a.sixdof, "montecarlo", "reduce", a.plan, out_dir]
        p = subprocess.run(cmd)
        if p.returncode != 0:
            print(f"error: {' '.join(cmd)} exited with status {p.returncode}", file=sys.stderr)
            return 1
    if failed:
        # As `sixdof montecarlo run`: every result is written, and the status says some failed.
        print(f"error: {len(failed)} run(s) failed (see {os.path.join(out_dir, 'status.json')})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
