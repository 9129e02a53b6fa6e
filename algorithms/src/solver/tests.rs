//! Behaviour shared by every optimiser: determinism across thread counts, bounds always
//! respected, exact budgets, failing objectives handled.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use proptest::prelude::*;

use crate::solver::{self, ga, neldermead, pso, random, sa, woa};
use crate::OptimizerConfig;
use crate::{Bounds, Budget, EvalError, Executor, FnProblem, Optimizer, RunResult, Termination};

/// Every catalogue entry with its defaults, plus the non-default variants worth testing
/// on their own. A new optimiser is picked up from the catalogue.
fn all_optimizers() -> Vec<Box<dyn Optimizer>> {
    let mut all: Vec<Box<dyn Optimizer>> = solver::CATALOGUE
        .iter()
        .map(|e| e.build(&serde_json::json!({})).unwrap())
        .collect();
    for (name, params) in [
        ("woa", serde_json::json!({"variant": "per-dimension"})),
        (
            "ga",
            serde_json::json!({"selection": "stochastic-uniform", "crossover": "scattered", "mutation": "gaussian"}),
        ),
        ("de", serde_json::json!({"variant": "best-1-bin"})),
        (
            "de",
            serde_json::json!({"variant": "current-to-pbest-1-bin", "archive": true, "adaptive": true}),
        ),
    ] {
        all.push(solver::find(name).unwrap().build(&params).unwrap());
    }
    all
}

/// A shifted, rotated-ish quadratic with a multimodal ripple: cheap but not trivial.
fn ripple(dim: usize) -> FnProblem {
    FnProblem::new(
        "ripple",
        vec![Bounds::new(-5.0, 5.0).unwrap(); dim],
        |x: &[f64]| {
            Ok(x.iter()
                .enumerate()
                .map(|(i, v)| {
                    let z = v - 0.3 * i as f64;
                    z * z + 0.5 * (1.0 - (3.0 * z).cos())
                })
                .sum())
        },
    )
}

fn run_on(threads: usize, opt: &mut dyn Optimizer, budget: &Budget, seed: u64) -> RunResult {
    let p = ripple(4);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        Executor::new(&p, budget.check().unwrap(), seed)
            .run(opt)
            .unwrap()
    })
}

/// Same seed, 1 thread vs 2 threads: bit-identical best point, cost, count and trace.
#[test]
fn seeded_runs_are_identical_on_one_and_two_threads() {
    let budget = Budget {
        max_evaluations: Some(2_000),
        ..Default::default()
    };
    for (mut a, mut b) in all_optimizers().into_iter().zip(all_optimizers()) {
        let r1 = run_on(1, a.as_mut(), &budget, 11);
        let r2 = run_on(2, b.as_mut(), &budget, 11);
        assert_eq!(r1.best_x, r2.best_x, "{}", a.name());
        assert_eq!(
            r1.best_cost.to_bits(),
            r2.best_cost.to_bits(),
            "{}",
            a.name()
        );
        assert_eq!(r1.trace, r2.trace, "{}", a.name());
        assert_eq!(
            (r1.evaluations, r1.iterations),
            (r2.evaluations, r2.iterations)
        );
        // Different seeds give different runs (a test that could not fail otherwise).
        let r3 = run_on(1, a.as_mut(), &budget, 12);
        assert_ne!(r1.best_x, r3.best_x, "{}", a.name());
    }
}

/// An evaluation budget is spent exactly: never more, and all of it unless the method
/// converged for good.
#[test]
fn evaluation_budget_is_exact() {
    for n in [1u64, 7, 333, 1000] {
        for mut opt in all_optimizers() {
            let r = run_on(
                1,
                opt.as_mut(),
                &Budget {
                    max_evaluations: Some(n),
                    ..Default::default()
                },
                3,
            );
            assert_eq!(r.evaluations, n, "{} with budget {n}", opt.name());
            assert_eq!(r.termination, Termination::MaxEvaluations, "{}", opt.name());
            assert!(r.best_cost.is_finite());
        }
    }
}

#[test]
fn target_stops_the_run() {
    for mut opt in all_optimizers() {
        let budget = Budget {
            max_evaluations: Some(50_000),
            target_cost: Some(2.0),
            ..Default::default()
        };
        let r = run_on(2, opt.as_mut(), &budget, 5);
        assert_eq!(r.termination, Termination::TargetReached, "{}", opt.name());
        assert!(r.best_cost <= 2.0);
        assert!(r.evaluations < 50_000);
    }
}

/// NaN counts as +inf; an error stops the run with the best point so far reported.
#[test]
fn failing_objective_stops_cleanly_and_nan_is_infinite() {
    let count = Arc::new(std::sync::atomic::AtomicU64::new(0));
    let c = count.clone();
    let p = FnProblem::new(
        "flaky",
        vec![Bounds::new(-1.0, 1.0).unwrap(); 2],
        move |x: &[f64]| {
            let k = c.fetch_add(1, Ordering::SeqCst);
            if k == 500 {
                return Err(EvalError::new("solver diverged"));
            }
            if x[0] > 0.5 {
                return Ok(f64::NAN);
            }
            Ok(x[0] * x[0] + x[1] * x[1])
        },
    );
    for mut opt in all_optimizers() {
        count.store(0, Ordering::SeqCst);
        let budget = Budget {
            max_evaluations: Some(5_000),
            ..Default::default()
        }
        .check()
        .unwrap();
        let r = Executor::new(&p, budget, 1)
            .parallel(false)
            .run(opt.as_mut())
            .unwrap();
        assert_eq!(r.termination, Termination::ProblemError, "{}", opt.name());
        assert_eq!(r.evaluations, 501);
        assert!(r
            .error
            .as_deref()
            .unwrap()
            .contains("evaluation 501 failed: solver diverged"));
        assert!(
            r.best_cost.is_finite() && r.best_x[0] <= 0.5,
            "{}: NaN point chosen",
            opt.name()
        );
    }
}

#[test]
fn argmin_and_framework_counts_agree() {
    let mut nm =
        neldermead::NelderMead::new(neldermead::NelderMeadConfig::default().check().unwrap());
    let r = run_on(
        1,
        &mut nm,
        &Budget {
            max_iterations: Some(300),
            ..Default::default()
        },
        2,
    );
    assert_eq!(nm.argmin_cost_count(), r.evaluations);
}

#[test]
fn woa_needs_a_horizon() {
    let mut w = woa::Woa::new(woa::WoaConfig::default().check().unwrap());
    let p = ripple(2);
    let e = Executor::new(
        &p,
        Budget {
            max_seconds: Some(1.0),
            ..Default::default()
        }
        .check()
        .unwrap(),
        0,
    )
    .run(&mut w)
    .unwrap_err();
    assert!(e.to_string().starts_with("budget: woa"));
}

#[test]
fn invalid_parameters_name_the_field() {
    let e = woa::WoaConfig {
        population: 0,
        ..Default::default()
    }
    .check()
    .unwrap_err();
    assert_eq!(e.to_string(), "population: must be at least 2, got 0");
    let e = ga::GaConfig {
        elite: 50,
        ..Default::default()
    }
    .check()
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "elite: must be less than population (50), got 50"
    );
    assert!(ga::GaConfig {
        crossover_rate: f64::NAN,
        ..Default::default()
    }
    .check()
    .is_err());
    assert!(sa::SaConfig {
        step: -1.0,
        ..Default::default()
    }
    .check()
    .is_err());
    assert!(pso::PsoConfig {
        population: 1,
        ..Default::default()
    }
    .check()
    .is_err());
    assert!(neldermead::NelderMeadConfig {
        rho: 0.7,
        ..Default::default()
    }
    .check()
    .is_err());
    assert!(random::RandomConfig { population: 0 }.check().is_err());
}

/// Initial points given to an optimiser are evaluated (classical designs seeding).
#[test]
fn initial_points_are_used() {
    for mut opt in all_optimizers() {
        opt.set_initial_points(vec![vec![0.0, 0.3, 0.6, 0.9]]);
        let r = run_on(
            1,
            opt.as_mut(),
            &Budget {
                max_evaluations: Some(60),
                ..Default::default()
            },
            9,
        );
        assert!(r.best_cost <= 1e-12, "{}: {}", opt.name(), r.best_cost);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Every point any optimiser evaluates lies inside the bounds, for any box and seed.
    #[test]
    fn bounds_are_always_respected(lo in -10.0f64..10.0, w in 0.0f64..5.0, seed in 0u64..1000) {
        let outside = Arc::new(AtomicBool::new(false));
        let flag = outside.clone();
        let bounds = vec![Bounds::new(lo, lo + w).unwrap(), Bounds::new(-1.0, 1.0).unwrap(), Bounds::new(lo, lo + 2.0 * w).unwrap()];
        let b2 = bounds.clone();
        let p = FnProblem::new("box", bounds, move |x: &[f64]| {
            if x.iter().zip(&b2).any(|(v, b)| !b.contains(*v)) {
                flag.store(true, Ordering::SeqCst);
            }
            // Optimum outside the box pulls every method against the walls.
            Ok(x.iter().map(|v| (v - 100.0).powi(2)).sum())
        });
        for mut opt in all_optimizers() {
            let budget = Budget { max_evaluations: Some(600), ..Default::default() }.check().unwrap();
            let r = Executor::new(&p, budget, seed).run(opt.as_mut()).unwrap();
            prop_assert!(!outside.load(Ordering::SeqCst), "{} left the box", opt.name());
            prop_assert_eq!(r.evaluations, 600);
        }
    }
}

/// The optimisers whose catalogue entry says they checkpoint (every built-in one).
fn checkpointable() -> Vec<Box<dyn Optimizer>> {
    all_optimizers()
        .into_iter()
        .filter(|o| solver::find(o.name()).unwrap().checkpoints)
        .collect()
}

#[test]
fn every_built_in_optimizer_checkpoints() {
    for e in solver::CATALOGUE {
        assert!(e.checkpoints, "{}", e.name);
    }
    assert_eq!(checkpointable().len(), all_optimizers().len());
}

/// Resumed from a checkpoint (written to JSON and read back) a run ends bit-identical
/// to the uninterrupted one.
#[test]
fn resumed_runs_equal_uninterrupted_runs() {
    let p = ripple(4);
    let budget = Budget {
        max_evaluations: Some(3_000),
        ..Default::default()
    }
    .check()
    .unwrap();
    for (mut a, mut b) in checkpointable().into_iter().zip(checkpointable()) {
        let mut saved: Vec<String> = Vec::new();
        let mut sink = |c: &crate::Checkpoint| saved.push(serde_json::to_string(c).unwrap());
        let full = Executor::new(&p, budget.clone(), 4)
            .checkpoint_every(7, &mut sink)
            .run(a.as_mut())
            .unwrap();
        assert!(saved.len() >= 3, "{}", a.name());
        let mid: crate::Checkpoint = serde_json::from_str(&saved[saved.len() / 2]).unwrap();
        assert!(mid.iterations > 0 && mid.iterations < full.iterations);
        let resumed = Executor::new(&p, budget.clone(), 4)
            .resume_from(mid)
            .run(b.as_mut())
            .unwrap();
        assert_eq!(resumed.best_x, full.best_x, "{}", a.name());
        assert_eq!(resumed.best_cost.to_bits(), full.best_cost.to_bits());
        assert_eq!(resumed.trace, full.trace);
        assert_eq!(
            (resumed.evaluations, resumed.iterations),
            (full.evaluations, full.iterations)
        );
    }
}

/// An interrupt stops the run after the current iteration with a checkpoint; resuming
/// from it gives the uninterrupted result. Optimisers without checkpoints are refused.
#[test]
fn interrupted_runs_resume() {
    struct Interrupter<'f>(&'f AtomicBool, u64);
    impl crate::Observer for Interrupter<'_> {
        fn observe(&mut self, info: &crate::IterationInfo) {
            if info.iteration == self.1 {
                self.0.store(true, Ordering::SeqCst);
            }
        }
    }
    let p = ripple(3);
    let budget = Budget {
        max_iterations: Some(40),
        ..Default::default()
    }
    .check()
    .unwrap();
    let mut w = woa::Woa::new(woa::WoaConfig::default().check().unwrap());
    let full = Executor::new(&p, budget.clone(), 8).run(&mut w).unwrap();
    let flag = AtomicBool::new(false);
    let mut last = None;
    let mut sink = |c: &crate::Checkpoint| last = Some(c.clone());
    let mut obs = Interrupter(&flag, 13);
    let mut w = woa::Woa::new(woa::WoaConfig::default().check().unwrap());
    let cut = Executor::new(&p, budget.clone(), 8)
        .observe(&mut obs)
        .interrupt_on(&flag)
        .checkpoint_every(1000, &mut sink)
        .run(&mut w)
        .unwrap();
    assert_eq!(cut.termination, Termination::Interrupted);
    assert_eq!(cut.iterations, 13);
    let ck = last.expect("a checkpoint on interruption");
    assert_eq!(ck.iterations, 13);
    let mut w = woa::Woa::new(woa::WoaConfig::default().check().unwrap());
    let resumed = Executor::new(&p, budget.clone(), 8)
        .resume_from(ck.clone())
        .run(&mut w)
        .unwrap();
    assert_eq!(resumed.best_x, full.best_x);
    assert_eq!(resumed.iterations, 40);
    // Wrong seed or optimiser: refused.
    let mut w = woa::Woa::new(woa::WoaConfig::default().check().unwrap());
    assert!(Executor::new(&p, budget.clone(), 9)
        .resume_from(ck)
        .run(&mut w)
        .is_err());
    // An optimiser without checkpoints is refused before anything is evaluated.
    struct NoCheckpoints(woa::Woa);
    impl Optimizer for NoCheckpoints {
        fn name(&self) -> &str {
            "no-checkpoints"
        }
        fn prepare(
            &mut self,
            bounds: &[Bounds],
            horizon: crate::Horizon,
        ) -> Result<(), crate::AlgoError> {
            self.0.prepare(bounds, horizon)
        }
        fn init(&mut self, ctx: &mut crate::Context<'_, '_>) -> Result<(), crate::Stop> {
            self.0.init(ctx)
        }
        fn step(
            &mut self,
            ctx: &mut crate::Context<'_, '_>,
        ) -> Result<crate::StepStatus, crate::Stop> {
            self.0.step(ctx)
        }
    }
    let mut o = NoCheckpoints(woa::Woa::new(woa::WoaConfig::default().check().unwrap()));
    let mut sink = |_: &crate::Checkpoint| {};
    let e = Executor::new(&p, budget, 8)
        .checkpoint_every(5, &mut sink)
        .run(&mut o)
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "checkpoint: no-checkpoints does not support checkpoints"
    );
}

/// Names and aliases are unique (case-insensitively) and every entry builds from an empty
/// table, i.e. from its documented defaults; defaults round-trip through `build`.
#[test]
fn catalogue_is_consistent() {
    let mut seen = std::collections::HashSet::new();
    for e in solver::CATALOGUE {
        assert_eq!(e.name, e.name.to_ascii_lowercase());
        for n in std::iter::once(e.name).chain(e.aliases.iter().copied()) {
            assert!(seen.insert(n.to_ascii_lowercase()), "{n} twice");
            assert_eq!(solver::find(&n.to_ascii_uppercase()).unwrap().name, e.name);
        }
        let o = e.build(&e.defaults()).unwrap();
        assert_eq!(o.name(), e.name);
        assert!(!e.summary.is_empty());
    }
    assert!(solver::find("whale").is_none());
}

/// A parameter table is checked like a config section: unknown keys, wrong types and out
/// of range values name the key relative to the table.
#[test]
fn entry_errors_name_the_key() {
    let woa = solver::find("woa").unwrap();
    let e = woa
        .build(&serde_json::json!({"populaton": 3}))
        .err()
        .unwrap();
    assert!(
        e.to_string()
            .starts_with("populaton: unknown field `populaton`"),
        "{e}"
    );
    let e = woa
        .build(&serde_json::json!({"population": "many"}))
        .err()
        .unwrap();
    assert!(e.to_string().starts_with("population: invalid type"), "{e}");
    let e = woa
        .build(&serde_json::json!({"variant": "spiral"}))
        .err()
        .unwrap();
    assert!(
        e.to_string()
            .starts_with("variant: unknown variant `spiral`"),
        "{e}"
    );
    assert_eq!(
        e.under("optimizer[1]").to_string().split(':').next(),
        Some("optimizer[1].variant")
    );
}

/// What a new optimiser costs: its module (here, this test) and one catalogue entry.
/// A throw-away optimiser (uniform points around the best, shrinking) goes through the
/// same generic entry as the shipped ones: built from a parameter table with errors
/// naming the key, deterministic across thread counts, exact budget, bit-exact resume.
#[test]
fn a_new_optimizer_is_one_entry() {
    use rand::Rng as _;
    use serde::{Deserialize, Serialize};

    #[derive(Debug, Clone, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    struct ShrinkConfig {
        population: usize,
    }
    impl Default for ShrinkConfig {
        fn default() -> Self {
            Self { population: 8 }
        }
    }
    impl OptimizerConfig for ShrinkConfig {
        type Params = usize;
        fn check(&self) -> Result<usize, crate::AlgoError> {
            solver::check_count("population", self.population, 1)
        }
        fn build(population: usize) -> Box<dyn Optimizer> {
            Box::new(Shrink {
                population,
                seeds: Vec::new(),
                state: (Vec::new(), 1.0),
            })
        }
    }
    struct Shrink {
        population: usize,
        seeds: Vec<Vec<f64>>,
        /// Centre and radius (fraction of the box).
        state: (Vec<f64>, f64),
    }
    impl Optimizer for Shrink {
        fn name(&self) -> &str {
            "shrink"
        }
        fn init(&mut self, ctx: &mut crate::Context<'_, '_>) -> Result<(), crate::Stop> {
            self.state = (solver::uniform_point(ctx.eval.bounds(), ctx.rng), 1.0);
            Ok(())
        }
        fn step(
            &mut self,
            ctx: &mut crate::Context<'_, '_>,
        ) -> Result<crate::StepStatus, crate::Stop> {
            let bounds = ctx.eval.bounds().to_vec();
            let (centre, r) = &mut self.state;
            let xs: Vec<Vec<f64>> = (0..self.population)
                .map(|_| {
                    let mut x: Vec<f64> = centre
                        .iter()
                        .zip(&bounds)
                        .map(|(c, b)| c + *r * b.width() * (ctx.rng.random::<f64>() - 0.5))
                        .collect();
                    solver::clamp_point(&mut x, &bounds);
                    x
                })
                .collect();
            let mut costs = vec![f64::INFINITY; xs.len()];
            let outcome = ctx.eval.evaluate_batch_into(&xs, &mut costs);
            *r *= 0.95;
            *centre = ctx.eval.best_x().to_vec();
            outcome.map(|()| crate::StepStatus::Continue)
        }
        state_in_field!(state);
    }

    let entry = solver::OptimizerEntry::new::<ShrinkConfig>("shrink", &[], "test", true);
    let e = entry.build(&serde_json::json!({"popul": 3})).err().unwrap();
    assert!(e.to_string().starts_with("popul: unknown field"), "{e}");
    let budget = Budget {
        max_evaluations: Some(1_001),
        ..Default::default()
    };
    let params = serde_json::json!({"population": 6});
    let r1 = run_on(1, entry.build(&params).unwrap().as_mut(), &budget, 3);
    let r2 = run_on(2, entry.build(&params).unwrap().as_mut(), &budget, 3);
    assert_eq!(
        r1,
        RunResult {
            wall_s: r1.wall_s,
            ..r2.clone()
        }
    );
    assert_eq!(r1.evaluations, 1_001);
    // Resume from the middle equals the uninterrupted run.
    let p = ripple(4);
    let mut saved = Vec::new();
    let mut sink = |c: &crate::Checkpoint| saved.push(serde_json::to_string(c).unwrap());
    let full = Executor::new(&p, budget.check().unwrap(), 3)
        .checkpoint_every(20, &mut sink)
        .run(entry.build(&params).unwrap().as_mut())
        .unwrap();
    let mid: crate::Checkpoint = serde_json::from_str(&saved[saved.len() / 2]).unwrap();
    let resumed = Executor::new(&p, budget.check().unwrap(), 3)
        .resume_from(mid)
        .run(entry.build(&params).unwrap().as_mut())
        .unwrap();
    assert_eq!(resumed.best_x, full.best_x);
    assert_eq!(resumed.trace, full.trace);
}

/// A problem whose objective changes every iteration, as a refreshed Monte Carlo sample
/// does: the ripple plus a "luck of the draw" offset in [0, 1) that depends only on the
/// iteration.
struct Draws {
    base: FnProblem,
    iteration: std::sync::atomic::AtomicU64,
    /// With `false`, the cost is the luck alone: every design is equally good.
    with_base: bool,
}

impl Draws {
    fn luck(&self) -> f64 {
        let i = self.iteration.load(Ordering::SeqCst);
        let h = (i + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11;
        h as f64 / (1u64 << 53) as f64
    }
}

impl crate::Problem for Draws {
    fn name(&self) -> String {
        "draws".into()
    }
    fn bounds(&self) -> &[Bounds] {
        self.base.bounds()
    }
    fn objective(&self) -> crate::Objective<'_> {
        crate::Objective::Single(self)
    }
    fn as_varying(&self) -> Option<&dyn crate::Varying> {
        Some(self)
    }
}

impl crate::SingleObjective for Draws {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        let base = if self.with_base {
            crate::SingleObjective::evaluate(&self.base, x)?
        } else {
            0.0
        };
        Ok(base + self.luck())
    }
}

impl crate::Varying for Draws {
    fn start_iteration(&self, iteration: u64) -> Result<(), EvalError> {
        self.iteration.store(iteration, Ordering::SeqCst);
        Ok(())
    }
}

/// On an objective that changes every iteration, designs are only compared on the same
/// objective: the reported best cost is the best point's cost on the last objective (not
/// the luckiest draw it ever had), so when every design is equally good no optimiser
/// reports better than the last draw. Optimisers that cannot re-score their memory are
/// refused before the run, naming `optimizer`.
#[test]
fn a_varying_objective_is_compared_on_equal_terms() {
    let budget = Budget {
        max_evaluations: Some(1_500),
        max_iterations: Some(40),
        ..Default::default()
    };
    for mut opt in all_optimizers() {
        for with_base in [false, true] {
            let p = Draws {
                base: ripple(3),
                iteration: Default::default(),
                with_base,
            };
            let run = Executor::new(&p, budget.check().unwrap(), 5).run(opt.as_mut());
            if !opt.can_rescore() {
                let e = run.unwrap_err().to_string();
                assert!(e.starts_with("optimizer: "), "{e}");
                continue;
            }
            let r = run.unwrap();
            let again = crate::SingleObjective::evaluate(&p, &r.best_x).unwrap();
            assert_eq!(r.best_cost, again, "{} (base {with_base})", opt.name());
            if !with_base {
                assert_eq!(r.best_cost, p.luck(), "{}", opt.name());
            }
        }
    }
}
