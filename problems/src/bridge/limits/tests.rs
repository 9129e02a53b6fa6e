//! Limits as constraints: the schema and its errors, and the check the issue names: a
//! stroke-limited design by constraint meets its limit with the constraint active, where
//! the exterior penalty of the `stroke-limited` objective at the same budget ends beyond
//! it, and is better (lower d_max) than every penalty design that meets the limit.

use tmdopt_algorithms::{solver, Budget, Executor, RunResult, SingleObjective};

use super::*;
use crate::bridge::config::BridgeTmdConfig;
use crate::build::NoFiles;

/// Limits come out in the fixed order with their values; a bad one names its key.
#[test]
fn limits_are_checked() {
    let c = LimitsConfig {
        max_deck_acceleration_m_s2: Some(3.5),
        max_stroke_mm: Some(40.0),
        ..Default::default()
    };
    let l = c.check(false).unwrap();
    assert_eq!(
        l.iter()
            .map(|l| (l.quantity.key(), l.value))
            .collect::<Vec<_>>(),
        vec![("max_stroke_mm", 40.0), ("max_deck_acceleration_m_s2", 3.5)]
    );
    let bad = LimitsConfig {
        max_stroke_mm: Some(-1.0),
        ..Default::default()
    };
    let e = bad.check(false).unwrap_err().to_string();
    assert!(
        e.contains("constraints.max_stroke_mm") && e.contains("-1"),
        "{e}"
    );
    let car = LimitsConfig {
        max_car_body_acceleration_m_s2: Some(1.0),
        ..Default::default()
    };
    assert!(car.check(false).is_err() && car.check(true).is_ok());
}

fn run(cfg: &str, optimizer: &str) -> (RunResult, f64, f64) {
    let cfg: BridgeTmdConfig = toml::from_str(cfg).unwrap();
    let p = cfg.build(&NoFiles).unwrap();
    let mut opt = solver::find(optimizer)
        .unwrap()
        .build(&serde_json::json!({}))
        .unwrap();
    let budget = Budget {
        max_evaluations: Some(1_500),
        ..Default::default()
    }
    .check()
    .unwrap();
    let r = Executor::new(&p, budget, 1).run(opt.as_mut()).unwrap();
    let perf = p.performance(&r.best_x).unwrap();
    (r, perf.d_max * 1e3, perf.max_stroke * 1e3)
}

/// The paper's scenario 1 (one TMD at midspan; unconstrained, its best design strokes
/// 1.35 mm for d_max = 0.384 mm) with the stroke limited to 0.8 mm. By constraint, CMA-ES
/// and L-SHADE end feasible with the stroke at the limit to 1e-4 (measured: 0.8000 mm,
/// d_max 0.4610 mm). The penalty (`stroke-limited`, w = 100) at the same budget ends
/// 0.14 % beyond the limit (measured 0.8011 mm): its optimum is infeasible by
/// construction. Tightening the penalty's limit by 1 % to make it feasible costs more
/// d_max than the constraint (measured: 0.4621 vs 0.4610 mm, the stroke then 0.7931 mm:
/// a penalty cannot be tuned to end at the limit).
#[test]
fn a_stroke_limit_by_constraint_is_met_exactly() {
    let limit = 0.8;
    for optimizer in ["cma-es", "lshade"] {
        let (c, d_c, s_c) = run(
            &format!("scenario = 1\n[constraints]\nmax_stroke_mm = {limit}\n"),
            optimizer,
        );
        assert_eq!(c.feasible, Some(true), "{optimizer}");
        assert!(
            s_c <= limit && s_c > limit * (1.0 - 1e-4),
            "{optimizer}: {s_c}"
        );
        assert!((c.best_constraints[0] - (s_c / limit - 1.0)).abs() < 1e-12);
        let (_, _, s_p) = run(
            &format!(
                "scenario = 1\nobjective = \"stroke-limited\"\nstroke_limit = {}\n",
                limit * 1e-3
            ),
            optimizer,
        );
        assert!(
            s_p > limit * (1.0 + 5e-4),
            "{optimizer}: the penalty's stroke {s_p}"
        );
        let (_, d_p, s_p) = run(
            &format!(
                "scenario = 1\nobjective = \"stroke-limited\"\nstroke_limit = {}\n",
                0.99 * limit * 1e-3
            ),
            optimizer,
        );
        assert!(s_p <= limit, "{optimizer}: {s_p}");
        assert!(d_c < d_p, "{optimizer}: {d_c} vs {d_p}");
    }
}

/// The problem's constraints are its limits, named by their keys; over an envelope a
/// limit takes its own worst crossing.
#[test]
fn constraints_are_the_limits() {
    let cfg: BridgeTmdConfig = toml::from_str(
        "scenario = 1\nspeeds = [15.0, 25.0]\n[constraints]\nmax_stroke_mm = 1.0\nmax_acceleration_m_s2 = 0.5\n",
    )
    .unwrap();
    let p = cfg.build(&NoFiles).unwrap();
    assert_eq!(p.constraints(), 2);
    assert_eq!(
        p.constraint_names(),
        vec!["max_stroke_mm", "max_acceleration_m_s2"]
    );
    let x = [2.0e7, 5.0e3];
    let v = p.evaluate_constrained(&x).unwrap();
    assert_eq!(v.objectives[0], p.evaluate(&x).unwrap());
    let all = p.performances(&p.tmds_at(&x), false).unwrap();
    let stroke = all.iter().map(|q| q.max_stroke).fold(0.0, f64::max) * 1e3;
    let acc = all.iter().map(|q| q.max_acceleration).fold(0.0, f64::max);
    assert!((v.constraints[0] - (stroke / 1.0 - 1.0)).abs() < 1e-12);
    assert!((v.constraints[1] - (acc / 0.5 - 1.0)).abs() < 1e-12);
    // A robust or multi-objective problem refuses them.
    let front: BridgeTmdConfig = toml::from_str(
        "scenario = 1\nobjectives = [\"tmd-mass\", \"dynamic-max\"]\n[constraints]\nmax_stroke_mm = 1.0\n",
    )
    .unwrap();
    let e = front.build_problem(0, &NoFiles).err().unwrap().to_string();
    assert!(e.contains("constraints"), "{e}");
}
