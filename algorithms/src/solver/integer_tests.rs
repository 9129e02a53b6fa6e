//! Integer and categorical variables across the catalogue: every evaluation sees valid
//! values, optimisers that cannot search them are refused, and CMA-ES with margin solves
//! a mixed-integer ellipsoid that CMA-ES with rounding does not at the same budget.

use crate::core::error::EvalError;
use crate::solver::test_budget as budget;
use crate::solver::CATALOGUE;
use crate::{Bounds, Executor, FnProblem, Problem, VariableType};

/// A problem that fails any evaluation of an invalid integer or categorical value.
fn strict() -> FnProblem {
    let b = |l, u| Bounds::new(l, u).unwrap();
    FnProblem::new(
        "strict",
        vec![b(-3.0, 7.0), b(-1.0, 1.0), b(0.0, 2.0), b(0.0, 1.0)],
        |x: &[f64]| {
            for (i, lo, hi) in [(0, -3.0, 7.0), (2, 0.0, 2.0), (3, 0.0, 1.0)] {
                let v = x[i];
                if v.fract() != 0.0 || v < lo || v > hi {
                    return Err(EvalError::new(format!("x[{i}] = {v} is not a valid value")));
                }
            }
            Ok((x[0] - 2.0).powi(2) + x[1] * x[1] + (x[2] - 1.0).abs() + x[3])
        },
    )
    .with_types(vec![
        VariableType::Integer,
        VariableType::Continuous,
        VariableType::Categorical,
        VariableType::Integer,
    ])
}

/// Every optimiser that accepts integer variables runs on the strict problem without one
/// invalid evaluation and reports a best point of valid values; the others are refused
/// before anything is evaluated, naming the first integer variable.
#[test]
fn every_evaluation_sees_valid_integers() {
    let p = strict();
    for entry in CATALOGUE {
        let mut opt = entry.build(&serde_json::json!({})).unwrap();
        let r = Executor::new(&p, budget(400), 1).run(opt.as_mut());
        if opt.integer_variables() {
            let r = r.unwrap_or_else(|e| panic!("{}: {e}", entry.name));
            assert!(r.error.is_none(), "{}: {:?}", entry.name, r.error);
            assert_eq!(r.evaluations, 400, "{}", entry.name);
            for i in [0, 2, 3] {
                assert_eq!(r.best_x[i].fract(), 0.0, "{}: {:?}", entry.name, r.best_x);
            }
            assert_eq!(r.best_x[0], 2.0, "{} found the integer optimum", entry.name);
        } else {
            let e = r
                .err()
                .unwrap_or_else(|| panic!("{} was not refused", entry.name));
            let msg = e.to_string();
            assert!(
                msg.contains("strict's x[0] is integer"),
                "{}: {msg}",
                entry.name
            );
        }
    }
    let n = CATALOGUE
        .iter()
        .filter(|e| e.build(&serde_json::json!({})).unwrap().integer_variables())
        .count();
    assert_eq!(n, 7, "cma-es, de, lshade, ga, woa, nsga2 and random");
}

/// A mixed-integer ellipsoid like the margin paper's "EllipsoidInt" (Hamano et al. 2022,
/// §5): `f = Σ 1000^{2i/(n−1)} (x_i − 0.37)²` on [−10, 10]ⁿ, the first half of the
/// variables integers; the optimum has them at 0 and the continuous ones at 0.37. Scaled
/// by up to 10⁶, the integer coordinates are the ones plain CMA-ES freezes at a wrong
/// value once σ has shrunk for the continuous ones.
fn ellipsoid_int(n: usize) -> FnProblem {
    let nz = n / 2;
    let scale = move |i: usize| 1000f64.powf(2.0 * i as f64 / (n - 1) as f64);
    let optimum: f64 = (0..nz).map(|i| scale(i) * 0.37 * 0.37).sum();
    let mut types = vec![VariableType::Integer; nz];
    types.resize(n, VariableType::Continuous);
    FnProblem::new(
        "ellipsoid-int",
        vec![Bounds::new(-10.0, 10.0).unwrap(); n],
        move |x: &[f64]| Ok((0..n).map(|i| scale(i) * (x[i] - 0.37).powi(2)).sum()),
    )
    .with_types(types)
    .with_optimum(optimum)
}

/// Runs CMA-ES (`integers` = `margin` or `rounding`) on the ellipsoid from `seeds` and
/// counts the runs within 1e-6 of the optimum (the target of COCO's mixint runs is 1e-8
/// relative to f's range; 1e-6 absolute on an optimum of about 10⁴ is tighter than the
/// nearest wrong integer, which costs at least 0.26).
fn successes(integers: &str, n: usize, evaluations: u64, seeds: std::ops::Range<u64>) -> usize {
    let p = ellipsoid_int(n);
    let optimum = p.known_optimum().unwrap();
    seeds
        .filter(|&seed| {
            let mut opt = crate::solver::find("cma-es")
                .unwrap()
                .build(&serde_json::json!({ "integers": integers }))
                .unwrap();
            let r = Executor::new(&p, budget(evaluations), seed)
                .run(opt.as_mut())
                .unwrap();
            r.best_cost - optimum < 1e-6
        })
        .count()
}

/// 10 variables (5 integers), 10 000 evaluations, 10 seeds: measured 9/10 with margin and
/// 2/10 with rounding (with 20 000 both solve all ten, rounding through IPOP restarts).
/// The bounds leave room for a change of random stream; without the margin correction
/// (`correct` a no-op) the margin runs are the rounding runs and this fails.
#[test]
fn margin_solves_what_rounding_does_not() {
    let margin = successes("margin", 10, 10_000, 0..10);
    let rounding = successes("rounding", 10, 10_000, 0..10);
    assert!(
        margin >= 8 && rounding <= 4,
        "margin {margin}/10, rounding {rounding}/10"
    );
}

/// Random search draws each value of a discrete variable equally often: 30 000 draws of
/// {0, 1, 2}, each within 3 % of 10 000 (the binomial's standard deviation is 82, so 3 %
/// is 3.7 σ; rounding a uniform draw would give 7 500, 15 000, 7 500).
#[test]
fn random_search_draws_every_value_equally() {
    let counts = std::sync::Arc::new(std::sync::Mutex::new([0u64; 3]));
    let seen = counts.clone();
    let p = FnProblem::new(
        "three",
        vec![Bounds::new(0.0, 2.0).unwrap()],
        move |x: &[f64]| {
            seen.lock().unwrap()[x[0] as usize] += 1;
            Ok(x[0])
        },
    )
    .with_types(vec![VariableType::Integer]);
    let mut opt = crate::solver::find("random")
        .unwrap()
        .build(&serde_json::json!({}))
        .unwrap();
    Executor::new(&p, budget(30_000), 5)
        .run(opt.as_mut())
        .unwrap();
    for c in *counts.lock().unwrap() {
        assert!((9_700..=10_300).contains(&c), "{counts:?}");
    }
}

/// A discrete variable of one value is not searched, so an optimiser of continuous
/// variables may run; a categorical variable at its first or last choice is not reported
/// at a bound (nothing lies beyond a list), an integer one is.
#[test]
fn fixed_discrete_variables_are_not_searched() {
    let b = |l, u| Bounds::new(l, u).unwrap();
    let p = FnProblem::new("fixed", vec![b(2.0, 2.0), b(-1.0, 1.0)], |x: &[f64]| {
        Ok(x[0] + x[1] * x[1])
    })
    .with_types(vec![VariableType::Integer, VariableType::Continuous]);
    let mut nm = crate::solver::find("nelder-mead")
        .unwrap()
        .build(&serde_json::json!({}))
        .unwrap();
    let r = Executor::new(&p, budget(200), 0).run(nm.as_mut()).unwrap();
    assert_eq!(r.best_x[0], 2.0);
    let c = FnProblem::new("choice", vec![b(0.0, 3.0), b(0.0, 3.0)], |_: &[f64]| {
        Ok(0.0)
    })
    .with_types(vec![VariableType::Categorical, VariableType::Integer]);
    let at = crate::at_bounds(&c, &[0.0, 3.0]);
    assert_eq!(at.len(), 1);
    assert_eq!(at[0].variable, "x[1]");
}
