//! Whale Optimization Algorithm (WOA), a faithful port of Mirjalili's reference `WOA.m`.
//!
//! ## What follows the reference code rather than the paper
//! The paper (Eqs. 2.1–2.8) writes `A` and `C` as vectors; the reference code, which
//! produced the paper's results, uses per whale and per iteration:
//! - scalar `A = 2·a·r1 − a` and `C = 2·r2` (one `r1`, `r2` per whale), and the
//!   exploration test `|A| >= 1` on that scalar;
//! - one `p ~ U(0,1)` per whale choosing between encircling/searching and the spiral;
//! - in the search phase, a **random whale drawn anew for every dimension**;
//! - spiral constant `b = 1` and `l = (a2 − 1)·rand + 1` with `a2` decreasing linearly
//!   from −1 to −2 (so `l ∈ [a2, 1]`, not `[−1, 1]` as in the paper);
//! - `a = 2 − 2t/T` decreasing linearly from 2 to 0 over the `T` iterations;
//! - positions are clamped to the bounds at the start of each iteration, just before
//!   evaluation;
//! - positions are updated **in place**, so a random whale may already have moved in this
//!   iteration;
//! - the leader is replaced on **strict** improvement only, scanning whales in order;
//!   the leader starts at the origin with score `+inf`.
//!
//! One iteration evaluates the whole population, so `T` iterations cost `T·N`
//! evaluations; the final move is never evaluated (as in the reference). Random numbers
//! are drawn in the reference's order: `r1`, `r2`, `l`, `p`, then per dimension the
//! random whale's index.
//!
//! [`WoaVariant::PerDimension`] is the paper's vector form (`A`, `C` drawn per dimension
//! and the `|A| >= 1` test per dimension); it is an option, not the default.
//!
//! ## References
//! - S. Mirjalili, A. Lewis (2016). The Whale Optimization Algorithm. *Advances in
//!   Engineering Software* 95, 51–67. doi:10.1016/j.advengsoft.2016.01.008
//! - S. Mirjalili, `WOA.m` (reference MATLAB code distributed with the paper).

use rand::Rng as _;
use serde::{Deserialize, Serialize};

use crate::core::budget::Horizon;
use crate::core::error::{AlgoError, Stop};
use crate::core::optimizer::{Context, IterationCost, Optimizer, StepStatus};
use crate::core::problem::Bounds;
use crate::solver::constraints::{better, evaluate_fitness, fit_length};
use crate::solver::{check_count, check_range, clamp_point, initial_population, OptimizerConfig};

/// Which form of the update to use.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WoaVariant {
    /// Mirjalili's reference code: scalar `A`, `C` per whale (default).
    #[default]
    Reference,
    /// The paper's vector form: `A`, `C` per dimension.
    PerDimension,
}

/// WOA parameters as written in a config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WoaConfig {
    /// Number of whales. Defaults to 30.
    pub population: usize,
    /// Update form. Defaults to `reference`.
    pub variant: WoaVariant,
    /// Spiral shape constant `b`. Defaults to 1 (as in the reference code).
    pub spiral_b: f64,
}

impl Default for WoaConfig {
    fn default() -> Self {
        Self {
            population: 30,
            variant: WoaVariant::Reference,
            spiral_b: 1.0,
        }
    }
}

/// Validated WOA parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct WoaParams {
    population: usize,
    variant: WoaVariant,
    spiral_b: f64,
}

impl OptimizerConfig for WoaConfig {
    type Params = WoaParams;

    /// Validates: at least 2 whales (the search phase picks a random other whale),
    /// a finite `spiral_b`.
    fn check(&self) -> Result<WoaParams, AlgoError> {
        Ok(WoaParams {
            population: check_count("population", self.population, 2)?,
            variant: self.variant,
            spiral_b: check_range("spiral_b", self.spiral_b, -100.0, 100.0)?,
        })
    }

    fn build(params: WoaParams) -> Box<dyn Optimizer> {
        Box::new(Woa::new(params))
    }
}

/// The Whale Optimization Algorithm.
pub struct Woa {
    params: WoaParams,
    seeds: Vec<Vec<f64>>,
    state: WoaState,
    max_iter: u64,
}

/// What changes from one WOA iteration to the next (all of a checkpoint).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
struct WoaState {
    positions: Vec<Vec<f64>>,
    fitness: Vec<f64>,
    leader_pos: Vec<f64>,
    leader_score: f64,
    /// Iterations done.
    t: u64,
    /// Total constraint violation of each whale (0 unconstrained; absent in checkpoints
    /// of earlier versions).
    #[serde(default)]
    violation: Vec<f64>,
    /// The leader's violation (0 unconstrained).
    #[serde(default)]
    leader_violation: f64,
}

impl Woa {
    /// A WOA with validated parameters.
    pub fn new(params: WoaParams) -> Self {
        Self {
            params,
            seeds: Vec::new(),
            state: WoaState {
                leader_score: f64::INFINITY,
                ..WoaState::default()
            },
            max_iter: 0,
        }
    }

    /// Current leader (best whale) and its score.
    pub fn leader(&self) -> (&[f64], f64) {
        (&self.state.leader_pos, self.state.leader_score)
    }

    fn evaluate_and_lead(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let bounds = ctx.eval.bounds().to_vec();
        let s = &mut self.state;
        for x in &mut s.positions {
            clamp_point(x, &bounds);
        }
        fit_length(&mut s.violation, s.positions.len());
        let outcome = evaluate_fitness(ctx, &s.positions, &mut s.fitness, &mut s.violation);
        for ((x, &f), &v) in s.positions.iter().zip(&s.fitness).zip(&s.violation) {
            // Deb's feasibility rules; unconstrained, `f < leader_score`.
            if better(f, v, s.leader_score, s.leader_violation, 0.0) {
                s.leader_score = f;
                s.leader_violation = v;
                s.leader_pos.clone_from(x);
            }
        }
        outcome
    }

    fn move_whales(&mut self, ctx: &mut Context<'_, '_>) {
        let s = &mut self.state;
        let n = s.positions.len();
        let dim = s.leader_pos.len();
        let t = s.t as f64;
        let tmax = self.max_iter as f64;
        let a = 2.0 - t * (2.0 / tmax);
        let a2 = -1.0 + t * (-1.0 / tmax);
        let b = self.params.spiral_b;
        let rng = &mut *ctx.rng;
        for i in 0..n {
            let r1: f64 = rng.random();
            let r2: f64 = rng.random();
            let big_a = 2.0 * a * r1 - a;
            let big_c = 2.0 * r2;
            let l = (a2 - 1.0) * rng.random::<f64>() + 1.0;
            let p: f64 = rng.random();
            let spiral = (b * l).exp() * (l * 2.0 * std::f64::consts::PI).cos();
            for j in 0..dim {
                let x_ij = s.positions[i][j];
                let new = if p < 0.5 {
                    let (aj, cj) = match self.params.variant {
                        WoaVariant::Reference => (big_a, big_c),
                        WoaVariant::PerDimension => {
                            let r1: f64 = rng.random();
                            let r2: f64 = rng.random();
                            (2.0 * a * r1 - a, 2.0 * r2)
                        }
                    };
                    if aj.abs() >= 1.0 {
                        let k = ((n as f64) * rng.random::<f64>()).floor() as usize;
                        let x_rand = s.positions[k.min(n - 1)][j];
                        let d = (cj * x_rand - x_ij).abs();
                        x_rand - aj * d
                    } else {
                        let d = (cj * s.leader_pos[j] - x_ij).abs();
                        s.leader_pos[j] - aj * d
                    }
                } else {
                    let d = (s.leader_pos[j] - x_ij).abs();
                    d * spiral + s.leader_pos[j]
                };
                s.positions[i][j] = new;
            }
        }
    }
}

impl Optimizer for Woa {
    fn name(&self) -> &str {
        "woa"
    }

    /// Through the evaluator's rounding of the discrete coordinates.
    fn integer_variables(&self) -> bool {
        true
    }

    /// Deb's feasibility rules for the leader.
    fn constraints(&self) -> bool {
        true
    }

    fn evaluations_per_iteration(&self, _dim: Option<usize>) -> Option<IterationCost> {
        IterationCost::new(self.params.population, "population")
    }

    fn prepare(&mut self, _bounds: &[Bounds], horizon: Horizon) -> Result<(), AlgoError> {
        let n = self.params.population as u64;
        self.max_iter = horizon.iterations(n, 0).ok_or_else(|| {
            AlgoError::param(
                "budget",
                "woa decreases a from 2 to 0 over the run and needs budget.max_iterations or budget.max_evaluations",
            )
        })?;
        Ok(())
    }

    fn init(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let bounds = ctx.eval.bounds().to_vec();
        self.state = WoaState {
            positions: initial_population(self.params.population, &self.seeds, &bounds, ctx.rng),
            fitness: vec![f64::INFINITY; self.params.population],
            leader_pos: vec![0.0; bounds.len()],
            leader_score: f64::INFINITY,
            t: 0,
            violation: Vec::new(),
            // The start leader (the origin, never evaluated) loses to any evaluated whale
            // of a constrained cost, and to a finite cost as before without constraints.
            leader_violation: if ctx.eval.constraints() > 0 {
                f64::INFINITY
            } else {
                0.0
            },
        };
        Ok(())
    }

    fn can_rescore(&self) -> bool {
        true
    }

    /// The leader's score is the only cost WOA keeps.
    fn rescore(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let s = &mut self.state;
        if s.leader_score < f64::INFINITY || s.leader_violation < f64::INFINITY {
            let (mut f, mut v) = ([f64::INFINITY], [f64::INFINITY]);
            evaluate_fitness(ctx, std::slice::from_ref(&s.leader_pos), &mut f, &mut v)?;
            (s.leader_score, s.leader_violation) = (f[0], v[0]);
        }
        Ok(())
    }

    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        self.evaluate_and_lead(ctx)?;
        self.move_whales(ctx);
        self.state.t += 1;
        Ok(StepStatus::Continue)
    }

    state_in_field!(state);
}
