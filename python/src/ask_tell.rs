//! `tmdopt.Optimizer`: ask–tell over [`tmdopt_algorithms::AskTell`], so every optimiser
//! of the catalogue can be driven from Python.

use std::sync::Mutex;

use numpy::PyArray1;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};
use tmdopt_algorithms::{AskTell, MultiValue, Space, Told};

use crate::convert::{dict_to_table, matrix, points};
use crate::errors::input;
use crate::minimize::{bounds, budget, result_dict};
use crate::problem::PyProblem;

/// An optimiser of the catalogue driven by the caller: `X = opt.ask()`, evaluate,
/// `opt.tell(X, costs)`, until `opt.stop` is not `None`. The loop over a problem's costs
/// gives exactly `minimize`'s result for the same seed.
#[pyclass(name = "Optimizer", module = "tmdopt", frozen)]
pub struct PyOptimizer {
    inner: Mutex<AskTell>,
}

impl PyOptimizer {
    fn with<T>(&self, f: impl FnOnce(&mut AskTell) -> PyResult<T>) -> PyResult<T> {
        let mut g = self
            .inner
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the optimiser is unusable after a crash"))?;
        f(&mut g)
    }
}

#[pymethods]
impl PyOptimizer {
    /// `name` (a catalogue name or alias) on `bounds` (a list of (low, high) pairs,
    /// `(lower, upper)` arrays, or a `tmdopt.Problem`: its box, objectives, constraints,
    /// reference point and initial points); `budget` an int (`max_evaluations`), a dict of
    /// `[budget]` keys, or `None` (no limit: the caller ends the loop); `options` are
    /// the optimiser's TOML keys.
    #[new]
    #[pyo3(signature = (name, bounds, seed = 0, budget = None, n_objectives = 1,
        n_constraints = 0, reference_point = None, initial_points = None, **options))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        name: &str,
        bounds: &Bound<'_, PyAny>,
        seed: u64,
        budget: Option<&Bound<'_, PyAny>>,
        n_objectives: usize,
        n_constraints: usize,
        reference_point: Option<Vec<f64>>,
        initial_points: Option<&Bound<'_, PyAny>>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let params = match options {
            Some(d) => dict_to_table(d, "optimizer")?,
            None => toml::Table::new(),
        };
        let params = serde_json::to_value(&params).map_err(input)?;
        // A tmdopt.Problem in place of bounds: its box, objectives, constraints and
        // initial points, so that the loop is `minimize(problem, …)`'s run.
        let (space, suggested) = match bounds.cast::<PyProblem>() {
            Ok(p) => {
                let p = p.get().problem.as_ref();
                let space = Space {
                    bounds: p.bounds().to_vec(),
                    objectives: p.objectives(),
                    constraints: p.constraints(),
                    types: p.variable_types(),
                };
                let reference = reference_point.clone().or_else(|| p.reference_point());
                (space, Some((p.initial_points(), reference)))
            }
            Err(_) => (
                Space {
                    bounds: self::bounds(bounds)?,
                    objectives: n_objectives,
                    constraints: n_constraints,
                    types: Vec::new(),
                },
                None,
            ),
        };
        let (suggested_points, reference_point) = match suggested {
            Some((points, reference)) => (points, reference),
            None => (Vec::new(), reference_point),
        };
        let budget = match budget {
            Some(b) => self::budget(b)?,
            None => Default::default(),
        };
        let dim = space.bounds.len();
        let initial = match initial_points {
            Some(x) => points(x, dim, "initial_points")?.0,
            None => suggested_points,
        };
        let at = py
            .detach(|| {
                AskTell::with_initial_points(
                    name,
                    &params,
                    space,
                    budget,
                    seed,
                    reference_point,
                    initial,
                )
            })
            .map_err(|e| input(format!("optimizer.{e}")))?;
        Ok(Self {
            inner: Mutex::new(at),
        })
    }

    /// The points to evaluate next: an array (k, dim). Asking again before telling gives
    /// the same points. Raises `RuntimeError` once the run has ended (`stop`).
    fn ask<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.with(|at| {
            let dim = at.space().bounds.len();
            match at.ask() {
                Some(xs) => Ok(matrix(py, xs, dim)?.into_any()),
                None => Err(PyRuntimeError::new_err(format!(
                    "ask: the run has ended ({}); see result()",
                    at.stop().map_or("?", |t| t.as_str())
                ))),
            }
        })
    }

    /// The values of the points `X` of the last `ask()`: costs (k,) for one objective,
    /// objectives (k, n_objectives) for several, and the constraints `G`
    /// (k, n_constraints) of a run with constraints (of one cost or of several).
    /// NaN counts as `+inf`.
    #[pyo3(signature = (x, values, g = None))]
    fn tell(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        values: &Bound<'_, PyAny>,
        g: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let (dim, m, c) = self.with(|at| {
            let s = at.space();
            Ok((s.bounds.len(), s.objectives, s.constraints))
        })?;
        let (xs, _) = points(x, dim, "X")?;
        let costs = || -> PyResult<Vec<f64>> {
            let np = py.import("numpy")?;
            np.call_method1("asarray", (values, "float64"))
                .and_then(|a| a.call_method0("ravel"))
                .and_then(|a| a.call_method0("tolist"))
                .and_then(|l| l.extract())
                .map_err(|e| input(format!("costs: not an array of numbers: {e}")))
        };
        let told = if m == 1 && c == 0 {
            Told::Costs(costs()?)
        } else {
            // Several objectives, or a cost with constraints (costs (k,) and G).
            let f = if m == 1 {
                costs()?.into_iter().map(|c| vec![c]).collect()
            } else {
                points(values, m, "F")?.0
            };
            let g = match g {
                Some(g) => points(g, c, "G")?.0,
                None if c == 0 => vec![Vec::new(); f.len()],
                None => return Err(input(format!("G: the run has {c} constraints; pass G"))),
            };
            if g.len() != f.len() {
                return Err(input(format!("G: {} rows for {} points", g.len(), f.len())));
            }
            Told::Values(
                f.into_iter()
                    .zip(g)
                    .map(|(objectives, constraints)| MultiValue {
                        objectives,
                        constraints,
                    })
                    .collect(),
            )
        };
        self.with(|at| py.detach(|| at.tell(&xs, told)).map_err(input))
    }

    /// `(x, cost)`: the best point told so far, or `None` (nothing told yet, or several
    /// objectives: see `result()["front"]`).
    #[getter]
    fn best<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyTuple>>> {
        self.with(|at| match at.best() {
            Some((x, c)) => Ok(Some(PyTuple::new(
                py,
                [
                    PyArray1::from_slice(py, x).into_any(),
                    c.into_pyobject(py)?.into_any(),
                ],
            )?)),
            None => Ok(None),
        })
    }

    /// `None` while the run goes on, else why it ended (`max-evaluations`, `converged`…).
    #[getter]
    fn stop(&self) -> PyResult<Option<&'static str>> {
        self.with(|at| Ok(at.stop().map(|t| t.as_str())))
    }

    /// The optimiser's catalogue name.
    #[getter]
    fn name(&self) -> PyResult<String> {
        self.with(|at| Ok(at.optimizer().to_string()))
    }

    /// The run's `tmdopt.Result` (as `minimize` returns it) once it has ended, else
    /// `None`.
    fn result<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let d = self.with(|at| {
            let (dim, m) = (at.space().bounds.len(), at.space().objectives);
            at.result().map(|r| result_dict(py, r, dim, m)).transpose()
        })?;
        d.map(|d| {
            py.import("tmdopt")?
                .getattr("Result")?
                .call_method1("_of", (d,))
        })
        .transpose()
    }

    /// The state as bytes: `Optimizer.from_state` continues from it exactly.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        self.with(|at| Ok(PyBytes::new(py, &at.state().map_err(input)?)))
    }

    /// Rebuilds an optimiser from `state()`'s bytes.
    #[staticmethod]
    fn from_state(py: Python<'_>, state: Vec<u8>) -> PyResult<Self> {
        let at = py.detach(|| AskTell::from_state(&state)).map_err(input)?;
        Ok(Self {
            inner: Mutex::new(at),
        })
    }

    /// Pickling: rebuilt by `from_state`.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let cls = py.get_type::<PyOptimizer>();
        let from_state = cls.getattr("from_state")?;
        let state = self.state(py)?;
        PyTuple::new(py, [from_state, PyTuple::new(py, [state])?.into_any()])
    }

    fn __repr__(&self) -> PyResult<String> {
        self.with(|at| {
            Ok(format!(
                "tmdopt.Optimizer({:?}, dim={}, seed={}, stop={})",
                at.optimizer(),
                at.space().bounds.len(),
                at.seed(),
                at.stop()
                    .map_or("None".to_string(), |t| format!("{:?}", t.as_str()))
            ))
        })
    }
}
