//! The registry: every optimiser and problem a config file can name.
//!
//! Adding an optimiser or a problem is one entry here (see CONTRIBUTING.md).

use serde::de::DeserializeOwned;
use tmdopt_algorithms::solver::{ga, neldermead, pso, random, sa, woa};
use tmdopt_algorithms::{AlgoError, Optimizer, Problem};
use tmdopt_problems::testfns::{self, TestFunction, TestFunctionConfig};

use crate::error::InputError;

/// A parameter table of a config section, without its `name`.
pub type Params = toml::Table;

/// An optimiser the registry can build.
pub struct OptimizerEntry {
    /// Name in configs.
    pub name: &'static str,
    /// One line for `tmdopt list`.
    pub summary: &'static str,
    build: fn(&Params) -> Result<Box<dyn Optimizer>, InputError>,
}

/// Deserialises `params` into `T`, naming the offending key as `section.key`.
pub fn parse_params<T: DeserializeOwned>(params: &Params, section: &str) -> Result<T, InputError> {
    let value = toml::Value::Table(params.clone());
    serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let msg = inner.message().trim().to_string();
        if path == "." || path.is_empty() {
            InputError::new(format!("{section}: {msg}"))
        } else {
            InputError::new(format!("{section}.{path}: {msg}"))
        }
    })
}

fn prefixed(section: &str, e: AlgoError) -> InputError {
    match e {
        AlgoError::InvalidParameter { field, message } if !field.starts_with("budget") => {
            InputError::new(format!("{section}.{field}: {message}"))
        }
        other => InputError::new(other.to_string()),
    }
}

macro_rules! optimizer_entry {
    ($name:literal, $summary:literal, $config:ty, $ctor:path) => {
        OptimizerEntry {
            name: $name,
            summary: $summary,
            build: |p| {
                let c: $config = parse_params(p, "optimizer")?;
                let params = c.check().map_err(|e| prefixed("optimizer", e))?;
                Ok(Box::new($ctor(params)))
            },
        }
    };
}

/// Every optimiser, in the order `tmdopt list` shows them.
pub fn optimizers() -> Vec<OptimizerEntry> {
    vec![
        optimizer_entry!(
            "woa",
            "whale optimization algorithm (Mirjalili's reference code)",
            woa::WoaConfig,
            woa::Woa::new
        ),
        optimizer_entry!(
            "ga",
            "real-coded genetic algorithm (tournament, SBX, polynomial mutation, elitism)",
            ga::GaConfig,
            ga::Ga::new
        ),
        optimizer_entry!(
            "nelder-mead",
            "Nelder-Mead simplex with random restarts (argmin)",
            neldermead::NelderMeadConfig,
            neldermead::NelderMead::new
        ),
        optimizer_entry!(
            "pso",
            "particle swarm optimisation (argmin)",
            pso::PsoConfig,
            pso::Pso::new
        ),
        optimizer_entry!(
            "sa",
            "simulated annealing (argmin)",
            sa::SaConfig,
            sa::Sa::new
        ),
        optimizer_entry!(
            "random",
            "uniform random search (baseline)",
            random::RandomConfig,
            random::RandomSearch::new
        ),
    ]
}

/// Builds the optimiser named `name` from its parameters.
pub fn build_optimizer(name: &str, params: &Params) -> Result<Box<dyn Optimizer>, InputError> {
    let all = optimizers();
    match all.iter().find(|e| e.name == name) {
        Some(e) => (e.build)(params),
        None => Err(InputError::new(format!(
            "optimizer.name: unknown optimiser \"{name}\"; known: {}",
            all.iter().map(|e| e.name).collect::<Vec<_>>().join(", ")
        ))),
    }
}

/// Every problem name with a one-line description.
pub fn problem_names() -> Vec<(String, String)> {
    let mut v = vec![(
        "bridge-tmd".to_string(),
        "TMD design for the vehicle-bridge model (SPEC.md)".to_string(),
    )];
    v.extend(testfns::names());
    v
}

/// Builds the problem named `name` from its parameters.
/// `seed` is the run's seed (a robust bridge problem draws its sample from it unless its
/// config gives `uncertainty.seed`).
pub fn build_problem(
    name: &str,
    params: &Params,
    seed: u64,
) -> Result<Box<dyn Problem>, InputError> {
    if name == "bridge-tmd" {
        let c: crate::simulate::BridgeTmdConfig = parse_params(params, "problem")?;
        return c.build_problem(seed);
    }
    if let Some((f, shifted)) = testfns::lookup(name) {
        let c: TestFunctionConfig = parse_params(params, "problem")?;
        return Ok(Box::new(TestFunction::build(f, shifted, &c)?));
    }
    let mut known: Vec<String> = testfns::Function::ALL
        .iter()
        .map(|f| f.id().to_string())
        .collect();
    known.push("shifted-f1..shifted-f13".into());
    Err(InputError::new(format!(
        "problem.name: unknown problem \"{name}\"; known: {} (and aliases; see `tmdopt list`)",
        known.join(", ")
    )))
}
