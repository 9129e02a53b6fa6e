//! The bench config: the TOML as written, then checked into a plan.

use std::collections::HashSet;

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Budget, BudgetLimits, Problem};

use crate::config::take_name;
use crate::error::InputError;
use crate::registry::{build_optimizer, build_problem, check_population, Params};

/// A bench config as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBenchConfig {
    /// Master seed; every run's seed derives from it. Defaults to 0.
    #[serde(default)]
    pub master_seed: u64,
    /// Independent runs per (problem, optimiser).
    pub runs: usize,
    /// Common budget of every run (equal evaluations is the fair default).
    pub budget: Budget,
    /// Label of the optimiser the others are tested against (Wilcoxon rank-sum).
    /// Defaults to the first optimiser.
    pub reference: Option<String>,
    /// A run succeeds when its best cost is within this of the problem's target
    /// (known optimum, or `target` in the problem's table). Defaults to 1e-4.
    #[serde(default = "default_tolerance")]
    pub success_tolerance: f64,
    /// `[[problem]]`: `name` (or `names = [...]`), optional `label` and `target`,
    /// optional `dims = [...]` (one problem per dimension, labelled `NAME-Dd`) and
    /// `instances = [...]` (run `r` on instance `instances[r mod len]`, COCO's
    /// convention of one run per instance), then the problem's own parameters.
    pub problem: Vec<Params>,
    /// `[[optimizer]]`: `name`, optional `label` (the same optimiser may appear twice with
    /// different parameters under different labels), then its parameters.
    pub optimizer: Vec<Params>,
    /// Also write IOHprofiler logs under `OUT/ioh/` (one folder per optimiser).
    /// Defaults to false.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub ioh: bool,
    /// Also write COCO's experiment data under `OUT/coco/` (one folder per optimiser,
    /// for the problems with a known optimum; `python -m cocopp OUT/coco/*` reads them).
    /// Defaults to false.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub coco: bool,
    /// The band of relative targets `(f − f_best)/|f_best|` of the ECDFs and aRT table of
    /// problems without a known optimum (`f_best`: the best value any optimiser found),
    /// `[largest, smallest]`. Defaults to `[1.0, 1e-6]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_band: Option<[f64; 2]>,
}

fn default_tolerance() -> f64 {
    1e-4
}

pub(crate) struct Entry {
    pub(crate) label: String,
    pub(crate) name: String,
    pub(crate) params: Params,
    pub(crate) target: Option<f64>,
    /// The hypervolume reference point of a multi-objective problem (`reference_point`
    /// in its table, or the problem's own); `None` for one objective.
    pub(crate) reference_point: Option<Vec<f64>>,
    /// Per-run instances (`instances = [...]`) and their problems; empty without.
    pub(crate) instances: Vec<(u64, Box<dyn Problem>)>,
}

impl Entry {
    /// The instance run `run` uses, with its problem; `None` without `instances`.
    pub(crate) fn instance(&self, run: usize) -> Option<&(u64, Box<dyn Problem>)> {
        (!self.instances.is_empty()).then(|| &self.instances[run % self.instances.len()])
    }
}

/// The reference point of a multi-objective bench problem (its table's, else the
/// problem's own; one is needed to compare fronts of different runs), checked; `None`
/// for one objective (where `reference_point` is an error), and no IOHprofiler logs.
fn multi_objective(
    p: &dyn Problem,
    given: Option<Vec<f64>>,
    (ioh, coco): (bool, bool),
    field: &str,
) -> Result<Option<Vec<f64>>, InputError> {
    let m = p.objectives();
    if m == 1 {
        return match given {
            Some(_) => Err(InputError::new(format!(
                "{field}.reference_point: only for a problem of several objectives"
            ))),
            None => Ok(None),
        };
    }
    if ioh {
        return Err(InputError::new(format!(
            "ioh: IOHprofiler logs are for one objective; {field} has {m}"
        )));
    }
    if coco {
        return Err(InputError::new(format!(
            "coco: COCO's bbob data are for one objective; {field} has {m}"
        )));
    }
    let r = given.or_else(|| p.reference_point()).ok_or_else(|| {
        InputError::new(format!(
            "{field}.reference_point: required for {} ({m} objectives): the hypervolumes of \
             every run are measured from it",
            p.name()
        ))
    })?;
    tmdopt_algorithms::indicators::check_reference(&r, m, p.known_front(1000).as_deref())
        .map_err(|e| InputError::new(format!("{field}.{e}")))?;
    Ok(Some(r))
}

/// `key = [integers]` taken out of a problem table.
fn take_integers(
    t: &mut Params,
    key: &str,
    field: &str,
    min: i64,
) -> Result<Option<Vec<i64>>, InputError> {
    let Some(v) = t.remove(key) else {
        return Ok(None);
    };
    let bad = || {
        InputError::new(format!(
            "{field}.{key}: expected a non-empty list of integers >= {min}, got {v}"
        ))
    };
    let list = v.as_array().ok_or_else(bad)?;
    let ints: Vec<i64> = list
        .iter()
        .map(|x| x.as_integer().filter(|i| *i >= min))
        .collect::<Option<_>>()
        .ok_or_else(bad)?;
    if ints.is_empty() {
        return Err(bad());
    }
    Ok(Some(ints))
}

/// A checked bench.
pub struct BenchPlan {
    pub(crate) raw: RawBenchConfig,
    pub(crate) problems: Vec<(Entry, Box<dyn Problem>)>,
    pub(crate) optimizers: Vec<Entry>,
    pub(crate) budget: BudgetLimits,
    pub(crate) reference: String,
    /// What is allowed but probably not meant (a budget of one population).
    pub(crate) warnings: Vec<String>,
}

/// FNV-1a, 64 bit.
pub(crate) fn fnv(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Seed of run `run` on problem `label`: the same for every optimiser.
pub fn run_seed(master: u64, problem: &str, run: usize) -> u64 {
    splitmix(splitmix(master ^ fnv(problem)).wrapping_add(run as u64))
}

fn take_string(t: &mut Params, key: &str, field: &str) -> Result<Option<String>, InputError> {
    match t.remove(key) {
        None => Ok(None),
        Some(toml::Value::String(s)) => Ok(Some(s)),
        Some(v) => Err(InputError::new(format!(
            "{field}.{key}: expected a string, got {v}"
        ))),
    }
}

impl RawBenchConfig {
    /// Validates: non-empty lists, `runs >= 1`, unique labels, every problem and
    /// optimiser buildable, a valid budget and reference.
    pub fn check(self) -> Result<BenchPlan, InputError> {
        if self.runs == 0 {
            return Err(InputError::new("runs: must be at least 1, got 0"));
        }
        if self.problem.is_empty() {
            return Err(InputError::new(
                "problem: the list is empty; add at least one [[problem]]",
            ));
        }
        if self.optimizer.is_empty() {
            return Err(InputError::new(
                "optimizer: the list is empty; add at least one [[optimizer]]",
            ));
        }
        if !(self.success_tolerance.is_finite() && self.success_tolerance >= 0.0) {
            return Err(InputError::new(format!(
                "success_tolerance: must be a finite number >= 0, got {}",
                self.success_tolerance
            )));
        }
        if let Some([hi, lo]) = self.target_band {
            if !(hi.is_finite() && lo.is_finite() && lo > 0.0 && hi > lo) {
                return Err(InputError::new(format!(
                    "target_band: expected [largest, smallest] relative targets with largest > smallest > 0, got [{hi}, {lo}]"
                )));
            }
        }
        let budget = self
            .budget
            .check()
            .map_err(|e| InputError::algo("budget", e))?;
        let mut problems = Vec::new();
        let mut seen = HashSet::new();
        for (i, t) in self.problem.iter().enumerate() {
            let field = format!("problem[{i}]");
            let mut t = t.clone();
            let label = take_string(&mut t, "label", &field)?;
            let target = match t.remove("target") {
                None => None,
                Some(v) => Some(
                    v.as_float()
                        .or(v.as_integer().map(|i| i as f64))
                        .ok_or_else(|| {
                            InputError::new(format!("{field}.target: expected a number, got {v}"))
                        })?,
                ),
            };
            let reference_point = match t.remove("reference_point") {
                None => None,
                Some(v) => Some(
                    v.as_array()
                        .and_then(|a| {
                            a.iter()
                                .map(|x| x.as_float().or(x.as_integer().map(|i| i as f64)))
                                .collect::<Option<Vec<f64>>>()
                        })
                        .ok_or_else(|| {
                            InputError::new(format!(
                                "{field}.reference_point: expected a list of numbers, got {v}"
                            ))
                        })?,
                ),
            };
            let names: Vec<String> = match t.remove("names") {
                Some(toml::Value::Array(a)) => a
                    .into_iter()
                    .map(|v| {
                        v.as_str().map(str::to_string).ok_or_else(|| {
                            InputError::new(format!("{field}.names: expected strings, got {v}"))
                        })
                    })
                    .collect::<Result<_, _>>()?,
                Some(v) => {
                    return Err(InputError::new(format!(
                        "{field}.names: expected a list of names, got {v}"
                    )))
                }
                None => vec![take_name(&mut t, &field)?],
            };
            let dims = take_integers(&mut t, "dims", &field, 1)?;
            if dims.is_some() && t.contains_key("dim") {
                return Err(InputError::new(format!(
                    "{field}.dims: give either dim or dims, not both"
                )));
            }
            let instances = take_integers(&mut t, "instances", &field, 1)?;
            if instances.is_some() && t.contains_key("instance") {
                return Err(InputError::new(format!(
                    "{field}.instances: give either instance or instances, not both"
                )));
            }
            let names: Vec<(String, Option<i64>)> = match &dims {
                None => names.into_iter().map(|n| (n, None)).collect(),
                Some(ds) => names
                    .iter()
                    .flat_map(|n| ds.iter().map(move |d| (n.clone(), Some(*d))))
                    .collect(),
            };
            if label.is_some() && names.len() > 1 && dims.is_none() {
                return Err(InputError::new(format!(
                    "{field}.label: a label names one problem, not a list of {}",
                    names.len()
                )));
            }
            for (name, dim) in names {
                let base = label.clone().unwrap_or_else(|| name.clone());
                let mut t = t.clone();
                let label = match dim {
                    Some(d) => {
                        t.insert("dim".into(), toml::Value::Integer(d));
                        format!("{base}-{d}d")
                    }
                    None => base,
                };
                if !seen.insert(label.clone()) {
                    return Err(InputError::new(format!(
                        "{field}.label: \"{label}\" is used twice"
                    )));
                }
                let p = build_problem(&name, &t, self.master_seed, &field)?;
                let reference_point = multi_objective(
                    p.as_ref(),
                    reference_point.clone(),
                    (self.ioh, self.coco),
                    &field,
                )?;
                let mut per_run = Vec::new();
                for &i in instances.iter().flatten() {
                    let mut ti = t.clone();
                    ti.insert("instance".into(), toml::Value::Integer(i));
                    let pi = build_problem(&name, &ti, self.master_seed, &field)
                        .map_err(|e| InputError::new(format!("{e} (instances: instance {i})")))?;
                    per_run.push((i as u64, pi));
                }
                problems.push((
                    Entry {
                        label,
                        name,
                        params: t,
                        target,
                        reference_point,
                        instances: per_run,
                    },
                    p,
                ));
            }
        }
        let mut optimizers = Vec::new();
        let mut warnings = Vec::new();
        // Populations are checked against every problem's dimension: a population per
        // variable (L-SHADE, DE's default) and a budget per variable depend on it.
        let dims: std::collections::BTreeSet<usize> =
            problems.iter().map(|(_, p)| p.dim()).collect();
        let mut seen = HashSet::new();
        for (i, t) in self.optimizer.iter().enumerate() {
            let field = format!("optimizer[{i}]");
            let mut t = t.clone();
            let label = take_string(&mut t, "label", &field)?;
            let name = take_name(&mut t, &field)?;
            let label = label.unwrap_or_else(|| name.clone());
            if !seen.insert(label.clone()) {
                return Err(InputError::new(format!("{field}.label: \"{label}\" is used twice; give each [[optimizer]] its own label")));
            }
            let built = build_optimizer(&name, &t, &field)?;
            if let Some((pe, p)) = problems.iter().find(|(_, p)| p.objectives() > 1) {
                if !built.multi_objective() {
                    return Err(InputError::new(format!(
                        "{field}: {name} minimises one cost, but {} has {} objectives",
                        pe.label,
                        p.objectives()
                    )));
                }
            }
            for &dim in &dims {
                if let Some(w) =
                    check_population(built.as_ref(), Some(dim), &budget.for_dim(dim), &field)?
                {
                    if !warnings.contains(&w) {
                        warnings.push(w);
                    }
                }
            }
            optimizers.push(Entry {
                label,
                name,
                params: t,
                target: None,
                reference_point: None,
                instances: Vec::new(),
            });
        }
        let reference = match &self.reference {
            Some(r) if optimizers.iter().any(|o| &o.label == r) => r.clone(),
            Some(r) => {
                let known: Vec<&str> = optimizers.iter().map(|o| o.label.as_str()).collect();
                return Err(InputError::new(format!(
                    "reference: \"{r}\" is not an optimiser label; known: {}",
                    known.join(", ")
                )));
            }
            None => optimizers[0].label.clone(),
        };
        Ok(BenchPlan {
            raw: self,
            problems,
            optimizers,
            budget,
            reference,
            warnings,
        })
    }
}
