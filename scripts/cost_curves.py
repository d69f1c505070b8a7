#!/usr/bin/env python3
"""Whole-run cost against accuracy: CPU time of `sixdof run` (whole process, best of
`--repeat`) and the position error after 8 h, for

* RK4 at h = 1/64 … 1 s, cases 2 and FULL;
* Bulirsch–Stoer at tolerances 1e-8 … 1e-14 (rel_tol; abs_tol = rel_tol / 10 as the default
  pair 1e-13 / 1e-12 is), cases 2 and FULL.

Error reference: case 2 (point mass, no perturbation) against the Kepler orbit of its initial
state (analytic, μ = 3.986004415e14 m³/s²), largest |r − r_kepler| over the 481 rows; case FULL
has no reference rows over 8 h, so against a step-converged run (RK4 at h = 1/256 s, whose
own error is < 1 % of h = 1/64 s's by the h⁴ law), largest |r − r_ref| over the rows. Writes a
table to stdout and, with matplotlib, `docs/cost_curves.svg`. Not part of CI.
"""

import argparse
import csv
import math
import os
import resource
import subprocess
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MU = 3.986004415e14
STEPS = [1 / 64, 1 / 32, 1 / 16, 1 / 8, 1 / 4, 1 / 2, 1.0]
TOLS = [1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14]


def read_positions(path):
    with open(path, newline="") as f:
        return {float(r["time"]): np.array([float(r["eiPosition_m_" + a]) for a in "XYZ"])
                for r in csv.DictReader(f)}


def kepler(r0, v0, t):
    """Two-body position at t from (r0, v0), elliptic orbit, by Kepler's equation."""
    r0n, v2 = np.linalg.norm(r0), v0 @ v0
    a = 1.0 / (2.0 / r0n - v2 / MU)
    h = np.cross(r0, v0)
    e_vec = np.cross(v0, h) / MU - r0 / r0n
    e = np.linalg.norm(e_vec)
    n = math.sqrt(MU / a**3)
    # Eccentric anomaly at t = 0 from r0 (sign from the radial velocity).
    cos_e0 = (1.0 - r0n / a) / e
    sin_e0 = (r0 @ v0) / math.sqrt(MU * a) / e
    e0 = math.atan2(sin_e0, cos_e0)
    m = e0 - e * math.sin(e0) + n * t
    ea = m
    for _ in range(50):
        ea -= (ea - e * math.sin(ea) - m) / (1.0 - e * math.cos(ea))
    # Perifocal basis.
    p_hat = e_vec / e
    q_hat = np.cross(h / np.linalg.norm(h), p_hat)
    b = a * math.sqrt(1.0 - e * e)
    return a * (math.cos(ea) - e) * p_hat + b * math.sin(ea) * q_hat


def run(exe, args, out, repeat):
    best = 1e9
    for _ in range(repeat):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run([exe, "run", "--quiet", "--out", out] + args, check=True)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        best = min(best, r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
    return best


def bs_scenario(case, tol, tmp):
    """The case's TOML with a Bulirsch–Stoer integrator at this tolerance."""
    text = open(os.path.join(ROOT, "cases", f"{case}.toml")).read()
    assert "[integrator]" not in text, "the case sets its integrator: extend this script"
    path = os.path.join(tmp, f"{case}_bs_{tol:g}.toml")
    with open(path, "w") as f:
        f.write(text + f'\n[integrator]\nkind = "bulirsch-stoer"\nrel_tol = {tol!r}\n'
                f"abs_tol = {tol / 10!r}\n")
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "target", "release", "sixdof"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--svg", default=os.path.join(ROOT, "docs", "cost_curves.svg"))
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="cost_curves_")
    out = os.path.join(tmp, "run.csv")
    table = {}
    for case in ("2", "FULL"):
        if case == "2":
            ref = None
        else:
            run(args.exe, ["--case", case, "--step", repr(1 / 256)], out, 1)
            ref = read_positions(out)

        def error(rows):
            if ref is None:
                t0 = min(rows)
                # Initial velocity from the case file's orbit (the first row holds only r).
                return max(np.linalg.norm(r - kepler(rows[t0], V0_CASE2, t)) for t, r in rows.items())
            return max(np.linalg.norm(rows[t] - ref[t]) for t in ref if t in rows)

        for h in STEPS:
            cpu = run(args.exe, ["--case", case, "--step", repr(h)], out, args.repeat)
            table[(case, "rk4", h)] = (cpu, error(read_positions(out)))
        for tol in TOLS:
            cpu = run(args.exe, ["--scenario", bs_scenario(case, tol, tmp)], out, args.repeat)
            table[(case, "bs", tol)] = (cpu, error(read_positions(out)))
    load = " ".join(open("/proc/loadavg").read().split()[:3])
    print(f"whole-run CPU s (best of {args.repeat}, load average {load}) and the largest position "
          "error over the rows, m (case 2: vs Kepler; FULL: vs RK4 h = 1/256 s)")
    print(f"{'case':5s} {'integrator':12s} {'h or tol':>10s} {'CPU s':>8s} {'error m':>11s}")
    for (case, kind, x), (cpu, err) in table.items():
        xs = f"1/{round(1 / x)}" if kind == "rk4" and x < 1 else f"{x:g}"
        print(f"{case:5s} {'RK4' if kind == 'rk4' else 'Bulirsch-St':12s} {xs:>10s} {cpu:8.3f} {err:11.3e}")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for case, color in (("2", "tab:blue"), ("FULL", "tab:red")):
        for kind, marker, label in (("rk4", "o-", "RK4, h = 1/64 … 1 s"),
                                    ("bs", "s--", "Bulirsch–Stoer, tol 1e-8 … 1e-14")):
            pts = [(c, max(e, 1e-9)) for (k0, k1, _), (c, e) in table.items() if k0 == case and k1 == kind]
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], marker, color=color,
                      label=f"case {case}: {label}")
    ax.set_xlabel("whole-run CPU time, s (8 h simulated)")
    ax.set_ylabel("largest position error over the rows, m")
    ax.set_title("Accuracy per CPU second (case 2 vs Kepler, FULL vs RK4 h = 1/256 s)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.svg)
    print(f"plot: {args.svg}")


# Case 2's initial velocity (cases/2.toml), m/s, J2000.
V0_CASE2 = np.array([109.649663, -7527.726490, 1484.521489])

if __name__ == "__main__":
    main()
