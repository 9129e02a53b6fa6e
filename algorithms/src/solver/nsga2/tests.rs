//! NSGA-II through the executor: convergence on a problem with a known front, constraint
//! handling, exact budgets, the same front on any thread count and after a resume, and
//! the executor's refusals.

use super::*;
use crate::core::error::EvalError;
use crate::core::problem::{MultiObjective, Objective, Problem};
use crate::indicators::hypervolume;
use crate::solver::test_budget as budget;
use crate::{Budget, Checkpoint, Executor, RunResult};

/// ZDT1 in `n` variables (Zitzler, Deb, Thiele 2000), optionally with the constraint
/// `f1 >= 0.25` (as `0.25 - x1 <= 0`).
struct Zdt1 {
    bounds: Vec<Bounds>,
    constrained: bool,
}

impl Zdt1 {
    fn new(n: usize, constrained: bool) -> Self {
        Self {
            bounds: vec![Bounds::new(0.0, 1.0).unwrap(); n],
            constrained,
        }
    }
}

impl Problem for Zdt1 {
    fn name(&self) -> String {
        "zdt1".into()
    }
    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }
    fn objective(&self) -> Objective<'_> {
        Objective::Multi(self)
    }
}

impl MultiObjective for Zdt1 {
    fn objectives(&self) -> usize {
        2
    }
    fn constraints(&self) -> usize {
        usize::from(self.constrained)
    }
    fn evaluate_multi(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        let g = 1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64;
        let f = vec![x[0], g * (1.0 - (x[0] / g).sqrt())];
        Ok(MultiValue {
            objectives: f,
            constraints: if self.constrained {
                vec![0.25 - x[0]]
            } else {
                vec![]
            },
        })
    }
    fn reference_point(&self) -> Option<Vec<f64>> {
        Some(vec![1.1, 1.1])
    }
}

fn nsga2(population: usize) -> Nsga2 {
    Nsga2::new(
        Nsga2Config {
            population,
            ..Default::default()
        }
        .check()
        .unwrap(),
    )
}

fn run_on(threads: usize, p: &dyn Problem, evaluations: u64, seed: u64) -> RunResult {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| {
            Executor::new(p, budget(evaluations), seed)
                .run(&mut nsga2(40))
                .unwrap()
        })
}

/// On 10-variable ZDT1 with 100 individuals and 10 000 evaluations NSGA-II's archive
/// comes within 0.5% of the true front's hypervolume 1.21 − 1/3 = 0.87667; the
/// population's own first front within 1.5% (100 points spread evenly on the true front
/// reach 0.8714, 0.6% short). Breaking the crowding sort (`crowding[i]` for
/// `crowding[j]`: the most crowded survive) fails this bound and the next test.
#[test]
fn converges_to_the_zdt1_front() {
    let p = Zdt1::new(10, false);
    let mut opt = nsga2(100);
    let r = Executor::new(&p, budget(10_000), 1).run(&mut opt).unwrap();
    let exact = 1.21 - 1.0 / 3.0;
    let hv = r.hypervolume.unwrap();
    assert!(hv > exact * 0.995 && hv < exact, "{hv}");
    let pop = hypervolume(&opt.population_front(), &[1.1, 1.1]).unwrap();
    eprintln!("archive {hv}, population {pop}");
    assert!(pop > exact * 0.985 && pop <= hv, "{pop}");
    assert_eq!(r.evaluations, 10_000);
    assert_eq!(r.front_trace.last().unwrap().hypervolume, Some(hv));
    assert!(r.best_x.is_empty() && r.best_cost.is_infinite());
}

/// With the constraint `f1 >= 0.25` every archived point is feasible and the front is
/// the part of the true front with `f1 >= 0.25`.
#[test]
fn constraints_keep_the_front_feasible() {
    let p = Zdt1::new(6, true);
    let r = Executor::new(&p, budget(6_000), 2)
        .run(&mut nsga2(40))
        .unwrap();
    assert!(r.front.len() > 20);
    for q in &r.front {
        assert_eq!(q.violation, 0.0);
        assert!(q.objectives[0] >= 0.25);
        assert!(
            (q.objectives[1] - (1.0 - q.objectives[0].sqrt())).abs() < 0.05,
            "{q:?}"
        );
    }
}

/// The same seed gives the same front (every bit) on 1 and 2 threads, and a budget that
/// is not a multiple of the population is spent exactly.
#[test]
fn same_front_on_any_thread_count() {
    let p = Zdt1::new(8, false);
    let a = run_on(1, &p, 2_017, 5);
    let b = run_on(2, &p, 2_017, 5);
    assert_eq!(
        a,
        RunResult {
            wall_s: a.wall_s,
            ..b
        }
    );
    assert_eq!(a.evaluations, 2_017);
    assert!(!a.front.is_empty());
}

/// Resumed from a checkpoint in the middle (through JSON), the run ends with the front
/// of the uninterrupted run.
#[test]
fn resume_gives_the_same_front() {
    let p = Zdt1::new(8, true);
    let mut saved = Vec::new();
    let mut sink = |c: &Checkpoint| saved.push(serde_json::to_string(c).unwrap());
    let full = Executor::new(&p, budget(3_000), 9)
        .checkpoint_every(10, &mut sink)
        .run(&mut nsga2(40))
        .unwrap();
    let mid: Checkpoint = serde_json::from_str(&saved[saved.len() / 2]).unwrap();
    assert!(!mid.front.is_empty());
    let resumed = Executor::new(&p, budget(3_000), 9)
        .resume_from(mid)
        .run(&mut nsga2(40))
        .unwrap();
    assert_eq!(
        full,
        RunResult {
            wall_s: full.wall_s,
            ..resumed
        }
    );
}

/// The executor refuses a single-objective optimiser, a target cost and a bad reference
/// point before evaluating anything.
#[test]
fn executor_refuses_what_does_not_fit_several_objectives() {
    let p = Zdt1::new(4, false);
    let mut ga = crate::solver::find("ga")
        .unwrap()
        .build(&serde_json::json!({}))
        .unwrap();
    let e = Executor::new(&p, budget(100), 0)
        .run(ga.as_mut())
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "optimizer: ga minimises one cost, but zdt1 has 2 objectives: use a multi-objective \
         optimiser (nsga2)"
    );
    let target = Budget {
        max_evaluations: Some(100),
        target_cost: Some(0.0),
        ..Default::default()
    }
    .check()
    .unwrap();
    let e = Executor::new(&p, target, 0)
        .run(&mut nsga2(10))
        .unwrap_err();
    assert!(e.to_string().starts_with("budget.target_cost:"), "{e}");
    let e = Executor::new(&p, budget(100), 0)
        .reference_point(Some(vec![1.0, 1.0, 1.0]))
        .run(&mut nsga2(10))
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "reference_point: has 3 values, the problem has 2 objectives"
    );
}

/// Deb's bounded SBX and polynomial mutation never leave the box, even from parents on
/// the bounds and with a zero-width variable.
#[test]
fn operators_stay_in_bounds() {
    let b = vec![
        Bounds::new(0.0, 1.0).unwrap(),
        Bounds::new(-5.0, 5.0).unwrap(),
        Bounds::new(2.0, 2.0).unwrap(),
    ];
    let o = Nsga2::new(
        Nsga2Config {
            mutation_probability: Some(1.0),
            eta_c: 0.5,
            eta_m: 0.5,
            ..Default::default()
        }
        .check()
        .unwrap(),
    );
    let mut rng = crate::rng_from_seed(3);
    for _ in 0..2_000 {
        let [mut c1, mut c2] = o.crossover(&[0.0, 5.0, 2.0], &[1.0, -5.0, 2.0], &b, &mut rng);
        o.mutate(&mut c1, &b, &mut rng);
        o.mutate(&mut c2, &b, &mut rng);
        for c in [c1, c2] {
            assert!(c.iter().zip(&b).all(|(v, bd)| bd.contains(*v)), "{c:?}");
        }
    }
}
