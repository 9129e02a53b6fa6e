//! The mass budget: its map from `(f, ζ, w)` per TMD, nodes and count to TMDs (as the
//! module doc defines it), the physical invariants that one TMD of the budget is the
//! single TMD of the total mass and that equal shares of one tuning at one node act as
//! that TMD, that the unused TMDs' variables do nothing, the classical seed, and the
//! errors.

use approx::assert_relative_eq;
use tmdopt_algorithms::{Problem, SingleObjective, VariableType};

use crate::bridge::config::BridgeTmdConfig;
use crate::bridge::objective::tuning;
use crate::build::{params_from, NoFiles};
use crate::test_support::bridge_error as error;

/// The paper's bridge and truck (docs/MODEL.md §4) with `budget` as
/// `[problem.mass_budget]`.
fn config(budget: serde_json::Value) -> BridgeTmdConfig {
    params_from(&serde_json::json!({ "mass_budget": budget })).unwrap()
}

/// Three possible TMDs over nodes 10..=30 and a count of 1..=3: the variables in the
/// module doc's order; a design of 3 TMDs splits M by the shares, tunes each by its own
/// ratios and hangs each at its node; a count of 2 builds the first two, which then
/// share all of M.
#[test]
fn a_budget_splits_its_mass_by_the_shares() {
    let cfg = config(serde_json::json!({
        "total_mass": 4498.2, "count": {"from": 1, "to": 3}, "node": {"from": 10, "to": 30}
    }));
    let p = cfg.build(&NoFiles).unwrap();
    let names = p.variable_names();
    assert_eq!(names.len(), 3 * 3 + 3 + 1);
    assert_eq!(
        names[..3],
        [
            "tmd[0].frequency_ratio",
            "tmd[0].damping_ratio",
            "tmd[0].mass_share"
        ]
    );
    assert_eq!(
        names[9..],
        [
            "tmd[0].node",
            "tmd[1].node",
            "tmd[2].node",
            "mass_budget.count"
        ]
    );
    let types = p.variable_types();
    assert_eq!(types[8], VariableType::Continuous);
    assert_eq!(types[9], VariableType::Integer);
    assert_eq!(types[12], VariableType::Integer);
    assert_eq!((p.bounds()[9].lower, p.bounds()[9].upper), (10.0, 30.0));
    assert_eq!((p.bounds()[12].lower, p.bounds()[12].upper), (1.0, 3.0));

    let f = [0.9, 1.0, 1.1];
    let zeta = [0.05, 0.08, 0.11];
    let w = [1.0, 0.5, 0.25];
    let mut x: Vec<f64> = (0..3).flat_map(|i| [f[i], zeta[i], w[i]]).collect();
    x.extend([12.0, 18.0, 25.0, 3.0]);
    let tmds = p.tmds_at(&x);
    let omega1 = cfg.bridge.check().unwrap().omega1();
    let t = tuning(&tmds, omega1);
    assert_eq!(tmds.len(), 3);
    for i in 0..3 {
        // 1e-12: a closed form evaluated twice (√(k/m) against the product it came from).
        assert_relative_eq!(t[i].frequency_ratio, f[i], max_relative = 1e-12);
        assert_relative_eq!(t[i].damping_ratio, zeta[i], max_relative = 1e-12);
        assert_relative_eq!(tmds[i].mass, 4498.2 * w[i] / 1.75, max_relative = 1e-12);
    }
    assert_eq!(tmds.iter().map(|t| t.at).collect::<Vec<_>>(), [12, 18, 25]);
    x[12] = 2.0;
    let two = p.tmds_at(&x);
    assert_eq!(two.len(), 2);
    assert_relative_eq!(two[0].mass, 4498.2 / 1.5, max_relative = 1e-12);
    assert_relative_eq!(two[0].mass + two[1].mass, 4498.2, max_relative = 1e-12);
}

/// A budget of one TMD at node 18 is scenario 1's TMD (the same mass at the same node)
/// tuned by (f, ζ) instead of (k, c): the same system, so the same d_max to rounding
/// (k and c recomputed from f and ζ differ in the last bits).
#[test]
fn one_tmd_of_the_budget_is_the_single_tmd() {
    let budget = config(serde_json::json!({"total_mass": 4498.2, "count": 1, "node": 18}))
        .build(&NoFiles)
        .unwrap();
    assert_eq!(
        budget.variable_names(),
        ["tmd[0].frequency_ratio", "tmd[0].damping_ratio"]
    );
    let cfg: BridgeTmdConfig = params_from(&serde_json::json!({"scenario": 1})).unwrap();
    let single = cfg.build(&NoFiles).unwrap();
    let w = 0.97 * cfg.bridge.check().unwrap().omega1();
    let one = [4498.2 * w * w, 2.0 * 0.09 * 4498.2 * w];
    assert_relative_eq!(
        budget.evaluate(&[0.97, 0.09]).unwrap(),
        single.evaluate(&one).unwrap(),
        max_relative = 1e-12
    );
}

/// Three TMDs of one tuning at one node move together as one TMD of their total mass,
/// whatever their shares: the same d_max to the rounding of a system with 3 TMD unknowns
/// instead of 1 (about 1e-13; the spread's test has the same tolerance). Different
/// tunings change it, so the shares and ratios reach the model.
#[test]
fn equal_tunings_at_one_node_act_as_one_tmd() {
    let p = config(serde_json::json!({"total_mass": 4498.2, "count": 3, "node": 18}))
        .build(&NoFiles)
        .unwrap();
    let one = config(serde_json::json!({"total_mass": 4498.2, "count": 1, "node": 18}))
        .build(&NoFiles)
        .unwrap();
    let single = one.evaluate(&[0.97, 0.09]).unwrap();
    let x = [0.97, 0.09, 1.0, 0.97, 0.09, 0.3, 0.97, 0.09, 0.7];
    assert_relative_eq!(p.evaluate(&x).unwrap(), single, max_relative = 1e-9);
    let detuned = [0.9, 0.09, 1.0, 0.97, 0.09, 0.3, 1.05, 0.09, 0.7];
    assert!((p.evaluate(&detuned).unwrap() / single - 1.0).abs() > 1e-3);
}

/// With a count of 1 the variables of TMDs 1 and 2 are unused: changing them changes
/// nothing, bit for bit.
#[test]
fn the_unused_tmds_variables_do_nothing() {
    let p = config(serde_json::json!({
        "total_mass": 4498.2, "count": {"from": 1, "to": 3}, "node": 18
    }))
    .build(&NoFiles)
    .unwrap();
    assert_eq!(p.bounds().len(), 10);
    let mut x = vec![0.97, 0.09, 0.4, 0.8, 0.2, 1.0, 1.2, 0.01, 0.1, 1.0];
    let a = p.evaluate(&x).unwrap();
    x[3..9].copy_from_slice(&[1.3, 0.3, 0.1, 0.7, 0.0, 0.9]);
    assert_eq!(p.evaluate(&x).unwrap(), a);
    x[9] = 2.0;
    assert_ne!(p.evaluate(&x).unwrap(), a);
}

/// The classical seed: the fewest TMDs, each with Den Hartog's tuning of one TMD of the
/// total mass at the antinode of the candidates (node 18, midspan of the paper's
/// bridge), so their k and c add up to that TMD's (1e-12: equal shares of one closed
/// form).
#[test]
fn the_classical_seed_is_one_den_hartog_tmd_at_the_antinode() {
    let mut v = serde_json::json!({"mass_budget": {
        "total_mass": 4498.2, "count": {"from": 2, "to": 4}, "node": {"from": 5, "to": 30}
    }});
    v["seed_classical"] = serde_json::json!(true);
    let cfg = params_from::<BridgeTmdConfig>(&v).unwrap();
    let p = cfg.build(&NoFiles).unwrap();
    let seeds = p.initial_points();
    assert_eq!(seeds.len(), 2);
    let tmds = p.tmds_at(&seeds[0]);
    assert_eq!(tmds.len(), 2);
    assert!(tmds.iter().all(|t| t.at == 18));
    let beam = cfg.bridge.check().unwrap();
    let d = crate::bridge::model::classical::design(
        &beam,
        crate::bridge::model::classical::Method::DenHartog,
        4498.2,
        18,
    )
    .unwrap();
    let sum = |f: fn(&crate::bridge::model::system::Tmd) -> f64| tmds.iter().map(f).sum::<f64>();
    assert_relative_eq!(sum(|t| t.k), d.k, max_relative = 1e-12);
    assert_relative_eq!(sum(|t| t.c), d.c, max_relative = 1e-12);
    assert_relative_eq!(sum(|t| t.mass), 4498.2, max_relative = 1e-12);
}

/// A budget's design is its TMDs in the simulation config (what `simulate` and `assess`
/// run), and `best_x` of the wrong length is refused naming the budget's variables.
#[test]
fn a_budget_design_is_its_tmds() {
    let cfg = config(serde_json::json!({
        "total_mass": 4000.0, "count": {"from": 1, "to": 2}, "nodes": [12, 18, 24]
    }));
    // Categorical nodes: indices into [12, 18, 24].
    let s = cfg
        .design(&[1.0, 0.05, 1.0, 0.9, 0.1, 0.5, 2.0, 0.0, 2.0])
        .unwrap();
    assert_eq!(s.tmd.len(), 2);
    assert_eq!((s.tmd[0].node, s.tmd[1].node), (24, 12));
    assert_relative_eq!(s.tmd[0].mass, 4000.0 / 1.5, max_relative = 1e-12);
    let e = cfg.design(&[1.0, 0.05]).unwrap_err().to_string();
    assert!(
        e.starts_with("best_x: a mass budget's design has 9 values (tmd[0].frequency_ratio"),
        "{e}"
    );
}

/// Bad budgets are refused naming the field and the value.
#[test]
fn bad_budgets_name_the_field() {
    let b = |extra: serde_json::Value| {
        let mut v = serde_json::json!({"total_mass": 4498.2, "count": 2, "node": 18});
        v.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        error(serde_json::json!({ "mass_budget": v }))
    };
    assert_eq!(
        b(serde_json::json!({"count": 0})),
        "mass_budget.count: must be a number of TMDs, or a range of them, in 1..=50, got 0"
    );
    assert_eq!(
        b(serde_json::json!({"count": {"from": 3, "to": 2}})),
        "mass_budget.count: must be a number of TMDs, or a range of them, in 1..=50, got { from = 3, to = 2 }"
    );
    assert!(
        b(serde_json::json!({"count": {"from": 1, "to": 3, "step": 1}}))
            .contains("a number of TMDs, or { from, to }")
    );
    assert_eq!(
        b(serde_json::json!({"mass_share_bounds": [0.0, 1.0]})),
        "mass_budget.mass_share_bounds: must be [min, max] within (0, 1000000], got [0, 1]"
    );
    assert_eq!(
        b(serde_json::json!({"total_mass": 0.0})),
        "mass_budget.total_mass: must be a positive mass (kg), got 0"
    );
    assert_eq!(
        b(serde_json::json!({"node": 1})),
        "mass_budget.node: node 1 is a support and does not move"
    );
    assert_eq!(
        b(serde_json::json!({"node": 40})),
        "mass_budget.node: node 40 does not exist; nodes are 1..=35"
    );
    assert_eq!(
        b(serde_json::json!({"nodes": [12, 99]})),
        "mass_budget.nodes: give either `node` or `nodes`, not both"
    );
    let no_node = error(serde_json::json!({"mass_budget": {"total_mass": 1.0, "count": 2}}));
    assert!(
        no_node.starts_with("mass_budget.node: missing"),
        "{no_node}"
    );
    let both = error(serde_json::json!({
        "scenario": 2, "mass_budget": {"total_mass": 1.0, "count": 2, "node": 18}
    }));
    assert_eq!(
        both,
        "mass_budget: give one of `scenario`, [[problem.tmd]], [problem.spread] or [problem.mass_budget]"
    );
    let superposed = error(serde_json::json!({
        "superposition": true,
        "mass_budget": {"total_mass": 1.0, "count": {"from": 1, "to": 2}, "node": 18}
    }));
    assert!(
        superposed.starts_with(
            "superposition: the axles' loads depend on the TMDs' nodes, which a mass budget"
        ),
        "{superposed}"
    );
    let front = params_from::<BridgeTmdConfig>(&serde_json::json!({
        "mass_budget": {"total_mass": 1.0, "count": 2, "node": 18},
        "objectives": ["tmd-mass", "d-max"]
    }))
    .unwrap()
    .build_problem(0, &NoFiles)
    .err()
    .unwrap()
    .to_string();
    assert!(
        front.starts_with("mass_budget: a mass budget is a design of the deterministic"),
        "{front}"
    );
}
