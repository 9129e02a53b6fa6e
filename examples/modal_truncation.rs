//! The error study of the reduced modal basis (`[bridge] modes`, issue 13): d_max, DAF,
//! peak midspan acceleration and largest TMD stroke of the fast path with the lowest N
//! bridge modes plus the static correction of the others, against every mode, on fresh
//! class-C roads × {no TMD, Den Hartog at midspan, scenario-3 layout} × {25, 13.89 m/s}.
//! Prints the worst and the median relative error of each basis as a markdown table (the
//! one in docs/VALIDATION.md).
//!
//! `cargo run --release --example modal_truncation [-- ROADS]` (default 100 roads).

use rayon::prelude::*;
use tmdopt::problems::bridge::config::BeamConfig;
use tmdopt::problems::bridge::model::beam::Modes;
use tmdopt::problems::bridge::model::classical::{design, Method};
use tmdopt::problems::bridge::model::road::IsoProfile;
use tmdopt::problems::bridge::model::system::{Crossing, Response, Tmd};
use tmdopt::problems::bridge::model::vehicle::Vehicle;

/// The bases of the study; `None` is every mode.
const BASES: [Option<usize>; 7] = [Some(2), Some(3), Some(4), Some(6), Some(8), Some(12), None];

/// d_max, DAF, peak |midspan acceleration|, largest |stroke| (0 without TMD).
fn metrics(r: &Response, d_static: f64) -> [f64; 4] {
    let d = r.d_max();
    let acc = r
        .midspan_acceleration
        .iter()
        .fold(0.0f64, |m, a| m.max(a.abs()));
    let stroke = r
        .stroke
        .iter()
        .flatten()
        .fold(0.0f64, |m, s| m.max(s.abs()));
    [d, d / d_static, acc, stroke]
}

fn layouts() -> Vec<(&'static str, Vec<Tmd>)> {
    let beam = BeamConfig::default().check().expect("paper bridge");
    let tmd = |node, mass| -> Tmd {
        design(&beam, Method::DenHartog, mass, node)
            .expect("Den Hartog")
            .into()
    };
    vec![
        ("no TMD", Vec::new()),
        ("Den Hartog", vec![tmd(18, 4498.2)]),
        (
            "scenario 3",
            vec![tmd(15, 1499.4), tmd(18, 1499.4), tmd(21, 1499.4)],
        ),
    ]
}

fn main() {
    let roads: u64 = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("ROADS: a whole number"))
        .unwrap_or(100);
    let layouts = layouts();
    let cases: Vec<(u64, f64)> = (0..roads)
        .flat_map(|i| [(1000 + i, 25.0), (1000 + i, 13.89)])
        .collect();
    // Per case: per basis, the relative errors of every layout.
    let rows: Vec<Vec<Vec<[f64; 4]>>> = cases
        .par_iter()
        .map(|&(seed, speed)| {
            let road = IsoProfile::class('C', seed)
                .and_then(|p| p.generate())
                .expect("class C road");
            let crossing = |modes: Option<usize>| {
                let beam = BeamConfig {
                    modes: Some(modes.map_or(Modes::All, Modes::Lowest)),
                    ..BeamConfig::default()
                };
                Crossing::new(
                    beam.check().expect("beam"),
                    Vehicle::paper(),
                    road.clone(),
                    speed,
                    2e-3,
                )
                .expect("crossing")
            };
            let all = crossing(None);
            let d_static = all.static_crossing().expect("static").d_static();
            let reference: Vec<[f64; 4]> = layouts
                .iter()
                .map(|(_, t)| metrics(&all.simulate(t).expect("all modes"), d_static))
                .collect();
            BASES
                .iter()
                .map(|&n| {
                    let c = crossing(n);
                    layouts
                        .iter()
                        .zip(&reference)
                        .map(|((_, t), refm)| {
                            let m = metrics(&c.simulate(t).expect("reduced"), d_static);
                            let mut e = [f64::NAN; 4];
                            for k in 0..4 {
                                if refm[k] > 0.0 {
                                    e[k] = ((m[k] - refm[k]) / refm[k]).abs();
                                }
                            }
                            e
                        })
                        .collect()
                })
                .collect()
        })
        .collect();
    println!(
        "{} class-C roads (seeds 1000..{}) × {{no TMD, Den Hartog, scenario 3}} × {{25, 13.89 m/s}}: \
         relative error against every mode, worst / median over the {} crossings",
        roads,
        1000 + roads - 1,
        cases.len() * layouts.len()
    );
    println!();
    println!("| modes | d_max | DAF | peak acceleration | TMD stroke |");
    println!("|---|---|---|---|---|");
    for (b, n) in BASES.iter().enumerate() {
        let label = n.map_or("all".to_string(), |n| n.to_string());
        let mut cells = Vec::new();
        for k in 0..4 {
            let mut e: Vec<f64> = rows
                .iter()
                .flat_map(|r| r[b].iter().map(|e| e[k]))
                .filter(|e| !e.is_nan())
                .collect();
            e.sort_by(f64::total_cmp);
            let worst = e.last().copied().unwrap_or(0.0);
            let median = e[e.len() / 2];
            cells.push(format!("{worst:.1e} / {median:.1e}"));
        }
        println!("| {label} | {} |", cells.join(" | "));
    }
}
