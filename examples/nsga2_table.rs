//! The acceptance table of NSGA-II (issue 16): ZDT1–4, ZDT6 and DTLZ1–2 with a population
//! of 100 for 25 000 evaluations, seeds 1–15. For each problem, the hypervolume with
//! reference point 1.1 in every objective of the run's archive (every non-dominated point
//! evaluated, tmdopt's result) and of the final population's first front (what the
//! NSGA-II papers and pymoo report), median and worst, next to pymoo 0.6.2's median and
//! worst on the same set-up (`problems/src/multi/reference.json`, from
//! `scripts/moo_reference.py`) and the true front's hypervolume.
//!
//! `cargo run --release --example nsga2_table`

use rayon::prelude::*;
use tmdopt::algorithms::indicators::hypervolume;
use tmdopt::algorithms::solver::nsga2::{Nsga2, Nsga2Config};
use tmdopt::algorithms::{Budget, Executor, OptimizerConfig, Problem};
use tmdopt::problems::multi::{MultiFunction, MultiTest, MultiTestConfig};
use tmdopt_algorithms::MultiObjective;

fn median_and_worst(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (tmdopt::algorithms::stats::quantile(&v, 0.5), v[0])
}

fn main() {
    let reference: serde_json::Value =
        serde_json::from_str(include_str!("../problems/src/multi/reference.json")).unwrap();
    println!("| problem | n | archive HV median | archive worst | population HV median | population worst | pymoo median | pymoo worst | true front | wall (s, 15 runs) |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for f in MultiFunction::ALL {
        let p = MultiTest::build(f, &MultiTestConfig::default()).unwrap();
        let r = p.reference_point().unwrap();
        let start = std::time::Instant::now();
        let runs: Vec<(f64, f64)> = (1..=15u64)
            .into_par_iter()
            .map(|seed| {
                let mut o = Nsga2::new(Nsga2Config::default().check().unwrap());
                let budget = Budget {
                    max_evaluations: Some(25_000),
                    ..Default::default()
                }
                .check()
                .unwrap();
                let res = Executor::new(&p, budget, seed)
                    .parallel(false)
                    .run(&mut o)
                    .unwrap();
                let pop = hypervolume(&o.population_front(), &r).unwrap();
                (res.hypervolume.unwrap_or(0.0), pop)
            })
            .collect();
        let wall = start.elapsed().as_secs_f64();
        let (am, aw) = median_and_worst(runs.iter().map(|r| r.0).collect());
        let (pm, pw) = median_and_worst(runs.iter().map(|r| r.1).collect());
        let py = &reference["nsga2"][f.id()];
        let exact = &reference["front_hypervolume"][f.id()]["exact"];
        println!(
            "| {} | {} | {am:.4} | {aw:.4} | {pm:.4} | {pw:.4} | {:.4} | {:.4} | {:.4} | {wall:.1} |",
            f.id(),
            p.dim(),
            py["median"].as_f64().unwrap_or(f64::NAN),
            py["min"].as_f64().unwrap_or(f64::NAN),
            exact.as_f64().unwrap_or(f64::NAN),
        );
    }
}
