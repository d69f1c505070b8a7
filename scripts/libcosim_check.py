#!/usr/bin/env python3
"""A second, independent FMI 2.0 master for the FMUs: DNV's libcosim (PyPI `libcosimpy`).

    libcosim_check.py case --dynamics SixDof.fmu --case 9D --out rows.csv [--step S]
        Runs a case through SixDof.fmu alone (the FMU applies the case's loads itself) with
        libcosim's fixed-step algorithm at the case's output interval (or --step) and writes
        one row per output interval: `time` and every output of the FMU, by name.

    libcosim_check.py closed-loop --dynamics SixDof.fmu --controller GncController.fmu
                      --out rows.csv [--step 1] [--duration D]
        The closed loop of the two FMUs connected name to name in libcosim (case
        `closed-loop`), rows in the layout of `sixdof::fmi2::closed_loop::write_csv`.

    libcosim_check.py ssp --ssp ClosedLoop.ssp --out rows.csv [--step 1] [--duration D]
        The same closed loop loaded from the SSP package by libcosim's SSP loader.

libcosim steps every FMU over [t_k, t_k+1] with the inputs transferred at the end of the
previous step (Jacobi). Its rows are compared with the Rust master's by tests/fmu_libcosim.rs.
Times are integer nanoseconds in libcosim: the steps used here are exact in them.
"""

import argparse
import csv
import sys

from libcosimpy.CosimEnums import CosimVariableCausality, CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

MEASUREMENTS = [
    "q_eiToBody_s", "q_eiToBody_x", "q_eiToBody_y", "q_eiToBody_z",
    "bodyAngularVelocityWrtEi_rad_s_Roll", "bodyAngularVelocityWrtEi_rad_s_Pitch",
    "bodyAngularVelocityWrtEi_rad_s_Yaw",
    "eiPosition_m_X", "eiPosition_m_Y", "eiPosition_m_Z",
    "eiVelocity_m_s_X", "eiVelocity_m_s_Y", "eiVelocity_m_s_Z",
]
TORQUES = ["torqueBody_Nm_X", "torqueBody_Nm_Y", "torqueBody_Nm_Z"]
NS = 1_000_000_000


def ns(seconds):
    n = round(seconds * NS)
    if abs(n / NS - seconds) > 1e-12 * max(1.0, abs(seconds)):
        sys.exit(f"libcosim_check: {seconds} s is not a whole number of nanoseconds")
    return n


def variables(ex, index):
    return {v.name.decode(): v for v in ex.slave_variables(index)}


def check(status, what):
    if status not in (0, True, None):
        sys.exit(f"libcosim_check: {what} failed")


def step_to(ex, steps):
    if not ex.step(steps):
        sys.exit(f"libcosim_check: the step to {ex.status().current_time / NS} s failed")


def run_case(a):
    ex = CosimExecution.from_step_size(ns(a.step))
    d = ex.add_local_slave(CosimLocalSlave(fmu_path=a.dynamics, instance_name="dynamics"))
    v = variables(ex, d)
    check(ex.string_initial_value(d, v["case"].reference, a.case), "set case")
    outs = [n for n, x in v.items() if x.causality == CosimVariableCausality.OUTPUT.value]
    refs = [v[n].reference for n in outs]
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    n = round(a.duration / a.step)
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + outs)
        for k in range(1, n + 1):
            step_to(ex, 1)
            t = ex.status().current_time
            w.writerow([repr(t / NS)] + [repr(x) for x in obs.last_real_values(d, refs)])


def closed_loop_rows(ex, d, c, a):
    dv, cv = variables(ex, d), variables(ex, c)
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    meas = [dv[n].reference for n in MEASUREMENTS]
    held = [dv[n].reference for n in TORQUES]
    err = cv["pointingError_deg"].reference
    sat = cv["saturated"].reference
    n = round(a.duration / a.step)
    rows = []
    step_to(ex, 1)
    m = obs.last_real_values(d, meas)
    for k in range(1, n):
        t = ex.status().current_time / NS
        step_to(ex, 1)
        # Over the step just taken the dynamics held `torque` and the controller read `m`.
        torque = obs.last_real_values(d, held)
        e = obs.last_real_values(c, [err])[0]
        s = obs.last_boolean_values(c, [sat])[0]
        rows.append([t] + list(m) + list(torque) + [e, 1 if s else 0])
        m = obs.last_real_values(d, meas)
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + MEASUREMENTS + TORQUES + ["pointingError_deg", "saturated"])
        for r in rows:
            w.writerow([repr(x) for x in r[:-1]] + [r[-1]])


def run_closed_loop(a):
    ex = CosimExecution.from_step_size(ns(a.step))
    d = ex.add_local_slave(CosimLocalSlave(fmu_path=a.dynamics, instance_name="dynamics"))
    c = ex.add_local_slave(CosimLocalSlave(fmu_path=a.controller, instance_name="controller"))
    dv, cv = variables(ex, d), variables(ex, c)
    check(ex.string_initial_value(d, dv["case"].reference, "closed-loop"), "set case")
    for name in MEASUREMENTS:
        check(ex.connect_real_variables(d, dv[name].reference, c, cv[name].reference), name)
    for name in TORQUES:
        check(ex.connect_real_variables(c, cv[name].reference, d, dv[name].reference), name)
    closed_loop_rows(ex, d, c, a)


def run_ssp(a):
    ex = CosimExecution.from_ssp_file(a.ssp, ns(a.step))
    names = {s.name.decode(): s.index for s in ex.slave_infos()}
    closed_loop_rows(ex, names["dynamics"], names["controller"], a)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("case")
    c.add_argument("--dynamics", required=True)
    c.add_argument("--case", required=True)
    c.add_argument("--step", type=float, required=True, help="communication step, s")
    c.add_argument("--duration", type=float, required=True)
    c.add_argument("--out", required=True)
    for name in ("closed-loop", "ssp"):
        q = sub.add_parser(name)
        if name == "ssp":
            q.add_argument("--ssp", required=True)
        else:
            q.add_argument("--dynamics", required=True)
            q.add_argument("--controller", required=True)
        q.add_argument("--step", type=float, default=1.0)
        q.add_argument("--duration", type=float, default=7200.0)
        q.add_argument("--out", required=True)
    a = p.parse_args()
    log_output_level(CosimLogLevel.WARNING)
    {"case": run_case, "closed-loop": run_closed_loop, "ssp": run_ssp}[a.cmd](a)


if __name__ == "__main__":
    main()
