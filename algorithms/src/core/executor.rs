//! The [`Executor`]: owns the run loop, the budget, the generator and the observers.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::core::budget::BudgetLimits;
use crate::core::error::{AlgoError, Stop};
use crate::core::evaluator::{Evaluator, TracePoint};
use crate::core::observer::{IterationInfo, Observer};
use crate::core::optimizer::{Context, Optimizer, StepStatus};
use crate::core::problem::{check_problem, Problem};
use crate::core::rng::rng_from_seed;

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Termination {
    /// `budget.max_evaluations` spent.
    MaxEvaluations,
    /// `budget.max_iterations` done.
    MaxIterations,
    /// Best cost at or below `budget.target_cost`.
    TargetReached,
    /// `budget.max_seconds` elapsed.
    MaxSeconds,
    /// The optimiser converged by its own criterion.
    Converged,
    /// An evaluation failed; see [`RunResult::error`].
    ProblemError,
    /// The optimiser failed; see [`RunResult::error`].
    OptimizerError,
}

impl Termination {
    /// The kebab-case name used in JSON and CSV output.
    pub fn as_str(&self) -> &'static str {
        match self {
            Termination::MaxEvaluations => "max-evaluations",
            Termination::MaxIterations => "max-iterations",
            Termination::TargetReached => "target-reached",
            Termination::MaxSeconds => "max-seconds",
            Termination::Converged => "converged",
            Termination::ProblemError => "problem-error",
            Termination::OptimizerError => "optimizer-error",
        }
    }
}

/// Everything a run produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Best point evaluated (empty if nothing was evaluated).
    pub best_x: Vec<f64>,
    /// Its cost (`+inf` if nothing was evaluated).
    pub best_cost: f64,
    /// Evaluations spent, as counted by the [`Evaluator`].
    pub evaluations: u64,
    /// Completed iterations.
    pub iterations: u64,
    /// Wall time of the run (s).
    pub wall_s: f64,
    /// Why the run ended.
    pub termination: Termination,
    /// The error message when `termination` is `problem-error` or `optimizer-error`.
    pub error: Option<String>,
    /// Best cost vs evaluations, one point per improvement.
    pub trace: Vec<TracePoint>,
}

/// Runs an optimiser on a problem under a budget with a seed.
pub struct Executor<'a> {
    problem: &'a dyn Problem,
    budget: BudgetLimits,
    seed: u64,
    parallel: bool,
    observers: Vec<&'a mut dyn Observer>,
}

impl<'a> Executor<'a> {
    /// A new executor; populations are evaluated in parallel by default.
    pub fn new(problem: &'a dyn Problem, budget: BudgetLimits, seed: u64) -> Self {
        Self {
            problem,
            budget,
            seed,
            parallel: true,
            observers: Vec::new(),
        }
    }

    /// Evaluate populations in parallel (default) or one point at a time. The result is
    /// the same either way.
    pub fn parallel(mut self, parallel: bool) -> Self {
        self.parallel = parallel;
        self
    }

    /// Adds an observer.
    pub fn observe(mut self, observer: &'a mut dyn Observer) -> Self {
        self.observers.push(observer);
        self
    }

    /// Runs `optimizer` to termination. Errors only for an invalid set-up; a failing
    /// evaluation ends the run with [`Termination::ProblemError`] and the best point so far.
    pub fn run(mut self, optimizer: &mut dyn Optimizer) -> Result<RunResult, AlgoError> {
        check_problem(self.problem)?;
        let horizon = self.budget.horizon();
        optimizer.prepare(self.problem.bounds(), horizon)?;

        let start = Instant::now();
        let mut rng = rng_from_seed(self.seed);
        let mut eval = Evaluator::new(self.problem, self.budget.max_evaluations, self.parallel);
        let mut iterations = 0u64;
        let mut error = None;
        let mut ctx = Context {
            eval: &mut eval,
            rng: &mut rng,
            horizon,
        };

        let mut outcome = optimizer.init(&mut ctx).map(|()| StepStatus::Continue);
        let termination = loop {
            match outcome {
                Err(Stop::Budget) => break Termination::MaxEvaluations,
                Err(Stop::Problem {
                    evaluation,
                    error: e,
                }) => {
                    error = Some(format!("evaluation {evaluation} failed: {e}"));
                    break Termination::ProblemError;
                }
                Err(Stop::Optimizer(message)) => {
                    error = Some(message);
                    break Termination::OptimizerError;
                }
                Ok(StepStatus::Converged) => break Termination::Converged,
                Ok(StepStatus::Continue) => {}
            }
            if let Some(t) = self.limit_reached(ctx.eval, iterations, &start) {
                break t;
            }
            outcome = optimizer.step(&mut ctx);
            if outcome.is_ok() {
                iterations += 1;
                let info = self.info(ctx.eval, iterations, &start);
                for o in &mut self.observers {
                    o.observe(&info);
                }
            }
        };
        // A target hit by the last evaluations takes precedence over the budget that
        // happened to run out at the same time.
        let termination = match (termination, self.budget.target_cost) {
            (Termination::MaxEvaluations | Termination::Converged, Some(t))
                if eval.best_cost() <= t =>
            {
                Termination::TargetReached
            }
            (t, _) => t,
        };
        let info = self.info(&eval, iterations, &start);
        for o in &mut self.observers {
            o.finish(&info);
        }
        Ok(RunResult {
            best_x: eval.best_x().to_vec(),
            best_cost: eval.best_cost(),
            evaluations: eval.evaluations(),
            iterations,
            wall_s: start.elapsed().as_secs_f64(),
            termination,
            error,
            trace: eval.trace().to_vec(),
        })
    }

    fn limit_reached(
        &self,
        eval: &Evaluator,
        iterations: u64,
        start: &Instant,
    ) -> Option<Termination> {
        let b = &self.budget;
        if b.target_cost.is_some_and(|t| eval.best_cost() <= t) {
            return Some(Termination::TargetReached);
        }
        if b.max_evaluations.is_some_and(|m| eval.evaluations() >= m) {
            return Some(Termination::MaxEvaluations);
        }
        if b.max_iterations.is_some_and(|m| iterations >= m) {
            return Some(Termination::MaxIterations);
        }
        if b.max_seconds
            .is_some_and(|s| start.elapsed().as_secs_f64() >= s)
        {
            return Some(Termination::MaxSeconds);
        }
        None
    }

    fn info(&self, eval: &Evaluator, iterations: u64, start: &Instant) -> IterationInfo {
        IterationInfo {
            iteration: iterations,
            evaluations: eval.evaluations(),
            best_cost: eval.best_cost(),
            elapsed_s: start.elapsed().as_secs_f64(),
            max_iterations: self.budget.horizon().max_iterations,
            max_evaluations: self.budget.max_evaluations,
        }
    }
}
