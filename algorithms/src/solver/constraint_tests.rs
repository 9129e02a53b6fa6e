//! Constrained costs across the catalogue: the evaluator's best point follows the
//! feasibility rules; every optimiser that handles constraints solves two problems with
//! known optima (a sphere cut by two linear constraints, CEC 2006's G06, whose optimum
//! sits in a thin crescent where two nonlinear constraints are active); the others are
//! refused; a checkpoint in the middle resumes to the same result.

use crate::core::error::EvalError;
use crate::solver::test_budget as budget;
use crate::solver::CATALOGUE;
use crate::{Bounds, Budget, Evaluator, Executor, FnProblem, Problem};

/// The sphere on [−5, 5]³ with `x₀ + 1 <= 0` and `x₁ <= 0` (pycma's example for
/// `ConstrainedFitnessAL`): the optimum is (−1, 0, 0), `f* = 1`, with the first
/// constraint active.
fn cut_sphere() -> FnProblem {
    FnProblem::new(
        "cut-sphere",
        vec![Bounds::new(-5.0, 5.0).unwrap(); 3],
        |x: &[f64]| Ok(x.iter().map(|v| v * v).sum()),
    )
    .with_constraints(2, |x: &[f64]| vec![x[0] + 1.0, x[1]])
}

/// G06 of the CEC 2006 constrained suite (Liang et al. 2006, Table 1):
/// `f = (x₁ − 10)³ + (x₂ − 20)³` on [13, 100] × [0, 100] with
/// `100 − (x₁ − 5)² − (x₂ − 5)² <= 0` and `(x₁ − 6)² + (x₂ − 5)² − 82.81 <= 0`;
/// `f* = −6961.8138755801664` at (14.0950…, 0.8429…), both constraints active. The
/// feasible region is 0.0066 % of the box.
fn g06() -> FnProblem {
    FnProblem::new(
        "g06",
        vec![
            Bounds::new(13.0, 100.0).unwrap(),
            Bounds::new(0.0, 100.0).unwrap(),
        ],
        |x: &[f64]| Ok((x[0] - 10.0).powi(3) + (x[1] - 20.0).powi(3)),
    )
    .with_constraints(2, |x: &[f64]| {
        vec![
            100.0 - (x[0] - 5.0).powi(2) - (x[1] - 5.0).powi(2),
            (x[0] - 6.0).powi(2) + (x[1] - 5.0).powi(2) - 82.81,
        ]
    })
}

const G06_OPTIMUM: f64 = -6_961.813_875_580_166_4;

/// A feasible point beats any infeasible one; infeasible ones compare by violation; the
/// best cost is the best feasible cost (`+inf` until one is feasible) and the trace
/// records only feasible improvements; costs alone are `+inf` for infeasible points.
#[test]
fn the_evaluator_keeps_the_best_feasible_point() {
    let p = cut_sphere();
    let mut ev = Evaluator::new(&p, None, false);
    assert_eq!(ev.constraints(), 2);
    // Infeasible: violations 1 + 1 = 2, then 0.5.
    let c = ev
        .evaluate_batch(&[vec![0.0, 1.0, 0.0], vec![-0.5, 0.0, 0.0]])
        .unwrap();
    assert_eq!(c, vec![f64::INFINITY, f64::INFINITY]);
    assert_eq!(
        (ev.best_x(), ev.best_cost()),
        (&[-0.5, 0.0, 0.0][..], f64::INFINITY)
    );
    assert!(!ev.best_feasible());
    assert_eq!(ev.best_constraints(), &[0.5, 0.0]);
    assert!(ev.trace().is_empty());
    // A feasible point of high cost beats them.
    assert_eq!(ev.evaluate(&[-4.0, -1.0, 0.0]), Ok(17.0));
    assert!(ev.best_feasible());
    assert_eq!(ev.best_cost(), 17.0);
    // An infeasible point of low cost does not.
    assert_eq!(ev.evaluate(&[0.0, 0.0, 0.0]), Ok(f64::INFINITY));
    assert_eq!(ev.best_cost(), 17.0);
    assert_eq!(ev.evaluate(&[-1.0, 0.0, 0.0]), Ok(1.0));
    assert_eq!(ev.best_x(), &[-1.0, 0.0, 0.0]);
    assert_eq!(ev.trace().len(), 2);
    assert_eq!(ev.evaluations(), 5);
}

/// The result reports feasibility and the largest violation; a run whose points were
/// all infeasible has no best cost.
#[test]
fn results_report_feasibility() {
    let p = cut_sphere();
    let mut opt = CATALOGUE
        .iter()
        .find(|e| e.name == "de")
        .unwrap()
        .build(&serde_json::json!({}))
        .unwrap();
    let r = Executor::new(&p, budget(3_000), 1)
        .run(opt.as_mut())
        .unwrap();
    assert_eq!(r.feasible, Some(true));
    assert_eq!(r.max_violation, Some(0.0));
    assert_eq!(r.best_constraints.len(), 2);
    // Nothing feasible in the box: the least violating point, no cost.
    let never = FnProblem::new(
        "never",
        vec![Bounds::new(0.0, 1.0).unwrap()],
        |x: &[f64]| Ok(x[0]),
    )
    .with_constraints(1, |x: &[f64]| vec![2.0 - x[0]]);
    let r = Executor::new(&never, budget(500), 1)
        .run(opt.as_mut())
        .unwrap();
    assert_eq!(r.feasible, Some(false));
    assert!(r.best_cost.is_infinite());
    assert!((r.best_x[0] - 1.0).abs() < 1e-6, "{:?}", r.best_x);
    assert!((r.max_violation.unwrap() - 1.0).abs() < 1e-6);
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["best_cost"], serde_json::Value::Null);
    assert_eq!(json["feasible"], false);
}

/// Each handler, on each problem, ends feasible and near the optimum. The relative
/// tolerances are about ten times what each reaches at these budgets with seed 3
/// (measured: cut sphere, CMA-ES 6e-9, DE and L-SHADE 1e-15, GA 2e-4, WOA 2e-2, NSGA-II
/// 5e-3, random search 1.04; G06, CMA-ES 4e-8, L-SHADE 2e-15, DE 8e-2, GA 4e-2, WOA 3e-2,
/// NSGA-II 1.4e-2). A handler that ignored the constraints would report a cost below
/// the optimum, which fails at once; one that ranked infeasible points as feasible
/// drifts to G06's infeasible corner of lowest cost (−7973 at (13, 0)) and misses the
/// crescent. Two combinations are left out of G06, as measured failures the docs state:
/// DE's ε-constraint (its population converges at that corner while ε is still large
/// and cannot move once ε is 0: 0 of 10 seeds feasible at 20 000 evaluations, where
/// L-SHADE's ε-constraint solves all 10), and random search (the feasible region is
/// 0.0066 % of the box).
#[test]
fn every_handler_solves_the_constrained_problems() {
    let handlers = [
        ("cma-es", serde_json::json!({}), 1e-6, 1e-6),
        ("de", serde_json::json!({}), 1e-9, 0.2),
        (
            "de",
            serde_json::json!({"constraint_handling": "epsilon"}),
            1e-9,
            f64::NAN,
        ),
        ("lshade", serde_json::json!({}), 1e-9, 1e-9),
        (
            "lshade",
            serde_json::json!({"constraint_handling": "epsilon"}),
            1e-9,
            1e-9,
        ),
        ("ga", serde_json::json!({}), 2e-3, 0.2),
        ("woa", serde_json::json!({}), 0.2, 0.2),
        ("nsga2", serde_json::json!({}), 0.05, 0.1),
        ("random", serde_json::json!({}), 1.5, f64::NAN),
    ];
    let mut report = String::new();
    let mut failures = 0;
    for (k, (problem, optimum, evals)) in [(cut_sphere(), 1.0, 6_000), (g06(), G06_OPTIMUM, 20_000)]
        .into_iter()
        .enumerate()
    {
        for (name, cfg, tol_sphere, tol_g06) in &handlers {
            let tol = if k == 0 { *tol_sphere } else { *tol_g06 };
            if tol.is_nan() {
                continue;
            }
            let entry = CATALOGUE.iter().find(|e| e.name == *name).unwrap();
            let mut opt = entry.build(cfg).unwrap();
            let r = Executor::new(&problem, budget(evals), 3)
                .run(opt.as_mut())
                .unwrap();
            let err = (r.best_cost - optimum).abs() / optimum.abs();
            report.push_str(&format!(
                "{} {name} {cfg}: {} ({err:.1e}, feasible {:?})\n",
                problem.name(),
                r.best_cost,
                r.feasible
            ));
            // Never below the optimum: the constraints were kept.
            assert!(r.best_cost >= optimum - 1e-9 * optimum.abs(), "{report}");
            if err >= tol || r.feasible != Some(true) {
                failures += 1;
            }
        }
    }
    assert_eq!(failures, 0, "{report}");
}

/// Optimisers without constraint handling are refused before anything is evaluated.
#[test]
fn the_others_are_refused() {
    let p = cut_sphere();
    let mut handlers = 0;
    for entry in CATALOGUE {
        let mut opt = entry.build(&serde_json::json!({})).unwrap();
        if opt.constraints() || opt.multi_objective() {
            handlers += 1;
            continue;
        }
        let e = Executor::new(&p, budget(100), 1)
            .run(opt.as_mut())
            .unwrap_err();
        assert!(
            e.to_string()
                .contains("does not handle constraints, but cut-sphere has 2"),
            "{}: {e}",
            entry.name
        );
    }
    assert_eq!(handlers, 7, "cma-es, de, lshade, ga, woa, nsga2 and random");
}

/// The ε-constraint needs an evaluation budget; a bad ε parameter names its field.
#[test]
fn epsilon_parameters_are_checked() {
    let de = CATALOGUE.iter().find(|e| e.name == "de").unwrap();
    let e = de
        .build(&serde_json::json!({"constraint_handling": "epsilon", "epsilon_cp": 0.5}))
        .err()
        .unwrap();
    assert!(e.to_string().contains("epsilon_cp"), "{e}");
    let mut opt = de
        .build(&serde_json::json!({"constraint_handling": "epsilon"}))
        .unwrap();
    let iterations = Budget {
        max_iterations: Some(10),
        ..Default::default()
    }
    .check()
    .unwrap();
    let e = Executor::new(&cut_sphere(), iterations, 1)
        .run(opt.as_mut())
        .unwrap_err();
    assert!(e.to_string().contains("budget.max_evaluations"), "{e}");
}

/// Resumed from a checkpoint in the middle (through JSON), every handler's constrained
/// run ends exactly as the uninterrupted one.
#[test]
fn constrained_runs_resume_exactly() {
    let p = g06();
    for (name, cfg) in [
        ("cma-es", serde_json::json!({})),
        ("de", serde_json::json!({"constraint_handling": "epsilon"})),
        ("lshade", serde_json::json!({})),
        ("ga", serde_json::json!({})),
        ("woa", serde_json::json!({})),
    ] {
        let entry = CATALOGUE.iter().find(|e| e.name == name).unwrap();
        let mut saved = Vec::new();
        let mut sink = |c: &crate::Checkpoint| saved.push(serde_json::to_string(c).unwrap());
        let full = Executor::new(&p, budget(3_000), 5)
            .checkpoint_every(7, &mut sink)
            .run(entry.build(&cfg).unwrap().as_mut())
            .unwrap();
        let mid: crate::Checkpoint = serde_json::from_str(&saved[saved.len() / 2]).unwrap();
        let resumed = Executor::new(&p, budget(3_000), 5)
            .resume_from(mid)
            .run(entry.build(&cfg).unwrap().as_mut())
            .unwrap();
        assert_eq!(
            (
                &full.best_x,
                full.best_cost,
                &full.best_constraints,
                &full.trace
            ),
            (
                &resumed.best_x,
                resumed.best_cost,
                &resumed.best_constraints,
                &resumed.trace
            ),
            "{name}"
        );
    }
}

/// A failing constraint evaluation stops the run like a failing cost.
#[test]
fn a_failing_evaluation_stops_the_run() {
    let p = FnProblem::new(
        "fails",
        vec![Bounds::new(0.0, 1.0).unwrap()],
        |x: &[f64]| {
            if x[0] > 0.5 {
                Err(EvalError::new("diverged"))
            } else {
                Ok(x[0])
            }
        },
    )
    .with_constraints(1, |x: &[f64]| vec![0.1 - x[0]]);
    let mut opt = CATALOGUE
        .iter()
        .find(|e| e.name == "ga")
        .unwrap()
        .build(&serde_json::json!({}))
        .unwrap();
    let r = Executor::new(&p, budget(1_000), 1)
        .run(opt.as_mut())
        .unwrap();
    assert_eq!(r.termination, crate::Termination::ProblemError);
    assert!(p.dim() == 1 && r.error.unwrap().contains("diverged"));
}
