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

use std::sync::LazyLock;

use serde::de::DeserializeOwned;
use serde::Serialize;
use tmdopt_algorithms::Problem;

use crate::bbob::constrained::{self, BbobConstrained};
use crate::bbob::mixint::BbobMixint;
use crate::bbob::{self, Bbob, BbobConfig};
use crate::bridge::config::BridgeTmdConfig;
pub use crate::build::{params_from, BuildContext, Files, NoFiles, ProblemConfig};
use crate::building::tmd_config::BuildingTmdConfig;
use crate::error::ConfigError;
use crate::multi::{MultiFunction, MultiTest, MultiTestConfig};
use crate::testfns::{Function, TestFunction, TestFunctionConfig};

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
    /// Its function id in IOHprofiler logs of the suite `tmdopt` (above 1000), fixed
    /// here so that a new entry never renumbers another (a BBOB function logs under its
    /// BBOB id in the suite `BBOB` instead).
    pub ioh_id: u32,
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
    pub fn of<C: ProblemConfig + 'static>(
        ioh_id: u32,
        name: &str,
        aliases: &[&str],
        summary: &str,
    ) -> Self {
        Self::with_builder::<C>(ioh_id, name, aliases, summary, |c: &C, ctx| c.build(ctx))
    }

    /// An entry whose config type is `C`, built by `build` (for families of problems that
    /// share a config type, like the test functions).
    pub fn with_builder<C: Default + Serialize + DeserializeOwned + 'static>(
        ioh_id: u32,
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
            ioh_id,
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

/// F1–F23 log as 1002–1024, shifted F1–F13 as 1025–1037.
fn test_function(f: Function, shifted: bool) -> ProblemEntry {
    let number = f as u32 + 1;
    let ioh_id = if shifted {
        1024 + number
    } else {
        1001 + number
    };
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
    ProblemEntry::with_builder::<TestFunctionConfig>(
        ioh_id,
        &name,
        &[&alias],
        &summary,
        move |c, _| Ok(Box::new(TestFunction::build(f, shifted, c)?)),
    )
}

/// `bbob-f<id>` with alias `bbob-<alias>` (1038–1061 in the suite `tmdopt`, never used:
/// they log under their BBOB ids).
fn bbob_function(id: u32) -> ProblemEntry {
    let k = id as usize - 1;
    ProblemEntry::with_builder::<BbobConfig>(
        1037 + id,
        &format!("bbob-f{id}"),
        &[&format!("bbob-{}", bbob::ALIASES[k])],
        bbob::SUMMARIES[k],
        move |c, _| Ok(Box::new(Bbob::new(id, c)?)),
    )
}

/// `bbob-constrained-f<id>` (1072–1125 in the suite `tmdopt`).
fn bbob_constrained_function(id: u32) -> ProblemEntry {
    let objective = constrained::OBJECTIVES[(id as usize - 1) / 6];
    let active = ["1", "2", "6", "6+D/2", "6+D", "6+3D"][(id as usize - 1) % 6];
    ProblemEntry::with_builder::<BbobConfig>(
        1071 + id,
        &format!("bbob-constrained-f{id}"),
        &[],
        &format!("COCO bbob-constrained f{id}: {objective}, {active} active linear constraints"),
        move |c, _| Ok(Box::new(BbobConstrained::new(id, c)?)),
    )
}

/// `bbob-mixint-f<id>` (1126–1149 in the suite `tmdopt`).
fn bbob_mixint_function(id: u32) -> ProblemEntry {
    ProblemEntry::with_builder::<BbobConfig>(
        1125 + id,
        &format!("bbob-mixint-f{id}"),
        &[],
        &format!(
            "COCO bbob-mixint f{id}: BBOB {} with 80 % integer variables (D = 5..45)",
            bbob::ALIASES[id as usize - 1]
        ),
        move |c, _| Ok(Box::new(BbobMixint::new(id, c)?)),
    )
}

static CATALOGUE: LazyLock<Vec<ProblemEntry>> = LazyLock::new(|| {
    let mut all = vec![ProblemEntry::of::<BridgeTmdConfig>(
        1001,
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
    all.extend((1..=constrained::COUNT).map(bbob_constrained_function));
    all.extend((1..=bbob::COUNT).map(bbob_mixint_function));
    all.push(ProblemEntry::of::<BuildingTmdConfig>(
        1062,
        "building-tmd",
        &[],
        "TMDs on a shear building under earthquake ground motion (stationary or records)",
    ));
    all.push(ProblemEntry::of::<crate::oscillator::SdofTmdConfig>(
        1070,
        "sdof-tmd",
        &[],
        "Den Hartog's oscillator with a TMD: its peak amplification under a harmonic force",
    ));
    all.push(ProblemEntry::of::<
        crate::footbridge::problem::FootbridgeTmdConfig,
    >(
        1071,
        "footbridge-tmd",
        &[],
        "TMDs on a footbridge against the crowd check of HiVoSS or Sétra (largest acceleration)",
    ));
    // The tmdopt-rw suite logs as 1150 on.
    all.extend(crate::rw::SUITE.iter().map(|m| {
        ProblemEntry::with_builder::<crate::rw::RwConfig>(
            m.ioh_id,
            m.name,
            &[],
            m.summary,
            move |_, ctx| {
                let (inner, params) = m.definition()?;
                let entry = find(&inner).ok_or_else(|| {
                    ConfigError::param(m.name, format!("definition: unknown problem {inner}"))
                })?;
                let problem = entry
                    .build(&params, ctx)
                    .map_err(|e| ConfigError::param(m.name, format!("definition: {e}")))?;
                Ok(m.named(problem))
            },
        )
    }));
    // ZDT1–4, ZDT6, DTLZ1, DTLZ2 log as 1063–1069.
    all.extend(MultiFunction::ALL.iter().zip(1063..).map(|(&f, ioh_id)| {
        ProblemEntry::with_builder::<MultiTestConfig>(
            ioh_id,
            f.id(),
            &[],
            f.summary(),
            move |c, _| Ok(Box::new(MultiTest::build(f, c)?)),
        )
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

    /// Names, aliases (case-insensitively) and IOH ids are unique, every entry builds from its
    /// defaults (bridge-tmd: the paper case), and its problem reports the entry's name.
    #[test]
    fn catalogue_is_consistent() {
        let mut seen = std::collections::HashSet::new();
        let mut ids = std::collections::HashSet::new();
        let ctx = BuildContext {
            seed: 0,
            files: &NoFiles,
        };
        for e in catalogue() {
            for n in std::iter::once(&e.name).chain(&e.aliases) {
                assert!(seen.insert(n.to_ascii_lowercase()), "{n} twice");
                assert_eq!(find(&n.to_ascii_uppercase()).unwrap().name, e.name);
            }
            assert!(
                e.ioh_id > 1000 && ids.insert(e.ioh_id),
                "{}: IOH id {}",
                e.name,
                e.ioh_id
            );
            let p = e.build(&e.defaults(), &ctx).unwrap();
            assert_eq!(p.name(), e.name, "{}", e.name);
        }
        // bridge, building, sdof, footbridge; F1–F23, shifted F1–F13, BBOB,
        // bbob-constrained, bbob-mixint, tmdopt-rw, ZDT/DTLZ.
        assert_eq!(
            catalogue().len(),
            4 + 23 + 13 + 24 + 54 + 24 + crate::rw::SUITE.len() + 7
        );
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

    /// `bbob-constrained-f1` … `f54` and `bbob-mixint-f1` … `f24` take BBOB's config
    /// (`dim`, `instance`), carry their constraints and integer variables through the
    /// `dyn Problem`, and refuse what they cannot build, naming the field and the value.
    #[test]
    fn coco_suite_entries() {
        use tmdopt_algorithms::{Objective, VariableType};
        let ctx = BuildContext {
            seed: 0,
            files: &NoFiles,
        };
        assert!(find("bbob-constrained-f55").is_none());
        assert!(find("bbob-mixint-f25").is_none());
        let e = find("BBOB-CONSTRAINED-F40").unwrap();
        assert_eq!(e.defaults(), serde_json::json!({"dim": 10, "instance": 1}));
        let p = e
            .build(&serde_json::json!({"dim": 10, "instance": 2}), &ctx)
            .unwrap();
        assert_eq!(p.name(), "bbob-constrained-f40");
        // COCO's best value of bbob-constrained_f040_i02_d10 and 11 + 5 constraints.
        assert_eq!(p.known_optimum(), Some(-11586.424787650594));
        let Objective::Single(s) = p.objective() else {
            panic!("single objective")
        };
        assert_eq!(s.constraints(), 16);
        let x0 = &p.initial_points()[0];
        let v = s.evaluate_constrained(x0).unwrap();
        assert!((v.objectives[0] - -10699.87892457591).abs() < 1e-8);
        assert!(v.constraints.iter().all(|g| *g <= 0.0));
        let msg = |e: &ProblemEntry, v| e.build(&v, &ctx).err().unwrap().to_string();
        assert_eq!(
            msg(e, serde_json::json!({"instance": 0})),
            "instance: BBOB instances are numbered from 1, got 0"
        );
        let e = find("bbob-mixint-f1").unwrap();
        let p = e.build(&serde_json::json!({"dim": 5}), &ctx).unwrap();
        assert_eq!(p.name(), "bbob-mixint-f1");
        assert_eq!(p.variable_types()[..4], [VariableType::Integer; 4]);
        assert_eq!(p.variable_types()[4], VariableType::Continuous);
        assert_eq!(p.bounds()[3].upper, 15.0);
        assert_eq!(p.known_optimum(), Some(79.48));
        let Objective::Single(s) = p.objective() else {
            panic!("single objective")
        };
        assert_eq!(
            s.evaluate(&[1.0, 2.0, 4.0, 8.0, 0.0]).unwrap(),
            93.56006469194584
        );
        assert_eq!(
            msg(e, serde_json::json!({"dim": 7})),
            "dim: bbob-mixint needs a positive multiple of 5 dimensions, got 7"
        );
        assert!(
            msg(e, serde_json::json!({"dim": 80})).starts_with("dim: bbob-mixint in 80 dimensions")
        );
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
