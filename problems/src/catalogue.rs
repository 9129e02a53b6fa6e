//! The problem catalogue: every problem a config can name, with its config type.
//!
//! An entry has a name, aliases, a one-line summary, its config type's defaults and a
//! builder from the `[problem]` table (without `name`). Everything that lists, names or
//! builds problems (the CLI's `list`, configs, "unknown problem" errors, the README, the
//! tests that loop over problems) reads [`catalogue`]. A new problem is its module, its
//! config type implementing [`ProblemConfig`] and one line in [`catalogue`].
//!
//! ```
//! use tmdopt_problems::catalogue::{self, BuildContext, NoFiles};
//! let entry = catalogue::find("sphere").unwrap(); // an alias of f1
//! assert_eq!(entry.name, "f1");
//! let ctx = BuildContext { seed: 0, files: &NoFiles };
//! let p = entry.build(&serde_json::json!({"dim": 5}), &ctx).unwrap();
//! assert_eq!(p.dim(), 5);
//! let e = entry.build(&serde_json::json!({"dim": 0}), &ctx).err().unwrap();
//! assert_eq!(e.to_string(), "dim: must be at least 1, got 0");
//! ```

use std::path::Path;
use std::sync::LazyLock;

use serde::de::DeserializeOwned;
use serde::Serialize;
use tmdopt_algorithms::Problem;

use crate::bbob::{self, Bbob, BbobConfig};
use crate::bridge::config::BridgeTmdConfig;
use crate::building::config::BuildingTmdConfig;
use crate::error::ConfigError;
use crate::multi::{MultiFunction, MultiTest, MultiTestConfig};
use crate::testfns::{Function, TestFunction, TestFunctionConfig};

/// Reads the data files a config names (road tables, records). The library never touches
/// the file system: the application provides this.
pub trait Files {
    /// The text of the file at `path`, or why it cannot be read.
    fn read_text(&self, path: &Path) -> Result<String, String>;
}

/// [`Files`] for contexts without a file system (tests, examples): every read fails.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoFiles;

impl Files for NoFiles {
    fn read_text(&self, path: &Path) -> Result<String, String> {
        Err(format!("no file access here ({})", path.display()))
    }
}

/// What a problem may need from its caller besides its config.
pub struct BuildContext<'a> {
    /// The run's seed (a random sample without a seed of its own is drawn from it).
    pub seed: u64,
    /// The data files the config names.
    pub files: &'a dyn Files,
}

/// A problem's `[problem]` table as written (linfa's raw params): `build` validates it
/// and builds the problem. `Default` is the documented default of every key.
pub trait ProblemConfig: Default + Serialize + DeserializeOwned {
    /// Validates and builds; errors name fields relative to `[problem]`.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Problem>, ConfigError>;
}

impl ProblemConfig for BridgeTmdConfig {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Problem>, ConfigError> {
        self.build_problem(ctx.seed, ctx.files)
    }
}

type Builder = Box<
    dyn Fn(&serde_json::Value, &BuildContext<'_>) -> Result<Box<dyn Problem>, ConfigError>
        + Send
        + Sync,
>;

/// One problem of the catalogue.
pub struct ProblemEntry {
    /// Name in configs and outputs.
    pub name: String,
    /// Other accepted names.
    pub aliases: Vec<String>,
    /// One line for `tmdopt list` and the README.
    pub summary: String,
    build: Builder,
    defaults: fn() -> serde_json::Value,
}

impl std::fmt::Debug for ProblemEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ProblemEntry")
            .field("name", &self.name)
            .field("aliases", &self.aliases)
            .finish_non_exhaustive()
    }
}

impl ProblemEntry {
    /// An entry whose config type is `C`.
    pub fn of<C: ProblemConfig + 'static>(name: &str, aliases: &[&str], summary: &str) -> Self {
        Self::with_builder::<C>(name, aliases, summary, |c: &C, ctx| c.build(ctx))
    }

    /// An entry whose config type is `C`, built by `build` (for families of problems that
    /// share a config type, like the test functions).
    pub fn with_builder<C: Default + Serialize + DeserializeOwned + 'static>(
        name: &str,
        aliases: &[&str],
        summary: &str,
        build: impl Fn(&C, &BuildContext<'_>) -> Result<Box<dyn Problem>, ConfigError>
            + Send
            + Sync
            + 'static,
    ) -> Self {
        Self {
            name: name.to_string(),
            aliases: aliases.iter().map(|a| a.to_string()).collect(),
            summary: summary.to_string(),
            build: Box::new(move |v, ctx| build(&params_from::<C>(v)?, ctx)),
            defaults: || serde_json::to_value(C::default()).unwrap_or_default(),
        }
    }

    /// Builds the problem from its table (without `name`); errors name the field
    /// relative to the table.
    pub fn build(
        &self,
        params: &serde_json::Value,
        ctx: &BuildContext<'_>,
    ) -> Result<Box<dyn Problem>, ConfigError> {
        (self.build)(params, ctx)
    }

    /// Every key of the config with its default value.
    pub fn defaults(&self) -> serde_json::Value {
        (self.defaults)()
    }

    /// Whether `name` names this entry (case-insensitive, aliases included).
    pub fn is_named(&self, name: &str) -> bool {
        self.name.eq_ignore_ascii_case(name)
            || self.aliases.iter().any(|a| a.eq_ignore_ascii_case(name))
    }
}

/// Deserialises a `[problem]` table into `T`, naming the offending key (the framework's
/// [`tmdopt_algorithms::solver::params_from`], as a [`ConfigError`]).
pub fn params_from<T: DeserializeOwned>(params: &serde_json::Value) -> Result<T, ConfigError> {
    tmdopt_algorithms::solver::params_from(params).map_err(ConfigError::from)
}

fn test_function(f: Function, shifted: bool) -> ProblemEntry {
    let (name, alias, summary) = if shifted {
        (
            format!("shifted-{}", f.id()),
            format!("shifted-{}", f.alias()),
            format!("{} with the optimum moved", f.title()),
        )
    } else {
        (
            f.id().to_string(),
            f.alias().to_string(),
            f.title().to_string(),
        )
    };
    ProblemEntry::with_builder::<TestFunctionConfig>(&name, &[&alias], &summary, move |c, _| {
        Ok(Box::new(TestFunction::build(f, shifted, c)?))
    })
}

/// `bbob-f<id>` with alias `bbob-<alias>`.
fn bbob_function(id: u32) -> ProblemEntry {
    let k = id as usize - 1;
    ProblemEntry::with_builder::<BbobConfig>(
        &format!("bbob-f{id}"),
        &[&format!("bbob-{}", bbob::ALIASES[k])],
        bbob::SUMMARIES[k],
        move |c, _| Ok(Box::new(Bbob::new(id, c)?)),
    )
}

static CATALOGUE: LazyLock<Vec<ProblemEntry>> = LazyLock::new(|| {
    let mut all = vec![ProblemEntry::of::<BridgeTmdConfig>(
        "bridge-tmd",
        &[],
        "TMD design for the vehicle-bridge model (docs/MODEL.md); robust with [problem.uncertainty]",
    )];
    all.extend(Function::ALL.iter().map(|&f| test_function(f, false)));
    all.extend(
        Function::ALL
            .iter()
            .filter(|f| f.is_scalable())
            .map(|&f| test_function(f, true)),
    );
    all.extend((1..=bbob::COUNT).map(bbob_function));
    // Appended, never inserted: a problem's position is its IOHprofiler function id.
    all.push(ProblemEntry::of::<BuildingTmdConfig>(
        "building-tmd",
        &[],
        "TMDs on a shear building under earthquake ground motion (stationary or records)",
    ));
    all.extend(MultiFunction::ALL.iter().map(|&f| {
        ProblemEntry::with_builder::<MultiTestConfig>(f.id(), &[], f.summary(), move |c, _| {
            Ok(Box::new(MultiTest::build(f, c)?))
        })
    }));
    all
});

/// Every problem, in the order `tmdopt list` shows them.
pub fn catalogue() -> &'static [ProblemEntry] {
    &CATALOGUE
}

/// The entry called `name` (case-insensitive, aliases included).
pub fn find(name: &str) -> Option<&'static ProblemEntry> {
    catalogue().iter().find(|e| e.is_named(name))
}

/// The catalogue's names, comma-separated, for "unknown name; known: …" messages.
pub fn known_names() -> String {
    catalogue()
        .iter()
        .map(|e| e.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names and aliases are unique case-insensitively, every entry builds from its
    /// defaults (bridge-tmd: the paper case), and its problem reports the entry's name.
    #[test]
    fn catalogue_is_consistent() {
        let mut seen = std::collections::HashSet::new();
        let ctx = BuildContext {
            seed: 0,
            files: &NoFiles,
        };
        for e in catalogue() {
            for n in std::iter::once(&e.name).chain(&e.aliases) {
                assert!(seen.insert(n.to_ascii_lowercase()), "{n} twice");
                assert_eq!(find(&n.to_ascii_uppercase()).unwrap().name, e.name);
            }
            let p = e.build(&e.defaults(), &ctx).unwrap();
            assert_eq!(p.name(), e.name, "{}", e.name);
        }
        assert_eq!(catalogue().len(), 2 + 23 + 13 + 24 + 7);
    }

    /// The 24 BBOB functions are `bbob-f1` … `bbob-f24` with their readable aliases, and
    /// build with their config's errors; there is no `bbob-f25`.
    #[test]
    fn bbob_entries() {
        let ctx = BuildContext {
            seed: 0,
            files: &NoFiles,
        };
        for (id, alias) in bbob::ALIASES.iter().enumerate() {
            let e = find(&format!("bbob-{alias}")).unwrap();
            assert_eq!(e.name, format!("bbob-f{}", id + 1));
        }
        assert_eq!(find("bbob-ellipsoid").unwrap().name, "bbob-f2");
        assert_eq!(find("bbob-lunacek").unwrap().name, "bbob-f24");
        assert!(find("bbob-f25").is_none());
        assert!(find("bbob-f0").is_none());
        let e = find("bbob-f8").unwrap();
        assert_eq!(e.defaults(), serde_json::json!({"dim": 10, "instance": 1}));
        let p = e
            .build(&serde_json::json!({"dim": 3, "instance": 7}), &ctx)
            .unwrap();
        assert_eq!((p.name().as_str(), p.dim()), ("bbob-f8", 3));
        let msg = |v| e.build(&v, &ctx).err().unwrap().to_string();
        assert_eq!(
            msg(serde_json::json!({"dim": 1})),
            "dim: BBOB needs at least 2 dimensions, got 1"
        );
        assert_eq!(
            msg(serde_json::json!({"instance": 0})),
            "instance: BBOB instances are numbered from 1, got 0"
        );
        assert!(msg(serde_json::json!({"function": 3})).starts_with("function: unknown field"));
    }

    #[test]
    fn errors_name_the_key() {
        let ctx = BuildContext {
            seed: 0,
            files: &NoFiles,
        };
        let e = find("f1")
            .unwrap()
            .build(&serde_json::json!({"dimm": 3}), &ctx)
            .err()
            .unwrap();
        assert!(e.to_string().starts_with("dimm: unknown field"), "{e}");
        let e = find("bridge-tmd")
            .unwrap()
            .build(
                &serde_json::json!({"road": {"harmonics_file": "r.csv"}}),
                &ctx,
            )
            .err()
            .unwrap();
        assert!(
            e.to_string()
                .starts_with("road.harmonics_file: r.csv: cannot read"),
            "{e}"
        );
    }
}
