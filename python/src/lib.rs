//! `tmdopt._core`: the compiled part of the Python package `tmdopt`.
//!
//! It wraps the Rust crates and re-implements nothing: problems are built by the
//! problem catalogue from the same keys as a run config's `[problem]`, optimisers by the
//! optimiser catalogue from their TOML keys, runs go through the same
//! [`tmdopt::config::RawRunConfig::check`] and [`tmdopt_algorithms::Executor`] as
//! `tmdopt run`, simulations through [`tmdopt::simulate::prepare`], designs through
//! [`tmdopt::design::design`]. Long calls release the GIL; populations are evaluated on
//! rayon's threads. The pure-Python half (`python/tmdopt/`) adds the `Result` class and
//! the adapters for pymoo, Nevergrad and SciPy.
#![warn(missing_docs)]

use pyo3::prelude::*;

mod ask_tell;
mod callable;
mod convert;
mod errors;
mod minimize;
mod problem;
mod simulate;

/// The optimisers of the catalogue: a list of dicts with `name`, `aliases`, `summary`,
/// `checkpoints` and `multi_objective`.
#[pyfunction]
fn optimizers(py: Python<'_>) -> PyResult<Vec<Bound<'_, pyo3::types::PyDict>>> {
    tmdopt_algorithms::solver::CATALOGUE
        .iter()
        .map(|e| {
            let d = pyo3::types::PyDict::new(py);
            d.set_item("name", e.name)?;
            d.set_item("aliases", e.aliases.to_vec())?;
            d.set_item("summary", e.summary)?;
            d.set_item("checkpoints", e.checkpoints)?;
            let multi = e
                .build(&serde_json::json!({}))
                .map(|o| o.multi_objective())
                .unwrap_or(false);
            d.set_item("multi_objective", multi)?;
            Ok(d)
        })
        .collect()
}

/// The problems of the catalogue: a list of dicts with `name`, `aliases`, `summary` and
/// `ioh_id` (the problem id of its IOHprofiler logs).
#[pyfunction]
fn problems(py: Python<'_>) -> PyResult<Vec<Bound<'_, pyo3::types::PyDict>>> {
    tmdopt_problems::catalogue::catalogue()
        .iter()
        .map(|e| {
            let d = pyo3::types::PyDict::new(py);
            d.set_item("name", &e.name)?;
            d.set_item("aliases", e.aliases.clone())?;
            d.set_item("summary", &e.summary)?;
            d.set_item("ioh_id", e.ioh_id)?;
            Ok(d)
        })
        .collect()
}

/// The problems of a benchmark suite: `"rw"` (tmdopt-rw, the real-world TMD problems), a
/// list of dicts with `name`, `ioh_id`, `summary`, `unit`, `budget` (the default
/// evaluations of a run) and `best_known` (the value, or `None`), with `x`, `config` and
/// `seed` of the run that found it.
#[pyfunction]
fn suite<'py>(py: Python<'py>, name: &str) -> PyResult<Vec<Bound<'py, pyo3::types::PyDict>>> {
    if name != "rw" {
        return Err(errors::input(format!(
            "suite: unknown suite {name:?}; known: \"rw\" (the bbob suites are the problems bbob-f*, bbob-constrained-f*, bbob-mixint-f*)"
        )));
    }
    tmdopt_problems::rw::SUITE
        .iter()
        .map(|m| {
            let d = pyo3::types::PyDict::new(py);
            d.set_item("name", m.name)?;
            d.set_item("ioh_id", m.ioh_id)?;
            d.set_item("summary", m.summary)?;
            d.set_item("unit", m.unit)?;
            d.set_item("budget", m.budget)?;
            let b = tmdopt_problems::rw::best_known(m.name);
            d.set_item("best_known", b.map(|b| b.value))?;
            d.set_item("x", b.map(|b| b.x.clone()))?;
            d.set_item("config", b.map(|b| b.config.clone()))?;
            d.set_item("seed", b.map(|b| b.seed))?;
            Ok(d)
        })
        .collect()
}

/// The module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", tmdopt::VERSION)?;
    m.add_function(wrap_pyfunction!(optimizers, m)?)?;
    m.add_function(wrap_pyfunction!(problems, m)?)?;
    m.add_function(wrap_pyfunction!(suite, m)?)?;
    m.add_function(wrap_pyfunction!(minimize::minimize, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::design, m)?)?;
    m.add_class::<problem::PyProblem>()?;
    m.add_class::<ask_tell::PyOptimizer>()?;
    errors::register(m)?;
    Ok(())
}
