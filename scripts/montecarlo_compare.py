#!/usr/bin/env python3
"""Compares two Monte Carlo results directories value for value, bit for bit.

Usage:
    python3 scripts/montecarlo_compare.py DIR_A DIR_B [--file timeseries.parquet ...]

For each file (default timeseries.parquet and runs.parquet): the same column names in the same
order, the same Arrow types, the same number of rows, and every value equal — float64 values
compared as their 64-bit patterns (so -0.0 differs from 0.0 and a NaN equals only the same NaN),
integers and strings exactly, nulls in the same places. status.json: the same runs, done count
and failed run indices (the executors, and so the error texts' wording, may differ).

Prints one line per file with the values compared; exit status 0 when all are equal, 1 with the
first differences listed otherwise. Needs `pip install pyarrow numpy`.
"""

import argparse
import json
import os
import sys

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

MAX_REPORTED = 10


def compare_tables(name, a, b):
    problems = []
    if a.schema.names != b.schema.names:
        return [f"{name}: columns differ: {a.schema.names} vs {b.schema.names}"]
    if a.num_rows != b.num_rows:
        return [f"{name}: {a.num_rows} rows vs {b.num_rows}"]
    compared = 0
    for col in a.schema.names:
        ca, cb = a.column(col).combine_chunks(), b.column(col).combine_chunks()
        if ca.type != cb.type:
            problems.append(f"{name}: column {col}: type {ca.type} vs {cb.type}")
            continue
        na, nb = ca.is_null().to_numpy(zero_copy_only=False), cb.is_null().to_numpy(zero_copy_only=False)
        if not np.array_equal(na, nb):
            k = int(np.argmax(na != nb))
            problems.append(f"{name}: column {col}: null in one file only at row {k}")
            continue
        if pa.types.is_floating(ca.type):
            va = ca.fill_null(0.0).to_numpy(zero_copy_only=False).astype(np.float64)
            vb = cb.fill_null(0.0).to_numpy(zero_copy_only=False).astype(np.float64)
            diff = va.view(np.uint64) != vb.view(np.uint64)
        else:
            va = np.array(ca.to_pylist(), dtype=object)
            vb = np.array(cb.to_pylist(), dtype=object)
            diff = va != vb
        compared += len(va)
        for k in np.flatnonzero(diff)[:MAX_REPORTED]:
            x, y = (v.item() if hasattr(v, "item") else v for v in (va[k], vb[k]))
            problems.append(f"{name}: column {col} row {k}: {x!r} vs {y!r}")
        if diff.sum() > MAX_REPORTED:
            problems.append(f"{name}: column {col}: {int(diff.sum())} differing values in all")
    if not problems:
        print(f"{name}: {a.num_rows} rows x {a.num_columns} columns, {compared} values, all bit-identical")
    return problems


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir_a")
    ap.add_argument("dir_b")
    ap.add_argument("--file", action="append", help="a Parquet file name in both directories (repeatable)")
    a = ap.parse_args(argv)
    problems = []
    for f in a.file or ["timeseries.parquet", "runs.parquet"]:
        pa_, pb_ = os.path.join(a.dir_a, f), os.path.join(a.dir_b, f)
        missing = [p for p in (pa_, pb_) if not os.path.isfile(p)]
        if missing:
            problems += [f"{p}: no such file" for p in missing]
            continue
        problems += compare_tables(f, pq.read_table(pa_), pq.read_table(pb_))
    sa, sb = (os.path.join(d, "status.json") for d in (a.dir_a, a.dir_b))
    if os.path.isfile(sa) and os.path.isfile(sb):
        ja, jb = (json.load(open(p)) for p in (sa, sb))
        fa = sorted(r["run_index"] for r in ja["failed"])
        fb = sorted(r["run_index"] for r in jb["failed"])
        if (ja["runs"], ja["done"], fa) != (jb["runs"], jb["done"], fb):
            problems.append(f"status.json: runs/done/failed {ja['runs']}/{ja['done']}/{fa} vs {jb['runs']}/{jb['done']}/{fb}")
        else:
            print(f"status.json: {ja['runs']} runs, {ja['done']} done, failed {fa} in both "
                  f"({ja.get('executor')} vs {jb.get('executor')})")
    else:
        problems.append("status.json missing in " + " and ".join(p for p in (sa, sb) if not os.path.isfile(p)))
    for p in problems:
        print("DIFFERENT:", p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
