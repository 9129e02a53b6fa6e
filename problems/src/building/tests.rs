//! Checks of the building model against closed forms, an independent implementation and
//! physical invariants.
//!
//! - `reference.json` comes from `scripts/building_reference.py`: numpy/scipy code written
//!   separately from this module to the same conventions, whose stationary RMS values
//!   agree between a Lyapunov solution and a direct frequency integral of |H|²S to ≤ 8e-13
//!   and whose record responses agree between `scipy.signal.lsim` and its own
//!   matrix-exponential propagator to ≤ 3e-15;
//! - closed forms: a uniform building's frequencies, the SDOF RMS under white noise,
//!   Warburton's optimum TMD;
//! - invariants: a stiff TMD is a floor mass, a TMD without a spring leaves the building
//!   finite, synthetic records reproduce the Lyapunov RMS within Monte-Carlo error.

use approx::assert_relative_eq;
use serde_json::Value;
use tmdopt_algorithms::SingleObjective;
use tmdopt_algorithms::{solver, Budget, Executor, Problem};

use super::config::*;
use super::history::Propagator;
use super::model::{Building, Damping, Quantity, Tmd};
use super::problem::BuildingTmd;
use super::stationary::{rms, Spectrum};
use super::tmd_config::BuildingTmdConfig;
use crate::build::{BuildContext, NoFiles};

const REFERENCE: &str = include_str!("reference.json");

fn reference() -> Value {
    serde_json::from_str(REFERENCE).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn building_of(inputs: &Value) -> Building {
    let d = &inputs["damping"];
    let zeta = d["zeta"].as_f64().unwrap();
    let damping = match d["type"].as_str().unwrap() {
        "modal" => Damping::Modal { zeta },
        _ => {
            let m = floats(&d["modes"]);
            Damping::Rayleigh {
                zeta,
                modes: [m[0] as usize, m[1] as usize],
            }
        }
    };
    Building::new(
        floats(&inputs["masses"]),
        floats(&inputs["stiffnesses"]),
        None,
        damping,
    )
    .unwrap()
}

fn tmds_of(inputs: &Value) -> Vec<Tmd> {
    inputs["tmds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| Tmd {
            at: t["floor"].as_u64().unwrap() as usize,
            mass: t["mass"].as_f64().unwrap(),
            k: t["stiffness"].as_f64().unwrap(),
            c: t["damping"].as_f64().unwrap(),
        })
        .collect()
}

fn spectrum_of(e: &Value) -> Spectrum {
    let g = |k: &str| e[k].as_f64().unwrap();
    match e["type"].as_str().unwrap() {
        "white" => Spectrum::WhiteNoise { s0: g("S0") },
        "kanai_tajimi" => Spectrum::KanaiTajimi {
            s0: g("S0"),
            omega_g: g("omega_g"),
            zeta_g: g("zeta_g"),
        },
        _ => Spectrum::CloughPenzien {
            s0: g("S0"),
            omega_g: g("omega_g"),
            zeta_g: g("zeta_g"),
            omega_f: g("omega_f"),
            zeta_f: g("zeta_f"),
        },
    }
}

/// Responses of a kind from a full response vector.
fn kinds(v: &[f64], floors: usize, tmds: usize) -> [(&'static str, Vec<f64>); 5] {
    [
        ("displacement", Quantity::Displacement),
        ("drift", Quantity::Drift),
        ("acceleration", Quantity::Acceleration),
        ("stroke", Quantity::Stroke),
        ("base_shear", Quantity::BaseShear),
    ]
    .map(|(k, q)| (k, v[super::model::rows_of(q, floors, tmds)].to_vec()))
}

fn expected(v: &Value, key: &str) -> Vec<f64> {
    match &v[key] {
        Value::Array(_) => floats(&v[key]),
        x => vec![x.as_f64().unwrap()],
    }
}

/// Frequencies and every stationary RMS response of four buildings (white noise,
/// Kanai–Tajimi with modal damping, Clough–Penzien with Rayleigh damping and two TMDs, a
/// ten-storey building) against the independent scipy implementation.
///
/// Tolerance: 1e-9 relative for frequencies, displacements, drifts, strokes and base
/// shear (both sides are exact up to rounding; the reference's two methods agree to
/// 8e-13). Absolute accelerations 1e-8: `r P rᵀ` with `r = −M⁻¹(K, C)` cancels terms
/// ~10⁴ times its value, so our Lyapunov form loses ~1e-9 there (the reference, which
/// solves the dual equation per output, was checked at 40 digits). A wrong filter sign,
/// a damping matrix off by a mass factor or a TMD on the wrong floor moves these by
/// percent.
#[test]
fn stationary_responses_match_the_independent_reference() {
    let r = reference();
    for name in [
        "sdof_white",
        "three_storey_kt_modal",
        "three_storey_cp_rayleigh_two_tmds",
        "ten_storey_white",
    ] {
        let case = &r["cases"][name];
        let inputs = &case["inputs"];
        let b = building_of(inputs);
        let tmds = tmds_of(inputs);
        let sys = b.with_tmds(&tmds);
        for (got, key) in [
            (b.frequencies_hz(), "bare_frequencies_hz"),
            (sys.frequencies_hz(), "frequencies_hz"),
        ] {
            let want = floats(&case[key]);
            assert_eq!(got.len(), want.len(), "{name} {key}");
            for (g, w) in got.iter().zip(&want) {
                assert_relative_eq!(*g, *w, max_relative = 1e-9);
            }
        }
        let v = rms(&sys, &spectrum_of(&inputs["excitation"]));
        for (key, got) in kinds(&v, b.floors(), tmds.len()) {
            let want = expected(&case["rms"], key);
            assert_eq!(got.len(), want.len(), "{name} {key}");
            let tol = if key == "acceleration" { 1e-8 } else { 1e-9 };
            for (g, w) in got.iter().zip(&want) {
                assert_relative_eq!(*g, *w, max_relative = tol);
            }
        }
    }
}

/// The record case: peaks of every response and the roof's time series against
/// `scipy.signal.lsim` (first-order hold, exact for a piecewise-linear record).
/// Tolerance 1e-9 of the peak: both are exact discretisations, they differ only by the
/// matrix exponentials' rounding (~1e-13); sampling the peak at the wrong step or a
/// zero-order hold is off by ~1e-3.
#[test]
fn record_response_matches_the_independent_reference() {
    let r = reference();
    let case = &r["cases"]["three_storey_record"];
    let inputs = &case["inputs"];
    let (b, tmds) = (building_of(inputs), tmds_of(inputs));
    let dt = inputs["record"]["dt"].as_f64().unwrap();
    let n = inputs["record"]["samples"].as_u64().unwrap() as usize;
    let tau = std::f64::consts::TAU;
    let a: Vec<f64> = (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            2.0 * (tau * 1.3 * t).sin() * (-0.25 * t).exp() + 0.8 * (tau * 4.1 * t + 0.3).sin()
        })
        .collect();
    let sys = b.with_tmds(&tmds);
    let h = Propagator::new(&sys, dt).run(&a, &[b.floors() - 1]);
    for (key, got) in kinds(&h.peak, b.floors(), tmds.len()) {
        for (g, w) in got.iter().zip(&expected(&case["peak"], key)) {
            assert_relative_eq!(*g, *w, max_relative = 1e-9);
        }
    }
    let series = case["top_displacement_series"].as_array().unwrap();
    let peak = h.peak[b.floors() - 1];
    for p in series {
        let (t, x) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        let k = (t / dt).round() as usize;
        assert!((h.series[0][k] - x).abs() <= 1e-9 * peak, "t = {t}");
    }
    assert_eq!(series.len(), 101);
}

/// A uniform shear building's frequencies are `ω_j = 2√(k/m) sin((2j − 1)π/(2(2n+1)))`
/// (to 1e-9: the symmetric eigensolver is accurate to ~1e-14 here; a stiffness matrix
/// with a free instead of a fixed base fails by a factor).
#[test]
fn uniform_building_frequencies_are_the_closed_form() {
    for n in [1, 2, 5, 10, 20] {
        let (m, k) = (3.6e5, 6.5e8);
        let b = Building::new(vec![m; n], vec![k; n], None, Damping::Modal { zeta: 0.02 }).unwrap();
        for (j, w) in b.modes().omega.iter().enumerate() {
            let exact = 2.0
                * (k / m).sqrt()
                * ((2 * j + 1) as f64 * std::f64::consts::PI / (2.0 * (2 * n + 1) as f64)).sin();
            assert_relative_eq!(*w, exact, max_relative = 1e-9);
        }
    }
}

/// SDOF under white-noise base acceleration: σ² = π S₀ / (2ζω₀³) for the relative
/// displacement, and σ_a = ω₀² σ √(1 + 4ζ²) for the absolute acceleration (exact; 1e-10).
#[test]
fn sdof_white_noise_rms_is_the_closed_form() {
    for (zeta, f0, s0) in [(0.02, 1.0, 0.01), (0.1, 3.0, 2e-3), (0.5, 0.3, 1.0)] {
        let w0 = std::f64::consts::TAU * f0;
        let b = Building::new(
            vec![1e3],
            vec![1e3 * w0 * w0],
            None,
            Damping::Modal { zeta },
        )
        .unwrap();
        let v = rms(&b.with_tmds(&[]), &Spectrum::WhiteNoise { s0 });
        let sigma = (std::f64::consts::PI * s0 / (2.0 * zeta * w0.powi(3))).sqrt();
        assert_relative_eq!(v[0], sigma, max_relative = 1e-10);
        assert_relative_eq!(
            v[2],
            w0 * w0 * sigma * (1.0 + 4.0 * zeta * zeta).sqrt(),
            max_relative = 1e-10
        );
    }
}

/// A TMD whose spring is 10⁶ times stiffer than the storeys moves with its floor: the
/// building responds as if its mass were added to the floor (same damping matrix; 1e-5,
/// the residual being the spring's flexibility ~1e-6). A TMD of a hundred-thousandth of
/// the building's mass tuned far above every mode changes nothing (1e-4 for an effect of
/// order μ = 1e-5). Putting the TMD's mass on the wrong floor, or dropping a coupling
/// term, fails the first by percent.
#[test]
fn stiff_tmd_is_a_floor_mass_and_a_tiny_tmd_is_nothing() {
    let b = Building::new(
        vec![2e5, 2e5, 1.5e5],
        vec![3e8, 2.5e8, 2e8],
        None,
        Damping::Rayleigh {
            zeta: 0.03,
            modes: [1, 2],
        },
    )
    .unwrap();
    let s = Spectrum::KanaiTajimi {
        s0: 5e-3,
        omega_g: 15.6,
        zeta_g: 0.6,
    };
    let md = 9e3;
    let stiff = rms(
        &b.with_tmds(&[Tmd {
            at: 2,
            mass: md,
            k: 3e14,
            c: 0.0,
        }]),
        &s,
    );
    let mut heavier = b.with_tmds(&[]);
    heavier.m_s[1] += md;
    let added = rms(&heavier, &s);
    // Displacements and drifts; the accelerations carry the stiff spring's own
    // (undamped, 29 kHz) mode, which is physical and not part of the comparison.
    for i in 0..6 {
        assert_relative_eq!(stiff[i], added[i], max_relative = 1e-5);
    }
    let bare = rms(&b.with_tmds(&[]), &s);
    let tiny = rms(
        &b.with_tmds(&[Tmd {
            at: 3,
            mass: 5.5,
            k: 5.5 * 1e6,
            c: 5.5,
        }]),
        &s,
    );
    for i in 0..9 {
        assert_relative_eq!(tiny[i], bare[i], max_relative = 1e-4);
    }
    assert_relative_eq!(tiny[10], bare[9], max_relative = 1e-4);
}

/// A TMD without a spring (k = 0) has an unbounded stroke but a finite effect: the floors'
/// RMS are the limit of k → 0 (1e-6 at k = 1e-9 of the storeys' stiffness), the stroke is
/// infinite. Without a dashpot too, it is not there at all.
#[test]
fn tmd_without_a_spring_leaves_the_building_finite() {
    let b = Building::new(
        vec![2e5, 1.5e5],
        vec![3e8, 2e8],
        None,
        Damping::Modal { zeta: 0.03 },
    )
    .unwrap();
    let s = Spectrum::WhiteNoise { s0: 1e-3 };
    let zero = rms(
        &b.with_tmds(&[Tmd {
            at: 2,
            mass: 5e3,
            k: 0.0,
            c: 2e4,
        }]),
        &s,
    );
    let small = rms(
        &b.with_tmds(&[Tmd {
            at: 2,
            mass: 5e3,
            k: 0.2,
            c: 2e4,
        }]),
        &s,
    );
    let n = 2;
    for i in 0..3 * n {
        assert!(zero[i].is_finite());
        assert_relative_eq!(zero[i], small[i], max_relative = 1e-6);
    }
    assert!(zero[3 * n].is_infinite());
    let loose = rms(
        &b.with_tmds(&[Tmd {
            at: 2,
            mass: 5e3,
            k: 0.0,
            c: 0.0,
        }]),
        &s,
    );
    let bare = rms(&b.with_tmds(&[]), &s);
    for i in 0..3 * n {
        assert_relative_eq!(loose[i], bare[i], max_relative = 1e-12);
    }
    // Base shear: the loose TMD carries no force either.
    assert_relative_eq!(loose[3 * n + 1], bare[3 * n], max_relative = 1e-12);
}

fn problem(cfg: serde_json::Value) -> Result<BuildingTmd, crate::ConfigError> {
    let c: BuildingTmdConfig = crate::build::params_from(&cfg)?;
    BuildingTmd::new(
        &c,
        &BuildContext {
            seed: 0,
            files: &NoFiles,
        },
    )
}

/// Warburton (1982): for an undamped main mass under white-noise base acceleration, the
/// TMD minimising the RMS relative displacement has `f = √(1 − μ/2)/(1+μ)` and
/// `ζ = √(μ(1 − μ/4)/(4(1+μ)(1 − μ/2)))` (exact for this model). CMA-ES on (k, c) of the
/// `building-tmd` problem recovers both to 1e-4 relative for μ = 0.01 and 0.05. A wrong
/// input vector (force instead of base excitation) moves the optimum f by μ, ~1e-2.
#[test]
fn optimiser_recovers_warburtons_white_noise_optimum() {
    let (m, w) = (1e5, std::f64::consts::TAU);
    for mu in [0.01f64, 0.05] {
        let md = mu * m;
        let f = (1.0 - mu / 2.0).sqrt() / (1.0 + mu);
        let z = (mu * (1.0 - mu / 4.0) / (4.0 * (1.0 + mu) * (1.0 - mu / 2.0))).sqrt();
        let (k, c) = (md * (f * w).powi(2), 2.0 * z * md * f * w);
        let p = problem(serde_json::json!({
            "building": {"masses": [m], "stiffnesses": [m * w * w], "damping_ratio": 0.0},
            "tmd": [{"floor": 1, "mass": md, "k_bounds": [0.5 * k, 1.5 * k], "c_bounds": [0.2 * c, 3.0 * c]}],
            "excitation": {"type": "white-noise", "s0": 1e-3},
        }))
        .unwrap();
        let mut opt = solver::find("cmaes")
            .unwrap()
            .build(&serde_json::json!({}))
            .unwrap();
        let budget = Budget {
            max_evaluations: Some(3000),
            ..Default::default()
        };
        let r = Executor::new(&p, budget.check().unwrap(), 3)
            .run(opt.as_mut())
            .unwrap();
        let (kf, cf) = (r.best_x[0], r.best_x[1]);
        let fw = (kf / md).sqrt() / w;
        let zw = cf / (2.0 * (kf * md).sqrt());
        assert_relative_eq!(fw, f, max_relative = 1e-4);
        assert_relative_eq!(zw, z, max_relative = 1e-4);
        // And the classical rule of the same name gives that design.
        let x = p.classical(super::classical::Rule::Warburton).unwrap();
        assert_relative_eq!(x[0], k, max_relative = 1e-12);
        assert_relative_eq!(x[1], c, max_relative = 1e-12);
    }
}

/// Stationary synthetic records (no envelope) reproduce the Lyapunov RMS of the roof
/// displacement and of the stroke: the mean square over 40 records of 60 s (after 10 s of
/// start-up) is within 4 standard errors (over the records) of the exact variance, and
/// the standard error is below 5% (so a factor-2 error in the PSD convention fails by
/// 20 standard errors). The spectrum is cut at 50 rad/s, 16 times the first mode; the
/// Kanai–Tajimi tail beyond moves these two variances by < 1e-4.
#[test]
fn synthetic_records_reproduce_the_stationary_rms() {
    let b = BuildingConfig::default().check().unwrap();
    let tmd = Tmd {
        at: 10,
        mass: 4e4,
        k: 3.6e5,
        c: 3.5e4,
    };
    let spectrum = Spectrum::KanaiTajimi {
        s0: 1e-3,
        omega_g: 15.6,
        zeta_g: 0.6,
    };
    let sys = b.with_tmds(&[tmd]);
    let exact = rms(&sys, &spectrum);
    let cfg = ExcitationConfig {
        kind: ExcitationType::Synthetic,
        envelope: EnvelopeName::None,
        records: 40,
        duration: 70.0,
        dt: Some(0.02),
        omega_max: 50.0,
        frequencies: 1200,
        ..Default::default()
    };
    let set = cfg.synthetic(11).unwrap();
    let prop = Propagator::new(&sys, set.dt);
    let skip = (10.0 / set.dt) as usize;
    let rows = [9, 30];
    let histories: Vec<_> = (0..set.records)
        .map(|i| prop.run(&set.record(i), &rows))
        .collect();
    for (j, row) in rows.into_iter().enumerate() {
        let ms: Vec<f64> = histories
            .iter()
            .map(|h| {
                let s = &h.series[j][skip..];
                s.iter().map(|v| v * v).sum::<f64>() / s.len() as f64
            })
            .collect();
        let (mean, std) = tmdopt_algorithms::stats::mean_std(&ms);
        let se = std / (ms.len() as f64).sqrt();
        let want = exact[row] * exact[row];
        assert!(se < 0.05 * want, "row {row}: standard error {se} vs {want}");
        assert!(
            (mean - want).abs() < 4.0 * se,
            "row {row}: mean square {mean} vs exact {want} (se {se})"
        );
    }
}

/// Record `i` of a synthetic set depends only on the seed and `i` (not on how many records
/// are drawn); another seed gives another record; the Jennings and Saragoni–Hart
/// envelopes peak at 1 where they should.
#[test]
fn synthetic_records_are_seeded_per_record() {
    let mut cfg = ExcitationConfig {
        kind: ExcitationType::Synthetic,
        records: 3,
        ..Default::default()
    };
    let three = cfg.synthetic(5).unwrap().all();
    cfg.records = 5;
    let five = cfg.synthetic(5).unwrap().all();
    assert_eq!(three[..], five[..3]);
    assert_ne!(three[0], cfg.synthetic(6).unwrap().record(0));
    use super::synthetic::Envelope;
    let j = Envelope::Jennings {
        t1: 2.0,
        t2: 10.0,
        decay: 0.5,
    };
    assert_eq!(j.at(1.0, 20.0), 0.25);
    assert_eq!(j.at(5.0, 20.0), 1.0);
    assert_relative_eq!(j.at(12.0, 20.0), (-1.0f64).exp(), max_relative = 1e-15);
    let s = Envelope::SaragoniHart {
        epsilon: 0.2,
        eta: 0.05,
    };
    assert_relative_eq!(s.at(4.0, 20.0), 1.0, max_relative = 1e-12);
    assert_relative_eq!(s.at(20.0, 20.0), 0.05, max_relative = 1e-12);
    assert!(s.at(3.9, 20.0) < 1.0 && s.at(4.1, 20.0) < 1.0);
}

/// The Sadek et al. (1997) building: first period 2.0 s (1.9985 s), and the Sadek rule at
/// μ_S = 0.05 gives f = 0.9246 and ζ = 0.3612, values computed separately (by the
/// research notes' own script) from the unit-participation mode (Φ = 1.3589 at the roof,
/// M̄₁ = 1108.9 t). To 4 digits, their precision.
#[test]
fn sadek_building_and_rule() {
    let b = BuildingConfig::default().check().unwrap();
    let t1 = 1.0 / b.frequencies_hz()[0];
    assert_relative_eq!(t1, 1.9985, max_relative = 1e-4);
    let mbar = 1108.9e3;
    let t = super::classical::tune(&b, super::classical::Rule::Sadek, 0.05 * mbar, 10).unwrap();
    assert_relative_eq!(t.f, 0.9246, max_relative = 2e-4);
    assert_relative_eq!(t.zeta, 0.3612, max_relative = 2e-4);
    // Den Hartog on the μ (modal mass for the mode = 1 at the roof).
    let d = super::classical::tune(&b, super::classical::Rule::DenHartog, 0.05 * mbar, 10).unwrap();
    assert_relative_eq!(d.f, 1.0 / (1.0 + d.mu), max_relative = 1e-15);
    assert_relative_eq!(
        d.tmd.k,
        d.tmd.mass * (d.f * d.omega).powi(2),
        max_relative = 1e-15
    );
}

/// A design with k = 0 evaluates to a finite RMS roof displacement (and an infinite
/// stroke, which `stroke-limited` turns into an infinite cost, not an error).
#[test]
fn zero_stiffness_design_evaluates() {
    let p = problem(serde_json::json!({})).unwrap();
    let v = p.evaluate(&[0.0, 1e4]).unwrap();
    assert!(v.is_finite() && v > 0.0);
    let p =
        problem(serde_json::json!({"objective": "stroke-limited", "stroke_limit": 0.5})).unwrap();
    assert_eq!(p.evaluate(&[0.0, 1e4]).unwrap(), f64::INFINITY);
}

/// Bad input gets a one-line error naming the field and the value.
#[test]
fn bad_input_names_the_field() {
    let cases = [
        (
            serde_json::json!({"building": {"masses": [1e5, 1e5], "stiffnesses": [1e8]}}),
            "building.stiffnesses: has 1 storeys but building.masses has 2 floors",
        ),
        (
            serde_json::json!({"tmd": [{"floor": 0, "mass": 1e3, "k_bounds": [0, 1], "c_bounds": [0, 1]}]}),
            "tmd[0].floor: must be a floor in 1..=10",
        ),
        (
            serde_json::json!({"tmd": [{"floor": 11, "mass": 1e3, "k_bounds": [0, 1], "c_bounds": [0, 1]}]}),
            "tmd[0].floor: must be a floor in 1..=10 (1 = lowest, 10 = roof), got 11",
        ),
        (
            serde_json::json!({"excitation": {"type": "white-noise", "s0": -1.0}}),
            "excitation.s0: must be a positive finite number",
        ),
        (
            serde_json::json!({"building": {"damping_ratio": 1.0}}),
            "building.damping_ratio: must be in [0, 1), got 1",
        ),
        (
            serde_json::json!({"excitation": {"type": "kanai-tajimi", "zeta_g": 1.5}}),
            "excitation.zeta_g: must be in (0, 1), got 1.5",
        ),
        (
            serde_json::json!({"objective": "peak-drift"}),
            "objective: peak-drift needs a time-domain excitation",
        ),
        (
            serde_json::json!({"excitation": {"type": "record"}}),
            "excitation.file: required by type \"record\"",
        ),
        (
            serde_json::json!({"excitation": {"type": "white-noise", "file": "a.csv"}}),
            "excitation.file: only applies to type \"record\"",
        ),
        (
            serde_json::json!({"building": {"damping": "rayleigh", "rayleigh_modes": [2, 2]}}),
            "building.rayleigh_modes: must be two different modes in 1..=10, got [2, 2]",
        ),
        (
            serde_json::json!({"excitation": {"type": "synthetic", "dt": 0.1}}),
            "excitation.omega_max: 100 rad/s is above the Nyquist frequency",
        ),
        (
            serde_json::json!({"tmd": [{"floor": 3, "k_bounds": [0, 1], "c_bounds": [0, 1]}]}),
            "tmd[0].mass: required (kg)",
        ),
    ];
    for (cfg, want) in cases {
        let e = problem(cfg.clone())
            .err()
            .unwrap_or_else(|| panic!("{cfg} accepted"))
            .to_string();
        assert!(e.starts_with(want), "{cfg}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
}

/// Record files: `t,a` with a header, `a` with `dt`, PEER AT2 in both header layouts; and
/// the errors for non-increasing or unequal times, NaN, a missing `dt`.
#[test]
fn record_files_parse_and_fail_clearly() {
    use super::record::{parse_at2, parse_csv, G};
    let r = parse_csv("t,a\n0,0\n0.01,1.5\n0.02,-2\n", None).unwrap();
    assert_eq!((r.dt, r.a.clone()), (0.01, vec![0.0, 1.5, -2.0]));
    let r = parse_csv("0\n1\n2\n", Some(0.005)).unwrap();
    assert_eq!((r.dt, r.a.len()), (0.005, 3));
    for (text, dt, want) in [
        (
            "0,0\n0.02,1\n0.01,2\n",
            None,
            "line 3: time 0.01 s is not after the previous 0.02 s",
        ),
        (
            "0,0\n0.01,1\n0.03,2\n",
            None,
            "times must be equally spaced",
        ),
        (
            "0,0\n0.01,NaN\n",
            None,
            "line 2: NaN is not a finite number",
        ),
        (
            "0\n1\n",
            None,
            "has one column (`a`): give its time step `dt` (s)",
        ),
        ("0,0\n0.01,1\n", Some(0.01), "has a time column"),
    ] {
        let e = parse_csv(text, dt).unwrap_err();
        assert!(e.starts_with(want), "{text:?}: {e}");
    }
    let new = "PEER NGA STRONG MOTION DATABASE RECORD\nX\nACCELERATION TIME SERIES IN UNITS OF G\nNPTS=    4, DT=   .0050 SEC\n  .1E-01  -.2E-01\n  .3E-01  0.0\n";
    let r = parse_at2(new).unwrap();
    assert_eq!(r.dt, 0.005);
    assert_relative_eq!(r.a[2], 0.03 * G, max_relative = 1e-15);
    let old = "A\nB\nC\n    3    0.0100    NPTS, DT\n 0.1 0.2 0.3\n";
    assert_eq!(parse_at2(old).unwrap().a.len(), 3);
    let e = parse_at2("A\nB\nC\nNPTS=   5, DT= .01 SEC\n 0.1 0.2\n").unwrap_err();
    assert!(e.contains("NPTS says 5 samples but the file has 2"), "{e}");
}

/// The closed forms at μ = 0.05 as numbers (Den Hartog f = 1/1.05, ζ = √(0.15/9.261);
/// Warburton f = √0.975/1.05, ζ = √(0.049375/4.095)), so that a typo in a coefficient
/// fails (to 1e-12; the numbers computed separately in Python).
#[test]
fn classical_rules_are_their_formulas() {
    use super::classical::Rule;
    let (f, z) = Rule::DenHartog.ratios(0.05, 0.0);
    assert_relative_eq!(f, 0.952_380_952_380_952_4, max_relative = 1e-12);
    assert_relative_eq!(z, 0.127_267_258_053_535_4, max_relative = 1e-12);
    let (f, z) = Rule::Warburton.ratios(0.05, 0.0);
    assert_relative_eq!(f, 0.940_400_840_863_404_7, max_relative = 1e-12);
    assert_relative_eq!(z, 0.109_806_133_969_769_9, max_relative = 1e-12);
    // Sadek's SDOF rule without structural damping is Den Hartog's frequency and
    // √(μ/(1+μ)).
    let (f, z) = Rule::Sadek.ratios(0.05, 0.0);
    assert_relative_eq!(f, 1.0 / 1.05, max_relative = 1e-15);
    assert_relative_eq!(z, (0.05f64 / 1.05).sqrt(), max_relative = 1e-15);
}

/// Tsai & Lin (1993) fitted the minimax optimum of a damped SDOF with a TMD under
/// harmonic support acceleration: the (f, ζ) minimising the peak over frequency of the
/// main mass's displacement relative to the support. Nelder–Mead on that peak (a grid of
/// 40 001 frequencies over 0.5–1.5 ω₁) recovers their f to 1e-3 and ζ to 1% at μ, ξ in
/// {0.02, 0.05}² (the fit's own accuracy is ~0.5%); without the fit's ξ terms ζ misses by 3.6%.
#[test]
fn tsai_lin_is_the_minimax_harmonic_optimum() {
    use super::classical::Rule;
    use nalgebra::Complex;
    use tmdopt_algorithms::{Bounds, EvalError};
    struct Peak {
        mu: f64,
        xi: f64,
        bounds: Vec<Bounds>,
    }
    impl tmdopt_algorithms::Problem for Peak {
        fn name(&self) -> String {
            "tsai-lin peak".into()
        }

        fn bounds(&self) -> &[Bounds] {
            &self.bounds
        }

        fn objective(&self) -> tmdopt_algorithms::Objective<'_> {
            tmdopt_algorithms::Objective::Single(self)
        }
    }

    impl tmdopt_algorithms::SingleObjective for Peak {
        fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
            // Main mass 1, ω₁ = 1: TMD mass μ, frequency f, damping ratio ζ.
            let (f, z, mu, xi) = (x[0], x[1], self.mu, self.xi);
            let (kd, cd) = (mu * f * f, 2.0 * z * mu * f);
            let mut peak = 0.0f64;
            for i in 0..=40_000 {
                let w = 0.5 + i as f64 * 2.5e-5;
                let a = |k: f64, c: f64, m: f64| Complex::new(k - w * w * m, w * c);
                let (a11, a12, a22) = (
                    a(1.0 + kd, 2.0 * xi + cd, 1.0),
                    a(-kd, -cd, 0.0),
                    a(kd, cd, mu),
                );
                // (K − ω²M + iωC) X = −M 1 A_g with A_g = 1.
                let det = a11 * a22 - a12 * a12;
                let x1 = (-(a22) + a12 * mu) / det;
                peak = peak.max(x1.norm());
            }
            Ok(peak)
        }
    }
    for (mu, xi) in [(0.02, 0.02), (0.02, 0.05), (0.05, 0.02), (0.05, 0.05)] {
        let (f, z) = Rule::TsaiLin.ratios(mu, xi);
        let p = Peak {
            mu,
            xi,
            bounds: vec![
                Bounds::new(0.8, 1.05).unwrap(),
                Bounds::new(0.02, 0.4).unwrap(),
            ],
        };
        let mut opt = solver::find("nelder-mead")
            .unwrap()
            .build(&serde_json::json!({}))
            .unwrap();
        let budget = Budget {
            max_evaluations: Some(400),
            ..Default::default()
        };
        let r = Executor::new(&p, budget.check().unwrap(), 1)
            .run(opt.as_mut())
            .unwrap();
        assert_relative_eq!(r.best_x[0], f, max_relative = 1e-3);
        assert_relative_eq!(r.best_x[1], z, max_relative = 1e-2);
    }
}

/// Without `[[problem.tmd]]` the TMD comes from the user's building: on its roof, 3% of
/// its mass, bounds from its first mode.
#[test]
fn default_tmd_follows_the_building() {
    let p = problem(serde_json::json!({
        "building": {"masses": [2e5, 2e5, 1.5e5], "stiffnesses": [3e8, 2.5e8, 2e8]},
    }))
    .unwrap();
    let w1 = p.building().modes().omega[0];
    let t = p.tmds(&[1.0, 2.0]);
    assert_eq!((t.len(), t[0].at), (1, 3));
    assert_relative_eq!(t[0].mass, 0.03 * 5.5e5, max_relative = 1e-15);
    assert_relative_eq!(
        p.bounds()[0].upper,
        4.0 * t[0].mass * w1 * w1,
        max_relative = 1e-15
    );
}

/// What an evaluation computes (only the objective's response rows, for records) equals
/// the objective of the full responses, for every objective, on two synthetic records:
/// a row left out of the shortcut would read 0 here.
#[test]
fn evaluation_shortcut_equals_the_full_responses() {
    for objective in [
        "rms-top-displacement",
        "rms-drift",
        "peak-top-displacement",
        "peak-drift",
        "peak-acceleration",
        "stroke-limited",
    ] {
        let p = problem(serde_json::json!({
            "objective": objective,
            "stroke_limit": 0.05,
            "statistic": "quantile",
            "excitation": {"type": "synthetic", "records": 2, "duration": 8.0, "frequencies": 400},
        }))
        .unwrap();
        let x = [3.5e5, 3.0e4];
        let full: Vec<f64> = p.summaries(&x).iter().map(|s| p.value_of(s)).collect();
        let want = tmdopt_algorithms::stats::quantile(&full, 0.95);
        let got = p.evaluate(&x).unwrap();
        assert!(got > 0.0, "{objective}");
        assert_eq!(got, want, "{objective}");
    }
}

/// `stroke-limited` without penalty weight at k = 0 (infinite stroke) is the plain roof
/// displacement, not 0·∞ = NaN; a spring softer than 1e-12 of the storeys counts as none
/// (floors equal to k = 0, not a cliff to ∞).
#[test]
fn infinite_strokes_do_not_poison_the_objective() {
    let p = problem(serde_json::json!({
        "objective": "stroke-limited", "stroke_limit": 0.05, "stroke_penalty": 0.0,
    }))
    .unwrap();
    let plain = problem(serde_json::json!({})).unwrap();
    assert_eq!(
        p.evaluate(&[0.0, 2e4]).unwrap(),
        plain.evaluate(&[0.0, 2e4]).unwrap()
    );
    let soft = plain.evaluate(&[1e-9, 2e4]).unwrap();
    assert_relative_eq!(
        soft,
        plain.evaluate(&[0.0, 2e4]).unwrap(),
        max_relative = 1e-12
    );
    // A spring that matters (1e-6 of the design's 3e5 N/m) is not dropped: finite stroke.
    let s = plain.summaries(&[0.3, 2e4]);
    assert!(s[0].rms.stroke.is_finite());
}

/// More bad input: keys of another type or spectrum, S₀ = 0, a synthetic set too large,
/// an AT2 with a broken NPTS.
#[test]
fn more_bad_input_names_the_field() {
    let cases = [
        (
            serde_json::json!({"excitation": {"type": "kanai-tajimi", "omega_f": 1.0}}),
            "excitation.omega_f: only applies to a Clough–Penzien spectrum",
        ),
        (
            serde_json::json!({"excitation": {"type": "synthetic", "scale": 2.0}}),
            "excitation.scale: only applies to type \"record\"",
        ),
        (
            serde_json::json!({"excitation": {"type": "synthetic", "envelope": "none", "t1": 2.0}}),
            "excitation.t1: only applies to synthetic records with envelope \"jennings\"",
        ),
        (
            serde_json::json!({"excitation": {"type": "white-noise", "s0": 0.0}}),
            "excitation.s0: must be a positive finite number",
        ),
        (
            serde_json::json!({"excitation": {"type": "synthetic", "frequencies": 1e7 as u64}}),
            "excitation.frequencies: 10000000 frequencies: between",
        ),
        (
            serde_json::json!({"excitation": {"type": "synthetic", "frequencies": 100}}),
            "excitation.frequencies: 100 frequencies: between 637",
        ),
        (
            serde_json::json!({"excitation": {"type": "synthetic", "duration": 1e5, "dt": 1e-3, "omega_max": 1.0, "frequencies": 40000}}),
            "excitation.dt: duration/dt = 1.000e8 samples",
        ),
        (
            serde_json::json!({"excitation": {"type": "synthetic", "records": 20000, "duration": 200.0, "frequencies": 7000}}),
            "excitation.records: 20000 records of 20001 samples",
        ),
        (
            serde_json::json!({"excitation": {"type": "synthetic", "records": 200000}}),
            "excitation.records: must be in 1..=100000, got 200000",
        ),
    ];
    for (cfg, want) in cases {
        let e = problem(cfg.clone())
            .err()
            .unwrap_or_else(|| panic!("{cfg} accepted"))
            .to_string();
        assert!(e.starts_with(want), "{cfg}: {e}");
    }
    use super::record::parse_at2;
    for (npts, want) in [
        (
            "1e20",
            "NPTS says 100000000000000000000 samples but the file has 2",
        ),
        ("3.5", "line 4: NPTS must be a whole number"),
        ("1", "line 4: NPTS must be a whole number of at least 2"),
    ] {
        let e = parse_at2(&format!("A\nB\nC\nNPTS= {npts}, DT= .01 SEC\n 0.1 0.2\n")).unwrap_err();
        assert!(e.starts_with(want), "{e}");
    }
}

/// `output_substeps = N` reads the response N times per sample interval of a record,
/// exactly: the first-order-hold propagation takes the ground motion as linear between
/// samples, so interpolating it linearly and propagating dt/N at a time gives the same
/// response at the samples (to rounding: 1e-9 of the peak; observed about 1e-13) and the
/// response between them. Peaks read at the substeps are at least those read at the
/// samples (OpenSees, integrating between samples, found the sampled peaks low by 3e-4
/// to 2e-3), and they converge: 16 substeps are within 1e-4 of 64.
#[test]
fn output_substeps_read_the_response_between_samples_exactly() {
    let sim = |n: usize| {
        let cfg = SimulateBuildingConfig {
            seed: 3,
            building: BuildingConfig::default(),
            tmd: vec![TmdConfig {
                floor: 10,
                mass: 41550.0,
                k: 3.3e5,
                c: 3.1e4,
            }],
            excitation: ExcitationConfig {
                kind: ExcitationType::Synthetic,
                records: 1,
                duration: 8.0,
                dt: Some(0.02),
                frequencies: 400,
                output_substeps: n,
                ..ExcitationConfig::default()
            },
        };
        super::simulate::simulate(&cfg, &NoFiles).unwrap()
    };
    let (one, eight) = (sim(1), sim(8));
    let (h1, h8) = (one.histories.unwrap(), eight.histories.unwrap());
    assert_eq!(h8.time.len(), 8 * (h1.time.len() - 1) + 1);
    let peak = h1
        .top_displacement
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for (k, v) in h1.top_displacement.iter().enumerate() {
        assert!(
            (h8.top_displacement[8 * k] - v).abs() <= 1e-9 * peak,
            "sample {k}: {} vs {v}",
            h8.top_displacement[8 * k]
        );
    }
    let (p1, p8) = (one.peak.unwrap(), eight.peak.unwrap());
    for (a, b) in p1
        .displacement
        .iter()
        .chain(&p1.drift)
        .chain(&p1.acceleration)
        .zip(
            p8.displacement
                .iter()
                .chain(&p8.drift)
                .chain(&p8.acceleration),
        )
    {
        assert!(*b >= a * (1.0 - 1e-12), "{b} < {a}");
    }
    assert!(p8
        .acceleration
        .iter()
        .zip(&p1.acceleration)
        .any(|(b, a)| b > a));
    let (p16, p64) = (sim(16).peak.unwrap(), sim(64).peak.unwrap());
    for (a, b) in p16.acceleration.iter().zip(&p64.acceleration) {
        assert_relative_eq!(*a, *b, max_relative = 1e-4);
    }
    // Only where there are records, and at least one substep.
    let bad = ExcitationConfig {
        output_substeps: 4,
        ..ExcitationConfig::default()
    };
    let e = bad.check(&NoFiles, 0).unwrap_err().to_string();
    assert!(
        e.starts_with("excitation.output_substeps: only applies to"),
        "{e}"
    );
    let zero = ExcitationConfig {
        kind: ExcitationType::Synthetic,
        output_substeps: 0,
        ..ExcitationConfig::default()
    };
    assert!(zero.check(&NoFiles, 0).is_err());
}
