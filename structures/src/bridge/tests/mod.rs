//! Physical invariants and closed forms. Each test says why its check must hold.

use approx::assert_relative_eq;
use nalgebra::DVector;

use super::beam::{Basis, Beam, BeamParams, Modes};
use super::classical::{design, Method};
use super::road::{IsoProfile, Road};
use super::system::{Crossing, Kinematics, Newmark, Tmd};
use super::vehicle::Vehicle;

fn undamped_paper_beam() -> Beam {
    BeamParams {
        damping_ratio: 0.0,
        ..Default::default()
    }
    .check()
    .unwrap()
}

/// docs/MODEL.md §1 gives the paper's first three frequencies to 5 digits; 0.05% is the acceptance
/// tolerance (the 5th digit is ±0.005%).
#[test]
fn paper_bridge_frequencies() {
    let b = Beam::paper();
    let (w, _) = b.modes();
    let f: Vec<f64> = w
        .iter()
        .take(3)
        .map(|w| w / (2.0 * std::f64::consts::PI))
        .collect();
    for (got, want) in f.iter().zip([10.359, 41.438, 93.235]) {
        assert_relative_eq!(*got, want, max_relative = 5e-4);
    }
    assert_relative_eq!(b.total_mass(), 149_940.0, max_relative = 1e-12);
}

/// Hermite elements converge to (j²π/2L²)√(EI/m) from above; errors shrink monotonically
/// with refinement and are below 1e-5 for mode 3 at 64 elements (h⁴ convergence).
#[test]
fn frequencies_converge_to_the_analytic_ones() {
    let mut prev = f64::INFINITY;
    for ne in [4, 8, 16, 32, 64] {
        let b = BeamParams {
            elements_per_span: vec![ne],
            ..Default::default()
        }
        .check()
        .unwrap();
        let (w, _) = b.modes();
        let f3 = w[2] / (2.0 * std::f64::consts::PI);
        let exact = b.analytic_frequency_hz(3);
        let err = (f3 - exact) / exact;
        assert!(err > 0.0 && err < prev, "{ne} elements: error {err}");
        prev = err;
    }
    assert!(prev < 1e-5);
}

/// Cubic Hermite elements are exact for a point load at a node: PL³/48EI to rounding
/// (1e-6 relative is the acceptance tolerance; we see ~1e-13).
#[test]
fn static_midspan_deflection() {
    let b = Beam::paper();
    let (k, _) = b.assemble();
    let p = 100e3;
    let mut f = DVector::zeros(b.free_dofs());
    for (d, s) in b.shape_at(b.span() / 2.0) {
        if let Some(d) = d {
            f[d] -= p * s;
        }
    }
    let u = k.lu().solve(&f).unwrap();
    let mid = -u[b.vertical_dof(18).unwrap()];
    assert_relative_eq!(
        mid,
        p * b.span().powi(3) / (48.0 * b.ei()),
        max_relative = 1e-6
    );
}

/// Midspan deflection of Frýba's series for a constant force `p` (N) crossing an undamped
/// simply supported beam at `v` (m/s), positive downwards:
/// w(L/2, t) = Σ_j 2P/(mL) / (ω_j² − Ω_j²) · [sin Ω_j t − (Ω_j/ω_j) sin ω_j t] · sin(jπ/2),
/// Ω_j = jπv/L. At resonance (Ω_j = ω_j, the critical speed of mode j) the term is its
/// limit 2P/(mL) · (sin ωt − ωt·cos ωt)/(2ω²).
fn fryba_midspan(beam: &Beam, p: f64, v: f64, t: f64) -> f64 {
    let (l, m) = (beam.span(), beam.mass_per_length());
    (1..=199)
        .step_by(2)
        .map(|j| {
            let jf = j as f64;
            let wj = 2.0 * std::f64::consts::PI * beam.analytic_frequency_hz(j);
            let om = jf * std::f64::consts::PI * v / l;
            let s = if (j / 2) % 2 == 0 { 1.0 } else { -1.0 };
            let a = 2.0 * p / (m * l);
            let term = if ((wj - om) / wj).abs() < 1e-9 {
                a * ((wj * t).sin() - wj * t * (wj * t).cos()) / (2.0 * wj * wj)
            } else {
                a / (wj * wj - om * om) * ((om * t).sin() - om / wj * (wj * t).sin())
            };
            s * term
        })
        .sum()
}

/// The FE/Newmark midspan history of a constant force matches Frýba's series within
/// 0.06% of the peak at α = v/(2f₁L) = 0.1, 0.5 and 1.0 (resonance, through the series'
/// limit term). Why 0.06%: Δt = T₁/400 keeps Newmark's period error at
/// (ωΔt)²/12 ≈ 2e-5, 100 odd terms truncate the series below 1e-6 of the peak, and the
/// Hermite load distribution of 34 elements leaves 0.025–0.031% (observed); 0.06% is
/// twice that. Distributing the force to the two nodes linearly instead (a plausible
/// bug) gives 0.107% at α = 0.1 and fails.
#[test]
fn moving_force_matches_frybas_series() {
    let beam = undamped_paper_beam();
    let p = 100e3;
    let f1 = beam.analytic_frequency_hz(1);
    for alpha in [0.1, 0.5, 1.0] {
        let v = 2.0 * alpha * f1 * beam.span();
        let dt = 1.0 / f1 / 400.0;
        let force = Vehicle::force(p).unwrap();
        let sim = Crossing::new(beam.clone(), force, Road::Smooth, v, dt).unwrap();
        let r = sim.simulate_dense(&[]).unwrap();
        let reference: Vec<f64> = r
            .time
            .iter()
            .map(|&t| fryba_midspan(&beam, p, v, t))
            .collect();
        assert!(reference.iter().all(|w| w.is_finite()), "alpha {alpha}");
        let peak = reference.iter().fold(0.0f64, |m, w| m.max(w.abs()));
        assert!(peak > 0.0);
        let worst = r
            .midspan
            .iter()
            .zip(&reference)
            .map(|(w, a)| (w - a).abs())
            .fold(0.0, f64::max);
        eprintln!("alpha {alpha}: worst {:.3e} of the peak", worst / peak);
        assert!(
            worst < 6e-4 * peak,
            "alpha {alpha}: worst {worst:e} vs peak {peak:e}"
        );
    }
}

/// Midspan deflection (m, downward) of the undamped simply supported beam under a force
/// `g·sin(ω_f t + φ)` moving at `v` (m/s) from the entrance at t = 0, by modal
/// superposition in closed form: mode j is driven by `a·sin(ω_f t + φ)·sin(Ω_j t)`, a =
/// 2g/(mL), Ω_j = jπv/L, which is `(a/2)[cos((ω_f − Ω_j)t + φ) − cos((ω_f + Ω_j)t + φ)]`;
/// from rest, `q̈ + ω² q = A cos(bt + φ)` has `q = A/(ω² − b²)·[cos(bt + φ) − cos φ cos ωt +
/// (b/ω) sin φ sin ωt]`.
fn harmonic_midspan(beam: &Beam, g: f64, omega_f: f64, phase: f64, v: f64, t: f64) -> f64 {
    let (l, m) = (beam.span(), beam.mass_per_length());
    let response = |w: f64, amp: f64, b: f64| -> f64 {
        amp / (w * w - b * b)
            * ((b * t + phase).cos() - phase.cos() * (w * t).cos()
                + b / w * phase.sin() * (w * t).sin())
    };
    (1..=199)
        .step_by(2)
        .map(|j| {
            let jf = j as f64;
            let wj = 2.0 * std::f64::consts::PI * beam.analytic_frequency_hz(j);
            let om = jf * std::f64::consts::PI * v / l;
            let s = if (j / 2) % 2 == 0 { 1.0 } else { -1.0 };
            let a = 2.0 * g / (m * l);
            s * (response(wj, a / 2.0, omega_f - om) - response(wj, a / 2.0, omega_f + om))
        })
        .sum()
}

/// A walker on the paper's undamped bridge: a moving force of 700 N static load and a
/// 280 N harmonic part at 0.9·f₁ (phase 0.3 rad) follows the closed form
/// (Frýba's series for the static part plus [`harmonic_midspan`]) within 0.06% of the
/// peak on the dense and the fast path (every mode), and the static crossing moves the
/// static load only. The tolerance is the constant force's (same step, elements and
/// series; observed below it); leaving the harmonic part out, dropping its phase or
/// giving it to the static crossing changes the response by far more.
#[test]
fn moving_harmonic_force_matches_its_closed_form() {
    let beam = undamped_paper_beam();
    let f1 = beam.analytic_frequency_hz(1);
    let (g0, g1, phase) = (700.0, 280.0, 0.3);
    let ff = 0.9 * f1;
    let v = 0.2 * 2.0 * f1 * beam.span();
    let dt = 1.0 / f1 / 400.0;
    let walker = Vehicle::harmonic_force(g0, g1, ff, phase).unwrap();
    let sim = Crossing::new(beam.clone(), walker, Road::Smooth, v, dt).unwrap();
    let omega_f = 2.0 * std::f64::consts::PI * ff;
    let reference: Vec<f64> = (0..=sim.steps())
        .map(|n| {
            let t = n as f64 * dt;
            // On the bridge only: the series describes the force between the supports.
            if v * t > beam.span() {
                f64::NAN
            } else {
                fryba_midspan(&beam, g0, v, t) + harmonic_midspan(&beam, g1, omega_f, phase, v, t)
            }
        })
        .collect();
    let peak = reference
        .iter()
        .filter(|w| w.is_finite())
        .fold(0.0f64, |m, w| m.max(w.abs()));
    // The static crossing carries the 700 N only: the constant force's static deflection.
    let st = sim.static_crossing().unwrap();
    let constant = Crossing::new(
        beam.clone(),
        Vehicle::force(g0).unwrap(),
        Road::Smooth,
        v,
        dt,
    )
    .unwrap()
    .static_crossing()
    .unwrap();
    assert_eq!(st.d_static().to_bits(), constant.d_static().to_bits());
    assert!(
        peak > 1.5 * st.d_static(),
        "the harmonic part matters: {peak:e}"
    );
    let fast_sim = Crossing::new(
        BeamParams {
            damping_ratio: 0.0,
            basis: Basis::Modes(Modes::All),
            ..BeamParams::default()
        }
        .check()
        .unwrap(),
        Vehicle::harmonic_force(g0, g1, ff, phase).unwrap(),
        Road::Smooth,
        v,
        dt,
    )
    .unwrap();
    for (path, r) in [
        ("dense", sim.simulate_dense(&[]).unwrap()),
        ("fast", fast_sim.simulate(&[]).unwrap()),
    ] {
        let worst = r
            .midspan
            .iter()
            .zip(&reference)
            .filter(|(_, a)| a.is_finite())
            .map(|(w, a)| (w - a).abs())
            .fold(0.0, f64::max);
        eprintln!("walker, {path}: worst {:.3e} of the peak", worst / peak);
        assert!(
            worst < 6e-4 * peak,
            "{path}: worst {worst:e} vs peak {peak:e}"
        );
    }
    // A tyre cannot carry a time-varying force.
    let mut bad = Vehicle::sprung_mass(500.0, 2e5, 3e3).unwrap();
    bad.axles[0].forcing = Vehicle::harmonic_force(g0, g1, ff, phase).unwrap().axles[0].forcing;
    let e = Crossing::new(beam, bad, Road::Smooth, v, dt).err().unwrap();
    assert!(
        e.to_string().starts_with("axles[0]: a time-varying force"),
        "{e}"
    );
}

/// The paper's bridge with every mode in the fast path (`modes = "all"`): the basis in
/// which the fast path is exact algebra on the dense path's equations.
pub(super) fn paper_all_modes() -> Beam {
    BeamParams {
        basis: Basis::Modes(Modes::All),
        ..BeamParams::default()
    }
    .check()
    .unwrap()
}

/// The paper truck over the bridge `beam` (checked here) on class C road `seed` at
/// `speed` (m/s) with time step `dt` (s).
/// An undamped beam of `span` (m) in `elements` elements with every mode, EI = 3e15 N·m²
/// and 1000 kg/m: so stiff that it is a rigid road for the vehicles of the closed-form and
/// contact tests.
pub(super) fn rigid_beam(span: f64, elements: usize) -> Beam {
    BeamParams {
        youngs_modulus: 3e10,
        inertia: 1e5,
        area: 1.0,
        density: 1000.0,
        damping_ratio: 0.0,
        basis: Basis::Modes(Modes::All),
        ..BeamParams::simply_supported(span, elements)
    }
    .check()
    .unwrap()
}

pub(super) fn paper_crossing(beam: BeamParams, seed: u64, speed: f64, dt: f64) -> Crossing {
    let road = IsoProfile::class('C', seed).unwrap().generate().unwrap();
    Crossing::new(beam.check().unwrap(), Vehicle::paper(), road, speed, dt).unwrap()
}

fn vbi2d_beam() -> Beam {
    BeamParams {
        spans: vec![25.0],
        elements_per_span: vec![50],
        youngs_modulus: 3.5e10,
        inertia: 1.3901,
        area: 1.0,
        density: 18_358.0,
        damping_ratio: 0.0,
        basis: Basis::Modes(Modes::All),
        ..BeamParams::default()
    }
    .check()
    .unwrap()
}

/// VBI-2D's moving sprung-mass verification case (L = 25 m, EI = 3.5e10·1.3901, m = 18 358
/// kg/m, Mv = 5750 kg, kv = 1595 kN/m, 25 m/s, smooth, undamped): max midspan deflection
/// 0.4186 mm. Why 0.1%: the reference has 4 digits (±0.012%) and Δt = 1 ms, 50 elements
/// leave below 0.01%; a plain moving force of the same weight lands 0.16% away, so the
/// tolerance sees a missing or wrong tyre coupling (asserted below).
#[test]
fn moving_sprung_mass_matches_vbi2d() {
    let car = Vehicle::sprung_mass(5750.0, 1595e3, 0.0).unwrap();
    let d_max = |vehicle| {
        let sim = Crossing::new(vbi2d_beam(), vehicle, Road::Smooth, 25.0, 1e-3).unwrap();
        sim.simulate_dense(&[]).unwrap().d_max() * 1e3
    };
    let sprung = d_max(car);
    eprintln!("sprung mass {sprung} mm");
    assert_relative_eq!(sprung, 0.4186, max_relative = 1e-3);
    let force = d_max(Vehicle::force(5750.0 * super::vehicle::G).unwrap());
    eprintln!("moving force {force} mm");
    assert!((force / 0.4186 - 1.0).abs() > 1e-3, "{force}");
}

/// Newmark's average-acceleration rule conserves ½vᵀMv + ½uᵀKu exactly for an undamped
/// linear system with constant matrices (it is the trapezoidal rule, an
/// energy-preserving scheme); we allow 1e-9 relative drift over 2000 steps for rounding.
/// This checks the integrator alone: the moving tyre coupling is checked by Frýba's
/// series, VBI-2D's sprung mass and the vehicles on a sinusoidal road.
#[test]
fn undamped_newmark_conserves_energy() {
    let beam = undamped_paper_beam();
    let mut truck = Vehicle::paper();
    truck.damping.fill(0.0);
    let sim = Crossing::new(beam, truck, Road::Smooth, 25.0, 2e-3).unwrap();
    let tmds = [Tmd {
        at: 18,
        mass: 4498.2,
        k: 1.8e7,
        c: 0.0,
    }];
    let (m, c, k) = sim.constant_matrices(&tmds);
    assert_eq!(c.norm(), 0.0);
    let n = m.nrows();
    let u = DVector::from_fn(n, |i, _| ((i as f64) * 0.37).sin() * 1e-3);
    let a = m.clone().lu().solve(&(-(&k * &u))).unwrap();
    let mut s = Kinematics {
        u,
        v: DVector::zeros(n),
        a,
    };
    let energy =
        |u: &DVector<f64>, v: &DVector<f64>| 0.5 * v.dot(&(&m * v)) + 0.5 * u.dot(&(&k * u));
    let e0 = energy(&s.u, &s.v);
    let nm = Newmark::average_acceleration(2e-3);
    let f = DVector::zeros(n);
    for _ in 0..2000 {
        nm.step_dense(&m, &c, &k, &f, &mut s).unwrap();
    }
    assert_relative_eq!(energy(&s.u, &s.v), e0, max_relative = 1e-9);
}

/// The sample variance of a long generated record equals Σ G_d(n_k)Δn, which for w = 2 is
/// ≈ G_d(n₀)·n₀²·(1/n_min − 1/n_max); 5% is the acceptance tolerance (a 4000 m record holds
/// 44 periods of the longest wave, so the sampling error is about 1%).
#[test]
fn iso_profile_variance_and_psd() {
    let iso = IsoProfile::class('C', 7).unwrap();
    let road = iso.generate().unwrap();
    let theory = iso.gd0 * super::road::N0.powi(2) * (1.0 / iso.n_min - 1.0 / iso.n_max);
    assert_relative_eq!(iso.variance(), theory, max_relative = 0.01);
    let xs: Vec<f64> = (0..40_000).map(|i| i as f64 * 0.1).collect();
    let z: Vec<f64> = xs.iter().map(|&x| road.at(x).0).collect();
    let mean = z.iter().sum::<f64>() / z.len() as f64;
    let var = z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64;
    assert_relative_eq!(var, theory, max_relative = 0.05);
}

/// Den Hartog and Warburton for the paper case (docs/MODEL.md §4: one TMD of 4498.2 kg at node 18),
/// every parameter against values worked out by hand to 5 significant digits, so
/// 5e-5 relative is the tolerance. The hand arithmetic:
/// - ω₁ = (π/L)²·√(EI/ρA) = 0.0341509 · √(3.204e10 / 8820) = 0.0341509 · 1905.952
///   = 65.0899 rad/s (the FE value agrees to 1e-7); ω₁² = 4236.70.
/// - The first mode of a simply supported beam, sin(πx/L), is 1 at midspan; its modal
///   mass is ρA·L/2 = 8820 · 17 / 2 = 74 970 kg, so μ = 4498.2 / 74 970 = 0.060000.
/// - Den Hartog: f = 1/1.06 = 0.94340; ζ = √(3·0.06 / (8·1.06)) = √0.0212264 = 0.14569;
///   k = m ω₁² f² = 4498.2 · 4236.70 · 0.889996 = 1.6961e7 N/m;
///   c = 2ζ m f ω₁ = 2 · 0.14569 · 4498.2 · 0.94340 · 65.0899 = 80 485 N·s/m.
/// - Warburton: f = √(1 − 0.03)/1.06 = 0.984886/1.06 = 0.92914;
///   ζ = √(0.06 · 0.985 / (4 · 1.06 · 0.97)) = √0.0143698 = 0.11987;
///   k = 4498.2 · 4236.70 · 0.92914² = 1.6452e7 N/m;
///   c = 2 · 0.11987 · 4498.2 · 0.92914 · 65.0899 = 65 221 N·s/m.
#[test]
fn classical_designs() {
    let b = Beam::paper();
    let d = design(&b, Method::DenHartog, 4498.2, 18).unwrap();
    let five = |got: f64, want: f64| assert_relative_eq!(got, want, max_relative = 5e-5);
    five(d.omega, 65.090);
    five(d.modal_mass, 74_970.0);
    five(d.mu, 0.060000);
    five(d.f, 0.94340);
    five(d.zeta, 0.14569);
    five(d.k, 1.6961e7);
    five(d.c, 80_485.0);
    assert_eq!((d.node, d.mass), (18, 4498.2));
    let w = design(&b, Method::Warburton, 4498.2, 18).unwrap();
    five(w.mu, 0.060000);
    five(w.f, 0.92914);
    five(w.zeta, 0.11987);
    five(w.k, 1.6452e7);
    five(w.c, 65_221.0);
    // Off midspan the mode sin(πx/L) is below 1 at the node: node 15 is x = 7 m,
    // φ = sin(7π/17) = 0.96183, so the modal mass is 74 970 / 0.96183² = 81 039 kg.
    let off = design(&b, Method::DenHartog, 4498.2, 15).unwrap();
    five(off.modal_mass, 81_039.0);
    assert!(design(&b, Method::DenHartog, -1.0, 18).is_err());
    assert!(design(&b, Method::DenHartog, 100.0, 1).is_err());
    assert!(design(&b, Method::DenHartog, 100.0, 99).is_err());
}

/// The paper crossing (class C, 25 m/s, no TMD): 470 steps of 2 ms ((17 + 6.5) m / 25 m/s
/// = 0.94 s), the static envelope's midspan entry is d_static, and d_static is the
/// 11.4 t truck's influence-line maximum, 0.3132 mm (4 digits: 2e-4; see
/// `closed_forms::static_crossing_follows_the_influence_lines`). The DAF of this one
/// road is only bounded here; its value is checked against independent implementations
/// in the convergence study.
#[test]
fn paper_crossing_is_sane() {
    let truck = Vehicle::paper();
    let f = truck.frequencies_hz();
    assert_eq!(f.len(), 5);
    assert!(f[0] > 1.0 && f[0] < 3.0, "{f:?}");
    let road = IsoProfile::class('C', 0).unwrap().generate().unwrap();
    let sim = Crossing::paper(road, 25.0).unwrap();
    assert_eq!(sim.steps(), 470);
    let r = sim.simulate_dense(&[]).unwrap();
    let st = sim.static_crossing().unwrap();
    let d_static = st.d_static();
    assert_relative_eq!(st.node_max[17], d_static, max_relative = 1e-12);
    assert_relative_eq!(d_static * 1e3, 0.3132, max_relative = 2e-4);
    let daf = r.d_max() / d_static;
    assert!(daf > 1.0 && daf < 4.0, "{daf}");
    eprintln!(
        "paper crossing: d_static {d_static:e} m, d_max {:e} m, DAF {daf}, truck {f:?}",
        r.d_max()
    );
}

/// TMDs out of range are one-line errors naming the TMD's field.
#[test]
fn bad_tmds_name_the_field() {
    let sim = Crossing::paper(Road::Smooth, 25.0).unwrap();
    let tmd = |node, mass, k| {
        [Tmd {
            at: node,
            mass,
            k,
            c: 0.0,
        }]
    };
    assert!(sim
        .simulate_dense(&tmd(1, 10.0, 1.0))
        .unwrap_err()
        .to_string()
        .contains("support"));
    assert!(sim
        .simulate_dense(&tmd(36, 10.0, 1.0))
        .unwrap_err()
        .to_string()
        .contains("does not exist"));
    assert!(sim
        .simulate_dense(&tmd(18, 0.0, 1.0))
        .unwrap_err()
        .to_string()
        .starts_with("tmd[0].mass"));
    assert!(sim
        .simulate_dense(&tmd(18, 1.0, -1.0))
        .unwrap_err()
        .to_string()
        .starts_with("tmd[0].k"));
    assert!(Crossing::paper(Road::Smooth, 0.0)
        .unwrap_err()
        .to_string()
        .starts_with("speed"));
    assert!(
        Crossing::new(Beam::paper(), Vehicle::paper(), Road::Smooth, 25.0, -1e-3)
            .unwrap_err()
            .to_string()
            .starts_with("dt")
    );
}

/// The fast path (all-mode modal bridge + Woodbury over the connections, acceleration
/// form) solves the same equations as the dense LU path; the two must agree to 1e-9 of
/// the peak in every output, for every vehicle kind and 0–3 TMDs. The observed worst case
/// is 2e-10 (accelerations): the modes of a 68-DOF beam whose frequencies span 10 Hz to
/// 61 kHz carry rounding of about eps·ω_max²/ω₁² ≈ 1e-10.
#[test]
fn fast_path_matches_dense_path() {
    let rough = IsoProfile::class('C', 0).unwrap().generate().unwrap();
    let vehicles = [
        Vehicle::paper(),
        Vehicle::quarter_car(4000.0, 400.0, 2e5, 1e4, 1.6e6, 500.0).unwrap(),
        Vehicle::sprung_mass(5750.0, 1595e3, 100.0).unwrap(),
        Vehicle::force(1e5).unwrap(),
    ];
    let tmd_sets: [&[Tmd]; 4] = [
        &[],
        &[Tmd {
            at: 18,
            mass: 4498.2,
            k: 1.7e7,
            c: 8e4,
        }],
        &[
            Tmd {
                at: 15,
                mass: 2249.1,
                k: 8e6,
                c: 3e4,
            },
            Tmd {
                at: 21,
                mass: 2249.1,
                k: 0.0,
                c: 0.0,
            },
        ],
        &[
            Tmd {
                at: 15,
                mass: 1499.4,
                k: 5e6,
                c: 2e4,
            },
            Tmd {
                at: 18,
                mass: 1499.4,
                k: 6e6,
                c: 1e4,
            },
            Tmd {
                at: 21,
                mass: 1499.4,
                k: 5.5e6,
                c: 3e4,
            },
        ],
    ];
    for vehicle in vehicles {
        let sim = Crossing::new(paper_all_modes(), vehicle, rough.clone(), 25.0, 2e-3).unwrap();
        for tmds in tmd_sets {
            let d = sim.simulate_dense(tmds).unwrap();
            let f = sim.simulate(tmds).unwrap();
            let close = |a: &[f64], b: &[f64], what: &str| {
                let peak = a.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
                let worst = a
                    .iter()
                    .zip(b)
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                assert!(
                    worst <= 1e-9 * peak,
                    "{} with {} TMDs, {what}: {worst:e} vs peak {peak:e}",
                    sim.vehicle().kind,
                    tmds.len()
                );
            };
            close(&d.midspan, &f.midspan, "midspan");
            assert_eq!(
                sim.d_max(tmds).unwrap().to_bits(),
                f.d_max().to_bits(),
                "d_max-only path"
            );
            close(
                &d.midspan_acceleration,
                &f.midspan_acceleration,
                "acceleration",
            );
            close(&d.node_max, &f.node_max, "node maxima");
            for (a, b) in d.contact.iter().zip(&f.contact) {
                close(a, b, "contact");
            }
            for (a, b) in d.stroke.iter().zip(&f.stroke) {
                close(a, b, "stroke");
            }
            for (a, b) in d.stroke_velocity.iter().zip(&f.stroke_velocity) {
                close(a, b, "stroke velocity");
            }
        }
    }
}

/// The PSD estimated from a sampled record follows the ISO class line: in three bands the periodogram's power (direct DFT of a 4 km record sampled every 0.1 m)
/// matches ∫G_d dn = G_d(n₀)·n₀²·(1/n₁ − 1/n₂) within 10% (a band holds 18 to 140
/// harmonics; leakage across the band edges and the random phases' finite-record
/// fluctuation are a few per cent).
#[test]
fn iso_profile_psd_follows_the_class_line() {
    let iso = IsoProfile::class('C', 11).unwrap();
    let road = iso.generate().unwrap();
    let (dx, n) = (0.1, 40_000usize);
    let z: Vec<f64> = (0..n).map(|i| road.at(i as f64 * dx).0).collect();
    let length = dx * n as f64;
    for (n1, n2) in [(0.05, 0.1), (0.2, 0.4), (1.0, 1.4)] {
        let (k1, k2) = (
            (n1 * length).ceil() as usize,
            (n2 * length).floor() as usize,
        );
        let mut power = 0.0;
        for k in k1..k2 {
            let w = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let (ws, wc) = w.sin_cos();
            // e^{-iwi} by rotation (rounding drift over 40 000 steps is ~1e-12).
            let (mut c, mut s) = (1.0, 0.0);
            let (mut re, mut im) = (0.0, 0.0);
            for zi in &z {
                re += zi * c;
                im -= zi * s;
                (c, s) = (c * wc - s * ws, s * wc + c * ws);
            }
            // One-sided periodogram: variance carried by bin k.
            power += 2.0 * (re * re + im * im) / (n as f64 * n as f64);
        }
        let theory = iso.gd0 * 0.01 * (1.0 / n1 - 1.0 / n2);
        assert_relative_eq!(power, theory, max_relative = 0.10);
    }
}
mod closed_forms;
mod coach_frf;
mod contact;
mod convergence;
mod distribution;
mod interaction;
mod interaction_limits;
mod lanes;
mod modes;
mod rail;
mod sampled;
mod section;
mod superpose;
mod tmd;
