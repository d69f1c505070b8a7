//! Fuzz harnesses of the input parsers and the FMU state machine (issue 19), shared by the
//! stable-Rust property tests (`tests/fuzz_props.rs`, bounded, run by CI) and the
//! `cargo fuzz` targets (`fuzz/fuzz_targets/*.rs`, libFuzzer, run by hand for minutes).
//!
//! Each harness takes arbitrary bytes. Its first byte chooses between the bytes as they are
//! and a mutation of a valid seed (a case file, a GEM-T1 field cut to degree 4, a two-record
//! ephemeris, a serialized FMU state) driven by the remaining bytes, so both fuzzers reach past
//! the first syntax check. A harness panics only on a property violation: a panic of the code
//! under test, an accepted input that breaks an invariant (non-finite coefficients, a corrupted
//! state accepted, an FMU call that panicked behind the C boundary).
#![allow(dead_code)]

use sixdof::environment::ephemeris::Ephemeris;
use sixdof::environment::gravity::{GravityField, SphericalHarmonicGravity, GEMT1_GFC};
use sixdof::fmi2::instance::{Instance, LogSink, STATE_FORMAT_VERSION};
use sixdof::fmi2::variables;
use sixdof::frames::chebyshev_file;
use sixdof::math::Vec3;
use sixdof::sim::scenario::{Scenario, CASES};
use sixdof::sim::simulation::DataDir;
use std::sync::{Arc, Mutex, OnceLock};

/// The project's data/ (this file is compiled by the tests and, one level down, by fuzz/).
fn data_dir() -> DataDir {
    let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = if here.join("data").is_dir() {
        here
    } else {
        here.parent().expect("fuzz/ lies in the project")
    };
    DataDir(root.join("data"))
}

/// Applies byte edits to `seed`: pairs of (position, value) from `ops`, the value 0 deleting
/// the byte, 1 truncating there, anything else replacing it.
fn mutate(seed: &[u8], ops: &[u8]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for op in ops.chunks(3) {
        if b.is_empty() {
            break;
        }
        let pos = match op {
            [hi, lo, _] => (usize::from(*hi) << 8 | usize::from(*lo)) * b.len() / 65_536,
            _ => break,
        };
        match op[2] {
            0 => {
                b.remove(pos);
            }
            1 => b.truncate(pos),
            v => b[pos] = v,
        }
    }
    b
}

// --- scenario files -------------------------------------------------------------------------

pub fn scenario_toml(data: &[u8]) {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let bytes = if mode % 2 == 0 {
        rest.to_vec()
    } else {
        let Some((&which, ops)) = rest.split_first() else {
            return;
        };
        mutate(CASES[usize::from(which) % CASES.len()].1.as_bytes(), ops)
    };
    let text = String::from_utf8_lossy(&bytes);
    if let Ok(sc) = Scenario::from_toml(&text, "fuzz.toml") {
        // An accepted scenario is valid and survives its own round trip.
        sc.validate()
            .expect("from_toml returned an invalid scenario");
        let back = Scenario::from_toml(&sc.to_toml(), "round trip").expect("round trip parses");
        assert_eq!(
            back.to_toml(),
            sc.to_toml(),
            "round trip changed the scenario"
        );
    }
}

// --- gravity fields -------------------------------------------------------------------------

/// GEM-T1 cut to degree 4 (a complete, valid field of 12 coefficient lines).
fn small_gfc() -> &'static str {
    static S: OnceLock<String> = OnceLock::new();
    S.get_or_init(|| {
        let mut out = String::new();
        for line in GEMT1_GFC.lines() {
            let t: Vec<&str> = line.split_whitespace().collect();
            if t.first() == Some(&"max_degree") {
                out.push_str("max_degree 4\n");
                continue;
            }
            if t.first() == Some(&"gfc") && t[1].parse::<usize>().unwrap() > 4 {
                continue;
            }
            out.push_str(line);
            out.push('\n');
        }
        out
    })
}

pub fn gfc(data: &[u8]) {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let bytes = if mode % 2 == 0 {
        rest.to_vec()
    } else {
        mutate(small_gfc().as_bytes(), rest)
    };
    let text = String::from_utf8_lossy(&bytes);
    let Ok(f) = GravityField::from_gfc_str(&text, "fuzz.gfc") else {
        return;
    };
    // Accepted: a complete triangle of finite, plausible coefficients.
    assert_eq!(f.c.len(), f.max_degree + 1);
    for n in 0..=f.max_degree {
        assert_eq!((f.c[n].len(), f.s[n].len()), (n + 1, n + 1));
        for m in 0..=n {
            let (c, s) = (f.c[n][m], f.s[n][m]);
            assert!(c.is_finite() && s.is_finite());
            if n > 0 {
                assert!(c.abs() <= 1.0 && s.abs() <= 1.0, "({n},{m}) = {c}, {s}");
            }
        }
    }
    assert_eq!(f.c[0][0], 1.0);
    let deg = f.max_degree.min(8);
    let mut g = SphericalHarmonicGravity::new(&f, deg, deg).expect("field of its own degree");
    let a = g.acceleration(&Vec3::new(6.9e6, 1.0e5, -2.0e5));
    if f.gm_m3_s2 < 1e20 && f.radius_m < 1e8 {
        assert!(a.iter().all(|x| x.is_finite()), "{a}");
    }
}

// --- ephemeris files ------------------------------------------------------------------------

/// The first two records of the shipped DE405 file with their header (a valid 64-day file).
fn small_ephemeris() -> &'static [u8] {
    static B: OnceLock<Vec<u8>> = OnceLock::new();
    B.get_or_init(|| {
        let full = std::fs::read(data_dir().file("de405_1990_2060.bin")).unwrap();
        let rec_len = u32::from_le_bytes(full[220..224].try_into().unwrap()) as usize;
        let days = f64::from_le_bytes(full[208..216].try_into().unwrap());
        let start = f64::from_le_bytes(full[192..200].try_into().unwrap());
        let mut b = full[..512 + 2 * rec_len * 8].to_vec();
        b[216..220].copy_from_slice(&2u32.to_le_bytes());
        b[200..208].copy_from_slice(&(start + 2.0 * days).to_le_bytes());
        chebyshev_file::seal(&mut b);
        Ephemeris::from_bytes(&b, "small").expect("the cut file is valid");
        b
    })
}

pub fn ephemeris(data: &[u8]) {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let bytes = match mode % 3 {
        0 => rest.to_vec(),
        // Header edits with the checksum recomputed: the header checks themselves.
        1 => {
            let seed = small_ephemeris();
            let mut b = seed.to_vec();
            for op in rest.chunks(2) {
                if let [pos, v] = op {
                    b[usize::from(*pos) + 192] = *v;
                }
            }
            chebyshev_file::seal(&mut b);
            b
        }
        // Any other edit: the checksum or the record checks must refuse it.
        _ => {
            let b = mutate(small_ephemeris(), rest);
            let changed = b != small_ephemeris();
            let r = Ephemeris::from_bytes(&b, "fuzz.bin");
            if changed && b.len() == small_ephemeris().len() {
                // Format version 2: the checksum covers every byte of the file, header
                // (free text, constants, padding) and records alike, so any edit of the same
                // length is refused.
                let diff: Vec<usize> = (0..b.len())
                    .filter(|&i| b[i] != small_ephemeris()[i])
                    .collect();
                assert!(r.is_err(), "bytes {diff:?} changed and accepted");
            }
            return;
        }
    };
    let Ok(e) = Ephemeris::from_bytes(&bytes, "fuzz.bin") else {
        return;
    };
    let (t0, t1) = e.window_tdb_j2000_s();
    for t in [t0, 0.5 * (t0 + t1), t1] {
        if let Ok(sm) = e.geocentric_sun_moon_j2000(t) {
            let _ = sm.sun_pos_m.norm() + sm.moon_pos_m.norm();
        }
    }
    let _ = e.geocentric_sun_moon_j2000(t1 + 1.0);
}

// --- FMU states and call sequences ----------------------------------------------------------

type Log = Arc<Mutex<Vec<String>>>;

/// A live instance behind the real C-boundary wrapper (`fmi2_export::ffi`), with its log.
struct Fmu {
    c: fmi_sys::fmi2::fmi2Component,
    log: Log,
}

impl Fmu {
    fn new() -> Self {
        let log: Log = Arc::new(Mutex::new(Vec::new()));
        let l2 = Arc::clone(&log);
        let sink: LogSink = Box::new(move |_, _, m: &str| {
            let mut v = l2.lock().unwrap();
            if v.len() < 1000 {
                v.push(m.to_string());
            }
        });
        let inst = Instance::new("fuzz", data_dir(), false, sink);
        Fmu {
            c: Box::into_raw(Box::new(inst)) as fmi_sys::fmi2::fmi2Component,
            log,
        }
    }

    fn call(
        &mut self,
        name: &'static str,
        f: impl FnOnce(&mut Instance) -> fmi2_export::CallResult<fmi2_export::Status>,
    ) -> i32 {
        unsafe { fmi2_export::ffi::call::<Instance>(self.c, name, f) as i32 }
    }

    fn inst(&mut self) -> &mut Instance {
        unsafe { &mut *(self.c as *mut Instance) }
    }

    /// No call panicked behind the boundary.
    fn assert_no_panic(&self) {
        let log = self.log.lock().unwrap();
        if let Some(m) = log.iter().find(|m| m.contains("internal error (panic")) {
            panic!("an FMU call panicked: {m}");
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2_export::ffi::free_instance::<Instance>(self.c) };
    }
}

/// A serialized state of case 2 after 3 steps of 60 s.
fn valid_state() -> &'static [u8] {
    static B: OnceLock<Vec<u8>> = OnceLock::new();
    B.get_or_init(|| {
        let mut f = Fmu::new();
        assert_eq!(f.call("setup", |i| i.setup_experiment(None, 0.0, None)), 0);
        assert_eq!(f.call("enter", |i| i.enter_initialization_mode()), 0);
        assert_eq!(f.call("exit", |i| i.exit_initialization_mode()), 0);
        for k in 0..3 {
            assert_eq!(f.call("step", |i| i.do_step(60.0 * k as f64, 60.0)), 0);
        }
        let st = f.inst().get_state("get").unwrap();
        Instance::serialize_state(&st)
    })
}

/// Deserializes (and, when accepted, sets and steps) a state: raw bytes, a byte-mutated valid
/// state (which must be refused: the checksum) or a JSON-level edit re-sealed (which the
/// consistency checks must handle without panicking).
pub fn fmu_state(data: &[u8]) {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let seed = valid_state();
    let bytes = match mode % 3 {
        0 => rest.to_vec(),
        1 => {
            let b = mutate(seed, rest);
            let trailing_pad = b.len() >= seed.len() && b[..seed.len()] == *seed;
            let mut f = Fmu::new();
            let r = f.inst().deserialize_state(&b);
            if b != seed && !trailing_pad {
                assert!(r.is_err(), "a corrupted state was accepted");
            }
            return;
        }
        _ => {
            let payload =
                fmi2_export::state::open(seed, variables::guid(), STATE_FORMAT_VERSION).unwrap();
            let edited = mutate(payload, rest);
            fmi2_export::state::seal(variables::guid(), STATE_FORMAT_VERSION, &edited)
        }
    };
    let mut f = Fmu::new();
    let Ok(st) = f.inst().deserialize_state(&bytes) else {
        return;
    };
    if f.call("set", |i| i.set_state(&st)) == 0 {
        let t = f.inst().current_time();
        f.call("step", |i| i.do_step(t, 60.0));
        let mut out = [0.0; 3];
        f.call("get", |i| i.get_real(&[1000, 1001, 1002], &mut out));
    }
    f.assert_no_panic();
}

/// Values a fuzzed real takes.
const REALS: [f64; 16] = [
    0.0,
    1.0,
    -1.0,
    0.03125,
    0.1,
    60.0,
    1e9,
    1e-9,
    1e-320,
    f64::NAN,
    f64::INFINITY,
    -60.0,
    7.0e6,
    400_000.0,
    1e300,
    0.5,
];
const CASE_NAMES: [&str; 6] = ["2", "9D", "6B", "FULL", "nope", "closed-loop"];
const FILES: [&str; 4] = ["", "/dev/zero", "/nonexistent.toml", "/tmp"];

/// A sequence of FMI calls decoded from the bytes (two bytes per call) against one instance:
/// every call returns (bounded work), none panics behind the C boundary.
pub fn fmi_calls(data: &[u8]) {
    let vars = variables::variables();
    let mut f = Fmu::new();
    let mut states = Vec::new();
    let Some((&prefix, data)) = data.split_first() else {
        return;
    };
    // Most sequences start from a running instance (a valid case), so that stepping and the
    // FMU state functions are reached, not only the phase checks.
    if prefix % 4 != 0 {
        let case = ["2", "9D", "6B"][usize::from(prefix) % 3];
        f.call("fmi2SetupExperiment", |i| {
            i.setup_experiment(None, 0.0, None)
        });
        f.call("fmi2EnterInitializationMode", |i| {
            i.enter_initialization_mode()
        });
        f.call("fmi2SetString", |i| i.set_string(&[1], &[case.to_string()]));
        if prefix % 4 != 1 {
            f.call("fmi2ExitInitializationMode", |i| {
                i.exit_initialization_mode()
            });
        }
    }
    for op in data.chunks(2).take(48) {
        let (a, b) = (op[0], op.get(1).copied().unwrap_or(0));
        let x = REALS[usize::from(b) % REALS.len()];
        let v = &vars[usize::from(b) % vars.len()];
        match a % 16 {
            0 => {
                let stop = (b % 2 == 0).then_some(x);
                f.call("fmi2SetupExperiment", |i| {
                    i.setup_experiment(None, 0.0, stop)
                });
            }
            1 => {
                f.call("fmi2EnterInitializationMode", |i| {
                    i.enter_initialization_mode()
                });
            }
            2 => {
                f.call("fmi2ExitInitializationMode", |i| {
                    i.exit_initialization_mode()
                });
            }
            3 => {
                f.call("fmi2SetReal", |i| i.set_real(&[v.vr], &[x]));
            }
            4 => {
                let n = i32::from(b) - 128;
                f.call("fmi2SetInteger", |i| i.set_integer(&[v.vr], &[n]));
            }
            5 => {
                f.call("fmi2SetBoolean", |i| i.set_boolean(&[v.vr], &[b % 2 == 0]));
            }
            6 => {
                let s = if b % 2 == 0 {
                    (1, CASE_NAMES[usize::from(b / 2) % CASE_NAMES.len()])
                } else {
                    (2, FILES[usize::from(b / 2) % FILES.len()])
                };
                f.call("fmi2SetString", |i| {
                    i.set_string(&[s.0], &[s.1.to_string()])
                });
            }
            7 => {
                let mut out = [0.0; 4];
                let vrs = [1000, 1001, 1010, v.vr];
                f.call("fmi2GetReal", |i| i.get_real(&vrs, &mut out));
            }
            8 | 9 => {
                let t = if b % 4 == 0 {
                    x
                } else {
                    f.inst().current_time()
                };
                let h = REALS[usize::from(b / 4) % REALS.len()];
                f.call("fmi2DoStep", |i| i.do_step(t, h));
            }
            10 => {
                if let Ok(st) = f.inst().get_state("fmi2GetFMUstate") {
                    if states.len() < 4 {
                        states.push(st);
                    }
                }
            }
            11 => {
                if let Some(st) = states.get(usize::from(b) % states.len().max(1)) {
                    let bytes = Instance::serialize_state(st);
                    if let Ok(back) = f.inst().deserialize_state(&bytes) {
                        f.call("fmi2SetFMUstate", |i| i.set_state(&back));
                    }
                }
            }
            12 => {
                if let Some(st) = states.get(usize::from(b) % states.len().max(1)) {
                    f.call("fmi2SetFMUstate", |i| i.set_state(st));
                }
            }
            13 => {
                f.call("fmi2Reset", |i| i.reset());
            }
            14 => {
                f.call("fmi2Terminate", |i| i.terminate());
            }
            _ => {
                let mut s = Vec::new();
                f.call("fmi2GetString", |i| {
                    s = i.get_string(&[1, 2])?;
                    Ok(fmi2_export::Status::Ok)
                });
            }
        }
        f.assert_no_panic();
    }
}
