//! Limits as constraints on a footbridge: the schema and its errors; the constraint
//! values against the crowd check's own quantities and comfort classification; and the
//! design question they answer, the lightest TMD that reaches a comfort class, checked by
//! a second optimisation: 3 % less mass cannot reach the class with any tuning.

use tmdopt_algorithms::{Problem, SingleObjective};
use tmdopt_structures::footbridge::guidelines::{ComfortClass, Direction, Method};

use super::*;
use crate::build::params_from;
use crate::footbridge::problem::{FootbridgeTmd, FootbridgeTmdConfig};
use crate::test_support::optimise;

/// The example of `configs/footbridge-tmd.toml` (50 m steel span, HiVoSS TC2 and TC3,
/// vertical, one TMD at midspan) with the TMD's mass free in `mass_bounds` and `extra`
/// merged into `[problem]`.
fn problem(extra: serde_json::Value) -> Result<FootbridgeTmd, String> {
    let mut v = serde_json::to_value(FootbridgeTmdConfig::default()).unwrap();
    v["pedestrians"] = serde_json::json!({
        "method": "hivoss", "traffic_classes": ["TC2", "TC3"], "directions": ["vertical"]
    });
    v["tmd"][0]["mass_bounds"] = serde_json::json!([50.0, 3000.0]);
    v["tmd"][0]["mass"] = serde_json::json!(1052.5);
    v["tmd"][0].as_object_mut().unwrap().remove("mass_ratio");
    for (k, x) in extra.as_object().unwrap() {
        v[k] = x.clone();
    }
    let cfg: FootbridgeTmdConfig = params_from(&v).map_err(|e| e.to_string())?;
    cfg.problem().map_err(|e| e.to_string())
}

#[test]
fn limits_are_checked() {
    let c = FootLimitsConfig {
        comfort_class: Some(ComfortClass::Cl2),
        max_mass: Some(900.0),
        max_lateral_acceleration_m_s2: Some(0.2),
        ..Default::default()
    };
    let names: Vec<&str> = c.check().unwrap().iter().map(FootLimit::name).collect();
    assert_eq!(
        names,
        ["max_mass", "max_lateral_acceleration_m_s2", "comfort_class"]
    );
    let e = problem(serde_json::json!({"constraints": {"max_stroke_mm": 0.0}})).unwrap_err();
    assert_eq!(
        e,
        "constraints.max_stroke_mm: must be a positive finite limit, got 0"
    );
    let e = problem(serde_json::json!({"constraints": {"comfort_class": "CL4"}})).unwrap_err();
    assert!(
        e.starts_with("constraints.comfort_class: CL4 is unacceptable"),
        "{e}"
    );
    let e = problem(serde_json::json!({"constraints": {"comfort": "CL1"}})).unwrap_err();
    assert!(e.contains("unknown field `comfort`"), "{e}");
    let e = problem(serde_json::json!({"cost": "tmd-mass", "constraints": {"max_mass": 500.0}}))
        .unwrap_err();
    assert!(
        e.starts_with("cost: \"tmd-mass\" needs a limit on the response"),
        "{e}"
    );
}

/// Each constraint is its quantity of the crowd check over its limit, minus one (1e-12:
/// the same numbers divided), and the comfort-class constraint is feasible exactly when
/// the check's own classification (`ComfortClass::of`) reaches the class, for a tuned
/// design and a detuned one.
#[test]
fn constraints_are_the_checks_quantities() {
    let p = problem(serde_json::json!({"constraints": {
        "max_mass": 800.0, "max_stroke_mm": 20.0,
        "max_vertical_acceleration_m_s2": 0.7, "comfort_class": "CL2"
    }}))
    .unwrap();
    assert_eq!(p.constraints(), 4);
    for x in [p.initial_points()[0].clone(), vec![0.85, 0.01, 400.0]] {
        let v = p.evaluate_constrained(&x).unwrap();
        let r = p.crowd_check(&x).unwrap();
        let a = r.max_acceleration(Direction::Vertical);
        let stroke = r
            .cases
            .iter()
            .flat_map(|c| c.strokes.iter().copied())
            .fold(0.0f64, f64::max);
        approx::assert_relative_eq!(v.objectives[0], a, max_relative = 1e-12);
        approx::assert_relative_eq!(v.constraints[0], x[2] / 800.0 - 1.0, max_relative = 1e-12);
        approx::assert_relative_eq!(
            v.constraints[1],
            stroke * 1e3 / 20.0 - 1.0,
            max_relative = 1e-12
        );
        approx::assert_relative_eq!(v.constraints[2], a / 0.7 - 1.0, max_relative = 1e-12);
        approx::assert_relative_eq!(v.constraints[3], a / 1.0 - 1.0, max_relative = 1e-12);
        let class = ComfortClass::of(Method::Hivoss, Direction::Vertical, a);
        assert_eq!(v.constraints[3] <= 0.0, class <= ComfortClass::Cl2, "{a}");
    }
}

/// The lightest TMD for CL1 (vertical ≤ 0.5 m/s² under TC2 and TC3; without a TMD the
/// deck is CL4): `cost = "tmd-mass"` with the comfort class as a constraint ends
/// feasible with the constraint active (the mass is the cost, so any slack is mass to
/// remove). It is the lightest: with the mass fixed 3 % lower, the best tuning an
/// unconstrained optimisation of (f, ζ) finds stays above 0.5 m/s².
#[test]
fn the_lightest_tmd_that_reaches_a_comfort_class() {
    let p = problem(serde_json::json!({
        "cost": "tmd-mass", "constraints": {"comfort_class": "CL1"}
    }))
    .unwrap();
    let r = optimise(&p, "cma-es", 3000, 0);
    let v = p.evaluate_constrained(&r.best_x).unwrap();
    let mass = r.best_x[2];
    eprintln!(
        "lightest: {mass} kg, g = {:?}, x = {:?}",
        v.constraints, r.best_x
    );
    assert!(
        v.constraints[0] <= 0.0 && v.constraints[0] > -2e-3,
        "{:?}",
        v.constraints
    );
    approx::assert_relative_eq!(r.best_cost, mass, max_relative = 1e-12);
    let mut v = serde_json::to_value(FootbridgeTmdConfig::default()).unwrap();
    v["pedestrians"] = serde_json::json!({
        "method": "hivoss", "traffic_classes": ["TC2", "TC3"], "directions": ["vertical"]
    });
    v["tmd"][0]["mass"] = serde_json::json!(0.97 * mass);
    v["tmd"][0].as_object_mut().unwrap().remove("mass_ratio");
    let lighter = params_from::<FootbridgeTmdConfig>(&v)
        .unwrap()
        .problem()
        .unwrap();
    assert_eq!(lighter.bounds().len(), 2);
    let best = optimise(&lighter, "cma-es", 1500, 1).best_cost;
    eprintln!("3 % lighter: {best} m/s²");
    assert!(best > 0.5, "{best}");
}
