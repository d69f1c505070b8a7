//! Spherical-harmonic gravity evaluation cost: 8×8 and 36×36 accelerations, 8×8 with the
//! gravity-gradient tensor. Run with `cargo bench --bench gravity`.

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

criterion_group!(benches, bench);
criterion_main!(benches);
