//! Ask–tell: the caller evaluates the points, any optimiser of the catalogue proposes
//! them ([`AskTell`]).
//!
//! Every optimiser here is written as [`crate::Optimizer::step`] calling the counting
//! [`crate::Evaluator`], and the [`Executor`] owns the loop. Rather than rewrite eleven
//! optimisers as state machines, the inversion runs the unchanged executor on a worker
//! thread against a problem whose evaluations are messages: a batch the optimiser wants
//! evaluated becomes [`AskTell::ask`], and the worker waits, blocked, until
//! [`AskTell::tell`] brings the costs. Only one side runs at a time, so the run is the
//! executor's own, step for step: an ask–tell loop that answers every ask with the
//! problem's costs ends with exactly the [`RunResult`] of [`Executor::run`] on that
//! problem with the same optimiser, budget and seed (`tests/ask_tell.rs`).
//!
//! The state ([`AskTell::state`]) is the executor's last [`Checkpoint`] (taken every
//! [`CHECKPOINT_EVERY`] iterations) plus the points told since, in order. [`AskTell::from_state`]
//! resumes from the checkpoint and answers the optimiser's first asks from that record,
//! checking bit for bit that it asks the recorded points again; the caller then sees the
//! same pending ask as before. The encoding is MessagePack (every `f64` its 8 bytes).
//!
//! A dropped [`AskTell`] ends its worker: the pending evaluation fails, the executor
//! returns, the thread is joined.

use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use serde::{Deserialize, Serialize};

use crate::core::budget::{Budget, BudgetLimits};
use crate::core::error::{AlgoError, EvalError};
use crate::core::executor::{Checkpoint, Executor, RunResult, Termination};
use crate::core::multi::MultiValue;
use crate::core::problem::{Bounds, MultiObjective, Objective, Problem, SingleObjective};
use crate::core::variables::VariableType;

/// The values of the points of one ask, as [`AskTell::tell`] takes them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Told {
    /// One cost per point (a single-objective run).
    Costs(Vec<f64>),
    /// Objectives and constraints per point (a multi-objective run).
    Values(Vec<MultiValue>),
}

impl Told {
    fn len(&self) -> usize {
        match self {
            Told::Costs(c) => c.len(),
            Told::Values(v) => v.len(),
        }
    }
}

/// The space the caller's function lives on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Space {
    /// Bounds of every variable.
    pub bounds: Vec<Bounds>,
    /// Number of objectives (1: a cost).
    pub objectives: usize,
    /// Number of inequality constraints `g(x) <= 0` (of the objectives, or of the one
    /// cost: then every point is told with [`Told::Values`]).
    pub constraints: usize,
    /// The type of every variable (empty: all continuous): the points asked are rounded
    /// to valid values of the discrete ones, as a run's evaluations are.
    #[serde(default)]
    pub types: Vec<VariableType>,
}

/// Everything needed to rebuild an [`AskTell`] where it stood.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct State {
    tmdopt_version: String,
    optimizer: String,
    /// The optimiser's parameters, as JSON text (the catalogue builds from JSON).
    params: String,
    space: Space,
    budget: Budget,
    seed: u64,
    reference: Option<Vec<f64>>,
    /// Points for the first population ([`crate::Optimizer::set_initial_points`]).
    #[serde(default)]
    initial: Vec<Vec<f64>>,
    checkpoint: Option<Checkpoint>,
    told: Vec<(Vec<Vec<f64>>, Told)>,
}

/// Iterations between the worker's checkpoints: encoding an optimiser's state every
/// iteration cost CMA-ES at d = 40 about 50 µs a generation (a sixth of it); a restore
/// replays at most this many iterations from the record instead.
pub const CHECKPOINT_EVERY: u64 = 10;

enum ToCaller {
    Ask {
        xs: Vec<Vec<f64>>,
        checkpoint: Option<Box<Checkpoint>>,
    },
    Done(Result<Box<RunResult>, AlgoError>),
}

/// An optimiser driven from outside: [`AskTell::ask`] gives the points to evaluate,
/// [`AskTell::tell`] takes their values.
///
/// ```
/// use tmdopt_algorithms::{AskTell, Bounds, Budget, Space, Told};
/// let space = Space { bounds: vec![Bounds::new(-5.0, 5.0).unwrap(); 3], objectives: 1, constraints: 0, types: vec![] };
/// let budget = Budget { max_evaluations: Some(600), ..Default::default() };
/// let mut opt = AskTell::new("cma-es", &serde_json::json!({}), space, budget, 1, None).unwrap();
/// while let Some(xs) = opt.ask().map(<[_]>::to_vec) {
///     let costs = xs.iter().map(|x| x.iter().map(|v| v * v).sum()).collect();
///     opt.tell(&xs, Told::Costs(costs)).unwrap();
/// }
/// let r = opt.result().unwrap();
/// assert_eq!(r.evaluations, 600);
/// assert!(r.best_cost < 1e-10);
/// ```
pub struct AskTell {
    state: State,
    to_worker: Option<Sender<Told>>,
    from_worker: Receiver<ToCaller>,
    worker: Option<JoinHandle<()>>,
    asked: Option<Vec<Vec<f64>>>,
    finished: Option<RunResult>,
    best: Option<(Vec<f64>, f64)>,
}

impl AskTell {
    /// Starts `optimizer` (a catalogue name or alias) with its `params` (the keys of its
    /// TOML table, as JSON) on `space`, under `budget` (no limit at all is allowed: the
    /// caller ends the loop) with `seed`; `reference` is a multi-objective run's
    /// hypervolume reference point. Errors for an unknown optimiser, invalid parameters
    /// or a set-up the optimiser refuses (a schedule that needs an iteration limit), as
    /// [`Executor::run`] would.
    pub fn new(
        optimizer: &str,
        params: &serde_json::Value,
        space: Space,
        budget: Budget,
        seed: u64,
        reference: Option<Vec<f64>>,
    ) -> Result<Self, AlgoError> {
        Self::with_initial_points(
            optimizer,
            params,
            space,
            budget,
            seed,
            reference,
            Vec::new(),
        )
    }

    /// As [`AskTell::new`], with points the first population should contain (a
    /// problem's [`crate::Problem::initial_points`], as `tmdopt run` gives them).
    pub fn with_initial_points(
        optimizer: &str,
        params: &serde_json::Value,
        space: Space,
        budget: Budget,
        seed: u64,
        reference: Option<Vec<f64>>,
        initial: Vec<Vec<f64>>,
    ) -> Result<Self, AlgoError> {
        let entry = crate::solver::find(optimizer).ok_or_else(|| {
            AlgoError::param(
                "name",
                format!(
                    "unknown optimiser \"{optimizer}\"; known: {}",
                    crate::solver::known_names()
                ),
            )
        })?;
        Self::start(State {
            tmdopt_version: env!("CARGO_PKG_VERSION").to_string(),
            optimizer: entry.name.to_string(),
            params: params.to_string(),
            space,
            budget,
            seed,
            reference,
            initial,
            checkpoint: None,
            told: Vec::new(),
        })
    }

    /// The state between two calls, as bytes: [`AskTell::from_state`] continues from it
    /// exactly (same asks, same result).
    pub fn state(&self) -> Result<Vec<u8>, AlgoError> {
        rmp_serde::to_vec_named(&self.state)
            .map_err(|e| AlgoError::param("state", format!("cannot encode the state: {e}")))
    }

    /// Rebuilds an [`AskTell`] from [`AskTell::state`]'s bytes.
    pub fn from_state(bytes: &[u8]) -> Result<Self, AlgoError> {
        let state: State = rmp_serde::from_slice(bytes)
            .map_err(|e| AlgoError::param("state", format!("not a tmdopt ask-tell state: {e}")))?;
        Self::start(state)
    }

    fn start(state: State) -> Result<Self, AlgoError> {
        let entry = crate::solver::find(&state.optimizer).ok_or_else(|| {
            AlgoError::param("name", format!("unknown optimiser \"{}\"", state.optimizer))
        })?;
        let params: serde_json::Value = serde_json::from_str(&state.params)
            .map_err(|e| AlgoError::param("", format!("not a parameter table: {e}")))?;
        let mut optimizer = entry.build(&params)?;
        if !state.initial.is_empty() {
            optimizer.set_initial_points(state.initial.clone());
        }
        let limits = limits(&state.budget)?;
        let problem = Channel::new(state.space.clone())?;
        let (to_caller, from_worker) = channel();
        let (to_worker, from_caller) = channel();
        let worker_problem = Channel {
            to_caller: Some(to_caller.clone()),
            from_caller: Mutex::new(Some(from_caller)),
            ..problem
        };
        let (seed, reference) = (state.seed, state.reference.clone());
        let resume = state.checkpoint.clone();
        let worker = std::thread::Builder::new()
            .name("tmdopt-ask-tell".into())
            .spawn(move || {
                let pending = Arc::clone(&worker_problem.checkpoint);
                let mut sink = |c: &Checkpoint| {
                    if let Ok(mut p) = pending.lock() {
                        *p = Some(c.clone());
                    }
                };
                let mut exec = Executor::new(&worker_problem, limits, seed)
                    .reference_point(reference)
                    .checkpoint_every(CHECKPOINT_EVERY, &mut sink);
                if let Some(c) = resume {
                    exec = exec.resume_from(c);
                }
                let result = exec.run(optimizer.as_mut());
                let _ = to_caller.send(ToCaller::Done(result.map(Box::new)));
            })
            .map_err(|e| AlgoError::param("", format!("cannot start the worker: {e}")))?;
        let mut at = Self {
            state,
            to_worker: Some(to_worker),
            from_worker,
            worker: Some(worker),
            asked: None,
            finished: None,
            best: None,
        };
        if let Some(c) = &at.state.checkpoint {
            if let Some(b) = c.best_cost {
                at.best = Some((c.best_x.clone(), b));
            }
        }
        at.receive()?;
        // Replays what was told since the checkpoint: the optimiser must ask the same
        // points again.
        let told = std::mem::take(&mut at.state.told);
        for (i, (xs, values)) in told.iter().enumerate() {
            if !same_bits(at.asked.as_deref().unwrap_or_default(), xs) {
                return Err(AlgoError::param(
                    "state",
                    format!(
                        "the optimiser does not ask the recorded points again (ask {} of {}): \
                         a state of another build?",
                        i + 1,
                        told.len()
                    ),
                ));
            }
            at.note_best(xs, values);
            at.send(values)?;
        }
        at.state.told = told;
        Ok(at)
    }

    /// The points to evaluate next, `None` once the run has ended
    /// ([`AskTell::result`]). Asking again without telling gives the same points.
    pub fn ask(&self) -> Option<&[Vec<f64>]> {
        self.asked.as_deref()
    }

    /// The values of the points of the last [`AskTell::ask`], in order (`xs` are those
    /// points, checked bit for bit: the optimisers continue from the points they asked).
    /// NaN costs count as `+inf`. Returns when the optimiser has asked again or ended.
    pub fn tell(&mut self, xs: &[Vec<f64>], values: Told) -> Result<(), AlgoError> {
        let Some(asked) = &self.asked else {
            return Err(AlgoError::param(
                "tell",
                "nothing was asked: the run has ended",
            ));
        };
        if xs.len() != asked.len() {
            return Err(AlgoError::param(
                "tell",
                format!("{} points told, {} asked", xs.len(), asked.len()),
            ));
        }
        if let Some(i) = (0..xs.len()).find(|&i| !same_bits(&xs[i..=i], &asked[i..=i])) {
            return Err(AlgoError::param(
                "tell",
                format!(
                    "point {i} is not the point asked; tell the values of the points ask() \
                     gave, unchanged"
                ),
            ));
        }
        if values.len() != xs.len() {
            return Err(AlgoError::param(
                "tell",
                format!("{} values for {} points", values.len(), xs.len()),
            ));
        }
        let m = self.state.space.objectives;
        match &values {
            Told::Costs(_) if m > 1 => {
                return Err(AlgoError::param(
                    "tell",
                    format!("one cost per point, but the run has {m} objectives"),
                ))
            }
            Told::Costs(_) if self.state.space.constraints > 0 => {
                return Err(AlgoError::param(
                    "tell",
                    format!(
                        "one cost per point, but the run has {} constraints: tell the cost \
                         and the constraint values of every point",
                        self.state.space.constraints
                    ),
                ))
            }
            Told::Values(v) => {
                let c = self.state.space.constraints;
                if let Some((i, bad)) = v
                    .iter()
                    .enumerate()
                    .find(|(_, v)| v.objectives.len() != m || v.constraints.len() != c)
                {
                    return Err(AlgoError::param(
                        "tell",
                        format!(
                            "point {i}: {} objectives and {} constraints, expected {m} and {c}",
                            bad.objectives.len(),
                            bad.constraints.len()
                        ),
                    ));
                }
            }
            Told::Costs(_) => {}
        }
        self.note_best(xs, &values);
        // Recorded before sending: the reply may carry a checkpoint that supersedes it.
        self.state.told.push((xs.to_vec(), values.clone()));
        self.send(&values)
    }

    /// The best point told so far and its cost (`None` before the first tell, and for
    /// several objectives: see the result's front).
    pub fn best(&self) -> Option<(&[f64], f64)> {
        self.best.as_ref().map(|(x, c)| (x.as_slice(), *c))
    }

    /// Why the run ended, `None` while it goes on.
    pub fn stop(&self) -> Option<Termination> {
        self.finished.as_ref().map(|r| r.termination)
    }

    /// The run's result once it has ended: the executor's own.
    pub fn result(&self) -> Option<&RunResult> {
        self.finished.as_ref()
    }

    /// The optimiser's catalogue name.
    pub fn optimizer(&self) -> &str {
        &self.state.optimizer
    }

    /// The space the run is on.
    pub fn space(&self) -> &Space {
        &self.state.space
    }

    /// The run's seed.
    pub fn seed(&self) -> u64 {
        self.state.seed
    }

    fn note_best(&mut self, xs: &[Vec<f64>], values: &Told) {
        let costs: Vec<f64> = match values {
            Told::Costs(c) => c.clone(),
            // A constrained cost: only feasible points compete.
            Told::Values(v) if self.state.space.objectives == 1 => v
                .iter()
                .map(|v| match (v.violation() == 0.0, v.objectives.first()) {
                    (true, Some(&c)) => c,
                    _ => f64::INFINITY,
                })
                .collect(),
            Told::Values(_) => return,
        };
        for (x, &c) in xs.iter().zip(&costs) {
            let c = if c.is_nan() { f64::INFINITY } else { c };
            if self.best.as_ref().map_or(true, |(_, b)| c < *b) {
                self.best = Some((x.clone(), c));
            }
        }
    }

    fn send(&mut self, values: &Told) -> Result<(), AlgoError> {
        let sent = self
            .to_worker
            .as_ref()
            .is_some_and(|t| t.send(values.clone()).is_ok());
        if !sent {
            return Err(worker_gone());
        }
        self.receive()
    }

    fn receive(&mut self) -> Result<(), AlgoError> {
        match self.from_worker.recv() {
            Ok(ToCaller::Ask { xs, checkpoint }) => {
                if let Some(c) = checkpoint {
                    self.state.checkpoint = Some(*c);
                    self.state.told.clear();
                }
                self.asked = Some(xs);
                Ok(())
            }
            Ok(ToCaller::Done(result)) => {
                self.asked = None;
                let r = *result?;
                if !r.best_x.is_empty() && self.state.space.objectives == 1 {
                    // The executor's best is the reference (the same point: both keep
                    // the first of equal costs).
                    self.best = Some((r.best_x.clone(), r.best_cost));
                }
                self.finished = Some(r);
                Ok(())
            }
            Err(_) => Err(worker_gone()),
        }
    }
}

impl Drop for AskTell {
    fn drop(&mut self) {
        // The worker's pending evaluation fails, the executor returns, the thread ends.
        self.to_worker = None;
        while let Ok(ToCaller::Ask { .. }) = self.from_worker.recv() {}
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

fn worker_gone() -> AlgoError {
    AlgoError::param("", "the optimiser's worker thread ended unexpectedly")
}

fn same_bits(a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| {
            x.len() == y.len() && x.iter().zip(y).all(|(u, v)| u.to_bits() == v.to_bits())
        })
}

/// The budget's limits; none at all is allowed here (the caller ends the loop).
fn limits(budget: &Budget) -> Result<BudgetLimits, AlgoError> {
    if *budget == Budget::default() {
        return Ok(BudgetLimits {
            max_evaluations: None,
            max_evaluations_per_dim: None,
            max_iterations: None,
            target_cost: None,
            max_seconds: None,
        });
    }
    budget.check().map_err(|e| e.under("budget"))
}

/// The problem the worker's executor runs: every evaluation is a message to the caller.
struct Channel {
    space: Space,
    to_caller: Option<Sender<ToCaller>>,
    from_caller: Mutex<Option<Receiver<Told>>>,
    checkpoint: Arc<Mutex<Option<Checkpoint>>>,
}

impl Channel {
    fn new(space: Space) -> Result<Self, AlgoError> {
        if space.objectives == 0 {
            return Err(AlgoError::param("objectives", "must be at least 1"));
        }
        Ok(Self {
            space,
            to_caller: None,
            from_caller: Mutex::new(None),
            checkpoint: Arc::new(Mutex::new(None)),
        })
    }

    /// Sends `xs` to the caller and waits for their values. The lock is held for the
    /// whole exchange, so asks never interleave.
    fn exchange(&self, xs: &[Vec<f64>]) -> Result<Told, EvalError> {
        let gone = || EvalError::new("the ask-tell caller went away");
        let guard = self.from_caller.lock().map_err(|_| gone())?;
        let checkpoint = self
            .checkpoint
            .lock()
            .ok()
            .and_then(|mut c| c.take())
            .map(Box::new);
        self.to_caller
            .as_ref()
            .ok_or_else(gone)?
            .send(ToCaller::Ask {
                xs: xs.to_vec(),
                checkpoint,
            })
            .map_err(|_| gone())?;
        guard.as_ref().ok_or_else(gone)?.recv().map_err(|_| gone())
    }
}

impl Problem for Channel {
    fn name(&self) -> String {
        "ask-tell".to_string()
    }

    fn bounds(&self) -> &[Bounds] {
        &self.space.bounds
    }

    fn variable_types(&self) -> Vec<VariableType> {
        if self.space.types.is_empty() {
            vec![VariableType::Continuous; self.space.bounds.len()]
        } else {
            self.space.types.clone()
        }
    }

    fn objective(&self) -> Objective<'_> {
        if self.space.objectives > 1 {
            Objective::Multi(self)
        } else {
            Objective::Single(self)
        }
    }
}

impl SingleObjective for Channel {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        let mut out = [Ok(0.0)];
        self.evaluate_batch(&[x.to_vec()], &mut out);
        let [r] = out;
        r
    }

    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        match self.exchange(xs) {
            Ok(Told::Costs(c)) => out.iter_mut().zip(c).for_each(|(o, c)| *o = Ok(c)),
            Ok(Told::Values(v)) => out
                .iter_mut()
                .zip(v)
                .for_each(|(o, v)| *o = Ok(v.objectives.first().copied().unwrap_or(f64::NAN))),
            Err(e) => out.iter_mut().for_each(|o| *o = Err(e.clone())),
        }
    }

    fn constraints(&self) -> usize {
        self.space.constraints
    }

    fn evaluate_constrained(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        MultiObjective::evaluate_multi(self, x)
    }

    fn evaluate_constrained_batch(
        &self,
        xs: &[Vec<f64>],
        out: &mut [Result<MultiValue, EvalError>],
    ) {
        MultiObjective::evaluate_multi_batch(self, xs, out);
    }
}

impl MultiObjective for Channel {
    fn objectives(&self) -> usize {
        self.space.objectives
    }

    fn constraints(&self) -> usize {
        self.space.constraints
    }

    fn evaluate_multi(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        let mut out = [Ok(MultiValue::default())];
        self.evaluate_multi_batch(&[x.to_vec()], &mut out);
        let [r] = out;
        r
    }

    fn evaluate_multi_batch(&self, xs: &[Vec<f64>], out: &mut [Result<MultiValue, EvalError>]) {
        match self.exchange(xs) {
            Ok(Told::Values(v)) => out.iter_mut().zip(v).for_each(|(o, v)| *o = Ok(v)),
            Ok(Told::Costs(c)) => out
                .iter_mut()
                .zip(c)
                .for_each(|(o, c)| *o = Ok(MultiValue::new(vec![c]))),
            Err(e) => out.iter_mut().for_each(|o| *o = Err(e.clone())),
        }
    }
}
