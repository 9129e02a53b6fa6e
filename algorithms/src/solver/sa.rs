//! Simulated annealing (argmin's `SimulatedAnnealing`).
//!
//! - Start: `probe` uniform points are evaluated; the best (or the first initial point
//!   given) is the start, and unless `initial_temperature` is set, the standard deviation
//!   of the probe costs is the initial temperature `T0` (so the method is scale-free).
//! - Moves: Gaussian, standard deviation `step · range · sqrt(T/T0)` per variable,
//!   reflected into the box.
//! - Acceptance (argmin): better always; worse with probability `1/(1 + exp(Δ/T))`.
//! - Cooling: `T_k = T0 · x^k` with `x` chosen so that `T` reaches
//!   `final_temperature_ratio · T0` at the end of the budget (this needs an evaluation or
//!   iteration limit); or argmin's `boltzmann` / `fast` schedules.
//! - Reannealing to `T0` after `reanneal_best` iterations without a new best (0 = never).
//!
//! ## References
//! - S. Kirkpatrick, C. D. Gelatt, M. P. Vecchi (1983). Optimization by simulated
//!   annealing. *Science* 220(4598), 671–680. doi:10.1126/science.220.4598.671

use argmin::core::{IterState, Solver, State};
use argmin::solver::simulatedannealing::{SATempFunc, SimulatedAnnealing};
use rand::{Rng as _, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::core::budget::Horizon;
use crate::core::error::{AlgoError, Stop};
use crate::core::optimizer::{Context, Optimizer, StepStatus};
use crate::core::problem::Bounds;
use crate::core::rng::Rng;
use crate::solver::argmin_adapter::with_argmin;
use crate::solver::{check_count, check_range, clamp_point, uniform_point, OptimizerConfig};

/// Cooling schedule.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Cooling {
    /// Geometric cooling fitted to the budget (default).
    #[default]
    Exponential,
    /// `T0 / ln(k)`.
    Boltzmann,
    /// `T0 / k`.
    Fast,
}

/// SA parameters as written in a config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SaConfig {
    /// Initial temperature; unset means estimated from the probe. Defaults to unset.
    pub initial_temperature: Option<f64>,
    /// Uniform points evaluated at the start. Defaults to 20.
    pub probe: usize,
    /// Move size at `T0` as a fraction of each range. Defaults to 0.2.
    pub step: f64,
    /// Cooling schedule. Defaults to `exponential`.
    pub cooling: Cooling,
    /// `T_end / T0` for exponential cooling. Defaults to 1e-8.
    pub final_temperature_ratio: f64,
    /// Reanneal after this many iterations without a new best; 0 = never. Defaults to 0.
    pub reanneal_best: u64,
}

impl Default for SaConfig {
    fn default() -> Self {
        Self {
            initial_temperature: None,
            probe: 20,
            step: 0.2,
            cooling: Cooling::Exponential,
            final_temperature_ratio: 1e-8,
            reanneal_best: 0,
        }
    }
}

/// Validated SA parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct SaParams(SaConfig);

impl OptimizerConfig for SaConfig {
    type Params = SaParams;

    /// Validates ranges: `probe >= 1` (or an explicit temperature), `0 < step <= 1`,
    /// `0 < final_temperature_ratio < 1`, a positive temperature.
    fn check(&self) -> Result<SaParams, AlgoError> {
        if let Some(t) = self.initial_temperature {
            check_range("initial_temperature", t, f64::MIN_POSITIVE, f64::MAX)?;
        } else {
            check_count("probe", self.probe, 1)?;
        }
        check_range("step", self.step, 1e-12, 1.0)?;
        check_range(
            "final_temperature_ratio",
            self.final_temperature_ratio,
            1e-300,
            1.0 - 1e-12,
        )?;
        Ok(SaParams(self.clone()))
    }

    fn build(params: SaParams) -> Box<dyn Optimizer> {
        Box::new(Sa::new(params))
    }
}

type SaState = IterState<Vec<f64>, (), (), (), (), f64>;

/// Simulated annealing.
pub struct Sa {
    params: SaParams,
    seeds: Vec<Vec<f64>>,
    /// Geometric cooling factor fitted to the budget (from `prepare`).
    factor: f64,
    state: SaRun,
}

/// What changes between iterations (all of a checkpoint): the initial temperature found
/// by the probe, argmin's solver (with its generator) and state (argmin's `serde1`).
#[derive(Serialize, Deserialize)]
struct SaRun {
    t0: f64,
    solver: Option<(SimulatedAnnealing<f64, Rng>, SaState)>,
}

impl Sa {
    /// An SA with validated parameters.
    pub fn new(params: SaParams) -> Self {
        Self {
            params,
            seeds: Vec::new(),
            factor: 1.0,
            state: SaRun {
                t0: 1.0,
                solver: None,
            },
        }
    }
}

impl Optimizer for Sa {
    fn name(&self) -> &str {
        "sa"
    }

    fn prepare(&mut self, _bounds: &[Bounds], horizon: Horizon) -> Result<(), AlgoError> {
        let p = &self.params.0;
        if p.cooling == Cooling::Exponential {
            let probe = if p.initial_temperature.is_some() {
                0
            } else {
                p.probe as u64
            };
            let n = horizon.iterations(1, probe).ok_or_else(|| {
                AlgoError::param(
                    "budget",
                    "sa's exponential cooling is fitted to the budget and needs budget.max_iterations or budget.max_evaluations (or set cooling = \"boltzmann\")",
                )
            })?;
            self.factor = p.final_temperature_ratio.powf(1.0 / n.max(1) as f64);
        }
        Ok(())
    }

    fn init(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let p = self.params.0.clone();
        let bounds = ctx.eval.bounds().to_vec();
        let mut start = None;
        let t0 = match p.initial_temperature {
            Some(t) => t,
            None => {
                let xs: Vec<Vec<f64>> = (0..p.probe)
                    .map(|_| uniform_point(&bounds, ctx.rng))
                    .collect();
                let costs = ctx.eval.evaluate_batch(&xs)?;
                let finite: Vec<f64> = costs.iter().copied().filter(|c| c.is_finite()).collect();
                let (i_best, _) =
                    costs
                        .iter()
                        .enumerate()
                        .fold(
                            (0, f64::INFINITY),
                            |acc, (i, &c)| if c < acc.1 { (i, c) } else { acc },
                        );
                start = Some((xs[i_best].clone(), costs[i_best]));
                let n = finite.len() as f64;
                let mean = finite.iter().sum::<f64>() / n.max(1.0);
                let sd = (finite.iter().map(|c| (c - mean).powi(2)).sum::<f64>()
                    / (n - 1.0).max(1.0))
                .sqrt();
                if sd.is_finite() && sd > 0.0 {
                    sd
                } else {
                    1.0
                }
            }
        };
        self.state.t0 = t0;
        let (x0, c0) = match self.seeds.first() {
            Some(s) => {
                let mut x = s.clone();
                x.resize(bounds.len(), 0.0);
                clamp_point(&mut x, &bounds);
                (x, f64::INFINITY)
            }
            None => start.unwrap_or_else(|| (uniform_point(&bounds, ctx.rng), f64::INFINITY)),
        };
        let temp_func = match p.cooling {
            Cooling::Exponential => SATempFunc::Exponential(self.factor),
            Cooling::Boltzmann => SATempFunc::Boltzmann,
            Cooling::Fast => SATempFunc::TemperatureFast,
        };
        let mut solver = SimulatedAnnealing::new_with_rng(t0, Rng::seed_from_u64(ctx.rng.random()))
            .map_err(|e| Stop::Optimizer(e.to_string()))?
            .with_temp_func(temp_func);
        if p.reanneal_best > 0 {
            solver = solver.with_reannealing_best(p.reanneal_best);
        }
        let state = SaState::new().param(x0).cost(c0);
        let (state, _) = with_argmin(ctx, Some((t0, p.step)), |problem| {
            solver.init(problem, state).map(|(s, _)| s)
        })?;
        self.state.solver = Some((solver, state));
        Ok(())
    }

    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        let (mut solver, state) = self.state.solver.take().expect("init runs before step");
        let (mut state, _) =
            with_argmin(ctx, Some((self.state.t0, self.params.0.step)), |problem| {
                solver.next_iter(problem, state).map(|(s, _)| s)
            })?;
        state.update();
        state.increment_iter();
        self.state.solver = Some((solver, state));
        Ok(StepStatus::Continue)
    }

    state_in_field!(state);
}
