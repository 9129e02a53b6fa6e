//! TMD placement end to end (issue 35): `tmdopt run` of configs/bridge-placement.toml
//! reports the node variable's type and writes it as a JSON integer, `simulate --design`
//! puts the TMD at the node the run chose, and an optimiser that cannot search integers
//! is refused naming the variable; a mass budget chooses the number of TMDs and their
//! nodes.

mod common;

use common::{assert_input_error, json, tmdopt, write};

/// configs/bridge-placement.toml at one speed (84 m/s, the resonance), with `optimizer`
/// and a budget of `evaluations`.
fn config(dir: &std::path::Path, optimizer: &str, evaluations: u32) -> String {
    let text = std::fs::read_to_string("configs/bridge-placement.toml")
        .unwrap()
        .replace(
            "speeds = { from = 78.0, to = 90.0, step = 2.0 }   # m/s",
            "speed = 84.0",
        )
        .replace(
            "max_evaluations = 300",
            &format!("max_evaluations = {evaluations}"),
        )
        .replace("name = \"cma-es\"", &format!("name = \"{optimizer}\""));
    assert!(text.contains("speed = 84.0") && text.contains(&format!("= {evaluations}")));
    write(dir, &format!("{optimizer}.toml"), &text)
}

/// `tmdopt run` of `cfg` into `dir`, then `simulate --design` of its result: both JSON
/// outputs.
fn run_and_simulate(dir: &std::path::Path, cfg: &str) -> (serde_json::Value, serde_json::Value) {
    let out = dir.join("run");
    let v = json(&[
        "run",
        "--config",
        cfg,
        "--json",
        "-q",
        "--out",
        out.to_str().unwrap(),
    ]);
    let result = out.join("result.json");
    let o = tmdopt(&["simulate", "--design", result.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (v, serde_json::from_slice(&o.stdout).unwrap())
}

#[test]
fn a_run_chooses_the_node_and_simulate_puts_the_tmd_there() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config(dir.path(), "cma-es", 40);
    let (v, simulated) = run_and_simulate(dir.path(), &cfg);
    assert_eq!(
        v["variable_names"],
        serde_json::json!(["tmd[0].k", "tmd[0].c", "tmd[0].node"])
    );
    assert_eq!(
        v["variable_types"],
        serde_json::json!(["continuous", "continuous", "categorical"])
    );
    // The candidate's index, a JSON integer; the node is in the details.
    let index = v["best_x"][2].as_u64().expect("an integer");
    let node = v["tmd_nodes"][0].as_u64().unwrap();
    // Candidates 2..=12 (indices 0..=10), then 14..=24: node 13 is the support.
    assert_eq!(node, if index <= 10 { index + 2 } else { index + 3 });
    // The seeded classical designs put the TMD at the first mode's antinode, node 19,
    // where the exhaustive search of the library's test finds the best node too.
    assert_eq!(node, 19);
    // The design read back from the result: the same crossing, the same d_max.
    assert_eq!(simulated["dynamic_max_mm"], v["dynamic_max_mm"]);
}

#[test]
fn optimisers_of_continuous_variables_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["nelder-mead", "pso", "sa"] {
        // A budget of whole iterations, so that no budget warning comes first.
        let cfg = config(dir.path(), name, 400);
        assert_input_error(
            &["run", "--config", &cfg, "-q"],
            &[
                name,
                "bridge-tmd's tmd[0].node is categorical",
                "cma-es (with margin)",
            ],
        );
    }
}

/// configs/bridge-mass-budget.toml: 1 to 3 TMDs sharing the paper's 4498.2 kg, each
/// with its node, tuning and share, and the count a variable. Every seed's run finds one
/// TMD of the whole mass at midspan (node 18), as good as rw-road-s1's best-known value
/// (0.38375 mm, 10000 evaluations of the 2 variables at node 18): with 800 evaluations of
/// the 13 variables, seeds 0–2 come within 0.11 % of it, so 0.2 % leaves room without
/// letting a split that costs more (rw-road-s2's best-known is 1.2 % worse) pass.
#[test]
fn a_mass_budget_run_chooses_how_many_tmds_and_where() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("configs/bridge-mass-budget.toml")
        .unwrap()
        .replace("max_evaluations = 3000", "max_evaluations = 800");
    assert!(text.contains("= 800"));
    let cfg = write(dir.path(), "budget.toml", &text);
    let (v, simulated) = run_and_simulate(dir.path(), &cfg);
    let names = v["variable_names"].as_array().unwrap();
    assert_eq!(names.len(), 13);
    assert_eq!(names[12], "mass_budget.count");
    assert_eq!(v["variable_types"][12], "integer");
    assert_eq!(v["variable_types"][9], "integer");
    assert_eq!(v["best_x"][12].as_u64(), Some(1));
    assert_eq!(v["tmd_nodes"], serde_json::json!([18]));
    assert_eq!(v["tmd_masses_kg"], serde_json::json!([4498.2]));
    let cost = v["best_cost"].as_f64().unwrap();
    assert!(cost < 0.38375 * 1.002, "{cost}");
    assert_eq!(simulated["dynamic_max_mm"], v["dynamic_max_mm"]);
}
