//! One bridge crossing of the paper case (25 m/s, class C road seed 0, one TMD at
//! midspan): the fast path without the per-node envelope (what an optimiser evaluates)
//! with the default basis and with `modes = "all"`, with every output, and the dense
//! reference path; and the d_max-only fast path (what the robust problem evaluates) with
//! either tyre contact model on class C (no tyre lifts) and class D (every axle lifts).
//! `cargo bench --bench simulate`; `cargo bench --bench crossing_paths` prints the ratios.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tmdopt::problems::bridge::model::beam::{BeamConfig, Modes};
use tmdopt::problems::bridge::model::road::IsoProfile;
use tmdopt::problems::bridge::model::system::{Contact, Crossing, Tmd};
use tmdopt::problems::bridge::model::vehicle::Vehicle;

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
    let all_beam = BeamConfig {
        modes: Some(Modes::All),
        ..BeamConfig::default()
    };
    let all = Crossing::new(
        all_beam.check().unwrap(),
        Vehicle::paper(),
        sim.road().clone(),
        25.0,
        2e-3,
    )
    .unwrap();
    c.bench_function(
        "simulate/paper/v=25/tmd=1/class=C/fast-objective/modes=all",
        |b| b.iter(|| black_box(all.simulate_with(black_box(&tmd), false).unwrap().d_max())),
    );
    c.bench_function("simulate/paper/v=25/tmd=1/class=C/fast-full", |b| {
        b.iter(|| black_box(sim.simulate(black_box(&tmd)).unwrap().d_max()))
    });
    let mut g = c.benchmark_group("simulate/paper/v=25/tmd=1/class=C");
    g.sample_size(10);
    g.bench_function("dense", |b| {
        b.iter(|| black_box(sim.simulate_dense(black_box(&tmd)).unwrap().d_max()))
    });
    g.finish();
    for class in ['C', 'D'] {
        let road = IsoProfile::class(class, 0).unwrap().generate().unwrap();
        for (name, contact) in [
            ("bilateral", Contact::Bilateral),
            ("unilateral", Contact::Unilateral),
        ] {
            let sim = Crossing::paper(road.clone(), 25.0)
                .unwrap()
                .with_contact(contact);
            let id = format!("simulate/paper/v=25/tmd=1/class={class}/contact={name}/d-max");
            c.bench_function(&id, |b| {
                b.iter(|| black_box(sim.d_max(black_box(&tmd)).unwrap()))
            });
        }
    }
}

criterion_group!(benches, paper_crossing);
criterion_main!(benches);
