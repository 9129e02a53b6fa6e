//! TMD placement: the node variables' schema and errors, and the check the issue names:
//! on a two-span bridge of unequal spans the optimiser places the TMD where an exhaustive
//! search over the nodes (at the same fixed tuning) does, in the longer span.

use tmdopt_algorithms::{solver, Budget, Executor, Problem, SingleObjective, VariableType};

use crate::bridge::config::BridgeTmdConfig;
use crate::bridge::model::classical::Method;
use crate::bridge::objective::BridgeTmd;
use crate::build::NoFiles;
use crate::error::ConfigError;

/// A 12 m + 20 m continuous bridge (nodes every 0.5 m: supports at nodes 1, 25 and 65)
/// crossed by the default truck, minimising the deck acceleration, with one 3 t TMD.
fn two_span(tmd: &str) -> Result<BridgeTmd, ConfigError> {
    let text = format!(
        "objective = \"deck-acceleration\"\n[bridge]\nspans = [12.0, 20.0]\n\
         [[tmd]]\nmass = 3000.0\n{tmd}\n"
    );
    let cfg: BridgeTmdConfig =
        toml::from_str(&text).map_err(|e| ConfigError::param("", e.to_string()))?;
    cfg.build(&NoFiles)
}

fn err(tmd: &str) -> String {
    two_span(tmd)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default()
}

/// A range over both spans leaves the middle support out, so its candidates are not
/// consecutive and the variable is the candidate's index; a range inside a span is the
/// node itself. Names, bounds and the design's nodes follow.
#[test]
fn node_variables_follow_the_candidates() {
    let box_kc = "k_bounds = [0.0, 1e8]\nc_bounds = [0.0, 1e5]";
    let p = two_span(&format!("node = {{ from = 2, to = 64 }}\n{box_kc}")).unwrap();
    assert_eq!(p.dim(), 3);
    assert_eq!(p.variable_names()[2], "tmd[0].node");
    assert_eq!(p.variable_types()[2], VariableType::Categorical);
    assert_eq!((p.bounds()[2].lower, p.bounds()[2].upper), (0.0, 61.0));
    // Index 22 is node 24, index 23 node 26 (node 25 is the support).
    assert_eq!(p.nodes_at(&[1e7, 1e4, 22.0]), vec![24]);
    assert_eq!(p.nodes_at(&[1e7, 1e4, 23.0]), vec![26]);
    let q = two_span(&format!("node = {{ from = 30, to = 60 }}\n{box_kc}")).unwrap();
    assert_eq!(q.variable_types()[2], VariableType::Integer);
    assert_eq!((q.bounds()[2].lower, q.bounds()[2].upper), (30.0, 60.0));
    assert_eq!(q.nodes_at(&[1e7, 1e4, 41.0]), vec![41]);
    let l = two_span(&format!("nodes = [40, 12, 45]\n{box_kc}")).unwrap();
    assert_eq!(l.variable_types()[2], VariableType::Categorical);
    assert_eq!(l.nodes_at(&[1e7, 1e4, 1.0]), vec![40]);
    // A fixed node adds no variable.
    let f = two_span(&format!("node = 45\n{box_kc}")).unwrap();
    assert_eq!(f.dim(), 2);
    assert!(f.placements().is_empty());
}

/// Bad placements are refused naming the field.
#[test]
fn bad_placements_name_the_field() {
    let kc = "k_bounds = [0.0, 1e8]\nc_bounds = [0.0, 1e5]";
    for (tmd, field) in [
        ("nodes = [12, 25]", "tmd[0].nodes[1]: node 25 is a support"),
        (
            "nodes = [12, 12]",
            "tmd[0].nodes[1]: node 12 is listed twice",
        ),
        ("nodes = [99]", "tmd[0].nodes[0]: node 99 does not exist"),
        ("nodes = []", "tmd[0].nodes: must list at least one node"),
        (
            "node = { from = 40, to = 30 }",
            "tmd[0].node: { from = 40, to = 30 }",
        ),
        (
            "node = { from = 25, to = 25 }",
            "tmd[0].node: every node of 25..=25 is a support",
        ),
        (
            "node = 12\nnodes = [13]",
            "tmd[0].nodes: give either `node` or `nodes`",
        ),
        ("", "tmd[0].node: missing"),
        ("node = -1", "a 1-based node, or { from, to }"),
        // An unknown key of the range is refused, not ignored.
        (
            "node = { from = 2, to = 24, step = 2 }",
            "a 1-based node, or { from, to }",
        ),
    ] {
        let e = err(&format!("{tmd}\n{kc}"));
        assert!(e.contains(field), "{tmd}: {e}");
    }
}

/// The same bridge, coarser (12 elements a span: supports at nodes 1, 13 and 25), under
/// HSLM-A1 as moving forces on a smooth track at `speed` (m/s), minimising the deck
/// acceleration.
fn two_span_train(speed: f64, tmd: &str) -> BridgeTmd {
    let text = format!(
        "objective = \"deck-acceleration\"\nspeed = {speed}\ndt = \"auto\"\n\
         [bridge]\nspans = [12.0, 20.0]\nelements_per_span = 12\n\
         [vehicle]\ntype = \"train\"\ntrain = \"HSLM-A1\"\n[road]\nclass = \"smooth\"\n\
         [[tmd]]\nmass = 3000.0\nnode = {{ from = 2, to = 24 }}\n{tmd}\n"
    );
    let cfg: BridgeTmdConfig = toml::from_str(&text).unwrap();
    cfg.build(&NoFiles).unwrap()
}

/// The check, under a first-mode resonance (HSLM-A1's coach length D = 18 m at
/// v = f₁ D / 2, its second resonance), where the first mode (mostly the longer span)
/// dominates. Tuning fixed (zero-width k and c boxes) at Den Hartog's for the node where
/// the first mode moves most; the node free over both spans (22 candidates). The
/// exhaustive search evaluates every candidate; CMA-ES with margin (100 evaluations)
/// must end at the same node, and that node lies in the longer span. (A problem that
/// ignored the node variable would end at node 2.)
#[test]
fn placement_finds_the_exhaustive_searchs_node_in_the_longer_span() {
    let wide = "k_bounds = [0.0, 1e9]\nc_bounds = [0.0, 1e6]";
    let f1 = two_span_train(50.0, wide).crossing().beam().omega1() / std::f64::consts::TAU;
    let speed = f1 * 18.0 / 2.0;
    let dh = two_span_train(speed, wide)
        .classical(Method::DenHartog)
        .unwrap();
    let (k, c) = (dh[0], dh[1]);
    let p = two_span_train(
        speed,
        &format!("k_bounds = [{k}, {k}]\nc_bounds = [{c}, {c}]"),
    );
    let candidates = p.placements()[0].nodes.clone();
    let costs: Vec<f64> = (0..candidates.len())
        .map(|i| p.evaluate(&[k, c, i as f64]).unwrap())
        .collect();
    let best = (0..costs.len())
        .min_by(|&a, &b| costs[a].total_cmp(&costs[b]))
        .unwrap();
    let best_node = candidates[best];
    // Measured: f₁ = 9.32 Hz, v = 83.9 m/s; 1.23 m/s² at node 19, 3.0 at the short
    // span's ends. The classical choice (the largest first-mode amplitude) is the same
    // node, give or take one.
    assert!(
        best_node > 13,
        "the best node {best_node} is in the longer span (nodes 13..=25)"
    );
    let classical = candidates[dh[2] as usize];
    assert!(
        best_node.abs_diff(classical) <= 1,
        "{best_node} vs {classical}"
    );
    let mut opt = solver::find("cma-es")
        .unwrap()
        .build(&serde_json::json!({}))
        .unwrap();
    let budget = Budget {
        max_evaluations: Some(100),
        ..Default::default()
    };
    let r = Executor::new(&p, budget.check().unwrap(), 0)
        .run(opt.as_mut())
        .unwrap();
    assert_eq!(p.nodes_at(&r.best_x), vec![best_node], "{r:?}");
    assert_eq!(r.best_cost, costs[best]);
}
