#!/usr/bin/env python3
"""Throughput of the Dask executor against the in-process one (a benchmark, not a test).

Usage:
    python3 scripts/bench_montecarlo_dask.py [--runs 1000] [--stop-time 3600] [--output-interval 60]
        [--workers 2] [--fmu PATH] [--sixdof PATH] [--keep DIR]

The campaign is `sixdof montecarlo bench`'s: case 2 (integration step 1/32 s, 32 Hz) for
--stop-time seconds, initial position and velocity dispersed in LVLH (10 m, 0.01 m/s per axis),
seed 1. It is planned with `sixdof montecarlo plan`, then run
1. in-process: `sixdof montecarlo run PLAN --threads W` (rayon, W threads), and
2. through the FMU: `scripts/montecarlo_dask.py PLAN --workers W` (a W-worker LocalCluster,
   one single-threaded worker process each, fmpy stepping SixDof.fmu),
and the two results are compared bit for bit (scripts/montecarlo_compare.py, time series).

Rates are runs per second of wall time while the runs execute: the in-process figure is the
one `montecarlo run` prints (its run phase), the Dask one the one the script prints (first
submission to last result gathered: cluster start-up and shutdown, and the merge into
timeseries.parquet, are reported apart). CPU seconds are those of each command and its child
processes (getrusage). Timing on a loaded machine is noise: the load average is printed before
and after; measure when the machine is quiet. Needs the release binary and the FMU
(`cargo build --release && cargo run --release -p fmu-build`).
"""

import argparse
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def dispersion_toml(runs, stop_time, output_interval):
    # The same campaign as `sixdof montecarlo bench` (src/main.rs).
    return (
        'name = "bench-case2"\nseed = 1\n'
        f"runs = {runs}\n"
        'case = "2"\n'
        f"stop_time_s = {float(stop_time)!r}\noutput_interval_s = {float(output_interval)!r}\n\n"
        "[initial_state]\n"
        'position_lvlh_m = [{ dist = "normal", sigma = 10.0 }, { dist = "normal", sigma = 10.0 }, { dist = "normal", sigma = 10.0 }]\n'
        'velocity_lvlh_m_s = [{ dist = "normal", sigma = 0.01 }, { dist = "normal", sigma = 0.01 }, { dist = "normal", sigma = 0.01 }]\n'
    )


def loadavg():
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "?"


def timed(cmd):
    """Runs cmd; returns (output, wall s, CPU s of it and its children)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    if p.returncode != 0:
        sys.stdout.write(p.stdout)
        raise SystemExit(f"failed ({p.returncode}): {' '.join(cmd)}")
    return p.stdout, wall, cpu


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--stop-time", type=float, default=3600.0)
    ap.add_argument("--output-interval", type=float, default=60.0)
    ap.add_argument("--workers", type=int, default=2, help="Dask workers and in-process threads (default 2)")
    ap.add_argument("--fmu", default=os.path.join(ROOT, "target", "fmu", "SixDof.fmu"))
    ap.add_argument("--sixdof", default=os.path.join(ROOT, "target", "release", "sixdof"))
    ap.add_argument("--runs-per-task", type=int, default=1, help="passed to montecarlo_dask.py (default 1)")
    ap.add_argument("--keep", help="directory for the plan and both results (default: a temporary one, removed)")
    a = ap.parse_args()

    work = a.keep or tempfile.mkdtemp(prefix="sixdof-bench-mc-dask-")
    os.makedirs(work, exist_ok=True)
    disp = os.path.join(work, "bench.toml")
    with open(disp, "w") as f:
        f.write(dispersion_toml(a.runs, a.stop_time, a.output_interval))
    plan = os.path.join(work, "plan.json")
    timed([a.sixdof, "montecarlo", "plan", disp, "--out", plan])
    print(f"case 2 at 32 Hz, {a.stop_time:g} s, outputs every {a.output_interval:g} s, {a.runs} runs, "
          f"{a.workers} workers/threads; {os.cpu_count()} CPUs; load average before: {loadavg()}", flush=True)

    rust_dir = os.path.join(work, "rust")
    out, wall, cpu = timed([a.sixdof, "montecarlo", "run", plan, "--out-dir", rust_dir,
                            "--threads", str(a.workers), "--quiet"])
    m = re.search(r"in ([0-9.]+) s on \d+ thread\(s\) \(([0-9.]+) runs/s\)", out)
    if not m:
        raise SystemExit(f"cannot read the in-process rate from:\n{out}")
    rust_rate = float(m.group(2))
    print(f"in-process ({a.workers} threads): {rust_rate:.3f} runs/s (run phase {float(m.group(1)):.1f} s; "
          f"command {wall:.1f} s wall incl. reduce, {cpu:.1f} s CPU = {cpu / a.runs * 1e3:.1f} ms CPU/run); "
          f"load average: {loadavg()}", flush=True)

    dask_dir = os.path.join(work, "dask")
    out, wall, cpu = timed([sys.executable, os.path.join(ROOT, "scripts", "montecarlo_dask.py"), plan,
                            "--out-dir", dask_dir, "--workers", str(a.workers), "--fmu", a.fmu,
                            "--sixdof", a.sixdof, "--quiet", "--no-reduce", "--runs-per-task", str(a.runs_per_task)])
    m = re.search(r"([0-9.]+) s running \(([0-9.]+) runs/s\), ([0-9.]+) s cluster start, ([0-9.]+) s cluster close, "
                  r"([0-9.]+) s writing", out)
    if not m:
        raise SystemExit(f"cannot read the Dask rate from:\n{out}")
    dask_rate = float(m.group(2))
    client_cpu = re.search(r"client and scheduler ([0-9.]+) s CPU", out)
    print(f"Dask LocalCluster ({a.workers} workers, {a.runs_per_task} run(s) per task, FMU through fmpy): {dask_rate:.3f} runs/s (runs {float(m.group(1)):.1f} s; "
          f"cluster start {float(m.group(3)):.1f} s, close {float(m.group(4)):.1f} s, merge {float(m.group(5)):.1f} s; "
          f"command {wall:.1f} s wall, {cpu:.1f} s CPU = {cpu / a.runs * 1e3:.1f} ms CPU/run, of which client and scheduler "
          f"{client_cpu.group(1) if client_cpu else '?'} s); load average: {loadavg()}",
          flush=True)
    print(f"ratio Dask / in-process: {dask_rate / rust_rate:.3f} (goal >= 0.8)", flush=True)

    cmp_out, _, _ = timed([sys.executable, os.path.join(ROOT, "scripts", "montecarlo_compare.py"),
                           rust_dir, dask_dir, "--file", "timeseries.parquet"])
    sys.stdout.write(cmp_out)
    if not a.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
