//! Time-step and mesh convergence of the paper crossing (class C road, 25 m/s, no TMD):
//! what `dt` and `elements` buy. The table in docs/VALIDATION.md is this test's output.

use super::super::beam::BeamParams;
use super::paper_crossing;

/// d_max (mm) and peak midspan acceleration (m/s², either sign) of the paper crossing.
fn crossing(dt: f64, elements: usize, seed: u64) -> (f64, f64) {
    let beam = BeamParams {
        elements_per_span: vec![elements],
        ..Default::default()
    };
    let sim = paper_crossing(beam, seed, 25.0, dt);
    let r = sim.simulate(&[]).unwrap();
    let acc = r
        .midspan_acceleration
        .iter()
        .fold(0.0f64, |m, a| m.max(a.abs()));
    (r.d_max() * 1e3, acc)
}

/// Newmark's average-acceleration rule is second-order accurate, so halving Δt divides
/// the error by 4: with the 0.25 ms result as reference, the error ratio of 2 ms to 1 ms
/// is (4 − 1/16)/(1 − 1/16) = 4.2 for a pure Δt² error. We accept 3 to 6 (the peak
/// acceleration is the largest of sampled values, which adds a small irregular part).
/// The errors at 2 ms are below 1% for d_max and 3% for the acceleration, and doubling the
/// elements changes d_max by 4e-8 (asserted below 1e-5: Hermite elements converge as h⁴
/// in frequency and are exact for the static part). Four more roads of the class keep
/// the 2 ms errors within the same bounds (observed: d_max −0.6% to +0.1%, acceleration
/// −1.7% to −0.2%).
#[test]
fn time_step_convergence_is_second_order() {
    let dts = [2e-3, 1e-3, 5e-4, 2.5e-4];
    let mut rows = Vec::new();
    for elements in [34, 68] {
        let results: Vec<(f64, f64)> = dts.iter().map(|&dt| crossing(dt, elements, 0)).collect();
        let (d_ref, a_ref) = results[3];
        for (dt, (d, a)) in dts.iter().zip(&results) {
            rows.push(format!(
                "| {:.2} | {elements} | {d:.5} | {:+.2}% | {a:.4} | {:+.2}% |",
                dt * 1e3,
                (d / d_ref - 1.0) * 100.0,
                (a / a_ref - 1.0) * 100.0
            ));
        }
        let err = |i: usize, j: usize| {
            (
                (results[i].0 - d_ref).abs() / (results[j].0 - d_ref).abs(),
                (results[i].1 - a_ref).abs() / (results[j].1 - a_ref).abs(),
            )
        };
        let (rd, ra) = err(0, 1);
        eprintln!(
            "{elements} elements: error ratios 2 ms / 1 ms: d_max {rd:.2}, acceleration {ra:.2}"
        );
        assert!((3.0..6.0).contains(&rd), "d_max ratio {rd}");
        assert!((3.0..6.0).contains(&ra), "acceleration ratio {ra}");
        assert!((results[0].0 / d_ref - 1.0).abs() < 0.01);
        assert!((results[0].1 / a_ref - 1.0).abs() < 0.03);
    }
    let (d34, d68) = (crossing(2.5e-4, 34, 0).0, crossing(2.5e-4, 68, 0).0);
    eprintln!(
        "68 vs 34 elements at 0.25 ms: d_max {:+.1e}",
        d68 / d34 - 1.0
    );
    assert!((d68 / d34 - 1.0).abs() < 1e-5, "{d34} vs {d68}");
    // Other roads of the class: the 2 ms errors stay within the same bounds.
    for seed in 1..=4 {
        let ((d2, a2), (d, a)) = (crossing(2e-3, 34, seed), crossing(2.5e-4, 34, seed));
        let (ed, ea) = (d2 / d - 1.0, a2 / a - 1.0);
        eprintln!(
            "road seed {seed}: at 2 ms d_max {:+.2}%, acceleration {:+.2}%",
            ed * 100.0,
            ea * 100.0
        );
        assert!(ed.abs() < 0.01 && ea.abs() < 0.03, "seed {seed}: {ed} {ea}");
    }
    eprintln!("| Δt (ms) | elements | d_max (mm) | vs 0.25 ms | peak acc. (m/s²) | vs 0.25 ms |");
    eprintln!("|---|---|---|---|---|---|");
    for r in rows {
        eprintln!("{r}");
    }
}
