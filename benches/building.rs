//! One evaluation of the `building-tmd` problem on the Sadek et al. (1997) 10-storey
//! building with a roof TMD: the exact stationary RMS under Kanai–Tajimi (one Lyapunov
//! solve of the 24-state building + filter model) and the time-domain response to one
//! 20 s synthetic record at 0.01 s (the matrix exponential, then 2 001 steps).
//! `cargo bench --bench building`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tmdopt::problems::building::config::{BuildingConfig, ExcitationConfig, ExcitationType};
use tmdopt::problems::building::history::Propagator;
use tmdopt::problems::building::model::Tmd;
use tmdopt::problems::building::stationary::{rms, Spectrum};

fn sadek(c: &mut Criterion) {
    let b = BuildingConfig::default().check().unwrap();
    let tmd = [Tmd {
        at: 10,
        mass: 41550.0,
        k: 3.3e5,
        c: 3.1e4,
    }];
    let kt = Spectrum::KanaiTajimi {
        s0: 1e-3,
        omega_g: 15.6,
        zeta_g: 0.6,
    };
    c.bench_function("building/sadek10/tmd=1/kanai-tajimi/rms", |bch| {
        bch.iter(|| black_box(rms(&b.with_tmds(black_box(&tmd)), &kt)[9]))
    });
    let cfg = ExcitationConfig {
        kind: ExcitationType::Synthetic,
        records: 1,
        ..Default::default()
    };
    let record = cfg.synthetic(0).unwrap().record(0);
    c.bench_function(
        "building/sadek10/tmd=1/record=20s@0.01/all-responses",
        |bch| {
            bch.iter(|| {
                let p = Propagator::new(&b.with_tmds(black_box(&tmd)), 0.01);
                black_box(p.run(&record, &[]).peak[9])
            })
        },
    );
    c.bench_function("building/sadek10/tmd=1/record=20s@0.01/roof-only", |bch| {
        bch.iter(|| {
            let p = Propagator::new(&b.with_tmds(black_box(&tmd)), 0.01);
            black_box(p.run_rows(&record, &[], &[9]).peak[9])
        })
    });
}

criterion_group!(benches, sadek);
criterion_main!(benches);
