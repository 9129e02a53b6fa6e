//! The three paths of one crossing of the paper case side by side, in one run: the dense
//! reference (physical coordinates), the fast path with every bridge mode
//! (`[bridge] modes = "all"`) and the fast path with the default basis
//! ([`DEFAULT_MODES`] plus the static correction), each as the optimiser evaluates it
//! (one TMD at midspan, 25 m/s, class C road seed 0, no per-node envelope). Prints the
//! median time of each and the ratios. `cargo bench --bench crossing_paths`.

use std::hint::black_box;
use std::time::{Duration, Instant};
use tmdopt::problems::bridge::config::BeamConfig;
use tmdopt::problems::bridge::model::beam::{Modes, DEFAULT_MODES};
use tmdopt::problems::bridge::model::road::IsoProfile;
use tmdopt::problems::bridge::model::system::{Crossing, Tmd, LANES};
use tmdopt::problems::bridge::model::vehicle::Vehicle;

/// Median wall time of each of `paths`, timed in interleaved rounds (one call of each
/// per round, for about `budget`): a slow spell of the machine then hits every path alike
/// and the ratios stay meaningful on a noisy shared host.
fn time(budget: Duration, paths: &mut [&mut dyn FnMut()]) -> Vec<Duration> {
    for f in paths.iter_mut() {
        f();
    }
    let mut samples = vec![Vec::new(); paths.len()];
    let start = Instant::now();
    while start.elapsed() < budget || samples[0].len() < 5 {
        for (f, s) in paths.iter_mut().zip(&mut samples) {
            let t = Instant::now();
            f();
            s.push(t.elapsed());
        }
    }
    samples
        .into_iter()
        .map(|mut s| {
            s.sort();
            s[s.len() / 2]
        })
        .collect()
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
        at: 18,
        mass: 4498.2,
        k: 1.696e7,
        c: 8.05e4,
    }];
    let mut dense = || {
        black_box(all.simulate_dense(black_box(&tmd)).unwrap().d_max());
    };
    let mut fast_all = || {
        black_box(all.simulate_with(black_box(&tmd), false).unwrap().d_max());
    };
    let mut fast_default = || {
        black_box(
            default
                .simulate_with(black_box(&tmd), false)
                .unwrap()
                .d_max(),
        );
    };
    // A population's designs through the crossing LANES at a time (`d_max_batch`, what
    // the robust and deterministic problems' batches run): the time per design.
    let batch: Vec<Vec<Tmd>> = (0..LANES)
        .map(|i| {
            vec![Tmd {
                k: tmd[0].k * (1.0 + 0.01 * i as f64),
                ..tmd[0]
            }]
        })
        .collect();
    let mut lanes_default = || {
        black_box(default.d_max_batch(black_box(&batch)));
    };
    let mut lanes_all = || {
        black_box(all.d_max_batch(black_box(&batch)));
    };
    // The dense path runs alone: its 73×73 factorisations would evict the fast paths'
    // per-crossing tables, which stay in cache while an optimiser evaluates a crossing.
    let dense = time(Duration::from_secs(3), &mut [&mut dense])[0];
    let t = time(
        Duration::from_secs(8),
        &mut [
            &mut fast_all,
            &mut fast_default,
            &mut lanes_all,
            &mut lanes_default,
        ],
    );
    let (fast_all, fast_default) = (t[0], t[1]);
    let per = |d: Duration| d / LANES as u32;
    let (lanes_all, lanes_default) = (per(t[2]), per(t[3]));
    let us = |d: Duration| d.as_secs_f64() * 1e6;
    println!(
        "one crossing of the paper case ({} steps, one TMD), median of one core:",
        all.steps()
    );
    row("dense reference", us(dense), &[]);
    row(
        &format!("fast, modes = \"all\" ({})", all.modes()),
        us(fast_all),
        &[(us(dense) / us(fast_all), "than dense")],
    );
    row(
        &format!("fast, default ({DEFAULT_MODES:?})"),
        us(fast_default),
        &[
            (us(dense) / us(fast_default), "than dense"),
            (us(fast_all) / us(fast_default), "than all modes"),
        ],
    );
    println!("{LANES} designs at once (d_max_batch), per design:");
    row(
        "lanes, modes = \"all\"",
        us(lanes_all),
        &[(us(fast_all) / us(lanes_all), "than one design at a time")],
    );
    row(
        "lanes, default",
        us(lanes_default),
        &[
            (
                us(fast_default) / us(lanes_default),
                "than one design at a time",
            ),
            (us(fast_all) / us(lanes_default), "than all modes alone"),
        ],
    );
}

/// One line of the table: a path, its time (µs) and how many times faster it is than
/// others (the first ratio spelt out, the rest after it).
fn row(path: &str, us: f64, faster: &[(f64, &str)]) {
    let ratios: Vec<String> = faster
        .iter()
        .enumerate()
        .map(|(i, (r, than))| match i {
            0 => format!("   {r:>6.1}× faster {than}"),
            _ => format!(", {r:.1}× {than}"),
        })
        .collect();
    println!("  {path:<26} {us:>10.1} µs{}", ratios.concat());
}
