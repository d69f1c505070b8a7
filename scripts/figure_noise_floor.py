#!/usr/bin/env python3
"""How reproducible verify's integration-error estimate is (issue 20's 1 % rule).

verify estimates the RK4 run's integration error as the largest |r_RK4 − r_BS| over the rows,
against an in-process Bulirsch–Stoer run at rel_tol 1e-14 (abs_tol the scenario's, 1e-12),
both runs with continuous scheduling when the case holds the atmosphere over a step
(`src/verify/checks/adaptive.rs`). This script repeats that comparison with the reference's
tolerance moved by ±10 % and by one ulp either way (the RK4 run is the same run each time) and
prints the estimate at each tolerance and how far the Bulirsch–Stoer runs lie from one another:
the part of the figure that belongs to the reference, not to the run it judges. Not part of CI
(a few seconds per case).
"""

import argparse
import csv
import itertools
import math
import os
import subprocess
import tempfile
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VERIFY_TOL = 1e-14


def positions(path):
    with open(path, newline="") as f:
        return {float(r["time"]): tuple(float(r["eiPosition_m_" + a]) for a in "XYZ")
                for r in csv.DictReader(f)}


def largest_distance(a, b):
    common = sorted(set(a) & set(b))
    assert common, "no common rows"
    return max(math.dist(a[t], b[t]) for t in common)


def read_case(case):
    """The case's TOML text and its parsed tables (the case must not set the sections this
    script appends)."""
    text = open(os.path.join(ROOT, "cases", f"{case}.toml")).read()
    table = tomllib.loads(text)
    for section in ("earth", "integrator"):
        assert section not in table, f"case {case} sets [{section}]: extend this script"
    return text, table


def holds_atmosphere(table):
    """verify's rule (`holds_atmosphere` in `src/verify/checks/adaptive.rs`): an atmosphere
    under the reference scheduling (the default; the case sets no [earth]) is held per step."""
    return table.get("atmosphere", {}).get("model", "none") != "none"


def scenario(text, case, tmp, tag, extra):
    """The case's TOML with `extra` sections appended."""
    path = os.path.join(tmp, f"{case}_{tag}.toml")
    with open(path, "w") as f:
        f.write(text + extra)
    return path


def run(exe, data, scen, out):
    subprocess.run([exe, "run", "--quiet", "--data-dir", data, "--scenario", scen, "--out", out],
                   check=True)
    return positions(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "target", "release", "sixdof"))
    ap.add_argument("--data-dir", default=os.path.join(ROOT, "data"))
    ap.add_argument("--cases", nargs="+", default=["3B", "FULL"])
    ap.add_argument("--base-tol", type=float, default=VERIFY_TOL,
                    help="the reference's rel_tol (default verify's, 1e-14)")
    ap.add_argument("--factors", nargs="+", type=float, default=[0.9, 1.0, 1.1],
                    help="multiples of --base-tol for the Bulirsch–Stoer reference")
    args = ap.parse_args()
    base = args.base_tol
    # The tolerance itself one ulp either way: the smallest change the reference can see.
    tols = sorted({k * base for k in args.factors}
                  | {math.nextafter(base, 0.0), base, math.nextafter(base, math.inf)})

    with tempfile.TemporaryDirectory() as tmp:
        for case in args.cases:
            text, table = read_case(case)
            earth = '\n[earth]\nscheduling = "continuous"\n' if holds_atmosphere(table) else ""
            rk4 = run(args.exe, args.data_dir, scenario(text, case, tmp, "rk4", earth),
                      os.path.join(tmp, f"{case}_rk4.csv"))
            bs = {}
            for tol in tols:
                extra = earth + ('\n[integrator]\nkind = "bulirsch-stoer"\n'
                                 f"rel_tol = {tol!r}\nabs_tol = 1e-12\n")
                scen = scenario(text, case, tmp, f"bs{tol!r}", extra)
                bs[tol] = run(args.exe, args.data_dir, scen,
                              os.path.join(tmp, f"{case}_bs{tol!r}.csv"))
            note = " (both runs continuous scheduling)" if earth else ""
            print(f"{case}: RK4 (the case's step) against Bulirsch–Stoer{note}, "
                  f"largest position difference over {len(rk4)} rows")
            est = {tol: largest_distance(rk4, b) for tol, b in bs.items()}
            for tol, e in est.items():
                mark = "  (verify's)" if tol == VERIFY_TOL else ""
                print(f"  rel_tol {tol!r}: estimate {e:.4e} m{mark}")
            lo, hi = min(est.values()), max(est.values())
            print(f"  spread of the estimate: {hi / lo - 1:.1%} of its least value")
            for a, b in itertools.combinations(bs, 2):
                print(f"  Bulirsch–Stoer {a!r} against {b!r}: "
                      f"{largest_distance(bs[a], bs[b]):.3e} m")


if __name__ == "__main__":
    main()
