//! Train–bridge interaction (docs/MODEL.md §10): the interaction path against the dense
//! reference and the fast path, and the limits in which a coach must behave as the
//! simpler models do. Why each must hold:
//! - the interaction path solves the same equations as the dense path by a Schur
//!   complement, exact with every mode kept: equal to rounding;
//! - a one-coach train has few enough wheelsets for the fast path, whose Woodbury
//!   solve and static correction are independent code: equal to rounding on a reduced
//!   basis too;
//! - a train whose masses vanish is a train of moving forces (its wheels transmit their
//!   static loads and nothing else);
//! - at walking pace on smooth track the bridge deflects quasi-statically: the car
//!   bodies do not accelerate and every wheel keeps its static load.

use approx::assert_relative_eq;

use super::super::beam::{Basis, BeamParams, DampingModel, Modes};
use super::super::coach::{CoachParams, TrackSupport, WheelContact};
use super::super::road::Road;
use super::super::system::{Crossing, Extent, Response, Tmd};
use super::super::track::{Irregularity, TrackProfile};
use super::super::vehicle::Vehicle;
use super::rail::rail_span;

/// The ICE 3 intermediate coach (TTB-2D's `TrainProp_AVE_S103_ICE3_Velaro_E_C2367.m`).
pub(super) fn ice3() -> CoachParams {
    CoachParams {
        body_mass: 47_800.0,
        body_pitch_inertia: 1_957_888.0,
        bogie_mass: 3_500.0,
        bogie_pitch_inertia: 1_715.0,
        wheelset_mass: 1_800.0,
        primary_k: 2.4e6,
        primary_c: 2.0e4,
        secondary_k: 7.0e5,
        secondary_c: 4.0e4,
        contact: WheelContact::Hertz,
        wheel_radius: 0.46,
    }
}

/// A ballasted track's support under a wheelset: 2·10⁸ N/m, 1·10⁵ N·s/m.
pub(super) fn support() -> TrackSupport {
    TrackSupport {
        stiffness: 2e8,
        damping: 1e5,
    }
}

/// Two conventional coaches (bogie centres 17.375 m apart, wheelbase 2.5 m, 7.4 m
/// between the coaches' inner bogies) of 150 kN axles.
fn two_coaches() -> Vec<(f64, f64)> {
    let one = [0.0, 2.5, 17.375, 19.875];
    let second = one.map(|x| x + 27.275);
    one.iter().chain(&second).map(|&x| (x, 150e3)).collect()
}

fn crossing(
    basis: Basis,
    axles: &[(f64, f64)],
    coach: &CoachParams,
    road: Road,
    v: f64,
) -> Crossing {
    let beam = BeamParams {
        elements_per_span: vec![12],
        basis,
        ..rail_span(DampingModel::Rayleigh)
    }
    .check()
    .unwrap();
    let vehicle = Vehicle::train_interaction(axles, coach, &support()).unwrap();
    let extent = Extent {
        approach_m: 10.0,
        tail_s: 0.1,
    };
    // EN 1991-2's cut-off (30 Hz here): the deck accelerations keep the modes below it.
    let cutoff = Crossing::en1991_acceleration_cutoff_hz(&beam);
    Crossing::with_extent(beam, vehicle, road, v, 1e-3, extent)
        .unwrap()
        .with_acceleration_cutoff(Some(cutoff))
}

/// [`two_coaches`] at 70 m/s on rough track, every mode kept.
fn two_coaches_on_rough_track() -> Crossing {
    crossing(
        Basis::Modes(Modes::All),
        &two_coaches(),
        &ice3(),
        rough(),
        70.0,
    )
}

pub(super) fn rough() -> Road {
    TrackProfile::new(Irregularity::GermanHigh, 3)
        .generate()
        .unwrap()
}

fn tmd() -> Vec<Tmd> {
    vec![Tmd {
        at: 7,
        mass: 6000.0,
        k: 2.0e7,
        c: 6.0e4,
    }]
}

/// Every history of `a` against `b`, relative to the largest |value| of each.
pub(super) fn assert_same(a: &Response, b: &Response, tol: f64) {
    let close = |x: &[f64], y: &[f64], what: &str| {
        assert_eq!(x.len(), y.len(), "{what}");
        let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, (p, q)) in x.iter().zip(y).enumerate() {
            assert!(
                (p - q).abs() <= tol * scale,
                "{what}[{i}]: {p} vs {q} (scale {scale})"
            );
        }
    };
    close(&a.midspan, &b.midspan, "midspan");
    close(
        &a.midspan_acceleration,
        &b.midspan_acceleration,
        "midspan_acceleration",
    );
    close(&a.node_max, &b.node_max, "node_max");
    close(
        &a.node_max_acceleration,
        &b.node_max_acceleration,
        "node_max_acceleration",
    );
    for (i, (p, q)) in a.contact.iter().zip(&b.contact).enumerate() {
        close(p, q, &format!("contact[{i}]"));
    }
    for (i, (p, q)) in a.stroke.iter().zip(&b.stroke).enumerate() {
        close(p, q, &format!("stroke[{i}]"));
    }
    assert_eq!(a.body_acceleration.len(), b.body_acceleration.len());
    for (i, (p, q)) in a
        .body_acceleration
        .iter()
        .zip(&b.body_acceleration)
        .enumerate()
    {
        close(p, q, &format!("body_acceleration[{i}]"));
    }
}

/// Two coaches (16 vehicle DOFs, 8 wheelsets) on rough track with a TMD, every mode
/// kept: the interaction path equals the dense one to 1e-9 of every history's peak
/// (rounding of two factorisations of a system whose contact springs are 10⁴ times
/// stiffer than the suspensions; a sign or σ error is of order 1).
#[test]
fn interaction_equals_dense() {
    let cr = two_coaches_on_rough_track();
    let fast = cr.simulate_interaction(&tmd()).unwrap();
    let dense = cr.simulate_dense(&tmd()).unwrap();
    assert_eq!(fast.body_acceleration.len(), 2);
    assert_same(&fast, &dense, 1e-9);
    // The track excites the wheels: loads vary by more than 5 % of their static value.
    let q = &fast.contact[0];
    let (lo, hi) = q
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(*v), h.max(*v)));
    assert!(hi - lo > 0.05 * 150e3, "{lo} … {hi}");
}

/// One coach (4 wheelsets) fits the fast path: on a reduced basis of 4 modes with the
/// static correction, both paths take the same steps (to 1e-9).
#[test]
fn interaction_equals_fast_path_on_a_reduced_basis() {
    let one: Vec<(f64, f64)> = two_coaches().into_iter().take(4).collect();
    let cr = crossing(Basis::Modes(Modes::Lowest(4)), &one, &ice3(), rough(), 70.0);
    let a = cr.simulate_interaction(&tmd()).unwrap();
    let b = cr.simulate(&tmd()).unwrap();
    assert_eq!(a.body_acceleration.len(), 1);
    assert_same(&a, &b, 1e-9);
}

/// Masses 10⁻⁶ of the coach's: the deck's midspan history is that of the same axles as
/// moving forces, to 1e-5 of its peak (the vehicle's inertia forces scale with its
/// mass).
#[test]
fn massless_coaches_are_moving_forces() {
    let tiny = CoachParams {
        body_mass: 47_800e-6,
        body_pitch_inertia: 1_957_888e-6,
        bogie_mass: 3_500e-6,
        bogie_pitch_inertia: 1_715e-6,
        wheelset_mass: 1_800e-6,
        ..ice3()
    };
    let axles = two_coaches();
    let cr = crossing(Basis::Modes(Modes::All), &axles, &tiny, Road::Smooth, 70.0);
    let a = cr.simulate_interaction(&[]).unwrap();
    let beam = cr.beam().clone();
    let forces = Vehicle::moving_forces("train", &axles);
    let extent = cr.extent();
    let b = Crossing::with_extent(beam, forces, Road::Smooth, 70.0, 1e-3, extent)
        .unwrap()
        .simulate(&[])
        .unwrap();
    let peak = b.d_max();
    for (p, q) in a.midspan.iter().zip(&b.midspan) {
        assert!((p - q).abs() < 1e-5 * peak, "{p} vs {q}");
    }
}

/// At 2 m/s on smooth track the crossing is quasi-static: every wheel keeps its static
/// load to 0.5 % and no car body accelerates by more than 0.01 m/s² (at 70 m/s the same
/// train gives wheel loads 10 % off and bodies 100 times livelier, so the check can
/// fail).
#[test]
fn at_walking_pace_wheels_keep_their_static_load() {
    let cr = crossing(
        Basis::Modes(Modes::All),
        &two_coaches(),
        &ice3(),
        Road::Smooth,
        2.0,
    );
    let r = cr.simulate_interaction(&[]).unwrap();
    for q in &r.contact {
        for v in q {
            assert_relative_eq!(*v, 150e3, max_relative = 5e-3);
        }
    }
    let body = r
        .body_acceleration
        .iter()
        .flatten()
        .fold(0.0f64, |m, a| m.max(a.abs()));
    assert!(body < 0.01, "{body}");
}

/// The static crossing of a train of coaches is that of its axles as moving forces
/// (the suspension is statically determinate, `static_crossing.rs`): the coupled
/// static solve with every Hertz and suspension spring agrees to 1e-9 of d_static
/// (a suspension that redistributed load would be off by percents).
#[test]
fn static_crossing_of_coaches_is_that_of_their_loads() {
    let cr = two_coaches_on_rough_track();
    let coupled = cr.static_crossing_coupled().unwrap();
    let forces = cr.static_crossing().unwrap();
    let peak = forces.d_static();
    assert!(peak > 1e-4, "{peak}");
    for (a, b) in coupled.iter().zip(&forces.midspan) {
        assert!((a - b).abs() < 1e-9 * peak, "{a} vs {b}");
    }
}

/// A long train (HSLM-A1 as 22 coaches, 50 wheelsets) runs through
/// [`Crossing::simulate`], which hands it to the interaction path.
#[test]
fn simulate_hands_long_trains_to_the_interaction_path() {
    use super::super::train::Hslm;
    let beam = BeamParams {
        elements_per_span: vec![12],
        basis: Basis::Modes(Modes::Lowest(4)),
        ..rail_span(DampingModel::Rayleigh)
    }
    .check()
    .unwrap();
    let v = Vehicle::train_interaction(&Hslm::A1.axles(), &ice3(), &support()).unwrap();
    let cr = Crossing::new(beam, v, Road::Smooth, 80.0, 2e-3).unwrap();
    let a = cr.simulate(&tmd()).unwrap();
    let b = cr.simulate_interaction(&tmd()).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.body_acceleration.len(), 22);
}
