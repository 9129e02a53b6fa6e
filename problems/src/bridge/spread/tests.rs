//! The frequency spread: its map from `(r, β, ζ, s)` to TMDs (bandwidth, masses, damping
//! as the module doc defines them), the physical invariant that a spread of no bandwidth
//! is one TMD of the total mass, the classical seed, and the errors.

use approx::assert_relative_eq;
use tmdopt_algorithms::{Problem, SingleObjective};

use crate::bridge::config::BridgeTmdConfig;
use crate::bridge::objective::tuning;
use crate::build::{params_from, NoFiles};
use crate::test_support::bridge_error as error;

/// The paper's bridge and truck (docs/MODEL.md §4) with `spread` as `[problem.spread]`.
fn config(spread: serde_json::Value) -> BridgeTmdConfig {
    params_from(&serde_json::json!({ "spread": spread })).unwrap()
}

/// The TMDs of a designed spread: frequencies evenly from r(1 − β/2) to r(1 + β/2) of
/// ω₁, one damping ratio, masses `(M/n)(1 + s·u)` summing to M.
#[test]
fn a_spread_spans_its_bandwidth() {
    let cfg = config(serde_json::json!({
        "count": 5, "node": 18, "total_mass": 4498.2, "mass_distribution": "designed"
    }));
    let p = cfg.build(&NoFiles).unwrap();
    assert_eq!(
        p.variable_names(),
        [
            "spread.frequency_ratio",
            "spread.bandwidth",
            "spread.damping_ratio",
            "spread.mass_slope"
        ]
    );
    let tmds = p.tmds_at(&[1.05, 0.2, 0.05, 0.3]);
    let omega1 = cfg.bridge.check().unwrap().omega1();
    let t = tuning(&tmds, omega1);
    for (j, tj) in t.iter().enumerate() {
        // 1e-12: a closed form evaluated twice (√(k/m) against the product it came from).
        let u = j as f64 / 2.0 - 1.0;
        assert_relative_eq!(
            tj.frequency_ratio,
            1.05 * (1.0 + 0.1 * u),
            max_relative = 1e-12
        );
        assert_relative_eq!(tj.damping_ratio, 0.05, max_relative = 1e-12);
        assert_relative_eq!(
            tmds[j].mass,
            4498.2 / 5.0 * (1.0 + 0.3 * u),
            max_relative = 1e-12
        );
        assert_eq!(tmds[j].at, 18);
    }
    let total: f64 = tmds.iter().map(|t| t.mass).sum();
    assert_relative_eq!(total, 4498.2, max_relative = 1e-12);
    let (lo, hi) = (t[0].frequency_ratio, t[4].frequency_ratio);
    assert_relative_eq!((hi - lo) / 1.05, 0.2, max_relative = 1e-12);
}

/// With no bandwidth, `n` TMDs of mass M/n with one frequency and damping ratio at one
/// node move together, as one TMD of mass M with the same frequency and damping ratio:
/// the crossing's d_max and acceleration equal the single TMD's. The tolerance is
/// rounding: the reduced basis solves the coupled system with 3 TMD unknowns instead of
/// 1, about 1e-13 apart here; a mass share off by a factor (M instead of M/n) or a
/// damping of ζ·ω₁ instead of ζ·ω_j changes d_max by more than 1e-3.
#[test]
fn no_bandwidth_is_one_tmd_of_the_total_mass() {
    let spread = config(serde_json::json!({"count": 3, "node": 18, "total_mass": 4498.2}))
        .build(&NoFiles)
        .unwrap();
    let cfg: BridgeTmdConfig = params_from(&serde_json::json!({"scenario": 1})).unwrap();
    let single = cfg.build(&NoFiles).unwrap();
    let omega1 = cfg.bridge.check().unwrap().omega1();
    let (r, zeta) = (0.98, 0.07);
    let w = r * omega1;
    let one = [4498.2 * w * w, 2.0 * zeta * 4498.2 * w];
    let x = [r, 0.0, zeta];
    assert_relative_eq!(
        spread.evaluate(&x).unwrap(),
        single.evaluate(&one).unwrap(),
        max_relative = 1e-9
    );
    let (a, b) = (
        spread.performance_with(&x, true).unwrap(),
        single.performance_with(&one, true).unwrap(),
    );
    assert_relative_eq!(a.max_acceleration, b.max_acceleration, max_relative = 1e-9);
    assert_relative_eq!(a.max_stroke, b.max_stroke, max_relative = 1e-9);
    // A bandwidth changes the response: the spread is not a relabelled single TMD.
    let spread_x = spread.evaluate(&[r, 0.3, zeta]).unwrap();
    assert!((spread_x / single.evaluate(&one).unwrap() - 1.0).abs() > 1e-3);
}

/// The classical seed of a spread is Den Hartog's TMD of the total mass at the spread's
/// node, as no bandwidth: its TMDs add up to that TMD's k and c.
#[test]
fn the_classical_seed_is_one_den_hartog_tmd() {
    let cfg = config(serde_json::json!({
        "count": 4, "node": 18, "total_mass": 4498.2, "damping_ratio_bounds": [0.0, 0.5]
    }));
    let mut v = serde_json::to_value(&cfg).unwrap();
    v["seed_classical"] = serde_json::json!(true);
    let p = params_from::<BridgeTmdConfig>(&v)
        .unwrap()
        .build(&NoFiles)
        .unwrap();
    let seeds = p.initial_points();
    assert_eq!(seeds.len(), 2);
    assert_eq!(seeds[0][1], 0.0);
    let beam = cfg.bridge.check().unwrap();
    let d = crate::bridge::model::classical::design(
        &beam,
        crate::bridge::model::classical::Method::DenHartog,
        4498.2,
        18,
    )
    .unwrap();
    let tmds = p.tmds_at(&seeds[0]);
    // 1e-12: four equal shares of one closed form.
    assert_relative_eq!(
        tmds.iter().map(|t| t.k).sum::<f64>(),
        d.k,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        tmds.iter().map(|t| t.c).sum::<f64>(),
        d.c,
        max_relative = 1e-12
    );
}

/// A design of a spread is its TMDs in the simulation config, and `best_x` of the wrong
/// length is refused naming the spread's variables.
#[test]
fn a_spread_design_is_its_tmds() {
    let cfg = config(serde_json::json!({"count": 2, "nodes": [15, 21], "total_mass": 4000.0}));
    let s = cfg.design(&[1.0, 0.1, 0.05]).unwrap();
    assert_eq!(s.tmd.len(), 2);
    assert_eq!((s.tmd[0].node, s.tmd[1].node), (15, 21));
    assert_relative_eq!(s.tmd[0].mass + s.tmd[1].mass, 4000.0, max_relative = 1e-12);
    assert!(s.tmd[0].k < s.tmd[1].k);
    let e = cfg.design(&[1.0, 0.1]).unwrap_err().to_string();
    assert!(
        e.starts_with("best_x: a spread's design has 3 values (spread.frequency_ratio"),
        "{e}"
    );
}

/// Bad spreads are refused naming the field and the value.
#[test]
fn bad_spreads_name_the_field() {
    let s = |extra: serde_json::Value| {
        let mut v = serde_json::json!({"count": 3, "node": 18, "total_mass": 4498.2});
        v.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        error(serde_json::json!({ "spread": v }))
    };
    assert_eq!(
        s(serde_json::json!({"count": 1})),
        "spread.count: must be at least 2 (one TMD is a [[problem.tmd]]: its bandwidth would do nothing), got 1"
    );
    assert!(s(serde_json::json!({"nodes": [1, 2, 3]})).starts_with("spread.nodes: give either"));
    assert_eq!(
        s(serde_json::json!({"bandwidth_bounds": [0.0, 2.5]})),
        "spread.bandwidth_bounds: must be [min, max] within [0, 1.99], got [0, 2.5]"
    );
    assert_eq!(
        s(serde_json::json!({"frequency_ratio_bounds": [0.0, 1.2]})),
        "spread.frequency_ratio_bounds: must be [min, max] within (0, 10], got [0, 1.2]"
    );
    assert_eq!(
        s(serde_json::json!({"total_mass": -1.0})),
        "spread.total_mass: must be a positive mass (kg), got -1"
    );
    assert_eq!(
        s(serde_json::json!({"mass_slope_bounds": [0.0, 0.5]})),
        "spread.mass_slope_bounds: only with mass_distribution = \"designed\""
    );
    assert_eq!(
        s(serde_json::json!({"node": 99})),
        "spread.node: node 99 does not exist; nodes are 1..=35"
    );
    assert_eq!(
        s(serde_json::json!({"node": 1})),
        "spread.node: node 1 is a support and does not move"
    );
    let both = error(serde_json::json!({
        "scenario": 2, "spread": {"count": 2, "node": 18, "total_mass": 1.0}
    }));
    assert_eq!(
        both,
        "spread: give one of `scenario`, [[problem.tmd]], [problem.spread] or [problem.mass_budget]"
    );
    let robust = params_from::<BridgeTmdConfig>(&serde_json::json!({
        "spread": {"count": 2, "node": 18, "total_mass": 1.0},
        "uncertainty": {"samples": 2, "variable": [{"parameter": "speed", "distribution": "uniform", "min": 20.0, "max": 25.0}]}
    }))
    .unwrap()
    .build_problem(0, &NoFiles)
    .err()
    .unwrap()
    .to_string();
    assert!(
        robust.starts_with("spread: a frequency spread is a design of the deterministic"),
        "{robust}"
    );
}
