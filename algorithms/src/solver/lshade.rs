//! L-SHADE: success-history based adaptive DE with linear population size reduction.
//!
//! Tanabe & Fukunaga's L-SHADE (winner of the CEC 2014 competition) is SHADE —
//! `current-to-pbest/1/bin` with an archive and a history of successful parameters —
//! whose population shrinks linearly from `N_init` to `N_min` over the evaluation
//! budget. Iteration 1 evaluates the initial population of `N_init = round(18·dim)`;
//! every later iteration is one generation:
//! 1. each individual picks a memory slot `r ∈ [0, H)` uniformly and draws
//!    `CR_i ~ N(M_CR[r], 0.1)` clipped to `[0, 1]` (`0` when `M_CR[r] = ⊥`, the terminal
//!    value) and `F_i ~ Cauchy(M_F[r], 0.1)`, drawn again while `<= 0`, truncated to 1;
//! 2. mutant `v = x_i + F_i·(x_pbest − x_i) + F_i·(x_r1 − x̃_r2)` with `x_pbest` uniform
//!    among the best `max(2, round(p·N))`, `r1 ≠ i` from the population and `x̃_r2`
//!    (`≠ x_i, x_r1`) from the population and the archive together; binomial crossover
//!    with one guaranteed coordinate `j_rand` (as in [`crate::solver::de`]);
//! 3. a trial coordinate outside the box becomes the midpoint between the parent's
//!    coordinate and the violated bound;
//! 4. all trials are evaluated in one batch; a trial replaces its parent if it is no
//!    worse (`<=`); a strictly better trial is a success: its parent goes into the
//!    archive and `F_i`, `CR_i`, `Δf_i = |f(u_i) − f(x_i)|` into `S_F`, `S_CR`, `Δf`;
//! 5. if there was a success, slot `k` of the memory becomes the weighted Lehmer means
//!    `M_F[k] = Σ w·F² / Σ w·F`, `M_CR[k] = Σ w·CR² / Σ w·CR` with `w ∝ Δf`, or
//!    `M_CR[k] = ⊥` if it was `⊥` already or every successful `CR` is 0; then `k`
//!    moves on cyclically;
//! 6. LPSR: with `NFE` the evaluations spent so far,
//!    `N_{G+1} = round((N_min − N_init)/MAX_NFE · NFE + N_init)` (at least `N_min`);
//!    the worst individuals are removed until `N_{G+1}` are left, and the archive
//!    (capacity `round(archive_rate·N)`) loses random members until it fits.
//!
//! The budget must give `max_evaluations` (`MAX_NFE`): the schedule is planned over it.
//! `NFE` is the framework's count, which includes the re-evaluations of [`Optimizer::rescore`]
//! on a varying objective.
//!
//! ## Defaults
//! The paper's Table (Sec. IV): `N_init = round(18·dim)` (`population_factor` = 18),
//! `N_min = 4` (`min_population`; current-to-pbest/1 needs four individuals),
//! `H = 6` (`memory_size`), `p = 0.11`, `|A| = round(2.6·N)` (`archive_rate`),
//! `M_F = M_CR = 0.5` initially. (The authors' published code ships `H = 5` and
//! `archive_rate = 1.4` instead; both are config keys.)
//!
//! ## Where the paper is silent: the authors' code (L-SHADE 1.1, C++, and its MATLAB port)
//! - a trial equal to its parent replaces it (C++; the MATLAB port keeps the parent);
//! - the memory is updated only in generations with at least one success, and `k`
//!   advances only then; a `⊥` slot stays `⊥`;
//! - `CR_i` is drawn before `F_i`; the memory slot is drawn per individual;
//! - `rand_j < CR_i` (strict) or `j = j_rand` takes the mutant's coordinate;
//! - the midpoint bound repair (from JADE) is applied to the trial;
//! - the archive is filled up to its capacity, then a random member is overwritten by
//!   each new parent; after a reduction, random members are removed down to the new
//!   capacity (MATLAB port; the C++ code drops the last ones);
//! - `p_best` counts `max(2, round(p·N))` individuals; `x_pbest` may be `x_i` itself;
//! - the reduction removes the worst individual one at a time (the first of equal worst
//!   costs), and `NFE` counts the initial population.
//!
//! Two guards of ours: when a success has `Δf = +inf` (its parent's cost was infinite)
//! the weights are 1 for the infinite `Δf` and 0 for the others (the limit of
//! `w ∝ Δf`); weights are normalised by the largest `Δf` rather than their sum, so they
//! cannot overflow. The MATLAB port removes duplicate points from the archive; the C++
//! code, and this one, do not.
//!
//! Random numbers come from the run's generator, never during the evaluation, in this
//! order per individual: memory slot, `CR_i`, `F_i` (repeated draws), `pbest`'s rank,
//! `r1`, `r2`, `j_rand`, one uniform per coordinate; after the evaluation, the archive's
//! overwrite positions in index order, then the random removals after a reduction.
//!
//! ## References
//! - R. Tanabe, A. S. Fukunaga (2014). Improving the search performance of SHADE using
//!   linear population size reduction. *Proc. IEEE CEC 2014*, 1658–1665.
//!   doi:10.1109/CEC.2014.6900380
//! - R. Tanabe, A. Fukunaga (2013). Success-history based parameter adaptation for
//!   differential evolution. *Proc. IEEE CEC 2013*, 71–78. doi:10.1109/CEC.2013.6557555
//! - R. Tanabe, L-SHADE 1.1 source code (C++ and MATLAB), CEC 2014 competition.

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use crate::core::budget::Horizon;
use crate::core::error::{AlgoError, Stop};
use crate::core::optimizer::{Context, IterationCost, Optimizer, StepStatus};
use crate::core::problem::Bounds;
use crate::solver::constraints::{
    better, evaluate_fitness, fit_length, no_worse, ranking, same_class, Comparison,
    ConstraintHandling, EpsilonConfig,
};
use crate::solver::de::{
    binomial_trial, cauchy_scale_factor, current_to_pbest, distinct_index, normal_crossover_rate,
    trim_randomly,
};
use crate::solver::{
    check_count, check_count_in, check_range, evaluate_initial, initial_population, OptimizerConfig,
};

/// The most memory slots `H` (the paper uses 6; CEC entries at most a few hundred).
pub const MAX_MEMORY_SIZE: usize = 10_000;

/// The initial value of every memory slot, `M_F` and `M_CR`.
pub const INITIAL_MEMORY: f64 = 0.5;

/// L-SHADE parameters as written in a config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LshadeConfig {
    /// `N_init = round(population_factor · dim)`. Defaults to 18.
    pub population_factor: f64,
    /// `N_min`, the final population size. At least 4. Defaults to 4.
    pub min_population: usize,
    /// `H`, the number of memory slots. Defaults to 6.
    pub memory_size: usize,
    /// `x_pbest` comes from the best `max(2, round(p·N))`. In (0, 1]. Defaults to 0.11.
    pub p: f64,
    /// Archive capacity `round(archive_rate · N)`. In [0, 100]. Defaults to 2.6.
    pub archive_rate: f64,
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

impl Default for LshadeConfig {
    fn default() -> Self {
        Self {
            population_factor: 18.0,
            min_population: 4,
            memory_size: 6,
            p: 0.11,
            archive_rate: 2.6,
            constraint_handling: ConstraintHandling::Feasibility,
            epsilon_theta: EpsilonConfig::default().epsilon_theta,
            epsilon_tc: EpsilonConfig::default().epsilon_tc,
            epsilon_cp: EpsilonConfig::default().epsilon_cp,
        }
    }
}

/// Validated L-SHADE parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct LshadeParams(LshadeConfig);

impl LshadeConfig {
    fn epsilon(&self) -> EpsilonConfig {
        EpsilonConfig {
            epsilon_theta: self.epsilon_theta,
            epsilon_tc: self.epsilon_tc,
            epsilon_cp: self.epsilon_cp,
        }
    }
}

impl OptimizerConfig for LshadeConfig {
    type Params = LshadeParams;

    /// Validates: `population_factor` in (0, 1e4], `min_population >= 4`,
    /// `memory_size` in 1..=10000, `p` in (0, 1], `archive_rate` in [0, 100].
    fn check(&self) -> Result<LshadeParams, AlgoError> {
        let f = self.population_factor;
        if !(f.is_finite() && f > 0.0 && f <= 1e4) {
            return Err(AlgoError::param(
                "population_factor",
                format!("must be a finite number in (0, 10000], got {f}"),
            ));
        }
        check_count("min_population", self.min_population, 4)?;
        // H pairs of means are kept; past MAX_MEMORY_SIZE the memory only dilutes, and a
        // huge H is an allocation failure.
        check_count_in("memory_size", self.memory_size, 1, MAX_MEMORY_SIZE)?;
        if !(self.p.is_finite() && self.p > 0.0 && self.p <= 1.0) {
            return Err(AlgoError::param(
                "p",
                format!("must be a finite number in (0, 1], got {}", self.p),
            ));
        }
        check_range("archive_rate", self.archive_rate, 0.0, 100.0)?;
        self.epsilon().check()?;
        Ok(LshadeParams(self.clone()))
    }

    fn build(params: LshadeParams) -> Box<dyn Optimizer> {
        Box::new(Lshade::new(params))
    }
}

/// The historical memory of successful `F` and `CR` (`None` is the terminal value ⊥).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Memory {
    /// `M_F`.
    pub f: Vec<f64>,
    /// `M_CR`; `None` is ⊥ (then `CR = 0`).
    pub cr: Vec<Option<f64>>,
    /// The slot the next update writes.
    pub k: usize,
}

impl Memory {
    /// `h` slots, all 0.5.
    pub fn new(h: usize) -> Self {
        Self {
            f: vec![INITIAL_MEMORY; h],
            cr: vec![Some(INITIAL_MEMORY); h],
            k: 0,
        }
    }

    /// The update after a generation with successful `s_f`, `s_cr` and improvements
    /// `delta` (`Δf > 0`): nothing without successes; otherwise slot `k` becomes the
    /// weighted Lehmer means (weights ∝ `Δf`) and `k` advances cyclically. `M_CR[k]` is
    /// ⊥ if it was ⊥ or every successful `CR` is 0.
    pub fn update(&mut self, s_f: &[f64], s_cr: &[f64], delta: &[f64]) {
        if s_f.is_empty() {
            return;
        }
        let w = weights(delta);
        let (num, den) = lehmer_sums(s_f, &w);
        self.f[self.k] = num / den;
        let (num, den) = lehmer_sums(s_cr, &w);
        self.cr[self.k] = match self.cr[self.k] {
            Some(_) if den > 0.0 => Some(num / den),
            _ => None,
        };
        self.k = (self.k + 1) % self.f.len();
    }
}

/// Weights ∝ `delta`, scaled by the largest (so nothing overflows); with an infinite
/// `Δf`, 1 for the infinite ones and 0 for the others (the limit).
fn weights(delta: &[f64]) -> Vec<f64> {
    let max = delta.iter().copied().fold(0.0, f64::max);
    if max.is_infinite() {
        delta
            .iter()
            .map(|d| if d.is_infinite() { 1.0 } else { 0.0 })
            .collect()
    } else {
        delta.iter().map(|d| d / max).collect()
    }
}

/// `(Σ w·v², Σ w·v)`.
fn lehmer_sums(v: &[f64], w: &[f64]) -> (f64, f64) {
    v.iter()
        .zip(w)
        .fold((0.0, 0.0), |(n, d), (v, w)| (n + w * v * v, d + w * v))
}

/// LPSR's planned population after `nfe` of `max_nfe` evaluations:
/// `round((n_min − n_init)/max_nfe · nfe + n_init)`, at least `n_min` (rounding half away
/// from zero, as C's `round` and MATLAB's).
pub fn planned_population(n_init: usize, n_min: usize, max_nfe: u64, nfe: u64) -> usize {
    let plan =
        ((n_min as f64 - n_init as f64) / max_nfe as f64 * nfe as f64 + n_init as f64).round();
    (plan.max(n_min as f64)) as usize
}

/// Archive capacity for a population of `n`.
fn archive_capacity(rate: f64, n: usize) -> usize {
    (rate * n as f64).round() as usize
}

/// L-SHADE.
pub struct Lshade {
    params: LshadeParams,
    seeds: Vec<Vec<f64>>,
    comparison: Comparison,
    /// `N_init` and `MAX_NFE`, fixed by `prepare`.
    n_init: usize,
    max_nfe: u64,
    state: LshadeState,
}

/// What changes between two generations (all of a checkpoint).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct LshadeState {
    pop: Vec<Vec<f64>>,
    cost: Vec<f64>,
    /// Whether `cost` holds the costs of `pop` (false before the first generation).
    evaluated: bool,
    archive: Vec<Vec<f64>>,
    memory: Memory,
    /// Total constraint violation of each of `pop` (0 unconstrained; absent in
    /// checkpoints of earlier versions).
    #[serde(default)]
    violation: Vec<f64>,
    /// The ε-constraint's initial level ε₀ (0 with the feasibility rules).
    #[serde(default)]
    eps0: f64,
}

impl Lshade {
    /// An L-SHADE with validated parameters.
    pub fn new(params: LshadeParams) -> Self {
        let memory = Memory::new(params.0.memory_size);
        Self {
            params,
            seeds: Vec::new(),
            comparison: Comparison::feasibility(),
            n_init: 0,
            max_nfe: 0,
            state: LshadeState {
                pop: Vec::new(),
                cost: Vec::new(),
                evaluated: false,
                archive: Vec::new(),
                memory,
                violation: Vec::new(),
                eps0: 0.0,
            },
        }
    }

    /// `N_init` (known after `prepare`).
    pub fn initial_population_size(&self) -> usize {
        self.n_init
    }

    /// The current population size `N`.
    pub fn population_size(&self) -> usize {
        self.state.pop.len()
    }

    /// The number of points in the archive.
    pub fn archive_len(&self) -> usize {
        self.state.archive.len()
    }

    /// The archive's current capacity, `round(archive_rate · N)`.
    pub fn archive_capacity(&self) -> usize {
        archive_capacity(self.params.0.archive_rate, self.state.pop.len())
    }

    /// The historical memory.
    pub fn memory(&self) -> &Memory {
        &self.state.memory
    }
}

impl Optimizer for Lshade {
    fn name(&self) -> &str {
        "lshade"
    }

    /// Through the evaluator's rounding of the discrete coordinates.
    fn integer_variables(&self) -> bool {
        true
    }

    /// `N_init = round(population_factor · dim)`.
    fn evaluations_per_iteration(&self, dim: Option<usize>) -> Option<IterationCost> {
        let n_init = (self.params.0.population_factor * dim? as f64).round() as usize;
        IterationCost::new(n_init, "population_factor")
    }

    /// Deb's feasibility rules, or the ε-constraint method.
    fn constraints(&self) -> bool {
        true
    }

    fn prepare(&mut self, bounds: &[Bounds], horizon: Horizon) -> Result<(), AlgoError> {
        let p = &self.params.0;
        self.comparison = Comparison::new(p.constraint_handling, p.epsilon(), horizon)?;
        self.max_nfe = horizon.max_evaluations.ok_or_else(|| {
            AlgoError::param(
                "budget",
                "lshade reduces its population linearly over the evaluation budget and needs budget.max_evaluations",
            )
        })?;
        self.n_init = (p.population_factor * bounds.len() as f64).round() as usize;
        if self.n_init < p.min_population {
            return Err(AlgoError::param(
                "population_factor",
                format!(
                    "round(population_factor · dim) = round({} · {}) = {} is below min_population ({})",
                    p.population_factor,
                    bounds.len(),
                    self.n_init,
                    p.min_population
                ),
            ));
        }
        Ok(())
    }

    fn init(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let bounds = ctx.eval.bounds().to_vec();
        self.state = LshadeState {
            pop: initial_population(self.n_init, &self.seeds, &bounds, ctx.rng),
            cost: vec![f64::INFINITY; self.n_init],
            evaluated: false,
            archive: Vec::new(),
            memory: Memory::new(self.params.0.memory_size),
            violation: vec![f64::INFINITY; self.n_init],
            eps0: 0.0,
        };
        Ok(())
    }

    // Selection and the reduction compare population costs, so the whole population is
    // re-evaluated (the archive keeps no costs).
    rescore_whole_population!(state);

    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        let s = &mut self.state;
        if evaluate_initial(ctx, &s.pop, &mut s.cost, &mut s.violation, &mut s.evaluated)? {
            s.eps0 = self.comparison.initial_level(&s.violation);
            return Ok(StepStatus::Continue);
        }
        let p = &self.params.0;
        let bounds = ctx.eval.bounds().to_vec();
        let s = &mut self.state;
        fit_length(&mut s.violation, s.pop.len());
        let eps = self.comparison.level(s.eps0, ctx.eval.evaluations());
        let n = s.pop.len();
        let h = s.memory.f.len();
        let ranking = ranking(&s.cost, &s.violation, eps);
        let p_num = ((p.p * n as f64).round() as usize).max(2).min(n);
        let mut trials = Vec::with_capacity(n);
        let mut used = Vec::with_capacity(n);
        for i in 0..n {
            let r = ctx.rng.random_range(0..h);
            let cr = match s.memory.cr[r] {
                None => 0.0,
                Some(m) => normal_crossover_rate(m, ctx.rng),
            };
            let f = cauchy_scale_factor(s.memory.f[r], ctx.rng);
            let pbest = ranking[ctx.rng.random_range(0..p_num)];
            let r1 = distinct_index(n, &[i], ctx.rng);
            let r2 = distinct_index(n + s.archive.len(), &[i, r1], ctx.rng);
            let x_r2 = if r2 < n {
                &s.pop[r2]
            } else {
                &s.archive[r2 - n]
            };
            let v = current_to_pbest(&s.pop[i], f, &s.pop[pbest], &s.pop[r1], x_r2);
            trials.push(binomial_trial(&s.pop[i], &v, cr, &bounds, ctx.rng));
            used.push((f, cr));
        }
        let mut trial_cost = vec![f64::INFINITY; n];
        let mut trial_violation = vec![f64::INFINITY; n];
        evaluate_fitness(ctx, &trials, &mut trial_cost, &mut trial_violation)?;

        // Selection, archive, successes.
        let cap = archive_capacity(p.archive_rate, n);
        let (mut s_f, mut s_cr, mut delta) = (Vec::new(), Vec::new(), Vec::new());
        for (i, (u, c)) in trials.into_iter().zip(trial_cost).enumerate() {
            let v = trial_violation[i];
            if no_worse(c, v, s.cost[i], s.violation[i], eps) {
                let parent = std::mem::replace(&mut s.pop[i], u);
                if better(c, v, s.cost[i], s.violation[i], eps) {
                    if s.archive.len() < cap {
                        s.archive.push(parent);
                    } else if cap > 0 {
                        let k = ctx.rng.random_range(0..cap);
                        s.archive[k] = parent;
                    }
                    s_f.push(used[i].0);
                    s_cr.push(used[i].1);
                    // The improvement's size: in cost, or in violation when the
                    // trial won by it (constrained SHADE's weights).
                    delta.push(if same_class(v, s.violation[i], eps) {
                        (s.cost[i] - c).abs()
                    } else {
                        (s.violation[i] - v).abs()
                    });
                }
                s.cost[i] = c;
                s.violation[i] = v;
            }
        }
        s.memory.update(&s_f, &s_cr, &delta);

        // Linear population size reduction.
        let plan = planned_population(
            self.n_init,
            p.min_population,
            self.max_nfe,
            ctx.eval.evaluations(),
        );
        while s.pop.len() > plan {
            let mut worst = 0;
            for j in 1..s.cost.len() {
                if better(
                    s.cost[worst],
                    s.violation[worst],
                    s.cost[j],
                    s.violation[j],
                    eps,
                ) {
                    worst = j;
                }
            }
            s.pop.remove(worst);
            s.cost.remove(worst);
            s.violation.remove(worst);
        }
        let cap = archive_capacity(p.archive_rate, s.pop.len());
        trim_randomly(&mut s.archive, cap, ctx.rng);
        Ok(StepStatus::Continue)
    }

    state_in_field!(state);
}

#[cfg(test)]
mod tests;
