#!/usr/bin/env python3
"""Paired CPU-time comparison of sixdof binaries on one case, for a machine whose speed drifts.

Each round runs every binary once, back to back (the order reversed every other round), and
each run's CPU time (user + sys of the whole process) is divided by the first binary's in the
same round. The median of those ratios is the figure: drift over minutes cancels within a
round. Not part of CI.

    python3 scripts/bench_paired.py --case 3B --rounds 11 OLD/sixdof target/release/sixdof

A binary built from an older checkout may need that checkout's case files and data: give its
directory after a colon (`/path/to/old/sixdof:/path/to/old/checkout`); the runs take place there
with `--data-dir data`.

Besides the median of the paired ratios, the least CPU time of each binary and its lower
quartile are compared: interference only ever adds time, so on a host whose speed swings by
tens of per cent within a minute (the development VM), the least of many short runs
(`--duration 3600`, 30 rounds) resolves a few per cent where the paired median cannot.
"""
import argparse
import os
import resource
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def children_cpu_s():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", required=True)
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--duration", type=float, help="run this many seconds of the case (default: all)")
    ap.add_argument("binaries", nargs="+", help="EXE or EXE:CHECKOUT_DIR; the first is the base")
    args = ap.parse_args()
    if args.rounds < 1:
        sys.exit("--rounds must be ≥ 1")
    runs = []
    for b in args.binaries:
        exe, _, cwd = b.partition(":")
        cwd = cwd or ROOT
        if not os.access(exe, os.X_OK):
            sys.exit(f"not an executable: {exe}")
        if not os.path.isdir(os.path.join(cwd, "data")):
            sys.exit(f"no data directory in {cwd} (for {exe})")
        runs.append((exe, cwd))
    out = f"/tmp/bench_paired_{os.getpid()}.csv"
    times = [[] for _ in runs]
    for i in range(args.rounds):
        order = range(len(runs)) if i % 2 == 0 else reversed(range(len(runs)))
        for j in order:
            exe, cwd = runs[j]
            t0 = children_cpu_s()
            cmd = [exe, "--data-dir", "data", "run", "--case", args.case, "-o", out, "--quiet"]
            if args.duration is not None:
                cmd += ["--duration", str(args.duration)]
            r = subprocess.run(cmd, cwd=cwd, stderr=subprocess.PIPE, text=True)
            if r.returncode != 0:
                sys.exit(f"{' '.join(cmd)} (in {cwd}) failed: {r.stderr.strip()}")
            times[j].append(children_cpu_s() - t0)
    if os.path.exists(out):
        os.remove(out)
    print(f"case {args.case}, {args.rounds} rounds, load average "
          f"{' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    def lower_quartile(x):
        return sorted(x)[len(x) // 4]

    for j, (exe, _) in enumerate(runs):
        ratios = [t / t0 for t, t0 in zip(times[j], times[0])]
        print(f"  {exe}: CPU s min {min(times[j]):.4f} median {statistics.median(times[j]):.4f}; "
              f"ratio to the first: median {statistics.median(ratios):.3f} "
              f"(range {min(ratios):.3f}–{max(ratios):.3f}), of the least "
              f"{min(times[j]) / min(times[0]):.3f}, of the lower quartiles "
              f"{lower_quartile(times[j]) / lower_quartile(times[0]):.3f}")


if __name__ == "__main__":
    main()
