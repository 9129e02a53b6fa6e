//! Uniform random search: the baseline any result must beat.
//!
//! Each iteration draws `population` points uniformly in the box and evaluates them as one
//! batch (in parallel). Initial points given are evaluated in the first batch. An integer
//! or categorical variable takes each of its values with equal probability.

use serde::{Deserialize, Serialize};

use crate::core::error::{AlgoError, Stop};
use crate::core::optimizer::{Context, IterationCost, Optimizer, OptimizerState, StepStatus};
use crate::solver::{check_count, initial_population, OptimizerConfig};

/// Random-search parameters as written in a config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RandomConfig {
    /// Points per iteration. Defaults to 50.
    pub population: usize,
}

impl Default for RandomConfig {
    fn default() -> Self {
        Self { population: 50 }
    }
}

/// Validated random-search parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct RandomParams {
    population: usize,
}

impl OptimizerConfig for RandomConfig {
    type Params = RandomParams;

    /// Validates: at least one point per iteration.
    fn check(&self) -> Result<RandomParams, AlgoError> {
        Ok(RandomParams {
            population: check_count("population", self.population, 1)?,
        })
    }

    fn build(params: RandomParams) -> Box<dyn Optimizer> {
        Box::new(RandomSearch::new(params))
    }
}

/// Uniform random search.
pub struct RandomSearch {
    params: RandomParams,
    seeds: Vec<Vec<f64>>,
    batch: Vec<Vec<f64>>,
    costs: Vec<f64>,
}

impl RandomSearch {
    /// A random search with validated parameters.
    pub fn new(params: RandomParams) -> Self {
        Self {
            params,
            seeds: Vec::new(),
            batch: Vec::new(),
            costs: Vec::new(),
        }
    }
}

impl Optimizer for RandomSearch {
    fn name(&self) -> &str {
        "random"
    }

    /// Through the evaluator's rounding of the discrete coordinates.
    fn integer_variables(&self) -> bool {
        true
    }

    /// Keeps nothing: the evaluator's best point follows the feasibility rules.
    fn constraints(&self) -> bool {
        true
    }

    fn evaluations_per_iteration(&self, _dim: Option<usize>) -> Option<IterationCost> {
        IterationCost::new(self.params.population, "population")
    }

    fn init(&mut self, _ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        self.costs = vec![0.0; self.params.population];
        Ok(())
    }

    /// Random search keeps no costs (the evaluator's best is re-scored by the executor).
    fn can_rescore(&self) -> bool {
        true
    }

    fn rescore(&mut self, _ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        Ok(())
    }

    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        let seeds = std::mem::take(&mut self.seeds);
        self.batch = initial_population(self.params.population, &seeds, ctx.eval.bounds(), ctx.rng);
        // A discrete variable: the same uniform draw spread over its w + 1 values
        // equally (rounding it would give the two end values half a share each).
        let types = ctx.eval.variable_types();
        for x in self.batch.iter_mut().skip(seeds.len()) {
            for ((v, t), b) in x.iter_mut().zip(types).zip(ctx.eval.bounds()) {
                if t.is_discrete() && b.width() > 0.0 {
                    let u = (*v - b.lower) / b.width();
                    *v = b.lower + (u * (b.width() + 1.0)).floor().min(b.width());
                }
            }
        }
        ctx.eval.evaluate_batch_into(&self.batch, &mut self.costs)?;
        Ok(StepStatus::Continue)
    }

    fn set_initial_points(&mut self, points: Vec<Vec<f64>>) {
        self.seeds = points;
    }

    /// The state is the initial points not yet evaluated (the batch is redrawn).
    fn save_state(&self) -> Result<OptimizerState, AlgoError> {
        OptimizerState::encode(&self.seeds)
    }

    fn load_state(&mut self, state: &OptimizerState) -> Result<(), AlgoError> {
        self.seeds = state.decode("random")?;
        self.costs = vec![0.0; self.params.population];
        Ok(())
    }
}
