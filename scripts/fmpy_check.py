#!/usr/bin/env python3
"""fmpy as an outside master of the sixdof FMU.

Usage:
    python3 scripts/fmpy_check.py FMU [--rust-csv FILE] [--library-csv FILE]

1. fmpy.validate: the FMU must report no problems.
2. Simulates the DefaultExperiment with no arguments.
3. Simulates case 2 (case = "2", 60 s communication/output interval, 8 h) and compares
   fmpy's rows with the Rust master's rows (`sixdof run --case 2 --fmu FMU`), to 1e-12
   relative; the Rust master's rows must equal the library's (`sixdof run --case 2`) exactly.
   Without --rust-csv/--library-csv both CSV files are produced with
   `cargo run --release -- run ...` from the repository root.

Exit status 0 when every check passes. Needs `pip install fmpy`.
"""

import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import fmpy
from fmpy.validation import validate_fmu

REL_TOL = 1e-12
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return header, [[float(x) for x in r] for r in body]


def same(a, b, rel):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= rel * max(abs(a), abs(b))


def cargo_csv(args, out):
    cmd = ["cargo", "run", "--release", "--quiet", "--", "run", *args, "--quiet", "--out", out]
    print("running:", " ".join(cmd), flush=True)
    subprocess.run(cmd, cwd=ROOT, check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmu")
    ap.add_argument("--rust-csv", help="case 2 rows of the Rust master (sixdof run --case 2 --fmu FMU)")
    ap.add_argument("--library-csv", help="case 2 rows of the library (sixdof run --case 2)")
    a = ap.parse_args()
    failures = []

    # 1. validation
    problems = validate_fmu(a.fmu)
    if problems:
        for p in problems:
            print("fmpy.validate problem:", p)
        failures.append(f"fmpy.validate reported {len(problems)} problem(s)")
    else:
        print("fmpy.validate: no problems")

    # 2. the DefaultExperiment, no arguments
    md = fmpy.read_model_description(a.fmu)
    de = md.defaultExperiment
    res = fmpy.simulate_fmu(a.fmu)
    n_expected = round((float(de.stopTime) - float(de.startTime)) / float(de.stepSize)) + 1
    finite = all(math.isfinite(float(x)) for x in res["eiPosition_m_X"])
    print(f"DefaultExperiment: {len(res)} rows, t = {res['time'][0]} .. {res['time'][-1]} s")
    if len(res) != n_expected or not finite or res["time"][-1] != float(de.stopTime):
        failures.append(f"DefaultExperiment: expected {n_expected} finite rows up to {de.stopTime} s")

    # 3. case 2 against the Rust master and the library
    tmp = tempfile.mkdtemp(prefix="sixdof-fmpy-")
    rust_csv = a.rust_csv or os.path.join(tmp, "case2_rust_master.csv")
    lib_csv = a.library_csv or os.path.join(tmp, "case2_library.csv")
    if not a.rust_csv:
        cargo_csv(["--case", "2", "--fmu", os.path.abspath(a.fmu)], rust_csv)
    if not a.library_csv:
        cargo_csv(["--case", "2"], lib_csv)
    header, rust = read_csv(rust_csv)
    lib_header, lib = read_csv(lib_csv)
    if lib_header != header or len(lib) != len(rust) or any(
        not (x == y or (math.isnan(x) and math.isnan(y))) for r, s in zip(rust, lib) for x, y in zip(r, s)
    ):
        failures.append("the Rust master's case 2 rows differ from the library's")
    else:
        print(f"Rust master == library: {len(rust)} rows, bit for bit (as printed, shortest round trip)")

    res = fmpy.simulate_fmu(
        a.fmu,
        start_time=0.0,
        stop_time=28800.0,
        output_interval=60.0,
        start_values={"case": "2"},
        output=header[1:],
    )
    if len(res) != len(rust):
        failures.append(f"fmpy gave {len(res)} rows for case 2, the Rust master {len(rust)}")
    worst = (0.0, None)
    bad = 0
    for k, row in enumerate(rust):
        for j, name in enumerate(header):
            x = float(res[name][k])
            y = row[j]
            if not same(x, y, REL_TOL):
                bad += 1
                if bad <= 10:
                    print(f"mismatch: row {k} (t = {row[0]} s) {name}: fmpy {x!r} vs Rust master {y!r}")
            elif not (math.isnan(x) or x == y):
                r = abs(x - y) / max(abs(x), abs(y))
                if r > worst[0]:
                    worst = (r, f"row {k} {name}")
    if bad:
        failures.append(f"{bad} value(s) of fmpy's case 2 differ from the Rust master's by more than {REL_TOL} relative")
    else:
        print(
            f"fmpy case 2 == Rust master within {REL_TOL} relative: {len(rust)} rows x {len(header)} columns, "
            f"largest relative difference {worst[0]:.3g}" + (f" ({worst[1]})" if worst[1] else "")
        )

    if failures:
        for f in failures:
            print("FAILED:", f)
        return 1
    print("fmpy check: all passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
