//! Closed forms the crossing must reproduce: the static crossing against influence lines,
//! vehicles on a rigid sinusoidal road against their frequency response (with the tyre
//! damper's c_t·ṙ input), and the start state on a ramp (the pitch sign).

use approx::assert_relative_eq;
use nalgebra::{DMatrix, DVector};

use super::super::beam::Beam;
use super::super::road::{Harmonics, Road};
use super::super::system::Crossing;
use super::super::vehicle::Vehicle;

/// Midspan deflection of a simply supported beam under a point load `p` at `a`
/// (influence line): P·a·(3L² − 4a²)/(48EI) for a ≤ L/2, symmetric beyond; 0 off the span.
fn influence(beam: &Beam, p: f64, a: f64) -> f64 {
    let l = beam.span();
    if !(0.0..=l).contains(&a) {
        return 0.0;
    }
    let a = a.min(l - a);
    p * a * (3.0 * l * l - 4.0 * a * a) / (48.0 * beam.ei())
}

/// Axle positions at step `n` (front axle at the entrance at n = 0).
fn positions(sim: &Crossing, n: usize) -> Vec<f64> {
    let v = sim.vehicle();
    let xf = sim.speed() * n as f64 * sim.dt();
    v.axles
        .iter()
        .map(|a| xf + a.offset - v.front_offset())
        .collect()
}

/// The static crossing is the sum of the axles' influence lines at every step. For a
/// moving force this is exact (cubic Hermite elements give exact nodal deflections under
/// point loads anywhere, and midspan is a node): 1e-9 of the peak is rounding. The truck
/// is coupled to the bridge through its tyres, so while the rear axles stand on the rigid
/// road its suspension carries a little of the front axle's share: below 1e-4 of the
/// peak (observed 1.4e-5; misplacing an axle by one 5 cm step of travel gives 1e-3). The paper's d_static is 0.3132 mm (docs/MODEL.md §5 case, 25 m/s).
#[test]
fn static_crossing_follows_the_influence_lines() {
    let force = Vehicle::force(1e5).unwrap();
    for (vehicle, tol) in [(force, 1e-9), (Vehicle::paper(), 1e-4)] {
        let sim = Crossing::new(Beam::paper(), vehicle, Road::Smooth, 25.0, 2e-3).unwrap();
        let st = sim.static_crossing().unwrap();
        let lines: Vec<f64> = (0..=sim.steps())
            .map(|n| {
                let xs = positions(&sim, n);
                sim.vehicle()
                    .axles
                    .iter()
                    .zip(xs)
                    .map(|(a, x)| influence(sim.beam(), a.load, x))
                    .sum()
            })
            .collect();
        let peak = lines.iter().cloned().fold(0.0, f64::max);
        let worst = st
            .midspan
            .iter()
            .zip(&lines)
            .map(|(s, l)| (s - l).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{}: worst {:.2e} of the peak {peak:e}",
            sim.vehicle().kind,
            worst / peak
        );
        assert!(
            worst <= tol * peak,
            "{}: {worst:e} vs {peak:e}",
            sim.vehicle().kind
        );
        if sim.vehicle().kind == "truck" {
            assert_relative_eq!(st.d_static() * 1e3, 0.3132, max_relative = 2e-4);
        }
    }
}

/// Steady-state complex response `Z` of `M z̈ + C ż + K z = Re(F e^{iωt})`: solves the real
/// 2n×2n form `[K − ω²M, −ωC; ωC, K − ω²M]·[Re Z; Im Z] = [Re F; Im F]`.
pub(super) fn harmonic_response(
    m: &DMatrix<f64>,
    c: &DMatrix<f64>,
    k: &DMatrix<f64>,
    f: (&DVector<f64>, &DVector<f64>),
    omega: f64,
) -> (DVector<f64>, DVector<f64>) {
    let n = m.nrows();
    let d = k - m * (omega * omega);
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, 0), (n, n)).copy_from(&d);
    a.view_mut((n, n), (n, n)).copy_from(&d);
    a.view_mut((0, n), (n, n)).copy_from(&(c * -omega));
    a.view_mut((n, 0), (n, n)).copy_from(&(c * omega));
    let mut b = DVector::zeros(2 * n);
    b.rows_mut(0, n).copy_from(f.0);
    b.rows_mut(n, n).copy_from(f.1);
    let z = a.lu().solve(&b).expect("not at an undamped resonance");
    (z.rows(0, n).clone_owned(), z.rows(n, n).clone_owned())
}

/// A beam so stiff that it is a rigid road for the vehicles below (200 m, EI = 3e15 N·m²:
/// a 5 kN axle at midspan deflects it 0.3 µm, against a 5 mm road amplitude).
fn rigid_beam() -> Beam {
    super::rigid_beam(200.0, 40)
}

/// One vehicle (single axle) at 20 m/s on `r = A·cos(2πx/λ)` with λ = 4 m (5 Hz) over the
/// rigid beam: the steady-state dynamic contact force must equal the closed-form
/// frequency response `−(k_t + iω c_t)(Z_tyre − A)` with `Z` from the vehicle's own
/// `(K − ω²M + iωC) Z = (k_t + iω c_t) A e_tyre`. Both the dense and the fast path.
///
/// The amplitude is measured over the last 4 s (20 whole periods, after 6 s in which the
/// slowest transient decays by e^{-11}). Why 1e-4 of the amplitude: the error is
/// Newmark's, second order in Δt (observed 1.6e-4 at Δt = 1 ms, 3.9e-5 at 0.5 ms), and
/// the beam's deflection is 6e-5 of the road; dropping the tyre damper's c_t·ṙ input (docs/MODEL.md §5) changes the force by 8% for
/// the quarter car and 47% for the sprung mass, and a wrong sign of ṙ by twice that.
#[test]
fn vehicles_on_a_sinusoidal_road_follow_their_frequency_response() {
    let (amp, lambda, v, dt) = (5e-3, 4.0, 20.0, 5e-4);
    let road = Road::Harmonics(Harmonics {
        n: vec![1.0 / lambda],
        amplitude: vec![amp],
        phase: vec![0.0],
    });
    let omega = 2.0 * std::f64::consts::PI * v / lambda;
    let vehicles = [
        Vehicle::quarter_car(400.0, 50.0, 2e4, 1.5e3, 2e5, 500.0),
        Vehicle::sprung_mass(500.0, 2e5, 3e3),
    ];
    for vehicle in vehicles {
        let vehicle = vehicle.unwrap();
        let axle = vehicle.axles[0];
        let tyre = axle.tyre.unwrap();
        // Closed form.
        let mut c = vehicle.damping.clone();
        c[(tyre.dof, tyre.dof)] += tyre.c;
        let k = vehicle.stiffness_on_rigid_road();
        let n = vehicle.dofs();
        let mut f_re = DVector::zeros(n);
        let mut f_im = DVector::zeros(n);
        f_re[tyre.dof] = tyre.k * amp;
        f_im[tyre.dof] = omega * tyre.c * amp;
        let (z_re, z_im) = harmonic_response(&vehicle.mass, &c, &k, (&f_re, &f_im), omega);
        // −(k + iωc)(Z − A)
        let (d_re, d_im) = (z_re[tyre.dof] - amp, z_im[tyre.dof]);
        let want = (
            -(tyre.k * d_re - omega * tyre.c * d_im),
            -(tyre.k * d_im + omega * tyre.c * d_re),
        );
        let want_abs = want.0.hypot(want.1);

        let sim = Crossing::new(rigid_beam(), vehicle.clone(), road.clone(), v, dt).unwrap();
        let dense = sim.simulate_dense(&[]).unwrap();
        let fast = sim.simulate(&[]).unwrap();
        for (path, r) in [("dense", &dense), ("fast", &fast)] {
            let steps = (4.0 / dt).round() as usize;
            let last = r.time.len() - 1;
            let (mut a, mut b) = (0.0, 0.0);
            for i in last - steps..last {
                let (s, co) = (omega * r.time[i]).sin_cos();
                let f = r.contact[0][i] - axle.load;
                a += 2.0 * f * co / steps as f64;
                b += 2.0 * f * s / steps as f64;
            }
            // F = Re(W e^{iωt}) = Re W cos ωt − Im W sin ωt.
            let err = (a - want.0).hypot(-b - want.1) / want_abs;
            eprintln!(
                "{} {path}: |F| {:.6e} N, closed form {want_abs:.6e} N, error {err:.2e}",
                sim.vehicle().kind,
                a.hypot(b)
            );
            assert!(err < 1e-4, "{} {path}: error {err:e}", sim.vehicle().kind);
        }
    }
}

/// The pitch sign and the start state: on a linear ramp r = s·x the truck starts with its
/// body at u_s = s·x_cg and pitch θ = s (nose up on a rising road, with axle offsets
/// positive forward), every unsprung mass at r(x_i), and no suspension spring
/// stretched, so every tyre spring carries exactly its static load (1e-12: rounding of
/// a 5×5 solve); at rest on a road that rises under it at ṙ = v·s, each tyre damper adds
/// c_t·ṙ. A flipped pitch sign or axle offset puts the front tyre 2·s·4 m = 8 cm off.
#[test]
fn the_start_state_on_a_ramp_is_the_rigid_pose() {
    let s = 0.01;
    let road = Road::Samples {
        x: vec![-1000.0, 1000.0],
        z: vec![-1000.0 * s, 1000.0 * s],
    };
    let truck = Vehicle::paper();
    let sim = Crossing::new(Beam::paper(), truck.clone(), road, 25.0, 2e-3).unwrap();
    let y = sim.vehicle_start().unwrap();
    let x_cg = -truck.front_offset();
    assert_relative_eq!(y[0], s * x_cg, max_relative = 1e-12);
    assert_relative_eq!(y[1], s, max_relative = 1e-12);
    for (i, a) in truck.axles.iter().enumerate() {
        assert_relative_eq!(y[2 + i], s * (x_cg + a.offset), max_relative = 1e-12);
    }
    let suspension = &truck.stiffness * &y;
    assert!(
        suspension.amax() < 1e-12 * truck.axles[0].load,
        "{suspension}"
    );
    for r in [sim.simulate_dense(&[]).unwrap(), sim.simulate(&[]).unwrap()] {
        for (a, f) in truck.axles.iter().zip(&r.contact) {
            let damper = a.tyre.unwrap().c * 25.0 * s;
            assert_relative_eq!(f[0], a.load + damper, max_relative = 1e-12);
        }
    }
}
