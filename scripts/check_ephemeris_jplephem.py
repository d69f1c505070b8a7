#!/usr/bin/env python3
"""Independent reference values for src/environment/ephemeris.rs, computed with the `jplephem` package.

Writes
* tests/data/ephemeris_jplephem_de405.csv — DE405 through jplephem's own reader of the `de405`
  package arrays (`jplephem.ephem.Ephemeris`, its Chebyshev evaluation of JPL's coefficients as
  the package ships them). No DE405 SPK (.bsp) file is available here, so this checks the Rust
  reader and our extraction (record selection, layout, time argument, EMB/Moon combination,
  units) against independent code on the same JPL numbers.
* tests/data/ephemeris_jplephem_de421.csv — DE421 through `jplephem.spk.SPK` reading JPL's
  official SPK kernel `de421.bsp` (shipped by the PyPI package `skyfield-data`). That is an
  independent *data* path as well: it checks that the `de421` package arrays we extract equal
  JPL's kernel.

Time argument. jplephem's deprecated `Ephemeris.compute_bundle` forms `(tdb - jalpha) + tdb2`
in days, a number ≈ 1.5e5 whose rounding (≈ 3e-11 day = 2.5 µs) would move the Sun by up to
≈ 8 cm. To keep the comparison at the millimetre level the script hands jplephem a view of the
single subinterval containing the epoch, with `jalpha` at its start and `tdb2` the offset into
it, so jplephem's Chebyshev code runs on an exact argument. For the SPK, jplephem splits
`tdb + tdb2` itself; the script passes a whole Julian day plus the fraction.

Columns: tdb_j2000_s, geocentric Sun x y z (m), Moon x y z (m), Sun vx vy vz (m/s),
Moon vx vy vz (m/s), ICRF/J2000 axes. Epochs: the NESC epoch (UTC 2007-11-20 00:00:00 as TT,
used as TDB) and every 2 h of the 8 h after it, record and subinterval boundaries, and a spread
across the window. Run from the repository root: python3 scripts/check_ephemeris_jplephem.py
"""

import importlib.metadata
import os
import sys

import numpy as np

import de405
import de421
from jplephem import ephem as jephem

S_PER_DAY = 86400.0
JD_J2000 = 2451545.0


def seconds_since_j2000(y, mo, d, h=0, mi=0, s=0.0):
    a = (14 - mo) // 12
    yy = y + 4800 - a
    mm = mo + 12 * a - 3
    jdn = d + (153 * mm + 2) // 5 + 365 * yy + yy // 4 - yy // 100 + yy // 400 - 32045
    return (jdn - 0.5 - JD_J2000) * S_PER_DAY + h * 3600.0 + mi * 60.0 + s


NESC_TT = seconds_since_j2000(2007, 11, 20) + 32.0 + 32.184


def epochs(y0, y1):
    t0 = seconds_since_j2000(y0, 1, 1)
    t1 = seconds_since_j2000(y1, 1, 1)
    ts = [NESC_TT + k * 7200.0 for k in range(5)]  # 0, 2, 4, 6, 8 h
    ts += [NESC_TT + 28800.0 - 0.03125, NESC_TT + 1234.5678]
    rng = np.random.default_rng(405)
    ts += list(t0 + (t1 - t0) * np.sort(rng.random(24)))
    # Exactly on a record boundary (JD 2454416.5 starts a 32-day record) and on a Moon
    # subinterval boundary 4 days later, and just before them.
    for jd in (2454416.5, 2454420.5):
        b = (jd - JD_J2000) * S_PER_DAY
        ts += [b, b - 1e-3]
    ts += [t0 + 1.0, t1 - 1.0]
    return [float(t) for t in ts]


class SubintervalEphemeris:
    """jplephem's Ephemeris restricted to one subinterval so its time argument is exact."""

    def __init__(self, module):
        self.full = jephem.Ephemeris(module)

    def state(self, name, t_s):
        e = self.full
        arr = e.load(name)
        n_sets = arr.shape[0]
        days_per_set = (e.jomega - e.jalpha) / n_sets
        set_s = days_per_set * S_PER_DAY
        alpha_s = (e.jalpha - JD_J2000) * S_PER_DAY
        index = int((t_s - alpha_s) // set_s)
        start_s = alpha_s + index * set_s
        view = jephem.Ephemeris.__new__(jephem.Ephemeris)
        view.__dict__.update(e.__dict__)
        view.sets = {name: arr[index : index + 1]}
        view.jalpha = e.jalpha + index * days_per_set
        view.jomega = view.jalpha + days_per_set
        pos, vel = view.position_and_velocity(name, view.jalpha, (t_s - start_s) / S_PER_DAY)
        return pos[:, 0], vel[:, 0]

    def geocentric(self, t_s):
        sun_p, sun_v = self.state("sun", t_s)
        emb_p, emb_v = self.state("earthmoon", t_s)
        moon_p, moon_v = self.state("moon", t_s)
        share = 1.0 / (1.0 + self.full.EMRAT)
        earth_p, earth_v = emb_p - moon_p * share, emb_v - moon_v * share
        return sun_p - earth_p, moon_p, sun_v - earth_v, moon_v

    def geocentric_plain(self, t_s):
        """jplephem's own call with (JD_J2000, t/86400): shows the cost of its time sum."""
        e = self.full
        tdb2 = t_s / S_PER_DAY
        sun = e.position("sun", JD_J2000, tdb2)[:, 0]
        emb = e.position("earthmoon", JD_J2000, tdb2)[:, 0]
        moon = e.position("moon", JD_J2000, tdb2)[:, 0]
        return sun - (emb - moon / (1.0 + e.EMRAT)), moon


def spk_geocentric(kernel, t_s):
    days = np.floor(t_s / S_PER_DAY)
    tdb = JD_J2000 + days
    tdb2 = (t_s - days * S_PER_DAY) / S_PER_DAY

    def seg(c, t):
        p, v = kernel[c, t].compute_and_differentiate(tdb, tdb2)
        return p, v

    sun_p, sun_v = seg(0, 10)
    emb_p, emb_v = seg(0, 3)
    em_p, em_v = seg(3, 399)  # EMB -> Earth
    mm_p, mm_v = seg(3, 301)  # EMB -> Moon
    earth_p, earth_v = emb_p + em_p, emb_v + em_v
    return sun_p - earth_p, mm_p - em_p, sun_v - earth_v, mm_v - em_v


def write_csv(path, header_lines, rows):
    with open(path, "w") as f:
        for line in header_lines:
            f.write(f"# {line}\n")
        f.write(
            "tdb_j2000_s,sun_x_m,sun_y_m,sun_z_m,moon_x_m,moon_y_m,moon_z_m,"
            "sun_vx_m_s,sun_vy_m_s,sun_vz_m_s,moon_vx_m_s,moon_vy_m_s,moon_vz_m_s\n"
        )
        for row in rows:
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    print(f"wrote {path} ({len(rows)} epochs)")


def to_si(sun_p, moon_p, sun_v, moon_v):
    k, kv = 1000.0, 1000.0 / S_PER_DAY
    return list(sun_p * k) + list(moon_p * k) + list(sun_v * kv) + list(moon_v * kv)


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = os.path.join(root, "tests", "data")
    jv = importlib.metadata.version("jplephem")

    # DE405 via jplephem's reader of the de405 package arrays.
    e405 = SubintervalEphemeris(de405)
    rows, worst_plain = [], [0.0, 0.0]
    for t in epochs(1990, 2060):
        s = e405.geocentric(t)
        rows.append([t] + to_si(*s))
        sp, mp = e405.geocentric_plain(t)
        worst_plain[0] = max(worst_plain[0], np.abs(sp - s[0]).max() * 1000.0)
        worst_plain[1] = max(worst_plain[1], np.abs(mp - s[1]).max() * 1000.0)
    write_csv(
        os.path.join(out, "ephemeris_jplephem_de405.csv"),
        [
            f"DE405 geocentric Sun and Moon, jplephem {jv} (jplephem.ephem.Ephemeris on the de405 "
            f"{importlib.metadata.version('de405')} package arrays), exact per-subinterval time argument",
            "generated by scripts/check_ephemeris_jplephem.py; ICRF/J2000 axes; m and m/s",
        ],
        rows,
    )
    print(
        f"  jplephem's plain (JD, tdb2) call differs from the exact-argument one by up to "
        f"{worst_plain[0]:.2e} m (Sun), {worst_plain[1]:.2e} m (Moon): its time rounding"
    )

    # DE421: JPL's SPK kernel via jplephem.spk, and the de421 package arrays via jplephem.ephem.
    try:
        import skyfield_data
        from jplephem.spk import SPK
    except ImportError:
        print("skyfield-data not installed (pip install skyfield-data): DE421 SPK check skipped")
        return 0
    bsp = os.path.join(os.path.dirname(skyfield_data.__file__), "data", "de421.bsp")
    kernel = SPK.open(bsp)
    e421 = SubintervalEphemeris(de421)
    rows, worst = [], [0.0, 0.0, 0.0, 0.0]
    for t in epochs(1990, 2050):
        s = spk_geocentric(kernel, t)
        rows.append([t] + to_si(*s))
        n = e421.geocentric(t)
        for i in range(4):
            worst[i] = max(worst[i], np.abs(n[i] - s[i]).max() * (1000.0 if i < 2 else 1000.0 / S_PER_DAY))
    write_csv(
        os.path.join(out, "ephemeris_jplephem_de421.csv"),
        [
            f"DE421 geocentric Sun and Moon, jplephem {jv} jplephem.spk on JPL's de421.bsp "
            f"(PyPI skyfield-data {importlib.metadata.version('skyfield-data')})",
            "generated by scripts/check_ephemeris_jplephem.py; ICRF/J2000 axes; m and m/s",
        ],
        rows,
    )
    print(
        "  de421 package arrays vs JPL de421.bsp: max |d| Sun %.2e m, Moon %.2e m, "
        "Sun vel %.2e m/s, Moon vel %.2e m/s" % tuple(worst)
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
