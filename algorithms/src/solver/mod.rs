//! The optimisers and their catalogue.
//!
//! Each optimiser is a module with a raw `...Config` (serde, `deny_unknown_fields`,
//! documented defaults) implementing [`OptimizerConfig`] — `check()` gives validated
//! parameters, `build()` the optimiser — and one entry in [`CATALOGUE`]. Everything
//! that lists, names or builds optimisers (the CLI's `list`, configs, "unknown name"
//! errors, the README table, the tests that loop over optimisers) reads the catalogue.
//!
//! ```
//! use tmdopt_algorithms::solver;
//! let entry = solver::find("WOA").unwrap(); // names are case-insensitive
//! assert_eq!(entry.name, "woa");
//! let woa = entry.build(&serde_json::json!({"population": 20})).unwrap();
//! assert_eq!(woa.name(), "woa");
//! let e = entry.build(&serde_json::json!({"population": 0})).err().unwrap();
//! assert_eq!(e.to_string(), "population: must be at least 2, got 0");
//! ```

/// The checkpoint methods of an optimiser whose whole state between iterations is the
/// serialisable field `$field`, and whose initial points go to the field `seeds`.
macro_rules! state_in_field {
    ($field:ident) => {
        fn set_initial_points(&mut self, points: Vec<Vec<f64>>) {
            self.seeds = points;
        }

        fn save_state(&self) -> Result<$crate::OptimizerState, $crate::AlgoError> {
            $crate::OptimizerState::encode(&self.$field)
        }

        fn load_state(&mut self, state: &$crate::OptimizerState) -> Result<(), $crate::AlgoError> {
            self.$field = state.decode(self.name())?;
            Ok(())
        }
    };
}

/// `can_rescore` and `rescore` of an optimiser whose selection compares its whole
/// population: the population of the state field `$field` (`pop`, `cost`, `evaluated`)
/// is re-evaluated on the changed objective (nothing before its first evaluation). GA,
/// DE and L-SHADE.
macro_rules! rescore_whole_population {
    ($field:ident) => {
        fn can_rescore(&self) -> bool {
            true
        }

        fn rescore(
            &mut self,
            ctx: &mut $crate::core::optimizer::Context<'_, '_>,
        ) -> Result<(), $crate::Stop> {
            let s = &mut self.$field;
            $crate::solver::rescore_population(
                ctx,
                &s.pop,
                &mut s.cost,
                &mut s.violation,
                s.evaluated,
            )
        }
    };
}

pub mod argmin_adapter;
pub mod cmaes;
pub mod constraints;
pub mod de;
pub mod ga;
pub mod lshade;
pub mod neldermead;
pub mod nsga2;
pub mod pso;
pub mod random;
pub mod sa;
pub mod woa;

/// An evaluation budget of `evaluations` (the solver tests' budget).
#[cfg(test)]
pub(crate) fn test_budget(evaluations: u64) -> crate::BudgetLimits {
    crate::Budget {
        max_evaluations: Some(evaluations),
        ..Default::default()
    }
    .check()
    .unwrap()
}

#[cfg(test)]
mod constraint_tests;
#[cfg(test)]
mod integer_tests;

use rand::Rng as _;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::core::error::AlgoError;
use crate::core::error::Stop;
use crate::core::optimizer::{Context, Optimizer};
use crate::core::problem::Bounds;
use crate::core::rng::Rng;

/// An optimiser's parameters as written in a config file (linfa's raw → checked → built).
///
/// `Default` is the documented default of every parameter; an empty section means it.
pub trait OptimizerConfig: Default + Serialize + DeserializeOwned {
    /// Validated parameters: the only way to build the optimiser.
    type Params;
    /// Validates; errors name the field relative to the section (`population`).
    fn check(&self) -> Result<Self::Params, AlgoError>;
    /// The optimiser, from validated parameters.
    fn build(params: Self::Params) -> Box<dyn Optimizer>;
}

/// One optimiser of the catalogue.
#[derive(Debug, Clone, Copy)]
pub struct OptimizerEntry {
    /// Name in configs and outputs (lower case).
    pub name: &'static str,
    /// Other accepted names.
    pub aliases: &'static [&'static str],
    /// One line for `tmdopt list` and the README.
    pub summary: &'static str,
    /// Whether `--checkpoint` / `--resume` work (bit-exact resume).
    pub checkpoints: bool,
    build: fn(&serde_json::Value) -> Result<Box<dyn Optimizer>, AlgoError>,
    defaults: fn() -> serde_json::Value,
}

impl OptimizerEntry {
    /// An entry for the optimiser configured by `C`.
    pub const fn new<C: OptimizerConfig>(
        name: &'static str,
        aliases: &'static [&'static str],
        summary: &'static str,
        checkpoints: bool,
    ) -> Self {
        Self {
            name,
            aliases,
            summary,
            checkpoints,
            build: build_from::<C>,
            defaults: defaults_of::<C>,
        }
    }

    /// Builds the optimiser from its parameter table (without `name`); errors name the
    /// field relative to the table.
    pub fn build(&self, params: &serde_json::Value) -> Result<Box<dyn Optimizer>, AlgoError> {
        (self.build)(params)
    }

    /// Every parameter with its default value.
    pub fn defaults(&self) -> serde_json::Value {
        (self.defaults)()
    }

    /// Whether `name` names this entry (case-insensitive, aliases included).
    pub fn is_named(&self, name: &str) -> bool {
        self.name.eq_ignore_ascii_case(name)
            || self.aliases.iter().any(|a| a.eq_ignore_ascii_case(name))
    }
}

/// Deserialises a parameter table into `T`, naming the offending key relative to the
/// table (serde's own message otherwise: unknown field, wrong type).
pub fn params_from<T: DeserializeOwned>(params: &serde_json::Value) -> Result<T, AlgoError> {
    serde_path_to_error::deserialize(params).map_err(|e| {
        let path = e.path().to_string();
        let message = e.into_inner().to_string();
        AlgoError::param(if path == "." { String::new() } else { path }, message)
    })
}

fn build_from<C: OptimizerConfig>(
    params: &serde_json::Value,
) -> Result<Box<dyn Optimizer>, AlgoError> {
    let config: C = params_from(params)?;
    Ok(C::build(config.check()?))
}

fn defaults_of<C: OptimizerConfig>() -> serde_json::Value {
    serde_json::to_value(C::default()).unwrap_or_default()
}

/// Every optimiser, in the order `tmdopt list` shows them. A new optimiser is its module
/// and one line here.
pub static CATALOGUE: &[OptimizerEntry] = &[
    OptimizerEntry::new::<woa::WoaConfig>(
        "woa",
        &[],
        "whale optimization algorithm (Mirjalili's reference code)",
        true,
    ),
    OptimizerEntry::new::<ga::GaConfig>(
        "ga",
        &[],
        "real-coded genetic algorithm (tournament, SBX, polynomial mutation, elitism)",
        true,
    ),
    OptimizerEntry::new::<neldermead::NelderMeadConfig>(
        "nelder-mead",
        &["nm", "neldermead"],
        "Nelder-Mead simplex with random restarts (argmin)",
        true,
    ),
    OptimizerEntry::new::<pso::PsoConfig>("pso", &[], "particle swarm optimisation (argmin)", true),
    OptimizerEntry::new::<sa::SaConfig>("sa", &[], "simulated annealing (argmin)", true),
    OptimizerEntry::new::<random::RandomConfig>(
        "random",
        &["random-search"],
        "uniform random search (baseline)",
        true,
    ),
    OptimizerEntry::new::<cmaes::CmaEsConfig>(
        "cma-es",
        &["cmaes", "cma"],
        "CMA-ES (Hansen's tutorial, active weights, pycma's bound transform) with IPOP/BIPOP restarts",
        true,
    ),
    OptimizerEntry::new::<de::DeConfig>(
        "de",
        &["differential-evolution"],
        "differential evolution (rand/1, best/1, current-to-pbest/1 with JADE's archive and adaptation)",
        true,
    ),
    OptimizerEntry::new::<lshade::LshadeConfig>(
        "lshade",
        &["l-shade"],
        "L-SHADE: success-history adaptive DE with linear population size reduction (needs max_evaluations)",
        true,
    ),
    OptimizerEntry::new::<nsga2::Nsga2Config>(
        "nsga2",
        &["nsga-ii", "nsga-2"],
        "NSGA-II for several objectives and constraints (non-dominated sorting, crowding, SBX, polynomial mutation)",
        true,
    ),
];

/// The catalogue entry called `name` (case-insensitive, aliases included).
pub fn find(name: &str) -> Option<&'static OptimizerEntry> {
    CATALOGUE.iter().find(|e| e.is_named(name))
}

/// The catalogue's names, comma-separated, for "unknown name; known: …" messages.
pub fn known_names() -> String {
    CATALOGUE
        .iter()
        .map(|e| e.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A point drawn uniformly in the box.
pub(crate) fn uniform_point(bounds: &[Bounds], rng: &mut Rng) -> Vec<f64> {
    bounds
        .iter()
        .map(|b| b.lower + rng.random::<f64>() * b.width())
        .collect()
}

/// Clamps every coordinate into its bounds.
pub(crate) fn clamp_point(x: &mut [f64], bounds: &[Bounds]) {
    for (v, b) in x.iter_mut().zip(bounds) {
        *v = if v.is_nan() { b.lower } else { b.clamp(*v) };
    }
}

/// The initial population: the given points first (clamped), then uniform ones.
pub(crate) fn initial_population(
    n: usize,
    seeds: &[Vec<f64>],
    bounds: &[Bounds],
    rng: &mut Rng,
) -> Vec<Vec<f64>> {
    let mut pop: Vec<Vec<f64>> = seeds
        .iter()
        .take(n)
        .map(|s| {
            let mut x = s.clone();
            x.resize(bounds.len(), 0.0);
            clamp_point(&mut x, bounds);
            x
        })
        .collect();
    while pop.len() < n {
        pop.push(uniform_point(bounds, rng));
    }
    pop
}

/// The population methods' shared bookkeeping (GA, DE, L-SHADE): the first step only
/// evaluates the initial population (costs and total violations, [`constraints`]).
/// Returns `true` when it did (the step is over).
pub(crate) fn evaluate_initial(
    ctx: &mut Context<'_, '_>,
    pop: &[Vec<f64>],
    cost: &mut [f64],
    violation: &mut Vec<f64>,
    evaluated: &mut bool,
) -> Result<bool, Stop> {
    if *evaluated {
        return Ok(false);
    }
    constraints::fit_length(violation, pop.len());
    constraints::evaluate_fitness(ctx, pop, cost, violation)?;
    *evaluated = true;
    Ok(true)
}

/// Re-evaluates a kept population on a changed objective (nothing before its first
/// evaluation): the `rescore` of GA, DE and L-SHADE.
pub(crate) fn rescore_population(
    ctx: &mut Context<'_, '_>,
    pop: &[Vec<f64>],
    cost: &mut [f64],
    violation: &mut Vec<f64>,
    evaluated: bool,
) -> Result<(), Stop> {
    if evaluated {
        constraints::fit_length(violation, pop.len());
        constraints::evaluate_fitness(ctx, pop, cost, violation)?;
    }
    Ok(())
}

/// Validation helper: `value >= min` for a count parameter.
pub(crate) fn check_count(
    field: &str,
    value: usize,
    min: usize,
) -> Result<usize, crate::AlgoError> {
    check_count_in(field, value, min, MAX_COUNT)
}

/// Validation helper: a count in `min..=max`.
pub(crate) fn check_count_in(
    field: &str,
    value: usize,
    min: usize,
    max: usize,
) -> Result<usize, crate::AlgoError> {
    if value < min {
        return Err(crate::AlgoError::param(
            field,
            format!("must be at least {min}, got {value}"),
        ));
    }
    if value > max {
        return Err(crate::AlgoError::param(
            field,
            format!("must be at most {max}, got {value}"),
        ));
    }
    Ok(value)
}

/// The largest count a parameter may have (population, memory slots, restarts): beyond
/// it a config is a typo, and its allocation would abort the process.
pub const MAX_COUNT: usize = 100_000_000;

/// Validation helper: a finite number in `[lo, hi]`.
pub(crate) fn check_range(
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<f64, crate::AlgoError> {
    if !value.is_finite() || value < lo || value > hi {
        return Err(crate::AlgoError::param(
            field,
            format!("must be a finite number in [{lo}, {hi}], got {value}"),
        ));
    }
    Ok(value)
}

#[cfg(test)]
mod tests;
