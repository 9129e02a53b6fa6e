//! `simulate --design FILE`: the TMDs (and, from a run, the crossing) that an
//! optimisation found, read from its result file, so nobody copies `best_x` by hand.
//!
//! Accepted files:
//! - a `tmdopt run` result (`run --out DIR` writes `DIR/result.json`; `run --json` prints
//!   the same document) of problem `bridge-tmd`: its `best_x` on its problem's crossing
//!   ([`BridgeTmdConfig::design`]); for a robust problem, the nominal crossing;
//! - a `tmdopt study paper` `results.json`: its `recommendation` (TMDs and speed) on the
//!   paper case;
//! - a design TOML: `[[tmd]]` tables of `node`, `mass` (kg), `k` (N/m), `c` (N·s/m), with
//!   optional `speed` (m/s).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::bridge::config::{BridgeTmdConfig, SimulateConfig, TmdConfig};
use crate::build::{params_from, Files};
use crate::structure::toml_input::parse_without;
use crate::structure::{InputError, Structure};

/// What `--design` read.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignSource {
    /// The file.
    pub file: String,
    /// `run`, `study` or `toml`.
    pub kind: &'static str,
    /// The result file's own `dynamic_max_mm` of this design on this crossing (a
    /// deterministic run: the simulation reproduces it exactly).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub expected_dynamic_max_mm: Option<f64>,
}

/// A design TOML.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignToml {
    speed: Option<f64>,
    tmd: Vec<TmdConfig>,
}

/// What the design sets: the crossing from a run (else `None`: keep the config's), the
/// TMDs, a speed.
pub struct Design {
    /// The whole crossing of a run result.
    pub crossing: Option<SimulateConfig>,
    /// The TMDs.
    pub tmds: Vec<TmdConfig>,
    /// The speed of a study recommendation or a design TOML (m/s).
    pub speed: Option<f64>,
    /// Where it came from.
    pub source: DesignSource,
}

fn bad(file: &str, what: impl std::fmt::Display) -> InputError {
    InputError::new(format!("{file}: {what}"))
}

/// Reads `--design FILE`.
pub fn read(path: &Path, files: &dyn Files) -> Result<Design, InputError> {
    let file = path.display().to_string();
    let text = files
        .read_text(path)
        .map_err(|e| bad(&file, format!("cannot read design: {e}")))?;
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
    {
        // A design may be an `assess` config: its [assess] section is not the design's.
        let (d, _): (DesignToml, _) = parse_without(&text, &file, "assess")?;
        return Ok(Design {
            crossing: None,
            tmds: d.tmd,
            speed: d.speed,
            source: DesignSource {
                file,
                kind: "toml",
                expected_dynamic_max_mm: None,
            },
        });
    }
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| bad(&file, format!("not a result JSON nor a .toml design: {e}")))?;
    if let Some(rec) = v.get("recommendation") {
        return from_study(file, rec);
    }
    from_run(file, &v)
}

fn from_study(file: String, rec: &serde_json::Value) -> Result<Design, InputError> {
    let tmds: Vec<TmdConfig> = serde_json::from_value(rec["tmd"].clone())
        .map_err(|e| bad(&file, format!("recommendation.tmd: {e}")))?;
    Ok(Design {
        crossing: None,
        tmds,
        speed: rec["speed"].as_f64(),
        source: DesignSource {
            file,
            kind: "study",
            expected_dynamic_max_mm: None,
        },
    })
}

fn from_run(file: String, v: &serde_json::Value) -> Result<Design, InputError> {
    let problem = v["config"]["problem"].as_object().ok_or_else(|| {
        bad(
            &file,
            "no config.problem: expected a `tmdopt run` result, a study results.json or a .toml design",
        )
    })?;
    let name = problem.get("name").and_then(|n| n.as_str()).unwrap_or("");
    let bridge_problem = Structure::problems(&super::Bridge)
        .iter()
        .any(|p| p.eq_ignore_ascii_case(name));
    if !bridge_problem {
        return Err(bad(
            &file,
            format!("config.problem.name: \"{name}\" is not a bridge-tmd run, it has no TMDs to simulate"),
        ));
    }
    let mut params = problem.clone();
    params.remove("name");
    let cfg: BridgeTmdConfig = params_from(&serde_json::Value::Object(params))
        .map_err(|e| bad(&file, format!("config.problem.{e}")))?;
    let x: Vec<f64> = serde_json::from_value(v["best_x"].clone())
        .map_err(|e| bad(&file, format!("best_x: {e}")))?;
    let crossing = cfg.design(&x).map_err(|e| bad(&file, e))?;
    let deterministic = cfg.uncertainty.is_none();
    Ok(Design {
        tmds: crossing.tmd.clone(),
        crossing: Some(crossing),
        speed: None,
        source: DesignSource {
            file,
            kind: "run",
            expected_dynamic_max_mm: v["dynamic_max_mm"].as_f64().filter(|_| deterministic),
        },
    })
}
