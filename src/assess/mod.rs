//! `tmdopt assess --config DESIGN.toml [--out DIR] [--json]`: a given design (bridge,
//! vehicles, TMDs; road or rail) judged the way an engineer would before building it.
//!
//! - **Response against speed**, without the TMDs and with them: for a train the HSLM
//!   envelope (the largest response over the trains at every speed), else the config's
//!   vehicle on its road.
//! - **Detuning**: the design's worst response with its TMDs' frequencies at 80 … 120%
//!   (k scaled by the square) and their damping at 50 … 150%, as built TMDs drift.
//! - **Road bridges**: d_max and DAF over fresh random roads of ISO classes A–E at the
//!   config's speed (percentiles and the share above the code limit).
//! - A verdict against the limit: the EN 1990 A2 deck acceleration (3.5 m/s² ballasted,
//!   5 m/s² direct fastening) for rail, the NBR 7187 DAF for road bridges.
//!
//! Every crossing is independent; they run in parallel and the results are the same on
//! any thread count.

mod cases;
mod config;
mod detuning;
mod en1991;
mod own;
mod refine;
mod report;
mod responses;

use cases::{at_speed, detuned, road_rows};
pub use config::{AssessConfig, Track};
pub use detuning::{DetuneRow, SingleTmd};
pub use responses::Responses;
use tmdopt_problems::bridge::model::system::Tmd;

use std::path::PathBuf;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;
use tmdopt_problems::bridge::config::{code_limit_daf, SimulateConfig};
use tmdopt_problems::bridge::model::train::Hslm;
use tmdopt_problems::bridge::model::trains::Trains;
use tmdopt_problems::bridge::speeds::SpeedRange;
use tmdopt_problems::ConfigError;

use crate::error::InputError;
use crate::output::{check_writable_dir, write_atomic};
use crate::registry::DiskFiles;
use tmdopt_problems::structure::toml_input::{parse_toml, parse_without, toml_text, without_line};

/// Flags of `tmdopt assess`.
#[derive(Debug, clap::Args)]
pub struct AssessArgs {
    /// The design: a simulation config (bridge, vehicle or vehicles, road, `[[tmd]]`) with
    /// an optional `[assess]` section.
    #[arg(long)]
    pub config: PathBuf,
    /// Write report.md, assess.json and the figures into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Overwrite the results of another assessment in --out (a folder whose assess.json
    /// records another config is refused without it).
    #[arg(long, requires = "out")]
    pub force: bool,
}

/// One speed of the sweep.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedRow {
    /// Speed (m/s).
    pub speed: f64,
    /// Without the TMDs.
    pub without: Responses,
    /// With the design's TMDs.
    pub with: Responses,
}

/// The fresh roads of one class.
#[derive(Debug, Clone, Serialize)]
pub struct RoadRow {
    /// ISO 8608 class.
    pub class: String,
    /// DAF of every road without the TMDs.
    pub daf_without: Vec<f64>,
    /// DAF of every road with the TMDs.
    pub daf_with: Vec<f64>,
    /// 5, 50 and 95% quantiles of the DAF without / with.
    pub daf_quantiles_without: [f64; 3],
    /// 5, 50 and 95% quantiles with the TMDs.
    pub daf_quantiles_with: [f64; 3],
    /// Share of roads whose DAF exceeds the code limit, without / with.
    pub exceedance_without: f64,
    /// The same with the TMDs.
    pub exceedance_with: f64,
}

/// The JSON of `tmdopt assess` (field names are a public contract).
#[derive(Debug, Serialize)]
pub struct AssessReport {
    /// tmdopt version.
    pub tmdopt_version: &'static str,
    /// `rail` (a train) or `road`.
    pub kind: &'static str,
    /// The judged response: `max_deck_acceleration` (rail) or `daf` (road).
    pub criterion: &'static str,
    /// Its limit (m/s² or DAF).
    pub limit: f64,
    /// Where the limit comes from.
    pub limit_source: String,
    /// The trains of the envelope (rail).
    pub trains: Vec<String>,
    /// Response against speed, without and with the TMDs.
    pub speeds: Vec<SpeedRow>,
    /// The largest judged response over the sweep without / with the TMDs, and its speed.
    pub worst_without: (f64, f64),
    /// With the TMDs: (value, speed m/s).
    pub worst_with: (f64, f64),
    /// Rail: the worst deck acceleration without the TMDs between the speeds (every
    /// train's peaks refined by golden section).
    pub worst_without_refined: Option<refine::RefinedWorst>,
    /// The same with the TMDs; the verdict judges these where they exist.
    pub worst_with_refined: Option<refine::RefinedWorst>,
    /// The design detuned.
    pub detuning: Vec<DetuneRow>,
    /// A design of several TMDs: one TMD of their total mass (Den Hartog), judged and
    /// detuned alike.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub single_tmd: Option<detuning::SingleTmd>,
    /// Fresh roads of classes A–E (road bridges).
    pub roads: Vec<RoadRow>,
    /// Railway bridges: EN 1991-2 §6.4.6.5 per train and speed, the design values and
    /// the deflection limit.
    pub en1991: Option<en1991::RailChecks>,
    /// One sentence: whether the design meets the limit, and how robustly.
    pub verdict: String,
    /// The approach road the crossings start on (m).
    pub approach_m: f64,
    /// Crossings computed.
    pub crossings: usize,
    /// Wall time (s).
    pub wall_s: f64,
    /// The `[assess]` section as used.
    pub assess: AssessConfig,
    /// The design's config.
    pub config: SimulateConfig,
}

/// Reads a design: the simulation config and its `[assess]` section (`simulate` reads
/// the same files and ignores the section).
pub(crate) fn read(path: &std::path::Path) -> Result<(SimulateConfig, AssessConfig), InputError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        InputError::new(format!(
            "{file}: cannot read config: {}",
            crate::error::io_message(&e)
        ))
    })?;
    let (cfg, section) = parse_without(&text, &file, "assess").map_err(|e| InputError::new(e.0))?;
    let Some(section) = section else {
        return Ok((cfg, AssessConfig::default()));
    };
    let origin = format!("{file}: assess");
    let mut assess: AssessConfig = toml_text(&section, &file)
        .and_then(|text| parse_toml(&text, &origin).map_err(without_line(&origin)))
        .map_err(|e| InputError::new(e.0))?;
    assess.rail_key_given = ["track", "comfort", "line_speed_kmh"]
        .into_iter()
        .find(|k| section.get(*k).is_some());
    Ok((cfg, assess))
}

/// Runs `tmdopt assess`.
pub fn assess(args: AssessArgs) -> anyhow::Result<i32> {
    if let Some(dir) = &args.out {
        check_writable_dir("--out", dir)?;
    }
    let table =
        crate::config::expect_kind(&args.config, crate::config::FileKind::Simulation, "assess")?;
    let sections: Vec<&str> = table
        .as_ref()
        .map(|t| t.keys().map(String::as_str).collect())
        .unwrap_or_default();
    let structure = tmdopt_problems::structures::for_sections(&sections);
    if !structure.is_default() {
        return own::assess(structure, &args);
    }
    let (cfg, mut a) = read(&args.config)?;
    let file = args.config.display().to_string();
    let in_file = |e: ConfigError| InputError::new(format!("{file}: {e}"));
    let start = Instant::now();
    let (crossing, tmds) = cfg.build(&DiskFiles).map_err(in_file)?;
    if tmds.is_empty() {
        return Err(InputError::new(format!(
            "{file}: tmd: the design has no [[tmd]]; assess judges a design with its TMDs against the bridge without them"
        ))
        .into());
    }
    let rail = cfg.vehicle.is_train() || cfg.vehicles.iter().any(|v| v.vehicle.is_train());
    // The default is the code's set, written out as a list (as assess.json records it).
    let defaulted = rail && a.trains.is_empty() && cfg.vehicles.is_empty();
    if defaulted {
        a.trains = Trains::from(Hslm::ALL.iter().map(|&t| t.into()).collect::<Vec<_>>());
    }
    if !rail && !a.trains.is_empty() {
        return Err(InputError::new(format!(
            "{file}: assess.trains: the design's vehicle is not a train"
        ))
        .into());
    }
    if let (false, Some(key)) = (rail, a.rail_key_given) {
        return Err(InputError::new(format!(
            "{file}: assess.{key}: applies to railway bridges (EN 1990 A2's limits); the design's vehicle is not a train"
        ))
        .into());
    }
    if let Some(dir) = &args.out {
        let identity = [
            ("config", serde_json::to_value(&cfg)?),
            ("assess", serde_json::to_value(&a)?),
        ];
        crate::output::claim_out_dir(dir, "assess.json", &identity, args.force)?;
    }
    let speeds = match &a.speeds {
        Some(s) => s.speeds("assess.speeds").map_err(in_file)?,
        None => {
            let (from, to) = if rail { (40.0, 120.0) } else { (10.0, 40.0) };
            SpeedRange {
                from,
                to,
                step: 2.5,
            }
            .speeds("assess.speeds")
            .map_err(in_file)?
        }
    };
    if defaulted {
        Trains::hslm()
    } else {
        a.trains.clone()
    }
    .check_span(crossing.beam())
    .map_err(|e| in_file(ConfigError::from(e).under("assess")))?;
    let trains = if rail { a.trains.to_vec() } else { Vec::new() };
    let per_speed = trains.len().max(1);
    let judged = |r: &Responses| if rail { r.max_deck_acceleration } else { r.daf };

    // Detuning: frequency ±20% at the design damping, damping ±50% at the design frequency.
    let variants = detuning::variants();
    // Every design at every speed, each crossing built once: without the TMDs, with
    // them, then every detuned variant.
    // A design of several TMDs is also set against one TMD of their mass, detuned alike.
    let one = detuning::single_tmd(crossing.beam(), &tmds);
    let designs: Vec<Vec<Tmd>> = [Vec::new(), tmds.clone()]
        .into_iter()
        .chain(variants.iter().map(|&(f, c)| detuned(&tmds, f, c)))
        .chain(one.iter().flat_map(|t| {
            std::iter::once(vec![*t]).chain(variants.iter().map(|&(f, c)| detuned(&[*t], f, c)))
        }))
        .collect();
    let (per_speed_designs, per_train): (Vec<Vec<Responses>>, Vec<_>) = speeds
        .par_iter()
        .map(|&speed| at_speed(&cfg, &trains, &designs, speed))
        .collect::<Result<Vec<_>, ConfigError>>()
        .map_err(in_file)?
        .into_iter()
        .unzip();
    let per_train = per_train.concat();
    let limits = (a.comfort, a.line_speed_kmh);
    let en1991 = en1991::checks(&cfg, crossing.beam(), &per_train, limits).map_err(in_file)?;
    let refined = |tmds: &[Tmd], with: bool| match rail {
        true => refine::worst(&cfg, &trains, &per_train, tmds, with).map_err(in_file),
        false => Ok(None),
    };
    let (worst_without_refined, worst_with_refined) = (refined(&[], false)?, refined(&tmds, true)?);

    // Response against speed, without and with the TMDs.
    let rows: Vec<SpeedRow> = speeds
        .iter()
        .zip(&per_speed_designs)
        .map(|(&speed, r)| SpeedRow {
            speed,
            without: r[0],
            with: r[1],
        })
        .collect();
    // Designs 0 and 1 of every speed: without the TMDs and with them.
    let worst_without = detuning::worst(&speeds, &per_speed_designs, 0, &judged);
    let worst_with = detuning::worst(&speeds, &per_speed_designs, 1, &judged);

    let detuning_of = |at: usize| detuning::rows(&per_speed_designs, at, &variants, &judged);
    let detuning = detuning_of(1);
    let single_tmd = one.map(|t| {
        let at = 2 + variants.len();
        detuning::SingleTmd {
            tuning: "den-hartog",
            node: t.at,
            mass: t.mass,
            k: t.k,
            c: t.c,
            worst: detuning::worst(&speeds, &per_speed_designs, at, &judged),
            detuning: detuning_of(at),
        }
    });

    let limit_daf = code_limit_daf(crossing.beam().span());
    let roads = if rail {
        Vec::new()
    } else {
        road_rows(&cfg, &tmds, &a, limit_daf).map_err(in_file)?
    };
    let (limit, limit_source) = if rail {
        match a.track {
            Track::Ballasted => (3.5, "EN 1990 A2.4.4.2.1, ballasted track".to_string()),
            Track::DirectFastening => (5.0, "EN 1990 A2.4.4.2.1, direct fastening".to_string()),
        }
    } else {
        (
            limit_daf,
            format!(
                "NBR 7187: 1.4 − 0.007·L for L = {} m",
                crossing.beam().span()
            ),
        )
    };
    let detuned_worst = detuning
        .iter()
        .map(|d| d.response)
        .fold(f64::NEG_INFINITY, f64::max);
    let crossings = speeds.len() * per_speed * designs.len()
        + roads.iter().map(|r| 2 * r.daf_with.len()).sum::<usize>();
    let report = AssessReport {
        tmdopt_version: crate::VERSION,
        kind: if rail { "rail" } else { "road" },
        criterion: if rail { "max_deck_acceleration" } else { "daf" },
        limit,
        limit_source,
        trains: trains.iter().map(|t| t.name()).collect(),
        verdict: report::verdict(
            rail,
            limit,
            worst_without_refined
                .as_ref()
                .map_or(worst_without, |r| (r.value, r.speed)),
            worst_with_refined
                .as_ref()
                .map_or(worst_with, |r| (r.value, r.speed)),
            detuned_worst,
        ),
        speeds: rows,
        worst_without,
        worst_with,
        worst_without_refined,
        worst_with_refined,
        detuning,
        single_tmd,
        roads,
        en1991,
        approach_m: cfg.approach_m,
        crossings,
        wall_s: start.elapsed().as_secs_f64(),
        assess: a,
        config: cfg,
    };
    if let Some(dir) = &args.out {
        // The figures, then the data, then report.md (which links both) last.
        report::write_figures(dir, &report)?;
        write_atomic(
            &dir.join("assess.json"),
            serde_json::to_string_pretty(&report)?.as_bytes(),
        )?;
        report::write_index(dir, &report)?;
    }
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&report)?)?;
    } else {
        outln!("{}", report::markdown(&report))?;
    }
    Ok(0)
}
