//! A coach on the approach track over a sinusoidal rail: the time integration's steady
//! state against the coach's frequency response, written here from its equations of
//! motion (force balance of every body, docs/MODEL.md §10) and not from the assembly of
//! `coach.rs`. Why it must hold: on the track before the bridge the coach is a linear
//! time-invariant system driven at one frequency, each wheelset with the phase of its
//! position; its steady-state amplitudes are the solution of one complex linear system.
//! A wrong lever arm, sign, DOF index, series spring or phase shows in the car body's
//! acceleration or in a wheel's load.

use nalgebra::{Complex, DMatrix, DVector};

use super::super::beam::{Basis, BeamParams, DampingModel, Modes};
use super::super::coach::{CoachParams, TrackSupport};
use super::super::road::{Harmonics, Road};
use super::super::system::{Crossing, Extent};
use super::super::vehicle::Vehicle;
use super::interaction::ice3;
use super::rail::rail_span;

/// One coach: axles at 0, 2.5, 19 and 21.5 m behind the first (bogie centres 19 m
/// apart, wheelbase 2.5 m), 150 kN each.
const AXLES: [f64; 4] = [0.0, 2.5, 19.0, 21.5];
const LOAD: f64 = 150e3;
const SUPPORT: TrackSupport = TrackSupport {
    stiffness: 2e8,
    damping: 1e5,
};

/// The steady-state complex amplitudes of (body bounce, wheel load of every wheelset
/// front to back) for the rail `a·cos(2π x/λ)` at speed `v`, from the equations of
/// motion: unknowns (z_c, θ_c, z₁, θ₁, z₂, θ₂, w₁₁, w₁₂, w₂₁, w₂₂), pitch positive with
/// the front up, arms forward from each centre.
fn frequency_response(p: &CoachParams, a: f64, lambda: f64, v: f64) -> (Complex<f64>, [f64; 4]) {
    let w = 2.0 * std::f64::consts::PI * v / lambda;
    let i = Complex::new(0.0, 1.0);
    let kc = 1.0 / (1.0 / p.contact_stiffness(LOAD) + 1.0 / SUPPORT.stiffness);
    let (s1, s2, sc) = (
        Complex::from(p.primary_k) + i * w * p.primary_c,
        Complex::from(p.secondary_k) + i * w * p.secondary_c,
        Complex::from(kc) + i * w * SUPPORT.damping,
    );
    // Forward positions: bogie centres, body centre, arms.
    let bogie = [-(AXLES[0] + AXLES[1]) / 2.0, -(AXLES[2] + AXLES[3]) / 2.0];
    let body = (bogie[0] + bogie[1]) / 2.0;
    let big_a = [bogie[0] - body, bogie[1] - body];
    let b = [-AXLES[0] - bogie[0], -AXLES[1] - bogie[0]];
    // The rail under wheelset (j, k): phase of its position behind the first axle.
    let rail: Vec<Complex<f64>> = AXLES
        .iter()
        .map(|x| a * Complex::from_polar(1.0, -2.0 * std::f64::consts::PI * x / lambda))
        .collect();
    let (zc, tc, z, t, wd) = (0, 1, [2, 4], [3, 5], |j: usize, k: usize| 6 + 2 * j + k);
    let mut d = DMatrix::<Complex<f64>>::zeros(10, 10);
    let mut f = DVector::<Complex<f64>>::zeros(10);
    let inertia = |m: f64| Complex::from(-w * w * m);
    d[(zc, zc)] += inertia(p.body_mass);
    d[(tc, tc)] += inertia(p.body_pitch_inertia);
    for j in 0..2 {
        // Secondary j: stretch e = z_j − z_c − A_j θ_c; force s2·e up on the body, down
        // on the bogie. Each row: inertia − Σ forces = 0, written as D q = f.
        let e = [(z[j], 1.0), (zc, -1.0), (tc, -big_a[j])];
        for &(col, g) in &e {
            d[(zc, col)] -= s2 * g;
            d[(tc, col)] -= s2 * big_a[j] * g;
            d[(z[j], col)] += s2 * g;
        }
        d[(z[j], z[j])] += inertia(p.bogie_mass);
        d[(t[j], t[j])] += inertia(p.bogie_pitch_inertia);
        for k in 0..2 {
            let arm = if j == 0 {
                b[k]
            } else {
                -AXLES[2 + k] - bogie[1]
            };
            // Primary (j, k): stretch e = w − z_j − arm θ_j; up on the bogie, down on
            // the wheelset.
            let e = [(wd(j, k), 1.0), (z[j], -1.0), (t[j], -arm)];
            for &(col, g) in &e {
                d[(z[j], col)] -= s1 * g;
                d[(t[j], col)] -= s1 * arm * g;
                d[(wd(j, k), col)] += s1 * g;
            }
            d[(wd(j, k), wd(j, k))] += inertia(p.wheelset_mass) + sc;
            f[wd(j, k)] = sc * rail[2 * j + k];
        }
    }
    let q = d.lu().solve(&f).expect("a regular dynamic stiffness");
    let loads = [0, 1, 2, 3].map(|n| (sc * (q[6 + n] - rail[n])).norm());
    (-w * w * q[zc], loads)
}

/// The amplitude of the harmonic of circular frequency `w` in `y` sampled at `dt` over
/// the samples `from..to` (a whole number of periods): the trapezoidal rule integrates a
/// periodic trigonometric polynomial exactly, so only the integration's own error is left.
fn amplitude(y: &[f64], dt: f64, w: f64, from: usize, to: usize) -> f64 {
    let (mut c, mut s) = (0.0, 0.0);
    for (n, v) in y.iter().enumerate().take(to).skip(from) {
        let t = n as f64 * dt;
        c += v * (w * t).cos();
        s += v * (w * t).sin();
    }
    let n = (to - from) as f64;
    2.0 * c.hypot(s) / n
}

/// At 25 m/s over λ = 25 m (1 Hz: the body's bounce, 0.86 Hz) and λ = 4.2 m (6 Hz: the
/// bogies' bounce, 5.9 Hz) the body's acceleration and every wheel's load amplitude over
/// the last 5 s of 500 m of approach track are the frequency response's to 3e-4: the
/// transients (ζ ≈ 0.15 of the slowest mode) decay to e⁻¹² by then, and what is left is
/// the average-acceleration rule's period error at 0.5 ms, (ω·dt)²/12 ≈ 3e-4 for the
/// wheelsets' 45 Hz mode, of which 6e-5 reaches the amplitudes (measured). On both the
/// fast path and the interaction path.
#[test]
fn steady_state_is_the_coachs_frequency_response() {
    let p = ice3();
    let axles: Vec<(f64, f64)> = AXLES.iter().map(|&x| (x, LOAD)).collect();
    let (v, a, dt, approach) = (25.0, 1e-3, 5e-4, 500.0);
    for lambda in [25.0, 25.0 / 6.0] {
        let road = Road::Harmonics(Harmonics {
            n: vec![1.0 / lambda],
            amplitude: vec![a],
            phase: vec![0.3],
        });
        let beam = BeamParams {
            elements_per_span: vec![10],
            basis: Basis::Modes(Modes::All),
            ..rail_span(DampingModel::Rayleigh)
        }
        .check()
        .unwrap();
        let vehicle = Vehicle::train_interaction(&axles, &p, &SUPPORT).unwrap();
        let extent = Extent {
            approach_m: approach,
            tail_s: 0.0,
        };
        let c = Crossing::with_extent(beam, vehicle, road, v, dt, extent).unwrap();
        let (body, loads) = frequency_response(&p, a, lambda, v);
        let w = 2.0 * std::f64::consts::PI * v / lambda;
        let period = 2.0 * std::f64::consts::PI / w;
        // The front axle reaches the bridge at approach / v: a whole number of periods
        // that ends before it.
        let to = ((approach / v) / dt).floor() as usize - 2;
        let from = to - ((5.0 / period).floor() * period / dt).round() as usize;
        for r in [
            c.simulate(&[]).unwrap(),
            c.simulate_interaction(&[]).unwrap(),
        ] {
            let got = amplitude(&r.body_acceleration[0], dt, w, from, to);
            approx::assert_relative_eq!(got, body.norm(), max_relative = 3e-4);
            for (k, want) in loads.iter().enumerate() {
                let got = amplitude(&r.contact[k], dt, w, from, to);
                approx::assert_relative_eq!(got, *want, max_relative = 3e-4);
            }
        }
    }
}
