//! Unilateral tyre contact (issue #11). Why each test exists:
//!
//! - [`quarter_car_jump_converges_to_an_event_located_reference`]: the only check of the
//!   unilateral physics against something outside the crate. A quarter car jumps off a
//!   bump on a rigid road; an RK4 integration written here, which locates take-off and
//!   landing to machine precision, is the reference. It catches a wrong lift or landing
//!   rule, a missing weight on the airborne vehicle and a first-order error in the
//!   per-step active set.
//! - [`bridge_carries_exactly_the_recorded_contact_forces`]: the bridge side of the
//!   contact law. The bridge alone, driven by the recorded tyre forces as moving loads,
//!   must reproduce the coupled midspan history: an airborne tyre puts no load on the
//!   bridge (neither its spring nor its static load), a landed one puts exactly its force.
//! - [`unilateral_equals_bilateral_while_every_tyre_stays_on`]: the active-set iteration
//!   must be invisible, bit for bit, when no tyre lifts (the paper's case keeps its
//!   numbers whatever the contact model).
//! - [`dense_and_fast_agree_on_a_class_d_road`]: the two implementations of the active
//!   set (dense reference path and modal Woodbury path) on a road where every tyre of
//!   the truck leaves the surface several times.
//! - [`unilateral_forces_are_never_tensile`]: the defining property, on rough roads,
//!   both speeds, with and without TMD, and on the d_max-only path.
//! - [`contact_sweep_flips_violated_tyres`]: the lift/land rule and the least-index
//!   fallback of one active-set sweep.

use nalgebra::DVector;

use super::super::beam::Beam;
use super::super::road::{IsoProfile, Road};
use super::super::system::{contact_sweep, Contact, Crossing, Kinematics, Newmark, Response, Tmd};
use super::super::vehicle::{Vehicle, G};

/// Largest |a − b| over two series, relative to the largest |a| (0 for a zero series).
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let peak = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    if peak == 0.0 {
        diff
    } else {
        diff / peak
    }
}

/// The paper's scenario-1 TMD with a near-optimal design.
fn one_tmd() -> [Tmd; 1] {
    [Tmd {
        at: 18,
        mass: 4498.2,
        k: 1.696e7,
        c: 8.05e4,
    }]
}

/// The paper crossing (truck, 34-element bridge) on ISO class `class`, seed `seed`.
/// The paper case with every bridge mode (the fast path equals the dense one to rounding).
fn paper(class: char, seed: u64, speed: f64, contact: Contact) -> Crossing {
    let road = IsoProfile::class(class, seed).unwrap().generate().unwrap();
    Crossing::new(
        super::paper_all_modes(),
        Vehicle::paper(),
        road,
        speed,
        2e-3,
    )
    .unwrap()
    .with_contact(contact)
}

/// A beam so stiff that it is a rigid road for the quarter car (EI = 3e15 N·m², 1000 kg/m,
/// as `closed_forms::rigid_beam`), 30 m long so that a crossing at 20 m/s lasts 1.5 s:
/// the car's 4.4 kN at midspan deflects it PL³/48EI = 0.8 nm, which moves the tyre
/// force by k_t·0.8 nm = 2e-4 N.
fn rigid_beam() -> Beam {
    super::rigid_beam(30.0, 10)
}

/// A quarter car (SI units: kg, N/m, N·s/m).
#[derive(Debug, Clone, Copy)]
struct QuarterCar {
    ms: f64,
    mu: f64,
    ks: f64,
    cs: f64,
    kt: f64,
    ct: f64,
}

impl QuarterCar {
    /// A light car (sprung 1.1 Hz, wheel hop 10.5 Hz on the road) that a 5 cm bump at
    /// 72 km/h throws off the road for about 33 ms.
    const LIGHT: Self = Self {
        ms: 400.0,
        mu: 50.0,
        ks: 2e4,
        cs: 1.5e3,
        kt: 2e5,
        ct: 500.0,
    };

    fn vehicle(&self) -> Vehicle {
        Vehicle::quarter_car(self.ms, self.mu, self.ks, self.cs, self.kt, self.ct).unwrap()
    }

    /// Static tyre load P (N).
    fn load(&self) -> f64 {
        (self.ms + self.mu) * G
    }
}

/// A raised-cosine bump `r = H/2·(1 − cos(2π(x − x₀)/ℓ))` on `[x₀, x₀ + ℓ]`, 0 elsewhere
/// (m): C¹, its curvature jumps at both ends.
#[derive(Debug, Clone, Copy)]
struct Bump {
    x0: f64,
    len: f64,
    height: f64,
}

impl Bump {
    const FIVE_CM: Self = Self {
        x0: 5.0,
        len: 1.0,
        height: 0.05,
    };

    /// Elevation (m) and slope (-) at `x`.
    fn at(&self, x: f64) -> (f64, f64) {
        let s = x - self.x0;
        if !(0.0..=self.len).contains(&s) {
            return (0.0, 0.0);
        }
        let k = 2.0 * std::f64::consts::PI / self.len;
        let (sin, cos) = (k * s).sin_cos();
        (0.5 * self.height * (1.0 - cos), 0.5 * self.height * k * sin)
    }

    /// The bump as a samples road every `dx` (m). Linear interpolation is off by at most
    /// `dx²/8·max|r''|` in r and `dx/2·max|r''|` in the slope, `max|r''| = H/2·k²`.
    fn samples(&self, dx: f64) -> Road {
        let n = (self.len / dx).round() as usize;
        let (x, z) = (0..=n)
            .map(|i| {
                let x = self.x0 + self.len * i as f64 / n as f64;
                (x, self.at(x).0)
            })
            .unzip();
        Road::Samples { x, z }
    }
}

/// The quarter car on a rigid road with unilateral contact, integrated independently of
/// the crate: classical RK4 on `y = [u_s, v_s, u_u, v_u]` (from static equilibrium,
/// upwards),
///   m_s ü_s = −f_s,  m_u ü_u = f_s + F − P,  f_s = k_s (u_s − u_u) + c_s (v_s − v_u),
/// with F = g = P − k_t (u_u − r) − c_t (v_u − ṙ) on the road and F = 0 off it (its
/// weight P then pulls the wheel down). The instants where g crosses zero are found by
/// bisection on the RK4 step length, and the steps also stop at the bump's ends (its
/// curvature jumps there), so that every RK4 step integrates a smooth right-hand side.
struct Reference {
    car: QuarterCar,
    bump: Bump,
    speed: f64,
    /// RK4 step (s).
    h: f64,
    t: f64,
    y: [f64; 4],
    on: bool,
    /// Take-off and landing instants so far (s).
    switches: Vec<f64>,
}

impl Reference {
    fn new(car: QuarterCar, bump: Bump, speed: f64, h: f64) -> Self {
        Self {
            car,
            bump,
            speed,
            h,
            t: 0.0,
            y: [0.0; 4],
            on: true,
            switches: Vec::new(),
        }
    }

    /// g: the contact force on the road, the would-be force off it (N).
    fn g(&self, t: f64, y: &[f64; 4]) -> f64 {
        let (r, slope) = self.bump.at(self.speed * t);
        self.car.load() - self.car.kt * (y[2] - r) - self.car.ct * (y[3] - slope * self.speed)
    }

    fn rhs(&self, t: f64, y: &[f64; 4], on: bool) -> [f64; 4] {
        let c = &self.car;
        let fs = c.ks * (y[0] - y[2]) + c.cs * (y[1] - y[3]);
        let f = if on { self.g(t, y) } else { 0.0 };
        [y[1], -fs / c.ms, y[3], (fs + f - c.load()) / c.mu]
    }

    fn rk4(&self, t: f64, y: &[f64; 4], h: f64, on: bool) -> [f64; 4] {
        let add = |a: &[f64; 4], b: &[f64; 4], s: f64| std::array::from_fn(|i| a[i] + s * b[i]);
        let k1 = self.rhs(t, y, on);
        let k2 = self.rhs(t + h / 2.0, &add(y, &k1, h / 2.0), on);
        let k3 = self.rhs(t + h / 2.0, &add(y, &k2, h / 2.0), on);
        let k4 = self.rhs(t + h, &add(y, &k3, h), on);
        std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    /// Whether g at (t, y) says that the current mode is wrong.
    fn violated(&self, t: f64, y: &[f64; 4]) -> bool {
        let g = self.g(t, y);
        if self.on {
            g < 0.0
        } else {
            g > 0.0
        }
    }

    /// Integrates to `t_end` (s).
    fn advance(&mut self, t_end: f64) {
        let breaks = [
            self.bump.x0 / self.speed,
            (self.bump.x0 + self.bump.len) / self.speed,
        ];
        while self.t < t_end {
            let mut stop = t_end.min(self.t + self.h);
            for b in breaks {
                if b > self.t && b < stop {
                    stop = b;
                }
            }
            let y1 = self.rk4(self.t, &self.y, stop - self.t, self.on);
            if !self.violated(stop, &y1) {
                (self.t, self.y) = (stop, y1);
                continue;
            }
            // g changed sign within the step: bisect on the step length down to rounding.
            let (mut lo, mut hi) = (0.0, stop - self.t);
            loop {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                let ym = self.rk4(self.t, &self.y, mid, self.on);
                if self.violated(self.t + mid, &ym) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            self.y = self.rk4(self.t, &self.y, hi, self.on);
            self.t += hi;
            self.on = !self.on;
            self.switches.push(self.t);
        }
    }

    /// Contact force (N) at the current time.
    fn force(&self) -> f64 {
        if self.on {
            self.g(self.t, &self.y)
        } else {
            0.0
        }
    }

    /// The contact force at every time of `times` (ascending, s).
    fn forces(&mut self, times: &[f64]) -> Vec<f64> {
        times
            .iter()
            .map(|&t| {
                self.advance(t);
                self.force()
            })
            .collect()
    }
}

/// Steps of axle 0 off the surface (recorded force exactly 0): (first such time, first
/// time back on the surface), s.
fn airborne(r: &Response) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for (t, f) in r.time.iter().zip(&r.contact[0]) {
        match (start, *f == 0.0) {
            (None, true) => start = Some(*t),
            (Some(s), false) => {
                out.push((s, *t));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// A quarter car that a 5 cm bump at 20 m/s throws off a rigid road (bilateral, its tyre
/// would pull with −4.2 kN) against [`Reference`], for Δt = 1, 0.5, 0.25, 0.125 ms.
///
/// Why second order: with the damper in it, the would-be force g is continuous in time,
/// so the contact force max(0, g) is continuous too and only its slope jumps at take-off
/// and landing. Newmark's average-acceleration rule with the active set at t_{n+1} then
/// keeps its global Δt² error: the step holding a switch has a local error of O(Δt²)
/// instead of O(Δt³), and there are only two of them. A scheme that decided the set at
/// t_n (lagged), or that dropped the wheel's weight in flight, is first order or simply
/// wrong. Observed worst force errors: 6.77, 1.71, 0.429, 0.108 N (2.5e-5 of P at
/// 0.125 ms), ratios 3.96, 3.98, 3.96.
///
/// Tolerances: every halving of Δt must divide the worst error by more than 3.5 (order
/// above 1.8; first order gives 2), and the error at 0.125 ms must stay below 4e-5·P =
/// 0.18 N (the Δt² extrapolation of the 1 ms error, 0.106 N, with 65% margin for the
/// irregular part that the switching steps add). Errors not the crate's are far below
/// that: the road sampled every µm is off by 5e-3 N in c_t·ṙ at most
/// (dx/2·H/2·k²·v·c_t; sampled every 10 µm it bent the last ratio to 3.7), the rigid
/// beam by 2e-4 N, and the reference itself is converged (RK4 at 10 µs and at 5 µs
/// agree to 5e-11 N; asserted below 1e-6 N).
///
/// The crate's airborne steps must also sit within one Δt of the reference's flight.
#[test]
fn quarter_car_jump_converges_to_an_event_located_reference() {
    let (car, bump, speed) = (QuarterCar::LIGHT, Bump::FIVE_CM, 20.0);
    let road = bump.samples(1e-6);
    let sim = |dt: f64, contact| {
        Crossing::new(rigid_beam(), car.vehicle(), road.clone(), speed, dt)
            .unwrap()
            .with_contact(contact)
    };
    // Bilateral, the tyre would pull: the car really jumps.
    let bil = sim(5e-4, Contact::Bilateral).simulate(&[]).unwrap();
    assert!(
        bil.min_contact_force()[0] < -0.5 * car.load(),
        "{:?}",
        bil.min_contact_force()
    );

    let mut errors = Vec::new();
    for dt in [1e-3, 5e-4, 2.5e-4, 1.25e-4] {
        let r = sim(dt, Contact::Unilateral).simulate(&[]).unwrap();
        let mut reference = Reference::new(car, bump, speed, 1e-5);
        let want = reference.forces(&r.time);
        let worst = r.contact[0]
            .iter()
            .zip(&want)
            .fold(0.0f64, |m, (f, w)| m.max((f - w).abs()));
        let sw = &reference.switches;
        let flights = airborne(&r);
        eprintln!(
            "dt {dt:e} s: worst force error {worst:.4} N ({:.2e} of P); reference take-off \
             and landing {sw:?} s, crate airborne {flights:?}",
            worst / car.load()
        );
        // One flight of about 33 ms, resolved by the crate to within a step at each end.
        assert_eq!(sw.len(), 2, "{sw:?}");
        assert!(sw[1] - sw[0] > 0.03, "{sw:?}");
        assert_eq!(flights.len(), 1, "{flights:?}");
        let (up, down) = flights[0];
        assert!((up - sw[0]).abs() <= dt && (down - sw[1]).abs() <= dt);
        errors.push(worst);
    }
    for w in errors.windows(2) {
        assert!(w[0] / w[1] > 3.5, "error ratios of {errors:?}");
    }
    assert!(errors[3] < 4e-5 * car.load(), "{errors:?}");

    // The reference is converged far below the crate's errors.
    let times: Vec<f64> = sim(1.25e-4, Contact::Unilateral)
        .simulate(&[])
        .unwrap()
        .time;
    let a = Reference::new(car, bump, speed, 1e-5).forces(&times);
    let b = Reference::new(car, bump, speed, 5e-6).forces(&times);
    let self_err = a
        .iter()
        .zip(&b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    eprintln!("reference at 10 µs vs 5 µs: {self_err:.2e} N");
    assert!(self_err < 1e-6, "{self_err}");
}

/// The bridge rows of the coupled equations are `M_b ü + C_b u̇ + K_b u = −Σ F_i N_i(x_i)`
/// with F_i the tyre's contact force at t_{n+1}, 0 while airborne. So the bridge alone,
/// integrated by the same Newmark rule under the recorded forces as moving loads, must
/// give the coupled midspan history to rounding (1e-9 of its peak; observed 5e-11 to
/// 7e-11, the conditioning of the bridge-alone solve). Keeping an airborne tyre's static load or spring on the bridge, or taking a
/// landed tyre's force without its damper, breaks this by percents. Class D road (every
/// axle of the truck lifts), both contact models, dense and fast path.
#[test]
fn bridge_carries_exactly_the_recorded_contact_forces() {
    for contact in [Contact::Unilateral, Contact::Bilateral] {
        let sim = paper('D', 0, 25.0, contact);
        let beam = sim.beam();
        let vehicle = sim.vehicle();
        let (k, m) = beam.assemble();
        let c = &k * beam.rayleigh_beta();
        let nb = beam.free_dofs();
        let mid = beam.shape_at(beam.span() / 2.0);
        let midspan = |u: &DVector<f64>| -> f64 {
            -mid.iter()
                .filter_map(|&(d, n)| d.map(|d| u[d] * n))
                .sum::<f64>()
        };
        for r in [sim.simulate(&[]).unwrap(), sim.simulate_dense(&[]).unwrap()] {
            if contact == Contact::Unilateral {
                assert!(
                    r.contact_lost().iter().all(|&l| l),
                    "{:?}",
                    r.contact_lost()
                );
            }
            // The recorded forces as moving loads (the axle positions of Crossing::new).
            let load = |step: usize| {
                let mut f = DVector::zeros(nb);
                let front = front_axle_at(&sim, step);
                for (i, axle) in vehicle.axles.iter().enumerate() {
                    let x = front + axle.offset - vehicle.front_offset();
                    if (0.0..=beam.span()).contains(&x) {
                        for (d, n) in beam.shape_at(x) {
                            if let Some(d) = d {
                                f[d] -= r.contact[i][step] * n;
                            }
                        }
                    }
                }
                f
            };
            let nm = Newmark::average_acceleration(sim.dt());
            let a = m.clone().cholesky().unwrap().solve(&load(0));
            let mut s = Kinematics {
                u: DVector::zeros(nb),
                v: DVector::zeros(nb),
                a,
            };
            let mut alone = vec![midspan(&s.u)];
            for step in 1..r.time.len() {
                nm.step_dense(&m, &c, &k, &load(step), &mut s).unwrap();
                alone.push(midspan(&s.u));
            }
            let e = rel_diff(&r.midspan, &alone);
            eprintln!("{contact:?}: bridge alone vs coupled midspan {e:.1e}");
            assert!(e < 1e-9, "{contact:?}: {e}");
        }
    }
}

/// Position of the front axle at `step` (m), as `Crossing::new` computes it.
fn front_axle_at(sim: &Crossing, step: usize) -> f64 {
    sim.speed() * step as f64 * sim.dt()
}

/// On a class C road (seed 0) at 25 m/s the truck's smallest tyre force is positive, so
/// the unilateral model must give exactly the bilateral numbers: every output, bit for
/// bit, on the fast, the d_max-only and the dense path, without and with a TMD (the active
/// set is settled by the first solve, whose arithmetic is the bilateral step's).
#[test]
fn unilateral_equals_bilateral_while_every_tyre_stays_on() {
    let bil = paper('C', 0, 25.0, Contact::Bilateral);
    let uni = paper('C', 0, 25.0, Contact::Unilateral);
    for tmds in [&[][..], &one_tmd()[..]] {
        let b = bil.simulate(tmds).unwrap();
        let min = b.min_contact_force();
        assert!(min.iter().all(|&f| f > 0.0), "{min:?}");
        assert_eq!(b.contact_lost(), vec![false; 3]);
        assert_eq!(uni.simulate(tmds).unwrap(), b);
        assert_eq!(
            uni.d_max(tmds).unwrap().to_bits(),
            bil.d_max(tmds).unwrap().to_bits()
        );
    }
    assert_eq!(
        uni.simulate_dense(&one_tmd()).unwrap(),
        bil.simulate_dense(&one_tmd()).unwrap()
    );
}

/// Class D road, seed 0, 25 m/s, with the scenario-1 TMD: the bilateral tyres pull with
/// up to 36 kN, so the unilateral truck loses contact on every axle. The dense path and
/// the fast path must agree to 1e-9 of each output's peak (the fast path is exact
/// algebra on the same equations; observed 2.5e-13 to 3.8e-11), including where each tyre is
/// in the air.
#[test]
fn dense_and_fast_agree_on_a_class_d_road() {
    let bil = paper('D', 0, 25.0, Contact::Bilateral)
        .simulate(&[])
        .unwrap();
    assert!(
        bil.min_contact_force().iter().all(|&f| f < -5e3),
        "{:?}",
        bil.min_contact_force()
    );
    let sim = paper('D', 0, 25.0, Contact::Unilateral);
    let tmd = one_tmd();
    let (fast, dense) = (
        sim.simulate(&tmd).unwrap(),
        sim.simulate_dense(&tmd).unwrap(),
    );
    for (name, a, b) in [
        ("midspan", &fast.midspan, &dense.midspan),
        (
            "acceleration",
            &fast.midspan_acceleration,
            &dense.midspan_acceleration,
        ),
        ("node_max", &fast.node_max, &dense.node_max),
        ("stroke", &fast.stroke[0], &dense.stroke[0]),
    ]
    .into_iter()
    .chain(
        fast.contact
            .iter()
            .zip(&dense.contact)
            .map(|(a, b)| ("contact", a, b)),
    ) {
        let e = rel_diff(a, b);
        eprintln!("{name}: dense vs fast {e:.1e}");
        assert!(e < 1e-9, "{name}: {e}");
    }
    for (i, (a, b)) in fast.contact.iter().zip(&dense.contact).enumerate() {
        let steps = a.iter().filter(|f| **f == 0.0).count();
        assert!(steps > 0, "axle {i} stays on the road");
        // The same steps in the air, up to one whose force is a rounding error from 0.
        let differ = a
            .iter()
            .zip(b)
            .filter(|(x, y)| (**x == 0.0) != (**y == 0.0))
            .count();
        assert!(differ <= 1, "axle {i}: {differ} steps differ in contact");
    }
    assert_eq!(fast.contact_lost(), vec![true; 3]);
}

/// A unilateral tyre carries no tension: every recorded force is ≥ 0, and exactly 0
/// somewhere on every axle that lost contact. Classes D and E, four roads each, at 90 and
/// 50 km/h, without and with a TMD; also the d_max-only path gives the full path's d_max
/// (it runs the same active set without recording forces).
#[test]
fn unilateral_forces_are_never_tensile() {
    let mut lost = 0;
    for class in ['D', 'E'] {
        for seed in 0..4 {
            for speed in [25.0, 13.89] {
                let sim = paper(class, seed, speed, Contact::Unilateral);
                for tmds in [&[][..], &one_tmd()[..]] {
                    let r = sim.simulate(tmds).unwrap();
                    for (i, f) in r.contact.iter().enumerate() {
                        let neg = f.iter().filter(|f| **f < 0.0).count();
                        assert_eq!(neg, 0, "class {class} seed {seed} {speed} m/s axle {i}");
                    }
                    for (min, l) in r.min_contact_force().iter().zip(r.contact_lost()) {
                        assert_eq!(l, *min == 0.0);
                        lost += usize::from(l);
                    }
                    assert_eq!(
                        sim.d_max(tmds).unwrap().to_bits(),
                        r.d_max().to_bits(),
                        "class {class} seed {seed} {speed} m/s"
                    );
                }
            }
        }
    }
    // Most of the 96 axle crossings lift at some point: the property is exercised.
    eprintln!("{lost} of 96 axle crossings lost contact");
    assert!(lost > 48, "{lost}");
}

/// One sweep lifts a tyre on the surface whose force is negative and lands a lifted one
/// whose would-be force is positive; a force of exactly 0 changes nothing; with `single`
/// only the first violated tyre flips (Murty's least-index rule).
#[test]
fn contact_sweep_flips_violated_tyres() {
    let force = [-1.0, 2.0, 3.0, 0.0, 0.0, -4.0];
    let mut on = [true, false, true, true, false, false];
    assert!(contact_sweep(&force, &mut on, false));
    assert_eq!(on, [false, true, true, true, false, false]);
    assert!(!contact_sweep(
        &[1.0, 0.0, -1.0],
        &mut [true, true, false],
        false
    ));
    let mut on = [true, true, false];
    assert!(contact_sweep(&[1.0, -1.0, 5.0], &mut on, true));
    assert_eq!(on, [true, false, false]);
}
