//! `tmdopt.Problem`: a problem of the catalogue, built from the keys of a run config's
//! `[problem]` section.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use tmdopt::registry::{self, Params};
use tmdopt_algorithms::{EvalError, MultiValue, Problem};

use crate::convert::{dict_to_table, map_to_py, matrix, points};
use crate::errors::{input, EvaluationError};

/// A problem of the catalogue (`tmdopt.problems()`), built from the same keys as the
/// `[problem]` section of a run config: `Problem("bridge-tmd", scenario=1)`,
/// `Problem("bbob-f8", dim=10, instance=3)`; nested tables as dicts. `seed` is the
/// run's seed (a robust problem draws its sample from it).
#[pyclass(name = "Problem", module = "tmdopt", frozen)]
pub struct PyProblem {
    /// The catalogue's name.
    pub name: String,
    /// The `[problem]` keys without `name`.
    pub params: Params,
    /// The seed it was built with.
    pub seed: u64,
    /// The problem.
    pub problem: Box<dyn Problem>,
}

impl PyProblem {
    /// Builds `name` with `params` (errors as the CLI words them, `problem.` paths).
    pub fn build(name: &str, params: Params, seed: u64) -> PyResult<Self> {
        let problem = registry::build_problem(name, &params, seed, "problem").map_err(input)?;
        let (_, canonical) = registry::canonical_names("", name);
        Ok(Self {
            name: canonical,
            params,
            seed,
            problem,
        })
    }

    /// The `[problem]` table with its name, as a run config gives it.
    pub fn section(&self) -> Params {
        let mut t = self.params.clone();
        t.insert("name".into(), toml::Value::String(self.name.clone()));
        t
    }

    /// Checks that every row lies in the bounds: `X[3, 1] (tmd[0].k): 5 is outside …`.
    pub fn check_points(&self, xs: &[Vec<f64>]) -> PyResult<()> {
        let names = self.problem.variable_names();
        let bounds = self.problem.bounds();
        for (i, x) in xs.iter().enumerate() {
            for (j, (&v, b)) in x.iter().zip(bounds).enumerate() {
                if !v.is_finite() || !b.contains(v) {
                    return Err(input(format!(
                        "X[{i}, {j}] ({}): {v} is outside the bounds [{}, {}]",
                        names[j], b.lower, b.upper
                    )));
                }
            }
        }
        Ok(())
    }
}

/// What a failed row becomes: raised, or `inf`.
#[derive(Clone, Copy, PartialEq)]
enum OnError {
    Raise,
    Inf,
}

fn on_error(s: &str) -> PyResult<OnError> {
    match s {
        "raise" => Ok(OnError::Raise),
        "inf" => Ok(OnError::Inf),
        _ => Err(input(format!(
            "on_error: expected \"raise\" or \"inf\", got \"{s}\""
        ))),
    }
}

fn failed(row: usize, e: &EvalError) -> PyErr {
    EvaluationError::new_err(format!("row {row}: {e}"))
}

#[pymethods]
impl PyProblem {
    #[new]
    #[pyo3(signature = (name, seed = 0, **params))]
    fn new(name: &str, seed: u64, params: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let params = match params {
            Some(d) => dict_to_table(d, "problem")?,
            None => Params::new(),
        };
        Self::build(name, params, seed)
    }

    /// The problem of a TOML file: a run config's `[problem]` (with the file's `seed`), or
    /// a file that is one `[problem]` table (`name = …` at the top).
    #[staticmethod]
    fn from_toml(path: PathBuf) -> PyResult<Self> {
        let mut table: toml::Table = tmdopt::config::read_toml(&path).map_err(input)?;
        let seed = match table.get("seed") {
            None => 0,
            Some(toml::Value::Integer(s)) if *s >= 0 => *s as u64,
            Some(other) => {
                return Err(input(format!(
                    "{}: seed: expected a non-negative integer, got {other}",
                    path.display()
                )))
            }
        };
        let mut section = match table.remove("problem") {
            Some(toml::Value::Table(t)) => t,
            Some(_) => {
                return Err(input(format!(
                    "{}: problem: expected a table",
                    path.display()
                )))
            }
            None => {
                table.remove("seed");
                table
            }
        };
        let name = tmdopt::config::take_name(&mut section, "problem")
            .map_err(|e| input(format!("{}: {e}", path.display())))?;
        Self::build(&name, section, seed).map_err(|e| input(format!("{}: {}", path.display(), e)))
    }

    /// The catalogue's name.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// Number of design variables.
    #[getter]
    fn dim(&self) -> usize {
        self.problem.dim()
    }

    /// `(lower, upper)`: two float64 arrays of length `dim`.
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let b = self.problem.bounds();
        let lo = PyArray1::from_vec(py, b.iter().map(|b| b.lower).collect());
        let hi = PyArray1::from_vec(py, b.iter().map(|b| b.upper).collect());
        PyTuple::new(py, [lo, hi])
    }

    /// Number of objectives (1: one cost).
    #[getter]
    fn n_objectives(&self) -> usize {
        self.problem.objectives()
    }

    /// Number of inequality constraints `g(x) <= 0`.
    #[getter]
    fn n_constraints(&self) -> usize {
        self.problem.constraints()
    }

    /// Names of the design variables (`tmd[0].k`).
    #[getter]
    fn variable_names(&self) -> Vec<String> {
        self.problem.variable_names()
    }

    /// Types of the design variables: `continuous`, `integer` or `categorical` (the
    /// index of a choice); the values of the last two are whole numbers.
    #[getter]
    fn variable_types(&self) -> Vec<&'static str> {
        self.problem
            .variable_types()
            .into_iter()
            .map(|t| t.label())
            .collect()
    }

    /// Units of the design variables (`N/m`; empty: none).
    #[getter]
    fn variable_units(&self) -> Vec<&'static str> {
        self.problem.variable_units()
    }

    /// Names of the objectives (`cost` for one).
    #[getter]
    fn objective_names(&self) -> Vec<String> {
        self.problem.objective_names()
    }

    /// The known global minimum, or `None`.
    #[getter]
    fn known_optimum(&self) -> Option<f64> {
        self.problem.known_optimum()
    }

    /// The best-known value of a benchmark problem without a proven optimum (the
    /// `tmdopt-rw` suite), or `None`.
    #[getter]
    fn best_known(&self) -> Option<f64> {
        self.problem.best_known()
    }

    /// The seed it was built with.
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }

    /// The `[problem]` keys it was built from (with `name`), as a dict.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = serde_json::to_value(self.section()).map_err(input)?;
        crate::convert::json_to_py(py, &json)
    }

    /// Points the problem suggests for a first population (classical designs), an array
    /// (k, dim); `tmdopt run` and `minimize` give them to the optimiser.
    #[getter]
    fn initial_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        matrix(py, &self.problem.initial_points(), self.problem.dim())
    }

    /// Caveats about the set-up (a coarse time step), one line each.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.problem.warnings()
    }

    /// Costs of the points `X`, shape (n, dim) or (dim,): an array of n costs (a float
    /// for one point), or (n, n_objectives) objectives for several objectives (with
    /// `return_constraints=True` also the (n, n_constraints) constraints). Evaluated in
    /// parallel without the GIL, bit for bit the CLI's `evaluate`. A point outside the
    /// bounds raises `ValueError` naming its row and column; a failing evaluation raises
    /// `tmdopt.EvaluationError` naming the row, or gives `inf` with `on_error="inf"`.
    #[pyo3(signature = (x, on_error = "raise", return_constraints = false))]
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        on_error: &str,
        return_constraints: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let policy = self::on_error(on_error)?;
        let (xs, single) = points(x, self.problem.dim(), "X")?;
        self.check_points(&xs)?;
        let p = self.problem.as_ref();
        if p.objectives() == 1 && !return_constraints {
            let mut out: Vec<Result<f64, EvalError>> = vec![Ok(f64::NAN); xs.len()];
            py.detach(|| p.evaluate_batch(&xs, &mut out));
            let mut costs = Vec::with_capacity(xs.len());
            for (i, r) in out.into_iter().enumerate() {
                match r {
                    Ok(c) => costs.push(c),
                    Err(_) if policy == OnError::Inf => costs.push(f64::INFINITY),
                    Err(e) => return Err(failed(i, &e)),
                }
            }
            if single {
                return Ok(costs[0].into_pyobject(py)?.into_any());
            }
            return Ok(PyArray1::from_vec(py, costs).into_any());
        }
        let mut out: Vec<Result<MultiValue, EvalError>> = vec![Ok(MultiValue::default()); xs.len()];
        py.detach(|| p.evaluate_multi_batch(&xs, &mut out));
        let (m, c) = (p.objectives(), p.constraints());
        let mut f = Vec::with_capacity(xs.len());
        let mut g = Vec::with_capacity(xs.len());
        for (i, r) in out.into_iter().enumerate() {
            match r {
                Ok(v) => {
                    f.push(v.objectives);
                    g.push(v.constraints);
                }
                Err(_) if policy == OnError::Inf => {
                    f.push(vec![f64::INFINITY; m]);
                    g.push(vec![f64::INFINITY; c]);
                }
                Err(e) => return Err(failed(i, &e)),
            }
        }
        let f = matrix(py, &f, m)?;
        if return_constraints {
            let g = matrix(py, &g, c)?;
            return Ok(PyTuple::new(py, [f, g])?.into_any());
        }
        Ok(f.into_any())
    }

    /// Everything `run --json` reports about the design `x` (d_max, DAF, strokes, tuning
    /// ratios, contact forces…), as a dict.
    fn details<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let (xs, single) = points(x, self.problem.dim(), "x")?;
        if !single {
            return Err(input("x: details are of one point, shape (dim,)"));
        }
        self.check_points(&xs)?;
        let p = self.problem.as_ref();
        let d = py.detach(|| p.details(&xs[0]));
        map_to_py(py, &d)
    }

    /// Rebuilds a pickled problem (`__reduce__`): its name, seed and `[problem]` keys
    /// as TOML text.
    #[staticmethod]
    fn _rebuild(name: &str, seed: u64, params: &str) -> PyResult<Self> {
        let params: Params =
            tmdopt::config::parse_toml(params, "pickled problem").map_err(input)?;
        Self::build(name, params, seed)
    }

    /// Pickling (for process pools): rebuilt from its name, seed and keys, so the copy
    /// evaluates the same bits.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let rebuild = py.get_type::<PyProblem>().getattr("_rebuild")?;
        let text = toml::to_string(&self.params).map_err(input)?;
        let args = (self.name.clone(), self.seed, text).into_pyobject(py)?;
        PyTuple::new(py, [rebuild, args.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "tmdopt.Problem({:?}, dim={}, objectives={})",
            self.name,
            self.problem.dim(),
            self.problem.objectives()
        )
    }
}
