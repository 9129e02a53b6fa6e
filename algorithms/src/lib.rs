//! # tmdopt-algorithms
//!
//! The optimisation framework of tmdopt: a bounded, continuous [`Problem`], an
//! [`Optimizer`] that performs one iteration per call, and an [`Executor`] that owns the
//! loop, the [`Budget`], the evaluation count, the observers and the random generator.
//!
//! The crate knows no concrete problem; problems live in `tmdopt-problems`.
//!
//! ```
//! use tmdopt_algorithms::{Bounds, Budget, Executor, FnProblem, OptimizerConfig};
//! use tmdopt_algorithms::solver::woa::{Woa, WoaConfig};
//!
//! // Sphere in 5 dimensions on [-100, 100]^5.
//! let sphere = FnProblem::new("sphere", vec![Bounds::new(-100.0, 100.0).unwrap(); 5], |x: &[f64]| {
//!     Ok(x.iter().map(|v| v * v).sum())
//! });
//! let mut woa = Woa::new(WoaConfig { population: 20, ..Default::default() }.check().unwrap());
//! let budget = Budget { max_iterations: Some(200), ..Default::default() }.check().unwrap();
//! let result = Executor::new(&sphere, budget, 7).run(&mut woa).unwrap();
//! assert!(result.best_cost < 1e-10);
//! assert_eq!(result.evaluations, 20 * 200);
//! ```
#![warn(missing_docs)]

pub mod core;
pub mod indicators;
pub mod solver;
pub mod stats;

pub use crate::core::ask_tell::{AskTell, Space, Told};
pub use crate::core::budget::{Budget, BudgetLimits, Horizon};
pub use crate::core::error::{AlgoError, EvalError, Stop};
pub use crate::core::evaluator::{Evaluator, FrontTracePoint, TracePoint};
pub use crate::core::executor::{Checkpoint, CheckpointSink, Executor, RunResult, Termination};
pub use crate::core::multi::{Archive, FrontPoint, MultiValue};
pub use crate::core::observer::{EvaluationLog, IterationInfo, Observer};
pub use crate::core::optimizer::{Context, IterationCost, Optimizer, OptimizerState, StepStatus};
pub use crate::core::problem::{
    at_bounds, AtBound, BoundSide, Bounds, FnProblem, MultiObjective, Objective, Parts, Problem,
    Report, SingleObjective, Varying,
};
pub use crate::core::rng::{rng_from_seed, Rng};
pub use crate::core::variables::VariableType;
pub use crate::solver::{OptimizerConfig, OptimizerEntry};
