//! Particle swarm optimisation (argmin's `ParticleSwarm`).
//!
//! argmin's PSO clamps positions to the box after every move. The swarm's own generator is
//! seeded from the run's generator, so a seed fixes the whole run. Given initial points
//! replace the first random particles.
//!
//! ## References
//! - J. Kennedy, R. Eberhart (1995). Particle swarm optimization. *Proc. ICNN'95*,
//!   1942–1948. doi:10.1109/ICNN.1995.488968
//! - M. Zambrano-Bigiarini, M. Clerc, R. Rojas (2013). Standard Particle Swarm
//!   Optimisation 2011 at CEC-2013. doi:10.1109/CEC.2013.6557848 (the default factors).

use argmin::core::{PopulationState, Solver, State};
use argmin::solver::particleswarm::{Particle, ParticleSwarm};
use rand::{Rng as _, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::core::error::{AlgoError, Stop};
use crate::core::optimizer::{Context, IterationCost, Optimizer, StepStatus};
use crate::core::rng::Rng;
use crate::solver::argmin_adapter::with_argmin;
use crate::solver::{check_count, check_range, initial_population, OptimizerConfig};

/// PSO parameters as written in a config file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PsoConfig {
    /// Number of particles. Defaults to 40.
    pub population: usize,
    /// Inertia weight. Defaults to 1/(2 ln 2) ≈ 0.721.
    pub inertia: f64,
    /// Cognitive (own best) factor. Defaults to 0.5 + ln 2 ≈ 1.193.
    pub cognitive: f64,
    /// Social (swarm best) factor. Defaults to 0.5 + ln 2 ≈ 1.193.
    pub social: f64,
}

impl Default for PsoConfig {
    fn default() -> Self {
        Self {
            population: 40,
            inertia: 1.0 / (2.0 * 2f64.ln()),
            cognitive: 0.5 + 2f64.ln(),
            social: 0.5 + 2f64.ln(),
        }
    }
}

/// Validated PSO parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct PsoParams(PsoConfig);

impl OptimizerConfig for PsoConfig {
    type Params = PsoParams;

    /// Validates: at least 2 particles, factors finite and non-negative.
    fn check(&self) -> Result<PsoParams, AlgoError> {
        check_count("population", self.population, 2)?;
        check_range("inertia", self.inertia, 0.0, 10.0)?;
        check_range("cognitive", self.cognitive, 0.0, 10.0)?;
        check_range("social", self.social, 0.0, 10.0)?;
        Ok(PsoParams(self.clone()))
    }

    fn build(params: PsoParams) -> Box<dyn Optimizer> {
        Box::new(Pso::new(params))
    }
}

type PsoState = PopulationState<Particle<Vec<f64>, f64>, f64>;
type Swarm = ParticleSwarm<Vec<f64>, f64, Rng>;

/// Particle swarm optimisation.
pub struct Pso {
    params: PsoParams,
    seeds: Vec<Vec<f64>>,
    solver: Option<(Swarm, PsoState)>,
}

impl Pso {
    /// A PSO with validated parameters.
    pub fn new(params: PsoParams) -> Self {
        Self {
            params,
            seeds: Vec::new(),
            solver: None,
        }
    }
}

impl Optimizer for Pso {
    fn name(&self) -> &str {
        "pso"
    }

    fn evaluations_per_iteration(&self, _dim: Option<usize>) -> Option<IterationCost> {
        IterationCost::new(self.params.0.population, "population")
    }

    fn init(&mut self, ctx: &mut Context<'_, '_>) -> Result<(), Stop> {
        let p = &self.params.0;
        let bounds = ctx.eval.bounds().to_vec();
        let lower: Vec<f64> = bounds.iter().map(|b| b.lower).collect();
        let upper: Vec<f64> = bounds.iter().map(|b| b.upper).collect();
        let swarm_rng = Rng::seed_from_u64(ctx.rng.random());
        let mut solver = ParticleSwarm::new((lower, upper), p.population)
            .with_rng_generator(swarm_rng)
            .with_inertia_factor(p.inertia)
            .and_then(|s| s.with_cognitive_factor(p.cognitive))
            .and_then(|s| s.with_social_factor(p.social))
            .map_err(|e| Stop::Optimizer(e.to_string()))?;
        let mut state = PsoState::new();
        if !self.seeds.is_empty() {
            let positions = initial_population(p.population, &self.seeds, &bounds, ctx.rng);
            let costs = ctx.eval.evaluate_batch(&positions)?;
            let particles = positions
                .into_iter()
                .zip(costs)
                .map(|(x, c)| {
                    let v = bounds
                        .iter()
                        .map(|b| (2.0 * ctx.rng.random::<f64>() - 1.0) * b.width())
                        .collect();
                    Particle::new(x, c, v)
                })
                .collect();
            state = state.population(particles);
        }
        let (state, _) = with_argmin(ctx, None, |problem| {
            solver.init(problem, state).map(|(s, _)| s)
        })?;
        self.solver = Some((solver, state));
        Ok(())
    }

    fn step(&mut self, ctx: &mut Context<'_, '_>) -> Result<StepStatus, Stop> {
        let (mut solver, state) = self.solver.take().expect("init runs before step");
        let (mut state, _) = with_argmin(ctx, None, |problem| {
            solver.next_iter(problem, state).map(|(s, _)| s)
        })?;
        state.increment_iter();
        self.solver = Some((solver, state));
        Ok(StepStatus::Continue)
    }

    state_in_field!(solver);
}
