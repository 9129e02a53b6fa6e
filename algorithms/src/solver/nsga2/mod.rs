//! NSGA-II (Deb, Pratap, Agarwal, Meyarivan 2002): elitist non-dominated sorting with
//! crowding distance, for problems of several objectives and inequality constraints.
//!
//! One generation: `population` children from binary tournaments on the crowded
//! comparison (rank first, then crowding distance; with constraints, Deb's constraint
//! domination decides the rank), simulated binary crossover and polynomial mutation in
//! the bounded forms of Deb's reference code (`nsga2-gcc` 1.1: `realcross`,
//! `realmutate`); then parents and children are sorted into fronts and the next
//! population is filled front by front, the last front by decreasing crowding distance.
//! Defaults are the paper's: crossover probability 0.9, η_c = 20, mutation probability
//! 1/n, η_m = 20.
//!
//! Written here rather than taken from a crate: the Rust implementations (for example
//! `moors`, `optirustic`) own the loop, the generator and the evaluations, whereas here
//! the [`crate::Executor`] does (budget, checkpoints, observers, determinism on any
//! thread count). On a single-objective problem NSGA-II is a (μ + μ) GA with crowding.
//!
//! ## Reference
//! K. Deb, A. Pratap, S. Agarwal, T. Meyarivan (2002). A fast and elitist
//! multiobjective genetic algorithm: NSGA-II. *IEEE Transactions on Evolutionary
//! Computation* 6(2), 182–197.

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use crate::core::error::{AlgoError, Stop};
use crate::core::multi::{crowding_distance, non_dominated_sort, MultiValue};
use crate::core::optimizer::{Context, IterationCost, Optimizer, StepStatus};
use crate::core::problem::Bounds;
use crate::core::rng::Rng;
use crate::solver::{check_count, check_range, initial_population, OptimizerConfig};

/// NSGA-II parameters as written in a config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Nsga2Config {
    /// Individuals per generation (and children per generation). Defaults to 100.
    pub population: usize,
    /// Probability that a pair of parents is crossed. Defaults to 0.9.
    pub crossover_probability: f64,
    /// SBX distribution index η_c. Defaults to 20.
    pub eta_c: f64,
    /// Per-variable mutation probability; unset means 1/n. Defaults to unset.
    pub mutation_probability: Option<f64>,
    /// Polynomial mutation distribution index η_m. Defaults to 20.
    pub eta_m: f64,
}

impl Default for Nsga2Config {
    fn default() -> Self {
        Self {
            population: 100,
            crossover_probability: 0.9,
            eta_c: 20.0,
            mutation_probability: None,
            eta_m: 20.0,
        }
    }
}

/// Validated NSGA-II parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Nsga2Params(Nsga2Config);

impl OptimizerConfig for Nsga2Config {
    type Params = Nsga2Params;

    /// Validates: `population >= 4`, probabilities in [0, 1], distribution indices in
    /// [0, 1e6].
    fn check(&self) -> Result<Nsga2Params, AlgoError> {
        check_count("population", self.population, 4)?;
        check_range(
            "crossover_probability",
            self.crossover_probability,
            0.0,
            1.0,
        )?;
        check_range("eta_c", self.eta_c, 0.0, 1e6)?;
        if let Some(p) = self.mutation_probability {
            check_range("mutation_probability", p, 0.0, 1.0)?;
        }
        check_range("eta_m", self.eta_m, 0.0, 1e6)?;
        Ok(Nsga2Params(self.clone()))
    }

    fn build(params: Nsga2Params) -> Box<dyn Optimizer> {
        Box::new(Nsga2::new(params))
    }
}

/// NSGA-II.
pub struct Nsga2 {
    params: Nsga2Params,
    seeds: Vec<Vec<f64>>,
    state: Nsga2State,
}

/// The population between two generations (all of a checkpoint).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct Nsga2State {
    pop: Vec<Vec<f64>>,
    values: Vec<MultiValue>,
    rank: Vec<usize>,
    crowding: Vec<f64>,
    /// Whether `values` hold the evaluations of `pop` (false before the first generation).
    evaluated: bool,
}

/// Rank and crowding distance of every point of `values`, and the fronts.
fn rank_and_crowd(values: &[MultiValue]) -> (Vec<usize>, Vec<f64>, Vec<Vec<usize>>) {
    let pts: Vec<(&[f64], f64)> = values
        .iter()
        .map(|v| (v.objectives.as_slice(), v.violation()))
        .collect();
    let (rank, fronts) = non_dominated_sort(&pts);
    let mut crowding = vec![0.0; values.len()];
    for front in &fronts {
        let f: Vec<&[f64]> = front.iter().map(|&i| pts[i].0).collect();
        for (&i, d) in front.iter().zip(crowding_distance(&f)) {
            crowding[i] = d;
        }
    }
    (rank, crowding, fronts)
}

impl Nsga2 {
    /// NSGA-II with validated parameters.
    pub fn new(params: Nsga2Params) -> Self {
        Self {
            params,
            seeds: Vec::new(),
            state: Nsga2State::default(),
        }
    }

    /// Binary tournament on the crowded comparison; a tie goes to the first drawn.
    fn tournament(&self, rng: &mut Rng) -> usize {
        let s = &self.state;
        let n = s.pop.len();
        let a = rng.random_range(0..n);
        let b = rng.random_range(0..n);
        let better = |i: usize, j: usize| {
            s.rank[i] < s.rank[j] || (s.rank[i] == s.rank[j] && s.crowding[i] > s.crowding[j])
        };
        if better(b, a) {
            b
        } else {
            a
        }
    }

    /// Bounded SBX (Deb's `realcross`): each variable with probability 1/2, children
    /// swapped with probability 1/2.
    fn crossover(&self, a: &[f64], b: &[f64], bounds: &[Bounds], rng: &mut Rng) -> [Vec<f64>; 2] {
        let (mut c1, mut c2) = (a.to_vec(), b.to_vec());
        let p = &self.params.0;
        if rng.random::<f64>() > p.crossover_probability {
            return [c1, c2];
        }
        let eta = p.eta_c;
        for (j, bd) in bounds.iter().enumerate() {
            if rng.random::<f64>() > 0.5 || (a[j] - b[j]).abs() <= 1e-14 || bd.width() == 0.0 {
                continue;
            }
            let (y1, y2) = (a[j].min(b[j]), a[j].max(b[j]));
            let (yl, yu) = (bd.lower, bd.upper);
            let u: f64 = rng.random();
            let betaq = |beta: f64| {
                let alpha = 2.0 - beta.powf(-(eta + 1.0));
                if u <= 1.0 / alpha {
                    (u * alpha).powf(1.0 / (eta + 1.0))
                } else {
                    (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
                }
            };
            let bq1 = betaq(1.0 + 2.0 * (y1 - yl) / (y2 - y1));
            let v1 = 0.5 * ((y1 + y2) - bq1 * (y2 - y1));
            let bq2 = betaq(1.0 + 2.0 * (yu - y2) / (y2 - y1));
            let v2 = 0.5 * ((y1 + y2) + bq2 * (y2 - y1));
            let (v1, v2) = (bd.clamp(v1), bd.clamp(v2));
            if rng.random::<f64>() <= 0.5 {
                (c1[j], c2[j]) = (v2, v1);
            } else {
                (c1[j], c2[j]) = (v1, v2);
            }
        }
        [c1, c2]
    }

    /// Bounded polynomial mutation (Deb's `realmutate`).
    fn mutate(&self, x: &mut [f64], bounds: &[Bounds], rng: &mut Rng) {
        let p = &self.params.0;
        let rate = p.mutation_probability.unwrap_or(1.0 / x.len() as f64);
        let power = 1.0 / (p.eta_m + 1.0);
        for (y, bd) in x.iter_mut().zip(bounds) {
            if rng.random::<f64>() > rate || bd.width() == 0.0 {
                continue;
            }
            let w = bd.width();
            let (d1, d2) = ((*y - bd.lower) / w, (bd.upper - *y) / w);
            let u: f64 = rng.random();
            let dq = if u <= 0.5 {
                let v = 2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(p.eta_m + 1.0);
                v.powf(power) - 1.0
            } else {
                let v = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(p.eta_m + 1.0);
                1.0 - v.powf(power)
            };
            *y = bd.clamp(*y + dq * w);
        }
    }

    /// The objectives of the current population's first front (feasible points only):
    /// the front NSGA-II's own papers and pymoo report, next to the run's archive.
    pub fn population_front(&self) -> Vec<Vec<f64>> {
        let s = &self.state;
        (0..s.pop.len())
            .filter(|&i| s.rank.get(i) == Some(&0) && s.values[i].violation() == 0.0)
            .map(|i| s.values[i].objectives.clone())
            .collect()
    }

    fn evaluate_population(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let s = &mut self.state;
        let outcome = ctx.eval.evaluate_multi_into(&s.pop, &mut s.values);
        let (rank, crowding, _) = rank_and_crowd(&s.values);
        (s.rank, s.crowding) = (rank, crowding);
        s.evaluated = true;
        outcome
    }
}

impl Optimizer for Nsga2 {
    fn name(&self) -> &str {
        "nsga2"
    }

    /// Through the evaluator's rounding of the discrete coordinates.
    fn integer_variables(&self) -> bool {
        true
    }

    /// Deb's constraint domination (also on one objective).
    fn constraints(&self) -> bool {
        true
    }

    fn evaluations_per_iteration(&self, _dim: Option<usize>) -> Option<IterationCost> {
        IterationCost::new(self.params.0.population, "population")
    }

    fn multi_objective(&self) -> bool {
        true
    }

    fn init(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let bounds = ctx.eval.bounds().to_vec();
        let s = &mut self.state;
        s.pop = initial_population(self.params.0.population, &self.seeds, &bounds, ctx.rng);
        s.values = vec![MultiValue::default(); s.pop.len()];
        s.evaluated = false;
        Ok(())
    }

    fn can_rescore(&self) -> bool {
        true
    }

    /// The whole population is compared every generation, so all of it is re-evaluated.
    fn rescore(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        if self.state.evaluated {
            self.evaluate_population(ctx)?;
        }
        Ok(())
    }

    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        if !self.state.evaluated {
            self.evaluate_population(ctx)?;
            return Ok(StepStatus::Continue);
        }
        let bounds = ctx.eval.bounds().to_vec();
        let n = self.state.pop.len();
        let mut children = Vec::with_capacity(n + 1);
        while children.len() < n {
            let (a, b) = (self.tournament(ctx.rng), self.tournament(ctx.rng));
            let pair = self.crossover(&self.state.pop[a], &self.state.pop[b], &bounds, ctx.rng);
            for mut c in pair {
                self.mutate(&mut c, &bounds, ctx.rng);
                children.push(c);
            }
        }
        children.truncate(n);
        let mut child_values = vec![MultiValue::default(); n];
        let outcome = ctx.eval.evaluate_multi_into(&children, &mut child_values);
        // Children the budget did not allow have infinite objectives and lose every
        // comparison; the survivors are chosen as usual.
        let s = &mut self.state;
        let mut pop = std::mem::take(&mut s.pop);
        let mut values = std::mem::take(&mut s.values);
        pop.extend(children);
        values.extend(child_values);
        let (_, crowding, fronts) = rank_and_crowd(&values);
        let mut keep = Vec::with_capacity(n);
        for front in fronts {
            if keep.len() + front.len() <= n {
                keep.extend(front);
                continue;
            }
            let mut last = front;
            last.sort_by(|&i, &j| crowding[j].total_cmp(&crowding[i]).then(i.cmp(&j)));
            keep.extend(last.into_iter().take(n - keep.len()));
            break;
        }
        s.pop = keep.iter().map(|&i| std::mem::take(&mut pop[i])).collect();
        s.values = keep
            .iter()
            .map(|&i| std::mem::take(&mut values[i]))
            .collect();
        // Rank and crowding within the new population (Deb's code recomputes them).
        let (rank, crowding, _) = rank_and_crowd(&s.values);
        (s.rank, s.crowding) = (rank, crowding);
        outcome?;
        Ok(StepStatus::Continue)
    }

    state_in_field!(state);
}

#[cfg(test)]
mod tests;
