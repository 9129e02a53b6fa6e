//! Real-coded genetic algorithm: the "classical GA" baseline.
//!
//! Generational with elitism. Iteration 1 evaluates the initial population; every later
//! iteration breeds `population − elite` children and evaluates them, and the next
//! population is the `elite` best parents plus the children. Every child is clamped into
//! the box.
//!
//! Defaults (a well-tested textbook setting): binary tournament selection, SBX crossover
//! (η = 15, rate 0.9), polynomial mutation (η = 20, rate 1/dim per gene), 2 elites.
//! MATLAB's `ga` style is available too: `selection = "stochastic-uniform"` (rank
//! scaling, stochastic universal sampling), `crossover = "scattered"`,
//! `mutation = "gaussian"`.
//!
//! ## References
//! - K. Deb, R. B. Agrawal (1995). Simulated binary crossover for continuous search space.
//!   *Complex Systems* 9(2), 115–148.
//! - K. Deb, M. Goyal (1996). A combined genetic adaptive search (GeneAS) for engineering
//!   design. *Computer Science and Informatics* 26(4), 30–45 (polynomial mutation).
//! - J. E. Baker (1987). Reducing bias and inefficiency in the selection algorithm.
//!   *Proc. ICGA 2*, 14–21 (stochastic universal sampling).

use rand::Rng as _;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::core::error::{AlgoError, Stop};
use crate::core::optimizer::{Context, IterationCost, Optimizer, StepStatus};
use crate::core::problem::Bounds;
use crate::core::rng::Rng;
use crate::solver::constraints::{better, evaluate_fitness, fit_length, ranking};
use crate::solver::{
    check_count, check_range, clamp_point, evaluate_initial, initial_population, OptimizerConfig,
};

/// Parent selection.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Selection {
    /// Tournament of `tournament_size` (default).
    #[default]
    Tournament,
    /// Rank scaling with stochastic universal sampling (MATLAB `ga`'s default).
    StochasticUniform,
}

/// Crossover operator.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Crossover {
    /// Simulated binary crossover (default).
    #[default]
    Sbx,
    /// Per-gene random choice of parent (MATLAB's `scattered`).
    Scattered,
    /// Random convex combination of the parents.
    Arithmetic,
}

/// Mutation operator.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mutation {
    /// Deb's polynomial mutation (default).
    #[default]
    Polynomial,
    /// Gaussian with standard deviation `mutation_sigma · range`.
    Gaussian,
}

/// GA parameters as written in a config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaConfig {
    /// Individuals per generation. Defaults to 50.
    pub population: usize,
    /// Best parents copied unchanged into the next generation. Defaults to 2.
    pub elite: usize,
    /// Parent selection. Defaults to `tournament`.
    pub selection: Selection,
    /// Tournament size. Defaults to 2.
    pub tournament_size: usize,
    /// Crossover operator. Defaults to `sbx`.
    pub crossover: Crossover,
    /// Probability that a pair is crossed. Defaults to 0.9.
    pub crossover_rate: f64,
    /// SBX distribution index η. Defaults to 15.
    pub sbx_eta: f64,
    /// Mutation operator. Defaults to `polynomial`.
    pub mutation: Mutation,
    /// Per-gene mutation probability; unset means 1/dim. Defaults to unset.
    pub mutation_rate: Option<f64>,
    /// Polynomial mutation distribution index η. Defaults to 20.
    pub mutation_eta: f64,
    /// Gaussian mutation standard deviation as a fraction of the range. Defaults to 0.1.
    pub mutation_sigma: f64,
}

impl Default for GaConfig {
    fn default() -> Self {
        Self {
            population: 50,
            elite: 2,
            selection: Selection::Tournament,
            tournament_size: 2,
            crossover: Crossover::Sbx,
            crossover_rate: 0.9,
            sbx_eta: 15.0,
            mutation: Mutation::Polynomial,
            mutation_rate: None,
            mutation_eta: 20.0,
            mutation_sigma: 0.1,
        }
    }
}

/// Validated GA parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GaParams(GaConfig);

impl OptimizerConfig for GaConfig {
    type Params = GaParams;

    /// Validates: `population >= 2`, `elite < population`, rates in [0, 1],
    /// positive distribution indices.
    fn check(&self) -> Result<GaParams, AlgoError> {
        check_count("population", self.population, 2)?;
        if self.elite >= self.population {
            return Err(AlgoError::param(
                "elite",
                format!(
                    "must be less than population ({}), got {}",
                    self.population, self.elite
                ),
            ));
        }
        check_count("tournament_size", self.tournament_size, 1)?;
        check_range("crossover_rate", self.crossover_rate, 0.0, 1.0)?;
        check_range("sbx_eta", self.sbx_eta, 0.0, 1e6)?;
        if let Some(r) = self.mutation_rate {
            check_range("mutation_rate", r, 0.0, 1.0)?;
        }
        check_range("mutation_eta", self.mutation_eta, 0.0, 1e6)?;
        check_range("mutation_sigma", self.mutation_sigma, 0.0, 10.0)?;
        Ok(GaParams(self.clone()))
    }

    fn build(params: GaParams) -> Box<dyn Optimizer> {
        Box::new(Ga::new(params))
    }
}

/// The real-coded GA.
pub struct Ga {
    params: GaParams,
    seeds: Vec<Vec<f64>>,
    state: GaState,
}

/// The population between two generations (all of a checkpoint).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct GaState {
    pop: Vec<Vec<f64>>,
    cost: Vec<f64>,
    /// Whether `cost` holds the costs of `pop` (false before the first generation).
    evaluated: bool,
    /// Total constraint violation of each of `pop` (0 unconstrained; absent in
    /// checkpoints of earlier versions).
    #[serde(default)]
    violation: Vec<f64>,
}

impl Ga {
    /// A GA with validated parameters.
    pub fn new(params: GaParams) -> Self {
        Self {
            params,
            seeds: Vec::new(),
            state: GaState::default(),
        }
    }

    /// Indices of the population sorted best first by the feasibility rules (ties by
    /// index; costs are never NaN).
    fn ranking(&self) -> Vec<usize> {
        ranking(&self.state.cost, &self.state.violation, 0.0)
    }

    fn select(&self, n: usize, ranking: &[usize], rng: &mut Rng) -> Vec<usize> {
        let p = &self.params.0;
        let len = self.state.pop.len();
        match p.selection {
            Selection::Tournament => (0..n)
                .map(|_| {
                    let mut best = rng.random_range(0..len);
                    for _ in 1..p.tournament_size {
                        let c = rng.random_range(0..len);
                        let (cost, v) = (&self.state.cost, &self.state.violation);
                        if better(cost[c], v[c], cost[best], v[best], 0.0) {
                            best = c;
                        }
                    }
                    best
                })
                .collect(),
            Selection::StochasticUniform => {
                // Rank scaling: expectation ∝ 1/sqrt(rank), then one spin of a wheel with
                // n equally spaced pointers.
                let w: Vec<f64> = (1..=len).map(|r| 1.0 / (r as f64).sqrt()).collect();
                let total: f64 = w.iter().sum();
                let step = total / n as f64;
                let mut pointer = rng.random::<f64>() * step;
                let mut out = Vec::with_capacity(n);
                let mut acc = 0.0;
                let mut k = 0;
                for (r, wr) in w.iter().enumerate() {
                    acc += wr;
                    while k < n && pointer < acc {
                        out.push(ranking[r]);
                        pointer += step;
                        k += 1;
                    }
                }
                while out.len() < n {
                    out.push(ranking[len - 1]);
                }
                // Shuffle so that pairs are not formed by neighbours in rank.
                for i in (1..out.len()).rev() {
                    let j = rng.random_range(0..=i);
                    out.swap(i, j);
                }
                out
            }
        }
    }

    fn crossover(
        &self,
        a: &[f64],
        b: &[f64],
        bounds: &[Bounds],
        rng: &mut Rng,
    ) -> (Vec<f64>, Vec<f64>) {
        let p = &self.params.0;
        let (mut c1, mut c2) = (a.to_vec(), b.to_vec());
        if rng.random::<f64>() >= p.crossover_rate {
            return (c1, c2);
        }
        match p.crossover {
            Crossover::Sbx => {
                for j in 0..a.len() {
                    if rng.random::<f64>() < 0.5 || bounds[j].width() == 0.0 {
                        continue;
                    }
                    let u: f64 = rng.random();
                    let beta = if u <= 0.5 {
                        (2.0 * u).powf(1.0 / (p.sbx_eta + 1.0))
                    } else {
                        (1.0 / (2.0 * (1.0 - u))).powf(1.0 / (p.sbx_eta + 1.0))
                    };
                    c1[j] = 0.5 * ((1.0 + beta) * a[j] + (1.0 - beta) * b[j]);
                    c2[j] = 0.5 * ((1.0 - beta) * a[j] + (1.0 + beta) * b[j]);
                }
            }
            Crossover::Scattered => {
                for j in 0..a.len() {
                    if rng.random::<f64>() < 0.5 {
                        c1[j] = b[j];
                        c2[j] = a[j];
                    }
                }
            }
            Crossover::Arithmetic => {
                let r: f64 = rng.random();
                for j in 0..a.len() {
                    c1[j] = r * a[j] + (1.0 - r) * b[j];
                    c2[j] = (1.0 - r) * a[j] + r * b[j];
                }
            }
        }
        (c1, c2)
    }

    fn mutate(&self, x: &mut [f64], bounds: &[Bounds], rng: &mut Rng) {
        let p = &self.params.0;
        let rate = p.mutation_rate.unwrap_or(1.0 / x.len() as f64);
        for (v, b) in x.iter_mut().zip(bounds) {
            if rng.random::<f64>() >= rate {
                continue;
            }
            match p.mutation {
                Mutation::Polynomial => {
                    let u: f64 = rng.random();
                    let e = 1.0 / (p.mutation_eta + 1.0);
                    let delta = if u < 0.5 {
                        (2.0 * u).powf(e) - 1.0
                    } else {
                        1.0 - (2.0 * (1.0 - u)).powf(e)
                    };
                    *v += delta * b.width();
                }
                Mutation::Gaussian => {
                    let z: f64 = StandardNormal.sample(rng);
                    *v += z * p.mutation_sigma * b.width();
                }
            }
        }
        clamp_point(x, bounds);
    }
}

impl Optimizer for Ga {
    fn name(&self) -> &str {
        "ga"
    }

    /// Through the evaluator's rounding of the discrete coordinates.
    fn integer_variables(&self) -> bool {
        true
    }

    /// Deb's feasibility rules in the tournament, the ranking and the elite.
    fn constraints(&self) -> bool {
        true
    }

    fn evaluations_per_iteration(&self, _dim: Option<usize>) -> Option<IterationCost> {
        IterationCost::new(self.params.0.population, "population")
    }

    fn init(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let bounds = ctx.eval.bounds().to_vec();
        self.state.pop =
            initial_population(self.params.0.population, &self.seeds, &bounds, ctx.rng);
        self.state.cost = vec![f64::INFINITY; self.state.pop.len()];
        self.state.violation = vec![f64::INFINITY; self.state.pop.len()];
        self.state.evaluated = false;
        Ok(())
    }

    // Selection and elitism compare the whole population, so all of it is re-evaluated
    // (one population's evaluations per generation on top of the children's).
    rescore_whole_population!(state);

    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        let s = &mut self.state;
        if evaluate_initial(ctx, &s.pop, &mut s.cost, &mut s.violation, &mut s.evaluated)? {
            return Ok(StepStatus::Continue);
        }
        fit_length(&mut s.violation, s.pop.len());
        let bounds = ctx.eval.bounds().to_vec();
        let n = self.state.pop.len();
        let elite = self.params.0.elite;
        let n_children = n - elite;
        let ranking = self.ranking();
        let parents = self.select(n_children + n_children % 2, &ranking, ctx.rng);
        let mut children = Vec::with_capacity(n_children + 1);
        for pair in parents.chunks(2) {
            let (mut c1, mut c2) = self.crossover(
                &self.state.pop[pair[0]],
                &self.state.pop[pair[1]],
                &bounds,
                ctx.rng,
            );
            self.mutate(&mut c1, &bounds, ctx.rng);
            self.mutate(&mut c2, &bounds, ctx.rng);
            children.push(c1);
            children.push(c2);
        }
        children.truncate(n_children);
        let mut child_cost = vec![f64::INFINITY; n_children];
        let mut child_violation = vec![f64::INFINITY; n_children];
        let outcome = evaluate_fitness(ctx, &children, &mut child_cost, &mut child_violation);
        let mut next = Vec::with_capacity(n);
        let mut next_cost = Vec::with_capacity(n);
        let mut next_violation = Vec::with_capacity(n);
        for &i in &ranking[..elite] {
            next.push(self.state.pop[i].clone());
            next_cost.push(self.state.cost[i]);
            next_violation.push(self.state.violation[i]);
        }
        next.extend(children);
        next_cost.extend(child_cost);
        next_violation.extend(child_violation);
        self.state.pop = next;
        self.state.cost = next_cost;
        self.state.violation = next_violation;
        outcome?;
        Ok(StepStatus::Continue)
    }

    state_in_field!(state);
}
