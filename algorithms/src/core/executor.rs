//! The [`Executor`]: owns the run loop, the budget, the generator and the observers.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use crate::core::budget::BudgetLimits;
use crate::core::error::{AlgoError, Stop};
use crate::core::evaluator::Evaluator;
use crate::core::observer::{EvaluationLog, IterationInfo, Observer};
use crate::core::optimizer::{Context, Optimizer, StepStatus};
pub use crate::core::outcome::{Checkpoint, RunResult, Termination};
use crate::core::problem::{check_problem, Problem};
use crate::core::rng::rng_from_seed;

/// Where checkpoints go: called every `every` iterations and on interruption.
pub type CheckpointSink<'a> = &'a mut dyn FnMut(&Checkpoint);

/// Runs an optimiser on a problem under a budget with a seed.
pub struct Executor<'a> {
    problem: &'a dyn Problem,
    budget: BudgetLimits,
    seed: u64,
    parallel: bool,
    observers: Vec<&'a mut dyn Observer>,
    checkpoints: Option<(u64, CheckpointSink<'a>)>,
    resume: Option<Checkpoint>,
    interrupt: Option<&'a AtomicBool>,
    reference: Option<Vec<f64>>,
    log: Option<&'a mut dyn EvaluationLog>,
}

impl<'a> Executor<'a> {
    /// A new executor; populations are evaluated in parallel by default.
    /// A `max_evaluations_per_dim` in the budget is resolved for `problem`'s dimension.
    pub fn new(problem: &'a dyn Problem, budget: BudgetLimits, seed: u64) -> Self {
        let budget = budget.for_dim(problem.dim());
        Self {
            problem,
            budget,
            seed,
            parallel: true,
            observers: Vec::new(),
            checkpoints: None,
            resume: None,
            interrupt: None,
            reference: None,
            log: None,
        }
    }

    /// The hypervolume reference point of a multi-objective run (one value per
    /// objective); without one the problem's [`crate::MultiObjective::reference_point`] is used, if it
    /// has one. Checked when the run starts.
    pub fn reference_point(mut self, reference: Option<Vec<f64>>) -> Self {
        self.reference = reference;
        self
    }

    /// Hands a [`Checkpoint`] to `sink` every `every` iterations (and when interrupted).
    pub fn checkpoint_every(mut self, every: u64, sink: CheckpointSink<'a>) -> Self {
        self.checkpoints = Some((every.max(1), sink));
        self
    }

    /// Continues from a checkpoint instead of starting afresh (same problem, optimiser,
    /// budget and seed): the final result is the one of the uninterrupted run.
    pub fn resume_from(mut self, checkpoint: Checkpoint) -> Self {
        self.resume = Some(checkpoint);
        self
    }

    /// Stops cleanly (checkpoint, then [`Termination::Interrupted`]) once `flag` is set.
    pub fn interrupt_on(mut self, flag: &'a AtomicBool) -> Self {
        self.interrupt = Some(flag);
        self
    }

    /// Evaluate populations in parallel (default) or one point at a time. The result is
    /// the same either way.
    pub fn parallel(mut self, parallel: bool) -> Self {
        self.parallel = parallel;
        self
    }

    /// Tells `log` of every evaluation of a single-objective run ([`EvaluationLog`]).
    /// A resumed run logs only the evaluations after the checkpoint.
    pub fn log_evaluations(mut self, log: &'a mut dyn EvaluationLog) -> Self {
        self.log = Some(log);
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

        let varies = self.problem.objective_varies();
        if varies && !optimizer.can_rescore() {
            return Err(AlgoError::param(
                "optimizer",
                format!(
                    "{} keeps costs it cannot re-evaluate, so it cannot run on {}, whose \
                     objective changes every iteration",
                    optimizer.name(),
                    self.problem.name()
                ),
            ));
        }
        self.check_variable_types(&*optimizer)?;
        self.check_constraints(&*optimizer)?;
        let reference = self.check_objectives(&*optimizer)?;
        if self.checkpoints.is_some() {
            // Refuses now, not at the first checkpoint, an optimiser without checkpoints.
            optimizer.save_state()?;
        }
        let mut start = Instant::now();
        let mut rng = rng_from_seed(self.seed);
        let mut eval = Evaluator::new(self.problem, self.budget.max_evaluations, self.parallel)
            .with_reference(reference.clone())
            .with_log(self.log.take());
        let mut iterations = 0u64;
        let mut error = None;
        let resumed = self.resume.take();
        if let Some(ck) = &resumed {
            if ck.optimizer != optimizer.name() || ck.seed != self.seed {
                return Err(AlgoError::param(
                    "checkpoint",
                    format!(
                        "was written by {} with seed {}, not {} with seed {}",
                        ck.optimizer,
                        ck.seed,
                        optimizer.name(),
                        self.seed
                    ),
                ));
            }
            optimizer.load_state(&ck.state)?;
            rng = ck.rng.clone();
            eval.restore(
                ck.evaluations,
                ck.best_x.clone(),
                ck.best_cost.unwrap_or(f64::INFINITY),
                ck.trace.clone(),
                ck.last_cost.unwrap_or(f64::INFINITY),
            );
            eval.restore_front(ck.front.clone(), ck.front_trace.clone());
            eval.restore_constraints(ck.best_constraints.clone());
            iterations = ck.iterations;
            start = start
                .checked_sub(std::time::Duration::from_secs_f64(ck.elapsed_s))
                .unwrap_or(start);
        }
        let mut ctx = Context {
            eval: &mut eval,
            rng: &mut rng,
            horizon,
        };

        let mut outcome = match resumed {
            Some(_) => Ok(StepStatus::Continue),
            None => optimizer.init(&mut ctx).map(|()| StepStatus::Continue),
        };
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
            if self.interrupt.is_some_and(|f| f.load(Ordering::SeqCst)) {
                self.save(&*optimizer, &ctx, iterations, &start);
                break Termination::Interrupted;
            }
            outcome = match self.problem.start_iteration(iterations) {
                // A changed objective: the best point and the optimiser's memory are
                // re-evaluated first, so that this iteration compares like with like.
                Ok(()) if varies && iterations > 0 => ctx
                    .eval
                    .rescore_best()
                    .and_then(|()| optimizer.rescore(&mut ctx))
                    .and_then(|()| optimizer.step(&mut ctx)),
                Ok(()) => optimizer.step(&mut ctx),
                Err(error) => Err(Stop::Problem {
                    evaluation: ctx.eval.evaluations(),
                    error,
                }),
            };
            if outcome.is_ok() {
                iterations += 1;
                let info = self.info(ctx.eval, iterations, &start);
                for o in &mut self.observers {
                    o.observe(&info);
                }
                if self
                    .checkpoints
                    .as_ref()
                    .is_some_and(|(every, _)| iterations % every == 0)
                {
                    self.save(&*optimizer, &ctx, iterations, &start);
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
        let front = eval.archive().points().to_vec();
        let hypervolume = match &reference {
            Some(r) if eval.archive().feasible() => {
                let f: Vec<Vec<f64>> = front.iter().map(|p| p.objectives.clone()).collect();
                Some(crate::indicators::hypervolume(&f, r)?)
            }
            _ => None,
        };
        Ok(RunResult {
            front,
            hypervolume,
            reference_point: reference,
            front_trace: eval.front_trace().to_vec(),
            best_x: eval.best_x().to_vec(),
            best_cost: eval.best_cost(),
            evaluations: eval.evaluations(),
            iterations,
            wall_s: start.elapsed().as_secs_f64(),
            termination,
            error,
            trace: eval.trace().to_vec(),
            last_cost: eval.last_cost(),
            best_constraints: eval.best_constraints().to_vec(),
            feasible: (eval.constraints() > 0).then(|| eval.best_feasible()),
            max_violation: (eval.constraints() > 0).then(|| {
                eval.best_constraints().iter().fold(0.0, |m: f64, &g| {
                    if g.is_nan() {
                        f64::INFINITY
                    } else {
                        m.max(g)
                    }
                })
            }),
        })
    }

    fn save(
        &mut self,
        optimizer: &dyn Optimizer,
        ctx: &Context<'_, '_>,
        iterations: u64,
        start: &Instant,
    ) {
        let Some((_, sink)) = self.checkpoints.as_mut() else {
            return;
        };
        // Encoding a state that was encodable at the start cannot fail; should it, the
        // run goes on without this checkpoint rather than stopping.
        let Ok(state) = optimizer.save_state() else {
            return;
        };
        let best = ctx.eval.best_cost();
        sink(&Checkpoint {
            optimizer: optimizer.name().to_string(),
            seed: self.seed,
            iterations,
            evaluations: ctx.eval.evaluations(),
            best_x: ctx.eval.best_x().to_vec(),
            best_cost: best.is_finite().then_some(best),
            trace: ctx.eval.trace().to_vec(),
            last_cost: Some(ctx.eval.last_cost()).filter(|c| c.is_finite()),
            rng: ctx.rng.clone(),
            state,
            elapsed_s: start.elapsed().as_secs_f64(),
            front: ctx.eval.archive().clone(),
            front_trace: ctx.eval.front_trace().to_vec(),
            best_constraints: ctx.eval.best_constraints().to_vec(),
        });
    }

    /// Refuses an optimiser that cannot search the problem's integer or categorical
    /// variables, naming the first of them.
    fn check_variable_types(&self, optimizer: &dyn Optimizer) -> Result<(), AlgoError> {
        let types = self.problem.variable_types();
        let bounds = self.problem.bounds();
        // A discrete variable of one value is not searched.
        let searched = |i: usize| bounds.get(i).is_some_and(|b| b.width() > 0.0);
        let Some(i) = (0..types.len()).find(|&i| types[i].is_discrete() && searched(i)) else {
            return Ok(());
        };
        if optimizer.integer_variables() {
            return Ok(());
        }
        let name = self
            .problem
            .variable_names()
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("x[{i}]"));
        Err(AlgoError::param(
            "optimizer",
            format!(
                "{} searches continuous variables only, but {}'s {name} is {}: use \
                 cma-es (with margin), de, lshade, ga, woa, nsga2 or random",
                optimizer.name(),
                self.problem.name(),
                types[i].label()
            ),
        ))
    }

    /// Refuses an optimiser that cannot handle a constrained cost.
    fn check_constraints(&self, optimizer: &dyn Optimizer) -> Result<(), AlgoError> {
        if self.problem.objectives() > 1
            || self.problem.constraints() == 0
            || optimizer.constraints()
            || optimizer.multi_objective()
        {
            return Ok(());
        }
        Err(AlgoError::param(
            "optimizer",
            format!(
                "{} does not handle constraints, but {} has {}: use cma-es (augmented \
                 Lagrangian), de or lshade (feasibility rules or epsilon), ga, woa, nsga2 \
                 or random",
                optimizer.name(),
                self.problem.name(),
                self.problem.constraints()
            ),
        ))
    }

    /// Checks that optimiser, budget and reference point fit the problem's number of
    /// objectives; returns the reference point of a multi-objective run.
    fn check_objectives(&self, optimizer: &dyn Optimizer) -> Result<Option<Vec<f64>>, AlgoError> {
        let m = self.problem.objectives();
        if m == 1 {
            return Ok(None);
        }
        if !optimizer.multi_objective() {
            return Err(AlgoError::param(
                "optimizer",
                format!(
                    "{} minimises one cost, but {} has {m} objectives: use a \
                     multi-objective optimiser (nsga2)",
                    optimizer.name(),
                    self.problem.name()
                ),
            ));
        }
        if self.budget.target_cost.is_some() {
            return Err(AlgoError::param(
                "budget.target_cost",
                format!("a run of {m} objectives has no single cost to reach"),
            ));
        }
        let Some(r) = self
            .reference
            .clone()
            .or_else(|| self.problem.reference_point())
        else {
            return Ok(None);
        };
        crate::indicators::check_reference(&r, m, self.problem.known_front(1000).as_deref())?;
        Ok(Some(r))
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
            front: eval
                .front_trace()
                .last()
                .map(|t| (t.front_size, t.hypervolume)),
        }
    }
}
