//! A footbridge TMD's node as a design variable (`node = { from, to }`): its variable,
//! start and errors, and the check the issue names for placement: on the simply
//! supported deck under the crowd (first-mode resonance), the optimiser puts the TMD at
//! midspan, where an exhaustive search over the nodes at a fixed tuning puts it.

use tmdopt_algorithms::{Problem, SingleObjective};

use super::{FootbridgeTmd, FootbridgeTmdConfig};
use crate::build::params_from;
use crate::test_support::optimise;

/// The example of `configs/footbridge-tmd.toml` (50 m steel span, HiVoSS TC2 and TC3,
/// vertical, a 1052.5 kg TMD) with its node given as `node`.
fn placed(node: serde_json::Value) -> Result<FootbridgeTmd, String> {
    let mut v = serde_json::to_value(FootbridgeTmdConfig::default()).unwrap();
    v["pedestrians"] = serde_json::json!({
        "method": "hivoss", "traffic_classes": ["TC2", "TC3"], "directions": ["vertical"]
    });
    v["tmd"][0]["node"] = node;
    v["tmd"][0]["mass"] = serde_json::json!(1052.5);
    v["tmd"][0].as_object_mut().unwrap().remove("mass_ratio");
    params_from::<FootbridgeTmdConfig>(&v)
        .map_err(|e| e.to_string())?
        .problem()
        .map_err(|e| e.to_string())
}

/// The node variable comes after the others, an integer over the nodes that move; at
/// Den Hartog's tuning the exhaustive search over the nodes puts the TMD at midspan
/// (node 21 of 41, the first mode's antinode: the acceleration falls node by node
/// towards it), the start is there, and CMA-ES with margin over (f, ζ, node) ends there
/// with the fixed-node optimum's cost (1e-6: two runs of 1500 evaluations on the same
/// smooth 2-D minimum, far below the step to the next node).
#[test]
fn placement_on_the_footbridge_finds_midspan() {
    let p = placed(serde_json::json!({"from": 2, "to": 40})).unwrap();
    assert_eq!(
        p.variable_names(),
        ["tmd[0].f", "tmd[0].zeta", "tmd[0].node"]
    );
    assert_eq!(
        p.variable_types()[2],
        tmdopt_algorithms::VariableType::Integer
    );
    let start = p.initial_points()[0].clone();
    assert_eq!(start[2], 21.0);
    let cost = |n: usize| p.evaluate(&[start[0], start[1], n as f64]).unwrap();
    let costs: Vec<f64> = (2..=40).map(cost).collect();
    let best = (2..=40)
        .min_by(|&a, &b| cost(a).total_cmp(&cost(b)))
        .unwrap();
    assert_eq!(best, 21, "{costs:?}");
    assert!(costs[..20].windows(2).all(|w| w[1] < w[0]), "{costs:?}");
    let step = cost(20) / cost(21) - 1.0;
    eprintln!("node 20 costs {step:e} more");
    assert!(step > 1e-3, "{step}");
    let free = optimise(&p, "cma-es", 1500, 0);
    assert_eq!(free.best_x[2], 21.0, "{:?}", free.best_x);
    let fixed = optimise(&placed(serde_json::json!(21)).unwrap(), "cma-es", 1500, 0);
    approx::assert_relative_eq!(free.best_cost, fixed.best_cost, max_relative = 1e-6);
    let e = placed(serde_json::json!({"from": 1, "to": 1})).unwrap_err();
    assert!(
        e.starts_with("tmd[0].node: every node of 1..=1 is a support"),
        "{e}"
    );
    let e = placed(serde_json::json!({"from": 2, "to": 40, "step": 2})).unwrap_err();
    assert!(e.contains("a 1-based node, or { from, to }"), "{e}");
}
