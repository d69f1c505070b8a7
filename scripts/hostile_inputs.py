#!/usr/bin/env python3
"""Hostile and careless inputs against the CLI and the two FMUs (issue 19), one process per
attempt with a time limit, classified as

    clean   refused with an error that says why (CLI: exit 1 and `sixdof: error: ...`; FMU:
            fmi2Error/fmi2Warning with a logged reason), or accepted when the input is valid
    silent  accepted (exit 0 / fmi2OK) although the input is invalid, or a wrong result
    crash   a signal, a panic or an abort
    hang    still running after the time limit (or memory beyond it)

    python3 scripts/hostile_inputs.py [--sixdof target/release/sixdof] [--fmu-dir target/fmu]

Prints one line per attempt and the table (tried / clean / silent / crash / hang) per family.
"""

import argparse
import os
import resource
import struct
import subprocess
import sys
import tempfile

LIMIT_S = 20
MEMORY = 4 << 30


def limits():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def run(cmd, timeout=LIMIT_S, stdin=None):
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, preexec_fn=limits, stdin=stdin)
    except subprocess.TimeoutExpired:
        return "hang", ""
    err = p.stderr
    if p.returncode < 0 or p.returncode >= 128 or "panicked" in err or "memory allocation" in err:
        return "crash", err.strip().splitlines()[-1:] or [""]
    return p.returncode, err


def cli_attempts(sixdof, tmp):
    def out(name):
        return os.path.join(tmp, name)

    good = os.path.join(tmp, "good.toml")
    subprocess.run([sixdof, "show", "2"], stdout=open(good, "w"), check=True)
    text = open(good).read()

    def scenario(name, edit):
        p = out(name)
        with open(p, "w") as f:
            f.write(edit(text))
        return p

    fifo = out("fifo.toml")
    os.mkfifo(fifo)
    gfc_dir = out("data")
    os.makedirs(gfc_dir)
    gem = open(os.path.join(os.path.dirname(__file__), "..", "data", "earth_GEMT1.gfc")).read()
    head = gem[: gem.index("end_of_head")]
    lines = gem.splitlines(keepends=True)
    fields = {
        "cut mid-number": gem[:-6],
        "header alone": head + "end_of_head\n",
        "C20 missing": "".join(l for l in lines if not l.startswith("gfc    2    0")),
        "coefficient 1e300": gem.replace("+9.57237510000E-07", "1e300"),
        "max_degree 1e6": head.replace("max_degree                36", "max_degree 1000000") + "end_of_head\n",
        "max_degree 1e9": head.replace("max_degree                36", "max_degree 1000000000") + "end_of_head\n",
    }
    a = []
    valid = ["run", "--case", "2", "--duration", "600", "--quiet"]
    a.append(("output", "--out /dev/full", valid + ["--out", "/dev/full"], "error"))
    a.append(("output", "--out a directory", valid + ["--out", tmp], "error"))
    a.append(("output", "--out the scenario file", ["run", "--scenario", good, "--out", good], "error"))
    a.append(("output", "--out a valid file", valid + ["--out", out("ok.csv")], "ok"))
    a.append(("output", "--out /dev/stdout", valid + ["--out", "/dev/stdout"], "ok"))
    for d in ["1e12", "1e300", "inf", "nan", "-1"]:
        a.append(("bounds", f"--duration {d}", ["run", "--case", "2", "--out", out("d.csv"), "--duration", d], "error"))
    for h in ["1e-9", "0", "-0.03125", "1e-320", "nan", "0.07"]:
        a.append(("bounds", f"--step {h}", ["run", "--case", "2", "--out", out("s.csv"), "--step", h], "error"))
    for key, val in [("output_interval_s", "1e-320"), ("output_interval_s", "0.001"), ("duration_s", "1e15")]:
        p = scenario(f"{key}-{val}.toml", lambda t: t.replace("[run]\n", f"[run]\n{key} = {val}\n") if "[run]" in t else t + f"\n[run]\n{key} = {val}\n")
        a.append(("bounds", f"{key} = {val}", ["run", "--scenario", p, "--out", out("o.csv")], "error"))
    for src in ["/dev/zero", "/dev/urandom", fifo, tmp, "/proc/self/mem"]:
        a.append(("files", f"--scenario {src}", ["run", "--scenario", src, "--out", out("f.csv")], "error"))
    a.append(("files", "--compare /dev/zero", valid + ["--out", out("c.csv"), "--compare", "/dev/zero"], "error"))
    # The edited GEM-T1 file must be the one the run reads: case 3B's scenario with
    # `field = "earth_GEMT1.gfc"` (case 3B itself reads GGM05C, so an edited GEM-T1 beside it
    # was refused only because GGM05C was missing from the folder). The valid copy is the
    # control.
    text_3b = subprocess.run([sixdof, "show", "3B"], capture_output=True, text=True, check=True).stdout
    assert '"earth_GGM05C.gfc"' in text_3b
    gem_toml = out("3B-gemt1.toml")
    with open(gem_toml, "w") as f:
        f.write(text_3b.replace('"earth_GGM05C.gfc"', '"earth_GEMT1.gfc"'))
    fields = {"valid copy": gem, **fields}
    for name, body in fields.items():
        d = os.path.join(gfc_dir, name.replace(" ", "_"))
        os.makedirs(d)
        with open(os.path.join(d, "earth_GEMT1.gfc"), "w") as f:
            f.write(body)
        expect = "ok" if name == "valid copy" else "error"
        a.append(("gravity file", name, ["--data-dir", d, "run", "--scenario", gem_toml, "--duration", "600", "--quiet", "--out", out("g.csv")], expect))
    a += ephemeris_attempts(out)
    for key, val in [("ap", "1e308"), ("ap", "-1"), ("f107", "-1"), ("f107_avg", "300"), ("f107", "nan")]:
        p = scenario(f"met-{key}-{val}.toml", lambda t: t + f'\n[atmosphere]\nmodel = "met"\n{key} = {val}\n')
        a.append(("MET inputs", f"{key} = {val}", ["run", "--scenario", p, "--out", out("m.csv"), "--duration", "600"], "error"))
    return a


def fnv1a64(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def ephemeris_attempts(out):
    """Edited compact ephemeris and libration files (issue 19: the header inside the checksum),
    each alone in a data folder with what its case needs; the unedited copy is the control."""
    data = os.path.join(os.path.dirname(__file__), "..", "data")
    de405 = open(os.path.join(data, "de405_1990_2060.bin"), "rb").read()
    lib = open(os.path.join(data, "de421_librations_2024_2031.bin"), "rb").read()

    def f64(b, off, v):
        b = bytearray(b)
        struct.pack_into("<d", b, off, v)
        return bytes(b)

    def version1(b):
        # A genuine version-1 file: version field 1, the hash of the records only.
        b = bytearray(b)
        struct.pack_into("<I", b, 8, 1)
        struct.pack_into("<Q", b, 312, fnv1a64(b[512:]))
        return bytes(b)

    (start, end) = struct.unpack_from("<dd", de405, 192)
    eph = {
        "valid copy": de405,
        "EMRAT edited, old checksum": f64(de405, 272, 81.3006),
        "AU edited, old checksum": f64(de405, 264, 149597870.7),
        "GMB edited, old checksum": f64(de405, 288, struct.unpack_from("<d", de405, 288)[0] * 1.000001),
        "window moved, old checksum": f64(f64(de405, 192, start + 32.0), 200, end + 32.0),
        "provenance edited": de405[:40] + b"X" + de405[41:],
        "version 1 (old format)": version1(de405),
        "records cut": de405[:-8],
    }
    a = []
    for name, body in eph.items():
        d = out("eph_" + name.replace(" ", "_").replace(",", ""))
        os.makedirs(d)
        with open(os.path.join(d, "de405_1990_2060.bin"), "wb") as f:
            f.write(body)
        expect = "ok" if name == "valid copy" else "error"
        args = ["--data-dir", d, "run", "--case", "4", "--duration", "600", "--quiet", "--out", out("e.csv")]
        a.append(("ephemeris", name, args, expect))
    librations = {
        "valid copy": lib,
        "DENUM edited, old checksum": f64(lib, 264, 440.0),
        "version 1 (old format)": version1(lib),
    }
    grail = open(os.path.join(data, "moon_GRAIL150.gfc"), "rb").read()
    for name, body in librations.items():
        d = out("lib_" + name.replace(" ", "_").replace(",", ""))
        os.makedirs(d)
        with open(os.path.join(d, "de421_librations_2024_2031.bin"), "wb") as f:
            f.write(body)
        with open(os.path.join(d, "moon_GRAIL150.gfc"), "wb") as f:
            f.write(grail)
        expect = "ok" if name == "valid copy" else "error"
        args = ["--data-dir", d, "run", "--case", "CC04", "--duration", "600", "--quiet", "--out", out("l.csv")]
        a.append(("librations", name, args, expect))
    return a


FMU_SCRIPT = r"""
import sys, json, struct
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave
fmu, kind, arg = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier=md.coSimulation.modelIdentifier, instanceName="h")
s.instantiate()
s.setupExperiment(startTime=0.0)
def init(case="2"):
    s.enterInitializationMode()
    if "case" in vr:
        s.setString([vr["case"]], [case])
    s.exitInitializationMode()
try:
    if kind == "dostep":
        init(); s.doStep(0.0, arg)
    elif kind == "param":
        s.enterInitializationMode(); s.setReal([vr[arg[0]]], [arg[1]]); s.exitInitializationMode(); s.doStep(0.0, 60.0)
    elif kind == "scenarioFile":
        s.setString([vr["scenarioFile"]], [arg])
        init(); s.doStep(0.0, 60.0)
    elif kind == "flip":
        init(); s.doStep(0.0, 60.0)
        st = s.serializeFMUstate(s.getFMUstate())
        b = bytearray(st); b[arg * len(b) // 300] ^= 1 << (arg % 8)
        s2 = s.deSerializeFMUstate(bytes(b)); s.setFMUstate(s2); s.doStep(60.0, 60.0)
    elif kind == "donor":
        init("3B"); st = s.serializeFMUstate(s.getFMUstate())
        t = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier="SixDof", instanceName="t")
        t.instantiate(); t.setupExperiment(startTime=0.0); t.enterInitializationMode(); t.setString([vr["case"]], ["9D"]); t.exitInitializationMode()
        t.setFMUstate(t.deSerializeFMUstate(st))
    elif kind == "controller":
        init(); names = ["q_eiToBody_s","q_eiToBody_x","q_eiToBody_y","q_eiToBody_z","bodyAngularVelocityWrtEi_rad_s_Roll","bodyAngularVelocityWrtEi_rad_s_Pitch","bodyAngularVelocityWrtEi_rad_s_Yaw","eiPosition_m_X","eiPosition_m_Y","eiPosition_m_Z","eiVelocity_m_s_X","eiVelocity_m_s_Y","eiVelocity_m_s_Z"]
        s.setReal([vr[n] for n in names], arg)
        status = s.fmi2DoStep(s.component, 0.0, 1.0, 1)
        # Builds before issue 19 have no validity output: there "valid" is a non-zero error.
        if "measurementsValid" in vr:
            ok = s.getBoolean([vr["measurementsValid"]])[0]
        else:
            ok = s.getReal([vr["pointingError_deg"]])[0] != 0.0
        print("STATUS", status, "VALID", ok)
        sys.exit(0 if (status == 1 and not ok) or (status == 0 and ok) else 3)
    print("OK")
except Exception as e:
    print("ERROR", e)
    sys.exit(1)
"""


def fmu_attempts(fmu_dir, tmp):
    dyn = os.path.join(fmu_dir, "SixDof.fmu")
    ctl = os.path.join(fmu_dir, "GncController.fmu")
    fifo = os.path.join(tmp, "fmu-fifo.toml")
    os.mkfifo(fifo)
    a = []
    for h in [1e9, 1e12, 1e-9, -1.0, 0.0, float("nan")]:
        a.append(("FMU bounds", f"fmi2DoStep(0, {h})", (dyn, "dostep", h), "error"))
    for v in [1e-9, 0.0, -1.0, 1e-320]:
        a.append(("FMU bounds", f"integrationStep_s = {v}", (dyn, "param", ["integrationStep_s", v]), "error"))
    a.append(("FMU bounds", "initialPositionEi_m_X = 1", (dyn, "param", ["initialPositionEi_m_X", 1.0]), "ok-or-error"))
    for f in ["/dev/zero", fifo, tmp, "/nonexistent"]:
        a.append(("FMU files", f"scenarioFile = {f}", (dyn, "scenarioFile", f), "error"))
    for k in range(0, 300, 10):
        a.append(("FMU state", f"bit flip {k}", (dyn, "flip", k), "error"))
    a.append(("FMU state", "state of case 3B into a 9D instance", (dyn, "donor", 0), "error"))
    sc_r, sc_v = [-4292653.41, 955168.47, 5139356.57], [109.649663, -7527.72649, 1484.521489]
    for name, inputs in [
        ("zero quaternion", [0, 0, 0, 0, 0, 0, 0] + sc_r + sc_v),
        ("zero position", [1, 0, 0, 0, 0, 0, 0, 0, 0, 0] + sc_v),
        ("r parallel to v", [1, 0, 0, 0, 0, 0, 0] + sc_r + [x * 1e-3 for x in sc_r]),
        ("valid inputs", [1, 0, 0, 0, 0, 0, 0] + sc_r + sc_v),
    ]:
        a.append(("controller", name, (ctl, "controller", inputs), "controller"))
    return a


def classify_cli(sixdof, attempt):
    _, _, args, expect = attempt
    r = run([sixdof] + args, stdin=subprocess.DEVNULL)
    code, err = r
    if code in ("hang", "crash"):
        return code, err
    if expect == "ok":
        return ("clean" if code == 0 else "silent"), err
    # exit 1 with the CLI's one-line error, or 2 with clap's usage error (e.g. `--step -1`).
    said_why = (code == 1 and "sixdof: error:" in err) or (code == 2 and "error:" in err)
    return ("clean" if said_why else "silent"), err


def classify_fmu(attempt):
    _, _, (fmu, kind, arg), expect = attempt
    import json
    r = run([sys.executable, "-c", FMU_SCRIPT, fmu, kind, json.dumps(arg)])
    code, err = r
    if code in ("hang", "crash"):
        return code, err
    if expect == "controller":
        return ("clean" if code == 0 else "silent"), err
    if expect == "ok-or-error":
        return "clean", err
    return ("clean" if code == 1 else "silent"), err


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--sixdof", default="target/release/sixdof")
    p.add_argument("--fmu-dir", default="target/fmu")
    a = p.parse_args()
    table = {}
    with tempfile.TemporaryDirectory() as tmp:
        results = [(x, classify_cli(a.sixdof, x)) for x in cli_attempts(a.sixdof, tmp)]
        results += [(x, classify_fmu(x)) for x in fmu_attempts(a.fmu_dir, tmp)]
    for (family, what, _, _), (cls, err) in results:
        last = (err if isinstance(err, str) else " ".join(err)).strip().splitlines()[-1:] or [""]
        print(f"{cls:7} {family:13} {what:40} {last[0][:110]}")
        t = table.setdefault(family, {"tried": 0, "clean": 0, "silent": 0, "crash": 0, "hang": 0})
        t["tried"] += 1
        t[cls] += 1
    print(f"\n| family | tried | clean | silent | crash | hang |\n|---|---|---|---|---|---|")
    total = {"tried": 0, "clean": 0, "silent": 0, "crash": 0, "hang": 0}
    for fam, t in table.items():
        print(f"| {fam} | {t['tried']} | {t['clean']} | {t['silent']} | {t['crash']} | {t['hang']} |")
        for k in total:
            total[k] += t[k]
    print(f"| all | {total['tried']} | {total['clean']} | {total['silent']} | {total['crash']} | {total['hang']} |")
    sys.exit(0 if total["silent"] + total["crash"] + total["hang"] == 0 else 1)


if __name__ == "__main__":
    main()
