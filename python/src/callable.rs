//! A Python callable as a [`Problem`]: `fun(x) -> float` once per point, or with
//! `batch=True` `fun(X) -> array` once per population; the cost or several objectives as
//! a vector per point, followed by the constraint values `g(x) <= 0` where there are any.
//!
//! Points are evaluated in order on the calling thread, with the GIL taken once per
//! population (a user's function need not be thread-safe; a batch function can
//! parallelise itself). The first exception the function raises is kept, so that the
//! run's error is raised from it.

use std::sync::Mutex;

use numpy::{PyArray1, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use tmdopt_algorithms::{
    Bounds, EvalError, MultiObjective, MultiValue, Objective, Problem, SingleObjective,
};

use crate::convert::matrix;

/// A Python objective.
pub struct Callable {
    fun: Py<PyAny>,
    bounds: Vec<Bounds>,
    batch: bool,
    objectives: usize,
    constraints: usize,
    /// The first exception `fun` raised.
    pub raised: Mutex<Option<PyErr>>,
}

impl Callable {
    /// `fun` on `bounds` with `objectives` values and then `constraints` values per
    /// point.
    pub fn new(
        fun: Py<PyAny>,
        bounds: Vec<Bounds>,
        batch: bool,
        objectives: usize,
        constraints: usize,
    ) -> Self {
        Self {
            fun,
            bounds,
            batch,
            objectives,
            constraints,
            raised: Mutex::new(None),
        }
    }

    /// Numbers per point: the objectives, then the constraints.
    fn width(&self) -> usize {
        self.objectives + self.constraints
    }

    /// The values of every point of `xs` (one row of [`Callable::width`] per point).
    fn values(&self, xs: &[Vec<f64>]) -> Vec<Result<Vec<f64>, EvalError>> {
        Python::attach(|py| {
            if self.batch {
                let r = matrix(py, xs, self.bounds.len())
                    .and_then(|x| self.fun.call1(py, (x,)))
                    .map_err(|e| self.keep(py, e))
                    .and_then(|r| self.rows(py, r.bind(py), xs.len()));
                match r {
                    Ok(rows) => rows.into_iter().map(Ok).collect(),
                    Err(e) => vec![Err(e); xs.len()],
                }
            } else {
                // In order, up to the first failure (the run stops there; the rest are
                // not called).
                let mut out = Vec::with_capacity(xs.len());
                for x in xs {
                    let r = self
                        .fun
                        .call1(py, (PyArray1::from_slice(py, x),))
                        .map_err(|e| self.keep(py, e))
                        .and_then(|r| self.one(py, r.bind(py)));
                    let stop = r.is_err();
                    out.push(r);
                    if stop {
                        break;
                    }
                }
                let last = out.last().cloned();
                if let Some(Err(e)) = last {
                    out.resize(xs.len(), Err(e));
                }
                out
            }
        })
    }

    fn keep(&self, py: Python<'_>, e: PyErr) -> EvalError {
        let message = format!("{}", e.value(py));
        let kind = e
            .get_type(py)
            .name()
            .map_or_else(|_| "exception".to_string(), |n| n.to_string());
        if let Ok(mut r) = self.raised.lock() {
            if r.is_none() {
                *r = Some(e);
            }
        }
        EvalError::new(format!("fun raised {kind}: {message}"))
    }

    fn array(&self, r: &Bound<'_, PyAny>) -> Result<(Vec<usize>, Vec<f64>), EvalError> {
        let bad =
            |e: PyErr| EvalError::new(format!("fun returned a value that is not numbers: {e}"));
        let np = r.py().import("numpy").map_err(bad)?;
        let a = np.call_method1("asarray", (r, "float64")).map_err(bad)?;
        let a: PyReadonlyArrayDyn<'_, f64> = a.extract().map_err(bad)?;
        Ok((a.shape().to_vec(), a.as_array().iter().copied().collect()))
    }

    /// One point's values from `fun(x)`.
    fn one(&self, _py: Python<'_>, r: &Bound<'_, PyAny>) -> Result<Vec<f64>, EvalError> {
        let (shape, v) = self.array(r)?;
        if v.len() != self.width() {
            return Err(self.wrong(&shape, &self.expected_one()));
        }
        Ok(v)
    }

    /// The rows of `fun(X)` for `n` points.
    fn rows(
        &self,
        _py: Python<'_>,
        r: &Bound<'_, PyAny>,
        n: usize,
    ) -> Result<Vec<Vec<f64>>, EvalError> {
        let (shape, v) = self.array(r)?;
        let m = self.width();
        let fits = match shape.as_slice() {
            [k] => *k == n && m == 1,
            [k, j] => *k == n && *j == m,
            _ => false,
        };
        if !fits {
            let want = if m == 1 {
                format!("({n},)")
            } else {
                format!("({n}, {m})")
            };
            return Err(self.wrong(&shape, &format!("an array of shape {want}")));
        }
        Ok(v.chunks(m).map(<[f64]>::to_vec).collect())
    }

    fn expected_one(&self) -> String {
        match (self.objectives, self.constraints) {
            (1, 0) => "one number".to_string(),
            (m, 0) => format!("{m} numbers (n_objectives)"),
            (m, c) => format!(
                "{} numbers ({m} objectives, then {c} constraints: n_objectives + n_constraints)",
                m + c
            ),
        }
    }

    fn wrong(&self, shape: &[usize], want: &str) -> EvalError {
        let hint =
            if self.objectives == 1 && !shape.is_empty() && shape.iter().product::<usize>() > 1 {
                "; for several objectives pass n_objectives"
            } else {
                ""
            };
        EvalError::new(format!(
            "fun returned shape {shape:?}, expected {want}{hint}"
        ))
    }
}

impl Problem for Callable {
    fn name(&self) -> String {
        Python::attach(|py| {
            self.fun
                .bind(py)
                .getattr("__name__")
                .and_then(|n| n.extract::<String>())
                .unwrap_or_else(|_| "python-callable".to_string())
        })
    }

    fn bounds(&self) -> &[Bounds] {
        &self.bounds
    }

    fn objective(&self) -> Objective<'_> {
        if self.objectives > 1 {
            Objective::Multi(self)
        } else {
            Objective::Single(self)
        }
    }
}

impl SingleObjective for Callable {
    fn evaluate(&self, x: &[f64]) -> Result<f64, EvalError> {
        let mut out = [Ok(0.0)];
        self.evaluate_batch(&[x.to_vec()], &mut out);
        let [r] = out;
        r
    }

    fn evaluate_batch(&self, xs: &[Vec<f64>], out: &mut [Result<f64, EvalError>]) {
        for (o, r) in out.iter_mut().zip(self.values(xs)) {
            *o = r.map(|v| v[0]);
        }
    }

    /// A cost with constraints: `fun` returns the cost and then the constraint values.
    fn constraints(&self) -> usize {
        self.constraints
    }

    fn evaluate_constrained(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        MultiObjective::evaluate_multi(self, x)
    }

    fn evaluate_constrained_batch(
        &self,
        xs: &[Vec<f64>],
        out: &mut [Result<MultiValue, EvalError>],
    ) {
        MultiObjective::evaluate_multi_batch(self, xs, out);
    }
}

impl MultiObjective for Callable {
    fn objectives(&self) -> usize {
        self.objectives
    }

    fn constraints(&self) -> usize {
        self.constraints
    }

    fn evaluate_multi(&self, x: &[f64]) -> Result<MultiValue, EvalError> {
        let mut out = [Ok(MultiValue::default())];
        self.evaluate_multi_batch(&[x.to_vec()], &mut out);
        let [r] = out;
        r
    }

    fn evaluate_multi_batch(&self, xs: &[Vec<f64>], out: &mut [Result<MultiValue, EvalError>]) {
        for (o, r) in out.iter_mut().zip(self.values(xs)) {
            let m = self.objectives;
            *o = r.map(|v| MultiValue {
                objectives: v[..m].to_vec(),
                constraints: v[m..].to_vec(),
            });
        }
    }
}
