//! Sampled road profiles (`samples_file`): a result must not depend on how a wheel's
//! position rounds. A piecewise-linear profile has a kink at every sample; a wheel that
//! lands on one (every second step with samples 1 cm apart at v·Δt = 2.5 cm) used to take
//! the slope of one side or the other as the floating-point rounding of its position
//! fell, so the same truck alone and leading a convoy (its axle offsets measured from
//! another point) gave d_max 0.391955 against 0.391531 mm.

use super::super::beam::Beam;
use super::super::road::{IsoProfile, Road};
use super::super::system::Crossing;
use super::super::vehicle::Vehicle;

/// The paper's class C road (seed 0) sampled every 1 cm from −10 to 60 m, the positions
/// as a CSV file gives them (the double nearest to k/100).
fn sampled() -> Road {
    let smooth = IsoProfile::class('C', 0).unwrap().generate().unwrap();
    let (x, z): (Vec<f64>, Vec<f64>) = (-1000..=6000)
        .map(|k| {
            let x = k as f64 / 100.0;
            (x, smooth.at(x).0)
        })
        .unzip();
    Road::Samples { x, z }
}

/// On a sample, one ulp either side gives the same slope and elevation to rounding;
/// halfway between samples, the interval's own slope.
#[test]
fn a_wheel_on_a_sample_has_one_slope_whichever_way_its_position_rounds() {
    let road = sampled();
    let Road::Samples { x: xs, z } = &road else {
        unreachable!()
    };
    for k in [1, 17, 1000, 2500, 6999] {
        let x = xs[k];
        let (z0, s0) = road.at(x);
        for y in [x.next_up(), x.next_down(), x + 1e-13, x - 1e-13] {
            let (zy, sy) = road.at(y);
            assert_eq!(sy, s0, "slope at {y} vs {x}");
            assert_eq!(zy, z0, "elevation at {y} vs {x}");
        }
        let left = (z[k] - z[k - 1]) / (xs[k] - xs[k - 1]);
        let right = (z[k + 1] - z[k]) / (xs[k + 1] - xs[k]);
        assert_eq!(s0, 0.5 * (left + right));
        let mid = 0.5 * (xs[k] + xs[k + 1]);
        assert_eq!(road.at(mid).1, right);
    }
    // The ends: the constant continuation has no slope.
    let (_, s) = road.at(xs[0]);
    assert_eq!(s, 0.5 * (z[1] - z[0]) / (xs[1] - xs[0]));
    assert_eq!(road.at(xs[0] - 1.0), (z[0], 0.0));
}

/// The paper truck alone and leading a convoy (a second truck 20 m behind), at 12.5 m/s
/// and 2 ms (2.5 cm a step: a wheel on a sample every second step): until the second
/// truck reaches the bridge (2.12 s; the lone crossing ends at 1.88 s) both see the same
/// bridge, so the midspan histories agree to 1e-12 of the peak (observed: rounding,
/// about 1e-15; before, 36 of 1 002 wheel-steps took the other slope and the peaks
/// differed by 1e-3).
#[test]
fn a_truck_alone_and_leading_a_convoy_agree_on_a_sampled_road() {
    let road = sampled();
    let lone = Crossing::new(Beam::paper(), Vehicle::paper(), road.clone(), 12.5, 2e-3)
        .unwrap()
        .simulate(&[])
        .unwrap();
    let convoy = Vehicle::convoy(vec![(Vehicle::paper(), 0.0), (Vehicle::paper(), 20.0)]);
    let led = Crossing::new(Beam::paper(), convoy, road, 12.5, 2e-3)
        .unwrap()
        .simulate(&[])
        .unwrap();
    let peak = lone.midspan.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(peak > 1e-4, "{peak}");
    assert!(led.midspan.len() > lone.midspan.len());
    for (k, (a, b)) in lone.midspan.iter().zip(&led.midspan).enumerate() {
        assert!((a - b).abs() <= 1e-12 * peak, "step {k}: {a} vs {b}");
    }
}

/// Simpson's rule of the point-contact road over [x − L/2, x + L/2] on 2 000 panels: the
/// patch's mean computed without its closed forms.
fn patch_by_quadrature(road: &Road, x: f64, length: f64) -> f64 {
    let n = 2000;
    let h = length / n as f64;
    let f = |k: usize| road.at(x - 0.5 * length + k as f64 * h).0;
    let mut sum = f(0) + f(n);
    for k in 1..n {
        sum += if k % 2 == 1 { 4.0 } else { 2.0 } * f(k);
    }
    sum * h / 3.0 / length
}

/// The contact patch is the moving average of the road over the footprint: on samples
/// (exact integral of the linear pieces) and on harmonics (each amplitude times
/// sin(πnL)/(πnL)) it equals Simpson's rule of the point-contact road (2e-9 of the
/// profile's scale: the quadrature's own error across the kinks), its slope is the
/// difference quotient (r(x + L/2) − r(x − L/2))/L, and it is continuous: one ulp
/// either side of a sample gives the same slope to 1e-9 of the slope's scale.
#[test]
fn the_contact_patch_is_the_moving_average_of_the_road() {
    let length = 0.24;
    let harmonics = IsoProfile::class('C', 0).unwrap().generate().unwrap();
    for road in [sampled(), harmonics] {
        let patched = road.clone().averaged(length);
        let scale = (0..200)
            .map(|k| road.at(k as f64 * 0.05).0.abs())
            .fold(0.0, f64::max);
        for x in [-9.991, 0.0, 0.123456, 3.005, 17.0, 25.5] {
            let (r, s) = patched.at(x);
            let q = patch_by_quadrature(&road, x, length);
            assert!((r - q).abs() < 2e-9 * scale, "{x}: {r} vs {q}");
            let quotient = (road.at(x + 0.5 * length).0 - road.at(x - 0.5 * length).0) / length;
            assert!(
                (s - quotient).abs() < 1e-9 * scale / length,
                "{x}: {s} vs {quotient}"
            );
        }
    }
    let patched = sampled().averaged(length);
    let x = 0.12 + 0.5 * length; // a window edge on a sample
    let (a, b) = (patched.at(x.next_down()).1, patched.at(x.next_up()).1);
    assert!((a - b).abs() < 1e-9 * a.abs().max(1e-3), "{a} vs {b}");
}

/// With the 0.24 m patch, moving every sample by 1e-7 m moves d_max by less than 1e-6
/// relative; with point contact the same shift changes which side's slope a wheel that
/// lands on a sample takes, and d_max by far more (observed about 1e-4 here).
#[test]
fn a_contact_patch_makes_d_max_continuous_in_the_samples() {
    let road = sampled();
    let Road::Samples { x, z } = &road else {
        unreachable!()
    };
    let shifted = Road::Samples {
        x: x.iter().map(|v| v + 1e-7).collect(),
        z: z.clone(),
    };
    let d_max = |road: Road| {
        Crossing::new(Beam::paper(), Vehicle::paper(), road, 12.5, 2e-3)
            .unwrap()
            .simulate(&[])
            .unwrap()
            .d_max()
    };
    let point = (d_max(road.clone()), d_max(shifted.clone()));
    let patch = (d_max(road.averaged(0.24)), d_max(shifted.averaged(0.24)));
    let rel = |(a, b): (f64, f64)| (a - b).abs() / a.abs();
    println!(
        "1e-7 m shift: point contact {:.2e}, patch {:.2e}",
        rel(point),
        rel(patch)
    );
    assert!(rel(patch) < 1e-6, "patch: {patch:?}");
    assert!(
        rel(point) > 10.0 * rel(patch),
        "point {point:?} vs patch {patch:?}"
    );
}
