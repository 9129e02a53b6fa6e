//! Differential evolution (DE) with binomial crossover, and JADE as an option.
//!
//! Storn & Price's DE keeps a population of `NP` points. Every generation builds one
//! trial per individual `x_i` from a mutant `v_i` and binomial crossover, evaluates all
//! trials in one batch, and keeps the trial if it is no worse than its parent (greedy
//! one-to-one selection, `f(u_i) <= f(x_i)`). Iteration 1 evaluates the initial
//! population; every later iteration is one generation of `NP` evaluations.
//!
//! Mutation ([`DeVariant`]):
//! - `rand-1-bin` (default): `v = x_r1 + F·(x_r2 − x_r3)`, with `r1, r2, r3, i` distinct
//!   (so `NP >= 4`);
//! - `best-1-bin`: `v = x_best + F·(x_r1 − x_r2)`, `r1, r2, i` distinct, `x_best` the best
//!   of the generation;
//! - `current-to-pbest-1-bin` (JADE): `v = x_i + F·(x_pbest − x_i) + F·(x_r1 − x̃_r2)`,
//!   `x_pbest` drawn uniformly from the best `max(1, round(p·NP))`, `r1 ≠ i` from the
//!   population, `x̃_r2` (`≠ x_i, x_r1`) from the population or, with `archive`, from
//!   the population and the archive together.
//!
//! Crossover: `u_j = v_j` if `rand_j < CR` or `j = j_rand` (one coordinate drawn per
//! trial, so every trial differs from its parent), else `u_j = x_ij`.
//!
//! Bounds: a trial coordinate outside `[lo, hi]` is set to the midpoint between the
//! parent's coordinate and the violated bound, `(x_ij + lo)/2` or `(x_ij + hi)/2`, the
//! rule of JADE and L-SHADE. The parent lies in the box, so the trial does too: no point
//! outside the box is ever evaluated.
//!
//! ## JADE (`variant = "current-to-pbest-1-bin"` with `archive` and `adaptive`)
//! - `archive = true`: parents replaced by a strictly better trial go into an archive of
//!   at most `NP` points; when a generation overfills it, random members are removed
//!   until `NP` are left (Zhang & Sanderson, Sec. IV-B).
//! - `adaptive = true`: each individual draws `F_i ~ Cauchy(μ_F, 0.1)` (drawn again
//!   while `<= 0`, truncated to 1) and `CR_i ~ N(μ_CR, 0.1)` clipped to `[0, 1]`; after
//!   the generation, with `S_F`, `S_CR` the values of the strictly successful trials,
//!   `μ_CR ← (1 − c)·μ_CR + c·mean(S_CR)` and `μ_F ← (1 − c)·μ_F + c·Σ F²/Σ F` (Lehmer
//!   mean), `c = 0.1`. The means are updated only when there was a success (an empty
//!   mean is undefined; L-SHADE's code does the same). The start values are `μ_F = f`
//!   (0.5) and `μ_CR = cr`, which defaults to 0.5 with `adaptive` (JADE's) and 0.9
//!   otherwise.
//!
//! Both options exist only for `current-to-pbest-1-bin`; elsewhere they are an error.
//! The greedy variants need a larger `F` than `rand-1-bin` without adaptation: with
//! `F = 0.5`, `CR = 0.9` and `NP = 100`, `best-1-bin` and plain `current-to-pbest-1-bin`
//! collapse prematurely on a 10-D ellipsoid of condition 1e6 (measured: stuck between
//! 24 and 4e5), where `F = 0.7` (best) and `F = 0.6` (pbest) converge (see the tests).
//! Selection keeps a trial on `<=` (Storn & Price); only a strict improvement counts as
//! a success (archive, `S_F`, `S_CR`), as in the SHADE/L-SHADE papers.
//!
//! Random numbers are drawn from the run's generator, never during the evaluation, in
//! this order per individual: (with `adaptive`) `F_i` then `CR_i`; `pbest`'s rank; the
//! indices `r1, r2, r3` (each drawn again until distinct from the earlier ones); `j_rand`;
//! one uniform per coordinate. After the evaluation, the archive's removals.
//!
//! ## References
//! - R. Storn, K. Price (1997). Differential evolution – a simple and efficient heuristic
//!   for global optimization over continuous spaces. *Journal of Global Optimization*
//!   11(4), 341–359. doi:10.1023/A:1008202821328
//! - J. Zhang, A. C. Sanderson (2009). JADE: adaptive differential evolution with
//!   optional external archive. *IEEE Transactions on Evolutionary Computation* 13(5),
//!   945–958. doi:10.1109/TEVC.2009.2014613

use rand::Rng as _;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::core::budget::Horizon;
use crate::core::error::{AlgoError, Stop};
use crate::core::optimizer::{Context, IterationCost, Optimizer, StepStatus};
use crate::core::problem::Bounds;
use crate::core::rng::Rng;
use crate::solver::constraints::{
    better, evaluate_fitness, fit_length, no_worse, ranking, Comparison, ConstraintHandling,
    EpsilonConfig,
};
use crate::solver::{
    check_count, check_range, evaluate_initial, initial_population, OptimizerConfig,
};

/// JADE's learning rate `c` of the parameter means.
pub const JADE_C: f64 = 0.1;

/// Mutation strategy.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum DeVariant {
    /// `x_r1 + F·(x_r2 − x_r3)` (default).
    #[default]
    #[serde(rename = "rand-1-bin")]
    Rand1Bin,
    /// `x_best + F·(x_r1 − x_r2)`.
    #[serde(rename = "best-1-bin")]
    Best1Bin,
    /// `x_i + F·(x_pbest − x_i) + F·(x_r1 − x̃_r2)` (JADE).
    #[serde(rename = "current-to-pbest-1-bin")]
    CurrentToPbest1Bin,
}

impl DeVariant {
    /// The name in config files.
    pub fn as_str(&self) -> &'static str {
        match self {
            DeVariant::Rand1Bin => "rand-1-bin",
            DeVariant::Best1Bin => "best-1-bin",
            DeVariant::CurrentToPbest1Bin => "current-to-pbest-1-bin",
        }
    }

    /// Smallest population for which the indices can be distinct.
    fn min_population(&self) -> usize {
        match self {
            DeVariant::Rand1Bin => 4,
            DeVariant::Best1Bin | DeVariant::CurrentToPbest1Bin => 3,
        }
    }
}

/// DE parameters as written in a config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DeConfig {
    /// Mutation strategy. Defaults to `rand-1-bin`.
    pub variant: DeVariant,
    /// Population size `NP`; unset means `10·dim` (Storn & Price's advice). At least 4
    /// for `rand-1-bin`, 3 otherwise. Defaults to unset.
    pub population: Option<usize>,
    /// Scale factor `F` in (0, 2]; with `adaptive`, the start value of `μ_F`.
    /// Defaults to 0.5.
    pub f: f64,
    /// Crossover rate `CR` in [0, 1]; with `adaptive`, the start value of `μ_CR`. Unset
    /// means 0.9, or 0.5 (JADE's) with `adaptive`. Defaults to unset.
    pub cr: Option<f64>,
    /// `current-to-pbest-1-bin` only: `x_pbest` comes from the best `max(1, round(p·NP))`.
    /// In (0, 1]. Defaults to 0.05 (JADE's).
    pub p: f64,
    /// JADE's archive of replaced parents (size `NP`); `current-to-pbest-1-bin` only.
    /// Defaults to false.
    pub archive: bool,
    /// JADE's adaptation of `F` and `CR`; `current-to-pbest-1-bin` only. Defaults to false.
    pub adaptive: bool,
    /// On a constrained cost: `feasibility` (Deb's rules, the default) or `epsilon`
    /// (the ε-constraint method, [`crate::solver::constraints`]).
    pub constraint_handling: ConstraintHandling,
    /// ε-constraint: fraction θ of the initial population whose violation sets ε₀.
    pub epsilon_theta: f64,
    /// ε-constraint: fraction of the evaluation budget after which ε = 0.
    pub epsilon_tc: f64,
    /// ε-constraint: exponent cp of ε's decrease.
    pub epsilon_cp: f64,
}

impl Default for DeConfig {
    fn default() -> Self {
        Self {
            variant: DeVariant::Rand1Bin,
            population: None,
            f: 0.5,
            cr: None,
            p: 0.05,
            archive: false,
            adaptive: false,
            constraint_handling: ConstraintHandling::Feasibility,
            epsilon_theta: EpsilonConfig::default().epsilon_theta,
            epsilon_tc: EpsilonConfig::default().epsilon_tc,
            epsilon_cp: EpsilonConfig::default().epsilon_cp,
        }
    }
}

/// Validated DE parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct DeParams {
    variant: DeVariant,
    population: Option<usize>,
    f: f64,
    cr: f64,
    p: f64,
    archive: bool,
    adaptive: bool,
    handling: ConstraintHandling,
    epsilon: EpsilonConfig,
}

impl DeConfig {
    fn epsilon(&self) -> EpsilonConfig {
        EpsilonConfig {
            epsilon_theta: self.epsilon_theta,
            epsilon_tc: self.epsilon_tc,
            epsilon_cp: self.epsilon_cp,
        }
    }
}

impl OptimizerConfig for DeConfig {
    type Params = DeParams;

    /// Validates: `population` at least 4 (`rand-1-bin`) or 3, `f` in (0, 2], `cr` in
    /// [0, 1], `p` in (0, 1], `archive` and `adaptive` only with
    /// `current-to-pbest-1-bin`.
    fn check(&self) -> Result<DeParams, AlgoError> {
        if let Some(n) = self.population {
            check_count("population", n, self.variant.min_population())?;
        }
        if !(self.f.is_finite() && self.f > 0.0 && self.f <= 2.0) {
            return Err(AlgoError::param(
                "f",
                format!("must be a finite number in (0, 2], got {}", self.f),
            ));
        }
        let cr = match self.cr {
            Some(cr) => check_range("cr", cr, 0.0, 1.0)?,
            None if self.adaptive => 0.5,
            None => 0.9,
        };
        if !(self.p.is_finite() && self.p > 0.0 && self.p <= 1.0) {
            return Err(AlgoError::param(
                "p",
                format!("must be a finite number in (0, 1], got {}", self.p),
            ));
        }
        self.epsilon().check()?;
        for (field, on) in [("archive", self.archive), ("adaptive", self.adaptive)] {
            if on && self.variant != DeVariant::CurrentToPbest1Bin {
                return Err(AlgoError::param(
                    field,
                    format!(
                        "only valid with variant = \"current-to-pbest-1-bin\" (JADE), got variant = \"{}\"",
                        self.variant.as_str()
                    ),
                ));
            }
        }
        Ok(DeParams {
            variant: self.variant,
            population: self.population,
            f: self.f,
            cr,
            p: self.p,
            archive: self.archive,
            adaptive: self.adaptive,
            handling: self.constraint_handling,
            epsilon: self.epsilon(),
        })
    }

    fn build(params: DeParams) -> Box<dyn Optimizer> {
        // (`check` checked the ε parameters.)
        Box::new(De::new(params))
    }
}

/// Differential evolution (and JADE).
pub struct De {
    params: DeParams,
    comparison: Comparison,
    seeds: Vec<Vec<f64>>,
    /// `NP`, fixed by `prepare` (it may depend on the dimension).
    np: usize,
    state: DeState,
}

/// What changes between two generations (all of a checkpoint).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct DeState {
    pop: Vec<Vec<f64>>,
    cost: Vec<f64>,
    /// Whether `cost` holds the costs of `pop` (false before the first generation).
    evaluated: bool,
    /// JADE's archive of replaced parents.
    archive: Vec<Vec<f64>>,
    /// JADE's `μ_F`.
    mu_f: f64,
    /// JADE's `μ_CR`.
    mu_cr: f64,
    /// Total constraint violation of each of `pop` (0 unconstrained; absent in
    /// checkpoints of earlier versions).
    #[serde(default)]
    violation: Vec<f64>,
    /// The ε-constraint's initial level ε₀ (0 with the feasibility rules).
    #[serde(default)]
    eps0: f64,
}

impl De {
    /// A DE with validated parameters.
    pub fn new(params: DeParams) -> Self {
        Self {
            params,
            comparison: Comparison::feasibility(),
            seeds: Vec::new(),
            np: 0,
            state: DeState::default(),
        }
    }

    /// The population size `NP` (known after `prepare`).
    pub fn population_size(&self) -> usize {
        self.np
    }

    /// JADE's current `(μ_F, μ_CR)`.
    pub fn means(&self) -> (f64, f64) {
        (self.state.mu_f, self.state.mu_cr)
    }

    /// Number of points in the archive.
    pub fn archive_len(&self) -> usize {
        self.state.archive.len()
    }

    /// The mutant for individual `i`.
    fn mutant(&self, i: usize, f: f64, ranking: &[usize], rng: &mut Rng) -> Vec<f64> {
        let s = &self.state;
        let n = s.pop.len();
        let x = |k: usize| &s.pop[k];
        match self.params.variant {
            DeVariant::Rand1Bin => {
                let r1 = distinct_index(n, &[i], rng);
                let r2 = distinct_index(n, &[i, r1], rng);
                let r3 = distinct_index(n, &[i, r1, r2], rng);
                combine(x(r1), f, x(r2), x(r3))
            }
            DeVariant::Best1Bin => {
                let r1 = distinct_index(n, &[i], rng);
                let r2 = distinct_index(n, &[i, r1], rng);
                combine(x(ranking[0]), f, x(r1), x(r2))
            }
            DeVariant::CurrentToPbest1Bin => {
                let p_num = ((self.params.p * n as f64).round() as usize).clamp(1, n);
                let pbest = ranking[rng.random_range(0..p_num)];
                let r1 = distinct_index(n, &[i], rng);
                let pool = n + if self.params.archive {
                    s.archive.len()
                } else {
                    0
                };
                let r2 = distinct_index(pool, &[i, r1], rng);
                let x_r2 = if r2 < n { x(r2) } else { &s.archive[r2 - n] };
                current_to_pbest(x(i), f, x(pbest), x(r1), x_r2)
            }
        }
    }
}

impl Optimizer for De {
    fn name(&self) -> &str {
        "de"
    }

    /// Through the evaluator's rounding of the discrete coordinates.
    fn integer_variables(&self) -> bool {
        true
    }

    /// `population`, or 10 per variable by default (at least the variant's minimum).
    fn evaluations_per_iteration(&self, dim: Option<usize>) -> Option<IterationCost> {
        let np = match self.params.population {
            Some(p) => p,
            None => 10 * dim?,
        };
        IterationCost::new(np.max(self.params.variant.min_population()), "population")
    }

    /// Deb's feasibility rules, or the ε-constraint method.
    fn constraints(&self) -> bool {
        true
    }

    fn prepare(&mut self, bounds: &[Bounds], horizon: Horizon) -> Result<(), AlgoError> {
        self.comparison = Comparison::new(self.params.handling, self.params.epsilon, horizon)?;
        self.np = self
            .params
            .population
            .unwrap_or(10 * bounds.len())
            .max(self.params.variant.min_population());
        Ok(())
    }

    fn init(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let bounds = ctx.eval.bounds().to_vec();
        self.state = DeState {
            pop: initial_population(self.np, &self.seeds, &bounds, ctx.rng),
            cost: vec![f64::INFINITY; self.np],
            evaluated: false,
            archive: Vec::new(),
            mu_f: self.params.f,
            mu_cr: self.params.cr,
            violation: vec![f64::INFINITY; self.np],
            eps0: 0.0,
        };
        Ok(())
    }

    // Selection compares each trial with its parent's cost, so the whole population is
    // re-evaluated (the archive keeps no costs).
    rescore_whole_population!(state);

    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        let s = &mut self.state;
        if evaluate_initial(ctx, &s.pop, &mut s.cost, &mut s.violation, &mut s.evaluated)? {
            s.eps0 = self.comparison.initial_level(&s.violation);
            return Ok(StepStatus::Continue);
        }
        fit_length(&mut s.violation, s.pop.len());
        let eps = self.comparison.level(s.eps0, ctx.eval.evaluations());
        let bounds = ctx.eval.bounds().to_vec();
        let n = self.state.pop.len();
        let ranking = ranking(&self.state.cost, &self.state.violation, eps);
        let mut trials = Vec::with_capacity(n);
        let mut used = Vec::with_capacity(n);
        for i in 0..n {
            let (f, cr) = if self.params.adaptive {
                let f = cauchy_scale_factor(self.state.mu_f, ctx.rng);
                (f, normal_crossover_rate(self.state.mu_cr, ctx.rng))
            } else {
                (self.params.f, self.params.cr)
            };
            let v = self.mutant(i, f, &ranking, ctx.rng);
            trials.push(binomial_trial(&self.state.pop[i], &v, cr, &bounds, ctx.rng));
            used.push((f, cr));
        }
        let mut trial_cost = vec![f64::INFINITY; n];
        let mut trial_violation = vec![f64::INFINITY; n];
        evaluate_fitness(ctx, &trials, &mut trial_cost, &mut trial_violation)?;

        let s = &mut self.state;
        let (mut s_f, mut s_cr) = (Vec::new(), Vec::new());
        for (i, (u, c)) in trials.into_iter().zip(trial_cost).enumerate() {
            let v = trial_violation[i];
            if no_worse(c, v, s.cost[i], s.violation[i], eps) {
                let parent = std::mem::replace(&mut s.pop[i], u);
                if better(c, v, s.cost[i], s.violation[i], eps) {
                    if self.params.archive {
                        s.archive.push(parent);
                    }
                    s_f.push(used[i].0);
                    s_cr.push(used[i].1);
                }
                s.cost[i] = c;
                s.violation[i] = v;
            }
        }
        trim_randomly(&mut s.archive, n, ctx.rng);
        if self.params.adaptive {
            (s.mu_f, s.mu_cr) = jade_means(s.mu_f, s.mu_cr, &s_f, &s_cr);
        }
        Ok(StepStatus::Continue)
    }

    state_in_field!(state);
}

/// JADE's update of `(μ_F, μ_CR)` after a generation whose strictly successful trials used
/// `s_f` and `s_cr`: `μ_F ← (1 − c)·μ_F + c·Σ F²/Σ F` (Lehmer mean),
/// `μ_CR ← (1 − c)·μ_CR + c·mean(S_CR)`, `c` = [`JADE_C`]; unchanged without successes.
pub(crate) fn jade_means(mu_f: f64, mu_cr: f64, s_f: &[f64], s_cr: &[f64]) -> (f64, f64) {
    if s_f.is_empty() {
        return (mu_f, mu_cr);
    }
    let lehmer_f = s_f.iter().map(|f| f * f).sum::<f64>() / s_f.iter().sum::<f64>();
    let mean_cr = s_cr.iter().sum::<f64>() / s_cr.len() as f64;
    (
        (1.0 - JADE_C) * mu_f + JADE_C * lehmer_f,
        (1.0 - JADE_C) * mu_cr + JADE_C * mean_cr,
    )
}

// ---- Operators shared with L-SHADE -------------------------------------------------

/// A uniform index in `0..n` not in `taken`, drawn again until it is not (`n` must exceed
/// the number of distinct values in `taken`).
pub(crate) fn distinct_index(n: usize, taken: &[usize], rng: &mut Rng) -> usize {
    loop {
        let r = rng.random_range(0..n);
        if !taken.contains(&r) {
            return r;
        }
    }
}

/// `a + f·(b − c)`.
fn combine(a: &[f64], f: f64, b: &[f64], c: &[f64]) -> Vec<f64> {
    a.iter()
        .zip(b.iter().zip(c))
        .map(|(a, (b, c))| a + f * (b - c))
        .collect()
}

/// `x + f·(pbest − x) + f·(r1 − r2)`.
pub(crate) fn current_to_pbest(
    x: &[f64],
    f: f64,
    pbest: &[f64],
    r1: &[f64],
    r2: &[f64],
) -> Vec<f64> {
    (0..x.len())
        .map(|j| x[j] + f * (pbest[j] - x[j]) + f * (r1[j] - r2[j]))
        .collect()
}

/// Binomial crossover of `parent` and `mutant` with rate `cr`: one `j_rand`, then one
/// uniform per coordinate (`u_j = v_j` if `rand_j < cr` or `j = j_rand`), then the
/// midpoint repair of every coordinate outside the box.
pub(crate) fn binomial_trial(
    parent: &[f64],
    mutant: &[f64],
    cr: f64,
    bounds: &[Bounds],
    rng: &mut Rng,
) -> Vec<f64> {
    let j_rand = rng.random_range(0..parent.len());
    (0..parent.len())
        .map(|j| {
            let take = rng.random::<f64>() < cr || j == j_rand;
            if take {
                midpoint_repair(mutant[j], parent[j], &bounds[j])
            } else {
                parent[j]
            }
        })
        .collect()
}

/// A coordinate `v` outside `[lo, hi]` (or NaN) becomes the midpoint between the parent's
/// coordinate `x` (inside) and the violated bound; written `0.5·x + 0.5·bound` so that
/// it neither overflows nor rounds outside the bounds.
pub(crate) fn midpoint_repair(v: f64, x: f64, b: &Bounds) -> f64 {
    if v < b.lower || v.is_nan() {
        0.5 * x + 0.5 * b.lower
    } else if v > b.upper {
        0.5 * x + 0.5 * b.upper
    } else {
        v
    }
}

/// `F ~ Cauchy(mu, 0.1)`, drawn again while `<= 0`, truncated to 1 (`mu > 0`).
pub(crate) fn cauchy_scale_factor(mu: f64, rng: &mut Rng) -> f64 {
    loop {
        let u: f64 = rng.random();
        let f = mu + 0.1 * (std::f64::consts::PI * (u - 0.5)).tan();
        if f > 0.0 {
            return f.min(1.0);
        }
    }
}

/// `CR ~ N(mu, 0.1)` clipped to `[0, 1]`.
pub(crate) fn normal_crossover_rate(mu: f64, rng: &mut Rng) -> f64 {
    let z: f64 = StandardNormal.sample(rng);
    (mu + 0.1 * z).clamp(0.0, 1.0)
}

/// Removes random members until at most `cap` are left.
pub(crate) fn trim_randomly(archive: &mut Vec<Vec<f64>>, cap: usize, rng: &mut Rng) {
    while archive.len() > cap {
        let k = rng.random_range(0..archive.len());
        archive.swap_remove(k);
    }
}

#[cfg(test)]
pub(crate) mod tests;
