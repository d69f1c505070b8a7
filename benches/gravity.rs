//! Spherical-harmonic gravity evaluation cost: 8×8 and 36×36 accelerations, 8×8 with the
//! gravity-gradient tensor, and the cost curve of one evaluation against the degree (GGM05C,
//! square fields of degree 2 … 360, with and without the tensor). Run with
//! `cargo bench --bench gravity` (the curve alone: `cargo bench --bench gravity -- degree`).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use sixdof::environment::gravity::{GravityField, SphericalHarmonicGravity, REFERENCE_GM_M3_S2};
use sixdof::math::Vec3;

fn bench(c: &mut Criterion) {
    let field = GravityField::gemt1();
    // Station-like Earth-fixed position (≈ 350 km altitude, 51° latitude).
    let r = Vec3::new(-4_292_653.41, 955_168.47, 5_139_356.57);
    let mut g8 = SphericalHarmonicGravity::new(&field, 8, 8)
        .unwrap()
        .with_gm(REFERENCE_GM_M3_S2);
    let mut g36 = SphericalHarmonicGravity::new(&field, 36, 36)
        .unwrap()
        .with_gm(REFERENCE_GM_M3_S2);
    c.bench_function("gravity 8x8 acceleration", |b| {
        b.iter(|| g8.acceleration(black_box(&r)))
    });
    c.bench_function("gravity 36x36 acceleration", |b| {
        b.iter(|| g36.acceleration(black_box(&r)))
    });
    c.bench_function("gravity 8x8 acceleration + gradient", |b| {
        b.iter(|| g8.evaluate_with_gradient(black_box(&r)))
    });
}

/// One evaluation of GGM05C truncated to n × n, n = 2 … 360, with and without the gradient
/// tensor, at the station-like point above: the cost curve of the README.
fn by_degree(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/earth_GGM05C.gfc");
    let field = GravityField::from_gfc_file(&path).expect("data/earth_GGM05C.gfc");
    let r = Vec3::new(-4_292_653.41, 955_168.47, 5_139_356.57);
    let mut g = c.benchmark_group("GGM05C by degree");
    for n in [2, 4, 8, 16, 36, 70, 120, 360] {
        let mut sh = SphericalHarmonicGravity::new(&field, n, n).expect("degree within the file");
        g.bench_function(format!("degree {n} acceleration"), |b| {
            b.iter(|| sh.acceleration(black_box(&r)))
        });
        g.bench_function(format!("degree {n} acceleration + gradient"), |b| {
            b.iter(|| sh.evaluate_with_gradient(black_box(&r)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench, by_degree);
criterion_main!(benches);
