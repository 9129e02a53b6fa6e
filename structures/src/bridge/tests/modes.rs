//! The reduced modal basis of the fast path (`[bridge] modes`): the lowest N bridge modes
//! by Newmark plus the static (residual-flexibility) correction of the others, against
//! every mode on the same crossing.
//!
//! Why these invariants: the truncated modes of the paper bridge sit above 400 Hz, far
//! above anything the truck or the road excite at Δt = 2 ms, so their response is
//! quasi-static. With the static correction the reduced path must therefore keep (a) the
//! quasi-static response exactly, whatever N (a slow crossing with one mode), and (b) the
//! dynamic response to the error study's bounds (docs/VALIDATION.md, from
//! `examples/modal_truncation.rs`): the default basis is the smallest with worst d_max
//! error ≤ 1e-4 and peak-acceleration error ≤ 1e-3 over 600 crossings.

use super::super::beam::{Basis, BeamParams, Modes, DEFAULT_MODES};
use super::super::classical::{design, Method};
use super::super::road::{IsoProfile, Road};
use super::super::system::{Crossing, Response, Tmd};
use super::super::vehicle::Vehicle;

fn beam(modes: Modes) -> super::super::beam::Beam {
    BeamParams {
        basis: Basis::Modes(modes),
        ..BeamParams::default()
    }
    .check()
    .unwrap()
}

fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Relative errors of (d_max, peak |midspan acceleration|, largest |stroke|).
fn errors(reduced: &Response, all: &Response) -> [f64; 3] {
    let rel = |a: f64, b: f64| if b > 0.0 { ((a - b) / b).abs() } else { 0.0 };
    let stroke = |r: &Response| r.stroke.iter().map(|s| peak(s)).fold(0.0, f64::max);
    [
        rel(reduced.d_max(), all.d_max()),
        rel(
            peak(&reduced.midspan_acceleration),
            peak(&all.midspan_acceleration),
        ),
        rel(stroke(reduced), stroke(all)),
    ]
}

fn layouts() -> Vec<Vec<Tmd>> {
    let b = BeamParams::default().check().unwrap();
    let tmd = |node, mass| -> Tmd { design(&b, Method::DenHartog, mass, node).unwrap().into() };
    vec![
        Vec::new(),
        vec![tmd(18, 4498.2)],
        vec![tmd(15, 1499.4), tmd(18, 1499.4), tmd(21, 1499.4)],
    ]
}

/// The worst errors of `modes` against every mode over three class-C roads (seeds not in
/// the error study) × the study's three layouts × its two speeds.
fn worst_errors(modes: Modes) -> [f64; 3] {
    let mut worst = [0.0f64; 3];
    for seed in [7, 8, 9] {
        let road = IsoProfile::class('C', seed).unwrap().generate().unwrap();
        for speed in [25.0, 13.89] {
            let make =
                |m| Crossing::new(beam(m), Vehicle::paper(), road.clone(), speed, 2e-3).unwrap();
            let (reduced, all) = (make(modes), make(Modes::All));
            for t in layouts() {
                let e = errors(&reduced.simulate(&t).unwrap(), &all.simulate(&t).unwrap());
                for k in 0..3 {
                    worst[k] = worst[k].max(e[k]);
                }
            }
        }
    }
    worst
}

/// The default basis holds the bounds that chose it: d_max 1e-4 and peak acceleration
/// 1e-3; the stroke, which the choice does not constrain, to 1e-4 (the study's worst over
/// 600 crossings is 4.7e-5).
#[test]
fn default_basis_holds_the_error_study_bounds() {
    assert_eq!(DEFAULT_MODES, Modes::Lowest(8));
    let c = Crossing::paper(Road::Smooth, 25.0).unwrap();
    assert_eq!(c.modes(), 8);
    let [d, a, s] = worst_errors(DEFAULT_MODES);
    eprintln!("default basis: d_max {d:.1e}, acceleration {a:.1e}, stroke {s:.1e}");
    assert!(d <= 1e-4, "d_max {d:e}");
    assert!(a <= 1e-3, "acceleration {a:e}");
    assert!(s <= 1e-4, "stroke {s:e}");
}

/// With three modes the truncation leaves 1.2e-3 of d_max and 2e-3 of the stroke without
/// the static correction (the study's table without it); with it, d_max within 1e-4 and
/// the stroke within 1e-3 (study: 6.5e-5 and 5.3e-4). Dropping the correction of the
/// outputs fails the first, dropping it from the connection forces the second.
#[test]
fn static_correction_carries_the_truncated_modes() {
    let [d, _, s] = worst_errors(Modes::Lowest(3));
    eprintln!("3 modes: d_max {d:.1e}, stroke {s:.1e}");
    assert!(d <= 1e-4, "d_max {d:e}");
    assert!(s <= 1e-3, "stroke {s:e}");
}

/// A crossing at 1 m/s is quasi-static: with one mode and the static correction the
/// midspan history equals every mode's to 1e-5 of its peak, where the first mode alone
/// misses the 1.5% of the static deflection that the higher modes carry. The tolerance is
/// the one-step lag of the correction's loads (1 m/s · 2 ms under a slope of the
/// influence line) plus the small dynamics left at this speed.
#[test]
fn one_mode_with_the_correction_is_exact_for_a_slow_crossing() {
    let make = |m| Crossing::new(beam(m), Vehicle::paper(), Road::Smooth, 1.0, 2e-3).unwrap();
    let tmd = layouts().swap_remove(1);
    let (one, all) = (make(Modes::Lowest(1)), make(Modes::All));
    let (r1, ra) = (one.simulate(&tmd).unwrap(), all.simulate(&tmd).unwrap());
    let p = peak(&ra.midspan);
    let worst = r1
        .midspan
        .iter()
        .zip(&ra.midspan)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    eprintln!("slow crossing, one mode: {:.1e} of the peak", worst / p);
    assert!(worst <= 1e-5 * p, "{:e}", worst / p);
    // The static crossing (stiffness only) agrees too: d_max / d_static → 1.
    let d_static = all.static_crossing().unwrap().d_static();
    assert!((r1.d_max() / d_static - 1.0).abs() < 2e-3);
}

/// `mode_cutoff_hz` keeps the modes up to the frequency (paper: 10.36, 41.4, 93.2 and
/// 165.7 Hz), at least one.
#[test]
fn cutoff_keeps_the_modes_below_it() {
    for (f, n) in [(100.0, 3), (5.0, 1), (170.0, 4)] {
        let b = BeamParams {
            basis: Basis::CutoffHz(f),
            ..BeamParams::default()
        }
        .check()
        .unwrap();
        let c = Crossing::new(b, Vehicle::paper(), Road::Smooth, 25.0, 2e-3).unwrap();
        assert_eq!(c.modes(), n, "{f} Hz");
    }
    let all = Crossing::new(beam(Modes::All), Vehicle::paper(), Road::Smooth, 25.0, 2e-3).unwrap();
    assert_eq!(all.modes(), 68);
}
