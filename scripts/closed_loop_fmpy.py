#!/usr/bin/env python3
"""Closed loop with GN&C flight software written in Python, stepping the dynamics FMU with fmpy.

Usage:
    python3 scripts/closed_loop_fmpy.py SixDof.fmu [--case closed-loop | --scenario FILE]
        [--comm-step 1.0] [--duration S] [--log-interval 1.0] [--csv OUT.csv]
        [--compare RUST.csv] [--study 1,0.5,0.1] [--plot OUT.png]

The controller is the example LVLH-hold attitude controller of gnc-controller/src/control.rs
(quaternion-feedback PD with rate damping, gyroscopic and reference-acceleration
feed-forward, per-axis saturation),
implemented here with the same operations in the same order, so this loop and the Rust
master's loop with GncController.fmu (src/fmi2/closed_loop.rs) give the same trajectory.

At each communication point t_k = k*h: read q_eiToBody_*, bodyAngularVelocityWrtEi_rad_s_*,
eiPosition_m_*, eiVelocity_m_s_* from the FMU, compute the torque, set torqueBody_Nm_*, and
fmi2DoStep(t_k, t_(k+1) - t_k): the FMU holds the torque over the step (FMI 2.0) and
sub-steps with its integration step (a final partial step when h is not a multiple of it).

--csv writes the logged rows (the layout of src/fmi2/closed_loop.rs::write_csv); --compare checks
them against a CSV of the Rust master to 1e-12 relative (exit status 1 otherwise); --study
runs the loop at each listed communication step and prints settling time (pointing error
< 0.1 deg for good), steady error (max after 3600 s) and torque peak; --plot writes a PNG of
pointing error and torque vs time (matplotlib) of the runs.
"""

import argparse
import csv
import math
import shutil
import sys

import fmpy
from fmpy.fmi2 import FMU2Slave

MEASUREMENTS = [
    "q_eiToBody_s", "q_eiToBody_x", "q_eiToBody_y", "q_eiToBody_z",
    "bodyAngularVelocityWrtEi_rad_s_Roll", "bodyAngularVelocityWrtEi_rad_s_Pitch",
    "bodyAngularVelocityWrtEi_rad_s_Yaw",
    "eiPosition_m_X", "eiPosition_m_Y", "eiPosition_m_Z",
    "eiVelocity_m_s_X", "eiVelocity_m_s_Y", "eiVelocity_m_s_Z",
]
TORQUES = ["torqueBody_Nm_X", "torqueBody_Nm_Y", "torqueBody_Nm_Z"]
HEADER = ["time"] + MEASUREMENTS + TORQUES + ["pointingError_deg", "saturated"]
REL_TOL = 1e-12
SETTLE_DEG = 0.1
STEADY_FROM_S = 3600.0

# The defaults of GncController.fmu (gnc-controller/src/control.rs, Gains::station).
GAINS = dict(
    kp=1.0e4,
    kd=2.0e6,
    torque_limit=2000.0,
    saturate=True,
    feed_forward=True,
    inertia=[[1.02e8, -6.96e6, -5.48e6], [-6.96e6, 0.91e8, 5.90e5], [-5.48e6, 5.90e5, 1.64e8]],
)


# --- the control law (same operations, same order as control.rs) -------------------------------

def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def lvlh_axes(r, v):
    rn = norm(r)
    z = [-r[0] / rn, -r[1] / rn, -r[2] / rn]
    h = cross(r, v)
    hn = norm(h)
    y = [-h[0] / hn, -h[1] / hn, -h[2] / hn]
    x = cross(y, z)
    return [x, y, z]


def quat_from_transform(t):
    def r(i, j):
        return t[j][i]
    tr = r(0, 0) + r(1, 1) + r(2, 2)
    if tr >= r(0, 0) and tr >= r(1, 1) and tr >= r(2, 2):
        w4 = 2.0 * math.sqrt(1.0 + tr)
        q = [w4 / 4.0, (r(2, 1) - r(1, 2)) / w4, (r(0, 2) - r(2, 0)) / w4, (r(1, 0) - r(0, 1)) / w4]
    elif r(0, 0) >= r(1, 1) and r(0, 0) >= r(2, 2):
        x4 = 2.0 * math.sqrt(1.0 + r(0, 0) - r(1, 1) - r(2, 2))
        q = [(r(2, 1) - r(1, 2)) / x4, x4 / 4.0, (r(0, 1) + r(1, 0)) / x4, (r(0, 2) + r(2, 0)) / x4]
    elif r(1, 1) >= r(2, 2):
        y4 = 2.0 * math.sqrt(1.0 - r(0, 0) + r(1, 1) - r(2, 2))
        q = [(r(0, 2) - r(2, 0)) / y4, (r(0, 1) + r(1, 0)) / y4, y4 / 4.0, (r(1, 2) + r(2, 1)) / y4]
    else:
        z4 = 2.0 * math.sqrt(1.0 - r(0, 0) - r(1, 1) + r(2, 2))
        q = [(r(1, 0) - r(0, 1)) / z4, (r(0, 2) + r(2, 0)) / z4, (r(1, 2) + r(2, 1)) / z4, z4 / 4.0]
    return [-q[0], -q[1], -q[2], -q[3]] if q[0] < 0.0 else q


def quat_mul(a, b):
    return [
        a[0] * b[0] - (a[1] * b[1] + a[2] * b[2] + a[3] * b[3]),
        a[0] * b[1] + b[0] * a[1] + (a[2] * b[3] - a[3] * b[2]),
        a[0] * b[2] + b[0] * a[2] + (a[3] * b[1] - a[1] * b[3]),
        a[0] * b[3] + b[0] * a[3] + (a[1] * b[2] - a[2] * b[1]),
    ]


def control(g, q, w, r, v):
    """Returns (torque[3], pointing error deg, saturated)."""
    ql = quat_from_transform(lvlh_axes(r, v))
    qe = quat_mul([ql[0], -ql[1], -ql[2], -ql[3]], q)
    if qe[0] < 0.0:
        qe = [-qe[0], -qe[1], -qe[2], -qe[3]]
    s, x, y, z = qe
    h = cross(r, v)
    hn = norm(h)
    rn2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2]
    rv = r[0] * v[0] + r[1] * v[1] + r[2] * v[2]
    wy = -hn / rn2
    wy_dot = 2.0 * hn * rv / (rn2 * rn2)
    vv = x * x + y * y + z * z
    col = [2.0 * x * y + 2.0 * s * z, s * s - vv + 2.0 * y * y, 2.0 * y * z - 2.0 * s * x]
    w_ref = [wy * col[0], wy * col[1], wy * col[2]]
    we = [w[0] - w_ref[0], w[1] - w_ref[1], w[2] - w_ref[2]]
    e = [2.0 * x, 2.0 * y, 2.0 * z]
    kp, kd = g["kp"], g["kd"]
    tau = [-kp * e[0] - kd * we[0], -kp * e[1] - kd * we[1], -kp * e[2] - kd * we[2]]
    if g["feed_forward"]:
        j = g["inertia"]

        def jm(a):
            return [
                j[0][0] * a[0] + j[0][1] * a[1] + j[0][2] * a[2],
                j[1][0] * a[0] + j[1][1] * a[1] + j[1][2] * a[2],
                j[2][0] * a[0] + j[2][1] * a[1] + j[2][2] * a[2],
            ]
        gyro = cross(w, jm(w))
        wxr = cross(we, w_ref)
        a_ref = [wy_dot * col[0] - wxr[0], wy_dot * col[1] - wxr[1], wy_dot * col[2] - wxr[2]]
        ja = jm(a_ref)
        tau = [tau[0] + gyro[0] + ja[0], tau[1] + gyro[1] + ja[1], tau[2] + gyro[2] + ja[2]]
    saturated = False
    if g["saturate"]:
        lim = g["torque_limit"]
        for k in range(3):
            if tau[k] > lim:
                tau[k] = lim
                saturated = True
            elif tau[k] < -lim:
                tau[k] = -lim
                saturated = True
    vn = norm([x, y, z])
    err = (2.0 * math.atan2(vn, s)) * (180.0 / math.pi)
    return tau, err, saturated


# --- the loop -----------------------------------------------------------------------------------

def run(fmu_path, comm_step, case=None, scenario=None, duration=None, log_interval=1.0, gains=GAINS):
    md = fmpy.read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = fmpy.extract(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="closed-loop-fmpy")
    if duration is None:
        duration = 7200.0
    n = round(duration / comm_step)
    if abs(n * comm_step - duration) > 1e-9 * duration:
        raise SystemExit(f"the duration {duration} s is not a multiple of the communication step {comm_step} s")
    stride = round(log_interval / comm_step)
    if stride < 1 or abs(stride * comm_step - log_interval) > 1e-9 * log_interval:
        raise SystemExit(f"the log interval {log_interval} s is not a multiple of the communication step {comm_step} s")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0, stopTime=duration)
    fmu.enterInitializationMode()
    if scenario:
        fmu.setString([vr["scenarioFile"]], [scenario])
    else:
        fmu.setString([vr["case"]], [case or "closed-loop"])
    fmu.exitInitializationMode()
    meas_vrs = [vr[m] for m in MEASUREMENTS]
    tau_vrs = [vr[t] for t in TORQUES]
    rows = []
    for k in range(n + 1):
        t = k * comm_step
        m = fmu.getReal(meas_vrs)
        tau, err, sat = control(gains, m[0:4], m[4:7], m[7:10], m[10:13])
        if k % stride == 0 or k == n:
            rows.append([t] + list(m) + tau + [err, 1.0 if sat else 0.0])
        if k < n:
            t_next = (k + 1) * comm_step
            fmu.setReal(tau_vrs, tau)
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=t_next - t)
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(unzipdir, ignore_errors=True)
    return rows


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        f.write(",".join(HEADER) + "\n")
        for r in rows:
            f.write(",".join([repr(x) for x in r[:-1]] + ["1" if r[-1] else "0"]) + "\n")


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if rows[0] != HEADER:
        raise SystemExit(f"{path}: unexpected header {rows[0]}")
    return [[float(x) for x in r] for r in rows[1:]]


def summarize(rows):
    settling = None
    for r in reversed(rows):
        if r[17] >= SETTLE_DEG:
            break
        settling = r[0]
    steady = max((r[17] for r in rows if r[0] >= STEADY_FROM_S), default=0.0)
    peak = max(abs(x) for r in rows for x in r[14:17])
    return settling, steady, peak


def compare(rows, rust_rows):
    if len(rows) != len(rust_rows):
        return [f"fmpy logged {len(rows)} rows, the Rust master {len(rust_rows)}"], 0.0
    bad, worst = [], 0.0
    for k, (a, b) in enumerate(zip(rows, rust_rows)):
        for j, (x, y) in enumerate(zip(a, b)):
            if x == y:
                continue
            rel = abs(x - y) / max(abs(x), abs(y))
            worst = max(worst, rel)
            if rel > REL_TOL and len(bad) < 10:
                bad.append(f"row {k} (t = {a[0]} s) {HEADER[j]}: fmpy {x!r} vs Rust {y!r}")
    return bad, worst


def plot(path, runs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for h, rows in runs:
        tmin = [r[0] / 60.0 for r in rows]
        ax1.semilogy(tmin, [max(r[17], 1e-9) for r in rows], label=f"comm step {h:g} s")
    ax1.axhline(SETTLE_DEG, color="k", lw=0.8, ls="--", label=f"{SETTLE_DEG} deg")
    ax1.set_ylabel("pointing error from LVLH [deg]")
    ax1.legend()
    ax1.grid(True, which="both", alpha=0.3)
    h, rows = runs[0]
    tmin = [r[0] / 60.0 for r in rows]
    for j, name in enumerate("XYZ"):
        ax2.plot(tmin, [r[14 + j] for r in rows], label=f"torque {name} (comm step {h:g} s)")
    for h2, rows2 in runs[1:]:
        ax2.plot([r[0] / 60.0 for r in rows2], [r[14] for r in rows2], lw=0.8, ls=":",
                 label=f"torque X (comm step {h2:g} s)")
    ax2.set_ylabel("body torque command [N m]")
    ax2.set_xlabel("time [min]")
    ax2.legend(fontsize=8)
    ax2.grid(True, alpha=0.3)
    fig.suptitle("Closed loop: station 20 deg off LVLH hold, GN&C PD controller + SixDof.fmu (fmpy)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fmu", help="the dynamics FMU (target/fmu/SixDof.fmu)")
    ap.add_argument("--case", default="closed-loop")
    ap.add_argument("--scenario", help="scenario TOML file (instead of --case)")
    ap.add_argument("--comm-step", type=float, default=1.0)
    ap.add_argument("--duration", type=float, default=7200.0)
    ap.add_argument("--log-interval", type=float, default=1.0)
    ap.add_argument("--csv")
    ap.add_argument("--compare", help="CSV of the Rust master (src/fmi2/closed_loop.rs) to compare with")
    ap.add_argument("--study", help="comma-separated communication steps, e.g. 1,0.5,0.1")
    ap.add_argument("--plot", help="PNG file of pointing error and torque vs time")
    a = ap.parse_args()

    steps = [float(x) for x in a.study.split(",")] if a.study else [a.comm_step]
    runs = []
    for h in steps:
        rows = run(a.fmu, h, case=a.case, scenario=a.scenario, duration=a.duration,
                   log_interval=a.log_interval)
        settling, steady, peak = summarize(rows)
        st = f"{settling:.0f} s" if settling is not None else "never"
        print(f"comm step {h:g} s: settling (< {SETTLE_DEG} deg) at {st}, steady error (t >= {STEADY_FROM_S:.0f} s) "
              f"{steady:.3e} deg, torque peak {peak:.1f} N m", flush=True)
        runs.append((h, rows))
    if a.csv:
        write_csv(a.csv, runs[0][1])
        print(f"wrote {a.csv}")
    status = 0
    if a.compare:
        bad, worst = compare(runs[0][1], read_csv(a.compare))
        if bad:
            for b in bad:
                print("mismatch:", b)
            print(f"FAILED: fmpy loop differs from the Rust master by more than {REL_TOL} relative")
            status = 1
        else:
            print(f"fmpy loop == Rust master within {REL_TOL} relative: {len(runs[0][1])} rows x {len(HEADER)} "
                  f"columns, largest relative difference {worst:.3g}")
    if a.plot:
        plot(a.plot, runs)
    return status


if __name__ == "__main__":
    sys.exit(main())
