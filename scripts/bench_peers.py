#!/usr/bin/env python3
"""Peers side by side, one invocation on one machine: this project's 3B and FULL, Basilisk on
the 3B work, astrodyn 0.2.0 on the 3B work.

* This project: `target/release/sixdof run --case 3B` and `--case FULL` (the CLI: process start,
  data loading, 921 600 RK4 steps at 1/32 s, the 481 CSV rows).
* Basilisk (PyPI `bsk`, installed by hand): the setup of `scripts/bench_vs_basilisk.py` (same
  GGM05C 8×8, μ, R, vehicle, RK4 at 1/32 s, an Earth rotating about a fixed pole fitted to this
  project's frame); CPU time of `ExecuteSimulation` only (its Python setup not counted).
* astrodyn 0.2.0 (crates.io, a Rust port of JEOD): `benches/peers/astrodyn/`, its own cargo
  project (not in this workspace, not in CI): its GGM05C fixture 8×8, its IAU-1976/1980
  precession–nutation (60 s refresh, JEOD's schedule) and GAST, TAI−UTC 32 s, TAI−UT1 32.469 s;
  whole-process CPU time. Built here with `cargo build --release` in that folder (the same
  release settings as ours: fat LTO, one code-generation unit).

Each peer's distance from the JEOD reference rows of case 3B (`tests/data/RUN_3B_state_rows.csv`,
36 rows between 0 and 28 800 s): the largest |r − r_ref| over the rows, metres.

CPU times are best of `--repeat` (CPU time is the steady figure on a loaded machine; the load
average is printed). The ratios are paired as well: each peer run sits next to a run of our 3B
(astrodyn: before and after in alternate rounds; Basilisk: our 3B just before and just after
it, averaged), and the median of those per-round ratios is printed beside the ratio of the bests,
because a VM's speed can drift by tens of percent between the start and the end of the
invocation. Not part of CI.
"""

import argparse
import csv
import os
import resource
import statistics
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_vs_basilisk as bvb  # noqa: E402

ROOT = bvb.ROOT
PEER_DIR = os.path.join(ROOT, "benches", "peers", "astrodyn")
PEER_EXE = os.path.join(PEER_DIR, "target", "release", "astrodyn-peer")
REF_ROWS = os.path.join(ROOT, "tests", "data", "RUN_3B_state_rows.csv")


def reference_rows():
    """{time: position (J2000, m)} of the JEOD 3B rows (composite body position columns)."""
    out = {}
    with open(REF_ROWS, newline="") as f:
        rd = csv.reader(f)
        head = [h.strip() for h in next(rd)]
        cols = [head.index(f"vehicle.dyn_body.composite_body.state.trans.position[{i}] {{m}}")
                for i in range(3)]
        for row in rd:
            out[float(row[0])] = np.array([float(row[c]) for c in cols])
    return out


def distance_from_rows(rows, ref):
    """Largest |r − r_ref| over the reference times present in `rows` ({t: r}), and how many."""
    common = [t for t in ref if t in rows]
    return max(np.linalg.norm(rows[t] - ref[t]) for t in common), len(common)


def cpu_of(cmd, **kw):
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run(cmd, check=True, **kw)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime), p


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "target", "release", "sixdof"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-basilisk", action="store_true")
    ap.add_argument("--no-astrodyn", action="store_true")
    args = ap.parse_args()
    duration, steps = 28_800.0, round(28_800.0 / bvb.STEP)
    ref = reference_rows()
    tmp = tempfile.mkdtemp(prefix="bench_peers_")
    results = {}

    def run_ours(case):
        """CPU s of one run of our `case`, its rows written to tmp/CASE.csv."""
        out = os.path.join(tmp, f"{case}.csv")
        return cpu_of([args.exe, "run", "--case", case, "--quiet", "--out", out])[0]

    def ours3b():
        return run_ours("3B")

    # This project.
    for case in ("3B", "FULL"):
        results[case] = min(run_ours(case) for _ in range(args.repeat))
    rows3b = bvb.read_rows(os.path.join(tmp, "3B.csv"))
    ours_rows = {r["time"]: bvb.vec(r, "eiPosition_m") for r in rows3b}
    dist = {"sixdof 3B": distance_from_rows(ours_rows, ref)}
    paired = {}
    first = rows3b[0]
    q0 = [first["q_eiToBody_s"], first["q_eiToBody_x"], first["q_eiToBody_y"], first["q_eiToBody_z"]]
    w0 = [first["bodyAngularVelocityWrtEi_rad_s_" + a] for a in ("Roll", "Pitch", "Yaw")]

    # astrodyn 0.2.0.
    if not args.no_astrodyn:
        # Always through cargo: a no-op when fresh, a rebuild when the peer's profile changed.
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=PEER_DIR, check=True)
        cmd = [PEER_EXE, str(duration)] + [repr(x) for x in q0 + w0]
        best, text, ratios = 1e9, None, []
        for i in range(args.repeat):
            if i % 2 == 0:
                ours = ours3b()
            cpu, p = cpu_of(cmd, capture_output=True, text=True)
            if i % 2 == 1:
                ours = ours3b()
            ratios.append(cpu / ours)
            best, text = min(best, cpu), p.stdout
        results["astrodyn"] = best
        paired["astrodyn"] = ratios
        peer_rows = {}
        for line in text.splitlines():
            t, x, y, z = map(float, line.split(","))
            peer_rows[t] = np.array([x, y, z])
        dist["astrodyn 0.2.0"] = distance_from_rows(peer_rows, ref)

    # Basilisk, set up as bench_vs_basilisk.py does.
    if not args.no_basilisk:
        np0 = bvb.fit_np([r for r in rows3b if r["time"] <= 1800.0])
        times = np.array([r["time"] for r in rows3b])
        rate = np.polyfit(times, np.unwrap([r["gast_rad"] for r in rows3b]), 1)[0]
        pole = np0[2]
        pole_ra, pole_dec = np.arctan2(pole[1], pole[0]), np.arcsin(pole[2])
        t0_ours = bvb.r3(first["gast_rad"]) @ np0
        b0 = bvb.planet_dcm_at_start(pole_ra, pole_dec, 0.0, rate)
        m = t0_ours @ b0.T
        lst0 = float(np.arctan2(m[0, 1], m[0, 0]))
        if bvb.rotation_angle(bvb.planet_dcm_at_start(pole_ra, pole_dec, lst0, rate), t0_ours) > 1e-6:
            lst0 = -lst0
        grav_csv = os.path.join(tmp, "field_basilisk.csv")
        bvb.write_basilisk_gravity(os.path.join(ROOT, "data", bvb.FIELD), grav_csv, bvb.DEGREE)
        inertia = [[1.02e8, -6.96e6, -5.48e6], [-6.96e6, 0.91e8, 5.90e5], [-5.48e6, 5.90e5, 1.64e8]]
        runs, ratios = [], []
        for _ in range(args.repeat):
            before = ours3b()
            runs.append(bvb.run_basilisk(grav_csv, bvb.vec(first, "eiPosition_m"),
                                         bvb.vec(first, "eiVelocity_m_s"),
                                         bvb.mrp_from_quaternion(q0), w0, inertia, 400000.0,
                                         pole_ra, pole_dec, lst0, rate, duration, record_s=60.0))
            ratios.append(runs[-1]["cpu_s"] / (0.5 * (before + ours3b())))
        results["Basilisk"] = min(r["cpu_s"] for r in runs)
        paired["Basilisk"] = ratios
        bsk_rows = {round(t, 6): r for t, r in runs[0]["rows"]}
        dist["Basilisk 2.12.1"] = distance_from_rows(bsk_rows, ref)

    load = open("/proc/loadavg").read().split()[:3]
    print(f"work: 8 h at h = {bvb.STEP} s ({steps} RK4 steps); CPU s, best of {args.repeat}; "
          f"load average {' '.join(load)}")
    print(f"  sixdof 3B   (CLI, whole process)          {results['3B']:8.3f} s  "
          f"{results['3B'] / steps * 1e6:6.3f} µs/step")
    print(f"  sixdof FULL (CLI, whole process)          {results['FULL']:8.3f} s  "
          f"{results['FULL'] / steps * 1e6:6.3f} µs/step")
    if "astrodyn" in results:
        a = results["astrodyn"]
        print(f"  astrodyn 0.2.0 on 3B (whole process)      {a:8.3f} s  {a / steps * 1e6:6.3f} µs/step"
              f"   ratio astrodyn / sixdof 3B: {a / results['3B']:.2f}x, paired "
              f"{statistics.median(paired['astrodyn']):.2f}x "
              f"({min(paired['astrodyn']):.2f}–{max(paired['astrodyn']):.2f}) (goal ≥ 4x)")
    if "Basilisk" in results:
        b = results["Basilisk"]
        print(f"  Basilisk 2.12.1 on 3B (ExecuteSimulation) {b:8.3f} s  {b / steps * 1e6:6.3f} µs/step"
              f"   ratio Basilisk / sixdof 3B: {b / results['3B']:.1f}x, paired "
              f"{statistics.median(paired['Basilisk']):.1f}x "
              f"({min(paired['Basilisk']):.1f}–{max(paired['Basilisk']):.1f}) (goal ≥ 15x)")
    print("distance from the JEOD 3B reference rows (largest |r - r_ref| over the rows present):")
    for k, (d, n) in dist.items():
        print(f"  {k:18s} {d:10.3e} m over {n} rows")


if __name__ == "__main__":
    main()
