//! Names → optimisers and problems, through the catalogues of the library crates
//! ([`tmdopt_algorithms::solver::CATALOGUE`], [`tmdopt_problems::catalogue`]).
//!
//! The application adds only what a library must not do: TOML tables to parameter
//! values, the section name in front of field paths (`optimizer[1].population`), and
//! file access for problems that name data files ([`DiskFiles`]).

use std::path::Path;

use tmdopt_algorithms::{solver, BudgetLimits, Optimizer, Problem};
use tmdopt_problems::catalogue::{self, BuildContext, Files};

use crate::error::InputError;

/// A parameter table of a config section, without its `name`.
pub type Params = toml::Table;

/// [`Files`] on the local file system, relative to the working directory.
#[derive(Debug, Clone, Copy, Default)]
pub struct DiskFiles;

impl Files for DiskFiles {
    fn read_text(&self, path: &Path) -> Result<String, String> {
        std::fs::read_to_string(path).map_err(|e| crate::error::io_message(&e))
    }
}

fn to_json(params: &Params, section: &str) -> Result<serde_json::Value, InputError> {
    // JSON has no NaN or infinity: TOML's `nan` and `inf` would arrive as null ("invalid
    // type: null, expected f64"). Name them here.
    for (k, v) in params {
        if let Some((path, x)) = non_finite(v, k) {
            return Err(InputError::new(format!(
                "{section}.{path}: not a finite number ({x})"
            )));
        }
    }
    serde_json::to_value(params)
        .map_err(|e| InputError::new(format!("{section}: not a parameter table: {e}")))
}

/// The first non-finite float in `v` (at `path`) and its path: `speed`, `tmd[1].mass`.
fn non_finite(v: &toml::Value, path: &str) -> Option<(String, f64)> {
    match v {
        toml::Value::Float(x) if !x.is_finite() => Some((path.to_string(), *x)),
        toml::Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, x)| non_finite(x, &format!("{path}[{i}]"))),
        toml::Value::Table(t) => t
            .iter()
            .find_map(|(k, x)| non_finite(x, &format!("{path}.{k}"))),
        _ => None,
    }
}

/// Builds the optimiser named `name` from its parameters; `section` (`optimizer`,
/// `optimizer[1]`) is put in front of field paths in errors.
pub fn build_optimizer(
    name: &str,
    params: &Params,
    section: &str,
) -> Result<Box<dyn Optimizer>, InputError> {
    let entry = solver::find(name).ok_or_else(|| {
        InputError::new(format!(
            "{section}.name: unknown optimiser \"{name}\"; known: {}",
            solver::known_names()
        ))
    })?;
    entry
        .build(&to_json(params, section)?)
        .map_err(|e| InputError::new(e.under(section).to_string()))
}

/// The `population` an optimiser's table gives (negative as 0).
fn given_population(params: &Params) -> Option<u64> {
    params
        .get("population")
        .and_then(toml::Value::as_integer)
        .map(|p| p.max(0) as u64)
}

/// The population of the optimiser named `name` with `params`: given, else its default;
/// `None` for an optimiser without a `population` parameter (CMA-ES, Nelder–Mead, SA).
pub fn population(name: &str, params: &Params) -> Option<u64> {
    given_population(params)
        .or_else(|| solver::find(name).and_then(|e| e.defaults()["population"].as_u64()))
}

/// Whether the evaluation budget fits the first population of `optimizer`, as the
/// optimiser itself counts it ([`Optimizer::evaluations_per_iteration`]: WOA's, GA's,
/// PSO's, random search's and NSGA-II's `population`, DE's `population` or 10 per
/// variable, L-SHADE's `round(population_factor · dim)`, a given CMA-ES λ); `dim` is the
/// problem's dimension once it is known. A budget below one population is an error: not
/// even the first population is evaluated, and the optimiser never moves. A budget below
/// two populations is allowed with a warning (returned): it evaluates the first
/// population and stops before the first full iteration. `section` (`optimizer`,
/// `optimizer[1]`) names the table.
pub fn check_population(
    optimizer: &dyn Optimizer,
    dim: Option<usize>,
    budget: &BudgetLimits,
    section: &str,
) -> Result<Option<String>, InputError> {
    let Some(evaluations) = budget.max_evaluations else {
        return Ok(None);
    };
    let Some(cost) = optimizer.evaluations_per_iteration(dim) else {
        return Ok(None);
    };
    let (population, field) = (cost.evaluations, cost.field);
    let value = if field == "population" {
        population.to_string()
    } else {
        format!("a first population of {population}")
    };
    if evaluations < population {
        return Err(InputError::new(format!(
            "{section}.{field}: {value} needs {population} evaluations for the first population alone, but budget.max_evaluations is {evaluations}; lower {field} or raise max_evaluations ({} or more lets the optimiser move)",
            2 * population
        )));
    }
    Ok((evaluations < 2 * population).then(|| {
        format!(
            "budget.max_evaluations = {evaluations} allows only the first population of {section}.{field} = {value} and no full iteration; give at least {} evaluations for the optimiser to move",
            2 * population
        )
    }))
}

/// Refuses, before the run allocates it, an optimiser state beyond the memory limit
/// ([`tmdopt_problems::memory`]): about 8 vectors of `dim` values per member of the
/// population (points, trials, archives, velocities), and CMA-ES's covariance, its
/// eigenvectors and their copies (6 matrices of dim²). The population is the one the
/// optimiser says it evaluates per iteration ([`Optimizer::evaluations_per_iteration`],
/// so L-SHADE's `population_factor` counts); without one, CMA-ES's default
/// λ = 4 + ⌊3 ln n⌋, a simplex's n + 1 points, or one. `section` names the optimiser's
/// table and `problem_section` the problem's in the error.
pub fn check_memory(
    optimizer: &dyn Optimizer,
    dim: usize,
    section: &str,
    problem_section: &str,
) -> Result<(), InputError> {
    let name = optimizer.name().to_string();
    let d = dim as f64;
    let cost = optimizer.evaluations_per_iteration(Some(dim));
    let population = match cost {
        Some(c) => c.evaluations.max(1) as f64,
        None => match name.as_str() {
            "cma-es" => 4.0 + (3.0 * d.max(1.0).ln()).floor(),
            "nelder-mead" => d + 1.0,
            _ => 1.0,
        },
    };
    let quadratic = if name == "cma-es" {
        6.0 * 8.0 * d * d
    } else {
        0.0
    };
    let bytes = 8.0 * 8.0 * d * population + quadratic;
    let what = format!(
        "{dim} variables × {population} points{}",
        if quadratic > 0.0 {
            " and CMA-ES's dim × dim matrices"
        } else {
            ""
        }
    );
    tmdopt_problems::memory::check(&what, bytes).map_err(|e| {
        // The population is the user's choice when it is larger than the dimension (or
        // set per variable); else the dimension is what to lower.
        let field = cost.map_or("population", |c| c.field);
        let by_population =
            cost.is_some_and(|c| c.field != "population" || c.evaluations as f64 > d);
        let first = if by_population {
            format!("{section}.{field}")
        } else {
            format!("{problem_section}.dim")
        };
        InputError::new(format!(
            "{first}: {e}; lower {problem_section}.dim or {section}.{field}"
        ))
    })
}

/// The catalogue's name of the optimiser or problem a config calls `name` (an alias such
/// as `cmaes`, any case): what outputs record. `name` itself when it is unknown.
pub fn canonical_names(optimizer: &str, problem: &str) -> (String, String) {
    (
        solver::find(optimizer).map_or(optimizer.to_string(), |e| e.name.to_string()),
        catalogue::find(problem).map_or(problem.to_string(), |e| e.name.to_string()),
    )
}

/// Builds the problem named `name` from its parameters. `seed` is the run's seed (a
/// robust bridge problem draws its sample from it unless its config gives
/// `uncertainty.seed`); `section` is put in front of field paths in errors.
pub fn build_problem(
    name: &str,
    params: &Params,
    seed: u64,
    section: &str,
) -> Result<Box<dyn Problem>, InputError> {
    let entry = catalogue::find(name).ok_or_else(|| {
        InputError::new(format!(
            "{section}.name: unknown problem \"{name}\"; known: {} (and aliases; see `tmdopt list`)",
            catalogue::known_names()
        ))
    })?;
    let ctx = BuildContext {
        seed,
        files: &DiskFiles,
    };
    entry
        .build(&to_json(params, section)?, &ctx)
        .map_err(|e| InputError::new(e.under(section).to_string()))
}

/// `tmdopt list`: every optimiser and problem with its summary.
pub fn list() -> String {
    use std::fmt::Write as _;
    let mut s = String::from("optimizers:\n");
    for o in solver::CATALOGUE {
        let caps = if o.checkpoints {
            ""
        } else {
            " (no checkpoints)"
        };
        let aliases = if o.aliases.is_empty() {
            String::new()
        } else {
            format!(" (also: {})", o.aliases.join(", "))
        };
        let _ = writeln!(s, "  {:<14} {}{caps}{aliases}", o.name, o.summary);
    }
    s.push_str("problems:\n");
    for p in catalogue::catalogue() {
        let aliases = if p.aliases.is_empty() {
            String::new()
        } else {
            format!(" (also: {})", p.aliases.join(", "))
        };
        let _ = writeln!(s, "  {:<24} {}{aliases}", p.name, p.summary);
    }
    s
}
