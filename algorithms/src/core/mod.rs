//! Core abstractions: problem, optimiser, budget, evaluator, executor, observers.
//!
//! The split follows argmin: the [`problem::Problem`] computes costs, the
//! [`optimizer::Optimizer`] proposes points one iteration at a time, the
//! [`evaluator::Evaluator`] is the single place where evaluations are counted, and the
//! [`executor::Executor`] owns the loop and decides when to stop.

pub mod ask_tell;
pub mod bounds;
pub mod budget;
pub mod error;
pub mod evaluator;
pub mod executor;
pub mod multi;
pub mod observer;
pub mod optimizer;
pub mod outcome;
pub mod problem;
pub mod rng;
pub mod variables;
