//! A TMD's floor as a design variable (`floor = { from, to }`): its schema and errors, and
//! the check the issue names: on a building whose response is its first mode's (the
//! 10-storey building of Sadek et al. under stationary Kanai–Tajimi ground motion, where
//! the first mode carries most of the roof's RMS), the optimiser puts the TMD on the roof,
//! where an exhaustive search over the floors at a fixed tuning puts it.

use tmdopt_algorithms::{Problem, SingleObjective, VariableType};

use super::BuildingTmd;
use crate::build::{params_from, BuildContext, NoFiles};
use crate::building::classical::Rule;
use crate::building::tmd_config::BuildingTmdConfig;
use crate::test_support::optimise;

/// The building of `configs/building-sadek10.toml` with one 3 % TMD of `floor`.
fn sadek(floor: serde_json::Value) -> Result<BuildingTmd, String> {
    let cfg: BuildingTmdConfig = params_from(&serde_json::json!({
        "building": {
            "masses": [179e3, 170e3, 161e3, 152e3, 143e3, 134e3, 125e3, 116e3, 107e3, 98e3],
            "stiffnesses": [62.47e6, 59.26e6, 56.14e6, 53.02e6, 49.91e6, 46.79e6, 43.67e6, 40.55e6, 37.43e6, 34.31e6],
            "damping": "modal", "damping_ratio": 0.05
        },
        "excitation": {"type": "kanai-tajimi", "s0": 1e-3, "omega_g": 15.6, "zeta_g": 0.6},
        "tmd": [{"floor": floor, "mass": 41550.0, "k_bounds": [0.0, 2e6], "c_bounds": [0.0, 2e5]}]
    }))
    .map_err(|e| e.to_string())?;
    let ctx = BuildContext {
        seed: 0,
        files: &NoFiles,
    };
    BuildingTmd::new(&cfg, &ctx).map_err(|e| e.to_string())
}

/// The floor variable comes after k and c, an integer over the range; the design's TMD
/// sits on the floor its value names; a fixed floor adds no variable.
#[test]
fn the_floor_variable_follows_its_range() {
    let p = sadek(serde_json::json!({"from": 3, "to": 10})).unwrap();
    assert_eq!(p.dim(), 3);
    assert_eq!(p.variable_names()[2], "tmd[0].floor");
    assert_eq!(p.variable_types()[2], VariableType::Integer);
    assert_eq!((p.bounds()[2].lower, p.bounds()[2].upper), (3.0, 10.0));
    assert_eq!(p.tmds(&[1e6, 1e5, 7.0])[0].at, 7);
    let f = sadek(serde_json::json!(9)).unwrap();
    assert_eq!(
        (f.dim(), f.variable_types()),
        (2, vec![VariableType::Continuous; 2])
    );
    assert_eq!(
        sadek(serde_json::json!({"from": 5, "to": 3}))
            .err()
            .unwrap(),
        "tmd[0].floor: { from = 5, to = 3 } must be a range of floors in 1..=10"
    );
    assert_eq!(
        sadek(serde_json::json!({"from": 1, "to": 11}))
            .err()
            .unwrap(),
        "tmd[0].floor: { from = 1, to = 11 } must be a range of floors in 1..=10"
    );
    assert!(sadek(serde_json::json!("roof"))
        .err()
        .unwrap()
        .contains("a floor (1 = lowest), or { from, to }"));
    // An unknown key of the range is refused, not ignored.
    assert!(sadek(serde_json::json!({"from": 1, "to": 10, "step": 2}))
        .err()
        .unwrap()
        .contains("a floor (1 = lowest), or { from, to }"));
}

/// At Den Hartog's tuning for the roof, the exhaustive search over the ten floors puts
/// the TMD on the roof (the RMS roof displacement falls floor by floor towards it: the
/// first mode's shape); the classical seed goes there too; and CMA-ES with margin over
/// (k, c, floor) from the middle of the box ends on the roof with the cost of the
/// roof-only optimum. The tolerance, 1e-5 relative, is loose for two CMA-ES runs of 1 500
/// evaluations on the same smooth 2-D minimum in (k, c) (rw-building-1's long runs agree
/// to 1e-13), and over 100 times below the step to floor 9 (0.16 % at this tuning,
/// checked), so a run stuck a floor down fails it.
#[test]
fn placement_on_a_building_finds_the_roof() {
    let p = sadek(serde_json::json!({"from": 1, "to": 10})).unwrap();
    let seed = p.classical(Rule::DenHartog).unwrap();
    assert_eq!(seed[2], 10.0);
    let costs: Vec<f64> = (1..=10)
        .map(|f| p.evaluate(&[seed[0], seed[1], f as f64]).unwrap())
        .collect();
    assert!(costs.windows(2).all(|w| w[1] < w[0]), "{costs:?}");
    let run = |p: &BuildingTmd| optimise(p, "cma-es", 1500, 3);
    let placed = run(&p);
    assert_eq!(placed.best_x[2], 10.0, "{:?}", placed.best_x);
    let roof = run(&sadek(serde_json::json!(10)).unwrap());
    let step = (costs[8] - costs[9]) / costs[9];
    assert!(step > 100.0 * 1e-5, "floor 9 is {step} above the roof");
    assert!(
        ((placed.best_cost - roof.best_cost) / roof.best_cost).abs() < 1e-5,
        "{} vs {}",
        placed.best_cost,
        roof.best_cost
    );
}
