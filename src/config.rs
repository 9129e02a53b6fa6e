//! `tmdopt run` configuration: the TOML file as written (raw), then checked.
//!
//! ```toml
//! seed = 1                  # run seed (default 0)
//! [problem]
//! name = "f1"               # see `tmdopt list`
//! dim = 30                  # problem parameters follow the name
//! [optimizer]
//! name = "woa"
//! population = 30           # optimiser parameters follow the name
//! [budget]                  # at least one of max_evaluations, max_iterations, max_seconds
//! max_iterations = 500
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Budget, BudgetLimits, Optimizer, Problem};

use crate::error::InputError;
use crate::registry::{self, Params};

/// A config file as written.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRunConfig {
    /// Seed of the run's random generator. Defaults to 0.
    #[serde(default)]
    pub seed: u64,
    /// `[problem]`: `name` plus the problem's parameters.
    pub problem: Params,
    /// `[optimizer]`: `name` plus the optimiser's parameters.
    pub optimizer: Params,
    /// `[budget]`.
    pub budget: Budget,
    /// Hypervolume reference point of a multi-objective run, one value per objective.
    /// Defaults to the problem's conventional one (ZDT, DTLZ: 1.1 in every objective) or,
    /// without one, the front's nadir plus 10% of its range.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_point: Option<Vec<f64>>,
}

/// A validated run: everything built, nothing evaluated yet.
pub struct RunConfig {
    /// The file as read (recorded in outputs).
    pub raw: RawRunConfig,
    /// Problem name.
    pub problem_name: String,
    /// Optimiser name.
    pub optimizer_name: String,
    /// The problem.
    pub problem: Box<dyn Problem>,
    /// The optimiser.
    pub optimizer: Box<dyn Optimizer>,
    /// The budget.
    pub budget: BudgetLimits,
    /// What is allowed but probably not meant (a budget of one population), for
    /// `warning:` lines.
    pub warnings: Vec<String>,
}

/// Reads and parses a TOML file into `T`, with one-line errors naming file, line and key.
pub fn read_toml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, InputError> {
    parse_toml(&read_text(path)?, &path.display().to_string())
}

/// A config file's text; the error names the file.
fn read_text(path: &Path) -> Result<String, InputError> {
    std::fs::read_to_string(path).map_err(|e| {
        InputError::new(format!(
            "{}: cannot read config: {}",
            path.display(),
            crate::error::io_message(&e)
        ))
    })
}

/// The kinds of config file, told apart by their sections.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// `tmdopt run` / `evaluate`: a `[problem]` and an `[optimizer]` table.
    Run,
    /// `tmdopt bench`: `[[problem]]` and `[[optimizer]]` lists.
    Bench,
    /// `tmdopt simulate` / `assess` / `design`: a crossing (`[bridge]`, `[vehicle]`, …)
    /// or a building (`[building]`), no `[problem]`.
    Simulation,
}

impl FileKind {
    /// The kind of the config file `t`.
    pub fn of(t: &toml::Table) -> Self {
        match (t.get("problem"), t.get("optimizer")) {
            (Some(toml::Value::Array(_)), _) | (_, Some(toml::Value::Array(_))) => Self::Bench,
            (Some(_), _) | (_, Some(_)) => Self::Run,
            _ => Self::Simulation,
        }
    }

    /// What the kind is.
    fn what(self) -> &'static str {
        match self {
            Self::Run => "a run config ([problem] and [optimizer])",
            Self::Bench => "a bench config ([[problem]] and [[optimizer]] lists)",
            Self::Simulation => "a simulation config (a crossing or a building, no [problem])",
        }
    }

    /// Which commands read it.
    fn readers(self) -> &'static str {
        match self {
            Self::Run => "`tmdopt run` and `tmdopt evaluate` read",
            Self::Bench => "`tmdopt bench` reads",
            Self::Simulation => "`tmdopt simulate`, `assess` and `design` read",
        }
    }
}

/// Refuses a config file of another kind than `want` for `command`, on one line that
/// says which kind it is and which command reads it (instead of the first key the
/// command does not know). A file that cannot be read or parsed passes: the command's
/// own reading reports that with its line. Returns the file's table when it parses.
pub fn expect_kind(
    path: &Path,
    want: FileKind,
    command: &str,
) -> Result<Option<toml::Table>, InputError> {
    match std::fs::read_to_string(path) {
        Ok(text) => kind_of_text(&text, path, want, command),
        Err(_) => Ok(None),
    }
}

/// [`expect_kind`] of the file's `text`; its table when it parses.
pub fn kind_of_text(
    text: &str,
    path: &Path,
    want: FileKind,
    command: &str,
) -> Result<Option<toml::Table>, InputError> {
    let Ok(table) = text.parse::<toml::Table>() else {
        return Ok(None);
    };
    let kind = FileKind::of(&table);
    if kind == want {
        exclusive_keys(&table, path)?;
        return Ok(Some(table));
    }
    Err(InputError::new(format!(
        "{}: this is {}, which {}; `tmdopt {command}` takes {}",
        path.display(),
        kind.what(),
        kind.readers(),
        want.what()
    )))
}

/// Reads a config of kind `want` for `command` once: [`expect_kind`], then [`parse_toml`].
pub fn read_config<T: serde::de::DeserializeOwned>(
    path: &Path,
    want: FileKind,
    command: &str,
) -> Result<T, InputError> {
    let text = read_text(path)?;
    kind_of_text(&text, path, want, command)?;
    parse_toml(&text, &path.display().to_string())
}

/// `origin: e`, with the line of the key `e` names where the file `path` has it: a
/// section's parameters reach their checks as a table without positions, so an unknown
/// or bad key under `[problem]` or `[optimizer]` (`problem.bridge.spann: unknown field
/// …`) would otherwise have no line, unlike the rest of the file's errors.
pub fn in_file(path: &Path, e: impl std::fmt::Display) -> InputError {
    let origin = path.display();
    let msg = e.to_string();
    let line = msg
        .split_once(": ")
        .filter(|(p, _)| p.starts_with("problem.") || p.starts_with("optimizer."))
        .and_then(|(p, _)| {
            let text = std::fs::read_to_string(path).ok()?;
            line_of_key(&text, p)
        });
    match line {
        Some(l) => InputError::new(format!("{origin}:{l}: {msg}")),
        None => InputError::new(format!("{origin}: {msg}")),
    }
}

/// The 1-based line of the key at `path` (`problem.bridge.spann`, `problem.tmd[1].mass`)
/// in TOML `text`: the line `spann = …` under the header `[problem.bridge]` (for an
/// array of tables, the n-th `[[problem.tmd]]`). `None` if the file does not have it on
/// a line of its own (an inline table, a dotted key).
fn line_of_key(text: &str, path: &str) -> Option<usize> {
    let (table, key) = path.rsplit_once('.')?;
    // `problem.tmd[1]` is the second `[[problem.tmd]]`.
    let (table, index) = match table.strip_suffix(']').and_then(|t| t.rsplit_once('[')) {
        Some((t, i)) => (t, i.parse::<usize>().ok()?),
        None => (table, 0),
    };
    let mut seen = 0usize;
    let mut in_table = false;
    for (n, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if let Some(h) = line.strip_prefix('[') {
            let array = h.starts_with('[');
            let name = h.trim_start_matches('[');
            let name = name.split(']').next().unwrap_or_default().trim();
            in_table = name == table && {
                if array {
                    seen += 1;
                    seen == index + 1
                } else {
                    index == 0
                }
            };
            continue;
        }
        if in_table {
            let k = line.split('=').next().unwrap_or_default().trim();
            if line.contains('=') && k.trim_matches('"') == key {
                return Some(n + 1);
            }
        }
    }
    None
}

/// Keys that exclude each other but whose defaults make the typed check blind to one of
/// them: `span` or `elements` beside `spans` in `[bridge]` / `[problem.bridge]` (`span =
/// 17.0`, the paper's, was silently replaced by `spans`).
fn exclusive_keys(table: &toml::Table, path: &Path) -> Result<(), InputError> {
    let bridge = table
        .get("bridge")
        .or_else(|| table.get("problem").and_then(|p| p.get("bridge")));
    let Some(toml::Value::Table(b)) = bridge else {
        return Ok(());
    };
    let section = if table.contains_key("bridge") {
        "bridge"
    } else {
        "problem.bridge"
    };
    if b.contains_key("spans") {
        if let Some(k) = ["span", "elements"]
            .into_iter()
            .find(|k| b.contains_key(*k))
        {
            return Err(InputError::new(format!(
                "{}: {section}.{k}: give either {k} (one span) or spans (several), not both",
                path.display()
            )));
        }
    }
    Ok(())
}

/// Parses TOML text; `origin` names the source in errors.
pub fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    origin: &str,
) -> Result<T, InputError> {
    tmdopt_problems::structure::toml_input::parse_toml(text, origin)
        .map_err(|e| InputError::new(e.0))
}

/// Takes the required `name` key out of a section.
pub fn take_name(section: &mut Params, what: &str) -> Result<String, InputError> {
    match section.remove("name") {
        Some(toml::Value::String(s)) => Ok(s),
        Some(other) => Err(InputError::new(format!(
            "{what}.name: expected a string, got {other}"
        ))),
        None => Err(InputError::new(format!("{what}.name: missing"))),
    }
}

/// An optimiser and its budget, checked before any problem is built (building one can
/// take seconds: a robust sample): the optimiser named in `optimizer` (a `[optimizer]`
/// table with its `name`), the budget's limits, and what is allowed but probably not
/// meant (`warning:` lines). Finish with [`fit_to_problem`].
pub fn check_optimizer(
    optimizer: &Params,
    budget: &Budget,
) -> Result<CheckedOptimizer, InputError> {
    let mut params = optimizer.clone();
    let name = take_name(&mut params, "optimizer")?;
    let optimizer = registry::build_optimizer(&name, &params, "optimizer")?;
    let budget = budget.check().map_err(|e| InputError::algo("budget", e))?;
    let warnings = registry::check_population(optimizer.as_ref(), None, &budget, "optimizer")?
        .into_iter()
        .collect();
    Ok(CheckedOptimizer {
        name,
        optimizer,
        budget,
        warnings,
    })
}

/// What [`check_optimizer`] returns.
pub struct CheckedOptimizer {
    /// The name the table gives.
    pub name: String,
    /// The optimiser.
    pub optimizer: Box<dyn Optimizer>,
    /// The budget's limits.
    pub budget: BudgetLimits,
    /// `warning:` lines.
    pub warnings: Vec<String>,
}

/// The checks of [`check_optimizer`]'s optimiser and budget that need the problem: the
/// memory of its state, a population or budget per variable; then the problem's
/// initial points go to the optimiser. `problem_section` names where the dimension
/// comes from in errors (`problem`, or `bounds` for a Python callable).
pub fn fit_to_problem(
    optimizer: &mut dyn Optimizer,
    budget: &BudgetLimits,
    problem: &dyn Problem,
    problem_section: &str,
    warnings: &mut Vec<String>,
) -> Result<(), InputError> {
    let dim = problem.dim();
    registry::check_memory(optimizer, dim, "optimizer", problem_section)?;
    if let Some(w) =
        registry::check_population(optimizer, Some(dim), &budget.for_dim(dim), "optimizer")?
    {
        if !warnings.contains(&w) {
            warnings.push(w);
        }
    }
    optimizer.set_initial_points(problem.initial_points());
    Ok(())
}

impl RawRunConfig {
    /// Validates and builds problem, optimiser and budget. The optimiser and the budget
    /// are checked first: building a problem can take seconds (a robust sample).
    pub fn check(self) -> Result<RunConfig, InputError> {
        let mut problem_params = self.problem.clone();
        let problem_name = take_name(&mut problem_params, "problem")?;
        let CheckedOptimizer {
            name: optimizer_name,
            mut optimizer,
            budget,
            mut warnings,
        } = check_optimizer(&self.optimizer, &self.budget)?;
        let problem =
            registry::build_problem(&problem_name, &problem_params, self.seed, "problem")?;
        fit_to_problem(
            optimizer.as_mut(),
            &budget,
            problem.as_ref(),
            "problem",
            &mut warnings,
        )?;
        let (optimizer_name, problem_name) =
            registry::canonical_names(&optimizer_name, &problem_name);
        Ok(RunConfig {
            raw: self,
            problem_name,
            optimizer_name,
            problem,
            optimizer,
            budget,
            warnings,
        })
    }
}
