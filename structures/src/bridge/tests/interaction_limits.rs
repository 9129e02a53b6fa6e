//! Train–bridge interaction in its limits and on a whole train (docs/MODEL.md §10). Why
//! each must hold:
//! - the interaction path solves any vehicle's equations, not only a train's: a sprung
//!   mass on it is the fast path's sprung mass (which is VBI-2D's to 1e-11);
//! - a car body on suspensions so soft that it cannot follow the deck, over running
//!   gear too light to matter, loads the deck with its static weight alone: the same
//!   axles as moving forces;
//! - the Schur complement is exact with every mode kept, so a whole HSLM train on two
//!   spans with a TMD is the dense coupled solve to rounding;
//! - at the first resonance of HSLM-A1 the coaches' suspensions take energy out of the
//!   deck, which is why EN 1991-2 allows moving forces an extra Δζ.

use super::super::beam::{Basis, BeamParams, DampingModel, Modes};
use super::super::coach::CoachParams;
use super::super::road::{IsoProfile, Road};
use super::super::system::{Crossing, Extent, Tmd};
use super::super::train::Hslm;
use super::super::vehicle::Vehicle;
use super::interaction::{assert_same, ice3, rough, support};
use super::rail::rail_span;

/// A sprung mass (20 t on 2 MN/m, ζ ≈ 0.04) on a class C road with a TMD, every mode
/// kept: the interaction path's histories are the fast path's to 1e-12 of their peaks
/// (the same equations by a Schur complement instead of a Woodbury update: rounding of
/// a 1-DOF vehicle; a wrong σ or sign is of order 1).
#[test]
fn a_sprung_mass_on_the_interaction_path_is_the_fast_paths() {
    let beam = BeamParams {
        elements_per_span: vec![10],
        basis: Basis::Modes(Modes::All),
        ..rail_span(DampingModel::Rayleigh)
    }
    .check()
    .unwrap();
    let road = IsoProfile::class('C', 4).unwrap().generate().unwrap();
    let v = Vehicle::sprung_mass(20e3, 2e6, 1.6e4).unwrap();
    let cr = Crossing::new(beam, v, road, 20.0, 1e-3).unwrap();
    let tmds = [Tmd {
        at: 6,
        mass: 5000.0,
        k: 1.5e7,
        c: 3e4,
    }];
    let a = cr.simulate_interaction(&tmds).unwrap();
    let b = cr.simulate(&tmds).unwrap();
    assert_same(&a, &b, 1e-12);
}

/// The rail example's 20 m span (f₁ = 5.0 Hz, ζ = 1 % in every mode), 20 elements.
fn rail_example(basis: Basis) -> BeamParams {
    BeamParams {
        spans: vec![20.0],
        elements_per_span: vec![20],
        youngs_modulus: 3.5e10,
        inertia: 0.695,
        area: 6.0,
        density: 2500.0,
        damping: DampingModel::Modal,
        damping_ratio: 0.01,
        basis,
        ..BeamParams::default()
    }
}

/// Car bodies on suspensions of 0.02 Hz over bogies and wheelsets of 10⁻⁶ of their
/// mass, HSLM-A1 at 70 m/s: the deck's midspan history is that of the same axles as
/// moving forces to 1e-4 of its peak (the bodies' force on the deck is k₂·u, some 10⁻⁶
/// of the bridge's stiffness; measured 7e-6), and the bodies stay still (below 1e-3 of
/// the deck's acceleration; measured 2e-5). With the ICE 3's own suspensions the deck
/// differs by 5 %.
#[test]
fn bodies_on_soft_suspensions_load_the_deck_as_moving_forces() {
    let beam = rail_example(Basis::Modes(Modes::Lowest(6)))
        .check()
        .unwrap();
    let axles = Hslm::A1.axles();
    let p = ice3();
    // ω² = k/m: the body on its two secondary suspensions at 0.02 Hz.
    let w2 = (2.0 * std::f64::consts::PI * 0.02f64).powi(2);
    let soft = CoachParams {
        secondary_k: w2 * p.body_mass / 2.0,
        secondary_c: 0.1 * 2.0 * (w2.sqrt() * p.body_mass / 2.0),
        primary_k: w2 * p.body_mass / 4.0,
        primary_c: 0.0,
        bogie_mass: p.bogie_mass * 1e-6,
        bogie_pitch_inertia: p.bogie_pitch_inertia * 1e-6,
        wheelset_mass: p.wheelset_mass * 1e-6,
        ..p.clone()
    };
    let extent = Extent {
        approach_m: 0.0,
        tail_s: 0.2,
    };
    let run = |v: Vehicle| {
        Crossing::with_extent(beam.clone(), v, Road::Smooth, 70.0, 1e-3, extent)
            .unwrap()
            .simulate(&[])
            .unwrap()
    };
    let forces = run(Vehicle::moving_forces("train", &axles));
    let peak = forces.d_max();
    let deviation = |r: &super::super::system::Response| {
        r.midspan
            .iter()
            .zip(&forces.midspan)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / peak
    };
    let r = run(Vehicle::train_interaction(&axles, &soft, &support()).unwrap());
    assert!(deviation(&r) < 1e-4, "{}", deviation(&r));
    let deck = forces
        .midspan_acceleration
        .iter()
        .fold(0.0f64, |m, a| m.max(a.abs()));
    let body = r.max_body_acceleration().into_iter().fold(0.0f64, f64::max);
    assert!(body < 1e-3 * deck, "{body} vs deck {deck}");
    let stiff = run(Vehicle::train_interaction(&axles, &p, &support()).unwrap());
    assert!(deviation(&stiff) > 1e-2, "{}", deviation(&stiff));
}

/// HSLM-A1 as 22 ICE 3 coaches (144 DOFs, 50 wheelsets) on two 10 m spans with a TMD
/// on German high-level irregularities at 80 m/s, every mode kept: the interaction path
/// is the dense coupled solve to 1e-9 of every history's peak (as for two coaches).
#[test]
fn a_whole_train_on_two_spans_is_the_dense_solve() {
    let beam = BeamParams {
        spans: vec![10.0, 10.0],
        elements_per_span: vec![6, 6],
        basis: Basis::Modes(Modes::All),
        ..rail_span(DampingModel::Rayleigh)
    }
    .check()
    .unwrap();
    let v = Vehicle::train_interaction(&Hslm::A1.axles(), &ice3(), &support()).unwrap();
    let extent = Extent {
        approach_m: 5.0,
        tail_s: 0.05,
    };
    let cr = Crossing::with_extent(beam, v, rough(), 80.0, 2e-3, extent).unwrap();
    let tmds = [Tmd {
        at: 4,
        mass: 3000.0,
        k: 1.2e7,
        c: 2e4,
    }];
    let fast = cr.simulate_interaction(&tmds).unwrap();
    let dense = cr.simulate_dense(&tmds).unwrap();
    assert_eq!(fast.body_acceleration.len(), 22);
    assert_same(&fast, &dense, 1e-9);
}

/// HSLM-A1 at its first resonance on the rail example (v = f₁·D = 5.0 · 18 = 90 m/s,
/// every mode below EN 1991-2's 30 Hz cut-off): as ICE 3 coaches the deck's largest
/// acceleration is at least 10 % below that of the same axles as moving forces (the
/// README's measurement: −24 %), and the car bodies move.
#[test]
fn interaction_lowers_the_resonant_deck_acceleration() {
    let beam = rail_example(Basis::Modes(Modes::Lowest(3)))
        .check()
        .unwrap();
    let cutoff = Crossing::en1991_acceleration_cutoff_hz(&beam);
    let axles = Hslm::A1.axles();
    let run = |v: Vehicle| {
        let r = Crossing::new(beam.clone(), v, Road::Smooth, 90.0, 5e-4)
            .unwrap()
            .with_acceleration_cutoff(Some(cutoff))
            .simulate_deck(&[])
            .unwrap();
        let a = r.max_deck_acceleration().unwrap().0;
        (a, r.max_body_acceleration().into_iter().fold(0.0, f64::max))
    };
    let (forces, _) = run(Vehicle::moving_forces("train", &axles));
    let (coaches, body) = run(Vehicle::train_interaction(&axles, &ice3(), &support()).unwrap());
    assert!(
        coaches < 0.9 * forces,
        "{coaches} vs moving forces {forces}"
    );
    assert!(
        coaches > 0.5 * forces,
        "{coaches} vs moving forces {forces}"
    );
    assert!(body > 0.1, "{body}");
}
