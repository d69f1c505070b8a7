//! `fmi2DoStep` overhead over the direct library step: the packaged FMU (`target/fmu/SixDof.fmu`,
//! build it first with `cargo run --release -p fmu-build`) loaded with the crate's Rust master
//! ([`sixdof::fmi2::master::Fmu`]) and stepped with communication step = integration step
//! (0.03125 s), against `Simulation::advance_to(t + h)` on the same case.
//!
//! Two measurements:
//! * a paired run printed first: library and FMU advanced over the same stretch of orbit in
//!   alternating 60-s chunks (so load changes on the machine and the orbit-dependent model
//!   costs hit both alike), with the per-step means, the median of the per-chunk differences
//!   and the ratio;
//! * criterion benches of one step each.
//!
//! Run with `cargo bench --bench fmu`. The FMU and this bench must be built from the same
//! sources for the difference to mean anything.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fmi::fmi2::instance::{CoSimulation, InstanceCS};
use sixdof::fmi2::master::{initialize_dynamics, unique_instance_name, Fmu, ScenarioSource};
use sixdof::sim::scenario;
use sixdof::sim::simulation::{DataDir, Simulation};
use std::path::PathBuf;
use std::time::{Duration, Instant};

const CASE: &str = "FULL";

fn fmu_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/fmu/SixDof.fmu")
}

/// An initialised co-simulation instance of `case` (integration step = the case's).
fn instance(fmu: &Fmu, case: &str, stop: f64) -> InstanceCS {
    let name = unique_instance_name("bench");
    let mut inst = fmu.instantiate(&name, false).expect("fmi2Instantiate");
    let source = ScenarioSource::Case(case.into());
    initialize_dynamics(fmu, &mut inst, &name, &source, stop, None, false).expect("initialized");
    inst
}

fn library(case: &str) -> Simulation {
    let sc = scenario::case(case).expect("case");
    Simulation::new(&sc, &DataDir::default_for_cli()).expect("builds")
}

/// Library and FMU over the same `chunks` × 60 s, alternating chunk by chunk.
fn paired(fmu: &Fmu, chunks: usize) {
    let mut sim = library(CASE);
    let h = sim.step_size();
    let dur = sim.scenario().run.duration_s;
    let inst = instance(fmu, CASE, dur);
    let per_chunk = (60.0 / h).round() as usize;
    let (mut lib_t, mut fmu_t) = (Duration::ZERO, Duration::ZERO);
    let mut diffs = Vec::with_capacity(chunks);
    let mut t_fmu = 0.0;
    for _ in 0..chunks {
        let s = Instant::now();
        for _ in 0..per_chunk {
            let t = sim.time_s() + h;
            sim.advance_to(black_box(t)).expect("library step");
        }
        let dl = s.elapsed();
        let s = Instant::now();
        for _ in 0..per_chunk {
            inst.do_step(black_box(t_fmu), h, true).expect("fmi2DoStep");
            t_fmu += h;
        }
        let df = s.elapsed();
        lib_t += dl;
        fmu_t += df;
        diffs.push((df.as_secs_f64() - dl.as_secs_f64()) / per_chunk as f64);
    }
    diffs.sort_by(f64::total_cmp);
    let n = (chunks * per_chunk) as f64;
    let (l, f) = (lib_t.as_secs_f64() / n, fmu_t.as_secs_f64() / n);
    println!(
        "paired, case {CASE}, {chunks} x 60 s alternating chunks, comm step = integration step = {h} s:"
    );
    println!("  library advance_to(t + h): {:8.3} µs/step", l * 1e6);
    println!("  FMU fmi2DoStep(t, h):      {:8.3} µs/step", f * 1e6);
    println!(
        "  overhead: mean {:+.3} µs/step, median of chunk differences {:+.3} µs/step, ratio {:.4}",
        (f - l) * 1e6,
        diffs[chunks / 2] * 1e6,
        f / l
    );
}

fn bench(c: &mut Criterion) {
    let path = fmu_path();
    if !path.exists() {
        eprintln!(
            "{} not found: build it with `cargo run --release -p fmu-build`; skipping",
            path.display()
        );
        return;
    }
    let fmu = Fmu::load(&path).expect("FMU loads");
    paired(&fmu, 60);

    let mut g = c.benchmark_group("step, case FULL, h = 0.03125 s");
    let initial = library(CASE);
    let h = initial.step_size();
    let end = initial.scenario().run.duration_s;
    let mut sim = initial.clone();
    g.bench_function("library advance_to(t + h)", |b| {
        b.iter_custom(|iters| {
            if sim.time_s() + iters as f64 * h > end {
                sim = initial.clone();
            }
            let start = Instant::now();
            for _ in 0..iters {
                let t = sim.time_s() + h;
                sim.advance_to(black_box(t)).expect("step");
            }
            start.elapsed()
        })
    });
    let mut inst = instance(&fmu, CASE, end);
    let mut t = 0.0;
    g.bench_function("FMU fmi2DoStep(t, h)", |b| {
        b.iter_custom(|iters| {
            if t + iters as f64 * h > end {
                inst = instance(&fmu, CASE, end);
                t = 0.0;
            }
            let start = Instant::now();
            for _ in 0..iters {
                inst.do_step(black_box(t), h, true).expect("fmi2DoStep");
                t += h;
            }
            start.elapsed()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
