//! The three paths of one crossing of the paper case side by side, in one run: the dense
//! reference (physical coordinates), the fast path with every bridge mode
//! (`[bridge] modes = "all"`) and the fast path with the default basis
//! ([`DEFAULT_MODES`] plus the static correction), each as the optimiser evaluates it
//! (one TMD at midspan, 25 m/s, class C road seed 0, no per-node envelope). Prints the
//! median time of each and the ratios. `cargo bench --bench crossing_paths`.

use std::hint::black_box;
use std::time::{Duration, Instant};
use tmdopt::problems::bridge::model::beam::{BeamConfig, Modes, DEFAULT_MODES};
use tmdopt::problems::bridge::model::road::IsoProfile;
use tmdopt::problems::bridge::model::system::{Crossing, Tmd};
use tmdopt::problems::bridge::model::vehicle::Vehicle;

/// Median wall time of `f` over batches filling about `budget`.
fn time(budget: Duration, mut f: impl FnMut()) -> Duration {
    f();
    let start = Instant::now();
    let mut samples = Vec::new();
    while start.elapsed() < budget || samples.len() < 5 {
        let t = Instant::now();
        f();
        samples.push(t.elapsed());
    }
    samples.sort();
    samples[samples.len() / 2]
}

fn main() {
    // `cargo bench` passes `--bench`; a filter or other flags are ignored.
    let road = IsoProfile::class('C', 0).unwrap().generate().unwrap();
    let crossing = |modes: Option<Modes>| {
        let beam = BeamConfig {
            modes,
            ..BeamConfig::default()
        };
        Crossing::new(
            beam.check().unwrap(),
            Vehicle::paper(),
            road.clone(),
            25.0,
            2e-3,
        )
        .unwrap()
    };
    let all = crossing(Some(Modes::All));
    let default = crossing(None);
    let tmd = [Tmd {
        node: 18,
        mass: 4498.2,
        k: 1.696e7,
        c: 8.05e4,
    }];
    let dense = time(Duration::from_secs(3), || {
        black_box(all.simulate_dense(black_box(&tmd)).unwrap().d_max());
    });
    let fast_all = time(Duration::from_secs(3), || {
        black_box(all.simulate_with(black_box(&tmd), false).unwrap().d_max());
    });
    let fast_default = time(Duration::from_secs(3), || {
        black_box(
            default
                .simulate_with(black_box(&tmd), false)
                .unwrap()
                .d_max(),
        );
    });
    let us = |d: Duration| d.as_secs_f64() * 1e6;
    println!(
        "one crossing of the paper case ({} steps, one TMD), median of one core:",
        all.steps()
    );
    println!("  dense reference           {:>10.1} µs", us(dense));
    println!(
        "  fast, modes = \"all\" ({:>2})  {:>10.1} µs   {:>6.1}× faster than dense",
        all.modes(),
        us(fast_all),
        us(dense) / us(fast_all)
    );
    println!(
        "  fast, default ({DEFAULT_MODES:?}) {:>10.1} µs   {:>6.1}× faster than dense, {:.1}× than all modes",
        us(fast_default),
        us(dense) / us(fast_default),
        us(fast_all) / us(fast_default)
    );
}
