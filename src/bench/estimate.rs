//! `bench --dry-run`: how many evaluations a bench will make and about how long it will
//! take, from a short calibration of each problem.
//!
//! Evaluations per run: the budget's `max_evaluations` (or `max_evaluations_per_dim` ×
//! dim); with only `max_iterations`, the optimiser's population × iterations (the
//! population from its table or its default; one point per iteration for those without
//! one). A run may stop earlier (a target, convergence), so this is an upper bound.
//! Time: each problem evaluates the centre of its bounds until 0.2 s or 200 evaluations
//! have passed; the mean cost times the evaluations, over the threads.

use std::time::{Duration, Instant};

use tmdopt_algorithms::Problem;

use super::config::BenchPlan;

/// Evaluations of one run of optimiser `o` on `problem` under the plan's budget; `None`
/// when the budget bounds only time.
fn evaluations_per_run(
    plan: &BenchPlan,
    o: &super::config::Entry,
    problem: &dyn Problem,
) -> Option<u64> {
    let b = plan.budget.for_dim(problem.dim());
    if let Some(e) = b.max_evaluations {
        return Some(e);
    }
    let iterations = b.max_iterations?;
    // The optimiser says what an iteration costs (one evaluation when it cannot).
    let population = crate::registry::build_optimizer(&o.name, &o.params, "optimizer")
        .ok()
        .and_then(|opt| opt.evaluations_per_iteration(Some(problem.dim())))
        .map_or(1, |c| c.evaluations)
        .max(1);
    Some(population.saturating_mul(iterations))
}

/// Mean wall time of one evaluation of `problem` (s), from evaluating the centre of its
/// bounds for up to 0.2 s or 200 evaluations; and how many were timed.
fn seconds_per_evaluation(problem: &dyn Problem) -> (f64, usize) {
    let x: Vec<f64> = problem
        .bounds()
        .iter()
        .map(|b| 0.5 * (b.lower + b.upper))
        .collect();
    let start = Instant::now();
    let mut n = 0;
    while n < 200 && (n == 0 || start.elapsed() < Duration::from_millis(200)) {
        let _ = if problem.objectives() > 1 {
            problem.evaluate_multi(&x).map(|_| 0.0)
        } else {
            problem.evaluate(&x)
        };
        n += 1;
    }
    (start.elapsed().as_secs_f64() / n as f64, n)
}

/// The dry run's second line: evaluations and estimated time over `threads`, for the
/// cells `owned` (all, or a shard's).
pub(crate) fn line(plan: &BenchPlan, owned: impl Fn(usize) -> bool, threads: usize) -> String {
    let runs = plan.raw.runs;
    let mut evaluations: u64 = 0;
    let mut seconds = 0.0;
    let mut unbounded = false;
    let mut k = 0;
    for (_, problem) in &plan.problems {
        let (per_eval, _) = seconds_per_evaluation(problem.as_ref());
        for o in &plan.optimizers {
            for _ in 0..runs {
                if owned(k) {
                    match evaluations_per_run(plan, o, problem.as_ref()) {
                        Some(e) => {
                            evaluations = evaluations.saturating_add(e);
                            seconds += e as f64 * per_eval;
                        }
                        None => unbounded = true,
                    }
                }
                k += 1;
            }
        }
    }
    let wall = seconds / threads.max(1) as f64;
    let mut s = format!(
        "at most {evaluations} evaluations, about {} on {threads} thread{} (from timing each problem's evaluations here)",
        crate::progress::duration_text(wall),
        if threads == 1 { "" } else { "s" }
    );
    if unbounded {
        s.push_str("; some runs are bounded by time only (max_seconds) and are not counted");
    }
    s
}
