//! `tmdopt-rw`: a real-world benchmark suite of TMD design problems with best-known values
//! (the README's "The real-world suite" has its table and results).
//!
//! Every member is a problem of the catalogue (`bridge-tmd`, `building-tmd`,
//! `footbridge-tmd`) fixed by a definition file here (`rw/<name>.toml`, its `[problem]`
//! table), under a name of its own (`rw-road-s1`) with a stable IOH id (1150 on), a default
//! budget and a **best-known value**: the lowest cost that the long runs of
//! `configs/rw/<name>.toml` found (`best_known.json`, written by
//! `scripts/rw_best_known.py` from their results, with the design, optimiser, seed and
//! evaluations that found it). A run may beat it; a bench counts a run as solved within
//! 0.1 % of it (an engineer does not tell designs that close apart). The tests evaluate
//! every recorded design and find its best-known value again, so a change of a model
//! that moves a value fails there until the values are regenerated.
//!
//! ```
//! use tmdopt_problems::catalogue::{self, BuildContext, NoFiles};
//! use tmdopt_problems::rw;
//! assert!(rw::SUITE.len() >= 12);
//! let entry = catalogue::find("rw-road-s1").unwrap();
//! let ctx = BuildContext { seed: 0, files: &NoFiles };
//! let p = entry.build(&serde_json::json!({}), &ctx).unwrap();
//! assert_eq!((p.name().as_str(), p.dim()), ("rw-road-s1", 2));
//! assert!(p.best_known().unwrap() > 0.0);
//! ```

use std::collections::BTreeMap;
use std::sync::LazyLock;

use serde::{Deserialize, Serialize};
use tmdopt_algorithms::{Bounds, Objective, Parts, Problem, Report, Varying};

use crate::error::ConfigError;

/// One problem of the suite.
#[derive(Debug, Clone, Copy)]
pub struct Member {
    /// Name in configs (`rw-road-s1`).
    pub name: &'static str,
    /// IOH function id in the suite `tmdopt`.
    pub ioh_id: u32,
    /// One line for `tmdopt list` and the README.
    pub summary: &'static str,
    /// The cost's unit (`mm`, `m/s²`, …).
    pub unit: &'static str,
    /// Default evaluation budget of a run.
    pub budget: u64,
    /// The definition: a TOML `[problem]` table of a catalogue problem.
    pub definition: &'static str,
}

/// How a best-known value was found (`best_known.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BestKnown {
    /// The value (the problem's cost).
    pub value: f64,
    /// The design that has it.
    pub x: Vec<f64>,
    /// The run config that found it (`configs/rw/<name>.toml`).
    pub config: String,
    /// Its optimiser and seed.
    pub optimizer: String,
    /// Its seed.
    pub seed: u64,
    /// Its evaluations.
    pub evaluations: u64,
}

macro_rules! member {
    ($name:literal, $id:literal, $unit:literal, $budget:literal, $summary:literal) => {
        Member {
            name: concat!("rw-", $name),
            ioh_id: $id,
            summary: $summary,
            unit: $unit,
            budget: $budget,
            definition: include_str!(concat!($name, ".toml")),
        }
    };
}

/// The suite, in order of structure and dimension. A new member is its definition file,
/// one line here (the next IOH id), a long-run config in `configs/rw/` and its
/// best-known value regenerated.
pub const SUITE: &[Member] = &[
    member!("road-s1", 1150, "mm", 500, "Road bridge (paper case), 1 TMD: d_max (2 variables)"),
    member!("road-s2", 1151, "mm", 1000, "Road bridge (paper case), 2 TMDs: d_max (4 variables)"),
    member!("road-s3", 1152, "mm", 1500, "Road bridge (paper case), 3 TMDs: d_max (6 variables)"),
    member!("road-13tmd", 1153, "mm", 5000, "Road bridge (paper case), 13 TMDs: d_max (26 variables)"),
    member!("road-robust", 1154, "mm", 500, "Road bridge, 1 TMD for a random bridge, speed and road: mean + 2 std of d_max (2 variables)"),
    member!("road-stroke", 1155, "mm", 500, "Road bridge, 1 TMD with its stroke <= 0.8 mm as a constraint: d_max (2 variables, 1 constraint)"),
    member!("rail-hslm", 1156, "m/s²", 300, "Railway span under HSLM-A1..A10 at 100..120 m/s, 1 TMD: deck acceleration (2 variables)"),
    member!("rail-mtmd", 1157, "m/s²", 400, "Railway span under HSLM-A1..A10, 3 TMDs as a frequency spread: deck acceleration (4 variables)"),
    member!("rail-placement", 1158, "m/s²", 300, "Two-span railway bridge under HSLM-A1, 1 TMD whose node is a variable: deck acceleration (2 + 1 categorical)"),
    member!("building-1", 1159, "mm", 500, "10-storey building under stationary ground motion, 1 roof TMD: RMS roof displacement (2 variables)"),
    member!("building-2", 1160, "mm", 1000, "10-storey building, 2 TMDs (floors 9, 10): RMS roof displacement (4 variables)"),
    member!("building-5", 1161, "mm", 2500, "10-storey building, 5 TMDs (floors 6..10): RMS roof displacement (10 variables)"),
    member!("footbridge", 1162, "m/s²", 500, "Steel footbridge under HiVoSS crowds TC2/TC3, 1 TMD: largest acceleration (2 variables)"),
];

/// The best-known values by member name.
static BEST_KNOWN: LazyLock<BTreeMap<String, BestKnown>> = LazyLock::new(|| {
    serde_json::from_str(include_str!("best_known.json")).expect("rw/best_known.json is valid")
});

/// The best-known value of member `name` (with `rw-`).
pub fn best_known(name: &str) -> Option<&'static BestKnown> {
    BEST_KNOWN.get(name)
}

/// The member called `name`.
pub fn find(name: &str) -> Option<&'static Member> {
    SUITE.iter().find(|m| m.name.eq_ignore_ascii_case(name))
}

/// `[problem]` of `name = "rw-…"`: a member takes no keys (its definition is fixed).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RwConfig {}

impl Member {
    /// The member's `[problem]` table (with the catalogue problem's `name`).
    pub fn table(&self) -> Result<toml::Table, ConfigError> {
        let mut doc: toml::Table = toml::from_str(self.definition)
            .map_err(|e| ConfigError::param(self.name, format!("definition: {e}")))?;
        match doc.remove("problem") {
            Some(toml::Value::Table(t)) => Ok(t),
            _ => Err(ConfigError::param(
                self.name,
                "definition: no [problem] table",
            )),
        }
    }

    /// The definition's problem: its catalogue name and its keys (the rest of the
    /// `[problem]` table), for the catalogue to build.
    pub fn definition(&self) -> Result<(String, serde_json::Value), ConfigError> {
        let mut table = self.table()?;
        let inner = table
            .remove("name")
            .and_then(|v| v.as_str().map(str::to_string))
            .ok_or_else(|| ConfigError::param(self.name, "definition: no problem name"))?;
        let params = serde_json::to_value(&table)
            .map_err(|e| ConfigError::param(self.name, e.to_string()))?;
        Ok((inner, params))
    }

    /// The problem `inner` built from the definition, under the member's name and with
    /// its best-known value.
    pub fn named(&'static self, inner: Box<dyn Problem>) -> Box<dyn Problem> {
        Box::new(Named {
            name: self.name,
            inner,
            best_known: best_known(self.name).map(|b| b.value),
        })
    }
}

/// A problem under a suite's name, with its best-known value; everything else is the
/// inner problem's.
struct Named {
    name: &'static str,
    inner: Box<dyn Problem>,
    best_known: Option<f64>,
}

impl Problem for Named {
    fn name(&self) -> String {
        self.name.to_string()
    }
    fn bounds(&self) -> &[Bounds] {
        self.inner.bounds()
    }
    fn objective(&self) -> Objective<'_> {
        self.inner.objective()
    }
    fn best_known(&self) -> Option<f64> {
        self.best_known
    }
    fn variable_names(&self) -> Vec<String> {
        self.inner.variable_names()
    }
    fn variable_types(&self) -> Vec<tmdopt_algorithms::VariableType> {
        self.inner.variable_types()
    }
    fn variable_units(&self) -> Vec<&'static str> {
        self.inner.variable_units()
    }
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings()
    }
    fn initial_points(&self) -> Vec<Vec<f64>> {
        self.inner.initial_points()
    }
    fn as_parts(&self) -> Option<&dyn Parts> {
        self.inner.as_parts()
    }
    fn as_report(&self) -> Option<&dyn Report> {
        self.inner.as_report()
    }
    fn as_varying(&self) -> Option<&dyn Varying> {
        self.inner.as_varying()
    }
}

#[cfg(test)]
mod tests;
