//! Optimiser and test-function micro-benchmarks: WOA iterations on F1 (30-D, 30 whales),
//! GA generations, and single evaluations of the test functions.
//! `cargo bench --bench optimizers`. Throughput is in iterations (or evaluations).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use tmdopt::algorithms::solver::ga::{Ga, GaConfig};
use tmdopt::algorithms::solver::woa::{Woa, WoaConfig};
use tmdopt::algorithms::OptimizerConfig;
use tmdopt::algorithms::{Budget, Executor, Problem};
use tmdopt::problems::testfns::{Function, TestFunction};
use tmdopt_algorithms::SingleObjective;

const ITERS: u64 = 100;

fn optimizers(c: &mut Criterion) {
    let f1 = TestFunction::new(Function::F1);
    let budget = Budget {
        max_iterations: Some(ITERS),
        ..Default::default()
    }
    .check()
    .unwrap();
    let mut g = c.benchmark_group("optimizer-iterations");
    g.throughput(Throughput::Elements(ITERS));
    g.bench_function("woa/f1/dim=30/pop=30", |b| {
        b.iter(|| {
            let mut w = Woa::new(
                WoaConfig {
                    population: 30,
                    ..Default::default()
                }
                .check()
                .unwrap(),
            );
            black_box(
                Executor::new(&f1, budget.clone(), 1)
                    .run(&mut w)
                    .unwrap()
                    .best_cost,
            )
        })
    });
    g.bench_function("ga/f1/dim=30/pop=30", |b| {
        b.iter(|| {
            let mut ga = Ga::new(
                GaConfig {
                    population: 30,
                    ..Default::default()
                }
                .check()
                .unwrap(),
            );
            black_box(
                Executor::new(&f1, budget.clone(), 1)
                    .run(&mut ga)
                    .unwrap()
                    .best_cost,
            )
        })
    });
    g.finish();
}

fn test_functions(c: &mut Criterion) {
    let mut g = c.benchmark_group("test-function-evaluation");
    g.throughput(Throughput::Elements(1));
    for f in [
        Function::F1,
        Function::F5,
        Function::F9,
        Function::F10,
        Function::F15,
        Function::F23,
    ] {
        let p = TestFunction::new(f);
        let x: Vec<f64> = p
            .bounds()
            .iter()
            .map(|b| 0.3 * b.lower + 0.6 * b.upper)
            .collect();
        g.bench_function(format!("{}/dim={}", f.id(), p.dim()), |b| {
            b.iter(|| black_box(p.evaluate(black_box(&x)).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, optimizers, test_functions);
criterion_main!(benches);
