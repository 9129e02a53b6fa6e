//! The TMD in the coupled model against the two-degree-of-freedom theory it is designed
//! with: the frequencies of bridge + TMD, and Den Hartog's fixed points of the frequency
//! response.

use approx::assert_relative_eq;
use nalgebra::{DMatrix, DVector};

use super::super::beam::{generalized_eigen, Beam, BeamParams};
use super::super::classical::{design, Method};
use super::super::road::Road;
use super::super::system::{Crossing, Tmd};
use super::super::vehicle::Vehicle;
use super::closed_forms::harmonic_response;

fn undamped_bridge() -> Crossing {
    let beam = BeamParams {
        damping_ratio: 0.0,
        ..Default::default()
    }
    .check()
    .unwrap();
    let force = Vehicle::force(1.0).unwrap();
    Crossing::new(beam, force, Road::Smooth, 25.0, 2e-3).unwrap()
}

/// Bridge + one TMD at midspan: the two lowest frequencies of the FE model (68 beam DOFs
/// and the TMD's) against the 2-DOF model of the first mode (modal mass M = ρAL/2, stiffness
/// M·ω₁²) carrying the TMD: ω² = roots of M m ω⁴ − (M k + m K + m k) ω² + K k = 0.
/// The higher beam modes add residual flexibility at midspan (mode 3: 1/81 of mode 1's),
/// which lowers both frequencies by about 2e-4 (observed); 5e-4 is the tolerance. Not
/// adding the TMD's mass, or hanging it from the wrong DOF, moves them by percents.
#[test]
fn bridge_with_a_tmd_has_the_two_dof_frequencies() {
    let sim = undamped_bridge();
    let beam = sim.beam();
    for mass in [4498.2, 1000.0] {
        let d = design(beam, Method::DenHartog, mass, 18).unwrap();
        let tmd = Tmd {
            at: 18,
            mass,
            k: d.k,
            c: 0.0,
        };
        let (m, _, k) = sim.constant_matrices(&[tmd]);
        let (w, _) = generalized_eigen(&k, &m);
        let (mm, km) = (d.modal_mass, d.modal_mass * d.omega * d.omega);
        let (a, b, c) = (mm * mass, -(mm * d.k + mass * km + mass * d.k), km * d.k);
        let disc = (b * b - 4.0 * a * c).sqrt();
        let w1 = ((-b - disc) / (2.0 * a)).sqrt();
        let w2 = ((-b + disc) / (2.0 * a)).sqrt();
        eprintln!(
            "mass {mass}: FE {:.6} {:.6}, 2-DOF {w1:.6} {w2:.6} rad/s",
            w[0], w[1]
        );
        assert_relative_eq!(w[0], w1, max_relative = 5e-4);
        assert_relative_eq!(w[1], w2, max_relative = 5e-4);
    }
}

/// Den Hartog's fixed points: with f = 1/(1+μ) the midspan receptance of beam + TMD under
/// a harmonic force at midspan passes through two frequencies where it does not depend
/// on the TMD's damping, both at √(1 + 2/μ) times the static deflection of the first
/// mode F/(M ω₁²). Found as the sign changes of |H(ω; c/2)| − |H(ω; 2c)| (c the Den Hartog
/// damping), refined by bisection. Why 1%: the higher modes add their quasi-static
/// share near ω₁ (about 1.5% of the static deflection against a height of 6, so 0.3%) and
/// shift the fixed points slightly (observed: 0.27% and 0.03%); a TMD tuned 2% high puts
/// them at 6.59 and 5.22.
#[test]
fn den_hartog_fixed_points_have_equal_height() {
    let sim = undamped_bridge();
    let beam: &Beam = sim.beam();
    let mass = 4498.2;
    let d = design(beam, Method::DenHartog, mass, 18).unwrap();
    let mid = beam.vertical_dof(18).unwrap();
    let receptance = |omega: f64, c: f64| -> f64 {
        let tmd = Tmd {
            at: 18,
            mass,
            k: d.k,
            c,
        };
        let (m, cm, k): (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) = sim.constant_matrices(&[tmd]);
        let mut f = DVector::zeros(m.nrows());
        f[mid] = 1.0;
        let zero = DVector::zeros(m.nrows());
        let (re, im) = harmonic_response(&m, &cm, &k, (&f, &zero), omega);
        re[mid].hypot(im[mid])
    };
    let gap = |omega: f64| receptance(omega, 0.5 * d.c) - receptance(omega, 2.0 * d.c);
    let x_static = 1.0 / (d.modal_mass * d.omega * d.omega);
    let want = (1.0 + 2.0 / d.mu).sqrt();
    let mut heights = Vec::new();
    let grid: Vec<f64> = (0..=400)
        .map(|i| d.omega * (0.7 + 0.6 * i as f64 / 400.0))
        .collect();
    for pair in grid.windows(2) {
        let (mut lo, mut hi) = (pair[0], pair[1]);
        if gap(lo).signum() == gap(hi).signum() {
            continue;
        }
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            if gap(m).signum() == gap(lo).signum() {
                lo = m;
            } else {
                hi = m;
            }
        }
        let h = receptance(lo, d.c) / x_static;
        eprintln!(
            "fixed point at {:.4} ω₁: height {h:.4} (theory {want:.4})",
            lo / d.omega
        );
        heights.push(h);
    }
    assert_eq!(heights.len(), 2, "{heights:?}");
    for h in &heights {
        assert_relative_eq!(*h, want, max_relative = 0.01);
    }
    assert_relative_eq!(heights[0], heights[1], max_relative = 0.01);
}

/// The stroke rate that the TMD force history uses (`c·ṡ`) is the velocity the
/// integrator carries: Newmark's average-acceleration rule integrates every velocity by
/// the trapezoidal rule, so s(n+1) − s(n) = Δt/2·(ṡ(n) + ṡ(n+1)) holds for the recorded
/// stroke and stroke rate at every step, on the dense path and on the fast path with
/// every mode (no static correction). Rounding of the two differences is ~1e-16 of the
/// TMD's and node's displacements (~1e-3 m); 1e-9 of the peak stroke leaves room for that
/// and fails for a velocity with the wrong sign, the node's velocity left out, or a
/// velocity one step late (each off by tens of percent, checked once by hand).
#[test]
fn the_stroke_rate_is_the_integrators_velocity() {
    let sim = super::paper_crossing(
        BeamParams {
            basis: super::super::beam::Basis::Modes(super::super::beam::Modes::All),
            ..BeamParams::default()
        },
        3,
        22.0,
        2e-3,
    );
    let tmds = [
        Tmd {
            at: 18,
            mass: 4498.2,
            k: 2.0e6,
            c: 8.0e3,
        },
        Tmd {
            at: 10,
            mass: 1500.0,
            k: 9.0e5,
            c: 2.0e3,
        },
    ];
    let dt = sim.dt();
    for (path, r) in [
        ("dense", sim.simulate_dense(&tmds).unwrap()),
        ("fast", sim.simulate(&tmds).unwrap()),
    ] {
        for (j, (s, v)) in r.stroke.iter().zip(&r.stroke_velocity).enumerate() {
            let peak = s.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            assert!(peak > 1e-4, "{path} tmd {j}: the TMD moves ({peak:e} m)");
            for n in 0..s.len() - 1 {
                let gap = (s[n + 1] - s[n]) - 0.5 * dt * (v[n] + v[n + 1]);
                assert!(
                    gap.abs() <= 1e-9 * peak,
                    "{path} tmd {j} step {n}: {gap:e} m vs peak stroke {peak:e} m"
                );
            }
            // The force history is k·s and c·ṡ, step by step.
            let (spring, damper) = r.tmd_forces(j, &tmds[j]);
            assert_eq!(spring.len(), s.len());
            assert_eq!(spring[7].to_bits(), (tmds[j].k * s[7]).to_bits());
            assert_eq!(damper[7].to_bits(), (tmds[j].c * v[7]).to_bits());
        }
    }
}
