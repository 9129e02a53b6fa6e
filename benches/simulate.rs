//! One bridge crossing of the paper case (25 m/s, class C road seed 0, one TMD at
//! midspan): the fast path without the per-node envelope (what an optimiser evaluates),
//! with every output, and the dense reference path. `cargo bench --bench simulate`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tmdopt::problems::bridge::model::road::IsoProfile;
use tmdopt::problems::bridge::model::system::{Crossing, Tmd};

fn paper_crossing(c: &mut Criterion) {
    let road = IsoProfile::class('C', 0).unwrap().generate().unwrap();
    let sim = Crossing::paper(road, 25.0).unwrap();
    let tmd = [Tmd {
        node: 18,
        mass: 4498.2,
        k: 1.696e7,
        c: 8.05e4,
    }];
    c.bench_function("simulate/paper/v=25/tmd=1/class=C/fast-objective", |b| {
        b.iter(|| black_box(sim.simulate_with(black_box(&tmd), false).unwrap().d_max()))
    });
    c.bench_function("simulate/paper/v=25/tmd=1/class=C/fast-full", |b| {
        b.iter(|| black_box(sim.simulate(black_box(&tmd)).unwrap().d_max()))
    });
    let mut g = c.benchmark_group("simulate/paper/v=25/tmd=1/class=C");
    g.sample_size(10);
    g.bench_function("dense", |b| {
        b.iter(|| black_box(sim.simulate_dense(black_box(&tmd)).unwrap().d_max()))
    });
    g.finish();
}

criterion_group!(benches, paper_crossing);
criterion_main!(benches);
