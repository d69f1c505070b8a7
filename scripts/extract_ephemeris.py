#!/usr/bin/env python3
"""Extract the Sun, Earth-Moon barycentre and Moon Chebyshev records of a JPL Development
Ephemeris (DE405 or DE421) for a time window into the compact binary file the project ships.

Usage:
    python3 scripts/extract_ephemeris.py                  # both default files
    python3 scripts/extract_ephemeris.py de405 1990 2060  # one file, window in calendar years

Writes data/<name>_<y0>_<y1>.bin (e.g. data/de405_1990_2060.bin) and prints its size and a
checksum. The output is deterministic: running the script again gives the same bytes.

Provenance (data/ README)
-------------------------
* The coefficients are JPL's: DE405 (Standish 1998, JPL IOM 312.F-98-048) and DE421 (Folkner,
  Williams, Boggs 2009, IPN Progress Report 42-178), unchanged. The JPL ephemerides are public.
* They are read from the PyPI packages ``de405`` (version 1997.1) and ``de421`` (version 2008.1),
  by Brandon Rhodes, which ship JPL's Chebyshev arrays as NumPy ``.npy`` files (one file per body,
  shape (n_subintervals_total, 3, n_coefficients), kilometres, argument TDB Julian date) and JPL's
  header constants as ``constants.npy`` (name/value pairs: AU, EMRAT, GMS, GMB, ...).
* Only the Sun (barycentric), the Earth-Moon barycentre (barycentric) and the Moon (geocentric)
  are kept, for whole 32-day JPL records covering the requested window. The package name and
  version, the source ephemeris and the window are written into the file header.
* The NESC reference simulation (JEOD) used DE405; DE421 is shipped for comparison only, for
  1990-2050: up to 2050.0 the de421 package arrays equal JPL's de421.bsp kernel to < 1e-4 m, after
  it they drift from it (5 cm for the Sun by 2053), so the later years are left out.

Binary format, version 1 (all integers u32, all reals f64, little-endian)
-------------------------------------------------------------------------
Header, 512 bytes:

    offset  size  field
         0     8  magic  b"SXDEPH\\x00\\x01"
         8     4  format version (= 1)
        12     4  header length in bytes (= 512): records start here
        16    16  source name, ASCII, NUL-padded (e.g. "DE405")
        32   160  provenance, ASCII, NUL-padded (package name and version, JPL reference)
       192     8  window start, TDB Julian date (start of the first record)
       200     8  window end, TDB Julian date (end of the last record)
       208     8  record length, days (32 for DE405/DE421)
       216     4  number of records N
       220     4  f64 values per record L (= 2 + sum over bodies of 3 * n_coef * n_sub)
       224    36  three body descriptors, in the order Sun, EMB, Moon, each
                  (u32 n_coef, u32 n_sub, u32 offset of the body's first coefficient within
                  the record, in f64 units)
       260     4  zero padding
       264     8  AU, km                                   (ephemeris constant AU)
       272     8  Earth/Moon mass ratio                     (EMRAT)
       280     8  GM Sun, au^3/day^2                        (GMS)
       288     8  GM Earth + Moon, au^3/day^2               (GMB)
       296     8  speed of light, km/s                      (CLIGHT)
       304     8  ephemeris number                          (DENUM)
       312     8  u64 FNV-1a 64-bit hash of all record bytes (offset 512 to the end)
       320   192  zero padding

Then N records of L f64 each. A record is
    [jd_start, jd_end, Sun block, EMB block, Moon block]
and each body block is n_sub subintervals (equal lengths, in time order), each of 3 axes
(x, y, z), each of n_coef Chebyshev coefficients (degree 0 first), in kilometres. Within a
subinterval of length h starting at t0 the position is sum_k c_k T_k(2 (t - t0)/h - 1).
Axes: ICRF (the DE405/DE421 frame, aligned with J2000 to the few-milliarcsecond level). The
Sun and EMB are relative to the solar-system barycentre, the Moon relative to the Earth.
The file is read by `src/environment/ephemeris.rs` (`Ephemeris::load`).
"""

import importlib
import importlib.metadata
import os
import struct
import sys

import numpy as np

MAGIC = b"SXDEPH\x00\x01"
VERSION = 1
HEADER_LEN = 512
BODIES = (("sun", "Sun"), ("earthmoon", "EMB"), ("moon", "Moon"))
JPL_REFERENCES = {
    "de405": "Standish 1998 JPL IOM 312.F-98-048",
    "de421": "Folkner et al. 2009 IPN PR 42-178",
}


def fnv1a64(data: bytes) -> int:
    """FNV-1a 64-bit hash (the same function the Rust reader checks)."""
    h = 0xCBF29CE484222325
    prime = 0x100000001B3
    mask = 0xFFFFFFFFFFFFFFFF
    for b in data:
        h ^= b
        h = (h * prime) & mask
    return h


def jd_of_year(year: int) -> float:
    """Julian date of year-01-01 00:00 (proleptic Gregorian), in the date's own scale."""
    y, m, d = year, 1, 1
    a = (14 - m) // 12
    yy = y + 4800 - a
    mm = m + 12 * a - 3
    jdn = d + (153 * mm + 2) // 5 + 365 * yy + yy // 4 - yy // 100 + yy // 400 - 32045
    return jdn - 0.5


def extract(name: str, year0: int, year1: int, out_dir: str) -> str:
    pkg = importlib.import_module(name)
    pkg_dir = os.path.dirname(pkg.__file__)
    version = importlib.metadata.version(name)
    consts = {k.decode("ascii"): float(v) for k, v in np.load(os.path.join(pkg_dir, "constants.npy"))}
    jalpha, jomega, jdelta = consts["jalpha"], consts["jomega"], consts["jdelta"]

    jd0, jd1 = jd_of_year(year0), jd_of_year(year1)
    first = int(np.floor((jd0 - jalpha) / jdelta))
    last_excl = int(np.ceil((jd1 - jalpha) / jdelta))
    total_records = int(round((jomega - jalpha) / jdelta))
    if first < 0 or last_excl > total_records:
        avail = (jalpha, jomega)
        raise SystemExit(f"{name}: window {year0}-{year1} outside the ephemeris span JD {avail}")
    n_rec = last_excl - first

    blocks = []
    descriptors = []
    offset = 2
    for fname, _label in BODIES:
        arr = np.load(os.path.join(pkg_dir, f"jpl-{fname}.npy"))
        n_sets, axes, n_coef = arr.shape
        assert axes == 3
        n_sub = n_sets // total_records
        assert n_sub * total_records == n_sets, (fname, n_sets, total_records)
        sub = arr[first * n_sub : last_excl * n_sub].reshape(n_rec, n_sub * 3 * n_coef)
        blocks.append(sub)
        descriptors.append((n_coef, n_sub, offset))
        offset += n_sub * 3 * n_coef
    rec_len = offset

    starts = jalpha + jdelta * np.arange(first, last_excl, dtype=np.float64)
    ends = starts + jdelta
    records = np.concatenate([starts[:, None], ends[:, None]] + blocks, axis=1)
    assert records.shape == (n_rec, rec_len)
    body = records.astype("<f8").tobytes()

    source = name.upper().encode("ascii")
    prov = (
        f"JPL {name.upper()} ({JPL_REFERENCES.get(name, 'JPL')}); coefficients unchanged, "
        f"from PyPI package {name} {version} (jplephem .npy format); Sun, EMB, Moon only"
    ).encode("ascii")
    assert len(source) <= 16 and len(prov) <= 160, len(prov)

    hdr = bytearray(HEADER_LEN)
    hdr[0:8] = MAGIC
    struct.pack_into("<II", hdr, 8, VERSION, HEADER_LEN)
    hdr[16 : 16 + len(source)] = source
    hdr[32 : 32 + len(prov)] = prov
    struct.pack_into("<dddII", hdr, 192, starts[0], ends[-1], jdelta, n_rec, rec_len)
    for i, (n_coef, n_sub, off) in enumerate(descriptors):
        struct.pack_into("<III", hdr, 224 + 12 * i, n_coef, n_sub, off)
    struct.pack_into(
        "<dddddd",
        hdr,
        264,
        consts["AU"],
        consts["EMRAT"],
        consts["GMS"],
        consts["GMB"],
        consts["CLIGHT"],
        consts["DENUM"],
    )
    struct.pack_into("<Q", hdr, 312, fnv1a64(body))

    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, f"{name}_{year0}_{year1}.bin")
    with open(path, "wb") as f:
        f.write(bytes(hdr))
        f.write(body)
    print(
        f"{path}: {name} {version}, JD {starts[0]} .. {ends[-1]} ({n_rec} records of "
        f"{jdelta:g} d, {rec_len} f64 each), bodies (n_coef, n_sub, offset) {descriptors}, "
        f"{os.path.getsize(path)} bytes"
    )
    return path


def main(argv):
    here = os.path.dirname(os.path.abspath(__file__))
    out_dir = os.path.join(os.path.dirname(here), "data")
    if len(argv) == 4:
        extract(argv[1], int(argv[2]), int(argv[3]), out_dir)
    elif len(argv) == 1:
        extract("de405", 1990, 2060, out_dir)
        # The de421 package spans 1900-2053-10-09, but after 2050.0 its arrays depart from
        # JPL's de421.bsp by up to 5 cm (Sun) / 8 cm (EMB), so only 1990-2050 is shipped (see
        # scripts/check_ephemeris_jplephem.py).
        extract("de421", 1990, 2050, out_dir)
    else:
        raise SystemExit(__doc__.split("\n\n")[1])


if __name__ == "__main__":
    main(sys.argv)
