//! Nelder–Mead downhill simplex (argmin's `NelderMead`) with random restarts.
//!
//! The simplex starts at a point (the first initial point given, else uniform in the
//! box) plus `initial_step · range` along each axis (towards the inside of the box).
//! When the standard deviation of the simplex's costs falls below `sd_tolerance`, or the
//! best cost has not improved for `stall_iterations`, the simplex has converged; with
//! `restarts = true` (default) a new simplex starts from a uniform random point, which
//! turns a local method into a usable global baseline. Bounds by clamping (see
//! [`crate::solver::argmin_adapter`]).
//!
//! ## References
//! - J. A. Nelder, R. Mead (1965). A simplex method for function minimization.
//!   *The Computer Journal* 7(4), 308–313. doi:10.1093/comjnl/7.4.308

use argmin::core::{IterState, Solver, State};
use argmin::solver::neldermead::NelderMead as ArgminNm;
use serde::{Deserialize, Serialize};

use crate::core::error::{AlgoError, Stop};
use crate::core::optimizer::{Context, Optimizer, StepStatus};
use crate::core::problem::Bounds;
use crate::solver::argmin_adapter::{with_argmin, ArgminCost};
use crate::solver::{check_range, uniform_point, OptimizerConfig};

/// Nelder–Mead parameters as written in a config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NelderMeadConfig {
    /// Initial simplex edge as a fraction of each variable's range. Defaults to 0.1.
    pub initial_step: f64,
    /// Converged when the std of the simplex's costs is below this. Defaults to 1e-12.
    pub sd_tolerance: f64,
    /// Converged when the best cost has not improved for this many iterations.
    /// Defaults to 0, meaning `100 + 20·dim`.
    pub stall_iterations: usize,
    /// Restart from a random point after convergence. Defaults to true.
    pub restarts: bool,
    /// Reflection coefficient. Defaults to 1.
    pub alpha: f64,
    /// Expansion coefficient. Defaults to 2.
    pub gamma: f64,
    /// Contraction coefficient. Defaults to 0.5.
    pub rho: f64,
    /// Shrink coefficient. Defaults to 0.5.
    pub sigma: f64,
}

impl Default for NelderMeadConfig {
    fn default() -> Self {
        Self {
            initial_step: 0.1,
            sd_tolerance: 1e-12,
            stall_iterations: 0,
            restarts: true,
            alpha: 1.0,
            gamma: 2.0,
            rho: 0.5,
            sigma: 0.5,
        }
    }
}

/// Validated Nelder–Mead parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct NelderMeadParams(NelderMeadConfig);

impl OptimizerConfig for NelderMeadConfig {
    type Params = NelderMeadParams;

    /// Validates the coefficients (argmin's ranges: `alpha > 0`, `gamma > 1`,
    /// `0 < rho <= 0.5`, `0 < sigma < 1`) and the step.
    fn check(&self) -> Result<NelderMeadParams, AlgoError> {
        check_range("initial_step", self.initial_step, 1e-12, 1.0)?;
        check_range("sd_tolerance", self.sd_tolerance, 0.0, f64::MAX)?;
        check_range("alpha", self.alpha, 1e-12, f64::MAX)?;
        check_range("gamma", self.gamma, 1.0 + 1e-12, f64::MAX)?;
        check_range("rho", self.rho, 1e-12, 0.5)?;
        check_range("sigma", self.sigma, 1e-12, 1.0 - 1e-12)?;
        Ok(NelderMeadParams(self.clone()))
    }

    fn build(params: NelderMeadParams) -> Box<dyn Optimizer> {
        Box::new(NelderMead::new(params))
    }
}

type NmState = IterState<Vec<f64>, (), (), (), (), f64>;

/// Nelder–Mead with restarts.
pub struct NelderMead {
    params: NelderMeadParams,
    seeds: Vec<Vec<f64>>,
    stall_limit: usize,
    state: NmRun,
}

/// What changes between iterations (all of a checkpoint): argmin's solver and state
/// (serialisable through argmin's `serde1` feature) and the restart bookkeeping.
#[derive(Serialize, Deserialize)]
struct NmRun {
    /// The current simplex; `None` between a convergence and the restart.
    solver: Option<(ArgminNm<Vec<f64>, f64>, NmState)>,
    /// Best cost of the current simplex.
    best: f64,
    /// Iterations since `best` improved.
    since_best: usize,
    /// Cost evaluations as counted by argmin.
    argmin_count: u64,
}

impl NelderMead {
    /// A Nelder–Mead with validated parameters.
    pub fn new(params: NelderMeadParams) -> Self {
        Self {
            params,
            seeds: Vec::new(),
            stall_limit: 0,
            state: NmRun {
                solver: None,
                best: f64::INFINITY,
                since_best: 0,
                argmin_count: 0,
            },
        }
    }

    /// Cost evaluations as counted by argmin (for cross-checking the framework's count).
    pub fn argmin_cost_count(&self) -> u64 {
        self.state.argmin_count
    }

    fn simplex(&self, x0: Vec<f64>, bounds: &[Bounds]) -> Vec<Vec<f64>> {
        let mut simplex = vec![x0.clone()];
        for (j, b) in bounds.iter().enumerate() {
            let mut v = x0.clone();
            let h = self.params.0.initial_step * b.width().max(1e-12);
            v[j] = if v[j] + h <= b.upper {
                v[j] + h
            } else {
                v[j] - h
            };
            simplex.push(v);
        }
        simplex
    }

    fn start(&mut self, ctx: &mut Context<'_, '_>, x0: Vec<f64>) -> Result<(), Stop> {
        let p = &self.params.0;
        let simplex = self.simplex(x0, ctx.eval.bounds());
        let mut solver = ArgminNm::new(simplex)
            .with_sd_tolerance(p.sd_tolerance)
            .and_then(|s| s.with_alpha(p.alpha))
            .and_then(|s| s.with_gamma(p.gamma))
            .and_then(|s| s.with_rho(p.rho))
            .and_then(|s| s.with_sigma(p.sigma))
            .map_err(|e| Stop::Optimizer(e.to_string()))?;
        let (state, n) = with_argmin(ctx, None, |problem| {
            solver.init(problem, NmState::new()).map(|(s, _)| s)
        })?;
        self.state = NmRun {
            solver: Some((solver, state)),
            best: f64::INFINITY,
            since_best: 0,
            argmin_count: self.state.argmin_count + n,
        };
        Ok(())
    }
}

impl Optimizer for NelderMead {
    fn name(&self) -> &str {
        "nelder-mead"
    }

    fn prepare(&mut self, bounds: &[Bounds], _horizon: crate::Horizon) -> Result<(), AlgoError> {
        self.stall_limit = match self.params.0.stall_iterations {
            0 => 100 + 20 * bounds.len(),
            n => n,
        };
        Ok(())
    }

    fn init(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        self.state.solver = None;
        let bounds = ctx.eval.bounds().to_vec();
        let x0 = match self.seeds.first() {
            Some(s) => {
                let mut x = s.clone();
                x.resize(bounds.len(), 0.0);
                crate::solver::clamp_point(&mut x, &bounds);
                x
            }
            None => uniform_point(&bounds, ctx.rng),
        };
        self.start(ctx, x0)
    }

    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        if self.state.solver.is_none() {
            let x0 = uniform_point(ctx.eval.bounds(), ctx.rng);
            self.start(ctx, x0)?;
        }
        let (mut solver, state) = self.state.solver.take().expect("solver started above");
        let (mut state, n) = with_argmin(ctx, None, |problem| {
            solver.next_iter(problem, state).map(|(s, _)| s)
        })?;
        self.state.argmin_count += n;
        state.increment_iter();
        let cost = state.get_cost();
        if cost < self.state.best {
            self.state.best = cost;
            self.state.since_best = 0;
        } else {
            self.state.since_best += 1;
        }
        let converged = <ArgminNm<Vec<f64>, f64> as Solver<ArgminCost<'_, '_>, NmState>>::terminate(
            &mut solver,
            &state,
        )
        .terminated() || self.state.since_best >= self.stall_limit;
        if converged {
            if !self.params.0.restarts {
                return Ok(StepStatus::Converged);
            }
            // Leave the solver empty: the next step restarts.
            return Ok(StepStatus::Continue);
        }
        self.state.solver = Some((solver, state));
        Ok(StepStatus::Continue)
    }

    state_in_field!(state);
}
