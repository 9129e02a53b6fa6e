//! Optimisers against known optima (the acceptance numbers of the framework).

use tmdopt::registry::build_optimizer;
use tmdopt_algorithms::{Budget, Executor, Problem};
use tmdopt_problems::testfns::{Function, TestFunction};

fn final_costs(opt: &str, f: Function, budget: Budget, seeds: std::ops::Range<u64>) -> Vec<f64> {
    let p = TestFunction::new(f);
    seeds
        .map(|seed| {
            let mut o = build_optimizer(opt, &toml::Table::new(), "optimizer").unwrap();
            Executor::new(&p, budget.check().unwrap(), seed)
                .run(o.as_mut())
                .unwrap()
                .best_cost
        })
        .collect()
}

/// Every optimiser of the catalogue except the random-search baseline reaches F16
/// (−1.0316) and F18 (3) within 1e-3 on at least 9 of 10 seeds with 10 000 evaluations
/// (its defaults). 1e-3 is the acceptance tolerance.
#[test]
fn every_optimizer_solves_f16_and_f18() {
    let budget = Budget {
        max_evaluations: Some(10_000),
        ..Default::default()
    };
    let opts = tmdopt_algorithms::solver::CATALOGUE
        .iter()
        .map(|e| e.name)
        .filter(|n| *n != "random");
    for opt in opts {
        for f in [Function::F16, Function::F18] {
            let opt_value = TestFunction::new(f).known_optimum().unwrap();
            let costs = final_costs(opt, f, budget.clone(), 0..10);
            let hits = costs
                .iter()
                .filter(|c| (*c - opt_value).abs() <= 1e-3)
                .count();
            assert!(
                hits >= 9,
                "{opt} on {}: {hits}/10 within 1e-3: {costs:?}",
                f.id()
            );
        }
    }
}

/// The faithful WOA on F1 (30-D, 30 whales × 500 iterations) goes far below 1e-20 on every
/// one of 10 seeds (the reference code's behaviour; the paper reports 1.4e-30 on average).
#[test]
fn woa_reaches_far_below_1e_20_on_f1() {
    let budget = Budget {
        max_iterations: Some(500),
        ..Default::default()
    };
    let costs = final_costs("woa", Function::F1, budget, 0..10);
    let worst = costs.iter().cloned().fold(0.0, f64::max);
    assert!(worst < 1e-20, "{costs:?}");
}
