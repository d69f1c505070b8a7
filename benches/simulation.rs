//! Whole-simulation cost through the public API: one RK4 step (`advance_to(t + h)`) of case
//! FULL and of simpler cases for comparison, one output row, and whole 8-hour cases at the
//! reference step (32 Hz). Run with `cargo bench --bench simulation`; the whole-case group
//! alone takes about a minute (`cargo bench --bench simulation -- "whole case"`); the lunar
//! case CC08's 7 days: `cargo bench --bench simulation -- lunar`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use sixdof::sim::scenario;
use sixdof::sim::simulation::{DataDir, Simulation};
use std::time::{Duration, Instant};

fn build(case: &str) -> Simulation {
    let sc = scenario::case(case).unwrap_or_else(|e| panic!("case {case}: {e}"));
    Simulation::new(&sc, &DataDir::default_for_cli()).unwrap_or_else(|e| panic!("{case}: {e}"))
}

/// Mean cost of `advance_to(t + h)` from the case's initial state, stepping along the orbit.
/// The simulation is rewound (outside the timed region) before it would pass the case's
/// duration, so every sample covers the same stretch of orbit as a real run does.
fn one_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("RK4 step (advance_to(t + h))");
    for case in ["2", "3B", "6B", "FULL"] {
        let initial = build(case);
        let h = initial.step_size();
        let end = initial.scenario().run.duration_s;
        let mut sim = initial.clone();
        g.bench_function(format!("case {case}"), |b| {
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
    }
    g.finish();
}

/// One output row (`Simulation::outputs`: the models re-evaluated at the current state, the
/// geodetic point, Euler angles). The library run makes one per 60 s, i.e. one per 1 920 steps.
fn outputs(c: &mut Criterion) {
    let mut sim = build("FULL");
    c.bench_function("outputs row (case FULL)", |b| {
        b.iter(|| black_box(&mut sim).outputs())
    });
}

/// Whole cases, 8 h at 32 Hz (921 600 RK4 steps), including construction and the 481 output
/// rows, as `sixdof run` does minus the CSV writing.
fn whole_case(c: &mut Criterion) {
    let mut g = c.benchmark_group("whole case (8 h, h = 0.03125 s)");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(20));
    // FULL as the case defines it (torque from the central field's gradient, the reference's
    // default) and with the field's own 8×8 gradient tensor.
    let mut full_8x8 = scenario::case("FULL").expect("case");
    (
        full_8x8.gravity.gradient_degree,
        full_8x8.gravity.gradient_order,
    ) = (8, 8);
    let runs = [
        ("case 2", scenario::case("2").expect("case")),
        ("case FULL", scenario::case("FULL").expect("case")),
        ("case FULL, 8x8 gradient tensor", full_8x8),
    ];
    for (label, sc) in runs {
        let data = DataDir::default_for_cli();
        g.bench_function(label, |b| {
            b.iter(|| {
                let mut sim = Simulation::new(&sc, &data).expect("builds");
                sim.run(|_| {}).expect("runs")
            })
        });
    }
    g.finish();
}

/// The lunar case CC08 (issue 17): 7 days about the Moon at the case's RK4 step, GRAIL 8×8 in
/// the DE421 PA frame, DE440 Sun and Earth, 10 081 output rows
/// (`cargo bench --bench simulation -- "lunar"`).
fn lunar_case(c: &mut Criterion) {
    let mut g = c.benchmark_group("lunar whole case");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(20));
    let sc = scenario::case("CC08").expect("case");
    let data = DataDir::default_for_cli();
    g.bench_function(
        format!("CC08, 7 days, h = {} s", sc.integrator.step_s),
        |b| {
            b.iter(|| {
                let mut sim = Simulation::new(&sc, &data).expect("builds");
                sim.run(|_| {}).expect("runs")
            })
        },
    );
    g.finish();
}

criterion_group!(benches, one_step, outputs, whole_case, lunar_case);
criterion_main!(benches);
