//! `tmdopt.minimize`: a run of an optimiser of the catalogue on a `tmdopt.Problem` (the
//! same config check and executor as `tmdopt run`, so the same result bit for bit) or on
//! a Python callable.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use numpy::PyArray1;
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use tmdopt::config::RawRunConfig;
use tmdopt::registry::Params;
use tmdopt_algorithms::{
    Bounds, Budget, Checkpoint, Executor, IterationInfo, Observer, Problem, RunResult, Termination,
};

use crate::callable::Callable;
use crate::convert::{dict_to_table, matrix, to_toml};
use crate::errors::{input, EvaluationError};
use crate::problem::PyProblem;

/// The budget: an int is `max_evaluations`; a dict has the keys of `[budget]`.
pub fn budget(b: &Bound<'_, PyAny>) -> PyResult<Budget> {
    if b.is_none() {
        return Ok(Budget::default());
    }
    let table = match b.cast::<PyDict>() {
        Ok(d) => dict_to_table(d, "budget")?,
        Err(_) => {
            let mut t = toml::Table::new();
            t.insert("max_evaluations".into(), to_toml(b, "budget")?);
            t
        }
    };
    let json = serde_json::to_value(&table).map_err(input)?;
    serde_json::from_value(json).map_err(|e| input(format!("budget: {e}")))
}

/// Bounds of a callable: a list of `(low, high)` pairs (or an (n, 2) array), or a tuple
/// of two arrays `(lower, upper)` as `Problem.bounds` gives, or an object with `lb` and
/// `ub` (`scipy.optimize.Bounds`).
pub fn bounds(b: &Bound<'_, PyAny>) -> PyResult<Vec<Bounds>> {
    let np = b.py().import("numpy")?;
    let as_vec = |v: Bound<'_, PyAny>| -> PyResult<Vec<f64>> {
        np.call_method1("asarray", (v, "float64"))?
            .call_method0("ravel")?
            .call_method0("tolist")?
            .extract()
    };
    let (lo, hi) = if b.hasattr("lb")? && b.hasattr("ub")? {
        (as_vec(b.getattr("lb")?)?, as_vec(b.getattr("ub")?)?)
    } else if let Some(t) = b.cast::<PyTuple>().ok().filter(|t| t.len() == 2) {
        let (a, c) = (t.get_item(0)?, t.get_item(1)?);
        let arrays = a.hasattr("ndim")? && c.hasattr("ndim")?;
        let lists = |x: &Bound<'_, PyAny>| x.cast::<pyo3::types::PyList>().is_ok();
        if !arrays && lists(&a) && lists(&c) {
            // ([l0, l1, ...], [h0, h1, ...]): lower and upper, unless it reads as two
            // pairs too.
            if a.len()? == 2 && c.len()? == 2 {
                return Err(input(
                    "bounds: ([a, b], [c, d]) reads as two (low, high) pairs or as (lower, upper); give a list of pairs [(low, high), ...] or a tuple of numpy arrays (lower, upper)",
                ));
            }
            (as_vec(a)?, as_vec(c)?)
        } else if arrays {
            (as_vec(a)?, as_vec(c)?)
        } else {
            pairs(b)?
        }
    } else {
        pairs(b)?
    };

    if lo.len() != hi.len() || lo.is_empty() {
        return Err(input(format!(
            "bounds: {} lower and {} upper bounds; give one (low, high) per variable",
            lo.len(),
            hi.len()
        )));
    }
    lo.iter()
        .zip(&hi)
        .enumerate()
        .map(|(i, (&l, &h))| {
            Bounds::new(l, h).map_err(|e| {
                let message = match e {
                    tmdopt_algorithms::AlgoError::InvalidProblem(m) => m,
                    other => other.to_string(),
                };
                input(format!("bounds[{i}]: {message}"))
            })
        })
        .collect()
}

/// A list of (low, high) pairs (or an (n, 2) array) as lower and upper bounds.
fn pairs(b: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let np = b.py().import("numpy")?;
    let pairs: Vec<Vec<f64>> = np
        .call_method1("asarray", (b, "float64"))
        .and_then(|a| a.call_method0("tolist"))
        .and_then(|l| l.extract())
        .map_err(|_| {
            input(
                "bounds: expected a list of (low, high) pairs or a tuple (lower, upper) of arrays",
            )
        })?;
    if let Some((i, p)) = pairs.iter().enumerate().find(|(_, p)| p.len() != 2) {
        return Err(input(format!(
            "bounds[{i}]: expected a (low, high) pair, got {} numbers",
            p.len()
        )));
    }
    Ok(pairs.into_iter().map(|p| (p[0], p[1])).unzip())
}

/// What the CLI prints as `warning:` lines, as Python warnings.
fn warn(py: Python<'_>, warnings: &[String]) -> PyResult<()> {
    let category = py.get_type::<pyo3::exceptions::PyUserWarning>();
    for w in warnings {
        let message = std::ffi::CString::new(w.as_str()).map_err(input)?;
        PyErr::warn(py, &category, &message, 1)?;
    }
    Ok(())
}

/// Checks for Ctrl-C between iterations (the GIL is released during a run): a pending
/// `KeyboardInterrupt` stops the run as the CLI's Ctrl-C does, after a checkpoint.
struct Signals<'a> {
    flag: &'a AtomicBool,
    raised: Option<PyErr>,
}

impl Observer for Signals<'_> {
    fn observe(&mut self, _info: &IterationInfo) {
        if self.raised.is_some() {
            return;
        }
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            self.raised = Some(e);
            self.flag.store(true, Ordering::SeqCst);
        }
    }
}

/// A run's result as a dict (the Python `Result` wraps it).
pub fn result_dict<'py>(
    py: Python<'py>,
    r: &RunResult,
    dim: usize,
    objectives: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("x", PyArray1::from_vec(py, r.best_x.clone()))?;
    d.set_item("cost", r.best_cost)?;
    d.set_item("evaluations", r.evaluations)?;
    d.set_item("iterations", r.iterations)?;
    d.set_item("termination", r.termination.as_str())?;
    d.set_item("error", r.error.clone())?;
    d.set_item("wall_s", r.wall_s)?;
    d.set_item("last_cost", r.last_cost)?;
    let trace: Vec<Vec<f64>> = r
        .trace
        .iter()
        .map(|t| vec![t.evaluations as f64, t.best_cost])
        .collect();
    d.set_item("trace", matrix(py, &trace, 2)?)?;
    // A constrained cost: feasibility, the largest violation and the constraint values
    // of `x` (None without constraints).
    d.set_item("feasible", r.feasible)?;
    d.set_item("max_violation", r.max_violation)?;
    d.set_item(
        "constraints",
        r.feasible
            .map(|_| PyArray1::from_vec(py, r.best_constraints.clone())),
    )?;
    if objectives > 1 {
        let xs: Vec<Vec<f64>> = r.front.iter().map(|p| p.x.clone()).collect();
        let fs: Vec<Vec<f64>> = r.front.iter().map(|p| p.objectives.clone()).collect();
        let front = PyDict::new(py);
        front.set_item("x", matrix(py, &xs, dim)?)?;
        front.set_item("f", matrix(py, &fs, objectives)?)?;
        front.set_item(
            "violation",
            PyArray1::from_vec(py, r.front.iter().map(|p| p.violation).collect()),
        )?;
        d.set_item("front", front)?;
        d.set_item("hypervolume", r.hypervolume)?;
        d.set_item("reference_point", r.reference_point.clone())?;
    } else {
        d.set_item("front", py.None())?;
    }
    Ok(d)
}

/// What a run needs besides the problem.
struct RunSpec {
    raw: RawRunConfig,
    /// Whether the objective is Python code, where Ctrl-C lands inside an evaluation:
    /// then the state is taken after every iteration, so that the last one can still be
    /// written.
    python_objective: bool,
    checkpoint: Option<PathBuf>,
    every: u64,
    resume: Option<PathBuf>,
}

/// Writes `c` to the checkpoint file of `spec` (atomically, the CLI's format).
fn write_checkpoint(spec: &RunSpec, c: &Checkpoint) -> Result<(), String> {
    let Some(path) = &spec.checkpoint else {
        return Ok(());
    };
    let text = tmdopt::checkpoint::to_text(&spec.raw, c).map_err(|e| e.to_string())?;
    tmdopt::output::write_atomic(path, text.as_bytes()).map_err(|e| format!("{e:#}"))
}

/// What a run leaves: its result, a `KeyboardInterrupt` raised meanwhile, and the last
/// iteration's checkpoint (when checkpoints were asked for).
struct Ran {
    result: RunResult,
    raised: Option<PyErr>,
    last: Option<Checkpoint>,
}

/// Runs the executor without the GIL. With a checkpoint file, the state is written
/// every `every` iterations and on Ctrl-C; for a Python objective it is taken after every
/// iteration and the last one kept, so that a `KeyboardInterrupt` raised inside the
/// objective can still be written ([`minimize`]).
fn execute(
    py: Python<'_>,
    problem: &dyn Problem,
    optimizer: &mut dyn tmdopt_algorithms::Optimizer,
    budget: tmdopt_algorithms::BudgetLimits,
    spec: &RunSpec,
    coco: Option<&mut tmdopt::coco::CocoRun>,
) -> PyResult<Ran> {
    let resume = match &spec.resume {
        Some(path) => Some(tmdopt::checkpoint::read(path, &spec.raw).map_err(input)?),
        None => None,
    };
    let interrupted = AtomicBool::new(false);
    let mut signals = Signals {
        flag: &interrupted,
        raised: None,
    };
    let mut write_error: Option<String> = None;
    let mut last: Option<Checkpoint> = None;
    let mut sink = |c: &Checkpoint| {
        if c.iterations % spec.every == 0 || interrupted.load(Ordering::SeqCst) {
            if let Err(e) = write_checkpoint(spec, c) {
                write_error = Some(e);
            }
        }
        if spec.python_objective {
            last = Some(c.clone());
        }
    };
    let result = py.detach(|| {
        let mut exec = Executor::new(problem, budget, spec.raw.seed)
            .reference_point(spec.raw.reference_point.clone())
            .observe(&mut signals)
            .interrupt_on(&interrupted);
        if spec.checkpoint.is_some() {
            let every = if spec.python_objective { 1 } else { spec.every };
            exec = exec.checkpoint_every(every, &mut sink);
        }
        if let Some(c) = resume {
            exec = exec.resume_from(c);
        }
        if let Some(log) = coco {
            exec = exec.log_evaluations(log);
        }
        exec.run(optimizer)
    });
    let result = result.map_err(input)?;
    if let Some(e) = write_error {
        return Err(pyo3::exceptions::PyOSError::new_err(format!(
            "checkpoint: {e}"
        )));
    }
    Ok(Ran {
        result,
        raised: signals.raised,
        last,
    })
}

/// `tmdopt.minimize` (see the Python docstring).
#[pyfunction]
#[pyo3(signature = (fun, bounds = None, optimizer = "cma-es", budget = None, seed = 0,
    options = None, batch = false, checkpoint = None, resume = None, ioh = None,
    n_objectives = 1, checkpoint_every = 10, reference_point = None, n_constraints = 0,
    coco = None))]
#[allow(clippy::too_many_arguments)]
pub fn minimize<'py>(
    py: Python<'py>,
    fun: &Bound<'py, PyAny>,
    bounds: Option<&Bound<'py, PyAny>>,
    optimizer: &str,
    budget: Option<&Bound<'py, PyAny>>,
    seed: u64,
    options: Option<&Bound<'py, PyDict>>,
    batch: bool,
    checkpoint: Option<PathBuf>,
    resume: Option<PathBuf>,
    ioh: Option<PathBuf>,
    n_objectives: usize,
    checkpoint_every: u64,
    reference_point: Option<Vec<f64>>,
    n_constraints: usize,
    coco: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    if checkpoint_every == 0 {
        return Err(input(
            "checkpoint_every: must be at least 1 (iterations between checkpoints), got 0",
        ));
    }
    let mut opt_table = match options {
        Some(d) => dict_to_table(d, "optimizer")?,
        None => Params::new(),
    };
    opt_table.insert("name".into(), toml::Value::String(optimizer.to_string()));
    let budget = match budget {
        Some(b) => self::budget(b)?,
        None => Budget {
            max_evaluations: Some(10_000),
            ..Default::default()
        },
    };
    if let Ok(p) = fun.cast::<PyProblem>() {
        let p = p.get();
        if bounds.is_some() {
            return Err(input(
                "bounds: a tmdopt.Problem has its own bounds; leave bounds out",
            ));
        }
        let raw = RawRunConfig {
            seed,
            problem: p.section(),
            optimizer: opt_table,
            budget,
            reference_point,
        };
        let mut cfg = raw.clone().check().map_err(input)?;
        warn(py, &cfg.warnings)?;
        let spec = RunSpec {
            raw,
            python_objective: false,
            checkpoint,
            every: checkpoint_every,
            resume,
        };
        if coco.is_some() && spec.resume.is_some() {
            return Err(input(
                "coco: a resumed run would log only the evaluations after its checkpoint; leave coco or resume out",
            ));
        }
        let mut log = tmdopt::coco::for_run(coco.as_deref(), &cfg)
            .map_err(|e| input(e.to_string().replacen("--coco", "coco", 1)))?;
        let problem = cfg.problem.as_ref();
        let Ran {
            mut result, raised, ..
        } = execute(
            py,
            problem,
            cfg.optimizer.as_mut(),
            cfg.budget.clone(),
            &spec,
            log.as_mut(),
        )?;
        if let (Some(dir), Some(log)) = (&coco, log) {
            tmdopt::coco::finish_run(dir, &cfg, log).map_err(input)?;
        }
        let m = cfg.problem.objectives();
        if m > 1 {
            tmdopt::front::complete(&mut result).map_err(input)?;
        }
        if let Some(dir) = &ioh {
            if m > 1 {
                return Err(input(format!(
                    "ioh: IOHprofiler logs are for one objective; {} has {m}",
                    cfg.problem_name
                )));
            }
            tmdopt::ioh::write_run(dir, &cfg, &result).map_err(input)?;
        }
        let d = result_dict(py, &result, cfg.problem.dim(), m)?;
        let report = tmdopt::output::RunReport::new(&cfg, &result);
        let json = serde_json::to_value(&report).map_err(input)?;
        d.set_item("report", crate::convert::json_to_py(py, &json)?)?;
        return finish(py, d, &result, raised, None);
    }
    if !fun.is_callable() {
        return Err(input(format!(
            "fun: expected a tmdopt.Problem or a callable, got {}",
            fun.get_type().name()?
        )));
    }
    if ioh.is_some() {
        return Err(input(
            "ioh: IOHprofiler logs name a problem of the catalogue; wrap the function in a tmdopt.Problem or leave ioh out",
        ));
    }
    if coco.is_some() {
        return Err(input(
            "coco: COCO's data are of a catalogue problem with a known optimum (BBOB); wrap it in a tmdopt.Problem or leave coco out",
        ));
    }
    let Some(bounds) = bounds else {
        return Err(input(
            "bounds: a callable needs bounds, one (low, high) per variable",
        ));
    };
    let bounds = self::bounds(bounds)?;
    if n_objectives == 0 {
        return Err(input("n_objectives: must be at least 1, got 0"));
    }
    let problem = Callable::new(
        fun.clone().unbind(),
        bounds.clone(),
        batch,
        n_objectives,
        n_constraints,
    );
    let tmdopt::config::CheckedOptimizer {
        optimizer: mut opt,
        budget: limits,
        mut warnings,
        ..
    } = tmdopt::config::check_optimizer(&opt_table, &budget).map_err(input)?;
    tmdopt::config::fit_to_problem(opt.as_mut(), &limits, &problem, "bounds", &mut warnings)
        .map_err(input)?;
    warn(py, &warnings)?;
    let dim = bounds.len();
    // The config a checkpoint records (and a resume checks): the callable's box.
    let mut section = Params::new();
    section.insert(
        "name".into(),
        toml::Value::String(format!("python:{}", problem.name())),
    );
    section.insert(
        "lower".into(),
        toml::Value::Array(bounds.iter().map(|b| toml::Value::Float(b.lower)).collect()),
    );
    section.insert(
        "upper".into(),
        toml::Value::Array(bounds.iter().map(|b| toml::Value::Float(b.upper)).collect()),
    );
    section.insert(
        "objectives".into(),
        toml::Value::Integer(n_objectives as i64),
    );
    let spec = RunSpec {
        raw: RawRunConfig {
            seed,
            problem: section,
            optimizer: opt_table,
            budget,
            reference_point,
        },
        python_objective: true,
        checkpoint,
        every: checkpoint_every,
        resume,
    };
    let Ran {
        mut result,
        raised,
        last,
    } = execute(py, &problem, opt.as_mut(), limits, &spec, None)?;
    if n_objectives > 1 {
        tmdopt::front::complete(&mut result).map_err(input)?;
    }
    let d = result_dict(py, &result, dim, n_objectives)?;
    let cause = problem.raised.lock().ok().and_then(|mut r| r.take());
    if let (Some(c), Some(last)) = (&cause, &last) {
        // Ctrl-C inside the objective: the last completed iteration is what resumes.
        if c.is_instance_of::<PyKeyboardInterrupt>(py) {
            write_checkpoint(&spec, last)
                .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("checkpoint: {e}")))?;
        }
    }
    finish(py, d, &result, raised, cause)
}

/// The result, or the run's error raised with the result attached: a
/// `KeyboardInterrupt` (Ctrl-C, or raised by the function) as it is, a failed
/// evaluation as `EvaluationError` from the function's own exception.
fn finish<'py>(
    py: Python<'py>,
    d: Bound<'py, PyDict>,
    result: &RunResult,
    raised: Option<PyErr>,
    cause: Option<PyErr>,
) -> PyResult<Bound<'py, PyDict>> {
    if let Some(e) = raised {
        return Err(e);
    }
    if let Some(c) = &cause {
        if c.is_instance_of::<PyKeyboardInterrupt>(py) {
            return Err(c.clone_ref(py));
        }
    }
    match result.termination {
        Termination::ProblemError | Termination::OptimizerError => {
            let message = result.error.clone().unwrap_or_default();
            let e = if result.termination == Termination::ProblemError {
                EvaluationError::new_err(message)
            } else {
                pyo3::exceptions::PyRuntimeError::new_err(message)
            };
            e.set_cause(py, cause);
            e.value(py).setattr("result", d)?;
            Err(e)
        }
        _ => Ok(d),
    }
}
