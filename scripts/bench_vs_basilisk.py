#!/usr/bin/env python3
"""Side-by-side timing against Basilisk (PyPI package `bsk`) on one shared scenario.

Scenario: case 3B (ISS-like station, 400 000 kg, circular orbit, epoch 2007-11-20 00:00 UTC),
GGM05C 8x8 spherical harmonics with mu = 3.986004415e14 m^3/s^2 and R = 6378136.3 m, no other
force or torque, RK4 at a fixed 0.03125 s step (32 Hz), 8 hours.

* This project: `target/release/sixdof run --case 3B` (the CLI: includes process start, data
  loading and writing the 481 CSV rows), or with `--fmu` the packaged FMU through the CLI's Rust
  master (`sixdof run --fmu target/fmu/SixDof.fmu`), or with `--fmpy` the FMU through fmpy.
* Basilisk: `spacecraft.Spacecraft` (rigid hub with the case's mass and inertia, 6-DOF), one
  `GravBodyData` (central body, spherical harmonics from a file in Basilisk's own CSV format,
  converted here from data/earth_GGM05C.gfc), `svIntegrators.svIntegratorRK4`, one task at
  0.03125 s. Basilisk needs the planet's attitude message for the harmonics: a
  `planetEphemeris.PlanetEphemeris` gives a constant-rate rotation about a fixed pole. Its pole,
  initial angle and rate are fitted to this project's own Earth-fixed frame (IAU-1976/1980
  precession-nutation + GAST, from the gePosition/eiPosition/gast columns of the CLI run), so
  both integrate the same field in (nearly) the same rotating frame. The remaining frame
  difference (pole motion of precession-nutation over 8 h, the equation of the equinoxes'
  60-s refresh) is measured and printed.

Not part of CI. Needs `pip install bsk` and a release build (`cargo build --release`).
Prints the wall time of each, the ratio, and the final-position difference.
"""

import argparse
import csv
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIELD = "earth_GGM05C.gfc"  # case 3B's field (the reference's)
MU = 3.986004415e14  # GGM05C's mu, which the project (and the reference) evaluate it with
RADIUS = 6378136.3  # GGM05C's normalisation radius
STEP = 0.03125
DEGREE = 8


# --- this project --------------------------------------------------------------------------


def run_sixdof(exe, duration, out_csv, fmu=None):
    cmd = [exe, "run", "--case", "3B", "--out", out_csv, "--quiet", "--duration", str(duration)]
    if fmu:
        cmd += ["--fmu", fmu]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return wall, cpu


def run_fmpy(fmu, duration):
    import fmpy

    t0 = time.perf_counter()
    res = fmpy.simulate_fmu(
        fmu,
        start_time=0.0,
        stop_time=duration,
        step_size=60.0,
        output_interval=60.0,
        start_values={"case": "3B"},
        output=["eiPosition_m_X", "eiPosition_m_Y", "eiPosition_m_Z"],
    )
    wall = time.perf_counter() - t0
    last = res[-1]
    return wall, np.array([last["eiPosition_m_X"], last["eiPosition_m_Y"], last["eiPosition_m_Z"]])


def read_rows(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def vec(row, prefix):
    return np.array([row[prefix + "_X"], row[prefix + "_Y"], row[prefix + "_Z"]])


def r3(a):
    """Passive rotation about z (the project's rot_z): v' = R3(a) v."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def fit_np(rows):
    """Precession-nutation matrix NP (J2000 -> true of date) with R3(gast)·NP·r_J2000 = r_fixed
    over `rows`, by the Kabsch/Wahba solution."""
    a = np.array([vec(r, "eiPosition_m") for r in rows])
    b = np.array([r3(r["gast_rad"]).T @ vec(r, "gePosition_m") for r in rows])
    u, _, vt = np.linalg.svd(b.T @ a)
    d = np.sign(np.linalg.det(u @ vt))
    return u @ np.diag([1.0, 1.0, d]) @ vt


def rotation_angle(m1, m2):
    """Angle of the rotation m1·m2ᵀ (atan2 of its sine and cosine: accurate near zero too)."""
    m = m1 @ m2.T
    s = 0.5 * np.linalg.norm([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    return math.atan2(s, (np.trace(m) - 1.0) / 2.0)


# --- Basilisk ------------------------------------------------------------------------------


def write_basilisk_gravity(gfc_path, out_path, degree):
    """An ICGEM field (.gfc, fully normalised, 4-pi geodesy convention) to Basilisk's spherical-harmonics
    CSV: header `R, mu, sigma_mu, max degree, max order, normalized (1), ref lon, ref lat`, then
    `n, m, C, S` by non-decreasing degree. Basilisk's coefficients are fully normalised in the
    same convention (checked: its C20 alone reproduces the analytic J2 = -sqrt(5) C20
    acceleration), so the values are copied as they are; its evaluator adds the central term
    itself (the degree 0/1 rows do not change the field)."""
    coeffs = {}
    with open(gfc_path) as f:
        for line in f:
            p = line.split()
            if p and p[0] == "gfc":
                n, m = int(p[1]), int(p[2])
                if n <= degree:
                    coeffs[(n, m)] = (float(p[3].replace("D", "E")), float(p[4].replace("D", "E")))
    coeffs[(0, 0)] = (1.0, 0.0)
    for m in (0, 1):
        coeffs.setdefault((1, m), (0.0, 0.0))
    with open(out_path, "w") as f:
        f.write(f"{RADIUS!r},{MU!r},0.0,{degree},{degree},1,0.0,0.0\n")
        for (n, m) in sorted(coeffs):
            c, s = coeffs[(n, m)]
            f.write(f"{n},{m},{c!r},{s!r}\n")


def mrp_from_quaternion(q):
    """MRP of the same transformation as the scalar-first quaternion q (T(q) = [BN]); short set."""
    s, v = q[0], np.array(q[1:])
    return v / (1.0 + s) if s >= 0.0 else -v / (1.0 - s)


def run_basilisk(grav_csv, r0, v0, sigma0, omega0, inertia, mass, pole_ra, pole_dec, lst0, rate,
                 duration, record_s=None):
    """One Basilisk run; with `record_s`, also the Earth-relative positions every `record_s`
    seconds (recorders of the spacecraft and planet messages, run after the dynamics)."""
    from Basilisk.simulation import planetEphemeris, spacecraft, svIntegrators
    from Basilisk.utilities import SimulationBaseClass, macros, simIncludeGravBody

    t_setup = time.perf_counter()
    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess("dyn")
    proc.addTask(sim.CreateNewTask("task", macros.sec2nano(STEP)))

    ephem = planetEphemeris.PlanetEphemeris()
    ephem.ModelTag = "earthRotation"
    ephem.setPlanetNames(planetEphemeris.StringVector(["earth"]))
    # Heliocentric elements of the Earth: irrelevant here (the spacecraft state is relative to
    # the central body and no other body attracts), present because the module needs them.
    oe = planetEphemeris.ClassicElements()
    oe.a, oe.e, oe.i, oe.Omega, oe.omega, oe.f = 1.495978707e11, 0.0167, 0.0, 0.0, 0.0, 0.0
    ephem.planetElements = planetEphemeris.classicElementVector([oe])
    ephem.rightAscension = planetEphemeris.DoubleVector([pole_ra])
    ephem.declination = planetEphemeris.DoubleVector([pole_dec])
    ephem.lst0 = planetEphemeris.DoubleVector([lst0])
    ephem.rotRate = planetEphemeris.DoubleVector([rate])

    factory = simIncludeGravBody.gravBodyFactory()
    earth = factory.createEarth()
    earth.isCentralBody = True
    earth.mu = MU
    earth.radEquator = RADIUS
    earth.useSphericalHarmonicsGravityModel(grav_csv, DEGREE)
    earth.planetBodyInMsg.subscribeTo(ephem.planetOutMsgs[0])

    sc = spacecraft.Spacecraft()
    sc.ModelTag = "station"
    sc.hub.mHub = mass
    sc.hub.r_BcB_B = [[0.0], [0.0], [0.0]]
    sc.hub.IHubPntBc_B = [list(row) for row in inertia]
    sc.hub.r_CN_NInit = [[x] for x in r0]
    sc.hub.v_CN_NInit = [[x] for x in v0]
    sc.hub.sigma_BNInit = [[x] for x in sigma0]
    sc.hub.omega_BN_BInit = [[x] for x in omega0]
    factory.addBodiesTo(sc)
    integrator = svIntegrators.svIntegratorRK4(sc)
    sc.setIntegrator(integrator)

    sim.AddModelToTask("task", ephem, 100)  # the planet state first, then the dynamics
    sim.AddModelToTask("task", sc, 50)
    recorders = None
    if record_s:
        recorders = (sc.scStateOutMsg.recorder(macros.sec2nano(record_s)),
                     ephem.planetOutMsgs[0].recorder(macros.sec2nano(record_s)))
        for rec in recorders:
            sim.AddModelToTask("task", rec, 10)
    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(duration))
    setup = time.perf_counter() - t_setup
    c0, t0 = time.process_time(), time.perf_counter()
    sim.ExecuteSimulation()
    run, cpu = time.perf_counter() - t0, time.process_time() - c0
    st = sc.scStateOutMsg.read()
    pl = ephem.planetOutMsgs[0].read()
    r_rel = np.array(st.r_BN_N) - np.array(pl.PositionVector)
    rows = None
    if recorders:
        sc_rec, pl_rec = recorders
        rows = list(zip(np.array(sc_rec.times()) * 1e-9,
                        np.array(sc_rec.r_BN_N) - np.array(pl_rec.PositionVector)))
    return {
        "rows": rows,
        "setup_s": setup,
        "run_s": run,
        "cpu_s": cpu,
        "r_final": r_rel,
        "dcm_final": np.array(pl.J20002Pfix),
        "integrator": integrator,  # keep the SWIG objects alive until here
        "sc": sc,
    }


def planet_dcm_at_start(pole_ra, pole_dec, lst0, rate):
    """J2000 -> planet-fixed DCM that planetEphemeris writes at t = 0 for these parameters."""
    from Basilisk.simulation import planetEphemeris
    from Basilisk.utilities import SimulationBaseClass, macros

    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess("p")
    proc.addTask(sim.CreateNewTask("t", macros.sec2nano(STEP)))
    e = planetEphemeris.PlanetEphemeris()
    e.setPlanetNames(planetEphemeris.StringVector(["earth"]))
    oe = planetEphemeris.ClassicElements()
    oe.a, oe.e = 1.495978707e11, 0.0167
    e.planetElements = planetEphemeris.classicElementVector([oe])
    e.rightAscension = planetEphemeris.DoubleVector([pole_ra])
    e.declination = planetEphemeris.DoubleVector([pole_dec])
    e.lst0 = planetEphemeris.DoubleVector([lst0])
    e.rotRate = planetEphemeris.DoubleVector([rate])
    sim.AddModelToTask("t", e)
    sim.InitializeSimulation()
    sim.ConfigureStopTime(0)
    sim.ExecuteSimulation()
    return np.array(e.planetOutMsgs[0].read().J20002Pfix)


def basilisk_field(grav_csv, r_fixed):
    from Basilisk.simulation import sphericalHarmonicsGravityModel as shm

    m = shm.SphericalHarmonicsGravityModel().loadFromFile(grav_csv, DEGREE)
    m.initializeParameters()
    return np.array(m.computeField(r_fixed)).flatten()


# --- main ----------------------------------------------------------------------------------


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "target", "release", "sixdof"))
    ap.add_argument("--duration", type=float, default=28800.0, help="s (default 8 h)")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each; the fastest counts")
    ap.add_argument("--fmu", help="run this project through this FMU with the CLI's Rust master")
    ap.add_argument("--fmpy", help="also time this FMU through fmpy (comm step 60 s)")
    args = ap.parse_args()
    if not os.path.exists(args.exe):
        sys.exit(f"{args.exe} not found: cargo build --release")

    tmp = tempfile.mkdtemp(prefix="bench_vs_basilisk_")
    try:
        out_csv = os.path.join(tmp, "3B.csv")
        ours_runs = [run_sixdof(args.exe, args.duration, out_csv, args.fmu) for _ in range(args.repeat)]
        ours, ours_cpu = min(w for w, _ in ours_runs), min(c for _, c in ours_runs)
        rows = read_rows(out_csv)
        first, last = rows[0], rows[-1]
        assert abs(last["time"] - args.duration) < 1e-9, "the run did not reach the duration"

        # Our Earth-fixed frame: T(t) = R3(GAST(t)) NP(t). NP from the first and last 30 min.
        np0 = fit_np([r for r in rows if r["time"] <= 1800.0])
        np1 = fit_np([r for r in rows if r["time"] >= args.duration - 1800.0])
        t0_ours = r3(first["gast_rad"]) @ np0
        t1_ours = r3(last["gast_rad"]) @ np1
        gast = np.unwrap([r["gast_rad"] for r in rows])
        times = np.array([r["time"] for r in rows])
        rate = np.polyfit(times, gast, 1)[0]
        pole = np0[2]  # J2000 components of the true pole of date at t = 0
        pole_ra, pole_dec = math.atan2(pole[1], pole[0]), math.asin(pole[2])
        # Initial rotation angle: planetEphemeris' DCM at lst0 = 0 shares our pole; the
        # remaining rotation about it is lst0 (sign checked below).
        b0 = planet_dcm_at_start(pole_ra, pole_dec, 0.0, rate)
        m = t0_ours @ b0.T
        lst0 = math.atan2(m[0, 1], m[0, 0])
        b0 = planet_dcm_at_start(pole_ra, pole_dec, lst0, rate)
        if rotation_angle(b0, t0_ours) > 1e-6:
            lst0 = -lst0
            b0 = planet_dcm_at_start(pole_ra, pole_dec, lst0, rate)
        frame_err0 = rotation_angle(b0, t0_ours)

        grav_csv = os.path.join(tmp, "field_basilisk.csv")
        write_basilisk_gravity(os.path.join(ROOT, "data", FIELD), grav_csv, DEGREE)
        # Same field, same point: Basilisk's 8x8 at our Earth-fixed position, rotated to J2000
        # with our matrix, against our logged gravitational acceleration.
        a_bsk = t0_ours.T @ basilisk_field(grav_csv, vec(first, "gePosition_m"))
        a_ours = vec(first, "eiGravitation_m_s2")

        r0, v0 = vec(first, "eiPosition_m"), vec(first, "eiVelocity_m_s")
        q0 = [first["q_eiToBody_s"], first["q_eiToBody_x"], first["q_eiToBody_y"], first["q_eiToBody_z"]]
        w0 = [first["bodyAngularVelocityWrtEi_rad_s_" + a] for a in ("Roll", "Pitch", "Yaw")]
        inertia = [[1.02e8, -6.96e6, -5.48e6], [-6.96e6, 0.91e8, 5.90e5], [-5.48e6, 5.90e5, 1.64e8]]
        runs = [
            run_basilisk(grav_csv, r0, v0, mrp_from_quaternion(q0), w0, inertia, 400000.0,
                         pole_ra, pole_dec, lst0, rate, args.duration)
            for _ in range(args.repeat)
        ]
        best = min(runs, key=lambda r: r["run_s"])
        frame_err1 = rotation_angle(best["dcm_final"], t1_ours)
        r_ours = vec(last, "eiPosition_m")
        d = best["r_final"] - r_ours

        steps = round(args.duration / STEP)
        print(f"scenario: case 3B orbit and vehicle, {FIELD} {DEGREE}x{DEGREE}, mu {MU}, R {RADIUS} m, "
              f"RK4 h = {STEP} s, {args.duration:g} s ({steps} steps); best of {args.repeat}")
        print(f"  field check at t=0: |a_basilisk - a_sixdof| = {np.linalg.norm(a_bsk - a_ours):.3e} m/s^2 "
              f"(|a| = {np.linalg.norm(a_ours):.6f})")
        print(f"  frame check: Basilisk planet frame vs ours: {frame_err0:.2e} rad at t=0, "
              f"{frame_err1:.2e} rad at the end (rate {rate:.13e} rad/s)")
        label = "sixdof CLI" + (" through the FMU" if args.fmu else "")
        bsk_cpu = min(r["cpu_s"] for r in runs)
        print(f"{label:34s} {ours:8.3f} s wall, {ours_cpu:8.3f} s CPU  "
              f"({ours_cpu / steps * 1e6:.3f} µs/step CPU, incl. process start, data loading + CSV)")
        print(f"{'Basilisk ExecuteSimulation':34s} {best['run_s']:8.3f} s wall, {bsk_cpu:8.3f} s CPU  "
              f"({bsk_cpu / steps * 1e6:.3f} µs/step CPU; setup {best['setup_s']:.3f} s not counted)")
        print(f"ratio Basilisk / sixdof: {best['run_s'] / ours:.1f}x wall, {bsk_cpu / ours_cpu:.1f}x CPU "
              f"(best of {args.repeat} each; CPU time is the steadier figure on a loaded machine)")
        if args.fmpy:
            wall, r_fmpy = run_fmpy(args.fmpy, args.duration)
            print(f"{'sixdof FMU through fmpy':34s} {wall:8.3f} s wall  (ratio Basilisk / this "
                  f"{best['run_s'] / wall:.1f}x; |r - r_CLI| = {np.linalg.norm(r_fmpy - r_ours):.3e} m)")
        print(f"final position difference |r_basilisk - r_sixdof| = {np.linalg.norm(d):.3e} m "
              f"(components {d[0]:+.2e} {d[1]:+.2e} {d[2]:+.2e} m; |r| = {np.linalg.norm(r_ours):.1f} m)")
        print("  difference sources: Basilisk's Earth rotates at a constant rate about a pole fixed at "
              "its t=0 direction, ours follows IAU-1976/1980 precession-nutation (pole motion over 8 h, "
              "PN refresh every 60 s) - the frame mismatch above; the two harmonics evaluators "
              "(Pines in both, different summation order: rounding only); RK4 is the same method.")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
