//! CMA-ES: the (μ/μ_w, λ) covariance matrix adaptation evolution strategy of Hansen's
//! tutorial, with IPOP or BIPOP restarts.
//!
//! ## The algorithm
//! Exactly the tutorial's algorithm summary (Appendix A) with its default strategy
//! parameters (Table 1, see [`strategy`]): λ = 4 + ⌊3 ln n⌋, μ = ⌊λ/2⌋ positive
//! log-weights and the **active** negative weights for the other λ − μ samples (scaled by
//! `min(α_μ⁻, α_μeff⁻, α_posdef⁻)`, applied with the Mahalanobis factor `n/‖C^{-1/2}y‖²`),
//! `c_σ`, `d_σ`, `c_c`, `c_1`, `c_μ` with `α_cov = 2` (and the 2023 revision's `1/4` in
//! `c_μ`, as pycma), `h_σ`, `c_m = 1`. The eigendecomposition of `C` (nalgebra's
//! `SymmetricEigen`) is lazy: renewed every `1/(10 n (c_1 + c_μ))` generations (every
//! generation up to about 85 variables with the default λ). One [`Optimizer::step`] is
//! one generation: λ normal vectors drawn from `ctx.rng` (`rand_distr::StandardNormal`,
//! sample by sample, coordinate by coordinate), one batch evaluation, the update, the
//! stopping tests.
//!
//! pycma 4.6 departs from the tutorial in a few defaults: `c_σ = (μ_eff + 2)/(n + μ_eff + 3)`
//! capped at 0.5 (the tutorial: `+ 5`, no cap), a `d_σ` that grows faster with large
//! populations, `c_1` scaled by `min(1, λ/6)`. The tutorial's values are used here; the
//! tests compare with pycma where the two agree and with the formulas where they do not.
//!
//! ## Coordinates and bounds
//! The search runs in the normalised box `y = (x − lower)/width ∈ [0, 1]ⁿ`, so `sigma0` is
//! a fraction of every variable's range; variables of zero width are fixed at their value
//! and not searched (`n` counts the others). Samples are mapped into the box by pycma's
//! default boundary handling, `BoundTransform`, i.e. the periodic linear/quadratic
//! transformation of `BoxConstraintsLinQuadTransformation` (see [`bounds`]): the identity
//! on the inner 90 % of each range, so nothing outside the box is ever evaluated. The
//! CMA update uses the untransformed samples, as pycma does.
//!
//! ## Integer and categorical variables
//! With `integers = "margin"` (the default) the discrete variables are searched by
//! CMA-ES with margin (Hamano et al. 2022, see [`margin`]): their marginal probability
//! of rounding away from the mean's value is kept at least `margin` (default `1/(n λ)`).
//! With `integers = "rounding"` they are searched as continuous ones and only rounded by
//! the evaluator (plain CMA-ES on the rounded landscape, the baseline the margin is
//! measured against).
//!
//! ## Constraints
//! On a cost with constraints `g(x) <= 0` the samples are ranked by an augmented
//! Lagrangian whose coefficients adapt every generation (Atamna, Auger, Hansen 2016,
//! 2017, as pycma's `ConstrainedFitnessAL`; see [`lagrangian`]); the best point is the
//! best feasible one the evaluator saw.
//!
//! ## Start, stopping and restarts
//! The first run starts at the first point given by [`Optimizer::set_initial_points`]
//! (all given points are evaluated first, in [`Optimizer::init`]) or at a uniform point of
//! the box, with `σ = sigma0`. A run ends when a criterion of [`stopping`] fires
//! (MaxIter, TolHistFun, TolFun, EqualFunValues, Stagnation, TolX, TolXUp, TolUpSigma,
//! ConditionCov, NoEffectAxis, NoEffectCoord). Then:
//! - `restarts = "none"`: the optimiser returns [`StepStatus::Converged`];
//! - `ipop` (Auger & Hansen 2005): a new run from a uniform point with `σ = sigma0` and
//!   λ multiplied by `ipop_factor` (λ_k = round(λ_0 · ipop_factor^k));
//! - `bipop` (Hansen 2009, as pycma's `fmin(..., bipop=True)`): the first run counts as a
//!   small-population run; after each run, while the evaluations spent by small runs are
//!   fewer than those of large runs, a small run follows with `σ = sigma0 · 10^{−2U}`,
//!   `λ = ⌊λ_0 (λ_l/λ_0)^{U'²}⌋` (U, U' uniform, λ_l the last large population) and at most
//!   `min(MaxIter, ½ B_large/λ)` generations (`B_large` the evaluations of all large
//!   runs); otherwise a large run with the next IPOP population and `σ = sigma0`.
//!
//! Restarts happen inside `step`: the generation that ends a run draws the next run's
//! regime and start point (after its evaluations), and the next step is that run's first
//! generation. `max_restarts` (default unlimited) counts restarts of both regimes; when
//! it is reached the optimiser returns [`StepStatus::Converged`]. λ stops growing at
//! 65 536.
//!
//! ## Why not the `cmaes` crate
//! The `cmaes` crate (0.2) owns the objective function and the generation loop, seeds its
//! own generator and has no serialisable state or box constraints, so it cannot evaluate
//! through the framework's counting evaluator with an exact budget, draw from the run's
//! generator or checkpoint bit-exactly.
//!
//! ## Checkpoints and changing objectives
//! Everything that changes between generations (distribution, paths, counters, restart
//! bookkeeping, the function-value histories of the stopping tests) is one serialisable
//! field. CMA-ES keeps no costs besides those histories: [`Optimizer::rescore`] clears
//! them and evaluates nothing, so on an objective that changes every iteration only the
//! criteria on the distribution (MaxIter, TolX, TolXUp, TolUpSigma, ConditionCov,
//! NoEffect*) and TolFun on a flat generation end a run.
//!
//! ## References
//! - N. Hansen (2016, revised 2023). The CMA Evolution Strategy: A Tutorial.
//!   arXiv:1604.00772.
//! - A. Auger, N. Hansen (2005). A restart CMA evolution strategy with increasing
//!   population size. *IEEE CEC 2005*, 1769–1776. doi:10.1109/CEC.2005.1554902
//! - N. Hansen (2009). Benchmarking a BI-population CMA-ES on the BBOB-2009 function
//!   testbed. *GECCO 2009 workshop*, 2389–2396. doi:10.1145/1570256.1570333
//! - N. Hansen et al., pycma 4.6 (`cma.evolution_strategy`, `cma.transformations`),
//!   <https://github.com/CMA-ES/pycma>.

pub mod bounds;
pub mod lagrangian;
pub mod margin;
pub mod stopping;
pub mod strategy;

#[cfg(test)]
mod tests;

use rand::Rng as _;
use rand_distr::{Distribution as _, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::core::error::{AlgoError, Stop};
use crate::core::multi::MultiValue;
use crate::core::optimizer::{Context, IterationCost, Optimizer, StepStatus};
use crate::core::problem::Bounds;
use crate::solver::{check_count, check_range, initial_population, uniform_point, OptimizerConfig};

use lagrangian::AugmentedLagrangian;
pub use stopping::Criterion;
use stopping::{max_generations, History, RunInfo};
use strategy::{Distribution, Strategy};

/// λ never grows beyond this through restarts.
const LAMBDA_MAX: usize = 1 << 16;

/// What happens when a run has converged.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Restarts {
    /// Stop: the optimiser reports convergence.
    None,
    /// Restart with a larger population (IPOP-CMA-ES, default).
    #[default]
    Ipop,
    /// Alternate large (IPOP) and small-population runs (BIPOP-CMA-ES).
    Bipop,
}

/// How CMA-ES searches integer and categorical variables.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegerHandling {
    /// CMA-ES with margin (default).
    #[default]
    Margin,
    /// Continuous search, rounded by the evaluator.
    Rounding,
}

/// CMA-ES parameters as written in a config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CmaEsConfig {
    /// Population size λ of the first run, at least 2. Defaults to unset:
    /// `4 + ⌊3 ln n⌋` for `n` variables of nonzero range.
    pub population: Option<usize>,
    /// Initial step size as a fraction of each variable's range, in (0, 1]. Defaults to
    /// 0.2.
    pub sigma0: f64,
    /// Restart strategy: `none`, `ipop` or `bipop`. Defaults to `ipop`.
    pub restarts: Restarts,
    /// Most restarts; unset means no limit (the budget ends the run). Defaults to unset.
    pub max_restarts: Option<u32>,
    /// Factor of λ from one IPOP (or BIPOP large) run to the next, in [1, 10]. Defaults
    /// to 2.
    pub ipop_factor: f64,
    /// Integer and categorical variables: `margin` (CMA-ES with margin) or `rounding`.
    /// Defaults to `margin`.
    pub integers: IntegerHandling,
    /// The margin α of `integers = "margin"`, in [1e-10, 0.5). Defaults to unset: `1/(n λ)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub margin: Option<f64>,
}

impl Default for CmaEsConfig {
    fn default() -> Self {
        Self {
            population: None,
            sigma0: 0.2,
            restarts: Restarts::Ipop,
            max_restarts: None,
            ipop_factor: 2.0,
            integers: IntegerHandling::Margin,
            margin: None,
        }
    }
}

/// Validated CMA-ES parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct CmaEsParams(CmaEsConfig);

impl OptimizerConfig for CmaEsConfig {
    type Params = CmaEsParams;

    /// Validates: `population >= 2` when given, `sigma0` in (0, 1], `ipop_factor` in
    /// [1, 10].
    fn check(&self) -> Result<CmaEsParams, AlgoError> {
        if let Some(p) = self.population {
            check_count("population", p, 2)?;
        }
        if !(self.sigma0.is_finite() && self.sigma0 > 0.0 && self.sigma0 <= 1.0) {
            return Err(AlgoError::param(
                "sigma0",
                format!("must be a finite number in (0, 1], got {}", self.sigma0),
            ));
        }
        check_range("ipop_factor", self.ipop_factor, 1.0, 10.0)?;
        if let Some(m) = self.margin {
            // Below 1e-10 the tail quantiles leave double precision's reach.
            if !(1e-10..0.5).contains(&m) {
                return Err(AlgoError::param(
                    "margin",
                    format!("must be in [1e-10, 0.5), got {m}"),
                ));
            }
            if self.integers == IntegerHandling::Rounding {
                return Err(AlgoError::param(
                    "margin",
                    "applies to integers = \"margin\" only, not \"rounding\"",
                ));
            }
        }
        Ok(CmaEsParams(self.clone()))
    }

    fn build(params: CmaEsParams) -> Box<dyn Optimizer> {
        Box::new(CmaEs::new(params))
    }
}

/// CMA-ES with restarts.
pub struct CmaEs {
    params: CmaEsConfig,
    seeds: Vec<Vec<f64>>,
    state: CmaEsState,
}

/// What changes from one generation to the next (all of a checkpoint).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
struct CmaEsState {
    /// The current run.
    run: Run,
    /// λ of the first run.
    lambda0: usize,
    /// Restarts so far.
    restarts: u32,
    /// BIPOP: large-population runs so far (the first run not counted).
    large_runs: u32,
    /// BIPOP: evaluations of the small-population runs (the first run included).
    budget_small: u64,
    /// BIPOP: evaluations of the large-population runs.
    budget_large: u64,
    /// The criterion that ended the last run.
    last_stop: Option<Criterion>,
    /// A constrained cost's augmented Lagrangian (kept across restarts: its multipliers
    /// estimate the problem's, not the run's).
    #[serde(default)]
    lagrangian: AugmentedLagrangian,
}

/// One run of CMA-ES, from a start point until a stopping criterion.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
struct Run {
    /// Population size λ.
    lambda: usize,
    /// Initial step size (normalised).
    sigma0: f64,
    /// Generation limit (MaxIter).
    max_generations: f64,
    /// BIPOP: a small-population run (budget accounting).
    small: bool,
    /// Evaluations spent.
    evaluations: u64,
    /// Distribution, paths and counters.
    dist: Distribution,
    /// Function values for the stopping tests.
    history: History,
    /// CMA-ES with margin: the scaling `A` of each coordinate (empty: all 1).
    #[serde(default)]
    a: Vec<f64>,
}

impl Run {
    fn new(mean: Vec<f64>, sigma0: f64, lambda: usize, max_generations: f64, small: bool) -> Self {
        Self {
            lambda,
            sigma0,
            max_generations,
            small,
            evaluations: 0,
            dist: Distribution::new(mean, sigma0),
            history: History::default(),
            a: Vec::new(),
        }
    }
}

/// The tutorial's default population size `4 + ⌊3 ln n⌋` (4 for `n <= 1`).
pub fn default_population(n: usize) -> usize {
    4 + (3.0 * (n.max(1) as f64).ln()).floor() as usize
}

/// `round(λ0 · factor^k)`, between λ0 and [`LAMBDA_MAX`].
fn scaled_population(lambda0: usize, factor: f64, k: u32) -> usize {
    let v = (lambda0 as f64 * factor.powi(k.min(1000) as i32)).round();
    if v >= LAMBDA_MAX as f64 {
        LAMBDA_MAX.max(lambda0)
    } else {
        (v as usize).max(lambda0)
    }
}

impl CmaEs {
    /// A CMA-ES with validated parameters.
    pub fn new(params: CmaEsParams) -> Self {
        Self {
            params: params.0,
            seeds: Vec::new(),
            state: CmaEsState::default(),
        }
    }

    /// Population size λ of the current run.
    pub fn population(&self) -> usize {
        self.state.run.lambda
    }

    /// Restarts so far.
    pub fn restarts(&self) -> u32 {
        self.state.restarts
    }

    /// The criterion that ended the last run (`None` before the first ended).
    pub fn last_stop(&self) -> Option<Criterion> {
        self.state.last_stop
    }

    /// Current step size σ (normalised: a fraction of the ranges) and generations of the
    /// current run.
    pub fn sigma_and_generation(&self) -> (f64, u64) {
        (self.state.run.dist.sigma, self.state.run.dist.generation)
    }

    /// Ends the current run: converged, or the next run set up.
    fn end_run(
        &mut self,
        ctx: &mut Context<'_, '_>,
        bounds: &[Bounds],
        free: &[usize],
    ) -> StepStatus {
        let p = &self.params;
        let s = &mut self.state;
        if p.restarts == Restarts::None || p.max_restarts.is_some_and(|m| s.restarts >= m) {
            return StepStatus::Converged;
        }
        let n = free.len();
        if s.run.small {
            s.budget_small += s.run.evaluations;
        } else {
            s.budget_large += s.run.evaluations;
        }
        let (lambda, sigma0, max_gen, small) = match p.restarts {
            Restarts::Bipop if s.budget_small < s.budget_large => {
                let u_sigma: f64 = ctx.rng.random();
                let u_lambda: f64 = ctx.rng.random();
                let lambda_l = scaled_population(s.lambda0, p.ipop_factor, s.large_runs);
                let ratio = lambda_l as f64 / s.lambda0 as f64;
                let lambda = ((s.lambda0 as f64 * ratio.powf(u_lambda * u_lambda)).floor()
                    as usize)
                    .clamp(s.lambda0, lambda_l);
                let max_gen =
                    max_generations(n, lambda).min(0.5 * s.budget_large as f64 / lambda as f64);
                (lambda, p.sigma0 * 10f64.powf(-2.0 * u_sigma), max_gen, true)
            }
            Restarts::Bipop => {
                s.large_runs += 1;
                let lambda = scaled_population(s.lambda0, p.ipop_factor, s.large_runs);
                (lambda, p.sigma0, max_generations(n, lambda), false)
            }
            _ => {
                let lambda = scaled_population(s.lambda0, p.ipop_factor, s.restarts + 1);
                (lambda, p.sigma0, max_generations(n, lambda), false)
            }
        };
        s.restarts += 1;
        let start = bounds::normalise(&uniform_point(bounds, ctx.rng), bounds, free);
        s.run = Run::new(start, sigma0, lambda, max_gen, small);
        StepStatus::Continue
    }
}

impl Optimizer for CmaEs {
    fn name(&self) -> &str {
        "cma-es"
    }

    /// With margin (default) or through the evaluator's rounding (`integers`).
    fn integer_variables(&self) -> bool {
        true
    }

    /// By an augmented Lagrangian ([`lagrangian`]).
    fn constraints(&self) -> bool {
        true
    }

    /// λ of the first run when `population` is given; the default counts the
    /// variables of nonzero range, known at `init` only.
    fn evaluations_per_iteration(&self, _dim: Option<usize>) -> Option<IterationCost> {
        IterationCost::new(self.params.population?, "population")
    }

    fn init(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let bounds = ctx.eval.bounds().to_vec();
        let free = bounds::free_variables(&bounds);
        let n = free.len();
        let lambda0 = self
            .params
            .population
            .unwrap_or_else(|| default_population(n));
        let points = initial_population(self.seeds.len().max(1), &self.seeds, &bounds, ctx.rng);
        let start = bounds::normalise(&points[0], &bounds, &free);
        self.state = CmaEsState {
            run: Run::new(
                start,
                self.params.sigma0,
                lambda0,
                max_generations(n, lambda0),
                true,
            ),
            lambda0,
            ..CmaEsState::default()
        };
        if !self.seeds.is_empty() {
            let mut costs = vec![f64::INFINITY; points.len()];
            ctx.eval.evaluate_batch_into(&points, &mut costs)?;
        }
        Ok(())
    }

    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        let bounds = ctx.eval.bounds().to_vec();
        let free = bounds::free_variables(&bounds);
        let n = free.len();
        if n == 0 {
            // Nothing to search: the only point of the box, once.
            let x: Vec<f64> = bounds.iter().map(|b| b.lower).collect();
            ctx.eval.evaluate(&x)?;
            return Ok(StepStatus::Converged);
        }
        let run = &mut self.state.run;
        let lambda = run.lambda;
        let sp = Strategy::new(n, lambda);
        let z: Vec<Vec<f64>> = (0..lambda)
            .map(|_| {
                (0..n)
                    .map(|_| StandardNormal.sample(&mut *ctx.rng))
                    .collect()
            })
            .collect();
        let sample = run.dist.sample(z);
        let discrete = match self.params.integers {
            IntegerHandling::Margin => {
                margin::discrete_coordinates(&bounds, &free, ctx.eval.variable_types())
            }
            IntegerHandling::Rounding => Vec::new(),
        };
        if !discrete.is_empty() && run.a.len() != n {
            run.a = vec![1.0; n];
        }
        let xs: Vec<Vec<f64>> = sample
            .x
            .iter()
            .map(|g| {
                if discrete.is_empty() {
                    bounds::phenotype(g, &bounds, &free)
                } else {
                    margin::evaluated_point(g, &run.dist.mean, &run.a, &discrete, &bounds, &free)
                }
            })
            .collect();
        let f = if ctx.eval.constraints() > 0 {
            let mut values = vec![MultiValue::default(); lambda];
            ctx.eval.evaluate_multi_into(&xs, &mut values)?;
            self.state.lagrangian.rank_values(n, &values)
        } else {
            let mut f = vec![f64::INFINITY; lambda];
            ctx.eval.evaluate_batch_into(&xs, &mut f)?;
            f
        };
        let run = &mut self.state.run;
        run.evaluations += lambda as u64;
        let mut order: Vec<usize> = (0..lambda).collect();
        order.sort_by(|&a, &b| f[a].total_cmp(&f[b]));
        let sorted: Vec<f64> = order.iter().map(|&k| f[k]).collect();
        run.dist.update(&sp, &sample, &order);
        if !discrete.is_empty() {
            let alpha = self
                .params
                .margin
                .unwrap_or_else(|| margin::default_alpha(n, lambda));
            margin::correct(&mut run.dist, &mut run.a, &discrete, alpha);
        }
        let positive_definite = run.dist.decompose_if_due(&sp);
        run.history.record(&sp, &sorted);
        let info = RunInfo {
            sorted: &sorted,
            sigma0: run.sigma0,
            sigma0_config: self.params.sigma0,
            max_generations: run.max_generations,
            positive_definite,
            changing: ctx.eval.constraints() > 0,
        };
        match stopping::check(&sp, &run.dist, &run.history, &info) {
            None => Ok(StepStatus::Continue),
            Some(criterion) => {
                self.state.last_stop = Some(criterion);
                Ok(self.end_run(ctx, &bounds, &free))
            }
        }
    }

    fn can_rescore(&self) -> bool {
        true
    }

    /// CMA-ES keeps no costs but the histories of its stopping tests, which are cleared
    /// (nothing is evaluated): values of another objective are not compared.
    fn rescore(&mut self, _ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        self.state.run.history.clear();
        Ok(())
    }

    state_in_field!(state);
}
